"""Market-1501 style cross-camera re-ID scoring (the protocol of ../shared/tools/reid_score.py), the fixed
split of identities hf_torso_market_v1 was trained on, and the pipeline's torso boxes of person crops.

Crop file names follow Market-1501: `PPPP_cC...` = person PPPP seen by camera C. Every crop is a query; its
gallery is every other crop except those of the same person in the same camera; queries whose person is in
no other camera are skipped. Returns rank-1 and mAP over the queries, rounded as reid_score.py rounds them.
"""
import glob
import os
import re
from typing import Dict, List, Sequence, Tuple

import numpy as np

MARKET_NAME = re.compile(r'^(-?\d+)_c(\d)')
# held-out identities: sorted identity folders, index % HOLDOUT_EVERY == HOLDOUT_OFFSET (108 of the 651 in
# ../shared/data/reid/market1501_train); hf_torso_market_v1 never trained on them
HOLDOUT_EVERY, HOLDOUT_OFFSET = 6, 3


def market_split(data_dir: str) -> Tuple[List[str], List[str]]:
    """(training identity folders, held-out identity folders) of a Market-1501 crop folder DIR/<pid>/*.jpg."""
    ids = sorted(d for d in os.listdir(data_dir) if os.path.isdir(os.path.join(data_dir, d)))
    held = [p for i, p in enumerate(ids) if i % HOLDOUT_EVERY == HOLDOUT_OFFSET]
    held_set = set(held)
    return [p for p in ids if p not in held_set], held


def list_crops(data_dir: str, ids: Sequence[str]) -> List[str]:
    out: List[str] = []
    for p in ids:
        out += sorted(glob.glob(os.path.join(data_dir, p, '*.jpg')))
    return out


def pose_torso_box_of_crop(pipe, bgr):
    """The pipeline's pose-induced torso box of a one-person crop: the detection overlapping the crop most
    (`pipe` a PerceptionPipeline, e.g. pose_input_size 256 for 64x128 crops); None without one."""
    from hf_common.geometry import iou
    from hf_perception import geometry as G
    H, W = bgr.shape[:2]
    persons, _ = pipe.detect(bgr)
    best = max(persons, key=lambda q: iou(q.bbox, (0, 0, W, H)), default=None)
    if best is None or best.torso_bbox is None:
        return None
    return G.clip_box(best.torso_bbox, W, H)


def market_pid_cam(path: str) -> Tuple[int, int]:
    """(person id, camera) of a Market-1501 file name; ValueError when the name does not follow it."""
    m = MARKET_NAME.match(os.path.basename(path))
    if m is None:
        raise ValueError('%s: not a Market-1501 crop name (PPPP_cC...)' % path)
    return int(m.group(1)), int(m.group(2))


def cross_camera_scores(paths: Sequence[str], X: np.ndarray) -> Dict[str, float]:
    pc = np.array([market_pid_cam(p) for p in paths]).reshape(-1, 2)
    pid, cam = pc[:, 0], pc[:, 1]
    X = np.asarray(X, np.float64)
    X = X / np.linalg.norm(X, axis=1, keepdims=True).clip(1e-12)
    S = X @ X.T
    r1, aps = [], []
    for i in range(len(paths)):
        keep = ~((pid == pid[i]) & (cam == cam[i]))
        if not np.any(keep & (pid == pid[i])):
            continue
        order = np.argsort(-S[i][keep])
        match = (pid[keep] == pid[i])[order]
        r1.append(match[0])
        hits = np.cumsum(match)
        aps.append(float(np.mean(hits[match] / (np.flatnonzero(match) + 1))))
    if not r1:
        return dict(rank1=float('nan'), mAP=float('nan'), queries=0)
    return dict(rank1=round(float(np.mean(r1)), 4), mAP=round(float(np.mean(aps)), 4), queries=len(r1))
