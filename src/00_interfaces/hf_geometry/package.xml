<?xml version="1.0"?>
<package format="2">
  <name>hf_geometry</name>
  <version>0.1.0</version>
  <description>Header-only C++ geometry of the hf stack (ROS-free, no dependencies): angle wrapping, yaw of a
    quaternion, IoU of image boxes and the equidistant fisheye camera model (pixel to ray and back).</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>rosunit</test_depend>
</package>
