"""TargetTracker: SORT tracks per camera + 360-degree registration + feature bank + re-id (ROS-free).

The node `tracking_node` and the in-process evaluation harness call exactly this class:

    tt = TargetTracker(config)                      # validated against SCHEMA (unknown key = ParamError)
    tt.set_active_camera('fisheye')
    tt.start_registration(duration, face_bank_size, torso_bank_size, camera)
    info = tt.update(frame: PersonFrame, camera_to_base: 4x4)   # -> TargetInfo of the active camera
    tt.need_embeddings                              # ask perception / sim for embeddings on the next frames
    tt.registration_feedback(), tt.registration_result()
    tt.save_bank(path), tt.load_bank(path), tt.clear_bank(), tt.bank
    tt.tracks(camera) -> PersonFrame with track_id set (tracking/<camera>/tracks)

Decisions (see docs/hf_tracking.md): the motion tracker (one SortTracker per camera) keeps the target's track
at camera rate; re-id runs only when the target is unknown/lost, when a periodic or event-triggered
appearance ("swap") check is due, and when a hand-over to the other camera must be confirmed. Every decision
copes with frames without embeddings. Ablations: use_reid, use_motion, use_face, use_torso.
`reid_mode`: 'paper' scores by the cosine to the bank; 'online' (beyond the paper) learns the target against
the other tracks seen beside it since registration (reid.OnlineClassifier).
Recorded video (follow_video): `set_registration_box(box)` before a registration frame names the subject (the
detection overlapping that box best), `finish_registration()` ends the registration after the last REG frame.
"""
import collections
import copy
import math
from dataclasses import dataclass, field, replace
from typing import Dict, List, Optional

import numpy as np

from hf_common import types as T
from hf_common.geometry import equidistant_ray, fit_velocity, iou_matrix
from hf_common.params import Param, ParamError, non_negative, one_of, positive, unit_interval, validate
from hf_tracking import reid
from hf_tracking.bank import BankError, FeatureBank, check_embedding
from hf_tracking.sort_tracker import SORT_SCHEMA, SortTracker, x_to_box
from hf_tracking.viewpoint import BIN_NAMES, N_BINS, FrontalRatio, viewpoint, viewpoint_bin

NAN = float('nan')

DEFAULT_THRESHOLDS = {
    'sim_face_v1': 0.8,      # hf_sim synthetic embeddings, designed around the paper's 0.8
    'sim_torso_v1': 0.8,
    'dlib_resnet_v1': 0.90,  # dlib ResNet face (= hf_perception's pairwise threshold; calibrate_face.py: 0.88..0.94 separates)
    'hf_torso_v1': 0.70,     # hf_perception torso: tests/benchmarks/calibrate_torso.py (FA 0.6 %, FR 48 %)
    'hf_torso_market_v1': 0.68,  # hf_perception's default torso model: calibrate_torso.py (FA 0.6 %, FR 40 %)
    'hf_torso_market_v2': 0.55,  # calibrate_torso.py (FA 0.6 %, FR 34 %)
}

# track continuity (pairwise cosine of one person's embeddings a second apart); not for the simulator's models,
# whose look-alike interferers are built to be near the target
DEFAULT_CONTINUITY = {
    'hf_torso_market_v1': 0.6,     # chosen leave-one-sequence-out on the real videos (docs/hf_tracking.md)
}

DEFAULT_CAMERAS = {
    # robot.yaml: fisheye equidistant f = 262 px; RGBD pinhole, 70 deg HFOV on 640 px -> f = 457 px
    'fisheye': {'model': 'equidistant', 'focal_px': 262.0, 'rate_hz': 15.0},
    'rgbd': {'model': 'pinhole', 'focal_px': 457.0, 'rate_hz': 15.0},
}

CAMERA_SCHEMA = {
    'model': Param('pinhole', str, 'equidistant or pinhole', lambda x: x in ('equidistant', 'pinhole')),
    'focal_px': Param(457.0, float, 'focal length in pixels', positive),
    'rate_hz': Param(15.0, float, 'nominal frame rate (Kalman step)', positive),
}


def _thresholds_ok(d):
    return all(isinstance(k, str) and isinstance(v, (int, float)) and not isinstance(v, bool)
               and -1.0 <= v <= 1.0 for k, v in d.items())


SCHEMA = {
    'use_reid': Param(True, bool, 'ablation w/o re-id: False = follow the registered track, adopt the nearest '
                      'track after a loss (paper baseline)'),
    'use_motion': Param(True, bool, 'ablation w/o motion: False = target chosen by re-id on every frame with '
                        'embeddings, unknown on frames without'),
    'use_face': Param(True, bool, 'ablation w/o face: ignore face embeddings'),
    'use_torso': Param(True, bool, 'ablation w/o torso: ignore torso embeddings'),
    'thresholds': Param(dict(DEFAULT_THRESHOLDS), dict, 'cosine threshold per embedding model name',
                        _thresholds_ok, 'dict model name -> cosine in [-1, 1]'),
    'bank_topk': Param({}, dict, 'per embedding model name: score a candidate by the mean cosine of its k '
                       'nearest bank embeddings instead of the cosine to the bank mean (models not listed: the '
                       "paper's bank mean)", lambda d: all(isinstance(k, str) and isinstance(v, int)
                                                          and not isinstance(v, bool) and v >= 0
                                                          for k, v in d.items()), 'dict model name -> k >= 0'),
    'reid_margin': Param(0.05, float, 'best candidate must beat the second best by this (excess over '
                         'threshold)', non_negative),
    'reid_confirmations': Param(3, int, 'consecutive frames with embeddings the same candidate must win',
                                lambda x: x >= 1),
    'reid_min_mean_excess': Param(0.02, float, 'mean excess over the threshold across those wins',
                                  non_negative),
    'face_veto': Param(0.3, float, 'a visible face this far below its threshold rejects the candidate '
                       '(whatever the torso says); large = off (paper)', non_negative),
    'reid_grace': Param(2.0, float, 's of REIDENTIFYING before the state becomes SEARCHING', non_negative),
    'swap_check_period': Param(1.0, float, 's between appearance checks of the tracked target', positive),
    'swap_fail_checks': Param(2, int, 'consecutive failed checks that drop the target track', lambda x: x >= 1),
    'swap_margin': Param(0.05, float, 'a check fails when the score is this far below the threshold',
                         non_negative),
    'verify_min_excess': Param(0.0, float, 'a provisional association (hand-over by bearing, re-attach after a gap, '
                               'a jump, a crossing) is kept only if its score reaches the threshold plus this; '
                               'periodic checks of an established track tolerate swap_margin below it',
                               lambda x: -1.0 <= x <= 1.0),
    'continuity_thresholds': Param(dict(DEFAULT_CONTINUITY), dict, "per embedding model name: an appearance check "
                                   "of the target's track that fails against the bank passes when the track's "
                                   "embedding matches the track's own last confirmed embedding at this cosine and "
                                   "no other person's comes within reid_margin of it (the same person seen from "
                                   'another side, not a swap); models not listed: no such rescue',
                                   _thresholds_ok, 'dict model name -> cosine in [-1, 1]'),
    'swap_reject_time': Param(3.0, float, 's a track that failed the swap check is not re-accepted',
                              non_negative),
    'overlap_iou': Param(0.1, float, 'target box overlapping another this much: check appearance after',
                         unit_interval),
    'reattach_check_frames': Param(3, int, 'target track re-attached after this many missed frames: check',
                                   lambda x: x >= 1),
    'jump_iou': Param(0.3, float, "target box overlapping its track's motion prediction less than this: check "
                      'appearance', unit_interval),
    'motion_reacquire': Param(False, bool, 'beyond the paper (off: no gain measured on crowd): when the target track ends, a track born after it '
                              'near the predicted position (last odom position + velocity; set_odom_pose) inherits '
                              'the target without a re-id round (provisional: its appearance is checked on the next '
                              'embeddings) unless another person is comparably near the prediction'),
    'reacquire_window': Param(1.0, float, 's after the last sighting in which a track may inherit the target by '
                              'motion', non_negative),
    'reacquire_gate': Param(0.5, float, 'm: gate radius around the predicted position at once', positive),
    'reacquire_gate_rate': Param(1.0, float, 'm/s: the gate grows by this per second since the last sighting '
                                 '(the target turns, stops, accelerates)', non_negative),
    'reacquire_exclusion': Param(2.0, float, 'another person inside the gate, or less than this many times '
                                 'farther from the prediction than the best, makes the inheritance ambiguous: re-id '
                                 'decides', lambda x: x >= 1.0,
                                 '>= 1'),
    'reach_speed': Param(0.0, float, 'beyond the paper (off: no gain measured on crowd; e.g. 2.0): m/s a person can walk; a re-id candidate farther from '
                         'the target\'s last odom position than reach_margin + this times the time since is not '
                         'the target, however its clothes score (0 = off)', non_negative),
    'reach_margin': Param(1.0, float, 'm added to the reach (position noise, odom drift)', non_negative),
    'lookalike_face_required': Param(True, bool, 'beyond the paper: once someone other than the target was '
                                     'seen whose torso passes the threshold (a look-alike: the same clothes; beside '
                                     'the tracked target, or out of its reach), a re-identification of a candidate '
                                     'within that look-alike\'s reach whose clothes do not score reid_margin above '
                                     'the look-alike\'s best needs the face above its threshold; clothes alone '
                                     'wait (motion inheritance and the checks of a tracked target are unchanged)'),
    'lookalike_memory': Param(60.0, float, 's a look-alike sighting keeps the face requirement', non_negative),
    'naive_grace': Param(0.5, float, 'w/o re-id: s before the nearest track is adopted', non_negative),
    'track_max_age': Param(1.0, float, 's a SORT track survives without detections', positive),
    'sort': Param({}, dict, 'SortTracker parameters (max_age and dt_nominal are derived; min_score and high_score '
                  'default to 0: every detection may start a track; see sort_tracker)'),
    'cameras': Param(copy.deepcopy(DEFAULT_CAMERAS), dict, 'per camera: model, focal_px, rate_hz'),
    'handover_window': Param(1.5, float, 's after the last sighting in which a hand-over by bearing is tried',
                             non_negative),
    'handover_gate_deg': Param(12.0, float, 'max bearing difference for a hand-over match', positive),
    'link_max_age': Param(0.3, float, 's: the other camera follows the active one by bearing within this',
                          non_negative),
    'registration_duration': Param(20.0, float, 'default registration time (s)', positive),
    'face_bank_size': Param(100, int, 'face embeddings kept (paper: 100)', lambda x: x >= 1),
    'torso_bank_size': Param(100, int, 'torso embeddings kept (paper: 100)', lambda x: x >= 1),
    'registration_camera': Param('fisheye', str, 'default registration camera'),
    'registration_min_per_bin': Param(3, int, 'samples that cover a viewpoint bin', lambda x: x >= 1),
    'registration_min_samples': Param(10, int, 'torso or face samples needed for success at timeout',
                                      lambda x: x >= 1),
    'registration_require_all_bins': Param(False, bool, 'fail (instead of warn) when bins stay uncovered'),
    'sample_max_occlusion': Param(0.25, float, 'an embedding is learnt (bank sample at registration, online '
                                  "re-id sample) only when at most this share of the person's torso box (else "
                                  'body box) is covered by nearer people (box bottom lower in the image)',
                                  unit_interval),
    'registration_ambiguity': Param(0.8, float, 'refuse when the 2nd person is this prominent relative to '
                                    'the 1st', unit_interval),
    'registration_lost_timeout': Param(3.0, float, 's the subject may be unseen before registration fails',
                                       positive),
    'registration_noreid_time': Param(1.0, float, 'w/o re-id: s of tracking the subject that register it',
                                      non_negative),
    'seed': Param(0, int, 'random subset of the bank'),
    'reid_mode': Param('online', str, "'paper': cosine to the bank (mean or bank_topk); 'online': beyond the "
                       'paper, a logistic regression per part learns the bank against the other tracks seen beside '
                       'the target since registration (P(target) - 0.5 replaces the cosine excess once '
                       'online_min_negatives are known)', one_of('paper', 'online')),
    'online_l2': Param(0.01, float, 'online: L2 weight of the logistic regression (unit-length embeddings)',
                       positive),
    'online_min_negatives': Param(5, int, 'online: negatives of a part before its classifier is used',
                                  lambda x: x >= 1),
    'online_max_negatives': Param(300, int, 'online: negatives kept per part (oldest dropped)',
                                  lambda x: x >= 1),
    'online_refit_period': Param(0.5, float, 'online: s between refits (when new samples arrived)',
                                 non_negative),
    'online_cosine_floor': Param(0.0, float, 'online: a part whose cosine is more than this below its threshold '
                                 'keeps the cosine excess (0: the classifier only ranks and vetoes candidates that '
                                 "pass the paper's rule, a stranger is never accepted by the hyperplane)",
                                 non_negative),
    'online_check_classifier': Param(True, bool, "online: the appearance check of the target's own track uses "
                                     'P(target) - 0.5 without the cosine floor (is it still the target, not one of '
                                     'the others seen beside it?)'),
    'online_update_positives': Param(True, bool, 'online: embeddings of the confirmed target (appearance check '
                                     'passed) join the positives (a ring of the bank size; the bank stays)'),
}


@dataclass
class RegistrationFeedback:
    progress: float
    bin_names: List[str]
    samples_per_bin: List[int]
    track_id: int
    message: str


@dataclass
class RegistrationResult:
    success: bool
    message: str
    face_samples: int = 0
    torso_samples: int = 0
    samples_per_bin: List[int] = field(default_factory=lambda: [0] * N_BINS)
    bank_file: str = ''


class _Registration:
    def __init__(self, duration, face_size, torso_size, camera):
        self.duration, self.face_size, self.torso_size, self.camera = duration, face_size, torso_size, camera
        self.t0 = None
        self.elapsed = 0.0
        self.subject = T.NO_TRACK
        self.last_seen = None
        self.face, self.torso, self.face_bins, self.torso_bins = [], [], [], []
        self.face_model = self.torso_model = ''
        self.bins = [0] * N_BINS
        self.frontal = FrontalRatio()     # the subject's own frontal shoulder/torso ratio (viewpoint bins)
        self.skipped_overlap = 0
        self.hint_box = None              # recorded video: the subject's box in this frame (set_registration_box)
        self.last_sample = None           # (track id, (face, torso)) of the subject's latest bank sample
        self.hinted = False
        self.message = 'waiting for a person in front of the %s camera' % camera
        self.result: Optional[RegistrationResult] = None


class _Camera:
    def __init__(self, name, cfg, sort_cfg):
        self.name = name
        self.cfg = cfg
        self.sort_cfg = sort_cfg
        self.sort = SortTracker(sort_cfg)
        self.last_stamp = None
        self.target_id = T.NO_TRACK
        self.target_missed = 0            # frames the target track has not been matched
        self.tracks = None                # PersonFrame of the last frame with track ids
        self.T = None                     # camera_to_base of the last frame
        self.target_expected = None       # the target track's motion prediction for the current frame

    def reset(self):
        self.sort = SortTracker(self.sort_cfg)
        self.target_id = T.NO_TRACK
        self.target_missed = 0

    def alive(self, track_id):
        return any(t.id == track_id for t in self.sort.tracks)


def _low_score(cam, p):
    """Whether `p`'s detection is a low-score one (below sort/high_score: ByteTrack's second pass only). Such a
    box often cuts the person (partly hidden, blurred), so its embedding is not evidence of a swap."""
    hs = cam.sort.cfg['high_score']
    return hs > 0 and math.isfinite(p.score) and p.score < hs


class TargetTracker:
    def __init__(self, config: Optional[dict] = None):
        cfg = validate(SCHEMA, dict(config or {}), where='TargetTracker')
        thresholds = dict(DEFAULT_THRESHOLDS)
        thresholds.update({k: float(v) for k, v in cfg['thresholds'].items()})
        cfg['thresholds'] = thresholds
        if cfg['use_reid'] and not (cfg['use_face'] or cfg['use_torso']):
            raise ParamError('TargetTracker: use_reid needs use_face or use_torso')
        self.cfg = cfg
        self.cameras: Dict[str, _Camera] = {}
        cams = copy.deepcopy(DEFAULT_CAMERAS)
        for name, c in cfg['cameras'].items():
            if not isinstance(c, dict):
                raise ParamError('TargetTracker: cameras/%s must be a dict' % name)
            cams[name] = dict(cams.get(name, {}), **c)
        for name, c in cams.items():
            cc = validate(CAMERA_SCHEMA, c, where='TargetTracker cameras/%s' % name)
            sort_cfg = dict(cfg['sort'])
            # every detection is a high-score one unless sort/high_score is set (ByteTrack: perception's
            # low_score_threshold publishes detections below person_score_threshold to extend tracks only)
            sort_cfg.setdefault('min_score', 0.0)
            sort_cfg.setdefault('high_score', 0.0)
            for k in ('max_age', 'dt_nominal'):
                if k in sort_cfg:
                    raise ParamError('TargetTracker: sort/%s is derived (track_max_age, cameras/*/rate_hz)' % k)
            sort_cfg['max_age'] = cfg['track_max_age']      # s: track ages are sums of stamp differences
            sort_cfg['dt_nominal'] = 1.0 / cc['rate_hz']
            validate(SORT_SCHEMA, sort_cfg, where='TargetTracker sort')
            self.cameras[name] = _Camera(name, cc, sort_cfg)
        if cfg['registration_camera'] not in self.cameras:
            raise ParamError('TargetTracker: registration_camera %r is not a camera (%s)'
                             % (cfg['registration_camera'], ', '.join(self.cameras)))
        self.rng = np.random.default_rng(cfg['seed'])
        self.active = 'fisheye' if 'fisheye' in self.cameras else next(iter(self.cameras))
        self.bank: Optional[FeatureBank] = None
        self.registered = False           # w/o re-id: a subject was registered (no bank needed)
        self.reg: Optional[_Registration] = None
        self.online: Optional[reid.OnlineClassifier] = None
        self._last_result: Optional[RegistrationResult] = None
        self._warnings: List[str] = []
        self.models_seen = {'face': '', 'torso': ''}
        self.rejected = {}                # reason -> count of rejected embeddings / frames
        self.last_stamp = None
        self.odom_pose = None             # base_link in odom (x, y, yaw) for the next frames (set_odom_pose)
        self._reset_target()
        self._info = T.TargetInfo(camera=self.active, message='no bank loaded')

    # ------------------------------------------------------------------ public API
    @property
    def need_embeddings(self) -> bool:
        c = self.cfg
        if self.reg is not None:
            return c['use_reid']
        if not c['use_reid'] or not self._has_target_model():
            return False
        if not c['use_motion']:
            return True
        cam = self.cameras[self.active]
        if cam.target_id == T.NO_TRACK or cam.target_missed > 0:
            return True
        return self.check_due or (self.last_stamp is not None and self.last_stamp >= self.next_check)

    def set_odom_pose(self, pose):
        """The robot's pose in odom (x, y, yaw) when the next frames were taken, or None (unknown: positions are
        then compared in base_link, without the robot's own motion). The target's motion (motion_reacquire,
        reach_speed) is kept in odom: in base_link a robot turning at 1.5 rad/s moves a person 2 m away 1.5 m
        in half a second."""
        if pose is None:
            self.odom_pose = None
            return
        x, y, yaw = (float(v) for v in pose)
        self.odom_pose = (x, y, yaw) if all(math.isfinite(v) for v in (x, y, yaw)) else None

    def set_active_camera(self, name: str):
        if name not in self.cameras:
            raise ValueError('unknown camera %r (known: %s)' % (name, ', '.join(self.cameras)))
        if name != self.active:
            self.active = name
            cam = self.cameras[name]
            if cam.target_id != T.NO_TRACK:
                self.check_due, self.check_reason = True, 'camera switch'   # confirm by re-id when embeddings come
            self.reid_votes = {}

    def start_registration(self, duration=0.0, face_bank_size=0, torso_bank_size=0, camera=''):
        duration = float(duration) if duration and duration > 0 else self.cfg['registration_duration']
        if not math.isfinite(duration):
            raise ValueError('registration duration must be finite')
        camera = camera or self.cfg['registration_camera']
        if camera not in self.cameras:
            raise ValueError('unknown registration camera %r (known: %s)' % (camera, ', '.join(self.cameras)))
        self.reg = _Registration(duration, int(face_bank_size) or self.cfg['face_bank_size'],
                                 int(torso_bank_size) or self.cfg['torso_bank_size'], camera)
        self._last_result = None
        self.online = self._new_online()

    def set_registration_box(self, box):
        """Recorded video: the subject of the next registration frame is the detection overlapping `box`
        (x, y, w, h) best at IoU >= 0.5 (instead of the most prominent person); None = no hint."""
        if self.reg is not None:
            self.reg.hinted = True
            self.reg.hint_box = None if box is None else tuple(float(v) for v in box)

    def finish_registration(self) -> Optional[RegistrationResult]:
        """End a running registration now (recorded video: after the last REG frame); success needs
        registration_min_samples samples (w/o re-id: the subject tracked). Viewpoint bins are not required
        unless registration_require_all_bins."""
        r = self.reg
        if r is None:
            return self._last_result
        if not self.cfg['use_reid']:
            if r.subject != T.NO_TRACK and self.cameras[r.camera].alive(r.subject):
                return self._finish_registration(True, 'registered track %d (w/o re-id: no bank)' % r.subject)
            return self._finish_registration(False, 'failed: subject not tracked')
        n = max(len(r.face), len(r.torso))
        if n < self.cfg['registration_min_samples']:
            return self._finish_registration(False, 'failed: only %d embedding samples (need %d)'
                                             % (n, self.cfg['registration_min_samples']))
        missing = [BIN_NAMES[i] for i, b in enumerate(r.bins) if b < self.cfg['registration_min_per_bin']]
        if missing and self.cfg['registration_require_all_bins']:
            return self._finish_registration(False, 'failed: viewpoint bins not covered: ' + ', '.join(missing))
        return self._finish_registration(True, 'registered %d samples; %d/%d viewpoint bins covered%s' % (
            n, N_BINS - len(missing), N_BINS, (' (missing: %s)' % ', '.join(missing)) if missing else ''))

    def _new_online(self):
        c = self.cfg
        if c['reid_mode'] != 'online' or not c['use_reid']:
            return None
        return reid.OnlineClassifier(c['online_l2'], c['online_min_negatives'], c['online_max_negatives'],
                                     c['online_refit_period'], c['online_cosine_floor'],
                                     c['online_update_positives'])

    def cancel_registration(self, message='registration cancelled'):
        if self.reg is not None:
            self._finish_registration(False, message)

    def registration_feedback(self) -> Optional[RegistrationFeedback]:
        r = self.reg
        if r is None:
            return None
        covered = sum(1 for b in r.bins if b >= self.cfg['registration_min_per_bin'])
        prog = max(min(r.elapsed / r.duration, 1.0), covered / float(N_BINS)) if self.cfg['use_reid'] else \
            min(r.elapsed / r.duration, 1.0)
        return RegistrationFeedback(prog, list(BIN_NAMES), list(r.bins), r.subject, r.message)

    def registration_result(self) -> Optional[RegistrationResult]:
        """None while registering (or never started); the result of the last registration otherwise."""
        return None if self.reg is not None else self._last_result

    @property
    def registering(self):
        return self.reg is not None

    def clear_bank(self):
        self.bank = None
        self.online = None
        self.registered = False
        self._reset_target()
        for cam in self.cameras.values():
            cam.target_id = T.NO_TRACK

    def save_bank(self, path: str) -> str:
        if self.bank is None or self.bank.empty:
            raise BankError('no bank to save (register a target first)')
        return self.bank.save(path)

    def load_bank(self, path: str) -> FeatureBank:
        """Load a bank; on any error the current bank is kept and BankError is raised."""
        bank = FeatureBank.load(path, self.models_seen['face'] or None, self.models_seen['torso'] or None)
        self.set_bank(bank)
        return bank

    def set_bank(self, bank: FeatureBank, keep_negatives: bool = False):
        """Use `bank`; the online classifier restarts from it (keep_negatives: with the negatives seen during
        the registration that made it)."""
        th = self.cfg['thresholds']
        for part, model in (('face', bank.face_model), ('torso', bank.torso_model)):
            if model and model not in th:
                raise BankError('no re-id threshold for the %s model %r (thresholds: %s)'
                                % (part, model, ', '.join(sorted(th))))
        bank.check_models(self.models_seen['face'] or None, self.models_seen['torso'] or None)
        self.bank = bank
        if not keep_negatives or self.online is None:
            self.online = self._new_online()
        if self.online is not None:
            self.online.set_bank(bank, keep_negatives)
        self.registered = True
        self._reset_target()
        for cam in self.cameras.values():
            cam.target_id = T.NO_TRACK

    def pop_warnings(self) -> List[str]:
        w, self._warnings = self._warnings, []
        return w

    def tracks(self, camera: str) -> Optional[T.PersonFrame]:
        return self.cameras[camera].tracks if camera in self.cameras else None

    # ------------------------------------------------------------------ per frame
    def update(self, frame: T.PersonFrame, camera_to_base) -> T.TargetInfo:
        cam = self.cameras.get(frame.camera)
        if cam is None:
            self._warn('frame from unknown camera %r rejected' % frame.camera, 'unknown_camera')
            return self._info
        stamp = float(frame.stamp)
        if not math.isfinite(stamp):
            self._warn('%s frame with a non-finite stamp rejected' % cam.name, 'bad_stamp')
            return self._info
        if cam.last_stamp is not None and stamp <= cam.last_stamp:
            self._warn('%s frame out of order (%.3f after %.3f) rejected' % (cam.name, stamp, cam.last_stamp),
                       'out_of_order')
            return self._info
        Tm = self._check_transform(camera_to_base, cam.name)
        dt = None if cam.last_stamp is None else stamp - cam.last_stamp
        if dt is not None and dt > self.cfg['track_max_age']:
            cam.reset()                   # every track is stale after such a gap
        cam.last_stamp = stamp
        cam.T = Tm
        self.last_stamp = stamp if self.last_stamp is None else max(self.last_stamp, stamp)

        persons = [replace(p) for p in frame.persons]
        boxes = np.array([p.bbox if T.box_valid(p.bbox) else (NAN,) * 4 for p in persons], float).reshape(-1, 4)
        n_bad = int(np.count_nonzero(~np.all(np.isfinite(boxes), axis=1)))
        if n_bad:
            self._warn('%d person(s) with an invalid box ignored (%s)' % (n_bad, cam.name), 'bad_box')
        cam.target_expected = self._expected_box(cam, dt)
        outs = cam.sort.update(boxes, np.array([p.score for p in persons], float), dt=dt, all_tracks=True)
        by_det = {o.det_index: o for o in outs}
        for i, p in enumerate(persons):
            o = by_det.get(i)
            p.track_id = o.track_id if o is not None and o.confirmed else T.NO_TRACK
        cam.tracks = T.PersonFrame(stamp, frame.camera, frame.frame_id, frame.image_width, frame.image_height,
                                   persons, frame.embeddings_computed)
        valid = [p for p in persons if T.box_valid(p.bbox)]
        emb = [self._embeddings(p) for p in valid]
        has_emb = any(e[0] is not None or e[1] is not None for e in emb)

        if self.reg is not None and self.reg.camera == cam.name:
            self._registration_step(cam, frame, valid, emb, stamp)
        elif self.registered:
            if self.cfg['use_motion'] or not self.cfg['use_reid']:
                self._motion_step(cam, frame, valid, emb, has_emb, stamp)
            else:
                self._no_motion_step(cam, frame, valid, emb, has_emb, stamp)
        if self.online is not None and self.reg is None:
            self.online.fit(stamp)
        if cam.name == self.active:
            self._info = self._make_info(cam, frame, valid, stamp)
        return self._info

    # ------------------------------------------------------------------ helpers
    def _reset_target(self):
        self.check_due = False
        self.check_reason = ''            # what made the pending check due (status, --viz)
        self.next_check = -math.inf
        self.check_fails = 0
        self.low_defer_since = None       # stamp of the first failing check deferred on a low-score crop
        self.confirmed_now = False        # the target's appearance was confirmed on this frame
        self.track_ref = None             # (camera, track id, (face, torso)): the target track's last confirmed look
        self.reid_votes = {}              # (camera, track_id) -> (consecutive wins, sum of their excess)
        self.rejected_tracks = {}         # (camera, track_id) -> stamp until which it is not accepted
        self.last_seen = None             # stamp of the last sighting (any camera)
        self.last_seen_active = None
        self.lost_since = None
        self.last_bearing = NAN           # base_link azimuth of the target, rad
        self.last_box = None
        self.last_side = T.SIDE_UNKNOWN
        self.face_sim = self.torso_sim = NAN
        self.current = None               # (camera, Person) of the target in the latest frame
        self.target_odom = collections.deque()   # (stamp, x, y) of the target's sightings in odom (1 s)
        self.coexist = {}                 # camera -> track ids seen beside the target when it was last seen there
        self.lookalike_seen = None        # stamp of the last sighting of someone else whose torso passes
        self.lookalike_at = None          # (stamp, x, y) odom of that sighting, None when without a position
        self.lookalike_excess = collections.deque(maxlen=200)   # (stamp, re-id excess of its torso)
        self.status = 'no bank loaded'

    def _warn(self, msg, key):
        n = self.rejected.get(key, 0) + 1
        self.rejected[key] = n
        if n <= 3 or n % 100 == 0:
            self._warnings.append(msg + ('' if n <= 3 else ' (%d times)' % n))

    def _has_target_model(self):
        return self.bank is not None and not self.bank.empty

    def _check_transform(self, Tm, name):
        try:
            a = np.asarray(Tm, float)
        except (TypeError, ValueError):
            a = None
        if a is None or a.shape != (4, 4) or not np.all(np.isfinite(a)):
            self._warn('%s camera_to_base is not a finite 4x4 matrix: positions/bearings unknown' % name,
                       'bad_transform')
            return None
        return a

    def _embeddings(self, p: T.Person):
        """(face, torso) validated vectors (None when absent or rejected)."""
        out = []
        for part, vec, model in (('face', p.face_embedding, p.face_model), ('torso', p.torso_embedding,
                                                                          p.torso_model)):
            if vec is None or len(vec) == 0:
                out.append(None)
                continue
            use = self.cfg['use_face'] if part == 'face' else self.cfg['use_torso']
            ref_model, ref_dim = self._reference(part)
            if not model:
                self._warn('%s embedding without a model name rejected' % part, part + '_no_model')
                out.append(None)
                continue
            if ref_model and model != ref_model:
                self._warn('%s embedding of model %r rejected: the bank uses %r' % (part, model, ref_model),
                           part + '_model')
                out.append(None)
                continue
            v, why = check_embedding(vec, ref_dim)
            if v is None:
                self._warn('%s embedding rejected: %s' % (part, why), part + '_bad')
                out.append(None)
                continue
            self.models_seen[part] = model
            out.append(v if use else None)
        return tuple(out)

    def _reference(self, part):
        if self.reg is not None:
            m = self.reg.face_model if part == 'face' else self.reg.torso_model
            lst = self.reg.face if part == 'face' else self.reg.torso
            return m, (len(lst[0]) if lst else None)
        if self.bank is not None:
            if part == 'face' and self.bank.face_model:
                return self.bank.face_model, self.bank.face_dim
            if part == 'torso' and self.bank.torso_model:
                return self.bank.torso_model, self.bank.torso_dim
        return '', None

    def _bearing(self, cam, p: T.Person):
        """Azimuth of the person in base_link (rad), from Person.position when valid, else the box-centre ray."""
        Tm = cam.T
        if Tm is None:
            return NAN
        pos = np.asarray(p.position, float)
        if np.all(np.isfinite(pos)):
            q = Tm[:3, :3] @ pos + Tm[:3, 3]
            return math.atan2(q[1], q[0])
        x, y, w, h = p.bbox
        cxp, cyp = cam.tracks.image_width / 2.0, cam.tracks.image_height / 2.0
        du, dv = x + w / 2.0 - cxp, y + h / 2.0 - cyp
        f = cam.cfg['focal_px']
        if cam.cfg['model'] == 'pinhole':
            ray = np.array([du / f, dv / f, 1.0])
        else:
            ray = np.array(equidistant_ray(du, dv, f))
        q = Tm[:3, :3] @ ray
        return math.atan2(q[1], q[0])

    def _position(self, cam, p):
        pos = np.asarray(p.position, float)
        if cam.T is None or not np.all(np.isfinite(pos)):
            return (NAN, NAN, NAN)
        q = cam.T[:3, :3] @ pos + cam.T[:3, 3]
        return (float(q[0]), float(q[1]), float(q[2]))

    def _score(self, e, tracked=False):
        """`tracked`: the check of the target's own track (online: the classifier alone decides whether it is
        still the target rather than one of the others seen beside it; the cosine floor guards acceptance)."""
        if self.bank is None:
            return reid.Score()
        return reid.score_candidate(self.bank, e[0], e[1], self.cfg['thresholds'], self.cfg['use_face'],
                                    self.cfg['use_torso'], self.cfg['face_veto'], self.cfg['bank_topk'],
                                    self.online, online_floor=not (tracked and self.cfg['online_check_classifier']))

    def _learn(self, persons, emb, i, positive):
        """Online re-id: the others beside the target (person i) are negatives; the target itself is a
        positive when its appearance was just confirmed."""
        if self.online is None:
            return
        lim = self.cfg['sample_max_occlusion']
        for j, q in enumerate(persons):
            if j == i or q.track_id == T.NO_TRACK or (emb[j][0] is None and emb[j][1] is None):
                continue
            if occlusion(persons, j) > lim:
                continue                  # its crop may show someone nearer (the target, perhaps)
            for part, v in zip(('face', 'torso'), emb[j]):
                if v is not None:
                    self.online.add_negative(part, v)
        if positive and occlusion(persons, i) <= lim:
            for part, v in zip(('face', 'torso'), emb[i]):
                if v is not None:
                    self.online.add_positive(part, v)

    # ------------------------------------------------------------------ registration
    def _registration_step(self, cam, frame, persons, emb, stamp):
        r, c = self.reg, self.cfg
        self.current = None
        if r.t0 is None:
            r.t0 = stamp
        r.elapsed = stamp - r.t0
        W, H = max(frame.image_width, 1), max(frame.image_height, 1)
        tracked = [(i, p) for i, p in enumerate(persons) if p.track_id != T.NO_TRACK]
        if r.hinted:
            return self._registration_hint_step(cam, persons, emb, stamp)
        if r.subject == T.NO_TRACK:
            if tracked:
                use_dist = all(np.all(np.isfinite(p.position)) and np.linalg.norm(p.position) > 0.05
                               for _, p in tracked)

                def prominence(p):
                    near = 1.0 / float(np.linalg.norm(p.position)) if use_dist else p.bbox[3] / float(H)
                    off = abs(p.bbox[0] + p.bbox[2] / 2.0 - W / 2.0) / (W / 2.0)
                    return near * (1.0 - 0.5 * min(off, 1.0))
                ranked = sorted(((prominence(p), i) for i, p in tracked), reverse=True)
                if len(ranked) > 1 and ranked[1][0] >= c['registration_ambiguity'] * ranked[0][0]:
                    a, b = persons[ranked[0][1]].track_id, persons[ranked[1][1]].track_id
                    return self._finish_registration(
                        False, 'refused: two people are comparably near/centred (tracks %d and %d); only the '
                        'person to register may stand in front of the robot' % (a, b))
                r.subject = persons[ranked[0][1]].track_id
                r.last_seen = stamp
                r.message = 'registering track %d: please turn around slowly' % r.subject
            elif r.elapsed >= r.duration:
                return self._finish_registration(False, 'failed: nobody in front of the %s camera' % r.camera)
            return None
        idx = next((i for i, p in tracked if p.track_id == r.subject), None)
        if idx is None:
            if stamp - r.last_seen > c['registration_lost_timeout']:
                return self._finish_registration(False, 'failed: the person being registered (track %d) was '
                                                 'lost for %.1f s' % (r.subject, stamp - r.last_seen))
        return self._registration_sample(cam, persons, emb, idx, stamp)

    def _registration_hint_step(self, cam, persons, emb, stamp):
        r = self.reg
        box, r.hint_box = r.hint_box, None
        idx = None
        if persons and box is not None:
            ious = iou_matrix([box], [p.bbox for p in persons])[0]
            if ious.max() >= 0.5:
                idx = int(np.argmax(ious))
        if idx is not None and persons[idx].track_id != T.NO_TRACK:
            tid = persons[idx].track_id
            if r.subject != T.NO_TRACK and tid != r.subject and cam.alive(r.subject):
                # the given box overlaps another person's detection while the subject's track still lives
                # (the subject is hidden behind them in this frame): that crop is not the subject's
                r.skipped_overlap += 1
                r.message = 'registering track %d: the given box matches track %d, no sample' % (r.subject, tid)
                return None
            r.subject = tid
            r.message = 'registering track %d (given box)' % r.subject
        return self._registration_sample(cam, persons, emb, idx, stamp)

    def _registration_sample(self, cam, persons, emb, idx, stamp):
        r, c = self.reg, self.cfg
        if idx is not None:
            r.last_seen = stamp
            p = persons[idx]
            if c['use_reid']:
                self._learn(persons, emb, idx, False)
            if occlusion(persons, idx) > c['sample_max_occlusion']:
                r.skipped_overlap += 1    # someone nearer covers the crop: the embeddings may be theirs
            elif c['use_reid']:
                fv, tv = emb[idx]
                r.frontal.add(p.keypoints)
                b = viewpoint_bin(viewpoint(p, frontal_ratio=r.frontal.value, hip_ratio=r.frontal.hip_value))
                got = False
                if fv is not None:
                    r.face.append(fv)
                    r.face_bins.append(b)
                    r.face_model = p.face_model
                    got = True
                if tv is not None:
                    r.torso.append(tv)
                    r.torso_bins.append(b)
                    r.torso_model = p.torso_model
                    got = True
                if got and b >= 0:
                    r.bins[b] += 1
                if got:
                    r.last_sample = (p.track_id, (fv, tv))
            self._mark_seen(cam, p, stamp)
        if not c['use_reid']:
            if idx is not None and r.subject != T.NO_TRACK and r.elapsed >= c['registration_noreid_time']:
                return self._finish_registration(True, 'registered track %d (w/o re-id: no bank)' % r.subject)
            if r.elapsed >= r.duration:
                return self._finish_registration(False, 'failed: subject not tracked')
            return None
        covered = [b >= c['registration_min_per_bin'] for b in r.bins]
        missing = [BIN_NAMES[i] for i, ok in enumerate(covered) if not ok]
        r.message = 'registering track %d: %d/%d viewpoint bins covered%s' % (
            r.subject, N_BINS - len(missing), N_BINS, (' (missing: %s)' % ', '.join(missing)) if missing else '')
        if not missing:
            return self._finish_registration(True, 'registered: all %d viewpoint bins covered' % N_BINS)
        if r.elapsed >= r.duration:
            n = max(len(r.face), len(r.torso))
            if n < c['registration_min_samples']:
                return self._finish_registration(False, 'failed: only %d embedding samples in %.0f s (need %d)'
                                                 % (n, r.duration, c['registration_min_samples']))
            if c['registration_require_all_bins']:
                return self._finish_registration(False, 'failed: viewpoint bins not covered: ' + ', '.join(missing))
            return self._finish_registration(True, 'registered at timeout; viewpoint bins not covered: '
                                             + ', '.join(missing))
        return None

    def _finish_registration(self, success, message):
        r = self.reg
        self.reg = None
        res = RegistrationResult(success, message, samples_per_bin=list(r.bins))
        seen = (self.last_box, self.last_bearing, self.last_side, self.last_seen, self.last_seen_active)
        if success:
            if self.cfg['use_reid']:
                def pick(lst, bins, k):
                    if not lst:
                        return None, None
                    idx = np.sort(self.rng.choice(len(lst), size=min(k, len(lst)), replace=False))
                    return np.array([lst[i] for i in idx], np.float32), [bins[i] for i in idx]
                face, fb = pick(r.face, r.face_bins, r.face_size)
                torso, tb = pick(r.torso, r.torso_bins, r.torso_size)
                try:
                    bank = FeatureBank(face, torso, r.face_model, r.torso_model, fb, tb,
                                       meta=dict(samples_per_bin=list(r.bins), duration=r.elapsed))
                    self.set_bank(bank, keep_negatives=True)
                except BankError as err:
                    res = RegistrationResult(False, 'failed: %s' % err, samples_per_bin=list(r.bins))
                    self._last_result = res
                    return res
                res.face_samples, res.torso_samples = len(bank.face), len(bank.torso)
            else:
                self.bank = None
                self.registered = True
                self._reset_target()
                for cam in self.cameras.values():
                    cam.target_id = T.NO_TRACK
            cam = self.cameras[r.camera]
            if cam.alive(r.subject):
                # where the subject was last seen survives the reset (jump check, side, hand-over)
                self.last_box, self.last_bearing, self.last_side, self.last_seen, self.last_seen_active = seen
                cam.target_id = r.subject
                if r.last_sample is not None and r.last_sample[0] == r.subject:
                    self.track_ref = (cam.name, r.subject, r.last_sample[1])
                self.status = 'tracking the registered track'
                self.next_check = (self.last_stamp or 0.0) + self.cfg['swap_check_period']
        self._last_result = res
        return res

    # ------------------------------------------------------------------ tracking with the motion model
    def _mark_seen(self, cam, p, stamp):
        self.last_seen = stamp
        if cam.name == self.active:
            self.last_seen_active = stamp
        b = self._bearing(cam, p)
        if math.isfinite(b):
            self.last_bearing = b
            if abs(b) > math.radians(2.0):
                self.last_side = T.SIDE_LEFT if b > 0 else T.SIDE_RIGHT
        self.last_box = (cam.name, tuple(p.bbox), frame_size(cam))
        self.current = (cam.name, p)
        self._remember_motion(cam, p, stamp)

    # ------------------------------------------------------------------ the target's motion (odom)
    def _odom_xy(self, cam, p):
        """(x, y) of person p in odom (base_link when the odom pose is unknown), or None."""
        q = self._position(cam, p)
        if not (math.isfinite(q[0]) and math.isfinite(q[1])):
            return None
        if self.odom_pose is None:
            return q[0], q[1]
        ox, oy, yaw = self.odom_pose
        c, s = math.cos(yaw), math.sin(yaw)
        return ox + c * q[0] - s * q[1], oy + s * q[0] + c * q[1]

    def _remember_motion(self, cam, p, stamp):
        # the motion memory holds the active camera's established target only: an association still on trial
        # (a hand-over, a re-attach, an inheritance) or the other camera's link by bearing may be someone else
        if cam.name != self.active or self.check_due:
            return
        xy = self._odom_xy(cam, p)
        if xy is not None:
            h = self.target_odom
            if h and (stamp <= h[-1][0] or stamp - h[-1][0] > 0.5):
                h.clear()                 # another camera's frame of the same instant, or a gap: a new line
            h.append((stamp, xy[0], xy[1]))
            while h and h[0][0] < stamp - 1.0:
                h.popleft()
        if cam.tracks is not None:
            self.coexist[cam.name] = {q.track_id for q in cam.tracks.persons
                                      if q.track_id not in (T.NO_TRACK, p.track_id)}

    def _predicted_target(self, stamp):
        """(x, y, seconds since) of the target's odom position extrapolated to `stamp` by its velocity (the
        least-squares line of its last second), or None when it was never seen with a position."""
        h = self.target_odom
        if not h:
            return None
        dt = max(0.0, stamp - h[-1][0])
        vx = vy = 0.0
        if len(h) >= 3 and h[-1][0] - h[0][0] >= 0.25:
            vx, vy = fit_velocity(list(h))
            sp = math.hypot(vx, vy)
            if sp > 2.5:                  # not a walking person: noise
                vx, vy = vx * 2.5 / sp, vy * 2.5 / sp
        return h[-1][1] + vx * dt, h[-1][2] + vy * dt, dt

    def _reacquire(self, cam, persons, emb, stamp):
        """The target's track ended (or coasts unmatched): a track born after it, the only person near where the
        target should be now, inherits it (provisional: appearance check on the next embeddings)."""
        c = self.cfg
        pred = self._predicted_target(stamp)
        if not c['motion_reacquire'] or pred is None or pred[2] > c['reacquire_window']:
            return False
        px, py, dt = pred
        gate = c['reacquire_gate'] + c['reacquire_gate_rate'] * dt
        beside = self.coexist.get(cam.name, set()) if self.last_box is not None and \
            self.last_box[0] == cam.name else set()
        cands = set(i for i in self._candidates(cam, persons, stamp)
                    if persons[i].track_id != cam.target_id and persons[i].track_id not in beside)
        dist = []
        for i, p in enumerate(persons):
            xy = self._odom_xy(cam, p)
            if xy is not None:
                dist.append((math.hypot(xy[0] - px, xy[1] - py), i))
        dist.sort()
        if not dist or dist[0][1] not in cands or dist[0][0] > gate:
            return False
        best, i = dist[0]
        if len(dist) > 1 and (dist[1][0] <= gate or dist[1][0] < c['reacquire_exclusion'] * best):
            self.status = 're-identifying: two people near the predicted position'
            return False
        s = self._score(emb[i])
        if s.valid and s.excess < -c['swap_margin']:
            return False                  # its appearance says no: leave it to re-id
        cam.target_id = persons[i].track_id
        cam.target_missed = 0
        self.check_due = True
        self.check_fails = 0
        self.reid_votes = {}
        self.lost_since = None
        self.status = 'track %d inherits the target by motion (%.2f m from its predicted position, %.1f s after ' \
                      'its last sighting; re-id check pending)' % (cam.target_id, best, dt)
        self._mark_seen(cam, persons[i], stamp)
        return True

    def _note_lookalike(self, cam, p, e):
        """Someone beside the target whose torso passes the bank's threshold on the cosine alone: clothes do not
        tell the target from them."""
        if e[1] is None or self.bank is None or not self.cfg['lookalike_face_required']:
            return
        s = reid.score_candidate(self.bank, None, e[1], self.cfg['thresholds'], False, self.cfg['use_torso'],
                                 math.inf, self.cfg['bank_topk'], None)
        if s.valid and s.excess >= 0:
            self.lookalike_seen = self.last_stamp
            # how well its clothes score as the target (the re-id excess a candidate is ranked by): a candidate
            # that beats it by the margin is told apart by its clothes after all
            full = self._score((None, e[1]))
            if full.valid:
                self.lookalike_excess.append((self.last_stamp, full.excess))
            xy = self._odom_xy(cam, p) if cam is not None else None
            self.lookalike_at = None if xy is None else (self.last_stamp, xy[0], xy[1])

    def _face_required(self, cam, p, stamp, excess=-math.inf):
        """A look-alike was seen recently and candidate p may be it (within its reach, or where it went is
        unknown): clothes cannot tell them apart, the face must."""
        c = self.cfg
        if not (c['lookalike_face_required'] and c['use_face'] and self.lookalike_seen is not None and
                stamp - self.lookalike_seen <= c['lookalike_memory']):
            return False
        seen = [x for t, x in self.lookalike_excess if stamp - t <= c['lookalike_memory']]
        if seen and excess >= max(seen) + c['reid_margin']:
            return False                  # its clothes score clearly above the look-alike's best
        at = self.lookalike_at
        xy = self._odom_xy(cam, p)
        if at is None or xy is None or c['reach_speed'] <= 0:
            return True
        reach = c['reach_margin'] + c['reach_speed'] * max(0.0, stamp - at[0])
        return math.hypot(xy[0] - at[1], xy[1] - at[2]) <= reach

    def _out_of_reach(self, cam, p, stamp):
        """Person p stands farther from the target's last odom position than a person can have walked since."""
        c, h = self.cfg, self.target_odom
        if c['reach_speed'] <= 0 or not h:
            return False
        xy = self._odom_xy(cam, p)
        if xy is None:
            return False
        reach = c['reach_margin'] + c['reach_speed'] * max(0.0, stamp - h[-1][0])
        return math.hypot(xy[0] - h[-1][1], xy[1] - h[-1][2]) > reach

    def _motion_step(self, cam, frame, persons, emb, has_emb, stamp):
        c = self.cfg
        by_id = {p.track_id: i for i, p in enumerate(persons) if p.track_id != T.NO_TRACK}
        active = cam.name == self.active
        self.current = None
        # 1. the current target track
        if cam.target_id != T.NO_TRACK and not cam.alive(cam.target_id):
            cam.target_id = T.NO_TRACK
        if cam.target_id != T.NO_TRACK:
            i = by_id.get(cam.target_id)
            if i is None:
                cam.target_missed += 1
            else:
                p = persons[i]
                if cam.target_missed >= c['reattach_check_frames']:
                    self.check_due, self.check_reason = True, 're-attached after a gap'   # verify
                elif self._jumped(cam, p):
                    self.check_due, self.check_reason = True, 'jump'   # a loose 2nd-stage match: verify
                cam.target_missed = 0
                if c['use_reid'] and not self.check_due:
                    for j in range(len(persons)):
                        if j != i:
                            self._note_lookalike(cam, persons[j], emb[j])   # beside the tracked target
                others = [q.bbox for j, q in enumerate(persons) if j != i]
                if others and iou_matrix([p.bbox], others).max() > c['overlap_iou']:
                    self.check_due, self.check_reason = True, 'crossing'   # an ID swap is possible
                if active:
                    pending = c['use_reid'] and (self.check_due or stamp >= self.next_check)
                    self.status = 'tracking track %d%s' % (cam.target_id, ' (appearance check pending: %s)' % (
                        self.check_reason if self.check_due else 'periodic') if pending else '')
                self.confirmed_now = False
                if active and c['use_reid']:
                    self._swap_check(cam, persons, emb, i, stamp)
                if cam.target_id != T.NO_TRACK:
                    if active and not self.check_due:
                        self._learn(persons, emb, by_id[cam.target_id], self.confirmed_now)
                    self._mark_seen(cam, persons[by_id[cam.target_id]], stamp)
                    self.lost_since = None
                    return
        if not active:
            self._link_by_bearing(cam, persons, stamp)
            return
        if self.lost_since is None:
            self.lost_since = stamp
        # 2. target unknown or lost in the active camera
        if c['use_reid']:
            if (cam.target_id == T.NO_TRACK or cam.target_missed > 0) and self._reacquire(cam, persons, emb, stamp):
                return
            if cam.target_id == T.NO_TRACK and self._handover(cam, persons, stamp):
                return
            self._reidentify(cam, persons, emb, has_emb, stamp)
        else:
            if cam.target_id == T.NO_TRACK and (stamp - self.lost_since >= c['naive_grace'] or
                                                 self._recent_other_camera(cam, stamp)):
                self._adopt_nearest(cam, persons, stamp)

    @staticmethod
    def _expected_box(cam, dt):
        """Where the target track's filter puts it in this frame (x, y, w, h), before this frame's detections;
        None without a target track."""
        tr = next((t for t in cam.sort.tracks if t.id == cam.target_id), None) if cam.target_id != T.NO_TRACK \
            else None
        if tr is None:
            return None
        kf = copy.deepcopy(tr.kf)
        nominal = cam.sort.cfg['dt_nominal']
        kf.predict((nominal if dt is None else dt) / nominal)
        box = x_to_box(kf.x)
        return tuple(float(v) for v in box) if np.all(np.isfinite(box)) else None

    def _jumped(self, cam, p):
        """The target track's detection lies away from where its motion put it (IoU < jump_iou): a loose
        2nd-stage match. Compared with the prediction, not the last box, so that a person who walked on during a
        short gap (fewer than reattach_check_frames) is no jump."""
        ref = cam.target_expected
        if ref is None:
            if self.last_box is None or self.last_box[0] != cam.name:
                return False
            ref = self.last_box[1]
        return iou_matrix([ref], [p.bbox])[0, 0] < self.cfg['jump_iou']

    def _recent_other_camera(self, cam, stamp):
        return (self.last_box is not None and self.last_box[0] != cam.name and self.last_seen is not None
                and stamp - self.last_seen <= self.cfg['handover_window'])

    def _swap_check(self, cam, persons, emb, i, stamp):
        c = self.cfg
        due = self.check_due or stamp >= self.next_check
        s = self._score(emb[i], tracked=True)
        if math.isfinite(s.face):
            self.face_sim = s.face
        if math.isfinite(s.torso):
            self.torso_sim = s.torso
        if not due or not s.valid:
            return                        # no embeddings for the target on this frame: wait
        # is someone else clearly the better match?
        rivals = [(self._score(emb[j]).excess, j) for j, q in enumerate(persons)
                  if j != i and q.track_id != T.NO_TRACK]
        rivals = [(x, j) for x, j in rivals if math.isfinite(x)]
        best_rival = max(rivals) if rivals else None
        # a provisional association must reach the acceptance bar; an established track only has to stay near it
        floor = c['verify_min_excess'] if self.check_due else -c['swap_margin']
        if s.excess >= floor and not (best_rival and best_rival[0] >= 0 and
                                                  best_rival[0] - s.excess >= c['reid_margin']):
            self.check_fails = 0
            self.low_defer_since = None
            self.check_due = False
            self.next_check = stamp + c['swap_check_period']
            self.confirmed_now = s.excess >= 0
            self._set_track_ref(cam, persons, emb, i)
            self.status = 'tracking (appearance confirmed, score %+.2f)' % s.excess
            return
        vetoed = math.isfinite(s.face) and self.bank.face_model in c['thresholds'] and \
            s.face - c['thresholds'][self.bank.face_model] < -c['face_veto']     # a face that says no stands
        cont = None if vetoed else self._continuity(cam, persons, emb, i)
        if cont is not None:
            # it looks as it did at its last confirmation (and more so than anyone else): the bank has not seen
            # this side of the person; keep the track, learn no positive from it
            self.check_fails = 0
            self.low_defer_since = None
            self.check_due = False
            self.next_check = stamp + c['swap_check_period']
            self._set_track_ref(cam, persons, emb, i)
            self.status = 'tracking (bank score %+.2f; consistent with the track, excess %+.2f)' % (s.excess, cont)
            return
        if _low_score(cam, persons[i]):
            # a low-score crop may confirm the target but not fail it: wait for a better one, for at most
            # swap_check_period since the first such wait (then low-score crops count until a check passes)
            if self.low_defer_since is None:
                self.low_defer_since = stamp
            if stamp - self.low_defer_since < c['swap_check_period']:
                return
        self.check_fails += 1
        # a provisional association (re-attach, jump, crossing, hand-over) that clearly fails (below even the
        # tolerance of an established track) goes at once: it was suspect before its appearance said no
        clear = self.check_due and s.excess < -c['swap_margin']
        if self.check_fails >= c['swap_fail_checks'] or clear:
            key = (cam.name, cam.target_id)
            self.rejected_tracks[key] = stamp + c['swap_reject_time']
            self.status = 'ID swap detected: track %d no longer matches the bank (score %+.2f)' % (
                cam.target_id, s.excess)
            self._warnings.append(self.status)
            cam.target_id = T.NO_TRACK
            cam.target_missed = 0
            self.check_fails = 0
            self.check_due = False
            self.reid_votes = {}
            self.lost_since = stamp

    def _set_track_ref(self, cam, persons, emb, i):
        """The target track's look to compare later checks with (only from an unoccluded crop)."""
        if (emb[i][0] is not None or emb[i][1] is not None) and \
                occlusion(persons, i) <= self.cfg['sample_max_occlusion']:
            self.track_ref = (cam.name, persons[i].track_id, emb[i])

    def _continuity(self, cam, persons, emb, i) -> Optional[float]:
        """Excess of the cosine of the target track's embedding to the track's last confirmed embedding over the
        model's continuity threshold (max over parts), when it is >= 0 and every other person's is reid_margin
        lower; else None."""
        ref = self.track_ref
        if ref is None or ref[0] != cam.name or ref[1] != persons[i].track_id or self.bank is None:
            return None
        th = self.cfg['continuity_thresholds']
        models = (self.bank.face_model, self.bank.torso_model)

        def excess(e):
            best = NAN
            for k in (0, 1):
                if e[k] is not None and ref[2][k] is not None and models[k] in th and len(e[k]) == len(ref[2][k]):
                    x = float(np.dot(e[k], ref[2][k])) - th[models[k]]
                    best = x if not math.isfinite(best) else max(best, x)
            return best
        mine = excess(emb[i])
        if not math.isfinite(mine) or mine < 0:
            return None
        for j, q in enumerate(persons):
            if j != i:
                x = excess(emb[j])
                if math.isfinite(x) and x > mine - self.cfg['reid_margin']:
                    return None
        return mine

    def _candidates(self, cam, persons, stamp):
        out = []
        for i, p in enumerate(persons):
            if p.track_id == T.NO_TRACK:
                continue
            until = self.rejected_tracks.get((cam.name, p.track_id))
            if until is not None and stamp < until:
                continue
            out.append(i)
        return out

    def _reidentify(self, cam, persons, emb, has_emb, stamp):
        c = self.cfg
        if not persons:
            self.status = 'target lost: nobody in view'
            return
        if not has_emb:
            self.status = 'target lost: waiting for embeddings'
            return
        # (a lost target track that is still alive may also come back by motion: then a check is due)
        cand = self._candidates(cam, persons, stamp)
        far = [i for i in cand if self._out_of_reach(cam, persons[i], stamp)]
        if far:
            for i in far:
                self._note_lookalike(cam, persons[i], emb[i])   # out of reach yet in the target's clothes
            cand = [i for i in cand if i not in far]
            if not cand:
                self.status = 're-identifying: nobody within reach of where the target was last seen'
                return
        scores = [self._score(emb[i]) for i in cand]
        d = reid.decide(scores, c['reid_margin'])
        if d.index < 0:
            # a frame with embeddings but no decision breaks every streak whose candidate was scored
            for i, s in zip(cand, scores):
                if s.valid:
                    self.reid_votes.pop((cam.name, persons[i].track_id), None)
            self.status = 're-identifying: ' + d.reason
            return
        win = persons[cand[d.index]]
        key = (cam.name, win.track_id)
        sw = d.scores[d.index]
        if self._face_required(cam, win, stamp, sw.excess) and not (math.isfinite(sw.face) and self.bank.face_model and
                                               sw.face >= c['thresholds'][self.bank.face_model]):
            self.reid_votes.pop(key, None)
            self.status = 're-identifying: candidate track %d matches by its clothes only and a look-alike was ' \
                          'seen: waiting for its face' % win.track_id
            return
        n, total = self.reid_votes.get(key, (0, 0.0))
        n, total = n + 1, total + d.scores[d.index].excess
        self.reid_votes = {key: (n, total)}
        if n >= c['reid_confirmations'] and total / n >= c['reid_min_mean_excess']:
            cam.target_id = win.track_id
            cam.target_missed = 0
            self.check_due = False
            self.check_fails = 0
            self.next_check = stamp + c['swap_check_period']
            self.reid_votes = {}
            self.lost_since = None
            s = d.scores[d.index]
            self.face_sim, self.torso_sim = s.face, s.torso
            self._set_track_ref(cam, persons, emb, cand[d.index])
            self.status = 're-identified track %d (score %+.2f)' % (win.track_id, s.excess)
            self._mark_seen(cam, win, stamp)
        else:
            self.status = 're-identifying: candidate track %d (%d/%d confirmations, mean excess %+.3f)' % (
                win.track_id, n, c['reid_confirmations'], total / n)

    def _bearing_match(self, cam, persons, bearing, stamp):
        gate = math.radians(self.cfg['handover_gate_deg'])
        cands = []
        for i in self._candidates(cam, persons, stamp):
            b = self._bearing(cam, persons[i])
            if math.isfinite(b):
                cands.append((abs(math.atan2(math.sin(b - bearing), math.cos(b - bearing))), i))
        cands.sort()
        if not cands or cands[0][0] > gate:
            return None
        if len(cands) > 1 and cands[1][0] - cands[0][0] < gate / 2.0:
            return None                   # two people at a similar bearing: leave it to re-id
        return cands[0][1]

    def _handover(self, cam, persons, stamp):
        if not self._recent_other_camera(cam, stamp) or not math.isfinite(self.last_bearing):
            return False
        i = self._bearing_match(cam, persons, self.last_bearing, stamp)
        if i is None:
            return False
        cam.target_id = persons[i].track_id
        cam.target_missed = 0
        self.check_due, self.check_reason = True, 'hand-over'   # confirm by re-id on the next frame with embeddings
        self.lost_since = None
        self.status = 'hand-over from %s by bearing: track %d (re-id check pending)' % (
            self.last_box[0], cam.target_id)
        self._mark_seen(cam, persons[i], stamp)
        return True

    def _link_by_bearing(self, cam, persons, stamp):
        """Inactive camera: follow the active camera's target by bearing while it is fresh."""
        if self.last_seen_active is None or stamp - self.last_seen_active > self.cfg['link_max_age'] or \
                not math.isfinite(self.last_bearing):
            return
        i = self._bearing_match(cam, persons, self.last_bearing, stamp)
        if i is not None:
            cam.target_id = persons[i].track_id
            cam.target_missed = 0

    def _adopt_nearest(self, cam, persons, stamp):
        """w/o re-id baseline: take the track nearest to where the target was last seen."""
        tracked = [i for i, p in enumerate(persons) if p.track_id != T.NO_TRACK]
        if not tracked or self.last_box is None:
            self.status = 'target lost (w/o re-id)'
            return
        lcam, lbox, (lw, lh) = self.last_box
        if lcam == cam.name:
            lc = np.array([lbox[0] + lbox[2] / 2.0, lbox[1] + lbox[3] / 2.0]) / max(lw, 1)
            dist = [np.linalg.norm(np.array([persons[i].bbox[0] + persons[i].bbox[2] / 2.0,
                                             persons[i].bbox[1] + persons[i].bbox[3] / 2.0])
                                   / max(frame_size(cam)[0], 1) - lc) for i in tracked]
        else:
            dist = []
            for i in tracked:
                b = self._bearing(cam, persons[i])
                dist.append(abs(math.atan2(math.sin(b - self.last_bearing), math.cos(b - self.last_bearing)))
                            if math.isfinite(b) and math.isfinite(self.last_bearing) else math.inf)
        k = int(np.argmin(dist))
        if not math.isfinite(dist[k]):
            return
        cam.target_id = persons[tracked[k]].track_id
        cam.target_missed = 0
        self.lost_since = None
        self.status = 'w/o re-id: adopted the nearest track %d' % cam.target_id
        self._mark_seen(cam, persons[tracked[k]], stamp)

    # ------------------------------------------------------------------ w/o motion model
    def _no_motion_step(self, cam, frame, persons, emb, has_emb, stamp):
        self.current = None
        if cam.name != self.active:
            return
        if not has_emb:
            self.status = 'w/o motion: no embeddings on this frame, target unknown'
            if self.lost_since is None:
                self.lost_since = stamp
            return
        scores = [self._score(e) for e in emb]
        d = reid.decide(scores, self.cfg['reid_margin'])
        if d.index < 0:
            self.status = 'w/o motion: ' + d.reason
            if self.lost_since is None:
                self.lost_since = stamp
            return
        s = d.scores[d.index]
        self.face_sim, self.torso_sim = s.face, s.torso
        self.lost_since = None
        self.status = 'w/o motion: re-identified (score %+.2f)' % s.excess
        self._mark_seen(cam, persons[d.index], stamp)

    # ------------------------------------------------------------------ output
    def _make_info(self, cam, frame, persons, stamp) -> T.TargetInfo:
        info = T.TargetInfo(stamp=stamp, camera=cam.name, image_width=frame.image_width,
                            image_height=frame.image_height, last_seen_side=self.last_side)
        info.face_similarity, info.torso_similarity = self.face_sim, self.torso_sim
        if self.reg is not None:
            info.state = T.REGISTERING
            info.message = self.reg.message
            if self.current is not None and self.current[0] == cam.name:
                p = self.current[1]
                info.bbox, info.target_track_id = tuple(p.bbox), p.track_id
            return info
        if not self.registered:
            info.state = T.IDLE
            info.message = 'no bank loaded: register a target or load a bank'
            return info
        if self.current is not None and self.current[0] == cam.name:
            p = self.current[1]
            info.state = T.TRACKING
            info.target_track_id = p.track_id if self.cfg['use_motion'] else T.NO_TRACK
            info.bbox = tuple(float(v) for v in p.bbox)
            info.position = self._position(cam, p)
            info.seconds_since_seen = 0.0
            # without the motion model every TRACKING frame is a re-id decision: nothing is provisional
            info.provisional = bool(self.check_due) and self.cfg['use_reid'] and self.cfg['use_motion']
            info.message = self.status
            return info
        since = stamp - self.last_seen_active if self.last_seen_active is not None else (
            stamp - self.lost_since if self.lost_since is not None else 0.0)
        info.seconds_since_seen = max(0.0, since)
        info.target_track_id = cam.target_id if self.cfg['use_motion'] else T.NO_TRACK
        info.state = T.REIDENTIFYING if info.seconds_since_seen <= self.cfg['reid_grace'] else T.SEARCHING
        info.message = self.status
        return info


def occlusion(persons, i):
    """Share of person i's torso box (body box without one) covered by the body boxes of people nearer the
    camera (bottom edge lower in the image): what of its crop may show someone else."""
    p = persons[i]
    box = p.torso_bbox if p.torso_bbox is not None and T.box_valid(p.torso_bbox) else p.bbox
    x, y, w, h = (float(v) for v in box)
    if w <= 0 or h <= 0:
        return 1.0
    bottom = p.bbox[1] + p.bbox[3]
    rects = []
    for j, q in enumerate(persons):
        if j == i or q.bbox[1] + q.bbox[3] <= bottom:
            continue
        x0, y0 = max(x, q.bbox[0]), max(y, q.bbox[1])
        x1, y1 = min(x + w, q.bbox[0] + q.bbox[2]), min(y + h, q.bbox[1] + q.bbox[3])
        if x1 > x0 and y1 > y0:
            rects.append((x0, y0, x1, y1))
    if not rects:
        return 0.0
    # union area of the covering rectangles on a coarse grid of the box (exact enough for a gate)
    g = 32
    xs, ys = x + (np.arange(g) + 0.5) * w / g, y + (np.arange(g) + 0.5) * h / g
    cover = np.zeros((g, g), bool)
    for x0, y0, x1, y1 in rects:
        cover |= ((ys >= y0) & (ys < y1))[:, None] & ((xs >= x0) & (xs < x1))[None, :]
    return float(cover.mean())


def frame_size(cam):
    return (cam.tracks.image_width, cam.tracks.image_height) if cam.tracks is not None else (1, 1)
