<!-- tracking_node: SORT tracks, 360-degree registration, feature bank, re-id. Relative topics. -->
<launch>
  <arg name="config" default="$(find hf_bringup)/config/hf_tracking.yaml"/>
  <arg name="bank_file" default="~/.ros/hf_tracking/bank.npz"/>
  <arg name="use_reid" default="true"/>
  <arg name="use_motion" default="true"/>
  <arg name="use_face" default="true"/>
  <arg name="use_torso" default="true"/>
  <arg name="fisheye_persons" default="perception/fisheye/persons"/>
  <arg name="rgbd_persons" default="perception/rgbd/persons"/>
  <arg name="active_camera_topic" default="following/active_camera"/>
  <node pkg="hf_tracking" type="tracking_node" name="tracking_node" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="bank_file" value="$(arg bank_file)"/>
    <param name="core/use_reid" value="$(arg use_reid)"/>
    <param name="core/use_motion" value="$(arg use_motion)"/>
    <param name="core/use_face" value="$(arg use_face)"/>
    <param name="core/use_torso" value="$(arg use_torso)"/>
    <remap from="perception/fisheye/persons" to="$(arg fisheye_persons)"/>
    <remap from="perception/rgbd/persons" to="$(arg rgbd_persons)"/>
    <remap from="following/active_camera" to="$(arg active_camera_topic)"/>
  </node>
</launch>
