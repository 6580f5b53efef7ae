# obstacle_map_node (hf_obstacle_map): lidar/points -> PCL filter -> rolling OctoMap -> obstacles/points.
# Every key is validated (a misspelled key is fatal); see docs/hf_obstacle_map.md. Geometry from robot.yaml.
odom_frame: odom
base_frame: base_link
# filter (base_link)
footprint_radius: 0.30        # robot.yaml robot/footprint_radius
body_margin: 0.10             # crop cylinder = footprint_radius + margin, height body_height + margin
body_height: 1.10             # robot.yaml robot/height
ground_z: 0.08                # below: ground (used only to ray-cast free space)
ceiling_z: 1.80               # above: ceiling / overhead (used only to ray-cast free space)
min_range: 0.10               # robot.yaml sensors/lidar/min_range
max_range: 40.0               # robot.yaml sensors/lidar/max_range
voxel_leaf: 0.05              # VoxelGrid leaf of obstacle points
clearing_voxel_leaf: 0.20     # VoxelGrid leaf of ground/ceiling points (free-space rays)
clear_with_filtered_rays: true
# OctoMap (odom)
resolution: 0.10
max_ray_range: 8.0            # rays truncated here: free space only, no obstacle beyond
map_radius: 8.0               # rolling window (xy) around the robot
prune_every: 50               # rebuild the rolling window every N clouds
prob_hit: 0.70
prob_miss: 0.35
clamp_min: 0.12
clamp_max: 0.90               # a voxel a person left clears after ~4 rays through it
occupancy_threshold: 0.50
# people (perception/{fisheye,rgbd}/persons): voxels hit within people_radius of a detected person decay
# dynamic_decay_time after their last hit; the spot a person left is often never swept by a ray again (the
# lidar's blind zone near the robot) and its ghost stopped the demo robot behind the target
people_radius: 0.45           # m (xy) around the torso centre; 0 = off (plain OctoMap)
dynamic_decay_time: 1.0       # s
people_max_age: 0.5           # s between a persons frame and the cloud it is used with
publish_dynamic: true         # false leaves people out of obstacles/points (live scan only): closed_loop.test collided 2 of 5 runs (docs)
# input checks / output
max_cloud_age: 0.5            # s; older clouds are rejected (diagnostics + warning)
tf_timeout: 0.1               # s to wait for odom -> base_link at the cloud stamp
marker_rate: 2.0              # Hz of obstacles/markers (0 = off)
expected_cloud_rate: 10.0     # Hz, robot.yaml sensors/lidar/rate: diagnostics warn below 75 % of it (0 = off)
