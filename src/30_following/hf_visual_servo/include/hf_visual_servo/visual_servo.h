// ROS-free image-based visual servo (ViSP vpServo) for a differential-drive base following a person box.
//
// Features (see docs/hf_visual_servo.md for the derivation):
//   s1 = beta      = atan2(d_x, d_z): horizontal bearing of the ray d through the box centre (optical frame)
//   s2 = log alpha : alpha = angle between the rays through the box's top-centre and bottom-centre pixels
// Desired: beta* = desired_bearing, alpha* = angular height of a box of desired_height_fraction * image height
// centred on the principal point (same camera model). Interaction matrix (rho = range estimate):
//   L_beta   = [-d_z/(rho h2), 0, d_x/(rho h2), d_x d_y/h2, -1, d_y d_z/h2],  h2 = d_x^2 + d_z^2
//   L_logalp = [d_x/rho, d_y/rho, d_z/rho, 0, 0, 0]      (alpha ~ H / rho, d rho/dt = -d . v)
// vpServo (EYEINHAND_L_cVe_eJe) maps them to the base's (v, omega) through cVe (camera pose on the base) and
// eJe (unicycle: v along base x, omega about base z): q = -(L cVe eJe)^+ (s - s*), then per-axis gains,
// sign rules (forward only when too small, reverse only when too close), turn slow-down and limits.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "hf_visual_servo/camera_model.h"

class vpServo;
class vpGenericFeature;

namespace hf_visual_servo {

struct ServoParams {
  double gain_v = 1.5;                      // 1/s, forward gain (v = gain_v * (law's v))
  double gain_omega = 2.0;                  // 1/s, rotation gain
  double desired_height_fraction = 0.70;    // box height / image height wanted (equidistant fisheye)
  double desired_height_fraction_pinhole = 0.85;  // same for a pinhole camera (rgbd, servo_only ablation)
  double desired_bearing = 0.0;             // rad, + = target to the right in the image
  double person_height = 1.75;              // m, only for the range estimate in the interaction matrix
  double max_v = 1.5;                       // m/s forward
  double max_reverse = 0.25;                // m/s backward (>= 0)
  double max_omega = 1.8;                   // rad/s
  double deadband_bearing = 0.02;           // rad: |beta - beta*| below it counts as centred
  double deadband_height = 0.03;            // |log(alpha/alpha*)| below it counts as at distance
  double turn_slowdown_angle = 1.2;         // rad: forward v *= max(0, 1 - |beta err| / this) (0 = off)
  double min_box_height_px = 4.0;           // px: smaller boxes are rejected
  std::array<double, 3> camera_xyz{{0.20, 0.0, 0.90}};  // camera body pose on base_link (robot.yaml)
  std::array<double, 3> camera_rpy{{0.0, 0.0, 0.0}};    // rad; the optical frame is rotated from the body

  // Keys, defaults, ranges and docs: servoDeclarations() (params.h). validate() holds the rules the core
  // relies on; throws std::invalid_argument.
  void validate() const;
  // base_link <- optical frame for camera_xyz / camera_rpy.
  Eigen::Isometry3d defaultCameraToBase() const;
};

struct ServoResult {
  bool ok = false;
  std::string reason;          // why the box was rejected (ok == false)
  double v = 0.0, omega = 0.0;  // command (m/s, rad/s), within the limits
  double v_law = 0.0, omega_law = 0.0;  // ViSP law output before gains/rules/limits
  double bearing = 0.0, bearing_desired = 0.0;  // rad
  double alpha = 0.0, alpha_desired = 0.0;      // rad, angular box height
  double range_estimate = 0.0;                  // m (person_height / angular height)
  double error_bearing = 0.0, error_height = 0.0;  // s - s* (after dead-bands)
  bool saturated = false;
};

class VisualServo {
 public:
  explicit VisualServo(const ServoParams& params);
  ~VisualServo();
  VisualServo(const VisualServo&) = delete;
  VisualServo& operator=(const VisualServo&) = delete;
  const ServoParams& params() const { return params_; }
  // New gains / targets / limits for the next compute() (dynamic_reconfigure); validates, throws
  // std::invalid_argument and keeps the old ones on bad values.
  void setParams(const ServoParams& params);

  // Box: top-left (x, y), width, height in pixels of an image_w x image_h image. camera_to_base: base_link <-
  // optical frame (default: from the parameters). Never throws for a bad box (ok = false, reason); throws
  // std::invalid_argument only for a bad camera model (built by the caller).
  ServoResult compute(double box_x, double box_y, double box_w, double box_h, int image_w, int image_h,
                      const CameraModel& camera, const Eigen::Isometry3d* camera_to_base = nullptr);

 private:
  // The box's features (clipped to the image): bearing, angular height and their desired values; false with
  // r->reason set when the box is unusable.
  bool boxFeatures(double box_x, double box_y, double box_w, double box_h, int image_w, int image_h,
                   const CameraModel& camera, ServoResult* r, Eigen::Vector3d* centre_ray) const;
  // ViSP's law for the features of r at the centre ray d; false with r->reason on failure.
  bool controlLaw(const Eigen::Vector3d& d, const Eigen::Isometry3d& camera_to_base, ServoResult* r);
  // Gains, sign rules, turn slow-down and limits on r's law output.
  void shapeCommand(ServoResult* r) const;
  ServoParams params_;
  std::unique_ptr<vpServo> task_;
  std::unique_ptr<vpGenericFeature> s_, sd_;
};

}  // namespace hf_visual_servo
