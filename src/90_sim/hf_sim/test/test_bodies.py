"""The shipped articulated people (hf_sim.bodies, people_assets/): meshes, poses, identities, ground truth.

numpy/OpenCV only: no rendering, no torch, no /work/shared."""
import math

import numpy as np
import pytest

from hf_sim.bodies import STRIDE, BodyAssets, Gait, person_transform, person_truth, yaw_to_camera_deg


@pytest.fixture(scope='module')
def assets():
    return BodyAssets.get()


def test_assets_hold_eight_identities_and_a_walk_cycle(assets):
    assert len(assets.identities) >= 8
    assert assets.poses[0] == 'stand' and assets.n_walk >= 8
    n_v = len(assets.uv)
    assert assets.faces.max() < n_v and assets.faces.min() >= 0
    for shape, v in assets.shapes.items():
        assert v.shape == (len(assets.poses), n_v, 3)
        # a human: 1.4-1.9 m tall at the shape's own height, feet on the floor, ~0.4-0.7 m wide at rest
        h = v[0][:, 2].max()
        assert 1.4 < h < 1.95 and abs(v[0][:, 2].min()) < 1e-3
        assert 0.3 < np.ptp(v[0][:, 1]) < 0.9
    # textures exist for every identity (RGB, square)
    import cv2
    for k in range(len(assets.identities)):
        im = cv2.imread(assets.texture_path(k))
        assert im is not None and im.shape[0] == im.shape[1] >= 256


def test_walk_cycle_swings_legs_and_arms(assets):
    kp_names = assets.coco
    la, ra = kp_names.index('left_ankle'), kp_names.index('right_ankle')
    lw, rw = kp_names.index('left_wrist'), kp_names.index('right_wrist')
    j = assets.joints['male']
    walk = j[1:]
    # the ankles alternate front/back (x forward) by > 0.3 m over the cycle, in anti-phase
    d_ankle = walk[:, la, 0] - walk[:, ra, 0]
    assert d_ankle.max() > 0.3 and d_ankle.min() < -0.3
    # arms swing against the legs: the left wrist is forward when the left ankle is back
    d_wrist = walk[:, lw, 0] - walk[:, rw, 0]
    assert np.corrcoef(d_ankle, d_wrist)[0, 1] < -0.8
    # standing: the feet side by side
    assert abs(j[0, la, 0] - j[0, ra, 0]) < 0.08
    # consecutive key poses are close (smooth), the whole mesh moves (skinning), not only the joints
    v = assets.shapes['male'][1:]
    step = np.abs(np.diff(np.concatenate([v, v[:1]]), axis=0)).max(axis=(1, 2))
    assert step.max() < 0.45 and step.min() > 0.01        # the swinging toes move fastest


def test_look_alike_pair_shares_clothes_and_body_but_not_the_face(assets):
    import cv2
    a, b = assets.identities[0], assets.identities[1]
    for key in ('shape', 'height', 'shirt', 'trousers', 'shoes', 'sleeve'):
        assert a[key] == b[key]
    assert a['skin'] != b['skin'] or a['hair'] != b['hair']
    ta, tb = (cv2.imread(assets.texture_path(k)).astype(int) for k in (0, 1))
    # clothes: identical texels where the shirt / trousers are; the face differs
    shirt = np.all(np.abs(ta - np.array(a['shirt'][::-1])) < 8, axis=2)
    assert shirt.mean() > 0.05
    # (texels at a region's border blend with the neighbouring skin colour, which differs)
    assert (np.abs(ta[shirt] - tb[shirt]).max(1) <= 1).mean() > 0.9
    assert np.abs(ta - tb).mean() > 3
    # all other identities differ in their clothes
    shirts = {tuple(i['shirt']) for i in assets.identities[1:]}
    assert len(shirts) == len(assets.identities) - 1


def test_gait_phase_follows_the_distance_walked(assets):
    g = Gait(assets)
    assert g.pose_index(0, (0.0, 0.0), 1.75, 0.0) == 0                   # standing
    poses = [g.pose_index(0, (0.05 * i, 0.0), 1.75, 1.3) for i in range(1, 200)]
    assert min(poses) >= 1 and len(set(poses)) == assets.n_walk           # every key pose shows up
    # one full cycle per STRIDE x height of walking
    assert g.phase[0] == pytest.approx((199 * 0.05 / (STRIDE * 1.75)) % 1.0, abs=1e-9)
    assert g.pose_index(0, (10.0, 0.0), 1.75, 0.05) == 0                  # stopped again


def test_truth_box_keypoints_and_yaw(assets):
    from hf_sim.robot import load_robot_config
    from hf_sim.sensors import load_cameras
    cam = load_cameras(load_robot_config())['rgbd']
    T_map_cam = np.eye(4)
    T_map_cam[:3, :3] = cam.T_base_cam[:3, :3]
    T_map_cam[:3, 3] = cam.T_base_cam[:3, 3]
    # a 1.80 m person 3 m in front of the robot, facing it
    Tp = person_transform(3.0, 0.0, math.pi)
    t = person_truth(assets, 5, 0, 1.80, Tp, T_map_cam, cam)
    x, y, w, h = t['box']
    d = 3.0 - cam.T_base_cam[0, 3]
    assert h == pytest.approx(cam.fy * 1.80 / d, rel=0.08)               # full height imaged
    assert abs(x + w / 2 - cam.cx) < 10
    kp = t['keypoints']
    names = assets.coco
    assert kp[:, 2].all()
    # facing the camera: the person's left shoulder is on the image right, the nose above the shoulders
    assert kp[names.index('left_shoulder'), 0] > kp[names.index('right_shoulder'), 0]
    assert kp[names.index('nose'), 1] < kp[names.index('left_shoulder'), 1]
    assert x <= kp[:, 0].min() and kp[:, 0].max() <= x + w
    assert t['yaw_deg'] == pytest.approx(0.0, abs=1e-6) and t['distance'] == pytest.approx(d, abs=1e-6)
    # facing +y (the image left): its left side faces the camera, +90 (hf_tracking.viewpoint's convention)
    assert yaw_to_camera_deg((3.0, 0.0), math.pi / 2, (0.0, 0.0)) == pytest.approx(90.0)
    assert yaw_to_camera_deg((3.0, 0.0), -math.pi / 2, (0.0, 0.0)) == pytest.approx(-90.0)
    assert abs(yaw_to_camera_deg((3.0, 0.0), 0.0, (0.0, 0.0))) == pytest.approx(180.0)
    # behind the camera: no box
    assert person_truth(assets, 5, 0, 1.8, person_transform(-3.0, 0.0, 0.0), T_map_cam, cam)['box'] is None
