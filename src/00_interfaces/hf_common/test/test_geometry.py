"""hf_common.geometry: angle wrapping, yaw, IoU, the equidistant camera model, the velocity fit."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from hf_common import geometry as G


@pytest.mark.parametrize('a, want', [(0.0, 0.0), (math.pi, -math.pi), (-math.pi, -math.pi),
                                     (3 * math.pi, -math.pi), (2 * math.pi, 0.0), (-0.5, -0.5),
                                     (math.pi - 1e-9, math.pi - 1e-9), (7.0, 7.0 - 2 * math.pi)])
def test_wrap_angle_range_and_boundaries(a, want):
    w = G.wrap_angle(a)
    assert -math.pi <= w < math.pi
    assert w == pytest.approx(want, abs=1e-12)


def test_wrap_angle_arrays():
    a = np.linspace(-20, 20, 101)
    w = G.wrap_angle(a)
    assert np.all((w >= -math.pi) & (w < math.pi))
    assert np.allclose(np.cos(w), np.cos(a)) and np.allclose(np.sin(w), np.sin(a))


@pytest.mark.parametrize('yaw', [0.0, 0.3, -2.0, math.pi - 1e-6, -math.pi + 1e-6])
def test_yaw_from_quaternion_object_and_tuple(yaw):
    q = (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))
    assert G.yaw_from_quaternion(q) == pytest.approx(yaw, abs=1e-9)
    assert G.yaw_from_quaternion(SimpleNamespace(x=q[0], y=q[1], z=q[2], w=q[3])) == pytest.approx(yaw, abs=1e-9)


def test_yaw_ignores_roll_pitch():
    # 90 deg pitch-free roll about x then yaw 0.5 about z: yaw stays 0.5
    r, y = 0.4, 0.5
    qx = (math.sin(r / 2), 0.0, 0.0, math.cos(r / 2))
    qz = (0.0, 0.0, math.sin(y / 2), math.cos(y / 2))
    x1, y1, z1, w1 = qz
    x2, y2, z2, w2 = qx
    q = (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
         w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)
    assert G.yaw_from_quaternion(q) == pytest.approx(y, abs=1e-9)


def test_iou_values_and_degenerate_boxes():
    assert G.iou((0, 0, 10, 10), (0, 0, 10, 10)) == pytest.approx(1.0)
    assert G.iou((0, 0, 10, 10), (5, 0, 10, 10)) == pytest.approx(50 / 150)
    assert G.iou((0, 0, 10, 10), (10, 0, 10, 10)) == 0.0           # touching edges
    assert G.iou((0, 0, 10, 10), (20, 20, 5, 5)) == 0.0
    assert G.iou(None, (0, 0, 1, 1)) == 0.0
    assert G.iou((0, 0, 0, 10), (0, 0, 10, 10)) == 0.0             # zero width
    assert G.iou((0, 0, 0, 0), (0, 0, 0, 0)) == 0.0                # zero area both: no 0/0
    assert G.iou((5, 5, -10, -10), (0, 0, 10, 10)) == 0.0          # negative size
    assert G.iou((0, 0, math.nan, 10), (0, 0, 10, 10)) == 0.0
    assert G.iou((0, 0, math.inf, 10), (0, 0, 10, 10)) == 0.0


def test_iou_matrix_shapes_and_none_rows():
    m = G.iou_matrix([[0, 0, 10, 10]], [[0, 0, 10, 10], [5, 0, 10, 10], [20, 20, 5, 5]])
    assert m.shape == (1, 3)
    assert m[0, 0] == pytest.approx(1.0) and m[0, 1] == pytest.approx(50 / 150.0) and m[0, 2] == 0.0
    m = G.iou_matrix([None, (0, 0, 4, 4)], [(0, 0, 4, 4), None])
    assert m.tolist() == [[0.0, 0.0], [1.0, 0.0]]
    assert G.iou_matrix([], [(0, 0, 1, 1)]).shape == (0, 1)
    assert G.iou_matrix(np.zeros((2, 4)), np.zeros((0, 4))).shape == (2, 0)
    rng = np.random.default_rng(0)
    a, b = rng.uniform(0, 50, (6, 4)), rng.uniform(0, 50, (5, 4))
    m = G.iou_matrix(a, b)
    assert np.all((m >= 0) & (m <= 1)) and np.allclose(m, G.iou_matrix(b, a).T)


def test_equidistant_ray_centre_axis_and_edge():
    assert G.equidistant_ray(0.0, 0.0, 262.0) == (0.0, 0.0, 1.0)    # image centre: the optical axis
    f = 262.0
    x, y, z = G.equidistant_ray(f * math.pi / 2, 0.0, f)             # r = f * 90 deg: sideways
    assert (x, y, z) == pytest.approx((1.0, 0.0, 0.0), abs=1e-12)
    x, y, z = G.equidistant_ray(0.0, f * math.radians(96), f)        # beyond 90 deg (the lens images 96)
    assert z < 0 and y > 0 and math.isclose(math.hypot(x, y, ) ** 2 + z * z, 1.0)
    ray = G.equidistant_ray(-30.0, 40.0, f)                          # theta = r / f, azimuth kept
    assert math.acos(ray[2]) == pytest.approx(50.0 / f)
    assert math.atan2(ray[1], ray[0]) == pytest.approx(math.atan2(40.0, -30.0))


def test_equidistant_ray_with_distortion_inverts_the_forward_model():
    D = [0.05, -0.01, 0.002, -0.0005]
    for theta in (0.01, 0.5, 1.2, 1.6):
        k1, k2, k3, k4 = D
        t2 = theta * theta
        theta_d = theta * (1 + k1 * t2 + k2 * t2 ** 2 + k3 * t2 ** 3 + k4 * t2 ** 4)
        ray = G.equidistant_ray(theta_d * 0.6, theta_d * 0.8, 1.0, D)
        assert math.acos(ray[2]) == pytest.approx(theta, abs=1e-9)
    assert G.equidistant_ray(0.3, 0.4, 1.0, [0, 0, 0, 0]) == G.equidistant_ray(0.3, 0.4, 1.0)


def test_equidistant_project_unproject_roundtrip():
    fx, fy, cx, cy = 262.0, 260.0, 320.0, 240.0
    uv = np.array([[cx, cy], [0.0, 0.0], [639.0, 479.0], [cx + 100, cy - 50]])
    rays = G.equidistant_unproject(uv, fx, fy, cx, cy)
    assert np.allclose(np.linalg.norm(rays, axis=1), 1.0)
    assert np.allclose(rays[0], [0, 0, 1])                          # the centre pixel
    back, theta = G.equidistant_project(rays * 3.0, fx, fy, cx, cy)
    assert np.allclose(back, uv, atol=1e-6)
    assert theta[0] == pytest.approx(0.0) and np.all(theta[1:] > 0)
    # the scalar ray agrees with the array one (fx = fy)
    r1 = G.equidistant_unproject([[400.0, 300.0]], fx, fx, cx, cy)[0]
    assert np.allclose(r1, G.equidistant_ray(80.0, 60.0, fx))
    # a point on the axis behind the camera: theta = pi, no division by zero
    uvb, thb = G.equidistant_project([[0.0, 0.0, -1.0]], fx, fy, cx, cy)
    assert np.all(np.isfinite(uvb)) and thb[0] == pytest.approx(math.pi)


def test_fit_velocity():
    t = np.linspace(0, 1, 11)
    samples = np.c_[t, 2.0 + 0.7 * t, -1.0 - 0.3 * t]
    assert G.fit_velocity(samples) == pytest.approx((0.7, -0.3))
    noisy = samples + np.c_[np.zeros(11), 0.01 * np.sin(37 * t), 0.01 * np.cos(41 * t)]
    vx, vy = G.fit_velocity([tuple(r) for r in noisy])
    assert abs(vx - 0.7) < 0.1 and abs(vy + 0.3) < 0.1
    assert G.fit_velocity([]) == (0.0, 0.0)
    assert G.fit_velocity([(1.0, 0.0, 0.0)]) == (0.0, 0.0)
    assert G.fit_velocity([(1.0, 0.0, 0.0), (1.0, 5.0, 5.0)]) == (0.0, 0.0)   # one time: no slope
