#!/usr/bin/env python3
"""Similarity distributions of hf_sim's synthetic embeddings (sensor mode, no ROS, no shared data).

A bank is built like the paper's 360-degree registration (embeddings of the target during the
registration turn, up to 100 random ones, averaged); then cosine similarities of the target's and the
interferer's embeddings to the bank mean are collected during the walking phase of several trials,
binned by distance and viewpoint. Usage: tests/benchmarks/sim_embedding_stats.py [--trials N]
"""
import argparse
import math
import sys

import numpy as np

from hf_sim.simulation import Simulation
from hf_sim.world import list_worlds, load_world


def run(trials, camera):
    rows = []   # (kind, role, dist, |vp|, sim)
    for k in range(trials):
        world = load_world(list_worlds()[k % len(list_worlds())])
        sim = Simulation(world, seed=100 + k, mode='sensor', scenario={'condition': 'markers', 'n_markers': 3})
        sim.need_embeddings = True
        bank = {'face': [], 'torso': []}
        means = None
        rng = np.random.default_rng(k)
        while sim.phase != 'done':
            # a crude follower so that the distances vary like in a following run
            tg = sim.people[0]
            rx, ry, ryaw = sim.robot.pose
            dx, dy = tg.pos[0] - rx, tg.pos[1] - ry
            d = math.hypot(dx, dy)
            err = math.atan2(dy, dx) - ryaw
            err = math.atan2(math.sin(err), math.cos(err))
            v = 0.0 if sim.phase == 'registration' else float(np.clip(0.8 * (d - 1.5), 0, 1.3)) * max(0, math.cos(err))
            w = 0.0 if sim.phase == 'registration' else float(np.clip(2.0 * err, -1.5, 1.5))
            obs = sim.step(v, w)
            f = obs.frames.get(camera)
            if f is None or not f.embeddings_computed:
                continue
            for name, p in zip(f.truth, f.persons):
                per = next(q for q in sim.people if q.name == name)
                cam_xy = (obs.truth.robot_pose[0], obs.truth.robot_pose[1])
                dist = math.hypot(per.pos[0] - cam_xy[0], per.pos[1] - cam_xy[1])
                vp = abs(p.viewpoint_deg)
                if obs.truth.phase == 'registration':
                    if name == 'target':
                        if p.face_embedding is not None:
                            bank['face'].append(p.face_embedding)
                        if p.torso_embedding is not None:
                            bank['torso'].append(p.torso_embedding)
                    continue
                if means is None:
                    means = {}
                    for kind, vecs in bank.items():
                        if vecs:
                            sel = rng.choice(len(vecs), min(100, len(vecs)), replace=False)
                            m = np.mean([vecs[i] for i in sel], 0)
                            means[kind] = m / np.linalg.norm(m)
                for kind, e in (('face', p.face_embedding), ('torso', p.torso_embedding)):
                    if e is not None and kind in means:
                        rows.append((kind, per.role, dist, vp, float(np.dot(e, means[kind]))))
    return rows


def table(rows, kind):
    print('\n%s similarity to the 360-degree bank mean (%s): median [p10, p90] (n), fraction > 0.8' % (kind, 'cosine'))
    print('| role | distance | viewpoint | median [p10, p90] | n | > 0.8 |')
    print('|---|---|---|---|---|---|')
    for role in ('target', 'interferer'):
        for d0, d1 in ((0, 2), (2, 4), (4, 6), (6, 12)):
            for v0, v1 in ((0, 60), (60, 120), (120, 181)):
                s = np.array([r[4] for r in rows if r[0] == kind and r[1] == role and d0 <= r[2] < d1 and v0 <= r[3] < v1])
                if len(s) < 5:
                    continue
                print('| %s | %d-%d m | %d-%d deg | %.2f [%.2f, %.2f] | %d | %.2f |' % (
                    role, d0, d1, v0, min(v1, 180), np.median(s), np.percentile(s, 10), np.percentile(s, 90), len(s),
                    (s > 0.8).mean()))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--trials', type=int, default=6)
    ap.add_argument('--camera', default='fisheye', choices=('fisheye', 'rgbd'))
    a = ap.parse_args(argv)
    rows = run(a.trials, a.camera)
    for kind in ('face', 'torso'):
        table(rows, kind)
        for role in ('target', 'interferer'):
            s = np.array([r[4] for r in rows if r[0] == kind and r[1] == role])
            if len(s):
                print('%s %s overall: median %.2f, p10 %.2f, p90 %.2f, > 0.8: %.2f (n=%d)' % (
                    kind, role, np.median(s), np.percentile(s, 10), np.percentile(s, 90), (s > 0.8).mean(), len(s)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
