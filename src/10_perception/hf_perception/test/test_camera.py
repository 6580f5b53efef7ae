import math

import numpy as np
import pytest

from hf_perception.camera import (CameraModel, CameraModelError, ground_position, optical_to_base,
                                  rgbd_position, transform_from_xyz_quat)

FISH_D = [0.02, -0.01, 0.003, -0.0005]


def fisheye(f=262.0):
    return CameraModel.from_info(640, 480, [f, 0, 320, 0, f, 240, 0, 0, 1], FISH_D, 'equidistant')


def project_equidistant(cam, p):
    x, y, z = p
    r = math.hypot(x, y)
    th = math.atan2(r, z)
    k1, k2, k3, k4 = cam.D
    thd = th * (1 + k1 * th ** 2 + k2 * th ** 4 + k3 * th ** 6 + k4 * th ** 8)
    return cam.fx * thd * x / r + cam.cx, cam.fy * thd * y / r + cam.cy


@pytest.mark.parametrize('p', [(0.3, 0.2, 2.0), (-1.0, 0.5, 1.0), (2.0, 1.0, -0.3)])   # last one past 90 deg
def test_equidistant_ray_inverts_projection(p):
    cam = fisheye()
    u, v = project_equidistant(cam, p)
    ray = cam.pixel_ray(u, v)
    assert np.allclose(ray, np.array(p) / np.linalg.norm(p), atol=1e-6)


def test_pinhole_ray():
    cam = CameraModel.from_info(640, 480, [500, 0, 320, 0, 500, 240, 0, 0, 1], [0] * 5, 'plumb_bob')
    assert np.allclose(cam.pixel_ray(320 + 250, 240), np.array([0.5, 0, 1]) / math.hypot(0.5, 1))


def test_bad_camera_info():
    with pytest.raises(CameraModelError):
        CameraModel.from_info(640, 480, [0] * 9, [], 'plumb_bob')
    with pytest.raises(CameraModelError):
        CameraModel.from_info(640, 480, [1, 0, 0, 0, 1, 0, 0, 0, 1], [1, 2], 'equidistant')
    with pytest.raises(CameraModelError):
        CameraModel.from_info(640, 480, [1, 0, 0, 0, 1, 0, 0, 0, 1], [], 'kannala_weird')


def test_ground_position_recovers_floor_point():
    cam = fisheye()
    T = optical_to_base((0.2, 0.0, 0.9))
    foot_base = np.array([3.0, 0.8, 0.0])
    p_cam = T[:3, :3].T @ (foot_base - T[:3, 3])
    u, v = project_equidistant(cam, p_cam)
    body = (u - 20, v - 150, 40, 150)
    pos = ground_position(body, cam, T, height_above_floor=0.0)
    back = T[:3, :3] @ np.array(pos) + T[:3, 3]
    assert np.allclose(back, foot_base, atol=1e-6)
    pos1 = ground_position(body, cam, T, height_above_floor=1.0)
    back1 = T[:3, :3] @ np.array(pos1) + T[:3, 3]
    assert np.allclose(back1, foot_base + [0, 0, 1.0], atol=1e-6)


def test_ground_position_nan_cases():
    cam = fisheye()
    T = optical_to_base((0.2, 0.0, 0.9))
    assert all(math.isnan(v) for v in ground_position((300, 300, 40, 179), cam, T))   # touches bottom
    assert all(math.isnan(v) for v in ground_position((300, 0, 40, 100), cam, T))     # above horizon
    assert all(math.isnan(v) for v in ground_position((300, 0, 40, 100), cam, None))


def test_transform_from_quat_identity_and_yaw():
    T = transform_from_xyz_quat((1, 2, 3), (0, 0, math.sin(math.pi / 4), math.cos(math.pi / 4)))
    assert np.allclose(T[:3, :3] @ [1, 0, 0], [0, 1, 0]) and np.allclose(T[:3, 3], [1, 2, 3])
    assert np.allclose(optical_to_base()[:3, :3] @ [0, 0, 1], [1, 0, 0])   # optical z = base x


def test_rgbd_position_median_depth_and_invalid():
    cam = CameraModel.from_info(640, 480, [500, 0, 320, 0, 500, 240, 0, 0, 1], [0] * 5, 'plumb_bob')
    depth = np.full((480, 640), 2.5, np.float32)
    depth[::7, ::5] = np.nan          # sparse holes and outliers do not move the median
    depth[1::9, ::3] = 0.0
    depth[2::11, ::4] = 40.0
    torso = (420, 140, 40, 80)        # centre (440, 180)
    x, y, z = rgbd_position(depth, torso, cam)
    assert z == pytest.approx(2.5) and x == pytest.approx((440 - 320) / 500 * 2.5)
    assert y == pytest.approx((180 - 240) / 500 * 2.5)
    assert all(math.isnan(v) for v in rgbd_position(np.full((480, 640), np.nan, np.float32), torso, cam))
    assert all(math.isnan(v) for v in rgbd_position(np.zeros((480, 640), np.float32), torso, cam))
    assert all(math.isnan(v) for v in rgbd_position(depth, None, cam))
