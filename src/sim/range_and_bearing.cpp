// The range-and-bearing device (range_and_bearing.h, docs/robots.md).
#include "range_and_bearing.h"

#include <algorithm>
#include <cmath>

#include "annevo/params.h"

namespace sim::detail {

namespace {
using annevo::ParamSpec;
// Largest payload per tick, bytes (the e-puck board sends a few bytes per
// message; ARGoS's default is 10; genomes need more and take several ticks).
constexpr int kMaxBytes = 1024;
}  // namespace

RangeAndBearing::RangeAndBearing(const SensorSpec& spec, const RobotModel& model, const std::string& file)
    : SensorImpl(spec.name.empty() ? spec.type : spec.name, kKind) {
  const annevo::ParamSet s = annevo::parseParams(
      {ParamSpec::real("range", 0.8, 0.01, 100, "largest distance a packet of this device travels, m"),
       ParamSpec::integer("bytes", 10, 1, kMaxBytes, "payload of one packet (one per tick), bytes"),
       ParamSpec::real("rangeNoise", 0.0, 0, 10, "standard deviation of the measured distance, m"),
       ParamSpec::real("bearingNoise", 0.0, 0, 3.2, "standard deviation of the measured bearing, rad"),
       ParamSpec::real("loss", 0.0, 0, 1, "probability that a packet in range and in sight is lost"),
       ParamSpec::integer("sectors", 8, 1, 64, "sectors of the sensor's values around the robot"),
       ParamSpec::real("height", model.chassisZ() + 0.3 * model.height, 0.001, 1,
                       "height of the device above the floor, m (default: inside the chassis, near its top)")},
      spec.settings, annevo::ParamOrigin{"<Sensor type=\"" + spec.type + "\">", file, spec.line, {}, "attribute", {}});
  maxRange_ = s.getDouble("range");
  bytes_ = static_cast<std::size_t>(s.getInt("bytes"));
  rangeNoise_ = s.getDouble("rangeNoise");
  bearingNoise_ = s.getDouble("bearingNoise");
  loss_ = s.getDouble("loss");
  height_ = s.getDouble("height");
  data_.assign(bytes_, 0);
  values_.assign(static_cast<std::size_t>(s.getInt("sectors")), 0.0);
}

namespace {

void writeBytes(annevo::StateWriter& out, const std::vector<std::uint8_t>& bytes) {
  out.str(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

// `expected` bytes, or (0) at most kMaxBytes.
std::vector<std::uint8_t> readBytes(annevo::StateReader& in, std::size_t expected) {
  const std::size_t at = in.position();
  const std::string text = in.str();
  if (expected ? text.size() != expected : text.size() > static_cast<std::size_t>(kMaxBytes))
    in.failAt(at,
              (expected ? std::to_string(expected) : "at most " + std::to_string(kMaxBytes)) +
                  " bytes of a range-and-bearing payload",
              std::to_string(text.size()));
  return {text.begin(), text.end()};
}

}  // namespace

void RangeAndBearing::saveState(annevo::StateWriter& out) const {
  SensorImpl::saveState(out);
  writeBytes(out, data_);
  out.boolean(sending_);
  out.count(packets_.size());
  for (const RabPacket& p : packets_) {
    out.str(p.sender);
    out.f64(p.range);
    out.f64(p.bearing);
    writeBytes(out, p.data);
  }
}

void RangeAndBearing::loadState(annevo::StateReader& in) {
  SensorImpl::loadState(in);
  data_ = readBytes(in, bytes_);
  sending_ = in.boolean();
  const std::size_t n = in.count(kMaxRobots);
  packets_.assign(n, {});
  for (RabPacket& p : packets_) {
    p.sender = in.str();
    p.range = in.f64();
    p.bearing = in.f64();
    p.data = readBytes(in, 0);
  }
  links_.clear();
}

bool RangeAndBearing::setData(std::span<const std::uint8_t> data) {
  if (data.size() > bytes_) return false;
  std::fill(data_.begin(), data_.end(), 0);
  std::copy(data.begin(), data.end(), data_.begin());
  sending_ = true;
  return true;
}

void RangeAndBearing::appendRays(std::vector<SensorRay>& rays) const {
  rays.insert(rays.end(), links_.begin(), links_.end());
}

void RangeAndBearing::exchange(PhysicsWorld& world, const std::vector<std::unique_ptr<RobotBody>>& robots,
                               annevo::Rng& rng) {
  struct Device {
    RobotBody* robot;
    RangeAndBearing* rab;
    dVector3 at;     // world position of the device
    double heading;  // rad
  };
  std::vector<Device> devices;
  for (const auto& r : robots) {
    for (std::size_t i = 0; i < r->sensorCount(); ++i) {
      auto* rab = dynamic_cast<RangeAndBearing*>(const_cast<Sensor*>(&r->sensor(i)));
      if (!rab) continue;
      Device d{r.get(), rab, {}, r->pose().yaw};
      r->toWorld({0, 0, rab->height_ - r->model().chassisZ()}, d.at);
      devices.push_back(d);
      break;  // one device per robot (RobotBody refuses a second)
    }
  }
  for (Device& receiver : devices) {
    RangeAndBearing& rx = *receiver.rab;
    rx.packets_.clear();
    rx.links_.clear();
    std::fill(rx.values_.begin(), rx.values_.end(), 0.0);
    for (const Device& sender : devices) {
      if (&sender == &receiver || !sender.rab->sending_) continue;
      dVector3 dir;
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        dir[k] = receiver.at[k] - sender.at[k];
        d2 += dir[k] * dir[k];
      }
      const double distance = std::sqrt(d2);
      if (distance > sender.rab->maxRange_ || distance == 0) continue;
      for (int k = 0; k < 3; ++k) dir[k] /= distance;
      // Line of sight: the first body on the way from the sender must be the
      // receiver (or nothing, when the device sits above its own chassis).
      double box[6];
      for (int k = 0; k < 3; ++k) {
        box[2 * k] = std::min<double>(sender.at[k], receiver.at[k]);
        box[2 * k + 1] = std::max<double>(sender.at[k], receiver.at[k]);
      }
      world.selectRayCandidates(box, sender.robot->serial());
      const RayHit hit = world.castCandidateRay(sender.at, dir, distance);
      if (hit.hit && hit.robot != receiver.robot->serial()) continue;
      if (rx.loss_ > 0 && rng.uniform() < rx.loss_) continue;
      RabPacket p;
      p.sender = sender.robot->name();
      p.range = distance;
      if (rx.rangeNoise_ > 0) p.range = std::max(0.0, distance + rng.normal(0, rx.rangeNoise_));
      p.bearing = std::remainder(std::atan2(-dir[1], -dir[0]) - receiver.heading, 2 * M_PI);
      if (rx.bearingNoise_ > 0) p.bearing = std::remainder(p.bearing + rng.normal(0, rx.bearingNoise_), 2 * M_PI);
      p.data = sender.rab->data_;
      const double sectorWidth = 2 * M_PI / static_cast<double>(rx.values_.size());
      const auto sector =
          static_cast<std::size_t>(std::floor(std::remainder(p.bearing + sectorWidth / 2, 2 * M_PI) / sectorWidth +
                                              static_cast<double>(rx.values_.size()))) %
          rx.values_.size();
      rx.values_[sector] = std::max(rx.values_[sector], std::clamp(1.0 - p.range / rx.maxRange_, 0.0, 1.0));
      if (rx.recordRays)
        rx.links_.push_back(
            {{sender.at[0], sender.at[1], sender.at[2]}, {receiver.at[0], receiver.at[1], receiver.at[2]}, true, true});
      rx.packets_.push_back(std::move(p));
    }
  }
}

}  // namespace sim::detail
