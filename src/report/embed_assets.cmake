# Writes report_assets.h: every file of ASSETS as a C++ raw string constant
# (report.css -> kReportCss), so the page's script and style are inlined into
# annevo at build time and nothing is fetched when a report is viewed.
# ASSETS is a |-separated list of files.
string(REPLACE "|" ";" ASSETS "${ASSETS}")
file(WRITE ${OUTPUT} "// Generated from src/report/assets by embed_assets.cmake; do not edit.\n#pragma once\nnamespace report::assets {\n")
foreach(asset ${ASSETS})
  get_filename_component(name ${asset} NAME)
  string(REGEX MATCHALL "[A-Za-z0-9]+" parts ${name})
  set(const "k")
  foreach(part ${parts})
    string(SUBSTRING ${part} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${part} 1 -1 rest)
    string(APPEND const "${first}${rest}")
  endforeach()
  file(READ ${asset} text)
  string(FIND "${text}" ")annevo_asset\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${asset} contains the raw-string delimiter")
  endif()
  file(APPEND ${OUTPUT} "inline constexpr const char* ${const} = R\"annevo_asset(${text})annevo_asset\";\n")
endforeach()
file(APPEND ${OUTPUT} "}  // namespace report::assets\n")
