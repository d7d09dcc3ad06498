// The fully recurrent shape of cma-es and cosyne (include/evo/recurrent_shape.h).
#include "evo/recurrent_shape.h"

#include <cassert>

namespace evo {

std::vector<ParamSpec> RecurrentShapeConfig::specs(int defaultHidden) {
  return {
      ParamSpec::integer("Hidden", defaultHidden, 0, 1000,
                         "hidden units H of the fully recurrent net (Igel 2003; Gomez et al. 2008: one)"),
      ParamSpec::boolean("Thresholds", true,
                         "evolve a threshold per unit (redundant when the task feeds a bias input)"),
  };
}

std::vector<ParamSpec> recurrentShapeSpecs(long long defaultPopulation, long long minPopulation,
                                           std::string populationDescription, int defaultHidden) {
  std::vector<ParamSpec> specs = CommonConfig::specs(defaultPopulation);
  for (ParamSpec& p : specs) {
    if (p.name == "PopulationSize") {
      p.min = static_cast<double>(minPopulation);
      p.description = std::move(populationDescription);
    } else {
      p = p.withDefault("sigmoid");  // Gomez's and Igel's units are sigmoids
    }
  }
  for (ParamSpec& p : RecurrentShapeConfig::specs(defaultHidden)) specs.push_back(std::move(p));
  return specs;
}

RecurrentShapeConfig RecurrentShapeConfig::from(const ParamSet& params) {
  RecurrentShapeConfig c;
  c.hidden = static_cast<int>(params.getInt("Hidden"));
  c.thresholds = params.getBool("Thresholds");
  return c;
}

RecurrentShape::RecurrentShape(const Problem& problem, RecurrentShapeConfig config, ann::Activation hidden,
                               ann::Activation output)
    : inputs_(problem.inputs),
      outputs_(problem.outputs),
      units_(problem.outputs + static_cast<std::size_t>(config.hidden)),
      perUnit_(problem.inputs + (config.thresholds ? 1 : 0) + units_),
      config_(config),
      hiddenActivation_(hidden),
      outputActivation_(output) {}

ann::RTNN RecurrentShape::build(std::span<const double> params) const {
  assert(params.size() == parameters());
  ann::RTNN net(inputs_, outputs_, outputActivation_);
  const int in = static_cast<int>(inputs_);
  // Unit u is read (as a source) from neuron source[u]: an output's twin, or
  // the hidden unit itself. It is written by target neurons: an output and
  // its twin, or the hidden unit.
  std::vector<int> source(units_);
  for (std::size_t u = 0; u < units_; ++u) {
    const bool isOutput = u < outputs_;
    const std::size_t base = u * perUnit_;
    const double theta = config_.thresholds ? params[base + thresholdOffset()] : 0.0;
    source[u] = net.addHiddenNeuron(isOutput ? outputActivation_ : hiddenActivation_, theta);
    if (isOutput) net.setTheta(in + static_cast<int>(u), theta);
  }
  for (std::size_t u = 0; u < units_; ++u) {
    const std::size_t base = u * perUnit_;
    const std::size_t fromUnits = base + inputs_ + (config_.thresholds ? 1 : 0);
    std::vector<int> targets{source[u]};
    if (u < outputs_) targets.push_back(in + static_cast<int>(u));
    for (int target : targets) {
      for (int i = 0; i < in; ++i) net.addLink(i, target, params[base + static_cast<std::size_t>(i)]);
      for (std::size_t v = 0; v < units_; ++v) net.addLink(source[v], target, params[fromUnits + v]);
    }
  }
  return net;
}

}  // namespace evo
