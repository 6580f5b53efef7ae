cmake_minimum_required(VERSION 3.10)
project(hf_param_check)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(catkin REQUIRED COMPONENTS roscpp dynamic_reconfigure)
# Header-only: the ROS-free declaration table (declarations.h, docs_table.h, closest_key.h) and its thin ROS
# adapters (ros_params.h: private namespace; dynamic_params.h: dynamic_reconfigure). CFG_EXTRAS: the CMake
# helpers the C++ packages share (hf_add_gtest, hf_add_pybind11_module).
catkin_package(
  INCLUDE_DIRS include
  CATKIN_DEPENDS roscpp dynamic_reconfigure
  CFG_EXTRAS hf_param_check-extras.cmake)
include(cmake/hf_param_check-extras.cmake)

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  include_directories(include ${catkin_INCLUDE_DIRS})
  hf_add_gtest(${PROJECT_NAME}_gtest_closest_key test/test_closest_key.cpp)
  hf_add_gtest(${PROJECT_NAME}_gtest_declarations test/test_declarations.cpp)
  hf_add_gtest(${PROJECT_NAME}_gtest_ros_params test/test_ros_params.cpp LIBRARIES ${catkin_LIBRARIES})
endif()
