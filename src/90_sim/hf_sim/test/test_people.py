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


@pytest.mark.parametrize('world', list_worlds())
def test_people_stay_out_of_obstacles_and_walk_at_human_speed(world):
    sim = Simulation(load_world(world), seed=3, scenario={'condition': 'markers', 'n_markers': 2})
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
    assert 0.9 < np.median(moving) < 1.5, np.median(moving)
    assert max(speeds['target']) < 1.9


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


def test_interferer_crosses_between_robot_and_target():
    crossings = 0
    for seed in range(3):
        sim = Simulation(load_world('office_c'), seed=seed, scenario={'condition': 'courses'})
        while sim.phase != 'done':
            # follow the target roughly so robot-target lines exist in the whole world
            tg = sim.people[0]
            rx, ry, ryaw = sim.robot.pose
            err = math.atan2(tg.pos[1] - ry, tg.pos[0] - rx) - ryaw
            err = math.atan2(math.sin(err), math.cos(err))
            d = math.hypot(tg.pos[1] - ry, tg.pos[0] - rx)
            walking = sim.phase == 'walking'
            sim.step(float(np.clip(d - 1.5, 0, 1.2)) * max(0.0, math.cos(err)) if walking else 0.0,
                     float(np.clip(2 * err, -1.5, 1.5)) if walking else 0.0)
        kinds = {k for _, _, k in sim.scenario.behaviours}
        assert 'cross' in kinds or 'pass_close' in kinds
        crossings += sim.crossings
    assert crossings >= 2


def test_same_seed_same_trial_and_courses_finish():
    def trace(seed):
        sim = Simulation(load_world('office_a'), seed=seed, scenario={'condition': 'courses', 'course': 'zigzag'})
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
