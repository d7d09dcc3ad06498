// The literature's double-pole set-ups (include/tasks/pole_variants.h;
// docs/pole-balancing.md, "Task variants"): inputs, force mapping, friction,
// counting, the champion protocol, and each variant's trajectory for fixed
// controllers, pinned and checked against an independent transcription of
// the equations (a loop over arrays, the codes' Runge-Kutta order).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "ann/rtnn.h"
#include "annevo/error.h"
#include "tasks/pole_variants.h"
#include "tasks/registry.h"

using ann::Activation;
using ann::RTNN;
using tasks::CartPoleState;
using tasks::LiteraturePoleTask;
using tasks::TaskOptions;

namespace {

TaskOptions variant(const std::string& name, const std::string& fitness = "steps") {
  TaskOptions o;
  o.variant = name;
  o.fitness = fitness;
  return o;
}

// --- the twin: the equations as the papers print them, on arrays -------------

struct Twin {
  double xScale, xDotScale, thetaScale, theta1DotScale, theta2DotScale, bias;
  int friction;  // 0 none, 1 sgn(x) = x >= 0 ? 1 : -1
  double minForce, failureAngle, start;
};

// NEAT's experiments.cpp and Gomez's ESP/CoSyNE CartPole.cpp, read from the
// docs' table, not from tasks::PoleVariantSpec.
const Twin kNeatDpv{4.8, 2.0, 0.52, 2.0, 2.0, 0.5, 0, 0.0, 0.628329, 0.07};
const Twin kNeatDpnv{4.8, 2.0, 0.52, 2.0, 2.0, 0.5, 0, 0.0, 0.628329, 0.07};
const Twin kCosyneDpv{2.4, 10.0, 0.628329, 5.0, 16.0, 1.0, 1, 0.0390625, 0.628329, 4.0156035 * 0.0174532};
const Twin kCosyneDpnv{2.4, 10.0, 0.52, 5.0, 16.0, 1.0, 1, 0.0390625, 0.628329, 4.0156035 * 0.0174532};

// d/dt of y = (x, xDot, theta1, theta1Dot, theta2, theta2Dot) under force f.
std::array<double, 6> derivative(const std::array<double, 6>& y, double f, int friction) {
  const double g = -9.8, M = 1.0, muc = 0.0005, mup = 0.000002;
  const double m[2] = {0.1, 0.01}, l[2] = {0.5, 0.05};
  double effF = 0, effM = 0;
  double th[2] = {y[2], y[4]}, thd[2] = {y[3], y[5]};
  for (int i = 0; i < 2; ++i) {
    effF += m[i] * l[i] * thd[i] * thd[i] * std::sin(th[i]) +
            0.75 * m[i] * std::cos(th[i]) * (mup * thd[i] / (m[i] * l[i]) + g * std::sin(th[i]));
    effM += m[i] * (1 - 0.75 * std::cos(th[i]) * std::cos(th[i]));
  }
  const double fric = friction == 0 ? 0.0 : muc * (y[1] >= 0 ? 1.0 : -1.0);
  const double xdd = (f - fric + effF) / (M + effM);
  std::array<double, 6> d{};
  d[0] = y[1];
  d[1] = xdd;
  for (int i = 0; i < 2; ++i) {
    d[2 + 2 * i] = thd[i];
    d[3 + 2 * i] = -0.75 * (xdd * std::cos(th[i]) + g * std::sin(th[i]) + mup * thd[i] / (m[i] * l[i])) / l[i];
  }
  return d;
}

// One Runge-Kutta step of 0.01 s, summed as the codes' rk4(): y + h/6 (k1 + k4 + 2 (k2 + k3)).
void rk4(std::array<double, 6>& y, double f, int friction) {
  const double h = 0.01;
  auto shifted = [&](const std::array<double, 6>& k, double by) {
    std::array<double, 6> t{};
    for (int i = 0; i < 6; ++i) t[i] = y[i] + by * k[i];
    return t;
  };
  const auto k1 = derivative(y, f, friction);
  const auto k2 = derivative(shifted(k1, h / 2), f, friction);
  const auto k3 = derivative(shifted(k2, h / 2), f, friction);
  const auto k4 = derivative(shifted(k3, h), f, friction);
  for (int i = 0; i < 6; ++i) y[i] += h / 6 * (k1[i] + k4[i] + 2 * (k2[i] + k3[i]));
}

// The twin's episode: the states after each action, the failing one included.
std::vector<std::array<double, 6>> twinTrajectory(const RTNN& original, const Twin& t, bool velocities, int actions) {
  RTNN net(original);
  const ann::CompiledNet model = ann::compile(net);
  ann::NetState state(model);
  std::array<double, 6> y{0, 0, t.start, 0, 0, 0};
  std::vector<std::array<double, 6>> trace;
  for (int k = 0; k < actions; ++k) {
    std::vector<double> in;
    if (velocities)
      in = {y[0] / t.xScale,
            y[1] / t.xDotScale,
            y[2] / t.thetaScale,
            y[3] / t.theta1DotScale,
            y[4] / t.thetaScale,
            y[5] / t.theta2DotScale,
            t.bias};
    else
      in = {y[0] / t.xScale, y[2] / t.thetaScale, y[4] / t.thetaScale, t.bias};
    double out = 0;
    ann::step(model, state, in, std::span<double>(&out, 1), ann::InputTiming::Immediate);
    double f = std::clamp((out - 0.5) * 20.0, -10.0, 10.0);
    if (f >= 0 && f < t.minForce) f = t.minForce;
    if (f < 0 && f > -t.minForce) f = -t.minForce;
    rk4(y, f, t.friction);
    rk4(y, f, t.friction);
    trace.push_back(y);
    if (std::fabs(y[0]) > 2.4 || std::fabs(y[2]) > t.failureAngle || std::fabs(y[4]) > t.failureAngle) break;
  }
  return trace;
}

// --- fixed controllers ----------------------------------------------------------

// State feedback F = K s (an LQR design for the double pole, SI units) as a
// linear output: force = (output - 0.5) x 20 N, so output = K s / 20 + 0.5
// (threshold -0.5), each weight K_i x input scale / 20.
constexpr std::array<double, 6> kK{-0.68435, -1.73026, -48.13871, -12.87793, 48.85802, 4.06916};

RTNN lqr(const tasks::PoleVariantSpec& v) {
  const std::array<double, 6> scale{
      v.xScale,        v.xDotScale, v.thetaScaleWithVelocities, v.theta1DotScale, v.thetaScaleWithVelocities,
      v.theta2DotScale};
  RTNN net(7, 1, Activation::Linear);
  net.setTheta(7, -0.5);
  for (int i = 0; i < 6; ++i) net.addLink(i, 7, kK[i] * scale[i] / 20.0);
  return net;
}

// A sigmoid unit with a self-loop on the non-Markov inputs (x, theta1,
// theta2, bias): Gomez's one-unit fully recurrent net, the output twinned by
// a hidden neuron that feeds it back. The weights are a cma-es winner on
// variant cosyne, rounded: it balances both variants' double pole.
RTNN oneUnit() {
  RTNN net(4, 1, Activation::Sigmoid);
  const std::array<double, 4> w{-0.27, -5.37, 7.41, 2.43};
  const int twin = net.addHiddenNeuron(Activation::Sigmoid);
  for (int target : {4, twin}) {
    for (int i = 0; i < 4; ++i) net.addLink(i, target, w[i]);
    net.addLink(twin, target, -4.87);
  }
  return net;
}

void expectSameTrajectory(const std::vector<CartPoleState>& ours, const std::vector<std::array<double, 6>>& twin) {
  ASSERT_EQ(ours.size(), twin.size());
  for (std::size_t k = 0; k < ours.size(); ++k) {
    const CartPoleState& s = ours[k];
    const std::array<double, 6> o{s.x, s.xDot, s.theta1, s.theta1Dot, s.theta2, s.theta2Dot};
    for (int i = 0; i < 6; ++i) ASSERT_NEAR(o[i], twin[k][i], 1e-9) << "action " << k + 1 << " variable " << i;
  }
}

// --- inputs, force, friction ----------------------------------------------------

TEST(PoleVariants, InputsAreTheCodesScaledStateAndTheirBias) {
  CartPoleState s;
  s.x = 1.2;
  s.xDot = -0.4;
  s.theta1 = 0.1;
  s.theta1Dot = 0.3;
  s.theta2 = -0.05;
  s.theta2Dot = 0.8;
  std::array<double, 7> in{};
  LiteraturePoleTask(true, variant("neat")).observe(s, in);
  EXPECT_EQ(in, (std::array<double, 7>{1.2 / 4.8, -0.4 / 2, 0.1 / 0.52, 0.3 / 2, -0.05 / 0.52, 0.8 / 2, 0.5}));
  LiteraturePoleTask(false, variant("neat")).observe(s, in);
  EXPECT_EQ((std::array<double, 4>{in[0], in[1], in[2], in[3]}),
            (std::array<double, 4>{1.2 / 4.8, 0.1 / 0.52, -0.05 / 0.52, 0.5}));
  LiteraturePoleTask(true, variant("cosyne")).observe(s, in);
  EXPECT_EQ(in,
            (std::array<double, 7>{1.2 / 2.4, -0.4 / 10, 0.1 / 0.628329, 0.3 / 5, -0.05 / 0.628329, 0.8 / 16, 1.0}));
  LiteraturePoleTask(false, variant("cosyne")).observe(s, in);
  EXPECT_EQ((std::array<double, 4>{in[0], in[1], in[2], in[3]}),
            (std::array<double, 4>{1.2 / 2.4, 0.1 / 0.52, -0.05 / 0.52, 1.0}));
  EXPECT_EQ(LiteraturePoleTask(true, variant("neat")).problem().inputs, 7u);
  EXPECT_EQ(LiteraturePoleTask(false, variant("cosyne")).problem().inputs, 4u);
  // Their names, in the same order (annevo report labels the network with them).
  EXPECT_EQ(LiteraturePoleTask(true, variant("neat")).neuronNames().inputs,
            (std::vector<std::string>{"x", "x_dot", "theta1", "theta1_dot", "theta2", "theta2_dot", "bias"}));
  EXPECT_EQ(LiteraturePoleTask(false, variant("cosyne")).neuronNames().inputs,
            (std::vector<std::string>{"x", "theta1", "theta2", "bias"}));
  EXPECT_EQ(LiteraturePoleTask(false, variant("neat")).neuronNames().outputs, (std::vector<std::string>{"force"}));
}

TEST(PoleVariants, ASigmoidOutputMapsToTwentyNewtonsAroundAHalfAndCosyneKeepsAMinimum) {
  const LiteraturePoleTask neat(false, variant("neat")), cosyne(false, variant("cosyne"));
  EXPECT_DOUBLE_EQ(neat.force(0.5), 0.0);
  EXPECT_DOUBLE_EQ(neat.force(1.0), 10.0);
  EXPECT_DOUBLE_EQ(neat.force(0.0), -10.0);
  EXPECT_DOUBLE_EQ(neat.force(0.75), 5.0);
  EXPECT_DOUBLE_EQ(neat.force(3.0), 10.0) << "a linear output is clamped to the force bound";
  EXPECT_DOUBLE_EQ(neat.force(std::numeric_limits<double>::quiet_NaN()), 10.0);
  EXPECT_DOUBLE_EQ(cosyne.force(0.5), 10.0 / 256) << "|F| >= 1/256 x 10 N: zero pushes right";
  EXPECT_DOUBLE_EQ(cosyne.force(0.4999), -10.0 / 256);
  EXPECT_DOUBLE_EQ(cosyne.force(0.501), 10.0 / 256);
  EXPECT_DOUBLE_EQ(cosyne.force(0.75), 5.0);
}

TEST(PoleVariants, NeatLeavesCartFrictionOutAndCosyneAppliesItToACartAtRest) {
  // Poles upright, cart at rest, no force: NEAT's cart stays exactly at rest;
  // ESP's sgn(0) = +1 friction pulls it towards -x.
  CartPoleState s;
  tasks::cartPoleAct<2, tasks::CartFriction::None>(s, 0.0);
  EXPECT_EQ(s.x, 0.0);
  EXPECT_EQ(s.xDot, 0.0);
  CartPoleState e;
  tasks::cartPoleAct<2, tasks::CartFriction::SignumNonNeg>(e, 0.0);
  EXPECT_LT(e.xDot, 0.0);
  CartPoleState a;
  tasks::cartPoleAct<2>(a, 0.0);
  EXPECT_EQ(a.xDot, 0.0) << "annevo: sgn(0) = 0";
}

// --- trajectories ------------------------------------------------------------------

TEST(PoleVariants, EachVariantsTrajectoryIsTheTwinsAndIsPinned) {
  struct Case {
    const char* variant;
    bool velocities;
    const Twin* twin;
    RTNN net;
    std::size_t actions;       // pinned: actions simulated of at most 1,000
    double x, theta1, theta2;  // pinned: the state after the last action
  };
  const tasks::PoleVariantSpec neat = *tasks::literaturePoleVariant("neat");
  const tasks::PoleVariantSpec cosyne = *tasks::literaturePoleVariant("cosyne");
  // The same controllers balance differently under each variant's inputs
  // and forces: the one-unit net holds variant cosyne's double pole and
  // loses NEAT's after 26 actions.
  const std::vector<Case> cases{
      {"neat", true, &kNeatDpv, lqr(neat), 1000, -0.055706223705673907, 0.011971198833500913, 0.013700650745057431},
      {"cosyne", true, &kCosyneDpv, lqr(cosyne), 1000, -0.055720824725911992, 0.012258699436051363,
       0.014036464919025672},
      {"neat", false, &kNeatDpnv, oneUnit(), 26, 0.47060048416308553, -0.52273732408222373, -0.77150641677864895},
      {"cosyne", false, &kCosyneDpnv, oneUnit(), 1000, -0.87126025014317765, 0.144360984527486, 0.17809846420170999},
  };
  for (const Case& c : cases) {
    const LiteraturePoleTask task(c.velocities, variant(c.variant));
    const std::vector<CartPoleState> ours = task.trajectory(c.net, 1000);
    SCOPED_TRACE(std::string(c.variant) + (c.velocities ? " dpv" : " dpnv"));
    expectSameTrajectory(ours, twinTrajectory(c.net, *c.twin, c.velocities, 1000));
    const CartPoleState& last = ours.back();
    EXPECT_EQ(ours.size(), c.actions);
    EXPECT_NEAR(last.x, c.x, 1e-12);
    EXPECT_NEAR(last.theta1, c.theta1, 1e-12);
    EXPECT_NEAR(last.theta2, c.theta2, 1e-12);
  }
}

// --- counting, fitness, protocol ------------------------------------------------------

TEST(PoleVariants, NeatsMarkovFitnessCountsTheFailingAction) {
  // An empty net outputs 0: -10 N on every action. NEAT's evalNet returns
  // `steps`, the failing action included; ESP's count as ours, the actions held.
  const RTNN empty(7, 1, Activation::Linear);
  const LiteraturePoleTask neat(true, variant("neat")), cosyne(true, variant("cosyne"));
  const std::uint64_t fell = neat.trajectory(empty, 1000).size();
  ASSERT_LT(fell, 1000u);
  EXPECT_DOUBLE_EQ(neat.evaluate(empty).fitness, static_cast<double>(fell));
  EXPECT_DOUBLE_EQ(cosyne.evaluate(empty).fitness, static_cast<double>(cosyne.trajectory(empty, 1000).size() - 1));
}

TEST(PoleVariants, TheDampingTermNeedsMoreThanAHundredStepsInNeatAndAHundredInCosyne) {
  const std::vector<double> jiggles(100, 0.01);  // sum 1
  const LiteraturePoleTask neat(false, variant("neat", "gruau")), cosyne(false, variant("cosyne", "gruau"));
  EXPECT_DOUBLE_EQ(neat.gruau(100, jiggles), 0.1 * 0.1) << "balanced_sum > 100 (experiments.cpp)";
  EXPECT_DOUBLE_EQ(cosyne.gruau(100, jiggles), 0.1 * 0.1 + 0.9 * 0.75) << "f2 = 0 only if t < 100 (JMLR 9)";
  std::vector<double> more(101, 0.01);
  EXPECT_DOUBLE_EQ(neat.gruau(101, more), 0.1 * 0.101 + 0.9 * 0.75) << "the last 100 of 101";
}

TEST(PoleVariants, WithTheChampionProtocolEvaluateScoresAThousandStepsAndTheTestDecides) {
  TaskOptions o = variant("neat", "gruau");
  const LiteraturePoleTask champion(true, o);
  EXPECT_TRUE(champion.testsChampion()) << "neat's default: NEAT's protocol";
  const RTNN net = lqr(champion.spec());
  const tasks::Evaluation e = champion.evaluate(net);
  EXPECT_FALSE(e.solved);
  EXPECT_EQ(e.steps, 1000u);
  EXPECT_GT(e.fitness, 0.1);
  const tasks::Evaluation test = champion.championTest(net);
  EXPECT_TRUE(test.solved);
  EXPECT_GT(test.steps, 100000u) << "the long run and the 625 starts";
  o.longTest = "all";
  const LiteraturePoleTask all(true, o);
  EXPECT_FALSE(all.testsChampion());
  EXPECT_TRUE(all.evaluate(net).solved);
  EXPECT_DOUBLE_EQ(all.evaluate(net).fitness, e.fitness) << "the same first 1,000 actions";
  EXPECT_GE(*all.generalization(net), 200);
}

TEST(PoleVariants, DefaultsAreTheVariantsAndEveryOptionIsChecked) {
  const TaskOptions neat = variant("neat", "gruau").resolved();
  EXPECT_DOUBLE_EQ(*neat.initialAngleRad, 0.07);
  EXPECT_EQ(*neat.gruauMinGeneralization, 200);
  EXPECT_EQ(*neat.longTest, "champion");
  const TaskOptions cosyne = variant("cosyne").resolved();
  EXPECT_DOUBLE_EQ(*cosyne.initialAngleRad, 4.0156035 * 0.0174532);
  EXPECT_EQ(*cosyne.gruauMinGeneralization, 0);
  EXPECT_EQ(*cosyne.longTest, "all") << "the steps fitness runs every net to the end";
  EXPECT_EQ(*TaskOptions{}.resolved().longTest, "all");

  auto message = [](const std::string& task, TaskOptions o) {
    try {
      tasks::makeTask(task, o);
    } catch (const annevo::UserError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("spv", variant("neat")).find("expected dpv or dpnv"), std::string::npos);
  EXPECT_NE(message("xor", variant("cosyne")).find("expected dpv or dpnv"), std::string::npos);
  EXPECT_NE(message("dpnv", variant("esp")).find("expected one of annevo, neat, cosyne"), std::string::npos);
  TaskOptions scaled = variant("neat");
  scaled.outputScale = 4.5;
  EXPECT_NE(message("dpnv", scaled).find("outputScale"), std::string::npos);
  TaskOptions champion = variant("cosyne");
  champion.longTest = "champion";
  EXPECT_NE(message("dpnv", champion).find("needs the gruau fitness"), std::string::npos);
  TaskOptions other = variant("neat", "gruau");
  other.longTest = "best";
  EXPECT_NE(message("dpnv", other).find("expected 'champion' or 'all'"), std::string::npos);
  EXPECT_THROW(LiteraturePoleTask(false, variant("neat")).evaluate(RTNN(3, 1)), annevo::UserError)
      << "the bias is an input";
}

}  // namespace
