// evo NEAT genome — node and connection genes, historical markings, crossover,
// compatibility distance, structural and weight mutation, and the decoder to an
// RTNN (thesis 4.3; Stanley & Miikkulainen 2002, "Evolving Neural Networks
// through Augmenting Topologies", Evolutionary Computation 10(2)).
//
//  1. Encoding (4.3.1): node genes (input, output, hidden) and connection genes
//     (from, to, weight, enabled, innovation). Node ids are the RTNN's: inputs
//     0..in-1, outputs in..in+out-1, hidden neurons in+out and up.
//  2. Historical markings (4.3.2): an InnovationRecord gives every new link
//     (from, to) an innovation number; the same structural mutation in the same
//     generation (or the whole run, a parameter) gets the same number. Splitting
//     the same connection gets the same new node id and the same two numbers.
//  3. Crossover (4.3.2, figure 4.4): genes aligned by innovation number.
//  4. Distance (equation 4.6): delta = c1 E / N + c2 D / N + c3 Wbar.
//  5. Mutation (4.3.4): weights (perturb / replace), add connection, add node.
//  6. Decoding: enabled connection genes become RTNN links.
//
// The shared parts — LinkGene and decodeLinks() — are used by ONE-NEAT too.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "ann/rtnn.h"
#include "annevo/rng.h"
#include "evo/algorithm.h"

namespace evo {

// A link gene as both NEAT and ONE-NEAT know it.
struct LinkGene {
  int from = 0;          // source neuron id (input or hidden; RTNN rule R2: never an output)
  int to = 0;            // target neuron id (output or hidden; R1: never an input)
  double weight = 0.0;
  bool enabled = true;   // disabled genes are inherited but not expressed
};

// NEAT connection gene: a link gene with its historical marking.
struct ConnectionGene : LinkGene {
  std::int64_t innovation = 0;
};

struct NodeGene {
  int id = 0;
  ann::NeuronType type = ann::NeuronType::Hidden;
};

// A NEAT genome. Invariants (checkNeatGenome): nodes hold every input and
// output of the problem once, then hidden nodes in ascending id order; genes are
// in strictly ascending innovation order; no two genes share (from, to); every
// gene's endpoints are nodes, `to` is no input and `from` no output.
struct NeatGenome {
  std::vector<NodeGene> nodes;
  std::vector<ConnectionGene> genes;

  bool hasNode(int id) const;
  std::vector<int> hiddenIds() const;
};

// Run-wide record of innovations (4.3.2). Link numbers are keyed by (from, to),
// node splits by the innovation of the split connection.
class InnovationRecord {
 public:
  // `firstHiddenId`: the id of the first hidden neuron (inputs + outputs);
  // `firstInnovation`: the next innovation number to hand out.
  InnovationRecord(int firstHiddenId = 0, std::int64_t firstInnovation = 1)
      : nextNode_(firstHiddenId), nextInnovation_(firstInnovation) {}

  // The innovation number of link from -> to: the recorded one if this link
  // was already created since the last forgetMutations(), else a new one.
  std::int64_t link(int from, int to);

  struct Split {
    int node = 0;                  // the new hidden node's id
    std::int64_t inInnovation = 0;   // from -> node
    std::int64_t outInnovation = 0;  // node -> to
  };
  // The split of connection `innovation` (from -> to). A genome that already
  // holds the recorded node (it split that connection before and re-enabled
  // it) must ask for freshSplit() instead.
  Split split(std::int64_t innovation, int from, int to);
  Split freshSplit(int from, int to);
  // A new hidden node id, for a node no split made (a received network's).
  int freshNode() { return nextNode_++; }

  // Start of a new generation when innovations are remembered per generation
  // (the NEAT paper); numbers handed out so far stay unique.
  void forgetMutations();

  std::int64_t nextInnovation() const { return nextInnovation_; }
  int nextNodeId() const { return nextNode_; }

  // Saved state: the counters and every remembered link and split.
  void save(annevo::StateWriter& out) const;
  void load(annevo::StateReader& in);

 private:
  int nextNode_;
  std::int64_t nextInnovation_;
  std::map<std::pair<int, int>, std::int64_t> links_;
  std::map<std::int64_t, Split> splits_;
};

// The minimal start (4.3): every input linked to every output, weights
// uniform in [-range, range]. Link (i, o) has innovation i * outputs + (o - in) + 1
// in every genome, so the record must start at inputs * outputs + 1.
NeatGenome minimalNeatGenome(const Problem& problem, double weightRange, annevo::Rng& rng);

// Empty if the genome satisfies the invariants above, else the first violation.
std::string checkNeatGenome(const NeatGenome& genome, const Problem& problem);

// Saved state: a genome, every field exact; the read one is checked
// (checkNeatGenome) and a UserError at the genome's byte if it fails.
void writeNeatGenome(annevo::StateWriter& out, const NeatGenome& genome);
NeatGenome readNeatGenome(annevo::StateReader& in, const Problem& problem);
// A link gene (endpoints, weight, enabled), for NEAT and ONE-NEAT.
void writeLinkGene(annevo::StateWriter& out, const LinkGene& gene);
LinkGene readLinkGene(annevo::StateReader& in);

struct NeatCrossoverConfig {
  double averageWeightsProbability = 0.4;  // chance a crossover averages matching weights (else picks one)
  double reenableProbability = 0.25;       // disabled in either parent -> enabled with this chance
};

// Crossover aligned by innovation number (4.3.2, figure 4.4). Matching genes:
// weight from either parent at random, or the average. Disjoint and excess
// genes from the fitter parent; at equal fitness each is taken with chance 1/2
// from whichever parent holds it. A gene (from, to) already taken is skipped.
NeatGenome neatCrossover(const NeatGenome& a, double fitnessA, const NeatGenome& b, double fitnessB,
                         const NeatCrossoverConfig& config, annevo::Rng& rng);

struct CompatibilityConfig {
  double c1 = 1.0;                  // excess genes
  double c2 = 1.0;                  // disjoint genes
  double c3 = 0.4;                  // average weight difference of matching genes
  std::size_t smallGenome = 20;     // N = 1 if both genomes have fewer genes than this
};

// Parts of equation 4.6 for two NEAT genomes.
struct GeneComparison {
  std::size_t excess = 0, disjoint = 0, matching = 0;
  double weightDifference = 0.0;  // mean |w_a - w_b| over matching genes (0 if none)
  double n = 1.0;                 // the normaliser N
};
GeneComparison compareNeatGenomes(const NeatGenome& a, const NeatGenome& b, std::size_t smallGenome);
double neatDistance(const NeatGenome& a, const NeatGenome& b, const CompatibilityConfig& config);

struct NeatMutationConfig {
  double weightMutationProbability = 0.8;  // a genome has its weights mutated
  double weightPerturbProbability = 0.9;   // per gene: perturbed (else replaced)
  double mutationPower = 2.5;              // perturbation and replacement drawn uniform in [-power, power]
  double weightCap = 8.0;                  // |weight| clipped to this
  double addNodeProbability = 0.03;
  double addLinkProbability = 0.05;
  bool allowRecurrent = true;              // add-link may close cycles (incl. self-loops)
  int addLinkTries = 20;                   // random (from, to) draws before add-link gives up
};

// Weight mutation: each gene perturbed by U(-power, power) with
// weightPerturbProbability, else replaced by U(-power, power); clipped.
void mutateNeatWeights(NeatGenome& genome, const NeatMutationConfig& config, annevo::Rng& rng);
// Add connection (4.3.4): a random absent link between two nodes (from: input
// or hidden; to: output or hidden); feed-forward only unless allowRecurrent.
// Weight U(-power, power). Returns false if no link was found in addLinkTries.
bool mutateNeatAddLink(NeatGenome& genome, InnovationRecord& record, const NeatMutationConfig& config,
                       annevo::Rng& rng);
// Add node (4.3.4): splits a random enabled connection a -> b: it is disabled,
// a -> new gets weight 1, new -> b the old weight. False if nothing to split.
bool mutateNeatAddNode(NeatGenome& genome, InnovationRecord& record, annevo::Rng& rng);
// One offspring's mutation, as Stanley's NEAT does it: add node with its
// probability, else add link with its probability, else (with
// weightMutationProbability) the weights.
void mutateNeat(NeatGenome& genome, InnovationRecord& record, const NeatMutationConfig& config,
                annevo::Rng& rng);

// Decoder shared by NEAT and ONE-NEAT: an RTNN with the problem's inputs and
// outputs, one hidden neuron per id in `hidden` (in that order, activation
// common.hiddenActivation, threshold 0), and one link per enabled gene with
// weight x weightScale (weightScale 4.9 with sigmoid neurons equals NEAT's
// steepened sigmoid 1 / (1 + e^{-4.9 x})).
ann::RTNN decodeLinks(const Problem& problem, const CommonConfig& common, const std::vector<int>& hidden,
                      const std::vector<LinkGene>& genes, double weightScale);
ann::RTNN decodeNeatGenome(const NeatGenome& genome, const Problem& problem, const CommonConfig& common,
                           double weightScale);

}  // namespace evo
