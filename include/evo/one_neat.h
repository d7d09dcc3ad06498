// evo::OneNeat — ONE-NEAT, registered as "one-neat" (thesis 5.3.2 "OneNeat",
// 6.1.3, table 6.9). The thesis cites a reference we do not have; this design
// follows the thesis's description and is written down in docs/one-neat.md.
//
// Genome: ChromosomeCount chromosomes, each a list of link genes (from, to,
// weight, enabled) plus its own mutation modifiers (per-gene weight-mutation
// rate and weight step size sigma). No innovation
// numbers: genes match by (source id, target id); a new hidden neuron gets a
// random id from the run's Rng in [inputs + outputs, MaxNeuronId] (re-drawn if
// the genome already has it), and ids are inherited.
//
// One offspring's mutation:
//  1. meta mutation (MetaMutation = true): every modifier of every chromosome
//     m <- m * exp(MetaTau * N(0, 1)) (log-normal self-adaptation), clipped;
//  2. one chromosome c is picked at random: with AddNodeProbability a random
//     enabled gene of c is split (a -> new weight 1, new -> b the old weight,
//     old disabled; both new genes on c), else with AddLinkProbability a new
//     link (weight U(-InitialWeightRange, InitialWeightRange)) is put on c,
//     else with WeightMutationProbability every chromosome mutates its genes'
//     weights: each with the chromosome's rate, w += sigma_c * N(0, 1);
//  3. with MoveGeneProbability (ChromosomeCount > 1) one random gene moves to
//     another random chromosome.
// Crossover (fitter parent A, other B; genes matched by (from, to)):
//  - each chromosome c of the child takes its modifiers from one parent
//    chosen at random for c (the chromosome is inherited as a unit);
//  - a gene of A on chromosome c that B also has on c (linked) takes its
//    weight from that same parent: the genes of one chromosome travel together;
//  - a gene of A that B holds on another chromosome (unlinked) takes its
//    weight from either parent independently (independent assortment);
//  - genes only A has are inherited (NEAT's disjoint genes); at equal fitness
//    the smaller genome is A, and at equal size too genes only B has are
//    inherited with chance 1/2, on B's chromosome;
//  - disabled in either parent -> enabled with ReenableProbability.
// Speciation, fitness sharing and reproduction are NEAT's (neat_species.h),
// with distance delta = c2 D / N + c3 Wbar (every unmatched gene is disjoint:
// without innovation numbers there is no "excess").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "evo/algorithm.h"
#include "evo/factory.h"
#include "evo/neat.h"
#include "evo/neat_genome.h"
#include "evo/neat_species.h"
#include "evo/speciated.h"

namespace evo {

// Evolvable modifiers of one chromosome's gene (weight) mutation. Structural
// rates are not self-adapted: they drift upwards under selection (a split
// link changes the net's function little) and the genomes bloat.
struct ChromosomeModifiers {
  double weightRate = 0.9;  // per gene: chance its weight is perturbed in a weight mutation
  double sigma = 1.0;       // weight perturbation N(0, sigma)
};

struct Chromosome {
  ChromosomeModifiers modifiers;
  std::vector<LinkGene> genes;
};

// Invariants (checkOneNeatGenome): no two genes (on any chromosomes) share
// (from, to); `from` is an input or hidden, `to` an output or hidden; `hidden`
// is ascending and holds exactly the hidden ids the genes use.
struct OneNeatGenome {
  std::vector<Chromosome> chromosomes;
  std::vector<int> hidden;

  std::size_t geneCount() const;
  // Every gene, chromosome after chromosome.
  std::vector<LinkGene> allGenes() const;
};

struct OneNeatConfig {
  std::size_t chromosomeCount = 3;
  bool metaMutation = true;
  double metaTau = 0.2;         // log-normal learning rate of the modifiers
  ChromosomeModifiers initial;  // every chromosome's modifiers at the start
  double addNodeProbability = 0.03;
  double addLinkProbability = 0.05;
  double weightMutationProbability = 0.8;
  double moveGeneProbability = 0.05;
  double weightCap = 8.0;
  double initialWeightRange = 1.0;
  bool allowRecurrent = true;
  int addLinkTries = 20;
  double reenableProbability = 0.25;
  double mateOnlyProbability = 0.2;
  double weightScale = 1.0;
  int maxNeuronId = 1 << 30;          // new neuron ids are drawn from [inputs + outputs, this]
  CompatibilityConfig compatibility;  // c1 unused
  double compatibilityThreshold = 3.0;
  ReproductionConfig reproduction;

  static std::vector<ParamSpec> specs();
  static OneNeatConfig from(const ParamSet& params);
  SpeciationSettings speciation() const { return {compatibilityThreshold, reproduction, mateOnlyProbability}; }
};

// Minimal start: every input linked to every output (weights
// U(-initialWeightRange, initialWeightRange)), each gene on a random chromosome.
OneNeatGenome minimalOneNeatGenome(const Problem& problem, const OneNeatConfig& config, annevo::Rng& rng);
std::string checkOneNeatGenome(const OneNeatGenome& genome, const Problem& problem, std::size_t chromosomeCount);

// Mutation steps (see the overview); each returns whether it changed the genome.
void metaMutateOneNeat(OneNeatGenome& genome, const OneNeatConfig& config, annevo::Rng& rng);
bool oneNeatAddNode(OneNeatGenome& genome, std::size_t chromosome, const Problem& problem, const OneNeatConfig& config,
                    annevo::Rng& rng);
bool oneNeatAddLink(OneNeatGenome& genome, std::size_t chromosome, const Problem& problem, const OneNeatConfig& config,
                    annevo::Rng& rng);
void oneNeatMutateWeights(OneNeatGenome& genome, const OneNeatConfig& config, annevo::Rng& rng);
bool oneNeatMoveGene(OneNeatGenome& genome, annevo::Rng& rng);
void mutateOneNeat(OneNeatGenome& genome, const Problem& problem, const OneNeatConfig& config, annevo::Rng& rng);

OneNeatGenome oneNeatCrossover(const OneNeatGenome& a, double fitnessA, const OneNeatGenome& b, double fitnessB,
                               const Problem& problem, const OneNeatConfig& config, annevo::Rng& rng);

// delta = c2 D / N + c3 Wbar over genes matched by (from, to).
double oneNeatDistance(const OneNeatGenome& a, const OneNeatGenome& b, const CompatibilityConfig& config);

ann::RTNN decodeOneNeatGenome(const OneNeatGenome& genome, const Problem& problem, const CommonConfig& common,
                              double weightScale);

// The generation is NEAT's (SpeciatedAlgorithm); only the genome differs.
class OneNeat final : public SpeciatedAlgorithm<OneNeatGenome> {
 public:
  OneNeat(Problem problem, CommonConfig common, OneNeatConfig config, std::uint64_t seed);

  std::string name() const override { return "one-neat"; }
  const OneNeatConfig& config() const { return config_; }

 protected:
  OneNeatGenome initialGenome(annevo::Rng& rng) override;
  ann::RTNN decode(const OneNeatGenome& genome) const override;
  double distance(const OneNeatGenome& a, const OneNeatGenome& b) const override;
  void mutate(OneNeatGenome& genome, annevo::Rng& rng) override;
  OneNeatGenome cross(const OneNeatGenome& mother, double motherFitness, const OneNeatGenome& father,
                      double fatherFitness, annevo::Rng& rng) override;
  // A received network: its links as genes (ids kept: ONE-NEAT matches genes
  // by neuron ids, which are drawn from a wide range, so a sender's hidden
  // neurons keep their identity), weights / WeightScale clipped to WeightCap,
  // gene k on chromosome k mod ChromosomeCount with the initial modifiers.
  std::optional<OneNeatGenome> encode(const ann::RTNN& net) override;
  // Saved state: the chromosomes (modifiers and genes) and the hidden ids;
  // a read genome is checked by checkOneNeatGenome.
  void writeGenome(annevo::StateWriter& out, const OneNeatGenome& genome) const override;
  OneNeatGenome readGenome(annevo::StateReader& in) const override;

 private:
  OneNeatConfig config_;
};

}  // namespace evo
