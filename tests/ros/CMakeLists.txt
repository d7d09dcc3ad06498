# End-to-end tests through ROS 1 (ctest label ros): annevo-robot against
# swarmsim --ros and against fake_robot, each with its own roscore on a free
# port (run_ros_test.sh).
add_executable(fake_robot fake_robot.cpp)
target_link_libraries(fake_robot PRIVATE annevo_ros)
foreach(case trajectory evolution stale wrong_type dead_master)
  add_test(NAME ros_${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_ros_test.sh ${case} ${PROJECT_BINARY_DIR})
  set_tests_properties(ros_${case} PROPERTIES LABELS ros TIMEOUT 240 RESOURCE_LOCK ros_cpu)
endforeach()
