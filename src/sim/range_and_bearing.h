// swarmsim host internals — the range-and-bearing device (docs/robots.md).
//
// Modelled on the e-puck's range-and-bearing board and Thymio's infrared
// communication, with ARGoS's range_and_bearing sensor and actuator as the
// reference for behaviour: each robot's device broadcasts a payload of a fixed
// number of bytes on every tick (the data last set, zero-padded); every other
// device within the sender's range whose line of sight to the sender is free
// (walls, boxes and other robots block it; tested with a ray) receives it on
// the next tick, with the distance and the bearing of the sender, each with
// Gaussian noise of the configured standard deviation, unless the packet is
// lost (probability `loss`).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "annevo/rng.h"
#include "robot_body.h"

namespace sim::detail {

class RangeAndBearing : public SensorImpl {
 public:
  static constexpr const char* kKind = "range-and-bearing";
  RangeAndBearing(const SensorSpec& spec, const RobotModel& model, const std::string& file);

  // Sensing happens in exchange() once every robot has moved.
  void update(PhysicsWorld&, const RobotBody&, annevo::Rng&, std::uint64_t) override {}
  ValueRange range() const override { return {0.0, 1.0}; }
  std::span<const RabPacket> packets() const override { return packets_; }
  void appendRays(std::vector<SensorRay>& rays) const override;

  void saveState(annevo::StateWriter& out) const override;
  void loadState(annevo::StateReader& in) override;

  std::size_t payloadBytes() const { return bytes_; }
  bool setData(std::span<const std::uint8_t> data);

  // One tick of communication among the devices of `robots` (in scene order):
  // what each device receives from what the others broadcast. Draws from
  // `rng` only for the noise and the losses of packets in range and in sight.
  static void exchange(PhysicsWorld& world, const std::vector<std::unique_ptr<RobotBody>>& robots, annevo::Rng& rng);

 private:
  double maxRange_, rangeNoise_, bearingNoise_, loss_, height_;
  std::size_t bytes_;
  std::vector<std::uint8_t> data_;  // what this device broadcasts
  bool sending_ = false;            // data was set at least once
  std::vector<RabPacket> packets_;  // received this tick
  std::vector<SensorRay> links_;    // sender -> this device, when rays are recorded
};

}  // namespace sim::detail
