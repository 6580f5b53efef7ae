"""MOTChallenge detection / result files and a runner for the SORT tracker (ROS-free).

Detection rows: `frame,-1,x,y,w,h,score,...`; result rows: `frame,id,x,y,w,h,1,-1,-1,-1`.
"""
import argparse
import sys
import time

import numpy as np

from hf_tracking.sort_tracker import SORT_ORIGINAL, SortTracker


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


def run_tracker(frames, tracker=None, last_frame=None):
    """Run `tracker` over every frame 1..last_frame. Returns (results Nx6 [frame,id,x,y,w,h], seconds of
    tracker update)."""
    tracker = tracker or SortTracker()
    last_frame = last_frame or max(frames)
    out = []
    empty = (np.zeros((0, 4)), np.zeros(0))
    elapsed = 0.0
    for fr in range(1, last_frame + 1):
        boxes, scores = frames.get(fr, empty)
        t0 = time.perf_counter()
        tracks = tracker.update(boxes, scores)
        elapsed += time.perf_counter() - t0
        for t in tracks:
            out.append([fr, t.track_id] + list(t.box))
    return np.array(out, float).reshape(-1, 6), elapsed


def write_results(path, results):
    with open(path, 'w') as f:
        for r in results:
            f.write('%d,%d,%.2f,%.2f,%.2f,%.2f,1,-1,-1,-1\n' % (r[0], r[1], r[2], r[3], r[4], r[5]))


def main(argv=None):
    ap = argparse.ArgumentParser(description='Run the hf_tracking SORT tracker on a MOTChallenge det.txt')
    ap.add_argument('det_txt')
    ap.add_argument('out_txt')
    ap.add_argument('--original-sort', action='store_true', help='use the original SORT settings')
    args = ap.parse_args(argv)
    try:
        frames, n_bad = read_detections(args.det_txt)
    except (OSError, MotFormatError) as err:
        print('track_mot: error: %s' % err, file=sys.stderr)
        return 2
    if n_bad:
        print('track_mot: warning: skipped %d invalid boxes (NaN or non-positive size)' % n_bad, file=sys.stderr)
    tracker = SortTracker(SORT_ORIGINAL) if args.original_sort else SortTracker()
    results, elapsed = run_tracker(frames, tracker)
    write_results(args.out_txt, results)
    n = max(frames)
    print('track_mot: %d frames, %d result rows, %d tracks, %.0f frames/s -> %s'
          % (n, len(results), len(np.unique(results[:, 1])) if len(results) else 0,
             n / max(elapsed, 1e-9), args.out_txt))
    return 0


if __name__ == '__main__':
    sys.exit(main())
