"""Keypoints of small people from a second pose pass on their own crop (ROS-free).

The full-image pass sees a person 5-8 m away at ~0.6 px per image px (640 x 480 letterboxed to 448); its
keypoints are coarse, and for back views at that size YOLO11n-pose often reports a mirrored, frontal skeleton
(nose and eyes confident, shoulders and hips in frontal order), which puts the viewpoint into the wrong half.
Run on a square crop around the person (`margin` x its box, padded grey outside the image), letterboxed to
`input_size`, the same network gives keypoints at up to several times the resolution. The crop's detection
that overlaps the original box most (IoU > `min_iou`) replaces the keypoints; the box and score stay the full
pass's. Only people whom the crop magnifies are refined (a near person already has enough pixels).
hf_sim's perception benchmark: viewpoint bins within one bin 0.91 -> 0.95 (docs/hf_sim.md).
"""
from typing import Optional, Sequence

import cv2
import numpy as np

from hf_common.geometry import iou


def person_crop(bgr: np.ndarray, box: Sequence[float], margin: float = 1.3):
    """(crop, x0, y0): the square of side margin x max(w, h) centred on the box, grey where outside the image."""
    H, W = bgr.shape[:2]
    x, y, w, h = box
    side = max(w, h) * margin
    x0, y0 = int(round(x + w / 2 - side / 2)), int(round(y + h / 2 - side / 2))
    x1, y1 = int(round(x0 + side)), int(round(y0 + side))
    inner = bgr[max(0, y0):min(H, y1), max(0, x0):min(W, x1)]
    crop = cv2.copyMakeBorder(inner, max(0, -y0), max(0, y1 - H), max(0, -x0), max(0, x1 - W),
                              cv2.BORDER_CONSTANT, value=(114, 114, 114))
    return crop, x0, y0


def zoom(box: Sequence[float], full_scale: float, input_size: int, border: int, margin: float = 1.3) -> float:
    """How much larger the crop pass sees the person than the full pass (full_scale: network px per image px)."""
    side = max(box[2], box[3]) * margin
    return (input_size - 2 * border) / max(side, 1.0) / max(full_scale, 1e-9)


def refine_keypoints(detector, bgr: np.ndarray, box: Sequence[float], input_size: int, margin: float = 1.3,
                     min_iou: float = 0.5) -> Optional[np.ndarray]:
    """17x3 keypoints (image px) of the person in `box` from `detector` (hf_perception.detector.PoseDetector)
    run on its crop at `input_size`; None when the crop pass does not find it."""
    crop, x0, y0 = person_crop(bgr, box, margin)
    if crop.shape[0] < 8 or crop.shape[1] < 8:
        return None
    best, best_iou = None, min_iou
    for d in detector.detect(crop, input_size):
        b = (d.bbox[0] + x0, d.bbox[1] + y0, d.bbox[2], d.bbox[3])
        o = iou(b, box)
        if o > best_iou:
            best, best_iou = d, o
    if best is None:
        return None
    k = best.keypoints.copy()
    k[:, 0] += x0
    k[:, 1] += y0
    return k
