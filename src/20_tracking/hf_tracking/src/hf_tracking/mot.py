"""MOTChallenge detection / result files and a runner for the SORT tracker (ROS-free).

Detection rows: `frame,-1,x,y,w,h,score,...`; result rows: `frame,id,x,y,w,h,1,-1,-1,-1`. The frame rate
comes from the sequence's `seqinfo.ini` (`frameRate`, next to the `det/` folder) unless given: the tracker's
parameters are in seconds.
"""
import argparse
import configparser
import os
import sys
import time

import numpy as np

from hf_common.params import ParamError
from hf_tracking.sort_tracker import SORT_SCHEMA, SortTracker, sort_original


class MotFormatError(ValueError):
    """A detection file that cannot be used (empty, malformed, frames out of order)."""


def read_detections(path):
    """Return (frames: dict frame -> (boxes Nx4, scores N), n_bad_boxes). Raises MotFormatError."""
    rows = []
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith('#'):
                continue
            parts = line.replace(' ', '').split(',')
            if len(parts) < 6:
                raise MotFormatError('%s:%d: expected at least 6 comma-separated fields, got %d'
                                     % (path, lineno, len(parts)))
            try:
                vals = [float(v) for v in parts[:7]]
            except ValueError:
                raise MotFormatError('%s:%d: not a number in %r' % (path, lineno, line))
            if len(vals) < 7:
                vals.append(1.0)
            frame = vals[0]
            if not np.isfinite(frame) or frame != int(frame) or frame < 1:
                raise MotFormatError('%s:%d: frame must be a positive integer, got %r' % (path, lineno, parts[0]))
            if rows and frame < rows[-1][0]:
                raise MotFormatError('%s:%d: frame %d after frame %d (frames out of order)'
                                     % (path, lineno, frame, rows[-1][0]))
            rows.append([int(frame)] + vals[2:7])
    if not rows:
        raise MotFormatError('%s: no detections (empty file)' % path)
    data = np.array(rows, float)
    good = np.all(np.isfinite(data[:, 1:5]), axis=1) & (data[:, 3] > 0) & (data[:, 4] > 0)
    n_bad = int(np.count_nonzero(~good))
    frames = {}
    for fr in np.unique(data[:, 0]).astype(int):
        sel = (data[:, 0] == fr) & good
        frames[int(fr)] = (data[sel, 1:5], np.nan_to_num(data[sel, 5], nan=0.0))
    return frames, n_bad


def seqinfo_path(det_txt):
    """<seq>/seqinfo.ini for <seq>/det/det.txt."""
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(det_txt))), 'seqinfo.ini')


def read_frame_rate(path):
    """frameRate of a MOTChallenge seqinfo.ini. Raises MotFormatError (naming the file) when absent or bad."""
    cp = configparser.ConfigParser()
    try:
        found = cp.read(path)
    except configparser.Error as err:
        raise MotFormatError('%s: not an ini file (%s)' % (path, err))
    if not found:
        raise MotFormatError('%s: not found (give the frame rate with --fps)' % path)
    try:
        rate = float(cp['Sequence']['frameRate'])
    except (KeyError, ValueError) as err:
        raise MotFormatError('%s: no valid [Sequence] frameRate (%s)' % (path, err))
    if not rate > 0 or not np.isfinite(rate):
        raise MotFormatError('%s: frameRate must be positive, got %r' % (path, rate))
    return rate


def run_tracker(frames, tracker=None, last_frame=None, fps=None, clock=time.perf_counter):
    """Run `tracker` over every frame 1..last_frame, one frame = 1/`fps` s (default: the tracker's
    dt_nominal). Returns (results Nx6 [frame,id,x,y,w,h], seconds of tracker update by `clock`: wall time,
    or time.process_time for the CPU time, which a loaded machine inflates less)."""
    tracker = tracker or SortTracker()
    last_frame = last_frame or max(frames)
    dt = 1.0 / fps if fps else None
    out = []
    empty = (np.zeros((0, 4)), np.zeros(0))
    elapsed = 0.0
    for fr in range(1, last_frame + 1):
        boxes, scores = frames.get(fr, empty)
        t0 = clock()
        tracks = tracker.update(boxes, scores, dt)
        elapsed += clock() - t0
        for t in tracks:
            out.append([fr, t.track_id] + list(t.box))
    return np.array(out, float).reshape(-1, 6), elapsed


def write_results(path, results):
    with open(path, 'w') as f:
        for r in results:
            f.write('%d,%d,%.2f,%.2f,%.2f,%.2f,1,-1,-1,-1\n' % (r[0], r[1], r[2], r[3], r[4], r[5]))


def parse_params(items):
    """['key=value', ...] -> dict typed by SORT_SCHEMA. Raises ParamError."""
    out = {}
    for item in items or []:
        key, sep, value = item.partition('=')
        if not sep:
            raise ParamError('--param %r: expected key=value' % item)
        spec = SORT_SCHEMA.get(key)
        if spec is None:
            out[key] = value          # validate() names the unknown key and the closest known one
        elif spec.type is bool:
            if value.lower() not in ('true', 'false', '1', '0'):
                raise ParamError('--param %s: expected true or false, got %r' % (key, value))
            out[key] = value.lower() in ('true', '1')
        else:
            try:
                out[key] = spec.type(value)
            except ValueError:
                raise ParamError('--param %s: expected %s, got %r' % (key, spec.type.__name__, value))
    return out


def make_tracker(fps, original_sort=False, params=None):
    """The tracker for a sequence at `fps`: our defaults (or the original SORT) with `params` over them."""
    cfg = sort_original(fps) if original_sort else {}
    cfg.update(params or {})
    cfg['dt_nominal'] = 1.0 / fps
    return SortTracker(cfg)


def main(argv=None):
    ap = argparse.ArgumentParser(description='Run the hf_tracking SORT tracker on a MOTChallenge det.txt')
    ap.add_argument('det_txt')
    ap.add_argument('out_txt')
    ap.add_argument('--original-sort', action='store_true', help='use the original SORT settings')
    ap.add_argument('--fps', type=float, default=None,
                    help="frame rate (default: frameRate of the sequence's seqinfo.ini, <seq>/det/../)")
    ap.add_argument('--param', action='append', default=[], metavar='KEY=VALUE',
                    help='SortTracker parameter over the defaults (repeatable), e.g. max_age=1.0')
    args = ap.parse_args(argv)
    try:
        if args.fps is not None and not (args.fps > 0 and np.isfinite(args.fps)):
            raise MotFormatError('--fps must be positive, got %r' % args.fps)
        frames, n_bad = read_detections(args.det_txt)
        fps = args.fps or read_frame_rate(seqinfo_path(args.det_txt))
        tracker = make_tracker(fps, args.original_sort, parse_params(args.param))
    except (OSError, MotFormatError, ParamError) as err:
        print('track_mot: error: %s' % err, file=sys.stderr)
        return 2
    if n_bad:
        print('track_mot: warning: skipped %d invalid boxes (NaN or non-positive size)' % n_bad, file=sys.stderr)
    results, elapsed = run_tracker(frames, tracker, fps=fps)
    write_results(args.out_txt, results)
    n = max(frames)
    print('track_mot: %d frames at %g frames/s, %d result rows, %d tracks, %.0f frames/s tracker time -> %s'
          % (n, fps, len(results), len(np.unique(results[:, 1])) if len(results) else 0,
             n / max(elapsed, 1e-9), args.out_txt))
    return 0


if __name__ == '__main__':
    sys.exit(main())
