// swarmsim host internals — the ODE world of one simulation (src/sim only).
//
// Owns the ODE world, its collision space, the contact joint group, its own
// threading implementation (DESIGN.md pitfalls: worlds in parallel threads),
// the floor, walls, map bodies and plugin objects. Robots own their bodies and
// geoms but create them here. Every geom carries a GeomTag (colour, owner).
#pragma once

#include <ode/ode.h>

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "annevo/state_io.h"
#include "config.h"
#include "sim/game_manager.h"
#include "sim/types.h"
#include "simulation.h"

namespace sim::detail {

// Makes ODE usable in the calling thread (dInitODE2 once per process,
// dAllocateODEDataForThread once per thread). The first call also sets ODE's
// error, debug and message handlers: ODE's errors and failed internal
// assertions (which would abort the process) become an annevo::UserError
// naming the scenario file of the innermost OdeFileScope of the thread, and
// ODE's messages (warnings) go to stderr with that file name.
void ensureOdeThread();

// While alive, ODE failures in this thread name `file` (the scenario).
class OdeFileScope {
 public:
  explicit OdeFileScope(const std::string& file);
  ~OdeFileScope();
  OdeFileScope(const OdeFileScope&) = delete;
  OdeFileScope& operator=(const OdeFileScope&) = delete;

 private:
  const std::string* previous_;
};

struct GeomTag {
  enum class Kind { Ground, Wall, MapBody, Object, Chassis, Wheel, Caster };
  Kind kind = Kind::Wall;
  Color color;
  int robot = -1;        // serial number of the owning robot, -1 for none
  ObjectId object = -1;  // plugin object id, -1 for none
  bool solid = true;     // false: seen by rays, no contacts
};

struct RayHit {
  bool hit = false;
  double distance = 0.0;  // m from the ray origin
  Color color;
  int robot = -1;  // serial number of the robot hit, -1 for none
};

// The floor footprint of a robot's chassis (placement checks): a disc, or a
// rectangle turned by yaw.
struct Footprint {
  double x = 0, y = 0, yaw = 0;  // centre, m; heading, rad
  bool box = false;
  double radius = 0;            // disc, m
  double halfX = 0, halfY = 0;  // rectangle, m
  bool contains(double px, double py) const;
  // Points along the outline moved `inset` inwards, about 2 mm apart.
  std::vector<std::array<double, 2>> boundary(double inset) const;
  // More than `tolerance` (m) of overlap with `other` (touching is allowed).
  bool overlaps(const Footprint& other, double tolerance) const;
};

class PhysicsWorld {
 public:
  PhysicsWorld(const WorldSpec& world, const MapSpec& map);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  dWorldID world() const { return world_; }
  dSpaceID space() const { return space_; }
  const MapSpec& map() const { return map_; }
  Bounds bounds() const;

  // Collisions, one dWorldQuickStep, contacts dropped.
  void step(double dt);

  // Nearest geom hit by the ray origin + t * dir, 0 <= t <= length (dir unit),
  // ignoring the geoms of robot `excludeRobot`.
  RayHit castRay(const dVector3 origin, const dVector3 dir, double length, int excludeRobot);

  // Batched rays (one sensor's rays): selectRayCandidates keeps the geoms
  // whose bounding boxes meet `box` (minX, maxX, minY, maxY, minZ, maxZ) and do
  // not belong to robot `excludeRobot`; castCandidateRay then tests a ray
  // against those only. Same hits as castRay for rays inside the box, with one
  // pass over the space per sensor instead of one per ray.
  void selectRayCandidates(const double box[6], int excludeRobot);
  RayHit castCandidateRay(const dVector3 origin, const dVector3 dir, double length);

  // A grid over the geoms' bounding boxes, for the rays of all sensors of one
  // tick: Scene::advance builds it after the physics step (nothing moves
  // while the sensors read) and drops it after the sensors. While it exists,
  // selectRayCandidates only notes the robot to skip, and castCandidateRay
  // walks the grid's cells along the ray, nearest first, and stops once a hit
  // lies before the next cell: a sensor's cost no longer grows with the
  // number of bodies in the arena. Same hits as without it (the nearest, and
  // of equally near ones the first in the space's order).
  void buildRayIndex();
  void dropRayIndex() { index_.valid = false; }

  // Floor colour at (x, y): the last patch containing it, else the floor; black
  // outside the floor.
  Color floorColorAt(double x, double y) const;

  // Tags live as long as the world (a deque keeps their addresses).
  GeomTag* newTag(const GeomTag& tag) {
    tags_.push_back(tag);
    return &tags_.back();
  }

  // Plugin objects (GameManager::addObject).
  ObjectId addObject(const ObjectSpec& spec);
  bool removeObject(ObjectId id);
  bool hasObject(ObjectId id) const;
  Vec3 objectPosition(ObjectId id) const;
  std::vector<ObjectId> objectIds() const;

  // GameManager::floorIsFree: the disc of radius c at (x, y) against the
  // floor footprints of every wall and map body.
  bool floorIsFree(double x, double y, double clearance) const;
  // What a robot standing on `f` (from the floor up to `top`, m) would be
  // inside of, by more than `tolerance`: "a wall", "the <Box name=..> of
  // line N", or "" when the spot is free (non-solid bodies do not count).
  std::string occupantOf(const Footprint& f, double top, double tolerance) const;

  // The map's movable bodies back to their scenario poses.
  void resetMapBodies();

  // Appends the floor, walls, map bodies and objects.
  void appendDrawItems(std::vector<DrawItem>& items) const;

  // Checkpoints (docs/checkpoints.md): ODE's random state of this world, the
  // movable map bodies, and the plugin objects (ids, specs, bodies). load
  // replaces the objects of a world built afresh from the same scenario.
  void saveState(annevo::StateWriter& out) const;
  void loadState(annevo::StateReader& in);

 private:
  struct Body {
    dGeomID geom = nullptr;
    dBodyID body = nullptr;  // null for static
    ObjectSpec spec;
    ObjectId id = -1;
  };
  Body makeBody(const ObjectSpec& spec, GeomTag::Kind kind, ObjectId id);
  void destroyBody(Body& body);
  static void nearCallback(void* data, dGeomID a, dGeomID b);
  static void rayCallback(void* data, dGeomID a, dGeomID b);

  MapSpec map_;
  dWorldID world_ = nullptr;
  dSpaceID space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  dThreadingImplementationID threading_ = nullptr;
  dGeomID ground_ = nullptr;
  dGeomID ray_ = nullptr;  // the one ray geom of castRay (not in the space)
  std::vector<dGeomID> walls_;
  std::vector<Body> mapBodies_;
  std::vector<Body> objects_;  // creation order
  ObjectId nextObjectId_ = 1;
  std::deque<GeomTag> tags_;
  GeomTag floorTag_;

  unsigned long odeRandSeed_ = 0;  // this world's copy of ODE's dRand state

  struct Candidate {
    dGeomID geom;
    dReal aabb[6];
  };
  std::vector<Candidate> candidates_;
  int candidatesExclude_ = -1;

  struct RayIndex {
    bool valid = false;
    double x0 = 0, y0 = 0, cell = 0;  // the grid's corner and cell size, m
    int nx = 0, ny = 0;
    std::vector<Candidate> geoms;    // the space's geoms in its order
    std::vector<int> robot;          // their robots (-1: none)
    std::vector<int> cellStart;      // cell c holds cellGeoms[cellStart[c] .. cellStart[c + 1])
    std::vector<int> cellGeoms;      // geom indices, ascending within a cell
    std::vector<int> always;         // geoms too large for cells (floor, long walls)
    std::vector<std::uint32_t> seen;  // per geom: the ray that last tested it
    std::uint32_t stamp = 0;
  };
  RayIndex index_;
  RayHit castIndexedRay(const dVector3 origin, const dVector3 dir, double length);
  // Sets ray_ to origin + t dir, 0 <= t <= length; lo/hi: its bounding box.
  void aimRay(const dVector3 origin, const dVector3 dir, double length, double lo[3], double hi[3]);

  // castRay scratch
  int rayExclude_ = -1;
  RayHit rayBest_;
};

// A body's position, quaternion, velocities and enabled flag (exact bits).
void writeBody(annevo::StateWriter& out, dBodyID body);
void readBody(annevo::StateReader& in, dBodyID body);

// Row-major 3x3 rotation of an ODE matrix (dMatrix3 is 3x4).
void toRowMajor(const dReal* R, double out[9]);

}  // namespace sim::detail
