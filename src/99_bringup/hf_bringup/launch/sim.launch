<!-- Headless simulation: roslaunch hf_bringup sim.launch world:=office_a seed:=3 mode:=sensor rviz:=false
     Starts only the simulator (hf_sim owns /clock, use_sim_time is set here) unless stack:=true, which also
     includes stack.launch (the whole following stack; sensor mode skips the perception nodes because the
     simulator publishes perception/<camera>/persons itself). -->
<launch>
  <arg name="world" default="office_a"/>
  <arg name="seed" default="0"/>
  <arg name="mode" default="sensor" doc="sensor | rendered"/>
  <arg name="condition" default="markers" doc="markers | courses"/>
  <arg name="course" default=""/>
  <arg name="stack" default="false" doc="also start the following stack (stack.launch)"/>
  <arg name="lockstep" default="$(arg stack)" doc="wait for the stack every step (default: only with stack:=true)"/>
  <arg name="real_time_factor" default="1.0" doc="free-run pace without lockstep (0 = as fast as possible)"/>
  <arg name="exit_when_done" default="false" doc="stop the launch 2 s after the trial is done"/>
  <arg name="rviz" default="false"/>
  <arg name="action_mode" default="both"/>
  <arg name="variant" default="ours"/>
  <arg name="bank_file" default=""/>

  <param name="/use_sim_time" value="true"/>

  <include file="$(find hf_bringup)/launch/include/hf_sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="condition" value="$(arg condition)"/>
    <arg name="course" value="$(arg course)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="exit_when_done" value="$(arg exit_when_done)"/>
  </include>

  <include if="$(arg stack)" file="$(find hf_bringup)/launch/stack.launch">
    <arg name="sensor_mode" value="$(eval arg('mode') == 'sensor')"/>
    <arg name="action_mode" value="$(arg action_mode)"/>
    <arg name="variant" value="$(arg variant)"/>
    <arg name="bank_file" value="$(arg bank_file)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find hf_sim)/config/hf_sim.rviz"/>
</launch>
