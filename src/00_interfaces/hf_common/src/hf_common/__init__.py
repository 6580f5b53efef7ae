"""ROS-free helpers shared by the human-following packages."""
