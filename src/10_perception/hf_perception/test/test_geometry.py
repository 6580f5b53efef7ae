import math

import numpy as np
import pytest

from hf_common.types import KP
from hf_perception import geometry as G


def kps(**named):
    k = np.zeros((17, 3), np.float32)
    for name, (x, y) in named.items():
        k[KP[name]] = (x, y, 0.9)
    return k


def test_face_box_from_ears_is_square_between_ears():
    k = kps(l_ear=(120, 50), r_ear=(80, 50), nose=(100, 55))
    b = G.pose_face_box(k)
    assert b == pytest.approx((80, 30, 40, 40))


def test_face_box_eye_fallback_and_none():
    k = kps(l_eye=(110, 50), r_eye=(90, 50), nose=(100, 58))
    b = G.pose_face_box(k, eye_to_ear=2.0)
    assert b == pytest.approx((80, 30, 40, 40))
    assert G.pose_face_box(kps(l_shoulder=(0, 0), r_shoulder=(10, 0))) is None
    low = kps(l_ear=(120, 50), r_ear=(80, 50))
    low[:, 2] = 0.2
    assert G.pose_face_box(low) is None


def test_torso_box_covers_shoulders_and_hips():
    k = kps(l_shoulder=(140, 100), r_shoulder=(100, 102), l_hip=(135, 180), r_hip=(105, 178))
    b = G.pose_torso_box(k, margin=0.0)
    assert b == pytest.approx((100, 100, 40, 80))
    bm = G.pose_torso_box(k, margin=0.1)
    for x, y in [(140, 100), (100, 102), (135, 180), (105, 178)]:
        assert bm[0] < x < bm[0] + bm[2] and bm[1] < y < bm[1] + bm[3]


def test_torso_box_without_hips_and_without_shoulders():
    k = kps(l_shoulder=(140, 100), r_shoulder=(100, 100))
    b = G.pose_torso_box(k, body=(80, 50, 80, 80), margin=0.0)
    assert b[1] == pytest.approx(100) and b[1] + b[3] == pytest.approx(130)   # limited by the body box
    b = G.pose_torso_box(k, body=(80, 50, 80, 400), margin=0.0)
    assert b[3] == pytest.approx(1.3 * 40)
    assert G.pose_torso_box(kps(l_hip=(1, 1), r_hip=(5, 1))) is None


def test_match_faces_threshold_and_one_to_one():
    pose = [(0, 0, 10, 10), (100, 0, 10, 10), None]
    faces = [(101, 0, 10, 10), (1, 1, 10, 10), (50, 50, 10, 10)]
    assert G.match_faces(pose, faces, 0.5) == [1, 0, None]
    # a detected face overlapping two pose boxes goes to one person only
    assert G.match_faces([(0, 0, 10, 10), (1, 0, 10, 10)], [(0, 0, 10, 10)], 0.5).count(0) == 1
    # below the IoU threshold: not assigned (facing away / a neighbour's face)
    assert G.match_faces([(0, 0, 10, 10)], [(6, 6, 10, 10)], 0.3) == [None]
    assert G.match_faces([], faces) == [] and G.match_faces(pose, []) == [None] * 3


def test_viewpoint_front_back_side():
    front = kps(l_shoulder=(130, 100), r_shoulder=(70, 100), l_hip=(125, 180), r_hip=(75, 180), nose=(100, 70),
                l_eye=(105, 65))
    back = kps(l_shoulder=(70, 100), r_shoulder=(130, 100), l_hip=(75, 180), r_hip=(125, 180))
    side = kps(l_shoulder=(101, 100), r_shoulder=(99, 100), l_hip=(101, 180), r_hip=(99, 180))
    assert G.viewpoint_deg(front) < 20
    assert G.viewpoint_deg(back) > 160
    assert 80 <= G.viewpoint_deg(side) <= 100
    assert math.isnan(G.viewpoint_deg(kps(nose=(1, 1))))


def test_clip_and_scale_box():
    assert G.clip_box((-5, -5, 20, 20), 10, 10) == (0, 0, 10, 10)
    assert G.clip_box((20, 20, 5, 5), 10, 10) is None
    assert G.scale_box((10, 10, 10, 10), 2.0) == (5, 5, 20, 20)


def test_letterbox_border_and_mapping():
    from hf_perception.detector import letterbox
    img = np.zeros((480, 640, 3), np.uint8)
    img[98:103, 198:203] = 255
    out, scale, (px, py) = letterbox(img, 448, border=32)
    assert out.shape[1] == 448 and out.shape[0] % 32 == 0 and out.shape[0] >= 480 * scale + 64
    assert scale == pytest.approx((448 - 64) / 640)
    assert px >= 32 and py >= 32
    ys, xs = np.nonzero(out[..., 0] > 200)   # the border is grey 114
    assert abs(xs.mean() - (200 * scale + px)) < 1.5 and abs(ys.mean() - (100 * scale + py)) < 1.5
    out0, s0, (px0, py0) = letterbox(img, 448, border=0)
    assert out0.shape == (352, 448, 3) and s0 == pytest.approx(0.7) and px0 == 0
