<!-- obstacle_map_node (hf_obstacle_map): lidar/points -> obstacles/points (odom, z = 0), obstacles/markers,
     obstacles/filtered_points (when subscribed), diagnostics; perception/*/persons in (ghost decay). Relative topics. -->
<launch>
  <arg name="config" default="$(find hf_bringup)/config/hf_obstacle_map.yaml"/>
  <arg name="lidar_topic" default="lidar/points"/>
  <arg name="obstacles_topic" default="obstacles/points"/>
  <arg name="markers_topic" default="obstacles/markers"/>
  <arg name="fisheye_persons_topic" default="perception/fisheye/persons"/>
  <arg name="rgbd_persons_topic" default="perception/rgbd/persons"/>
  <node pkg="hf_obstacle_map" type="obstacle_map_node" name="obstacle_map" output="screen" required="false">
    <rosparam command="load" file="$(arg config)"/>
    <remap from="lidar/points" to="$(arg lidar_topic)"/>
    <remap from="obstacles/points" to="$(arg obstacles_topic)"/>
    <remap from="obstacles/markers" to="$(arg markers_topic)"/>
    <remap from="perception/fisheye/persons" to="$(arg fisheye_persons_topic)"/>
    <remap from="perception/rgbd/persons" to="$(arg rgbd_persons_topic)"/>
  </node>
</launch>
