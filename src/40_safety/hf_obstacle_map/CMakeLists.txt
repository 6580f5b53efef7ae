cmake_minimum_required(VERSION 3.10)
project(hf_obstacle_map)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(catkin REQUIRED COMPONENTS hf_msgs hf_param_check roscpp sensor_msgs geometry_msgs visualization_msgs diagnostic_msgs
  tf2 tf2_ros tf2_eigen pcl_conversions)
find_package(octomap REQUIRED)
find_package(PCL REQUIRED COMPONENTS common filters)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS hf_msgs hf_param_check roscpp sensor_msgs geometry_msgs visualization_msgs diagnostic_msgs tf2 tf2_ros tf2_eigen pcl_conversions
  DEPENDS OCTOMAP)
include_directories(include ${catkin_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
add_definitions(${PCL_DEFINITIONS})

# ROS-free core library (PCL + OctoMap + Eigen only)
add_library(${PROJECT_NAME}_core src/cloud_filter.cpp src/obstacle_map.cpp src/synthetic_scan.cpp)
target_link_libraries(${PROJECT_NAME}_core ${OCTOMAP_LIBRARIES} ${PCL_COMMON_LIBRARIES} ${PCL_FILTERS_LIBRARIES})

# Thin ROS node
add_executable(obstacle_map_node src/obstacle_map_node.cpp)
target_link_libraries(obstacle_map_node ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(obstacle_map_node ${catkin_EXPORTED_TARGETS})

# Benchmark: rosrun hf_obstacle_map octomap_benchmark (tests/benchmarks/navigation.sh); not on a robot install
# (launch_scripts/setup.sh --robot: -DHF_WITH_HARNESS=OFF).
option(HF_WITH_HARNESS "build the benchmark octomap_benchmark" ON)
if(HF_WITH_HARNESS)
  add_executable(octomap_benchmark src/octomap_benchmark.cpp)
  target_link_libraries(octomap_benchmark ${PROJECT_NAME}_core)
  install(TARGETS octomap_benchmark RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

install(TARGETS ${PROJECT_NAME}_core obstacle_map_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY test DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_${PROJECT_NAME}_filter test/test_filter.cpp)
  target_link_libraries(test_${PROJECT_NAME}_filter ${PROJECT_NAME}_core)
  catkin_add_gtest(test_${PROJECT_NAME}_map test/test_map.cpp)
  target_link_libraries(test_${PROJECT_NAME}_map ${PROJECT_NAME}_core)
  find_package(rostest REQUIRED)
  add_rostest(test/obstacle_map.test)
endif()
