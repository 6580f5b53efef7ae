<!-- hf_sim node: the simulator (robot, sensors, people, ground truth); owns /clock. Relative topics. -->
<launch>
  <arg name="config" default="$(find hf_bringup)/config/hf_sim.yaml"/>
  <arg name="world" default="office_a" doc="world name (hf_sim/worlds/NAME.yaml) or path"/>
  <arg name="seed" default="0"/>
  <arg name="mode" default="sensor" doc="sensor | rendered"/>
  <arg name="condition" default="markers" doc="markers | courses"/>
  <arg name="course" default=""/>
  <arg name="lockstep" default="true" doc="wait for the stack's cmd_vel (and perception in rendered mode) every step"/>
  <arg name="real_time_factor" default="1.0" doc="free-run pace when lockstep is false (0 = as fast as possible)"/>
  <arg name="exit_when_done" default="false"/>
  <arg name="cmd_vel_topic" default="cmd_vel"/>
  <arg name="odom_topic" default="odom"/>
  <arg name="lidar_topic" default="lidar/points"/>
  <node pkg="hf_sim" type="sim_node" name="hf_sim" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="world" value="$(arg world)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="condition" value="$(arg condition)"/>
    <param name="course" value="$(arg course)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="exit_when_done" value="$(arg exit_when_done)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
    <remap from="odom" to="$(arg odom_topic)"/>
    <remap from="lidar/points" to="$(arg lidar_topic)"/>
  </node>
</launch>
