cmake_minimum_required(VERSION 3.10)
project(hf_sim)
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()
# Listed, not globbed: catkin_lint checks that every executable in nodes/ is installed.
catkin_install_python(PROGRAMS nodes/sim_node
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY src/hf_sim/worlds src/hf_sim/people_assets DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION}
        OPTIONAL)
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/sim_sensor.test)
  add_rostest(test/sim_rendered.test)
endif()
