// libFuzzer target for NNInput::readFromString (docs/dot-format.md): any bytes
// must either load or raise annevo::UserError — no crash, leak, hang or other
// exception. A file that loads must save and load back to the same network.
// Built with -DANNEVO_FUZZ=ON; run by scripts/fuzz.sh (docs/fuzzing.md).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "ann/nn_io.h"
#include "annevo/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const ann::RTNN net = ann::NNInput::readFromString(text, "fuzz.dot");
    const std::string saved = ann::NNOutput::toDot(net);
    const ann::RTNN back = ann::NNInput::readFromString(saved, "fuzz-resaved.dot");
    if (!back.sameNetwork(net) || ann::NNOutput::toDot(back) != saved || !net.checkInvariants().empty())
      __builtin_trap();
  } catch (const annevo::UserError&) {
    // The expected outcome for a broken file.
  }
  return 0;
}
