// libFuzzer target for the scenario parser (sim::GetConfig::parseString,
// docs/scenario-format.md): any bytes must either parse or raise
// annevo::UserError — no crash, leak, hang, undefined behaviour or other
// exception. Parsing only: no plugin is looked for, nothing is simulated.
// Built with -DANNEVO_FUZZ=ON (docs/fuzzing.md).
#include <cstddef>
#include <cstdint>
#include <string>

#include "annevo/error.h"
#include "config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sim::GetConfig config;
  config.setResolvePlugins(false);
  try {
    config.parseString(text, "fuzz.xml", "/nonexistent");
  } catch (const annevo::UserError& e) {
    // The expected outcome for a broken file; the message names the file.
    if (e.message().empty()) __builtin_trap();
  }
  return 0;
}
