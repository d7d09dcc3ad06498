// RTNN editing, compilation and stepping (thesis 5.3.1; docs/rtnn.md).
#include "ann/rtnn.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace ann {

// --- activation functions ----------------------------------------------------

double ActivationFunctions::apply(Activation a, double x) {
  switch (a) {
    case Activation::Binary:
      return binary(x);
    case Activation::Linear:
      return linear(x);
    case Activation::Sigmoid:
      return sigmoid(x);
    case Activation::Tanh:
      return tanhyp(x);
  }
  assert(false && "unknown activation");
  return x;
}

std::string_view toString(Activation a) {
  switch (a) {
    case Activation::Binary:
      return "binary";
    case Activation::Linear:
      return "linear";
    case Activation::Sigmoid:
      return "sigmoid";
    case Activation::Tanh:
      return "tanh";
  }
  return "?";
}

std::optional<Activation> parseActivation(std::string_view name) {
  if (name == "binary") return Activation::Binary;
  if (name == "linear") return Activation::Linear;
  if (name == "sigmoid" || name == "logistic") return Activation::Sigmoid;
  if (name == "tanh" || name == "tanhyp") return Activation::Tanh;
  return std::nullopt;
}

std::optional<InputTiming> parseInputTiming(std::string_view name) {
  if (name == "latched") return InputTiming::Latched;
  if (name == "immediate") return InputTiming::Immediate;
  return std::nullopt;
}

const char* toString(InputTiming timing) { return timing == InputTiming::Immediate ? "immediate" : "latched"; }

std::string_view toString(NeuronType t) {
  switch (t) {
    case NeuronType::Input:
      return "input";
    case NeuronType::Output:
      return "output";
    case NeuronType::Hidden:
      return "hidden";
  }
  return "?";
}

std::optional<NeuronType> parseNeuronType(std::string_view name) {
  if (name == "input") return NeuronType::Input;
  if (name == "output") return NeuronType::Output;
  if (name == "hidden") return NeuronType::Hidden;
  return std::nullopt;
}

// --- construction --------------------------------------------------------------

RTNN::RTNN(std::size_t inputs, std::size_t outputs, Activation outputActivation)
    : incount_(inputs), outcount_(outputs) {
  neurons_.reserve(inputs + outputs);
  for (std::size_t i = 0; i < inputs + outputs; ++i) {
    Neuron n;
    n.id = static_cast<int>(i);
    n.type = i < inputs ? NeuronType::Input : NeuronType::Output;
    n.activation = i < inputs ? Activation::Linear : outputActivation;
    idToIndex_.emplace(n.id, i);
    neurons_.push_back(n);
  }
  nextId_ = static_cast<int>(inputs + outputs);
  state_.current.assign(neurons_.size(), 0.0);
  state_.next.assign(neurons_.size(), 0.0);
}

RTNN::RTNN(const RTNN& other)
    : incount_(other.incount_),
      outcount_(other.outcount_),
      nextId_(other.nextId_),
      neurons_(other.neurons_),
      links_(other.links_),
      idToIndex_(other.idToIndex_),
      linkIndex_(other.linkIndex_),
      dirty_(other.dirty_),
      compiled_(other.compiled_),
      linkSlot_(other.linkSlot_),
      state_(other.state_) {}

RTNN& RTNN::operator=(const RTNN& other) {
  if (this != &other) {
    RTNN copy(other);
    *this = std::move(copy);
  }
  return *this;
}

std::size_t RTNN::indexOf(int id) const {
  auto it = idToIndex_.find(id);
  if (it == idToIndex_.end()) throw std::out_of_range("no neuron with id " + std::to_string(id));
  return it->second;
}

void RTNN::reindexFrom(std::size_t first) {
  for (std::size_t i = first; i < neurons_.size(); ++i) idToIndex_[neurons_[i].id] = i;
}

// --- neurons -------------------------------------------------------------------

int RTNN::addHiddenNeuron(Activation activation, double theta, std::optional<int> id) {
  int newId = nextId_;
  if (id) {
    if (*id < 0) throw std::invalid_argument("neuron id must be non-negative, got " + std::to_string(*id));
    if (hasNeuron(*id)) throw std::invalid_argument("neuron id " + std::to_string(*id) + " is taken");
    newId = *id;
  }
  Neuron n;
  n.id = newId;
  n.type = NeuronType::Hidden;
  n.activation = activation;
  n.theta = theta;
  idToIndex_.emplace(newId, neurons_.size());
  neurons_.push_back(n);
  state_.current.push_back(0.0);
  state_.next.push_back(0.0);
  nextId_ = std::max(nextId_, newId + 1);
  invalidate();
  return newId;
}

void RTNN::setNextId(int id) {
  for (const Neuron& n : neurons_)
    if (n.id >= id)
      throw std::invalid_argument("next neuron id " + std::to_string(id) + " is not above neuron id " +
                                  std::to_string(n.id));
  nextId_ = id;
}

std::size_t RTNN::removeHiddenNeuron(int id) {
  const std::size_t idx = indexOf(id);
  if (neurons_[idx].type != NeuronType::Hidden)
    throw std::invalid_argument("neuron " + std::to_string(id) + " is not hidden and cannot be removed");
  std::vector<char> dead(neurons_.size(), 0);
  dead[idx] = 1;
  return removeHiddenIndices(dead);
}

std::size_t RTNN::removeHiddenIndices(const std::vector<char>& dead) {
  assert(dead.size() == neurons_.size());
  // 1. Links: keep those whose both ends survive, in their order.
  std::size_t keptLinks = 0;
  for (const Link& l : links_) {
    if (dead[idToIndex_.at(l.from)] || dead[idToIndex_.at(l.to)]) continue;
    links_[keptLinks++] = l;
  }
  const std::size_t removedLinks = links_.size() - keptLinks;
  links_.resize(keptLinks);
  // 2. Neurons and their states: compact, keeping order (ids never change).
  std::size_t kept = 0;
  for (std::size_t i = 0; i < neurons_.size(); ++i) {
    if (dead[i]) {
      assert(neurons_[i].type == NeuronType::Hidden);
      idToIndex_.erase(neurons_[i].id);
      continue;
    }
    neurons_[kept] = neurons_[i];
    state_.current[kept] = state_.current[i];
    state_.next[kept] = state_.next[i];
    ++kept;
  }
  neurons_.resize(kept);
  state_.current.resize(kept);
  state_.next.resize(kept);
  // 3. Indexes: neuron positions shifted, link positions shifted.
  reindexFrom(0);
  if (removedLinks > 0) rebuildLinkIndex();
  invalidate();
  return removedLinks;
}

void RTNN::rebuildLinkIndex() {
  linkIndex_.clear();
  linkIndex_.reserve(links_.size());
  for (std::size_t i = 0; i < links_.size(); ++i) linkIndex_.emplace(key(links_[i].from, links_[i].to), i);
}

void RTNN::setTheta(int id, double theta) {
  const std::size_t idx = indexOf(id);
  neurons_[idx].theta = theta;
  // A parameter edit keeps the topology: patch an up-to-date compiled form.
  if (!dirty_) compiled_.theta[idx] = theta;
}

void RTNN::setActivation(int id, Activation activation) {
  neurons_[indexOf(id)].activation = activation;
  invalidate();
}

// --- links ---------------------------------------------------------------------

bool RTNN::canLink(int from, int to) const {
  auto f = idToIndex_.find(from);
  auto t = idToIndex_.find(to);
  if (f == idToIndex_.end() || t == idToIndex_.end()) return false;
  if (neurons_[t->second].type == NeuronType::Input) return false;   // R1
  if (neurons_[f->second].type == NeuronType::Output) return false;  // R2
  return !hasLink(from, to);                                         // R3
}

bool RTNN::hasLink(int from, int to) const { return linkIndex_.count(key(from, to)) != 0; }

void RTNN::addLink(int from, int to, double weight) {
  if (!hasNeuron(from)) throw std::invalid_argument("link source " + std::to_string(from) + " does not exist");
  if (!hasNeuron(to)) throw std::invalid_argument("link target " + std::to_string(to) + " does not exist");
  if (neuron(to).type == NeuronType::Input)
    throw std::invalid_argument("link " + std::to_string(from) + "->" + std::to_string(to) +
                                " ends at an input neuron");
  if (neuron(from).type == NeuronType::Output)
    throw std::invalid_argument("link " + std::to_string(from) + "->" + std::to_string(to) +
                                " starts at an output neuron");
  if (hasLink(from, to))
    throw std::invalid_argument("link " + std::to_string(from) + "->" + std::to_string(to) + " already exists");
  linkIndex_.emplace(key(from, to), links_.size());
  links_.push_back(Link{from, to, weight});
  invalidate();
}

bool RTNN::removeLink(int from, int to) {
  auto it = linkIndex_.find(key(from, to));
  if (it == linkIndex_.end()) return false;
  const std::size_t idx = it->second;
  linkIndex_.erase(it);
  links_.erase(links_.begin() + static_cast<std::ptrdiff_t>(idx));
  for (std::size_t i = idx; i < links_.size(); ++i) linkIndex_[key(links_[i].from, links_[i].to)] = i;
  invalidate();
  return true;
}

double RTNN::weight(int from, int to) const {
  auto it = linkIndex_.find(key(from, to));
  if (it == linkIndex_.end()) throw std::out_of_range("no link " + std::to_string(from) + "->" + std::to_string(to));
  return links_[it->second].weight;
}

void RTNN::setWeight(int from, int to, double weight) {
  auto it = linkIndex_.find(key(from, to));
  if (it == linkIndex_.end()) throw std::out_of_range("no link " + std::to_string(from) + "->" + std::to_string(to));
  setLinkWeight(it->second, weight);
}

void RTNN::setLinkWeight(std::size_t linkIdx, double weight) {
  assert(linkIdx < links_.size());
  links_[linkIdx].weight = weight;
  // A weight edit keeps the topology: patch an up-to-date compiled form.
  if (!dirty_) compiled_.weights[linkSlot_[linkIdx]] = weight;
}

std::vector<Link> RTNN::linksIn(int id) const {
  indexOf(id);
  std::vector<Link> out;
  for (const Link& l : links_)
    if (l.to == id) out.push_back(l);
  return out;
}

std::vector<Link> RTNN::linksOut(int id) const {
  indexOf(id);
  std::vector<Link> out;
  for (const Link& l : links_)
    if (l.from == id) out.push_back(l);
  return out;
}

std::string RTNN::checkInvariants() const {
  std::ostringstream err;
  if (neurons_.size() < incount_ + outcount_) return "fewer neurons than inputs + outputs";
  for (std::size_t i = 0; i < neurons_.size(); ++i) {
    const Neuron& n = neurons_[i];
    const NeuronType expected = i < incount_               ? NeuronType::Input
                                : i < incount_ + outcount_ ? NeuronType::Output
                                                           : NeuronType::Hidden;
    if (n.type != expected) {
      err << "neuron at position " << i << " (id " << n.id << ") is " << toString(n.type) << ", expected "
          << toString(expected);
      return err.str();
    }
    auto it = idToIndex_.find(n.id);
    if (it == idToIndex_.end() || it->second != i) {
      err << "id index of neuron " << n.id << " is stale";
      return err.str();
    }
    if (n.id >= nextId_) return "nextId is not above every neuron id";
  }
  if (idToIndex_.size() != neurons_.size()) return "duplicate neuron ids";
  if (linkIndex_.size() != links_.size()) return "duplicate links (R3)";
  if (state_.current.size() != neurons_.size() || state_.next.size() != neurons_.size())
    return "state array size differs from neuron count";
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const Link& l = links_[i];
    if (!hasNeuron(l.from) || !hasNeuron(l.to)) {
      err << "link " << l.from << "->" << l.to << " names a missing neuron";
      return err.str();
    }
    if (neuron(l.to).type == NeuronType::Input) {
      err << "link " << l.from << "->" << l.to << " ends at an input (R1)";
      return err.str();
    }
    if (neuron(l.from).type == NeuronType::Output) {
      err << "link " << l.from << "->" << l.to << " starts at an output (R2)";
      return err.str();
    }
    auto it = linkIndex_.find(key(l.from, l.to));
    if (it == linkIndex_.end() || it->second != i) {
      err << "link index of " << l.from << "->" << l.to << " is stale or duplicated (R3)";
      return err.str();
    }
  }
  // An up-to-date compiled form (patched in place by weight/theta edits) must
  // equal a fresh compilation, bit for bit.
  if (!dirty_) {
    CompiledNet fresh;
    std::vector<std::uint32_t> slot;
    compileInto(fresh, slot);
    const CompiledNet& c = compiled_;
    auto sameBits = [](const std::vector<double>& a, const std::vector<double>& b) {
      return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
    };
    if (c.inputs != fresh.inputs || c.outputs != fresh.outputs || c.neurons != fresh.neurons ||
        c.offsets != fresh.offsets || c.sources != fresh.sources || !sameBits(c.weights, fresh.weights) ||
        !sameBits(c.theta, fresh.theta) || c.activation != fresh.activation || slot != linkSlot_ ||
        c.runs.size() != fresh.runs.size())
      return "compiled form is stale";
    for (std::size_t r = 0; r < c.runs.size(); ++r)
      if (c.runs[r].begin != fresh.runs[r].begin || c.runs[r].end != fresh.runs[r].end ||
          c.runs[r].activation != fresh.runs[r].activation)
        return "compiled activation runs are stale";
  }
  return {};
}

bool RTNN::sameNetwork(const RTNN& other) const {
  if (incount_ != other.incount_ || outcount_ != other.outcount_) return false;
  if (neurons_.size() != other.neurons_.size() || links_.size() != other.links_.size()) return false;
  for (std::size_t i = 0; i < neurons_.size(); ++i) {
    const Neuron& a = neurons_[i];
    const Neuron& b = other.neurons_[i];
    if (a.id != b.id || a.type != b.type || a.activation != b.activation) return false;
    if (std::memcmp(&a.theta, &b.theta, sizeof(double)) != 0) return false;
  }
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const Link& a = links_[i];
    const Link& b = other.links_[i];
    if (a.from != b.from || a.to != b.to) return false;
    if (std::memcmp(&a.weight, &b.weight, sizeof(double)) != 0) return false;
  }
  return true;
}

// --- compiled form and stepping ------------------------------------------------

CompiledNet compile(const RTNN& net) {
  CompiledNet c;
  std::vector<std::uint32_t> slot;
  net.compileInto(c, slot);
  return c;
}

void RTNN::compileInto(CompiledNet& c, std::vector<std::uint32_t>& slot) const {
  // 1. Per-neuron parameters, in neurons() order.
  const std::size_t n = neurons_.size();
  assert(links_.size() < std::numeric_limits<std::uint32_t>::max());
  c.inputs = incount_;
  c.outputs = outcount_;
  c.neurons = n;
  c.theta.resize(n);
  c.activation.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    c.theta[i] = neurons_[i].theta;
    c.activation[i] = neurons_[i].activation;
  }
  // 2. Activation runs over the non-input neurons [incount_, n).
  c.runs.clear();
  for (std::size_t j = incount_; j < n; ++j) {
    if (c.runs.empty() || c.runs.back().activation != c.activation[j])
      c.runs.push_back(ActivationRun{static_cast<std::uint32_t>(j), static_cast<std::uint32_t>(j), c.activation[j]});
    c.runs.back().end = static_cast<std::uint32_t>(j + 1);
  }
  // 3. Counting sort of links by target index: CSR of incoming links. Within
  //    one target, links keep their insertion order (the order linksIn() and
  //    referenceTimestep() sum them in), so sums are bit-identical.
  c.offsets.assign(n + 1, 0);
  std::vector<std::uint32_t> target(links_.size()), source(links_.size());
  for (std::size_t i = 0; i < links_.size(); ++i) {
    target[i] = static_cast<std::uint32_t>(idToIndex_.at(links_[i].to));
    source[i] = static_cast<std::uint32_t>(idToIndex_.at(links_[i].from));
    ++c.offsets[target[i] + 1];
  }
  for (std::size_t j = 0; j < n; ++j) c.offsets[j + 1] += c.offsets[j];
  c.sources.resize(links_.size());
  c.weights.resize(links_.size());
  slot.resize(links_.size());
  std::vector<std::uint32_t> fill(c.offsets.begin(), c.offsets.end() - 1);
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const std::uint32_t pos = fill[target[i]]++;
    c.sources[pos] = source[i];
    c.weights[pos] = links_[i].weight;
    slot[i] = pos;
  }
}

namespace {

// updateState for the neurons [begin, end) of one activation run (thesis
// eq. 2.3: y = phi(net - theta), net = sum over incoming links of w * s_source
// from the previous states `cur`). `Phi` is one of ActivationFunctions' static
// functions, a template argument so the call inlines into the loop.
template <double (*Phi)(double)>
inline void updateRun(const CompiledNet& net, std::size_t begin, std::size_t end, const double* __restrict cur,
                      double* __restrict nxt) {
  const std::uint32_t* __restrict off = net.offsets.data();
  const std::uint32_t* __restrict src = net.sources.data();
  const double* __restrict w = net.weights.data();
  const double* __restrict theta = net.theta.data();
  for (std::size_t j = begin; j < end; ++j) {
    double sum = 0.0;
    for (std::uint32_t k = off[j]; k < off[j + 1]; ++k) sum += w[k] * cur[src[k]];
    nxt[j] = Phi(sum - theta[j]);
  }
}

// Reports a step() call whose state or buffers do not fit the network, then
// aborts (an assertion that stays on in every build; kept out of line so the
// check costs the hot path a single branch).
[[noreturn, gnu::cold, gnu::noinline]] void stepMisuse(const CompiledNet& net, const NetState& state,
                                                       std::size_t inputs, std::size_t outputs) {
  std::fprintf(stderr,
               "ann::step: network has %zu neurons, %zu inputs, %zu outputs; got state of %zu/%zu neurons, "
               "%zu inputs, room for %zu outputs\n",
               net.neurons, net.inputs, net.outputs, state.current.size(), state.next.size(), inputs, outputs);
  std::abort();
}

// GCC's SLP vectorizer would load NetState's next.begin/next.end pair with one
// 16-byte load that straddles two stores of the previous call's buffer swap;
// the failed store-to-load forwarding then costs ~7 ns per step (measured with
// bench_rtnn, 10-neuron nets). Scalar loads forward fine. The attribute goes on
// the kernel and on every function it is inlined into.
#if defined(__GNUC__) && !defined(__clang__)
#define ANN_STEP_SCALAR __attribute__((optimize("no-tree-slp-vectorize")))
#else
#define ANN_STEP_SCALAR
#endif

// The kernel behind step(), stepBatch() and RTNN::timestep(). Internal and
// inline so the callers inline it (with -fPIC an exported function is not
// inlined into its callers).
ANN_STEP_SCALAR inline void stepKernel(const CompiledNet& net, NetState& state, std::span<const double> input,
                                       std::span<double> output) {
  // Thesis 5.3.1 timestep(), on the flat arrays:
  //  1. updateState of the inputs: take the input vector (or keep the state).
  //  2. updateState of every other neuron from the previous states, one
  //     activation run at a time.
  //  3. flushState: swap the double buffer.
  //  4. Write the output neurons' states to `output`.
  // Argument checks (programmer mistakes, STYLE.md 6): one rarely taken branch.
  const bool misuse = (state.current.size() != net.neurons) | (state.next.size() != net.neurons) |
                      (!input.empty() & (input.size() != net.inputs)) |
                      (!output.empty() & (output.size() != net.outputs));
  if (misuse) [[unlikely]]
    stepMisuse(net, state, input.size(), output.size());
  const double* cur = state.current.data();
  double* nxt = state.next.data();
  const std::size_t in = net.inputs;
  // (Plain loops, not memcpy: a handful of values, no library call.)
  const double* inputStates = input.empty() ? cur : input.data();
  for (std::size_t i = 0; i < in; ++i) nxt[i] = inputStates[i];
  for (const ActivationRun& run : net.runs) {
    switch (run.activation) {
      case Activation::Linear:
        updateRun<ActivationFunctions::linear>(net, run.begin, run.end, cur, nxt);
        break;
      case Activation::Tanh:
        updateRun<ActivationFunctions::tanhyp>(net, run.begin, run.end, cur, nxt);
        break;
      case Activation::Sigmoid:
        updateRun<ActivationFunctions::sigmoid>(net, run.begin, run.end, cur, nxt);
        break;
      case Activation::Binary:
        updateRun<ActivationFunctions::binary>(net, run.begin, run.end, cur, nxt);
        break;
    }
  }
  state.current.swap(state.next);
  if (!output.empty()) {
    const double* outputStates = state.current.data() + in;
    for (std::size_t o = 0; o < net.outputs; ++o) output[o] = outputStates[o];
  }
}

}  // namespace

ANN_STEP_SCALAR void step(const CompiledNet& net, NetState& state, std::span<const double> input,
                          std::span<double> output) {
  stepKernel(net, state, input, output);
}

// InputTiming::Immediate: the inputs become the current states before the
// update, so the update already reads them. A size mismatch is left to the
// kernel's check.
static inline void presentInputs(std::size_t inputs, NetState& state, std::span<const double> input,
                                 InputTiming timing) {
  if (timing == InputTiming::Immediate && input.size() == inputs && state.current.size() >= inputs)
    std::copy(input.begin(), input.end(), state.current.begin());
}

ANN_STEP_SCALAR void step(const CompiledNet& net, NetState& state, std::span<const double> input,
                          std::span<double> output, InputTiming timing) {
  presentInputs(net.inputs, state, input, timing);
  stepKernel(net, state, input, output);
}

ANN_STEP_SCALAR void stepBatch(const CompiledNet& net, std::span<NetState> states, std::span<const double> input,
                               std::span<double> output) {
  assert(input.empty() || input.size() == states.size() * net.inputs);
  assert(output.empty() || output.size() == states.size() * net.outputs);
  for (std::size_t k = 0; k < states.size(); ++k) {
    std::span<const double> in = input.empty() ? input : input.subspan(k * net.inputs, net.inputs);
    std::span<double> out = output.empty() ? output : output.subspan(k * net.outputs, net.outputs);
    stepKernel(net, states[k], in, out);
  }
}

ANN_STEP_SCALAR void RTNN::timestep(std::span<const double> input, std::span<double> output) {
  if (!input.empty() && input.size() != incount_)
    throw std::invalid_argument("timestep: " + std::to_string(input.size()) + " inputs given, network has " +
                                std::to_string(incount_));
  if (!output.empty() && output.size() != outcount_)
    throw std::invalid_argument("timestep: output has room for " + std::to_string(output.size()) +
                                " values, network has " + std::to_string(outcount_));
  if (dirty_) {
    compileInto(compiled_, linkSlot_);
    dirty_ = false;
  }
  stepKernel(compiled_, state_, input, output);
}

void RTNN::timestep(std::span<const double> input, std::span<double> output, InputTiming timing) {
  presentInputs(incount_, state_, input, timing);
  timestep(input, output);
}

void RTNN::resetNeuronStates() {
  std::fill(state_.current.begin(), state_.current.end(), 0.0);
  std::fill(state_.next.begin(), state_.next.end(), 0.0);
}

void RTNN::setStates(std::span<const double> states) {
  if (states.size() != neurons_.size())
    throw std::invalid_argument("setStates: " + std::to_string(states.size()) + " values for " +
                                std::to_string(neurons_.size()) + " neurons");
  std::copy(states.begin(), states.end(), state_.current.begin());
}

// --- prune -----------------------------------------------------------------------

std::size_t RTNN::prune() {
  // Linear-time reachability instead of Warshall's closure (same result):
  // forward search from all inputs, backward search from all outputs; a hidden
  // neuron survives iff it is reached by both.
  const std::size_t n = neurons_.size();
  std::vector<std::vector<std::size_t>> fwd(n), bwd(n);
  for (const Link& l : links_) {
    const std::size_t f = idToIndex_.at(l.from), t = idToIndex_.at(l.to);
    fwd[f].push_back(t);
    bwd[t].push_back(f);
  }
  auto search = [n](const std::vector<std::vector<std::size_t>>& adj, std::size_t first, std::size_t last) {
    std::vector<char> seen(n, 0);
    std::vector<std::size_t> stack;
    for (std::size_t i = first; i < last; ++i) {
      seen[i] = 1;
      stack.push_back(i);
    }
    while (!stack.empty()) {
      const std::size_t v = stack.back();
      stack.pop_back();
      for (std::size_t u : adj[v])
        if (!seen[u]) {
          seen[u] = 1;
          stack.push_back(u);
        }
    }
    return seen;
  };
  const auto fromInput = search(fwd, 0, incount_);
  const auto toOutput = search(bwd, incount_, incount_ + outcount_);
  // Every neuron on an input->h->output walk is itself reached by both
  // searches, so one removal pass leaves a net that a second prune keeps.
  std::vector<char> dead(n, 0);
  std::size_t removed = 0;
  for (std::size_t i = incount_ + outcount_; i < n; ++i)
    if (!(fromInput[i] && toOutput[i])) {
      dead[i] = 1;
      ++removed;
    }
  if (removed > 0) removeHiddenIndices(dead);
  return removed;
}

// --- reference stepper -------------------------------------------------------------

void referenceTimestep(RTNN& net, std::span<const double> input, std::span<double> output) {
  // Thesis 5.3.1, literally: for each neuron, updateState() from the previous
  // states of the neurons linked to it; then flushState() for each neuron.
  if (!input.empty() && input.size() != net.incount())
    throw std::invalid_argument("referenceTimestep: " + std::to_string(input.size()) + " inputs given, network has " +
                                std::to_string(net.incount()));
  if (!output.empty() && output.size() != net.outcount())
    throw std::invalid_argument("referenceTimestep: output has room for " + std::to_string(output.size()) +
                                " values, network has " + std::to_string(net.outcount()));
  const auto& neurons = net.neurons();
  std::vector<double> previous(net.states().begin(), net.states().end());
  std::vector<double> fresh(neurons.size());
  for (std::size_t j = 0; j < neurons.size(); ++j) {
    const Neuron& n = neurons[j];
    if (n.type == NeuronType::Input) {
      fresh[j] = input.empty() ? previous[j] : input[j];
      continue;
    }
    double sum = 0.0;
    for (const Link& l : net.linksIn(n.id)) sum += l.weight * previous[net.indexOf(l.from)];
    fresh[j] = ActivationFunctions::apply(n.activation, sum - n.theta);
  }
  net.setStates(fresh);
  for (std::size_t o = 0; o < output.size(); ++o) output[o] = fresh[net.incount() + o];
}

}  // namespace ann
