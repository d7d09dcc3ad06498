# test_report: the report library without a browser (inputs, charts, the page,
# bad input, the annevo report command). test_report_browser (ctest label
# "browser"): reports of a real swarmsim run, a pole benchmark and an
# experiment opened in headless Chromium (Debian's chromium) over the
# DevTools pipe, screenshots checked with libpng.
find_package(PNG REQUIRED)
add_executable(test_report test_report.cpp test_report_inputs.cpp)
target_link_libraries(test_report PRIVATE report GTest::gtest GTest::gtest_main)
target_compile_definitions(test_report PRIVATE
  ANNEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ANNEVO_BINARY_DIR="${PROJECT_BINARY_DIR}"
  ANNEVO_EXE="$<TARGET_FILE:annevo>")
add_dependencies(test_report annevo)
gtest_discover_tests(test_report DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(test_report_browser test_report_browser.cpp browser.cpp)
target_link_libraries(test_report_browser PRIVATE nlohmann_json::nlohmann_json PNG::PNG GTest::gtest GTest::gtest_main)
target_compile_definitions(test_report_browser PRIVATE
  ANNEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ANNEVO_BINARY_DIR="${PROJECT_BINARY_DIR}"
  ANNEVO_EXE="$<TARGET_FILE:annevo>")
add_dependencies(test_report_browser annevo)
if(TARGET swarmsim)
  target_compile_definitions(test_report_browser PRIVATE SWARMSIM_EXE="$<TARGET_FILE:swarmsim>")
  add_dependencies(test_report_browser swarmsim ann)
endif()
gtest_discover_tests(test_report_browser DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS browser RUN_SERIAL TRUE)
