# swarmsim: the simulator host replacing Delta3D (thesis 5.1-5.2).
#   swarmsim_sdk   header-only SDK for plugins (include/sim/, no ODE/OSG types)
#   swarmsim_core  the host: scenarios, game manager, ODE world, robots, sensors
#   swarmsim_render  OpenSceneGraph pictures (only linked by the executable)
#   swarmsim       the command
include(GNUInstallDirs)
add_library(swarmsim_sdk INTERFACE)
target_include_directories(swarmsim_sdk INTERFACE ${PROJECT_SOURCE_DIR}/include)

set(SWARMSIM_CORE_SOURCES config.cpp world.cpp robot_body.cpp sensors.cpp plugin_loader.cpp simulation.cpp scene_recorder.cpp)
add_library(swarmsim_core STATIC ${SWARMSIM_CORE_SOURCES})
target_include_directories(swarmsim_core PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarmsim_core PUBLIC swarmsim_sdk PRIVATE PkgConfig::ODE tinyxml2::tinyxml2 ${CMAKE_DL_LIBS} Threads::Threads)
# Plugin search path baked in at build time: the build tree's plugin folders,
# then the install prefix's lib folder (docs/scenario-format.md).
target_compile_definitions(swarmsim_core PRIVATE
  SWARMSIM_BUILTIN_PLUGIN_DIRS="${PROJECT_BINARY_DIR}/src/components:${PROJECT_BINARY_DIR}/src/controllers:${PROJECT_BINARY_DIR}/lib:${CMAKE_INSTALL_FULL_LIBDIR}")
# ODE types stay inside src/sim; tests and benchmarks that need them link ODE themselves.
target_link_libraries(swarmsim_core INTERFACE PkgConfig::ODE)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render.cpp)
  add_library(swarmsim_render STATIC render.cpp)
  target_include_directories(swarmsim_render PUBLIC ${PROJECT_SOURCE_DIR}/include ${OPENSCENEGRAPH_INCLUDE_DIRS})
  target_link_libraries(swarmsim_render PUBLIC swarmsim_core ${OPENSCENEGRAPH_LIBRARIES})
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_executable(swarmsim main.cpp)
  target_link_libraries(swarmsim PRIVATE swarmsim_core CLI11::CLI11 Threads::Threads)
  if(TARGET swarmsim_render)
    target_link_libraries(swarmsim PRIVATE swarmsim_render)
    target_compile_definitions(swarmsim PRIVATE SWARMSIM_HAVE_RENDER=1)
  endif()
  install(TARGETS swarmsim RUNTIME DESTINATION bin)
endif()
