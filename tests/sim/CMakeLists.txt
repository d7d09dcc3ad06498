# test_sim: the swarmsim host (scenarios, physics, sensors, plugins, determinism).
# sim_test_plugin is a plugin built against the plugin SDK (annevo_sdk) only, loaded by the
# plugin tests from a scenario.
add_library(sim_test_plugin MODULE plugin/test_plugin.cpp)
target_link_libraries(sim_test_plugin PRIVATE annevo_sdk)
set_target_properties(sim_test_plugin PROPERTIES PREFIX "lib" OUTPUT_NAME "sim_test_plugin")
add_library(sim_test_noentry MODULE plugin/no_entry.cpp)
set_target_properties(sim_test_noentry PROPERTIES PREFIX "lib")
add_library(sim_test_marker MODULE plugin/constructor_marker.cpp)
set_target_properties(sim_test_marker PROPERTIES PREFIX "lib")

file(GLOB SIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_sim ${SIM_TEST_SOURCES})
# report: its scene reader reads what the scene recorder writes (files only, no simulator in it).
target_link_libraries(test_sim PRIVATE swarmsim_core report nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main Threads::Threads)
target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)
add_dependencies(test_sim sim_test_plugin sim_test_noentry sim_test_marker ann)
target_compile_definitions(test_sim PRIVATE
  ANNEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ANNEVO_BINARY_DIR="${PROJECT_BINARY_DIR}"
  SIM_TEST_PLUGIN="$<TARGET_FILE:sim_test_plugin>"
  SIM_TEST_NOENTRY="$<TARGET_FILE:sim_test_noentry>"
  SIM_TEST_MARKER="$<TARGET_FILE:sim_test_marker>"
  ANN_PLUGIN="$<TARGET_FILE:ann>"
  SWARMSIM_EXE="$<TARGET_FILE:swarmsim>")
add_dependencies(test_sim swarmsim)
gtest_discover_tests(test_sim DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
