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


def _sgn(x):
    return 1 if x > 0 else (-1 if x < 0 else 0)


def keypoint_yaw(kps, min_conf=0.3, frontal_ratio=0.75, face_conf=0.5, hip_ratio=None):
    """(unsigned yaw 0..180 or NaN, side +1 left / -1 right / 0 unknown) from keypoints.

    Magnitude: |cos yaw| = shoulder span / (frontal_ratio x shoulder-to-hip length); with `hip_ratio` (the
    person's frontal hip span / torso, FrontalRatio.hip_value) the mean of that and the hips' own cue
    (YOLO11n-pose collapses the far shoulder of oblique views more than the far hip).
    Front or back half: a majority of three votes, the left/right order of the shoulders, the same order of
    the hips (COCO's left joints appear on the image right when the person faces the camera) and the face
    (nose and an eye >= `face_conf`: front, else back); a tie goes to the face.
    Side: a majority of the eyes' and the ears' confidence order (the eye / ear on the side turned to the
    camera is the more confident one) and the nose offset from the shoulder centre (toward the image left:
    the person looks to its left).
    On hf_sim's rendered people (sim_perception_benchmark.py, seeds 24 and 25) each vote alone decides the
    half in 0.87-0.94 / the side in 0.85-1.00 of the views; the earlier rule (face first, the shoulder order
    only when the shoulders were clearly apart, the nose before the ears) put 14-17 % of the views into the
    wrong half or side, the majority 8-9 %."""
    kps = np.asarray(kps, np.float64).reshape(17, 3)
    if not (_ok(kps, 'l_shoulder', min_conf) and _ok(kps, 'r_shoulder', min_conf)):
        return math.nan, 0
    ls, rs = kps[KP['l_shoulder'], :2], kps[KP['r_shoulder'], :2]
    span = ls[0] - rs[0]            # > 0: left shoulder on the image right = facing the camera
    centre = (ls + rs) / 2.0
    hspan = 0.0
    c = math.nan
    if _ok(kps, 'l_hip', min_conf) and _ok(kps, 'r_hip', min_conf):
        lh, rh = kps[KP['l_hip'], :2], kps[KP['r_hip'], :2]
        hspan = lh[0] - rh[0]
        torso = float(np.hypot(*((lh + rh) / 2.0 - centre)))
        if torso > 1.0:
            c = min(abs(span) / (frontal_ratio * torso), 1.0)
            if hip_ratio is not None:
                c = 0.5 * (c + min(abs(hspan) / (hip_ratio * torso), 1.0))
    face = min(kps[KP['nose'], 2], max(kps[KP['l_eye'], 2], kps[KP['r_eye'], 2])) >= face_conf
    face_vote = 1 if face else -1
    half = _sgn(span) + _sgn(hspan) + face_vote
    front = half > 0 if half != 0 else face
    side = _sgn(kps[KP['l_eye'], 2] - kps[KP['r_eye'], 2]) + _sgn(kps[KP['l_ear'], 2] - kps[KP['r_ear'], 2])
    if _ok(kps, 'nose', min_conf):
        dx = kps[KP['nose'], 0] - centre[0]
        if abs(dx) > 0.1 * max(abs(span), 4.0):
            side -= _sgn(dx)
    if math.isfinite(c):
        a = math.degrees(math.acos(c))
        yaw = a if front else 180.0 - a
    else:
        yaw = 0.0 if front else 180.0
    return yaw, _sgn(side)


def shoulder_ratio(kps, min_conf=0.3, joints=('l_shoulder', 'r_shoulder')):
    """|span of `joints` (shoulders, or hips)| / shoulder-to-hip length (NaN without both shoulders and
    both hips)."""
    kps = np.asarray(kps, np.float64).reshape(17, 3)
    if not all(_ok(kps, n, min_conf) for n in ('l_shoulder', 'r_shoulder', 'l_hip', 'r_hip')):
        return math.nan
    ls, rs = kps[KP['l_shoulder'], :2], kps[KP['r_shoulder'], :2]
    hips = (kps[KP['l_hip'], :2] + kps[KP['r_hip'], :2]) / 2.0
    torso = float(np.hypot(*(hips - (ls + rs) / 2.0)))
    a, b = kps[KP[joints[0]], 0], kps[KP[joints[1]], 0]
    return abs(float(a - b)) / torso if torso > 1.0 else math.nan


def hip_ratio(kps, min_conf=0.3):
    """|hip span| / shoulder-to-hip length (NaN as shoulder_ratio)."""
    return shoulder_ratio(kps, min_conf, ('l_hip', 'r_hip'))


class FrontalRatio:
    """Running estimate of one person's frontal shoulder/torso ratio: the `percentile` of the ratios seen
    (a turning person shows every yaw; the high end is the frontal/back view), clipped to [lo, hi]; None
    before `min_samples` ratios. `hip_value`: the same for the hip span, clipped to [hip_lo, hi]."""

    def __init__(self, percentile=90.0, min_samples=5, lo=0.4, hi=1.0, hip_lo=0.2):
        self.percentile, self.min_samples, self.lo, self.hi, self.hip_lo = percentile, min_samples, lo, hi, hip_lo
        self.ratios = []
        self.hip_ratios = []

    def add(self, kps, min_conf=0.3):
        r = shoulder_ratio(kps, min_conf)
        if math.isfinite(r):
            self.ratios.append(r)
            self.hip_ratios.append(hip_ratio(kps, min_conf))

    def _value(self, ratios, lo):
        if len(ratios) < self.min_samples:
            return None
        return float(np.clip(np.percentile(ratios, self.percentile), lo, self.hi))

    @property
    def value(self):
        return self._value(self.ratios, self.lo)

    @property
    def hip_value(self):
        return self._value(self.hip_ratios, self.hip_lo)


def viewpoint(person, min_conf=0.3, frontal_ratio=None, hip_ratio=None):
    """Signed viewpoint in degrees (NaN when unknown) of an hf_common.types.Person. With frontal_ratio
    (this person's, see FrontalRatio; hip_ratio its hip_value) the magnitude comes from the keypoints alone."""
    if frontal_ratio is not None:
        yaw, side = keypoint_yaw(person.keypoints, min_conf, frontal_ratio, hip_ratio=hip_ratio)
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
