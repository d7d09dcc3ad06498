// evo::AbstractGnarl, GnarlClassic, GnarlIsland — GNARL (thesis 4.2, 5.3.2;
// Angeline, Saunders & Pollack 1994, "An evolutionary algorithm that
// constructs recurrent neural networks").
//
// GNARL evolves RTNNs directly (no genotype), by mutation only:
//  1. randomNet() (thesis 4.2.1): hidden count from [MinHidden, MaxHidden],
//     link count from [MinLinks, MaxLinks] (capped by the links R1-R3 allow),
//     endpoints uniformly among the pairs R1-R3 allow.
//  2. mutate() (thesis 4.2.2), with the parent's temperature
//         T   = 1 - f / fmax                            (eq. 4.2)
//         T^  = U(0,1) T                                (eq. 4.3)
//     in the thesis's order:
//       a. remove neurons   b. remove links (minus those removed with the
//       neurons)   c. every weight w += N(0, alpha T^) (eq. 4.4, alpha T^ a
//       variance as in the paper)   d. add links (weight 0; start and end may
//       be the same neuron)   e. add neurons (unconnected).
//     Each structural type (a, b, d, e) is carried out with probability
//     LikelihoodParam and then makes Dmin + floor(U(0,1) T^ (Dmax - Dmin))
//     changes (eq. 4.5). docs/gnarl.md gives the reasons for each reading.
//  3. Selection: GnarlClassic per generation (best half survive, each makes
//     one mutated offspring), GnarlIsland after every evaluation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ann/rtnn.h"
#include "annevo/params.h"
#include "annevo/rng.h"
#include "evo/algorithm.h"
#include "evo/factory.h"

namespace evo {

// The GNARL parameters (thesis tables 6.1 and 6.6), besides CommonConfig.
struct GnarlConfig {
  // Initial networks (thesis 4.2.1). Defaults: the setting of thesis 6.1.2's
  // population sweep (2-4 hidden neurons, 6-12 links).
  int minHidden = 2;
  int maxHidden = 4;
  int minLinks = 6;
  int maxLinks = 12;
  // Structural mutation bounds Dmin/Dmax of eq. 4.5 (thesis table 6.6).
  int minNeuronsRemove = 1;
  int maxNeuronsRemove = 3;
  int minLinksRemove = 1;
  int maxLinksRemove = 5;
  int minLinksAdd = 1;
  int maxLinksAdd = 5;
  int minNeuronsAdd = 1;
  int maxNeuronsAdd = 3;
  // Probability that one structural mutation type is carried out in a
  // mutation (thesis table 6.6 LikelihoodParam; docs/gnarl.md).
  double likelihood = 0.2;
  // Proportionality constant alpha of eq. 4.4 (table 6.6).
  double alpha = 1.0;
  // fmax of eq. 4.2 (table 6.6 MaxFitness: the pole task's 100,000 steps).
  double maxFitness = 100000.0;

  // The declarations of the parameters above plus CommonConfig::specs(), with
  // the thesis's defaults and ranges.
  static std::vector<ParamSpec> specs();
  // Reads a checked ParamSet. MaxFitness, when not given, is the problem's
  // maxFitness if finite (else table 6.6's 100,000). Throws UserError (naming
  // `context`) for Min > Max pairs.
  static GnarlConfig from(const ParamSet& params, const Problem& problem, const std::string& context);
  // Throws annevo::UserError naming both parameters of a pair with Min > Max,
  // or a bad likelihood/alpha/maxFitness.
  void validate(const std::string& context) const;
};

// The five steps of one mutation, for an observer (tests, traces).
enum class GnarlOp { RemoveNeuron, RemoveLink, ModifyWeight, AddLink, AddNeuron };

struct GnarlEvent {
  GnarlOp op = GnarlOp::ModifyWeight;
  int neuron = -1;  // RemoveNeuron/AddNeuron: the neuron's id
  int from = -1;    // link operations: the link's endpoints
  int to = -1;
  double weight = 0.0;  // ModifyWeight: the new weight; AddLink: 0
};
using GnarlObserver = std::function<void(const GnarlEvent&)>;

// What one mutate() did.
struct MutationReport {
  double temperature = 0.0;    // T of eq. 4.2
  double instantaneous = 0.0;  // T^ of eq. 4.3
  // Counts drawn from eq. 4.5 (0 for a type skipped by LikelihoodParam).
  std::size_t plannedNeuronsRemove = 0;
  std::size_t plannedLinksRemove = 0;
  std::size_t plannedLinksAdd = 0;
  std::size_t plannedNeuronsAdd = 0;
  // Changes made (capped by what the network allows).
  std::size_t neuronsRemoved = 0;
  std::size_t linksRemovedWithNeurons = 0;  // counted against plannedLinksRemove
  std::size_t linksRemoved = 0;             // removed by step b alone
  std::size_t weightsModified = 0;
  std::size_t linksAdded = 0;
  std::size_t neuronsAdded = 0;
};

// GNARL's network operators (thesis 5.3.2 AbstractGnarl methods), usable
// without an algorithm. Every random draw comes from the Rng passed in.
class GnarlMutator {
 public:
  GnarlMutator(GnarlConfig config, std::size_t inputs, std::size_t outputs, ann::Activation hiddenActivation,
               ann::Activation outputActivation);

  const GnarlConfig& config() const { return config_; }

  // Thesis 4.2.1. Initial weights are U(-1, 1), thresholds 0.
  ann::RTNN randomNet(annevo::Rng& rng) const;

  // T = 1 - f/fmax, clamped to [0, 1] (eq. 4.2).
  double temperature(double fitness) const;
  // Dmin + floor(U(0,1) tHat (Dmax - Dmin)) (eq. 4.5); one uniform draw.
  static std::size_t structuralCount(int dmin, int dmax, double tHat, annevo::Rng& rng);
  // The number of links R1-R3 allow in `net`: (inputs + hidden) x (outputs + hidden).
  static std::size_t possibleLinks(const ann::RTNN& net);

  // Thesis 4.2.2 / 5.3.2 mutate(), for a network whose parent scored `fitness`.
  MutationReport mutate(ann::RTNN& net, double fitness, annevo::Rng& rng, const GnarlObserver& observer = {}) const;

  // The single operators (thesis 5.3.2). Each returns what it did.
  // Removes up to n hidden neurons chosen uniformly; returns the links removed with them.
  std::size_t removeNeurons(ann::RTNN& net, std::size_t n, annevo::Rng& rng, std::size_t& removed,
                            const GnarlObserver& observer = {}) const;
  // Removes up to n links chosen uniformly; returns how many.
  std::size_t removeLinks(ann::RTNN& net, std::size_t n, annevo::Rng& rng, const GnarlObserver& observer = {}) const;
  // w += N(0, variance alpha tHat) for every weight (eq. 4.4); returns how many.
  std::size_t modifyWeights(ann::RTNN& net, double tHat, annevo::Rng& rng, const GnarlObserver& observer = {}) const;
  // Adds up to n links of weight 0 between pairs without a link (uniform among
  // the pairs R1-R3 allow; self-loops included); returns how many.
  std::size_t addLinks(ann::RTNN& net, std::size_t n, annevo::Rng& rng, const GnarlObserver& observer = {}) const;
  // Adds n unconnected hidden neurons (hidden activation, threshold 0).
  std::size_t addNeurons(ann::RTNN& net, std::size_t n, const GnarlObserver& observer = {}) const;

 private:
  GnarlConfig config_;
  std::size_t inputs_;
  std::size_t outputs_;
  ann::Activation hiddenActivation_;
  ann::Activation outputActivation_;
};

// Thesis 5.3.2 AbstractGnarl: the population and the shared operators.
class AbstractGnarl : public AbstractEvolutionAlgorithm {
 public:
  // Thesis 5.3.2 "pop": a network and the fitness it carries: the fitness of
  // its own last evaluation, or (for an offspring not yet evaluated, island
  // variant) the fitness of the evaluation it was bred from; nullopt for a
  // network that has none yet.
  struct Member {
    ann::RTNN net;
    std::optional<double> fitness;
  };

  AbstractGnarl(Problem problem, CommonConfig common, GnarlConfig config, std::uint64_t seed);

  const GnarlConfig& config() const { return mutator_.config(); }
  const GnarlMutator& mutator() const { return mutator_; }
  const std::deque<Member>& population() const { return pop_; }
  // Called for every step of every mutation (tests, traces); empty: none.
  void setObserver(GnarlObserver observer) { observer_ = std::move(observer); }
  // The first member of the initial population becomes `net` (the others stay
  // random), so a saved controller competes from the first generation on.
  bool seedWith(const ann::RTNN& net) override;

 protected:
  ann::RTNN randomNet() { return mutator_.randomNet(rng()); }
  MutationReport mutate(ann::RTNN& net, double fitness) { return mutator_.mutate(net, fitness, rng(), observer_); }
  void fillRandom();  // pop_ = PopulationSize random networks without fitness
  // Networks received from other robots, waiting for the next selection,
  // each carrying its sender's fitness (at most PopulationSize).
  bool doReceive(const ann::RTNN& net, double senderFitness, std::uint64_t age) override;
  // The population and the inbox, for doSaveState/doLoadState.
  void saveMembers(annevo::StateWriter& out) const;
  void loadMembers(annevo::StateReader& in);

  std::deque<Member> pop_;
  std::vector<Member> inbox_;

 private:
  GnarlMutator mutator_;
  GnarlObserver observer_;
};

// GNARL as in the paper: a generation is evaluated, the best half are the
// parents; they survive into the next generation with their fitness, and each
// of the best makes one mutated offspring to fill the other half. ask()
// returns the members without a fitness: the whole first generation, then the
// offspring of each generation (survivors are not evaluated again).
// Received networks (receive()) are candidate parents: at the next selection
// they are ranked with the generation, carrying their sender's fitness; those
// in the best half survive and breed like any parent.
class GnarlClassic final : public AbstractGnarl {
 public:
  using AbstractGnarl::AbstractGnarl;
  std::string name() const override { return "gnarl-classic"; }
  // The first generation evaluates all PopulationSize members, every later
  // one only its floor(PopulationSize / 2) offspring.
  EvaluationRange evaluationsAfter(std::size_t generations) const override {
    return fixedGenerations(generations, common().populationSize, common().populationSize / 2);
  }

 protected:
  void doInit() override;
  std::vector<ann::RTNN> doAsk() override;
  bool doTell(std::span<const double> fitness) override;
  // The population, the inbox and the members of the batch handed out.
  void doSaveState(annevo::StateWriter& out) const override;
  void doLoadState(annevo::StateReader& in) override;

 private:
  std::vector<std::size_t> pending_;  // population indices of the last ask()
};

// Thesis 5.3.2 GnarlIsland: selection after every evaluation. ask() returns
// the first member; tell(): the evaluated network is mutated and put at the
// end (carrying its fitness), the member with the lowest fitness (if any
// member has one) is deleted, and a mutated clone of the evaluated network
// (carrying the same fitness) is put at the end. One "generation" counts
// PopulationSize evaluations.
// Received networks (receive()) are migrants (the island model): after the
// next evaluation's selection each one replaces the member with the lowest
// fitness and goes to the front of the queue carrying its sender's fitness,
// so it is the next network this island evaluates.
class GnarlIsland final : public AbstractGnarl {
 public:
  // keepEvaluated (parameter KeepEvaluated, default false = the thesis's
  // text): the evaluated network itself, unmutated, goes back to the end of
  // the population instead of a mutant of it (docs/gnarl.md).
  GnarlIsland(const Problem& problem, const CommonConfig& common, const GnarlConfig& config, std::uint64_t seed,
              bool keepEvaluated = false)
      : AbstractGnarl(problem, common, config, seed), keepEvaluated_(keepEvaluated) {}
  std::string name() const override { return "gnarl-island"; }
  // A generation is PopulationSize evaluations (batches of one).
  EvaluationRange evaluationsAfter(std::size_t generations) const override {
    return fixedGenerations(generations, common().populationSize, common().populationSize);
  }

 protected:
  void doInit() override;
  std::vector<ann::RTNN> doAsk() override;
  bool doTell(std::span<const double> fitness) override;
  // The population, the inbox and the evaluations into the generation.
  void doSaveState(annevo::StateWriter& out) const override;
  void doLoadState(annevo::StateReader& in) override;

 private:
  bool keepEvaluated_ = false;
  std::size_t sinceGeneration_ = 0;
};

}  // namespace evo
