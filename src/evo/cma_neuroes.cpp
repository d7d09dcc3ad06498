// cma-es: CMA-ES on the weights of a fixed recurrent net (include/evo/cma_neuroes.h).
#include "evo/cma_neuroes.h"

#include <cmath>
#include <limits>
#include <memory>

#include "evo/state_util.h"

namespace evo {

std::vector<ParamSpec> CmaNeuroEsConfig::specs() {
  std::vector<ParamSpec> s = recurrentShapeSpecs(
      0, 0, "lambda, candidates per generation of the first run; 0: 4 + floor(3 ln n), n parameters", 1);
  s.push_back(ParamSpec::real("InitialStepSize", 1.0, 1e-12, 1e6, "sigma_0 of every run (Hansen 2016)"));
  s.push_back(ParamSpec::real("InitialMeanRange", 0.0, 0.0, 1e6,
                              "a run starts at x uniform in [-r, r] per parameter (0: at x = 0)"));
  s.push_back(ParamSpec::integer("Restarts", 9, 0, 100,
                                 "IPOP restarts with doubled lambda when a run stops (Auger & Hansen 2005)"));
  s.push_back(ParamSpec::real("PopulationIncrease", 2.0, 1.0, 100.0,
                              "lambda of a restart = lambda of the run before x this (IPOP: 2; 1: local restarts)"));
  s.push_back(ParamSpec::real("MinStepSize", 0.0, 0.0, 1e6, "sigma is kept at least this (0: no bound)"));
  s.push_back(ParamSpec::integer("StallGenerations", 0, 0, 1000000,
                                 "restart when the run's best fitness has not improved for this many generations "
                                 "(0: only the tutorial's stop criteria)"));
  return s;
}

CmaNeuroEsConfig CmaNeuroEsConfig::from(const ParamSet& params) {
  CmaNeuroEsConfig c;
  c.shape = RecurrentShapeConfig::from(params);
  c.lambda = static_cast<std::size_t>(params.getInt("PopulationSize"));
  c.sigma0 = params.getDouble("InitialStepSize");
  c.meanRange = params.getDouble("InitialMeanRange");
  c.restarts = static_cast<std::size_t>(params.getInt("Restarts"));
  c.increase = params.getDouble("PopulationIncrease");
  c.minSigma = params.getDouble("MinStepSize");
  c.stallGenerations = static_cast<std::size_t>(params.getInt("StallGenerations"));
  if (c.lambda == 1)
    throw annevo::UserError("algorithm cma-es: PopulationSize = 1: expected 0 (default) or at least 2");
  return c;
}

IpopSettings CmaNeuroEsConfig::ipop() const {
  IpopSettings s;
  s.sigma0 = sigma0;
  s.range = meanRange;
  s.restarts = restarts;
  s.increase = increase;
  s.cma.lambda = lambda;
  s.cma.minSigma = minSigma;
  s.cma.stallGenerations = stallGenerations;
  return s;
}

CmaNeuroEs::CmaNeuroEs(Problem problem, CommonConfig common, CmaNeuroEsConfig config, std::uint64_t seed)
    : AbstractEvolutionAlgorithm(problem, common, seed),
      config_(config),
      shape_(problem, config.shape, common.hiddenActivation, common.outputActivation) {}

void CmaNeuroEs::doInit() {
  ipop_.emplace(std::vector<double>(shape_.parameters(), 0.0), config_.ipop(), rng());
  lambda0_ = ipop_->lambda();
}

CmaNeuroEs::EvaluationRange CmaNeuroEs::evaluationsAfter(std::size_t generations) const {
  // The fewest: no restart. The most: a restart after every generation while
  // restarts are left, each lambda as IpopCmaEs::tell computes it; after the
  // last restart lambda stays.
  EvaluationRange range{saturatingMul(generations, lambda0_), 0};
  std::uint64_t lambda = lambda0_;
  std::size_t g = 0;
  for (; g < generations; ++g) {
    range.max = saturatingAdd(range.max, lambda);
    if (g == config_.restarts) break;
    const double next = std::ceil(static_cast<double>(lambda) * config_.increase);
    lambda = next < 0x1p64 ? static_cast<std::uint64_t>(next) : std::numeric_limits<std::uint64_t>::max();
  }
  if (g < generations) range.max = saturatingAdd(range.max, saturatingMul(generations - g - 1, lambda));
  return range;
}

std::vector<ann::RTNN> CmaNeuroEs::doAsk() {
  ipop_->ask(rng());
  std::vector<ann::RTNN> nets;
  nets.reserve(ipop_->lambda());
  for (std::size_t k = 0; k < ipop_->lambda(); ++k) nets.push_back(shape_.build(ipop_->candidate(k)));
  return nets;
}

bool CmaNeuroEs::doTell(std::span<const double> fitness) {
  std::vector<double> cost(fitness.size());
  for (std::size_t k = 0; k < fitness.size(); ++k) cost[k] = -fitness[k];
  ipop_->tell(cost, rng());
  return true;
}

void CmaNeuroEs::doSaveState(annevo::StateWriter& out) const {
  ipop_->save(out);
  out.u64(lambda0_);
}

void CmaNeuroEs::doLoadState(annevo::StateReader& in) {
  const std::size_t at = in.position();
  ipop_->load(in);
  if (ipop_->current().asked() != !handedOut().empty() ||
      (!handedOut().empty() && handedOut().size() != ipop_->lambda()))
    in.failAt(at, "a strategy that asked for the " + std::to_string(handedOut().size()) + " networks handed out",
              "lambda " + std::to_string(ipop_->lambda()) + (ipop_->current().asked() ? ", asked" : ", not asked"));
  lambda0_ = state::readIndex(in, std::numeric_limits<std::size_t>::max(), "lambda of the first run");
}

AlgorithmInfo cmaNeuroEsInfo() {
  AlgorithmInfo info;
  info.name = "cma-es";
  info.description = "CMA-ES (IPOP restarts) on every weight and threshold of a fully recurrent net (Igel 2003)";
  info.params = CmaNeuroEsConfig::specs();
  info.configure = [](const Problem& problem, const ParamSet& params) -> AlgorithmMaker {
    const CommonConfig common = CommonConfig::from(params);
    const CmaNeuroEsConfig config = CmaNeuroEsConfig::from(params);
    return [=](std::uint64_t seed) { return std::make_unique<CmaNeuroEs>(problem, common, config, seed); };
  };
  return info;
}

}  // namespace evo
