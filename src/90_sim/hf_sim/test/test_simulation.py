"""The Simulation API (hf_sim.simulation) as the evaluation harness drives it (no ROS)."""
import math

import numpy as np
import pytest

from hf_common.types import PersonFrame
from hf_sim import geometry
from hf_sim.simulation import CONTROL_PERIOD, Simulation
from hf_sim.world import load_world


@pytest.fixture(scope='module')
def world():
    return load_world('office_a')


def test_observation_contents_and_rates(world):
    sim = Simulation(world, seed=1)
    n = {'fisheye': 0, 'rgbd': 0}
    emb_t = []
    scans = 0
    sim.need_embeddings = True
    for _ in range(80):                       # 4 s
        obs = sim.step(0.0, 0.0)
        assert obs.t == pytest.approx(sim.t)
        for cam, f in obs.frames.items():
            assert isinstance(f, PersonFrame) and f.camera == cam and f.stamp == obs.t
            n[cam] += 1
            if f.embeddings_computed and cam == 'fisheye':
                emb_t.append(obs.t)
        assert len(obs.odom_samples) in (2, 3)
        scans += obs.obstacle_points_new
        assert set(obs.camera_to_base) == {'fisheye', 'rgbd'}
    assert n['fisheye'] == pytest.approx(60, abs=1) and n['rgbd'] == pytest.approx(60, abs=1)   # 15 Hz
    assert scans == 40                                                                          # 10 Hz
    rate = (len(emb_t) - 1) / (emb_t[-1] - emb_t[0])
    assert 6.0 < rate <= 8.2, rate                                                              # <= 8 Hz
    assert min(np.diff(emb_t)) >= 0.05 - 1e-6
    pts = obs.obstacle_points
    assert pts.shape[1] == 2 and len(pts) > 100
    # lidar points lie on obstacle surfaces (or people)
    people = (np.array([p.pos for p in sim.people]), np.array([p.radius for p in sim.people]))
    assert np.abs(geometry.clearance(world, pts, people)).max() < 0.06
    assert obs.truth.phase == 'registration'
    assert [p['role'] for p in obs.truth.people] == ['target', 'interferer']


def test_no_embeddings_unless_requested(world):
    sim = Simulation(world, seed=1)
    for _ in range(40):
        obs = sim.step(0.0, 0.0)
        for f in obs.frames.values():
            assert not f.embeddings_computed
            assert all(p.face_embedding is None and p.torso_embedding is None for p in f.persons)


def test_odometry_and_bad_commands(world):
    sim = Simulation(world, seed=1)
    x0, y0, yaw0 = sim.robot.pose
    for _ in range(20):
        obs = sim.step(0.5, 0.0)
    assert obs.odom[3] == pytest.approx(0.5)
    obs = sim.step(math.nan, 0.0)
    assert obs.cmd_rejected and 'finite' in obs.cmd_rejected
    assert obs.odom[3] < 0.5                    # braking, the NaN is never integrated
    assert all(math.isfinite(v) for v in obs.odom)
    obs = sim.step(1e6, 0.0)
    assert obs.cmd_rejected
    assert obs.truth.robot_pose[0] > x0


def test_collision_with_wall_is_reported_once_and_blocks(world):
    sim = Simulation(world, seed=1, scenario={'robot_start': 0})
    # turn to face -y (the outer wall at y=0) and drive into it
    while abs(math.atan2(math.sin(sim.robot.yaw + math.pi / 2), math.cos(sim.robot.yaw + math.pi / 2))) > 0.05:
        sim.step(0.0, -1.0)
    events = []
    for _ in range(200):
        obs = sim.step(1.0, 0.0)
        events += obs.truth.collisions
    assert len(events) >= 1 and events[0]['kind'] == 'obstacle' and events[0]['other'].startswith('wall')
    assert len([e for e in events if e['other'] == events[0]['other']]) == 1     # one event per contact
    assert obs.truth.min_obstacle_distance > -0.02                               # no penetration
    assert obs.truth.in_contact


def test_collision_with_person(world):
    sim = Simulation(world, seed=1)
    ev = []
    for _ in range(60):                           # the target stands 1.5 m ahead during registration
        ev += sim.step(1.0, 0.0).truth.collisions
    assert any(e['kind'] == 'person' and e['other'] == 'target' for e in ev)


def test_scenario_as_string_and_bad_scenario(world):
    sim = Simulation(world, seed=2, scenario='courses')
    assert sim.scenario.course_name in world.courses
    with pytest.raises(Exception, match='n_marker'):
        Simulation(world, seed=2, scenario={'n_marker': 3})
    with pytest.raises(ValueError):
        Simulation(world, seed=2, mode='fancy')


def test_crowd_roles_lookalike_crosser_companion(world):
    """Condition crowd: the target walks a course; interferer1 is the look-alike (the identity whose clothes
    resemble the target's, a height within lookalike_height_delta), interferer2 only crosses between robot and
    target, interferer3 walks beside the target for companion_min..max s, then wanders off."""
    scn = {'condition': 'crowd', 'n_interferers': 3, 'registration_lead': 0.0, 'registration_duration': 1.0,
           'registration_tail': 0.0, 'target_adapt': False, 'companion_min': 6.0, 'companion_max': 6.0}
    sim = Simulation(world, seed=4, scenario=scn, params={'torso_similarity': 0.9})
    target, look, cross, comp = sim.people
    assert sim.scenario.roles == {'interferer1': 'lookalike', 'interferer2': 'crosser', 'interferer3': 'companion'}
    assert sim.scenario.course_name in world.courses
    assert abs(look.height - target.height) <= 0.03 + 1e-9
    ids = sim.identities
    cos = float(np.dot(ids[look.identity].torso_back, ids[target.identity].torso_back))
    assert cos == pytest.approx(0.9, abs=0.02)
    assert float(np.dot(ids[cross.identity].torso_back, ids[target.identity].torso_back)) < 0.6
    beside = []
    for _ in range(int(16.0 / CONTROL_PERIOD)):
        sim.step(0.0, 0.0)
        beside.append(float(np.hypot(*(comp.pos - target.pos))))
    kinds = {}
    for _, name, kind in sim.scenario.behaviours:
        kinds.setdefault(name, []).append(kind)
    assert set(kinds['interferer2']) == {'cross'} and len(kinds['interferer2']) >= 2
    assert kinds['interferer3'][:2] == ['companion', 'wander']
    # it caught up with the target and stayed beside it (centre distance <= 1.3 m) for seconds, then left
    near = np.array(beside) <= 1.3
    assert near.sum() * CONTROL_PERIOD >= 2.0, min(beside)
    assert max(beside[-40:]) > 1.3


def test_crowd_is_a_known_condition_and_the_others_are_unchanged(world):
    with pytest.raises(Exception, match='condition'):
        Simulation(world, seed=0, scenario={'condition': 'crowded'})
    sim = Simulation(world, seed=0, scenario={'condition': 'courses', 'n_interferers': 3})
    assert sim.scenario.roles == {}
