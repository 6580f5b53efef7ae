#!/usr/bin/env python3
"""Closed-loop check of hf_tracking in hf_sim's sensor mode (no shared data; needs hf_sim built).

The robot is driven by an oracle (ground truth: keeps ~1.8 m behind the true target, turns toward it) so the
cameras see realistic views; the active camera is fisheye below 2.5 m, rgbd beyond (from ground truth). Every
camera frame goes through TargetTracker exactly as in the evaluation harness. While walking, each step counts as
  correct  - TargetInfo TRACKING and its bearing matches the true target (nearest person in bearing),
  wrong    - TRACKING and the nearest person in bearing is the interferer,
  lost     - not TRACKING;
steps where another person is within 8 deg of the tracked bearing are not scored (ambiguous); a wrong-person
event is a transition into `wrong`. Prints one line per variant (sum over trials).

    python tests/benchmarks/sim_tracking.py [--trials 3] [--world office_a] [--variants ours,wo_reid,...]
"""
import argparse
import math
import os
import sys

import numpy as np
import yaml

VARIANTS = {
    'ours': {},
    'wo_reid': {'use_reid': False},
    'wo_motion': {'use_motion': False},
    'wo_torso': {'use_torso': False},
    'wo_face': {'use_face': False},
}


def bearing_of_box(cam, bbox, w, h, T):
    du, dv = bbox[0] + bbox[2] / 2 - w / 2, bbox[1] + bbox[3] / 2 - h / 2
    f = cam['focal_px']
    if cam['model'] == 'pinhole':
        ray = np.array([du / f, dv / f, 1.0])
    else:
        r = math.hypot(du, dv)
        th = r / f
        ray = np.array([0, 0, 1.0]) if r < 1e-9 else np.array([math.sin(th) * du / r, math.sin(th) * dv / r,
                                                                  math.cos(th)])
    q = T[:3, :3] @ ray
    return math.atan2(q[1], q[0])


def run(variant, seed, world, core, verbose=False):
    from hf_common import types as T
    from hf_sim.simulation import Simulation
    from hf_sim.world import load_world
    from hf_tracking.target_tracker import TargetTracker
    cfg = dict(core)
    cfg.update(VARIANTS[variant])
    tt = TargetTracker(cfg)
    sim = Simulation(load_world(world), seed=seed, mode='sensor', scenario='markers')
    v = w = 0.0
    counts = dict(correct=0, wrong=0, lost=0, events=0)
    prev = None
    wrong_since = 0.0
    reg = False
    obs = sim.step(0, 0)
    active = 'fisheye'
    while obs.truth.phase != 'done' and obs.t < 200:
        gt = obs.truth
        if gt.phase == 'registration' and not reg:
            tt.start_registration(20.0, 100, 100, 'fisheye')
            reg = True
        rx, ry, ryaw = gt.robot_pose
        tgt = [p for p in gt.people if p['role'] == 'target'][0]
        dx, dy = tgt['x'] - rx, tgt['y'] - ry
        dist = math.hypot(dx, dy)
        want = 'fisheye' if dist < 2.5 else 'rgbd'
        if want != active:
            active = want
            tt.set_active_camera(active)
        info = None
        for cam, fr in obs.frames.items():
            i = tt.update(fr, obs.camera_to_base[cam])
            if cam == active:
                info = i
        sim.need_embeddings = tt.need_embeddings
        if gt.phase == 'walking':
            if info is None:
                pass
            else:
                state = 'lost'
                if info.state == T.TRACKING and info.bbox is not None:
                    cc = tt.cfg['cameras'][info.camera] if info.camera in tt.cfg['cameras'] else \
                        {'fisheye': {'model': 'equidistant', 'focal_px': 262.0},
                         'rgbd': {'model': 'pinhole', 'focal_px': 457.0}}[info.camera]
                    b = bearing_of_box(cc, info.bbox, info.image_width, info.image_height,
                                       obs.camera_to_base[info.camera])
                    ds = []
                    for p in gt.people:
                        pb = math.atan2(p['y'] - ry, p['x'] - rx) - ryaw
                        ds.append((abs(math.atan2(math.sin(pb - b), math.cos(pb - b))), p['role']))
                    ds.sort()
                    if len(ds) > 1 and ds[1][0] - ds[0][0] < math.radians(8.0):
                        state = 'ambiguous'          # two people at nearly the same bearing: not scored
                    else:
                        state = 'correct' if ds[0][1] == 'target' else 'wrong'
                if state != 'ambiguous':
                    counts[state] += 1
                    if state == 'wrong' and prev != 'wrong':
                        counts['events'] += 1
                        wrong_since = obs.t
                        if verbose:
                            print('   seed %d t=%.1f wrong person: %s' % (seed, obs.t, info.message))
                    if state != 'wrong' and prev == 'wrong' and verbose:
                        print('      ... for %.2f s, then %s: %s' % (obs.t - wrong_since, state, info.message))
                    prev = state
            # oracle driver
            err = math.atan2(math.sin(math.atan2(dy, dx) - ryaw), math.cos(math.atan2(dy, dx) - ryaw))
            w = max(-1.5, min(1.5, 2.0 * err))
            v = max(0.0, min(1.2, 0.8 * (dist - 1.8))) * max(0.0, math.cos(err))
        else:
            v = w = 0.0
        obs = sim.step(v, w)
    res = tt.registration_result()
    return counts, (res.message if res else 'registration never finished')


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--trials', type=int, default=3)
    ap.add_argument('--world', default='office_a')
    ap.add_argument('--variants', default=','.join(VARIANTS))
    ap.add_argument('--verbose', action='store_true', help='print the tracker message at each wrong-person event')
    args = ap.parse_args()
    try:
        import hf_sim.simulation  # noqa: F401
    except ImportError as err:
        print('sim_tracking: hf_sim not available (%s): skipped' % err)
        return 0
    root = os.environ.get('HF_ROOT', os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
    with open(os.path.join(root, 'src', '99_bringup', 'hf_bringup', 'config', 'hf_tracking.yaml')) as f:
        core = yaml.safe_load(f)['core']
    print('%-10s %8s %8s %8s %12s' % ('variant', 'correct%', 'wrong%', 'lost%', 'wrong events'))
    for var in args.variants.split(','):
        tot = dict(correct=0, wrong=0, lost=0, events=0)
        msgs = []
        for k in range(args.trials):
            c, msg = run(var, 100 + k, args.world, core, args.verbose)
            msgs.append(msg)
            for key in tot:
                tot[key] += c[key]
        n = max(1, tot['correct'] + tot['wrong'] + tot['lost'])
        print('%-10s %8.1f %8.1f %8.1f %12d   (registration: %s)' % (
            var, 100.0 * tot['correct'] / n, 100.0 * tot['wrong'] / n, 100.0 * tot['lost'] / n, tot['events'],
            msgs[0]), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
