// An RTNN in a saved state (ann/rtnn_state.h).
#include "ann/rtnn_state.h"

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace ann {

namespace {

// Upper bounds on the counts a reader accepts (far above any evolved network,
// low enough that a corrupt count cannot allocate much).
constexpr std::size_t kMaxNeurons = 1u << 20;
constexpr std::size_t kMaxLinks = 1u << 24;

int readId(annevo::StateReader& in, const char* what) {
  const std::size_t at = in.position();
  const std::int64_t id = in.i64();
  if (id < 0 || id > std::numeric_limits<int>::max())
    in.failAt(at,
              std::string(what) + " (a neuron id from 0 to " + std::to_string(std::numeric_limits<int>::max()) + ")",
              std::to_string(id));
  return static_cast<int>(id);
}

template <typename Enum>
Enum readEnum(annevo::StateReader& in, Enum last, const char* what) {
  const std::size_t at = in.position();
  const std::uint64_t v = in.u64();
  if (v > static_cast<std::uint64_t>(last))
    in.failAt(at, std::string(what) + " from 0 to " + std::to_string(static_cast<int>(last)), std::to_string(v));
  return static_cast<Enum>(v);
}

}  // namespace

void writeRtnn(annevo::StateWriter& out, const RTNN& net) {
  out.tag("rtnn");
  out.count(net.incount());
  out.count(net.outcount());
  out.i64(net.nextId());
  out.count(net.neuroncount());
  for (const Neuron& n : net.neurons()) {
    out.i64(n.id);
    out.u64(static_cast<std::uint64_t>(n.type));
    out.u64(static_cast<std::uint64_t>(n.activation));
    out.f64(n.theta);
  }
  out.count(net.linkcount());
  for (const Link& l : net.links()) {
    out.i64(l.from);
    out.i64(l.to);
    out.f64(l.weight);
  }
  for (const double s : net.states()) out.f64(s);
}

RTNN readRtnn(annevo::StateReader& in) {
  in.tag("rtnn");
  const std::size_t inputs = in.count(kMaxNeurons);
  const std::size_t outputs = in.count(kMaxNeurons - inputs);
  const std::size_t nextIdAt = in.position();
  const int nextId = readId(in, "the next neuron id");
  const std::size_t neurons = in.count(kMaxNeurons);
  if (neurons < inputs + outputs)
    in.fail("at least " + std::to_string(inputs + outputs) + " neurons (the inputs and outputs)",
            std::to_string(neurons));
  // Each neuron takes 40 bytes (32 of fields, 8 of state): a count the rest of
  // the input cannot hold is corrupt, and is refused before any allocation.
  if (const std::size_t left = in.remaining(); neurons > left / 40)
    in.fail("at most " + std::to_string(left / 40) + " neurons (" + std::to_string(left) + " bytes left)",
            std::to_string(neurons));

  RTNN net(inputs, outputs);
  for (std::size_t i = 0; i < neurons; ++i) {
    const std::size_t at = in.position();
    const int id = readId(in, "a neuron id");
    const NeuronType type = readEnum(in, NeuronType::Hidden, "a neuron type");
    const Activation activation = readEnum(in, Activation::Tanh, "an activation");
    const double theta = in.f64();
    const NeuronType expected = i < inputs             ? NeuronType::Input
                                : i < inputs + outputs ? NeuronType::Output
                                                       : NeuronType::Hidden;
    if (type != expected)
      in.failAt(at, "neuron " + std::to_string(i) + " to be " + std::string(toString(expected)),
                std::string(toString(type)));
    if (expected == NeuronType::Hidden) {
      if (net.hasNeuron(id)) in.failAt(at, "a new hidden neuron id", "id " + std::to_string(id) + " again");
      net.addHiddenNeuron(activation, theta, id);
    } else {
      if (id != static_cast<int>(i)) in.failAt(at, "neuron id " + std::to_string(i), std::to_string(id));
      net.setActivation(id, activation);
      net.setTheta(id, theta);
    }
  }
  try {
    net.setNextId(nextId);
  } catch (const std::invalid_argument&) {
    in.failAt(nextIdAt, "a next neuron id above every neuron id", std::to_string(nextId));
  }

  const std::size_t links = in.count(kMaxLinks);
  for (std::size_t i = 0; i < links; ++i) {
    const std::size_t at = in.position();
    const int from = readId(in, "a link source");
    const int to = readId(in, "a link target");
    const double weight = in.f64();
    if (!net.canLink(from, to))
      in.failAt(at, "a link between existing neurons, not into an input, not out of an output, not twice",
                "link " + std::to_string(from) + " -> " + std::to_string(to));
    net.addLink(from, to, weight);
  }

  std::vector<double> states(neurons);
  for (double& s : states) s = in.f64();
  net.setStates(states);

  if (const std::string problem = net.checkInvariants(); !problem.empty()) in.fail("a valid network", problem);
  return net;
}

}  // namespace ann
