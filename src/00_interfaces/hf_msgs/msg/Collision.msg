# A contact between the robot and something (sim/ground_truth/collisions).
Header header
string other                  # geom or person name
string kind                   # "obstacle" or "person"
geometry_msgs/Point position  # contact point in map
