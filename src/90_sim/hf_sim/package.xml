<?xml version="1.0"?>
<package format="2">
  <name>hf_sim</name>
  <version>0.1.0</version>
  <description>MuJoCo simulator of the robot, its sensors and the people, publishing the robot's real topics.</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>hf_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>rosgraph_msgs</depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>hf_common</exec_depend>
  <exec_depend>hf_perception</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-skimage</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <!-- pip-only (no rosdep key installs them into the venv): mujoco, mujoco-lidar, pinned in catkin_ws_config/requirements*-full.txt -->
  <test_depend>rostest</test_depend>
</package>
