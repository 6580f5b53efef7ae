<!-- local_planner_node (hf_local_planner): following/cmd_request | following/local_goal + obstacles/points
     (+ the raw lidar scan, lidar_topic, beside the map: lidar_obstacles) + odom
     (+ perception/{fisheye,rgbd}/persons for the navigation function, nav_people_radius > 0)
     -> cmd_vel (the only publisher), local_planner/status, local_planner/interventions,
     local_planner/trajectories (when subscribed), diagnostics. Relative topics.
     mode: safer | passthrough (ablation "w/o path planning"); emergency_stop:=false only for ablations. -->
<launch>
  <arg name="config" default="$(find hf_bringup)/config/hf_local_planner.yaml"/>
  <arg name="robot_config" default="$(find hf_bringup)/config/robot.yaml"/>
  <arg name="mode" default="safer"/>
  <arg name="emergency_stop" default="true"/>
  <arg name="cmd_vel_topic" default="cmd_vel"/>
  <arg name="odom_topic" default="odom"/>
  <arg name="obstacles_topic" default="obstacles/points"/>
  <arg name="lidar_topic" default="lidar/points"/>
  <arg name="cmd_request_topic" default="following/cmd_request"/>
  <arg name="local_goal_topic" default="following/local_goal"/>
  <arg name="fisheye_persons_topic" default="perception/fisheye/persons"/>
  <arg name="rgbd_persons_topic" default="perception/rgbd/persons"/>
  <node pkg="hf_local_planner" type="local_planner_node" name="local_planner" output="screen" required="true">
    <rosparam command="load" file="$(arg robot_config)"/>
    <rosparam command="load" file="$(arg config)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="emergency_stop" value="$(arg emergency_stop)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
    <remap from="odom" to="$(arg odom_topic)"/>
    <remap from="obstacles/points" to="$(arg obstacles_topic)"/>
    <remap from="lidar/points" to="$(arg lidar_topic)"/>
    <remap from="following/cmd_request" to="$(arg cmd_request_topic)"/>
    <remap from="following/local_goal" to="$(arg local_goal_topic)"/>
    <remap from="perception/fisheye/persons" to="$(arg fisheye_persons_topic)"/>
    <remap from="perception/rgbd/persons" to="$(arg rgbd_persons_topic)"/>
  </node>
</launch>
