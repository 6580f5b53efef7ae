<?xml version="1.0"?>
<package format="2">
  <name>hf_visual_servo</name>
  <version>0.1.0</version>
  <description>Image-based visual servo (ViSP vpServo) on the target's box (fisheye equidistant or pinhole), producing (v, omega) requests; C++ core + node + pybind11 module servo_core.</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>hf_geometry</depend>
  <depend>hf_param_check</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>roscpp</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>hf_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>visp</depend>
  <depend>eigen</depend>
  <build_depend>pybind11-dev</build_depend>
  <test_depend>hf_common</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>python3-numpy</test_depend>
</package>
