cmake_minimum_required(VERSION 3.10)
project(hf_msgs)
find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs actionlib_msgs)
add_message_files(FILES BoundingBox2D.msg Keypoint.msg Person.msg PersonArray.msg TargetState.msg
  PlannerStatus.msg FollowingState.msg SimPerson.msg SimPeople.msg Collision.msg)
add_service_files(FILES SaveBank.srv LoadBank.srv ClearBank.srv)
add_action_files(FILES Register.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs)
catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs actionlib_msgs)
