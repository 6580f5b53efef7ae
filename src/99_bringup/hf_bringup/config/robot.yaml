# The robot: single source of truth for the simulator, follow.launch (static tfs) and the planner.
# Frames per REP-103/105. Poses are x y z (m) and roll pitch yaw (rad) of the *body* frame of each
# sensor; the optical frames are rotated (z forward) by the publisher.
robot:
  base_frame: base_link
  odom_frame: odom
  footprint_radius: 0.30          # m (Diablo-like base, ~0.5 m across + bumper)
  height: 1.10                    # m
  limits:
    max_v: 1.6                    # m/s forward
    min_v: -0.3                   # m/s (reverse)
    max_omega: 2.0                # rad/s
    max_acc: 1.2                  # m/s^2
    max_dec: 2.0                  # m/s^2 (braking)
    max_alpha: 3.0                # rad/s^2
sensors:
  fisheye:
    frame: fisheye_optical_frame
    xyz: [0.20, 0.0, 0.90]
    rpy: [0.0, 0.0, 0.0]
    width: 640
    height: 480
    focal_px: 262.0             # equidistant r = f*theta: ~175 deg diagonal FOV; a 1.75 m person fills 45 % of the height at ~2 m
    rate: 15.0
  rgbd:
    frame: rgbd_optical_frame
    xyz: [0.18, 0.0, 1.00]
    rpy: [0.0, 0.0, 0.0]
    width: 640
    height: 480
    hfov_deg: 70.0                # pinhole
    max_depth: 10.0
    rate: 15.0
  lidar:
    frame: livox_frame
    xyz: [0.0, 0.0, 0.55]
    rpy: [0.0, 0.0, 0.0]
    rate: 10.0
    points_per_scan: 20000
    min_range: 0.1
    max_range: 40.0
