// DriverConfig::neuronNames (src/controllers/driver_names.cpp): every network
// input and output named by the sensor value or wheel it is wired to, in the
// driver's input order - the names RobotController saves in best.dot.
#include <gtest/gtest.h>

#include "ann/nn_io.h"
#include "controllers/ann_driver.h"
#include "fake_robot.h"

using controllers::DriverConfig;

namespace {

controllers::ParamErrorFn errors() {
  return [](const std::string& k, const std::string& e, const std::string& g) {
    return annevo::UserError("parameter '" + k + "': expected " + e + ", got '" + g + "'", "test.xml", 7);
  };
}

ctest::FakeRobot robot() {
  ctest::FakeRobot r;
  r.sensors.emplace_back("ir", "infrared", std::vector<double>(8, 0.0));
  r.sensors.emplace_back("ground", "ground", std::vector<double>(3, 0.0));
  r.sensors.emplace_back("camera", "camera", std::vector<double>(36, 0.0), std::vector<sim::Color>(12));
  return r;
}

std::vector<std::string> inputNames(const sim::ParamMap& p) {
  return DriverConfig::fromParams(p, robot(), errors()).neuronNames().inputs;
}

}  // namespace

TEST(DriverNames, EverySensorValueFoodSectorAndTheBiasInInputOrder) {
  const ann::NeuronNames n =
      DriverConfig::fromParams({{"inputs", "ir,food,bias"}, {"food.sectors", "3"}}, robot(), errors()).neuronNames();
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
  const DriverConfig c = DriverConfig::fromParams({{"inputs", "ir:3,ir:3,bias"}}, robot(), errors());
  const ann::NeuronNames n = c.neuronNames();
  EXPECT_EQ(n.inputs, (std::vector<std::string>{"ir3", "ir3#2", "bias"}));
  const ann::RTNN net(c.inputCount(), DriverConfig::kOutputs);
  ann::NeuronNames back;
  ann::NNInput::readFromString(ann::NNOutput::toDot(net, n), "names.dot", &back);
  EXPECT_EQ(back, n);
}
