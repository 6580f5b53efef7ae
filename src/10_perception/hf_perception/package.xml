<?xml version="1.0"?>
<package format="2">
  <name>hf_perception</name>
  <version>0.1.0</version>
  <description>Person detection, pose, pose-induced face/torso boxes, face and torso embeddings (ROS-free core + one node per camera).</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>sensor_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>hf_msgs</depend>
  <depend>hf_common</depend>
  <depend>std_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>tf2_ros</exec_depend>
  <test_depend>rostest</test_depend>
</package>
