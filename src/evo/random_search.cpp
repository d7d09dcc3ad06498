// Random search baseline (include/evo/random_search.h).
#include "evo/random_search.h"

#include <memory>

#include "evo/state_util.h"

namespace evo {

namespace {

std::vector<ParamSpec> randomSearchSpecs() {
  std::vector<ParamSpec> specs = CommonConfig::specs(250);
  specs.push_back(ParamSpec::integer("Hidden", 0, 0, 1000, "hidden neurons of every network (fixed topology)"));
  specs.push_back(
      ParamSpec::boolean("DirectLinks", true, "link every input to every output (the only links when Hidden = 0)"));
  specs.push_back(ParamSpec::choice("Recurrent", "none", {"none", "self", "full"},
                                    "hidden -> hidden links: none, self-loops, or all pairs including self-loops"));
  specs.push_back(
      ParamSpec::real("WeightRange", 30.0, 0.0, 1e6,
                      "weights are drawn from U[-WeightRange, WeightRange] (default: docs/evolution-framework.md)"));
  specs.push_back(ParamSpec::real("ThetaRange", 0.0, 0.0, 1e6,
                                  "thresholds of hidden and output neurons from U[-ThetaRange, ThetaRange]"));
  return specs;
}

}  // namespace

RandomSearchConfig RandomSearchConfig::from(const ParamSet& params) {
  RandomSearchConfig c;
  c.hidden = static_cast<std::size_t>(params.getInt("Hidden"));
  c.directLinks = params.getBool("DirectLinks");
  c.recurrent = params.getString("Recurrent");
  c.weightRange = params.getDouble("WeightRange");
  c.thetaRange = params.getDouble("ThetaRange");
  if (c.hidden == 0 && !c.directLinks)
    throw annevo::UserError(
        "algorithm random-search: Hidden = 0 with DirectLinks = false leaves the network "
        "without links; set Hidden > 0 or DirectLinks = true");
  return c;
}

RandomSearch::RandomSearch(Problem problem, CommonConfig common, RandomSearchConfig config, std::uint64_t seed)
    : AbstractEvolutionAlgorithm(problem, common, seed), config_(std::move(config)) {}

ann::RTNN RandomSearch::randomNet() {
  const Problem& p = problem();
  annevo::Rng& r = rng();
  const double w = config_.weightRange;
  const double t = config_.thetaRange;
  auto weight = [&] { return r.uniform(-w, w); };
  auto theta = [&] { return t > 0.0 ? r.uniform(-t, t) : 0.0; };

  ann::RTNN net(p.inputs, p.outputs, common().outputActivation);
  const int firstOutput = static_cast<int>(p.inputs);
  // 1. neurons: output thresholds, then the hidden neurons.
  for (std::size_t o = 0; o < p.outputs; ++o) net.setTheta(firstOutput + static_cast<int>(o), theta());
  std::vector<int> hidden;
  for (std::size_t h = 0; h < config_.hidden; ++h)
    hidden.push_back(net.addHiddenNeuron(common().hiddenActivation, theta()));
  // 2. links, each with its weight, in a fixed order: input -> hidden,
  //    hidden -> hidden (recurrent), hidden -> output, input -> output.
  for (std::size_t i = 0; i < p.inputs; ++i)
    for (int h : hidden) net.addLink(static_cast<int>(i), h, weight());
  if (config_.recurrent == "self") {
    for (int h : hidden) net.addLink(h, h, weight());
  } else if (config_.recurrent == "full") {
    for (int from : hidden)
      for (int to : hidden) net.addLink(from, to, weight());
  }
  for (int h : hidden)
    for (std::size_t o = 0; o < p.outputs; ++o) net.addLink(h, firstOutput + static_cast<int>(o), weight());
  if (config_.directLinks)
    for (std::size_t i = 0; i < p.inputs; ++i)
      for (std::size_t o = 0; o < p.outputs; ++o)
        net.addLink(static_cast<int>(i), firstOutput + static_cast<int>(o), weight());
  return net;
}

std::vector<ann::RTNN> RandomSearch::doAsk() {
  std::vector<ann::RTNN> batch;
  batch.reserve(common().populationSize);
  for (std::size_t k = 0; k < common().populationSize; ++k) batch.push_back(randomNet());
  if (seed_) {
    batch.front() = *seed_;
    seed_.reset();
  }
  return batch;
}

bool RandomSearch::seedWith(const ann::RTNN& net) {
  if (net.incount() != problem().inputs || net.outcount() != problem().outputs) return false;
  seed_ = net;
  return true;
}

bool RandomSearch::doTell(std::span<const double> /*fitness*/) {
  // No selection: the next batch is drawn afresh. Every batch is a generation.
  return true;
}

void RandomSearch::doSaveState(annevo::StateWriter& out) const {
  out.boolean(seed_.has_value());
  if (seed_) ann::writeRtnn(out, *seed_);
}

void RandomSearch::doLoadState(annevo::StateReader& in) {
  seed_.reset();
  if (in.boolean()) seed_ = state::readNet(in, problem());
}

AlgorithmInfo randomSearchInfo() {
  AlgorithmInfo info;
  info.name = "random-search";
  info.description = "baseline: fresh random networks of a fixed topology, no selection";
  info.params = randomSearchSpecs();
  info.configure = [](const Problem& problem, const ParamSet& params) -> AlgorithmMaker {
    const CommonConfig common = CommonConfig::from(params);
    const RandomSearchConfig config = RandomSearchConfig::from(params);
    return [=](std::uint64_t seed) { return std::make_unique<RandomSearch>(problem, common, config, seed); };
  };
  return info;
}

}  // namespace evo
