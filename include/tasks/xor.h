// tasks::XorTask — XOR as the NEAT paper sets it up (Stanley & Miikkulainen
// 2002, section 4.1; docs/pole-balancing.md "XOR").
//
//  1. Inputs: x1, x2 and a bias input fixed at 1 (3 inputs); 1 output.
//  2. Each of the four patterns is presented to a fresh network (neuron states
//     zero) and held for neurons + 1 RTNN timesteps, enough for a signal to
//     cross the longest input-to-output path of any feed-forward net of that
//     size (RTNN semantics: one timestep per layer, thesis 5.3.1); the output
//     after the last timestep is the answer.
//  3. fitness = (4 - sum |error|)^2 with each error taken on the output clamped
//     to [0, 1] (NEAT's sigmoid output lies there; RTNN outputs may be linear),
//     so 0 <= fitness <= 16.
//  4. Solved when every pattern is classified right: output >= 0.5 for
//     target 1 and < 0.5 for target 0 (NEAT's xor experiment).
#pragma once

#include <string>

#include "ann/rtnn.h"
#include "tasks/task.h"

namespace tasks {

class XorTask final : public Task {
 public:
  std::string name() const override { return "xor"; }
  evo::Problem problem() const override;
  Evaluation evaluate(const ann::RTNN& net) const override;
  // x1, x2, bias -> xor (neuron_names.cpp).
  ann::NeuronNames neuronNames() const override;

  // The output for inputs (a, b) after the settling timesteps, from zero states.
  double respond(const ann::RTNN& net, double a, double b) const;
};

}  // namespace tasks
