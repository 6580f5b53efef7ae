cmake_minimum_required(VERSION 3.10)
project(hf_obstacle_map)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(catkin REQUIRED COMPONENTS roscpp sensor_msgs visualization_msgs tf2_ros tf2_sensor_msgs pcl_conversions)

catkin_package(INCLUDE_DIRS include LIBRARIES ${PROJECT_NAME}_core CATKIN_DEPENDS roscpp sensor_msgs visualization_msgs tf2_ros tf2_sensor_msgs pcl_conversions)
include_directories(include ${catkin_INCLUDE_DIRS})

# ROS-free core library
add_library(${PROJECT_NAME}_core src/core.cpp)
target_link_libraries(${PROJECT_NAME}_core)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_${PROJECT_NAME}_core test/test_core.cpp)
  target_link_libraries(test_${PROJECT_NAME}_core ${PROJECT_NAME}_core)
endif()
