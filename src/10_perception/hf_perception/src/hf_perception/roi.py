"""Second, zoomed detector pass on a region of interest (ROS-free): far people in a wide-angle image.

A person 7-8 m from the fisheye (f = 262 px) is ~55 px tall and ~15 px wide; the whole 640 x 480 image
letterboxed to the detector's 448 input shrinks them to ~33 px, where YOLO11n-pose scores them below the
threshold or not at all (hf_sim's perception benchmark: fisheye recall 0.75 at 8 m, 0.92 at 7 m). People that
far away are all near the horizon of a level-mounted camera, so a band around it, run through the detector
on its own at ~1.8x the scale, finds them for ~60 % of one full-image pass.

`roi_box` turns the `far_roi` fractions into pixels; `merge_roi` keeps the ROI detections that are not cut by
the band's inner edges (a near person crossing the band is the full pass's) and removes duplicates by NMS.
"""
from typing import List, Optional, Sequence, Tuple

import cv2
import numpy as np


def roi_box(frac: Sequence[float], width: int, height: int) -> Optional[Tuple[int, int, int, int]]:
    """(x0, y0, x1, y1) pixels of the fractions [x0, y0, x1, y1] of a width x height image; None when the
    list is empty (off) or the region has no area."""
    if not frac:
        return None
    x0, y0 = int(round(frac[0] * width)), int(round(frac[1] * height))
    x1, y1 = int(round(frac[2] * width)), int(round(frac[3] * height))
    x0, y0, x1, y1 = max(0, x0), max(0, y0), min(width, x1), min(height, y1)
    if x1 - x0 < 32 or y1 - y0 < 32:
        return None
    return x0, y0, x1, y1


def valid_fractions(v) -> bool:
    """[] (off) or [x0, y0, x1, y1] with 0 <= x0 < x1 <= 1 and 0 <= y0 < y1 <= 1."""
    if not isinstance(v, list):
        return False
    if not v:
        return True
    if len(v) != 4 or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
        return False
    x0, y0, x1, y1 = (float(x) for x in v)
    return 0.0 <= x0 < x1 <= 1.0 and 0.0 <= y0 < y1 <= 1.0


def shift(dets, x0: int, y0: int):
    """Detections of a crop (hf_perception.detector.Detection) moved into the full image, in place."""
    for d in dets:
        d.bbox = (d.bbox[0] + x0, d.bbox[1] + y0, d.bbox[2], d.bbox[3])
        d.keypoints[:, 0] += x0
        d.keypoints[:, 1] += y0
    return dets


def merge_roi(full: List, roi: List, box: Tuple[int, int, int, int], width: int, height: int,
              nms_iou: float = 0.5, edge_px: float = 2.0) -> List:
    """The full pass's detections plus the ROI pass's (already in image coordinates) that lie inside the
    region, i.e. do not touch an edge of it that is not also an image edge; duplicates (IoU > nms_iou)
    keep the higher score. Sorted by score."""
    x0, y0, x1, y1 = box
    keep = []
    for d in roi:
        bx0, by0 = d.bbox[0], d.bbox[1]
        bx1, by1 = bx0 + d.bbox[2], by0 + d.bbox[3]
        cut = ((x0 > 0 and bx0 <= x0 + edge_px) or (y0 > 0 and by0 <= y0 + edge_px)
               or (x1 < width and bx1 >= x1 - edge_px) or (y1 < height and by1 >= y1 - edge_px))
        if not cut:
            keep.append(d)
    dets = list(full) + keep
    if not keep:
        return sorted(dets, key=lambda d: -d.score)
    idx = cv2.dnn.NMSBoxes([list(d.bbox) for d in dets], [d.score for d in dets], 0.0, nms_iou)
    out = [dets[i] for i in np.array(idx).reshape(-1)]
    return sorted(out, key=lambda d: -d.score)
