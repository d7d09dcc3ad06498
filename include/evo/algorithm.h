// evo::AbstractEvolutionAlgorithm — the base of every algorithm (thesis 5.3.2).
//
// Two ways to drive an algorithm, one sequence of results (DESIGN.md):
//  1. batch:  ask() returns the networks to evaluate next (a generation, or a
//     batch of one for steady-state algorithms such as GNARL island);
//     tell(fitnesses) reports their fitnesses in the same order. Networks of
//     one batch may be evaluated in parallel.
//  2. online (the thesis's): nextRtnn(fitnessOfLast) hands out one network
//     after another to a robot. It is implemented here, once, on top of
//     ask()/tell(), so for one seed both interfaces give the same run.
//
// Every random draw of an algorithm comes from rng(), seeded by the run
// (STYLE.md 3). Fitness is maximised.
//
// Saved state (checkpoints, docs/checkpoints.md "Algorithm state"):
// saveState() writes everything the run's future depends on — the generator,
// the counters, the best network, the batch handed out and how far the online
// interface is into it, the networks waiting from receive(), the population —
// so that loadState() into a new algorithm of the same setup continues
// exactly as the saved one would have.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ann/rtnn.h"
#include "annevo/params.h"
#include "annevo/rng.h"
#include "annevo/state_io.h"

namespace evo {

// Parameters come from the one parameter layer (include/annevo/params.h).
using annevo::ParamMap;
using annevo::ParamSet;
using annevo::ParamSpec;
using annevo::ParamType;

// What the task needs of the networks; fixed for a run.
struct Problem {
  std::size_t inputs = 3;  // thesis table 6.1
  std::size_t outputs = 1;
  // The largest fitness the task can give (thesis fmax, e.g. GNARL's
  // temperature); infinity if unbounded.
  double maxFitness = std::numeric_limits<double>::infinity();

  bool operator==(const Problem&) const = default;
};

// Parameters every algorithm has (thesis 5.3.2, table 6.1).
struct CommonConfig {
  std::size_t populationSize = 250;
  ann::Activation hiddenActivation = ann::Activation::Linear;
  ann::Activation outputActivation = ann::Activation::Linear;

  // The declarations of PopulationSize, HiddenActivation, OutputActivation.
  static std::vector<ParamSpec> specs(long long defaultPopulation = 250);
  static CommonConfig from(const ParamSet& params);
  // This config with another population size (algorithms that derive it).
  CommonConfig withPopulation(std::size_t size) const {
    CommonConfig c = *this;
    c.populationSize = size;
    return c;
  }
};

class AbstractEvolutionAlgorithm {
 public:
  AbstractEvolutionAlgorithm(Problem problem, CommonConfig common, std::uint64_t seed)
      : problem_(problem), common_(common), rng_(seed), seed_(seed) {}
  virtual ~AbstractEvolutionAlgorithm() = default;
  AbstractEvolutionAlgorithm(const AbstractEvolutionAlgorithm&) = delete;
  AbstractEvolutionAlgorithm& operator=(const AbstractEvolutionAlgorithm&) = delete;

  // Registered name, e.g. "gnarl-classic".
  virtual std::string name() const = 0;

  // Must be called before use: creates the initial population. Calling it
  // again restarts the run from the current generator state.
  void init();

  // --- batch interface ---------------------------------------------------------
  // The networks to evaluate next. Must be followed by tell() before the next ask().
  std::vector<ann::RTNN> ask();
  // Fitnesses of the networks of the last ask(), in order.
  void tell(std::span<const double> fitness);

  // --- online interface (thesis nextRtnn) ---------------------------------------
  // Reports the fitness of the network handed out by the previous call (ignored
  // on the first call after init()) and returns the next network to evaluate.
  const ann::RTNN& nextRtnn(double fitnessOfLast);

  // --- seeding (added for the robot controllers, issue 8) ---------------------------
  // Puts `net` (inputs/outputs of problem()) into the initial population, e.g.
  // a saved controller to continue evolving from. Call right after init(),
  // before the first ask()/nextRtnn(). Returns false (and changes nothing) for
  // algorithms that do not accept an initial network.
  virtual bool seedWith(const ann::RTNN& net) {
    (void)net;
    return false;
  }

  // --- receiving a network from another robot (docs/swarm-evolution.md) -------
  // Offers `net`, a network another robot evaluated: `senderFitness` is the
  // fitness the sender measured for it, `age` how many evaluations the sender
  // had made when it sent it. Returns whether this algorithm took it; what a
  // taken network becomes is the algorithm's own (island GNARL: a migrant;
  // classic GNARL and EANT: a candidate parent; NEAT and ONE-NEAT: a member
  // speciated into the next generation; the others refuse). A taken network
  // enters at the algorithm's next selection (the next tell()), never the batch
  // already handed out, and taking it draws no random number: a run stays a
  // function of its seed and of what it received. Refused, with nothing
  // changed: a network whose inputs/outputs are not problem()'s, or that breaks
  // the RTNN invariants, a NaN fitness, a call before init(), and networks
  // beyond PopulationSize waiting for the same selection.
  bool receive(const ann::RTNN& net, double senderFitness, std::uint64_t age);
  // The networks of the last ask() while they await tell() (empty otherwise):
  // after loadState(), the batch the saved algorithm had handed out.
  std::span<const ann::RTNN> handedOut() const {
    return awaitingTell_ ? std::span<const ann::RTNN>(pending_) : std::span<const ann::RTNN>();
  }
  // Networks taken by receive() since init().
  std::uint64_t receivedCount() const { return received_; }

  // --- saved state (checkpoints) -----------------------------------------------------
  // Writes the whole state: first the algorithm's name, seed, problem, common
  // parameters and parameterText() (checked by loadState), then the base's
  // fields, then the algorithm's own (doSaveState). Allowed at any moment,
  // also between ask() and tell() and in the middle of an online batch (not
  // before init(): std::logic_error, as loadState() before init()).
  void saveState(annevo::StateWriter& out) const;
  // Call on an algorithm built like the saved one — same algorithm, problem,
  // parameters and seed — after init() (AlgorithmSetup::make(seed) builds and
  // init()s it): replaces every field with the saved ones, so that every later
  // ask(), tell(), nextRtnn() and receive() behaves as it would have on the
  // saved algorithm (the same networks, bit for bit, and the same random
  // draws). Throws annevo::UserError naming in.source() and the byte for a
  // state of another algorithm, seed, problem or parameters (the message names
  // what differs), and for truncated or corrupt bytes. After a throw the
  // algorithm may hold part of the saved state: build a new one.
  void loadState(annevo::StateReader& in);
  // The parameters this algorithm was built with, as "Name=value" lines
  // (AlgorithmSetup::make sets them from its ParamSet; empty for an algorithm
  // built directly). Saved, and compared by loadState().
  void setParameterText(std::string text) { parameterText_ = std::move(text); }
  const std::string& parameterText() const { return parameterText_; }
  std::uint64_t seed() const { return seed_; }

  // --- progress ------------------------------------------------------------------
  std::size_t generation() const { return generation_; }      // completed generations
  std::uint64_t evaluations() const { return evaluations_; }  // fitnesses told so far
  // Best network evaluated so far and its fitness (nullopt before any tell()).
  std::optional<double> bestFitness() const { return bestFitness_; }
  const ann::RTNN* best() const { return best_ ? &*best_ : nullptr; }

  const Problem& problem() const { return problem_; }
  const CommonConfig& common() const { return common_; }

  // --- counting (for checking stored runs: annevo experiment --reuse) ------------
  // The fewest and the most networks told when exactly `generations`
  // generations are complete, as the algorithm's population model allows for
  // this configuration (docs/experiments.md, "--reuse"). Exact where batch
  // sizes are fixed; bounds where they depend on the run. Saturates at the
  // largest std::uint64_t.
  struct EvaluationRange {
    std::uint64_t min = 0, max = 0;
  };
  virtual EvaluationRange evaluationsAfter(std::size_t generations) const = 0;

 protected:
  // Implementations: create the initial population.
  virtual void doInit() = 0;
  // Implementations: the networks of the next batch (at least one).
  virtual std::vector<ann::RTNN> doAsk() = 0;
  // Implementations: take the fitnesses of the last batch (same order), and
  // select / reproduce as the algorithm says. Return true if a generation was
  // completed by this call (for generation()).
  virtual bool doTell(std::span<const double> fitness) = 0;
  // Implementations that take networks from other robots: keep `net` for the
  // next doTell() (no random draws here) and return true; the default refuses.
  // receive() has checked the shape, the invariants and the fitness.
  virtual bool doReceive(const ann::RTNN& net, double senderFitness, std::uint64_t age) {
    (void)net, (void)senderFitness, (void)age;
    return false;
  }

  // Implementations: write / read the algorithm's own state (the population,
  // the networks waiting from receive(), strategies, counters). doLoadState()
  // reads exactly what doSaveState() wrote, checks it (in.fail() for values
  // no run can produce) and replaces the fields; the base has read its own
  // fields already (rng() is the saved generator, handedOut() the saved batch).
  virtual void doSaveState(annevo::StateWriter& out) const = 0;
  virtual void doLoadState(annevo::StateReader& in) = 0;

  annevo::Rng& rng() { return rng_; }

 private:
  Problem problem_;
  CommonConfig common_;
  annevo::Rng rng_;
  std::uint64_t seed_ = 0;
  std::string parameterText_;

  bool initialised_ = false;
  std::vector<ann::RTNN> pending_;  // networks of the last ask()
  bool awaitingTell_ = false;
  std::size_t generation_ = 0;
  std::uint64_t evaluations_ = 0;
  std::optional<double> bestFitness_;
  std::optional<ann::RTNN> best_;
  std::uint64_t received_ = 0;

  // Online interface state: the current batch and how far into it we are.
  std::vector<double> onlineFitness_;
  std::size_t onlineNext_ = 0;
  bool onlineOutstanding_ = false;
};

// Saturating arithmetic for evaluationsAfter().
std::uint64_t saturatingAdd(std::uint64_t a, std::uint64_t b);
std::uint64_t saturatingMul(std::uint64_t a, std::uint64_t b);
// `generations` generations of `first` networks, then `later` networks each.
AbstractEvolutionAlgorithm::EvaluationRange fixedGenerations(std::size_t generations, std::uint64_t first,
                                                             std::uint64_t later);

}  // namespace evo
