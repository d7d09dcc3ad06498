# annevo_run: what a run folder says about itself (DESIGN.md "Runs are data"):
# SHA-256 of files (OpenSSL libcrypto) and the run manifest (manifest.json:
# command line, input files with hashes, seed, version and commit, times, how
# the run ended). The version and the git commit are taken at configure time.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse HEAD OUTPUT_VARIABLE ANNEVO_GIT_COMMIT
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE ANNEVO_GIT_RESULT)
if(NOT ANNEVO_GIT_RESULT EQUAL 0 OR ANNEVO_GIT_COMMIT STREQUAL "")
  set(ANNEVO_GIT_COMMIT "unknown")
endif()
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} status --porcelain --untracked-files=no
                OUTPUT_VARIABLE ANNEVO_GIT_STATUS OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ANNEVO_GIT_STATUS STREQUAL "")
  set(ANNEVO_GIT_COMMIT "${ANNEVO_GIT_COMMIT}-modified")
endif()
add_library(annevo_run STATIC file_hash.cpp manifest.cpp)
target_include_directories(annevo_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(annevo_run PUBLIC annevo_core PRIVATE OpenSSL::Crypto nlohmann_json::nlohmann_json)
set_source_files_properties(manifest.cpp PROPERTIES COMPILE_DEFINITIONS
  "ANNEVO_VERSION=\"${PROJECT_VERSION}\";ANNEVO_GIT_COMMIT=\"${ANNEVO_GIT_COMMIT}\"")
