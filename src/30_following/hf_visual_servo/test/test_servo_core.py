"""pytest (no ROS master): the pybind11 module hf_visual_servo.servo_core, as the in-process harness uses it."""
import math

import numpy as np
import pytest

from hf_visual_servo import servo_core

W, H, F = 640, 480, 262.0
FISHEYE = (F, F, W / 2.0, H / 2.0)


def fisheye_to_base():
    """base_link <- fisheye_optical_frame (robot.yaml: x 0.20, z 0.90, optical axes)."""
    T = np.eye(4)
    T[:3, :3] = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]
    T[:3, 3] = [0.20, 0.0, 0.90]
    return T


def test_signs_match_the_law():
    s = servo_core.VisualServo({})
    v, w = s.compute(400, 180, 30, 100, W, H, *FISHEYE, 'equidistant')   # small, right
    assert v > 0 and w < 0
    v, w = s.compute(150, 10, 150, 0.95 * H, W, H, *FISHEYE, 'equidistant')  # too close, left
    assert -0.25 - 1e-9 <= v < 0 and w > 0
    h = 0.7 * H
    v, w = s.compute(W / 2 - 0.15 * h, H / 2 - h / 2, 0.3 * h, h, W, H, *FISHEYE)  # desired box
    assert v == pytest.approx(0.0, abs=1e-9) and w == pytest.approx(0.0, abs=1e-9)


def test_explicit_camera_pose_equals_default():
    s = servo_core.VisualServo({})
    a = s.compute(400, 180, 30, 100, W, H, *FISHEYE, 'equidistant')
    b = s.compute(400, 180, 30, 100, W, H, *FISHEYE, 'equidistant', camera_to_base=fisheye_to_base())
    assert a == pytest.approx(b)


def test_pinhole_model_and_distortion_argument():
    f = (W / 2.0) / math.tan(math.radians(35.0))
    s = servo_core.VisualServo({'max_v': 1.0})
    v, w = s.compute(305, 190, 30, 100, W, H, f, f, W / 2.0, H / 2.0, 'plumb_bob', [0.0] * 5)
    assert 0 < v <= 1.0 and w == pytest.approx(0.0, abs=1e-9)


def test_bad_boxes_give_none_and_details_say_why():
    s = servo_core.VisualServo({})
    assert s.compute(float('nan'), 180, 30, 100, W, H, *FISHEYE) is None
    assert s.compute(400, 180, 0, 0, W, H, *FISHEYE) is None
    d = s.compute_detailed(400, 180, 0, 0, W, H, *FISHEYE)
    assert not d['ok'] and 'empty' in d['reason'] and d['v'] == 0.0 and d['omega'] == 0.0
    d = s.compute_detailed(400, 180, 30, 100, W, H, *FISHEYE)
    assert d['ok'] and d['error_height'] < 0 and d['bearing'] > 0 and d['range_estimate'] > 1.5


def test_strict_parameters():
    with pytest.raises(ValueError, match="gain_omega"):
        servo_core.VisualServo({'gain_omgea': 1.0})
    with pytest.raises(ValueError):
        servo_core.VisualServo({'max_v': -1.0})
    with pytest.raises(ValueError):
        servo_core.VisualServo({'camera_xyz': [0.2, 0.0]})
    with pytest.raises(ValueError):
        servo_core.VisualServo({'gain_v': True})
    assert 'desired_height_fraction' in servo_core.known_params()
    assert servo_core.VisualServo({'gain_v': 2}).params['gain_v'] == 2.0


def test_bad_intrinsics_raise():
    s = servo_core.VisualServo({})
    with pytest.raises(ValueError):
        s.compute(400, 180, 30, 100, W, H, 0.0, F, 320, 240, 'equidistant')
    with pytest.raises(ValueError):
        s.compute(400, 180, 30, 100, W, H, *FISHEYE, 'kannala_brandt')
    with pytest.raises(ValueError):
        s.compute(400, 180, 30, 100, W, H, *FISHEYE, 'equidistant', camera_to_base=np.eye(3))
