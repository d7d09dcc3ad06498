// evo::RandomSearch — the baseline `random-search`: every network is drawn
// afresh, with no selection and no variation.
//
// It answers "how hard is this task?": an algorithm that needs more
// evaluations than random search on a task learns nothing there. The thesis
// does not use it; it is the usual sanity check of neuroevolution papers
// (e.g. Gomez & Miikkulainen compare against random weight guessing).
//
// Algorithm (docs/evolution-framework.md, "random-search"):
//  1. Topology is fixed by the parameters: `Hidden` hidden neurons, every input
//     linked to every hidden neuron and every hidden neuron to every output;
//     `DirectLinks` adds every input -> output link (the only links when
//     Hidden = 0); `Recurrent` adds hidden self-loops ("self") or every
//     hidden -> hidden link including self-loops ("full").
//  2. Every weight is drawn uniformly from [-WeightRange, WeightRange], every
//     threshold of a hidden or output neuron from [-ThetaRange, ThetaRange]
//     (0 by default: no thresholds).
//  3. A batch (one "generation") is PopulationSize such networks. The networks
//     are drawn one after another from the run's generator, so the sequence of
//     networks — and the evaluations to solve — does not depend on
//     PopulationSize.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "evo/algorithm.h"
#include "evo/factory.h"

namespace evo {

struct RandomSearchConfig {
  std::size_t hidden = 0;        // hidden neurons
  bool directLinks = true;       // input -> output links
  std::string recurrent = "none";  // none | self | full (hidden -> hidden links)
  double weightRange = 30.0;     // weights ~ U[-weightRange, weightRange]; inputs are ~[-1, 1], force clamps at 10 N
  double thetaRange = 0.0;       // thresholds ~ U[-thetaRange, thetaRange]

  // Builds from checked parameters; throws UserError for combinations that
  // leave the network without any link.
  static RandomSearchConfig from(const ParamSet& params);
};

class RandomSearch final : public AbstractEvolutionAlgorithm {
 public:
  RandomSearch(Problem problem, CommonConfig common, RandomSearchConfig config, std::uint64_t seed);

  std::string name() const override { return "random-search"; }
  const RandomSearchConfig& config() const { return config_; }

  // One network of the configured topology with fresh random weights.
  ann::RTNN randomNet();
  // The first network of the next batch becomes `net` (the random draws stay
  // the same, so the rest of the run does not change).
  bool seedWith(const ann::RTNN& net) override;
  // PopulationSize networks per generation.
  EvaluationRange evaluationsAfter(std::size_t generations) const override {
    return fixedGenerations(generations, common().populationSize, common().populationSize);
  }

 protected:
  void doInit() override { seed_.reset(); }
  std::vector<ann::RTNN> doAsk() override;
  bool doTell(std::span<const double> fitness) override;
  // The network seedWith() gave, if not handed out yet.
  void doSaveState(annevo::StateWriter& out) const override;
  void doLoadState(annevo::StateReader& in) override;

 private:
  RandomSearchConfig config_;
  std::optional<ann::RTNN> seed_;
};

}  // namespace evo
