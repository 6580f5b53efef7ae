# Ground truth of one simulated person (sim/ground_truth/people).
string name
string role                   # "target" or "interferer"
geometry_msgs/Pose pose       # in map; yaw = facing direction
geometry_msgs/Twist twist     # in map
