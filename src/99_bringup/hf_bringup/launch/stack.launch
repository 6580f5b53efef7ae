<!-- The whole human-following stack (no simulator, no drivers): perception (x2, unless sensor-level
     simulation publishes perception/<camera>/persons itself), tracking + re-id, following, visual servo,
     obstacle map, local planner. Relative topics: include it in a namespace to run several robots.
     sim.launch includes it with stack:=true; follow.launch includes it for the real robot. -->
<launch>
  <arg name="sensor_mode" default="false" doc="true: hf_sim publishes perception/*/persons, no perception nodes"/>
  <arg name="variant" default="ours" doc="paper variant (docs/evaluation.md): ours, wo_reid, wo_motion, wo_torso,
       wo_face, wo_visualservo, wo_pathplanning; sets the tracker switches and the action mode"/>
  <arg name="action_mode" default="both" doc="both | servo_only (w/o path planning) | planner_only (w/o visual servo);
       the variants wo_visualservo / wo_pathplanning imply planner_only / servo_only"/>
  <arg name="_action_mode" value="$(eval {'wo_visualservo': 'planner_only', 'wo_pathplanning': 'servo_only'}.get(arg('variant'), arg('action_mode')))"/>
  <arg name="bank_file" default="~/.ros/hf_tracking/bank.npz" doc="feature bank loaded at start when it exists"/>
  <arg name="model_dir" default="$(optenv HF_MODEL_DIR)"/>
  <arg name="fisheye_ns" default="fisheye"/>
  <arg name="rgbd_ns" default="rgbd"/>
  <arg name="lidar_topic" default="lidar/points"/>
  <arg name="cmd_vel_topic" default="cmd_vel"/>
  <arg name="odom_topic" default="odom"/>
  <arg name="planner_mode" default="$(eval 'passthrough' if arg('_action_mode') == 'servo_only' else 'safer')"/>

  <group unless="$(arg sensor_mode)">
    <include file="$(find hf_bringup)/launch/include/hf_perception.launch">
      <arg name="model_dir" value="$(arg model_dir)"/>
      <arg name="fisheye_ns" value="$(arg fisheye_ns)"/>
      <arg name="rgbd_ns" value="$(arg rgbd_ns)"/>
    </include>
  </group>

  <include file="$(find hf_bringup)/launch/include/hf_tracking.launch">
    <arg name="bank_file" value="$(arg bank_file)"/>
    <arg name="use_reid" value="$(eval arg('variant') != 'wo_reid')"/>
    <arg name="use_motion" value="$(eval arg('variant') != 'wo_motion')"/>
    <arg name="use_face" value="$(eval arg('variant') not in ('wo_face', 'wo_reid'))"/>
    <arg name="use_torso" value="$(eval arg('variant') not in ('wo_torso', 'wo_reid'))"/>
  </include>

  <include file="$(find hf_bringup)/launch/include/hf_following.launch">
    <arg name="action_mode" value="$(arg _action_mode)"/>
    <arg name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
  </include>

  <include file="$(find hf_bringup)/launch/include/hf_visual_servo.launch">
    <arg name="fisheye_info_topic" value="$(arg fisheye_ns)/camera_info"/>
    <arg name="rgbd_info_topic" value="$(arg rgbd_ns)/rgb/camera_info"/>
  </include>

  <include file="$(find hf_bringup)/launch/include/hf_obstacle_map.launch">
    <arg name="lidar_topic" value="$(arg lidar_topic)"/>
  </include>

  <include file="$(find hf_bringup)/launch/include/hf_local_planner.launch">
    <arg name="mode" value="$(arg planner_mode)"/>
    <arg name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
    <arg name="odom_topic" value="$(arg odom_topic)"/>
    <arg name="lidar_topic" value="$(arg lidar_topic)"/>
  </include>
</launch>
