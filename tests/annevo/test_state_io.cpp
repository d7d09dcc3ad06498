// annevo::StateWriter / StateReader (include/annevo/state_io.h): every value
// reads back exactly, and a truncated or corrupt state is a UserError naming
// the source and the byte, never a crash.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "annevo/error.h"
#include "annevo/rng.h"
#include "annevo/state_io.h"

namespace {

using annevo::StateReader;
using annevo::StateWriter;
using annevo::UserError;

// The message of the UserError `read` throws ("" if it throws none).
std::string errorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

// One of every type, with edge values; read back by readEverything.
StateWriter writeEverything() {
  StateWriter w;
  w.tag("everything");
  w.u64(0);
  w.u64(std::numeric_limits<std::uint64_t>::max());
  w.u64(0x0102030405060708ULL);
  w.i64(std::numeric_limits<std::int64_t>::min());
  w.i64(-1);
  w.i64(std::numeric_limits<std::int64_t>::max());
  w.f64(-0.0);
  w.f64(0.1);
  w.f64(std::numeric_limits<double>::denorm_min());
  w.f64(-std::numeric_limits<double>::infinity());
  w.f64(std::bit_cast<double>(0x7ff8000000000123ULL));  // a NaN with a payload
  w.boolean(true);
  w.boolean(false);
  w.str("");
  w.str(std::string("a\0b,\"c\"\n", 8));
  w.count(3);
  annevo::Rng rng(99);
  rng.normal();  // leaves a spare normal cached
  w.rng(rng);
  w.tag("end");
  return w;
}

void readEverything(StateReader& r) {
  r.tag("everything");
  EXPECT_EQ(r.u64(), 0u);
  EXPECT_EQ(r.u64(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(r.u64(), 0x0102030405060708ULL);
  EXPECT_EQ(r.i64(), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(r.i64(), -1);
  EXPECT_EQ(r.i64(), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(std::bit_cast<std::uint64_t>(r.f64()), std::bit_cast<std::uint64_t>(-0.0));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(r.f64()), std::bit_cast<std::uint64_t>(0.1));
  EXPECT_EQ(r.f64(), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(r.f64(), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(std::bit_cast<std::uint64_t>(r.f64()), 0x7ff8000000000123ULL);
  EXPECT_TRUE(r.boolean());
  EXPECT_FALSE(r.boolean());
  EXPECT_EQ(r.str(), "");
  EXPECT_EQ(r.str(), std::string("a\0b,\"c\"\n", 8));
  EXPECT_EQ(r.count(3), 3u);
  annevo::Rng rng;
  r.rng(rng);
  r.tag("end");
  r.expectEnd();
}

TEST(StateIo, EveryTypeReadsBackExactly) {
  const StateWriter w = writeEverything();
  StateReader r(w.bytes(), "state.bin");
  readEverything(r);
  EXPECT_EQ(r.position(), w.bytes().size());
}

TEST(StateIo, IntegersAreLittleEndianWhateverTheMachine) {
  StateWriter w;
  w.u64(0x0102030405060708ULL);
  w.i64(-2);
  EXPECT_EQ(w.bytes(), std::string("\x08\x07\x06\x05\x04\x03\x02\x01\xfe\xff\xff\xff\xff\xff\xff\xff", 16));
}

TEST(StateIo, InputTruncatedAtEveryByteIsAUserErrorNamingTheSourceAndTheByte) {
  const std::string full = writeEverything().bytes();
  for (std::size_t n = 0; n < full.size(); ++n) {
    const std::string cut = full.substr(0, n);
    const std::string message = errorOf([&] {
      StateReader r(cut, "cut.state");
      readEverything(r);
    });
    ASSERT_EQ(message.rfind("cut.state: corrupt state at byte ", 0), 0u) << "cut at " << n << ": " << message;
    EXPECT_NE(message.find("expected"), std::string::npos) << message;
    EXPECT_NE(message.find("found"), std::string::npos) << message;
  }
}

TEST(StateIo, TrailingBytesAreRefusedByExpectEnd) {
  const std::string bytes = writeEverything().bytes() + "x";
  EXPECT_EQ(errorOf([&] {
              StateReader r(bytes, "long.state");
              readEverything(r);
            }),
            "long.state: corrupt state at byte " + std::to_string(bytes.size() - 1) +
                ": expected the end of the state, found 1 more bytes");
}

TEST(StateIo, AnotherSectionNameIsRefusedWithBothNames) {
  StateWriter w;
  w.tag("neat");
  EXPECT_EQ(errorOf([&] {
              StateReader r(w.bytes(), "run/algorithm.state");
              r.tag("gnarl");
            }),
            "run/algorithm.state: corrupt state at byte 0: expected section 'gnarl', found section 'neat'");
}

TEST(StateIo, ACountAboveItsMaximumIsRefusedBeforeAnyAllocation) {
  StateWriter w;
  w.count(1001);
  w.u64(std::numeric_limits<std::uint64_t>::max());
  StateReader r(w.bytes(), "s");
  EXPECT_EQ(errorOf([&] { r.count(1000); }),
            "s: corrupt state at byte 0: expected a count of at most 1000, found 1001");
  StateReader r2(w.bytes(), "s");
  EXPECT_EQ(r2.count(1001), 1001u);
  EXPECT_EQ(
      errorOf([&] { r2.count(std::numeric_limits<std::size_t>::max() - 1); }).rfind("s: corrupt state at byte 8", 0),
      0u);
}

TEST(StateIo, AHugeTextLengthIsRefusedWithoutAllocatingIt) {
  StateWriter w;
  w.u64(std::numeric_limits<std::uint64_t>::max());
  w.u64(5);
  StateReader r(w.bytes(), "s");
  EXPECT_EQ(errorOf([&] { r.str(); }), "s: corrupt state at byte 8: expected a text of " +
                                           std::to_string(std::numeric_limits<std::uint64_t>::max()) +
                                           " bytes, found only 8 bytes before the end");
  StateReader t(w.bytes(), "s");
  EXPECT_EQ(errorOf([&] {
              t.tag("x");
            }).rfind("s: corrupt state at byte 0: expected section 'x', found a section name of ", 0),
            0u);
}

TEST(StateIo, ABooleanOtherThanZeroOrOneIsCorrupt) {
  const std::string bytes("\x02", 1);
  StateReader r(bytes, "s");
  EXPECT_EQ(errorOf([&] { r.boolean(); }), "s: corrupt state at byte 0: expected a boolean (0 or 1), found 2");
}

TEST(StateIo, AnAllZeroGeneratorStateIsRefused) {
  StateWriter w;
  for (int i = 0; i < 4; ++i) w.u64(0);
  w.f64(0.0);
  w.boolean(false);
  annevo::Rng rng;
  StateReader r(w.bytes(), "s");
  EXPECT_NE(errorOf([&] { r.rng(rng); }).find("expected a random generator state"), std::string::npos);
}

TEST(StateIo, ARestoredGeneratorContinuesTheSameStreamIncludingTheSpareNormal) {
  for (int draws = 0; draws < 4; ++draws) {  // even and odd numbers of normals drawn before saving
    annevo::Rng original(2026);
    for (int i = 0; i < draws; ++i) original.normal();
    original();
    for (int i = 0; i < draws; ++i) original.normal();
    StateWriter w;
    w.rng(original);
    annevo::Rng restored(1);  // another seed, and a spare of its own cached
    restored.normal();
    StateReader r(w.bytes(), "s");
    r.rng(restored);
    r.expectEnd();
    for (int i = 0; i < 50; ++i) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(restored.normal()), std::bit_cast<std::uint64_t>(original.normal()))
          << "draws " << draws << ", normal " << i;
      ASSERT_EQ(restored(), original());
      ASSERT_EQ(restored.uniform(), original.uniform());
    }
  }
}

TEST(StateIo, StateAndSetStateKeepTheCachedNormal) {
  annevo::Rng a(5);
  a.normal();
  const annevo::Rng::State s = a.state();
  EXPECT_TRUE(s.hasSpare);
  annevo::Rng b;
  b.setState(s);
  EXPECT_EQ(b.normal(), a.normal());
  EXPECT_FALSE(b.state().hasSpare);
}

}  // namespace
