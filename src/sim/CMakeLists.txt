# swarmsim: the simulator host replacing Delta3D (thesis 5.1-5.2).
#   swarmsim_core  the host: scenarios, game manager, ODE world, robots, sensors;
#                  its own headers (config.h, simulation.h, ...) stay in this
#                  folder, the plugin SDK is annevo_sdk (src/annevo)
#   swarmsim_render  OpenSceneGraph pictures (only linked by the executable)
#   swarmsim       the command
include(GNUInstallDirs)
file(GLOB SWARMSIM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SWARMSIM_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/render.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/config.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ros_bridge.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/seeds.cpp ${CMAKE_CURRENT_SOURCE_DIR}/offline.cpp)
# seeds.cpp (swarmsim --seeds) and offline.cpp (offline evolution) use MPI ranks: in the command
# Plugin files are checked with libelf before dlopen (plugin_loader.cpp).
pkg_check_modules(LIBELF REQUIRED IMPORTED_TARGET libelf)
add_library(swarmsim_core STATIC ${SWARMSIM_CORE_SOURCES})
target_include_directories(swarmsim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Scenario files: annevo_scenario (src/robot/CMakeLists.txt, shared with annevo-robot).
target_link_libraries(swarmsim_core PUBLIC annevo_sdk annevo_scenario PRIVATE PkgConfig::ODE PkgConfig::LIBELF annevo_run ${CMAKE_DL_LIBS} Threads::Threads)
# ODE types stay inside src/sim; tests and benchmarks that need them link ODE themselves.
target_link_libraries(swarmsim_core INTERFACE PkgConfig::ODE)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render.cpp)
  add_library(swarmsim_render STATIC render.cpp)
  target_include_directories(swarmsim_render PUBLIC ${OPENSCENEGRAPH_INCLUDE_DIRS})
  target_link_libraries(swarmsim_render PUBLIC swarmsim_core ${OPENSCENEGRAPH_LIBRARIES})
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_executable(swarmsim main.cpp seeds.cpp offline.cpp)
  target_link_libraries(swarmsim PRIVATE swarmsim_core annevo_cli annevo_run distributed_core Threads::Threads)
  if(ANNEVO_HAVE_ROS)
    # swarmsim --ros: the simulated robots on ROS topics (docs/real-robot.md).
    target_sources(swarmsim PRIVATE ros_bridge.cpp)
    target_link_libraries(swarmsim PRIVATE annevo_ros)
    target_compile_definitions(swarmsim PRIVATE SWARMSIM_HAVE_ROS=1)
  endif()
  if(TARGET swarmsim_render)
    target_link_libraries(swarmsim PRIVATE swarmsim_render)
    target_compile_definitions(swarmsim PRIVATE SWARMSIM_HAVE_RENDER=1)
  endif()
  install(TARGETS swarmsim RUNTIME DESTINATION bin)
endif()
