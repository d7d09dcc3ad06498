// The Graphviz lock and message capture, the exact number format of .dot
// files, and the checks shared by reading and writing (nn_io.h).
#include "dot_common.h"

#include <graphviz/cgraph.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>

#include "ann/nn_io.h"

namespace ann {

namespace dot {

std::recursive_mutex& graphvizMutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

namespace {

// Messages cgraph/gvc reported since the capture began (guarded by the lock).
std::string* capturedMessages = nullptr;

int captureMessage(char* message) {
  if (capturedMessages != nullptr && message != nullptr) capturedMessages->append(message);
  return 0;
}

}  // namespace

MessageCapture::MessageCapture() {
  capturedMessages = &messages;
  previousFunction_ = agseterrf(captureMessage);
  previousLevel_ = agseterr(AGWARN);
  agreseterrors();
}

MessageCapture::~MessageCapture() {
  agreseterrors();
  agseterr(previousLevel_);
  agseterrf(previousFunction_);
  capturedMessages = nullptr;
}

std::string printable(std::string_view text, std::size_t limit) {
  std::string out;
  for (unsigned char c : text) {
    if (out.size() >= limit) {
      out += "...";
      break;
    }
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

}  // namespace dot

// --- numbers ---------------------------------------------------------------------

std::string formatExact(double value) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  if (ec != std::errc()) throw std::logic_error("to_chars failed");
  return std::string(buf, ptr);
}

std::optional<double> parseFinite(std::string_view text) {
  std::string_view rest = text;
  bool negative = false;
  if (!rest.empty() && (rest.front() == '+' || rest.front() == '-')) {
    negative = rest.front() == '-';
    rest.remove_prefix(1);
  }
  if (rest.empty() || rest.front() == '+' || rest.front() == '-') return std::nullopt;
  std::chars_format format = std::chars_format::general;
  if (rest.size() > 2 && rest[0] == '0' && (rest[1] == 'x' || rest[1] == 'X')) {
    format = std::chars_format::hex;
    rest.remove_prefix(2);
  }
  double value = 0.0;
  auto [ptr, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), value, format);
  if (ec != std::errc() || ptr != rest.data() + rest.size() || !std::isfinite(value)) return std::nullopt;
  return negative ? -value : value;
}

void GraphDeleter::operator()(Agraph_s* graph) const {
  if (graph == nullptr) return;
  std::lock_guard<std::recursive_mutex> lock(dot::graphvizMutex());
  agclose(graph);
}

std::optional<std::string> neuronNameProblem(std::string_view name) {
  if (name.empty()) return "is empty";
  if (name.size() > 64) return "is longer than 64 bytes";
  for (unsigned char c : name) {
    if (c < 0x20 || c == 0x7f) return "holds a control character";
    if (c == '"' || c == '\\') return "holds a '\"' or '\\' (not allowed in names)";
  }
  return std::nullopt;
}
}  // namespace ann
