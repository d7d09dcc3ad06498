# rtnn: the standalone network library (thesis 5.3.1) with Graphviz I/O.
#   rtnn_base    networks, compiled stepping, C export, .dot reading and writing
#                (libcgraph only): what the robot build links
#   rtnn_render  laid-out .dot, png and svg through Graphviz's layout library
#                (libgvc); an object library, so its definition replaces the
#                weak one of rtnn_base in every program that links rtnn
#   rtnn         both (the simulator, the plugin, the annevo tool, the tests)
add_library(rtnn_base STATIC rtnn.cpp rtnn_state.cpp c_export.cpp dot_common.cpp nn_read.cpp nn_write.cpp)
target_include_directories(rtnn_base PUBLIC ${PROJECT_SOURCE_DIR}/include)
pkg_check_modules(CGRAPH REQUIRED IMPORTED_TARGET libcgraph)
target_link_libraries(rtnn_base PUBLIC annevo_core PkgConfig::CGRAPH)

add_library(rtnn_render OBJECT nn_render.cpp)
target_link_libraries(rtnn_render PUBLIC PkgConfig::GVC annevo_core)

add_library(rtnn INTERFACE)
target_sources(rtnn INTERFACE $<TARGET_OBJECTS:rtnn_render>)
target_link_libraries(rtnn INTERFACE rtnn_base PkgConfig::GVC)
