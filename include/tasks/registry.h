// tasks::makeTask — the benchmark tasks by name, as `annevo benchmark --task`
// and experiment files name them.
//
//   spv   single pole, with velocities      spnv  single pole, no velocities
//   dpv   double pole, with velocities      dpnv  double pole, no velocities
//   xor   XOR (the NEAT paper's setup)
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ann/rtnn.h"
#include "tasks/task.h"

namespace tasks {

struct TaskOptions {
  // Pole tasks: "steps" (thesis: fitness = steps balanced) or "gruau"
  // (Gruau et al. 1996 damping fitness over the first 1,000 steps).
  std::string fitness = "steps";
  double outputScale = 1.0;           // network output x scale = force command (thesis 6.1)
  double initialAngleRad = 0.07;      // long pole's starting angle (about 4 degrees)
  std::uint64_t successSteps = 100000;  // steps to hold for success
  // "gruau" only: a net also needs to hold at least this many of the 625
  // generalization starts for 1,000 steps to count as solved (Stanley &
  // Miikkulainen 2002 require 200); 0 turns the requirement off.
  int gruauMinGeneralization = 200;
  // Pole tasks: RTNN timesteps per action with the observation held (thesis
  // 5.3.1: one timestep per control cycle; 2 lets direct input-to-output
  // links answer the current observation). docs/pole-balancing.md.
  int netStepsPerAction = 1;
  // Pole tasks: when the observation reaches the neurons it feeds
  // (ann::InputTiming). Immediate (default): a direct input-to-output link
  // answers the current observation, a path through one hidden neuron the
  // previous one - the reading of the thesis's timestep() under which its
  // chapter 6 numbers are reached (docs/results/dpnv-difficulty.md, section 0).
  // Latched: one more timestep on every path (a 3-layer MLP needs three).
  ann::InputTiming inputTiming = ann::InputTiming::Immediate;

  // Throws annevo::UserError naming the first bad field.
  void validate() const;
};

// Throws annevo::UserError for an unknown name or invalid options.
std::unique_ptr<Task> makeTask(const std::string& name, const TaskOptions& options);
// The names makeTask accepts.
std::vector<std::string> taskNames();

}  // namespace tasks
