#!/usr/bin/env python3
"""The real perception pipeline on hf_sim's rendered people, scored against the renderer's ground truth.

    tests/benchmarks/sim_perception_benchmark.py [--reps N] [--out DIR] [--seed S]

One person at a time in a 24 x 20 m hall (ROOM), robot at (2, 10) facing +x; every shipped
identity (hf_sim/people_assets, 8) in turn; distances 1-8 m (1 m steps), 3 bearings per camera (fisheye
-50/0/+50 deg, rgbd -22/0/+22 deg), the true body yaw to the camera at every 45-degree bin centre +-15 deg
(seeded jitter), half of the samples standing, half in a random key pose of the walk cycle. Per sample the
frame is rendered (hf_sim.render.Renderer) and run through hf_perception.pipeline.PerceptionPipeline
(YOLO11n-pose, RetinaFace on the pose face box, dlib face and torso embeddings), as the perception node does.

Prints (tables in markdown):
* detection recall (IoU >= 0.5 with the true box = the projected posed mesh) per camera x yaw bin and per
  camera x distance;
* viewpoint: hf_tracking.viewpoint.viewpoint() of the matched detection against the true yaw: exact bin
  accuracy, within one bin, undecided (NaN) share, per camera and per true bin;
* face detection rate (a face box assigned to the matched person) per true yaw bin, at <= 4 m;
* torso re-ID rank-1 among the identities: gallery = per identity the mean torso embedding of the rgbd
  samples at 1.5-3 m (all yaws, like a 360-degree registration), queries = every matched detection of the
  other distances; the look-alike pair (identities 0 and 1: same clothes, other faces) by face and torso.
Needs hf_perception's models (HF_MODEL_DIR); says so and exits 0 without them. No /work/shared data.
"""
import argparse
import math
import os
import pickle
import sys
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
os.environ.setdefault('OMP_NUM_THREADS', '1')
os.environ.setdefault('MUJOCO_GL', 'egl')
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

from sim_benchmark import iou  # noqa: E402

# big enough that a person 8 m away at +-50 deg stands inside (sim_benchmark's 16 x 10 m room is not)
ROOM = """name: perception_room
description: 24 x 20 m hall for the perception-on-renders benchmark (furniture along the walls)
bounds: [0, 0, 24, 20]
walls:
  - {from: [0, 0], to: [24, 0]}
  - {from: [24, 0], to: [24, 20]}
  - {from: [24, 20], to: [0, 20]}
  - {from: [0, 20], to: [0, 0]}
obstacles:
  - {type: cabinet, center: [23.6, 6.0], size: [0.5, 1.6]}
  - {type: cabinet, center: [23.6, 14.0], size: [0.5, 1.6]}
  - {type: desk, center: [12.0, 19.4], size: [1.6, 0.8]}
  - {type: desk, center: [6.0, 0.6], size: [1.6, 0.8]}
  - {type: shelf, center: [16.0, 19.7], size: [2.0, 0.4]}
markers: {A: [3, 10], B: [8, 10]}
start: {robot: [[2.0, 10.0, 0]], interferers: [[20, 18, 180]]}
"""
ROBOT_XY = (2.0, 10.0)
BINS = ('front', 'front_left', 'left', 'back_left', 'back', 'back_right', 'right', 'front_right')
BEARINGS = {'fisheye': (-50.0, 0.0, 50.0), 'rgbd': (-22.0, 0.0, 22.0)}
DISTANCES = tuple(float(d) for d in range(1, 9))


def true_bin(yaw_deg):
    from hf_tracking.viewpoint import viewpoint_bin
    return viewpoint_bin(yaw_deg)


BRINGUP_YAML = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'src', '99_bringup', 'hf_bringup',
                            'config', 'hf_perception.yaml')


def node_config(cam_name):
    """The pipeline keys of the perception node of that camera (hf_bringup/config/hf_perception.yaml), so
    the benchmark scores what the robot runs (e.g. the fisheye's far_roi pass)."""
    import yaml
    from hf_perception.pipeline import SCHEMA
    with open(BRINGUP_YAML) as f:
        node = (yaml.safe_load(f) or {}).get('perception_%s' % cam_name, {})
    return {k: v for k, v in node.items() if k in SCHEMA}


def camera_model(cam):
    from hf_perception.camera import CameraModel
    K = [cam.fx, 0.0, cam.cx, 0.0, cam.fy, cam.cy, 0.0, 0.0, 1.0]
    if cam.model == 'equidistant':
        return CameraModel.from_info(cam.width, cam.height, K, [0.0] * 4, 'equidistant')
    return CameraModel.from_info(cam.width, cam.height, K, [0.0] * 5, 'plumb_bob')


def collect(reps, seed, out_dir, progress=True):
    import cv2
    from hf_perception.pipeline import PerceptionPipeline
    from hf_sim.bodies import BodyAssets
    from hf_sim.people import Person
    from hf_sim.render import Renderer
    from hf_sim.robot import load_robot_config
    from hf_sim.sensors import load_cameras
    from hf_sim.world import parse_world
    from hf_tracking.viewpoint import viewpoint
    pipes = {c: PerceptionPipeline(node_config(c), where='perception_%s' % c) for c in ('fisheye', 'rgbd')}
    assets = BodyAssets.get()
    n_id = len(assets.identities)
    cfg = load_robot_config()
    cams = load_cameras(cfg)
    models = {c: camera_model(cams[c]) for c in cams}
    world = parse_world(ROOM, 'recall_room')
    rng = np.random.default_rng(seed)
    heights = [assets.identities[k]['height'] for k in range(n_id)]
    people = [Person('p%d' % k, 'target' if k == 0 else 'interferer', k, np.array([-50.0 - 2 * k, -50.0]), 0.0,
                     height=heights[k]) for k in range(n_id)]
    rend = Renderer(world, people, cfg, cams, seed=0, lidar=False)
    T = np.eye(4)
    T[:2, 3] = ROBOT_XY
    samples = []
    jobs = [(cam, d, b, yb, r) for r in range(reps) for cam in ('fisheye', 'rgbd') for d in DISTANCES
            for b in BEARINGS[cam] for yb in range(8)]
    t0 = time.time()
    saved = 0
    for j, (cam_name, dist, bear, yb, rep) in enumerate(jobs):
        who = int(rng.integers(n_id)) if rep > 0 else (j // 8) % n_id
        who = (who + yb) % n_id                      # every identity at every yaw bin
        for k, p in enumerate(people):
            p.pos = np.array([-50.0 - 2 * k, -50.0])
            p.vel = np.zeros(2)
        p = people[who]
        ang = math.radians(bear)
        T_cam = T @ cams[cam_name].T_base_cam
        cx, cy = T_cam[0, 3], T_cam[1, 3]
        p.pos = np.array([cx + dist * math.cos(ang), cy + dist * math.sin(ang)])
        face_cam = math.atan2(cy - p.pos[1], cx - p.pos[0])
        yaw_t = yb * 45.0 + float(rng.uniform(-15, 15))          # hf_tracking convention (+ = left side)
        p.yaw = face_cam - math.radians(yaw_t)
        walking = bool(rng.integers(2))
        rend.gait.phase[who] = float(rng.uniform()) if walking else 0.0
        rend.gait.last[who] = p.pos.copy()
        p.vel = np.array([1.3, 0.0]) if walking else np.zeros(2)
        img = rend.render_cameras(T, people, [cam_name], 0.0)[cam_name]
        truth = img['truth'][who]
        if truth['box'] is None:
            continue
        bgr = np.ascontiguousarray(img['rgb'][:, :, ::-1])
        pipe = pipes[cam_name]
        # as the perception node calls it: the rgbd with its registered depth, the fisheye with its pose
        frame = pipe.process(bgr, camera=cam_name, compute_embeddings=True, depth_m=img.get('depth'),
                             camera_model=models[cam_name], cam_to_base=cams[cam_name].T_base_cam)
        # published low-score detections (low_score_threshold) only extend existing tracks: not counted
        thr = pipe.cfg['person_score_threshold']
        best, best_iou = None, 0.0
        for q in frame.persons:
            o = iou(q.bbox, truth['box']) if q.score >= thr else 0.0
            if o > best_iou:
                best, best_iou = q, o
        s = dict(camera=cam_name, distance=dist, bearing=bear, identity=who, walking=walking,
                 yaw=truth['yaw_deg'], bin=true_bin(truth['yaw_deg']), hit=best_iou >= 0.5,
                 false=sum(1 for q in frame.persons if q.score >= thr and iou(q.bbox, truth['box']) < 0.3),
                 detect_ms=1000.0 * pipe.timings['detect'])
        if s['hit']:
            s['vp'] = viewpoint(best)
            s['kps'] = best.keypoints
            s['person'] = best
            s['vp_perception'] = best.viewpoint_deg
            s['face'] = best.face_bbox is not None
            s['face_emb'] = best.face_embedding
            s['torso_emb'] = best.torso_embedding
        samples.append(s)
        if out_dir and saved < 24 and bear == 0.0 and dist in (2.0, 5.0) and rep == 0:
            vis = bgr.copy()
            x, y, w, h = [int(round(v)) for v in truth['box']]
            cv2.rectangle(vis, (x, y), (x + w, y + h), (0, 0, 255), 1)
            for q in frame.persons:
                x, y, w, h = [int(round(v)) for v in q.bbox]
                cv2.rectangle(vis, (x, y), (x + w, y + h), (0, 255, 0), 2)
                if q.face_bbox is not None:
                    x, y, w, h = [int(round(v)) for v in q.face_bbox]
                    cv2.rectangle(vis, (x, y), (x + w, y + h), (255, 0, 255), 2)
            cv2.imwrite(os.path.join(out_dir, 'perception_%s_id%d_%.0fm_yaw%+04.0f.png'
                                     % (cam_name, who, dist, truth['yaw_deg'])), vis)
            saved += 1
        if progress and (j + 1) % 100 == 0:
            print('  %d/%d samples (%.0f s)' % (j + 1, len(jobs), time.time() - t0), flush=True)
    rend.close()
    return samples


def _rate(xs):
    return (sum(xs) / len(xs), len(xs)) if xs else (float('nan'), 0)


def _cell(xs):
    r, n = _rate(xs)
    return '-' if not n else '%.2f (%d)' % (r, n)


def report(samples):
    out = []
    p = out.append
    p('\n### Detection recall (IoU >= 0.5 with the true box), by true yaw bin, 1-8 m\n')
    p('| camera | ' + ' | '.join(BINS) + ' | all |')
    p('|---' * 10 + '|')
    for cam in ('fisheye', 'rgbd'):
        row = [[s['hit'] for s in samples if s['camera'] == cam and s['bin'] == b] for b in range(8)]
        p('| %s | ' % cam + ' | '.join(_cell(r) for r in row) + ' | %s |' % _cell(sum(row, [])))
    p('\n### Detection recall by distance (all yaws)\n')
    p('| camera | ' + ' | '.join('%.0f m' % d for d in DISTANCES) + ' | false detections / image |')
    p('|---' * 10 + '|')
    for cam in ('fisheye', 'rgbd'):
        row = [[s['hit'] for s in samples if s['camera'] == cam and s['distance'] == d] for d in DISTANCES]
        fp = [s['false'] for s in samples if s['camera'] == cam]
        p('| %s | ' % cam + ' | '.join(_cell(r) for r in row) + ' | %.3f |' % (np.mean(fp) if fp else float('nan')))
    p('\ndetection stage (hf_perception PerceptionPipeline.timings[\'detect\'], this machine): '
      + ', '.join('%s median %.0f ms/frame' % (cam, np.median([s['detect_ms'] for s in samples if s['camera'] == cam]))
                  for cam in ('fisheye', 'rgbd') if any(s['camera'] == cam and 'detect_ms' in s for s in samples)))
    p('\n### Viewpoint bin (hf_tracking.viewpoint.viewpoint of the matched detection) vs the true yaw\n')
    from hf_tracking.viewpoint import FrontalRatio, viewpoint
    # self-calibrated: each identity's frontal shoulder ratio per camera from its own samples (all yaws, as
    # in a 360-degree registration; hf_tracking's registration does this with the samples seen so far)
    ratio = {}
    for s in samples:
        if s['hit']:
            ratio.setdefault((s['identity'], s['camera']), FrontalRatio()).add(s['kps'])
    for s in samples:
        if s['hit']:
            fr = ratio[(s['identity'], s['camera'])]
            s['vp_cal'] = viewpoint(s['person'], frontal_ratio=fr.value, hip_ratio=fr.hip_value)
    p('| estimate | camera | true bin | n | exact | within one bin | undecided |')
    p('|---|---|---|---|---|---|---|')
    rows = [('both', b) for b in range(8)] + [('fisheye', 'all'), ('rgbd', 'all'), ('both', 'all')]
    for key, label in (('vp', 'viewpoint(p)'), ('vp_cal', 'viewpoint(p, frontal_ratio, hip_ratio)')):
        for cam, b in rows:
            row_stats(p, samples, key, label, cam, b)
    return out


def row_stats(p, samples, key, label, cam, b):
    from hf_tracking.viewpoint import viewpoint_bin
    ss = [s for s in samples if s['hit'] and cam in ('both', s['camera']) and b in ('all', s['bin'])]
    if ss:
        est = [viewpoint_bin(s[key]) for s in ss]
        exact = [e == s['bin'] for e, s in zip(est, ss)]
        near = [e >= 0 and min((e - s['bin']) % 8, (s['bin'] - e) % 8) <= 1 for e, s in zip(est, ss)]
        p('| %s | %s | %s | %d | %.2f | %.2f | %.2f |' % (label, cam, BINS[b] if b != 'all' else 'all', len(ss),
                                                        np.mean(exact), np.mean(near), np.mean([e < 0 for e in est])))


def face_tables(p, samples):
    p('\n### Face detection rate (face box assigned to the matched person), by true yaw bin, <= 4 m\n')
    p('| camera | ' + ' | '.join(BINS) + ' |')
    p('|---' * 9 + '|')
    for cam in ('fisheye', 'rgbd'):
        row = [[s['face'] for s in samples if s['hit'] and s['camera'] == cam and s['bin'] == b and s['distance'] <= 4]
               for b in range(8)]
        p('| %s | ' % cam + ' | '.join(_cell(r) for r in row) + ' |')
    p('\n### Face detection rate by distance (true |yaw| <= 22.5 deg)\n')
    p('| camera | ' + ' | '.join('%.0f m' % d for d in DISTANCES) + ' |')
    p('|---' * 9 + '|')
    for cam in ('fisheye', 'rgbd'):
        row = [[s['face'] for s in samples if s['hit'] and s['camera'] == cam and s['bin'] == 0 and s['distance'] == d]
               for d in DISTANCES]
        p('| %s | ' % cam + ' | '.join(_cell(r) for r in row) + ' |')


def report_all(samples):
    out = report(samples)
    face_tables(out.append, samples)
    out += reid(samples)
    return '\n'.join(out)


def _unit(v):
    return v / max(np.linalg.norm(v), 1e-9)


def reid(samples):
    out = []
    p = out.append
    gal = lambda s: s['camera'] == 'rgbd' and s['distance'] in (2.0, 3.0)  # noqa: E731
    for model in ('torso', 'face'):
        key = model + '_emb'
        g = {}
        for s in samples:
            if s['hit'] and gal(s) and s.get(key) is not None:
                g.setdefault(s['identity'], []).append(np.asarray(s[key], float))
        ids = sorted(g)
        if len(ids) < 2:
            p('\n%s re-ID: too few gallery samples' % model)
            continue
        G = np.stack([_unit(np.mean(g[i], 0)) for i in ids])
        rows = {}
        pair = []
        for s in samples:
            if not s['hit'] or gal(s) or s.get(key) is None:
                continue
            sim = G @ _unit(np.asarray(s[key], float))
            top = ids[int(np.argmax(sim))]
            rows.setdefault((s['camera'], s['distance'] <= 4), []).append(top == s['identity'])
            if s['identity'] in (0, 1) and 0 in ids and 1 in ids:
                own, other = sim[ids.index(s['identity'])], sim[ids.index(1 - s['identity'])]
                pair.append(own > other)
        p('\n### %s re-ID rank-1 among %d identities (gallery: rgbd 2-3 m, all yaws; %s)\n'
          % (model.capitalize(), len(ids), 'queries: all other matched detections'))
        p('| camera | 1-4 m | 5-8 m | all |')
        p('|---|---|---|---|')
        for cam in ('fisheye', 'rgbd'):
            a, b = rows.get((cam, True), []), rows.get((cam, False), [])
            p('| %s | %s | %s | %s |' % (cam, _cell(a), _cell(b), _cell(a + b)))
        allr = sum(rows.values(), [])
        p('all: %s' % _cell(allr))
        if pair:
            p('look-alike pair (0, 1): own identity more similar than the twin in %s of their queries' % _cell(pair))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--reps', type=int, default=1, help='repetitions of the sweep (384 samples each)')
    ap.add_argument('--seed', type=int, default=24)
    ap.add_argument('--report-only', action='store_true', help='tables from the samples of the last run (OUT/samples.pkl)')
    ap.add_argument('--out', default=os.path.join(os.environ.get('HF_ROOT', '.'), 'build', 'hf_sim_perception'))
    a = ap.parse_args(argv)
    try:
        from hf_perception.models import model_dir
        model_dir()
        from hf_perception.pipeline import PerceptionPipeline
        PerceptionPipeline({})
    except Exception as err:  # noqa: BLE001 - models not prepared: report and skip
        print('sim_perception_benchmark: skipped, hf_perception models missing (%s)' % err)
        return 0
    os.makedirs(a.out, exist_ok=True)
    print('hf_sim perception-on-renders benchmark (machine: %d CPUs, load %.2f), %d rep(s), seed %d'
          % (os.cpu_count(), os.getloadavg()[0], a.reps, a.seed))
    t0 = time.time()
    cache = os.path.join(a.out, 'samples.pkl')
    if a.report_only:
        with open(cache, 'rb') as f:
            samples = pickle.load(f)
    else:
        samples = collect(a.reps, a.seed, a.out)
        with open(cache, 'wb') as f:
            pickle.dump(samples, f)
    print('%d samples in %.0f s' % (len(samples), time.time() - t0))
    print(report_all(samples))
    print('\nPNGs (red: true box, green: detections, magenta: faces): %s' % a.out)
    return 0


if __name__ == '__main__':
    sys.exit(main())
