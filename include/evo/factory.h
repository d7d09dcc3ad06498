// evo::EvolutionAlgorithmFactory — algorithms by name plus their parameters
// (thesis 5.3.3: RobotController asks the factory for its algorithm).
//
// Names: random-search, gnarl-classic, gnarl-island, eant, neat, one-neat,
// cma-es, cosyne.
// Each algorithm declares its parameters (ParamSpec) with the thesis's
// defaults. The way in (docs/evolution-framework.md):
//  1. the entry point (a scenario's <Controller>, --param flags, an experiment
//     file) parses the text once: parseParams(info.params, text, origin);
//  2. AlgorithmSetup(info, params, problem) reads the ParamSet into the
//     algorithm's config structs and checks combinations (UserError);
//  3. setup.make(seed) builds and init()s one run's algorithm, as often as
//     needed, and cannot fail.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "annevo/params.h"
#include "evo/algorithm.h"

namespace evo {

// Builds one run's algorithm from checked configs (captured by configure).
using AlgorithmMaker = std::function<std::unique_ptr<AbstractEvolutionAlgorithm>(std::uint64_t seed)>;

struct AlgorithmInfo {
  std::string name;
  std::string description;        // one line
  std::vector<ParamSpec> params;  // including CommonConfig::specs()
  // Reads a ParamSet of `params` into the algorithm's config structs for
  // `problem`, checks combinations (UserError), and returns the maker.
  std::function<AlgorithmMaker(const Problem&, const ParamSet&)> configure;
};

// A checked choice of algorithm, parameters and problem (step 2 above).
class AlgorithmSetup {
 public:
  AlgorithmSetup(const AlgorithmInfo& info, ParamSet params, const Problem& problem);

  // Steps 1 and 2 from text; `origin` names where the text came from.
  static AlgorithmSetup fromText(const std::string& algorithm, const ParamMap& params, const Problem& problem,
                                 const annevo::ParamOrigin& origin);

  // Step 3: a new algorithm with its initial population (and its
  // parameterText(), the values of params(), for saved states).
  std::unique_ptr<AbstractEvolutionAlgorithm> make(std::uint64_t seed) const;

  const AlgorithmInfo& info() const { return *info_; }
  const std::string& name() const { return info_->name; }
  const ParamSet& params() const { return params_; }
  const Problem& problem() const { return problem_; }

 private:
  const AlgorithmInfo* info_;
  ParamSet params_;
  Problem problem_;
  AlgorithmMaker maker_;
};

class EvolutionAlgorithmFactory {
 public:
  // Every built-in algorithm, in a fixed order.
  static const std::vector<AlgorithmInfo>& algorithms();
  // Info by name; throws UserError listing the known names if there is none.
  static const AlgorithmInfo& info(const std::string& name);
  // The thesis's getEvolutionAlgorithm(): parses and checks params, builds,
  // calls init() (AlgorithmSetup::fromText(...).make(seed)).
  static std::unique_ptr<AbstractEvolutionAlgorithm> getEvolutionAlgorithm(const std::string& name,
                                                                           const ParamMap& params,
                                                                           const Problem& problem, std::uint64_t seed);
};

// Each algorithm's registration, defined beside its implementation.
AlgorithmInfo randomSearchInfo();
AlgorithmInfo gnarlClassicInfo();
AlgorithmInfo gnarlIslandInfo();
AlgorithmInfo eantInfo();
AlgorithmInfo neatInfo();
AlgorithmInfo oneNeatInfo();
AlgorithmInfo cmaNeuroEsInfo();
AlgorithmInfo cosyneInfo();

}  // namespace evo
