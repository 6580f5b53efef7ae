"""SORT-style multi-object tracker (ROS-free).

Constant-velocity Kalman filter on boxes (filterpy) with state [u, v, s, r, du, dv, ds] (centre, area,
aspect ratio), Hungarian assignment on IoU (scipy), track birth after `min_hits`, death after `max_age`
missed frames - as in Bewley et al., SORT (2016). Additions that keep identities through the short
occlusions of a crowd (no appearance needed):

* two-stage (cascade) association: tracks seen in the previous frame are matched first with the usual IoU
  gate; the remaining detections are then matched to *lost* tracks (missed for 1..max_age frames) with a
  looser gate that combines IoU and a scale-normalised centre distance, so a person re-emerging from an
  occlusion gets its old ID back instead of a new one;
* the predicted velocity of a lost track is damped so its predicted box does not run away;
* area velocity is frozen when the area would go non-positive (a known SORT failure).

`update()` takes an Nx4 array of (x, y, w, h) boxes (plus optional scores) and returns one `TrackOutput` per
confirmed track that was matched to a detection this frame, carrying the index of that detection so callers
can attach their per-detection data (keypoints, embeddings) to the track.
"""
import math
from dataclasses import dataclass
from typing import List, Optional

import numpy as np
from filterpy.kalman import KalmanFilter
from scipy.optimize import linear_sum_assignment

from hf_common.params import Param, non_negative, positive, unit_interval, validate

SORT_SCHEMA = {
    'max_age': Param(20, int, 'frames a track survives without a detection (SORT: 1)', lambda x: x >= 1),
    'min_hits': Param(3, int, 'detections before a track is reported (SORT: 3)', lambda x: x >= 1),
    'iou_threshold': Param(0.4, float, 'IoU gate of the first association stage (SORT: 0.3)', unit_interval),
    'lost_iou_threshold': Param(0.05, float, 'IoU gate for re-attaching lost tracks (2nd stage)',
                                unit_interval),
    'lost_center_gate': Param(1.5, float, 'max centre distance / sqrt(track area) for lost tracks',
                              non_negative),
    'lost_gate_ramp': Param(5, int, 'frames over which the lost-track gate grows from 0 to full (a person '
                            'does not jump far in one frame); 0 = full gate at once', lambda x: x >= 0),
    'lost_velocity_decay': Param(1.0, float, 'velocity factor per missed frame of a lost track',
                                 unit_interval),
    'max_size_change': Param(1.6, float, 'max height ratio between a lost track and its new detection',
                             lambda x: x >= 1.0),
    'min_score': Param(0.0, float, 'detections below this score are ignored', unit_interval),
    'cascade': Param(True, bool, 'two-stage association (False = original SORT: one IoU stage for all)'),
    'keep_confirmed': Param(True, bool, 'report a confirmed track as soon as it is re-attached (SORT: False)'),
    'report_lost': Param(False, bool, 'also report lost tracks (predicted boxes, det_index -1)'),
    'dt_nominal': Param(1.0, float, 'seconds of one predict step (1.0 = frame units)', positive),
}


def box_to_z(box):
    """(x, y, w, h) -> measurement (u, v, s, r)."""
    x, y, w, h = box
    return np.array([[x + w / 2.0], [y + h / 2.0], [w * h], [w / float(h)]])


def x_to_box(x):
    """State -> (x, y, w, h); returns NaNs when the area is not positive."""
    x = np.asarray(x, float).ravel()
    s, r = x[2], x[3]
    if not s > 0 or not r > 0:
        return np.array([np.nan] * 4)
    w = math.sqrt(s * r)
    h = s / w
    return np.array([x[0] - w / 2.0, x[1] - h / 2.0, w, h])


def iou_matrix(a, b):
    """IoU of every box in a (Nx4 xywh) against every box in b (Mx4 xywh)."""
    a = np.asarray(a, float).reshape(-1, 4)
    b = np.asarray(b, float).reshape(-1, 4)
    if len(a) == 0 or len(b) == 0:
        return np.zeros((len(a), len(b)))
    ax2, ay2 = a[:, 0] + a[:, 2], a[:, 1] + a[:, 3]
    bx2, by2 = b[:, 0] + b[:, 2], b[:, 1] + b[:, 3]
    iw = np.clip(np.minimum(ax2[:, None], bx2[None]) - np.maximum(a[:, 0][:, None], b[:, 0][None]), 0, None)
    ih = np.clip(np.minimum(ay2[:, None], by2[None]) - np.maximum(a[:, 1][:, None], b[:, 1][None]), 0, None)
    inter = iw * ih
    union = (a[:, 2] * a[:, 3])[:, None] + (b[:, 2] * b[:, 3])[None] - inter
    with np.errstate(invalid='ignore', divide='ignore'):
        out = np.where(union > 0, inter / union, 0.0)
    return np.nan_to_num(out)


def valid_boxes_mask(boxes):
    boxes = np.asarray(boxes, float).reshape(-1, 4)
    return np.all(np.isfinite(boxes), axis=1) & (boxes[:, 2] > 0) & (boxes[:, 3] > 0)


class KalmanBoxTrack:
    """One track: SORT's constant-velocity Kalman filter on (u, v, s, r)."""

    def __init__(self, box, track_id, dt=1.0):
        kf = KalmanFilter(dim_x=7, dim_z=4)
        kf.F = np.eye(7)
        kf.F[0, 4] = kf.F[1, 5] = kf.F[2, 6] = dt
        kf.H = np.zeros((4, 7))
        kf.H[:4, :4] = np.eye(4)
        kf.R[2:, 2:] *= 10.0
        kf.P[4:, 4:] *= 1000.0   # unobserved initial velocities: high uncertainty
        kf.P *= 10.0
        kf.Q[-1, -1] *= 0.01
        kf.Q[4:, 4:] *= 0.01
        kf.x[:4] = box_to_z(box)
        self.kf = kf
        self.id = track_id
        self.hits = 1
        self.hit_streak = 1
        self.age = 0
        self.time_since_update = 0
        self.last_box = np.asarray(box, float)

    def predict(self, dt=1.0, velocity_decay=1.0):
        self.kf.F[0, 4] = self.kf.F[1, 5] = self.kf.F[2, 6] = dt
        if self.time_since_update > 0 and velocity_decay < 1.0:
            self.kf.x[4:] *= velocity_decay
        if self.kf.x[6] * dt + self.kf.x[2] <= 0:
            self.kf.x[6] = 0.0
        self.kf.predict()
        self.age += 1
        if self.time_since_update > 0:
            self.hit_streak = 0
        self.time_since_update += 1
        return self.box()

    def update(self, box):
        self.time_since_update = 0
        self.hits += 1
        self.hit_streak += 1
        self.last_box = np.asarray(box, float)
        self.kf.update(box_to_z(box))

    def box(self):
        return x_to_box(self.kf.x)


@dataclass
class TrackOutput:
    track_id: int
    box: np.ndarray        # (x, y, w, h): the filtered box
    det_index: int         # index of the matched detection this frame, -1 when not matched (report_lost)
    time_since_update: int
    hits: int
    confirmed: bool = True  # False: tentative (not yet min_hits); only returned by update(all_tracks=True)


class SortTracker:
    """Multi-object tracker. `SortTracker(**SORT_ORIGINAL)` behaves like the original SORT."""

    def __init__(self, config: Optional[dict] = None, **kwargs):
        cfg = dict(config or {})
        cfg.update(kwargs)
        self.cfg = validate(SORT_SCHEMA, cfg, where='SortTracker')
        self.tracks: List[KalmanBoxTrack] = []
        self.frame_count = 0
        self._next_id = 1
        self.rejected_boxes = 0

    def reset(self):
        self.tracks = []
        self.frame_count = 0
        self._next_id = 1

    def update(self, boxes, scores=None, dt: float = None, all_tracks: bool = False) -> List[TrackOutput]:
        """Advance one frame with detections `boxes` (Nx4 x, y, w, h). Invalid boxes (NaN, inf,
        non-positive size) are skipped and counted in `rejected_boxes`; their index never appears.
        `dt` is the time since the previous call in the units of `dt_nominal` (default: one frame).
        `all_tracks` also returns the tentative (not yet confirmed) tracks matched this frame."""
        c = self.cfg
        dt = c['dt_nominal'] if dt is None else float(dt)
        if not math.isfinite(dt) or dt <= 0:
            raise ValueError('SortTracker.update: dt must be positive and finite, got %r' % dt)
        step = dt / c['dt_nominal']
        boxes = np.asarray(boxes, float).reshape(-1, 4) if boxes is not None and len(boxes) else \
            np.zeros((0, 4))
        keep = valid_boxes_mask(boxes)
        if scores is not None:
            scores = np.asarray(scores, float).reshape(-1)
            if len(scores) != len(boxes):
                raise ValueError('SortTracker.update: %d scores for %d boxes' % (len(scores), len(boxes)))
            keep &= np.nan_to_num(scores, nan=-1.0) >= c['min_score']
        self.rejected_boxes += int(np.count_nonzero(~valid_boxes_mask(boxes)))
        det_idx = np.flatnonzero(keep)
        dets = boxes[det_idx]
        self.frame_count += 1

        # predict; drop tracks whose prediction became invalid
        alive = []
        for t in self.tracks:
            b = t.predict(step, c['lost_velocity_decay'])
            if np.all(np.isfinite(b)):
                alive.append(t)
        self.tracks = alive
        preds = np.array([t.box() for t in self.tracks]).reshape(-1, 4)

        matched_det_for_track = {}
        unmatched_dets = list(range(len(dets)))
        # stage 1: tracks seen last frame
        if c['cascade']:
            recent = [i for i, t in enumerate(self.tracks) if t.time_since_update == 1]
            lost = [i for i, t in enumerate(self.tracks) if t.time_since_update > 1]
        else:
            recent, lost = list(range(len(self.tracks))), []
        if recent and unmatched_dets:
            iou = iou_matrix(preds[recent], dets[unmatched_dets])
            rows, cols = linear_sum_assignment(-iou)
            used = set()
            for r, cidx in zip(rows, cols):
                if iou[r, cidx] >= c['iou_threshold']:
                    matched_det_for_track[recent[r]] = unmatched_dets[cidx]
                    used.add(unmatched_dets[cidx])
            lost += [recent[r] for r in range(len(recent)) if recent[r] not in matched_det_for_track]
            unmatched_dets = [d for d in unmatched_dets if d not in used]
        else:
            lost += recent
        # stage 2: lost tracks (and stage-1 leftovers) with a looser IoU + centre-distance gate
        if c['cascade'] and lost and unmatched_dets:
            cost = self._lost_cost(preds[lost], [self.tracks[i] for i in lost], dets[unmatched_dets])
            rows, cols = linear_sum_assignment(cost)
            used = set()
            for r, cidx in zip(rows, cols):
                if cost[r, cidx] < 1e5:
                    matched_det_for_track[lost[r]] = unmatched_dets[cidx]
                    used.add(unmatched_dets[cidx])
            unmatched_dets = [d for d in unmatched_dets if d not in used]

        for ti, di in matched_det_for_track.items():
            self.tracks[ti].update(dets[di])
        for di in unmatched_dets:
            self.tracks.append(KalmanBoxTrack(dets[di], self._next_id))
            self._next_id += 1

        det_of = {}
        for ti, di in matched_det_for_track.items():
            det_of[id(self.tracks[ti])] = di
        n_old = len(self.tracks) - len(unmatched_dets)
        for k, di in enumerate(unmatched_dets):
            det_of[id(self.tracks[n_old + k])] = di
        out = []
        survivors = []
        for t in self.tracks:
            if t.time_since_update > c['max_age']:
                continue
            survivors.append(t)
            if t.time_since_update == 0:
                confirmed = (t.hit_streak >= c['min_hits'] or self.frame_count <= c['min_hits']
                             or (c['keep_confirmed'] and t.hits >= c['min_hits']))
                if confirmed or all_tracks:
                    out.append(TrackOutput(t.id, t.box(), int(det_idx[det_of[id(t)]]), 0, t.hits, confirmed))
            elif c['report_lost'] and t.hits >= c['min_hits']:
                out.append(TrackOutput(t.id, t.box(), -1, t.time_since_update, t.hits))
        self.tracks = survivors
        return out

    def _lost_cost(self, preds, tracks, dets):
        c = self.cfg
        iou = iou_matrix(preds, dets)
        cost = np.full(iou.shape, 1e6)
        pc = preds[:, :2] + preds[:, 2:] / 2.0
        dc = dets[:, :2] + dets[:, 2:] / 2.0
        for i, t in enumerate(tracks):
            ref = t.last_box
            scale = math.sqrt(max(ref[2] * ref[3], 1e-6))
            # the gate widens slowly with the time the track has been lost
            gate = c['lost_center_gate'] * (1.0 + 0.05 * min(t.time_since_update, 20))
            if c['lost_gate_ramp'] > 0:
                gate *= min(1.0, t.time_since_update / float(c['lost_gate_ramp']))
            d = np.linalg.norm(dc - pc[i], axis=1) / scale
            ratio = np.maximum(dets[:, 3] / ref[3], ref[3] / dets[:, 3])
            ok = ((iou[i] >= c['lost_iou_threshold']) | (d <= gate)) & (d <= 2 * gate) & \
                 (ratio <= c['max_size_change'])
            cost[i, ok] = d[ok] - iou[i, ok]
        return cost


# The settings of the original SORT (abewley/sort defaults), for comparison in the benchmark.
SORT_ORIGINAL = dict(max_age=1, min_hits=3, iou_threshold=0.3, cascade=False, keep_confirmed=False,
                     lost_velocity_decay=1.0)
