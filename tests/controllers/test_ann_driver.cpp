// AnnDriver (thesis 5.3.3): sensors -> inputs and outputs -> wheels are the
// exact affine maps of the scenario's parameters, with per-kind defaults.
#include <gtest/gtest.h>

#include "ann/nn_io.h"
#include "controllers/ann_driver.h"
#include "fake_robot.h"

using controllers::AnnDriver;
using controllers::DriverConfig;

namespace {

// The driver's config from <Param>s of a <Controller> on line 7 of test.xml.
DriverConfig configOf(sim::ParamMap p, const sim::Robot& r) {
  return DriverConfig::take(p, r, annevo::ParamOrigin{"controller 'c'", "test.xml", 7, {}, "parameter", {}});
}

ctest::FakeRobot robot() {
  ctest::FakeRobot r;
  r.sensors.emplace_back("ir", "infrared", std::vector<double>{0, 4095, 1000, 2000, 3000, 10, 20, 4095});
  r.sensors.emplace_back("ground", "ground", std::vector<double>{0.25, 0.5, 0.75});
  std::vector<sim::Color> px(12, sim::Color{0.85, 0.85, 0.85});
  px[0] = px[1] = px[2] = sim::Color{0.5, 0, 0.5};  // food in the left third
  px[6] = sim::Color{0.5, 0, 0.5};                  // one pixel in the middle third
  r.sensors.emplace_back("camera", "camera", std::vector<double>(36, 0.0), px);
  return r;
}

}  // namespace

TEST(AnnDriver, ByDefaultTheInputsAreInfraredOver4095AndABias) {
  const ctest::FakeRobot r = robot();
  const AnnDriver d(configOf({}, r));
  ASSERT_EQ(d.inputCount(), 9u);
  std::vector<double> in;
  d.readInputs(r, in);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_DOUBLE_EQ(in[k], r.sensors[0].values_[k] / 4095.0) << k;
  EXPECT_EQ(in[8], 1.0);
}

TEST(AnnDriver, ScaleShiftAndRangeAreExactPerGroup) {
  const ctest::FakeRobot r = robot();
  const sim::ParamMap p = {
      {"inputs", "ir:2,ground,food,bias"}, {"input.ir:2.scale", "0.5"}, {"input.ir:2.shift", "-3"},
      {"input.ground.range", "0,0.5"},     {"food.sectors", "3"},       {"input.bias.shift", "-0.25"}};
  const AnnDriver d(configOf(p, r));
  ASSERT_EQ(d.inputCount(), 1u + 3u + 3u + 1u);
  std::vector<double> in;
  d.readInputs(r, in);
  EXPECT_EQ(in[0], 1000 * 0.5 - 3);
  // [0, 0.5] -> [-1, 1]: x * 4 - 1
  EXPECT_EQ(in[1], 0.25 * 4 - 1);
  EXPECT_EQ(in[2], 0.5 * 4 - 1);
  EXPECT_EQ(in[3], 0.75 * 4 - 1);
  // food: the share of food pixels in each third of the image
  EXPECT_EQ(in[4], 3.0 / 4.0);
  EXPECT_EQ(in[5], 1.0 / 4.0);
  EXPECT_EQ(in[6], 0.0);
  EXPECT_EQ(in[7], 0.75);
}

TEST(AnnDriver, OutputsScaleShiftAndClampToTheWheelRange) {
  const ctest::FakeRobot r = robot();  // max wheel speed 6
  const AnnDriver byDefault(configOf({}, r));
  EXPECT_EQ(byDefault.mapOutputs(0.5, -0.25, 6.0), std::make_pair(3.0, -1.5));
  EXPECT_EQ(byDefault.mapOutputs(2.0, -7.0, 6.0), std::make_pair(6.0, -6.0));
  // a sigmoid's [0, 1] onto [-6, 6]
  const AnnDriver sig(configOf({{"output.range", "0,1"}}, r));
  EXPECT_EQ(sig.mapOutputs(0.0, 1.0, 6.0), std::make_pair(-6.0, 6.0));
  EXPECT_EQ(sig.mapOutputs(0.5, 0.75, 6.0), std::make_pair(0.0, 3.0));
  const AnnDriver aff(configOf({{"output.scale", "2"}, {"output.shift", "1"}}, r));
  EXPECT_EQ(aff.mapOutputs(1.0, -1.0, 6.0), std::make_pair(3.0, -1.0));
  // a diverged network stands still
  EXPECT_EQ(byDefault.mapOutputs(std::nan(""), 1.0, 6.0).first, 0.0);
}

TEST(AnnDriver, TickStepsTheNetworkAndSetsTheWheels) {
  ctest::FakeRobot r = robot();
  AnnDriver d(configOf({{"inputs", "ir:1,ir:2"}}, r));
  // input 0 (ir:1 = 4095 -> 1.0) drives the left wheel, input 1 (1000/4095) the right
  ann::RTNN net(2, 2);
  net.addLink(0, 2, 1.0);
  net.addLink(1, 3, -2.0);
  d.setNetwork(net);
  // Immediate input timing (the default, docs/rtnn.md): the direct links
  // answer this tick's readings.
  d.tick(r);
  EXPECT_DOUBLE_EQ(r.left, 6.0);
  EXPECT_DOUBLE_EQ(r.right, -2.0 * 1000.0 / 4095.0 * 6.0);
  // Latched: the inputs take their values in the first timestep, the outputs
  // see them in the second.
  AnnDriver latched(configOf({{"inputs", "ir:1,ir:2"}, {"inputTiming", "latched"}}, r));
  latched.setNetwork(net);
  latched.tick(r);
  EXPECT_EQ(r.left, 0.0);
  EXPECT_EQ(r.right, 0.0);
  latched.tick(r);
  EXPECT_DOUBLE_EQ(r.left, 6.0);
  EXPECT_DOUBLE_EQ(r.right, -2.0 * 1000.0 / 4095.0 * 6.0);
}

TEST(AnnDriver, BadMapsAreUserErrorsNamingTheParameter) {
  const ctest::FakeRobot r = robot();
  auto fails = [&](sim::ParamMap p, const std::string& needle) {
    try {
      configOf(p, r);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const annevo::UserError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("test.xml:7"), std::string::npos) << e.what();
    }
  };
  fails({{"inputs", "sonar"}}, "inputs");
  fails({{"inputs", "ir:8"}}, "ir:8");
  fails({{"input.ir.range", "1,0"}}, "input.ir.range");
  fails({{"input.ir.scael", "1"}}, "input.ir.scael");
  fails({{"output.range", "0,1"}, {"output.scale", "2"}}, "output.range");
  fails({{"food.color", "purple-ish"}}, "food.color");
  fails({{"inputs", "food"}, {"food.camera", "ir"}}, "camera");
  fails({{"inputTiming", "later"}}, "inputTiming");
}

namespace {

// DriverConfig::neuronNames (src/controllers/driver_names.cpp): every network
// input and output named by the sensor value or wheel it is wired to, in the
// driver's input order - the names RobotController saves in best.dot.
std::vector<std::string> inputNames(const sim::ParamMap& p) {
  return configOf(p, robot()).neuronNames().inputs;
}

}  // namespace

TEST(DriverNames, EverySensorValueFoodSectorAndTheBiasInInputOrder) {
  const ann::NeuronNames n =
      configOf({{"inputs", "ir,food,bias"}, {"food.sectors", "3"}}, robot()).neuronNames();
  EXPECT_EQ(n.inputs, (std::vector<std::string>{"ir0", "ir1", "ir2", "ir3", "ir4", "ir5", "ir6", "ir7", "food.left",
                                                "food.centre", "food.right", "bias"}));
  EXPECT_EQ(n.outputs, (std::vector<std::string>{"wheel.left", "wheel.right"}));
  EXPECT_EQ(inputNames({}), (std::vector<std::string>{"ir0", "ir1", "ir2", "ir3", "ir4", "ir5", "ir6", "ir7", "bias"}));
  EXPECT_EQ(inputNames({{"inputs", "ir:3,ground:1,food"}}), (std::vector<std::string>{"ir3", "ground1", "food"}));
  EXPECT_EQ(inputNames({{"inputs", "food"}, {"food.sectors", "2"}}),
            (std::vector<std::string>{"food.left", "food.right"}));
  EXPECT_EQ(inputNames({{"inputs", "food"}, {"food.sectors", "5"}}),
            (std::vector<std::string>{"food0", "food1", "food2", "food3", "food4"}));
}

// A value listed twice still gets names a .dot file can hold (each once).
TEST(DriverNames, RepeatedGroupsGetUniqueNamesThatSaveAndReadBack) {
  const DriverConfig c = configOf({{"inputs", "ir:3,ir:3,bias"}}, robot());
  const ann::NeuronNames n = c.neuronNames();
  EXPECT_EQ(n.inputs, (std::vector<std::string>{"ir3", "ir3#2", "bias"}));
  const ann::RTNN net(c.inputCount(), DriverConfig::kOutputs);
  ann::NeuronNames back;
  ann::NNInput::readFromString(ann::NNOutput::toDot(net, n), "names.dot", &back);
  EXPECT_EQ(back, n);
}
