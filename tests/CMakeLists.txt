# One GoogleTest executable per library folder; every *.cpp in the folder is part of it.
# Its tests carry the folder's name as ctest label (ctest -L export).
function(annevo_test_folder folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${folder} ${sources})
  target_link_libraries(test_${folder} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${folder} PRIVATE
    ANNEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ANNEVO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(test_${folder} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${folder})
endfunction()

annevo_test_folder(annevo annevo_core)
annevo_test_folder(ann rtnn)
annevo_test_folder(evo evo tasks rtnn)
annevo_test_folder(tasks tasks rtnn annevo_run)
annevo_test_folder(tools rtnn)
# The exported C (annevo net export), compiled with the system's C compilers.
annevo_test_folder(export rtnn)
# docs/results regenerates: settings, pages and cheap re-runs (label results).
annevo_test_folder(results tasks rtnn)
if(TARGET swarmsim)
  # docs/results/simulation.md: a prefix of its recorded seeds (random networks).
  add_test(NAME results_simulation_prefix
           COMMAND ${PROJECT_SOURCE_DIR}/tests/results/simulation_prefix.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(results_simulation_prefix PROPERTIES LABELS results TIMEOUT 300)
  # Its shipped scenarios and watched controllers: re-run in full (about 15 s of CPU).
  add_test(NAME results_simulation_shipped
           COMMAND ${PROJECT_SOURCE_DIR}/tests/results/simulation_shipped.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(results_simulation_shipped PROPERTIES LABELS results TIMEOUT 300)
  # docs/results/swarm.md: its blocks from the stored runs, and a prefix of seed 1.
  add_test(NAME results_swarm COMMAND ${PROJECT_SOURCE_DIR}/tests/results/swarm_check.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(results_swarm PROPERTIES LABELS results TIMEOUT 300)
endif()
add_subdirectory(report)
# annevo over MPI ranks (ctest -L mpi): runs the built annevo under mpirun.
if(ANNEVO_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  file(GLOB mpi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
  add_executable(test_mpi ${mpi_sources})
  target_link_libraries(test_mpi PRIVATE distributed rtnn nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_mpi PRIVATE ANNEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ANNEVO_BINARY_DIR="${PROJECT_BINARY_DIR}" ANNEVO_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  gtest_discover_tests(test_mpi DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS mpi
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  add_dependencies(test_mpi annevo)
  if(TARGET swarmsim)
    target_compile_definitions(test_mpi PRIVATE ANNEVO_SWARMSIM="$<TARGET_FILE:swarmsim>")
    add_dependencies(test_mpi swarmsim ann)
  endif()
endif()
if(ANNEVO_BUILD_SIM)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
    add_subdirectory(sim)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/controllers/CMakeLists.txt)
    add_subdirectory(controllers)
  endif()
  if(ANNEVO_HAVE_ROS)
    add_subdirectory(ros)
  endif()
endif()
# The libFuzzer targets (docs/fuzzing.md), when clang is installed: built with
# -DANNEVO_FUZZ=ON in build/fuzz by scripts/fuzz.sh, then each runs a short
# fixed number of inputs from its seed corpus on (ctest label fuzz).
find_program(ANNEVO_CLANGXX clang++)
find_program(ANNEVO_CLANG clang)
if(ANNEVO_CLANGXX AND ANNEVO_CLANG)
  set(fuzz_script ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --build-dir ${PROJECT_BINARY_DIR}/fuzz)
  add_test(NAME fuzz_build COMMAND ${fuzz_script} --build-only)
  set_tests_properties(fuzz_build PROPERTIES LABELS fuzz FIXTURES_SETUP fuzz_build TIMEOUT 1800 COST 9000)
  foreach(target nninput scenario experiment)
    add_test(NAME fuzz_${target} COMMAND ${fuzz_script} --no-build --fresh --runs 2000 ${target})
    set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_build TIMEOUT 600)
  endforeach()
endif()
# The CLI tests run the built annevo binary.
if(TARGET test_tools AND TARGET annevo)
  add_dependencies(test_tools annevo)
  # annevo experiment killed with SIGKILL at 10 random moments and resumed: the bytes of an uninterrupted run.
  add_test(NAME experiment_resume COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/experiment_resume.py
                                          ${PROJECT_BINARY_DIR} 10)
  set_tests_properties(experiment_resume PROPERTIES LABELS tools TIMEOUT 300)
  # --progress auto|always|never of annevo and swarmsim, with stderr a pty or a pipe.
  add_test(NAME progress COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/progress.py ${PROJECT_BINARY_DIR}
                                 ${PROJECT_SOURCE_DIR})
  set_tests_properties(progress PROPERTIES LABELS tools TIMEOUT 300)
endif()
if(TARGET swarmsim)
  # swarmsim checkpoints: runs killed with SIGKILL at seeded random moments and
  # resumed, byte for byte against uninterrupted runs; refused resumes.
  add_test(NAME kill_resume COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/sim/kill_resume.py ${PROJECT_BINARY_DIR}
                                    ${PROJECT_SOURCE_DIR} 6)
  set_tests_properties(kill_resume PROPERTIES LABELS resume TIMEOUT 600)
endif()
if(TARGET test_export AND TARGET annevo)
  add_dependencies(test_export annevo)
endif()
# The build without the simulator (scripts/check_nosim.sh): builds it in
# build/nosim and checks with ldd and nm that nothing links ODE or OSG.
if(ANNEVO_BUILD_SIM)
  add_test(NAME nosim_build COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_nosim.sh ${PROJECT_BINARY_DIR}/nosim)
  set_tests_properties(nosim_build PROPERTIES LABELS nosim TIMEOUT 1800 COST 10000)  # start it first: it builds
endif()
