#include "hf_visual_servo/camera_model.h"

#include <cmath>
#include <stdexcept>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpPixelMeterConversion.h>

namespace hf_visual_servo {

CameraModel::CameraModel(const std::string& model, double fx, double fy, double cx, double cy,
                         const std::vector<double>& D)
    : fx_(fx), fy_(fy), cx_(cx), cy_(cy), D_(D) {
  if (model == "equidistant" || model == "fisheye") type_ = Type::Equidistant;
  else if (model == "pinhole" || model == "plumb_bob" || model.empty()) type_ = Type::Pinhole;
  else throw std::invalid_argument("camera model '" + model + "' unknown (equidistant | pinhole | plumb_bob)");
  if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0))
    throw std::invalid_argument("camera focal lengths must be finite and > 0 (uncalibrated camera_info?)");
  if (!(std::isfinite(cx) && std::isfinite(cy))) throw std::invalid_argument("camera principal point not finite");
  for (double d : D_)
    if (!std::isfinite(d)) throw std::invalid_argument("camera distortion coefficient not finite");
  if (type_ == Type::Equidistant) {
    if (!(D_.empty() || D_.size() == 4))
      throw std::invalid_argument("equidistant model needs 4 distortion coefficients (k1..k4), got " +
                                  std::to_string(D_.size()));
    D_.resize(4, 0.0);
    fisheye_.emplace(fx, fy, cx, cy, std::array<double, 4>{{D_[0], D_[1], D_[2], D_[3]}});
  } else {
    for (std::size_t i = 5; i < D_.size(); ++i)
      if (D_[i] != 0.0) throw std::invalid_argument("pinhole model supports k1 k2 p1 p2 k3 only (rational model?)");
    D_.resize(5, 0.0);
  }
}

Eigen::Vector3d CameraModel::pixelToRay(double u, double v) const {
  if (fisheye_) {
    const hf_geometry::Vec3 r = fisheye_->pixelToRay(u, v);
    return Eigen::Vector3d(r[0], r[1], r[2]);
  }
  double x, y;
  if (D_[0] == 0 && D_[1] == 0 && D_[2] == 0 && D_[3] == 0 && D_[4] == 0) {
    // Undistorted pinhole: ViSP's pixel -> metre conversion.
    const vpCameraParameters cam(fx_, fy_, cx_, cy_);
    vpPixelMeterConversion::convertPoint(cam, u, v, x, y);
  } else {
    // plumb_bob: fixed-point inversion of the distortion (as OpenCV's undistortPoints).
    const double xd = (u - cx_) / fx_, yd = (v - cy_) / fy_;
    const double k1 = D_[0], k2 = D_[1], p1 = D_[2], p2 = D_[3], k3 = D_[4];
    x = xd;
    y = yd;
    for (int i = 0; i < 20; ++i) {
      const double r2 = x * x + y * y;
      const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
      const double dx = 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
      const double dy = p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
      if (std::abs(radial) < 1e-9) break;
      x = (xd - dx) / radial;
      y = (yd - dy) / radial;
    }
  }
  return Eigen::Vector3d(x, y, 1.0).normalized();
}

}  // namespace hf_visual_servo
