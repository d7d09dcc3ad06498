// The ROS 1 interface of a robot, shared by annevo-robot (the controller side)
// and swarmsim --ros (the robot side): topic names, message types and units,
// after the e-puck2 ROS driver (docs/real-robot.md has the table and what was
// changed). Topic names are relative to the robot's namespace and remappable
// with the usual NAME:=NEW arguments.
#pragma once

#include <geometry_msgs/Twist.h>
#include <ros/time.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Range.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace robot::ros_topics {

// Debian 12's ROS 1 message headers name their types with std::allocator<void>
// and use its rebind member, which C++20 removed. The same message templates
// with this allocator (std::allocator plus rebind) compile as C++20; their
// types, MD5 sums and wire format are those of the messages (ROS's traits
// and serializers take any allocator). Strings in them are basic_strings of
// MsgAllocator<char>: assign from c_str().
template <class T>
struct MsgAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = MsgAllocator<U>;
  };
  MsgAllocator() = default;
  template <class U>
  MsgAllocator(const MsgAllocator<U>&) noexcept {}
};
using Range = sensor_msgs::Range_<MsgAllocator<void>>;
using Image = sensor_msgs::Image_<MsgAllocator<void>>;
using Twist = geometry_msgs::Twist_<MsgAllocator<void>>;
using Clock = rosgraph_msgs::Clock_<MsgAllocator<void>>;

// Topic names (relative) and the type each must have.
std::string proximityTopic(std::size_t index);  // "proximity0".. (driver: proximity0..7)
inline constexpr const char* kCamera = "camera";
inline constexpr const char* kFloor = "floor";
inline constexpr const char* kCmdVel = "mobile_base/cmd_vel";
inline constexpr const char* kRangeType = "sensor_msgs/Range";
inline constexpr const char* kImageType = "sensor_msgs/Image";
inline constexpr const char* kTwistType = "geometry_msgs/Twist";

// Proximity: the driver's field-test conversion of a raw reading (0..4095,
// larger = nearer) to metres, range = 0.5 / sqrt(raw); raw 0 (nothing seen)
// is +inf (REP 117). Unlike the driver, no clipping to [0.5 cm, 5 cm]: that
// would make every reading below 100 the same.
inline constexpr double kRangeScale = 0.5;  // m
float rangeOfReading(double raw);
double readingOfRange(float range);
// A filled Range message (radiation, field of view, limits as the driver's).
Range rangeMessage(double raw, ros::Time stamp, const std::string& frame);

// Camera (rgb, 3 values a pixel) and ground sensors (1 value a sensor): one
// image row, values in [0, 1] as 32-bit floats ("32FC3", "32FC1"); a camera
// image may also come as "rgb8" (the driver's), read as value / 255.
Image imageMessage(const std::vector<double>& values, int channels, ros::Time stamp, const std::string& frame);
// The values of `image`, or an error text naming what was expected.
bool imageValues(const Image& image, int channels, std::size_t count, std::vector<double>& out, std::string& error);

// Differential drive: wheel angular speeds (rad/s, + forward) and the Twist
// (linear.x m/s, angular.z rad/s, counter-clockwise +) for wheel radius r and
// axle length L: v = r (wl + wr) / 2, w = r (wr - wl) / L.
Twist twistOfWheels(double left, double right, double radius, double axle);
std::pair<double, double> wheelsOfTwist(const Twist& twist, double radius, double axle);

}  // namespace robot::ros_topics
