// RobotController (thesis 5.3.3): evaluations of ticksPerDriver ticks, the
// stopping rules, re-evaluation, resets, logs, watch mode and bad parameters.
#include <gtest/gtest.h>

#include <cmath>

#include "ann/nn_io.h"
#include "controller_test_util.h"
#include "controllers/robot_controller.h"

using controllers::RobotController;

namespace {

int countLines(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

}  // namespace

TEST(RobotController, StopsAfterStopEvolutionGenerationsThenReevaluatesTheBest) {
  const std::string out = ctest::freshDir("stopgen");
  auto s = ctest::simulate(ctest::arena(), out);
  auto& c = dynamic_cast<RobotController&>(ctest::addRobotController(*s, {{"algorithm", "gnarl-classic"},
                                                                          {"PopulationSize", "4"},
                                                                          {"ticksPerDriver", "20"},
                                                                          {"stopEvolutionGeneration", "2"},
                                                                          {"reevaluate", "3"},
                                                                          {"stopSimulationWhenDone", "true"},
                                                                          {"savePng", "false"}}));
  s->run(10000);
  EXPECT_TRUE(s->gameManager().stopRequested());
  EXPECT_EQ(c.phase(), RobotController::Phase::Done);
  // GNARL classic evaluates all 4 of generation 0, then the 2 offspring of generation 1.
  EXPECT_EQ(c.algorithm()->generation(), 2u);
  EXPECT_EQ(c.evaluationsDone(), 4 + 2 + 3);
  EXPECT_EQ(s->tick(), static_cast<std::uint64_t>(20 * (4 + 2 + 3)));
  const std::string evals = ctest::readFile(out + "/evolver/evaluations.csv");
  EXPECT_EQ(countLines(evals, ",evolution,"), 6);
  EXPECT_EQ(countLines(evals, ",reevaluation,"), 3);
  const std::string gens = ctest::readFile(out + "/evolver/generations.csv");
  EXPECT_EQ(countLines(gens, "\nr0,"), 2);
  // The best network of evolution is saved and reads back.
  ann::NeuronNames names;
  const ann::RTNN best = ann::NNInput::readFromFile(out + "/evolver/best.dot", &names);
  EXPECT_EQ(best.incount(), 9u);
  EXPECT_EQ(best.outcount(), 2u);
  // Named by the sensors and wheels they are wired to (the default inputs ir,bias).
  EXPECT_EQ(names.inputs.front(), "ir0");
  EXPECT_EQ(names.inputs.back(), "bias");
  EXPECT_EQ(names.outputs, (std::vector<std::string>{"wheel.left", "wheel.right"}));
  // The logs end each row with the simulated time the evaluation ended at.
  EXPECT_NE(evals.find("robot,evaluation,generation,phase,fitness,neurons,links,time\nr0,1,0,evolution,"),
            std::string::npos);
  EXPECT_NE(evals.find(",0.2\n"), std::string::npos) << evals;  // the first of 20 ticks of 0.01 s
}

TEST(RobotController, StopsWhenAnEvaluationReachesStopEvolutionFitness) {
  auto s = ctest::simulate(ctest::arena(), "");
  auto& c = dynamic_cast<RobotController&>(ctest::addRobotController(
      *s, {{"PopulationSize", "5"}, {"ticksPerDriver", "10"}, {"stopEvolutionFitness", "-1000"}, {"reevaluate", "2"}}));
  s->run(100);
  // The first evaluation reaches -1000; its network is then re-evaluated twice
  // and drives from then on.
  EXPECT_EQ(c.phase(), RobotController::Phase::Done);
  EXPECT_EQ(c.evaluationsDone(), 3);
  EXPECT_EQ(c.reevaluationScores().size(), 2u);
  EXPECT_EQ(c.algorithm()->evaluations(), 0u);  // the batch of 5 was never completed
  EXPECT_FALSE(s->gameManager().stopRequested());
}

TEST(RobotController, ResetsTheRobotToItsStartPoseBetweenEvaluationsOnlyIfAsked) {
  for (bool reset : {true, false}) {
    auto s = ctest::simulate(ctest::arena(), "");
    ctest::addRobotController(*s, {{"ticksPerDriver", "60"},
                                   {"resetBetweenEvaluations", reset ? "true" : "false"},
                                   {"ThetaRange", "1"},
                                   {"algorithm", "random-search"}});
    s->run(60);  // exactly one evaluation
    const sim::Pose p = s->gameManager().findRobot("r0")->pose();
    const double moved = std::hypot(p.x, p.y);
    if (reset) {
      EXPECT_LT(moved, 5e-5);
    } else {
      EXPECT_GT(moved, 5e-4);
    }
  }
}

TEST(RobotController, WatchesASavedNetworkWithEvolutionOff) {
  const std::string dir = ctest::freshDir("watch");
  ann::RTNN net(9, 2);
  net.addLink(8, 9, 0.5);  // bias -> both wheels at half speed, forward
  net.addLink(8, 10, 0.5);
  ann::NNOutput::outputToFile(net, dir + "/net.dot", "dot");
  std::filesystem::create_directory(dir + "/out");  // the run folder, made by the host (swarmsim --output)
  auto s = ctest::simulate(ctest::arena(), dir + "/out", 1, dir);
  auto& c = dynamic_cast<RobotController&>(ctest::addRobotController(*s, {{"evolve", "false"},
                                                                          {"network", dir + "/net.dot"},
                                                                          {"ticksPerDriver", "50"},
                                                                          {"reevaluate", "2"},
                                                                          {"stopSimulationWhenDone", "true"},
                                                                          {"resetBetweenEvaluations", "false"}}));
  EXPECT_EQ(c.phase(), RobotController::Phase::Watching);
  EXPECT_EQ(c.algorithm(), nullptr);
  EXPECT_EQ(ann::NNOutput::toDot(c.currentNetwork()), ann::NNOutput::toDot(net));
  s->run(1000);
  EXPECT_EQ(s->tick(), 100u);
  EXPECT_EQ(countLines(ctest::readFile(dir + "/out/evolver/evaluations.csv"), ",watch,"), 2);
}

TEST(RobotController, UnknownOrBadParametersNameTheParameterAndTheLine) {
  auto fails = [](const sim::ParamMap& p, const std::string& needle) {
    auto s = ctest::simulate(ctest::arena(), "");
    try {
      ctest::addRobotController(*s, p);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const annevo::UserError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(e.line(), 3) << e.what();
    }
  };
  fails({{"tickPerDriver", "10"}}, "tickPerDriver");
  fails({{"algorithm", "hill-climbing"}}, "hill-climbing");
  fails({{"ticksPerDriver", "0"}}, "ticksPerDriver");
  fails({{"PopulationSize", "-3"}}, "PopulationSize");
  fails({{"fitness", "speed"}}, "speed");
  fails({{"fitness.side", "up"}, {"fitness", "wall-following"}}, "fitness");
  fails({{"evolve", "false"}}, "network");
  fails({{"evolve", "maybe"}}, "evolve");
  fails({{"network", "/nonexistent/net.dot"}}, "network");
  // a parameter of another algorithm
  fails({{"algorithm", "random-search"}, {"LikelihoodParam", "0.5"}}, "LikelihoodParam");
}

TEST(RobotController, ASeededRunIsIdenticalAndAnotherSeedIsNot) {
  auto run = [](std::uint64_t seed, const std::string& name) {
    const std::string out = ctest::freshDir(name);
    auto s = ctest::simulate(ctest::arena(), out, seed);
    ctest::addRobotController(
        *s, {{"PopulationSize", "4"}, {"ticksPerDriver", "50"}, {"savePng", "false"}, {"seed", std::to_string(seed)}});
    s->run(600);
    s->finish();
    return ctest::readFile(out + "/evolver/evaluations.csv");
  };
  const std::string a = run(5, "seed_a"), b = run(5, "seed_b"), c = run(6, "seed_c");
  EXPECT_EQ(countLines(a, "\nr0,"), 12);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(RobotController, ContinuesEvolutionFromASavedNetwork) {
  const std::string dir = ctest::freshDir("seednet");
  ann::RTNN net(9, 2);
  net.addLink(8, 9, 1.0);
  net.addLink(8, 10, 1.0);
  ann::NNOutput::outputToFile(net, dir + "/start.dot", "dot");
  auto s = ctest::simulate(ctest::arena(), "");
  auto& c = dynamic_cast<RobotController&>(ctest::addRobotController(
      *s, {{"network", dir + "/start.dot"}, {"PopulationSize", "4"}, {"ticksPerDriver", "10"}}));
  // GNARL's first network is the saved one; so is random search's.
  EXPECT_EQ(ann::NNOutput::toDot(c.currentNetwork()), ann::NNOutput::toDot(net));
  auto s3 = ctest::simulate(ctest::arena(), "");
  auto& r = dynamic_cast<RobotController&>(ctest::addRobotController(
      *s3, {{"network", dir + "/start.dot"}, {"algorithm", "random-search"}, {"ticksPerDriver", "10"}}));
  EXPECT_EQ(ann::NNOutput::toDot(r.currentNetwork()), ann::NNOutput::toDot(net));
  auto s2 = ctest::simulate(ctest::arena(), "");
  EXPECT_THROW(ctest::addRobotController(*s2, {{"network", dir + "/start.dot"}, {"algorithm", "neat"}}),
               annevo::UserError);
}
