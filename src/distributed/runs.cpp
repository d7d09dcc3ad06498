// Runs over the ranks of an MPI job (include/distributed/runs.h).
#include "distributed/runs.h"

#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "distributed/dispatch.h"

namespace distributed {

namespace {

// Fixed-size values appended as their bytes.
class Writer {
 public:
  template <class T>
  Writer& put(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = bytes.size();
    bytes.resize(at + sizeof v);
    std::memcpy(bytes.data() + at, &v, sizeof v);
    return *this;
  }
  std::string bytes;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  T get() {
    T v{};
    if (bytes_.size() - at_ < sizeof v) throw std::runtime_error("a run's message ends early");
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  void expectEnd() const {
    if (at_ != bytes_.size()) throw std::runtime_error("a run's message is longer than its content");
  }

 private:
  const std::string& bytes_;
  std::size_t at_ = 0;
};

void putNet(Writer& w, const ann::RTNN& net) {
  w.put<std::uint64_t>(net.incount()).put<std::uint64_t>(net.outcount());
  w.put<std::uint64_t>(net.neurons().size());
  for (const ann::Neuron& n : net.neurons())
    w.put<std::int32_t>(n.id)
        .put<std::uint8_t>(static_cast<std::uint8_t>(n.type))
        .put<std::uint8_t>(static_cast<std::uint8_t>(n.activation))
        .put<double>(n.theta);
  w.put<std::uint64_t>(net.links().size());
  for (const ann::Link& l : net.links()) w.put<std::int32_t>(l.from).put<std::int32_t>(l.to).put<double>(l.weight);
}

ann::Activation activationOf(std::uint8_t a) {
  if (a > static_cast<std::uint8_t>(ann::Activation::Tanh)) throw std::runtime_error("a run's message: bad activation");
  return static_cast<ann::Activation>(a);
}

// The same neurons (ids, types, activations, thresholds) and links in the
// same order as the encoded net.
ann::RTNN getNet(Reader& r) {
  const auto in = r.get<std::uint64_t>(), out = r.get<std::uint64_t>(), neurons = r.get<std::uint64_t>();
  if (neurons < in + out) throw std::runtime_error("a run's message: fewer neurons than inputs and outputs");
  ann::RTNN net(in, out);
  for (std::uint64_t i = 0; i < neurons; ++i) {
    const auto id = r.get<std::int32_t>();
    const auto type = r.get<std::uint8_t>();
    const ann::Activation activation = activationOf(r.get<std::uint8_t>());
    const auto theta = r.get<double>();
    if (i < in + out) {
      const ann::NeuronType expected = i < in ? ann::NeuronType::Input : ann::NeuronType::Output;
      if (id != static_cast<std::int32_t>(i) || type != static_cast<std::uint8_t>(expected))
        throw std::runtime_error("a run's message: inputs and outputs out of order");
      net.setActivation(id, activation);
      net.setTheta(id, theta);
    } else {
      net.addHiddenNeuron(activation, theta, id);
    }
  }
  const auto links = r.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < links; ++i) {
    const auto from = r.get<std::int32_t>(), to = r.get<std::int32_t>();
    net.addLink(from, to, r.get<double>());
  }
  return net;
}

std::string encodeTask(tasks::PendingRun p) {
  return Writer().put<std::uint64_t>(p.job).put<std::uint64_t>(p.run).bytes;
}

tasks::PendingRun decodeTask(const std::string& bytes, const std::vector<tasks::BenchmarkJob>& jobs) {
  Reader r(bytes);
  tasks::PendingRun p{static_cast<std::size_t>(r.get<std::uint64_t>()),
                      static_cast<std::size_t>(r.get<std::uint64_t>())};
  r.expectEnd();
  // Every rank built the same jobs from the same command line.
  if (p.job >= jobs.size() || p.run >= jobs[p.job].config.runs)
    throw std::logic_error("rank 0 sent run " + std::to_string(p.run) + " of job " + std::to_string(p.job) +
                           ", which this rank does not have (the ranks read different files?)");
  return p;
}

}  // namespace

unsigned threadsPerRank(const Cluster& cluster, unsigned threads) {
  return cluster.distributed() && threads == 0 ? 1 : threads;
}

std::string encodeRun(const tasks::RunResult& result) {
  Writer w;
  w.put<std::uint64_t>(result.run).put<std::uint64_t>(result.seed).put<std::uint8_t>(result.solved);
  w.put<std::uint64_t>(result.evaluations).put<std::uint64_t>(result.generations).put<double>(result.bestFitness);
  w.put<std::uint8_t>(result.generalization.has_value()).put<std::int32_t>(result.generalization.value_or(0));
  w.put<double>(result.cpuSeconds);
  w.put<std::uint8_t>(result.winner.has_value());
  if (result.winner) putNet(w, *result.winner);
  return w.bytes;
}

tasks::RunResult decodeRun(const std::string& bytes) {
  Reader r(bytes);
  tasks::RunResult result;
  result.run = static_cast<std::size_t>(r.get<std::uint64_t>());
  result.seed = r.get<std::uint64_t>();
  result.solved = r.get<std::uint8_t>() != 0;
  result.evaluations = r.get<std::uint64_t>();
  result.generations = static_cast<std::size_t>(r.get<std::uint64_t>());
  result.bestFitness = r.get<double>();
  const bool hasGeneralization = r.get<std::uint8_t>() != 0;
  const auto generalization = r.get<std::int32_t>();
  if (hasGeneralization) result.generalization = generalization;
  result.cpuSeconds = r.get<double>();
  if (r.get<std::uint8_t>() != 0) result.winner = getNet(r);
  r.expectEnd();
  return result;
}

RunDispatcher::RunDispatcher(Cluster& cluster) : cluster_(cluster) {}

RunDispatcher::~RunDispatcher() { stopWorkers(cluster_); }

void RunDispatcher::execute(const std::vector<tasks::BenchmarkJob>& jobs, const std::vector<tasks::PendingRun>& pending,
                            unsigned threads, const std::function<void(std::uint64_t)>& evaluations,
                            const std::function<void(std::size_t, tasks::RunResult&&)>& finished) {
  dispatch(
      cluster_, pending.size(), [&](std::size_t k) { return encodeTask(pending[k]); },
      [&](const std::string& task) { return encodeRun(tasks::runPending(jobs, decodeTask(task, jobs), threads)); },
      [&](std::size_t k, const std::string& answer) {
        tasks::RunResult result = decodeRun(answer);
        if (result.run != pending[k].run) throw std::logic_error("a rank sent another run than it was given");
        evaluations(result.evaluations);
        finished(k, std::move(result));
      });
}

void serveRuns(Cluster& cluster, const std::vector<tasks::BenchmarkJob>& jobs, unsigned threads) {
  serve(cluster,
        [&](const std::string& task) { return encodeRun(tasks::runPending(jobs, decodeTask(task, jobs), threads)); });
}

}  // namespace distributed
