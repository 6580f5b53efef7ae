cmake_minimum_required(VERSION 3.10)
project(hf_param_check)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(catkin REQUIRED)
catkin_package(INCLUDE_DIRS include)   # header-only

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_gtest_closest_key test/test_closest_key.cpp)
  target_include_directories(${PROJECT_NAME}_gtest_closest_key PRIVATE include)
endif()
