# The robot side (docs/real-robot.md), built with or without the simulator:
#   annevo_scenario  scenario and robot files (TinyXML2): swarmsim's and annevo-robot's
#   annevo_robot_host  one controller on one sim::Robot backend (a GameManager
#                    without a world): the controllers library, no ODE, no OSG, no libgvc
#   annevo_ros       the ROS 1 topics, message types and units (e-puck2 driver)
#   annevo-robot     the program: a robot file's controller on a robot through ROS
include(GNUInstallDirs)
add_library(annevo_scenario STATIC ${PROJECT_SOURCE_DIR}/src/sim/config.cpp)
target_include_directories(annevo_scenario PUBLIC ${PROJECT_SOURCE_DIR}/src/sim)
target_link_libraries(annevo_scenario PUBLIC annevo_sdk PRIVATE tinyxml2::tinyxml2)
# Plugin search path baked in at build time: the build tree's plugin folders,
# then the install prefix's lib folder (docs/scenario-format.md).
target_compile_definitions(annevo_scenario PRIVATE
  SWARMSIM_BUILTIN_PLUGIN_DIRS="${PROJECT_BINARY_DIR}/src/components:${PROJECT_BINARY_DIR}/src/controllers:${PROJECT_BINARY_DIR}/lib:${CMAKE_INSTALL_FULL_LIBDIR}")

add_library(annevo_robot_host STATIC robot_host.cpp)
target_include_directories(annevo_robot_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(annevo_robot_host PUBLIC controllers annevo_scenario)

if(ANNEVO_HAVE_ROS)
  add_library(annevo_ros STATIC ros_topics.cpp)
  target_include_directories(annevo_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(annevo_ros PUBLIC annevo_sdk PkgConfig::ROS)

  add_executable(annevo-robot main.cpp ros_backend.cpp)
  target_link_libraries(annevo-robot PRIVATE annevo_robot_host annevo_ros annevo_cli Threads::Threads)
  install(TARGETS annevo-robot RUNTIME DESTINATION bin)
endif()
