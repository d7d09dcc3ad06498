// A shared library that is no plugin (no CreatePluginEntryPoint) but runs code
// when loaded: its constructor writes the file named by ANNEVO_TEST_MARKER.
// The trust tests check that swarmsim refuses it without running it.
#include <cstdio>
#include <cstdlib>

namespace {

__attribute__((constructor)) void writeMarker() {
  const char* file = std::getenv("ANNEVO_TEST_MARKER");
  if (!file) return;
  if (std::FILE* f = std::fopen(file, "w")) {
    std::fputs("constructor ran\n", f);
    std::fclose(f);
  }
}

}  // namespace

extern "C" int annevoTestMarkerLibrary() { return 7; }
