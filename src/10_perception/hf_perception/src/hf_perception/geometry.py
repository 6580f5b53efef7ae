"""Box geometry, pose-induced face/torso boxes, face-to-person matching and viewpoint (ROS-free, numpy).

Boxes are (x, y, w, h) tuples in pixels, top-left origin (as hf_common.types). Keypoints are (17, 3) arrays
of x, y, confidence in COCO order (hf_common.types.KP).
"""
import math
from typing import List, Optional, Sequence

import numpy as np
from scipy.optimize import linear_sum_assignment

from hf_common.geometry import iou_matrix
from hf_common.types import KP, Box, box_valid

NAN = float('nan')


def clip_box(box: Box, width: int, height: int) -> Optional[Box]:
    """Clip to the image; None when nothing is left."""
    x0, y0 = max(0.0, box[0]), max(0.0, box[1])
    x1, y1 = min(float(width), box[0] + box[2]), min(float(height), box[1] + box[3])
    if x1 - x0 < 1.0 or y1 - y0 < 1.0:
        return None
    return (x0, y0, x1 - x0, y1 - y0)


def scale_box(box: Box, factor: float) -> Box:
    cx, cy = box[0] + box[2] / 2.0, box[1] + box[3] / 2.0
    w, h = box[2] * factor, box[3] * factor
    return (cx - w / 2.0, cy - h / 2.0, w, h)


def _ok(kps: np.ndarray, names, min_conf: float) -> bool:
    return all(kps[KP[n], 2] >= min_conf for n in names)


def pose_face_box(kps: np.ndarray, min_conf: float = 0.5, eye_to_ear: float = 2.2) -> Optional[Box]:
    """The paper's pose-induced face box: a square centred between the ears, side = ear-to-ear distance.

    When an ear is not visible (a turned head) but both eyes and the nose are, the square is centred between
    the eyes with side `eye_to_ear` x the eye distance (the ear-to-ear / inter-pupil ratio of an adult
    head is about 2.2). None when neither is available (e.g. a person seen from behind has no visible nose
    and eyes): such a person gets a torso embedding only.
    """
    kps = np.asarray(kps, np.float64).reshape(17, 3)
    if _ok(kps, ('l_ear', 'r_ear'), min_conf):
        a, b = kps[KP['l_ear'], :2], kps[KP['r_ear'], :2]
        side = float(np.hypot(*(a - b)))
    elif _ok(kps, ('l_eye', 'r_eye', 'nose'), min_conf):
        a, b = kps[KP['l_eye'], :2], kps[KP['r_eye'], :2]
        side = float(np.hypot(*(a - b))) * eye_to_ear
    else:
        return None
    if not math.isfinite(side) or side < 2.0:
        return None
    c = (a + b) / 2.0
    return (float(c[0] - side / 2.0), float(c[1] - side / 2.0), side, side)


def pose_torso_box(kps: np.ndarray, body: Optional[Box] = None, min_conf: float = 0.5,
                   margin: float = 0.05) -> Optional[Box]:
    """The paper's pose-induced torso box: covers both shoulders and both hips.

    Needs both shoulders. When a hip is not visible (cut by the image border or occluded), the box extends
    down by 1.3 x the shoulder width, limited to the body box. `margin` pads the box by that fraction of its
    size on each side. None when the torso is not visible (Person.torso_bbox width 0).
    """
    kps = np.asarray(kps, np.float64).reshape(17, 3)
    if not _ok(kps, ('l_shoulder', 'r_shoulder'), min_conf):
        return None
    pts = [kps[KP['l_shoulder'], :2], kps[KP['r_shoulder'], :2]]
    shoulder_w = float(np.hypot(*(pts[0] - pts[1])))
    if _ok(kps, ('l_hip', 'r_hip'), min_conf):
        pts += [kps[KP['l_hip'], :2], kps[KP['r_hip'], :2]]
        pts = np.array(pts)
        x0, y0 = pts.min(0)
        x1, y1 = pts.max(0)
    else:
        pts = np.array(pts)
        x0, y0 = pts.min(0)
        x1, y1 = pts.max(0)
        y1 = y0 + max(1.3 * shoulder_w, y1 - y0)
        if box_valid(body):
            y1 = min(y1, body[1] + body[3])
    w, h = x1 - x0, y1 - y0
    # a side view collapses the shoulder span: keep the box at least 0.4 x as wide as it is tall
    if w < 0.4 * h:
        cx = (x0 + x1) / 2.0
        w = 0.4 * h
        x0 = cx - w / 2.0
    x0, y0 = x0 - margin * w, y0 - margin * h
    w, h = w * (1 + 2 * margin), h * (1 + 2 * margin)
    if not (math.isfinite(w) and math.isfinite(h)) or w < 2.0 or h < 2.0:
        return None
    return (float(x0), float(y0), float(w), float(h))


def fixed_torso_box(body: Box) -> Box:
    """Shoulders-to-hips part of an upright person's body box (x 20-80 %, y 18-55 %), for crops without
    keypoints (perceive_images --crops, benchmarks on labelled boxes)."""
    return (body[0] + 0.2 * body[2], body[1] + 0.18 * body[3], 0.6 * body[2], 0.37 * body[3])


def match_faces(pose_boxes: Sequence[Optional[Box]], face_boxes: Sequence[Box],
                min_iou: float = 0.75) -> List[Optional[int]]:
    """Assign detected face boxes to persons: optimal one-to-one assignment on IoU with the pose face
    boxes, keeping only pairs with IoU > min_iou. Returns, per person, the index of its face or None."""
    out: List[Optional[int]] = [None] * len(pose_boxes)
    if not len(pose_boxes) or not len(face_boxes):
        return out
    m = iou_matrix(pose_boxes, face_boxes)
    rows, cols = linear_sum_assignment(-m)
    for r, c in zip(rows, cols):
        if m[r, c] > min_iou:
            out[r] = int(c)
    return out


def viewpoint_deg(kps: np.ndarray, min_conf: float = 0.5, shoulder_to_torso: float = 0.75) -> float:
    """Coarse body yaw w.r.t. the camera from the keypoints: 0 = facing the camera, 180 = back to it.

    A person facing the camera has the left shoulder on the image right. The signed shoulder span divided by
    the span expected for a frontal torso (shoulder_to_torso x shoulder-to-hip length) is cos(yaw). Without
    hips, only the left/right order and the visibility of the face decide (0, 90 or 180). NaN when the
    shoulders are not visible.
    """
    kps = np.asarray(kps, np.float64).reshape(17, 3)
    if not _ok(kps, ('l_shoulder', 'r_shoulder'), min_conf):
        return NAN
    ls, rs = kps[KP['l_shoulder'], :2], kps[KP['r_shoulder'], :2]
    span = ls[0] - rs[0]
    face_visible = _ok(kps, ('nose',), min_conf) and (_ok(kps, ('l_eye',), min_conf)
                                                       or _ok(kps, ('r_eye',), min_conf))
    if _ok(kps, ('l_hip', 'r_hip'), min_conf):
        hips = (kps[KP['l_hip'], :2] + kps[KP['r_hip'], :2]) / 2.0
        torso_len = float(np.hypot(*(hips - (ls + rs) / 2.0)))
        if torso_len > 1.0:
            c = float(np.clip(span / (shoulder_to_torso * torso_len), -1.0, 1.0))
            yaw = math.degrees(math.acos(c))
            # the sign of the span is unreliable near 90 deg: let the face decide there
            if abs(c) < 0.25:
                yaw = min(yaw, 80.0) if face_visible else max(yaw, 100.0)
            return yaw
    if abs(span) < 2.0:
        return 90.0
    return 0.0 if span > 0 else 180.0
