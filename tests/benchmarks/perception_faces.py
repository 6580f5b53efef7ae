#!/usr/bin/env python3
"""Face verification benchmark: dlib_resnet_v1 embeddings through the full hf_perception pipeline
(pose -> pose face box -> RetinaFace -> IoU match -> dlib) on $HF_ROOT/../shared/data/faces/<identity>/*.

Every image of an identity folder contributes its largest matched face; all image pairs are compared with the
shipped face threshold (cosine similarity > F = same person). Prints the pair errors and the similarity
margins, plus how many faces the IoU matching assigned in the group photos (_multi_face). Exits 0 when the
shared data is absent.

    tests/benchmarks/perception_faces.py [--sizes 40,28,20,16,12]

--sizes: also each identity image scaled so its face is N px (as a far person's face reaches the camera),
RetinaFace on the upscaled head crop (face_crop_scale, face_crop_size) and the dlib embedding of what it finds:
the pair errors per face size (what min_face_size rests on).
"""
import glob
import itertools
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
HF_ROOT = os.environ.get('HF_ROOT', os.path.abspath(os.path.join(HERE, '..', '..')))
DATA = os.path.join(HF_ROOT, '..', 'shared', 'data', 'faces')


def size_sweep(pipe, items, sizes, threshold):
    """items: (identity, image, face box at full size)."""
    import cv2
    for n in sizes:
        embs = []
        for ident, img, b in items:
            s = n / min(b[2], b[3])
            small = cv2.resize(img, None, fx=s, fy=s, interpolation=cv2.INTER_AREA)
            bb = tuple(v * s for v in b)
            crop = (bb[0] - bb[2] / 2, bb[1] - bb[3] / 2, 2 * bb[2], 2 * bb[3])
            found = pipe.face_detector.detect(small, [crop])
            if found:
                fb = max(found, key=lambda f: f[1])[0]
                embs.append((ident, pipe.face_embedder.embed(cv2.cvtColor(small, cv2.COLOR_BGR2RGB), [fb])[0]))
        same, diff = [], []
        for (ia, ea), (ib, eb) in itertools.combinations(embs, 2):
            (same if ia == ib else diff).append(float(ea @ eb))
        same, diff = np.array(same), np.array(diff)
        print('perception_faces: face %3d px: %d/%d faces found; same pairs %d, accepted %.2f (min cos %.3f); '
              'different pairs %d, accepted %.2f (max cos %.3f)'
              % (n, len(embs), len(items), len(same), np.mean(same > threshold), same.min(), len(diff),
                 np.mean(diff > threshold), diff.max()))


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--sizes', default='', help='comma-separated face sizes (px) for the size sweep')
    a = ap.parse_args(argv)
    if not os.path.isdir(DATA):
        print('perception_faces: shared data not found (%s): skipped' % DATA)
        return 0
    import cv2
    from hf_common.geometry import iou
    from hf_perception.pipeline import PerceptionPipeline, FACE_THRESHOLD
    pipe = PerceptionPipeline({'use_torso': False})
    embs, missing, items = [], [], []
    ious = []
    for ident in sorted(os.listdir(DATA)):
        d = os.path.join(DATA, ident)
        if not os.path.isdir(d):
            continue
        for path in sorted(glob.glob(os.path.join(d, '*'))):
            img = cv2.imread(path, cv2.IMREAD_COLOR)
            if img is None:
                continue
            persons, pose_faces = pipe.detect(img)
            pipe.faces(img, persons, pose_faces)
            pipe.embed(img, persons)
            faced = [(p, pf) for p, pf in zip(persons, pose_faces) if p.face_embedding is not None]
            ious += [iou(p.face_bbox, pf) for p, pf in faced]
            if ident == '_multi_face':
                print('perception_faces: %-24s persons %d, faces assigned %d' % (os.path.basename(path),
                                                                                len(persons), len(faced)))
                continue
            if not faced:
                missing.append(path)
                continue
            best = max(faced, key=lambda x: x[0].face_bbox[2] * x[0].face_bbox[3])[0]
            embs.append((ident, os.path.basename(path), best.face_embedding))
            items.append((ident, img, best.face_bbox))
    same, diff, errors = [], [], []
    for (ia, na, ea), (ib, nb, eb) in itertools.combinations(embs, 2):
        s = float(ea @ eb)
        (same if ia == ib else diff).append(s)
        if (s > FACE_THRESHOLD) != (ia == ib):
            errors.append('%s/%s vs %s/%s: cos %.3f' % (ia, na, ib, nb, s))
    print('perception_faces: %d identity images embedded, %d without a matched face %s'
          % (len(embs), len(missing), [os.path.basename(m) for m in missing]))
    print('perception_faces: matched face IoU with the pose face box: min %.2f median %.2f max %.2f'
          % (min(ious), float(np.median(ious)), max(ious)))
    print('perception_faces: threshold %.2f: %d same pairs (min cos %.3f), %d different pairs (max cos %.3f), '
          '%d errors' % (FACE_THRESHOLD, len(same), min(same), len(diff), max(diff), len(errors)))
    for e in errors:
        print('  error: ' + e)
    if a.sizes:
        size_sweep(pipe, items, [int(v) for v in a.sizes.split(',')], FACE_THRESHOLD)
    return 0


if __name__ == '__main__':
    sys.exit(main())
