# Each bench/*.cpp is one Google Benchmark program (bench_<name>); they print
# figures and ratios, never pass or fail on time.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rtnn evo tasks benchmark::benchmark Threads::Threads)
  if(ANNEVO_BUILD_SIM AND TARGET swarmsim_core)
    target_link_libraries(${name} PRIVATE swarmsim_core)
  endif()
endforeach()

# Smoke tests: every bench program runs briefly and fails if a benchmark
# reported an error (bench::CheckedReporter). Times are not checked.
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME bench_smoke.${name} COMMAND ${name} --benchmark_min_time=0.01)
  set_tests_properties(bench_smoke.${name} PROPERTIES LABELS bench TIMEOUT 300)
endforeach()

# bench_c_export steps the nets of bench/c_export/bench_nets.h exported as C
# (double) at build time by bench_c_export_nets.
if(TARGET bench_c_export)
  add_executable(bench_c_export_nets c_export/make_nets.cpp)
  target_link_libraries(bench_c_export_nets PRIVATE rtnn)
  set(export_dir ${CMAKE_CURRENT_BINARY_DIR}/c_export)
  set(export_sources ${export_dir}/net10.c ${export_dir}/net50.c ${export_dir}/net200.c)
  add_custom_command(
    OUTPUT ${export_sources} ${export_dir}/net10.h ${export_dir}/net50.h ${export_dir}/net200.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${export_dir}
    COMMAND bench_c_export_nets ${export_dir}
    DEPENDS bench_c_export_nets
    COMMENT "Exporting the bench nets as C")
  set_source_files_properties(${export_sources} PROPERTIES COMPILE_OPTIONS "-std=c99;-ffp-contract=off")
  target_sources(bench_c_export PRIVATE ${export_sources})
  target_include_directories(bench_c_export PRIVATE ${export_dir} ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# bench_mpi_dispatch (not a Google Benchmark program): run it under mpirun
# (docs/cluster.md). Its smoke test runs 2 ranks briefly (ctest -L mpi).
if(ANNEVO_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  add_executable(bench_mpi_dispatch mpi/bench_mpi_dispatch.cpp)
  target_link_libraries(bench_mpi_dispatch PRIVATE distributed)
  add_test(NAME bench_smoke.bench_mpi_dispatch
    COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 2 $<TARGET_FILE:bench_mpi_dispatch> 200)
  set_tests_properties(bench_smoke.bench_mpi_dispatch PROPERTIES LABELS "mpi;bench" TIMEOUT 120
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
    PASS_REGULAR_EXPRESSION "us per run dispatched")
endif()

# bench_offline (not a Google Benchmark program): worlds on threads against
# processes (ODE's quickstep lock) and what sending a network to an offline
# worker process costs (docs/cluster.md). Its smoke test runs it briefly.
if(TARGET swarmsim)
  add_executable(bench_offline offline/bench_offline.cpp ${PROJECT_SOURCE_DIR}/src/sim/offline.cpp)
  target_link_libraries(bench_offline PRIVATE swarmsim_core distributed_core Threads::Threads)
  target_include_directories(bench_offline PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)
  target_compile_definitions(bench_offline PRIVATE ANNEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(bench_offline ann)
  add_test(NAME bench_smoke.bench_offline COMMAND bench_offline 1 200)
  set_tests_properties(bench_smoke.bench_offline PROPERTIES LABELS bench TIMEOUT 300
    PASS_REGULAR_EXPRESSION "us of CPU")
endif()
