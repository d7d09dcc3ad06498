// ann::RTNN — the recurrent time neural network of thesis section 5.3.1.
//
// Two forms (DESIGN.md "Editable graph vs. compiled form", STYLE.md 1):
//  1. RTNN, the editable graph the evolutionary algorithms mutate: neurons
//     (inputs first, then outputs, then hidden) and links, each neuron with its
//     own threshold and activation function.
//  2. CompiledNet, an immutable flat-array model built by compile(net)
//     (incoming links of each neuron as contiguous source/weight slices), and
//     NetState, the double-buffered neuron states. step(model, state, in, out)
//     allocates nothing; many NetStates share one CompiledNet across threads
//     (a robot's driver, the pole task's 625 generalization starts, a batch).
//  RTNN::timestep() steps the network's own state for the thesis's API: it
//  keeps a compiled copy for that, rebuilt after topology/activation edits and
//  patched in place (O(1)) after weight/threshold edits. compile() is a pure
//  function of the graph; nothing is cached behind a const method.
//
// Semantics (thesis 5.3.1, docs/rtnn.md): one timestep is synchronous. Every
// neuron computes its new state from the *previous* states of its sources
// (updateState), then all new states are flushed at once (flushState):
//     input neuron i:  s'_i = x_i                      (the input vector)
//     other neuron j:  s'_j = phi_j( sum_{k->j} w_kj s_k - theta_j )
// so an input needs three timesteps to cross a 3-layer MLP.
//
// Ids across boundaries, indices inside (STYLE.md 8): every neuron has a stable
// integer id (inputs 0..in-1 and outputs in..in+out-1 at construction; hidden
// neurons get fresh ids, or an id the caller chooses). Links name neurons by id.
// Neuron indices (positions in neurons()) shift when hidden neurons are removed.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace ann {

enum class NeuronType : std::uint8_t { Input, Output, Hidden };

enum class Activation : std::uint8_t { Binary, Linear, Sigmoid, Tanh };

// Thesis 5.3.1 "ActivationFunctions": static functions, one per kind (figure
// 2.6). Defined inline so that step() inlines them into its loops; step() and
// referenceTimestep() call the very same functions.
struct ActivationFunctions {
  static double binary(double x) { return x > 0.0 ? 1.0 : 0.0; }
  static double linear(double x) { return x; }
  static double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }  // logistic, k = 1
  static double tanhyp(double x) { return std::tanh(x); }
  static double apply(Activation a, double x);
};

// Canonical names: "binary", "linear", "sigmoid", "tanh" (also accepted:
// "tanhyp", "logistic"). parseActivation returns nullopt for anything else.
std::string_view toString(Activation a);
std::optional<Activation> parseActivation(std::string_view name);
std::string_view toString(NeuronType t);  // "input", "output", "hidden"
std::optional<NeuronType> parseNeuronType(std::string_view name);

struct Neuron {
  int id = 0;
  NeuronType type = NeuronType::Hidden;
  Activation activation = Activation::Linear;
  double theta = 0.0;  // threshold: y = phi(net - theta); unused by inputs
  // The neuron's state lives in the network's dense state array (see
  // RTNN::state()), so that stepping never chases pointers.
};

struct Link {
  int from = 0;  // source neuron id
  int to = 0;    // target neuron id (may equal from: self-loop)
  double weight = 0.0;
};

// A maximal range [begin, end) of consecutive non-input neurons that share one
// activation function. step() dispatches on the activation once per run, not
// once per neuron; an evolved net (outputs with one activation, hidden neurons
// with another) has one or two runs.
struct ActivationRun {
  std::uint32_t begin = 0;  // first neuron index of the run
  std::uint32_t end = 0;    // one past the last neuron index
  Activation activation = Activation::Linear;
};

// Flat-array model of an RTNN. Neuron index order equals RTNN::neurons().
struct CompiledNet {
  // Built by compile(const RTNN&); never changed afterwards (share it as
  // std::shared_ptr<const CompiledNet>).
  std::size_t inputs = 0;              // neurons [0, inputs) are inputs
  std::size_t outputs = 0;             // neurons [inputs, inputs+outputs) are outputs
  std::size_t neurons = 0;             // total neuron count
  std::vector<std::uint32_t> offsets;  // [neurons+1] incoming-link slice of neuron j: [offsets[j], offsets[j+1])
  std::vector<std::uint32_t> sources;  // [links] source neuron index of each incoming link
  std::vector<double> weights;         // [links] weight of each incoming link
  std::vector<double> theta;           // [neurons] thresholds
  std::vector<Activation> activation;  // [neurons] activation per neuron
  std::vector<ActivationRun> runs;     // [runs] neurons [inputs, neurons) split by activation, in index order

  std::size_t links() const { return sources.size(); }
};

// Double-buffered neuron states for one CompiledNet.
struct NetState {
  std::vector<double> current;  // [neurons] states after the last flush
  std::vector<double> next;     // [neurons] scratch for updateState

  NetState() = default;
  explicit NetState(const CompiledNet& net) { reset(net); }
  void reset(const CompiledNet& net) {
    current.assign(net.neurons, 0.0);
    next.assign(net.neurons, 0.0);
  }
};

// One synchronous timestep. `input` has net.inputs values, `output` receives
// net.outputs values (either may be empty: no input keeps the input states;
// the thesis's "input is NULL"). Allocates nothing. A state or buffer whose
// size does not fit the network is a programmer error: step() prints it and
// aborts (an assertion kept in every build).
void step(const CompiledNet& net, NetState& state, std::span<const double> input, std::span<double> output);

// When an input reaches the neurons it feeds (docs/rtnn.md, section 2).
//   Latched:   step() makes the input the input neurons' *new* state, like
//              every other neuron's, so neurons fed by an input see it one
//              timestep later (thesis 5.3.1: a 3-layer MLP needs three
//              timesteps). RTNN::timestep() always works this way.
//   Immediate: the input is written into the input neurons' *current* states
//              before the update, so neurons fed by an input answer it in the
//              same timestep (the order of the thesis's timestep() description,
//              "sets the state of input neurons ... and calls updateState()",
//              and how GNARL, EANT and NEAT feed a controller). One timestep
//              fewer of delay on every path from an input.
enum class InputTiming { Latched, Immediate };
std::optional<InputTiming> parseInputTiming(std::string_view name);  // "latched" | "immediate"
const char* toString(InputTiming timing);

// step() with a chosen input timing; step(net, state, input, output) is
// InputTiming::Latched. Immediate with an empty input is the same as Latched.
void step(const CompiledNet& net, NetState& state, std::span<const double> input, std::span<double> output,
          InputTiming timing);

// The same step over K independent states of one network: input is K rows of
// net.inputs values, output K rows of net.outputs values (row-major).
void stepBatch(const CompiledNet& net, std::span<NetState> states, std::span<const double> input,
               std::span<double> output);

class RTNN {
 public:
  // A network with `inputs` input and `outputs` output neurons and no links.
  // Input ids are 0..inputs-1, output ids inputs..inputs+outputs-1.
  explicit RTNN(std::size_t inputs = 0, std::size_t outputs = 0, Activation outputActivation = Activation::Linear);

  RTNN(const RTNN& other);
  RTNN& operator=(const RTNN& other);
  RTNN(RTNN&&) noexcept = default;
  RTNN& operator=(RTNN&&) noexcept = default;

  // Thesis attributes.
  std::size_t incount() const { return incount_; }
  std::size_t outcount() const { return outcount_; }
  std::size_t hiddencount() const { return neurons_.size() - incount_ - outcount_; }
  std::size_t neuroncount() const { return neurons_.size(); }
  std::size_t linkcount() const { return links_.size(); }

  // All neurons: inputs, then outputs, then hidden (in insertion order).
  const std::vector<Neuron>& neurons() const { return neurons_; }
  // All links, in insertion order.
  const std::vector<Link>& links() const { return links_; }

  bool hasNeuron(int id) const { return idToIndex_.count(id) != 0; }
  // Index of neuron `id` in neurons(); throws std::out_of_range if absent.
  std::size_t indexOf(int id) const;
  const Neuron& neuron(int id) const { return neurons_[indexOf(id)]; }
  // The id the next addHiddenNeuron() without an explicit id will receive.
  int nextId() const { return nextId_; }
  // Sets that id (restoring a saved network); throws std::invalid_argument
  // unless `id` is above every neuron id.
  void setNextId(int id);

  // --- editing (every edit invalidates the compiled form) -------------------
  // Adds a hidden neuron; returns its id. With `id` given, that id is used
  // (throws std::invalid_argument if it is taken or negative).
  int addHiddenNeuron(Activation activation, double theta = 0.0, std::optional<int> id = {});
  // Removes hidden neuron `id` and every link into or out of it; returns the
  // number of links removed. Throws std::invalid_argument for input/output ids.
  std::size_t removeHiddenNeuron(int id);

  // Adds link from -> to. Throws std::invalid_argument if a neuron is missing,
  // `to` is an input (R1), `from` is an output (R2), or the link exists (R3).
  void addLink(int from, int to, double weight);
  // True if addLink(from, to, .) would succeed.
  bool canLink(int from, int to) const;
  bool hasLink(int from, int to) const;
  // Removes link from -> to; returns false if there was none.
  bool removeLink(int from, int to);
  // Weight of link from -> to; throws std::out_of_range if absent.
  double weight(int from, int to) const;
  void setWeight(int from, int to, double weight);
  // Link by position in links() (for algorithms that iterate all weights).
  void setLinkWeight(std::size_t linkIndex, double weight);

  void setTheta(int id, double theta);
  void setActivation(int id, Activation activation);

  std::vector<Link> linksIn(int id) const;
  std::vector<Link> linksOut(int id) const;

  // Empty if R1-R3 and internal consistency hold, else a description of the
  // first violation found.
  std::string checkInvariants() const;

  // --- running ---------------------------------------------------------------
  // One timestep (thesis timestep()): empty input keeps the input states.
  void timestep(std::span<const double> input, std::span<double> output);
  // The same with a chosen input timing (timestep(input, output) is Latched).
  void timestep(std::span<const double> input, std::span<double> output, InputTiming timing);
  // Zeroes every neuron's state.
  void resetNeuronStates();
  // State of neuron `id` after the last flush (thesis Neuron::state).
  double state(int id) const { return state_.current[indexOf(id)]; }
  // All states, in neurons() order.
  std::span<const double> states() const { return state_.current; }
  // Sets neuron states (e.g. to restore a snapshot); size must be neuroncount().
  void setStates(std::span<const double> states);

  // Removes every hidden neuron (and its links) that is not on a path from some
  // input to some output. Returns the number of neurons removed.
  std::size_t prune();

  // Thesis clone(): an independent deep copy (same as the copy constructor).
  RTNN clone() const { return *this; }

  // True if the next timestep() rebuilds its compiled copy (after a topology
  // or activation edit; weight and threshold edits patch it in O(1)).
  bool needsCompile() const { return dirty_; }

  // Structural + parametric equality (ids, types, activations, thetas, links
  // and weights, in order). States are not compared.
  bool sameNetwork(const RTNN& other) const;

 private:
  void invalidate() { dirty_ = true; }
  // Builds the flat-array form into `out`; slot[i] receives the position of
  // links_[i] in out.sources/out.weights.
  void compileInto(CompiledNet& out, std::vector<std::uint32_t>& slot) const;
  // Removes every hidden neuron whose index i has dead[i] != 0, and all their
  // links, in one O(neurons + links) pass. Returns the number of links removed.
  std::size_t removeHiddenIndices(const std::vector<char>& dead);
  void rebuildLinkIndex();
  static std::uint64_t key(int from, int to) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) | static_cast<std::uint32_t>(to);
  }
  void reindexFrom(std::size_t first);

  std::size_t incount_ = 0;
  std::size_t outcount_ = 0;
  int nextId_ = 0;
  std::vector<Neuron> neurons_;
  std::vector<Link> links_;
  std::unordered_map<int, std::size_t> idToIndex_;
  std::unordered_map<std::uint64_t, std::size_t> linkIndex_;  // key(from,to) -> index in links_

  friend CompiledNet compile(const RTNN& net);

  // timestep()'s compiled copy: rebuilt by timestep() when dirty_, patched by
  // setWeight/setLinkWeight/setTheta when not.
  bool dirty_ = true;
  CompiledNet compiled_;
  std::vector<std::uint32_t> linkSlot_;  // [links] position of links_[i] in compiled_ (valid if !dirty_)
  NetState state_;                       // [neuroncount()] current and scratch states
};

// The flat-array model of `net` (a pure function: `net` is only read, so
// several threads may compile one network at once).
CompiledNet compile(const RTNN& net);

// Reference stepper (STYLE.md 9): obviously correct, slow. Follows the thesis
// literally — updateState for every neuron from neurons' previous states, then
// flushState — on the editable graph. Used by tests to check step().
void referenceTimestep(RTNN& net, std::span<const double> input, std::span<double> output);

}  // namespace ann
