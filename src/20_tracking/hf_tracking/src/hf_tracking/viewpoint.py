"""Viewpoint of a person w.r.t. the camera, from COCO keypoints (ROS-free).

Signed body yaw in degrees: 0 = facing the camera, +-180 = back to it, +90 = the person's LEFT side faces
the camera (they look toward the image left), -90 = their right side. Cues, as in the issue:

* shoulder width vs torso height: |cos(yaw)| ~ shoulder span / (ratio x shoulder-to-hip length);
* face visibility (nose + an eye) and the left/right order of the shoulders: front or back half;
* the side: where the nose lies relative to the shoulder centre, else which ear alone is visible.

`Person.viewpoint_deg` (when finite; hf_perception gives the unsigned 0..180, hf_sim a signed value with the
opposite sign convention) fixes only the magnitude; the side always comes from the keypoints. A sample whose bin cannot be decided gets bin -1 (kept, but not counted).

The frontal shoulder/torso ratio depends on the person (build, clothes) and on the camera (height, lens):
`FrontalRatio` learns it from a person's own samples (a high percentile of |span| / torso over a 360-degree
registration, which starts facing the robot), and viewpoint(person, frontal_ratio=r) then takes the
magnitude from the keypoints with that ratio instead of Person.viewpoint_deg. hf_sim's rendered people
showed why: YOLO11n-pose's frontal ratio on them is ~0.6 (the fixed 0.75 read every frontal view as ~40 deg,
never 'front', and the registration covered 2-4 of 8 bins).
"""
import math

import numpy as np

from hf_common.types import KP

BIN_NAMES = ('front', 'front_left', 'left', 'back_left', 'back', 'back_right', 'right', 'front_right')
N_BINS = len(BIN_NAMES)


def _ok(kps, name, min_conf):
    return kps[KP[name], 2] >= min_conf


def keypoint_yaw(kps, min_conf=0.3, frontal_ratio=0.75, face_conf=0.5, apart=0.3, ear_gap=0.2):
    """(unsigned yaw 0..180 or NaN, side +1 left / -1 right / 0 unknown) from keypoints.

    Front or back half: when the shoulders are clearly apart (|cos yaw| > `apart`) their left/right order
    decides unless the whole face (nose and both eyes >= `face_conf`) is seen; otherwise any face (nose + an
    eye) means front. Side: the nose offset from the shoulder centre, else the one visible ear, else the
    clearly more confident ear (by > `ear_gap`). On hf_sim's rendered people (sim_perception_benchmark.py)
    the pose detector still gave nose and one eye at 0.3-0.8 in back-oblique views (120-150 deg), which
    the face-only rule read as front; the ear rule decides the side of many back-oblique views."""
    kps = np.asarray(kps, np.float64).reshape(17, 3)
    face = _ok(kps, 'nose', min_conf) and (_ok(kps, 'l_eye', min_conf) or _ok(kps, 'r_eye', min_conf))
    whole_face = min(kps[KP['nose'], 2], kps[KP['l_eye'], 2], kps[KP['r_eye'], 2]) >= face_conf
    side = 0
    yaw = math.nan
    if _ok(kps, 'l_shoulder', min_conf) and _ok(kps, 'r_shoulder', min_conf):
        ls, rs = kps[KP['l_shoulder'], :2], kps[KP['r_shoulder'], :2]
        span = ls[0] - rs[0]            # > 0: left shoulder on the image right = facing the camera
        centre = (ls + rs) / 2.0
        c = math.nan
        if _ok(kps, 'l_hip', min_conf) and _ok(kps, 'r_hip', min_conf):
            hips = (kps[KP['l_hip'], :2] + kps[KP['r_hip'], :2]) / 2.0
            torso = float(np.hypot(*(hips - centre)))
            if torso > 1.0:
                c = min(abs(span) / (frontal_ratio * torso), 1.0)
        if math.isfinite(c) and c > apart:
            front = whole_face or (span > 0 and face)
        else:
            # front half: the face is visible (or at least the nose, with the shoulders in frontal order)
            front = face or (_ok(kps, 'nose', min_conf) and span > 0)
        if math.isfinite(c):
            a = math.degrees(math.acos(c))
            yaw = a if front else 180.0 - a
        else:
            yaw = 0.0 if front else 180.0
        if _ok(kps, 'nose', min_conf):
            dx = kps[KP['nose'], 0] - centre[0]
            if abs(dx) > 0.1 * max(abs(span), 4.0):
                side = 1 if dx < 0 else -1
        if side == 0:
            le, re = _ok(kps, 'l_ear', min_conf), _ok(kps, 'r_ear', min_conf)
            if le != re:
                side = 1 if le else -1
            elif le and re and abs(kps[KP['l_ear'], 2] - kps[KP['r_ear'], 2]) > ear_gap:
                side = 1 if kps[KP['l_ear'], 2] > kps[KP['r_ear'], 2] else -1
    return yaw, side


def shoulder_ratio(kps, min_conf=0.3):
    """|shoulder span| / shoulder-to-hip length (NaN without both shoulders and both hips)."""
    kps = np.asarray(kps, np.float64).reshape(17, 3)
    if not all(_ok(kps, n, min_conf) for n in ('l_shoulder', 'r_shoulder', 'l_hip', 'r_hip')):
        return math.nan
    ls, rs = kps[KP['l_shoulder'], :2], kps[KP['r_shoulder'], :2]
    hips = (kps[KP['l_hip'], :2] + kps[KP['r_hip'], :2]) / 2.0
    torso = float(np.hypot(*(hips - (ls + rs) / 2.0)))
    return abs(float(ls[0] - rs[0])) / torso if torso > 1.0 else math.nan


class FrontalRatio:
    """Running estimate of one person's frontal shoulder/torso ratio: the `percentile` of the ratios seen
    (a turning person shows every yaw; the high end is the frontal/back view), clipped to [lo, hi]; None
    before `min_samples` ratios."""

    def __init__(self, percentile=90.0, min_samples=5, lo=0.4, hi=1.0):
        self.percentile, self.min_samples, self.lo, self.hi = percentile, min_samples, lo, hi
        self.ratios = []

    def add(self, kps, min_conf=0.3):
        r = shoulder_ratio(kps, min_conf)
        if math.isfinite(r):
            self.ratios.append(r)

    @property
    def value(self):
        if len(self.ratios) < self.min_samples:
            return None
        return float(np.clip(np.percentile(self.ratios, self.percentile), self.lo, self.hi))


def viewpoint(person, min_conf=0.3, frontal_ratio=None):
    """Signed viewpoint in degrees (NaN when unknown) of an hf_common.types.Person. With frontal_ratio
    (this person's, see FrontalRatio) the magnitude comes from the keypoints alone."""
    if frontal_ratio is not None:
        yaw, side = keypoint_yaw(person.keypoints, min_conf, frontal_ratio)
        v = math.nan
    else:
        yaw, side = keypoint_yaw(person.keypoints, min_conf)
        v = float(person.viewpoint_deg) if person.viewpoint_deg is not None else math.nan
    if math.isfinite(v):
        # only the magnitude is used: Person.msg defines 0..180, and signed sources disagree on the sign
        # (hf_sim's sign is the opposite of ours); the side always comes from the keypoints
        v = abs(math.degrees(math.atan2(math.sin(math.radians(v)), math.cos(math.radians(v)))))
        yaw = v
    if not math.isfinite(yaw):
        return math.nan
    if side == 0:
        # front / back are unambiguous without a side; the in-between bins are not
        if yaw <= 22.5 or yaw >= 157.5:
            return yaw
        return math.nan
    return side * yaw


def viewpoint_bin(deg):
    """Bin index 0..7 (BIN_NAMES) of a signed viewpoint, -1 when unknown."""
    if deg is None or not math.isfinite(deg):
        return -1
    d = (deg + 22.5) % 360.0
    return int(d // 45.0) % N_BINS
