// hf_obstacle_map's ROS adapters without a master: cloud checks, persons -> odom xy through a tf buffer
// filled by hand, the per-camera people frames, the output messages.
#include <gtest/gtest.h>

#include <cmath>

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <geometry_msgs/PoseStamped.h>
#include <ros/serialization.h>

#include "hf_obstacle_map/checked_message.h"
#include "hf_obstacle_map/people_frames.h"
#include "hf_obstacle_map/ros_adapters.h"

using hf_obstacle_map::PeopleFrames;

namespace {
sensor_msgs::PointCloud2 cloud(std::size_t n, const char* fields = "xyz") {
  sensor_msgs::PointCloud2 m;
  sensor_msgs::PointCloud2Modifier mod(m);
  mod.setPointCloud2FieldsByString(1, fields);
  mod.resize(n);
  return m;
}
geometry_msgs::TransformStamped tf(const std::string& parent, const std::string& child, double x, double yaw,
                                   double stamp) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = parent;
  t.header.stamp = ros::Time(stamp);
  t.child_frame_id = child;
  t.transform.translation.x = x;
  t.transform.rotation.z = std::sin(yaw / 2);
  t.transform.rotation.w = std::cos(yaw / 2);
  return t;
}
}  // namespace

TEST(CheckCloud, Reasons) {
  EXPECT_TRUE(hf_obstacle_map::checkCloud(cloud(3)).ok());
  EXPECT_EQ(hf_obstacle_map::checkCloud(cloud(0)).reason, "empty cloud");
  auto bad = cloud(3);
  bad.fields[2].datatype = sensor_msgs::PointField::FLOAT64;
  EXPECT_EQ(hf_obstacle_map::checkCloud(bad).reason, "bad fields");
  EXPECT_TRUE(hf_obstacle_map::checkCloud(bad, false).ok());  // z not needed
  auto torn = cloud(3);
  torn.data.pop_back();
  EXPECT_EQ(hf_obstacle_map::checkCloud(torn).reason, "malformed cloud");
}

TEST(PersonsToMap, TransformsFinitePeopleAtTheStamp) {
  tf2_ros::Buffer buffer;
  buffer.setTransform(tf("odom", "cam", 1.0, M_PI / 2, 10.0), "test");
  buffer.setTransform(tf("odom", "cam", 1.0, M_PI / 2, 11.0), "test");
  hf_msgs::PersonArray m;
  m.header.frame_id = "cam";
  m.header.stamp = ros::Time(10.5);
  hf_msgs::Person p;
  p.position.x = 2.0;
  m.persons.push_back(p);
  p.position.y = NAN;
  m.persons.push_back(p);  // skipped
  std::vector<Eigen::Vector2d> out;
  std::string error;
  ASSERT_TRUE(hf_obstacle_map::personsToMap(m, buffer, "odom", 0.0, 0.0, &out, &error)) << error;
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].x(), 1.0, 1e-9);
  EXPECT_NEAR(out[0].y(), 2.0, 1e-9);
  // beyond the buffer: only with a latest-transform slack
  m.header.stamp = ros::Time(11.2);
  EXPECT_FALSE(hf_obstacle_map::personsToMap(m, buffer, "odom", 0.0, 0.0, &out, &error));
  EXPECT_NE(error.find("cannot be transformed"), std::string::npos);
  EXPECT_TRUE(hf_obstacle_map::personsToMap(m, buffer, "odom", 0.0, 0.3, &out, &error)) << error;
  m.header.stamp = ros::Time();
  EXPECT_FALSE(hf_obstacle_map::personsToMap(m, buffer, "odom", 0.0, 0.0, &out, &error));
  EXPECT_EQ(error, "persons without stamp or frame_id");
}

TEST(PeopleFrames, FreshFramesOnly) {
  PeopleFrames f(2);
  EXPECT_EQ(f.collect(10.0, 1.0, 1.0).frames, 0u);  // nothing yet
  f.set(0, 9.8, {Eigen::Vector2d(1, 2)});
  f.set(1, 8.0, {Eigen::Vector2d(3, 4), Eigen::Vector2d(5, 6)});
  auto fresh = f.collect(10.0, 0.5, 0.5);
  EXPECT_EQ(fresh.frames, 1u);
  EXPECT_EQ(fresh.centres.size(), 1u);
  EXPECT_DOUBLE_EQ(fresh.oldest_stamp, 9.8);
  fresh = f.collect(10.0, 2.5, 0.0);
  EXPECT_EQ(fresh.centres.size(), 3u);
  EXPECT_DOUBLE_EQ(fresh.oldest_stamp, 8.0);
  EXPECT_EQ(f.collect(9.0, 0.1, 0.5).frames, 0u);  // 9.8 is 0.8 s ahead of 9.0
  f.set(0, 10.0, {});                                // a frame with nobody is news too
  EXPECT_EQ(f.collect(10.0, 0.5, 0.5).frames, 1u);
  EXPECT_TRUE(f.collect(10.0, 0.5, 0.5).centres.empty());
  EXPECT_THROW(f.set(2, 1.0, {}), std::out_of_range);
}

TEST(OutputMessages, FloorCellsAndMarkers) {
  const auto m = hf_obstacle_map::floorCellsMsg({Eigen::Vector2f(1, 2), Eigen::Vector2f(3, 4)}, "odom", ros::Time(5));
  EXPECT_EQ(m.width, 2u);
  EXPECT_TRUE(hf_obstacle_map::checkCloud(m).ok());
  sensor_msgs::PointCloud2ConstIterator<float> y(m, "y");
  ++y;
  EXPECT_FLOAT_EQ(*y, 4.f);
  const auto arr = hf_obstacle_map::voxelMarkers({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0, 0, 2)}, 0.1, 0.0,
                                                 2.0, "v", "odom", ros::Time(5));
  ASSERT_EQ(arr.markers.size(), 1u);
  EXPECT_FLOAT_EQ(arr.markers[0].colors[1].r, 1.f);
  EXPECT_FLOAT_EQ(arr.markers[0].colors[0].b, 1.f);
}

namespace {
// What roscpp does with a received frame for a subscriber of M: deserialize it from the bytes.
template <class M>
hf_obstacle_map::Checked<M> receive(std::vector<uint8_t> bytes) {
  hf_obstacle_map::Checked<M> out;
  ros::serialization::IStream s(bytes.data(), static_cast<uint32_t>(bytes.size()));
  ros::serialization::deserialize(s, out);
  return out;
}
template <class M>
std::vector<uint8_t> bytesOf(const M& m) {
  std::vector<uint8_t> b(ros::serialization::serializationLength(m));
  ros::serialization::OStream s(b.data(), static_cast<uint32_t>(b.size()));
  ros::serialization::serialize(s, m);
  return b;
}
}  // namespace

TEST(Checked, HasTheTypeOfItsMessage) {
  using C = hf_obstacle_map::Checked<sensor_msgs::PointCloud2>;
  EXPECT_STREQ(ros::message_traits::md5sum<C>(), ros::message_traits::md5sum<sensor_msgs::PointCloud2>());
  EXPECT_STREQ(ros::message_traits::datatype<C>(), "sensor_msgs/PointCloud2");
  EXPECT_STREQ(ros::message_traits::definition<C>(), ros::message_traits::definition<sensor_msgs::PointCloud2>());
}

TEST(Checked, AValidFrameIsItsMessage) {
  auto m = cloud(5);
  m.header.frame_id = "livox_frame";
  const auto got = receive<sensor_msgs::PointCloud2>(bytesOf(m));
  EXPECT_EQ(got.error, "");
  EXPECT_EQ(got.msg.width, 5u);
  EXPECT_EQ(got.msg.header.frame_id, "livox_frame");
  EXPECT_EQ(got.msg.data, m.data);
}

TEST(Checked, TruncatedFrameIsReported) {
  geometry_msgs::PoseStamped o;
  o.header.frame_id = "odom";
  auto b = bytesOf(o);
  b.resize(b.size() / 2);
  const auto got = receive<geometry_msgs::PoseStamped>(b);
  EXPECT_NE(got.error.find("is not a geometry_msgs/PoseStamped (it reads past its end)"), std::string::npos) << got.error;
  EXPECT_EQ(got.bytes, b.size());
  EXPECT_EQ(got.msg.header.frame_id, "");  // nothing half-read is left in msg
}

TEST(Checked, BytesLeftOverAreReported) {
  geometry_msgs::PoseStamped o;
  auto b = bytesOf(o);
  b.insert(b.end(), 7, 0);
  const auto got = receive<geometry_msgs::PoseStamped>(b);
  EXPECT_NE(got.error.find("7 bytes left over"), std::string::npos) << got.error;
}

TEST(Checked, RandomBytesNeverThrow) {
  std::srand(3);
  int bad = 0;
  for (int k = 0; k < 200; ++k) {
    std::vector<uint8_t> b(std::rand() % 2048);
    for (auto& x : b) x = static_cast<uint8_t>(std::rand());
    hf_obstacle_map::Checked<sensor_msgs::PointCloud2> got;
    EXPECT_NO_THROW(got = receive<sensor_msgs::PointCloud2>(b));
    bad += !got.error.empty();
  }
  EXPECT_GT(bad, 190);  // a random frame is almost never a cloud
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::Time::init();
  return RUN_ALL_TESTS();
}
