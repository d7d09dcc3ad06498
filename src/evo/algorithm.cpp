// The online interface on top of the batch interface (include/evo/algorithm.h).
#include "evo/algorithm.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "annevo/number_text.h"
#include "evo/state_util.h"

namespace evo {

std::vector<ParamSpec> CommonConfig::specs(long long defaultPopulation) {
  const std::vector<std::string> acts = {"linear", "sigmoid", "tanh", "binary"};
  return {
      ParamSpec::integer("PopulationSize", defaultPopulation, 1, 1000000, "networks per generation (thesis table 6.1)"),
      ParamSpec::choice("HiddenActivation", "linear", acts, "activation of hidden neurons (thesis table 6.1)"),
      ParamSpec::choice("OutputActivation", "linear", acts, "activation of output neurons (thesis table 6.1)"),
  };
}

CommonConfig CommonConfig::from(const ParamSet& params) {
  CommonConfig c;
  c.populationSize = static_cast<std::size_t>(params.getInt("PopulationSize"));
  c.hiddenActivation = *ann::parseActivation(params.getString("HiddenActivation"));
  c.outputActivation = *ann::parseActivation(params.getString("OutputActivation"));
  return c;
}

void AbstractEvolutionAlgorithm::init() {
  pending_.clear();
  awaitingTell_ = false;
  generation_ = 0;
  evaluations_ = 0;
  bestFitness_.reset();
  best_.reset();
  onlineFitness_.clear();
  onlineNext_ = 0;
  onlineOutstanding_ = false;
  received_ = 0;
  doInit();
  initialised_ = true;
}

std::vector<ann::RTNN> AbstractEvolutionAlgorithm::ask() {
  if (!initialised_) throw std::logic_error(name() + ": ask() before init()");
  if (awaitingTell_) throw std::logic_error(name() + ": ask() twice without tell()");
  pending_ = doAsk();
  assert(!pending_.empty());
  awaitingTell_ = true;
  return pending_;
}

void AbstractEvolutionAlgorithm::tell(std::span<const double> fitness) {
  if (!awaitingTell_) throw std::logic_error(name() + ": tell() without ask()");
  if (fitness.size() != pending_.size())
    throw std::logic_error(name() + ": tell() got " + std::to_string(fitness.size()) + " fitnesses for " +
                           std::to_string(pending_.size()) + " networks");
  for (std::size_t i = 0; i < fitness.size(); ++i) {
    // A NaN would never be beaten and would poison every selection scheme: a
    // task must map a diverged evaluation to a number (STYLE.md 6).
    if (std::isnan(fitness[i]))
      throw std::logic_error(name() + ": tell() got a NaN fitness for network " + std::to_string(i));
  }
  for (std::size_t i = 0; i < fitness.size(); ++i) {
    if (!bestFitness_ || fitness[i] > *bestFitness_) {
      bestFitness_ = fitness[i];
      best_ = pending_[i];
    }
  }
  evaluations_ += fitness.size();
  awaitingTell_ = false;
  if (doTell(fitness)) ++generation_;
}

bool AbstractEvolutionAlgorithm::receive(const ann::RTNN& net, double senderFitness, std::uint64_t age) {
  if (!initialised_ || std::isnan(senderFitness)) return false;
  if (net.incount() != problem_.inputs || net.outcount() != problem_.outputs) return false;
  if (!net.checkInvariants().empty()) return false;
  if (!doReceive(net, senderFitness, age)) return false;
  ++received_;
  return true;
}

const ann::RTNN& AbstractEvolutionAlgorithm::nextRtnn(double fitnessOfLast) {
  if (!initialised_) throw std::logic_error(name() + ": nextRtnn() before init()");
  if (onlineOutstanding_) {
    onlineFitness_.push_back(fitnessOfLast);
    onlineOutstanding_ = false;
    if (onlineFitness_.size() == pending_.size()) {
      tell(onlineFitness_);
      onlineFitness_.clear();
      onlineNext_ = 0;
    }
  }
  if (!awaitingTell_) {
    ask();
    onlineNext_ = 0;
    onlineFitness_.clear();
  }
  onlineOutstanding_ = true;
  return pending_[onlineNext_++];
}

// --- saved state ---------------------------------------------------------------

namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The first line of `a` that `b` does not have (empty if none).
std::string firstMissing(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  for (const std::string& line : a)
    if (std::find(b.begin(), b.end(), line) == b.end()) return line;
  return {};
}

}  // namespace

void AbstractEvolutionAlgorithm::saveState(annevo::StateWriter& out) const {
  if (!initialised_) throw std::logic_error(name() + ": saveState() before init()");
  // 1. What the state belongs to.
  out.tag("algorithm");
  out.str(name());
  out.u64(seed_);
  out.count(problem_.inputs);
  out.count(problem_.outputs);
  out.f64(problem_.maxFitness);
  out.count(common_.populationSize);
  out.u64(static_cast<std::uint64_t>(common_.hiddenActivation));
  out.u64(static_cast<std::uint64_t>(common_.outputActivation));
  out.str(parameterText_);
  // 2. The base's fields.
  out.tag("base");
  out.boolean(initialised_);
  out.rng(rng_);
  state::writeNets(out, pending_);
  out.boolean(awaitingTell_);
  out.u64(generation_);
  out.u64(evaluations_);
  state::writeOptional(out, bestFitness_);
  out.boolean(best_.has_value());
  if (best_) ann::writeRtnn(out, *best_);
  out.u64(received_);
  state::writeF64s(out, onlineFitness_);
  out.u64(onlineNext_);
  out.boolean(onlineOutstanding_);
  // 3. The algorithm's own.
  out.tag(name());
  doSaveState(out);
  out.tag("end of algorithm");
}

void AbstractEvolutionAlgorithm::loadState(annevo::StateReader& in) {
  if (!initialised_) throw std::logic_error(name() + ": loadState() before init()");
  // 1. The same algorithm, seed, problem and parameters.
  in.tag("algorithm");
  std::size_t at = in.position();
  const std::string savedName = in.str();
  if (savedName != name()) in.failAt(at, "the state of algorithm " + name(), "the state of algorithm " + savedName);
  at = in.position();
  const std::uint64_t savedSeed = in.u64();
  if (savedSeed != seed_)
    in.failAt(at, "the state of a run with seed " + std::to_string(seed_),
              "the state of seed " + std::to_string(savedSeed));
  at = in.position();
  Problem saved;
  saved.inputs = in.u64();
  saved.outputs = in.u64();
  saved.maxFitness = in.f64();
  if (!(saved == problem_))
    in.failAt(at,
              "the state of a problem of " + std::to_string(problem_.inputs) + " inputs, " +
                  std::to_string(problem_.outputs) + " outputs and maximum fitness " +
                  annevo::numberText(problem_.maxFitness),
              std::to_string(saved.inputs) + " inputs, " + std::to_string(saved.outputs) +
                  " outputs and maximum fitness " + annevo::numberText(saved.maxFitness));
  at = in.position();
  const std::uint64_t population = in.u64();
  const std::uint64_t hidden = in.u64();
  const std::uint64_t output = in.u64();
  if (population != common_.populationSize || hidden != static_cast<std::uint64_t>(common_.hiddenActivation) ||
      output != static_cast<std::uint64_t>(common_.outputActivation))
    in.failAt(at,
              "the state of PopulationSize " + std::to_string(common_.populationSize) + ", HiddenActivation " +
                  std::string(ann::toString(common_.hiddenActivation)) + ", OutputActivation " +
                  std::string(ann::toString(common_.outputActivation)),
              "PopulationSize " + std::to_string(population) + ", activations " + std::to_string(hidden) + " and " +
                  std::to_string(output));
  at = in.position();
  const std::string savedParams = in.str();
  if (savedParams != parameterText_) {
    const std::vector<std::string> mine = lines(parameterText_), theirs = lines(savedParams);
    const std::string missing = firstMissing(mine, theirs);
    const std::string extra = firstMissing(theirs, mine);
    in.failAt(at, "the state of a run with " + (missing.empty() ? "other parameters" : "parameter " + missing),
              extra.empty() ? std::string("a state without it") : "a state with " + extra);
  }

  // 2. The base's fields.
  in.tag("base");
  const bool initialised = in.boolean();
  if (!initialised) in.fail("the state of an initialised algorithm", "one saved before init()");
  annevo::Rng rng;
  in.rng(rng);
  std::vector<ann::RTNN> pending = state::readNets(in, problem_);
  at = in.position();
  const bool awaitingTell = in.boolean();
  if (awaitingTell && pending.empty()) in.failAt(at, "a batch handed out", "an empty batch");
  const std::uint64_t generation = in.u64();
  const std::uint64_t evaluations = in.u64();
  const std::optional<double> bestFitness = state::readOptional(in);
  std::optional<ann::RTNN> best;
  at = in.position();
  if (in.boolean()) best = state::readNet(in, problem_);
  if (best.has_value() != bestFitness.has_value())
    in.failAt(at, "a best network exactly when there is a best fitness", best ? "a best network" : "none");
  const std::uint64_t received = in.u64();
  at = in.position();
  std::vector<double> onlineFitness = state::readF64s(in);
  const std::size_t onlineNext = state::readIndex(in, pending.size() + 1, "the position in the online batch");
  const bool onlineOutstanding = in.boolean();
  // nextRtnn() leaves a network outstanding, the fitnesses of those before it
  // in the batch reported; otherwise no online batch is under way.
  const bool onlineConsistent = onlineOutstanding
                                    ? awaitingTell && onlineNext >= 1 && onlineFitness.size() == onlineNext - 1
                                    : onlineNext == 0 && onlineFitness.empty();
  if (!onlineConsistent ||
      std::any_of(onlineFitness.begin(), onlineFitness.end(), [](double f) { return std::isnan(f); }))
    in.failAt(at, "an online batch position consistent with the batch handed out",
              std::to_string(onlineFitness.size()) + " fitnesses, position " + std::to_string(onlineNext) + " of " +
                  std::to_string(pending.size()) + (onlineOutstanding ? ", a network outstanding" : ""));

  // The algorithm's own fields, read with the base's in place (so that
  // doLoadState can check them against handedOut()).
  rng_ = rng;
  initialised_ = initialised;
  pending_ = std::move(pending);
  awaitingTell_ = awaitingTell;
  generation_ = static_cast<std::size_t>(generation);
  evaluations_ = evaluations;
  bestFitness_ = bestFitness;
  best_ = std::move(best);
  received_ = received;
  onlineFitness_ = std::move(onlineFitness);
  onlineNext_ = onlineNext;
  onlineOutstanding_ = onlineOutstanding;
  in.tag(name());
  doLoadState(in);
  in.tag("end of algorithm");
}

std::uint64_t saturatingAdd(std::uint64_t a, std::uint64_t b) {
  return a > std::numeric_limits<std::uint64_t>::max() - b ? std::numeric_limits<std::uint64_t>::max() : a + b;
}

std::uint64_t saturatingMul(std::uint64_t a, std::uint64_t b) {
  return b != 0 && a > std::numeric_limits<std::uint64_t>::max() / b ? std::numeric_limits<std::uint64_t>::max()
                                                                     : a * b;
}

AbstractEvolutionAlgorithm::EvaluationRange fixedGenerations(std::size_t generations, std::uint64_t first,
                                                             std::uint64_t later) {
  const std::uint64_t n = generations == 0 ? 0 : saturatingAdd(first, saturatingMul(generations - 1, later));
  return {n, n};
}

}  // namespace evo
