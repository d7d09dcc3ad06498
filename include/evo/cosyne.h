// evo::Cosyne — `cosyne`: Cooperative Synapse Neuroevolution (Gomez,
// Schmidhuber & Miikkulainen 2008, "Accelerated neural evolution through
// cooperatively coevolved synapses", JMLR 9, algorithm 2), as Gomez's
// CoSyNE 1.1 code (2007) carries it out. docs/cosyne.md.
//
// One subpopulation of weights per parameter of the fixed network
// (evo/recurrent_shape.h); network k is the k-th weight of every
// subpopulation. A generation:
//  1. Evaluate every network (the first generation m, later m + 2q, q =
//     floor(ParentFraction x m)); each weight takes its network's fitness.
//  2. Stagnation (the code's burst mutation; the paper does not mention it):
//     if the best fitness of the phase has not grown for Stagnation
//     generations, every weight becomes the best network's weight plus
//     Cauchy noise of scale BurstScale, and this generation recombines
//     nothing (the next one evaluates the burst population).
//  3. Otherwise recombine: sort every subpopulation by fitness (stable, so
//     the same network order in each), keep the best m; for each unit and
//     each rank j < q, cross rank j with a better or equal rank (j = 0: any
//     of the q, else one below j) by one-point crossover of the unit's
//     weight segment (cut in [1, segment - 1]), appending the two children
//     to the subpopulations; every weight from rank q on (the children
//     included) is perturbed with probability MutationProbability by Cauchy
//     noise of scale MutationScale (redrawn beyond +-10, as the code).
//  4. Permute (algorithm 2, F = PermuteProbability): in every subpopulation
//     the weights that were evaluated (all but the new children and burst
//     weights) are marked with that probability and the marked ones
//     permuted among themselves.
// Initial weights are uniform in [-InitialWeightRange, InitialWeightRange].
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "annevo/rng.h"
#include "evo/algorithm.h"
#include "evo/factory.h"
#include "evo/recurrent_shape.h"

namespace evo {

struct CosyneConfig {
  RecurrentShapeConfig shape;
  std::size_t subpopulationSize = 30;  // m (PopulationSize)
  double initialWeightRange = 10.0;    // the paper's [-10, 10]
  double mutationProbability = 0.3;    // per weight from rank q on
  double mutationScale = 0.3;          // Cauchy scale
  double parentFraction = 0.25;        // the code's numBreed = m / 4
  bool crossover = true;               // one-point (the paper) or none (the code's default)
  double permuteProbability = 1.0;     // F() of algorithm 2, constant
  std::size_t stagnation = 20;         // generations without progress before a burst (0: never)
  double burstScale = 0.05;            // Cauchy scale of the burst mutation

  static std::vector<ParamSpec> specs();
  static CosyneConfig from(const ParamSet& params);
};

// Step 4 on one subpopulation: every weight with `eligible` set is marked
// with probability p and the marked ones are permuted uniformly among
// themselves; the others stay where they are.
void permuteMarked(std::span<double> weights, const std::vector<bool>& eligible, double p, annevo::Rng& rng);

// The code's rndCauchy: scale x tan(pi u), redrawn while its magnitude exceeds 10.
double truncatedCauchy(double scale, annevo::Rng& rng);

class Cosyne final : public AbstractEvolutionAlgorithm {
 public:
  Cosyne(Problem problem, CommonConfig common, CosyneConfig config, std::uint64_t seed);

  std::string name() const override { return "cosyne"; }
  const CosyneConfig& config() const { return config_; }
  const RecurrentShape& shape() const { return shape_; }
  // Subpopulation i (parameter i): the weights of the next batch's networks, in order.
  const std::vector<double>& subpopulation(std::size_t i) const { return weights_[i]; }
  std::size_t parents() const;
  std::size_t bursts() const { return bursts_; }
  // m networks in the first generation, m + 2 q in every later one (a burst
  // keeps the size; with Stagnation 1 every generation bursts: m each).
  EvaluationRange evaluationsAfter(std::size_t generations) const override;

 protected:
  void doInit() override;
  std::vector<ann::RTNN> doAsk() override;
  bool doTell(std::span<const double> fitness) override;
  // The subpopulations, which networks are fresh, the stagnation records.
  void doSaveState(annevo::StateWriter& out) const override;
  void doLoadState(annevo::StateReader& in) override;

 private:
  std::vector<double> network(std::size_t k) const;
  void recombine();
  void burst();

  CosyneConfig config_;
  RecurrentShape shape_;
  std::size_t n_ = 0;  // parameters (subpopulations)
  // [n][networks] weight values; network k is the k-th weight of each. A
  // weight's fitness is its network's, so every subpopulation sorts alike.
  std::vector<std::vector<double>> weights_;
  std::vector<bool> fresh_;  // [networks] not evaluated yet (children, burst weights): never permuted
  // Stagnation bookkeeping (the code's phaseBest, bestNetwork, perfQ).
  std::optional<double> phaseBest_;
  std::optional<double> overallBest_;
  std::vector<double> overallBestNet_;
  std::deque<double> history_;
  std::size_t bursts_ = 0;
};

}  // namespace evo
