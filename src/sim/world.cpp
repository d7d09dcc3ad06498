// swarmsim host internals — the ODE world (see world.h).
#include "world.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <mutex>

#include "annevo/error.h"

namespace sim::detail {

namespace {

thread_local const std::string* odeFile = nullptr;

std::string odeText(int num, const char* msg, va_list ap) {
  char text[1024];
  std::vsnprintf(text, sizeof text, msg ? msg : "", ap);
  return std::to_string(num) + ": " + text;
}

// ODE's dError and dDebug abort the process when their handler returns: these
// never return, they throw.
[[noreturn]] void odeFailure(const char* kind, int num, const char* msg, va_list ap) {
  throw annevo::UserError(std::string("the physics engine (ODE) failed (") + kind + " " + odeText(num, msg, ap) +
                              "); expected physical values ODE can handle: see docs/scenario-format.md, "
                              "\"Physical ranges\"",
                          odeFile ? *odeFile : std::string());
}

extern "C" void onOdeError(int num, const char* msg, va_list ap) { odeFailure("error", num, msg, ap); }
extern "C" void onOdeDebug(int num, const char* msg, va_list ap) { odeFailure("internal error", num, msg, ap); }
extern "C" void onOdeMessage(int num, const char* msg, va_list ap) {
  const std::string where = odeFile ? *odeFile + ": " : std::string();
  std::fprintf(stderr, "%sODE warning %s\n", where.c_str(), odeText(num, msg, ap).c_str());
}

}  // namespace

OdeFileScope::OdeFileScope(const std::string& file) : previous_(odeFile) { odeFile = &file; }
OdeFileScope::~OdeFileScope() { odeFile = previous_; }

void ensureOdeThread() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetErrorHandler(onOdeError);
    dSetDebugHandler(onOdeDebug);
    dSetMessageHandler(onOdeMessage);
  });
  thread_local bool allocated = false;
  if (!allocated) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    allocated = true;
  }
}

void toRowMajor(const dReal* R, double out[9]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[r * 3 + c] = R[r * 4 + c];
}

namespace {
GeomTag* tagOf(dGeomID g) { return static_cast<GeomTag*>(dGeomGetData(g)); }

// Contact surface parameters. Wheels grip the floor (Coulomb mu = 1, friction
// pyramid approximation); casters and chassis slide on it without friction (they
// stand for the e-puck's sliders); everything else has mu = 0.4.
void surfaceFor(const GeomTag& a, const GeomTag& b, dSurfaceParameters& s) {
  s.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
  s.soft_erp = 0.6;
  s.soft_cfm = 1e-5;
  const bool groundA = a.kind == GeomTag::Kind::Ground, groundB = b.kind == GeomTag::Kind::Ground;
  const GeomTag& other = groundA ? b : a;
  if (groundA || groundB) {
    if (other.kind == GeomTag::Kind::Wheel) s.mu = 1.0;
    else if (other.kind == GeomTag::Kind::Caster || other.kind == GeomTag::Kind::Chassis) s.mu = 0.0;
    else s.mu = 0.5;
  } else {
    s.mu = 0.4;
  }
}
}  // namespace

PhysicsWorld::PhysicsWorld(const WorldSpec& world, const MapSpec& map) : map_(map) {
  ensureOdeThread();
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, world.gravity);
  dWorldSetERP(world_, 0.2);
  dWorldSetCFM(world_, 1e-6);
  dWorldSetQuickStepNumIterations(world_, world.solverIterations);
  dWorldSetAutoDisableFlag(world_, 0);
  // Each world its own self-threaded implementation: ODE's shared default
  // aborts when two worlds step at once (DESIGN.md pitfalls).
  threading_ = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_), threading_);

  space_ = dHashSpaceCreate(nullptr);
  dHashSpaceSetLevels(space_, -6, 1);  // cells 1.6 cm .. 2 m
  contacts_ = dJointGroupCreate(0);
  ray_ = dCreateRay(nullptr, 1.0);
  dGeomRaySetClosestHit(ray_, 1);

  floorTag_.kind = GeomTag::Kind::Ground;
  floorTag_.color = map_.floorColor;
  ground_ = dCreatePlane(space_, 0, 0, 1, 0);
  dGeomSetData(ground_, &floorTag_);

  if (map_.walls) {
    const double w = map_.width, l = map_.length, t = map_.wallThickness, h = map_.wallHeight;
    GeomTag* tag = newTag({GeomTag::Kind::Wall, map_.wallColor, -1, -1, true});
    struct WallBox { double x, y, lx, ly; } boxes[4] = {
        {0, l / 2 + t / 2, w + 2 * t, t}, {0, -l / 2 - t / 2, w + 2 * t, t},
        {w / 2 + t / 2, 0, t, l}, {-w / 2 - t / 2, 0, t, l}};
    for (const auto& b : boxes) {
      dGeomID g = dCreateBox(space_, b.lx, b.ly, h);
      dGeomSetPosition(g, b.x, b.y, h / 2);
      dGeomSetData(g, tag);
      walls_.push_back(g);
    }
  }
  for (const auto& m : map_.objects) mapBodies_.push_back(makeBody(m.object, GeomTag::Kind::MapBody, -1));
}

PhysicsWorld::~PhysicsWorld() {
  ensureOdeThread();
  for (auto& b : objects_) destroyBody(b);
  for (auto& b : mapBodies_) destroyBody(b);
  for (dGeomID g : walls_) dGeomDestroy(g);
  dGeomDestroy(ground_);
  dGeomDestroy(ray_);
  dJointGroupDestroy(contacts_);
  dSpaceDestroy(space_);
  dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
  dWorldDestroy(world_);
  dThreadingFreeImplementation(threading_);
}

Bounds PhysicsWorld::bounds() const {
  return {-map_.width / 2, map_.width / 2, -map_.length / 2, map_.length / 2};
}

PhysicsWorld::Body PhysicsWorld::makeBody(const ObjectSpec& spec, GeomTag::Kind kind, ObjectId id) {
  Body b;
  b.spec = spec;
  b.id = id;
  switch (spec.shape) {
    case ObjectSpec::Shape::Sphere: b.geom = dCreateSphere(space_, spec.radius); break;
    case ObjectSpec::Shape::Cylinder: b.geom = dCreateCylinder(space_, spec.radius, spec.height); break;
    case ObjectSpec::Shape::Box: b.geom = dCreateBox(space_, spec.size.x, spec.size.y, spec.size.z); break;
  }
  dGeomSetData(b.geom, newTag({kind, spec.color, -1, id, spec.solid}));
  dMatrix3 R;
  dRFromAxisAndAngle(R, 0, 0, 1, spec.yaw);
  if (spec.mass > 0) {
    b.body = dBodyCreate(world_);
    dMass m;
    switch (spec.shape) {
      case ObjectSpec::Shape::Sphere: dMassSetSphereTotal(&m, spec.mass, spec.radius); break;
      case ObjectSpec::Shape::Cylinder: dMassSetCylinderTotal(&m, spec.mass, 3, spec.radius, spec.height); break;
      case ObjectSpec::Shape::Box: dMassSetBoxTotal(&m, spec.mass, spec.size.x, spec.size.y, spec.size.z); break;
    }
    dBodySetMass(b.body, &m);
    dGeomSetBody(b.geom, b.body);
    dBodySetPosition(b.body, spec.position.x, spec.position.y, spec.position.z);
    dBodySetRotation(b.body, R);
    // Rolling and sliding bodies come to rest (rolling friction stand-in).
    dBodySetLinearDamping(b.body, 0.02);
    dBodySetAngularDamping(b.body, 0.05);
  } else {
    dGeomSetPosition(b.geom, spec.position.x, spec.position.y, spec.position.z);
    dGeomSetRotation(b.geom, R);
  }
  return b;
}

void PhysicsWorld::destroyBody(Body& b) {
  if (b.geom) dGeomDestroy(b.geom);
  if (b.body) dBodyDestroy(b.body);
  b.geom = nullptr;
  b.body = nullptr;
}

ObjectId PhysicsWorld::addObject(const ObjectSpec& spec) {
  if (const std::string problem = physicalProblem(spec); !problem.empty())
    throw annevo::UserError("object '" + spec.name + "' added by a plugin: " + problem);
  const ObjectId id = nextObjectId_++;
  objects_.push_back(makeBody(spec, GeomTag::Kind::Object, id));
  return id;
}

bool PhysicsWorld::removeObject(ObjectId id) {
  auto it = std::find_if(objects_.begin(), objects_.end(), [id](const Body& b) { return b.id == id; });
  if (it == objects_.end()) return false;
  destroyBody(*it);
  objects_.erase(it);
  return true;
}

bool PhysicsWorld::hasObject(ObjectId id) const {
  return std::any_of(objects_.begin(), objects_.end(), [id](const Body& b) { return b.id == id; });
}

Vec3 PhysicsWorld::objectPosition(ObjectId id) const {
  auto it = std::find_if(objects_.begin(), objects_.end(), [id](const Body& b) { return b.id == id; });
  assert(it != objects_.end() && "objectPosition of an unknown object");
  const dReal* p = dGeomGetPosition(it->geom);
  return {p[0], p[1], p[2]};
}

std::vector<ObjectId> PhysicsWorld::objectIds() const {
  std::vector<ObjectId> ids;
  for (const auto& b : objects_) ids.push_back(b.id);
  return ids;
}

namespace {

// Distance from (px, py) to the rectangle [-hx, hx] x [-hy, hy] (0 inside).
double distanceToRect(double px, double py, double hx, double hy) {
  const double dx = std::max(std::fabs(px) - hx, 0.0), dy = std::max(std::fabs(py) - hy, 0.0);
  return std::hypot(dx, dy);
}

// Distance on the floor plane from (x, y) to the footprint of geom g: boxes
// as rotated rectangles, upright cylinders and spheres as discs, anything
// else by its bounding box. Computed, not collided: ODE's box-cylinder test
// misses a box lying wholly inside a cylinder.
double footprintDistance(dGeomID g, double x, double y) {
  const dReal* c = dGeomGetPosition(g);
  const double px = x - c[0], py = y - c[1];
  switch (dGeomGetClass(g)) {
    case dBoxClass: {
      dVector3 len;
      dGeomBoxGetLengths(g, len);
      const dReal* R = dGeomGetRotation(g);  // 3x4, row-major: local x axis = column 0
      const double lx = R[0] * px + R[4] * py, ly = R[1] * px + R[5] * py;
      return distanceToRect(lx, ly, len[0] / 2, len[1] / 2);
    }
    case dCylinderClass: {
      dReal radius, length;
      dGeomCylinderGetParams(g, &radius, &length);
      return std::max(std::hypot(px, py) - radius, 0.0);
    }
    case dSphereClass:
      return std::max(std::hypot(px, py) - dGeomSphereGetRadius(g), 0.0);
    default: {
      dReal aabb[6];
      dGeomGetAABB(g, aabb);
      return distanceToRect(x - (aabb[0] + aabb[1]) / 2, y - (aabb[2] + aabb[3]) / 2, (aabb[1] - aabb[0]) / 2,
                            (aabb[3] - aabb[2]) / 2);
    }
  }
}

}  // namespace

bool PhysicsWorld::floorIsFree(double x, double y, double clearance) const {
  for (dGeomID g : walls_)
    if (footprintDistance(g, x, y) < clearance) return false;
  for (const Body& b : mapBodies_)
    if (footprintDistance(b.geom, x, y) < clearance) return false;
  return true;
}

void PhysicsWorld::resetMapBodies() {
  for (auto& b : mapBodies_) {
    if (!b.body) continue;
    dMatrix3 R;
    dRFromAxisAndAngle(R, 0, 0, 1, b.spec.yaw);
    dBodySetPosition(b.body, b.spec.position.x, b.spec.position.y, b.spec.position.z);
    dBodySetRotation(b.body, R);
    dBodySetLinearVel(b.body, 0, 0, 0);
    dBodySetAngularVel(b.body, 0, 0, 0);
  }
}

void PhysicsWorld::nearCallback(void* data, dGeomID a, dGeomID b) {
  auto* self = static_cast<PhysicsWorld*>(data);
  const GeomTag* ta = tagOf(a);
  const GeomTag* tb = tagOf(b);
  if (!ta->solid || !tb->solid) return;
  if (ta->robot >= 0 && ta->robot == tb->robot) return;  // parts of one robot
  dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  if (!ba && !bb) return;                                         // static against static
  if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact)) return;  // docked
  constexpr int kMaxContacts = 4;
  dContact contact[kMaxContacts];
  const int n = dCollide(a, b, kMaxContacts, &contact[0].geom, sizeof(dContact));
  for (int i = 0; i < n; ++i) {
    surfaceFor(*ta, *tb, contact[i].surface);
    dJointID j = dJointCreateContact(self->world_, self->contacts_, &contact[i]);
    dJointAttach(j, ba, bb);
  }
}

void PhysicsWorld::step(double dt) {
  dSpaceCollide(space_, this, &nearCallback);
  {
    // dWorldQuickStep reorders constraints with ODE's one process-wide random
    // state (dRandInt). Each world keeps its own copy of that state and steps
    // under a process-wide lock, so its result never depends on other worlds
    // or threads (the collision step and the sensors still run in parallel).
    static std::mutex quickStepMutex;
    std::lock_guard lock(quickStepMutex);
    dRandSetSeed(odeRandSeed_);
    dWorldQuickStep(world_, dt);
    odeRandSeed_ = dRandGetSeed();
  }
  dJointGroupEmpty(contacts_);
}

void PhysicsWorld::rayCallback(void* data, dGeomID a, dGeomID b) {
  auto* self = static_cast<PhysicsWorld*>(data);
  dGeomID other = (a == self->ray_) ? b : a;
  const GeomTag* t = tagOf(other);
  if (t->robot >= 0 && t->robot == self->rayExclude_) return;
  dContactGeom c;
  if (dCollide(self->ray_, other, 1, &c, sizeof(dContactGeom)) == 1) {
    if (!self->rayBest_.hit || c.depth < self->rayBest_.distance) {
      self->rayBest_.hit = true;
      self->rayBest_.distance = c.depth;  // for rays, depth = distance from the origin
      self->rayBest_.color = t->color;
      self->rayBest_.robot = t->robot;
    }
  }
}

RayHit PhysicsWorld::castRay(const dVector3 origin, const dVector3 dir, double length, int excludeRobot) {
  dGeomRaySetLength(ray_, length);
  dGeomRaySet(ray_, origin[0], origin[1], origin[2], dir[0], dir[1], dir[2]);
  rayExclude_ = excludeRobot;
  rayBest_ = RayHit{};
  dSpaceCollide2(ray_, reinterpret_cast<dGeomID>(space_), this, &rayCallback);
  return rayBest_;
}

void PhysicsWorld::selectRayCandidates(const double box[6], int excludeRobot) {
  candidatesExclude_ = excludeRobot;
  if (index_.valid) return;  // castIndexedRay finds the geoms itself
  candidates_.clear();
  const int n = dSpaceGetNumGeoms(space_);
  for (int i = 0; i < n; ++i) {  // sequential access is O(1) per geom in ODE spaces
    dGeomID g = dSpaceGetGeom(space_, i);
    const GeomTag* t = tagOf(g);
    if (t->robot >= 0 && t->robot == excludeRobot) continue;
    Candidate c{g, {}};
    dGeomGetAABB(g, c.aabb);
    if (c.aabb[1] < box[0] || c.aabb[0] > box[1] || c.aabb[3] < box[2] || c.aabb[2] > box[3] ||
        c.aabb[5] < box[4] || c.aabb[4] > box[5])
      continue;
    candidates_.push_back(c);
  }
}

void PhysicsWorld::aimRay(const dVector3 origin, const dVector3 dir, double length, double lo[3], double hi[3]) {
  dGeomRaySetLength(ray_, length);
  dGeomRaySet(ray_, origin[0], origin[1], origin[2], dir[0], dir[1], dir[2]);
  for (int k = 0; k < 3; ++k) {
    const double e = origin[k] + length * dir[k];
    lo[k] = std::min<double>(origin[k], e);
    hi[k] = std::max<double>(origin[k], e);
  }
}

RayHit PhysicsWorld::castCandidateRay(const dVector3 origin, const dVector3 dir, double length) {
  if (index_.valid) return castIndexedRay(origin, dir, length);
  double lo[3], hi[3];
  aimRay(origin, dir, length, lo, hi);
  RayHit best;
  for (const auto& c : candidates_) {
    if (c.aabb[1] < lo[0] || c.aabb[0] > hi[0] || c.aabb[3] < lo[1] || c.aabb[2] > hi[1] || c.aabb[5] < lo[2] ||
        c.aabb[4] > hi[2])
      continue;
    dContactGeom contact;
    if (dCollide(ray_, c.geom, 1, &contact, sizeof(dContactGeom)) == 1 &&
        (!best.hit || contact.depth < best.distance)) {
      best.hit = true;
      best.distance = contact.depth;
      best.color = tagOf(c.geom)->color;
      best.robot = tagOf(c.geom)->robot;
    }
  }
  return best;
}

namespace {
// Padding of the cells' registration and of the walk's early stop, m: a hit
// point rounded just outside its geom's bounding box is still found.
constexpr double kIndexSlack = 1e-6;
constexpr double kIndexCell = 0.25;            // m: about one e-puck and its neighbourhood
constexpr std::size_t kMaxCellsPerGeom = 64;  // larger geoms go to the `always` list
}  // namespace

void PhysicsWorld::buildRayIndex() {
  RayIndex& x = index_;
  const int n = dSpaceGetNumGeoms(space_);
  x.geoms.resize(static_cast<std::size_t>(n));
  x.robot.resize(static_cast<std::size_t>(n));
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (int i = 0; i < n; ++i) {  // sequential access is O(1) per geom in ODE spaces
    Candidate& c = x.geoms[static_cast<std::size_t>(i)];
    c.geom = dSpaceGetGeom(space_, i);
    dGeomGetAABB(c.geom, c.aabb);
    x.robot[static_cast<std::size_t>(i)] = tagOf(c.geom)->robot;
    for (int k = 0; k < 2; ++k) {
      if (!std::isfinite(c.aabb[2 * k]) || !std::isfinite(c.aabb[2 * k + 1])) continue;
      lo[k] = std::min<double>(lo[k], c.aabb[2 * k]);
      hi[k] = std::max<double>(hi[k], c.aabb[2 * k + 1]);
    }
  }
  if (lo[0] > hi[0] || lo[1] > hi[1]) lo[0] = lo[1] = hi[0] = hi[1] = 0;
  // Cells of kIndexCell, fewer and larger if the arena is huge; a margin of
  // one cell all round.
  x.cell = kIndexCell;
  while ((hi[0] - lo[0]) / x.cell * (hi[1] - lo[1]) / x.cell > 4.0 * n + 1024) x.cell *= 2;
  x.x0 = lo[0] - x.cell;
  x.y0 = lo[1] - x.cell;
  x.nx = static_cast<int>((hi[0] - lo[0]) / x.cell) + 3;
  x.ny = static_cast<int>((hi[1] - lo[1]) / x.cell) + 3;
  auto cellRange = [&](const dReal* aabb, int r[4]) {  // inclusive cell ranges of a box, or false
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(aabb[k])) return false;
    r[0] = std::clamp(static_cast<int>(std::floor((aabb[0] - kIndexSlack - x.x0) / x.cell)), 0, x.nx - 1);
    r[1] = std::clamp(static_cast<int>(std::floor((aabb[1] + kIndexSlack - x.x0) / x.cell)), 0, x.nx - 1);
    r[2] = std::clamp(static_cast<int>(std::floor((aabb[2] - kIndexSlack - x.y0) / x.cell)), 0, x.ny - 1);
    r[3] = std::clamp(static_cast<int>(std::floor((aabb[3] + kIndexSlack - x.y0) / x.cell)), 0, x.ny - 1);
    return static_cast<std::size_t>(r[1] - r[0] + 1) * static_cast<std::size_t>(r[3] - r[2] + 1) <= kMaxCellsPerGeom;
  };
  // Counting pass, then the fill: within a cell, geoms in the space's order.
  x.always.clear();
  x.cellStart.assign(static_cast<std::size_t>(x.nx) * static_cast<std::size_t>(x.ny) + 1, 0);
  int r[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; ++i) {
    if (!cellRange(x.geoms[static_cast<std::size_t>(i)].aabb, r)) {
      x.always.push_back(i);
      continue;
    }
    for (int cy = r[2]; cy <= r[3]; ++cy)
      for (int cx = r[0]; cx <= r[1]; ++cx) ++x.cellStart[static_cast<std::size_t>(cy * x.nx + cx) + 1];
  }
  for (std::size_t c = 1; c < x.cellStart.size(); ++c) x.cellStart[c] += x.cellStart[c - 1];
  x.cellGeoms.resize(static_cast<std::size_t>(x.cellStart.back()));
  std::vector<int> fill(x.cellStart.begin(), x.cellStart.end() - 1);
  std::size_t nextAlways = 0;
  for (int i = 0; i < n; ++i) {
    if (nextAlways < x.always.size() && x.always[nextAlways] == i) {
      ++nextAlways;
      continue;
    }
    cellRange(x.geoms[static_cast<std::size_t>(i)].aabb, r);
    for (int cy = r[2]; cy <= r[3]; ++cy)
      for (int cx = r[0]; cx <= r[1]; ++cx) x.cellGeoms[static_cast<std::size_t>(fill[cy * x.nx + cx]++)] = i;
  }
  x.seen.assign(static_cast<std::size_t>(n), 0);
  x.stamp = 0;
  x.valid = true;
}

RayHit PhysicsWorld::castIndexedRay(const dVector3 origin, const dVector3 dir, double length) {
  RayIndex& x = index_;
  double lo[3], hi[3];
  aimRay(origin, dir, length, lo, hi);
  if (++x.stamp == 0) {  // wrapped: forget every mark
    std::fill(x.seen.begin(), x.seen.end(), 0);
    x.stamp = 1;
  }
  RayHit best;
  int bestIndex = 0;
  // The same tests as castCandidateRay; of equally near hits the geom first
  // in the space's order wins, as in its loop over the space's order.
  auto test = [&](int i) {
    const auto u = static_cast<std::size_t>(i);
    if (x.seen[u] == x.stamp) return;
    x.seen[u] = x.stamp;
    if (x.robot[u] >= 0 && x.robot[u] == candidatesExclude_) return;
    const Candidate& c = x.geoms[u];
    if (c.aabb[1] < lo[0] || c.aabb[0] > hi[0] || c.aabb[3] < lo[1] || c.aabb[2] > hi[1] || c.aabb[5] < lo[2] ||
        c.aabb[4] > hi[2])
      return;
    dContactGeom contact;
    if (dCollide(ray_, c.geom, 1, &contact, sizeof(dContactGeom)) != 1) return;
    if (!best.hit || contact.depth < best.distance || (contact.depth == best.distance && i < bestIndex)) {
      best.hit = true;
      best.distance = contact.depth;
      best.color = tagOf(c.geom)->color;
      best.robot = x.robot[u];
      bestIndex = i;
    }
  };
  for (int i : x.always) test(i);

  // The cells along the ray's ground track (Amanatides & Woo), in the order
  // the ray passes them, over the part of [0, length] inside the grid.
  const double ox = origin[0] - x.x0, oy = origin[1] - x.y0, dx = dir[0], dy = dir[1];
  const double w = x.nx * x.cell, h = x.ny * x.cell;
  double t0 = 0, t1 = length;
  auto clip = [&](double o, double d, double size) {
    if (d == 0) return o >= 0 && o <= size;
    double a = (0 - o) / d, b = (size - o) / d;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  if (!clip(ox, dx, w) || !clip(oy, dy, h)) return best;
  int cx = std::clamp(static_cast<int>(std::floor((ox + t0 * dx) / x.cell)), 0, x.nx - 1);
  int cy = std::clamp(static_cast<int>(std::floor((oy + t0 * dy) / x.cell)), 0, x.ny - 1);
  const int stepX = dx > 0 ? 1 : -1, stepY = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  double nextX = dx == 0 ? inf : ((cx + (dx > 0 ? 1 : 0)) * x.cell - ox) / dx;
  double nextY = dy == 0 ? inf : ((cy + (dy > 0 ? 1 : 0)) * x.cell - oy) / dy;
  const double deltaX = dx == 0 ? inf : x.cell / std::abs(dx), deltaY = dy == 0 ? inf : x.cell / std::abs(dy);
  while (true) {
    const std::size_t c = static_cast<std::size_t>(cy * x.nx + cx);
    for (int k = x.cellStart[c]; k < x.cellStart[c + 1]; ++k) test(x.cellGeoms[static_cast<std::size_t>(k)]);
    const double next = std::min(nextX, nextY);
    if (next > t1 + kIndexSlack) break;                    // the ray ends in this cell
    if (best.hit && best.distance < next - kIndexSlack) break;  // nothing beyond can be nearer
    if (nextX < nextY) {
      cx += stepX;
      nextX += deltaX;
    } else {
      cy += stepY;
      nextY += deltaY;
    }
    if (cx < 0 || cx >= x.nx || cy < 0 || cy >= x.ny) break;
  }
  return best;
}

Color PhysicsWorld::floorColorAt(double x, double y) const {
  const Bounds b = bounds();
  if (x < b.minX || x > b.maxX || y < b.minY || y > b.maxY) return {0, 0, 0};
  for (auto it = map_.patches.rbegin(); it != map_.patches.rend(); ++it)
    if (x >= it->minX && x <= it->maxX && y >= it->minY && y <= it->maxY) return it->color;
  return map_.floorColor;
}

namespace {
void appendGeom(std::vector<DrawItem>& items, dGeomID g, const Color& color) {
  DrawItem d;
  d.key = reinterpret_cast<std::uintptr_t>(g);
  d.color = color;
  d.object = tagOf(g)->object;
  switch (dGeomGetClass(g)) {
    case dBoxClass: {
      dVector3 s;
      dGeomBoxGetLengths(g, s);
      d.shape = DrawItem::Shape::Box;
      d.size = {s[0], s[1], s[2]};
      break;
    }
    case dCylinderClass: {
      dReal r, l;
      dGeomCylinderGetParams(g, &r, &l);
      d.shape = DrawItem::Shape::Cylinder;
      d.size = {r, r, l};
      break;
    }
    case dSphereClass: {
      const dReal r = dGeomSphereGetRadius(g);
      d.shape = DrawItem::Shape::Sphere;
      d.size = {r, r, r};
      break;
    }
    default: return;
  }
  const dReal* p = dGeomGetPosition(g);
  d.position = {p[0], p[1], p[2]};
  toRowMajor(dGeomGetRotation(g), d.rotation);
  items.push_back(d);
}
}  // namespace

void PhysicsWorld::appendDrawItems(std::vector<DrawItem>& items) const {
  DrawItem floor;
  floor.key = 1;
  floor.shape = DrawItem::Shape::Box;
  floor.size = {map_.width, map_.length, 0.002};
  floor.position = {0, 0, -0.001};
  floor.color = map_.floorColor;
  items.push_back(floor);
  std::uint64_t patchKey = 2;
  for (const auto& p : map_.patches) {
    DrawItem d;
    d.key = patchKey++ << 56;
    d.shape = DrawItem::Shape::Box;
    d.size = {p.maxX - p.minX, p.maxY - p.minY, 0.001};
    d.position = {(p.minX + p.maxX) / 2, (p.minY + p.maxY) / 2, 0.0005};
    d.color = p.color;
    items.push_back(d);
  }
  for (dGeomID g : walls_) appendGeom(items, g, map_.wallColor);
  for (const auto& b : mapBodies_) appendGeom(items, b.geom, b.spec.color);
  for (const auto& b : objects_) appendGeom(items, b.geom, b.spec.color);
}

// --- placement ---

bool Footprint::contains(double px, double py) const {
  const double dx = px - x, dy = py - y;
  if (!box) return std::hypot(dx, dy) <= radius;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  return std::abs(lx) <= halfX && std::abs(ly) <= halfY;
}

std::vector<std::array<double, 2>> Footprint::boundary(double inset) const {
  std::vector<std::array<double, 2>> points;
  constexpr double kStep = 0.002;  // m between samples
  if (!box) {
    const double r = std::max(radius - inset, 0.0);
    const int n = std::max(16, static_cast<int>(std::ceil(2 * M_PI * r / kStep)));
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      points.push_back({x + r * std::cos(a), y + r * std::sin(a)});
    }
    return points;
  }
  const double hx = std::max(halfX - inset, 0.0), hy = std::max(halfY - inset, 0.0);
  const double c = std::cos(yaw), s = std::sin(yaw);
  auto add = [&](double lx, double ly) { points.push_back({x + c * lx - s * ly, y + s * lx + c * ly}); };
  const int nx = std::max(2, static_cast<int>(std::ceil(2 * hx / kStep))),
            ny = std::max(2, static_cast<int>(std::ceil(2 * hy / kStep)));
  for (int i = 0; i <= nx; ++i) {
    add(-hx + 2 * hx * i / nx, -hy);
    add(-hx + 2 * hx * i / nx, hy);
  }
  for (int i = 1; i < ny; ++i) {
    add(-hx, -hy + 2 * hy * i / ny);
    add(hx, -hy + 2 * hy * i / ny);
  }
  return points;
}

bool Footprint::overlaps(const Footprint& other, double tolerance) const {
  if (!box && !other.box) return std::hypot(x - other.x, y - other.y) < radius + other.radius - tolerance;
  for (const auto& p : boundary(tolerance / 2))
    if (other.contains(p[0], p[1])) return true;
  for (const auto& p : other.boundary(tolerance / 2))
    if (contains(p[0], p[1])) return true;
  return contains(other.x, other.y) || other.contains(x, y);
}

std::string PhysicsWorld::occupantOf(const Footprint& f, double top, double tolerance) const {
  const auto points = f.boundary(tolerance);
  auto hits = [&](dGeomID g) {
    dReal aabb[6];
    dGeomGetAABB(g, aabb);
    if (aabb[4] >= top || aabb[5] <= 0) return false;  // above the robot (or below the floor)
    if (footprintDistance(g, f.x, f.y) == 0) return true;
    for (const auto& p : points)
      if (footprintDistance(g, p[0], p[1]) == 0) return true;
    const dReal* c = dGeomGetPosition(g);
    return f.contains(c[0], c[1]);
  };
  for (dGeomID g : walls_)
    if (hits(g)) return "a wall";
  for (std::size_t i = 0; i < mapBodies_.size(); ++i) {
    const Body& b = mapBodies_[i];
    if (!b.spec.solid || !hits(b.geom)) continue;
    const char* shape = b.spec.shape == ObjectSpec::Shape::Box        ? "Box"
                        : b.spec.shape == ObjectSpec::Shape::Cylinder ? "Cylinder"
                                                                      : "Sphere";
    std::string what =
        std::string("the <") + shape + (b.spec.name.empty() ? "" : " name=\"" + b.spec.name + "\"") + ">";
    if (i < map_.objects.size()) what += " of line " + std::to_string(map_.objects[i].line);
    return what;
  }
  return "";
}

}  // namespace sim::detail
