// swarmsim SDK — offline evolution (docs/plugin.md, "Offline evolution").
//
// A controller that evolves offline implements OfflineEvolution. The host
// finds it among the controllers of the world it built from the scenario
// (the host world, never stepped) and then:
//   1. begin(): the controller sets up its algorithm and logs;
//   2. nextBatch(): the evaluations of the next batch, each a network (as
//      .dot text) and the seed of the world to evaluate it in; empty when
//      evolution and re-evaluation are done;
//   3. for every evaluation the host builds a fresh world from the
//      scenario's start with that seed and no output folder, calls
//      evaluate(network) on the same controller of that world, steps it
//      evaluationTicks() ticks and reads score(); evaluations are
//      independent, so they may run in any process, in any order;
//   4. tell(scores): the scores in the order of the batch;
//   5. at the end the host sends the host world the Stop message.
// Everything the controller writes depends only on the scores, so a run
// writes the same files however its evaluations were spread.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sim {

class OfflineEvolution {
 public:
  struct Evaluation {
    std::string network;  // .dot text
    std::uint64_t worldSeed = 0;
  };

  virtual ~OfflineEvolution() = default;
  // False for a controller of this type that runs online (its scenario's choice).
  virtual bool offline() const = 0;

  // The host world (steps 1, 2, 4).
  virtual void begin() = 0;
  virtual std::vector<Evaluation> nextBatch() = 0;
  virtual void tell(std::span<const double> scores) = 0;

  // An evaluation world (step 3).
  virtual std::uint64_t evaluationTicks() const = 0;
  virtual void evaluate(const std::string& network) = 0;
  virtual double score() const = 0;
};

}  // namespace sim
