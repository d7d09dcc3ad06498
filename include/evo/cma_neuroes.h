// evo::CmaNeuroEs — `cma-es`: CMA-ES over every weight and threshold of a
// fixed fully recurrent network (Igel 2003, "Neuroevolution for
// reinforcement learning using evolution strategies"; Heidrich-Meisner &
// Igel 2009 call it CMA-NeuroES). docs/cma-es.md.
//
// 1. The network is RecurrentShape (evo/recurrent_shape.h): H hidden units
//    and the outputs, fully recurrent, every parameter a coordinate of x.
// 2. IPOP-CMA-ES (evo/cmaes.h) minimises -fitness: a batch is one
//    generation's lambda candidates, built into RTNNs in sampling order.
// 3. A run starts at x = 0 (or uniformly within +-InitialMeanRange) with
//    sigma = InitialStepSize; each restart doubles lambda.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "evo/algorithm.h"
#include "evo/cmaes.h"
#include "evo/factory.h"
#include "evo/recurrent_shape.h"

namespace evo {

struct CmaNeuroEsConfig {
  RecurrentShapeConfig shape;
  std::size_t lambda = 0;            // PopulationSize of the first run; 0: 4 + floor(3 ln n)
  double sigma0 = 1.0;               // InitialStepSize
  double meanRange = 0.0;            // InitialMeanRange
  std::size_t restarts = 9;          // Restarts
  double increase = 2.0;             // PopulationIncrease
  double minSigma = 0.0;             // MinStepSize
  std::size_t stallGenerations = 0;  // StallGenerations

  static std::vector<ParamSpec> specs();
  static CmaNeuroEsConfig from(const ParamSet& params);
  IpopSettings ipop() const;
};

class CmaNeuroEs final : public AbstractEvolutionAlgorithm {
 public:
  CmaNeuroEs(Problem problem, CommonConfig common, CmaNeuroEsConfig config, std::uint64_t seed);

  std::string name() const override { return "cma-es"; }
  const CmaNeuroEsConfig& config() const { return config_; }
  const RecurrentShape& shape() const { return shape_; }
  const IpopCmaEs& strategy() const { return *ipop_; }
  // lambda_0 per generation without restarts; at most one restart per
  // generation (a stop criterion may hold after any generation), each
  // multiplying lambda by PopulationIncrease, at most Restarts times.
  EvaluationRange evaluationsAfter(std::size_t generations) const override;

 protected:
  void doInit() override;
  std::vector<ann::RTNN> doAsk() override;
  bool doTell(std::span<const double> fitness) override;
  // The IPOP strategy (every CMA-ES field bit-exact) and lambda_0.
  void doSaveState(annevo::StateWriter& out) const override;
  void doLoadState(annevo::StateReader& in) override;

 private:
  CmaNeuroEsConfig config_;
  RecurrentShape shape_;
  std::optional<IpopCmaEs> ipop_;
  std::size_t lambda0_ = 0;  // lambda of the first run
};

}  // namespace evo
