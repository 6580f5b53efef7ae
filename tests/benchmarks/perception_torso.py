#!/usr/bin/env python3
"""Torso re-ID benchmark: hf_torso_market_v1, hf_torso_v1 and a plain HSV histogram on MOT15 TUD-Campus person crops.

Data (not in the repo): $HF_ROOT/../shared/data/video/MOT15_TUD-Campus.mp4 and mot15/TUD-Campus/gt/gt.txt.
Exits 0 with a message when they are absent.

Crops: for every ground-truth box taller than 50 px, the pose-induced torso box of the YOLO11n-pose
detection matching it (IoU > 0.5), else a fixed torso region of the gt box (both methods see the same crops); hf_torso_market_v1 embeds the ground-truth body box, as it was trained.
(The Market-1501 benchmark of the models is tests/benchmarks/reid_market.py.)
Identities 1, 3, 5, 7 tune (weights, threshold), 2, 4, 6, 8 test. Protocol per split: queries = every
crop of an identity's first half of its track; gallery = the second halves of all identities of the split
(so query and gallery are at least half a track apart); rank-1 and mAP averaged over queries.
The torso threshold is the cosine similarity at 1 % false accepts on the tuning split's query x gallery pairs.
"""
import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
HF_ROOT = os.environ.get('HF_ROOT', os.path.abspath(os.path.join(HERE, '..', '..')))
DATA = os.path.join(HF_ROOT, '..', 'shared', 'data')
TUNE_IDS, TEST_IDS = (1, 3, 5, 7), (2, 4, 6, 8)


def load_crops(pipe, video, gt_path, min_h=50):
    import cv2
    from hf_perception import geometry as G
    gt = np.loadtxt(gt_path, delimiter=',')
    cap = cv2.VideoCapture(video)
    samples = []   # (id, frame, torso box, frame index into images, body box)
    images = []
    fno = 0
    while True:
        ok, img = cap.read()
        if not ok:
            break
        fno += 1
        images.append(img)
        persons, _ = pipe.detect(img)
        rows = gt[gt[:, 0] == fno]
        for r in rows:
            pid, box = int(r[1]), tuple(float(v) for v in r[2:6])
            if box[3] < min_h:
                continue
            best, bi = 0.0, None
            for p in persons:
                v = G.iou(box, p.bbox)
                if v > best:
                    best, bi = v, p
            torso = bi.torso_bbox if (bi is not None and best > 0.5 and bi.torso_bbox is not None) else None
            if torso is None:
                torso = (box[0] + 0.15 * box[2], box[1] + 0.18 * box[3], 0.7 * box[2], 0.37 * box[3])
            torso = G.clip_box(torso, img.shape[1], img.shape[0])
            if torso is not None:
                samples.append((pid, fno, torso, len(images) - 1, G.clip_box(box, img.shape[1], img.shape[0])))
    return images, samples


def split_query_gallery(samples, ids):
    q, g = [], []
    for pid in ids:
        s = sorted([i for i, x in enumerate(samples) if x[0] == pid], key=lambda i: samples[i][1])
        if len(s) < 2:
            continue
        half = len(s) // 2
        q += s[:half]
        g += s[half:]
    return q, g


def evaluate(emb, samples, q, g):
    Q = np.stack([emb[i] for i in q])
    Gm = np.stack([emb[i] for i in g])
    sim = Q @ Gm.T
    qid = np.array([samples[i][0] for i in q])
    gid = np.array([samples[i][0] for i in g])
    rank1, aps = [], []
    for k in range(len(q)):
        order = np.argsort(-sim[k])
        match = gid[order] == qid[k]
        rank1.append(float(match[0]))
        hits = np.cumsum(match)
        prec = hits / (np.arange(len(match)) + 1)
        aps.append(float((prec * match).sum() / max(1, match.sum())))
    same = sim[qid[:, None] == gid[None, :]]
    diff = sim[qid[:, None] != gid[None, :]]
    return {'rank1': float(np.mean(rank1)), 'mAP': float(np.mean(aps)), 'same': same, 'diff': diff}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--weights', default='', help='comma list of torso_cnn_weight values to sweep (tuning)')
    args = ap.parse_args()
    video = os.path.join(DATA, 'video', 'MOT15_TUD-Campus.mp4')
    gt = os.path.join(DATA, 'mot15', 'TUD-Campus', 'gt', 'gt.txt')
    if not (os.path.isfile(video) and os.path.isfile(gt)):
        print('perception_torso: shared data not found (%s, %s): skipped' % (video, gt))
        return 0
    from hf_perception.pipeline import PerceptionPipeline, TORSO_THRESHOLD
    from hf_perception.torso import DEFAULT_TORSO_MODEL, HsvHistogram, ReidNetEmbedder, TorsoEmbedder
    pipe = PerceptionPipeline({'use_face': False})
    images, samples = load_crops(pipe, video, gt)
    print('perception_torso: %d torso crops of %d identities from %d frames'
          % (len(samples), len(set(s[0] for s in samples)), len(images)))

    def embed_all(embedder):
        k = 4 if getattr(embedder, 'crop_kind', 'torso') == 'body' else 2
        return [embedder.embed(images[s[3]], [s[k]])[0] for s in samples]

    methods = {'hsv_baseline': HsvHistogram(), '%s (body box)' % DEFAULT_TORSO_MODEL: ReidNetEmbedder()}
    weights = [float(w) for w in args.weights.split(',')] if args.weights else [pipe.cfg['torso_cnn_weight']]
    for w in weights:
        methods['hf_torso_v1(cnn_weight=%.2f)' % w] = TorsoEmbedder(cnn_weight=w)
    methods['colour_stripes_only'] = TorsoEmbedder(use_cnn=False)
    tq, tg = split_query_gallery(samples, TUNE_IDS)
    eq, eg = split_query_gallery(samples, TEST_IDS)
    print('%-32s %-22s %-22s %s' % ('method', 'tune ids rank1 / mAP', 'TEST ids rank1 / mAP',
                                     'thr@1%FAR(tune) -> test TAR / FAR'))
    for name, emb in methods.items():
        e = embed_all(emb)
        rt, re_ = evaluate(e, samples, tq, tg), evaluate(e, samples, eq, eg)
        thr = float(np.quantile(rt['diff'], 0.99))
        tar, far = float(np.mean(re_['same'] > thr)), float(np.mean(re_['diff'] > thr))
        print('%-32s %.3f / %.3f          %.3f / %.3f          %.3f -> %.3f / %.3f'
              % (name, rt['rank1'], rt['mAP'], re_['rank1'], re_['mAP'], thr, tar, far))
        if name.startswith('hf_torso_v1'):
            tar, far = float(np.mean(re_['same'] > TORSO_THRESHOLD)), float(np.mean(re_['diff'] > TORSO_THRESHOLD))
            print('%-32s shipped torso threshold %.2f on TEST ids: TAR %.3f FAR %.3f '
                  '(same-id cos median %.3f, different-id median %.3f)'
                  % ('', TORSO_THRESHOLD, tar, far, np.median(re_['same']), np.median(re_['diff'])))
    return 0


if __name__ == '__main__':
    sys.exit(main())
