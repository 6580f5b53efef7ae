<!-- servo_node (hf_visual_servo): tracking/target + camera_info -> visual_servo/cmd_request. Relative topics. -->
<launch>
  <arg name="config" default="$(find hf_bringup)/config/hf_visual_servo.yaml"/>
  <arg name="target_topic" default="tracking/target"/>
  <arg name="fisheye_info_topic" default="fisheye/camera_info"/>
  <arg name="rgbd_info_topic" default="rgbd/rgb/camera_info"/>
  <arg name="cmd_topic" default="visual_servo/cmd_request"/>
  <node pkg="hf_visual_servo" type="servo_node" name="visual_servo" output="screen" required="false">
    <rosparam command="load" file="$(arg config)"/>
    <remap from="tracking/target" to="$(arg target_topic)"/>
    <remap from="fisheye/camera_info" to="$(arg fisheye_info_topic)"/>
    <remap from="rgbd/rgb/camera_info" to="$(arg rgbd_info_topic)"/>
    <remap from="visual_servo/cmd_request" to="$(arg cmd_topic)"/>
  </node>
</launch>
