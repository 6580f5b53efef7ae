cmake_minimum_required(VERSION 3.10)
project(hf_local_planner)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(catkin REQUIRED COMPONENTS hf_param_check hf_geometry hf_obstacle_map dynamic_reconfigure pcl_conversions roscpp
  std_msgs geometry_msgs nav_msgs sensor_msgs visualization_msgs diagnostic_msgs diagnostic_updater tf2 tf2_ros tf2_geometry_msgs hf_msgs)
# Nothing the robot starts uses the pybind11 module planner_core or the benchmark (the nodes are C++): the
# evaluation harness, the benchmarks and the Python tests do. launch_scripts/setup.sh --robot builds without them (-DHF_WITH_HARNESS=OFF).
option(HF_WITH_HARNESS "build the pybind11 module planner_core and navigation_benchmark (evaluation harness, Python tests)" ON)
if(HF_WITH_HARNESS)
  find_package(pybind11 CONFIG REQUIRED)
endif()

catkin_python_setup()
# the live-tunable parameters (declared .live() in src/params.cpp)
generate_dynamic_reconfigure_options(cfg/LocalPlanner.cfg)
catkin_package(INCLUDE_DIRS include LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS hf_param_check hf_geometry hf_obstacle_map dynamic_reconfigure pcl_conversions roscpp std_msgs geometry_msgs nav_msgs
  sensor_msgs visualization_msgs diagnostic_msgs diagnostic_updater tf2 tf2_ros tf2_geometry_msgs hf_msgs)

# the header-only hf_param_check and hf_geometry (params.h, nominal_controller.h) for every target
include_directories(include ${hf_param_check_INCLUDE_DIRS} ${hf_geometry_INCLUDE_DIRS})
# ROS-free core library (no catkin include dirs on purpose; only the header-only hf_param_check and
# hf_geometry, which catkin_INCLUDE_DIRS of the node also holds)
#catkin_lint: ignore duplicate_include_path
add_library(${PROJECT_NAME}_core
  src/params.cpp src/distance_grid.cpp src/local_obstacles.cpp src/people_tracker.cpp src/walking_people.cpp
  src/people_free_grid.cpp src/people_margin.cpp src/navigation_function.cpp src/nominal_controller.cpp src/trajectory_generator.cpp
  src/collision_checker.cpp src/emergency_stop.cpp
  src/critics/braking_feasibility_critic.cpp src/critics/command_tracking_critic.cpp src/critics/clearance_critic.cpp src/critics/centring_critic.cpp
  src/critics/progress_critic.cpp src/critics/recovery_critic.cpp
  src/planner.cpp src/node_params.cpp)
target_include_directories(${PROJECT_NAME}_core PUBLIC include)
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra)

# The closed-loop safety simulation: only the benchmark, the Python module and the tests link it (not the node).
add_library(${PROJECT_NAME}_safety_sim STATIC src/safety_sim.cpp)
target_link_libraries(${PROJECT_NAME}_safety_sim ${PROJECT_NAME}_core)
target_compile_options(${PROJECT_NAME}_safety_sim PRIVATE -Wall -Wextra)

# ROS adapters of the core (parameters with robot.yaml's tree, clouds, output messages; grid_map_ros style)
add_library(${PROJECT_NAME}_ros src/ros_adapters.cpp)
target_include_directories(${PROJECT_NAME}_ros PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

# ROS node (thin wrapper)
add_executable(local_planner_node src/local_planner_node.cpp)
target_include_directories(local_planner_node PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(local_planner_node ${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(local_planner_node ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

if(HF_WITH_HARNESS)
  # Benchmark / closed-loop safety simulation (ROS-free), used by tests/benchmarks/navigation.sh
  add_executable(navigation_benchmark src/navigation_benchmark.cpp)
  target_link_libraries(navigation_benchmark ${PROJECT_NAME}_safety_sim)

  # Python module hf_local_planner.planner_core, placed in the devel python package
  pybind11_add_module(planner_core MODULE src/python_module.cpp)
  target_link_libraries(planner_core PRIVATE ${PROJECT_NAME}_safety_sim)
  set_target_properties(planner_core PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
endif()

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_ros local_planner_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
if(HF_WITH_HARNESS)
  install(TARGETS navigation_benchmark RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  # catkin_lint does not know pybind11_add_module() targets when checking install().
  #catkin_lint: ignore_once undefined_target
  install(TARGETS planner_core LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
endif()
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY test DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS test/rostest_planner_loop.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_${PROJECT_NAME}_planner test/test_planner.cpp)
  target_link_libraries(test_${PROJECT_NAME}_planner ${PROJECT_NAME}_core)
  catkin_add_gtest(test_${PROJECT_NAME}_scenarios test/test_scenarios.cpp)
  target_link_libraries(test_${PROJECT_NAME}_scenarios ${PROJECT_NAME}_safety_sim)
  # the speed-scaled margin: narrow doors at a crawl, the margin at speed, the floor, people
  catkin_add_gtest(test_${PROJECT_NAME}_speed_margin test/test_speed_margin.cpp)
  target_link_libraries(test_${PROJECT_NAME}_speed_margin ${PROJECT_NAME}_safety_sim)
  # the parts of the planner, each alone
  foreach(part trajectory_generator navigation_function people_tracker emergency_stop critics)
    hf_add_gtest(test_${PROJECT_NAME}_${part} test/test_${part}.cpp LIBRARIES ${PROJECT_NAME}_core)
  endforeach()
  # the declarations: docs table, .cfg drift, robot.yaml's tree, errors
  hf_add_gtest(test_${PROJECT_NAME}_params test/test_params.cpp LIBRARIES ${PROJECT_NAME}_ros ${PROJECT_NAME}_core)
  if(TARGET test_${PROJECT_NAME}_params)
    target_include_directories(test_${PROJECT_NAME}_params PRIVATE ${catkin_INCLUDE_DIRS})
    target_compile_definitions(test_${PROJECT_NAME}_params PRIVATE
      HF_DOCS_FILE="${CMAKE_CURRENT_SOURCE_DIR}/../../../docs/${PROJECT_NAME}.md")
    add_dependencies(test_${PROJECT_NAME}_params ${PROJECT_NAME}_gencfg)
  endif()
  find_package(rostest REQUIRED)
  add_rostest(test/planner_node.test)
  add_rostest(test/planner_with_map.test)
endif()
