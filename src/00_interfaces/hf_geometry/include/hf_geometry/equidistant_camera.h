// The equidistant fisheye camera model (header-only, ROS-free, no Eigen): OpenCV fisheye / ROS
// 'equidistant' distortion, r = f * theta_d with theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 +
// k4 theta^8), theta the angle of the ray to the optical axis. Optical frame: z forward, x right, y down.
// The C++ home of pixel <-> ray for this model (hf_visual_servo's CameraModel uses it); Python: hf_common's
// geometry module.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hf_geometry {

using Vec3 = std::array<double, 3>;

class EquidistantCamera {
 public:
  // Throws std::invalid_argument for a non-positive / non-finite focal length or a non-finite coefficient.
  EquidistantCamera(double fx, double fy, double cx, double cy, const std::array<double, 4>& k = {{0, 0, 0, 0}})
      : fx_(fx), fy_(fy), cx_(cx), cy_(cy), k_(k) {
    if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0))
      throw std::invalid_argument("camera focal lengths must be finite and > 0 (uncalibrated camera_info?)");
    if (!(std::isfinite(cx) && std::isfinite(cy))) throw std::invalid_argument("camera principal point not finite");
    for (double d : k_)
      if (!std::isfinite(d)) throw std::invalid_argument("camera distortion coefficient not finite");
  }

  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  const std::array<double, 4>& k() const { return k_; }

  // theta -> theta_d (the distortion polynomial).
  double distort(double theta) const {
    const double t2 = theta * theta;
    return theta * (1 + t2 * (k_[0] + t2 * (k_[1] + t2 * (k_[2] + t2 * k_[3]))));
  }
  // theta_d -> theta by Newton's method (exact without distortion), clamped to [0, pi].
  double undistort(double theta_d) const {
    double theta = theta_d;
    if (k_[0] != 0 || k_[1] != 0 || k_[2] != 0 || k_[3] != 0) {
      for (int i = 0; i < 20; ++i) {
        const double t2 = theta * theta;
        const double f = distort(theta) - theta_d;
        const double df = 1 + t2 * (3 * k_[0] + t2 * (5 * k_[1] + t2 * (7 * k_[2] + t2 * 9 * k_[3])));
        if (std::abs(df) < 1e-9) break;
        const double step = f / df;
        theta -= step;
        if (std::abs(step) < 1e-12) break;
      }
    }
    return std::min(std::max(theta, 0.0), M_PI);
  }

  // Unit ray through pixel (u, v); it may point behind the image plane (theta > 90 deg).
  Vec3 pixelToRay(double u, double v) const {
    const double mx = (u - cx_) / fx_, my = (v - cy_) / fy_;
    const double theta_d = std::hypot(mx, my);
    if (theta_d < 1e-12) return {{0.0, 0.0, 1.0}};
    const double theta = undistort(theta_d);
    const double s = std::sin(theta) / theta_d;
    return {{s * mx, s * my, std::cos(theta)}};
  }

  // Pixel of the ray (x, y, z) (any length > 0); false for a zero or non-finite ray.
  bool rayToPixel(double x, double y, double z, double* u, double* v) const {
    const double r = std::hypot(x, y);
    if (!std::isfinite(r) || !std::isfinite(z) || (r == 0 && z <= 0)) return false;
    if (r < 1e-12) {
      *u = cx_;
      *v = cy_;
      return true;
    }
    const double theta_d = distort(std::atan2(r, z));
    *u = cx_ + fx_ * theta_d * x / r;
    *v = cy_ + fy_ * theta_d * y / r;
    return true;
  }

 private:
  double fx_, fy_, cx_, cy_;
  std::array<double, 4> k_;
};

}  // namespace hf_geometry
