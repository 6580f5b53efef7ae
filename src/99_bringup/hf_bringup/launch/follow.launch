<!-- Real robot: static sensor tfs from robot.yaml, the whole stack on the robot's sensor topics.
     The drivers (fisheye camera, ZED, Livox, base) are started by the robot's own launch files; remap
     their topics here. Example:
       roslaunch hf_bringup follow.launch fisheye_ns:=/usb_cam rgbd_ns:=/zed2 \
           lidar_topic:=/livox/lidar bank_file:=$HOME/.ros/hf_bank.npz
     The camera drivers must publish <fisheye_ns>/{image_raw,camera_info} and
     <rgbd_ns>/{rgb/image_raw,rgb/camera_info,depth/image_raw} (relay or remap in the driver's launch
     otherwise). -->
<launch>
  <arg name="robot_yaml" default="$(find hf_bringup)/config/robot.yaml"/>
  <arg name="publish_static_tfs" default="true" doc="false when the robot's URDF already publishes them"/>
  <arg name="variant" default="ours"/>
  <arg name="bank_file" default="~/.ros/hf_tracking/bank.npz" doc="feature bank loaded at start when it exists; otherwise run tracking/register first"/>
  <arg name="model_dir" default="$(optenv HF_MODEL_DIR)"/>
  <!-- driver topics (the contract's names under these namespaces) -->
  <arg name="fisheye_ns" default="fisheye"/>
  <arg name="rgbd_ns" default="rgbd"/>
  <arg name="lidar_topic" default="lidar/points"/>
  <arg name="odom_topic" default="odom"/>
  <arg name="cmd_vel_topic" default="cmd_vel"/>
  <arg name="rviz" default="false"/>

  <node if="$(arg publish_static_tfs)" pkg="hf_following" type="sensor_static_tfs" name="sensor_static_tfs"
        output="screen" required="true">
    <param name="robot_yaml" value="$(arg robot_yaml)"/>
  </node>

  <include file="$(find hf_bringup)/launch/stack.launch">
    <arg name="sensor_mode" value="false"/>
    <arg name="variant" value="$(arg variant)"/>
    <arg name="bank_file" value="$(arg bank_file)"/>
    <arg name="model_dir" value="$(arg model_dir)"/>
    <arg name="fisheye_ns" value="$(arg fisheye_ns)"/>
    <arg name="rgbd_ns" value="$(arg rgbd_ns)"/>
    <arg name="lidar_topic" value="$(arg lidar_topic)"/>
    <arg name="odom_topic" value="$(arg odom_topic)"/>
    <arg name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find hf_bringup)/rviz/hf.rviz"/>
</launch>
