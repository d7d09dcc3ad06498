# The libFuzzer targets (docs/fuzzing.md), built only with -DANNEVO_FUZZ=ON:
# every library is then compiled with -fsanitize=fuzzer-no-link,address,undefined
# (top-level CMakeLists.txt), and the targets link libFuzzer's main.
#   fuzz_nninput     the .dot reader (ann::NNInput::readFromString)
#   fuzz_scenario    the scenario parser (sim::GetConfig::parseString)
#   fuzz_experiment  the experiment-file reader (tasks::readExperiment, prepareRows)
function(annevo_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
endfunction()

annevo_fuzz_target(nninput rtnn_base)
annevo_fuzz_target(scenario annevo_scenario)
annevo_fuzz_target(experiment tasks)
add_custom_target(fuzz_targets DEPENDS fuzz_nninput fuzz_scenario fuzz_experiment)
