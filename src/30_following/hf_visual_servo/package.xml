<?xml version="1.0"?>
<package format="2">
  <name>hf_visual_servo</name>
  <version>0.1.0</version>
  <description>Image-based visual servo (ViSP vpServo) on the fisheye camera's target box, producing (v, omega) requests.</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>hf_msgs</depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
</package>
