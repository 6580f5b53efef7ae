// RateMonitor: the measured rate over its window, the problem line only below min_fraction of the expected
// rate, nothing before a full window, a fresh start after a jump back of the clock.
#include <gtest/gtest.h>

#include <cmath>

#include "hf_obstacle_map/rate_monitor.h"

using hf_obstacle_map::RateMonitor;

namespace {
// messages at `hz` from t0 for `seconds`; returns the time after the last one
double feed(RateMonitor* m, double t0, double hz, double seconds) {
  const int n = static_cast<int>(std::lround(seconds * hz));
  for (int i = 0; i < n; ++i) m->tick(t0 + i / hz);
  return t0 + n / hz;
}
}  // namespace

TEST(RateMonitor, NothingBeforeAFullWindow) {
  RateMonitor m(10.0, 2.0, 0.75);
  EXPECT_TRUE(std::isnan(m.rate(100.0)));  // no message yet
  const double t = feed(&m, 100.0, 2.0, 1.0);
  EXPECT_TRUE(std::isnan(m.rate(t)));  // 1 s of a 2 s window
  EXPECT_EQ(m.problem("lidar/points", t), "");
}

TEST(RateMonitor, FullRateIsFineHalfRateIsReported) {
  RateMonitor m(10.0, 2.0, 0.75);
  double t = feed(&m, 100.0, 10.0, 3.0);
  EXPECT_NEAR(m.rate(t), 10.0, 0.51);
  EXPECT_EQ(m.problem("lidar/points", t), "");
  t = feed(&m, t, 5.0, 2.0);  // every other cloud, a whole window long
  EXPECT_NEAR(m.rate(t), 5.0, 0.51);
  const std::string why = m.problem("/lidar/points", t);
  EXPECT_EQ(why.rfind("/lidar/points at 4.5 Hz", 0), 0u) << why;  // 9 clouds in the last 2 s
  EXPECT_NE(why.find("expected 10.0 Hz"), std::string::npos) << why;
  t = feed(&m, t, 10.0, 2.0);  // back to full rate: the report ends with the window
  EXPECT_EQ(m.problem("/lidar/points", t), "");
}

TEST(RateMonitor, ASilentInputReadsZero) {
  RateMonitor m(50.0, 2.0, 0.75);
  const double t = feed(&m, 0.0, 50.0, 3.0);
  EXPECT_DOUBLE_EQ(m.rate(t + 2.5), 0.0);
  EXPECT_NE(m.problem("odom", t + 2.5).find("odom at 0.0 Hz"), std::string::npos);
}

TEST(RateMonitor, SlightlyBelowTheExpectedRateIsNoProblem) {
  RateMonitor m(10.0, 2.0, 0.75);
  const double t = feed(&m, 0.0, 8.0, 4.0);  // 80 % of the rate: above 75 %
  EXPECT_EQ(m.problem("lidar/points", t), "");
}

TEST(RateMonitor, ClockJumpingBackStartsAgain) {
  RateMonitor m(10.0, 2.0, 0.75);
  feed(&m, 100.0, 10.0, 3.0);
  EXPECT_TRUE(std::isnan(m.rate(95.0)));  // 5 s back: a new observation, not judged yet
  EXPECT_EQ(m.problem("lidar/points", 95.0), "");
  const double t = feed(&m, 95.0, 10.0, 2.5);
  EXPECT_NEAR(m.rate(t), 10.0, 0.51);
}

TEST(RateMonitor, ZeroExpectedIsNotChecked) {
  RateMonitor m(0.0);
  const double t = feed(&m, 0.0, 1.0, 5.0);
  EXPECT_NEAR(m.rate(t), 1.0, 0.51);
  EXPECT_EQ(m.problem("odom", t), "");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
