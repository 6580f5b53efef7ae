#!/usr/bin/env python3
"""Face verification benchmark: dlib_resnet_v1 embeddings through the full hf_perception pipeline
(pose -> pose face box -> RetinaFace -> IoU match -> dlib) on $HF_ROOT/../shared/data/faces/<identity>/*.

Every image of an identity folder contributes its largest matched face; all image pairs are compared with the
shipped face threshold (cosine similarity > F = same person). Prints the pair errors and the similarity
margins, plus how many faces the IoU matching assigned in the group photos (_multi_face). Exits 0 when the
shared data is absent.
"""
import glob
import itertools
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
HF_ROOT = os.environ.get('HF_ROOT', os.path.abspath(os.path.join(HERE, '..', '..')))
DATA = os.path.join(HF_ROOT, '..', 'shared', 'data', 'faces')


def main():
    if not os.path.isdir(DATA):
        print('perception_faces: shared data not found (%s): skipped' % DATA)
        return 0
    import cv2
    from hf_perception import geometry as G
    from hf_perception.pipeline import PerceptionPipeline, FACE_THRESHOLD
    pipe = PerceptionPipeline({'use_torso': False})
    embs, missing = [], []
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
            ious += [G.iou(p.face_bbox, pf) for p, pf in faced]
            if ident == '_multi_face':
                print('perception_faces: %-24s persons %d, faces assigned %d' % (os.path.basename(path),
                                                                                len(persons), len(faced)))
                continue
            if not faced:
                missing.append(path)
                continue
            best = max(faced, key=lambda x: x[0].face_bbox[2] * x[0].face_bbox[3])[0]
            embs.append((ident, os.path.basename(path), best.face_embedding))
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
    return 0


if __name__ == '__main__':
    sys.exit(main())
