# controllers: RobotController, AnnDriver, VirtualSensors, fitness functions
# (thesis 5.3.3). Compiled against the plugin SDK (annevo_sdk) and the network
# and evolution libraries only: it builds without the simulator, for a robot.
file(GLOB CONTROLLERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(controllers STATIC ${CONTROLLERS_SOURCES})
target_include_directories(controllers PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(controllers PUBLIC annevo_sdk evo rtnn_base)
