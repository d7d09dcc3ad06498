// annevo::StateWriter / StateReader — the binary form of saved state
// (checkpoints: an algorithm's population and random generator, a robot's
// controller, the simulator's world).
//
// 1. A state is a sequence of values, each written in a fixed width, little
//    endian, whatever the machine:
//      u64, i64   8 bytes (i64 as its two's complement bits)
//      f64        8 bytes, the IEEE-754 bits: a double reads back bit-exact
//                 (-0.0, NaN payloads and infinities included)
//      boolean    1 byte, 0 or 1 (anything else is corrupt)
//      str        a u64 length, then the bytes
//      tag        a str naming the section that follows ("gnarl", "robot");
//                 the reader names the section it expects and refuses another
//      count      a u64 length prefix, refused above the reader's maximum
//      rng        the four xoshiro256** words, the cached spare normal (f64)
//                 and whether it is cached (boolean)
// 2. Nothing in the bytes says which type comes next: writer and reader walk
//    the same sequence, and tags make a reader that went astray fail early.
// 3. Every read is bounds-checked. Truncated or corrupt input is a UserError
//    "SOURCE: corrupt state at byte N: expected WHAT, found WHAT" — never a
//    crash, and never an allocation larger than the input or than count()'s
//    maximum.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "annevo/rng.h"

namespace annevo {

class StateWriter {
 public:
  void u64(std::uint64_t value);
  void i64(std::int64_t value);
  void f64(double value);
  void boolean(bool value);
  void str(std::string_view text);
  void tag(std::string_view section);
  // A length prefix read back by StateReader::count().
  void count(std::size_t n) { u64(n); }
  void rng(const Rng& rng);

  // Everything written so far.
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class StateReader {
 public:
  // Reads `bytes` (which must outlive the reader); `source` names them in
  // error messages (a file name).
  StateReader(std::string_view bytes, std::string source);

  std::uint64_t u64();
  std::int64_t i64();
  double f64();
  bool boolean();
  std::string str();
  // Reads a tag and throws unless it is `expected`.
  void tag(std::string_view expected);
  // A length prefix; throws when it exceeds `max`.
  std::size_t count(std::size_t max);
  // Reads a generator state into `rng` (all-zero words are refused).
  void rng(Rng& rng);
  // Throws unless every byte was read.
  void expectEnd() const;

  // Byte offset of the next read.
  std::size_t position() const { return pos_; }
  // Bytes not read yet.
  std::size_t remaining() const { return bytes_.size() - pos_; }
  const std::string& source() const { return source_; }
  // Throws the UserError "SOURCE: corrupt state at byte AT: expected
  // EXPECTED, found FOUND" (AT defaults to the current position). For checks
  // a caller makes on values it read (a neuron type out of range, a link to a
  // missing neuron, a state of another algorithm).
  [[noreturn]] void fail(std::string_view expected, std::string_view found) const;
  [[noreturn]] void failAt(std::size_t at, std::string_view expected, std::string_view found) const;

 private:
  // The next `n` bytes, consumed; throws naming `what` when fewer are left.
  std::string_view take(std::size_t n, std::string_view what);
  // The next 8 bytes as a little-endian word.
  std::uint64_t word(std::string_view what);

  std::string_view bytes_;
  std::string source_;
  std::size_t pos_ = 0;
};

}  // namespace annevo
