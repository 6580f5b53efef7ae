<?xml version="1.0"?>
<package format="2">
  <name>hf_obstacle_map</name>
  <version>0.1.0</version>
  <description>Lidar (Livox Mid-360) obstacle map: PCL filtering and a rolling OctoMap, projected to 2D obstacles for the planner.</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>hf_msgs</depend>
  <depend>hf_param_check</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>pcl_conversions</depend>
  <depend>liboctomap-dev</depend>
  <depend>libpcl-all-dev</depend>
  <depend>eigen</depend>
  <test_depend>hf_common</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>std_msgs</test_depend>
</package>
