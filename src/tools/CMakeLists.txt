# annevo: the command-line tool (net, algorithms, benchmark, experiment, report).
file(GLOB TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/annevo/*.cpp)
add_executable(annevo ${TOOL_SOURCES})
target_link_libraries(annevo PRIVATE rtnn evo tasks distributed report annevo_cli annevo_run nlohmann_json::nlohmann_json Threads::Threads)
install(TARGETS annevo RUNTIME DESTINATION bin)
