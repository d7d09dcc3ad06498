// swarmsim SDK — the game manager (thesis 5.1.1): it owns the components, sends
// them the game events, creates controllers by type name, and finds robots,
// components and controllers by name. One GameManager per simulated world;
// several worlds may run in parallel threads, each with its own manager, so a
// plugin keeps no global state and reaches everything through its manager.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "annevo/error.h"
#include "annevo/params.h"
#include "annevo/rng.h"
#include "sim/message.h"
#include "sim/robot.h"
#include "sim/types.h"

namespace annevo {
class StateWriter;
class StateReader;
}  // namespace annevo

namespace sim {

class ControllerComponentBase;
class SimulationArenaComponent;

// A component of the game manager (thesis 5.1.1 GMComponent): its
// ProcessMessage() is called for every game event, above all the tick.
class GMComponent {
 public:
  explicit GMComponent(std::string name) : name_(std::move(name)) {}
  virtual ~GMComponent() = default;
  GMComponent(const GMComponent&) = delete;
  GMComponent& operator=(const GMComponent&) = delete;

  const std::string& name() const { return name_; }
  virtual void ProcessMessage(const Message& message) = 0;

  // Checkpoints (docs/checkpoints.md). Between two ticks the host saves every
  // component's state with saveState(); a resume builds the world afresh
  // from the scenario (the constructor and, for controllers, initialize()
  // run again, with GameManager::resuming() true) and hands each component
  // its bytes in loadState(), which reads back exactly what saveState()
  // wrote (annevo/state_io.h; a tag first is a good habit). Save what
  // changes from tick to tick: counters, accumulators, generators
  // (StateWriter::rng), object ids, the byte length of an output file (and
  // truncate it to that length on load). A component without state
  // overrides both with empty bodies. The defaults refuse, so a run with a
  // component that does not say how to save itself stops with "component X
  // cannot be checkpointed" instead of resuming wrongly.
  virtual void saveState(annevo::StateWriter& out) const {
    (void)out;
    refuseCheckpoint();
  }
  virtual void loadState(annevo::StateReader& in) {
    (void)in;
    refuseCheckpoint();
  }

 protected:
  void setName(std::string newName) { name_ = std::move(newName); }
  [[noreturn]] void refuseCheckpoint() const {
    throw annevo::UserError("component '" + name_ +
                            "' cannot be checkpointed: it has no saveState()/loadState() (docs/checkpoints.md); "
                            "expected --checkpoint-every 0 for a run with it");
  }

 private:
  std::string name_;
};

// A simple body a plugin adds to the scene (thesis 5.1.1 Object; e.g. the
// GlobalFoodController's food balls). Static bodies do not move; dynamic ones
// (mass > 0) are pushed around by robots.
struct ObjectSpec {
  enum class Shape { Sphere, Cylinder, Box };
  Shape shape = Shape::Sphere;
  std::string name;             // free text, shown in traces and errors
  Vec3 position;                // centre, m
  double yaw = 0.0;             // rad
  double radius = 0.02;         // sphere, cylinder: m
  double height = 0.04;         // cylinder (upright): m
  Vec3 size{0.05, 0.05, 0.05};  // box: edge lengths, m
  Color color{0.5, 0.5, 0.5};
  double mass = 0.0;  // kg; 0 = static
  bool solid = true;  // false: seen by cameras and IR, but robots drive through it
};

using ObjectId = std::int64_t;  // stable for the life of the object; never reused

class GameManager {
 public:
  virtual ~GameManager() = default;

  // Components, delivered messages in the order they were added (the host's
  // arena component first, then controllers and plugin components).
  virtual GMComponent& addComponent(std::unique_ptr<GMComponent> component) = 0;
  virtual void removeComponent(const std::string& componentName) = 0;  // after the current message
  virtual GMComponent* findComponent(const std::string& componentName) const = 0;
  template <class T>
  T* findComponentAs(const std::string& componentName) const {
    return dynamic_cast<T*>(findComponent(componentName));
  }

  // Controller types by name (thesis 5.2.2): the host registers its built-in
  // types, a plugin registers its own in StartPlugin(). A scenario's
  // <Controller class="X"> is created by the factory registered as "X".
  // A type may describe its parameters (the table it parses in initialize());
  // `swarmsim --list-controllers` prints them.
  using ControllerFactory = std::function<std::unique_ptr<ControllerComponentBase>()>;
  struct ControllerType {
    ControllerFactory factory;
    std::string description;                // one line
    std::vector<annevo::ParamSpec> params;  // for listings
  };
  virtual void registerControllerType(const std::string& typeName, ControllerType type) = 0;
  void registerControllerType(const std::string& typeName, ControllerFactory factory) {
    registerControllerType(typeName, ControllerType{std::move(factory), {}, {}});
  }
  virtual std::vector<std::string> controllerTypes() const = 0;
  // The registered type `typeName`, or nullptr.
  virtual const ControllerType* controllerType(const std::string& typeName) const = 0;
  virtual ControllerComponentBase* findController(const std::string& controllerName) const = 0;
  virtual std::vector<ControllerComponentBase*> controllers() const = 0;
  // The controllers whose robot is `robotName` (normally one).
  virtual std::vector<ControllerComponentBase*> controllersOf(const std::string& robotName) const = 0;

  // Robots in the scene, in the order they were added.
  virtual Robot* findRobot(const std::string& robotName) const = 0;
  virtual std::vector<Robot*> robots() const = 0;
  // Robots whose chassis centre lies within `radius` of `point` on the floor
  // (x, y only), in scene order (thesis 5.3.4: robots near a food object).
  std::vector<Robot*> robotsNear(const Vec3& point, double radius) const {
    std::vector<Robot*> out;
    for (Robot* r : robots()) {
      const Pose p = r->pose();
      const double dx = p.x - point.x, dy = p.y - point.y;
      if (dx * dx + dy * dy <= radius * radius) out.push_back(r);
    }
    return out;
  }

  // Messages are queued and delivered within the current tick, after the
  // message being processed: a message with a receiver robot (RobotMessage)
  // goes to that robot's controllers only, every other message to all
  // components.
  virtual void sendMessage(const Message& message) = 0;

  // Time: tick() ticks have completed; time() = tick() * timeStep().
  virtual std::uint64_t tick() const = 0;
  virtual double time() const = 0;
  virtual double timeStep() const = 0;
  // Ends the run after the current tick (e.g. evolution reached its goal).
  virtual void requestStop() = 0;
  virtual bool stopRequested() const = 0;

  // Scene control (thesis 5.2.1 SimulationArenaComponent).
  virtual SimulationArenaComponent& arena() = 0;

  // Simple bodies (thesis 5.1.1 Object) and the floor inside the walls.
  virtual ObjectId addObject(const ObjectSpec& spec) = 0;
  virtual bool removeObject(ObjectId id) = 0;  // false when there is no such object
  virtual bool hasObject(ObjectId id) const = 0;
  virtual Vec3 objectPosition(ObjectId id) const = 0;  // asserts hasObject(id)
  virtual std::vector<ObjectId> objects() const = 0;   // ids in creation order
  virtual Bounds arenaBounds() const = 0;
  // True when the disc of radius `clearance` around (x, y) on the floor meets
  // the footprint of no wall and no map body (the scenario's boxes, cylinders
  // and spheres, where they are now). Robots and plugin objects are not
  // checked: use robots() and objects() (e.g. GlobalFoodController).
  virtual bool floorIsFree(double x, double y, double clearance) const = 0;

  // The run: its output folder (--output) and seed. componentRng(name) is a
  // generator for a component, derived from the run seed and the name, so a
  // component's draws depend only on the seed (STYLE.md 3).
  virtual const std::string& outputDir() const = 0;
  virtual std::uint64_t seed() const = 0;
  virtual annevo::Rng componentRng(const std::string& componentName) const = 0;
  // True while the world is being built again to continue from a checkpoint
  // (docs/checkpoints.md): components open their output files without
  // truncating them and write no headers; loadState() then cuts each file
  // back to the length it had at the checkpoint.
  virtual bool resuming() const { return false; }

  // A file the run read (e.g. a controller's .dot network; role "network"):
  // the host lists it with its SHA-256 in OUTPUT/manifest.json. Hosts without
  // a manifest ignore it.
  virtual void noteInputFile(const std::string& role, const std::string& path) {
    (void)role;
    (void)path;
  }
};

// 64-bit FNV-1a of a name; used to derive per-name random streams.
inline std::uint64_t nameHash(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace sim
