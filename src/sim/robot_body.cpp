// swarmsim host internals — robot bodies, motors and connectors (docs/robots.md).
#include "robot_body.h"

#include <cmath>

#include "annevo/error.h"
#include "range_and_bearing.h"

namespace sim::detail {

namespace {
RobotModel makeEpuck() {
  // e-puck (Mondada et al. 2009; GCtronic e-puck specification): 75 mm
  // diameter, ~45 mm body height, wheels 41 mm diameter 53 mm apart, stepper
  // motors of 1000 steps/revolution at up to 1000 steps/s, i.e. 2*pi rad/s and
  // 0.129 m/s; ~200 g.
  RobotModel m;
  m.type = "epuck";
  m.radius = 0.0375;
  m.height = 0.045;
  m.clearance = 0.006;
  m.chassisMass = 0.17;
  m.wheelRadius = 0.0205;
  m.wheelWidth = 0.004;
  m.wheelMass = 0.015;
  m.axleLength = 0.053;
  m.maxWheelSpeed = 2 * M_PI;
  m.motorTorque = 0.01;  // below the wheels' grip (mu * load * radius), so they do not spin
  m.casterRadius = 0.003;
  m.casterOffset = 0.025;
  m.color = {0.25, 0.65, 0.3};
  m.defaultSensors = {{"infrared", "ir", {}, 0}, {"camera", "camera", {}, 0}, {"ground", "ground", {}, 0}};
  return m;
}

RobotModel makeCubic() {
  // Symbrion-style cubic robot (Kernbach et al. 2008; Backbone/Scout robots are
  // cubes of about 9-10 cm with a docking element on each side). Modelled as a
  // 9 cm cube on a differential drive (the real robots use tracks or screw
  // drives), 0.4 kg.
  RobotModel m;
  m.type = "cubic";
  m.boxChassis = true;
  m.boxSize = {0.09, 0.09, 0.08};
  m.height = 0.08;
  m.clearance = 0.006;
  m.chassisMass = 0.4;
  m.wheelRadius = 0.02;
  m.wheelWidth = 0.008;
  m.wheelMass = 0.02;
  m.axleLength = 0.07;
  m.maxWheelSpeed = 5.0;  // 0.1 m/s
  m.motorTorque = 0.03;
  m.casterRadius = 0.003;
  m.casterOffset = 0.035;
  m.color = {0.85, 0.75, 0.2};
  const double h = 0.045;
  m.connectors = {{{h, 0, 0}, {1, 0, 0}}, {{0, h, 0}, {0, 1, 0}}, {{-h, 0, 0}, {-1, 0, 0}}, {{0, -h, 0}, {0, -1, 0}}};
  SensorSpec ir{"infrared", "ir", {{"angles", "0,45,90,135,180,-135,-90,-45"}}, 0};
  m.defaultSensors = {ir, {"camera", "camera", {}, 0}, {"ground", "ground", {{"forward", "0.04"}}, 0}};
  return m;
}

void rotationZ(double yaw, dMatrix3 R) { dRFromAxisAndAngle(R, 0, 0, 1, yaw); }

// Docking tolerance: connector points within 1.5 cm, facing within ~18 degrees.
constexpr double kDockDistance = 0.015;
constexpr double kDockFacing = -0.95;
}  // namespace

const RobotModel* robotModel(const std::string& type) {
  static const RobotModel epuck = makeEpuck();
  static const RobotModel cubic = makeCubic();
  if (type == "epuck") return &epuck;
  if (type == "cubic") return &cubic;
  return nullptr;
}

RobotBody::RobotBody(PhysicsWorld& world, const RobotModel& model, const RobotSpec& spec, int serial,
                     const std::string& file)
    : world_(world), model_(model), name_(spec.name), start_(spec.pose), serial_(serial),
      color_(spec.hasColor ? spec.color : model.color) {
  dWorldID w = world_.world();
  dSpaceID s = world_.space();
  // Chassis.
  chassis_ = dBodyCreate(w);
  dMass m;
  if (model_.boxChassis) {
    dMassSetBoxTotal(&m, model_.chassisMass, model_.boxSize.x, model_.boxSize.y, model_.boxSize.z);
    chassisGeom_ = dCreateBox(s, model_.boxSize.x, model_.boxSize.y, model_.boxSize.z);
  } else {
    dMassSetCylinderTotal(&m, model_.chassisMass, 3, model_.radius, model_.height);
    chassisGeom_ = dCreateCylinder(s, model_.radius, model_.height);
  }
  dBodySetMass(chassis_, &m);
  dGeomSetBody(chassisGeom_, chassis_);
  dGeomSetData(chassisGeom_, world_.newTag({GeomTag::Kind::Chassis, color_, serial_, -1, true}));
  // Casters: frictionless spheres under the chassis, front and back, 1 mm
  // above the floor when the chassis is level, so the weight rests on the
  // wheels and a caster only catches the chassis when it pitches.
  GeomTag* casterTag = world_.newTag({GeomTag::Kind::Caster, {0.2, 0.2, 0.2}, serial_, -1, true});
  const double cz = model_.casterRadius + 0.001 - model_.chassisZ();
  casterF_ = dCreateSphere(s, model_.casterRadius);
  casterB_ = dCreateSphere(s, model_.casterRadius);
  for (auto [g, x] : {std::pair{casterF_, model_.casterOffset}, std::pair{casterB_, -model_.casterOffset}}) {
    dGeomSetBody(g, chassis_);
    dGeomSetOffsetPosition(g, x, 0, cz);
    dGeomSetData(g, casterTag);
  }
  // Wheels on hinges along the chassis y axis (left wheel at +y).
  GeomTag* wheelTag = world_.newTag({GeomTag::Kind::Wheel, {0.1, 0.1, 0.1}, serial_, -1, true});
  for (int side = 0; side < 2; ++side) {
    dBodyID wb = dBodyCreate(w);
    dMass wm;
    dMassSetCylinderTotal(&wm, model_.wheelMass, 3, model_.wheelRadius, model_.wheelWidth);
    dBodySetMass(wb, &wm);
    dGeomID wg = dCreateCylinder(s, model_.wheelRadius, model_.wheelWidth);
    dGeomSetBody(wg, wb);
    dGeomSetData(wg, wheelTag);
    dBodySetFiniteRotationMode(wb, 1);
    (side == 0 ? wheelL_ : wheelR_) = wb;
    (side == 0 ? wheelGeomL_ : wheelGeomR_) = wg;
  }
  setPose(Pose{0, 0, 0, 0});  // canonical frame for the joints
  for (int side = 0; side < 2; ++side) {
    dBodyID wb = side == 0 ? wheelL_ : wheelR_;
    const dReal* p = dBodyGetPosition(wb);
    dJointID h = dJointCreateHinge(w, nullptr);
    // body1 = wheel, body2 = chassis: the hinge rate is the wheel's spin about
    // +y relative to the chassis, positive = rolling forward (+x).
    dJointAttach(h, wb, chassis_);
    dJointSetHingeAnchor(h, p[0], p[1], p[2]);
    dJointSetHingeAxis(h, 0, 1, 0);
    dJointSetHingeParam(h, dParamFMax, model_.motorTorque);
    dJointSetHingeParam(h, dParamVel, 0.0);
    (side == 0 ? hingeL_ : hingeR_) = h;
  }
  links_.resize(model_.connectors.size());
  const auto& sensorSpecs = spec.sensors.empty() ? model_.defaultSensors : spec.sensors;
  for (const auto& ss : sensorSpecs) {
    for (const auto& existing : sensors_)
      if (existing->name() == (ss.name.empty() ? ss.type : ss.name))
        throw annevo::UserError("robot '" + name_ + "': two sensors named '" + existing->name() +
                                    "'; expected unique names (attribute name)",
                                file, ss.line);
    sensors_.push_back(makeSensor(ss, model_, file));
    if (sensors_.back()->kind() == RangeAndBearing::kKind && rab_)
      throw annevo::UserError("robot '" + name_ + "': a second range-and-bearing device; expected at most one", file,
                              ss.line);
    if (sensors_.back()->kind() == RangeAndBearing::kKind) rab_ = static_cast<RangeAndBearing*>(sensors_.back().get());
  }
  setPose(start_);
}

RobotBody::~RobotBody() {
  releaseConnectors();
  dJointDestroy(hingeL_);
  dJointDestroy(hingeR_);
  for (dGeomID g : {chassisGeom_, wheelGeomL_, wheelGeomR_, casterF_, casterB_}) dGeomDestroy(g);
  for (dBodyID b : {chassis_, wheelL_, wheelR_}) dBodyDestroy(b);
}

Pose RobotBody::pose() const {
  const dReal* p = dBodyGetPosition(chassis_);
  const dReal* R = dBodyGetRotation(chassis_);
  return {p[0], p[1], p[2], std::atan2(R[4], R[0])};
}

void RobotBody::setPose(const Pose& pose) {
  releaseConnectors();
  dMatrix3 Rz, Rx, Rw;
  rotationZ(pose.yaw, Rz);
  const double z = model_.chassisZ();
  dBodySetPosition(chassis_, pose.x, pose.y, z);
  dBodySetRotation(chassis_, Rz);
  // Wheel cylinders have their axis along local z; turn it onto the chassis y axis.
  dRFromAxisAndAngle(Rx, 1, 0, 0, -M_PI / 2);
  dMultiply0(Rw, Rz, Rx, 3, 3, 3);
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  for (int side = 0; side < 2; ++side) {
    const double ly = (side == 0 ? 0.5 : -0.5) * model_.axleLength;
    dBodyID wb = side == 0 ? wheelL_ : wheelR_;
    dBodySetPosition(wb, pose.x - s * ly, pose.y + c * ly, model_.wheelRadius);
    dBodySetRotation(wb, Rw);
  }
  for (dBodyID b : {chassis_, wheelL_, wheelR_}) {
    dBodySetLinearVel(b, 0, 0, 0);
    dBodySetAngularVel(b, 0, 0, 0);
  }
}

void RobotBody::setWheelSpeeds(double left, double right) {
  const double m = model_.maxWheelSpeed;
  targetLeft_ = std::isfinite(left) ? std::clamp(left, -m, m) : 0.0;
  targetRight_ = std::isfinite(right) ? std::clamp(right, -m, m) : 0.0;
}

void RobotBody::applyActuators() {
  dJointSetHingeParam(hingeL_, dParamVel, targetLeft_);
  dJointSetHingeParam(hingeR_, dParamVel, targetRight_);
}

void RobotBody::toWorld(const Vec3& local, dVector3 out) const {
  dBodyGetRelPointPos(chassis_, local.x, local.y, local.z, out);
}

void RobotBody::dirToWorld(const Vec3& local, dVector3 out) const {
  dBodyVectorToWorld(chassis_, local.x, local.y, local.z, out);
}

std::size_t RobotBody::rabPayloadBytes() const { return rab_ ? rab_->payloadBytes() : 0; }

bool RobotBody::setRabData(std::span<const std::uint8_t> data) { return rab_ && rab_->setData(data); }

void RobotBody::updateSensors(annevo::Rng& rng, std::uint64_t tick, double time) {
  clock_ = time;
  for (auto& s : sensors_) {
    s->update(world_, *this, rng, tick);
    s->setStamp(time);
  }
}

bool RobotBody::connect(std::size_t index) {
  if (index >= links_.size() || !peers_) return false;
  if (links_[index].partner) return true;
  dVector3 p, n;
  toWorld(model_.connectors[index].position, p);
  dirToWorld(model_.connectors[index].normal, n);
  // Peers in scene order, connectors in index order: the first fit wins.
  for (const auto& peer : *peers_) {
    if (peer.get() == this) continue;
    for (std::size_t j = 0; j < peer->links_.size(); ++j) {
      if (peer->links_[j].partner) continue;
      dVector3 q, m;
      peer->toWorld(peer->model_.connectors[j].position, q);
      peer->dirToWorld(peer->model_.connectors[j].normal, m);
      const double d = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                                 (p[2] - q[2]) * (p[2] - q[2]));
      const double facing = n[0] * m[0] + n[1] * m[1] + n[2] * m[2];
      if (d > kDockDistance || facing > kDockFacing) continue;
      dJointID joint = dJointCreateFixed(world_.world(), nullptr);
      dJointAttach(joint, chassis_, peer->chassis_);
      dJointSetFixed(joint);
      links_[index] = {peer.get(), j, joint};
      peer->links_[j] = {this, index, joint};
      return true;
    }
  }
  return false;
}

void RobotBody::disconnect(std::size_t index) {
  if (index >= links_.size() || !links_[index].partner) return;
  Link link = links_[index];
  dJointDestroy(link.joint);
  link.partner->links_[link.partnerConnector] = Link{};
  links_[index] = Link{};
}

std::string RobotBody::connectedTo(std::size_t index) const {
  if (index >= links_.size() || !links_[index].partner) return {};
  return links_[index].partner->name() + ":" + std::to_string(links_[index].partnerConnector);
}

void RobotBody::releaseConnectors() {
  for (std::size_t i = 0; i < links_.size(); ++i) disconnect(i);
}

void RobotBody::appendDrawItems(std::vector<DrawItem>& items) const {
  auto add = [&](dGeomID g, const Color& color) {
    DrawItem d;
    d.key = reinterpret_cast<std::uintptr_t>(g);
    d.color = color;
    d.robot = serial_;
    const dReal* p = dGeomGetPosition(g);
    d.position = {p[0], p[1], p[2]};
    toRowMajor(dGeomGetRotation(g), d.rotation);
    if (dGeomGetClass(g) == dBoxClass) {
      dVector3 s;
      dGeomBoxGetLengths(g, s);
      d.shape = DrawItem::Shape::Box;
      d.size = {s[0], s[1], s[2]};
    } else {
      dReal r, l;
      dGeomCylinderGetParams(g, &r, &l);
      d.shape = DrawItem::Shape::Cylinder;
      d.size = {r, r, l};
    }
    items.push_back(d);
  };
  add(chassisGeom_, color_);
  add(wheelGeomL_, {0.1, 0.1, 0.1});
  add(wheelGeomR_, {0.1, 0.1, 0.1});
  // A small marker on top, at the front, so the heading shows in pictures.
  DrawItem front;
  front.key = reinterpret_cast<std::uintptr_t>(chassisGeom_) + 1;
  front.robot = serial_;
  front.shape = DrawItem::Shape::Box;
  const double top = (model_.boxChassis ? model_.boxSize.z : model_.height) / 2;
  const double fx = model_.halfExtentX() * 0.6;
  front.size = {fx, 0.008, 0.004};
  dVector3 p;
  toWorld({fx / 2, 0, top + 0.002}, p);
  front.position = {p[0], p[1], p[2]};
  toRowMajor(dBodyGetRotation(chassis_), front.rotation);
  front.color = {0.95, 0.95, 0.95};
  items.push_back(front);
}

void RobotBody::saveState(annevo::StateWriter& out) const {
  out.tag("robot");
  out.str(name_);
  for (dBodyID b : {chassis_, wheelL_, wheelR_}) writeBody(out, b);
  out.f64(targetLeft_);
  out.f64(targetRight_);
  out.f64(clock_);
  out.count(sensors_.size());
  for (const auto& s : sensors_) s->saveState(out);
}

void RobotBody::loadState(annevo::StateReader& in) {
  in.tag("robot");
  std::size_t at = in.position();
  if (const std::string name = in.str(); name != name_) in.failAt(at, "robot '" + name_ + "'", "'" + name + "'");
  releaseConnectors();
  for (dBodyID b : {chassis_, wheelL_, wheelR_}) readBody(in, b);
  targetLeft_ = in.f64();
  targetRight_ = in.f64();
  clock_ = in.f64();
  at = in.position();
  const std::size_t n = in.count(1u << 10);
  if (n != sensors_.size())
    in.failAt(at, std::to_string(sensors_.size()) + " sensors of robot '" + name_ + "'", std::to_string(n));
  for (auto& s : sensors_) s->loadState(in);
}

// Per connector: the partner's name ("" for none) and connector.
void RobotBody::saveLinks(annevo::StateWriter& out) const {
  out.count(links_.size());
  for (const Link& l : links_) {
    out.str(l.partner ? l.partner->name() : std::string());
    out.u64(l.partnerConnector);
  }
}

void RobotBody::restoreLinks(annevo::StateReader& in) {
  std::size_t at = in.position();
  const std::size_t n = in.count(1u << 10);
  if (n != links_.size())
    in.failAt(at, std::to_string(links_.size()) + " connectors of robot '" + name_ + "'", std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    at = in.position();
    const std::string partnerName = in.str();
    const std::uint64_t j = in.u64();
    if (partnerName.empty() || links_[i].partner) continue;  // free, or linked from the partner's side
    RobotBody* partner = nullptr;
    for (const auto& peer : *peers_)
      if (peer->name() == partnerName && peer.get() != this) partner = peer.get();
    if (!partner || j >= partner->links_.size() || partner->links_[j].partner)
      in.failAt(at, "a free connector of another robot", partnerName + ":" + std::to_string(j));
    // A fixed joint holding the two chassis as they are now (the saved poses).
    dJointID joint = dJointCreateFixed(world_.world(), nullptr);
    dJointAttach(joint, chassis_, partner->chassis_);
    dJointSetFixed(joint);
    links_[i] = {partner, static_cast<std::size_t>(j), joint};
    partner->links_[j] = {this, i, joint};
  }
}

void RobotBody::appendRays(std::vector<SensorRay>& rays) const {
  for (const auto& s : sensors_) s->appendRays(rays);
}

void RobotBody::setRecordRays(bool on) {
  for (auto& s : sensors_) s->recordRays = on;
}

}  // namespace sim::detail
