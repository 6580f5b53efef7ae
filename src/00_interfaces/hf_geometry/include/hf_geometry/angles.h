// Angles (header-only, ROS-free, no Eigen): the one C++ home of angle wrapping and the yaw of a quaternion.
// Python: hf_common's geometry module.
#pragma once

#include <cmath>

namespace hf_geometry {

// a wrapped into [-pi, pi); non-finite values pass through unchanged (the callers' checks catch them).
inline double wrapAngle(double a) {
  if (!std::isfinite(a)) return a;
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0) a += 2.0 * M_PI;
  return a - M_PI;
}

// Signed smallest difference a - b, in [-pi, pi).
inline double angleDiff(double a, double b) { return wrapAngle(a - b); }

// Yaw (rotation about z, rad in (-pi, pi]) of the quaternion (x, y, z, w), normalised first; NaN for a zero
// or non-finite quaternion. Equals tf2::getYaw away from the pitch = +-90 deg singularity.
inline double yawFromQuaternion(double x, double y, double z, double w) {
  const double n = std::sqrt(x * x + y * y + z * z + w * w);
  if (!std::isfinite(n) || !(n > 1e-6)) return std::nan("");
  x /= n;
  y /= n;
  z /= n;
  w /= n;
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

}  // namespace hf_geometry
