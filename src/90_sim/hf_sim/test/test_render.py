"""Rendered mode (MuJoCo + EGL): images, registered depth, fisheye remap, Mid-360 lidar. Skipped without EGL."""
import math
import os

import numpy as np
import pytest

os.environ.setdefault('MUJOCO_GL', 'egl')


def _egl_ok():
    try:
        import mujoco
        m = mujoco.MjModel.from_xml_string('<mujoco><worldbody><geom type="sphere" size="1"/></worldbody></mujoco>')
        r = mujoco.Renderer(m, 8, 8)
        r.close()
        return True
    except Exception:  # noqa: BLE001 - no GL context on this machine
        return False


pytestmark = pytest.mark.skipif(not _egl_ok(), reason='no EGL/OpenGL for MuJoCo rendering')


@pytest.fixture(scope='module')
def sim():
    from hf_sim.simulation import Simulation
    from hf_sim.world import load_world
    s = Simulation(load_world('office_a'), seed=1, mode='rendered')
    yield s
    s.close()


def test_rendered_frames(sim):
    from hf_sim import geometry
    imgs, lidar = {}, None
    for _ in range(4):
        obs = sim.step(0.0, 0.0)
        imgs.update(obs.images)
        lidar = obs.lidar_points if obs.lidar_points is not None else lidar
    assert set(imgs) == {'fisheye', 'rgbd'}
    fe, rg = imgs['fisheye']['rgb'], imgs['rgbd']['rgb']
    assert fe.shape == (480, 640, 3) and rg.shape == (480, 640, 3) and fe.dtype == np.uint8
    assert fe.std() > 10 and rg.std() > 10
    d = imgs['rgbd']['depth']
    assert d.dtype == np.float32 and d.shape == (480, 640)
    valid = d[np.isfinite(d)]
    assert (valid > 0).all() and (valid <= 10.0).all()
    # the registering target stands 1.5 m ahead of the robot, i.e. its axis 1.32 m ahead of the rgbd camera;
    # the camera sees the front of its body (chest / belly / hands, 0.1-0.15 m before the axis)
    assert np.nanmedian(d[220:260, 310:330]) == pytest.approx(1.32 - 0.12, abs=0.07)
    # depth is registered to rgb: the person's pixels (depth < 2 m) differ in colour from the wall behind
    near = d < 2.0
    assert near.mean() > 0.02
    # the fisheye sees the same person near the image centre (not the grey wall colour)
    assert np.abs(fe[200:280, 300:340].astype(int) - fe[20:40, 300:340].mean((0, 1))).mean() > 20
    # lidar: ~20k points, 3D, on surfaces of the world or the people
    assert lidar.shape[1] == 4 and 15000 <= len(lidar) <= 20000
    T = sim.T_map_base() @ sim.T_base_lidar
    pw = lidar[:, :3] @ T[:3, :3].T + T[:3, 3]
    low = (pw[:, 2] > 0.1) & (pw[:, 2] < 1.5)          # not floor / ceiling
    people = (np.array([p.pos for p in sim.people]), np.array([p.radius for p in sim.people]))
    clr = np.abs(geometry.clearance(sim.world, pw[low, :2], people))
    assert np.median(clr) < 0.03
    assert pw[:, 2].min() < 0.05 and pw[:, 2].max() > 2.0          # sees the floor and the ceiling
    # the people are lidar obstacles too (their hidden cylinders), not only camera images
    tgt = [p for p in sim.people if p.role == 'target'][0]
    on_target = np.hypot(pw[:, 0] - tgt.pos[0], pw[:, 1] - tgt.pos[1]) < tgt.radius + 0.05
    assert (on_target & low).sum() > 100


def test_lidar_sees_people_where_they_are_now(sim):
    # the lidar runs between camera frames: a person who moved since the last image is hit at the new place
    import copy
    T = sim.T_map_base() @ sim.T_base_lidar
    moved = copy.deepcopy(sim.people)
    tgt = [p for p in moved if p.role == 'target'][0]
    ahead = T[:2, :2] @ np.array([1.0, 0.0])                       # 1 m ahead (it stood at 1.5 m)
    tgt.pos = np.array([T[0, 3] + ahead[0], T[1, 3] + ahead[1]])
    hits = 0
    for _ in range(4):                                             # the pattern's scans cover different rays
        pts = sim.renderer.render_lidar(T, moved)
        pw = pts[:, :3] @ T[:3, :3].T + T[:3, 3]
        d = np.hypot(pw[:, 0] - tgt.pos[0], pw[:, 1] - tgt.pos[1])
        hits += ((d < tgt.radius + 0.05) & (pw[:, 2] > 0.1) & (pw[:, 2] < 1.5)).sum()
    assert hits > 100


def test_people_are_articulated_and_match_their_ground_truth(sim):
    """The target drawn in the rgbd image fills its true box (projected posed mesh); a walking person shows
    the walk cycle's key poses, a standing one the standing pose; the truth rides along with the images."""
    import copy
    r = sim.renderer
    T = sim.T_map_base()
    people = copy.deepcopy(sim.people)
    tgt = people[0]
    for other in people[1:]:
        other.pos = np.array([-50.0, -50.0])
    ahead = T[:2, :2] @ np.array([2.5, 0.0])
    tgt.pos = T[:2, 3] + ahead
    tgt.vel = np.zeros(2)
    out = r.render_cameras(T, people, ['rgbd'], 0.0)
    truth = out['rgbd']['truth'][0]
    assert truth['name'] == tgt.name and truth['pose'] == 0
    x, y, w, h = truth['box']
    d = out['rgbd']['depth']
    away = copy.deepcopy(tgt)
    away.pos = np.array([-50.0, -50.0])
    empty = r.render_cameras(T, [away] + people[1:], ['rgbd'], 0.0)['rgbd']['depth']
    person = np.isfinite(d) & ~(np.abs(np.nan_to_num(empty) - d) < 0.01)     # the pixels the body covers
    ys, xs = np.nonzero(person)
    assert len(xs) > 2000
    # the drawn body and the true box agree within a few pixels
    assert xs.min() == pytest.approx(x, abs=4) and xs.max() == pytest.approx(x + w, abs=4)
    assert ys.min() == pytest.approx(y, abs=4) and ys.max() == pytest.approx(y + h, abs=4)
    # walking: the geom cycles through the walk poses (a new pose every few centimetres)
    shown = set()
    tgt.vel = np.array([1.3, 0.0])
    for i in range(30):
        tgt.pos = tgt.pos + np.array([0.0, 0.04])
        r.render_cameras(T, people, [], 0.0)
        shown.add(int(r.model.geom_dataid[r._geom[0]]))
    assert len(shown) >= 8
