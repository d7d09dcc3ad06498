// The binary form of saved state (annevo/state_io.h).
#include "annevo/state_io.h"

#include <bit>

#include "annevo/error.h"

namespace annevo {

namespace {

// Longest section name a reader accepts before it reads the name's bytes.
constexpr std::size_t kMaxTagLength = 256;

std::string quoted(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f || c == '\'' || c == '\\') {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace

// --- writing -----------------------------------------------------------------

void StateWriter::u64(std::uint64_t value) {
  for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

void StateWriter::i64(std::int64_t value) { u64(static_cast<std::uint64_t>(value)); }

void StateWriter::f64(double value) { u64(std::bit_cast<std::uint64_t>(value)); }

void StateWriter::boolean(bool value) { bytes_.push_back(value ? 1 : 0); }

void StateWriter::str(std::string_view text) {
  u64(text.size());
  bytes_.append(text);
}

void StateWriter::tag(std::string_view section) { str(section); }

void StateWriter::rng(const Rng& rng) {
  const Rng::State s = rng.state();
  for (const std::uint64_t w : s.words) u64(w);
  f64(s.spare);
  boolean(s.hasSpare);
}

// --- reading -----------------------------------------------------------------

StateReader::StateReader(std::string_view bytes, std::string source) : bytes_(bytes), source_(std::move(source)) {}

void StateReader::failAt(std::size_t at, std::string_view expected, std::string_view found) const {
  throw UserError("corrupt state at byte " + std::to_string(at) + ": expected " + std::string(expected) + ", found " +
                      std::string(found),
                  source_);
}

void StateReader::fail(std::string_view expected, std::string_view found) const { failAt(pos_, expected, found); }

std::string_view StateReader::take(std::size_t n, std::string_view what) {
  const std::size_t left = bytes_.size() - pos_;
  if (n > left)
    fail(std::string(what) + " (" + std::to_string(n) + " bytes)",
         left == 0 ? std::string("the end of the data") : "only " + std::to_string(left) + " bytes before the end");
  const std::string_view out = bytes_.substr(pos_, n);
  pos_ += n;
  return out;
}

std::uint64_t StateReader::word(std::string_view what) {
  const std::string_view b = take(8, what);
  std::uint64_t value = 0;
  for (int i = 0; i < 8; ++i) value |= static_cast<std::uint64_t>(static_cast<unsigned char>(b[i])) << (8 * i);
  return value;
}

std::uint64_t StateReader::u64() { return word("an unsigned integer"); }

std::int64_t StateReader::i64() { return static_cast<std::int64_t>(word("an integer")); }

double StateReader::f64() { return std::bit_cast<double>(word("a number")); }

bool StateReader::boolean() {
  const std::size_t at = pos_;
  const auto byte = static_cast<unsigned char>(take(1, "a boolean")[0]);
  if (byte > 1) failAt(at, "a boolean (0 or 1)", std::to_string(byte));
  return byte == 1;
}

std::string StateReader::str() {
  const std::uint64_t n = word("the length of a text");
  const std::size_t left = bytes_.size() - pos_;
  if (n > left)  // refused before anything is allocated
    fail("a text of " + std::to_string(n) + " bytes", "only " + std::to_string(left) + " bytes before the end");
  return std::string(take(static_cast<std::size_t>(n), "a text"));
}

void StateReader::tag(std::string_view expected) {
  const std::size_t at = pos_;
  const std::string what = "section " + quoted(expected);
  const std::uint64_t n = word(what);
  if (n > kMaxTagLength) failAt(at, what, "a section name of " + std::to_string(n) + " bytes");
  const std::string_view name = take(static_cast<std::size_t>(n), what);
  if (name != expected) failAt(at, what, "section " + quoted(name));
}

std::size_t StateReader::count(std::size_t max) {
  const std::size_t at = pos_;
  const std::uint64_t n = word("a count");
  if (n > max) failAt(at, "a count of at most " + std::to_string(max), std::to_string(n));
  return static_cast<std::size_t>(n);
}

void StateReader::rng(Rng& rng) {
  const std::size_t at = pos_;
  Rng::State s;
  for (std::uint64_t& w : s.words) w = word("a random generator word");
  if ((s.words[0] | s.words[1] | s.words[2] | s.words[3]) == 0)
    failAt(at, "a random generator state", "four zero words (no xoshiro256** state)");
  s.spare = f64();
  s.hasSpare = boolean();
  rng.setState(s);
}

void StateReader::expectEnd() const {
  if (pos_ != bytes_.size()) fail("the end of the state", std::to_string(bytes_.size() - pos_) + " more bytes");
}

}  // namespace annevo
