// Pieces of saved algorithm state shared by the algorithms of src/evo
// (algorithm.h saveState/loadState).
//
// Every vector is written as a count, then its items; readers take the count
// as at most what the remaining bytes can hold and never reserve ahead, so a
// corrupt count fails on the first missing byte instead of allocating.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ann/rtnn.h"
#include "ann/rtnn_state.h"
#include "annevo/state_io.h"
#include "evo/algorithm.h"

namespace evo::state {

// A count of items of at least `minBytes` bytes each.
inline std::size_t countOf(annevo::StateReader& in, std::size_t minBytes) {
  return in.count(in.remaining() / (minBytes == 0 ? 1 : minBytes));
}

// An int (a neuron or species id, a count in a config's range) within [lo, hi].
inline int readInt(annevo::StateReader& in, const std::string& what, std::int64_t lo = 0,
                   std::int64_t hi = std::numeric_limits<int>::max()) {
  const std::size_t at = in.position();
  const std::int64_t v = in.i64();
  if (v < lo || v > hi)
    in.failAt(at, what + " from " + std::to_string(lo) + " to " + std::to_string(hi), std::to_string(v));
  return static_cast<int>(v);
}

inline void writeF64s(annevo::StateWriter& out, std::span<const double> values) {
  out.count(values.size());
  for (const double v : values) out.f64(v);
}
inline std::vector<double> readF64s(annevo::StateReader& in) {
  std::vector<double> values(countOf(in, 8));
  for (double& v : values) v = in.f64();
  return values;
}
// A vector of exactly `n` values.
inline std::vector<double> readF64s(annevo::StateReader& in, std::size_t n, const std::string& what) {
  const std::size_t at = in.position();
  std::vector<double> values = readF64s(in);
  if (values.size() != n) in.failAt(at, std::to_string(n) + " values of " + what, std::to_string(values.size()));
  return values;
}

inline void writeOptional(annevo::StateWriter& out, const std::optional<double>& value) {
  out.boolean(value.has_value());
  if (value) out.f64(*value);
}
inline std::optional<double> readOptional(annevo::StateReader& in) {
  if (!in.boolean()) return std::nullopt;
  return in.f64();
}

// A size_t that must lie below `limit` (an index into something of that size).
inline std::size_t readIndex(annevo::StateReader& in, std::size_t limit, const std::string& what) {
  const std::size_t at = in.position();
  const std::uint64_t v = in.u64();
  if (v >= limit) in.failAt(at, what + " below " + std::to_string(limit), std::to_string(v));
  return static_cast<std::size_t>(v);
}
inline void writeIndices(annevo::StateWriter& out, std::span<const std::size_t> indices) {
  out.count(indices.size());
  for (const std::size_t i : indices) out.u64(i);
}
inline std::vector<std::size_t> readIndices(annevo::StateReader& in, std::size_t limit, const std::string& what) {
  std::vector<std::size_t> out(countOf(in, 8));
  for (std::size_t& i : out) i = readIndex(in, limit, what);
  return out;
}

// A network with the inputs and outputs of `problem`.
inline ann::RTNN readNet(annevo::StateReader& in, const Problem& problem) {
  const std::size_t at = in.position();
  ann::RTNN net = ann::readRtnn(in);
  if (net.incount() != problem.inputs || net.outcount() != problem.outputs)
    in.failAt(at,
              "a network of " + std::to_string(problem.inputs) + " inputs and " + std::to_string(problem.outputs) +
                  " outputs",
              std::to_string(net.incount()) + " inputs and " + std::to_string(net.outcount()) + " outputs");
  return net;
}
inline void writeNets(annevo::StateWriter& out, const std::vector<ann::RTNN>& nets) {
  out.count(nets.size());
  for (const ann::RTNN& net : nets) ann::writeRtnn(out, net);
}
inline std::vector<ann::RTNN> readNets(annevo::StateReader& in, const Problem& problem) {
  const std::size_t n = countOf(in, 16);
  std::vector<ann::RTNN> nets;
  for (std::size_t k = 0; k < n; ++k) nets.push_back(readNet(in, problem));
  return nets;
}

}  // namespace evo::state
