<?xml version="1.0"?>
<package format="2">
  <name>hf_tracking</name>
  <version>0.1.0</version>
  <description>SORT-style multi-person tracker, 360-degree registration, feature bank and re-identification.</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>actionlib</depend>
  <depend>hf_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>hf_common</depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <!-- pip-only (no rosdep key installs them into the venv): filterpy (and motmetrics for the tests), pinned in catkin_ws_config/requirements*.txt -->
  <test_depend>rostest</test_depend>
</package>
