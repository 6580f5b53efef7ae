#!/usr/bin/env python3
"""Calibrate the re-id thresholds of hf_perception's torso models (hf_torso_market_v1, the default, and hf_torso_v1).

    python3 tests/benchmarks/calibrate_torso.py [--model hf_torso_market_v1|hf_torso_v1]

1. Single pairs (-> hf_perception.pipeline.TORSO_THRESHOLDS, the `thresholds.torso` of perceive_images), for
   each model: the cosine at 1 % false accepts over the cross-camera pairs (different cameras) of the
   held-out Market-1501 identities (hf_perception.reid_eval.market_split; ../shared/data/reid/
   market1501_train, research use), with the true accepts there.
2. Bank means (-> hf_tracking's core/thresholds), on real people: MOT15 PETS09-S2L1, first 100 frames
   ($HF_ROOT/../shared/data/mot15/PETS09-S2L1/img1_first100 + gt/gt.txt; research/testing licence).
Each part exits 0 with a message when its data or the hf_perception models are absent.

The model embeds the box it was trained on: hf_torso_market_v1 the ground-truth body box, hf_torso_v1 the
central part of it (geometry.fixed_torso_box: x 20-80 %, y 18-55 %, shoulders to hips of a standing person). Per identity (>= 20 visible frames, boxes at
least 80 px high, not overlapping another person by IoU > 0.1): the bank = its first half of frames, queries =
the second half. Genuine = query vs its own bank mean; impostor = query vs every other identity's bank mean.
"""
import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
HF_ROOT = os.environ.get('HF_ROOT', os.path.abspath(os.path.join(HERE, '..', '..')))
SHARED = os.environ.get('HF_SHARED', os.path.join(HF_ROOT, '..', 'shared'))   # a worktree elsewhere: set HF_SHARED
SEQ = os.path.join(SHARED, 'data', 'mot15', 'PETS09-S2L1')
MARKET = os.path.join(SHARED, 'data', 'reid', 'market1501_train')


def market_pairs(emb, far=0.01):
    """Threshold at `far` false accepts over the cross-camera pairs of the held-out Market identities."""
    if not os.path.isdir(MARKET):
        print('calibrate_torso: Market-1501 crops not found (%s): single-pair calibration skipped' % MARKET)
        return
    import cv2
    from hf_perception.geometry import fixed_torso_box
    from hf_perception.reid_eval import list_crops, market_pid_cam, market_split
    paths = list_crops(MARKET, market_split(MARKET)[1])
    X = []
    for p in paths:
        im = cv2.imread(p)
        body = (0.0, 0.0, float(im.shape[1]), float(im.shape[0]))
        X.append(emb.embed(im, [body if emb.crop_kind == 'body' else fixed_torso_box(body)])[0])
    X = np.asarray(X)
    pc = np.array([market_pid_cam(p) for p in paths])
    S = X @ X.T
    iu = np.triu_indices(len(paths), 1)
    same = (pc[:, 0][:, None] == pc[:, 0][None, :])[iu]
    cross = (pc[:, 1][:, None] != pc[:, 1][None, :])[iu]
    s = S[iu]
    gen, imp = s[same & cross], s[~same & cross]
    thr = float(np.quantile(imp, 1.0 - far))
    print('%s, single cross-camera pairs of %d held-out Market-1501 identities (%d crops): %d genuine, %d impostor'
          % (emb.model_id, len(set(pc[:, 0])), len(paths), len(gen), len(imp)))
    print('  genuine median %.3f p5 %.3f; impostor median %.3f p99 %.3f p99.9 %.3f'
          % (np.median(gen), np.percentile(gen, 5), np.median(imp), np.percentile(imp, 99), np.percentile(imp, 99.9)))
    print('  threshold at %.1f %% false accepts: %.3f (true accepts %.1f %%)' % (100 * far, thr, 100 * np.mean(gen >= thr)))
    for th in np.arange(0.30, 0.91, 0.05):
        print('  threshold %.2f: false reject %5.1f %%, false accept %6.2f %%' % (
            th, 100 * np.mean(gen < th), 100 * np.mean(imp >= th)))


def main():
    from hf_perception.torso import DEFAULT_TORSO_MODEL, TORSO_MODELS
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--model', default=DEFAULT_TORSO_MODEL, choices=TORSO_MODELS)
    args = ap.parse_args()
    try:
        from hf_perception.torso import make_torso_embedder
        emb = make_torso_embedder(args.model)
    except Exception as err:  # models not prepared / package absent
        print('calibrate_torso: hf_perception torso model unavailable (%s): skipped' % err)
        return 0
    market_pairs(emb)
    img_dir = os.path.join(SEQ, 'img1_first100')
    if not os.path.isdir(img_dir):
        print('calibrate_torso: shared data not found (%s): skipped' % img_dir)
        return 0
    import cv2
    from hf_perception.geometry import fixed_torso_box
    from hf_tracking.sort_tracker import iou_matrix
    gt = np.loadtxt(os.path.join(SEQ, 'gt', 'gt.txt'), delimiter=',')
    gt = gt[(gt[:, 0] <= 100) & (gt[:, 6] > 0)]
    per_id = {}
    for fr in range(1, 101):
        img = cv2.imread(os.path.join(img_dir, '%06d.jpg' % fr))
        if img is None:
            continue
        rows = gt[gt[:, 0] == fr]
        boxes = rows[:, 2:6]
        iou = iou_matrix(boxes, boxes)
        np.fill_diagonal(iou, 0)
        sel = [k for k in range(len(rows)) if boxes[k, 3] >= 80 and (iou[k].max() if len(rows) > 1 else 0) <= 0.1]
        body = [tuple(float(v) for v in boxes[k]) for k in sel]
        crops = body if emb.crop_kind == 'body' else [fixed_torso_box(b) for b in body]
        for k, v in zip(sel, emb.embed(img, crops)):
            if v is not None:
                per_id.setdefault(int(rows[k, 1]), []).append(np.asarray(v, np.float32))
    ids = [i for i, v in per_id.items() if len(v) >= 20]
    banks, queries = {}, {}
    for i in ids:
        E = np.array(per_id[i])
        h = len(E) // 2
        m = E[:h].mean(axis=0)
        banks[i], queries[i] = m / np.linalg.norm(m), E[h:]
    genuine = np.concatenate([queries[i] @ banks[i] for i in ids])
    impostor = np.concatenate([queries[i] @ banks[j] for i in ids for j in ids if i != j])
    print('%s, bank-mean protocol on PETS09-S2L1 frames 1-100: %d identities, %d queries'
          % (args.model, len(ids), len(genuine)))
    print('  genuine  cos to own mean:   min %.3f p5 %.3f median %.3f' % (
        genuine.min(), np.percentile(genuine, 5), np.median(genuine)))
    print('  impostor cos to other mean: max %.3f p95 %.3f p99 %.3f median %.3f' % (
        impostor.max(), np.percentile(impostor, 95), np.percentile(impostor, 99), np.median(impostor)))
    for th in np.arange(0.40 if emb.crop_kind == 'body' else 0.70, 0.96, 0.025):
        print('  threshold %.3f: false reject %5.1f %%, false accept %5.1f %%' % (
            th, 100 * np.mean(genuine < th), 100 * np.mean(impostor >= th)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
