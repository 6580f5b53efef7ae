#!/usr/bin/env python3
"""Person detection benchmark: YOLO11n-pose (ONNX) vs MOT15 PETS09-S2L1 ground truth, first 100 frames.

Data (not in the repo): $HF_ROOT/../shared/data/mot15/PETS09-S2L1/{img1_first100,gt/gt.txt}; exits 0 when
absent. People taller than 50 px are the targets; ground-truth boxes of 50 px or less and detections of 50 px
or less that match nothing are ignored (neither hit nor false positive). Greedy matching by score, IoU >= 0.5.
Per letterbox input size: recall / precision at the pipeline's score threshold and the best recall with
precision >= 0.9 over score thresholds, plus the detector latency on these frames.
    perception_detection.py [--sizes 320,416,480,640]
"""
import argparse
import glob
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
HF_ROOT = os.environ.get('HF_ROOT', os.path.abspath(os.path.join(HERE, '..', '..')))
SEQ = os.path.join(HF_ROOT, '..', 'shared', 'data', 'mot15', 'PETS09-S2L1')
MIN_H = 50.0


def match_frame(dets, gts, iou_fn, hit=None):
    """dets: [(box, score)], gts: [box]. Returns [(score, label)] label 1 TP, 0 FP, -1 ignored; n targets.
    `hit`, when a list, receives (gt height, best score of a matching detection or 0) per care gt box."""
    care = [g[3] > MIN_H for g in gts]
    used = [False] * len(gts)
    out = []
    for box, score in sorted(dets, key=lambda d: -d[1]):
        best, bj = 0.5, None
        for j, g in enumerate(gts):
            if not used[j]:
                v = iou_fn(box, g)
                if v >= best:
                    best, bj = v, j
        if bj is None:
            out.append((score, 0 if box[3] > MIN_H else -1))
        else:
            used[bj] = True
            out.append((score, 1 if care[bj] else -1))
            if hit is not None and care[bj]:
                hit.append((gts[bj][3], score))
    if hit is not None:
        hit.extend((g[3], 0.0) for g, c, u in zip(gts, care, used) if c and not u)
    return out, sum(care)


def pr_at(scored, n_targets, thr):
    tp = sum(1 for s, l in scored if s >= thr and l == 1)
    fp = sum(1 for s, l in scored if s >= thr and l == 0)
    return tp / max(1, n_targets), tp / max(1, tp + fp)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--sizes', default='320,448,480,640')
    ap.add_argument('--borders', default='16', help='comma list of pose border values (px) to compare')
    args = ap.parse_args()
    imgs = sorted(glob.glob(os.path.join(SEQ, 'img1_first100', '*.jpg')))
    gt_path = os.path.join(SEQ, 'gt', 'gt.txt')
    if not imgs or not os.path.isfile(gt_path):
        print('perception_detection: shared data not found under %s: skipped' % SEQ)
        return 0
    import cv2
    from hf_perception.detector import PoseDetector
    from hf_perception.geometry import iou
    from hf_perception.pipeline import SCHEMA
    default_thr = SCHEMA['person_score_threshold'].default
    gt = np.loadtxt(gt_path, delimiter=',')
    frames = [(int(os.path.splitext(os.path.basename(p))[0]), cv2.imread(p)) for p in imgs]
    print('perception_detection: PETS09-S2L1 %d frames %dx%d, %d gt boxes > %.0f px'
          % (len(frames), frames[0][1].shape[1], frames[0][1].shape[0],
             int(sum(1 for r in gt if r[0] <= frames[-1][0] and r[5] > MIN_H)), MIN_H))
    print('%-6s %-9s %-24s %-28s' % ('in/brd', 'ms/frame', 'recall / precision @%.2f' % default_thr,
                                     'best recall @precision>=0.9 (thr)'))
    for size, border in [(int(s), int(b)) for s in args.sizes.split(',') for b in args.borders.split(',')]:
        det = PoseDetector(input_size=size, score_threshold=0.02, border=border,
                           confident_score=SCHEMA['confident_score'].default,
                           low_score_min_keypoints=SCHEMA['low_score_min_keypoints'].default)
        scored, n_targets, times, hits = [], 0, [], []
        for fno, img in frames:
            t = time.perf_counter()
            dets = det.detect(img)
            times.append(time.perf_counter() - t)
            gts = [tuple(r[2:6]) for r in gt[gt[:, 0] == fno]]
            s, n = match_frame([(d.bbox, d.score) for d in dets], gts, iou, hits)
            scored += s
            n_targets += n
        r, p = pr_at(scored, n_targets, default_thr)
        best = (0.0, 0.0, None)
        for thr in np.arange(0.02, 0.95, 0.01):
            rr, pp = pr_at(scored, n_targets, thr)
            if pp >= 0.9 and rr > best[0]:
                best = (rr, pp, thr)
        scale = (size - 2 * border) / float(max(frames[0][1].shape[:2]))
        bins = []
        for lo, hi in ((0, 40), (40, 60), (60, 80), (80, 1e9)):
            sel = [sc for h, sc in hits if lo <= h * scale < hi]
            if sel:
                bins.append('%s px: %.2f (%d)' % ('%d-%d' % (lo, hi) if hi < 1e9 else '>=%d' % lo,
                                                  np.mean([sc >= default_thr for sc in sel]), len(sel)))
        print('%-3d/%-2d %-9.1f %.3f / %.3f            %.3f / %.3f (%.2f)    recall@%.2f by height at the network '
              'input: %s' % (size, border, 1000 * float(np.median(times)), r, p, best[0], best[1],
                             best[2] or float('nan'), default_thr, ', '.join(bins)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
