// The online interface on top of the batch interface (include/evo/algorithm.h).
#include "evo/algorithm.h"

#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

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
