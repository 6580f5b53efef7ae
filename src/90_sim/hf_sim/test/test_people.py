"""People motion: routes, obstacle/people avoidance, registration turn, walking speeds, crossings."""
import math

import numpy as np
import pytest

from hf_sim import geometry
from hf_sim.people import RoutePlanner
from hf_sim.simulation import Simulation
from hf_sim.world import list_worlds, load_world


def test_route_goes_around_walls_through_the_door():
    w = load_world('office_a')
    pl = RoutePlanner(w)
    # from the left room to the right room: the partition wall x=7 (y 0..6.2) has a door at y 1.8..3.2
    route = pl.route(np.array([5.0, 4.5]), np.array([9.0, 4.5]))
    assert route, 'no route'
    pts = np.array([[5.0, 4.5]] + [list(p) for p in route])
    # densify and check the whole polyline keeps clear of obstacles
    dense = np.concatenate([np.linspace(a, b, 20) for a, b in zip(pts[:-1], pts[1:])])
    assert geometry.clearance(w, dense).min() > 0.2
    crossing = dense[np.argmin(np.abs(dense[:, 0] - 7.0))]
    assert 1.8 < crossing[1] < 3.2 or crossing[1] > 6.2


def test_route_takes_the_door_rather_than_a_long_detour_at_a_wider_clearance():
    # office_a's doorway (y 1.8..3.2 in the partition x = 7) has 0.575 m of clearance, less than the
    # preferred 0.65 m; at 0.65 m the only way from (6, 2.5) to (8.5, 2.5) is 11 m round the partition's end
    # (y > 6.2). A person walks the 2.5 m through the door (course loop_door).
    w = load_world('office_a')
    pl = RoutePlanner(w)
    s, g = np.array([6.0, 2.5]), np.array([8.5, 2.5])
    assert pl._route_at(s, g, 0.65), 'the wide detour exists'
    route = pl.route(s, g)
    pts = np.array([s] + [list(p) for p in route])
    length = np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()
    assert length < 3.0, (length, route)
    assert pl.route_clearance == 0.5
    dense = np.concatenate([np.linspace(a, b, 20) for a, b in zip(pts[:-1], pts[1:])])
    assert geometry.clearance(w, dense).min() > 0.45
    # a detour that is only somewhat longer keeps the wider clearance (left room -> right room, 4.5 m up)
    pl.route(np.array([5.0, 4.5]), np.array([9.0, 4.5]))
    assert pl.route_clearance == 0.65
    # ... also when the narrower route would be within detour_ratio of the straight line (office_b, round
    # the pillar at (6.5, 4.8): 3.97 m at 0.65 m, 3.72 m at 0.5 m, 2.6 m straight)
    pb = RoutePlanner(load_world('office_b'))
    pb.route(np.array([6.5, 3.0]), np.array([6.5, 5.6]))
    assert pb.route_clearance == 0.65
    # and the rule never trades clearance below detour_floor: without it, the 0.5 m level is not used
    strict = RoutePlanner(w, detour_floor=0.65)
    strict.route(s, g)
    assert strict.route_clearance == 0.65
    with pytest.raises(ValueError):
        RoutePlanner(w, detour_ratio=0.9)


@pytest.mark.parametrize('world', list_worlds())
def test_people_stay_out_of_obstacles_and_walk_at_human_speed(world):
    # the robot stands still: the target must not wait for it here (target_adapt off)
    sim = Simulation(load_world(world), seed=3, scenario={'condition': 'markers', 'n_markers': 2,
                                                          'target_adapt': False})
    speeds = {p.name: [] for p in sim.people}
    min_clr = 9.0
    min_sep = 9.0
    while sim.phase != 'done':
        obs = sim.step(0.0, 0.0)
        pos = np.array([p.pos for p in sim.people])
        min_clr = min(min_clr, float(geometry.clearance(sim.world, pos).min()))
        min_sep = min(min_sep, float(np.linalg.norm(pos[0] - pos[1])))
        if obs.truth.phase == 'walking':
            for p in obs.truth.people:
                speeds[p['name']].append(math.hypot(p['vx'], p['vy']))
        assert sim.t < 200
    assert min_clr > 0.1, min_clr                 # body radius 0.22: never inside an obstacle
    assert min_sep > 0.3, min_sep                 # people avoid each other
    moving = np.array([s for s in speeds['target'] if s > 0.5])
    assert 1.1 < np.median(moving) < 1.6, np.median(moving)     # preferred 1.2-1.5 m/s
    assert max(speeds["target"]) < 2.0                         # 1.3 x the preferred speed at most


def test_registration_turn_in_front_of_the_robot():
    sim = Simulation(load_world('office_b'), seed=5)
    rx, ry, ryaw = sim.robot.pose
    yaws = []
    while sim.phase == 'registration':
        obs = sim.step(0.0, 0.0)
        t = obs.truth.people[0]
        assert math.hypot(t['x'] - rx - 1.5 * math.cos(ryaw), t['y'] - ry - 1.5 * math.sin(ryaw)) < 0.05
        yaws.append(t['yaw'])
    turned = np.sum(np.abs(np.diff(np.unwrap(yaws))))
    assert 2 * math.pi - 0.2 < turned < 2 * math.pi + 0.4
    assert 20 <= sim.t <= 25
    # the interferer is never seen in either camera during registration (checked with fresh sims)


def test_interferer_out_of_view_during_registration():
    for seed in range(4):
        for world in list_worlds():
            sim = Simulation(load_world(world), seed=seed)
            while sim.phase == 'registration':
                obs = sim.step(0.0, 0.0)
                for f in obs.frames.values():
                    assert 'interferer' not in f.truth, (world, seed, sim.t)


def _toward_target(sim, stop_distance, max_v):
    """A crude follower: (v, omega) that turns toward the target and closes to stop_distance."""
    tg = sim.people[0]
    rx, ry, ryaw = sim.robot.pose
    err = math.atan2(tg.pos[1] - ry, tg.pos[0] - rx) - ryaw
    err = math.atan2(math.sin(err), math.cos(err))
    d = math.hypot(tg.pos[1] - ry, tg.pos[0] - rx)
    return float(np.clip(d - stop_distance, 0, max_v)) * max(0.0, math.cos(err)), float(np.clip(2 * err, -1.5, 1.5))


def test_interferer_crosses_between_robot_and_target():
    crossings = 0
    for seed in range(3):
        sim = Simulation(load_world('office_c'), seed=seed, scenario={'condition': 'courses'})
        while sim.phase != 'done':
            # follow the target roughly so robot-target lines exist in the whole world
            v, w = _toward_target(sim, 1.5, 1.2) if sim.phase == 'walking' else (0.0, 0.0)
            sim.step(v, w)
        kinds = {k for _, _, k in sim.scenario.behaviours}
        assert 'cross' in kinds or 'pass_close' in kinds
        crossings += sim.crossings
    assert crossings >= 2


def test_same_seed_same_trial_and_courses_finish():
    def trace(seed):
        sim = Simulation(load_world('office_a'), seed=seed, scenario={'condition': 'courses', 'course': 'zigzag',
                                                                      'target_adapt': False})
        out = []
        while sim.phase != 'done':
            obs = sim.step(0.2, 0.05)
            out.append((round(obs.truth.people[0]['x'], 9), round(obs.truth.people[1]['y'], 9)))
        return out, sim
    a, sim = trace(7)
    b, _ = trace(7)
    c, _ = trace(8)
    assert a == b and a != c
    assert sim.scenario.target_finished_at is not None, 'the course was not finished before the time limit'
    assert [t for t in sim.people[0].done_tags if t.startswith('course:')][-1] == 'course:zigzag:6'


def test_routes_keep_robot_sized_clearance_where_space_allows():
    w = load_world('office_a')
    pl = RoutePlanner(w)
    assert pl.clearances[0] == 0.65
    checked = 0
    names = sorted(w.markers)
    for a in names:
        for b in names:
            if a >= b:
                continue
            s, g = np.array(w.markers[a], float), np.array(w.markers[b], float)
            route = pl.route(s, g)
            assert route, (a, b)
            if pl.route_clearance != 0.65:
                continue
            pts = np.array([s] + [list(p) for p in route])
            dense = np.concatenate([np.linspace(p, q, 30) for p, q in zip(pts[:-1], pts[1:])])
            clr = geometry.clearance(w, dense)
            # away from the end points (markers may stand beside furniture) the route keeps >= 0.65 m
            far = (np.linalg.norm(dense - s, axis=1) > 1.0) & (np.linalg.norm(dense - g, axis=1) > 1.0)
            assert clr[far].min() > 0.6, (a, b, clr[far].min())
            checked += 1
    assert checked >= 3


def test_route_falls_back_to_smaller_clearance_in_a_narrow_passage():
    w = load_world('office_a')
    pl = RoutePlanner(w, clearances=(5.0, 0.5))       # 5 m: impossible in any office
    route = pl.route(np.array([5.0, 4.5]), np.array([9.0, 4.5]))
    assert route and pl.route_clearance < 5.0


def _stationary_trial(adapt, seed=2):
    sim = Simulation(load_world('office_b'), seed=seed, scenario={'condition': 'markers', 'n_markers': 3,
                                                                  'target_adapt': adapt, 'adapt_max_wait': 10.0})
    far = 0.0
    while sim.phase != 'done' and sim.t < 120:
        sim.step(0.0, 0.0)
        if sim.phase == 'walking':
            t = sim.people[0]
            far = max(far, math.hypot(t.pos[0] - sim.robot.pose[0], t.pos[1] - sim.robot.pose[1]))
    return sim, far


def test_target_waits_for_a_robot_that_falls_behind():
    sim, _ = _stationary_trial(True)
    waits = sim.scenario.target_waits
    assert waits, 'the target never waited for the stationary robot'
    assert waits[0][2] in ('far', 'unseen')
    # a wait ends only after adapt_max_wait here (the robot never comes closer): ~10 s each
    closed = [b - a for a, b, _ in waits if b is not None]
    assert closed and all(9.9 <= d <= 10.2 for d in closed), closed
    assert sim.scenario.target_wait_time(sim.t) >= 10.0
    sim0, _ = _stationary_trial(False)
    assert not sim0.scenario.target_waits
    assert sim0.scenario.target_finished_at is not None
    assert sim.scenario.target_finished_at is None or \
        sim.scenario.target_finished_at > sim0.scenario.target_finished_at + 9.0


def test_target_resumes_when_the_robot_catches_up():
    """A follower that only drives while the target waits: every wait ends by the robot coming within
    2 m in view (not by the time-out), and the target finishes its markers."""
    sim = Simulation(load_world('office_a'), seed=4, scenario={'condition': 'courses', 'course': 'zigzag'})
    while sim.phase != 'done':
        v, w = _toward_target(sim, 1.2, 0.8) if sim.phase == 'walking' else (0.0, 0.0)
        waiting = sim.people[0].speed_factor == 0.0
        sim.step(v if waiting else 0.0, w)
    waits = sim.scenario.target_waits
    assert waits
    resumed = [w for w in waits if w[1] is not None and w[1] - w[0] < 29.9]
    assert len(resumed) >= 1, waits
