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
