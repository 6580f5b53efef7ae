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
  } else {
    for (std::size_t i = 5; i < D_.size(); ++i)
      if (D_[i] != 0.0) throw std::invalid_argument("pinhole model supports k1 k2 p1 p2 k3 only (rational model?)");
    D_.resize(5, 0.0);
  }
}

Eigen::Vector3d CameraModel::pixelToRay(double u, double v) const {
  if (type_ == Type::Equidistant) {
    // Distorted normalised coordinates m = ((u - cx)/fx, (v - cy)/fy); |m| = theta_d; invert
    // theta_d = theta (1 + k1 theta^2 + ...) by Newton; the ray is (sin theta * m/|m|, cos theta).
    const double mx = (u - cx_) / fx_, my = (v - cy_) / fy_;
    const double theta_d = std::hypot(mx, my);
    if (theta_d < 1e-12) return Eigen::Vector3d(0, 0, 1);
    double theta = theta_d;
    const double k1 = D_[0], k2 = D_[1], k3 = D_[2], k4 = D_[3];
    if (k1 != 0 || k2 != 0 || k3 != 0 || k4 != 0) {
      for (int i = 0; i < 20; ++i) {
        const double t2 = theta * theta;
        const double f = theta * (1 + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4)))) - theta_d;
        const double df = 1 + t2 * (3 * k1 + t2 * (5 * k2 + t2 * (7 * k3 + t2 * 9 * k4)));
        if (std::abs(df) < 1e-9) break;
        const double step = f / df;
        theta -= step;
        if (std::abs(step) < 1e-12) break;
      }
    }
    theta = std::min(std::max(theta, 0.0), M_PI);
    const double s = std::sin(theta) / theta_d;
    return Eigen::Vector3d(s * mx, s * my, std::cos(theta));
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
