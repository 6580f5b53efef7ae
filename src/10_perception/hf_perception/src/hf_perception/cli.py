"""perceive_images: run the full pipeline on image files and write JSON.

    launch_scripts/perceive_images.sh --out OUT.json IMAGE...
    launch_scripts/perceive_images.sh --crops --out OUT.json CROP...

--crops: each image is one person's full-body crop (e.g. Market-1501): no detection; one person per image
whose box is the whole image (keypoints all zero, torso box the fixed shoulders-to-hips region), with its
torso embedding and, when a face is found in the crop, the face fields (PerceptionPipeline.process_crop).

Schema: {"thresholds": {"face": F, "torso": T}, "face_model": ..., "torso_model": ...,
"images": [{"path", "width", "height", "error" (only when unreadable), "persons": [{"bbox": [x, y, w, h],
"score", "keypoints": [[x, y, conf] x17], "face_bbox": [x, y, w, h] | null, "face_embedding": [...] | null,
"torso_bbox": [x, y, w, h] | null, "torso_embedding": [...] | null, "viewpoint_deg": v | null}]}]}.
Exit status 0 when every image was read, 1 when some could not be read (they are listed with "error"),
2 on bad arguments or missing/corrupt models.
"""
import argparse
import json
import math
import os
import sys


def _box(b):
    return None if b is None else [round(float(v), 2) for v in b]


def _vec(v):
    return None if v is None else [round(float(x), 6) for x in v]


def person_json(p):
    return {'bbox': _box(p.bbox), 'score': round(float(p.score), 4),
            'keypoints': [[round(float(x), 2), round(float(y), 2), round(float(c), 4)] for x, y, c in p.keypoints],
            'face_bbox': _box(p.face_bbox), 'face_embedding': _vec(p.face_embedding),
            'torso_bbox': _box(p.torso_bbox), 'torso_embedding': _vec(p.torso_embedding),
            'viewpoint_deg': None if not math.isfinite(p.viewpoint_deg) else round(float(p.viewpoint_deg), 1)}


def _bank_mean_thresholds(pipe):
    """What hf_tracking accepts at when comparing to the *mean* of a bank (src/99_bringup/hf_bringup/config/
    hf_tracking.yaml, core/thresholds); `thresholds` above are for one embedding against another."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', '..', '99_bringup',
                        'hf_bringup', 'config', 'hf_tracking.yaml')
    try:
        import yaml
        with open(path) as f:
            table = yaml.safe_load(f)['core']['thresholds']
        return {'face': float(table[pipe.face_model]), 'torso': float(table[pipe.torso_model])}
    except (OSError, KeyError, TypeError, ValueError):
        return None


def main(argv=None):
    ap = argparse.ArgumentParser(prog='perceive_images.sh', description='Run hf_perception on image files.')
    ap.add_argument('--out', required=True, help='output JSON file ("-" = stdout)')
    ap.add_argument('--param', action='append', default=[], metavar='KEY=VALUE',
                    help='pipeline parameter (see docs/hf_perception.md), e.g. pose_input_size=640')
    ap.add_argument('--crops', action='store_true',
                    help="each image is one person's full-body crop: no detection, one person per image")
    ap.add_argument('images', nargs='+', help='PNG/JPG files')
    args = ap.parse_args(argv)
    import cv2
    import yaml
    from hf_common.params import ParamError
    from hf_perception.models import ModelError
    from hf_perception.pipeline import PerceptionPipeline
    cfg = {}
    for kv in args.param:
        if '=' not in kv:
            ap.error('--param needs KEY=VALUE, got %r' % kv)
        k, v = kv.split('=', 1)
        cfg[k.strip()] = yaml.safe_load(v)
    try:
        pipe = PerceptionPipeline(cfg, where='perceive_images')
    except (ParamError, ModelError) as err:
        print('perceive_images: ERROR: %s' % err, file=sys.stderr)
        return 2
    result = {'thresholds': dict(pipe.thresholds), 'face_model': pipe.face_model,
              'torso_model': pipe.torso_model, 'reid_bank_mean_thresholds': _bank_mean_thresholds(pipe),
              'images': []}
    bad = 0
    for path in args.images:
        entry = {'path': path, 'width': 0, 'height': 0, 'persons': []}
        img = cv2.imread(path, cv2.IMREAD_COLOR) if os.path.isfile(path) else None
        if img is None:
            entry['error'] = 'cannot read image (missing file or not a PNG/JPG)'
            print('perceive_images: %s: %s' % (path, entry['error']), file=sys.stderr)
            bad += 1
        else:
            entry['height'], entry['width'] = img.shape[:2]
            frame = pipe.process_crop(img) if args.crops else pipe.process(img, compute_embeddings=True)
            entry['persons'] = [person_json(p) for p in frame.persons]
        result['images'].append(entry)
    text = json.dumps(result)
    if args.out == '-':
        sys.stdout.write(text + '\n')
    else:
        d = os.path.dirname(os.path.abspath(args.out))
        os.makedirs(d, exist_ok=True)
        with open(args.out, 'w') as f:
            f.write(text)
        print('perceive_images: %d image(s), %d person(s) -> %s'
              % (len(args.images), sum(len(e['persons']) for e in result['images']), args.out))
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
