"""Camera models and the sensor-level detector (no ROS, no rendering)."""
import math

import numpy as np
import pytest

from hf_common.types import KP
from hf_sim.appearance import EmbeddingModel, make_identities
from hf_sim.people import Person
from hf_sim.robot import load_robot_config
from hf_sim.sensors import DetectorModel, PersonSensor, load_cameras
from hf_sim.world import parse_world

EMPTY = """name: empty
bounds: [-20, -20, 20, 20]
obstacles:
  - {type: cabinet, center: [0, 30], size: [1, 1]}
markers: {A: [1, 1], B: [2, 2]}
start: {robot: [[0, 0, 0]], interferers: [[5, 5, 0]]}
"""
WALL = EMPTY.replace("center: [0, 30], size: [1, 1]", "center: [3, 0], size: [0.2, 4], height: 2.5")


@pytest.fixture(scope='module')
def cams():
    return load_cameras(load_robot_config())


def test_projection_roundtrip_and_intrinsics(cams):
    fe, rg = cams['fisheye'], cams['rgbd']
    assert fe.model == 'equidistant' and fe.fx == 262.0
    assert rg.fx == pytest.approx(320 / math.tan(math.radians(35)))
    rng = np.random.default_rng(0)
    for cam in (fe, rg):
        uv = rng.uniform([0, 0], [cam.width, cam.height], (50, 2))
        rays = cam.unproject(uv)
        back, ok = cam.project(rays * 3.0)
        assert ok.all() and np.allclose(back, uv, atol=1e-6)
    # equidistant: a point 80 deg off the axis lands at r = f * theta
    p = np.array([[math.sin(math.radians(80)), 0, math.cos(math.radians(80))]])
    uv, ok = fe.project(p)
    assert ok[0] and uv[0, 0] - fe.cx == pytest.approx(262 * math.radians(80))
    # optical frame: base +x forward -> optical +z; base +y (left) -> optical -x
    assert np.allclose(fe.T_base_cam[:3, 2], [1, 0, 0]) and np.allclose(fe.T_base_cam[:3, 0], [0, -1, 0])
    assert np.allclose(fe.T_base_cam[:3, 3], [0.2, 0, 0.9])


def make_sensor(cams, p_max=1.0):
    model = EmbeddingModel()
    ids = make_identities(3, 1, model, [(0, 1)])
    return PersonSensor(cams, DetectorModel(p_max=p_max), model, ids, np.random.default_rng(0)), ids


def frames_for(cams, world_text, people, emb=False, n=1, p_max=1.0):
    w = parse_world(world_text)
    sensor, _ = make_sensor(cams, p_max)
    out = []
    for _ in range(n):
        out.append(sensor.observe(w, ['fisheye', 'rgbd'], 1.0, np.eye(4), people, None, emb))
    return out


def person(x, y, yaw, name='target', ident=0):
    return Person(name, 'target' if name == 'target' else 'interferer', ident, np.array([x, y], float), yaw, height=1.75)


def test_fov_box_position_and_keypoints(cams):
    f = frames_for(cams, EMPTY, [person(3.0, 0.0, math.pi)])[0]
    for cam in ('fisheye', 'rgbd'):
        assert len(f[cam].persons) == 1
        p = f[cam].persons[0]
        x, y, w, h = p.bbox
        assert abs(x + w / 2 - 320) < 15                 # straight ahead -> image centre
        assert abs(p.viewpoint_deg) < 45                   # facing the robot
        assert (p.keypoints[[KP['nose'], KP['l_shoulder'], KP['r_hip']], 2] > 0).all()
        # the person's left shoulder appears on the image's right when facing the camera
        assert p.keypoints[KP['l_shoulder'], 0] > p.keypoints[KP['r_shoulder'], 0]
        assert p.face_bbox is not None and p.torso_bbox is not None
    rg = f['rgbd'].persons[0]
    assert rg.position[2] == pytest.approx(2.82, abs=0.15)        # depth along optical z
    # rgbd box height ~ f * 1.75 / 2.82
    assert f['rgbd'].persons[0].bbox[3] == pytest.approx(cams['rgbd'].fx * 1.75 / 2.82, rel=0.12)
    # a person behind the robot is outside both FOVs; one at 90 deg is in the fisheye only
    f = frames_for(cams, EMPTY, [person(-3.0, 0.0, 0.0)])[0]
    assert not f['fisheye'].persons and not f['rgbd'].persons
    f = frames_for(cams, EMPTY, [person(1.5, 2.5, 0.0)])[0]
    assert len(f['fisheye'].persons) == 1 and not f['rgbd'].persons


def test_back_view_has_no_face(cams):
    f = frames_for(cams, EMPTY, [person(3.0, 0.0, 0.0)], emb=True)[0]
    p = f['fisheye'].persons[0]
    assert abs(abs(p.viewpoint_deg) - 180) < 45
    assert p.face_bbox is None and p.face_embedding is None
    assert (p.keypoints[[KP['nose'], KP['l_eye'], KP['r_eye'], KP['l_ear'], KP['r_ear']], 2] == 0).all()
    assert p.torso_embedding is not None and p.torso_embedding.shape == (256,)
    assert abs(np.linalg.norm(p.torso_embedding) - 1) < 1e-5


def test_occlusion_by_wall_and_by_people(cams):
    f = frames_for(cams, WALL, [person(5.0, 0.0, math.pi)])[0]
    assert not f['fisheye'].persons and not f['rgbd'].persons
    # the interferer right in front of the target hides it
    f = frames_for(cams, EMPTY, [person(5.0, 0.0, math.pi), person(2.0, 0.0, math.pi, 'interferer', 1)])[0]
    assert f['rgbd'].truth == ['interferer']
    # side by side both are visible
    f = frames_for(cams, EMPTY, [person(4.0, 0.6, math.pi), person(4.0, -0.6, math.pi, 'interferer', 1)])[0]
    assert sorted(f['rgbd'].truth) == ['interferer', 'target']


def test_box_noise_and_misses_grow_with_distance(cams):
    near = frames_for(cams, EMPTY, [person(2.0, 0.0, math.pi)], n=40, p_max=0.9)
    far = frames_for(cams, EMPTY, [person(8.0, 0.0, math.pi)], n=40, p_max=0.9)
    hn = [f['fisheye'].persons[0].bbox[3] for f in near if f['fisheye'].persons]
    hf = [f['fisheye'].persons[0].bbox[3] for f in far if f['fisheye'].persons]
    assert 20 < len(hn) <= 40 and len(hf) < len(hn) + 5
    assert np.mean(hf) < np.mean(hn) / 2.5
    pn = [f['rgbd'].persons[0].position[2] for f in near if f['rgbd'].persons]
    pf = [f['rgbd'].persons[0].position[2] for f in far if f['rgbd'].persons]
    assert np.std(pf) > 2 * np.std(pn)


def test_embedding_similarities(cams):
    model = EmbeddingModel()
    ids = make_identities(3, 1, model, [(0, 1)])
    rng = np.random.default_rng(0)
    bank = [model.torso_embedding(rng, ids[0], 1.5, a) for a in np.linspace(-math.pi, math.pi, 100)]
    mean = np.mean(bank, 0)
    mean /= np.linalg.norm(mean)
    same = [float(model.torso_embedding(rng, ids[0], 2.0, rng.uniform(-3, 3)) @ mean) for _ in range(200)]
    other = [float(model.torso_embedding(rng, ids[1], 2.0, rng.uniform(-3, 3)) @ mean) for _ in range(200)]
    stranger = [float(model.torso_embedding(rng, ids[2], 2.0, rng.uniform(-3, 3)) @ mean) for _ in range(200)]
    assert np.median(same) > 0.84 and np.mean(np.array(same) > 0.8) > 0.8
    assert 0.6 < np.median(other) < 0.8 and 0.0 < np.mean(np.array(other) > 0.8) < 0.3   # sometimes confused
    assert np.median(stranger) < 0.3
    fb = [model.face_embedding(rng, ids[0], 1.5, rng.uniform(-0.8, 0.8)) for _ in range(100)]
    fm = np.mean(fb, 0)
    fm /= np.linalg.norm(fm)
    fs = [float(model.face_embedding(rng, ids[0], 2.0, 0.2) @ fm) for _ in range(100)]
    fo = [float(model.face_embedding(rng, ids[1], 2.0, 0.2) @ fm) for _ in range(100)]
    assert np.median(fs) > 0.85 and max(fo) < 0.5
