<!-- hf_perception: one perception_node per camera (fisheye: equidistant + ground plane; rgbd: depth).
     Relative topics; camera topics come from <fisheye_ns>/... and <rgbd_ns>/... -->
<launch>
  <arg name="config" default="$(find hf_bringup)/config/hf_perception.yaml"/>
  <arg name="model_dir" default="$(optenv HF_MODEL_DIR)"/>
  <arg name="fisheye" default="true" doc="run the fisheye node"/>
  <arg name="rgbd" default="true" doc="run the rgbd node"/>
  <arg name="fisheye_ns" default="fisheye"/>
  <arg name="rgbd_ns" default="rgbd"/>
  <arg name="need_embeddings_topic" default="tracking/need_embeddings"/>
  <arg name="active_camera_topic" default="following/active_camera"/>
  <rosparam command="load" file="$(arg config)"/>

  <node if="$(arg fisheye)" pkg="hf_perception" type="perception_node" name="perception_fisheye" output="screen"
        required="false">
    <param name="model_dir" value="$(arg model_dir)"/>
    <remap from="fisheye/image_raw" to="$(arg fisheye_ns)/image_raw"/>
    <remap from="fisheye/camera_info" to="$(arg fisheye_ns)/camera_info"/>
    <remap from="tracking/need_embeddings" to="$(arg need_embeddings_topic)"/>
    <remap from="following/active_camera" to="$(arg active_camera_topic)"/>
  </node>

  <node if="$(arg rgbd)" pkg="hf_perception" type="perception_node" name="perception_rgbd" output="screen"
        required="false">
    <param name="model_dir" value="$(arg model_dir)"/>
    <remap from="rgbd/rgb/image_raw" to="$(arg rgbd_ns)/rgb/image_raw"/>
    <remap from="rgbd/rgb/camera_info" to="$(arg rgbd_ns)/rgb/camera_info"/>
    <remap from="rgbd/depth/image_raw" to="$(arg rgbd_ns)/depth/image_raw"/>
    <remap from="tracking/need_embeddings" to="$(arg need_embeddings_topic)"/>
    <remap from="following/active_camera" to="$(arg active_camera_topic)"/>
  </node>
</launch>
