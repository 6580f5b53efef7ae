<?xml version="1.0"?>
<package format="2">
  <name>hf_following</name>
  <version>0.1.0</version>
  <description>Following decision layer: camera switching, visual-servo / local-goal arbitration, search when lost.</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>hf_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <exec_depend>hf_common</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <!-- follow_video (perception and tracking on a video file, no ROS); the simulator evaluation is hf_evaluation -->
  <exec_depend>hf_perception</exec_depend>
  <exec_depend>hf_tracking</exec_depend>
  <test_depend>rostest</test_depend>
  <exec_depend>sensor_msgs</exec_depend>
</package>
