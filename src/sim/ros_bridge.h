// swarmsim --ros: the simulated robots marked external="true" on ROS 1 topics
// (docs/real-robot.md). Each such robot publishes its sensors and takes its
// wheel commands on the topics of a real e-puck2 driver (src/robot/ros_topics.h),
// in the namespace of its name, at simulated time (/clock, /use_sim_time).
//
// Lock-step: every tick, at the point where an internal controller would run,
// the bridge publishes /clock and each external robot's readings of that tick,
// then waits (at most `timeout` wall seconds) for one cmd_vel from each, and
// sets its wheels. A robot whose controller does not answer in time stops its
// wheels and is not waited for until it sends a command again.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sim/game_manager.h"

namespace sim {

class RosBridge : public GMComponent {
 public:
  static constexpr const char* kName = "RosBridge";
  RosBridge(GameManager& gm, const std::vector<std::string>& robots, double timeout, const std::string& file);
  ~RosBridge() override;
  // Waits until every external robot's controller is connected (UserError
  // after `timeout` wall seconds).
  void waitForControllers();
  void ProcessMessage(const Message& message) override;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sim
