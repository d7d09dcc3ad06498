// swarmsim host internals — the ODE world's part of a checkpoint (world.h,
// docs/checkpoints.md).
#include <algorithm>
#include <cmath>

#include "world.h"

namespace sim::detail {

namespace {

void writeVec(annevo::StateWriter& out, const Vec3& v) {
  out.f64(v.x);
  out.f64(v.y);
  out.f64(v.z);
}

Vec3 readVec(annevo::StateReader& in) {
  Vec3 v;
  v.x = in.f64();
  v.y = in.f64();
  v.z = in.f64();
  return v;
}

void writeSpec(annevo::StateWriter& out, const ObjectSpec& s) {
  out.u64(static_cast<std::uint64_t>(s.shape));
  out.str(s.name);
  writeVec(out, s.position);
  out.f64(s.yaw);
  out.f64(s.radius);
  out.f64(s.height);
  writeVec(out, s.size);
  out.f64(s.color.r);
  out.f64(s.color.g);
  out.f64(s.color.b);
  out.f64(s.mass);
  out.boolean(s.solid);
}

ObjectSpec readSpec(annevo::StateReader& in) {
  ObjectSpec s;
  const std::size_t at = in.position();
  const std::uint64_t shape = in.u64();
  if (shape > static_cast<std::uint64_t>(ObjectSpec::Shape::Box))
    in.failAt(at, "an object shape (0 sphere, 1 cylinder, 2 box)", std::to_string(shape));
  s.shape = static_cast<ObjectSpec::Shape>(shape);
  s.name = in.str();
  s.position = readVec(in);
  s.yaw = in.f64();
  s.radius = in.f64();
  s.height = in.f64();
  s.size = readVec(in);
  s.color.r = in.f64();
  s.color.g = in.f64();
  s.color.b = in.f64();
  s.mass = in.f64();
  s.solid = in.boolean();
  return s;
}

}  // namespace

// Position (3), quaternion (4), rotation matrix (12, ODE's 3x4), linear and
// angular velocity (3 + 3).
constexpr int kBodyValues = 25;

void writeBody(annevo::StateWriter& out, dBodyID body) {
  const dReal* p = dBodyGetPosition(body);
  const dReal* q = dBodyGetQuaternion(body);
  const dReal* R = dBodyGetRotation(body);
  const dReal* v = dBodyGetLinearVel(body);
  const dReal* w = dBodyGetAngularVel(body);
  for (int i = 0; i < 3; ++i) out.f64(p[i]);
  for (int i = 0; i < 4; ++i) out.f64(q[i]);
  for (int i = 0; i < 12; ++i) out.f64(R[i]);
  for (int i = 0; i < 3; ++i) out.f64(v[i]);
  for (int i = 0; i < 3; ++i) out.f64(w[i]);
  out.boolean(dBodyIsEnabled(body) != 0);
}

void readBody(annevo::StateReader& in, dBodyID body) {
  double x[kBodyValues];
  const std::size_t at = in.position();
  for (double& value : x) value = in.f64();
  for (double value : x)
    if (!std::isfinite(value)) in.failAt(at, "a body's finite position, orientation and velocities", "a non-finite number");
  dBodySetPosition(body, x[0], x[1], x[2]);
  const dQuaternion q = {x[3], x[4], x[5], x[6]};
  dBodySetQuaternion(body, q);  // moves the body's geoms; normalises q and derives R from it
  // ODE keeps the quaternion and the matrix side by side (a step derives one
  // from the other); the saved bits of both go back in place, so the body is
  // the saved one to the last bit, not a renormalised copy.
  std::copy(x + 3, x + 7, const_cast<dReal*>(dBodyGetQuaternion(body)));
  std::copy(x + 7, x + 19, const_cast<dReal*>(dBodyGetRotation(body)));
  dBodySetLinearVel(body, x[19], x[20], x[21]);
  dBodySetAngularVel(body, x[22], x[23], x[24]);
  if (in.boolean())
    dBodyEnable(body);
  else
    dBodyDisable(body);
}

void PhysicsWorld::saveState(annevo::StateWriter& out) const {
  out.tag("world");
  out.u64(odeRandSeed_);
  out.count(mapBodies_.size());
  for (const Body& b : mapBodies_) {
    out.boolean(b.body != nullptr);
    if (b.body) writeBody(out, b.body);
  }
  out.i64(nextObjectId_);
  out.count(objects_.size());
  for (const Body& b : objects_) {
    out.i64(b.id);
    writeSpec(out, b.spec);
    if (b.body) writeBody(out, b.body);
  }
}

void PhysicsWorld::loadState(annevo::StateReader& in) {
  in.tag("world");
  odeRandSeed_ = static_cast<unsigned long>(in.u64());
  std::size_t at = in.position();
  const std::size_t mapCount = in.count(1u << 20);
  if (mapCount != mapBodies_.size())
    in.failAt(at, std::to_string(mapBodies_.size()) + " map bodies (the scenario's)", std::to_string(mapCount));
  for (Body& b : mapBodies_) {
    at = in.position();
    const bool dynamic = in.boolean();
    if (dynamic != (b.body != nullptr))
      in.failAt(at, std::string("a ") + (b.body ? "movable" : "static") + " map body (the scenario's)",
                dynamic ? "a movable one" : "a static one");
    if (b.body) readBody(in, b.body);
  }
  const ObjectId next = in.i64();
  for (Body& b : objects_) destroyBody(b);
  objects_.clear();
  const std::size_t count = in.count(1u << 20);
  ObjectId last = 0;
  for (std::size_t i = 0; i < count; ++i) {
    at = in.position();
    const ObjectId id = in.i64();
    if (id <= last || id >= next)
      in.failAt(at, "object ids rising, below the next id " + std::to_string(next), std::to_string(id));
    last = id;
    at = in.position();
    const ObjectSpec spec = readSpec(in);
    if (const std::string problem = physicalProblem(spec); !problem.empty()) in.failAt(at, "a valid object", problem);
    objects_.push_back(makeBody(spec, GeomTag::Kind::Object, id));
    if (objects_.back().body) readBody(in, objects_.back().body);
  }
  nextObjectId_ = next;
}

}  // namespace sim::detail
