// tasks::LiteraturePoleTask — the double pole as the literature's codes set
// it up, so that evaluations to solve can be set beside the published ones
// (docs/pole-balancing.md, "Task variants", gives every line and its source):
//
//   "neat"    Stanley's NEAT C++ package, experiments.cpp pole2_test /
//             pole2_epoch / CartPole (Stanley & Miikkulainen 2002, tables 1-2).
//   "cosyne"  Gomez, Schmidhuber & Miikkulainen 2008 (JMLR 9, section 5.3 and
//             appendix A) and Gomez's ESP code (CartPole.cpp) it comes from.
//
// Same physics as annevo's (cartpole.h: Wieland's equations, RK4 at 0.01 s,
// two steps per action) with the variant's cart friction and failure angle;
// the variant's inputs (with a bias input), output-to-force mapping, start,
// fitness counting, long test and generalization test.
//
// One evaluation:
//  1. Start at rest with theta1 = initial angle, zeroed neuron states.
//  2. Every action: inputs = the variant's scaled state and its bias; the
//     network's timesteps; force = (output - 0.5) x 20 N (the codes' mapping
//     of a sigmoid output), clamped to +-10 N, with cosyne's minimum
//     |F| >= 10/256 N; two RK4 steps; the bounds check.
//  3. "steps": fitness = actions balanced (neat: NEAT's count, the failing
//     action included), up to successSteps. "gruau": the damping fitness over
//     the first 1,000 actions; with longTest "champion" evaluate() stops there
//     and championTest() is the success test, with "all" the run goes on to
//     successSteps inside evaluate().
//  4. Success test: successSteps actions from the start (neat: NEAT's
//     ">= 99,999"), then, if minGeneralization > 0, that many of the 625
//     generalization starts held for 1,000 actions (both codes: >= 999).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ann/rtnn.h"
#include "tasks/cartpole.h"
#include "tasks/registry.h"
#include "tasks/task.h"

namespace tasks {

// The constants that make a variant (docs/pole-balancing.md names the code
// line of each).
struct PoleVariantSpec {
  std::string name;
  // input = state / scale, in the order x, [xDot,] theta1, [theta1Dot,] theta2, [theta2Dot,] bias.
  double xScale = 1, xDotScale = 1, thetaScale = 1, theta1DotScale = 1, theta2DotScale = 1;
  double thetaScaleWithVelocities = 1;  // angle scale of dpv (ESP: 36 degrees; dpnv: 0.52)
  double bias = 0;                      // value of the last input
  CartFriction friction = CartFriction::Signum;
  double failureAngle = 0;            // rad, failure when |theta_i| > this
  double initialAngle = 0;            // rad, default start of the long pole
  double minForce = 0;                // |F| >= minForce (0: none)
  bool neatCounting = false;          // NEAT's step counts (fitness includes the failing action, >= 99,999)
  bool gruauStrictThreshold = false;  // f2 only when t > 100 (NEAT) instead of t >= 100
  int minGeneralization = 0;          // default gruauMinGeneralization
  std::string longTest = "champion";  // default longTest
};

// The spec of "neat" or "cosyne"; nullopt for any other name.
std::optional<PoleVariantSpec> literaturePoleVariant(const std::string& name);
// Every variant name TaskOptions::variant accepts, "annevo" first.
std::vector<std::string> poleVariantNames();

class LiteraturePoleTask final : public Task {
 public:
  static constexpr std::uint64_t kGruauWindow = 1000;          // actions scored by "gruau"
  static constexpr std::uint64_t kGeneralizationSteps = 1000;  // actions per generalization start

  // velocities: dpv (true) or dpnv. `options` resolved (TaskOptions::resolved()).
  // Throws annevo::UserError for options the variant does not take.
  LiteraturePoleTask(bool velocities, TaskOptions options);

  std::string name() const override { return velocities_ ? "dpv" : "dpnv"; }
  evo::Problem problem() const override;
  Evaluation evaluate(const ann::RTNN& net) const override;
  std::optional<int> generalization(const ann::RTNN& net) const override;
  bool testsChampion() const override { return champion_; }
  Evaluation championTest(const ann::RTNN& net) const override;
  // x, [x_dot,] theta1, [theta1_dot,] theta2, [theta2_dot,] bias; the output
  // is "force" (neuron_names.cpp).
  ann::NeuronNames neuronNames() const override;

  const PoleVariantSpec& spec() const { return spec_; }
  const TaskOptions& options() const { return options_; }
  CartPoleState startState() const;

  // The variant's inputs for state s (problem().inputs values).
  void observe(const CartPoleState& s, std::span<double> in) const;
  // The variant's force for a network output, N.
  double force(double output) const;
  // One episode from `start` with zeroed neuron states, at most maxSteps
  // actions; returns the actions balanced. jiggles as PoleBalancingTask's.
  std::uint64_t runEpisode(const ann::RTNN& net, const CartPoleState& start, std::uint64_t maxSteps,
                           std::span<double> jiggles = {}) const;
  // The states after each action of an episode from the standard start,
  // the failing one included (tests, tools).
  std::vector<CartPoleState> trajectory(const ann::RTNN& net, std::uint64_t maxSteps) const;
  // The damping fitness of an episode that balanced `balanced` actions, with
  // the per-action terms of the first min(balanced, 1,000) (NEAT: f2 only
  // when more than 100 were balanced).
  double gruau(std::uint64_t balanced, std::span<const double> jiggles) const;

 private:
  void checkNet(const ann::RTNN& net) const;
  std::uint64_t episode(const ann::CompiledNet& model, ann::NetState& state, const CartPoleState& start,
                        std::uint64_t maxSteps, std::span<double> jiggles,
                        std::vector<CartPoleState>* trace = nullptr) const;
  // The long test and, if required, the generalization test; adds the
  // actions simulated to stepsUsed.
  bool passes(const ann::CompiledNet& model, ann::NetState& state, std::uint64_t& stepsUsed) const;
  int generalizationOf(const ann::CompiledNet& model, ann::NetState& state, std::uint64_t& stepsUsed) const;
  bool heldLong(std::uint64_t balanced) const;

  bool velocities_;
  TaskOptions options_;
  PoleVariantSpec spec_;
  bool gruau_;
  bool champion_;
};

}  // namespace tasks
