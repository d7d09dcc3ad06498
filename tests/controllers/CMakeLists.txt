# test_controllers: libann.so and its parts (issue 8). The unit tests link the
# plugin's code statically (annevo_components); the scenario tests load the
# built libann.so and the example user plugin (examples/fitness_plugin).
add_subdirectory(${PROJECT_SOURCE_DIR}/examples/fitness_plugin ${CMAKE_CURRENT_BINARY_DIR}/fitness_plugin)

file(GLOB CONTROLLER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_controllers ${CONTROLLER_TEST_SOURCES})
# annevo_robot_host: what annevo-robot refuses (test_robot_host_offline.cpp).
target_link_libraries(test_controllers PRIVATE annevo_components controllers rtnn swarmsim_core annevo_robot_host
  GTest::gtest GTest::gtest_main Threads::Threads)
target_include_directories(test_controllers PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
add_dependencies(test_controllers ann annevo_fitness_plugin)
target_compile_definitions(test_controllers PRIVATE
  ANNEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ANNEVO_BINARY_DIR="${PROJECT_BINARY_DIR}"
  ANN_PLUGIN="$<TARGET_FILE:ann>"
  FITNESS_PLUGIN="$<TARGET_FILE:annevo_fitness_plugin>")
gtest_discover_tests(test_controllers DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
