cmake_minimum_required(VERSION 3.10)
project(hf_obstacle_map)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(catkin REQUIRED COMPONENTS hf_msgs hf_param_check roscpp sensor_msgs geometry_msgs visualization_msgs
  diagnostic_msgs diagnostic_updater tf2 tf2_ros tf2_eigen pcl_conversions)
find_package(octomap REQUIRED)
find_package(PCL REQUIRED COMPONENTS common filters)
find_package(Eigen3 REQUIRED)

# Exported: the ROS-free core (CloudFilter, ObstacleMap, PeopleFrames, RateMonitor, the node's declarations)
# and its ROS adapters (PointCloud2 checks, Checked<M> subscriptions, PersonArray -> map xy, tf lookups, output
# messages), which hf_local_planner's node uses too.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS hf_msgs hf_param_check roscpp sensor_msgs geometry_msgs visualization_msgs diagnostic_msgs diagnostic_updater tf2
    tf2_ros tf2_eigen pcl_conversions
  DEPENDS OCTOMAP PCL EIGEN3)
include_directories(include ${catkin_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
add_definitions(${PCL_DEFINITIONS})

# ROS-free core library (PCL + OctoMap + Eigen; hf_param_check's header-only table)
add_library(${PROJECT_NAME}_core src/cloud_filter.cpp src/obstacle_map.cpp src/people_frames.cpp src/node_params.cpp
  src/rate_monitor.cpp)
target_link_libraries(${PROJECT_NAME}_core ${OCTOMAP_LIBRARIES} ${PCL_COMMON_LIBRARIES} ${PCL_FILTERS_LIBRARIES})

# ROS adapters of the core (grid_map_ros style)
add_library(${PROJECT_NAME}_ros src/ros_adapters.cpp)
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

# Thin ROS node
add_executable(obstacle_map_node src/obstacle_map_node.cpp)
target_link_libraries(obstacle_map_node ${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(obstacle_map_node ${catkin_EXPORTED_TARGETS})

# Benchmark: rosrun hf_obstacle_map octomap_benchmark (tests/benchmarks/navigation.sh); not on a robot install
# (launch_scripts/setup.sh --robot: -DHF_WITH_HARNESS=OFF).
option(HF_WITH_HARNESS "build the benchmark octomap_benchmark" ON)
# Synthetic Mid-360 scans for the gtests and the benchmark only: not installed, not exported.
if(HF_WITH_HARNESS OR CATKIN_ENABLE_TESTING)
  add_library(${PROJECT_NAME}_test_utils STATIC test/utils/synthetic_scan.cpp)
  target_include_directories(${PROJECT_NAME}_test_utils PUBLIC test/utils)
  target_link_libraries(${PROJECT_NAME}_test_utils ${PROJECT_NAME}_core)
endif()
if(HF_WITH_HARNESS)
  add_executable(octomap_benchmark src/octomap_benchmark.cpp)
  target_link_libraries(octomap_benchmark ${PROJECT_NAME}_test_utils ${PROJECT_NAME}_core)
  install(TARGETS octomap_benchmark RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_ros obstacle_map_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY test DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  hf_add_gtest(test_${PROJECT_NAME}_filter test/test_filter.cpp LIBRARIES ${PROJECT_NAME}_core)
  hf_add_gtest(test_${PROJECT_NAME}_map test/test_map.cpp LIBRARIES ${PROJECT_NAME}_test_utils ${PROJECT_NAME}_core)
  hf_add_gtest(test_${PROJECT_NAME}_rate_monitor test/test_rate_monitor.cpp LIBRARIES ${PROJECT_NAME}_core)
  hf_add_gtest(test_${PROJECT_NAME}_params test/test_params.cpp LIBRARIES ${PROJECT_NAME}_core)
  if(TARGET test_${PROJECT_NAME}_params)
    target_compile_definitions(test_${PROJECT_NAME}_params PRIVATE
      HF_DOCS_FILE="${CMAKE_CURRENT_SOURCE_DIR}/../../../docs/${PROJECT_NAME}.md")
  endif()
  hf_add_gtest(test_${PROJECT_NAME}_ros_adapters test/test_ros_adapters.cpp
    LIBRARIES ${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
  find_package(rostest REQUIRED)
  add_rostest(test/obstacle_map.test)
endif()
