# servo_node (hf_visual_servo): target box -> visual_servo/cmd_request (v, omega). ViSP vpServo law on the
# box centre's bearing and the log of its angular height. Every key is validated; see docs/hf_visual_servo.md.
base_frame: base_link
tf_timeout: 0.05                       # s, camera mount lookup (base_link <- camera_info frame), once per camera
max_target_age: 0.5                    # s; older tracking/target messages are ignored
gain_v: 1.5                            # 1/s (a person walking at 1 m/s is followed at ~1.85 m)
gain_omega: 2.0                        # 1/s
desired_height_fraction: 0.87          # fisheye: box 87 % of the image height ~ a 1.75 m person 0.85 m from the camera (1.05 m from the robot centre); 75+15 trials: 0.78 -> 0.87 and follow_distance 1.2 -> 1.0 gave 1.47 -> 1.33 m (markers)
desired_height_fraction_pinhole: 0.85  # rgbd (servo_only ablation): 85 % ~ 1.9 m (the whole person cannot fit at 1.2 m)
desired_bearing: 0.0                   # rad (+ = right in the image)
person_height: 1.75                    # m, range estimate in the interaction matrix only
max_v: 1.6                             # m/s (robot.yaml max_v 1.6; was 1.5, which left 0.15 m/s to catch up with a 1.35 m/s walker)
max_reverse: 0.25                      # m/s (robot.yaml min_v -0.3)
max_omega: 1.8                         # rad/s (robot.yaml max_omega 2.0)
deadband_bearing: 0.02                 # rad
deadband_height: 0.03                  # |log(alpha / alpha*)|
turn_slowdown_angle: 1.2               # rad: forward speed scaled by 1 - |bearing error| / this (0 = off)
min_box_height_px: 4.0
camera_xyz: [0.20, 0.0, 0.90]          # fallback camera body pose on base_link when tf has none (robot.yaml fisheye)
camera_rpy: [0.0, 0.0, 0.0]
