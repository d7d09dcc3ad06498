// Progress output (progress.h).
#include "progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <map>

namespace annevo::cli {

CLI::Option* addProgressFlag(CLI::App& app, ProgressMode& mode) {
  const std::map<std::string, ProgressMode> modes = {
      {"auto", ProgressMode::Auto}, {"always", ProgressMode::Always}, {"never", ProgressMode::Never}};
  return app
      .add_option("--progress", mode,
                  "Progress on stderr: auto (a live line when stderr is a terminal), always (also a line every 5 s "
                  "into a file or pipe), never")
      ->transform(CLI::CheckedTransformer(modes, CLI::ignore_case))
      ->type_name("auto|always|never");
}

std::string durationText(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long s = std::llround(seconds);
  char text[32];
  if (s < 60)
    std::snprintf(text, sizeof text, "%llds", s);
  else if (s < 3600)
    std::snprintf(text, sizeof text, "%lldm%02llds", s / 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%lldh%02lldm", s / 3600, (s / 60) % 60);
  return text;
}

Progress::Progress(ProgressMode mode, std::string prefix) : prefix_(std::move(prefix)) {
  terminal_ = isatty(STDERR_FILENO) != 0;
  enabled_ = mode == ProgressMode::Always || (mode == ProgressMode::Auto && terminal_);
}

bool Progress::due() const {
  if (!enabled_) return false;
  const auto wait = terminal_ ? std::chrono::milliseconds(200) : std::chrono::milliseconds(5000);
  return std::chrono::steady_clock::now() - last_ >= wait;
}

void Progress::show(const std::string& text, bool force) {
  if (!enabled_ || (!force && !due())) return;
  last_ = std::chrono::steady_clock::now();
  if (terminal_) {
    std::fprintf(stderr, "\r\033[K%s%s", prefix_.c_str(), text.c_str());
    shown_ = true;
  } else {
    std::fprintf(stderr, "%s%s\n", prefix_.c_str(), text.c_str());
  }
  std::fflush(stderr);
}

void Progress::clear() {
  if (!shown_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace annevo::cli
