cmake_minimum_required(VERSION 3.10)
project(hf_perception)
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()
# Listed, not globbed: catkin_lint checks that every executable in nodes/ is installed.
catkin_install_python(PROGRAMS nodes/perception_node
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/perception.test)
endif()
