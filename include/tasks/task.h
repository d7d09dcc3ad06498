// tasks::Task — a benchmark task without a simulator (pole balancing, XOR).
//
// A task scores one network. evaluate() is const and keeps its state on the
// stack, so one Task may evaluate many networks on several threads at once
// (STYLE.md 7: deterministic, thread-safe). A task that cannot (one that
// keeps state in members, or wraps a library that is not reentrant) says so
// with threadSafe() = false, and the runner then evaluates it on one thread.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "ann/nn_io.h"
#include "ann/rtnn.h"
#include "evo/algorithm.h"

namespace tasks {

struct Evaluation {
  double fitness = 0.0;     // maximised
  bool solved = false;      // the task's success criterion was met
  std::uint64_t steps = 0;  // simulation steps (or patterns) used
};

class Task {
 public:
  virtual ~Task() = default;
  virtual std::string name() const = 0;
  // Inputs, outputs and the largest fitness of this task.
  virtual evo::Problem problem() const = 0;
  // Scores `net` (a copy is stepped; `net` is not changed).
  virtual Evaluation evaluate(const ann::RTNN& net) const = 0;
  // The literature's generalization test (e.g. 625 starting states for the
  // double pole, Gruau et al. 1996): how many the net holds. nullopt where the
  // task has none.
  virtual std::optional<int> generalization(const ann::RTNN& /*net*/) const { return std::nullopt; }
  // What each network input and output stands for ("x", "theta1_dot",
  // "force"), saved with winners in .dot files; empty where unnamed.
  virtual ann::NeuronNames neuronNames() const { return {}; }
  // Whether evaluate() and generalization() may run on several threads at
  // once on this one object (pagmo's "constant" thread safety). false: the
  // runner uses one thread for every run of this task; results do not depend
  // on it, only the speed does.
  virtual bool threadSafe() const { return true; }

  // NEAT's protocol (TaskOptions::longTest "champion"): true when evaluate()
  // only scores a network and never reports it solved, and the success test
  // is championTest(), which the runner runs on one network per batch (the
  // best one not tested before). Evaluation::fitness of championTest() is
  // unused; its steps are the actions the test simulated.
  virtual bool testsChampion() const { return false; }
  virtual Evaluation championTest(const ann::RTNN& net) const { return evaluate(net); }
};

}  // namespace tasks
