"""pytest: the Python module hf_local_planner.planner_core (no ROS master, no /work/shared).

Needs `catkin build hf_local_planner` (the module is compiled into the devel space).
"""
import math

import numpy as np
import pytest

from hf_local_planner import planner_core, robot_params


def wall(x, y0=-3.0, y1=3.0, step=0.05):
    ys = np.arange(y0, y1 + 1e-9, step)
    return np.stack([np.full_like(ys, x), ys], axis=1)


def test_defaults_match_robot_yaml():
    d = planner_core.defaults()
    for k, v in robot_params().items():
        assert d[k] == pytest.approx(v), k
    assert d['mode'] == 'safer'
    names = [n for n, *_ in planner_core.param_docs()]
    assert set(names) == set(d)


def test_bad_params_raise_with_suggestion():
    with pytest.raises(ValueError, match="did you mean 'safety_margin'"):
        planner_core.Planner({'safety_margn': 0.3})
    with pytest.raises(ValueError, match='max_v'):
        planner_core.Planner({'max_v': -1.0})
    with pytest.raises(ValueError, match='mode'):
        planner_core.Planner({'mode': 'fast'})
    with pytest.raises(ValueError):
        planner_core.Planner({'emergency_stop': 'yes'})


def test_free_space_passes_request_and_reports_status():
    p = planner_core.Planner(robot_params())
    v, w, st = p.plan((0, 0, 0), (1.0, 0.1), ('velocity', 1.0, 0.1), np.zeros((0, 2)), now=5.0)
    assert (v, w) == pytest.approx((1.0, 0.1))
    for key in ('intervened', 'emergency_stop', 'admissible', 'min_clearance', 'reason', 'sampled'):
        assert key in st
    assert st['admissible'] and not st['intervened'] and not st['emergency_stop']
    assert st['sampled'] >= 500


def test_wall_ahead_slows_and_counts_interventions():
    p = planner_core.Planner()
    pts = wall(0.8)  # braking from 1 m/s needs 0.3 m beyond the margin, 0.24 m left
    v, w, st = p.plan((0, 0, 0), (1.0, 0.0), {'v': 1.0, 'omega': 0.0}, pts, now=0.0)
    assert v < 1.0
    assert st['intervened'] and p.interventions == 1 and not st['emergency_stop']
    # dynamic window: at most max_dec * period slower
    assert v >= 1.0 - 2.0 * 0.05 - 1e-9


def test_goal_request_and_goal_reached():
    p = planner_core.Planner()
    v, w, st = p.plan((0, 0, 0), (0.5, 0.0), ('goal', 4.0, 1.0), np.zeros((0, 2)), now=0.0)
    assert st['mode_name'] == 'goal' and v > 0 and w > 0
    v, w, st = p.plan((4.0, 1.0, 0), (0.0, 0.0), {'x': 4.02, 'y': 1.0, 'yaw': 0.0}, np.zeros((0, 2)), now=0.0)
    assert v == 0.0 and st['reason'] == 'goal reached'


def test_missing_or_stale_data_stops():
    p = planner_core.Planner()
    v, w, st = p.plan((0, 0, 0), (1.0, 0.0), ('velocity', 1.0, 0.0), None, now=1.0)
    assert (v, w) == (0.0, 0.0) and st['emergency_stop'] and 'no obstacle data' in st['reason']
    v, w, st = p.plan((0, 0, 0), (1.0, 0.0), ('velocity', 1.0, 0.0), np.zeros((0, 2)), now=1.0, obstacles_stamp=0.0)
    assert (v, w) == (0.0, 0.0) and 'stale' in st['reason']
    v, w, st = p.plan((0, 0, 0), (1.0, 0.0), ('velocity', 1.0, 0.0), np.zeros((0, 2)), now=1.0, odom_stamp=0.5)
    assert (v, w) == (0.0, 0.0) and 'odometry stale' in st['reason']
    # stale request: brake at the deceleration limit (not an e-stop)
    v, w, st = p.plan((0, 0, 0), (1.0, 0.0), ('velocity', 1.0, 0.0), np.zeros((0, 2)), now=1.0, request_stamp=0.0)
    assert v == pytest.approx(0.9) and not st['emergency_stop']


def test_nan_inputs_are_rejected_safely():
    p = planner_core.Planner()
    v, w, st = p.plan((0, 0, 0), (1.0, 0.0), ('velocity', float('nan'), 0.0), np.zeros((0, 2)), now=0.0)
    assert v == pytest.approx(0.9) and 'rejected' in st['reason']
    v, w, st = p.plan((0, 0, 0), (1.0, 0.0), ('goal', float('inf'), 0.0), np.zeros((0, 2)), now=0.0)
    assert v == pytest.approx(0.9) and 'rejected goal' in st['reason']
    v, w, st = p.plan((float('nan'), 0, 0), (1.0, 0.0), ('velocity', 1.0, 0.0), np.zeros((0, 2)), now=0.0)
    assert (v, w) == (0.0, 0.0) and st['emergency_stop']
    pts = np.array([[np.nan, 1.0], [2.0, 0.0, ], [np.inf, 0.0]])
    p.plan((0, 0, 0), (0.0, 0.0), None, pts, now=0.0)
    assert p.dropped_points == 2


def test_bad_shapes_and_requests_raise():
    p = planner_core.Planner()
    with pytest.raises(ValueError):
        p.plan((0, 0, 0), (0, 0), ('velocity', 1.0, 0.0), np.zeros((5, 4)), now=0.0)
    with pytest.raises(ValueError):
        p.plan((0, 0, 0), (0, 0), ('fly', 1.0, 0.0), np.zeros((0, 2)), now=0.0)
    with pytest.raises(ValueError):
        p.plan((0, 0, 0), (0, 0), {'v': 1.0, 'x': 2.0}, np.zeros((0, 2)), now=0.0)
    with pytest.raises(ValueError):
        p.plan((0, 0), (0, 0), None, np.zeros((0, 2)), now=0.0)


def test_nx3_points_accepted_z_ignored():
    p = planner_core.Planner()
    pts3 = np.concatenate([wall(0.9), np.full((len(wall(0.9)), 1), 7.0)], axis=1)
    a = p.plan((0, 0, 0), (1.0, 0.0), ('velocity', 1.0, 0.0), pts3, now=0.0)
    b = planner_core.Planner().plan((0, 0, 0), (1.0, 0.0), ('velocity', 1.0, 0.0), wall(0.9), now=0.0)
    assert a[:2] == pytest.approx(b[:2])


def test_passthrough_ablation_keeps_estop():
    p = planner_core.Planner({'mode': 'passthrough'})
    v, w, st = p.plan((0, 0, 0), (1.0, 0.0), ('velocity', 1.6, 0.0), wall(1.5), now=0.0)
    assert v == pytest.approx(1.06) and st['mode_name'] == 'passthrough'
    v, w, st = p.plan((0, 0, 0), (0.5, 0.0), ('velocity', 0.5, 0.0), np.array([[0.35, 0.0]]), now=0.0)
    assert (v, w) == (0.0, 0.0) and st['emergency_stop']
    q = planner_core.Planner({'mode': 'passthrough', 'emergency_stop': False})
    v, w, st = q.plan((0, 0, 0), (0.5, 0.0), ('velocity', 0.5, 0.0), np.array([[0.35, 0.0]]), now=0.0)
    assert v == pytest.approx(0.5) and not st['emergency_stop']


def test_closed_loop_with_python_kinematics():
    """The harness's pattern: step a unicycle with the planner's command; never collide."""
    p = planner_core.Planner({'goal_max_v': 1.0})
    pillars = [(2.5, 0.1, 0.2), (4.5, -0.6, 0.2)]
    ang = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    pts = np.concatenate([np.stack([cx + r * np.cos(ang), cy + r * np.sin(ang)], 1) for cx, cy, r in pillars])
    x = y = yaw = v = w = 0.0
    dt = 0.05
    min_clear = 1e9
    for k in range(300):
        t = k * dt
        cv, cw, st = p.plan((x, y, yaw), (v, w), ('goal', 7.0, 0.0), pts, now=t)
        assert abs(cv - v) <= 2.0 * dt + 1e-9 and abs(cw - w) <= 3.0 * dt + 1e-9
        v, w = cv, cw
        x += v * dt * math.cos(yaw + 0.5 * w * dt)
        y += v * dt * math.sin(yaw + 0.5 * w * dt)
        yaw += w * dt
        min_clear = min(min_clear, min(math.hypot(x - cx, y - cy) - r for cx, cy, r in pillars) - 0.3)
    assert min_clear >= 0.25 - 0.02
    assert math.hypot(x - 7.0, y) < 0.3


def test_scenarios_from_python():
    names = planner_core.scenario_names()
    assert 'person_velocity' in names
    r = planner_core.run_scenario('doorway_goal')
    assert r['collisions'] == 0 and r['success'] and r['min_clearance'] >= 0.25
    with pytest.raises(ValueError):
        planner_core.run_scenario('nope')


def test_rollouts_recorded_on_request():
    p = planner_core.Planner()
    p.plan((0, 0, 0), (0.5, 0.0), ('velocity', 0.5, 0.0), wall(2.0), now=0.0)
    assert p.rollouts() == []
    p.set_record_rollouts(True)
    p.plan((0, 0, 0), (0.5, 0.0), ('velocity', 0.5, 0.0), wall(2.0), now=0.0)
    r = p.rollouts()
    assert len(r) >= 500 and r[0][4].shape[1] == 2
    assert 0 <= p.chosen_rollout < len(r)


def _follow_walking_person(px0, robot_v0, v_person=1.2, duration=6.0):
    """Goal 1.2 m short of a person (r = 0.25 m, lidar points on its surface) walking away along x;
    unicycle base at the acceleration limits. Returns (stall cycles, min clearance, final x)."""
    p = planner_core.Planner({'goal_max_v': 1.2})
    x = y = yaw = 0.0
    v, w, dt = robot_v0, 0.0, 0.05
    ang = np.linspace(0.0, 2.0 * np.pi, 32, endpoint=False)
    stall, min_clear = 0, math.inf
    for k in range(int(duration / dt)):
        t = k * dt
        px = px0 + v_person * t
        pts = np.stack([px + 0.25 * np.cos(ang), 0.25 * np.sin(ang)], axis=1)
        gx = px - 1.2
        cv, cw, st = p.plan(pose=(x, y, yaw), velocity=(v, w), request=('goal', gx, 0.0), obstacles=pts, now=t)
        assert not st['emergency_stop'], st['reason']
        if cv < 0.05 and gx - x > 0.3:
            stall += 1
        v = min(max(cv, v - 2.0 * dt), v + 1.2 * dt)
        w = cw
        x += v * math.cos(yaw) * dt
        y += v * math.sin(yaw) * dt
        yaw += w * dt
        min_clear = min(min_clear, math.hypot(px - x, y) - 0.25 - 0.3)
    return stall, min_clear, x


@pytest.mark.parametrize('px0,robot_v0', [(1.5, 0.0), (2.0, 0.0), (1.2, 1.2), (1.4, 1.2)])
def test_goal_behind_walking_person_does_not_stall(px0, robot_v0):
    stall, min_clear, x = _follow_walking_person(px0, robot_v0)
    assert stall == 0
    assert min_clear >= 0.25 - 1e-3   # the person keeps the full margin (no soft treatment)
    assert x > 4.0                    # kept following (the person walked 7.2 m)


def _two_door_wall(x=2.5, near=(-0.75, 0.75), far=(2.5, 4.0), step=0.05):
    ys = np.arange(-6.0, 6.0 + 1e-9, step)
    keep = ~(((ys > near[0]) & (ys < near[1])) | ((ys > far[0]) & (ys < far[1])))
    return np.stack([np.full(keep.sum(), x), ys[keep]], axis=1)


def _person(cx, cy, r=0.25, n=32):
    a = np.linspace(0, 2 * math.pi, n, endpoint=False)
    return np.stack([cx + r * np.cos(a), cy + r * np.sin(a)], axis=1)


def _drive(planner, pts, people, t0=0.0, seconds=1.0, dt=0.05):
    """Kinematic loop toward ('goal', 6, 0); returns the final (x, y, yaw) and the last status."""
    x = y = yaw = v = w = 0.0
    st = None
    for k in range(int(round(seconds / dt))):
        v, w, st = planner.plan((x, y, yaw), (v, w), ('goal', 6.0, 0.0), pts, now=t0 + k * dt, people=people)
        x, y, yaw = x + v * math.cos(yaw) * dt, y + v * math.sin(yaw) * dt, yaw + w * dt
    return (x, y, yaw), st


def test_people_in_the_doorway_do_not_close_it_in_the_navigation_function():
    """A person in the near door: as furniture the robot turns toward the far door (left); told it is a
    person (nav_people_radius) it keeps heading for the near door. Stale people and radius 0 change
    nothing; bad shapes raise."""
    pts = np.concatenate([_two_door_wall(), _person(2.5, 0.0)])
    (x, y, yaw), st = _drive(planner_core.Planner({'nav_people_radius': 0.5}), pts, None)
    assert st['people'] == 0 and y > 0.15 and yaw > 0.4                # turning to the far door
    aware = planner_core.Planner({'nav_people_radius': 0.5})
    (x, y, yaw), st = _drive(aware, pts, [[2.5, 0.0]])
    assert st['people'] == 1 and abs(y) < 0.05 and abs(yaw) < 0.1      # straight at the near door
    assert aware.people_count == 1
    # people given once and never again are stale after obstacle_timeout (0.5 s): furniture again
    stale = planner_core.Planner({'nav_people_radius': 0.5})
    stale.set_people([[2.5, 0.0]], 0.0)
    (x, y, yaw), st = _drive(stale, pts, None, t0=1.0)
    assert st['people'] == 0 and y > 0.15
    (x, y, yaw), st = _drive(planner_core.Planner({'nav_people_radius': 0.0}), pts, [[2.5, 0.0]])
    assert st['people'] == 0 and y > 0.15
    # a person at the goal is the followed target: not set aside, the robot stops short of them
    at_goal = planner_core.Planner({'nav_people_radius': 0.5})
    _, _, st = at_goal.plan((0, 0, 0), (0.0, 0.0), ('goal', 3.0, 0.0), pts, now=1.0, people=[[2.5, 0.0]])
    assert st['people'] == 0
    with pytest.raises(ValueError, match='people'):
        aware.set_people(np.zeros((2, 3)), 1.0)
    aware.set_people(None, 1.0)
    assert aware.people_count == 0
    with pytest.raises(ValueError, match='nav_people_cost'):
        planner_core.Planner({'nav_people_cost': 0.5})
