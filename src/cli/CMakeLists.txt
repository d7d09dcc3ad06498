# annevo_cli: what the command-line programs (annevo, swarmsim) share: the
# error-to-exit-code handling of main() and flags declared by ParamSpecs.
add_library(annevo_cli STATIC cli.cpp interrupt.cpp progress.cpp)
target_include_directories(annevo_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(annevo_cli PUBLIC annevo_core CLI11::CLI11)
