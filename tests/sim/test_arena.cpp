// SimulationArenaComponent (thesis 5.2.1): add and remove robots and
// controllers during an experiment, reset the scene, load a new scene file,
// clear the scene; and the game manager's messages around those changes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "annevo/error.h"
#include "sim/arena.h"
#include "sim/controller.h"
#include "sim_test_util.h"

namespace {

// A component that runs an action on a given tick and records the messages.
class Script : public sim::GMComponent {
 public:
  Script() : GMComponent("Script") {}
  std::map<std::uint64_t, std::function<void()>> actions;
  std::vector<sim::Message> seen;
  void ProcessMessage(const sim::Message& m) override {
    if (m.type != sim::MessageType::Tick) seen.push_back(m);
    if (m.type == sim::MessageType::Tick)
      if (auto it = actions.find(m.tick); it != actions.end()) it->second();
  }
  int count(sim::MessageType t, const std::string& robot = "") const {
    int n = 0;
    for (const auto& m : seen) n += m.type == t && (robot.empty() || m.robot == robot);
    return n;
  }
};

const char* kTwoRobots = R"(<Scenario>
  <Map width="2" length="2"/>
  <Robot name="r0" x="0" y="0"/>
  <Robot name="r1" x="0.5" y="0.5"/>
  <Controller name="c0" type="Scripted" robotToControl="r0"><Param name="left" value="5"/><Param name="right" value="5"/></Controller>
  <Controller name="c1" type="Scripted" robotToControl="r1"><Param name="left" value="5"/><Param name="right" value="5"/></Controller>
</Scenario>)";

}  // namespace

TEST(Arena, AddsARobotAndItsControllerWhileRunning) {
  auto s = simtest::make(kTwoRobots);
  auto& script = static_cast<Script&>(s->gameManager().addComponent(std::make_unique<Script>()));
  script.actions[5] = [&] {
    sim::RobotSpec r;
    r.name = "late";
    r.pose = {-0.5, -0.5, 0, 0};
    s->arena().addRobot(r);
    sim::ControllerSpec c;
    c.name = "cl";
    c.type = "Scripted";
    c.robotToControl = "late";
    c.params = {{"left", "5"}, {"right", "5"}};
    s->arena().addController(c);
  };
  s->run(100);
  sim::Robot* late = s->gameManager().findRobot("late");
  ASSERT_NE(late, nullptr);
  EXPECT_EQ(s->arena().robots().size(), 3u);
  EXPECT_GT(late->pose().x, -0.5 + 0.05) << "its new controller drives it";
  EXPECT_EQ(script.count(sim::MessageType::RobotAdded, "late"), 1);
  EXPECT_EQ(s->gameManager().controllersOf("late").size(), 1u);
}

TEST(Arena, RemovesARobotWithItsControllersAtTheEndOfTheTicksMessages) {
  auto s = simtest::make(kTwoRobots);
  auto& script = static_cast<Script&>(s->gameManager().addComponent(std::make_unique<Script>()));
  bool stillThereDuringTheTick = false;
  script.actions[3] = [&] {
    s->arena().removeRobot("r1");
    stillThereDuringTheTick = s->gameManager().findRobot("r1") != nullptr;
  };
  script.actions[4] = [&] { s->arena().removeController("c0"); };
  s->run(10);
  EXPECT_TRUE(stillThereDuringTheTick);
  EXPECT_EQ(s->gameManager().findRobot("r1"), nullptr);
  EXPECT_EQ(s->gameManager().findController("c1"), nullptr);
  EXPECT_EQ(s->gameManager().findController("c0"), nullptr);
  EXPECT_NE(s->gameManager().findRobot("r0"), nullptr) << "removing a controller keeps its robot";
  EXPECT_EQ(script.count(sim::MessageType::RobotRemoved, "r1"), 1);
}

TEST(Arena, ResetPutsRobotsBackAtTheirStartPosesAndSendsReset) {
  auto s = simtest::make(kTwoRobots);
  auto& script = static_cast<Script&>(s->gameManager().addComponent(std::make_unique<Script>()));
  script.actions[50] = [&] { s->arena().resetScene(); };
  s->run(50);
  EXPECT_GT(s->gameManager().findRobot("r0")->pose().x, 0.02);
  s->step();  // tick 50: reset during the messages, then one physics step
  const sim::Pose p = s->gameManager().findRobot("r0")->pose();
  EXPECT_NEAR(p.x, 0.0, 0.002);
  EXPECT_NEAR(p.y, 0.0, 0.002);
  EXPECT_EQ(script.count(sim::MessageType::Reset), 1);
}

TEST(Arena, LoadsANewSceneFileAndClearsTheScene) {
  const auto file = std::filesystem::temp_directory_path() / "swarmsim_arena_load.xml";
  std::ofstream(file) << R"(<Scenario><Map width="1" length="1"/>
    <Robot name="n0" type="cubic" x="0.1"/><Robot name="n1" x="-0.2"/><Robot name="n2" x="-0.3" y="0.3"/>
    <Controller name="cn" type="Scripted" robotToControl="n1"><Param name="left" value="3"/></Controller>
  </Scenario>)";
  auto s = simtest::make(kTwoRobots);
  auto& script = static_cast<Script&>(s->gameManager().addComponent(std::make_unique<Script>()));
  script.actions[2] = [&] { s->arena().loadScene(file.string()); };
  s->run(5);
  EXPECT_EQ(s->gameManager().findRobot("r0"), nullptr);
  ASSERT_EQ(s->arena().robots().size(), 3u);
  EXPECT_EQ(s->arena().robots()[0]->type(), "cubic");
  EXPECT_NE(s->gameManager().findController("cn"), nullptr);
  EXPECT_NE(s->gameManager().findComponent("Script"), nullptr) << "components stay across a load";
  EXPECT_DOUBLE_EQ(s->gameManager().arenaBounds().maxX, 0.5) << "the new map";
  script.actions[7] = [&] { s->arena().clear(); };
  s->run(5);
  EXPECT_TRUE(s->arena().robots().empty());
  EXPECT_TRUE(s->gameManager().controllers().empty());
  s->run(5);  // an empty scene keeps ticking
  EXPECT_EQ(s->tick(), 15u);
}

TEST(Arena, ObjectsCanBeAddedFoundAndRemovedByComponents) {
  auto s = simtest::make(kTwoRobots);
  sim::GameManager& gm = s->gameManager();
  sim::ObjectSpec food;
  food.shape = sim::ObjectSpec::Shape::Sphere;
  food.radius = 0.02;
  food.position = {0.3, -0.4, 0.02};
  food.color = {0.55, 0.1, 0.75};
  const sim::ObjectId id = gm.addObject(food);
  EXPECT_TRUE(gm.hasObject(id));
  EXPECT_NEAR(gm.objectPosition(id).x, 0.3, 1e-12);
  EXPECT_EQ(gm.objects(), std::vector<sim::ObjectId>{id});
  // r0 stands 0.5 m from the food, r1 0.92 m.
  EXPECT_TRUE(gm.robotsNear(gm.objectPosition(id), 0.45).empty());
  const auto near = gm.robotsNear(gm.objectPosition(id), 0.55);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(near[0]->name(), "r0");
  EXPECT_TRUE(gm.removeObject(id));
  EXPECT_FALSE(gm.hasObject(id));
  EXPECT_FALSE(gm.removeObject(id));
  EXPECT_DOUBLE_EQ(gm.arenaBounds().minY, -1.0);
}

namespace {
// Robot r0's controller sends "ping" to r1 on tick 2; each counts what it gets.
class Echo : public sim::ControllerComponentBase {
 public:
  void ProcessMessage(const sim::Message& m) override {
    if (m.type == sim::MessageType::Tick && m.tick == 2 && robotName() == "r0") sendToRobot("r1", "ping", "hello");
    if (m.type == sim::MessageType::RobotMessage) {
      ++received;
      last = m.sender + ":" + m.topic + ":" + m.payload + "@" + std::to_string(m.tick);
    }
  }
  int received = 0;
  std::string last;
};
}  // namespace

TEST(Arena, ARobotMessageReachesOnlyTheReceiversControllersWithinTheTick) {
  auto s = simtest::make(kTwoRobots);
  sim::GameManager& gm = s->gameManager();
  gm.registerControllerType("Echo", [] { return std::make_unique<Echo>(); });
  sim::ControllerSpec spec;
  spec.className = "Echo";  // no type: a class registered in this world
  spec.name = "e0";
  spec.robotToControl = "r0";
  auto& e0 = static_cast<Echo&>(s->arena().addController(spec));
  spec.name = "e1";
  spec.robotToControl = "r1";
  auto& e1 = static_cast<Echo&>(s->arena().addController(spec));
  s->run(5);
  EXPECT_EQ(e0.received, 0);
  EXPECT_EQ(e1.received, 1);
  EXPECT_EQ(e1.last, "r0:ping:hello@2");
}

TEST(Arena, ARobotMessageTravelsNoFartherThanTheWorldsMessageRange) {
  // r0 and r1 start 0.71 m apart and drive side by side.
  for (const auto& [range, expected] : std::vector<std::pair<std::string, int>>{
           {"", 1}, {"0.8", 1}, {"0.6", 0}, {"inf", 1}}) {
    std::string xml = kTwoRobots;
    if (!range.empty()) xml.insert(xml.find("<Map"), "<World messageRange=\"" + range + "\"/>");
    auto s = simtest::make(xml);
    sim::GameManager& gm = s->gameManager();
    gm.registerControllerType("Echo", [] { return std::make_unique<Echo>(); });
    sim::ControllerSpec spec;
    spec.className = "Echo";
    spec.name = "e0";
    spec.robotToControl = "r0";
    s->arena().addController(spec);
    spec.name = "e1";
    spec.robotToControl = "r1";
    auto& e1 = static_cast<Echo&>(s->arena().addController(spec));
    s->run(5);
    EXPECT_EQ(e1.received, expected) << "messageRange=" << range;
  }
  EXPECT_THROW(simtest::make(std::string(kTwoRobots).insert(10, "<World messageRange=\"-1\"/>")),
               annevo::UserError);
}

TEST(Arena, MessagesStartTickAndStopArriveInOrder) {
  auto s = simtest::make(kTwoRobots);
  auto& script = static_cast<Script&>(s->gameManager().addComponent(std::make_unique<Script>()));
  s->run(3);
  s->finish();
  ASSERT_EQ(script.seen.size(), 2u);
  EXPECT_EQ(script.seen.front().type, sim::MessageType::Start);
  EXPECT_EQ(script.seen.back().type, sim::MessageType::Stop);
  EXPECT_EQ(script.seen.back().tick, 3u);
}
