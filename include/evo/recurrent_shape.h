// evo::RecurrentShape — the fixed network of the weight-only algorithms
// (cma-es, cosyne): fully recurrent with H hidden neurons, as Igel (2003) and
// Gomez et al. (2008) evolve for the pole tasks without velocities.
//
// The net has U = outputs + H units. Every unit gets a weight from every
// input, a threshold (Thresholds = true) and a weight from every unit,
// itself included, read from the previous timestep:
//     parameters of unit u: [ w(input 0) .. w(input in-1) | theta | w(unit 0) .. w(unit U-1) ]
// laid out unit after unit (outputs first), U x (in + [1] + U) numbers.
//
// An RTNN output neuron may not feed anything (rule R2), so each output unit
// o is two neurons with the same incoming weights and threshold: the output
// neuron, and a hidden twin that carries o's value to the units it feeds
// (itself included). Both compute the same state at every timestep, so the
// RTNN is exactly the fully recurrent net. Neuron ids: inputs, outputs, the
// output twins, then the H hidden units.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "ann/rtnn.h"
#include "annevo/params.h"
#include "evo/algorithm.h"

namespace evo {

struct RecurrentShapeConfig {
  int hidden = 1;          // H: hidden units
  bool thresholds = true;  // evolve a threshold per unit (a bias input makes them redundant)

  // Hidden and Thresholds.
  static std::vector<ParamSpec> specs(int defaultHidden);
  static RecurrentShapeConfig from(const ParamSet& params);
};

// The parameters every algorithm on this shape has: PopulationSize (with
// its own default, minimum and meaning), HiddenActivation and
// OutputActivation (default sigmoid, the literature's units), Hidden and
// Thresholds.
std::vector<ParamSpec> recurrentShapeSpecs(long long defaultPopulation, long long minPopulation,
                                           std::string populationDescription, int defaultHidden);

class RecurrentShape {
 public:
  RecurrentShape(const Problem& problem, RecurrentShapeConfig config, ann::Activation hidden, ann::Activation output);

  std::size_t inputs() const { return inputs_; }
  std::size_t outputs() const { return outputs_; }
  std::size_t units() const { return units_; }
  std::size_t perUnit() const { return perUnit_; }
  std::size_t parameters() const { return units_ * perUnit_; }
  // Index of unit u's threshold in its block (only with thresholds).
  std::size_t thresholdOffset() const { return inputs_; }
  bool thresholds() const { return config_.thresholds; }

  // The RTNN with these parameters (parameters() numbers, layout above).
  ann::RTNN build(std::span<const double> params) const;

 private:
  std::size_t inputs_, outputs_, units_, perUnit_;
  RecurrentShapeConfig config_;
  ann::Activation hiddenActivation_, outputActivation_;
};

}  // namespace evo
