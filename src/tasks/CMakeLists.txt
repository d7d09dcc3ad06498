# tasks: benchmarks without a simulator (pole balancing family, XOR).
file(GLOB TASKS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tasks STATIC ${TASKS_SOURCES})
target_include_directories(tasks PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(tasks PUBLIC evo rtnn_base nlohmann_json::nlohmann_json Threads::Threads PRIVATE annevo_run)
