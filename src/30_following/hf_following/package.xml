<?xml version="1.0"?>
<package format="2">
  <name>hf_following</name>
  <version>0.1.0</version>
  <description>Following decision layer: camera switching, visual-servo / local-goal arbitration, search when lost.</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>hf_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <test_depend>rostest</test_depend>
</package>
