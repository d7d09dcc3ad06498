// swarmsim host internals — sensors (docs/robots.md).
//
//   infrared  a ring of proximity sensors; each casts one horizontal ray from
//             the chassis surface; reading r(d) = max * exp(-d / decay) for a hit
//             at distance d <= range, 0 otherwise, plus Gaussian noise of
//             standard deviation noise * r + noiseFloor, clamped to [0, 4095]
//             (the e-puck's raw 12-bit proximity values).
//   camera    a linear colour camera: `pixels` rays spread evenly over the
//             horizontal field of view, each pixel the colour of the first body
//             its ray hits (black when none within range); pixel 0 is leftmost.
//   ground    downward sensors: the brightness (r + g + b) / 3 of the floor
//             under each sensor, plus Gaussian noise, clamped to [0, 1].
#include <algorithm>
#include <cmath>

#include "annevo/error.h"
#include "annevo/params.h"
#include "range_and_bearing.h"
#include "robot_body.h"

namespace sim::detail {

namespace {

using annevo::ParamSpec;

// The attributes of a <Sensor> element other than type and name, by the
// sensor's table of specs (docs/robots.md).
annevo::ParamSet settings(const SensorSpec& spec, const std::string& file, const std::vector<ParamSpec>& specs) {
  return annevo::parseParams(
      specs, spec.settings,
      annevo::ParamOrigin{"<Sensor type=\"" + spec.type + "\">", file, spec.line, {}, "attribute", {}});
}

constexpr double kDeg = M_PI / 180.0;
// The e-puck's raw 12-bit proximity readings: 0..4095.
constexpr double kMaxReading = 4095.0;

// Distance from the chassis centre to its side along heading `a` (chassis frame).
double rimDistance(const RobotModel& m, double a) {
  if (!m.boxChassis) return m.radius;
  const double c = std::abs(std::cos(a)), s = std::abs(std::sin(a));
  const double tx = c > 1e-9 ? (m.boxSize.x / 2) / c : 1e9;
  const double ty = s > 1e-9 ? (m.boxSize.y / 2) / s : 1e9;
  return std::min(tx, ty);
}

struct Ray {
  Vec3 origin, dir;  // chassis frame
};

class RaySensor : public SensorImpl {
 public:
  using SensorImpl::SensorImpl;
  void appendRays(std::vector<SensorRay>& rays) const override {
    rays.insert(rays.end(), recorded_.begin(), recorded_.end());
  }

 protected:
  // Puts this sensor's rays into world coordinates and selects the bodies
  // their common bounding box meets (one pass over the space per sensor).
  void prepare(PhysicsWorld& world, const RobotBody& robot, double range) {
    worldRays_.resize(rays_.size());
    double box[6] = {1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
    for (std::size_t i = 0; i < rays_.size(); ++i) {
      auto& w = worldRays_[i];
      robot.toWorld(rays_[i].origin, w.origin);
      robot.dirToWorld(rays_[i].dir, w.dir);
      for (int k = 0; k < 3; ++k) {
        const double e = w.origin[k] + range * w.dir[k];
        box[2 * k] = std::min({box[2 * k], static_cast<double>(w.origin[k]), e});
        box[2 * k + 1] = std::max({box[2 * k + 1], static_cast<double>(w.origin[k]), e});
      }
    }
    world.selectRayCandidates(box, robot.serial());
  }
  RayHit cast(PhysicsWorld& world, double range, std::size_t i) {
    const dReal* o = worldRays_[i].origin;
    const dReal* d = worldRays_[i].dir;
    RayHit hit = world.castCandidateRay(o, d, range);
    if (recordRays) {
      if (recorded_.size() <= i) recorded_.resize(i + 1);
      const double t = hit.hit ? hit.distance : range;
      recorded_[i] = {{o[0], o[1], o[2]}, {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]}, hit.hit};
    } else if (!recorded_.empty()) {
      recorded_.clear();
    }
    return hit;
  }
  struct WorldRay {
    dVector3 origin, dir;
  };
  std::vector<Ray> rays_;
  std::vector<WorldRay> worldRays_;
  std::vector<SensorRay> recorded_;
};

class InfraredRing : public RaySensor {
 public:
  InfraredRing(const SensorSpec& spec, const RobotModel& model, const std::string& file)
      : RaySensor(spec.name.empty() ? spec.type : spec.name, "infrared") {
    const annevo::ParamSet s =
        settings(spec, file,
                 {// e-puck ps0..ps7, clockwise from front-right (GCtronic; Webots e-puck model).
                  ParamSpec::realList("angles", {-17, -49, -90, -150, 150, 90, 49, 17}, -360, 360,
                                      "sensor headings, degrees counter-clockwise from the front"),
                  ParamSpec::real("range", 0.06, 1e-4, 10, "longest distance seen, m"),
                  ParamSpec::real("max", 3800, 0, kMaxReading, "reading at distance 0"),
                  ParamSpec::real("decay", 0.0075, 1e-5, 10, "reading = max exp(-d / decay), m"),
                  ParamSpec::real("noise", 0.05, 0, 10, "noise standard deviation relative to the reading"),
                  ParamSpec::real("noiseFloor", 5, 0, kMaxReading, "noise standard deviation added to every reading"),
                  ParamSpec::real("height", model.chassisZ(), 0, 1, "height of the rays above the floor, m")});
    const std::vector<double>& angles = s.getList("angles");
    range_ = s.getDouble("range");
    max_ = s.getDouble("max");
    decay_ = s.getDouble("decay");
    noise_ = s.getDouble("noise");
    noiseFloor_ = s.getDouble("noiseFloor");
    const double z = s.getDouble("height") - model.chassisZ();
    for (double deg : angles) {
      const double a = deg * kDeg;
      const double r = rimDistance(model, a);
      rays_.push_back({{r * std::cos(a), r * std::sin(a), z}, {std::cos(a), std::sin(a), 0}});
    }
    values_.assign(rays_.size(), 0.0);
  }
  void update(PhysicsWorld& world, const RobotBody& robot, annevo::Rng& rng, std::uint64_t) override {
    prepare(world, robot, range_);
    for (std::size_t i = 0; i < rays_.size(); ++i) {
      const RayHit hit = cast(world, range_, i);
      const double clean = hit.hit ? max_ * std::exp(-hit.distance / decay_) : 0.0;
      const double noisy = clean + rng.normal(0.0, noise_ * clean + noiseFloor_);
      values_[i] = std::clamp(noisy, 0.0, kMaxReading);
    }
  }
  ValueRange range() const override { return {0.0, kMaxReading}; }

 private:
  double range_, max_, decay_, noise_, noiseFloor_;
};

class LinearCamera : public RaySensor {
 public:
  LinearCamera(const SensorSpec& spec, const RobotModel& model, const std::string& file)
      : RaySensor(spec.name.empty() ? spec.type : spec.name, "camera") {
    const double top = model.chassisZ() + model.height / 2;
    const annevo::ParamSet s =
        settings(spec, file,
                 {ParamSpec::integer("pixels", 32, 1, 4096, "pixels of the linear image"),
                  ParamSpec::real("fov", 48, 0.01, 359, "horizontal field of view, degrees (e-puck: 48)"),
                  ParamSpec::real("range", 2.0, 1e-3, 100, "longest distance seen, m"),
                  ParamSpec::real("height", top - 0.01, 0, 1, "height of the camera above the floor, m"),
                  ParamSpec::real("angle", 0, -180, 180, "heading of the camera, degrees from the front"),
                  ParamSpec::integer("every", 1, 1, 1000000, "ticks between images"),
                  ParamSpec::real("noise", 0, 0, 1, "noise standard deviation per channel")});
    const int pixels = static_cast<int>(s.getInt("pixels"));
    const double fov = s.getDouble("fov") * kDeg;  // e-puck: ~0.84 rad
    range_ = s.getDouble("range");
    const double z = s.getDouble("height") - model.chassisZ();
    const double heading = s.getDouble("angle") * kDeg;
    every_ = static_cast<std::uint64_t>(s.getInt("every"));
    noise_ = s.getDouble("noise");
    const double r = rimDistance(model, heading);
    const Vec3 origin{r * std::cos(heading), r * std::sin(heading), z};
    for (int i = 0; i < pixels; ++i) {
      // Pixel 0 at the left edge (+fov/2, counter-clockwise), centres evenly spaced.
      const double a = heading + fov / 2 - (i + 0.5) * fov / pixels;
      rays_.push_back({origin, {std::cos(a), std::sin(a), 0}});
    }
    pixels_.assign(rays_.size(), Color{});
    values_.assign(3 * rays_.size(), 0.0);
  }
  std::span<const Color> pixels() const override { return pixels_; }
  void loadState(annevo::StateReader& in) override {
    SensorImpl::loadState(in);
    for (std::size_t i = 0; i < pixels_.size(); ++i) pixels_[i] = {values_[3 * i], values_[3 * i + 1], values_[3 * i + 2]};
  }
  ValueRange range() const override { return {0.0, 1.0}; }
  void update(PhysicsWorld& world, const RobotBody& robot, annevo::Rng& rng, std::uint64_t tick) override {
    if (tick % every_ != 0) return;
    prepare(world, robot, range_);
    for (std::size_t i = 0; i < rays_.size(); ++i) {
      const RayHit hit = cast(world, range_, i);
      Color c = hit.hit ? hit.color : Color{0, 0, 0};
      if (noise_ > 0) {
        c.r = std::clamp(c.r + rng.normal(0, noise_), 0.0, 1.0);
        c.g = std::clamp(c.g + rng.normal(0, noise_), 0.0, 1.0);
        c.b = std::clamp(c.b + rng.normal(0, noise_), 0.0, 1.0);
      }
      pixels_[i] = c;
      values_[3 * i] = c.r;
      values_[3 * i + 1] = c.g;
      values_[3 * i + 2] = c.b;
    }
  }

 private:
  double range_, noise_;
  std::uint64_t every_;
  std::vector<Color> pixels_;
};

class GroundSensors : public SensorImpl {
 public:
  GroundSensors(const SensorSpec& spec, const RobotModel& model, const std::string& file)
      : SensorImpl(spec.name.empty() ? spec.type : spec.name, "ground") {
    // e-puck ground-sensor module: three sensors 1 cm apart at the front.
    const annevo::ParamSet s =
        settings(spec, file,
                 {ParamSpec::real("forward", 0.03, -1, 1, "distance of the sensors ahead of the centre, m"),
                  ParamSpec::realList("offsets", {0.01, 0.0, -0.01}, -1, 1, "sideways offsets of the sensors, m"),
                  ParamSpec::real("noise", 0.01, 0, 1, "noise standard deviation of a reading")});
    const double forward = s.getDouble("forward");
    for (double y : s.getList("offsets")) points_.push_back({forward, y, -model.chassisZ()});
    noise_ = s.getDouble("noise");
    values_.assign(points_.size(), 0.0);
  }
  void update(PhysicsWorld& world, const RobotBody& robot, annevo::Rng& rng, std::uint64_t) override {
    for (std::size_t i = 0; i < points_.size(); ++i) {
      dVector3 p;
      robot.toWorld(points_[i], p);
      const Color c = world.floorColorAt(p[0], p[1]);
      const double v = (c.r + c.g + c.b) / 3.0 + rng.normal(0.0, noise_);
      values_[i] = std::clamp(v, 0.0, 1.0);
    }
  }
  ValueRange range() const override { return {0.0, 1.0}; }

 private:
  std::vector<Vec3> points_;
  double noise_;
};

}  // namespace

void SensorImpl::saveState(annevo::StateWriter& out) const {
  out.tag("sensor");
  out.str(name_);
  out.f64(stamp_);
  out.count(values_.size());
  for (double v : values_) out.f64(v);
}

void SensorImpl::loadState(annevo::StateReader& in) {
  in.tag("sensor");
  std::size_t at = in.position();
  if (const std::string name = in.str(); name != name_) in.failAt(at, "sensor '" + name_ + "'", "'" + name + "'");
  stamp_ = in.f64();
  at = in.position();
  const std::size_t n = in.count(1u << 24);
  if (n != values_.size())
    in.failAt(at, std::to_string(values_.size()) + " values of sensor '" + name_ + "'", std::to_string(n));
  for (double& v : values_) v = in.f64();
}

std::unique_ptr<SensorImpl> makeSensor(const SensorSpec& spec, const RobotModel& model, const std::string& file) {
  if (spec.type == "infrared") return std::make_unique<InfraredRing>(spec, model, file);
  if (spec.type == "camera") return std::make_unique<LinearCamera>(spec, model, file);
  if (spec.type == "ground") return std::make_unique<GroundSensors>(spec, model, file);
  if (spec.type == RangeAndBearing::kKind) return std::make_unique<RangeAndBearing>(spec, model, file);
  throw annevo::UserError("<Sensor>: unknown type '" + spec.type +
                              "'; expected infrared, camera, ground or range-and-bearing",
                          file, spec.line);
}

}  // namespace sim::detail
