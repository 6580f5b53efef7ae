#!/usr/bin/env python3
"""Market-1501 re-ID benchmark on the identities the hf_torso_market networks never trained on.

    python3 tests/benchmarks/reid_market.py [--data DIR] [--speed-n 300] [--onnx EXTRA.onnx ...] [--keep DIR]

Data: $HF_ROOT/../shared/data/reid/market1501_train (Market-1501 crops, research use; exits 0 with a message when
absent). The held-out identities: hf_perception.reid_eval.market_split (sorted ids, index % 6 == 3; 108 ids,
1988 crops). Protocol = ../shared/tools/reid_score.py: every crop a query, its gallery every other crop except
the same person in the same camera; cross-camera rank-1 and mAP. The default model's body-crop embeddings are
also written in perceive_images' JSON schema and scored by reid_score.py itself (when present), and its HSV
baseline is run on the same crops: both must agree with our figures.

Crops: `body` = the whole crop; `torso_pose` = the pipeline's pose-induced torso box (YOLO11n-pose on the crop
at pose_input_size 256, geometry.pose_torso_box; crops without one fall back to the fixed box);
`torso_fixed` = geometry.fixed_torso_box (what perceive_images --crops gives hf_torso_v1).
Speed: ms per crop (crop, resize, network, normalisation) with onnxruntime on one thread (intra_op 1), median
over --speed-n crops embedded one at a time: wall time, and the CPU time of the thread (the cost on one core,
which other jobs on a shared machine do not inflate; the goal is checked on it).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
HF_ROOT = os.environ.get('HF_ROOT', os.path.abspath(os.path.join(HERE, '..', '..')))
SHARED = os.environ.get('HF_SHARED', os.path.join(HF_ROOT, '..', 'shared'))   # a worktree elsewhere: set HF_SHARED
GOALS = {'rank1': 0.80, 'mAP': 0.60, 'ms': 5.0}


def ms_per_crop(embedder, images, boxes, n):
    """(wall ms, CPU ms of this thread) per crop, medians. With intra_op 1 onnxruntime runs in the calling
    thread, so the CPU time is the crop's cost on one core even when other jobs share the machine."""
    t, c = [], []
    for im, b in list(zip(images, boxes))[:n]:
        t0, c0 = time.perf_counter(), time.thread_time()
        embedder.embed(im, [b])
        t.append(time.perf_counter() - t0)
        c.append(time.thread_time() - c0)
    k = 5 if len(t) > 10 else 0
    return 1000.0 * float(np.median(t[k:])), 1000.0 * float(np.median(c[k:]))


def reid_score_json(paths, X, out_path):
    """perceive_images --crops schema (only the fields reid_score.py reads beside the embedding)."""
    doc = {'images': [{'path': p, 'persons': [{'torso_embedding': [round(float(v), 6) for v in x]}]}
                      for p, x in zip(paths, X)]}
    with open(out_path, 'w') as f:
        json.dump(doc, f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--data', default=os.path.join(SHARED, 'data', 'reid', 'market1501_train'))
    ap.add_argument('--speed-n', type=int, default=300)
    ap.add_argument('--onnx', action='append', default=[], help='another exported network to score (same I/O)')
    ap.add_argument('--keep', default='', help='folder to keep the JSON / symlink folder written for reid_score.py')
    ap.add_argument('--skip-v1', action='store_true', help='leave out hf_torso_v1 (slow)')
    ap.add_argument('--max-ids', type=int, default=0, help='only the first N held-out identities (a quick look)')
    args = ap.parse_args()
    if not os.path.isdir(args.data):
        print('reid_market: shared data not found (%s): skipped' % args.data)
        return 0
    import cv2
    from hf_perception.geometry import fixed_torso_box
    from hf_perception.models import ModelError
    from hf_perception.pipeline import PerceptionPipeline
    from hf_perception.reid_eval import cross_camera_scores, list_crops, market_split, pose_torso_box_of_crop
    from hf_perception.torso import (DEFAULT_TORSO_MODEL, REID_NETS, TORSO_MODEL_ID, HsvHistogram, ReidNetEmbedder,
                                      TorsoEmbedder)
    _, held = market_split(args.data)
    held = held[:args.max_ids] if args.max_ids else held
    paths = list_crops(args.data, held)
    images = [cv2.imread(p) for p in paths]
    print('reid_market: %d held-out identities, %d crops (%s)' % (len(held), len(paths), args.data))
    try:
        pose = PerceptionPipeline({'pose_input_size': 256, 'use_face': False, 'use_torso': False, 'threads': 2},
                                  where='reid_market')
    except ModelError as err:
        print('reid_market: hf_perception models unavailable (%s): skipped' % err)
        return 0
    t0 = time.time()
    boxes = {'body': [(0.0, 0.0, float(im.shape[1]), float(im.shape[0])) for im in images]}
    boxes['torso_fixed'] = [fixed_torso_box(b) for b in boxes['body']]
    pose_boxes = [pose_torso_box_of_crop(pose, im) for im in images]
    boxes['torso_pose'] = [p if p is not None else f for p, f in zip(pose_boxes, boxes['torso_fixed'])]
    print('reid_market: pose torso boxes for %d of %d crops (%.0f s; the rest use the fixed box)'
          % (sum(b is not None for b in pose_boxes), len(images), time.time() - t0))

    # the default first, then every other shipped re-ID network (older versions stay selectable)
    methods = [(m, lambda m=m: ReidNetEmbedder(m, threads=1))
               for m in [DEFAULT_TORSO_MODEL] + sorted(set(REID_NETS) - {DEFAULT_TORSO_MODEL})]
    for extra in args.onnx:
        methods.append((os.path.basename(extra), lambda e=extra: ReidNetEmbedder(DEFAULT_TORSO_MODEL, e, threads=1)))
    if not args.skip_v1:
        methods.append((TORSO_MODEL_ID, lambda: TorsoEmbedder(threads=1)))
    methods.append(('hsv_hist (torso.HsvHistogram)', HsvHistogram))
    rows, results = [], {}
    for name, make in methods:
        emb = make()
        for kind in ('body', 'torso_pose', 'torso_fixed'):
            t1 = time.time()
            X = np.stack([emb.embed(im, [b])[0] for im, b in zip(images, boxes[kind])])
            sc = cross_camera_scores(paths, X)
            ms = ms_per_crop(emb, images, boxes[kind], args.speed_n)
            results[(name, kind)] = X
            rows.append((name, kind, sc['rank1'], sc['mAP'], ms, sc['queries']))
            print('reid_market: %s on %s: rank-1 %.4f mAP %.4f, %.2f ms/crop wall, %.2f ms CPU (%.0f s)'
                  % (name, kind, sc['rank1'], sc['mAP'], ms[0], ms[1], time.time() - t1), flush=True)

    keep = args.keep or tempfile.mkdtemp(prefix='reid_market_')
    os.makedirs(keep, exist_ok=True)
    ref = os.path.join(SHARED, 'tools', 'reid_score.py')
    ref_rows = []
    if os.path.isfile(ref):
        js = os.path.join(keep, 'heldout_%s_body.json' % DEFAULT_TORSO_MODEL)
        reid_score_json(paths, results[(DEFAULT_TORSO_MODEL, 'body')], js)
        got = json.loads(subprocess.check_output([sys.executable, ref, js]).decode())
        ours = cross_camera_scores(paths, results[(DEFAULT_TORSO_MODEL, 'body')])
        ref_rows.append(('%s body (JSON)' % DEFAULT_TORSO_MODEL, got, ours))
        link = os.path.join(keep, 'heldout_crops')
        for p in paths:   # reid_score.py --hsv reads DIR/*/*.jpg: the held-out identities only
            d = os.path.join(link, os.path.basename(os.path.dirname(p)))
            os.makedirs(d, exist_ok=True)
            if not os.path.exists(os.path.join(d, os.path.basename(p))):
                os.symlink(os.path.abspath(p), os.path.join(d, os.path.basename(p)))
        got = json.loads(subprocess.check_output([sys.executable, ref, '--hsv', link]).decode())
        rows.append(('hsv (reid_score.py --hsv)', 'body', got['rank1'], got['mAP'], None, got['queries']))
    else:
        print('reid_market: %s not found: the reference scorer was not run' % ref)

    print()
    print('Market-1501 held-out identities (%d ids, %d crops), cross-camera (reid_score.py protocol); '
          'ms per crop on one core' % (len(held), len(paths)))
    print('| model | crop | rank-1 | mAP | ms/crop wall (1 thread) | ms/crop CPU | queries |')
    print('|---|---|---|---|---|---|---|')
    for name, kind, r1, m, ms, q in rows:
        print('| %s | %s | %.4f | %.4f | %s | %s | %d |' % (name, kind, r1, m, '-' if ms is None else '%.2f' % ms[0],
                                                     '-' if ms is None else '%.2f' % ms[1], q))
    for name, got, ours in ref_rows:
        agree = abs(got['rank1'] - ours['rank1']) < 1e-3 and abs(got['mAP'] - ours['mAP']) < 1e-3
        print('reid_score.py on %s: rank-1 %.4f mAP %.4f (%d queries) vs ours %.4f / %.4f: %s'
              % (name, got['rank1'], got['mAP'], got['queries'], ours['rank1'], ours['mAP'],
                 'agree' if agree else 'DISAGREE'))
    best = [r for r in rows if r[0] == DEFAULT_TORSO_MODEL and r[1] == 'body'][0]
    print('goals for %s (body): rank-1 %.4f >= %.2f %s, mAP %.4f >= %.2f %s, %.2f ms CPU (%.2f wall) <= %.1f %s'
          % (DEFAULT_TORSO_MODEL, best[2], GOALS['rank1'], 'met' if best[2] >= GOALS['rank1'] else 'NOT met',
             best[3], GOALS['mAP'], 'met' if best[3] >= GOALS['mAP'] else 'NOT met',
             best[4][1], best[4][0], GOALS['ms'], 'met' if best[4][1] <= GOALS['ms'] else 'NOT met'))
    return 0


if __name__ == '__main__':
    sys.exit(main())
