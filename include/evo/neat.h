// evo::Neat — NeuroEvolution of Augmenting Topologies, registered as "neat"
// (thesis 4.3; Stanley & Miikkulainen 2002). docs/neat.md has every choice.
//
// One generation (SpeciatedAlgorithm::doTell, speciated.h):
//  1. Fitness sharing and offspring per species (eq. 4.7-4.9), champions,
//     parents from the best 20% of a species (planReproduction).
//  2. Representatives: a random member of each species of the evaluated
//     generation.
//  3. The offspring: champions copied; the others a mutated copy of one parent
//     or the crossover of two (aligned by innovation number), then mutated
//     (add node, else add link, else weights; 20% of crossovers are not
//     mutated, Stanley's mate_only_prob).
//  4. Innovations remembered for one generation (the paper) or for the run.
//  5. Speciation of the new generation against the representatives (eq. 4.6).
// Genomes start minimal: every input (a task's bias is one of its inputs)
// linked to every output, no hidden node.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "evo/algorithm.h"
#include "evo/factory.h"
#include "evo/neat_genome.h"
#include "evo/neat_species.h"
#include "evo/speciated.h"

namespace evo {

// Parameters NEAT and ONE-NEAT share: compatibility, speciation, reproduction.
std::vector<ParamSpec> neatSelectionSpecs(double c3, double threshold);
ReproductionConfig reproductionConfigFrom(const ParamSet& params);

struct NeatConfig {
  CompatibilityConfig compatibility;
  double compatibilityThreshold = 3.0;  // delta_t
  NeatCrossoverConfig crossover;
  NeatMutationConfig mutation;
  ReproductionConfig reproduction;
  double mateOnlyProbability = 0.2;  // crossover offspring left unmutated
  double initialWeightRange = 1.0;   // start weights U(-r, r)
  double weightScale = 4.9;          // decoded weight = gene weight x scale (NEAT's steep sigmoid)
  bool runWideInnovations = false;   // InnovationMemory = run (else generation)

  static std::vector<ParamSpec> specs();
  static NeatConfig from(const ParamSet& params);
  SpeciationSettings speciation() const { return {compatibilityThreshold, reproduction, mateOnlyProbability}; }
};

class Neat final : public SpeciatedAlgorithm<NeatGenome> {
 public:
  Neat(Problem problem, CommonConfig common, NeatConfig config, std::uint64_t seed);

  std::string name() const override { return "neat"; }
  const NeatConfig& config() const { return config_; }
  const InnovationRecord& innovations() const { return record_; }

 protected:
  void resetGenomeState() override;
  NeatGenome initialGenome(annevo::Rng& rng) override;
  ann::RTNN decode(const NeatGenome& genome) const override;
  double distance(const NeatGenome& a, const NeatGenome& b) const override;
  void mutate(NeatGenome& genome, annevo::Rng& rng) override;
  NeatGenome cross(const NeatGenome& mother, double motherFitness, const NeatGenome& father, double fatherFitness,
                   annevo::Rng& rng) override;
  void beforeBreeding() override;
  // A received network: its hidden neurons get new ids of this run's record,
  // its links this generation's innovation numbers (an input-to-output link
  // the number every minimal genome gives it), weights / WeightScale clipped
  // to WeightCap; thresholds and activations are this run's.
  std::optional<NeatGenome> encode(const ann::RTNN& net) override;
  void writeGenome(annevo::StateWriter& out, const NeatGenome& genome) const override;
  NeatGenome readGenome(annevo::StateReader& in) const override;
  // The innovation record.
  void saveGenomeState(annevo::StateWriter& out) const override { record_.save(out); }
  void loadGenomeState(annevo::StateReader& in) override { record_.load(in); }

 private:
  NeatConfig config_;
  InnovationRecord record_;
};

}  // namespace evo
