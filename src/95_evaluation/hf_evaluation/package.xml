<?xml version="1.0"?>
<package format="2">
  <name>hf_evaluation</name>
  <version>0.1.0</version>
  <description>The paper's evaluation in simulation: the real cores in lockstep with hf_sim (evaluate.sh, trials on a process pool or a Ray cluster), its metrics and tables, and the ROS demo's run monitor (demo_run).</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <!-- Not robot-side: the robot set-up (setup.sh, robot mode) skiplists it with hf_sim. -->
  <exec_depend>hf_sim</exec_depend>
  <exec_depend>hf_common</exec_depend>
  <exec_depend>hf_msgs</exec_depend>
  <exec_depend>hf_perception</exec_depend>
  <exec_depend>hf_tracking</exec_depend>
  <exec_depend>hf_following</exec_depend>
  <exec_depend>hf_visual_servo</exec_depend>
  <exec_depend>hf_local_planner</exec_depend>
  <!-- It reads robot.yaml and the cores' configuration from hf_bringup/config (found through rospkg), as hf_sim
       does; not declared, since hf_bringup exec_depends on this package (demo.launch) and catkin builds no cycle. -->
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <!-- pip-only, pinned in catkin_ws_config/requirements*.txt: tqdm, ray -->
</package>
