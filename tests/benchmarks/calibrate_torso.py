#!/usr/bin/env python3
"""Calibrate the re-id threshold of hf_perception's torso model (hf_torso_v1) for hf_tracking's bank-mean
protocol, on real people: MOT15 PETS09-S2L1, first 100 frames ($HF_ROOT/../shared/data/mot15/PETS09-S2L1/
img1_first100 + gt/gt.txt; research/testing licence; exits 0 when absent or when the hf_perception models are
not prepared).

Torso box = the central part of the ground-truth body box (x 20-80 %, y 18-55 %: shoulders to hips of a
standing person), embedded with hf_perception.torso.TorsoEmbedder. Per identity (>= 20 visible frames, boxes at
least 80 px high, not overlapping another person by IoU > 0.1): the bank = its first half of frames, queries =
the second half. Genuine = query vs its own bank mean; impostor = query vs every other identity's bank mean.
"""
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
HF_ROOT = os.environ.get('HF_ROOT', os.path.abspath(os.path.join(HERE, '..', '..')))
SEQ = os.path.join(HF_ROOT, '..', 'shared', 'data', 'mot15', 'PETS09-S2L1')


def main():
    img_dir = os.path.join(SEQ, 'img1_first100')
    if not os.path.isdir(img_dir):
        print('calibrate_torso: shared data not found (%s): skipped' % img_dir)
        return 0
    import cv2
    try:
        from hf_perception.torso import TORSO_MODEL_ID, TorsoEmbedder
        emb = TorsoEmbedder()
    except Exception as err:  # models not prepared / package absent
        print('calibrate_torso: hf_perception torso model unavailable (%s): skipped' % err)
        return 0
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
        torsos = [(boxes[k, 0] + 0.2 * boxes[k, 2], boxes[k, 1] + 0.18 * boxes[k, 3], 0.6 * boxes[k, 2],
                   0.37 * boxes[k, 3]) for k in sel]
        for k, v in zip(sel, emb.embed(img, torsos)):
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
          % (TORSO_MODEL_ID, len(ids), len(genuine)))
    print('  genuine  cos to own mean:   min %.3f p5 %.3f median %.3f' % (
        genuine.min(), np.percentile(genuine, 5), np.median(genuine)))
    print('  impostor cos to other mean: max %.3f p95 %.3f p99 %.3f median %.3f' % (
        impostor.max(), np.percentile(impostor, 95), np.percentile(impostor, 99), np.median(impostor)))
    for th in np.arange(0.70, 0.96, 0.025):
        print('  threshold %.3f: false reject %5.1f %%, false accept %5.1f %%' % (
            th, 100 * np.mean(genuine < th), 100 * np.mean(impostor >= th)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
