#!/usr/bin/env python3
"""Person detection benchmark: YOLO11n-pose (ONNX) against MOTChallenge ground truth on three sequences, with
the input size, border and score threshold chosen leave-one-sequence-out.

Data (not in the repo; exits 0 when absent), under $HF_ROOT/../shared/data (or --data):
  PETS09-S2L1   mot15/PETS09-S2L1/img1_first100 (frames 1-100) + gt      768x576, people 50-140 px
  PETS09-S3MF1  mot15_extra/PETS09-S3MF1/img1 (107 frames) + gt          768x576, another PETS view and flow
  TUD-Campus    video/MOT15_TUD-Campus.mp4 (71 frames) + mot15/TUD-Campus/gt   640x480, people 140-290 px
People taller than 50 px are the targets; ground-truth boxes of 50 px or less, boxes with confidence 0, and
detections of 50 px or less that match nothing are ignored (neither hit nor false positive). Greedy matching
by score, IoU >= 0.5.

For every (input size, border) of the grid the detector runs once per frame with a low threshold; the score
threshold is then swept. A setting (size, border, threshold) is chosen on the other sequences: the highest mean
recall with mean precision >= --min-precision (0.90); the table shows what it gives on the held-out sequence.
The shipped default is the same choice made on all three sequences (the benchmark says whether
hf_perception's SCHEMA defaults are it). ms/frame: detector wall time per frame (load printed alongside).
    perception_detection.py [--sizes 384,448,512] [--borders 16,32,48] [--data DIR]
"""
import argparse
import glob
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
HF_ROOT = os.environ.get('HF_ROOT', os.path.abspath(os.path.join(HERE, '..', '..')))
MIN_H = 50.0
THRESHOLDS = np.round(np.arange(0.02, 0.951, 0.01), 2)


def match_frame(dets, gts, iou_fn, ignore=None):
    """dets: [(box, score)], gts: [box]. Returns [(score, label)] label 1 TP, 0 FP, -1 ignored; n targets.
    `ignore[j]` True: gt box j is a don't-care region (confidence 0)."""
    ignore = ignore or [False] * len(gts)
    care = [g[3] > MIN_H and not ig for g, ig in zip(gts, ignore)]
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
    return out, sum(care)


def pr_at(scored, n_targets, thr):
    tp = sum(1 for s, l in scored if s >= thr and l == 1)
    fp = sum(1 for s, l in scored if s >= thr and l == 0)
    return tp / max(1, n_targets), tp / max(1, tp + fp)


def load_sequences(data):
    """[(name, [(frame number, bgr image)], gt array)] for the sequences present."""
    import cv2
    out = []
    for name, imgs, gt in (('PETS09-S2L1', 'mot15/PETS09-S2L1/img1_first100', 'mot15/PETS09-S2L1/gt/gt.txt'),
                           ('PETS09-S3MF1', 'mot15_extra/PETS09-S3MF1/img1', 'mot15_extra/PETS09-S3MF1/gt/gt.txt'),
                           ('TUD-Campus', 'video/MOT15_TUD-Campus.mp4', 'mot15/TUD-Campus/gt/gt.txt')):
        imgs, gt = os.path.join(data, imgs), os.path.join(data, gt)
        if not os.path.isfile(gt):
            continue
        frames = []
        if imgs.endswith('.mp4'):
            if os.path.isfile(imgs):
                cap = cv2.VideoCapture(imgs)
                while True:
                    ok, img = cap.read()
                    if not ok:
                        break
                    frames.append((len(frames) + 1, img))   # frame k of the video = MOT frame k
        else:
            frames = [(int(os.path.splitext(os.path.basename(p))[0]), cv2.imread(p))
                      for p in sorted(glob.glob(os.path.join(imgs, '*.jpg')))]
        if frames:
            out.append((name, frames, np.loadtxt(gt, delimiter=',')))
    return out


def run_detector(det, frames, gt, iou_fn):
    scored, n_targets, times = [], 0, []
    for fno, img in frames:
        t = time.perf_counter()
        dets = det.detect(img)
        times.append(time.perf_counter() - t)
        rows = gt[gt[:, 0] == fno]
        s, n = match_frame([(d.bbox, d.score) for d in dets], [tuple(r[2:6]) for r in rows], iou_fn,
                           [r[6] == 0 for r in rows])
        scored += s
        n_targets += n
    return scored, n_targets, float(np.median(times))


def choose(pr, names, min_precision):
    """pr[(size, border)][name] = (recall array, precision array) over THRESHOLDS. -> (size, border, thr index)
    with the best mean recall over `names` at mean precision >= min_precision (None when nothing reaches it)."""
    best, arg = -1.0, None
    for key in sorted(pr):
        rec = np.mean([pr[key][n][0] for n in names], axis=0)
        prec = np.mean([pr[key][n][1] for n in names], axis=0)
        for i in np.flatnonzero(prec >= min_precision):
            if rec[i] > best + 1e-12:
                best, arg = rec[i], (key[0], key[1], int(i))
    return arg


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--sizes', default='384,448,512')
    ap.add_argument('--borders', default='16,32,48', help='comma list of pose border values (px) to compare')
    ap.add_argument('--min-precision', type=float, default=0.90)
    ap.add_argument('--data', default=os.path.join(HF_ROOT, '..', 'shared', 'data'))
    args = ap.parse_args()
    seqs = load_sequences(args.data)
    if len(seqs) < 2:
        print('perception_detection: fewer than 2 of the sequences found under %s (shared data absent): skipped'
              % args.data)
        return 0
    from hf_perception.detector import PoseDetector
    from hf_common.geometry import iou
    from hf_perception.pipeline import SCHEMA
    names = [n for n, _, _ in seqs]
    for name, frames, gt in seqs:
        fnos = set(f for f, _ in frames)
        print('perception_detection: %-12s %3d frames %dx%d, %d gt boxes > %.0f px'
              % (name, len(frames), frames[0][1].shape[1], frames[0][1].shape[0],
                 int(sum(1 for r in gt if r[0] in fnos and r[5] > MIN_H and r[6] != 0)), MIN_H))
    print('load average %s' % ' '.join('%.2f' % v for v in os.getloadavg()))
    thr0 = SCHEMA['person_score_threshold'].default
    print('\nper setting, recall / precision at the default threshold %.2f (ms/frame = detector median):' % thr0)
    print('%-7s %s' % ('in/brd', '  '.join('%-24s' % n for n in names)))
    pr = {}
    for size, border in [(int(s), int(b)) for s in args.sizes.split(',') for b in args.borders.split(',')]:
        det = PoseDetector(input_size=size, score_threshold=float(THRESHOLDS[0]), border=border, max_persons=100,
                           confident_score=SCHEMA['confident_score'].default,
                           low_score_min_keypoints=SCHEMA['low_score_min_keypoints'].default)
        pr[(size, border)] = {}
        cells = []
        for name, frames, gt in seqs:
            scored, n_targets, ms = run_detector(det, frames, gt, iou)
            curves = np.array([pr_at(scored, n_targets, t) for t in THRESHOLDS])
            pr[(size, border)][name] = (curves[:, 0], curves[:, 1])
            r, p = pr_at(scored, n_targets, thr0)
            cells.append('%.3f / %.3f  %5.1f ms' % (r, p, 1000 * ms))
        print('%3d/%-3d %s' % (size, border, '  '.join('%-24s' % c for c in cells)), flush=True)

    print('\nleave-one-sequence-out (chosen on the other sequences: best mean recall at mean precision >= %.2f):'
          % args.min_precision)
    print('%-13s %-22s %-22s %-22s' % ('held out', 'chosen in/brd/thr', 'held-out recall/prec',
                                       'training recall/prec'))
    rs, ps = [], []
    for h in names:
        others = [n for n in names if n != h]
        c = choose(pr, others, args.min_precision)
        if c is None:
            print('%-13s nothing reaches precision %.2f on the others' % (h, args.min_precision))
            continue
        size, border, i = c
        r, p = pr[(size, border)][h][0][i], pr[(size, border)][h][1][i]
        tr = np.mean([pr[(size, border)][n][0][i] for n in others])
        tp = np.mean([pr[(size, border)][n][1][i] for n in others])
        rs.append(r)
        ps.append(p)
        print('%-13s %-22s %.3f / %.3f          %.3f / %.3f' % (h, '%d/%d/%.2f' % (size, border, THRESHOLDS[i]),
                                                               r, p, tr, tp))
    if rs:
        print('%-13s %-22s %.3f / %.3f' % ('mean', '', np.mean(rs), np.mean(ps)))
    c = choose(pr, names, args.min_precision)
    if c is not None:
        size, border, i = c
        print('\nchosen on all %d sequences (the shipped defaults): input %d, border %d, threshold %.2f: %s'
              % (len(names), size, border, THRESHOLDS[i], ', '.join(
                  '%s %.3f / %.3f' % (n, pr[(size, border)][n][0][i], pr[(size, border)][n][1][i]) for n in names)))
        d = (SCHEMA['pose_input_size'].default, SCHEMA['pose_border'].default,
             SCHEMA['person_score_threshold'].default)
        same = d == (size, border, float(THRESHOLDS[i]))
        print('hf_perception SCHEMA defaults: input %d, border %d, threshold %.2f%s'
              % (d[0], d[1], d[2], ' (the same)' if same else ' - NOT the cross-validated choice'))
    return 0


if __name__ == '__main__':
    sys.exit(main())
