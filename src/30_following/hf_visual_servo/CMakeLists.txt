cmake_minimum_required(VERSION 3.10)
project(hf_visual_servo)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)   # the core is linked into the pybind11 module
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(catkin REQUIRED COMPONENTS hf_geometry hf_param_check dynamic_reconfigure roscpp geometry_msgs sensor_msgs
  diagnostic_msgs diagnostic_updater hf_msgs tf2 tf2_ros tf2_eigen)
find_package(VISP REQUIRED COMPONENTS visp_core visp_vs visp_visual_features)
find_package(Eigen3 REQUIRED)
# Nothing the robot starts uses the pybind11 module servo_core (the nodes are C++): the evaluation harness and the
# Python tests do. launch_scripts/setup.sh --robot builds without them (-DHF_WITH_HARNESS=OFF).
option(HF_WITH_HARNESS "build the pybind11 module servo_core (evaluation harness, Python tests)" ON)
if(HF_WITH_HARNESS)
  find_package(pybind11 REQUIRED)
endif()

catkin_python_setup()
# The gains, targets and limits that are safe to tune live (declared live() in src/params.cpp).
generate_dynamic_reconfigure_options(cfg/ServoGains.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS hf_geometry hf_param_check dynamic_reconfigure roscpp geometry_msgs sensor_msgs diagnostic_msgs diagnostic_updater
    hf_msgs tf2 tf2_ros tf2_eigen
  DEPENDS VISP)
include_directories(include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})

# ROS-free core library (ViSP + Eigen; hf_geometry's camera model, hf_param_check's declarations)
add_library(${PROJECT_NAME}_core src/camera_model.cpp src/visual_servo.cpp src/params.cpp)
target_include_directories(${PROJECT_NAME}_core SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})   # the headers forward-declare ViSP
target_link_libraries(${PROJECT_NAME}_core ${VISP_LIBRARIES})

# Thin ROS node
add_executable(servo_node src/servo_node.cpp)
target_link_libraries(servo_node ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(servo_node ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

# pybind11 module: from hf_visual_servo import servo_core (devel and install python paths)
if(HF_WITH_HARNESS)
  hf_add_pybind11_module(servo_core src/python_module.cpp LIBRARIES ${PROJECT_NAME}_core)
endif()

install(TARGETS ${PROJECT_NAME}_core servo_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY test DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  hf_add_gtest(test_${PROJECT_NAME}_servo test/test_servo.cpp LIBRARIES ${PROJECT_NAME}_core)
  hf_add_gtest(test_${PROJECT_NAME}_params test/test_params.cpp LIBRARIES ${PROJECT_NAME}_core ${catkin_LIBRARIES})
  if(TARGET test_${PROJECT_NAME}_params)
    add_dependencies(test_${PROJECT_NAME}_params ${PROJECT_NAME}_gencfg)
    target_compile_definitions(test_${PROJECT_NAME}_params PRIVATE
      HF_DOCS_FILE="${CMAKE_CURRENT_SOURCE_DIR}/../../../docs/${PROJECT_NAME}.md")
  endif()
  find_package(rostest REQUIRED)
  add_rostest(test/visual_servo.test)
endif()
