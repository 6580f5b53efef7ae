#!/usr/bin/env python3
"""MOT15 benchmark of the hf_tracking SORT tracker, leave-one-sequence-out (needs the shared data, see below).

Sequences: every `<seq>/` with `det/det.txt`, `gt/gt.txt` and `seqinfo.ini` under $HF_ROOT/../shared/data/mot15
and .../mot15_extra (MOTChallenge 2015 train sequences with the detections distributed with SORT, PETS09-S3MF1
with dctracking's; research/testing licences, never copied into the repository). Exits 0 with a note when the
data is absent. The frame rate of each sequence comes from its seqinfo.ini (the tracker's parameters are in
seconds). Scored with py-motmetrics (IoU 0.5; ground-truth rows with confidence 0 ignored, as motmetrics'
eval_motchallenge does; a file whose confidence column is -1 throughout has none and keeps every row).

Parameters are chosen by leave-one-sequence-out cross-validation over a small grid (GRID below): for each
sequence, the grid point with the best mean over the *other* sequences of (MOTA + IDF1) / 2 is run on it, so
every figure of the main table is held-out. The original SORT settings run beside it (nothing to tune). The
shipped defaults are the same selection made on all sequences (the best mean over the folds' training sets);
the benchmark also lists the fold winners and says whether SORT_SCHEMA's defaults are the shipped choice.
frames/s = tracker update time only (best of --repeat runs).

    python tests/benchmarks/mot15.py [--data DIR]... [--repeat N] [--speed-only] [--fps HZ] [--param KEY=VALUE]...

--param sets a SortTracker parameter outside the grid on every hf_tracking run (grid points, held-out and
in-sample rows; never on the original SORT): the held-out table with and without it compares that setting.
"""
import argparse
import itertools
import os
import sys
import time

# one OpenBLAS thread: tiny 4x4 Kalman inversions are several times slower with thread hand-offs
# (env.bash sets OMP_NUM_THREADS=2); set before numpy is imported. Same for both trackers compared.
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import motmetrics as mm  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from hf_tracking.mot import make_tracker, read_detections, read_frame_rate, run_tracker  # noqa: E402
from hf_tracking.sort_tracker import SORT_SCHEMA  # noqa: E402

# The search space: a few parameters with values from the SORT / OC-SORT / ByteTrack papers and round times,
# 2 x 2 x 2 x 3 x 4 = 96 settings (min_hits 3 and iou_threshold 0.3 stay SORT's). Association variants: hf's
# cascade (re-attach lost tracks by a centre gate) or OC-SORT's (one IoU pass over all tracks + recovery by the
# last observation); OC-SORT's re-update and direction term on or off; ByteTrack's low-score pass off or at
# three thresholds (SORT's detections start at 0.5).
GRID = {
    'association': ['cascade', 'ocsort'],
    'oru': [False, True],
    'direction_weight': [0.0, 0.2],
    'max_age': [0.5, 1.0, 2.0],
    'high_score': [0.0, 0.6, 0.7, 0.8],
}
ASSOCIATION = {'cascade': dict(cascade=True, ocr=False), 'ocsort': dict(cascade=False, ocr=True)}
COUNTS = ['num_objects', 'num_misses', 'num_false_positives', 'num_switches', 'idtp', 'idfp', 'idfn',
          'num_frames']


def grid_points():
    keys = list(GRID)
    return [dict(zip(keys, vals)) for vals in itertools.product(*(GRID[k] for k in keys))]


def to_params(point):
    p = {k: v for k, v in point.items() if k != 'association'}
    p.update(ASSOCIATION[point['association']])
    return p


def default_point():
    """The grid point that SORT_SCHEMA's defaults correspond to (None when they are off the grid)."""
    d = {k: SORT_SCHEMA[k].default for k in SORT_SCHEMA}
    for assoc, flags in ASSOCIATION.items():
        if all(d[k] == v for k, v in flags.items()):
            point = {'association': assoc}
            point.update({k: d[k] for k in GRID if k != 'association'})
            if all(point[k] in GRID[k] for k in GRID):
                return point
    return None


def short(point):
    return '%s oru=%d dir=%.1f age=%.1fs high=%.1f' % (
        point['association'], point['oru'], point['direction_weight'], point['max_age'], point['high_score'])


def load_gt(path):
    gt = mm.io.loadtxt(path, fmt='mot15-2D', min_confidence=-1e9)
    if not (gt['Confidence'] == -1).all():
        gt = gt[gt['Confidence'] >= 1]
    return gt


class Sequence:
    def __init__(self, folder):
        self.name = os.path.basename(folder)
        self.fps = read_frame_rate(os.path.join(folder, 'seqinfo.ini'))
        self.frames, _ = read_detections(os.path.join(folder, 'det', 'det.txt'))
        self.gt = load_gt(os.path.join(folder, 'gt', 'gt.txt'))
        self.n_frames = max(max(self.frames), int(self.gt.index.get_level_values(0).max()))

    extra = {}      # --param: SortTracker parameters over every hf_tracking run (not the original SORT)

    def run(self, params=None, original=False, repeat=1, clock=time.perf_counter):
        """-> (counts dict, tracker frames/s by `clock`)"""
        if not original:
            params = dict(params or {}, **self.extra)
        best = None
        for _ in range(repeat):
            results, elapsed = run_tracker(self.frames, make_tracker(self.fps, original, params), self.n_frames,
                                           fps=self.fps, clock=clock)
            best = elapsed if best is None else min(best, elapsed)
        ts = pd.DataFrame(results[:, 2:6], columns=['X', 'Y', 'Width', 'Height'],
                          index=pd.MultiIndex.from_arrays([results[:, 0].astype(int), results[:, 1].astype(int)],
                                                          names=['FrameId', 'Id']))
        ts['Confidence'] = 1.0
        acc = mm.utils.compare_to_groundtruth(self.gt, ts, 'iou', distth=0.5)
        s = mm.metrics.create().compute(acc, metrics=COUNTS)
        return {k: float(s[k].iloc[0]) for k in COUNTS}, self.n_frames / max(best, 1e-9)


def parse_params(items):
    """--param KEY=VALUE strings -> dict (values as YAML); keys must be SortTracker parameters outside GRID."""
    import yaml
    out = {}
    for kv in items:
        k, sep, v = kv.partition('=')
        k = k.strip()
        if not sep or k not in SORT_SCHEMA:
            raise ValueError('--param %r: need KEY=VALUE with a SortTracker parameter (one of %s)'
                             % (kv, ', '.join(sorted(SORT_SCHEMA))))
        if k in GRID or k in ('cascade', 'ocr', 'dt_nominal'):
            raise ValueError('--param %s: set by the grid or the sequence, not a free parameter' % k)
        try:
            out[k] = yaml.safe_load(v)
        except yaml.YAMLError:
            raise ValueError('--param %s: the value is not YAML' % kv)
    return out


def mota(c):
    return 1.0 - (c['num_misses'] + c['num_false_positives'] + c['num_switches']) / max(1.0, c['num_objects'])


def idf1(c):
    return 2 * c['idtp'] / max(1.0, 2 * c['idtp'] + c['idfp'] + c['idfn'])


def pooled(counts):
    return {k: sum(c[k] for c in counts) for k in COUNTS}


def objective(counts):
    """Mean over sequences of (MOTA + IDF1) / 2: every sequence weighs the same, whatever its length."""
    return float(np.mean([(mota(c) + idf1(c)) / 2.0 for c in counts]))


def choose(table, names):
    """Index of the grid point with the best objective over `names` (first one on ties)."""
    scores = [objective([row[n] for n in names]) for row in table]
    return int(np.argmax(scores)), max(scores)


def row(name, c, fps):
    return '%-15s %6.1f %6.1f %5d %8.0f' % (name, 100 * mota(c), 100 * idf1(c), c['num_switches'], fps)


def speed_only(seqs, repeat):
    head = '%-15s %6s %6s %5s %8s' % ('sequence', 'MOTA%', 'IDF1%', 'IDsw', 'frames/s')
    print('speed: shipped defaults (in-sample scores) | original SORT; best of %d runs; frames/s of wall time, '
          'then of process CPU time (less inflated by other jobs); load average %s'
          % (repeat, ' '.join('%.2f' % v for v in os.getloadavg())))
    print('%s %8s | %s %8s' % (head, 'CPU f/s', head[16:], 'CPU f/s'))
    t = np.zeros(4)
    a, b = [], []
    for s in seqs:
        c, f = s.run(repeat=repeat)
        _, fc = s.run(repeat=repeat, clock=time.process_time)
        cs, fs = s.run(original=True, repeat=repeat)
        _, fsc = s.run(original=True, repeat=repeat, clock=time.process_time)
        t += s.n_frames / np.array([f, fc, fs, fsc])
        a.append(c)
        b.append(cs)
        print('%s %8.0f | %s %8.0f' % (row(s.name, c, f), fc, row('', cs, fs)[16:], fsc))
    f = sum(s.n_frames for s in seqs) / t
    print('%s %8.0f | %s %8.0f' % (row('OVERALL', pooled(a), f[0]), f[1], row('', pooled(b), f[2])[16:], f[3]))
    return 0


def main():
    root = os.environ.get('HF_ROOT', os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
    shared = os.path.join(root, '..', 'shared', 'data')
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--data', action='append', default=None,
                    help='folder of sequences (repeatable; default ../shared/data/mot15 and mot15_extra)')
    ap.add_argument('--repeat', type=int, default=3, help='timing repetitions of the reported runs (best)')
    ap.add_argument('--fps', type=float, default=None,
                    help="frame rate for every sequence instead of its seqinfo.ini's (an experiment, not the table)")
    ap.add_argument('--speed-only', action='store_true',
                    help='no grid: the shipped defaults and the original SORT on every sequence, frames/s (the '
                         'scores are then in-sample)')
    ap.add_argument('--param', action='append', default=[], metavar='KEY=VALUE',
                    help='a SortTracker parameter outside the grid, on every hf_tracking run (repeatable)')
    args = ap.parse_args()
    try:
        Sequence.extra = parse_params(args.param)
    except ValueError as err:
        print('mot15 benchmark: %s' % err, file=sys.stderr)
        return 2
    folders = args.data or [os.path.join(shared, 'mot15'), os.path.join(shared, 'mot15_extra')]
    seq_dirs = sorted((os.path.join(f, d) for f in folders if os.path.isdir(f) for d in os.listdir(f)
                       if all(os.path.isfile(os.path.join(f, d, p))
                              for p in ('det/det.txt', 'gt/gt.txt', 'seqinfo.ini'))),
                      key=os.path.basename)
    if len(seq_dirs) < 2:
        print('mot15 benchmark: fewer than 2 sequences with det, gt and seqinfo.ini under %s (shared MOT15 data '
              'absent): skipped' % ', '.join(folders))
        return 0
    seqs = [Sequence(d) for d in seq_dirs]
    if args.fps is not None:
        if not args.fps > 0:
            print('mot15 benchmark: --fps must be positive, got %r' % args.fps, file=sys.stderr)
            return 2
        for s in seqs:
            s.fps = args.fps
    names = [s.name for s in seqs]
    if args.speed_only:
        return speed_only(seqs, args.repeat)
    points = grid_points()
    print('mot15: %d sequences (%s), grid of %d settings' % (
        len(seqs), ', '.join('%s %g fps' % (s.name, s.fps) for s in seqs), len(points)), flush=True)
    table = []
    t0 = time.time()
    for k, point in enumerate(points):
        table.append({s.name: s.run(to_params(point))[0] for s in seqs})
        if (k + 1) % 12 == 0 or k + 1 == len(points):
            print('  grid %d/%d (%.0f s)' % (k + 1, len(points), time.time() - t0), flush=True)

    held, held_sort = [], []
    lines = []
    for s in seqs:
        others = [n for n in names if n != s.name]
        k, _ = choose(table, others)
        c, fps = s.run(to_params(points[k]), repeat=args.repeat)
        cs, fps_s = s.run(original=True, repeat=args.repeat)
        held.append((c, s.n_frames / fps))
        held_sort.append((cs, s.n_frames / fps_s))
        lines.append('%s | %s | %s' % (row(s.name, c, fps), row('', cs, fps_s)[16:], short(points[k])))
    print('\nleave-one-sequence-out: each sequence scored with the grid point chosen on the other %d '
          '(objective: mean of (MOTA+IDF1)/2)' % (len(seqs) - 1))
    head = '%-15s %6s %6s %5s %8s' % ('sequence', 'MOTA%', 'IDF1%', 'IDsw', 'frames/s')
    print('%-45s | %-29s |' % ('hf_tracking, held-out', 'original SORT'))
    print('%s | %s | chosen without this sequence' % (head, head[16:]))
    print('\n'.join(lines))
    for label, fn in (('OVERALL', pooled), ('mean of seqs', None)):
        a = [c for c, _ in held]
        b = [c for c, _ in held_sort]
        fa = sum(s.n_frames for s in seqs) / sum(t for _, t in held)
        fb = sum(s.n_frames for s in seqs) / sum(t for _, t in held_sort)
        if fn is not None:
            print('%s | %s |' % (row(label, fn(a), fa), row('', fn(b), fb)[16:]))
        else:
            print('%-15s %6.1f %6.1f %5.1f %8s | %6.1f %6.1f %5.1f %8s |' % (
                label, 100 * np.mean([mota(c) for c in a]), 100 * np.mean([idf1(c) for c in a]),
                np.mean([c['num_switches'] for c in a]), '', 100 * np.mean([mota(c) for c in b]),
                100 * np.mean([idf1(c) for c in b]), np.mean([c['num_switches'] for c in b]), ''))

    wins = {}
    for s in seqs:
        k, _ = choose(table, [n for n in names if n != s.name])
        wins[k] = wins.get(k, 0) + 1
    all_score = {k: objective([table[k][n] for n in names]) for k in range(len(points))}
    # the shipped choice: the same selection on all sequences (= the best mean over the folds' training sets)
    k_ship = max(range(len(points)), key=lambda k: (all_score[k], -k))
    print('\nfold winners: %s' % '; '.join('%s (%d of %d folds)' % (short(points[k]), n, len(seqs))
                                          for k, n in sorted(wins.items(), key=lambda kv: -kv[1])))
    print('shipped: the best on all %d sequences (= on average over the folds' "'" ' training sets): %s '
          '(objective %.3f)' % (len(seqs), short(points[k_ship]), all_score[k_ship]))
    d = default_point()
    if d == points[k_ship]:
        print('SORT_SCHEMA defaults: the same grid point')
    else:
        print('SORT_SCHEMA defaults: %s - NOT the cross-validated choice' % (short(d) if d else 'off the grid'))
    print('\nin-sample (the shipped defaults on every sequence, not held-out):')
    print(head)
    cs = []
    for s in seqs:
        c, fps = s.run(repeat=1)
        cs.append(c)
        print(row(s.name, c, fps))
    print(row('OVERALL', pooled(cs), float('nan')))
    return 0


if __name__ == '__main__':
    sys.exit(main())
