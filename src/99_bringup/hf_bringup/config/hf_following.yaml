# following_node (hf_following): camera switching, servo / local-goal arbitration, search when lost.
# Every key is validated (a misspelled key is fatal); see docs/hf_following.md.
rate: 20.0
odom_frame: odom
base_frame: base_link
tf_timeout: 0.2
action_mode: both                  # both | servo_only (w/o path planning) | planner_only (w/o visual servo)
initial_camera: fisheye
switch_to_rgbd_box_fraction: 0.45  # paper: fisheye -> rgbd when the box is < 45 % of the image height
switch_to_fisheye_distance: 1.5    # paper: rgbd -> fisheye when the target is closer than 1.5 m
switch_to_rgbd_min_distance: 2.0   # hysteresis band 1.5 .. 2.0 m
rgbd_hfov_deg: 70.0
rgbd_fov_margin_deg: 8.0
rgbd_camera_x: 0.18
min_dwell_time: 1.0
follow_distance: 1.0               # m short of the target (goal modes); was 1.2 (see hf_visual_servo.yaml)
goal_lead_time: 0.8               # s the goal leads the target by its velocity (0 = paper)
velocity_window: 1.0               # s: least-squares line over the target positions (odom) of this window
hold_goal_time: 2.0                # paper: keep the last goal 2 s on rgbd
lost_grace_time: 0.3
search_omega: 0.8
search_camera: fisheye
give_up_time: 20.0
target_timeout: 0.5
servo_timeout: 0.3
fisheye_focal_px: 262.0
fisheye_camera_height: 0.90
fisheye_camera_x: 0.20
hold_goal_mode: target             # held goal = the target's last known position (paper), extrapolated
hold_extrapolation: 1.0
hold_goal_distance: 0.5
lost_switch_immediately: false
servo_feedforward: 1.0             # beyond the paper: + the target's speed away from the robot (servo mode)
servo_feedforward_max_v: 1.6        # m/s: the robot's max_v (was 1.5)
search_goto_last_seen: true        # beyond the paper: drive to where the target was last seen (planner)
search_rotate_time: 4.0
search_goto_time: 8.0
search_occluded_bearing_deg: 45.0
search_toward_prediction: true     # beyond the paper: rotate toward the target's predicted position, not the side last seen
search_goal_tolerance: 0.5
search_extrapolation: 1.5
servo_blocked_time: 0.0            # beyond the paper, off: > 0 = a servo request the planner keeps cutting (corner,
                                   # door) becomes a local goal at the fisheye target for servo_fallback_time;
                                   # 0.3 measured on 30+15 trials: lost 3->5/30, 4->5/15 (docs/evaluation.md)
servo_blocked_ratio: 0.5
servo_blocked_min_v: 0.3
servo_fallback_time: 1.5
trust_provisional: false           # a provisional TRACKING (TargetState.provisional) is followed, not remembered
provisional_trust_time: 1.0        # s: a provisional association that lasts this long is remembered anyway
