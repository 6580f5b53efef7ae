// gtests for the servo law: camera models (equidistant inversion, pinhole), signs of (v, omega), limits,
// dead-bands, sign rules, bad input and parameters, and a closed kinematic loop that converges.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hf_visual_servo/camera_model.h"
#include "hf_visual_servo/params.h"
#include "hf_visual_servo/visual_servo.h"

using namespace hf_visual_servo;

namespace {
const int W = 640, H = 480;
const double F = 262.0;  // robot.yaml fisheye focal_px
CameraModel fisheye() { return CameraModel("equidistant", F, F, W / 2.0, H / 2.0, {0, 0, 0, 0}); }
CameraModel pinhole() {
  const double f = (W / 2.0) / std::tan(35.0 * M_PI / 180.0);  // 70 deg hfov
  return CameraModel("plumb_bob", f, f, W / 2.0, H / 2.0, {0, 0, 0, 0, 0});
}
// Box of a person (height 1.75 m, camera 0.9 m up) at distance `dist` and bearing `bearing` (rad, + right)
// as the equidistant fisheye sees it (box centre column at the bearing).
void personBox(double dist, double bearing, double cam_h, double* x, double* y, double* w, double* h) {
  const double top = std::atan2(1.75 - cam_h, dist), bot = std::atan2(cam_h, dist);
  const double v0 = H / 2.0 - F * top, v1 = H / 2.0 + F * bot;
  const double u = W / 2.0 + F * bearing;
  *h = v1 - v0;
  *w = 0.3 * *h;
  *x = u - 0.5 * *w;
  *y = v0;
}
}  // namespace

TEST(CameraModel, EquidistantRayAngleIsRadiusOverFocal) {
  const CameraModel cam = fisheye();
  const Eigen::Vector3d c = cam.pixelToRay(W / 2.0, H / 2.0);
  EXPECT_NEAR(c.z(), 1.0, 1e-12);
  // r = f * theta: 200 px right of the centre is theta = 200/262 rad, to the right (+x).
  const Eigen::Vector3d d = cam.pixelToRay(W / 2.0 + 200, H / 2.0);
  EXPECT_NEAR(std::acos(d.z()), 200.0 / F, 1e-9);
  EXPECT_GT(d.x(), 0.0);
  EXPECT_NEAR(d.norm(), 1.0, 1e-12);
  // Beyond 90 deg (the fisheye's corners): the ray points backwards, no blow-up.
  const Eigen::Vector3d b = cam.pixelToRay(W / 2.0 + 0.5 * M_PI * F + 20, H / 2.0);
  EXPECT_LT(b.z(), 0.0);
  EXPECT_TRUE(b.allFinite());
}

TEST(CameraModel, EquidistantDistortionInverted) {
  const std::vector<double> D = {-0.02, 0.005, -0.001, 0.0002};
  const CameraModel cam("equidistant", F, F, 320, 240, D);
  for (double theta : {0.1, 0.5, 1.0, 1.4}) {
    const double td = theta * (1 + D[0] * std::pow(theta, 2) + D[1] * std::pow(theta, 4) + D[2] * std::pow(theta, 6) +
                               D[3] * std::pow(theta, 8));
    const Eigen::Vector3d d = cam.pixelToRay(320 + F * td * std::cos(0.3), 240 + F * td * std::sin(0.3));
    EXPECT_NEAR(std::acos(d.z()), theta, 1e-9);
    EXPECT_NEAR(std::atan2(d.y(), d.x()), 0.3, 1e-9);
  }
}

TEST(CameraModel, PinholeWithAndWithoutDistortion) {
  const CameraModel cam = pinhole();
  const Eigen::Vector3d d = cam.pixelToRay(W, H / 2.0);  // right edge: 35 deg
  EXPECT_NEAR(std::atan2(d.x(), d.z()), 35.0 * M_PI / 180.0, 1e-9);
  const CameraModel dist("plumb_bob", 500, 500, 320, 240, {-0.2, 0.05, 0.001, -0.001, 0.0});
  // Forward-distort a known normalised point, then invert.
  const double x = 0.3, y = -0.2, r2 = x * x + y * y, radial = 1 - 0.2 * r2 + 0.05 * r2 * r2;
  const double xd = x * radial + 2 * 0.001 * x * y + -0.001 * (r2 + 2 * x * x);
  const double yd = y * radial + 0.001 * (r2 + 2 * y * y) + 2 * -0.001 * x * y;
  const Eigen::Vector3d e = dist.pixelToRay(320 + 500 * xd, 240 + 500 * yd);
  EXPECT_NEAR(e.x() / e.z(), x, 1e-6);
  EXPECT_NEAR(e.y() / e.z(), y, 1e-6);
}

TEST(CameraModel, RejectsBadIntrinsics) {
  EXPECT_THROW(CameraModel("equidistant", 0, F, 320, 240), std::invalid_argument);
  EXPECT_THROW(CameraModel("equidistant", std::nan(""), F, 320, 240), std::invalid_argument);
  EXPECT_THROW(CameraModel("kannala", F, F, 320, 240), std::invalid_argument);
  EXPECT_THROW(CameraModel("equidistant", F, F, 320, 240, {0.1, 0.2}), std::invalid_argument);
  EXPECT_THROW(CameraModel("plumb_bob", F, F, 320, 240, {0, 0, 0, 0, 0, 0.3, 0, 0}), std::invalid_argument);
}

TEST(ServoLaw, DesiredBoxGivesZeroCommand) {
  VisualServo servo{ServoParams{}};
  const double h = 0.70 * H, w = 0.3 * h;
  const ServoResult r = servo.compute(W / 2.0 - w / 2, H / 2.0 - h / 2, w, h, W, H, fisheye());
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_NEAR(r.v, 0.0, 1e-9);
  EXPECT_NEAR(r.omega, 0.0, 1e-9);
}

TEST(ServoLaw, DesiredFractionPutsPersonAbout1_2mAway) {
  // The 0.70 default corresponds to a 1.75 m person ~1.2 m from the fisheye (camera 0.9 m up).
  VisualServo servo{ServoParams{}};
  double best = 0, best_err = 1e9;
  for (double dist = 0.6; dist < 3.0; dist += 0.01) {
    double x, y, w, h;
    personBox(dist, 0.0, 0.9, &x, &y, &w, &h);
    const ServoResult r = servo.compute(x, y, w, h, W, H, fisheye());
    ASSERT_TRUE(r.ok);
    if (std::abs(r.error_height) < best_err) { best_err = std::abs(r.error_height); best = dist; }
  }
  EXPECT_NEAR(best, 1.2, 0.1);
}

TEST(ServoLaw, SignsFarNearLeftRight) {
  VisualServo servo{ServoParams{}};
  double x, y, w, h;
  personBox(3.0, 0.0, 0.9, &x, &y, &w, &h);  // far, centred: forward, no turn
  ServoResult r = servo.compute(x, y, w, h, W, H, fisheye());
  ASSERT_TRUE(r.ok);
  EXPECT_GT(r.v, 0.3);
  EXPECT_NEAR(r.omega, 0.0, 1e-6);
  personBox(0.7, 0.0, 0.9, &x, &y, &w, &h);  // too close: reverse, bounded
  r = servo.compute(x, y, w, h, W, H, fisheye());
  ASSERT_TRUE(r.ok);
  EXPECT_LT(r.v, 0.0);
  EXPECT_GE(r.v, -servo.params().max_reverse - 1e-12);
  personBox(1.2, 0.5, 0.9, &x, &y, &w, &h);  // to the right (image +u): turn right (omega < 0)
  r = servo.compute(x, y, w, h, W, H, fisheye());
  ASSERT_TRUE(r.ok);
  EXPECT_LT(r.omega, -0.2);
  personBox(1.2, -0.5, 0.9, &x, &y, &w, &h);  // to the left: turn left
  r = servo.compute(x, y, w, h, W, H, fisheye());
  ASSERT_TRUE(r.ok);
  EXPECT_GT(r.omega, 0.2);
}

TEST(ServoLaw, ForwardOnlyWhenTooSmallEvenFarOffCentre) {
  // Strong coupling case (far to the side): v must never be negative while the box is too small.
  VisualServo servo{ServoParams{}};
  for (double b = -1.1; b <= 1.1; b += 0.1) {  // box centre stays inside the 640 px image
    double x, y, w, h;
    personBox(4.0, b, 0.9, &x, &y, &w, &h);
    const ServoResult r = servo.compute(x, y, w, h, W, H, fisheye());
    ASSERT_TRUE(r.ok) << b;
    EXPECT_GE(r.v, 0.0) << b;
    EXPECT_LE(std::abs(r.omega), servo.params().max_omega + 1e-12);
    EXPECT_TRUE(b * r.omega <= 0.0) << "turn towards the target, bearing " << b;
  }
}

TEST(ServoLaw, LimitsAndSlowdown) {
  ServoParams p;
  p.gain_v = 10.0;
  p.gain_omega = 10.0;
  p.turn_slowdown_angle = 1.0;
  VisualServo servo(p);
  double x, y, w, h;
  personBox(8.0, 0.0, 0.9, &x, &y, &w, &h);
  ServoResult r = servo.compute(x, y, w, h, W, H, fisheye());
  EXPECT_DOUBLE_EQ(r.v, p.max_v);
  EXPECT_TRUE(r.saturated);
  personBox(8.0, 1.2, 0.9, &x, &y, &w, &h);  // beyond turn_slowdown_angle: turn in place
  r = servo.compute(x, y, w, h, W, H, fisheye());
  EXPECT_DOUBLE_EQ(r.v, 0.0);
  EXPECT_DOUBLE_EQ(r.omega, -p.max_omega);
}

TEST(ServoLaw, DeadBands) {
  VisualServo servo{ServoParams{}};
  const double h = 0.70 * H * 1.01, w = 0.3 * h;  // 1 % too big, 2 px off-centre: inside the dead-bands
  const ServoResult r = servo.compute(W / 2.0 - w / 2 + 2, H / 2.0 - h / 2, w, h, W, H, fisheye());
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.v, 0.0);
  EXPECT_EQ(r.omega, 0.0);
}

TEST(ServoLaw, PinholeUsesItsOwnDesiredFraction) {
  VisualServo servo{ServoParams{}};
  const double h = 0.85 * H, w = 0.3 * h;
  const ServoResult r = servo.compute(W / 2.0 - w / 2, H / 2.0 - h / 2, w, h, W, H, pinhole());
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.v, 0.0, 1e-9);
  const ServoResult far = servo.compute(W / 2.0 - 20, H / 2.0 - 60, 40, 120, W, H, pinhole());
  ASSERT_TRUE(far.ok);
  EXPECT_GT(far.v, 0.0);
}

TEST(ServoLaw, RejectsBadBoxes) {
  VisualServo servo{ServoParams{}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(servo.compute(nan, 10, 50, 100, W, H, fisheye()).ok);
  EXPECT_FALSE(servo.compute(10, 10, 0, 100, W, H, fisheye()).ok);     // empty
  EXPECT_FALSE(servo.compute(10, 10, 50, -5, W, H, fisheye()).ok);     // negative
  EXPECT_FALSE(servo.compute(700, 10, 50, 100, W, H, fisheye()).ok);   // outside
  EXPECT_FALSE(servo.compute(10, 10, 50, 2, W, H, fisheye()).ok);      // too small
  EXPECT_FALSE(servo.compute(10, 10, 50, 100, 0, H, fisheye()).ok);    // no image size
  const ServoResult r = servo.compute(nan, 10, 50, 100, W, H, fisheye());
  EXPECT_EQ(r.v, 0.0);
  EXPECT_EQ(r.omega, 0.0);
  EXPECT_FALSE(r.reason.empty());
  // A box sticking out of the image is clipped, not rejected.
  EXPECT_TRUE(servo.compute(-30, -20, 200, 600, W, H, fisheye()).ok);
}

TEST(ServoParams, StrictKeysAndValues) {
  const auto& d = hf_visual_servo::servoDeclarations();
  try {
    d.load({{"gain_omgea", 1.0}});
    FAIL() << "misspelled key accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(did you mean 'gain_omega'?)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(d.load({{"camera_xyz", hf_param_check::DoubleList{1.0, 2.0}}}), std::invalid_argument);
  EXPECT_THROW(d.load({{"camera_xyz", 1.0}}), std::invalid_argument);
  ServoParams p;
  p.max_v = -1;
  EXPECT_THROW(VisualServo{p}, std::invalid_argument);
  p = ServoParams{};
  p.desired_height_fraction = std::nan("");
  EXPECT_THROW(VisualServo{p}, std::invalid_argument);
  VisualServo servo{ServoParams{}};
  EXPECT_THROW(servo.setParams(p), std::invalid_argument);
  EXPECT_DOUBLE_EQ(servo.params().desired_height_fraction, ServoParams{}.desired_height_fraction);  // kept
  p = ServoParams{};
  p.gain_v = 3.0;
  servo.setParams(p);
  EXPECT_DOUBLE_EQ(servo.params().gain_v, 3.0);
}

TEST(ServoLaw, ClosedLoopConvergesOnStandingPerson) {
  // Unicycle robot, person standing at (3, 1.5) in the world; the fisheye box is rendered from the true
  // geometry each step (20 Hz). The servo must bring the person to ~1.2 m, centred, without oscillating.
  VisualServo servo{ServoParams{}};
  double rx = 0, ry = 0, yaw = 0;
  const double px = 3.0, py = 1.5, dt = 0.05;
  double max_abs_omega = 0;
  for (int i = 0; i < 400; ++i) {
    // Camera 0.2 m ahead of the base centre.
    const double cx = rx + 0.2 * std::cos(yaw), cy = ry + 0.2 * std::sin(yaw);
    const double dx = px - cx, dy = py - cy;
    const double dist = std::hypot(dx, dy);
    const double bearing_left = std::atan2(dy, dx) - yaw;   // + = left in the world
    const double b = -std::atan2(std::sin(bearing_left), std::cos(bearing_left));  // + = right in the image
    double x, y, w, h;
    personBox(dist, b, 0.9, &x, &y, &w, &h);
    const ServoResult r = servo.compute(x, y, w, h, W, H, fisheye());
    ASSERT_TRUE(r.ok) << r.reason;
    max_abs_omega = std::max(max_abs_omega, std::abs(r.omega));
    yaw += r.omega * dt;
    rx += r.v * std::cos(yaw) * dt;
    ry += r.v * std::sin(yaw) * dt;
  }
  const double cx = rx + 0.2 * std::cos(yaw), cy = ry + 0.2 * std::sin(yaw);
  EXPECT_NEAR(std::hypot(px - cx, py - cy), 1.2, 0.1);
  const double err = std::atan2(py - cy, px - cx) - yaw;
  EXPECT_NEAR(std::atan2(std::sin(err), std::cos(err)), 0.0, 0.05);
  EXPECT_LE(max_abs_omega, servo.params().max_omega + 1e-9);
}

TEST(ServoLaw, ClosedLoopFollowsWalkingPerson) {
  // Person walks at 1 m/s along a gentle curve; the servo (20 Hz, no delay) must keep up at a bounded
  // distance, facing the person, never exceeding its limits.
  VisualServo servo{ServoParams{}};
  double rx = 0, ry = 0, yaw = 0, px = 1.2, py = 0.0, pyaw = 0.0;
  const double dt = 0.05;
  double max_dist = 0, sum_dist = 0;
  int n = 0;
  for (int i = 0; i < 600; ++i) {
    pyaw += 0.15 * dt;  // curving left
    px += 1.0 * std::cos(pyaw) * dt;
    py += 1.0 * std::sin(pyaw) * dt;
    const double cx = rx + 0.2 * std::cos(yaw), cy = ry + 0.2 * std::sin(yaw);
    const double dist = std::hypot(px - cx, py - cy);
    const double bl = std::atan2(py - cy, px - cx) - yaw;
    const double b = -std::atan2(std::sin(bl), std::cos(bl));
    double x, y, w, h;
    personBox(dist, b, 0.9, &x, &y, &w, &h);
    const ServoResult r = servo.compute(x, y, w, h, W, H, fisheye());
    ASSERT_TRUE(r.ok) << r.reason << " at step " << i << " dist " << dist << " bearing " << b;
    EXPECT_LE(r.v, servo.params().max_v + 1e-12);
    EXPECT_LE(std::abs(r.omega), servo.params().max_omega + 1e-12);
    yaw += r.omega * dt;
    rx += r.v * std::cos(yaw) * dt;
    ry += r.v * std::sin(yaw) * dt;
    if (i > 200) {  // steady state
      max_dist = std::max(max_dist, dist);
      sum_dist += dist;
      ++n;
      EXPECT_LT(std::abs(b), 0.3) << "step " << i;
    }
  }
  EXPECT_LT(max_dist, 2.0);      // defaults: ~1.84 m at 1 m/s
  EXPECT_GT(sum_dist / n, 1.3);  // it lags behind a walking person (proportional law), but not by much
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
