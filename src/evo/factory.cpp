// The registry of built-in algorithms and AlgorithmSetup (include/evo/factory.h).
#include "evo/factory.h"

namespace evo {

AlgorithmSetup::AlgorithmSetup(const AlgorithmInfo& info, ParamSet params, const Problem& problem)
    : info_(&info), params_(std::move(params)), problem_(problem), maker_(info.configure(problem, params_)) {}

AlgorithmSetup AlgorithmSetup::fromText(const std::string& algorithm, const ParamMap& params, const Problem& problem,
                                        const annevo::ParamOrigin& origin) {
  const AlgorithmInfo& a = EvolutionAlgorithmFactory::info(algorithm);
  return AlgorithmSetup(a, annevo::parseParams(a.params, params, origin), problem);
}

std::unique_ptr<AbstractEvolutionAlgorithm> AlgorithmSetup::make(std::uint64_t seed) const {
  std::unique_ptr<AbstractEvolutionAlgorithm> algorithm = maker_(seed);
  // The parameters a saved state is checked against (every value, defaults
  // filled in, in name order).
  std::string text;
  for (const auto& [name, value] : params_.values()) text += name + "=" + value + "\n";
  algorithm->setParameterText(std::move(text));
  algorithm->init();
  return algorithm;
}

const std::vector<AlgorithmInfo>& EvolutionAlgorithmFactory::algorithms() {
  // One line per algorithm, in the order `annevo algorithms` lists them.
  static const std::vector<AlgorithmInfo> all = {
      randomSearchInfo(),
      gnarlClassicInfo(),
      gnarlIslandInfo(),
      neatInfo(),
      oneNeatInfo(),
      eantInfo(),
      cmaNeuroEsInfo(),
      cosyneInfo(),
  };
  return all;
}

const AlgorithmInfo& EvolutionAlgorithmFactory::info(const std::string& name) {
  std::string known;
  for (const AlgorithmInfo& a : algorithms()) {
    if (a.name == name) return a;
    known += (known.empty() ? "" : ", ") + a.name;
  }
  throw annevo::UserError("unknown algorithm \"" + name + "\" (known: " + known + ")");
}

std::unique_ptr<AbstractEvolutionAlgorithm> EvolutionAlgorithmFactory::getEvolutionAlgorithm(const std::string& name,
                                                                                             const ParamMap& params,
                                                                                             const Problem& problem,
                                                                                             std::uint64_t seed) {
  return AlgorithmSetup::fromText(name, params, problem, annevo::ParamOrigin{"algorithm " + name}).make(seed);
}

}  // namespace evo
