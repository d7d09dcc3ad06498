// Pole-cart actions per second: the double pole through our task
// (tasks::makeTask("dpv") evaluating a fixed RTNN) beside the bare equations in
// a plain loop (RK4 with the same constants, the same linear control law
// written inline, no network, no abstraction), in the same run. Prints the
// ratio; the goal is within 1.1x (DESIGN.md "Performance is measured").
//
// The fixed net is the LQR controller of tests/tasks/test_pole_balancing.cpp
// (6 inputs, 1 linear hidden neuron, 14 links): it balances the poles, so one
// evaluation is 100,000 actions and the loop never restarts.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>

#include "ann/rtnn.h"
#include "checked_reporter.h"
#include "tasks/cartpole.h"
#include "tasks/registry.h"

namespace {

constexpr std::uint64_t kActions = 100000;
constexpr double kOutputScale = 10.0;
constexpr std::array<double, 6> kKA{-0.68435, -1.73026, -48.13871, -12.87793, 48.85802, 4.06916};
constexpr double kKB = -0.72842;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::array<double, 6> kScale{2.4, 10.0, 36 * kDeg, 5.0, 36 * kDeg, 16.0};

ann::RTNN lqrNet() {
  ann::RTNN net(6, 1, ann::Activation::Linear);
  const int h = net.addHiddenNeuron(ann::Activation::Linear);
  for (int i = 0; i < 6; ++i) {
    net.addLink(i, 6, kKA[i] * kScale[i] / kOutputScale);
    net.addLink(i, h, kKA[i] * kScale[i] / kOutputScale);
  }
  net.addLink(h, h, kKB);
  net.addLink(h, 6, kKB);
  return net;
}

void BM_DoublePoleThroughTask(benchmark::State& st) {
  tasks::TaskOptions o;
  o.outputScale = kOutputScale;
  o.successSteps = kActions;
  // The LQR net and the bare loop below answer the previous observation (the
  // latched input timing); the immediate default differs only by copying the
  // 6 inputs into the states before the step.
  o.inputTiming = ann::InputTiming::Latched;
  const auto task = tasks::makeTask("dpv", o);
  const ann::RTNN net = lqrNet();
  std::uint64_t actions = 0;
  for (auto _ : st) {
    const tasks::Evaluation e = task->evaluate(net);
    if (!e.solved) st.SkipWithError("the fixed net did not balance");
    actions += e.steps;
    benchmark::DoNotOptimize(e.fitness);
  }
  st.counters["actions/s"] = benchmark::Counter(static_cast<double>(actions), benchmark::Counter::kIsRate);
}

// --- the bare equations: plain arrays, one function, nothing else ------------
// y = x, xDot, theta1, theta1Dot, theta2, theta2Dot. Wieland's equations with
// the constants of docs/pole-balancing.md.
inline void bareRate(const double* y, double f, double* d) {
  const double c1 = std::cos(y[2]), s1 = std::sin(y[2]), c2 = std::cos(y[4]), s2 = std::sin(y[4]);
  const double t1 = 0.000002 * y[3] / 0.05, t2 = 0.000002 * y[5] / 0.0005;
  const double fi = 0.05 * y[3] * y[3] * s1 + 0.075 * c1 * (t1 - 9.8 * s1) + 0.0005 * y[5] * y[5] * s2 +
                    0.0075 * c2 * (t2 - 9.8 * s2);
  const double mi = 0.1 * (1 - 0.75 * c1 * c1) + 0.01 * (1 - 0.75 * c2 * c2);
  const double sgn = y[1] > 0 ? 1.0 : (y[1] < 0 ? -1.0 : 0.0);
  const double xdd = (f - 0.0005 * sgn + fi) / (1.0 + mi);
  d[0] = y[1];
  d[1] = xdd;
  d[2] = y[3];
  d[3] = -0.75 * (xdd * c1 - 9.8 * s1 + t1) / 0.5;
  d[4] = y[5];
  d[5] = -0.75 * (xdd * c2 - 9.8 * s2 + t2) / 0.05;
}

std::uint64_t bareRun(std::uint64_t actions, double startAngle) {
  double y[6] = {0, 0, startAngle, 0, 0, 0};
  double prev[6] = {0, 0, 0, 0, 0, 0};  // the previous observation (the net's delay)
  double u = 0.0;
  const double h = 0.01;
  for (std::uint64_t k = 0; k < actions; ++k) {
    double cmd = kKB * u;
    for (int i = 0; i < 6; ++i) cmd += kKA[i] * prev[i];
    for (int i = 0; i < 6; ++i) prev[i] = y[i];
    u = cmd;
    const double f = cmd > 10 ? 10 : (cmd < -10 ? -10 : cmd);
    for (int s = 0; s < 2; ++s) {
      double k1[6], k2[6], k3[6], k4[6], t[6];
      bareRate(y, f, k1);
      for (int i = 0; i < 6; ++i) t[i] = y[i] + 0.5 * h * k1[i];
      bareRate(t, f, k2);
      for (int i = 0; i < 6; ++i) t[i] = y[i] + 0.5 * h * k2[i];
      bareRate(t, f, k3);
      for (int i = 0; i < 6; ++i) t[i] = y[i] + h * k3[i];
      bareRate(t, f, k4);
      for (int i = 0; i < 6; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    if (std::fabs(y[0]) > 2.4 || std::fabs(y[2]) > 36 * kDeg || std::fabs(y[4]) > 36 * kDeg) return k;
  }
  return actions;
}

void BM_DoublePoleBareEquations(benchmark::State& st) {
  std::uint64_t actions = 0;
  double startAngle = 0.07;
  for (auto _ : st) {
    benchmark::DoNotOptimize(startAngle);  // opaque: the run cannot be hoisted out of the loop
    const std::uint64_t held = bareRun(kActions, startAngle);
    if (held != kActions) st.SkipWithError("the bare loop did not balance");
    actions += held;
    benchmark::DoNotOptimize(held);
  }
  st.counters["actions/s"] = benchmark::Counter(static_cast<double>(actions), benchmark::Counter::kIsRate);
}

// The task's physics (include/tasks/cartpole.h) under the same inline law, no
// network: separates the cost of our integrator from the cost of the RTNN step.
void BM_DoublePoleHeaderPhysicsNoNet(benchmark::State& st) {
  std::uint64_t actions = 0;
  double startAngle = 0.07;
  for (auto _ : st) {
    benchmark::DoNotOptimize(startAngle);
    tasks::CartPoleState s;
    s.theta1 = startAngle;
    std::array<double, 6> prev{};
    double u = 0.0;
    std::uint64_t k = 0;
    for (; k < kActions; ++k) {
      double cmd = kKB * u;
      for (int i = 0; i < 6; ++i) cmd += kKA[i] * prev[i];
      prev = {s.x, s.xDot, s.theta1, s.theta1Dot, s.theta2, s.theta2Dot};
      u = cmd;
      tasks::cartPoleAct<2>(s, tasks::cartPoleForce(cmd, 1.0));
      if (!tasks::cartPoleWithinBounds<2>(s)) break;
    }
    if (k != kActions) st.SkipWithError("did not balance");
    actions += k;
  }
  st.counters["actions/s"] = benchmark::Counter(static_cast<double>(actions), benchmark::Counter::kIsRate);
}

// Five repetitions each; the ratio is taken of the best (least disturbed) rates,
// since the machine is shared. --benchmark_enable_random_interleaving=true
// interleaves the repetitions.
BENCHMARK(BM_DoublePoleHeaderPhysicsNoNet)->Unit(benchmark::kMillisecond)->MinTime(0.5)->Repetitions(5);
BENCHMARK(BM_DoublePoleBareEquations)->Unit(benchmark::kMillisecond)->MinTime(0.5)->Repetitions(5);
BENCHMARK(BM_DoublePoleThroughTask)->Unit(benchmark::kMillisecond)->MinTime(0.5)->Repetitions(5);

// Console output plus, at the end, the best rate of each benchmark over its
// repetitions and the ratio bare / task.
class RatioReporter : public bench::CheckedReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    CheckedReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration) continue;
      auto it = r.counters.find("actions/s");
      if (it == r.counters.end()) continue;
      std::string name = r.run_name.function_name;
      double& best = best_[name];
      if (it->second.value > best) best = it->second.value;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    double bare = 0, task = 0, header = 0;
    for (const auto& [name, v] : best_) {
      std::printf("best %-36s %12.0f actions/s\n", name.c_str(), v);
      if (name.find("Bare") != std::string::npos) bare = v;
      if (name.find("ThroughTask") != std::string::npos) task = v;
      if (name.find("HeaderPhysics") != std::string::npos) header = v;
    }
    if (bare > 0 && task > 0)
      std::printf("double pole: bare / task = %.3fx (goal <= 1.1x); bare / header physics = %.3fx\n", bare / task,
                  header > 0 ? bare / header : 0.0);
  }

 private:
  std::map<std::string, double> best_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return reporter.exitCode();
}
