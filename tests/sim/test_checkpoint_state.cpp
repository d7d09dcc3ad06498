// Checkpoints of a running world (Simulation::saveState / loadState,
// docs/checkpoints.md): a world built afresh from the scenario and given the
// bytes of another holds the same state (it saves the same bytes again), and
// two such worlds step alike from there; what cannot be checkpointed is
// refused by name; bytes that do not fit are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>

#include "sim_test_util.h"

namespace {

namespace fs = std::filesystem;

// Everything a world keeps: noisy infrared, a camera, ground sensors,
// range-and-bearing broadcasts, cubic robots docking, a movable box, food
// placed, eaten and placed again by libann.so, and a robot driven by a saved
// network (AnnDriver).
std::string busyScenario() {
  const std::string net = std::string(ANNEVO_SOURCE_DIR) + "/scenarios/nets/wall_follower.dot";
  return R"(<Scenario>
  <World timeStep="0.01" seed="5"/>
  <Map width="0.7" length="0.7">
    <Box x="0.12" y="0.1" sx="0.05" sy="0.05" sz="0.05" mass="0.05" color="blue"/>
  </Map>
  <Robot name="a" x="-0.2" y="-0.2" yaw="45"><Sensor type="infrared" noise="0.1"/><Sensor type="ground" noise="0.05"/>
    <Sensor type="range-and-bearing" bytes="12" rangeNoise="0.01" loss="0.2"/></Robot>
  <Robot name="b" x="0.2" y="-0.2" yaw="135"><Sensor type="camera" pixels="8" noise="0.05"/>
    <Sensor type="range-and-bearing" bytes="12" rangeNoise="0.01" loss="0.2"/></Robot>
  <Robot name="w" x="-0.25" y="0.25" yaw="0"><Sensor type="infrared" name="ir"/></Robot>
  <Robot name="c" type="cubic" x="0.0" y="0.25" yaw="0"/>
  <Robot name="d" type="cubic" x="0.095" y="0.25" yaw="180"/>
  <Plugin name=")" + std::string(ANN_PLUGIN) +
         R"("><Param name="food" value="4"/><Param name="eatDistance" value="0.08"/></Plugin>
  <Controller name="ca" type="Scripted" robotToControl="a"><Param name="sequence" value="0:6,6; 3:-4,4; 4:6,5"/>
    <Param name="broadcast" value="hello"/></Controller>
  <Controller name="cb" type="Scripted" robotToControl="b"><Param name="left" value="5"/><Param name="right" value="6"/>
    <Param name="broadcast" value="world"/></Controller>
  <Controller name="cw" type="Plugin:)" + std::string(ANN_PLUGIN) +
         R"(" class="AnnDriver" robotToControl="w"><Param name="network" value=")" +
         net + R"("/><Param name="inputs" value="ir,bias"/><Param name="inputTiming" value="latched"/></Controller>
  <Controller name="cc" type="Scripted" robotToControl="c"><Param name="left" value="1"/><Param name="right" value="1"/>
    <Param name="dockAfter" value="0.2"/></Controller>
  <Controller name="cd" type="Scripted" robotToControl="d"><Param name="dockAfter" value="0.2"/></Controller>
</Scenario>)";
}

sim::PluginTrust trust() {
  sim::PluginTrust t = simtest::testTrust();
  t.folders.push_back(fs::path(ANN_PLUGIN).parent_path().string());
  return t;
}

std::unique_ptr<sim::Simulation> build(bool resuming, const std::string& xml = busyScenario()) {
  sim::RunOptions options{"", 5, resuming};
  return std::make_unique<sim::Simulation>(simtest::parse(xml, ".", trust()), options);
}

std::string failure(const std::function<void()>& f) {
  try {
    f();
  } catch (const annevo::UserError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CheckpointState, AWorldRestoredFromBytesHasTheSavedState) {
  auto original = build(false);
  original->run(700);
  const std::string bytes = original->saveState();
  auto restored = build(true);
  restored->loadState(bytes, "bytes");
  EXPECT_EQ(restored->tick(), 700u);
  sim::GameManager& a = original->gameManager();
  sim::GameManager& b = restored->gameManager();
  // Food was eaten and placed again: the ids moved on, and the same ones are in the restored world.
  ASSERT_EQ(a.objects().size(), 4u);
  EXPECT_NE(a.objects(), (std::vector<sim::ObjectId>{1, 2, 3, 4}));
  EXPECT_EQ(a.objects(), b.objects());
  for (sim::ObjectId id : a.objects()) {
    EXPECT_EQ(a.objectPosition(id).x, b.objectPosition(id).x);
    EXPECT_EQ(a.objectPosition(id).y, b.objectPosition(id).y);
  }
  ASSERT_EQ(a.robots().size(), b.robots().size());
  for (std::size_t i = 0; i < a.robots().size(); ++i) {
    const sim::Robot& ra = *a.robots()[i];
    const sim::Robot& rb = *b.robots()[i];
    // Poses and sensor readings bit for bit.
    EXPECT_EQ(ra.pose().x, rb.pose().x) << ra.name();
    EXPECT_EQ(ra.pose().y, rb.pose().y) << ra.name();
    EXPECT_EQ(ra.pose().yaw, rb.pose().yaw) << ra.name();
    EXPECT_EQ(ra.leftWheelSpeed(), rb.leftWheelSpeed()) << ra.name();
    EXPECT_EQ(ra.clock(), rb.clock()) << ra.name();
    for (std::size_t k = 0; k < ra.sensorCount(); ++k) {
      EXPECT_EQ(ra.sensor(k).values(), rb.sensor(k).values()) << ra.name() << " " << ra.sensor(k).name();
      EXPECT_EQ(ra.sensor(k).packets().size(), rb.sensor(k).packets().size()) << ra.name();
    }
    for (std::size_t k = 0; k < ra.connectorCount(); ++k) EXPECT_EQ(ra.connectedTo(k), rb.connectedTo(k));
  }
  // The docked pair is docked again; a's broadcasts were heard by b.
  EXPECT_EQ(a.findRobot("c")->connectedTo(0), "d:0");
  EXPECT_FALSE(b.findRobot("b")->findSensor("range-and-bearing")->packets().empty());
  // And everything else: it saves the very same bytes.
  const std::string again = restored->saveState();
  EXPECT_TRUE(again == bytes) << "first difference at byte "
                              << std::mismatch(bytes.begin(), bytes.end(), again.begin()).first - bytes.begin();
}

TEST(CheckpointState, TwoWorldsRestoredFromTheSameBytesStepAlike) {
  auto original = build(false);
  original->run(500);
  const std::string bytes = original->saveState();
  auto first = build(true), second = build(true);
  first->loadState(bytes, "bytes");
  second->loadState(bytes, "bytes");
  for (int i = 0; i < 1500; ++i) {
    first->step();
    second->step();
  }
  EXPECT_EQ(first->stateHash(), second->stateHash());
  const std::string after = first->saveState();
  EXPECT_TRUE(after == second->saveState());
  EXPECT_TRUE(after != bytes);
  EXPECT_EQ(first->tick(), 2000u);
}

TEST(CheckpointState, SavingAndRestoringAgainAtTheSameTickChangesNothing) {
  // A run that checkpoints rebuilds its world from the checkpoint's bytes
  // (docs/checkpoints.md); doing that twice at one tick changes nothing.
  auto original = build(false);
  original->run(300);
  auto once = build(true);
  once->loadState(original->saveState(), "bytes");
  const std::string first = once->saveState();
  auto twice = build(true);
  twice->loadState(first, "bytes");
  const std::string second = twice->saveState();
  EXPECT_EQ(first.size(), second.size());
  EXPECT_TRUE(first == second) << "first difference at byte "
                               << std::mismatch(first.begin(), first.end(), second.begin()).first - first.begin();
}

TEST(CheckpointState, AComponentWithoutHooksIsRefusedByName) {
  const std::string lib = SIM_TEST_PLUGIN;
  const std::string xml = "<Scenario><World timeStep=\"0.01\"/><Map width=\"1\" length=\"1\"/>"
                          "<Robot name=\"r0\" x=\"0\" y=\"0\"/><Plugin name=\"" +
                          lib + "\"><Param name=\"counter\" value=\"1\"/></Plugin></Scenario>";
  auto s = build(false, xml);
  s->run(3);
  const std::string message = failure([&] { s->saveState(); });
  EXPECT_NE(message.find("cannot be checkpointed"), std::string::npos) << message;
  EXPECT_NE(message.find("component '"), std::string::npos) << message;
}

TEST(CheckpointState, ARobotAddedDuringTheRunIsRefused) {
  auto s = build(false);
  s->run(2);
  sim::RobotSpec extra;
  extra.name = "late";
  extra.type = "epuck";
  extra.pose = {0.25, 0.0, 0.0, 0.0};
  s->arena().addRobot(extra);
  const std::string message = failure([&] { s->saveState(); });
  EXPECT_NE(message.find("robot 'late' was added"), std::string::npos) << message;
}

TEST(CheckpointState, TruncatedOrAlteredBytesAreRefused) {
  auto original = build(false);
  original->run(50);
  const std::string bytes = original->saveState();
  {
    auto s = build(true);
    const std::string message = failure([&] { s->loadState(bytes.substr(0, bytes.size() / 2), "half.bin"); });
    EXPECT_NE(message.find("half.bin"), std::string::npos) << message;
    EXPECT_NE(message.find("corrupt state"), std::string::npos) << message;
  }
  {
    auto s = build(true);
    const std::string message = failure([&] { s->loadState(bytes + "x", "long.bin"); });
    EXPECT_NE(message.find("long.bin"), std::string::npos) << message;
  }
  {
    // Another scenario's bytes: one robot fewer.
    std::string xml = busyScenario();
    const std::size_t from = xml.find("<Robot name=\"w\"");
    xml.erase(from, xml.find("</Robot>", from) + 8 - from);
    xml.erase(xml.find("<Controller name=\"cw\""), xml.find("</Controller>", xml.find("<Controller name=\"cw\"")) + 13 -
                                                          xml.find("<Controller name=\"cw\""));
    auto s = build(true, xml);
    const std::string message = failure([&] { s->loadState(bytes, "other.bin"); });
    EXPECT_NE(message.find("robots (the scenario's)"), std::string::npos) << message;
  }
}
