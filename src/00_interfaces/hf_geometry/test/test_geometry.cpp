#include <gtest/gtest.h>

#include <cmath>

#include "hf_geometry/angles.h"
#include "hf_geometry/box.h"
#include "hf_geometry/equidistant_camera.h"

using hf_geometry::Box;
using hf_geometry::EquidistantCamera;

TEST(Angles, WrapIntoMinusPiPi) {
  EXPECT_NEAR(hf_geometry::wrapAngle(0.5), 0.5, 1e-12);
  EXPECT_NEAR(hf_geometry::wrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(hf_geometry::wrapAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(hf_geometry::wrapAngle(M_PI), -M_PI, 1e-12);  // [-pi, pi)
  EXPECT_NEAR(hf_geometry::wrapAngle(20 * M_PI + 0.1), 0.1, 1e-9);
  EXPECT_TRUE(std::isnan(hf_geometry::wrapAngle(NAN)));
  EXPECT_NEAR(hf_geometry::angleDiff(0.1, 2 * M_PI - 0.1), 0.2, 1e-12);
}

TEST(Angles, YawFromQuaternion) {
  for (double yaw : {0.0, 0.3, -1.2, 3.0, -3.0}) {
    const double s = std::sin(yaw / 2), c = std::cos(yaw / 2);
    EXPECT_NEAR(hf_geometry::yawFromQuaternion(0, 0, s, c), yaw, 1e-12);
    EXPECT_NEAR(hf_geometry::yawFromQuaternion(0, 0, 4 * s, 4 * c), yaw, 1e-12);  // not normalised
  }
  // roll of 0.2 about x, then yaw 0.7 about z: q = q_yaw * q_roll
  const double cy = std::cos(0.35), sy = std::sin(0.35), cr = std::cos(0.1), sr = std::sin(0.1);
  EXPECT_NEAR(hf_geometry::yawFromQuaternion(cy * sr, sy * sr, sy * cr, cy * cr), 0.7, 1e-12);
  EXPECT_TRUE(std::isnan(hf_geometry::yawFromQuaternion(0, 0, 0, 0)));
  EXPECT_TRUE(std::isnan(hf_geometry::yawFromQuaternion(NAN, 0, 0, 1)));
}

TEST(Box, Iou) {
  const Box a{0, 0, 10, 10}, b{5, 0, 10, 10}, c{20, 20, 5, 5};
  EXPECT_NEAR(hf_geometry::iou(a, a), 1.0, 1e-12);
  EXPECT_NEAR(hf_geometry::iou(a, b), 50.0 / 150.0, 1e-12);
  EXPECT_NEAR(hf_geometry::iou(b, a), hf_geometry::iou(a, b), 1e-12);
  EXPECT_EQ(hf_geometry::iou(a, c), 0.0);
  EXPECT_EQ(hf_geometry::iou(a, Box{0, 0, 0, 10}), 0.0);
}

TEST(EquidistantCamera, PixelToRayAngles) {
  const EquidistantCamera cam(300, 300, 640, 480);
  const auto ray = cam.pixelToRay(640, 480);
  EXPECT_NEAR(ray[2], 1.0, 1e-12);
  // r = f * theta: 300 px right of the centre is 1 rad off the axis
  const auto r1 = cam.pixelToRay(940, 480);
  EXPECT_NEAR(std::atan2(r1[0], r1[2]), 1.0, 1e-12);
  EXPECT_NEAR(r1[1], 0.0, 1e-12);
  // beyond 90 deg the ray points backwards
  const auto r2 = cam.pixelToRay(640, 480 + 300 * 2.0);
  EXPECT_LT(r2[2], 0.0);
  EXPECT_NEAR(std::hypot(std::hypot(r2[0], r2[1]), r2[2]), 1.0, 1e-12);
}

TEST(EquidistantCamera, RoundTripWithDistortion) {
  const EquidistantCamera cam(285.0, 287.0, 639.5, 479.5, {{0.02, -0.01, 0.003, -0.0005}});
  for (double u : {300.0, 639.5, 900.0, 1050.0})  // up to 1.5 rad off the axis (a 170 deg lens)
    for (double v : {200.0, 479.5, 700.0}) {
      const auto r = cam.pixelToRay(u, v);
      double pu = 0, pv = 0;
      ASSERT_TRUE(cam.rayToPixel(r[0], r[1], r[2], &pu, &pv));
      EXPECT_NEAR(pu, u, 1e-6) << u << "," << v;
      EXPECT_NEAR(pv, v, 1e-6) << u << "," << v;
    }
  const double theta = 0.8;
  EXPECT_NEAR(cam.undistort(cam.distort(theta)), theta, 1e-10);
  double u, v;
  EXPECT_FALSE(cam.rayToPixel(0, 0, 0, &u, &v));
  EXPECT_FALSE(cam.rayToPixel(NAN, 0, 1, &u, &v));
}

TEST(EquidistantCamera, RejectsBadCalibration) {
  EXPECT_THROW(EquidistantCamera(0, 300, 1, 1), std::invalid_argument);
  EXPECT_THROW(EquidistantCamera(300, 300, NAN, 1), std::invalid_argument);
  EXPECT_THROW(EquidistantCamera(300, 300, 1, 1, {{NAN, 0, 0, 0}}), std::invalid_argument);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
