// robot::ros_topics (see ros_topics.h).
#include "ros_topics.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace robot::ros_topics {

std::string proximityTopic(std::size_t index) { return "proximity" + std::to_string(index); }

float rangeOfReading(double raw) {
  if (!(raw > 0)) return std::numeric_limits<float>::infinity();
  return static_cast<float>(kRangeScale / std::sqrt(raw));
}

double readingOfRange(float range) {
  if (std::isinf(range) || !(range > 0)) return 0.0;
  const double q = kRangeScale / static_cast<double>(range);
  return q * q;
}

Range rangeMessage(double raw, ros::Time stamp, const std::string& frame) {
  Range m;
  m.header.stamp = stamp;
  m.header.frame_id = frame.c_str();
  m.radiation_type = Range::INFRARED;
  m.field_of_view = 0.26f;                                            // the driver's, about 15 degrees
  m.min_range = static_cast<float>(kRangeScale / std::sqrt(4095.0));  // the nearest reading, 7.8 mm
  m.max_range = static_cast<float>(kRangeScale);                      // reading 1
  m.range = rangeOfReading(raw);
  return m;
}

Image imageMessage(const std::vector<double>& values, int channels, ros::Time stamp, const std::string& frame) {
  Image m;
  m.header.stamp = stamp;
  m.header.frame_id = frame.c_str();
  m.height = 1;
  m.width = static_cast<std::uint32_t>(values.size() / static_cast<std::size_t>(channels));
  m.encoding = channels == 3 ? "32FC3" : "32FC1";
  m.is_bigendian = 0;
  m.step = m.width * static_cast<std::uint32_t>(channels) * 4;
  m.data.resize(values.size() * 4);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const float f = static_cast<float>(values[i]);
    std::memcpy(&m.data[4 * i], &f, 4);
  }
  return m;
}

bool imageValues(const Image& image, int channels, std::size_t count, std::vector<double>& out, std::string& error) {
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  if (pixels * static_cast<std::size_t>(channels) != count) {
    error = "an image of " + std::to_string(count / static_cast<std::size_t>(channels)) + " pixels, got " +
            std::to_string(image.width) + "x" + std::to_string(image.height);
    return false;
  }
  const std::string expected = channels == 3 ? "32FC3" : "32FC1";
  out.resize(count);
  if (expected == image.encoding.c_str() && image.data.size() >= count * 4 && !image.is_bigendian) {
    for (std::size_t i = 0; i < count; ++i) {
      float f;
      std::memcpy(&f, &image.data[4 * i], 4);
      out[i] = f;
    }
    return true;
  }
  if (channels == 3 && image.encoding == "rgb8" && image.data.size() >= count) {
    for (std::size_t i = 0; i < count; ++i) out[i] = image.data[i] / 255.0;
    return true;
  }
  error = "encoding " + expected + (channels == 3 ? " or rgb8" : "") + ", got '" + image.encoding.c_str() + "'";
  return false;
}

Twist twistOfWheels(double left, double right, double radius, double axle) {
  Twist t;
  t.linear.x = radius * (left + right) / 2;
  t.angular.z = radius * (right - left) / axle;
  return t;
}

std::pair<double, double> wheelsOfTwist(const Twist& twist, double radius, double axle) {
  const double v = twist.linear.x, w = twist.angular.z;
  return {(v - w * axle / 2) / radius, (v + w * axle / 2) / radius};
}

}  // namespace robot::ros_topics
