# report: `annevo report` — the HTML page of a run, benchmark or experiment
# (docs/report.md). Reads files only; never links the simulator. The page's
# script and style (assets/) are embedded at build time (embed_assets.cmake);
# PNG figures are drawn by librsvg.
pkg_check_modules(RSVG REQUIRED IMPORTED_TARGET librsvg-2.0)
set(REPORT_ASSETS ${CMAKE_CURRENT_SOURCE_DIR}/assets/report.css ${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js)
set(REPORT_ASSETS_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.h)
string(REPLACE ";" "|" REPORT_ASSETS_ARG "${REPORT_ASSETS}")
add_custom_command(
  OUTPUT ${REPORT_ASSETS_HEADER}
  COMMAND ${CMAKE_COMMAND} "-DASSETS=${REPORT_ASSETS_ARG}" -DOUTPUT=${REPORT_ASSETS_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${REPORT_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the report's script and style"
  VERBATIM)
file(GLOB REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(report STATIC ${REPORT_SOURCES} ${REPORT_ASSETS_HEADER})
target_include_directories(report PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(report PUBLIC tasks rtnn nlohmann_json::nlohmann_json PRIVATE PkgConfig::RSVG)
