#!/usr/bin/env python3
"""MOT15 benchmark of the hf_tracking SORT tracker (needs the shared data, see below).

Uses $HF_ROOT/../shared/data/mot15/<seq>/{det/det.txt,gt/gt.txt} (MOTChallenge 2015 train sequences with the
detections distributed with SORT; research/testing licence, never copied into the repository). Exits 0 with a
note when the data is absent. Scores with py-motmetrics (IoU 0.5, ground truth rows with confidence < 1
ignored, as motmetrics' eval_motchallenge does) and prints MOTA, IDF1, ID switches and tracker frames/s per
sequence and overall, for our tracker and for the original SORT settings. The same parameters are used for
every sequence (no per-sequence tuning).

    python tests/benchmarks/mot15.py [--data DIR] [--repeat N]
"""
import argparse
import os
import sys

# one OpenBLAS thread: tiny 4x4 Kalman inversions are several times slower with thread hand-offs
# (env.bash sets OMP_NUM_THREADS=2); set before numpy is imported. Same for both trackers compared.
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import motmetrics as mm
import pandas as pd

from hf_tracking.mot import read_detections, run_tracker
from hf_tracking.sort_tracker import SORT_ORIGINAL, SortTracker


def score(gt_path, results, name):
    gt = mm.io.loadtxt(gt_path, fmt='mot15-2D', min_confidence=1)
    ts = pd.DataFrame(results[:, 2:6], columns=['X', 'Y', 'Width', 'Height'],
                      index=pd.MultiIndex.from_arrays([results[:, 0].astype(int), results[:, 1].astype(int)],
                                                      names=['FrameId', 'Id']))
    ts['Confidence'] = 1.0
    return mm.utils.compare_to_groundtruth(gt, ts, 'iou', distth=0.5)


def evaluate(data, seqs, make_tracker, repeat):
    accs, fps = [], {}
    for seq in seqs:
        frames, _ = read_detections(os.path.join(data, seq, 'det', 'det.txt'))
        best = None
        for _ in range(repeat):
            results, elapsed = run_tracker(frames, make_tracker())
            best = elapsed if best is None else min(best, elapsed)
        fps[seq] = max(frames) / best
        accs.append(score(os.path.join(data, seq, 'gt', 'gt.txt'), results, seq))
    mh = mm.metrics.create()
    summary = mh.compute_many(accs, names=seqs, metrics=['mota', 'idf1', 'num_switches', 'num_frames'],
                              generate_overall=True)
    total_frames = sum(summary.loc[s, 'num_frames'] for s in seqs)
    total_time = sum(summary.loc[s, 'num_frames'] / fps[s] for s in seqs)
    fps['OVERALL'] = total_frames / total_time
    return summary, fps


def table(title, summary, fps):
    lines = [title, '%-16s %7s %7s %6s %9s' % ('sequence', 'MOTA%', 'IDF1%', 'IDsw', 'frames/s')]
    for name in summary.index:
        r = summary.loc[name]
        lines.append('%-16s %7.1f %7.1f %6d %9.0f' % (name, 100 * r['mota'], 100 * r['idf1'],
                                                     r['num_switches'], fps[name]))
    return '\n'.join(lines)


def main():
    root = os.environ.get('HF_ROOT', os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--data', default=os.path.join(root, '..', 'shared', 'data', 'mot15'))
    ap.add_argument('--repeat', type=int, default=3, help='timing repetitions (best is reported)')
    args = ap.parse_args()
    if not os.path.isdir(args.data):
        print('mot15 benchmark: data folder %s not found (shared MOT15 data absent): skipped' % args.data)
        return 0
    seqs = sorted(d for d in os.listdir(args.data) if os.path.isfile(os.path.join(args.data, d, 'det', 'det.txt')))
    if not seqs:
        print('mot15 benchmark: no sequences under %s: skipped' % args.data)
        return 0
    ours, fps = evaluate(args.data, seqs, SortTracker, args.repeat)
    ref, fps_ref = evaluate(args.data, seqs, lambda: SortTracker(SORT_ORIGINAL), args.repeat)
    print(table('hf_tracking SortTracker (defaults, same for every sequence)', ours, fps))
    print()
    print(table('original SORT settings (max_age 1, min_hits 3, IoU 0.3), same implementation', ref, fps_ref))
    o = ours.loc['OVERALL']
    print('\noverall: MOTA %.1f %% (SORT reference 63.4), IDF1 %.1f %% (SORT reference 46.3), %.0f frames/s'
          % (100 * o['mota'], 100 * o['idf1'], fps['OVERALL']))
    return 0


if __name__ == '__main__':
    sys.exit(main())
