cmake_minimum_required(VERSION 3.10)
project(hf_bringup)
find_package(catkin REQUIRED)
catkin_package()
