// annevo::Rng — the one random-number generator type of the project.
//
// STYLE.md 3: no global randomness. Every random draw in annevo comes from an
// Rng owned by a run (or a world), passed explicitly. Streams for sub-tasks are
// derived from (seed, stream ids...) so results never depend on the number of
// threads.
//
// The engine is xoshiro256** (Blackman & Vigna 2018) seeded through SplitMix64.
// The distributions are written here rather than taken from <random>, whose
// distributions are implementation-defined: the same seed gives the same
// numbers with any standard library.
#pragma once

#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>

namespace annevo {

// SplitMix64 step: used for seeding and for deriving stream seeds.
constexpr std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Derives a seed from a base seed and a list of stream ids, e.g.
// deriveSeed(runSeed, {generation, individual, trial}).
constexpr std::uint64_t deriveSeed(std::uint64_t seed, std::initializer_list<std::uint64_t> ids) {
  std::uint64_t x = seed;
  std::uint64_t h = splitmix64(x);
  for (std::uint64_t id : ids) {
    x = h ^ (id + 0x632be59bd9b4e019ULL);
    h = splitmix64(x);
  }
  return h;
}

class Rng {
 public:
  using result_type = std::uint64_t;

  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& w : s_) w = splitmix64(x);
    hasSpare_ = false;  // a normal cached from the old stream belongs to it
  }

  // The complete generator state: the xoshiro256** words and the normal that
  // normal() cached from its last pair (a checkpoint keeps both, so a restored
  // generator continues the very same stream of bits and of normals).
  struct State {
    std::array<std::uint64_t, 4> words{};  // xoshiro256** state; never all zero
    double spare = 0.0;                    // the cached second normal of a pair
    bool hasSpare = false;                 // whether the next normal() returns `spare`
  };

  State state() const { return State{{s_[0], s_[1], s_[2], s_[3]}, spare_, hasSpare_}; }

  // Restores a state returned by state(). All-zero words are no xoshiro state
  // (the generator would return zeros forever): callers reading a state from a
  // file check that first (annevo::StateReader::rng does).
  void setState(const State& state) {
    assert(state.words[0] | state.words[1] | state.words[2] | state.words[3]);
    for (int i = 0; i < 4; ++i) s_[i] = state.words[i];
    spare_ = state.spare;
    hasSpare_ = state.hasSpare;
  }

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  // Raw 64 random bits (xoshiro256**).
  result_type operator()() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // U[0, 1): 53 random bits.
  double uniform() { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }

  // U[lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Integer uniformly in [lo, hi] (both inclusive), unbiased (Lemire's method).
  std::int64_t uniformInt(std::int64_t lo, std::int64_t hi) {
    assert(lo <= hi);
    const std::uint64_t range = static_cast<std::uint64_t>(hi - lo) + 1;
    if (range == 0) return static_cast<std::int64_t>((*this)());  // full 64-bit range
    return lo + static_cast<std::int64_t>(below(range));
  }

  // Index uniformly in [0, n), n > 0.
  std::size_t index(std::size_t n) {
    assert(n > 0);
    return static_cast<std::size_t>(below(n));
  }

  // True with probability p.
  bool bernoulli(double p) { return uniform() < p; }

  // Gaussian with mean mu and standard deviation sigma (Marsaglia polar method;
  // the spare value is cached, so the sequence depends only on the seed).
  double normal(double mu = 0.0, double sigma = 1.0) {
    if (hasSpare_) {
      hasSpare_ = false;
      return mu + sigma * spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    hasSpare_ = true;
    return mu + sigma * u * m;
  }

  // Cauchy(0, scale), used by some mutation operators.
  double cauchy(double scale = 1.0) {
    double u;
    do { u = uniform(); } while (u == 0.0 || u == 0.5);
    return scale * std::tan(M_PI * (u - 0.5));
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  // Unbiased integer in [0, range), range > 0.
  std::uint64_t below(std::uint64_t range) {
    __uint128_t m = static_cast<__uint128_t>((*this)()) * range;
    auto low = static_cast<std::uint64_t>(m);
    if (low < range) {
      const std::uint64_t threshold = (0 - range) % range;
      while (low < threshold) {
        m = static_cast<__uint128_t>((*this)()) * range;
        low = static_cast<std::uint64_t>(m);
      }
    }
    return static_cast<std::uint64_t>(m >> 64);
  }

  std::uint64_t s_[4]{};
  double spare_ = 0.0;
  bool hasSpare_ = false;
};

}  // namespace annevo
