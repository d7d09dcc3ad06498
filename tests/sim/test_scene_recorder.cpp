// sim::SceneRecorder (src/sim/scene_recorder.h): the replay file of
// `annevo report`. Read back with the report's own reader, it holds the
// arena, the robot named and moving, objects appearing and disappearing at
// their frames, and the same bytes on every run of a seeded scenario.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "annevo/error.h"
#include "report/inputs.h"
#include "scene_recorder.h"
#include "sim_test_util.h"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// 100 ticks of an e-puck driving a curve past a box; a food-like object is
// added at tick 25 and removed at tick 61 (between two recorded frames).
std::string record(const fs::path& file) {
  auto s = simtest::make(simtest::oneEpuck(4.0, 5.0, "", 1.0,
                                           "<Box name=\"crate\" x=\"0.3\" y=\"0.3\" sx=\"0.1\" sy=\"0.05\" sz=\"0.05\" "
                                           "yaw=\"30\" color=\"0.9 0.6 0.1\"/>"));
  sim::SceneRecorder recorder(*s, file.string(), 10);
  sim::ObjectId food = -1;
  for (int t = 1; t <= 100; ++t) {
    s->step();
    if (t == 25) {
      sim::ObjectSpec spec;
      spec.name = "food";
      spec.position = {-0.2, 0.1, 0.015};
      spec.radius = 0.015;
      spec.color = {0.5, 0, 0.5};
      spec.solid = false;
      food = s->gameManager().addObject(spec);
    }
    if (t == 61) s->gameManager().removeObject(food);
    recorder.afterTick(*s);
  }
  EXPECT_FALSE(fs::exists(file)) << "written under its final name before commit";
  recorder.commit(*s);
  return slurp(file);
}

}  // namespace

TEST(SceneRecorder, ReadsBackWithArenaRobotAndObjectLifetimes) {
  const fs::path dir = fs::temp_directory_path() / "annevo_test_scene_recorder";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string text = record(dir / "scene.jsonl");
  const report::Scene scene = report::parseScene(text, "scene.jsonl");
  EXPECT_EQ(scene.scenario, "inline.xml");
  EXPECT_EQ(scene.every, 10u);
  EXPECT_EQ(scene.floorWidth, 1.0);
  ASSERT_EQ(scene.times.size(), 11u);  // ticks 0, 10, ..., 100
  EXPECT_NEAR(scene.times.back(), 1.0, 1e-9);
  int walls = 0, floors = 0;
  const report::SceneBody *robot = nullptr, *food = nullptr, *crate = nullptr;
  for (const report::SceneBody& b : scene.bodies) {
    if (b.kind == "robot") robot = &b;
    if (b.kind == "object") food = &b;
    if (b.kind == "world" && b.size[2] < 0.01) ++floors;
    if (b.kind == "world" && std::abs(b.size[2] - 0.1) < 1e-9) ++walls;
    if (b.kind == "world" && std::abs(b.size[0] - 0.1) < 1e-9 && std::abs(b.size[1] - 0.05) < 1e-9) crate = &b;
  }
  EXPECT_EQ(floors, 1);
  EXPECT_EQ(walls, 4);
  ASSERT_NE(crate, nullptr);
  EXPECT_NEAR(crate->track[0].yaw, 30 * M_PI / 180, 1e-4);
  ASSERT_NE(robot, nullptr);
  EXPECT_EQ(robot->name, "r0");
  EXPECT_EQ(robot->type, "epuck");
  EXPECT_EQ(robot->shape, "cylinder");
  EXPECT_EQ(robot->track.size(), 11u);  // it moves every frame
  EXPECT_GT(robot->track.back().x, 0.02);
  ASSERT_NE(food, nullptr);
  EXPECT_EQ(food->born, 3u);                             // first seen at tick 30
  EXPECT_EQ(food->died, std::optional<std::size_t>(7));  // gone at tick 70
  EXPECT_EQ(food->track.size(), 1u);                     // static: written once
  // A seeded run writes the same bytes again.
  EXPECT_EQ(record(dir / "again.jsonl"), text);
}

TEST(SceneRecorder, AnUnwritableFileIsAUserError) {
  auto s = simtest::make(simtest::oneEpuck(0, 0));
  EXPECT_THROW(sim::SceneRecorder(*s, "/nonexistent-folder/scene.jsonl", 10), annevo::UserError);
}
