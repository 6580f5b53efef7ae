<?xml version="1.0"?>
<package format="2">
  <name>hf_common</name>
  <version>0.1.0</version>
  <description>ROS-free Python helpers shared by the stack: strict parameter validation, geometry.</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>genpy</exec_depend>
  <exec_depend>hf_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>dynamic_reconfigure</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
</package>
