#!/usr/bin/env python3
"""The demo's 360-degree registration in process: hf_sim rendered mode (the target turns in place),
the real perception pipeline on the fisheye images, hf_tracking's TargetTracker registration.

    tests/benchmarks/sim_registration.py [--world office_a] [--seed 3] [--condition courses]

Same set-up as launch_scripts/demo.sh (office_a, seed 3, courses, registration 20 s on the fisheye, bank
100 + 100), without ROS: the registration starts at t = 0 like the demo's register goal, embeddings at
<= 8 Hz while the tracker asks for them. Prints the covered bins (>= registration_min_per_bin samples), the
samples per bin, the face / torso sample counts and the tracker's bin of each sample against the true yaw.
Needs hf_perception's models (HF_MODEL_DIR); says so and exits 0 without them.
"""
import argparse
import os
import sys
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
os.environ.setdefault('OMP_NUM_THREADS', '1')
os.environ.setdefault('MUJOCO_GL', 'egl')

import numpy as np  # noqa: E402


def grab(out, latest, t):
    from hf_evaluation import report
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, 'cameras_t%04.1f.png' % t)
    report.write_camera_grab(path, [np.ascontiguousarray(latest[c][:, :, ::-1]) for c in ('fisheye', 'rgbd')],
                             ['fisheye t=%.1f s' % t, 'rgbd'])
    print('camera grab: %s' % path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--world', default='office_a')
    ap.add_argument('--seed', type=int, default=3)
    ap.add_argument('--condition', default='courses')
    ap.add_argument('--duration', type=float, default=20.0)
    ap.add_argument('--out', default=os.path.join(os.environ.get('HF_ROOT', '.'), 'build', 'hf_sim_registration'))
    a = ap.parse_args(argv)
    try:
        from hf_perception.pipeline import PerceptionPipeline
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        from sim_perception_benchmark import node_config
        # the fisheye node's configuration (hf_bringup/config/hf_perception.yaml: its far_roi pass included)
        pipe = PerceptionPipeline(dict(node_config('fisheye'), threads=1), where='perception_fisheye')
    except Exception as err:  # noqa: BLE001 - models not prepared: report and skip
        print('sim_registration: skipped, hf_perception models missing (%s)' % err)
        return 0
    from hf_sim.simulation import Simulation
    from hf_sim.world import load_world
    from hf_tracking.target_tracker import TargetTracker
    from hf_tracking.viewpoint import BIN_NAMES, viewpoint_bin
    sim = Simulation(load_world(a.world), seed=a.seed, mode='rendered', scenario={'condition': a.condition},
                     params={'render_lidar': False})
    tt = TargetTracker()
    tt.start_registration(a.duration, 100, 100, 'fisheye')
    c2b = sim.camera_to_base()
    t0 = time.time()
    last_emb = -1.0
    pairs = []            # (true bin, tracker bin) of the frames with the target matched
    res = None
    latest = {}
    grabbed = False
    while sim.t < a.duration + 5.0 and res is None:
        obs = sim.step(0.0, 0.0)
        latest.update({c: v['rgb'] for c, v in obs.images.items()})
        if not grabbed and obs.t >= 8.0 and len(latest) == 2:       # mid-turn: the target shows its side
            grab(a.out, latest, obs.t)
            grabbed = True
        im = obs.images.get('fisheye')
        if im is None:
            continue
        want = tt.need_embeddings and obs.t - last_emb >= 1.0 / 8 - 1e-6
        if want:
            last_emb = obs.t
        bgr = np.ascontiguousarray(im['rgb'][:, :, ::-1])
        frame = pipe.process(bgr, stamp=obs.t, camera='fisheye', compute_embeddings=want)
        n_before = sum(tt.reg.bins) if tt.reg is not None else 0
        tt.update(frame, c2b['fisheye'])
        if tt.reg is not None and sum(tt.reg.bins) > n_before:
            truth = [t for t in im['truth'] if t['name'] == 'target'][0]
            got = tt.reg.torso_bins[-1] if tt.reg.torso_bins else -1
            pairs.append((viewpoint_bin(truth['yaw_deg']), got))
        res = tt.registration_result()
    if res is None:
        res = tt.finish_registration()
    sim.close()
    covered = [BIN_NAMES[i] for i, n in enumerate(res.samples_per_bin) if n >= tt.cfg['registration_min_per_bin']]
    print('registration (%s, seed %d, %s; %.0f s wall): %s' % (a.world, a.seed, a.condition, time.time() - t0,
                                                               res.message))
    print('registration_bins_covered %d/8: %s' % (len(covered), ', '.join(covered)))
    print('samples per bin %s (%s); face samples %d, torso samples %d'
          % (list(res.samples_per_bin), ', '.join(BIN_NAMES), res.face_samples, res.torso_samples))
    if pairs:
        tb = np.array(pairs)
        ok = tb[:, 1] >= 0
        d = np.minimum((tb[:, 0] - tb[:, 1]) % 8, (tb[:, 1] - tb[:, 0]) % 8)
        print('tracker bin of the counted samples vs the true yaw: exact %.2f, within one bin %.2f (%d samples)'
              % (np.mean(ok & (d == 0)), np.mean(ok & (d <= 1)), len(tb)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
