<!-- The main demo (launch_scripts/demo.sh): simulator + whole stack + demo_run (registration through
     tracking/register, watching, report) + rosbag record. demo_run is required: when it finishes the
     launch ends. -->
<launch>
  <arg name="out" doc="absolute report folder"/>
  <arg name="world" default="office_a"/>
  <arg name="seed" default="1"/>
  <arg name="mode" default="rendered"/>
  <arg name="condition" default="courses"/>
  <arg name="timeout" default="600"/>
  <arg name="registration_time" default="20.0" doc="s of the 360-degree turn (the paper: ~20 s)"/>
  <arg name="record_images" default="false" doc="also record the raw camera images (large: ~200 MB per minute)"/>
  <arg name="debug_image_scale" default="0.5" doc="size of the recorded annotated images (perception/*/debug_image, debug_image_rate Hz)"/>
  <!-- No /clock: rosbag play's clock option makes the replay's one clock from the message times
       (a recorded /clock beside it makes time jump back in rviz). The annotated camera images
       (boxes, keypoints, scores, track IDs, the target; rendered mode only: sensor mode has no images) are always
       recorded, at the perception nodes' debug_image_rate (2 Hz), scaled, in the LZ4-compressed bag. -->
  <arg name="topics" value="/tf /tf_static /odom /cmd_vel /lidar/points /perception/fisheye/persons /perception/rgbd/persons
      /tracking/target /tracking/fisheye/tracks
      /tracking/rgbd/tracks /tracking/need_embeddings /following/active_camera /following/cmd_request
      /following/local_goal /following/state /following/markers /following/robot_path /visual_servo/cmd_request
      /obstacles/points /local_planner/status /local_planner/interventions /sim/ground_truth/people
      /sim/ground_truth/robot /sim/ground_truth/collisions /sim/ground_truth/phase /diagnostics
      /tracking/register/goal /tracking/register/feedback /tracking/register/result
      /perception/fisheye/debug_image /perception/rgbd/debug_image"/>
  <arg name="image_topics" value="/fisheye/image_raw /fisheye/camera_info /rgbd/rgb/image_raw /rgbd/rgb/camera_info /rgbd/depth/image_raw"/>

  <arg name="record_topics" value="$(eval arg('topics') + ' ' + (arg('image_topics') if arg('record_images') else ''))"/>

  <include file="$(find hf_bringup)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="condition" value="$(arg condition)"/>
    <arg name="stack" value="true"/>
    <arg name="rviz" value="false"/>
  </include>

  <param name="hf_sim/registration_duration" value="$(arg registration_time)"/>
  <param name="perception_fisheye/debug_image_scale" value="$(arg debug_image_scale)"/>
  <param name="perception_rgbd/debug_image_scale" value="$(arg debug_image_scale)"/>
  <node pkg="hf_evaluation" type="demo_run" name="demo_run" output="screen" required="true">
    <param name="registration_time" value="$(arg registration_time)"/>
    <param name="out" value="$(arg out)"/>
    <param name="world" value="$(arg world)"/>
    <param name="timeout" value="$(arg timeout)"/>
    <param name="condition" value="$(arg condition)"/>
  </node>

  <node pkg="rosbag" type="record" name="record" output="log"
        args="-O $(arg out)/run.bag --lz4 $(arg record_topics)"/>
</launch>
