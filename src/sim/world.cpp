// swarmsim host internals — the ODE world (see world.h); the sensors' rays are
// in rays.cpp.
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
