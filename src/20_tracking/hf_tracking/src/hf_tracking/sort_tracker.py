"""SORT-style multi-object tracker (ROS-free), with the association steps of OC-SORT and ByteTrack.

Constant-velocity Kalman filter on boxes (SORT's, see BoxKalman) with state [u, v, s, r, du, dv, ds] (centre, area,
aspect ratio), Hungarian assignment on IoU (scipy), track birth after `min_hits`, death after `max_age` -
as in Bewley et al., SORT (2016). Every parameter that describes time is in seconds: a track's age is the sum
of the `dt` passed to `update()` (the nodes: stamp differences; the MOT runner: 1 / the sequence's frame
rate), so the same settings mean the same thing at 7 and at 30 frames/s. The Kalman filter keeps SORT's noise
per frame: one predict step is `dt_nominal` seconds.

Association steps, each switchable (the defaults are chosen by leave-one-sequence-out cross-validation on
MOT15, see docs/hf_tracking.md):

* `high_score` (ByteTrack, Zhang et al. 2022): detections scored at least `high_score` are associated first
  and may start tracks; those between `min_score` and `high_score` are only used in a second pass, to extend
  tracks seen in the previous frame that the first pass left unmatched (IoU >= `low_iou_threshold`);
* `direction_weight` (OC-SORT's velocity direction consistency, Cao et al. 2023): the cosine-like agreement
  between a track's recent direction of motion (over `direction_window` s of observations) and the direction
  from its observation that long ago to a detection is added, weighted by the detection score, to the IoU of
  the first pass (assignment only; the gate stays on IoU);
* `cascade`: tracks seen in the previous frame are matched first; the remaining detections are then matched
  to *lost* tracks with a looser gate that combines IoU and a scale-normalised centre distance, so a person
  re-emerging from an occlusion gets its old ID back; `cascade` False = one IoU pass over all tracks (SORT,
  OC-SORT);
* `ocr` (OC-SORT's observation-centric recovery): tracks still unmatched are matched to the detections still
  unmatched by the IoU of the track's *last observed* box (not its drifting prediction);
* `oru` (OC-SORT's observation-centric re-update): when a lost track is matched again, its filter is rolled
  back to the last observation and re-run over a virtual trajectory interpolated to the new detection, so
  the velocity error accumulated while it coasted does not persist.

Also: the velocity of a lost track can be damped (`lost_velocity_decay`), and the area velocity is frozen
when the area would go non-positive (a known SORT failure).

`update()` takes an Nx4 array of (x, y, w, h) boxes (plus optional scores) and returns one `TrackOutput` per
confirmed track that was matched to a detection this frame, carrying the index of that detection so callers
can attach their per-detection data (keypoints, embeddings) to the track.
"""
import math
from collections import deque
from dataclasses import dataclass
from typing import List, Optional

import numpy as np
from scipy.optimize import linear_sum_assignment

from hf_common.geometry import iou_matrix
from hf_common.params import Param, non_negative, positive, unit_interval, validate

# deletion tolerance (s): ages are sums of float dts, so a track of exactly max_age must not die by rounding
_AGE_EPS = 1e-6

SORT_SCHEMA = {
    'max_age': Param(2.0, float, 's a track survives without a detection (original SORT: one frame)', positive),
    'min_hits': Param(3, int, 'detections before a track is reported (SORT: 3)', lambda x: x >= 1),
    'iou_threshold': Param(0.3, float, 'IoU gate of the first association pass (SORT: 0.3)', unit_interval),
    'min_score': Param(0.1, float, 'detections below this score are ignored (ByteTrack: 0.1)', unit_interval),
    'high_score': Param(0.7, float, 'ByteTrack: detections below this (and >= min_score) only extend tracks '
                        'seen in the previous frame, in a second pass; they never start a track. 0 = off',
                        unit_interval),
    'low_iou_threshold': Param(0.5, float, 'IoU gate of the low-score pass (ByteTrack: 0.5)', unit_interval),
    'low_max_gap': Param(0.0, float, 's: the low-score detections left after the lost-track pass also re-attach '
                         'confirmed tracks missed for at most this long (IoU with their prediction >= '
                         'low_iou_threshold); 0 = only tracks seen in the previous frame (ByteTrack)',
                         non_negative),
    'direction_weight': Param(0.0, float, "OC-SORT's velocity direction consistency: weight of the direction "
                              'agreement added to the IoU of the first pass (OC-SORT: 0.2); 0 = off',
                              non_negative),
    'direction_window': Param(0.2, float, 's of observations over which a track\'s direction is measured '
                              '(OC-SORT: 3 frames)', positive),
    'ocr': Param(False, bool, "OC-SORT's observation-centric recovery: a last pass matching unmatched tracks by "
                 'the IoU of their last observed box'),
    'oru': Param(True, bool, "OC-SORT's observation-centric re-update: a re-found track's filter is re-run "
                 'from its last observation over the interpolated gap'),
    'cascade': Param(True, bool, 'two-stage association: tracks seen last frame first, then lost tracks with '
                     'the looser gate below (False = one IoU pass over all tracks, as SORT and OC-SORT)'),
    'lost_iou_threshold': Param(0.05, float, 'cascade: IoU gate for re-attaching lost tracks', unit_interval),
    'lost_center_gate': Param(1.5, float, 'cascade: max centre distance / sqrt(track area) for lost tracks',
                              non_negative),
    'lost_gate_ramp': Param(0.3, float, 'cascade: s over which the lost-track gate grows from 0 to full (a '
                            'person does not jump far at once); 0 = full gate at once', non_negative),
    'lost_velocity_decay': Param(1.0, float, 'factor per second applied to the velocity of a lost track (1 = '
                                 'constant velocity)', unit_interval),
    'max_size_change': Param(1.6, float, 'cascade: max height ratio between a lost track and its new detection',
                             lambda x: x >= 1.0),
    'keep_confirmed': Param(True, bool, 'report a confirmed track as soon as it is re-attached (SORT: False)'),
    'report_lost': Param(False, bool, 'also report lost tracks (predicted boxes, det_index -1)'),
    'dt_nominal': Param(0.1, float, 's of one Kalman predict step (the frame period: 1 / the frame rate)',
                        positive),
}

# the lost-track gate widens with the time lost: +50 % per second, at most 2x (a person can have walked further)
_GATE_GROWTH_PER_S, _GATE_GROWTH_MAX = 0.5, 1.0


def sort_original(frame_rate: float) -> dict:
    """The settings of the original SORT (abewley/sort defaults) at `frame_rate` frames/s: a track survives one
    missed frame, one IoU pass, no re-attachment."""
    frame_rate = float(frame_rate)
    if not frame_rate > 0 or not math.isfinite(frame_rate):
        raise ValueError('sort_original: frame_rate must be positive, got %r' % frame_rate)
    return dict(max_age=1.0 / frame_rate, min_hits=3, iou_threshold=0.3, cascade=False, keep_confirmed=False,
                lost_velocity_decay=1.0, high_score=0.0, direction_weight=0.0, ocr=False, oru=False,
                dt_nominal=1.0 / frame_rate)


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


def _boxes_of(z):
    """Nx4 (u, v, s, r) -> Nx4 (x, y, w, h), NaN rows where the area or aspect ratio is not positive."""
    with np.errstate(invalid='ignore'):
        good = (z[:, 2] > 0) & (z[:, 3] > 0)
        w = np.sqrt(np.where(good, z[:, 2] * z[:, 3], np.nan))
        h = z[:, 2] / w
    return np.stack([z[:, 0] - w / 2.0, z[:, 1] - h / 2.0, w, h], axis=1)


def valid_boxes_mask(boxes):
    boxes = np.asarray(boxes, float).reshape(-1, 4)
    return np.all(np.isfinite(boxes), axis=1) & (boxes[:, 2] > 0) & (boxes[:, 3] > 0)


def _centre(box):
    return np.array([box[0] + box[2] / 2.0, box[1] + box[3] / 2.0])


class BoxKalman:
    """SORT's Kalman filter (the matrices of abewley/sort, as filterpy's KalmanFilter computes it: Joseph-form
    covariance update), written out for the 7-state / 4-measurement case: filterpy's generic code costs ~4x
    the time per track and frame, most of the tracker's budget."""
    R = np.diag([1.0, 1.0, 10.0, 10.0])
    Q = np.diag([1.0, 1.0, 1.0, 1.0, 0.01, 0.01, 0.0001])
    P0 = np.diag([10.0, 10.0, 10.0, 10.0, 10000.0, 10000.0, 10000.0])   # unobserved velocities: uncertain
    _IKH0 = np.eye(7)

    def __init__(self, z):
        self.x = np.zeros(7)
        self.x[:4] = z
        self.P = self.P0.copy()

    def predict(self, step=1.0):
        x, P = self.x, self.P
        x[:3] += step * x[4:]
        # P <- F P F^T + Q with F = [[I, step*E], [0, I]] (E couples u, v, s to their velocities)
        P[:3, :] += step * P[4:, :]
        P[:, :3] += step * P[:, 4:]
        P += self.Q

    def update(self, z):
        x, P = self.x, self.P
        S = P[:4, :4] + self.R
        K = P[:, :4].dot(np.linalg.inv(S))
        x += K.dot(z - x[:4])
        IKH = self._IKH0.copy()                 # I - K H: its first 4 columns are I - K, the rest I
        IKH[:, :4] -= K
        self.P = IKH.dot(P).dot(IKH.T) + K.dot(self.R).dot(K.T)


class KalmanBoxTrack:
    """One track: SORT's constant-velocity Kalman filter on (u, v, s, r), plus what OC-SORT needs: the recent
    observations (time, box) and the filter state at the last observation."""

    def __init__(self, box, track_id, t=0.0, direction_window=0.2):
        self.kf = BoxKalman(box_to_z(box).ravel())
        self.id = track_id
        self.hits = 1
        self.hit_streak = 1
        self.age = 0
        self.time_since_update = 0        # predict steps (frames) since the last detection
        self.last_box = np.asarray(box, float)
        self.t_last = float(t)            # time (s) of the last detection
        self.window = float(direction_window)
        self.obs = deque([(self.t_last, self.last_box)])   # observations within the direction window
        self.direction = np.zeros(2)      # unit vector of recent motion (0 until two observations)
        self._saved = (self.kf.x.copy(), self.kf.P.copy())   # filter state right after the last detection
        self._steps = []                  # predict steps since the last detection (for the re-update)

    def predict(self, step=1.0, velocity_decay=1.0):
        """Advance by `step` Kalman steps; `velocity_decay` is the factor to apply to a lost track's velocity."""
        if self.time_since_update > 0 and velocity_decay < 1.0:
            self.kf.x[4:] *= velocity_decay
        self._kf_predict(step)
        self._steps.append(step)
        self.age += 1
        if self.time_since_update > 0:
            self.hit_streak = 0
        self.time_since_update += 1

    def _kf_predict(self, step):
        kf = self.kf
        if kf.x[6] * step + kf.x[2] <= 0:
            kf.x[6] = 0.0
        kf.predict(step)

    def update(self, box, t, reupdate=False):
        box = np.asarray(box, float)
        if reupdate and len(self._steps) > 1:
            self._reupdate(box)
        else:
            self.kf.update(box_to_z(box).ravel())
        # OC-SORT's direction: from the oldest observation within the window (else the last one) to this one
        self.direction = _unit(_centre(box) - _centre(self.reference_observation(t)))
        while self.obs and self.obs[0][0] < t - self.window - _AGE_EPS:
            self.obs.popleft()
        self.obs.append((float(t), box))
        self.time_since_update = 0
        self.hits += 1
        self.hit_streak += 1
        self.last_box = box
        self.t_last = float(t)
        self._saved = (self.kf.x.copy(), self.kf.P.copy())
        self._steps = []

    def _reupdate(self, box):
        """OC-SORT's ORU: back to the state after the last detection, then predict + update along a virtual
        trajectory linearly interpolated (centre, width, height) from the last detection to `box`."""
        kf = self.kf
        kf.x, kf.P = self._saved[0].copy(), self._saved[1].copy()
        x1, y1 = _centre(self.last_box)
        w1, h1 = self.last_box[2], self.last_box[3]
        x2, y2 = _centre(box)
        w2, h2 = box[2], box[3]
        total = float(sum(self._steps))
        done = 0.0
        for step in self._steps:
            self._kf_predict(step)
            done += step
            f = done / total
            w, h = w1 + f * (w2 - w1), h1 + f * (h2 - h1)
            kf.update(np.array([x1 + f * (x2 - x1), y1 + f * (y2 - y1), w * h, w / h]))

    def reference_observation(self, t):
        """OC-SORT's previous observation for the direction cost: the oldest one within the window of `t`,
        else the last one."""
        for ts, b in self.obs:
            if ts >= t - self.window - _AGE_EPS:
                return b
        return self.last_box

    def box(self):
        return x_to_box(self.kf.x)


def _unit(v):
    n = math.hypot(v[0], v[1])
    return v / n if n > 1e-6 else np.zeros(2)


@dataclass
class TrackOutput:
    track_id: int
    box: np.ndarray        # (x, y, w, h): the filtered box
    det_index: int         # index of the matched detection this frame, -1 when not matched (report_lost)
    time_since_update: int  # frames since the last detection (0 when matched this frame)
    hits: int
    confirmed: bool = True  # False: tentative (not yet min_hits); only returned by update(all_tracks=True)


class SortTracker:
    """Multi-object tracker. `SortTracker(sort_original(fps))` behaves like the original SORT."""

    def __init__(self, config: Optional[dict] = None, **kwargs):
        cfg = dict(config or {})
        cfg.update(kwargs)
        self.cfg = validate(SORT_SCHEMA, cfg, where='SortTracker')
        self.tracks: List[KalmanBoxTrack] = []
        self.frame_count = 0
        self.time = 0.0
        self._next_id = 1
        self.rejected_boxes = 0

    def reset(self):
        self.tracks = []
        self.frame_count = 0
        self.time = 0.0
        self._next_id = 1

    def update(self, boxes, scores=None, dt: float = None, all_tracks: bool = False) -> List[TrackOutput]:
        """Advance one frame with detections `boxes` (Nx4 x, y, w, h). Invalid boxes (NaN, inf,
        non-positive size) are skipped and counted in `rejected_boxes`; their index never appears.
        `dt` is the time (s) since the previous call (default: `dt_nominal`, one frame).
        `all_tracks` also returns the tentative (not yet confirmed) tracks matched this frame."""
        c = self.cfg
        dt = c['dt_nominal'] if dt is None else float(dt)
        if not math.isfinite(dt) or dt <= 0:
            raise ValueError('SortTracker.update: dt must be positive and finite, got %r' % dt)
        det_idx, dets, det_scores = self._detections(boxes, scores)
        self.frame_count += 1
        self.time += dt
        now = self.time
        preds = self._predict(dt)
        matched, free_high = self._associate(preds, dets, det_scores)
        for ti, di in matched.items():
            self.tracks[ti].update(dets[di], now, reupdate=c['oru'])
        det_of = {id(self.tracks[ti]): di for ti, di in matched.items()}
        for di in free_high:
            t = KalmanBoxTrack(dets[di], self._next_id, now, c['direction_window'])
            self._next_id += 1
            self.tracks.append(t)
            det_of[id(t)] = di
        return self._outputs(now, det_idx, det_of, all_tracks)

    def _detections(self, boxes, scores):
        """(indices into `boxes`, Nx4 boxes, scores) of the valid detections scoring at least min_score."""
        c = self.cfg
        boxes = np.asarray(boxes, float).reshape(-1, 4) if boxes is not None and len(boxes) else \
            np.zeros((0, 4))
        keep = valid_boxes_mask(boxes)
        self.rejected_boxes += int(np.count_nonzero(~keep))
        if scores is not None:
            scores = np.asarray(scores, float).reshape(-1)
            if len(scores) != len(boxes):
                raise ValueError('SortTracker.update: %d scores for %d boxes' % (len(scores), len(boxes)))
            scores = np.nan_to_num(scores, nan=-1.0)
        else:
            scores = np.ones(len(boxes))
        keep &= scores >= c['min_score']
        det_idx = np.flatnonzero(keep)
        return det_idx, boxes[det_idx], scores[det_idx]

    def _predict(self, dt):
        """Kalman prediction of every track by dt; tracks whose prediction became invalid are dropped.
        Returns the predicted boxes (Nx4)."""
        c = self.cfg
        decay = c['lost_velocity_decay'] ** dt if c['lost_velocity_decay'] < 1.0 else 1.0
        for t in self.tracks:
            t.predict(dt / c['dt_nominal'], decay)
        preds = _boxes_of(np.array([t.kf.x[:4] for t in self.tracks]).reshape(-1, 4))
        ok = np.all(np.isfinite(preds), axis=1)
        if not ok.all():
            self.tracks = [t for t, k in zip(self.tracks, ok) if k]
            preds = preds[ok]
        return preds

    def _associate(self, preds, dets, det_scores):
        """The association passes; returns (track index -> detection index, high-score detections left free)."""
        c = self.cfg
        high = det_scores >= c['high_score']
        matched = {}                                    # track index -> detection index (into dets)
        free_high = [d for d in range(len(dets)) if high[d]]
        free_low = [d for d in range(len(dets)) if not high[d]]
        if c['cascade']:
            first = [i for i, t in enumerate(self.tracks) if t.time_since_update == 1]
        else:
            first = list(range(len(self.tracks)))
        # pass 1: IoU of the prediction (+ OC-SORT's direction term) with the high-score detections
        free_high = self._match_iou(first, free_high, preds, dets, det_scores, c['iou_threshold'], matched,
                                    c['direction_weight'])
        # pass 2 (ByteTrack): tracks seen last frame and still unmatched, with the low-score detections
        if free_low:
            recent = [i for i, t in enumerate(self.tracks) if t.time_since_update == 1 and i not in matched]
            self._match_iou(recent, free_low, preds, dets, det_scores, c['low_iou_threshold'], matched, 0.0)
        # pass 3 (cascade): lost tracks and leftovers with the looser IoU + centre-distance gate
        if c['cascade'] and free_high:
            lost = [i for i in range(len(self.tracks)) if i not in matched]
            if lost:
                cost = self._lost_cost(preds[lost], [self.tracks[i] for i in lost], dets[free_high])
                rows, cols = linear_sum_assignment(cost)
                used = set()
                for r, ci in zip(rows, cols):
                    if cost[r, ci] < 1e5:
                        matched[lost[r]] = free_high[ci]
                        used.add(free_high[ci])
                free_high = [d for d in free_high if d not in used]
        # pass 3b: confirmed tracks missed for a short time, with the low-score detections still free (after
        # the lost-track pass, so a high-score detection keeps the first claim on them). A detector that scores
        # a person low for a frame or two after a miss would otherwise leave the person without a track: a
        # low-score detection never starts one
        if free_low and c['low_max_gap'] > 0:
            short = [i for i, t in enumerate(self.tracks) if i not in matched and t.time_since_update > 1
                     and t.hits >= c['min_hits'] and self.time - t.t_last <= c['low_max_gap'] + _AGE_EPS]
            self._match_iou(short, [d for d in free_low if d not in matched.values()], preds, dets, det_scores,
                            c['low_iou_threshold'], matched, 0.0)
        # pass 4 (OC-SORT's OCR): the last observed box of the tracks still unmatched
        if c['ocr'] and free_high:
            left = [i for i in range(len(self.tracks)) if i not in matched]
            if left:
                last = np.array([self.tracks[i].last_box for i in left]).reshape(-1, 4)
                free_high = self._match_iou(list(range(len(left))), free_high, last, dets, det_scores,
                                            c['iou_threshold'], matched, 0.0, rows_to_tracks=left)
        return matched, free_high

    def _outputs(self, now, det_idx, det_of, all_tracks):
        """Deletes the tracks older than max_age; returns the confirmed (or all matched) and reported lost ones."""
        c = self.cfg
        out = []
        survivors = []
        for t in self.tracks:
            if now - t.t_last > c['max_age'] + _AGE_EPS:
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

    def _match_iou(self, rows_idx, free, boxes, dets, det_scores, gate, matched, direction_weight,
                   rows_to_tracks=None):
        """Hungarian on IoU between boxes[rows_idx] and dets[free] (plus the direction term); gated matches go
        into `matched` (track index -> det index). Returns the detections left free."""
        if not rows_idx or not free:
            return free
        tracks_idx = rows_to_tracks if rows_to_tracks is not None else rows_idx
        iou = iou_matrix(boxes[rows_idx], dets[free])
        score = iou
        if direction_weight > 0:
            score = iou + direction_weight * self._direction_agreement(tracks_idx, dets[free]) * \
                det_scores[free][None, :]
        rows, cols = linear_sum_assignment(-score)
        used = set()
        for r, ci in zip(rows, cols):
            if iou[r, ci] >= gate and tracks_idx[r] not in matched:
                matched[tracks_idx[r]] = free[ci]
                used.add(free[ci])
        return [d for d in free if d not in used]

    def _direction_agreement(self, tracks_idx, dets):
        """OC-SORT: (pi/2 - angle between the track's direction and the direction from its reference
        observation to each detection) / pi, in [-0.5, 0.5]; 0 for tracks without a direction yet."""
        out = np.zeros((len(tracks_idx), len(dets)))
        dc = dets[:, :2] + dets[:, 2:] / 2.0
        for k, ti in enumerate(tracks_idx):
            t = self.tracks[ti]
            if not t.direction.any():
                continue
            v = dc - _centre(t.reference_observation(self.time))
            n = np.hypot(v[:, 0], v[:, 1]) + 1e-6
            cos = np.clip((v[:, 0] * t.direction[0] + v[:, 1] * t.direction[1]) / n, -1.0, 1.0)
            out[k] = (np.pi / 2.0 - np.arccos(cos)) / np.pi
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
            lost_for = self.time - t.t_last
            # the gate widens slowly with the time the track has been lost
            gate = c['lost_center_gate'] * (1.0 + min(_GATE_GROWTH_PER_S * lost_for, _GATE_GROWTH_MAX))
            if c['lost_gate_ramp'] > 0:
                gate *= min(1.0, lost_for / c['lost_gate_ramp'])
            d = np.linalg.norm(dc - pc[i], axis=1) / scale
            ratio = np.maximum(dets[:, 3] / ref[3], ref[3] / dets[:, 3])
            ok = ((iou[i] >= c['lost_iou_threshold']) | (d <= gate)) & (d <= 2 * gate) & \
                 (ratio <= c['max_size_change'])
            cost[i, ok] = d[ok] - iou[i, ok]
        return cost


# The original SORT at the default frame period, for comparison (the MOT tools use sort_original(fps)).
SORT_ORIGINAL = sort_original(1.0 / SORT_SCHEMA['dt_nominal'].default)
