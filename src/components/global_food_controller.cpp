// components::GlobalFoodController (thesis 5.3.4); the algorithm is in the header.
#include "global_food_controller.h"

#include <algorithm>
#include <cmath>

#include "annevo/state_io.h"
#include "controllers/robot_controller.h"
#include "sim/controller.h"

namespace components {

const std::vector<annevo::ParamSpec>& FoodConfig::specs() {
  using annevo::ParamSpec;
  static const std::vector<ParamSpec> table = [] {
    const FoodConfig d;
    return std::vector<ParamSpec>{
        ParamSpec::integer("food", d.count, 0, 1000, "food items kept on the floor (no food component unless given)"),
        ParamSpec::real("foodRadius", d.radius, 1e-3, 0.5, "radius of a food ball, m"),
        ParamSpec::color("foodColor", {d.color.r, d.color.g, d.color.b}, "colour of the food"),
        ParamSpec::real("eatDistance", d.eatDistance, 0.0, 10.0, "robot centre to food centre at which it is eaten, m"),
        ParamSpec::real("foodMargin", d.margin, 0.0, 10.0, "free space around a new food item, m"),
    };
  }();
  return table;
}

FoodConfig FoodConfig::from(const annevo::ParamSet& p) {
  FoodConfig c;
  c.count = static_cast<int>(p.getInt("food"));
  c.radius = p.getDouble("foodRadius");
  const auto color = p.getColor("foodColor");
  c.color = {color[0], color[1], color[2]};
  c.eatDistance = p.getDouble("eatDistance");
  c.margin = p.getDouble("foodMargin");
  return c;
}

GlobalFoodController::GlobalFoodController(sim::GameManager& gm, FoodConfig config)
    : GMComponent(kName), gm_(gm), config_(config), rng_(gm.componentRng(kName)) {}

bool GlobalFoodController::isFree(double x, double y) const {
  const double m2 = config_.margin * config_.margin;
  for (const sim::Robot* r : gm_.robots()) {
    const sim::Pose p = r->pose();
    if ((p.x - x) * (p.x - x) + (p.y - y) * (p.y - y) < m2) return false;
  }
  // Other food and plugin bodies (GameManager::objects()).
  for (sim::ObjectId id : gm_.objects()) {
    const sim::Vec3 p = gm_.objectPosition(id);
    if ((p.x - x) * (p.x - x) + (p.y - y) * (p.y - y) < m2) return false;
  }
  // Walls and the map's boxes and cylinders: the ball must fit beside them.
  return gm_.floorIsFree(x, y, config_.radius);
}

sim::ObjectId GlobalFoodController::placeOne() {
  const sim::Bounds b = gm_.arenaBounds();
  // Keep `margin` from the walls (at least the ball's radius).
  const double inset = std::max(config_.margin, config_.radius);
  const double x0 = b.minX + inset, x1 = b.maxX - inset;
  const double y0 = b.minY + inset, y1 = b.maxY - inset;
  const double cx = (b.minX + b.maxX) / 2, cy = (b.minY + b.maxY) / 2;
  double x = cx, y = cy;
  bool found = false;
  // Rejection sampling; an arena too crowded for a free spot gets the last
  // candidate and the warning counter goes up.
  for (int attempt = 0; attempt < 200 && !found; ++attempt) {
    x = x1 > x0 ? x0 + (x1 - x0) * rng_.uniform() : cx;
    y = y1 > y0 ? y0 + (y1 - y0) * rng_.uniform() : cy;
    found = isFree(x, y);
  }
  if (!found) ++crowded_;
  sim::ObjectSpec s;
  s.shape = sim::ObjectSpec::Shape::Sphere;
  s.name = "food";
  s.position = {x, y, config_.radius};
  s.radius = config_.radius;
  s.color = config_.color;
  s.mass = 0.0;
  s.solid = config_.solid;
  return gm_.addObject(s);
}

void GlobalFoodController::placeAll() {
  for (sim::ObjectId id : food_) gm_.removeObject(id);
  food_.clear();
  for (int i = 0; i < config_.count; ++i) food_.push_back(placeOne());
}

void GlobalFoodController::saveState(annevo::StateWriter& out) const {
  out.tag("food");
  out.rng(rng_);
  out.count(food_.size());
  for (sim::ObjectId id : food_) out.i64(id);
  out.i64(eaten_);
  out.i64(crowded_);
}

void GlobalFoodController::loadState(annevo::StateReader& in) {
  in.tag("food");
  in.rng(rng_);
  const std::size_t n = in.count(1000);
  food_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t at = in.position();
    const sim::ObjectId id = in.i64();
    if (!gm_.hasObject(id)) in.failAt(at, "the id of a food object in the world", std::to_string(id));
    food_.push_back(id);
  }
  eaten_ = in.i64();
  crowded_ = in.i64();
}

void GlobalFoodController::ProcessMessage(const sim::Message& message) {
  if (message.type == sim::MessageType::Start) {
    placeAll();
    return;
  }
  if (message.type != sim::MessageType::Tick) return;
  if (food_.empty() && config_.count > 0) placeAll();
  for (std::size_t i = 0; i < food_.size(); ++i) {
    const sim::Vec3 p = gm_.objectPosition(food_[i]);
    const std::vector<sim::Robot*> near = gm_.robotsNear(p, config_.eatDistance);
    if (near.empty()) continue;
    // The first robot in scene order eats it.
    for (sim::ControllerComponentBase* c : gm_.controllersOf(near.front()->name()))
      if (auto* listener = dynamic_cast<controllers::FoodListener*>(c)) listener->RobotFoundFood();
    ++eaten_;
    gm_.removeObject(food_[i]);
    food_[i] = placeOne();
  }
}

}  // namespace components
