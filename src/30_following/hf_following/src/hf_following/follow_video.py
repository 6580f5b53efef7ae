"""follow_video: the target-following half of the stack (perception, registration, tracking, re-id) on a
recorded video, with no robot and no ROS master.

    launch_scripts/follow_video.sh --input DIR|VIDEO --register REG.txt --out OUT.txt [--fps F]
        [--variant ours|wo_reid|wo_motion|wo_face|wo_torso] [--param key=value ...] [--viz DIR]
        [--bank BANK.npz] [--save-bank BANK.npz]

The cores are the nodes' own: hf_perception.PerceptionPipeline (perception_rgbd's parameters from
hf_bringup/config/hf_perception.yaml) and hf_tracking.TargetTracker (`core` of hf_tracking.yaml), in-process,
with the nodes' re-id timing (hf_perception.embedding_gate: embeddings only while the tracker asks for them,
at most max_embedding_rate Hz of frame time). The variants are the simulator evaluation's switches
(hf_following.variants.VARIANT_SWITCHES). See docs/hf_tracking.md.

REG.txt (MOTChallenge rows frame,id,x,y,w,h,...; one id): the registration frames. In each, the detection
overlapping the given box best (IoU >= 0.5) feeds the bank, as the 360-degree registration does; frames of
the registration span without a row are tracked but give no sample; frames before the first row are skipped.
OUT.txt: `frame,1,x,y,w,h,score,-1,-1,-1` for every frame after the last REG frame (with --bank: every frame)
on which TargetState is TRACKING; score = the followed detection's confidence.
Bad input (unreadable/empty input, REG frames outside the input, no detection matching any REG box, several ids,
a corrupt model file, an unknown parameter): a message naming the file (and line) on stderr, exit code 2.
"""
import argparse
import glob
import math
import os
import re
import sys
import time
from dataclasses import dataclass, field
from typing import Callable, Dict, Iterator, List, Optional, Tuple

import numpy as np

from hf_common import types as T

CAMERA = 'rgbd'                # the video plays the role of the pinhole camera
IMAGE_EXT = ('.jpg', '.jpeg', '.png', '.bmp', '.ppm', '.tif', '.tiff')
VIDEO_VARIANTS = ('ours', 'wo_reid', 'wo_motion', 'wo_face', 'wo_torso')
GATE_KEYS = ('embedding_rate', 'max_embedding_rate')


class InputError(Exception):
    """Bad input: the message names the file (and line); the CLI exits with 2."""


# ---------------------------------------------------------------------------------------------------- inputs
def parse_reg(path: str) -> Dict[int, Tuple[float, float, float, float]]:
    """frame -> (x, y, w, h) of the registration rows. One id only; blank lines and '#' comments ignored."""
    try:
        with open(path) as f:
            lines = f.read().splitlines()
    except (OSError, UnicodeDecodeError) as err:
        raise InputError('%s: cannot read the REG file: %s' % (path, err))
    out, first_id = {}, None
    for n, line in enumerate(lines, 1):
        text = line.split('#', 1)[0].strip()
        if not text:
            continue
        cols = [c.strip() for c in text.split(',')]
        try:
            if len(cols) < 6:
                raise ValueError('needs at least 6 columns frame,id,x,y,w,h')
            vals = [float(c) for c in cols[:6]]
            if not all(math.isfinite(v) for v in vals):
                raise ValueError('not finite')
        except ValueError as err:
            raise InputError('%s:%d: bad row %r (%s)' % (path, n, line, err))
        frame, pid, x, y, w, h = vals
        if frame != int(frame) or frame < 1:
            raise InputError('%s:%d: frame %r is not a positive integer' % (path, n, cols[0]))
        if w <= 0 or h <= 0:
            raise InputError('%s:%d: box width and height must be > 0' % (path, n))
        if first_id is None:
            first_id = (pid, n)
        elif pid != first_id[0]:
            raise InputError('%s:%d: id %g, but line %d has id %g: REG.txt must hold one person (one id)'
                             % (path, n, pid, first_id[1], first_id[0]))
        if int(frame) in out:
            raise InputError('%s:%d: frame %d appears twice' % (path, n, int(frame)))
        out[int(frame)] = (x, y, w, h)
    if not out:
        raise InputError('%s: the REG file has no rows' % path)
    return out


class FrameSource:
    """Frames (number, BGR image) of a folder of images or of a video file."""

    def __init__(self, path: str):
        import cv2
        self.path = path
        self.fps = None
        if os.path.isdir(path):
            files = sorted(f for f in glob.glob(os.path.join(path, '*')) if f.lower().endswith(IMAGE_EXT))
            if not files:
                raise InputError('%s: no images (%s) in the folder' % (path, ', '.join(IMAGE_EXT)))
            nums = []
            for f in files:
                m = re.findall(r'\d+', os.path.splitext(os.path.basename(f))[0])
                nums.append(int(m[-1]) if m else None)
            if None in nums or len(set(nums)) != len(nums):
                nums = list(range(1, len(files) + 1))     # no unique number in every name: the position
            self.files = dict(zip(nums, files))
            self.numbers = sorted(self.files)
            self.video = False
        elif os.path.isfile(path):
            cap = cv2.VideoCapture(path)
            ok = cap.isOpened()
            n = int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) if ok else 0
            fps = float(cap.get(cv2.CAP_PROP_FPS)) if ok else 0.0
            ok = ok and cap.read()[0]
            cap.release()
            if not ok:
                raise InputError('%s: cannot read a frame (not a video, or an empty/corrupt one)' % path)
            self.fps = fps if math.isfinite(fps) and fps > 0 else None
            self.numbers = list(range(1, n + 1)) if n > 0 else None   # None: count unknown until read
            self.video = True
        else:
            raise InputError('%s: no such file or folder' % path)

    def __len__(self):
        return len(self.numbers) if self.numbers is not None else 0

    def __iter__(self) -> Iterator[Tuple[int, np.ndarray]]:
        import cv2
        if not self.video:
            for n in self.numbers:
                img = cv2.imread(self.files[n], cv2.IMREAD_COLOR)
                if img is None:
                    raise InputError('%s: cannot read the image (corrupt or not an image)' % self.files[n])
                yield n, img
            return
        cap = cv2.VideoCapture(self.path)
        n = 0
        try:
            while True:
                ok, img = cap.read()
                if not ok:
                    break
                n += 1
                yield n, img
        finally:
            cap.release()
        if n == 0:
            raise InputError('%s: no frame could be decoded' % self.path)


# ---------------------------------------------------------------------------------------------------- config
def _bringup_yaml(name):
    import yaml
    here = os.path.dirname(os.path.abspath(__file__))
    path = os.path.join(here, '..', '..', '..', '..', '99_bringup', 'hf_bringup', 'config', name)
    if not os.path.isfile(path):
        try:
            import rospkg
            path = os.path.join(rospkg.RosPack().get_path('hf_bringup'), 'config', name)
        except Exception:  # rospkg raises its own types; no ROS is fine, the defaults then apply
            return {}
    with open(path) as f:
        return yaml.safe_load(f) or {}


def make_config(variant='ours', params=(), fps=25.0):
    """(tracker config, perception config, gate config) as the nodes use them, with the variant's switches and
    `params` (key=value strings or (key, value) pairs; 'tracker.K' / 'perception.K' where a key is in both)."""
    import yaml
    from hf_following.variants import VARIANT_SWITCHES
    from hf_tracking.target_tracker import SCHEMA as TRACKER_SCHEMA
    from hf_perception.pipeline import SCHEMA as PIPE_SCHEMA
    from hf_common.params import ParamError
    if variant not in VIDEO_VARIANTS:
        raise ParamError('unknown variant %r (one of %s)' % (variant, ', '.join(VIDEO_VARIANTS)))
    tcfg = dict(_bringup_yaml('hf_tracking.yaml').get('core', {}))
    node = dict(_bringup_yaml('hf_perception.yaml').get('perception_rgbd', {}))
    pcfg = {k: v for k, v in node.items() if k in PIPE_SCHEMA}
    gcfg = {'embedding_rate': float(node.get('embedding_rate', 0.0)),
            'max_embedding_rate': float(node.get('max_embedding_rate', 8.0))}
    sw = VARIANT_SWITCHES[variant]
    tcfg.update({k: sw[k] for k in ('use_reid', 'use_motion', 'use_face', 'use_torso')})
    cams = dict(tcfg.get('cameras', {}))
    cams[CAMERA] = dict(cams.get(CAMERA, {}), rate_hz=float(fps))
    tcfg['cameras'] = cams
    # the REG frames are the whole registration: report the viewpoint coverage, require only one sample
    tcfg['registration_min_samples'] = 1
    tcfg['registration_require_all_bins'] = False
    for kv in params:
        if isinstance(kv, str):
            if '=' not in kv:
                raise ParamError('--param needs KEY=VALUE, got %r' % kv)
            k, v = kv.split('=', 1)
            try:
                k, v = k.strip(), yaml.safe_load(v)
            except yaml.YAMLError as err:
                raise ParamError('--param %s: the value is not YAML: %s' % (kv, str(err).replace('\n', ' ')))
        else:
            k, v = kv
        where = None
        if k.startswith('tracker.'):
            k, where = k[len('tracker.'):], 'tracker'
        elif k.startswith('perception.'):
            k, where = k[len('perception.'):], 'perception'
        elif k in GATE_KEYS:
            where = 'gate'
        elif k in TRACKER_SCHEMA and k in PIPE_SCHEMA:
            raise ParamError('--param %s is a tracker and a perception parameter: write tracker.%s or '
                             'perception.%s' % (k, k, k))
        elif k in TRACKER_SCHEMA:
            where = 'tracker'
        elif k in PIPE_SCHEMA:
            where = 'perception'
        else:
            raise ParamError('--param %s: unknown parameter (TargetTracker: docs/hf_tracking.md; '
                             'PerceptionPipeline: docs/hf_perception.md; %s)' % (k, ', '.join(GATE_KEYS)))
        if where == 'gate':
            gcfg[k] = float(v)
        else:
            (tcfg if where == 'tracker' else pcfg)[k] = v
    # embeddings the tracker ignores are not computed (the results are the same, the frames faster)
    pcfg.setdefault('use_face', True)
    pcfg.setdefault('use_torso', True)
    pcfg['use_face'] = bool(pcfg['use_face'] and tcfg.get('use_face', True))
    pcfg['use_torso'] = bool(pcfg['use_torso'] and tcfg.get('use_torso', True))
    return tcfg, pcfg, gcfg


# ---------------------------------------------------------------------------------------------------- core
@dataclass
class FrameResult:
    frame: int
    stage: str                       # 'register' or 'follow'
    info: T.TargetInfo
    tracks: Optional[T.PersonFrame]
    embeddings: bool
    reg_box: Optional[Tuple[float, float, float, float]] = None
    reg_match: Optional[int] = None  # index of the detection matched to the REG box
    score: float = float('nan')      # confidence of the followed detection (TRACKING)
    perception_s: float = 0.0
    tracking_s: float = 0.0


@dataclass
class RunSummary:
    frames: int = 0
    seconds: float = 0.0
    perception_s: float = 0.0
    tracking_s: float = 0.0
    embedding_frames: int = 0
    reg_frames: int = 0
    reg_matched: int = 0
    reg_unmatched_lines: List[int] = field(default_factory=list)
    registration: object = None
    tracking_frames: int = 0
    follow_frames: int = 0
    last_frame: int = 0


def reg_match(frame: T.PersonFrame, box) -> Optional[int]:
    """Index of the detection overlapping `box` best at IoU >= 0.5, None when none does."""
    from hf_common.geometry import iou_matrix
    if not frame.persons:
        return None
    ious = iou_matrix([box], [p.bbox for p in frame.persons])[0]
    k = int(np.argmax(ious))
    return k if ious[k] >= 0.5 else None


class VideoFollower:
    """Drives a TargetTracker over recorded frames with the nodes' embedding timing.

    `perceive(image, stamp, compute_embeddings) -> PersonFrame` (the pipeline, or a stand-in in tests);
    `gate`: hf_perception.embedding_gate.EmbeddingGate. Call register_frame() for the registration frames,
    end_registration() once, then follow_frame() for every later frame."""

    def __init__(self, tracker, perceive: Callable, gate, fps: float, camera: str = CAMERA):
        self.tt, self.perceive, self.gate, self.fps, self.camera = tracker, perceive, gate, float(fps), camera
        self.tt.set_active_camera(camera)
        self.I = np.eye(4)

    def _perceive(self, image, stamp, emb):
        t0 = time.perf_counter()
        frame = self.perceive(image, stamp, emb)
        frame.camera = self.camera
        if emb:
            self.gate.done(stamp)
        return frame, time.perf_counter() - t0

    def start_registration(self):
        self.tt.start_registration(duration=1e9, camera=self.camera)

    def register_frame(self, n, image, box) -> FrameResult:
        """A frame of the registration span; `box` None: no REG row, tracked but no sample."""
        stamp = n / self.fps
        # every REG frame is embedded (the registration's samples); w/o re-id nothing is
        emb = bool(self.tt.need_embeddings)
        frame, tp = self._perceive(image, stamp, emb)
        k = reg_match(frame, box) if box is not None else None
        self.tt.set_registration_box(frame.persons[k].bbox if k is not None else None)
        t0 = time.perf_counter()
        info = self.tt.update(frame, self.I)
        return FrameResult(n, 'register', info, self.tt.tracks(self.camera), emb, box, k, perception_s=tp,
                           tracking_s=time.perf_counter() - t0)

    def end_registration(self):
        return self.tt.finish_registration() if self.tt.registering else self.tt.registration_result()

    def follow_frame(self, n, image) -> FrameResult:
        stamp = n / self.fps
        emb = self.gate.want(stamp, bool(self.tt.need_embeddings), self.tt.active, self.camera)
        frame, tp = self._perceive(image, stamp, emb)
        t0 = time.perf_counter()
        info = self.tt.update(frame, self.I)
        tt_s = time.perf_counter() - t0
        score = float('nan')
        tracks = self.tt.tracks(self.camera)
        if info.state == T.TRACKING and info.bbox is not None and tracks is not None:
            for p in tracks.persons:
                if tuple(float(v) for v in p.bbox) == tuple(info.bbox):
                    score = float(p.score)
                    break
        return FrameResult(n, 'follow', info, tracks, emb, score=score, perception_s=tp, tracking_s=tt_s)


def out_row(r: FrameResult) -> Optional[str]:
    """The OUT.txt row of a frame: only after registration and while TargetState is TRACKING."""
    if r.stage != 'follow' or r.info.state != T.TRACKING or r.info.bbox is None:
        return None
    x, y, w, h = r.info.bbox
    s = r.score if math.isfinite(r.score) else 1.0
    return '%d,1,%.2f,%.2f,%.2f,%.2f,%.4f,-1,-1,-1' % (r.frame, x, y, w, h, s)


def run(source, reg: Optional[Dict[int, tuple]], follower: VideoFollower, on_frame=None, reg_path='REG',
        reg_lines: Optional[Dict[int, int]] = None, progress=None) -> Tuple[List[str], RunSummary]:
    """Play `source` ((frame, image) pairs) through `follower`. `reg` None: the tracker already has a bank
    (every frame is followed). Returns (OUT rows, summary). Raises InputError for bad registration input."""
    rows, summ = [], RunSummary()
    t_start = time.perf_counter()
    first = min(reg) if reg else None
    last = max(reg) if reg else None
    if reg:
        follower.start_registration()
    done_reg = not reg
    for n, image in source:
        if reg and n < first:
            continue
        if not done_reg and n > last:
            done_reg = True
            summ.registration = _end_registration(follower, summ, reg_path, reg_lines)
        if not done_reg:
            r = follower.register_frame(n, image, reg.get(n))
            if n in reg:
                summ.reg_frames += 1
                if r.reg_match is None:
                    summ.reg_unmatched_lines.append((reg_lines or {}).get(n, n))
                else:
                    summ.reg_matched += 1
        else:
            r = follower.follow_frame(n, image)
            summ.follow_frames += 1
            row = out_row(r)
            if row is not None:
                rows.append(row)
                summ.tracking_frames += 1
        summ.frames += 1
        summ.last_frame = n
        summ.perception_s += r.perception_s
        summ.tracking_s += r.tracking_s
        summ.embedding_frames += int(r.embeddings)
        if on_frame is not None:
            on_frame(r, image)
        if progress is not None:
            progress(summ)
    if not done_reg:
        unseen = sorted(f for f in reg if f > summ.last_frame)
        if unseen:
            raise InputError('%s:%d: frame %d is not in the input (its last frame is %d)'
                             % (reg_path, (reg_lines or {}).get(unseen[0], 0), unseen[0], summ.last_frame))
        summ.registration = _end_registration(follower, summ, reg_path, reg_lines)
    summ.seconds = time.perf_counter() - t_start
    return rows, summ


def _end_registration(follower, summ, reg_path, reg_lines):
    if summ.reg_matched == 0 and summ.reg_frames:
        lines = summ.reg_unmatched_lines
        raise InputError('%s:%s: no detected person overlaps the REG box at IoU >= 0.5 in any registration frame '
                         '(%d frames)' % (reg_path, ','.join(str(x) for x in lines[:10]) +
                                          (',...' if len(lines) > 10 else ''), summ.reg_frames))
    res = follower.end_registration()
    if res is None or not res.success:
        raise InputError('%s: registration failed: %s' % (reg_path, res.message if res else 'no result'))
    return res


# ---------------------------------------------------------------------------------------------------- viz
class Visualizer:
    """--viz DIR: every frame as DIR/NNNNNN.jpg (every box, the target highlighted, state and similarities),
    and DIR/follow_video.mp4."""

    COLOURS = {T.TRACKING: (0, 200, 0), T.REIDENTIFYING: (0, 200, 255), T.SEARCHING: (0, 0, 255),
               T.REGISTERING: (255, 160, 0), T.IDLE: (160, 160, 160)}

    def __init__(self, folder, fps):
        os.makedirs(folder, exist_ok=True)
        self.folder, self.fps, self.writer = folder, fps, None

    def __call__(self, r: FrameResult, image):
        import cv2
        img = image.copy()
        tracks = r.tracks.persons if r.tracks is not None else []
        for p in tracks:
            x, y, w, h = (int(round(v)) for v in p.bbox)
            cv2.rectangle(img, (x, y), (x + w, y + h), (200, 200, 200), 1)
            label = ('#%d' % p.track_id if p.track_id != T.NO_TRACK else '-') + ' %.2f' % p.score
            cv2.putText(img, label, (x, max(10, y - 3)), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (200, 200, 200), 1)
        if r.reg_box is not None:
            x, y, w, h = (int(round(v)) for v in r.reg_box)
            cv2.rectangle(img, (x, y), (x + w, y + h), (255, 0, 255), 1)
        info = r.info
        col = self.COLOURS.get(info.state, (255, 255, 255))
        if info.bbox is not None:
            x, y, w, h = (int(round(v)) for v in info.bbox)
            cv2.rectangle(img, (x, y), (x + w, y + h), col, 3)
        text = '%d %s face %s torso %s%s' % (r.frame, T.STATE_NAMES[info.state].upper(), _fmt(info.face_similarity),
                                             _fmt(info.torso_similarity), ' emb' if r.embeddings else '')
        for i, t in enumerate((text, info.message[:90])):
            cv2.putText(img, t, (6, 18 + 18 * i), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 3)
            cv2.putText(img, t, (6, 18 + 18 * i), cv2.FONT_HERSHEY_SIMPLEX, 0.5, col, 1)
        cv2.imwrite(os.path.join(self.folder, '%06d.jpg' % r.frame), img)
        if self.writer is None:
            self.writer = cv2.VideoWriter(os.path.join(self.folder, 'follow_video.mp4'),
                                          cv2.VideoWriter_fourcc(*'mp4v'), self.fps, (img.shape[1], img.shape[0]))
        if img.shape[:2] == (int(self.writer.get(cv2.CAP_PROP_FRAME_HEIGHT) or img.shape[0]),
                             int(self.writer.get(cv2.CAP_PROP_FRAME_WIDTH) or img.shape[1])):
            self.writer.write(img)

    def close(self):
        if self.writer is not None:
            self.writer.release()


def _fmt(v):
    return '%.2f' % v if v is not None and math.isfinite(v) else '-'


# ---------------------------------------------------------------------------------------------------- CLI
def _reg_lines(path):
    """frame -> line number of its REG row (for the messages)."""
    out = {}
    with open(path) as f:
        for n, line in enumerate(f, 1):
            text = line.split('#', 1)[0].strip()
            if text:
                try:
                    out.setdefault(int(float(text.split(',')[0])), n)
                except ValueError:
                    pass
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog='follow_video.sh', description=__doc__.split('\n\n')[0])
    ap.add_argument('--input', required=True, help='folder of images (sorted by name) or a video file')
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument('--register', metavar='REG.txt', help='MOTChallenge rows of the person to follow')
    g.add_argument('--bank', metavar='BANK.npz', help='follow the person of a saved bank (no registration)')
    ap.add_argument('--out', required=True, help='OUT.txt: frame,1,x,y,w,h,score,-1,-1,-1 while TRACKING')
    ap.add_argument('--fps', type=float, default=None, help='frame rate (default: the video\'s, 25 for folders)')
    ap.add_argument('--variant', default='ours', choices=VIDEO_VARIANTS)
    ap.add_argument('--param', action='append', default=[], metavar='KEY=VALUE',
                    help='TargetTracker or PerceptionPipeline parameter (tracker.K / perception.K where both '
                         'have K), or embedding_rate / max_embedding_rate')
    ap.add_argument('--viz', metavar='DIR', help='write annotated frames and an mp4 here')
    ap.add_argument('--save-bank', metavar='BANK.npz', help='save the registered bank')
    ap.add_argument('--quiet', action='store_true', help='no progress bar')
    args = ap.parse_args(argv)
    try:
        return _main(args)
    except InputError as err:
        print('follow_video: ERROR: %s' % err, file=sys.stderr)
        return 2
    except OSError as err:                # an output folder that cannot be written, a full disk
        print('follow_video: ERROR: %s' % err, file=sys.stderr)
        return 2


def _main(args):
    from hf_perception.embedding_gate import EmbeddingGate
    if args.fps is not None and not (math.isfinite(args.fps) and args.fps > 0):
        raise InputError('--fps must be > 0, got %r' % args.fps)
    source = FrameSource(args.input)
    reg = parse_reg(args.register) if args.register else None
    if reg and source.numbers is not None:
        outside = sorted(set(reg) - set(source.numbers))
        if outside:
            lines = _reg_lines(args.register)
            raise InputError('%s:%d: frame %d is not in the input %s (frames %d..%d)'
                             % (args.register, lines.get(outside[0], 0), outside[0], args.input,
                                source.numbers[0], source.numbers[-1]))
    fps = args.fps or source.fps or 25.0
    tracker, perceive, gcfg = _components(args, fps)
    follower = VideoFollower(tracker, perceive, EmbeddingGate(gcfg['embedding_rate'], gcfg['max_embedding_rate']),
                             fps)
    viz = Visualizer(args.viz, fps) if args.viz else None
    bar = None
    if not args.quiet:
        from tqdm import tqdm
        bar = tqdm(total=len(source) or None, unit='frame', file=sys.stderr, desc='follow_video')

    def progress(s):
        if bar is not None:
            bar.update(1)
            if s.frames % 10 == 0:
                bar.set_postfix_str('%.1f frames/s, tracking %d' % (s.frames / max(time.perf_counter() - t0,
                                                                                    1e-9), s.tracking_frames))
    t0 = time.perf_counter()
    try:
        rows, summ = run(source, reg, follower, on_frame=viz, reg_path=args.register or '',
                         reg_lines=_reg_lines(args.register) if args.register else None, progress=progress)
    finally:
        if bar is not None:
            bar.close()
        if viz is not None:
            viz.close()
    _report(args, summ, rows, tracker)
    return 0


def _components(args, fps):
    """(TargetTracker with the bank of --bank, perceive(image, stamp, embeddings) -> PersonFrame, the embedding
    gate's parameters) of the variant and --param overrides; InputError for bad parameters or models."""
    from hf_common.params import ParamError
    from hf_perception.models import ModelError
    from hf_tracking.bank import BankError
    from hf_tracking.target_tracker import TargetTracker
    try:
        tcfg, pcfg, gcfg = make_config(args.variant, args.param, fps)
        tracker = TargetTracker(tcfg)
    except (ParamError, ValueError) as err:
        raise InputError('parameters: %s' % err)
    if args.bank:
        try:
            tracker.load_bank(args.bank)
        except BankError as err:
            raise InputError(str(err))
    try:
        from hf_perception.pipeline import PerceptionPipeline
        pipe = PerceptionPipeline(pcfg, where='follow_video')
    except (ParamError, ModelError) as err:
        raise InputError(str(err))

    def perceive(image, stamp, emb):
        return pipe.process(image, stamp=stamp, camera=CAMERA, frame_id='video', compute_embeddings=emb)

    return tracker, perceive, gcfg


def _report(args, summ, rows, tracker):
    """The registration's and the run's summary on stderr, the bank (--save-bank) and the output rows."""
    from hf_tracking.bank import BankError
    if summ.reg_unmatched_lines and summ.reg_matched:
        print('follow_video: %s: no detection overlaps the REG box (IoU >= 0.5) on line(s) %s: those frames gave '
              'no sample' % (args.register, ','.join(str(x) for x in summ.reg_unmatched_lines)), file=sys.stderr)
    if summ.registration is not None:
        res = summ.registration
        print('follow_video: registration: %s; %d face / %d torso samples; viewpoint bins %s'
              % (res.message, res.face_samples, res.torso_samples,
                 ' '.join('%s:%d' % (n, c) for n, c in zip(_bin_names(), res.samples_per_bin))), file=sys.stderr)
    if args.save_bank and tracker.bank is not None:
        try:
            print('follow_video: bank saved to %s' % tracker.save_bank(args.save_bank), file=sys.stderr)
        except BankError as err:
            raise InputError(str(err))
    d = os.path.dirname(os.path.abspath(args.out))
    os.makedirs(d, exist_ok=True)
    with open(args.out, 'w') as f:
        f.write(''.join(r + '\n' for r in rows))
    print('follow_video: %d frames in %.1f s: %.1f frames/s (perception %.0f ms/frame, tracking %.1f ms/frame, '
          'embeddings on %d frames); TRACKING on %d of %d frames after registration -> %s'
          % (summ.frames, summ.seconds, summ.frames / max(summ.seconds, 1e-9),
             1000 * summ.perception_s / max(summ.frames, 1), 1000 * summ.tracking_s / max(summ.frames, 1),
             summ.embedding_frames, summ.tracking_frames, summ.follow_frames, args.out), file=sys.stderr)


def _bin_names():
    from hf_tracking.viewpoint import BIN_NAMES
    return BIN_NAMES


if __name__ == '__main__':
    sys.exit(main())
