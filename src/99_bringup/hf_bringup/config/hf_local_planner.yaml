# local_planner_node (hf_local_planner): SAFER-style dynamic-window planner + independent e-stop.
# Every key is validated (a misspelled key is fatal and names the closest one); see
# docs/hf_local_planner.md. The limits (max_v, min_v, max_omega, max_acc, max_dec, max_alpha) and the
# footprint come from robot.yaml, which the launch snippet loads into the node's namespace first
# (giving them here as well is an error: one source of truth).
mode: safer                   # safer | passthrough (ablation "w/o path planning")
emergency_stop: true          # independent e-stop (obstacle ahead inside stop distance, stale data)
estop_braking: true           # e-stop distance += braking distance at the current speed + one period
stop_distance: 0.10           # m from the footprint
estop_half_angle: 1.5708      # rad around the direction of motion
safety_margin: 0.20           # m, footprint inflation no admissible trajectory (incl. braking) enters at speed and from people (was 0.25; 0.15 leaves less than the map voxels' error above stop_distance: docs/evaluation.md round 10)
safety_margin_min: 0.05       # m, the margin to furniture and walls at a standstill, rising with speed to safety_margin: a 0.6 m robot passes a 1.05 m door (0.225 m each side) below ~0.5 m/s, a 0.8 m door at a crawl (docs/hf_local_planner.md)
margin_full_speed: 0.6        # m/s, the full safety_margin at and above this speed
control_period: 0.05          # s (20 Hz)
horizon: 1.5                  # s rollout
command_hold: 0.5             # s = the base's cmd_vel timeout (hf_sim.yaml cmd_timeout): a command stays safe if the planner dies
path_step: 0.05               # m between checked rollout points
samples_v: 21                 # per window (focused and, as fallback, full): 21 x 25 = 525 rollouts
samples_omega: 25
focus_fraction: 0.5
focus_accept: 0.5
w_velocity: 1.0
w_progress: 2.0
w_clearance: 0.6
w_ttc: 0.6
w_smoothness: 0.1
clearance_cap: 1.0            # m
w_centring: 0.6               # score: clearance between safety_margin_min and safety_margin (through a narrow door's middle)
recovery_eps: 0.02            # m, inside the margin: allowed dip below the current clearance
recovery_min_clearance: 0.05  # m, inside the margin: hard clearance floor
w_recovery: 1.0               # score: clearance regained (inside the margin only)
obstacle_timeout: 0.5         # s
odom_timeout: 0.25            # s
request_timeout: 0.5          # s
goal_tolerance: 0.10          # m
yaw_tolerance: 0.10           # rad
goal_k_v: 1.0
goal_k_omega: 2.0
goal_max_v: 1.5               # m/s (robot max_v 1.6; raised from 1.2 so the robot keeps up with a 0.9-1.4 m/s walker)
goal_decel: 1.0               # m/s^2
grid_resolution: 0.05         # m
nav_resolution: 0.10          # m
nav_extent: 4.0               # m
nav_recenter: 1.0             # m
nav_buffer: 0.3               # m
nav_near_cost: 3.0
goal_snap_radius: 1.6          # m, a goal inside the inflated footprint is reached at the free cells this close (was 1.0: a goal held 0.3 m beyond a standing target had all its free cells beside or beyond them, and the path went round the desk; docs/evaluation.md round 7)
nav_people_radius: 0.5        # m, lidar points this close to a detected person do not close the path (doorways)
nav_people_cost: 2.0          # path cost factor where only people block it (1 free, 20 obstacle)
people_predict_decel: 0.0     # m/s^2 (0 = people static). 2.5 gave round 6's table; through ROS closed_loop.test lost the target in 3 of 8 runs with it (0 of 3 without) and needs the map's trail to stay clear of a person who stops (docs/evaluation.md)
people_motion_radius: 0.35    # m
people_min_speed: 0.3         # m/s
people_velocity_window: 0.5   # s
people_max_speed: 2.0         # m/s
lookahead: 1.0                # m
max_request: 100.0
intervention_tol_v: 0.05      # m/s
intervention_tol_omega: 0.10  # rad/s
rotate_in_place: true
# node-only
tf_timeout: 0.0               # s (0: use what tf has now; never blocks the control loop)
max_marker_rollouts: 60
diagnostics_period: 1.0       # s
lidar_obstacles: true         # the latest raw lidar scan joins the map's points (planner + e-stop): the map needs 3 hits per cell, a walking person shows late
lidar_min_z: 0.08             # m in base_link: floor points below dropped
lidar_max_z: 1.80             # m: ceiling points above dropped
lidar_max_range: 4.0          # m from the robot
lidar_body_margin: 0.0        # m beyond the footprint: own-body points dropped
lidar_cell: 0.05              # m: one point per cell
expected_odom_rate: 50.0      # Hz (hf_sim and the base driver): diagnostics warn below 75 % of it; the cloud rate is robot.yaml sensors/lidar/rate
