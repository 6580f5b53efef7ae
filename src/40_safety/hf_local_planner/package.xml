<?xml version="1.0"?>
<package format="2">
  <name>hf_local_planner</name>
  <version>0.1.0</version>
  <description>Dynamic-window local planner with SAFER-style braking constraints and an independent emergency stop.</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>hf_param_check</depend>
  <depend>hf_geometry</depend>
  <depend>hf_obstacle_map</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>pcl_conversions</depend>
  <depend>eigen</depend>
  <build_depend>pybind11-dev</build_depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>hf_msgs</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>hf_common</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>python3-numpy</test_depend>
</package>
