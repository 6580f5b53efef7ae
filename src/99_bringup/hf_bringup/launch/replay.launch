<!-- Replay a rosbag.
     stack:=true (default): play the bag's sensor topics (images, camera_info, depth, lidar, odom, tf)
       with clock and run the whole stack on them; the stack's own outputs in the bag are not played
       (they would clash with the live ones). cmd_vel goes nowhere (no base).
     stack:=false: only visualise a bag that already holds the stack's outputs (e.g. demo_output/run.bag,
       with the annotated camera images perception/*/debug_image), on the bag's one clock.
       roslaunch hf_bringup replay.launch bag:=$PWD/demo_output/run.bag stack:=false rviz:=true -->
<launch>
  <arg name="bag" doc="absolute path of the bag file"/>
  <arg name="stack" default="true"/>
  <arg name="rate" default="1.0"/>
  <arg name="start" default="0"/>
  <arg name="variant" default="ours"/>
  <arg name="bank_file" default="~/.ros/hf_tracking/bank.npz"/>
  <arg name="rviz" default="true"/>
  <arg name="sensor_mode" default="false" doc="true: the bag is from sensor-level simulation (perception/*/persons, no images)"/>
  <arg name="check_topics" default="true" doc="stop with a clear message when the bag lacks the needed topics"/>
  <arg name="sensor_topics" value="/fisheye/image_raw /fisheye/camera_info /rgbd/rgb/image_raw /rgbd/rgb/camera_info /rgbd/depth/image_raw"/>
  <arg name="persons_topics" value="/perception/fisheye/persons /perception/rgbd/persons"/>
  <!-- bags recorded in the root namespace: rosbag play matches names exactly -->
  <arg name="common_topics" value="/lidar/points /odom /tf /tf_static /sim/ground_truth/people /sim/ground_truth/robot /sim/ground_truth/phase /sim/ground_truth/collisions"/>
  <param name="use_sim_time" value="true"/>

  <arg name="_check_for" value="$(eval ('sensor' if arg('sensor_mode') else 'stack') if arg('stack') else 'visualise')"/>
  <arg name="_play_topics" value="$(eval arg('common_topics') + ' ' + (arg('persons_topics') if arg('sensor_mode') else arg('sensor_topics')))"/>
  <node if="$(arg check_topics)" pkg="hf_following" type="check_bag" name="check_bag" output="screen"
        required="true" args="$(arg bag) --for $(arg _check_for)"/>

  <group if="$(arg stack)">
    <node pkg="rosbag" type="play" name="rosbag_play" output="screen" required="true"
          args="--clock --rate $(arg rate) --start $(arg start) $(arg bag) --topics $(arg _play_topics)"/>
    <include file="$(find hf_bringup)/launch/stack.launch">
      <arg name="sensor_mode" value="$(arg sensor_mode)"/>
      <arg name="variant" value="$(arg variant)"/>
      <arg name="bank_file" value="$(arg bank_file)"/>
      <arg name="cmd_vel_topic" value="replay/cmd_vel"/>
    </include>
  </group>
  <!-- One clock: rosbag's own (play_bag: rosbag play with its clock option, of every topic but a /clock the bag may hold;
       two clocks that disagree make time jump back and rviz clear its TF buffer) -->
  <node unless="$(arg stack)" pkg="hf_following" type="play_bag" name="rosbag_play" output="screen" required="true"
        args="$(arg bag) --rate $(arg rate) --start $(arg start)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find hf_bringup)/rviz/hf.rviz"/>
</launch>
