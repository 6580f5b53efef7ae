"""MuJoCo simulator of the robot, its sensors and the people, publishing the robot's real topics."""
