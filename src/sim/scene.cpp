// swarmsim host internals — the scene (scene.h).
#include "scene.h"

#include <algorithm>

#include "annevo/error.h"
#include "annevo/number_text.h"
#include "range_and_bearing.h"

namespace sim::detail {

namespace {
void hashBytes(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
}
Footprint footprintOf(const RobotModel& m, const Pose& p) {
  Footprint f;
  f.x = p.x;
  f.y = p.y;
  f.yaw = p.yaw;
  f.box = m.boxChassis;
  f.radius = m.radius;
  f.halfX = m.boxSize.x / 2;
  f.halfY = m.boxSize.y / 2;
  return f;
}

// Robots may touch (docking) but not overlap by more than this, m.
constexpr double kPlacementTolerance = 0.001;

}  // namespace

void Scene::build(const WorldSpec& world, const MapSpec& map) {
  destroy();
  world_ = std::make_unique<PhysicsWorld>(world, map);
  timeStep_ = world.timeStep;
}

void Scene::destroy() {
  ensureOdeThread();
  bodies_.clear();
  world_.reset();
}

RobotBody& Scene::addRobot(const RobotSpec& spec, const std::string& file, std::uint64_t tick) {
  const RobotModel* model = robotModel(spec.type);
  if (!model)
    throw annevo::UserError("robot '" + spec.name + "': unknown type '" + spec.type + "'; expected epuck or cubic",
                            file, spec.line);
  if (spec.name.empty()) throw annevo::UserError("a robot needs a name", file, spec.line);
  if (findRobot(spec.name))
    throw annevo::UserError("robot name '" + spec.name + "' is taken; expected a unique name", file, spec.line);
  if (bodies_.size() >= kMaxRobots)
    throw annevo::UserError("robot '" + spec.name + "': a world holds at most " + std::to_string(kMaxRobots) +
                                " robots (docs/scenario-format.md, \"<Robot>\")",
                            file, spec.line);
  // Placement: not overlapping another robot, a wall or a solid map body.
  const Footprint place = footprintOf(*model, spec.pose);
  const std::string where =
      "robot '" + spec.name + "' at (" + annevo::numberText(spec.pose.x) + ", " + annevo::numberText(spec.pose.y) + ")";
  const char* expected = "; expected a free spot (robots may touch, not overlap)";
  for (const auto& other : bodies_)
    if (place.overlaps(footprintOf(other->model(), other->pose()), kPlacementTolerance))
      throw annevo::UserError(where + " overlaps robot '" + other->name() + "' at (" +
                                  annevo::numberText(other->pose().x) + ", " + annevo::numberText(other->pose().y) +
                                  ")" + expected,
                              file, spec.line);
  if (const std::string occupant = world_->occupantOf(place, model->clearance + model->height, kPlacementTolerance);
      !occupant.empty())
    throw annevo::UserError(where + " overlaps " + occupant + expected, file, spec.line);
  ensureOdeThread();
  auto body = std::make_unique<RobotBody>(*world_, *model, spec, nextSerial_++, file);
  body->setPeers(&bodies_);
  body->setRecordRays(recordRays_);
  body->updateSensors(noise_, tick, static_cast<double>(tick) * timeStep_);
  bodies_.push_back(std::move(body));
  return *bodies_.back();
}

bool Scene::eraseRobot(const std::string& name) {
  auto it = std::find_if(bodies_.begin(), bodies_.end(), [&](const auto& r) { return r->name() == name; });
  if (it == bodies_.end()) return false;
  bodies_.erase(it);
  return true;
}

RobotBody* Scene::findRobot(const std::string& name) const {
  for (const auto& r : bodies_)
    if (r->name() == name) return r.get();
  return nullptr;
}

std::vector<Robot*> Scene::robots() const {
  std::vector<Robot*> out;
  for (const auto& r : bodies_) out.push_back(r.get());
  return out;
}

void Scene::reset(std::uint64_t tick) {
  for (auto& r : bodies_) {
    r->setPose(r->startPose());
    r->setWheelSpeeds(0, 0);
  }
  world_->resetMapBodies();
  for (auto& r : bodies_) r->updateSensors(noise_, tick, static_cast<double>(tick) * timeStep_);
}

void Scene::advance(double dt, std::uint64_t newTick) {
  for (auto& r : bodies_) r->applyActuators();
  world_->step(dt);
  world_->buildRayIndex();  // nothing moves until the sensors have read
  for (auto& r : bodies_) r->updateSensors(noise_, newTick, static_cast<double>(newTick) * timeStep_);
  RangeAndBearing::exchange(*world_, bodies_, noise_);
  world_->dropRayIndex();
}

void Scene::saveState(annevo::StateWriter& out) const {
  out.tag("scene");
  out.rng(noise_);
  world_->saveState(out);
  out.count(bodies_.size());
  for (const auto& r : bodies_) r->saveState(out);
  for (const auto& r : bodies_) r->saveLinks(out);
}

void Scene::loadState(annevo::StateReader& in) {
  in.tag("scene");
  in.rng(noise_);
  world_->loadState(in);
  const std::size_t at = in.position();
  const std::size_t n = in.count(kMaxRobots);
  if (n != bodies_.size())
    in.failAt(at, std::to_string(bodies_.size()) + " robots (the scenario's)", std::to_string(n));
  for (auto& r : bodies_) r->loadState(in);
  for (auto& r : bodies_) r->restoreLinks(in);
}

void Scene::recordRays(bool on) {
  recordRays_ = on;
  for (auto& r : bodies_) r->setRecordRays(on);
}

std::uint64_t Scene::stateHash() const {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const auto& r : bodies_) {
    hashBytes(h, r->name().data(), r->name().size());
    const dReal* p = dBodyGetPosition(r->chassis());
    const dReal* q = dBodyGetQuaternion(r->chassis());
    hashBytes(h, p, 3 * sizeof(dReal));
    hashBytes(h, q, 4 * sizeof(dReal));
  }
  return h;
}

void Scene::appendDrawItems(std::vector<DrawItem>& items) const {
  world_->appendDrawItems(items);
  for (const auto& r : bodies_) r->appendDrawItems(items);
}

void Scene::appendRays(std::vector<SensorRay>& rays) const {
  for (const auto& r : bodies_) r->appendRays(rays);
}

}  // namespace sim::detail
