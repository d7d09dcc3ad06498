// components::GlobalFoodController — the food of the food-gathering
// experiments (thesis 5.3.4). A game-manager component that
//   1. places `count` food objects at random free locations inside the arena
//      (bounds from GameManager::arenaBounds(); free = at least `margin` from
//      the walls, every robot and every object of GameManager::objects() —
//      other food and plugin bodies; the SDK does not list map bodies);
//   2. every tick, for each food object, finds the robots within
//      `eatDistance` of it (GameManager::robotsNear) and tells the first
//      one's controllers RobotFoundFood() (those that listen, i.e. implement
//      controllers::FoodListener);
//   3. removes that food and places a new one.
// Its random draws come from GameManager::componentRng(its name), so they
// depend only on the run seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "annevo/params.h"
#include "annevo/rng.h"
#include "sim/game_manager.h"

namespace components {

struct FoodConfig {
  int count = 5;
  double radius = 0.015;            // m, food ball radius
  sim::Color color{0.5, 0.0, 0.5};  // the food sensor's default colour
  double eatDistance = 0.06;        // m, robot centre to food centre
  double margin = 0.06;             // m, free space around a new food
  bool solid = false;               // robots drive through food (it is eaten, not pushed)

  // The <Plugin> parameters of libann.so (docs/plugin.md).
  static const std::vector<annevo::ParamSpec>& specs();
  static FoodConfig from(const annevo::ParamSet& params);
};

class GlobalFoodController : public sim::GMComponent {
 public:
  static constexpr const char* kName = "GlobalFoodController";
  GlobalFoodController(sim::GameManager& gm, FoodConfig config);

  void ProcessMessage(const sim::Message& message) override;
  // Checkpoints: the generator, the food's object ids and the counters (the
  // objects themselves are the world's).
  void saveState(annevo::StateWriter& out) const override;
  void loadState(annevo::StateReader& in) override;

  const FoodConfig& config() const { return config_; }
  const std::vector<sim::ObjectId>& food() const { return food_; }
  long long eaten() const { return eaten_; }
  // Placements that found no free spot in 200 tries (the last try was used).
  long long crowdedPlacements() const { return crowded_; }
  // Places the food now (done on the Start message otherwise).
  void placeAll();

 private:
  sim::ObjectId placeOne();
  bool isFree(double x, double y) const;

  sim::GameManager& gm_;
  FoodConfig config_;
  annevo::Rng rng_;
  std::vector<sim::ObjectId> food_;
  long long eaten_ = 0;
  long long crowded_ = 0;  // placements that found no free spot (warning counter)
};

}  // namespace components
