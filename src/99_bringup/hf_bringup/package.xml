<?xml version="1.0"?>
<package format="2">
  <name>hf_bringup</name>
  <version>0.1.0</version>
  <description>Launch files, parameters and rviz configuration of the human-following stack.</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>hf_msgs</exec_depend>
  <exec_depend>hf_perception</exec_depend>
  <exec_depend>hf_tracking</exec_depend>
  <exec_depend>hf_following</exec_depend>
  <exec_depend>hf_visual_servo</exec_depend>
  <exec_depend>hf_obstacle_map</exec_depend>
  <exec_depend>hf_local_planner</exec_depend>
  <!-- sim.launch and demo.launch only; the robot set-up (setup.sh, robot mode) skiplists hf_sim and hf_evaluation
       (follow.launch and replay.launch do not use them) -->
  <exec_depend>hf_sim</exec_depend>
  <exec_depend>hf_evaluation</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>rospy</test_depend>
  <test_depend>hf_common</test_depend>
  <test_depend>geometry_msgs</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>sensor_msgs</test_depend>
  <test_depend>tf2_msgs</test_depend>
  <test_depend>tf2_ros</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-rospkg</test_depend>
  <test_depend>rostest</test_depend>
</package>
