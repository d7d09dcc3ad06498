// ann::NNOutput / ann::NNInput — networks as Graphviz files (thesis 5.3.1).
//
// The saved form of an RTNN is a Graphviz digraph (schema: docs/dot-format.md):
//   graph    annevo_format=1, incount, outcount
//   node     name = neuron id; type (input|output|hidden), activation, theta,
//            order (hidden neurons: position among the hidden neurons),
//            optional name (inputs, outputs: the sensor or actuator, "ir3")
//   edge     w (the link weight), order (the link's position in RTNN::links());
//            invisible edges with annevo_layout=order chain the inputs and the
//            outputs so that every picture draws them in id order (not links)
// Numbers are written as the shortest decimal that reads back bit-identical
// (std::to_chars), so save -> load -> save gives identical bytes and a loaded
// net computes identical outputs. Labels carry the same numbers rounded for
// display; readers ignore them.
//
// NNOutput builds the Graphviz graph (one subgraph per neuron type, so inputs
// and outputs are drawn together, thesis 5.3.1 generateGraph()), writes it as
// text or lays it out with dot and renders PNG/SVG through the gvc API.
// NNInput parses with cgraph and rebuilds the exact network; every broken or
// hostile file raises annevo::UserError naming the file, the line when
// Graphviz reports one, and what is wrong.
//
// Graphviz (cgraph, gvc) keeps global state and is not thread-safe: every call
// here holds one process-wide lock, so these functions may be called from any
// thread. A graph returned by generateGraph() belongs to the caller; Graphviz
// calls the caller makes on it directly are not guarded.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "annevo/files.h"
#include "ann/rtnn.h"

struct Agraph_s;  // Graphviz cgraph graph (Agraph_t)

namespace ann {

// Version written to and required in the graph attribute annevo_format.
inline constexpr int kDotFormatVersion = 1;

// Closes a cgraph graph (agclose) under the Graphviz lock.
struct GraphDeleter {
  void operator()(Agraph_s* graph) const;
};
using GraphPtr = std::unique_ptr<Agraph_s, GraphDeleter>;

// What the input and the output neurons stand for, in neuron order: the
// sensor value or actuator each one is wired to ("ir3", "food.left",
// "wheel.right"; docs/dot-format.md "Names"). Each vector is empty (no names)
// or holds one entry per input / output; an entry may be "" (unnamed).
struct NeuronNames {
  std::vector<std::string> inputs, outputs;
  bool empty() const { return inputs.empty() && outputs.empty(); }
  bool operator==(const NeuronNames&) const = default;
};

// Why `name` cannot be a neuron name (empty, longer than 64 bytes, a control
// character, '"' or '\\'), or nullopt when it can.
std::optional<std::string> neuronNameProblem(std::string_view name);

class NNOutput {
 public:
  // Thesis generateGraph(): the network as a Graphviz digraph carrying every
  // attribute of the file format plus display attributes, with subgraphs
  // clusters cluster_inputs and cluster_outputs (rank=same) and a plain
  // subgraph "hidden".
  // `names` (sizes 0 or the net's counts, each passing neuronNameProblem;
  // std::invalid_argument otherwise) label the inputs and outputs.
  static GraphPtr generateGraph(const RTNN& net, const NeuronNames& names = {});

  // The canonical .dot text of `net` (what outputToFile(net, p, "dot") writes).
  // Deterministic: equal networks (and names) give equal bytes.
  static std::string toDot(const RTNN& net, const NeuronNames& names = {});

  // Thesis outputToBuffer(): `format` is "dot", "png" or "svg". PNG and SVG are
  // laid out with dot; "dot" is the canonical text, or with layout=true
  // Graphviz's own dot output with positions (which NNInput also reads).
  // Unknown format: annevo::UserError.
  static std::string outputToBuffer(const RTNN& net, std::string_view format = "dot", bool layout = false,
                                    const NeuronNames& names = {});

  // Thesis outputToFile(): outputToBuffer() written atomically to `path`
  // (temporary file beside it, then rename). Errors: annevo::UserError naming
  // the file.
  static void outputToFile(const RTNN& net, const std::string& path, std::string_view format = "dot",
                           bool layout = false, const NeuronNames& names = {});

  // "dot", "png" or "svg" from a path's extension (case-insensitive), or
  // nullopt for any other extension.
  static std::optional<std::string> formatFromExtension(const std::string& path);
};

class NNInput {
 public:
  // Thesis readFromFile(): the network saved in the .dot file `path`; the
  // names of its inputs and outputs go to `names` when given (empty vectors
  // for a file without names).
  static RTNN readFromFile(const std::string& path, NeuronNames* names = nullptr);
  // The same from text in memory; `name` stands for the file in messages.
  static RTNN readFromString(std::string_view text, const std::string& name = "<string>", NeuronNames* names = nullptr);
};

// Shortest decimal text of a finite or non-finite double that reads back
// bit-identical ("0.1", "-0", "5e-324").
std::string formatExact(double value);
// A finite double from decimal or C99 hex-float text ("0.1", "-1e-300",
// "+2", "0x1.8p-1"), the whole text and nothing else; nullopt otherwise
// (also for NaN, infinities and values out of the range of a double).
std::optional<double> parseFinite(std::string_view text);

// The network library's outputs are written by the one atomic writer
// (annevo/files.h, docs/files.md): temporary file, fsync, rename, and only
// over a regular file or nothing.
using annevo::writeFileAtomically;
using annevo::writeFilesAtomically;

}  // namespace ann
