// controllers::FitnessFunction — what a robot scores during one evaluation
// (thesis 5.3.3: RobotController evaluates each network for ticksPerDriver
// ticks and hands the score to nextRtnn()).
//
// Online evolution (thesis introduction): the fitness is computed on the robot
// from what it can sense or count itself — its proximity readings, its own
// motor commands, the food it was told it found — never from the simulator's
// ground truth (poses, distances).
//
// Fitness functions are found by name in a FitnessRegistry, one per world (a
// game-manager component added by libann.so's StartPlugin). A user plugin adds
// its own without touching ours: load it with a <Plugin> element after
// libann.so and call FitnessRegistry::of(gameManager)->add(...) in its
// StartPlugin (docs/fitness-functions.md, examples/fitness_plugin/). Everything
// here is inline, so such a plugin needs no symbol of libann.so.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "annevo/error.h"
#include "annevo/params.h"
#include "annevo/state_io.h"
#include "sim/game_manager.h"
#include "sim/types.h"

namespace controllers {

// What the robot observed and did in one tick.
struct FitnessInput {
  // Proximity (infrared) readings normalised to [0, 1] (raw / 4095), in the
  // sensor's order (e-puck: ps0..ps7, clockwise from front-right).
  std::span<const double> proximity;
  // The wheel speeds commanded this tick, normalised to [-1, 1] by the
  // robot's maximum wheel speed (positive = forward).
  double left = 0.0, right = 0.0;
  // Food items the robot was told it found since the previous tick.
  int foodFound = 0;
};

class FitnessFunction {
 public:
  virtual ~FitnessFunction() = default;
  // Starts a new evaluation (called before its first tick).
  virtual void reset() = 0;
  // One tick of the evaluation.
  virtual void update(const FitnessInput& in) = 0;
  // The score of the evaluation so far (larger is better).
  virtual double score() const = 0;
  // The largest score possible (evo::Problem::maxFitness); infinity if unbounded.
  virtual double maxScore() const { return std::numeric_limits<double>::infinity(); }
  // Checkpoints (docs/checkpoints.md): the accumulators of the evaluation in
  // progress. The defaults refuse, so a run whose fitness function does not
  // say how to save itself is not checkpointed wrongly.
  virtual void saveState(annevo::StateWriter& out) const {
    (void)out;
    refuse();
  }
  virtual void loadState(annevo::StateReader& in) {
    (void)in;
    refuse();
  }

 private:
  [[noreturn]] static void refuse() {
    throw annevo::UserError(
        "this fitness function cannot be checkpointed: it has no saveState()/loadState() (docs/checkpoints.md); "
        "expected --checkpoint-every 0 for a run with it");
  }
};

// Fitness functions by name, one registry per world.
//
// A fitness function declares its settings as a table of specs: the
// controller's <Param name="fitness.KEY"> values, parsed by the controller
// with the prefix cut off (docs/parameters.md), so a misspelt or bad setting is
// an error naming its <Param>; the factory gets them checked.
class FitnessRegistry : public sim::GMComponent {
 public:
  static constexpr const char* kName = "AnnFitnessFunctions";
  using Factory = std::function<std::unique_ptr<FitnessFunction>(const annevo::ParamSet& settings)>;
  struct Entry {
    std::string description;
    std::vector<annevo::ParamSpec> settings;
    Factory factory;
  };

  FitnessRegistry() : GMComponent(kName) {}
  void ProcessMessage(const sim::Message&) override {}
  // Its entries are made by StartPlugin again when a world is rebuilt.
  void saveState(annevo::StateWriter& out) const override { out.tag("fitness-registry"); }
  void loadState(annevo::StateReader& in) override { in.tag("fitness-registry"); }

  // The registry of a world, or nullptr when libann.so was not started in it.
  static FitnessRegistry* of(const sim::GameManager& gm) {
    // The name is reserved for this class; a static_cast needs no typeinfo
    // shared across plugin libraries.
    return static_cast<FitnessRegistry*>(gm.findComponent(kName));
  }

  // Adds (or replaces) a fitness function; `description` is one line.
  void add(const std::string& name, const std::string& description, std::vector<annevo::ParamSpec> settings,
           Factory factory) {
    entries_[name] = Entry{description, std::move(settings), std::move(factory)};
  }
  bool has(const std::string& name) const { return entries_.count(name) != 0; }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [n, e] : entries_) out.push_back(n);
    return out;
  }
  // The entry of `name`; UserError listing the known ones for an unknown name.
  const Entry& entry(const std::string& name) const {
    auto it = entries_.find(name);
    if (it == entries_.end()) {
      std::string list;
      for (const auto& [n, e] : entries_) list += (list.empty() ? "" : ", ") + n;
      throw annevo::UserError("unknown fitness function '" + name + "'; expected one of: " + list);
    }
    return it->second;
  }
  // Builds `name` with settings parsed from text (as the controller does).
  std::unique_ptr<FitnessFunction> make(const std::string& name, const annevo::ParamMap& settings,
                                        const annevo::ParamOrigin& origin = {
                                            "fitness", {}, 0, {}, "setting", "fitness."}) const {
    const Entry& e = entry(name);
    return e.factory(annevo::parseParams(e.settings, settings, origin));
  }

 private:
  std::map<std::string, Entry> entries_;
};
// --- the shipped fitness functions (src/controllers/fitness.cpp) -------------------

// The state of a fitness averaged over the ticks of an evaluation.
inline void saveMean(annevo::StateWriter& out, double sum, long long ticks) {
  out.f64(sum);
  out.i64(ticks);
}
inline void loadMean(annevo::StateReader& in, double& sum, long long& ticks) {
  sum = in.f64();
  ticks = in.i64();
}

// Obstacle avoidance, Floreano & Mondada 1994 ("Automatic creation of an
// autonomous agent: genetic evolution of a neural-network driven robot"):
//   Phi = V (1 - sqrt(dv)) (1 - i), averaged over the ticks of the evaluation,
// V = (left + right) / 2 the signed mean wheel speed, dv = |left - right| / 2
// the absolute difference of the signed speeds, i = the highest proximity
// reading; every term in [0, 1] (V in [-1, 1]), so Phi <= 1.
class ObstacleAvoidanceFitness : public FitnessFunction {
 public:
  void reset() override { sum_ = 0.0, ticks_ = 0; }
  void update(const FitnessInput& in) override;
  double score() const override { return ticks_ ? sum_ / static_cast<double>(ticks_) : 0.0; }
  double maxScore() const override { return 1.0; }
  static double tickScore(const FitnessInput& in);
  void saveState(annevo::StateWriter& out) const override { saveMean(out, sum_, ticks_); }
  void loadState(annevo::StateReader& in) override { loadMean(in, sum_, ticks_); }

 private:
  double sum_ = 0.0;
  long long ticks_ = 0;
};

// Food gathering (thesis 5.3.4): the number of food items found, plus
// `motionWeight` times the obstacle-avoidance score of the evaluation (default
// 0 = the thesis's plain count). A small weight rewards cruising before the
// first food is ever found, so evolution has a gradient from random networks
// that mostly spin or stand still (docs/fitness-functions.md).
class FoodGatheringFitness : public FitnessFunction {
 public:
  explicit FoodGatheringFitness(double motionWeight = 0.0) : weight_(motionWeight) {}
  void reset() override {
    food_ = 0;
    motion_.reset();
  }
  void update(const FitnessInput& in) override {
    food_ += in.foodFound;
    if (weight_ != 0.0) motion_.update(in);
  }
  double score() const override { return static_cast<double>(food_) + weight_ * motion_.score(); }
  long long food() const { return food_; }
  void saveState(annevo::StateWriter& out) const override {
    out.i64(food_);
    motion_.saveState(out);
  }
  void loadState(annevo::StateReader& in) override {
    food_ = in.i64();
    motion_.loadState(in);
  }

 private:
  double weight_;
  long long food_ = 0;
  ObstacleAvoidanceFitness motion_;
};

// Wall following: moving forward while keeping a wall at a set distance on one
// side, measured by the side proximity sensor (a reading, not a distance: the
// robot knows only its readings). Per tick
//   f = max(0, V) * max(0, 1 - |s - target| / target) * (1 - front)
// with V the mean wheel speed, s the side sensor's reading, front the highest
// reading of the two front sensors; averaged over the evaluation, in [0, 1].
// Driving in free space (s = 0) or touching the wall (s >= 2 target) scores 0.
// Settings: side = right|left (e-puck ps2 | ps5), target (reading, default 0.1,
// about 1.7 cm from the wall), and the sensor indices sideSensor, front1, front2.
class WallFollowingFitness : public FitnessFunction {
 public:
  struct Config {
    std::size_t sideSensor = 2;  // e-puck ps2, -90 deg (right)
    std::size_t front1 = 0, front2 = 7;
    double target = 0.1;
  };
  explicit WallFollowingFitness(Config c) : c_(c) {}
  void reset() override { sum_ = 0.0, ticks_ = 0; }
  void update(const FitnessInput& in) override;
  double score() const override { return ticks_ ? sum_ / static_cast<double>(ticks_) : 0.0; }
  double maxScore() const override { return 1.0; }
  double tickScore(const FitnessInput& in) const;
  void saveState(annevo::StateWriter& out) const override { saveMean(out, sum_, ticks_); }
  void loadState(annevo::StateReader& in) override { loadMean(in, sum_, ticks_); }

 private:
  Config c_;
  double sum_ = 0.0;
  long long ticks_ = 0;
};

// Adds food-gathering, obstacle-avoidance and wall-following to `registry`.
void registerBuiltinFitnessFunctions(FitnessRegistry& registry);

}  // namespace controllers
