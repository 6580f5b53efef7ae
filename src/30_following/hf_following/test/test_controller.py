"""Unit tests of the ROS-free following controller (no ROS master, no shared data)."""
import math

import pytest

from hf_common import types as T
from hf_common.params import ParamError
from hf_following.controller import FollowingController, fisheye_ground_point

W, H = 640, 480


def tgt(now, state=T.TRACKING, camera='fisheye', box=(300, 100, 60, 300), pos=None, side=T.SIDE_UNKNOWN):
    return T.TargetInfo(stamp=now, state=state, camera=camera, target_track_id=3, bbox=box,
                        image_width=W, image_height=H,
                        position=pos if pos is not None else (T.NAN,) * 3, last_seen_side=side)


def test_unknown_parameter_names_closest():
    with pytest.raises(ParamError, match='follow_distance'):
        FollowingController({'follow_distanse': 1.0})
    with pytest.raises(ParamError):
        FollowingController({'action_mode': 'servo'})


def test_stops_when_not_registered_or_stale_or_missing():
    c = FollowingController()
    d = c.update(0.0, None, (0.5, 0.0), (0, 0, 0))
    assert d.mode == T.F_IDLE and d.cmd_request == (0.0, 0.0) and 'no tracking' in d.reason
    d = c.update(1.0, tgt(1.0, state=T.IDLE), (0.5, 0.0), (0, 0, 0))
    assert d.mode == T.F_IDLE and d.cmd_request == (0.0, 0.0) and 'not registered' in d.reason
    d = c.update(5.0, tgt(1.0), (0.5, 0.0), (0, 0, 0))
    assert d.cmd_request == (0.0, 0.0) and 'stale' in d.reason
    d = c.update(5.0, tgt(5.0), None, (0, 0, 0))
    assert d.cmd_request == (0.0, 0.0) and 'servo' in d.reason
    d = c.update(5.0, tgt(5.0), (0.5, 0.1, 4.0), (0, 0, 0))   # stale servo stamp
    assert d.cmd_request == (0.0, 0.0)


def test_fisheye_forwards_servo():
    c = FollowingController()
    d = c.update(0.0, tgt(0.0), (0.7, -0.2, 0.0), (0, 0, 0))
    assert d.mode == T.F_SERVO and d.active_camera == 'fisheye' and d.cmd_request == (0.7, -0.2)
    assert d.local_goal is None


def test_switch_hysteresis_and_dwell():
    c = FollowingController({'min_dwell_time': 1.0})
    # large box (close): stays fisheye
    d = c.update(0.0, tgt(0.0, box=(290, 20, 80, 400)), (0.3, 0, 0.0), (0, 0, 0))
    assert d.active_camera == 'fisheye'
    # small box centred, 3 m away: switch to rgbd
    d = c.update(2.0, tgt(2.0, box=(305, 150, 30, 150), pos=(3.0, 0.0, 0.0)), (0.3, 0, 2.0), (0, 0, 0))
    assert d.active_camera == 'rgbd' and d.camera_switched
    # rgbd: 1.8 m inside the band -> stays rgbd, goal mode, goal 1.2 m short of the target
    d = c.update(3.5, tgt(3.5, camera='rgbd', pos=(1.8, 0.0, 0.0)), None, (1.0, 2.0, math.pi / 2))
    assert d.active_camera == 'rgbd' and d.mode == T.F_GOAL
    gx, gy, gyaw = d.local_goal
    assert gx == pytest.approx(1.0, abs=1e-6) and gy == pytest.approx(2.6, abs=1e-6)
    assert gyaw == pytest.approx(math.pi / 2)
    # closer than 1.5 m -> fisheye
    d = c.update(5.0, tgt(5.0, camera='rgbd', pos=(1.4, 0.0, 0.0)), None, (0, 0, 0))
    assert d.active_camera == 'fisheye'
    # dwell: an immediate small box does not switch back
    d = c.update(5.2, tgt(5.2, box=(305, 150, 30, 150), pos=(3.0, 0, 0)), (0.3, 0, 5.2), (0, 0, 0))
    assert d.active_camera == 'fisheye'


def test_no_switch_to_rgbd_when_target_outside_its_fov():
    c = FollowingController({'min_dwell_time': 0.0})
    # small box far to the right of the fisheye image: bearing ~ -60 deg
    d = c.update(1.0, tgt(1.0, box=(600, 150, 30, 150)), (0.3, -0.5, 1.0), (0, 0, 0))
    assert d.active_camera == 'fisheye'


def test_rgbd_lost_holds_goal_then_searches_toward_last_side_then_gives_up():
    # the paper's search (rotation only)
    c = FollowingController({'min_dwell_time': 0.0, 'give_up_time': 10.0, 'initial_camera': 'rgbd',
                             'search_goto_last_seen': False})
    d = c.update(0.0, tgt(0.0, camera='rgbd', pos=(3.0, 0.5, 0)), None, (0, 0, 0))
    assert d.mode == T.F_GOAL
    goal = d.local_goal
    d = c.update(1.0, tgt(1.0, state=T.REIDENTIFYING, camera='rgbd', box=None, side=T.SIDE_LEFT), None, (0.5, 0, 0))
    # paper: the last known position of the target is the goal (0.5 m short of it, hold_goal_distance)
    assert d.mode == T.F_HOLD_GOAL
    assert math.hypot(d.local_goal[0] - 3.0, d.local_goal[1] - 0.5) == pytest.approx(0.5, abs=1e-6)
    assert math.hypot(goal[0] - 3.0, goal[1] - 0.5) == pytest.approx(1.2, abs=1e-6)
    d = c.update(2.5, tgt(2.5, state=T.SEARCHING, camera='rgbd', box=None, side=T.SIDE_LEFT), None, (0.5, 0, 0))
    assert d.mode == T.F_SEARCH and d.cmd_request[0] == 0.0 and d.cmd_request[1] > 0
    assert d.active_camera == 'fisheye'          # the wide camera searches
    d = c.update(11.0, tgt(11.0, state=T.SEARCHING, camera='fisheye', box=None, side=T.SIDE_LEFT), None, (0.5, 0, 0))
    assert d.mode == T.F_GAVE_UP and d.cmd_request == (0.0, 0.0)


def test_lost_in_front_drives_to_where_it_was_last_seen_then_rotates():
    # the target walks away at 1 m/s straight ahead, then vanishes (behind an obstacle) in front of the robot
    c = FollowingController({'min_dwell_time': 0.0, 'initial_camera': 'rgbd', 'goal_lead_time': 0.0,
                             'search_extrapolation': 1.0})
    for i in range(11):
        t = 0.1 * i
        d = c.update(t, tgt(t, camera='rgbd', pos=(3.0 + t, 0.0, 0.0)), None, (0.0, 0.0, 0.0))
        assert d.mode == T.F_GOAL
    d = c.update(1.5, tgt(1.5, state=T.REIDENTIFYING, camera='rgbd', box=None), None, (0.0, 0.0, 0.0))
    assert d.mode == T.F_HOLD_GOAL                       # the paper's 2 s hold first
    d = c.update(3.5, tgt(3.5, state=T.SEARCHING, camera='rgbd', box=None), None, (0.5, 0.0, 0.0))
    assert d.mode == T.F_SEARCH and d.cmd_request is None
    gx, gy, gyaw = d.local_goal                          # last seen at x = 4.0, moving +x: 1 s extrapolated
    assert gx == pytest.approx(5.0, abs=0.15) and gy == pytest.approx(0.0, abs=0.05)
    assert gyaw == pytest.approx(0.0, abs=0.1)
    assert 'last seen' in d.reason
    # reached: rotate again (no forward speed)
    d = c.update(5.0, tgt(5.0, state=T.SEARCHING, camera='fisheye', box=None), None, (4.8, 0.0, 0.0))
    assert d.mode == T.F_SEARCH and d.local_goal is None and d.cmd_request[0] == 0.0 and d.cmd_request[1] != 0
    # tracked again: following resumes and the search starts afresh next time
    d = c.update(5.5, tgt(5.5, camera='fisheye'), (0.4, 0.1, 5.5), (4.8, 0.0, 0.0))
    assert d.mode == T.F_SERVO


def test_lost_to_the_side_rotates_first_then_drives_to_last_seen():
    c = FollowingController({'lost_grace_time': 0.0, 'search_rotate_time': 4.0})
    # target near the right edge of the fisheye image (bearing ~ -70 deg), ground point known
    box = (600, 150, 30, 200)
    c.update(0.0, tgt(0.0, box=box), (0.2, -0.6, 0.0), (0, 0, 0))
    d = c.update(0.1, tgt(0.1, state=T.REIDENTIFYING, box=None), None, (0, 0, 0))
    assert d.mode == T.F_SEARCH and d.cmd_request[0] == 0.0 and d.cmd_request[1] < 0
    d = c.update(3.9, tgt(3.9, state=T.SEARCHING, box=None), None, (0, 0, 0))
    assert d.local_goal is None and d.cmd_request[1] < 0  # still rotating toward the last side
    d = c.update(4.2, tgt(4.2, state=T.SEARCHING, box=None), None, (0, 0, 0))
    assert d.mode == T.F_SEARCH and d.local_goal is not None and d.local_goal[1] < 0  # to the right
    # the ablation without path planning (servo only) never hands out a search goal
    c = FollowingController({'lost_grace_time': 0.0, 'search_rotate_time': 0.0, 'action_mode': 'servo_only'})
    c.update(0.0, tgt(0.0, box=box), (0.2, -0.6, 0.0), (0, 0, 0))
    d = c.update(2.0, tgt(2.0, state=T.SEARCHING, box=None), None, (0, 0, 0))
    assert d.local_goal is None and d.cmd_request[0] == 0.0


def test_servo_feedforward_adds_the_target_speed_away_from_the_robot():
    for k, expect_more in ((0.0, False), (1.0, True)):
        c = FollowingController({'servo_feedforward': k})
        v = None
        for i in range(10):   # the target box stays put while the robot drives at 1 m/s: target walks away
            t = 0.05 * i
            d = c.update(t, tgt(t, box=(300, 100, 60, 300)), (0.3, 0.0, t), (1.0 * t, 0.0, 0.0))
            v = d.cmd_request[0]
        assert (v > 0.3 + 0.5) == expect_more, (k, v)


def test_fisheye_lost_searches_immediately_after_grace_to_the_right():
    c = FollowingController({'lost_grace_time': 0.2})
    c.update(0.0, tgt(0.0, box=(600, 50, 40, 300)), (0.2, -0.6, 0.0), (0, 0, 0))
    d = c.update(0.1, tgt(0.1, state=T.REIDENTIFYING, box=None), None, (0, 0, 0))
    assert d.cmd_request == (0.2, -0.6)       # grace: keep the last command
    d = c.update(0.4, tgt(0.4, state=T.REIDENTIFYING, box=None), None, (0, 0, 0))
    assert d.mode == T.F_SEARCH and d.cmd_request[0] == 0.0 and d.cmd_request[1] < 0


def test_planner_only_uses_ground_point_on_fisheye():
    c = FollowingController({'action_mode': 'planner_only'})
    # feet at the image centre column, below the horizon
    d = c.update(0.0, tgt(0.0, box=(300, 100, 40, 300)), (0.9, 0.0, 0.0), (0, 0, 0))
    assert d.mode == T.F_GOAL and d.cmd_request is None
    assert d.local_goal[1] == pytest.approx(0.0, abs=1e-6) and d.local_goal[0] > 0


def test_servo_only_forwards_servo_on_rgbd():
    c = FollowingController({'action_mode': 'servo_only', 'initial_camera': 'rgbd'})
    d = c.update(0.0, tgt(0.0, camera='rgbd', pos=(3.0, 0, 0)), (1.0, 0.1, 0.0), (0, 0, 0))
    assert d.mode == T.F_SERVO and d.cmd_request == (1.0, 0.1) and d.local_goal is None


def test_ground_point_geometry():
    # camera 0.9 m high, feet 2 m ahead: equidistant theta = atan(0.9/2)
    f = 262.0
    theta = math.atan2(0.9, 2.0)
    foot_v = 240 + f * theta
    xy = fisheye_ground_point((300, foot_v - 200, 40, 200), W, H, f, 0.9, 0.2)
    assert xy[0] == pytest.approx(2.2, abs=1e-6) and xy[1] == pytest.approx(0.0, abs=1e-6)
    assert fisheye_ground_point((300, 0, 40, 100), W, H, f, 0.9, 0.2) is None   # feet above horizon


def test_static_tfs_optical_rotation():
    from hf_following.static_tfs import sensor_transforms
    cfg = {'robot': {'base_frame': 'base_link'},
           'sensors': {'fisheye': {'frame': 'fisheye_optical_frame', 'xyz': [0.2, 0, 0.9], 'rpy': [0, 0, 0]},
                       'lidar': {'frame': 'livox_frame', 'xyz': [0, 0, 0.55], 'rpy': [0, 0, 0]}}}
    tfs = {child: (xyz, q) for _, child, xyz, q in sensor_transforms(cfg)}
    # optical z axis must be base x: rotate (0,0,1) by q
    import numpy as np
    x, y, z, w = tfs['fisheye_optical_frame'][1]
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    assert np.allclose(R @ [0, 0, 1], [1, 0, 0], atol=1e-9)
    assert np.allclose(R @ [1, 0, 0], [0, -1, 0], atol=1e-9)   # optical x right = base -y
    assert tfs['livox_frame'][1] == pytest.approx((0, 0, 0, 1))


def test_goal_lead_uses_target_velocity():
    c = FollowingController({'initial_camera': 'rgbd', 'goal_lead_time': 1.0})
    # target walks +y at 1 m/s, 3 m ahead; robot static at the origin
    for k in range(5):
        t = 0.1 * k
        d = c.update(t, tgt(t, camera='rgbd', pos=(3.0, 1.0 * t, 0)), None, (0, 0, 0))
    assert d.mode == T.F_GOAL
    # led target at (3, 0.4 + 1.0): goal 1.2 m short of it on the line
    lx, ly = 3.0, 0.4 + 1.0
    L = math.hypot(lx, ly)
    assert d.local_goal[0] == pytest.approx(lx * (L - 1.2) / L, abs=1e-3)
    assert d.local_goal[1] == pytest.approx(ly * (L - 1.2) / L, abs=1e-3)


def test_hold_last_goal_mode():
    c = FollowingController({'initial_camera': 'rgbd', 'hold_goal_mode': 'last'})
    d = c.update(0.0, tgt(0.0, camera='rgbd', pos=(3.0, 0.5, 0)), None, (0, 0, 0))
    goal = d.local_goal
    d = c.update(1.0, tgt(1.0, state=T.REIDENTIFYING, camera='rgbd', box=None), None, (0.5, 0, 0))
    assert d.mode == T.F_HOLD_GOAL and d.local_goal == goal


def _drive(c, t0, t1, servo_v, planner_v, dt=0.05):
    """Controller cycles with a planner that outputs planner_v whatever the servo asks; the decisions."""
    out, t = [], t0
    while t < t1 - 1e-9:
        d = c.update(t, tgt(t), (servo_v, 0.0, t), (0, 0, 0))
        out.append((round(t, 3), d))
        c.planner_feedback(t, planner_v)
        t += dt
    return out


def test_a_servo_request_the_planner_keeps_cutting_becomes_a_local_goal_then_the_servo_again():
    c = FollowingController({'servo_feedforward': 0.0, 'servo_blocked_time': 0.3})
    ds = _drive(c, 0.0, 0.30, 0.8, 0.1)              # blocked, but not yet for servo_blocked_time
    assert all(d.mode == T.F_SERVO for _, d in ds)
    ds = _drive(c, 0.30, 1.0, 0.8, 0.1)
    t_goal = min(t for t, d in ds if d.mode == T.F_GOAL)
    assert t_goal <= 0.35
    goal = [d for t, d in ds if d.mode == T.F_GOAL][0]
    assert goal.active_camera == 'fisheye' and goal.cmd_request is None and 'servo blocked' in goal.reason
    assert goal.local_goal[0] > 0 and goal.local_goal[1] == pytest.approx(0.0, abs=0.05)   # toward the target
    ds = _drive(c, 1.0, t_goal + 1.5 - 0.01, 0.8, 0.8)  # the fallback lasts servo_fallback_time
    assert all(d.mode == T.F_GOAL for _, d in ds)
    ds = _drive(c, t_goal + 1.5 + 0.01, t_goal + 3.0, 0.8, 0.75)   # free again: the servo drives
    assert all(d.mode == T.F_SERVO for _, d in ds)


def test_no_fallback_when_the_planner_follows_the_servo_or_it_is_off_or_the_request_is_slow():
    on = {'servo_blocked_time': 0.3}
    for cfg, servo_v, planner_v in ((on, 0.8, 0.6),                          # output >= half the request
                                    ({}, 0.8, 0.0),                          # off (default): the paper
                                    (on, 0.2, 0.0)):                         # slow request (< min_v)
        c = FollowingController(dict(cfg, servo_feedforward=0.0))
        assert all(d.mode == T.F_SERVO for _, d in _drive(c, 0.0, 3.0, servo_v, planner_v)), cfg
    # servo_only (w/o path planning) and planner_only ablations are not changed
    c = FollowingController({'action_mode': 'servo_only', 'servo_feedforward': 0.0, 'servo_blocked_time': 0.3})
    assert all(d.mode == T.F_SERVO for _, d in _drive(c, 0.0, 3.0, 0.8, 0.0))


def test_target_velocity_is_a_line_fit_robust_to_depth_noise_repeats_and_track_jumps():
    """The search drives to the last-seen position extrapolated by this velocity: a finite difference of
    noisy frames (depth noise 5 cm at 15 Hz = +-1.5 m/s) sent it behind walls."""
    import numpy as np
    rng = np.random.default_rng(0)
    c = FollowingController({'initial_camera': 'rgbd'})
    t = 0.0
    for k in range(30):                      # 2 s at 15 Hz, walking -x at 1 m/s, 5 cm noise
        t = k / 15.0
        pos = (4.0 - 1.0 * t + rng.normal(0, 0.05), 0.5 + rng.normal(0, 0.05), 0)
        for rep in range(2):                 # the controller (20+ Hz) sees each frame more than once
            c.update(t + 0.02 * rep, tgt(t, camera='rgbd', pos=pos), None, (0, 0, 0))
    vx, vy = c._tgt_vel
    assert vx == pytest.approx(-1.0, abs=0.15) and vy == pytest.approx(0.0, abs=0.15), c._tgt_vel
    # another track 3 m away: a jump, not a 45 m/s walk; the line restarts there
    c.update(t + 1 / 15.0, tgt(t + 1 / 15.0, camera='rgbd', pos=(1.0, 3.0, 0)), None, (0, 0, 0))
    assert c._tgt_vel == (0.0, 0.0)


def test_a_provisional_association_is_followed_but_not_remembered_for_the_search():
    c = FollowingController({'initial_camera': 'rgbd'})
    for k in range(15):                                  # the target walks +x, 3 m ahead, tracked
        t = k / 15.0
        c.update(t, tgt(t, camera='rgbd', pos=(3.0 + t, 0.0, 0)), None, (0, 0, 0))
    memory = c._tgt_odom[1:], c._tgt_vel
    t = 1.0
    p = tgt(t, camera='rgbd', pos=(2.5, -0.6, 0))          # a hand-over by bearing to someone else, unchecked
    p.provisional = True
    d = c.update(t, p, None, (0, 0, 0))
    assert d.mode == T.F_GOAL and d.local_goal[1] < 0      # acted on: the goal goes toward it
    assert (c._tgt_odom[1:], c._tgt_vel) == memory         # but the last-seen memory is the target's
    assert c._last_seen_position(t + 0.5)[0] > 3.5


def test_rviz_text_says_when_the_target_is_provisional():
    from types import SimpleNamespace
    pytest.importorskip('rospy', reason='hf_following.viz is a node module: it needs rospy (ROS Python)')
    from hf_following.viz import describe
    info = tgt(0.0)
    assert 'provisional' not in describe(info, None)
    info.provisional = True
    assert 'provisional' in describe(info, None)
    follow = SimpleNamespace(mode=T.F_SERVO, active_camera='fisheye', action_mode='both', reason='servo on fisheye')
    assert 'servo [fisheye, both]' in describe(info, follow)


def test_a_provisional_association_that_lasts_is_remembered_anyway():
    """w/o torso with no face in view the appearance check cannot run: the memory must not freeze."""
    c = FollowingController({'initial_camera': 'rgbd'})
    t = 0.0
    for k in range(40):                                  # 2.6 s provisional, walking +x
        t = k / 15.0
        p = tgt(t, camera='rgbd', pos=(3.0, 0.0, 0))
        p.provisional = True
        c.update(t, p, None, (0, 0, 0))
    assert c._tgt_odom is not None and c._tgt_odom[0] >= 1.0


def test_min_dwell_keeps_rgbd_while_its_first_frame_is_awaited():
    # after the switch the tracker has no rgbd frame yet: the fisheye target comes once more; the dwell time
    # keeps the rgbd camera (the search command of that cycle is one frame long)
    c = FollowingController({'min_dwell_time': 0.5})
    d = c.update(0.0, tgt(0.0, box=(300, 200, 30, 90)), (0.5, 0.05, 0.0), (0, 0, 0))
    assert d.camera_switched and d.active_camera == 'rgbd'
    d = c.update(0.05, tgt(0.05, box=(300, 200, 30, 90)), (0.5, 0.05, 0.05), (0, 0, 0))
    assert d.active_camera == 'rgbd'
    d = c.update(0.1, tgt(0.1, camera='rgbd', pos=(3.0, 0.0, 0.0)), None, (0, 0, 0))
    assert d.mode == T.F_GOAL and d.active_camera == 'rgbd'


def test_target_position_is_taken_at_the_pose_of_its_image_not_of_now():
    # the image was taken at the origin facing +x, the target 3 m ahead; the robot has since turned 0.5 rad
    # and moved 0.2 m: the goal must still lie on the line to (3, 0) in odom, not 3 m along the new heading
    now_pose, image_pose = (0.2, 0.0, 0.5), (0.0, 0.0, 0.0)
    c = FollowingController({'initial_camera': 'rgbd', 'goal_lead_time': 0.0, 'follow_distance': 1.0})
    d = c.update(0.1, tgt(0.0, camera='rgbd', pos=(3.0, 0.0, 0)), None, now_pose, image_pose)
    assert d.mode == T.F_GOAL
    assert d.local_goal[0] == pytest.approx(0.2 + 1.8, abs=1e-6) and d.local_goal[1] == pytest.approx(0.0, abs=1e-6)
    assert d.target_distance == pytest.approx(2.8, abs=1e-6)
    # without the image's pose (None) the position is taken in base_link of now, as before
    c = FollowingController({'initial_camera': 'rgbd', 'goal_lead_time': 0.0, 'follow_distance': 1.0})
    d = c.update(0.1, tgt(0.0, camera='rgbd', pos=(3.0, 0.0, 0)), None, now_pose, None)
    assert d.local_goal[0] == pytest.approx(0.2 + 2.0 * math.cos(0.5), abs=1e-6)
    assert d.local_goal[1] == pytest.approx(2.0 * math.sin(0.5), abs=1e-6)


def test_state_machine_names_each_cycle():
    from hf_following.controller import State
    c = FollowingController({'min_dwell_time': 0.0, 'give_up_time': 3.0, 'search_goto_last_seen': False})
    assert set(c._HANDLERS) == set(State)                       # one handler per state
    c.update(0.0, None)
    assert c.state == State.WAITING
    c.update(0.1, tgt(0.1, state=T.REGISTERING))
    assert c.state == State.REGISTERING
    c.update(0.2, tgt(0.2, box=(290, 20, 80, 400)), (0.3, 0.0, 0.2), (0, 0, 0))
    assert c.state == State.FOLLOW_SERVO
    c.update(0.3, tgt(0.3, state=T.REIDENTIFYING), None, (0, 0, 0))
    assert c.state == State.LOST_GRACE                          # fisheye, lost 0.1 s
    d = c.update(1.0, tgt(1.0, state=T.REIDENTIFYING), None, (0, 0, 0))
    assert c.state == State.SEARCH_ROTATE and d.mode == T.F_SEARCH and d.cmd_request[0] == 0.0
    d = c.update(4.0, tgt(4.0, state=T.REIDENTIFYING), None, (0, 0, 0))
    assert c.state == State.GAVE_UP and d.mode == T.F_GAVE_UP
    # small centred box, 3 m away: the switch cycle, then goals on rgbd; lost there: the goal is held
    c.update(5.0, tgt(5.0, box=(305, 150, 30, 150), pos=(3.0, 0.0, 0.0)), (0.3, 0.0, 5.0), (0, 0, 0))
    assert c.state == State.SWITCH_CAMERA and c.active_camera == 'rgbd'
    c.update(5.1, tgt(5.1, camera='rgbd', pos=(3.0, 0.0, 0.0)), None, (0, 0, 0))
    assert c.state == State.FOLLOW_GOAL
    d = c.update(5.5, tgt(5.5, state=T.REIDENTIFYING, camera='rgbd'), None, (0, 0, 0))
    assert c.state == State.HOLD_GOAL and d.mode == T.F_HOLD_GOAL and d.local_goal is not None


def test_search_rotates_toward_the_predicted_position_not_the_side_last_seen():
    """A brisk target crossing from right to left, last seen just right of the heading at 1.5 m/s: by the time
    the search starts it is on the left; the paper's rule (the side last seen) turns the long way round."""
    for toward, sign in ((True, 1.0), (False, -1.0)):
        c = FollowingController({'lost_grace_time': 0.0, 'search_goto_last_seen': False,
                                 'search_toward_prediction': toward})
        for i in range(11):
            t = 0.1 * i
            y = -1.5 + 1.5 * t                   # ends at y = 0, x = 1.5 m: last bearing slightly right
            c.update(t, tgt(t, box=(400, 50, 40, 300), pos=(1.5, y - 0.05, 0.0)), (0.2, -0.3, t), (0, 0, 0))
        d = c.update(1.6, tgt(1.6, state=T.REIDENTIFYING, box=None, side=T.SIDE_RIGHT), None, (0, 0, 0))
        assert d.mode == T.F_SEARCH and d.cmd_request[0] == 0.0
        assert math.copysign(1.0, d.cmd_request[1]) == sign, (toward, d)
        # the direction is kept while the robot turns (the prediction's bearing changes sign on the way)
        d = c.update(1.7, tgt(1.7, state=T.REIDENTIFYING, box=None, side=T.SIDE_RIGHT), None, (0, 0, 1.2))
        assert math.copysign(1.0, d.cmd_request[1]) == sign
