#include "hf_visual_servo/visual_servo.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/visual_features/vpGenericFeature.h>
#include <visp3/vs/vpServo.h>

namespace hf_visual_servo {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("hf_visual_servo: " + what);
}
bool finitePos(double x) { return std::isfinite(x) && x > 0; }
bool finiteNonNeg(double x) { return std::isfinite(x) && x >= 0; }

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

void ServoParams::validate() const {
  require(finitePos(gain_v) && finitePos(gain_omega), "gain_v and gain_omega must be finite and > 0");
  require(std::isfinite(desired_height_fraction) && desired_height_fraction > 0 && desired_height_fraction <= 1.5,
          "desired_height_fraction must be in (0, 1.5]");
  require(std::isfinite(desired_height_fraction_pinhole) && desired_height_fraction_pinhole > 0 &&
              desired_height_fraction_pinhole <= 1.5,
          "desired_height_fraction_pinhole must be in (0, 1.5]");
  require(std::isfinite(desired_bearing) && std::abs(desired_bearing) < 1.5, "|desired_bearing| must be < 1.5 rad");
  require(finitePos(person_height), "person_height must be finite and > 0");
  require(finitePos(max_v) && finiteNonNeg(max_reverse) && finitePos(max_omega),
          "max_v, max_omega must be > 0 and max_reverse >= 0 (finite)");
  require(finiteNonNeg(deadband_bearing) && finiteNonNeg(deadband_height), "dead-bands must be >= 0");
  require(finiteNonNeg(turn_slowdown_angle), "turn_slowdown_angle must be >= 0 (0 = off)");
  require(finiteNonNeg(min_box_height_px), "min_box_height_px must be >= 0");
  for (double x : camera_xyz) require(std::isfinite(x), "camera_xyz must be finite");
  for (double x : camera_rpy) require(std::isfinite(x), "camera_rpy must be finite");
}

Eigen::Isometry3d ServoParams::defaultCameraToBase() const {
  Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
  body.translation() = Eigen::Vector3d(camera_xyz[0], camera_xyz[1], camera_xyz[2]);
  body.linear() = (Eigen::AngleAxisd(camera_rpy[2], Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(camera_rpy[1], Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(camera_rpy[0], Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  // REP-103 optical frame: z forward (body x), x right (body -y), y down (body -z).
  Eigen::Matrix3d body_R_optical;
  body_R_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d optical = Eigen::Isometry3d::Identity();
  optical.linear() = body_R_optical;
  return body * optical;
}

VisualServo::VisualServo(const ServoParams& params) : params_(params) {
  params_.validate();
  task_ = std::make_unique<vpServo>();
  s_ = std::make_unique<vpGenericFeature>(2);
  sd_ = std::make_unique<vpGenericFeature>(2);
  task_->setServo(vpServo::EYEINHAND_L_cVe_eJe);
  task_->setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
  task_->setLambda(1.0);  // the per-axis gains are applied to the law's output
  task_->addFeature(*s_, *sd_);
  vpMatrix eJe(6, 2, 0.0);  // base (unicycle) Jacobian: v -> base vx, omega -> base wz
  eJe[0][0] = 1.0;
  eJe[5][1] = 1.0;
  task_->set_eJe(eJe);
}

VisualServo::~VisualServo() {
  if (task_) task_->kill();
}

void VisualServo::setParams(const ServoParams& params) {
  params.validate();
  params_ = params;
}

ServoResult VisualServo::compute(double box_x, double box_y, double box_w, double box_h, int image_w, int image_h,
                                 const CameraModel& camera, const Eigen::Isometry3d* camera_to_base) {
  ServoResult r;
  Eigen::Vector3d d;
  const bool ok = boxFeatures(box_x, box_y, box_w, box_h, image_w, image_h, camera, &r, &d) &&
                  controlLaw(d, camera_to_base ? *camera_to_base : params_.defaultCameraToBase(), &r);
  if (!ok) {
    r.ok = false;
    r.v = r.omega = 0.0;
    return r;
  }
  shapeCommand(&r);
  r.ok = true;
  return r;
}

bool VisualServo::boxFeatures(double box_x, double box_y, double box_w, double box_h, int image_w, int image_h,
                              const CameraModel& camera, ServoResult* r, Eigen::Vector3d* centre_ray) const {
  auto reject = [r](const std::string& why) {
    r->reason = why;
    return false;
  };
  if (!(std::isfinite(box_x) && std::isfinite(box_y) && std::isfinite(box_w) && std::isfinite(box_h)))
    return reject("box has NaN/inf");
  if (image_w <= 0 || image_h <= 0) return reject("image size must be > 0");
  if (!(box_w > 0 && box_h > 0)) return reject("empty box (width or height <= 0)");
  // Clip to the image (the tracker may report boxes that stick out).
  const double x0 = std::max(0.0, box_x), x1 = std::min<double>(image_w, box_x + box_w);
  const double y0 = std::max(0.0, box_y), y1 = std::min<double>(image_h, box_y + box_h);
  if (x1 <= x0 || y1 <= y0) return reject("box outside the image");
  if (y1 - y0 < params_.min_box_height_px) return reject("box smaller than min_box_height_px");

  const double uc = 0.5 * (x0 + x1);
  const Eigen::Vector3d d = camera.pixelToRay(uc, 0.5 * (y0 + y1));
  const Eigen::Vector3d d_top = camera.pixelToRay(uc, y0), d_bot = camera.pixelToRay(uc, y1);
  const double frac = camera.type() == CameraModel::Type::Equidistant ? params_.desired_height_fraction
                                                                      : params_.desired_height_fraction_pinhole;
  const double half = 0.5 * frac * image_h;
  r->alpha = angleBetween(d_top, d_bot);
  r->alpha_desired = angleBetween(camera.pixelToRay(camera.cx(), camera.cy() - half),
                                  camera.pixelToRay(camera.cx(), camera.cy() + half));
  if (!(r->alpha > 1e-6) || !(r->alpha_desired > 1e-6)) return reject("degenerate angular box height");
  if (d.x() * d.x() + d.z() * d.z() < 1e-6) return reject("box centre straight above/below the camera");
  r->bearing = std::atan2(d.x(), d.z());
  r->bearing_desired = params_.desired_bearing;
  const double a = std::min(r->alpha, 3.0);  // < pi: person_height / (2 tan(a/2)) stays > 0
  r->range_estimate = std::min(20.0, std::max(0.2, params_.person_height / (2.0 * std::tan(0.5 * a))));
  // Errors with dead-bands (a feature inside its band is treated as at its desired value).
  double e1 = r->bearing - r->bearing_desired;
  double e2 = std::log(r->alpha / r->alpha_desired);
  if (std::abs(e1) < params_.deadband_bearing) e1 = 0.0;
  if (std::abs(e2) < params_.deadband_height) e2 = 0.0;
  r->error_bearing = e1;
  r->error_height = e2;
  *centre_ray = d;
  return true;
}

bool VisualServo::controlLaw(const Eigen::Vector3d& d, const Eigen::Isometry3d& camera_to_base, ServoResult* r) {
  const double rho = r->range_estimate, h2 = d.x() * d.x() + d.z() * d.z();
  const double log_alpha_d = std::log(r->alpha_desired);
  vpColVector s(2), sd(2);
  s[0] = r->bearing_desired + r->error_bearing;
  s[1] = log_alpha_d + r->error_height;
  sd[0] = r->bearing_desired;
  sd[1] = log_alpha_d;
  vpMatrix L(2, 6, 0.0);
  L[0][0] = -d.z() / (rho * h2);
  L[0][2] = d.x() / (rho * h2);
  L[0][3] = d.x() * d.y() / h2;
  L[0][4] = -1.0;
  L[0][5] = d.y() * d.z() / h2;
  L[1][0] = d.x() / rho;
  L[1][1] = d.y() / rho;
  L[1][2] = d.z() / rho;
  s_->set_s(s);
  s_->setInteractionMatrix(L);
  sd_->set_s(sd);
  sd_->setInteractionMatrix(L);

  const Eigen::Isometry3d cTb = camera_to_base.inverse();
  vpHomogeneousMatrix cMe;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) cMe[i][j] = cTb.matrix()(i, j);
  task_->set_cVe(vpVelocityTwistMatrix(cMe));

  vpColVector q;
  try {
    q = task_->computeControlLaw();
  } catch (const std::exception& e) {
    r->reason = std::string("ViSP control law failed: ") + e.what();
    return false;
  }
  if (q.size() != 2 || !std::isfinite(q[0]) || !std::isfinite(q[1])) {
    r->reason = "ViSP control law not finite";
    return false;
  }
  r->v_law = q[0];
  r->omega_law = q[1];
  return true;
}

void VisualServo::shapeCommand(ServoResult* r) const {
  double v = params_.gain_v * r->v_law;
  const double w = params_.gain_omega * r->omega_law;
  // Sign rules: the coupling between the two features must never drive backwards when the person is too far,
  // or forwards when too close.
  const double e2 = r->error_height;
  if (e2 < 0) v = std::max(v, 0.0);
  else if (e2 > 0) v = std::min(v, 0.0);
  else v = 0.0;
  if (v > 0 && params_.turn_slowdown_angle > 0)
    v *= std::max(0.0, 1.0 - std::abs(r->error_bearing) / params_.turn_slowdown_angle);
  const double vc = std::min(params_.max_v, std::max(-params_.max_reverse, v));
  const double wc = std::min(params_.max_omega, std::max(-params_.max_omega, w));
  r->saturated = vc != v || wc != w;
  r->v = vc;
  r->omega = wc;
}

}  // namespace hf_visual_servo
