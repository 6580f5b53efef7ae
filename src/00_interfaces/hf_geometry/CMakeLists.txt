cmake_minimum_required(VERSION 3.10)
project(hf_geometry)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(catkin REQUIRED)
# Header-only, no dependencies: angles (wrap, yaw of a quaternion), image boxes (IoU), the equidistant fisheye
# camera model.
catkin_package(INCLUDE_DIRS include)

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_gtest test/test_geometry.cpp)
  target_include_directories(${PROJECT_NAME}_gtest PRIVATE include)
endif()
