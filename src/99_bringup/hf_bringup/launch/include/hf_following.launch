<!-- following_node: decision layer (camera switch, servo / local goal, search). Relative topics. -->
<launch>
  <arg name="action_mode" default="both"/>
  <arg name="config" default="$(find hf_bringup)/config/hf_following.yaml"/>
  <arg name="target_topic" default="tracking/target"/>
  <arg name="servo_topic" default="visual_servo/cmd_request"/>
  <arg name="cmd_vel_topic" default="cmd_vel" doc="the local planner's output (servo_blocked_* feedback)"/>
  <arg name="viz" default="true" doc="rviz markers (state text, target, robot path): following_viz"/>
  <node pkg="hf_following" type="following_node" name="following_node" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="action_mode" value="$(arg action_mode)"/>
    <remap from="tracking/target" to="$(arg target_topic)"/>
    <remap from="visual_servo/cmd_request" to="$(arg servo_topic)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
  </node>
  <node if="$(arg viz)" pkg="hf_following" type="following_viz" name="following_viz" output="log">
    <remap from="tracking/target" to="$(arg target_topic)"/>
  </node>
</launch>
