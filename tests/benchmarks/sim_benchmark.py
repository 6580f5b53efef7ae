#!/usr/bin/env python3
"""hf_sim benchmark: real-time factors (sensor / rendered mode), rendered frames with the real detector's
boxes, and the detector's recall on rendered people at 1-6 m
(tests/benchmarks/sim_perception_benchmark.py: recall / viewpoint / faces / re-ID by yaw bin at 1-8 m). No /work/shared data is needed.

    tests/benchmarks/sim_benchmark.py [--out DIR] [--sensor-trials N] [--render-seconds S] [--skip-recall]

Real-time factor = simulated seconds / wall seconds of Simulation.step() only (no ROS), measured with
OPENBLAS/OMP threads = 1 (set them for the evaluation as well). Recall needs hf_perception's YOLO11n-pose
ONNX model (HF_MODEL_DIR, made by launch_scripts/setup.sh); without it that part is skipped.
"""
import argparse
import math
import os
import sys
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
os.environ.setdefault('OMP_NUM_THREADS', '1')
os.environ.setdefault('MUJOCO_GL', 'egl')

import numpy as np  # noqa: E402

from hf_sim.simulation import Simulation  # noqa: E402
from hf_sim.world import list_worlds, load_world, parse_world  # noqa: E402

ROOM = """name: recall_room
description: 16 x 10 m office room for the recall measurement (furniture along the walls)
bounds: [0, 0, 16, 10]
walls:
  - {from: [0, 0], to: [16, 0]}
  - {from: [16, 0], to: [16, 10]}
  - {from: [16, 10], to: [0, 10]}
  - {from: [0, 10], to: [0, 0]}
obstacles:
  - {type: cabinet, center: [15.6, 2.0], size: [0.5, 1.6]}
  - {type: cabinet, center: [15.6, 8.0], size: [0.5, 1.6]}
  - {type: desk, center: [10.0, 9.4], size: [1.6, 0.8]}
  - {type: chair, center: [10.0, 8.7], size: [0.5, 0.5]}
  - {type: desk, center: [4.0, 0.6], size: [1.6, 0.8]}
  - {type: pillar, center: [12.0, 1.2], radius: 0.25}
  - {type: shelf, center: [6.0, 9.7], size: [2.0, 0.4]}
markers: {A: [3, 5], B: [8, 5]}
start: {robot: [[1.0, 5.0, 0]], interferers: [[14, 9, 180]]}
"""


def sensor_rtf(trials):
    worlds = list_worlds()
    sims, wall, cpu = 0.0, 0.0, 0.0
    for k in range(trials):
        sim = Simulation(load_world(worlds[k % len(worlds)]), seed=k,
                         scenario={'condition': 'markers' if k % 2 == 0 else 'courses'})
        sim.need_embeddings = True      # worst case: embeddings whenever the 8 Hz budget allows
        t0, c0 = time.perf_counter(), time.process_time()
        while sim.phase != 'done':
            # a crude follower keeps the robot moving like in a trial
            tg = sim.people[0]
            rx, ry, ryaw = sim.robot.pose
            err = math.atan2(tg.pos[1] - ry, tg.pos[0] - rx) - ryaw
            err = math.atan2(math.sin(err), math.cos(err))
            d = math.hypot(tg.pos[1] - ry, tg.pos[0] - rx)
            go = sim.phase == 'walking'
            sim.step(float(np.clip(d - 1.4, 0, 1.2)) * max(0.0, math.cos(err)) if go else 0.0,
                     float(np.clip(2 * err, -1.5, 1.5)) if go else 0.0)
        wall += time.perf_counter() - t0
        cpu += time.process_time() - c0
        sims += sim.t
    return sims, wall, cpu


def rendered_rtf(seconds):
    sim = Simulation(load_world('office_a'), seed=1, mode='rendered')
    sim.step(0.0, 0.0)          # first frame compiles shaders
    t0, c0 = time.perf_counter(), time.process_time()
    s0 = sim.t
    frames = {'fisheye': 0, 'rgbd': 0}
    scans = 0
    last = None
    while sim.t - s0 < seconds:
        obs = sim.step(0.0, 0.0)
        for c in obs.images:
            frames[c] += 1
        scans += obs.lidar_points is not None
        if obs.images:
            last = obs
    wall = time.perf_counter() - t0
    cpu = time.process_time() - c0
    sim.close()
    return sim.t - s0, wall, cpu, frames, scans


def iou(a, b):
    ax1, ay1, bx1, by1 = a[0] + a[2], a[1] + a[3], b[0] + b[2], b[1] + b[3]
    iw = max(0.0, min(ax1, bx1) - max(a[0], b[0]))
    ih = max(0.0, min(ay1, by1) - max(a[1], b[1]))
    inter = iw * ih
    return inter / (a[2] * a[3] + b[2] * b[3] - inter + 1e-9)


def recall(out_dir):
    import cv2
    from hf_perception.detector import PoseDetector
    from hf_sim import render
    from hf_sim.people import Person
    from hf_sim.robot import load_robot_config
    from hf_sim.sensors import load_cameras
    det = PoseDetector()
    cfg = load_robot_config()
    cams = load_cameras(cfg)
    world = parse_world(ROOM, 'recall_room')
    people = [Person('target', 'target', 0, np.array([3.0, 5.0]), math.pi, height=1.76),
              Person('interferer', 'interferer', 1, np.array([3.0, 5.0]), math.pi, height=1.76)]
    rend = render.Renderer(world, people, cfg, cams, seed=0, lidar=False)
    T = np.eye(4)
    T[:2, 3] = (1.0, 5.0)
    far = np.array([-50.0, -50.0])
    stats = {}       # (camera, distance) -> [hits, n]
    view_stats = {}
    saved = []
    bearings = {'fisheye': (-50.0, 0.0, 50.0), 'rgbd': (-22.0, 0.0, 22.0)}
    for cam_name in ('fisheye', 'rgbd'):
        cam = cams[cam_name]
        for dist in np.arange(1.0, 6.01, 0.5):
            for b in bearings[cam_name]:
                for yaw_rel in (0.0, 90.0, 180.0, 270.0):
                    for who in (0, 1):
                        p = people[who]
                        other = people[1 - who]
                        other.pos = far.copy()
                        ang = math.radians(b)
                        p.pos = np.array([1.0 + dist * math.cos(ang), 5.0 + dist * math.sin(ang)])
                        face_cam = math.atan2(5.0 - p.pos[1], 1.0 - p.pos[0])
                        p.yaw = face_cam + math.radians(yaw_rel)
                        vp = math.degrees(math.atan2(math.sin(p.yaw - face_cam), math.cos(p.yaw - face_cam)))
                        view = 'front' if abs(vp) < 50 else 'back' if abs(vp) > 130 else 'side'
                        imgs = rend.render_cameras(T, people, [cam_name], 0.0)
                        rgb = imgs[cam_name]['rgb']
                        tb = imgs[cam_name]['truth'][who]['box']        # projected posed mesh
                        if tb is None:
                            continue
                        bgr = np.ascontiguousarray(rgb[:, :, ::-1])
                        dets = det.detect(bgr)
                        hit = any(iou(d.bbox, tb) >= 0.5 for d in dets)
                        fp = sum(1 for d in dets if iou(d.bbox, tb) < 0.3)
                        stats.setdefault(('fp', cam_name), [0, 0])
                        stats[('fp', cam_name)][0] += fp
                        stats[('fp', cam_name)][1] += 1
                        key = (cam_name, float(dist))
                        stats.setdefault(key, [0, 0])
                        stats[key][0] += hit
                        stats[key][1] += 1
                        vk = (cam_name, view)
                        view_stats.setdefault(vk, [0, 0])
                        view_stats[vk][0] += hit
                        view_stats[vk][1] += 1
                        if b == 0.0 and who == 0 and dist in (2.0, 4.0) and yaw_rel in (0.0, 180.0) or \
                                (b != 0.0 and who == 1 and dist == 3.0 and yaw_rel == 90.0):
                            vis = bgr.copy()
                            cv2.rectangle(vis, (int(tb[0]), int(tb[1])), (int(tb[0] + tb[2]), int(tb[1] + tb[3])),
                                          (0, 0, 255), 1)
                            for d in dets:
                                x, y, w, h = [int(round(v)) for v in d.bbox]
                                cv2.rectangle(vis, (x, y), (x + w, y + h), (0, 255, 0), 2)
                                cv2.putText(vis, '%.2f' % d.score, (x, max(12, y - 4)), cv2.FONT_HERSHEY_SIMPLEX, 0.5,
                                            (0, 255, 0), 1)
                                for kx, ky, kc in d.keypoints:
                                    if kc > 0.5:
                                        cv2.circle(vis, (int(kx), int(ky)), 2, (255, 255, 0), -1)
                            name = os.path.join(out_dir, 'rendered_%s_%s_%.0fm_b%+.0f_yaw%.0f.png'
                                                % (cam_name, p.name, dist, b, yaw_rel))
                            cv2.imwrite(name, vis)
                            saved.append(name)
    rend.close()
    return stats, view_stats, saved


def scene_pngs(out_dir):
    """Frames of a running trial (both people in view when possible) with the detector's boxes."""
    import cv2
    from hf_perception.detector import PoseDetector
    det = PoseDetector()
    sim = Simulation(load_world('office_a'), seed=3, mode='rendered', scenario={'condition': 'markers'})
    saved = []
    shots = []
    while sim.t < 90.0 and len(shots) < 2:
        tg = sim.people[0]
        rx, ry, ryaw = sim.robot.pose
        err = math.atan2(tg.pos[1] - ry, tg.pos[0] - rx) - ryaw
        err = math.atan2(math.sin(err), math.cos(err))
        d = math.hypot(tg.pos[1] - ry, tg.pos[0] - rx)
        go = sim.phase == 'walking'
        obs = sim.step(float(np.clip(d - 1.4, 0, 1.2)) * max(0.0, math.cos(err)) if go else 0.0,
                       float(np.clip(2 * err, -1.5, 1.5)) if go else 0.0)
        if not go or len(obs.images) != 2 or (shots and obs.t - shots[-1] < 4.0):
            continue
        # both people in the fisheye's view (ground-truth visibility of the sensor model)
        vis = sim.sensor.observe(sim.world, ['fisheye', 'rgbd'], obs.t, sim.T_map_base(), sim.people, None, False)
        if set(vis['fisheye'].truth) != {'target', 'interferer'}:
            continue
        shots.append(obs.t)
        for cam, im in obs.images.items():
            bgr = np.ascontiguousarray(im['rgb'][:, :, ::-1])
            for dd in det.detect(bgr):
                x, y, ww, hh = [int(round(v)) for v in dd.bbox]
                cv2.rectangle(bgr, (x, y), (x + ww, y + hh), (0, 255, 0), 2)
                cv2.putText(bgr, 'person %.2f' % dd.score, (x, max(12, y - 4)), cv2.FONT_HERSHEY_SIMPLEX,
                            0.5, (0, 255, 0), 1)
            path = os.path.join(out_dir, 'trial_office_a_t%04.1f_%s.png' % (obs.t, cam))
            cv2.imwrite(path, bgr)
            saved.append(path)
            if cam == 'rgbd':
                d8 = (np.nan_to_num(im['depth'], nan=0.0) / 10.0 * 255).astype(np.uint8)
                path = os.path.join(out_dir, 'trial_office_a_t%04.1f_depth.png' % obs.t)
                cv2.imwrite(path, cv2.applyColorMap(d8, cv2.COLORMAP_VIRIDIS))
                saved.append(path)
    sim.close()
    return saved


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--out', default=os.path.join(os.environ.get('HF_ROOT', '.'), 'build', 'hf_sim_benchmark'))
    ap.add_argument('--sensor-trials', type=int, default=6)
    ap.add_argument('--render-seconds', type=float, default=10.0)
    ap.add_argument('--skip-recall', action='store_true')
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    print('hf_sim benchmark (machine: %d CPUs, load %.2f)' % (os.cpu_count(), os.getloadavg()[0]))
    s, w, c = sensor_rtf(a.sensor_trials)
    print('sensor mode : %.0f s simulated in %.1f s wall -> real-time factor %.1fx (CPU time: %.1fx), %d trials'
          % (s, w, s / w, s / c, a.sensor_trials))
    s, w, c, frames, scans = rendered_rtf(a.render_seconds)
    print('rendered    : %.1f s simulated in %.1f s wall -> real-time factor %.2fx (CPU time: %.2fx); '
          '%d fisheye + %d rgbd frames (15 Hz each), %d lidar scans of 20000 rays (10 Hz)'
          % (s, w, s / w, s / c, frames['fisheye'], frames['rgbd'], scans))
    if a.skip_recall:
        return 0
    try:
        from hf_perception.detector import PoseDetector
        PoseDetector()
    except Exception as err:  # noqa: BLE001 - model not prepared: report and skip
        print('recall: skipped (%s)' % err)
        return 0
    pngs = scene_pngs(a.out)
    stats, view_stats, saved = recall(a.out)
    d = PoseDetector()
    print('\ndetector (hf_perception YOLO11n-pose ONNX, input %d, score > %.2f) recall on rendered people, '
          'IoU >= 0.5 with the projected body mesh box' % (d.input_size, d.score_threshold))
    print('| camera | ' + ' | '.join('%.1f m' % d for d in np.arange(1.0, 6.01, 0.5)) + ' | all |')
    print('|---' * 13 + '|')
    for cam in ('fisheye', 'rgbd'):
        row = [stats.get((cam, float(d)), [0, 0]) for d in np.arange(1.0, 6.01, 0.5)]
        hits, n = sum(r[0] for r in row), sum(r[1] for r in row)
        print('| %s | ' % cam + ' | '.join('%.2f' % (r[0] / r[1]) if r[1] else '-' for r in row)
              + ' | %.2f (%d/%d) |' % (hits / max(n, 1), hits, n))
    for cam in ('fisheye', 'rgbd'):
        f, n = stats.get(('fp', cam), [0, 0])
        print('%s: %d false detections (IoU < 0.3 with the only person) in %d images' % (cam, f, n))
    print('by view: ' + ', '.join('%s %s %.2f (%d)' % (c, v, h / max(n, 1), n) for (c, v), (h, n) in sorted(view_stats.items())))
    print('\nPNGs (green: detector boxes, red: projected truth box):')
    for p in pngs + saved:
        print('  ' + p)
    return 0


if __name__ == '__main__':
    sys.exit(main())
