#!/usr/bin/env python3
"""Calibrate the re-id threshold of the dlib face model (dlib_resnet_v1) for hf_tracking's bank-mean protocol.

Uses $HF_ROOT/../shared/data/faces/<identity>/* (photos of public figures from the face_recognition project,
testing only; exits 0 when absent). Faces are found with dlib's HOG detector (largest face per photo),
aligned with the 5-point shape predictor and embedded with dlib's ResNet (face-recognition-models), then
L2-normalised as hf_perception does. hf_tracking compares a candidate with the *mean* of the bank, so:

* genuine: each photo against the mean of the other photos of the same identity (leave-one-out);
* impostor: each photo against the mean of every other identity's photos.

Prints both distributions and the threshold range that separates them; the threshold in
hf_tracking.yaml (`thresholds/dlib_resnet_v1`) is chosen inside that range.
"""
import glob
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
HF_ROOT = os.environ.get('HF_ROOT', os.path.abspath(os.path.join(HERE, '..', '..')))
DATA = os.path.join(HF_ROOT, '..', 'shared', 'data', 'faces')


def main():
    if not os.path.isdir(DATA):
        print('calibrate_face: shared data not found (%s): skipped' % DATA)
        return 0
    import dlib
    import face_recognition_models as frm
    from PIL import Image
    det = dlib.get_frontal_face_detector()
    sp = dlib.shape_predictor(frm.pose_predictor_five_point_model_location())
    rec = dlib.face_recognition_model_v1(frm.face_recognition_model_location())
    embs = {}
    for ident in sorted(os.listdir(DATA)):
        d = os.path.join(DATA, ident)
        if not os.path.isdir(d) or ident.startswith('_'):
            continue
        for path in sorted(glob.glob(os.path.join(d, '*'))):
            try:
                img = np.asarray(Image.open(path).convert('RGB'))
            except OSError:
                continue
            scale = 1.0
            if max(img.shape[:2]) > 1200:
                scale = 1200.0 / max(img.shape[:2])
                img = np.asarray(Image.fromarray(img).resize((int(img.shape[1] * scale), int(img.shape[0] * scale))))
            faces = det(img, 1)
            if not faces:
                print('  no face found in %s' % os.path.relpath(path, DATA))
                continue
            f = max(faces, key=lambda r: r.width() * r.height())
            v = np.asarray(rec.compute_face_descriptor(img, sp(img, f)), np.float32)
            embs.setdefault(ident, []).append(v / np.linalg.norm(v))
    ids = [i for i in embs if len(embs[i]) >= 2]
    genuine, impostor = [], []
    for i in ids:
        E = np.array(embs[i])
        for k in range(len(E)):
            m = np.delete(E, k, axis=0).mean(axis=0)
            genuine.append(float(E[k] @ (m / np.linalg.norm(m))))
        for j in embs:
            if j == i:
                continue
            m = np.array(embs[j]).mean(axis=0)
            impostor += [float(e @ (m / np.linalg.norm(m))) for e in E]
    genuine, impostor = np.array(genuine), np.array(impostor)
    print('dlib_resnet_v1, bank-mean protocol: %d identities, %d photos' % (len(ids), sum(len(embs[i]) for i in ids)))
    print('  genuine  cos to own mean:   n=%3d min %.3f p10 %.3f median %.3f' % (
        len(genuine), genuine.min(), np.percentile(genuine, 10), np.median(genuine)))
    print('  impostor cos to other mean: n=%3d max %.3f p90 %.3f median %.3f' % (
        len(impostor), impostor.max(), np.percentile(impostor, 90), np.median(impostor)))
    lo, hi = impostor.max(), genuine.min()
    if lo < hi:
        print('  separable: any threshold in (%.3f, %.3f); midpoint %.3f' % (lo, hi, (lo + hi) / 2))
    else:
        print('  NOT separable: %d genuine below / %d impostor above the midpoint'
              % (np.sum(genuine < (lo + hi) / 2), np.sum(impostor > (lo + hi) / 2)))
    for th in (0.75, 0.8, 0.85, 0.9):
        print('  threshold %.2f: false reject %.1f %%, false accept %.1f %%' % (
            th, 100 * np.mean(genuine < th), 100 * np.mean(impostor >= th)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
