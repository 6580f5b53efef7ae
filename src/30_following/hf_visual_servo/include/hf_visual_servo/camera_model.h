// ROS-free camera models for the servo: pixel -> unit viewing ray in the optical frame (z forward, x right,
// y down), by camera_info's distortion_model. Equidistant fisheye: hf_geometry::EquidistantCamera (the one
// C++ home of that model; ViSP's ROS bridge only converts plumb_bob); pinhole / plumb_bob (k1, k2, p1, p2, k3):
// ViSP's pixel -> metre conversion, or a fixed-point undistortion.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <hf_geometry/equidistant_camera.h>

namespace hf_visual_servo {

class CameraModel {
 public:
  enum class Type { Equidistant, Pinhole };

  // model: 'equidistant' (alias 'fisheye') or 'pinhole' (aliases 'plumb_bob', ''). D: equidistant 0 or 4
  // coefficients, pinhole 0..5 (k1 k2 p1 p2 k3; more only if the extra ones are 0). Throws
  // std::invalid_argument on a non-positive/non-finite focal length, unknown model or bad D.
  CameraModel(const std::string& model, double fx, double fy, double cx, double cy,
              const std::vector<double>& D = {});

  Type type() const { return type_; }
  const char* name() const { return type_ == Type::Equidistant ? "equidistant" : "pinhole"; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }

  // Unit ray through pixel (u, v). Equidistant rays may point behind the image plane (theta > 90 deg).
  Eigen::Vector3d pixelToRay(double u, double v) const;

 private:
  Type type_;
  double fx_, fy_, cx_, cy_;
  std::vector<double> D_;
  std::optional<hf_geometry::EquidistantCamera> fisheye_;  // the equidistant model
};

}  // namespace hf_visual_servo
