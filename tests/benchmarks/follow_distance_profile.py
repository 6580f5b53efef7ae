#!/usr/bin/env python3
"""Where the following distance comes from: robot-target distance and speeds against the time since the
target set off, averaged over seeded trials of Ours in the evaluation harness (sensor level, real cores, no
shared data).

Every trial's steps are put in 0.5 s bins: "walk+t" counts from the first step the target walks (its true
speed > 0.3 m/s), "stop+t" from the last. Per bin it prints the mean centre distance, the robot's and the
target's true speed, and the share of steps in which the local planner cut the servo's forward request by
more than 0.05 m/s (the reason it gave most often beside it). A robot that keeps up but does not close in shows
a flat distance with robot speed = target speed.

    python3 tests/benchmarks/follow_distance_profile.py [--condition markers] [--trials 12]
        [--override '{"planner": {"safety_margin": 0.25}}']
"""
import argparse
import collections
import json
import math

import numpy as np
from tqdm import tqdm

from hf_evaluation.runner import TrialSpec, check_overrides, run_trial

WORLDS = ('office_a', 'office_b', 'office_c')
BIN = 0.5
WALKING_SPEED = 0.3


def profile(condition, trials, overrides):
    dist, rv, tv_, cut = (collections.defaultdict(list) for _ in range(4))
    reasons = collections.defaultdict(collections.Counter)
    for i in tqdm(range(trials), desc='trials', unit='trial'):
        r = run_trial(TrialSpec('ours', condition, i, i, WORLDS[i % len(WORLDS)], record_trace=True,
                                overrides=overrides))
        if not r['ok']:
            raise SystemExit('trial %d failed: %s' % (i, r['error']))
        tr = r['trace']
        t = np.array([x['t'] for x in tr])
        tp = np.array([x['target'] for x in tr])
        rp = np.array([x['robot'][:2] for x in tr])
        tv = np.hypot(np.gradient(tp[:, 0], t), np.gradient(tp[:, 1], t))
        v = np.hypot(np.gradient(rp[:, 0], t), np.gradient(rp[:, 1], t))
        walking = np.flatnonzero(tv > WALKING_SPEED)
        if not len(walking):
            continue
        t_start, t_end = t[walking[0]], t[walking[-1]]
        for k, x in enumerate(tr):
            if t[k] < t_start - BIN:
                continue
            key = ('walk', int(math.floor((t[k] - t_start) / BIN))) if t[k] <= t_end else \
                ('stop', int((t[k] - t_end) // BIN))
            dist[key].append(math.hypot(*(tp[k] - rp[k])))
            rv[key].append(v[k])
            tv_[key].append(tv[k])
            req = x['request']
            was_cut = req is not None and req[0] - x['v'] > 0.05
            cut[key].append(was_cut)
            if was_cut and x['planner']:
                reasons[key][x['planner'].split(':')[0]] += 1
    return dist, rv, tv_, cut, reasons


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--condition', default='markers', choices=('markers', 'courses'))
    ap.add_argument('--trials', type=int, default=12)
    ap.add_argument('--override', default='{}', help='JSON, as evaluate.sh --override')
    a = ap.parse_args(argv)
    overrides = check_overrides(json.loads(a.override))
    dist, rv, tv, cut, reasons = profile(a.condition, a.trials, overrides)
    print('%s, %d trials, overrides %s' % (a.condition, a.trials, json.dumps(overrides)))
    print('%-10s %5s %7s %8s %9s %6s  %s' % ('bin', 'steps', 'dist m', 'robot m/s', 'target m/s', 'cut', 'planner reason (cut steps)'))
    for key in sorted(dist, key=lambda k: (k[0] == 'stop', k[1])):
        n = len(dist[key])
        if n < 10:
            continue
        top = reasons[key].most_common(1)
        print('%-10s %5d %7.2f %8.2f %9.2f %5.0f%%  %s' % (
            '%s%+.1f' % (key[0], key[1] * BIN), n, np.mean(dist[key]), np.mean(rv[key]), np.mean(tv[key]),
            100.0 * np.mean(cut[key]), top[0][0] if top else ''))


if __name__ == '__main__':
    main()
