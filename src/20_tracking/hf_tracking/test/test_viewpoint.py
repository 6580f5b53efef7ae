"""hf_tracking.viewpoint: the votes that decide the half and the side, the hips' magnitude cue."""
import math

import numpy as np
import pytest

from hf_common import types as T
from hf_tracking.viewpoint import BIN_NAMES, FrontalRatio, keypoint_yaw, viewpoint, viewpoint_bin


def kps(span, hspan, nose=(0.0, 0.0), eyes=(0.0, 0.0), ears=(0.0, 0.0), nose_dx=0.0):
    """Keypoints of a torso 100 px long at x = 300: shoulder / hip spans (px, > 0 = left joint on the image
    right), nose / eye / ear confidences (left, right), the nose's x offset from the shoulder centre."""
    k = np.zeros((17, 3), np.float32)
    k[T.KP['l_shoulder']] = (300 + span / 2, 200, 0.9)
    k[T.KP['r_shoulder']] = (300 - span / 2, 200, 0.9)
    k[T.KP['l_hip']] = (300 + hspan / 2, 300, 0.9)
    k[T.KP['r_hip']] = (300 - hspan / 2, 300, 0.9)
    k[T.KP['nose']] = (300 + nose_dx, 160, nose[0])
    k[T.KP['l_eye']] = (305 + nose_dx, 155, eyes[0])
    k[T.KP['r_eye']] = (295 + nose_dx, 155, eyes[1])
    k[T.KP['l_ear']] = (310, 158, ears[0])
    k[T.KP['r_ear']] = (290, 158, ears[1])
    return k


def bin_of(k, ratio=0.6, hip=None):
    p = T.Person(bbox=(250, 120, 100, 300), keypoints=k)
    return BIN_NAMES[viewpoint_bin(viewpoint(p, frontal_ratio=ratio, hip_ratio=hip))]


def test_back_oblique_view_with_a_spurious_face_stays_in_the_back_half():
    # yaw ~150 deg (the left side and the back toward the camera): both the shoulders and the hips in back
    # order, but the pose detector still reports nose and eyes at 0.55-0.8 (hf_sim renders at 6-8 m); the
    # old rule trusted the whole face and said front_right
    k = kps(-30, -22, nose=(0.8, 0.0), eyes=(0.6, 0.55), ears=(0.8, 0.3), nose_dx=-4)
    assert bin_of(k) in ('back_left', 'back')
    # the same view with the shoulders and the hips in frontal order is a front view
    assert bin_of(kps(30, 22, nose=(0.8, 0.0), eyes=(0.6, 0.55), ears=(0.8, 0.3), nose_dx=-4)) in (
        'front_left', 'front')


def test_side_from_the_eye_and_ear_confidence_order():
    # back-left (yaw ~135): the nose, barely seen, lies a little right of the shoulder centre; the left
    # eye and ear (toward the camera) are clearly the more confident: left side. The old rule took the
    # nose first and said back_right.
    k = kps(-25, -18, nose=(0.35, 0.0), eyes=(0.3, 0.1), ears=(0.85, 0.2), nose_dx=4)
    assert bin_of(k) == 'back_left'
    yaw, side = keypoint_yaw(k, frontal_ratio=0.6)
    assert side == 1 and 112.5 <= yaw <= 157.5


def test_hip_span_in_the_magnitude():
    # front-left at 45 deg: the detector collapsed the far shoulder (span 0.2 x torso for a frontal 0.6)
    # but the hips show 0.7 of their frontal span: the shoulders alone read ~70 deg (left), with the hips
    # the magnitude lands in front_left
    k = kps(20, 28, nose=(0.9, 0.9), eyes=(0.9, 0.5), ears=(0.9, 0.1), nose_dx=-10)
    assert bin_of(k) == 'left'
    fr = FrontalRatio()
    for yaw in range(0, 360, 15):
        c = math.cos(math.radians(yaw))
        fr.add(kps(60 * c, 40 * c))
    assert fr.value == pytest.approx(0.6, abs=0.03) and fr.hip_value == pytest.approx(0.4, abs=0.03)
    assert bin_of(k, fr.value, fr.hip_value) == 'front_left'
    assert FrontalRatio().hip_value is None
