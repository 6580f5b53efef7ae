cmake_minimum_required(VERSION 3.10)
project(hf_following)
find_package(catkin REQUIRED COMPONENTS dynamic_reconfigure)
catkin_python_setup()
# The thresholds that are safe to tune live (the node validates each change with its schema).
generate_dynamic_reconfigure_options(cfg/CameraSwitch.cfg)
catkin_package(CATKIN_DEPENDS dynamic_reconfigure)
# Listed, not globbed: catkin_lint checks that every executable in nodes/ is installed.
catkin_install_python(PROGRAMS nodes/check_bag nodes/following_node nodes/following_viz nodes/play_bag
  nodes/sensor_static_tfs
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/follow_video.test)
endif()
