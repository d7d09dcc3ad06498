// Pole balancing tasks (thesis 6.1; docs/pole-balancing.md): fitness
// "steps" and "gruau", hand-designed controllers as RTNNs, the 625
// generalization starts, thread safety.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <set>
#include <thread>
#include <tuple>
#include <vector>

#include "ann/rtnn.h"
#include "annevo/error.h"
#include "tasks/cartpole.h"
#include "tasks/pole_balancing.h"
#include "tasks/registry.h"

using ann::Activation;
using ann::RTNN;
using tasks::CartPole;
using tasks::CartPoleState;
using tasks::PoleBalancingTask;
using tasks::TaskOptions;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TaskOptions options(const std::string& fitness, double outputScale, std::uint64_t successSteps,
                    int minGeneralization = 200) {
  TaskOptions o;
  o.fitness = fitness;
  o.outputScale = outputScale;
  o.successSteps = successSteps;
  o.gruauMinGeneralization = minGeneralization;
  // The hand-built controllers below are written for the latched timing (the
  // output answers the previous observation); the Immediate default is
  // tested on its own (ADirectLinkAnswers...).
  o.inputTiming = ann::InputTiming::Latched;
  return o;
}

// A PD law for the single pole, F = 1 x + 2 xDot + 30 theta + 8 thetaDot (SI
// units), as a linear RTNN: one link per input, weight gain x input scale /
// output scale. It acts one timestep late (RTNN: the output sees the previous
// inputs), which this law tolerates.
RTNN singlePolePd(double outputScale) {
  const std::array<double, 4> gain{1.0, 2.0, 30.0, 8.0};
  const std::array<double, 4> inputScale{2.4, 10.0, 12 * kDeg, 5.0};  // spv inputs
  RTNN net(4, 1, Activation::Linear);
  for (int i = 0; i < 4; ++i) net.addLink(i, 4, gain[i] * inputScale[i] / outputScale);
  return net;
}

// A linear-quadratic regulator for the double pole (Q = I, R = 1 on the
// linearised system, one action = 0.02 s; docs/pole-balancing.md) with a
// one-step predictor for the RTNN's delay:
//     F_k = KA . s_{k-1} + KB F_{k-1}.
// The hidden neuron H has the output's incoming links and a self-loop, so it
// always equals the output and supplies F_{k-1} (an output may not feed back).
constexpr std::array<double, 6> kLqrKA{-0.68435, -1.73026, -48.13871, -12.87793, 48.85802, 4.06916};
constexpr double kLqrKB = -0.72842;
constexpr std::array<double, 6> kDpvScale{2.4, 10.0, 36 * kDeg, 5.0, 36 * kDeg, 16.0};

RTNN doublePoleLqr(double outputScale) {
  RTNN net(6, 1, Activation::Linear);
  const int h = net.addHiddenNeuron(Activation::Linear);
  for (int i = 0; i < 6; ++i) {
    const double w = kLqrKA[i] * kDpvScale[i] / outputScale;
    net.addLink(i, 6, w);
    net.addLink(i, h, w);
  }
  net.addLink(h, h, kLqrKB);
  net.addLink(h, 6, kLqrKB);
  return net;
}

// Actions balanced from `s` under zero force, simulated directly.
std::uint64_t stepsWithoutControl(CartPoleState s, int poles) {
  std::uint64_t k = 0;
  for (;;) {
    tasks::cartPoleAct(s, 0.0, poles);
    if (!tasks::cartPoleWithinBounds(s, poles)) return k;
    ++k;
  }
}

}  // namespace

TEST(PoleBalancing, GeneralizationStartsAreTheLiteratures625) {
  const auto starts = PoleBalancingTask::generalizationStarts();
  ASSERT_EQ(starts.size(), 625u);
  // Each variable takes {0.05, 0.25, 0.5, 0.75, 0.95} of its range, with x
  // outermost and theta1Dot innermost (NEAT's and ESP's loops).
  const std::array<double, 5> f{0.05, 0.25, 0.5, 0.75, 0.95};
  std::set<std::tuple<double, double, double, double>> distinct;
  for (int a = 0; a < 5; ++a)
    for (int b = 0; b < 5; ++b)
      for (int c = 0; c < 5; ++c)
        for (int d = 0; d < 5; ++d) {
          const CartPoleState& s = starts[static_cast<std::size_t>(((a * 5 + b) * 5 + c) * 5 + d)];
          EXPECT_NEAR(s.x, -2.16 + 4.32 * f[a], 1e-12);
          EXPECT_NEAR(s.xDot, -1.35 + 2.70 * f[b], 1e-12);
          EXPECT_NEAR(s.theta1, (-3.6 + 7.2 * f[c]) * kDeg, 1e-6);       // 3.6 degrees, codes' rounding
          EXPECT_NEAR(s.theta1Dot, (-8.6 + 17.2 * f[d]) * kDeg, 1e-6);   // 8.6 degrees/s
          EXPECT_EQ(s.theta2, 0.0);
          EXPECT_EQ(s.theta2Dot, 0.0);
          distinct.insert({s.x, s.xDot, s.theta1, s.theta1Dot});
        }
  EXPECT_EQ(distinct.size(), 625u);
  // The extreme corner, from the reference codes' formulas.
  EXPECT_DOUBLE_EQ(starts[0].x, 0.05 * 4.32 - 2.16);
  EXPECT_DOUBLE_EQ(starts[0].theta1Dot, 0.05 * 0.30019504 - 0.15009752);
  EXPECT_DOUBLE_EQ(starts[624].theta1, 0.95 * 0.12566304 - 0.06283152);
}

TEST(PoleBalancing, AnEmptyNetworkScoresTheStepsUntilThePolesFall) {
  for (const auto& [name, poles] : std::vector<std::pair<std::string, int>>{
           {"spv", 1}, {"spnv", 1}, {"dpv", 2}, {"dpnv", 2}}) {
    const auto task = tasks::makeTask(name, options("steps", 4.5, 100000));
    const RTNN empty(task->problem().inputs, 1, Activation::Linear);
    CartPoleState start;
    start.theta1 = 0.07;
    const std::uint64_t expected = stepsWithoutControl(start, poles);
    const tasks::Evaluation e = task->evaluate(empty);
    EXPECT_EQ(e.fitness, static_cast<double>(expected)) << name;
    EXPECT_FALSE(e.solved);
    EXPECT_EQ(e.steps, expected + 1) << "the failing action is simulated too";
    // Of the 625 generalization starts, only the five with the cart at rest
    // and the pole upright and still (the middle value of xDot, theta1 and
    // theta1Dot is exactly 0) are held without a push: they are equilibria.
    EXPECT_EQ(task->generalization(empty), 5) << name;
  }
}

TEST(PoleBalancing, TheStartAngleIsAnOption) {
  TaskOptions o = options("steps", 1.0, 100000);
  o.initialAngleRad = -0.03;
  const PoleBalancingTask task(2, false, o);
  EXPECT_EQ(task.startState().theta1, -0.03);
  EXPECT_EQ(task.startState().x, 0.0);
  CartPoleState s;
  s.theta1 = -0.03;
  EXPECT_EQ(task.evaluate(RTNN(3, 1)).fitness, static_cast<double>(stepsWithoutControl(s, 2)));
}

TEST(PoleBalancing, AHandDesignedPdControllerBalancesTheSinglePole) {
  const auto task = tasks::makeTask("spv", options("steps", 10.0, 100000));
  const tasks::Evaluation e = task->evaluate(singlePolePd(10.0));
  EXPECT_TRUE(e.solved);
  EXPECT_EQ(e.fitness, 100000.0);
  EXPECT_EQ(e.steps, 100000u);
  // The same law with the output scale folded into different weights.
  const auto task4 = tasks::makeTask("spv", options("steps", 4.5, 100000));
  EXPECT_TRUE(task4->evaluate(singlePolePd(4.5)).solved);
}

TEST(PoleBalancing, WithoutItsCartTermsThePdControllerRunsOffTheTrack) {
  const auto task = tasks::makeTask("spv", options("steps", 10.0, 100000));
  RTNN net(4, 1, Activation::Linear);
  net.addLink(2, 4, 30.0 * 12 * kDeg / 10.0);  // theta only: the cart drifts
  net.addLink(3, 4, 8.0 * 5.0 / 10.0);
  PoleBalancingTask spv(1, true, options("steps", 10.0, 100000));
  const std::uint64_t held = spv.runEpisode(net, spv.startState(), 100000);
  EXPECT_LT(held, 100000u);
  EXPECT_EQ(task->evaluate(net).fitness, static_cast<double>(held));
}

TEST(PoleBalancing, AnLqrControllerWithOneHiddenNeuronBalancesTheDoublePole) {
  const auto task = tasks::makeTask("dpv", options("steps", 10.0, 100000));
  const tasks::Evaluation e = task->evaluate(doublePoleLqr(10.0));
  EXPECT_TRUE(e.solved);
  EXPECT_EQ(e.fitness, 100000.0);
}

TEST(PoleBalancing, GruauFitnessFormula) {
  // Fewer than 100 balanced actions: only f1 = t / 1000 counts.
  EXPECT_DOUBLE_EQ(tasks::gruauFitness(50, std::vector<double>(50, 0.3)), 0.1 * 0.05);
  EXPECT_DOUBLE_EQ(tasks::gruauFitness(99, std::vector<double>(99, 0.3)), 0.1 * 0.099);
  // 100 or more: f2 = 0.75 / (sum of the last 100 jiggle terms).
  EXPECT_DOUBLE_EQ(tasks::gruauFitness(100, std::vector<double>(100, 0.01)), 0.1 * 0.1 + 0.9 * 0.75);
  EXPECT_DOUBLE_EQ(tasks::gruauFitness(1000, std::vector<double>(100, 0.02)), 0.1 + 0.9 * 0.75 / 2.0);
  // A steadier system scores higher at equal balance time.
  EXPECT_GT(tasks::gruauFitness(1000, std::vector<double>(100, 0.01)),
            tasks::gruauFitness(1000, std::vector<double>(100, 0.05)));
}

TEST(PoleBalancing, GruauFitnessOfAFallingSystemIsItsBalanceTime) {
  const auto task = tasks::makeTask("dpnv", options("gruau", 1.0, 100000));
  CartPoleState start;
  start.theta1 = 0.07;
  const std::uint64_t t = stepsWithoutControl(start, 2);
  ASSERT_LT(t, 100u);
  const tasks::Evaluation e = task->evaluate(RTNN(3, 1));
  EXPECT_DOUBLE_EQ(e.fitness, 0.1 * static_cast<double>(t) / 1000.0);
  EXPECT_FALSE(e.solved);
}

// The LQR controller's trajectory, simulated in plain code, gives the
// expected Gruau fitness: the last 100 of the first 1,000 actions.
TEST(PoleBalancing, GruauFitnessOfTheLqrTrajectory) {
  const double scale = 10.0;
  const auto task = tasks::makeTask("dpv", options("gruau", scale, 100000, 0));
  CartPoleState s;
  s.theta1 = 0.07;
  std::array<double, 6> previousInput{};  // the network sees the previous inputs
  double previousForceCommand = 0.0;
  double jiggle = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const std::array<double, 6> raw{s.x, s.xDot, s.theta1, s.theta1Dot, s.theta2, s.theta2Dot};
    double command = kLqrKB * previousForceCommand;
    for (int i = 0; i < 6; ++i) command += kLqrKA[i] * previousInput[i] * kDpvScale[i];
    for (int i = 0; i < 6; ++i) previousInput[i] = raw[i] / kDpvScale[i];
    previousForceCommand = command;
    tasks::cartPoleAct(s, tasks::cartPoleForce(command / scale, scale), 2);
    ASSERT_TRUE(tasks::cartPoleWithinBounds(s, 2));
    if (k >= 900) jiggle += std::fabs(s.x) + std::fabs(s.xDot) + std::fabs(s.theta1) + std::fabs(s.theta1Dot);
  }
  const tasks::Evaluation e = task->evaluate(doublePoleLqr(scale));
  EXPECT_NEAR(e.fitness, 0.1 + 0.9 * 0.75 / jiggle, 1e-9 * e.fitness);
  EXPECT_TRUE(e.solved) << "held 100,000 actions, no generalization required";
  EXPECT_EQ(e.steps, 100000u);
}

TEST(PoleBalancing, GruauSolvedNeedsTheGeneralizationCountWhenRequired) {
  const RTNN net = doublePoleLqr(10.0);
  const int held = *tasks::makeTask("dpv", options("gruau", 10.0, 100000))->generalization(net);
  EXPECT_GT(held, 5);
  EXPECT_LT(held, 625);
  auto evaluateWith = [&](int required) {
    return tasks::makeTask("dpv", options("gruau", 10.0, 100000, required))->evaluate(net);
  };
  EXPECT_TRUE(evaluateWith(0).solved);
  const tasks::Evaluation enough = evaluateWith(held);
  EXPECT_TRUE(enough.solved);
  EXPECT_GT(enough.steps, 100000u) << "the generalization runs are simulated steps of the evaluation";
  EXPECT_FALSE(evaluateWith(held + 1).solved);
}

TEST(PoleBalancing, TheThesisFitnessIgnoresGeneralization) {
  // "steps" (thesis 6.1): solved means 100,000 actions held, nothing more.
  const auto task = tasks::makeTask("dpv", options("steps", 10.0, 100000, 625));
  EXPECT_TRUE(task->evaluate(doublePoleLqr(10.0)).solved);
}

TEST(PoleBalancing, SuccessStepsBoundsFitnessAndDecidesSuccess) {
  const auto task = tasks::makeTask("spv", options("steps", 10.0, 500));
  const tasks::Evaluation e = task->evaluate(singlePolePd(10.0));
  EXPECT_TRUE(e.solved);
  EXPECT_EQ(e.fitness, 500.0);
  EXPECT_EQ(task->problem().maxFitness, 500.0);
}

TEST(PoleBalancing, ANetworkOfTheWrongShapeIsAUserError) {
  const auto task = tasks::makeTask("dpnv", options("steps", 1.0, 100000));
  EXPECT_THROW(task->evaluate(RTNN(6, 1)), annevo::UserError);
  EXPECT_THROW(task->evaluate(RTNN(3, 2)), annevo::UserError);
  EXPECT_THROW((void)task->generalization(RTNN(2, 1)), annevo::UserError);
}

TEST(PoleBalancing, EvaluateLeavesTheNetAloneAndGivesTheSameResultOnManyThreads) {
  const auto task = tasks::makeTask("dpv", options("steps", 10.0, 20000));
  RTNN net = doublePoleLqr(10.0);
  net.setWeight(0, 6, net.weight(0, 6) * 1.5);  // still balances, different trajectory
  const RTNN before = net;
  const tasks::Evaluation serial = task->evaluate(net);
  std::vector<tasks::Evaluation> results(4);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < results.size(); ++i)
    threads.emplace_back([&, i] { results[i] = task->evaluate(net); });
  for (std::thread& t : threads) t.join();
  for (const tasks::Evaluation& r : results) {
    EXPECT_EQ(r.fitness, serial.fitness);
    EXPECT_EQ(r.solved, serial.solved);
    EXPECT_EQ(r.steps, serial.steps);
  }
  EXPECT_TRUE(net.sameNetwork(before));
}

// Timing (thesis 5.3.1): one RTNN timestep per action. With the latched
// input timing a direct link answers the previous observation and the first
// action pushes with 0 N; with netStepsPerAction = 2, or with the immediate
// timing (the default), it answers the current one. Read off the first
// action's Gruau term, |x| + |xDot| + |theta1| + |theta1Dot| after it.
TEST(PoleBalancing, ADirectLinkAnswersThePreviousObservationOnlyWhenLatched) {
  RTNN net(2, 1, Activation::Linear);  // spnv: x/2.4, theta1/12deg
  net.addLink(1, 2, 0.5);
  const double theta0 = 0.07;
  auto firstJiggle = [&](int netSteps, ann::InputTiming timing = ann::InputTiming::Latched) {
    TaskOptions o = options("steps", 4.0, 100000);
    o.netStepsPerAction = netSteps;
    o.inputTiming = timing;
    const PoleBalancingTask task(1, false, o);
    std::array<double, 1> jiggle{};
    EXPECT_EQ(task.runEpisode(net, task.startState(), 1, jiggle), 1u);
    return jiggle[0];
  };
  auto expectedAfterOneAction = [&](double force) {
    CartPoleState s;
    s.theta1 = theta0;
    tasks::cartPoleAct(s, force, 1);
    return std::fabs(s.x) + std::fabs(s.xDot) + std::fabs(s.theta1) + std::fabs(s.theta1Dot);
  };
  const double answered = expectedAfterOneAction(4.0 * 0.5 * theta0 / (12 * kDeg));
  EXPECT_DOUBLE_EQ(firstJiggle(1), expectedAfterOneAction(0.0));
  EXPECT_DOUBLE_EQ(firstJiggle(2), answered);
  EXPECT_NE(firstJiggle(1), firstJiggle(2));
  EXPECT_DOUBLE_EQ(firstJiggle(1, ann::InputTiming::Immediate), answered);
  EXPECT_EQ(TaskOptions{}.inputTiming, ann::InputTiming::Immediate);
}

// With the immediate timing a path through one hidden neuron answers the
// previous observation: input -> hidden -> output pushes 0 N on the first
// action and answers the start state on the second.
TEST(PoleBalancing, ImmediateTimingDelaysAHiddenPathByOneAction) {
  RTNN net(2, 1, Activation::Linear);
  const int h = net.addHiddenNeuron(Activation::Linear);
  net.addLink(1, h, 1.0);
  net.addLink(h, 2, 0.5);
  TaskOptions o = options("steps", 4.0, 100000);
  o.inputTiming = ann::InputTiming::Immediate;
  const PoleBalancingTask task(1, false, o);
  std::array<double, 2> jiggle{};
  ASSERT_EQ(task.runEpisode(net, task.startState(), 2, jiggle), 2u);
  CartPoleState s;
  s.theta1 = 0.07;
  tasks::cartPoleAct(s, 0.0, 1);
  const auto jiggleOf = [](const CartPoleState& c) {
    return std::fabs(c.x) + std::fabs(c.xDot) + std::fabs(c.theta1) + std::fabs(c.theta1Dot);
  };
  EXPECT_DOUBLE_EQ(jiggle[0], jiggleOf(s));
  tasks::cartPoleAct(s, 4.0 * 0.5 * 0.07 / (12 * kDeg), 1);
  EXPECT_DOUBLE_EQ(jiggle[1], jiggleOf(s));
}

// Every input of every pole task carries the documented variable and scale
// (pole_balancing.h): a net with one link from input i, run with two
// timesteps per action so the first push already answers the start state,
// pushes with outputScale x w x variable / scale.
TEST(PoleBalancing, EachInputIsTheDocumentedStateVariableScaled) {
  CartPoleState start;
  start.x = 0.3;
  start.xDot = -0.4;
  start.theta1 = 0.05;
  start.theta1Dot = 0.2;
  start.theta2 = -0.04;
  start.theta2Dot = 0.5;
  const std::array<double, 6> value{start.x, start.xDot, start.theta1, start.theta1Dot, start.theta2, start.theta2Dot};
  struct Layout {
    int poles;
    bool velocities;
    std::vector<std::pair<int, double>> inputs;  // (state variable, scale) per input
  };
  const double a1 = 12 * kDeg, a2 = 36 * kDeg;
  const std::vector<Layout> layouts{
      {1, false, {{0, 2.4}, {2, a1}}},
      {1, true, {{0, 2.4}, {1, 10.0}, {2, a1}, {3, 5.0}}},
      {2, false, {{0, 2.4}, {2, a2}, {4, a2}}},
      {2, true, {{0, 2.4}, {1, 10.0}, {2, a2}, {3, 5.0}, {4, a2}, {5, 16.0}}},
  };
  for (const Layout& l : layouts) {
    TaskOptions o = options("steps", 3.0, 100000);
    o.netStepsPerAction = 2;
    const PoleBalancingTask task(l.poles, l.velocities, o);
    const std::size_t n = l.inputs.size();
    ASSERT_EQ(task.problem().inputs, n);
    for (std::size_t i = 0; i < n; ++i) {
      RTNN net(n, 1, Activation::Linear);
      net.addLink(static_cast<int>(i), static_cast<int>(n), 0.7);
      std::array<double, 1> jiggle{};
      ASSERT_EQ(task.runEpisode(net, start, 1, jiggle), 1u);
      CartPoleState s = start;
      if (l.poles == 1) s.theta2 = s.theta2Dot = 0.0;
      const auto [variable, scale] = l.inputs[i];
      tasks::cartPoleAct(s, 3.0 * 0.7 * value[static_cast<std::size_t>(variable)] / scale, l.poles);
      EXPECT_NEAR(jiggle[0], std::fabs(s.x) + std::fabs(s.xDot) + std::fabs(s.theta1) + std::fabs(s.theta1Dot),
                  1e-12)
          << task.name() << " input " << i;
    }
  }
}
