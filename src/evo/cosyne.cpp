// CoSyNE (include/evo/cosyne.h; Gomez, Schmidhuber & Miikkulainen 2008,
// algorithm 2 and section 4, and the CoSyNE 1.1 code's recombine(),
// getNetworks() and burstMutate()).
#include "evo/cosyne.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <memory>
#include <numbers>
#include <numeric>

#include "evo/state_util.h"

namespace evo {

std::vector<ParamSpec> CosyneConfig::specs() {
  std::vector<ParamSpec> s = recurrentShapeSpecs(
      30, 4,
      "m, weights kept per subpopulation (Gomez et al. 2008: 30 for two poles); m + 2 floor(m/4) networks "
      "per generation after the first",
      1);
  for (ParamSpec& p : s) {
    if (p.name == "Hidden")
      p.description =
          "hidden units besides the output (Gomez et al. 2008: 'one hidden unit'; docs/cosyne.md on the "
          "reading 0)";
    if (p.name == "Thresholds") {
      p = p.withDefault("false");
      p.description = "evolve a threshold per unit (Gomez's nets have none: the task's bias input gives one)";
    }
  }
  s.push_back(ParamSpec::real("InitialWeightRange", 10.0, 0.0, 1e6,
                              "initial weights uniform in [-x, x] (Gomez et al. 2008: 10)"));
  s.push_back(ParamSpec::real("MutationProbability", 0.3, 0.0, 1.0,
                              "chance per weight from rank q on to be perturbed (Gomez et al. 2008: 0.3)"));
  s.push_back(ParamSpec::real("MutationScale", 0.3, 1e-12, 1e6, "scale of the Cauchy perturbation (the code: 0.3)"));
  s.push_back(
      ParamSpec::real("ParentFraction", 0.25, 0.0, 1.0, "q = floor(x m) best networks recombine (the code: m / 4)"));
  s.push_back(ParamSpec::choice("Crossover", "one-point", {"one-point", "none"},
                                "per unit segment (Gomez et al. 2008: one-point; the code's default: none)"));
  s.push_back(ParamSpec::real("PermuteProbability", 1.0, 0.0, 1.0,
                              "chance per evaluated weight to be permuted (1: all but the new ones, as the paper)"));
  s.push_back(ParamSpec::integer("Stagnation", 20, 0, 1000000,
                                 "generations without progress before a burst mutation around the best network "
                                 "(the code's default 20; 0: never)"));
  s.push_back(ParamSpec::real("BurstScale", 0.05, 1e-12, 1e6, "Cauchy scale of the burst mutation (the code: 0.05)"));
  return s;
}

CosyneConfig CosyneConfig::from(const ParamSet& params) {
  CosyneConfig c;
  c.shape = RecurrentShapeConfig::from(params);
  c.subpopulationSize = static_cast<std::size_t>(params.getInt("PopulationSize"));
  c.initialWeightRange = params.getDouble("InitialWeightRange");
  c.mutationProbability = params.getDouble("MutationProbability");
  c.mutationScale = params.getDouble("MutationScale");
  c.parentFraction = params.getDouble("ParentFraction");
  c.crossover = params.getString("Crossover") == "one-point";
  c.permuteProbability = params.getDouble("PermuteProbability");
  c.stagnation = static_cast<std::size_t>(params.getInt("Stagnation"));
  c.burstScale = params.getDouble("BurstScale");
  return c;
}

void permuteMarked(std::span<double> weights, const std::vector<bool>& eligible, double p, annevo::Rng& rng) {
  assert(eligible.size() == weights.size());
  std::vector<std::size_t> marked;
  for (std::size_t k = 0; k < weights.size(); ++k)
    if (eligible[k] && (p >= 1.0 || rng.bernoulli(p))) marked.push_back(k);
  // Fisher-Yates over the marked positions.
  for (std::size_t k = marked.size(); k > 1; --k) std::swap(weights[marked[k - 1]], weights[marked[rng.index(k)]]);
}

double truncatedCauchy(double scale, annevo::Rng& rng) {
  for (;;) {
    double u = 0.5;
    while (u == 0.5 || u == 0.0) u = rng.uniform();
    const double v = scale * std::tan(u * std::numbers::pi);
    if (std::fabs(v) <= 10.0) return v;
  }
}

Cosyne::Cosyne(Problem problem, CommonConfig common, CosyneConfig config, std::uint64_t seed)
    : AbstractEvolutionAlgorithm(problem, common.withPopulation(config.subpopulationSize), seed),
      config_(config),
      shape_(problem, config.shape, common.hiddenActivation, common.outputActivation),
      n_(shape_.parameters()) {}

std::size_t Cosyne::parents() const {
  const std::size_t q =
      static_cast<std::size_t>(config_.parentFraction * static_cast<double>(config_.subpopulationSize));
  return std::clamp<std::size_t>(q, 1, config_.subpopulationSize);
}

Cosyne::EvaluationRange Cosyne::evaluationsAfter(std::size_t generations) const {
  // A burst needs `stagnation` generations of history: with Stagnation >= 2
  // the first generation recombines, and from then on the size is m + 2q.
  const std::size_t m = config_.subpopulationSize;
  return fixedGenerations(generations, m, config_.stagnation == 1 ? m : m + 2 * parents());
}

std::vector<double> Cosyne::network(std::size_t k) const {
  std::vector<double> x(n_);
  for (std::size_t i = 0; i < n_; ++i) x[i] = weights_[i][k];
  return x;
}

void Cosyne::doInit() {
  const double r = config_.initialWeightRange;
  const std::size_t m = config_.subpopulationSize;
  weights_.assign(n_, std::vector<double>(m));
  // Subpopulation by subpopulation, as the code's create().
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t k = 0; k < m; ++k) weights_[i][k] = rng().uniform(-r, r);
  fresh_.assign(m, true);
  phaseBest_.reset();
  overallBest_.reset();
  overallBestNet_.clear();
  history_.clear();
  bursts_ = 0;
}

std::vector<ann::RTNN> Cosyne::doAsk() {
  std::vector<ann::RTNN> nets;
  nets.reserve(fresh_.size());
  for (std::size_t k = 0; k < fresh_.size(); ++k) nets.push_back(shape_.build(network(k)));
  return nets;
}

bool Cosyne::doTell(std::span<const double> fitness) {
  const std::size_t size = fresh_.size();
  assert(fitness.size() == size);
  // 1. Rank the networks (stable: ties keep their order) and reorder every
  //    subpopulation alike; the best network of the run is remembered.
  std::vector<std::size_t> order(size);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return fitness[a] > fitness[b]; });
  const double best = fitness[order[0]];
  if (!phaseBest_ || best > *phaseBest_) phaseBest_ = best;
  if (!overallBest_ || best > *overallBest_) {
    overallBest_ = best;
    overallBestNet_ = network(order[0]);
  }
  for (std::vector<double>& sub : weights_) {
    std::vector<double> sorted(size);
    for (std::size_t r = 0; r < size; ++r) sorted[r] = sub[order[r]];
    sub = std::move(sorted);
  }
  fresh_.assign(size, false);

  // 2. Stagnation: a burst instead of recombination.
  history_.push_front(*phaseBest_);
  const std::size_t s = config_.stagnation;
  if (s > 0 && history_.size() >= s && *phaseBest_ <= history_[s - 1]) {
    burst();
    return true;
  }
  recombine();
  return true;
}

void Cosyne::burst() {
  history_.clear();
  phaseBest_.reset();
  ++bursts_;
  for (std::size_t i = 0; i < n_; ++i)
    for (double& w : weights_[i]) w = overallBestNet_[i] + truncatedCauchy(config_.burstScale, rng());
  fresh_.assign(fresh_.size(), true);
}

void Cosyne::recombine() {
  const std::size_t m = config_.subpopulationSize, q = parents();
  // 3a. Keep the best m (every subpopulation is sorted alike).
  for (std::vector<double>& sub : weights_) sub.resize(std::min(sub.size(), m));
  const std::size_t kept = weights_.front().size();
  fresh_.assign(kept, false);

  // 3b. Children of ranks j < q and their mates, unit by unit.
  const std::size_t segment = shape_.perUnit();
  for (std::size_t u = 0; u < shape_.units(); ++u) {
    const std::size_t base = u * segment;
    for (std::size_t j = 0; j < q; ++j) {
      const std::size_t mate = j == 0 ? rng().index(q) : rng().index(j);
      // No crossover: the children are copies of j and its mate.
      const std::size_t cut = config_.crossover && segment > 1 ? 1 + rng().index(segment - 1) : segment;
      for (std::size_t g = 0; g < segment; ++g) {
        std::vector<double>& sub = weights_[base + g];
        const double a = sub[j], b = sub[mate];
        // Genes before the cut come from one parent, the rest from the other.
        sub.push_back(g < cut ? a : b);
        sub.push_back(g < cut ? b : a);
      }
    }
  }
  fresh_.resize(weights_.front().size(), true);

  // 3c. Mutation of every weight from rank q on, children included.
  for (std::vector<double>& sub : weights_)
    for (std::size_t k = q; k < sub.size(); ++k)
      if (rng().bernoulli(config_.mutationProbability)) sub[k] += truncatedCauchy(config_.mutationScale, rng());

  // 4. Permutation of the evaluated weights in every subpopulation.
  std::vector<bool> evaluated(fresh_.size());
  for (std::size_t k = 0; k < fresh_.size(); ++k) evaluated[k] = !fresh_[k];
  for (std::vector<double>& sub : weights_) permuteMarked(sub, evaluated, config_.permuteProbability, rng());
}

void Cosyne::doSaveState(annevo::StateWriter& out) const {
  out.count(fresh_.size());
  for (const bool f : fresh_) out.boolean(f);
  out.count(weights_.size());
  for (const std::vector<double>& sub : weights_) state::writeF64s(out, sub);
  state::writeOptional(out, phaseBest_);
  state::writeOptional(out, overallBest_);
  state::writeF64s(out, overallBestNet_);
  out.count(history_.size());
  for (const double h : history_) out.f64(h);
  out.u64(bursts_);
}

void Cosyne::doLoadState(annevo::StateReader& in) {
  std::size_t at = in.position();
  std::vector<bool> fresh(state::countOf(in, 1));
  if (fresh.empty() || (!handedOut().empty() && fresh.size() != handedOut().size()))
    in.failAt(at, "one entry per network of the batch", std::to_string(fresh.size()));
  for (std::size_t k = 0; k < fresh.size(); ++k) fresh[k] = in.boolean();
  at = in.position();
  const std::size_t n = in.count(n_);
  if (n != n_) in.failAt(at, std::to_string(n_) + " subpopulations", std::to_string(n));
  std::vector<std::vector<double>> weights;
  for (std::size_t i = 0; i < n; ++i) weights.push_back(state::readF64s(in, fresh.size(), "a subpopulation"));
  const std::optional<double> phaseBest = state::readOptional(in);
  const std::optional<double> overallBest = state::readOptional(in);
  at = in.position();
  std::vector<double> overallBestNet = state::readF64s(in);
  if (overallBestNet.size() != (overallBest ? n_ : 0))
    in.failAt(at, "the weights of the best network", std::to_string(overallBestNet.size()) + " values");
  const std::vector<double> history = state::readF64s(in);
  const std::uint64_t bursts = in.u64();
  fresh_ = std::move(fresh);
  weights_ = std::move(weights);
  phaseBest_ = phaseBest;
  overallBest_ = overallBest;
  overallBestNet_ = std::move(overallBestNet);
  history_.assign(history.begin(), history.end());
  bursts_ = static_cast<std::size_t>(bursts);
}

AlgorithmInfo cosyneInfo() {
  AlgorithmInfo info;
  info.name = "cosyne";
  info.description = "CoSyNE: one subpopulation per weight of a fixed recurrent net, permuted (Gomez et al. 2008)";
  info.params = CosyneConfig::specs();
  info.configure = [](const Problem& problem, const ParamSet& params) -> AlgorithmMaker {
    const CommonConfig common = CommonConfig::from(params);
    const CosyneConfig config = CosyneConfig::from(params);
    return [=](std::uint64_t seed) { return std::make_unique<Cosyne>(problem, common, config, seed); };
  };
  return info;
}

}  // namespace evo
