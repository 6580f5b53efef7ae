#!/usr/bin/env python3
"""Where the robot stands still while its target is away: stall episodes in seeded trials of Ours (evaluation
harness, sensor level, real cores, no shared data).

A stall is a stretch of at least --min-duration seconds of the walking phase in which the robot's true speed
stays below 0.1 m/s while the target is more than --min-distance metres away (a robot waiting behind a
standing target is not a stall). Each stall gets the cause seen most often over its steps:

* person in the way: an interferer's centre within 1.2 m of the robot's (its body fills the gap the robot
  would take);
* target not tracked: the tracker's state is not TRACKING (re-identifying, searching);
* obstacle: the target is tracked and nobody is near, the planner finds no way toward it.

It prints one line per stall (trial, time, duration, mean distance, minimum clearance the planner saw, the
modes) and the totals per cause, against the walking-phase time of all trials.

    python3 tests/benchmarks/stall_episodes.py [--condition courses] [--trials 45] [--jobs 2]
        [--override '{"planner": {"safety_margin": 0.25}}']
"""
import argparse
import collections
import json
import math
from multiprocessing import Pool

import numpy as np
from tqdm import tqdm

from hf_evaluation.runner import TrialSpec, check_overrides, run_trial
from hf_evaluation.paper import TUNED_WORLDS

STILL_SPEED = 0.1       # m/s
PERSON_NEAR = 1.2       # m, interferer centre to robot centre


def stalls_of_trial(args):
    """(walking-phase seconds, stalls) of trial i: seed i on world i mod the worlds, as the harness runs it."""
    condition, i, world, overrides, min_duration, min_distance = args
    r = run_trial(TrialSpec('ours', condition, i, i, world, record_trace=True, overrides=overrides))
    if not r['ok']:
        raise RuntimeError('trial %d failed: %s' % (i, r['error']))
    tr = r['trace']
    if len(tr) < 2:
        return 0.0, []
    t = np.array([x['t'] for x in tr])
    rp = np.array([x['robot'][:2] for x in tr])
    tp = np.array([x['target'] for x in tr])
    v = np.hypot(np.gradient(rp[:, 0], t), np.gradient(rp[:, 1], t))
    d = np.hypot(*(tp - rp).T)
    dt = float(np.median(np.diff(t)))
    still = (v < STILL_SPEED) & (d > min_distance)
    out = []
    k = 0
    while k < len(tr):
        if not still[k]:
            k += 1
            continue
        j = k
        while j < len(tr) and still[j]:
            j += 1
        if (j - k) * dt >= min_duration:
            causes = collections.Counter()
            for x, r_xy in zip(tr[k:j], rp[k:j]):
                near = [math.hypot(q[0] - r_xy[0], q[1] - r_xy[1]) for q in x['interferers']]
                if near and min(near) < PERSON_NEAR:
                    causes['person in the way'] += 1
                elif x['state'] != 'tracking':
                    causes['target not tracked'] += 1
                else:
                    causes['obstacle'] += 1
            clearance = [x['clearance'] for x in tr[k:j] if math.isfinite(x['clearance'])]
            out.append(dict(trial=i, world=world, t=float(t[k]), duration=(j - k) * dt,
                            distance=float(d[k:j].mean()), cause=causes.most_common(1)[0][0],
                            min_clearance=min(clearance) if clearance else math.nan,
                            modes=dict(collections.Counter(x['mode'] for x in tr[k:j]).most_common(2))))
        k = j
    return len(tr) * dt, out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--condition', default='courses', choices=('markers', 'courses'))
    ap.add_argument('--trials', type=int, default=45)
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--min-duration', type=float, default=1.5, help='s')
    ap.add_argument('--min-distance', type=float, default=1.8, help='m, robot-target centre distance')
    ap.add_argument('--override', default='{}', help='JSON, as evaluate.sh --override')
    a = ap.parse_args(argv)
    if a.trials < 1 or a.jobs < 1 or a.min_duration <= 0 or a.min_distance <= 0:
        ap.error('--trials, --jobs, --min-duration and --min-distance must be positive')
    try:
        overrides = check_overrides(json.loads(a.override))
    except ValueError as e:
        ap.error('--override: %s' % e)
    worlds = list(TUNED_WORLDS)   # the rotation of the paper protocol (docs/worlds.md: tuned and held-out)
    jobs = [(a.condition, i, worlds[i % len(worlds)], overrides, a.min_duration, a.min_distance)
            for i in range(a.trials)]
    total, stalls = 0.0, []
    with Pool(a.jobs) as pool:
        for walked, out in tqdm(pool.imap_unordered(stalls_of_trial, jobs), total=len(jobs), desc='trials',
                                   unit='trial'):
            total += walked
            stalls += out
    print('%s, %d trials, overrides %s: %.0f s of walking phase' % (a.condition, a.trials, json.dumps(overrides),
                                                                    total))
    print('%5s %-9s %7s %6s %7s %9s  %-19s %s' % ('trial', 'world', 't s', 'dur s', 'dist m', 'min clr m',
                                                  'cause', 'modes (steps)'))
    for s in sorted(stalls, key=lambda s: -s['duration']):
        print('%5d %-9s %7.1f %6.1f %7.2f %9.2f  %-19s %s' % (s['trial'], s['world'], s['t'], s['duration'],
                                                              s['distance'], s['min_clearance'], s['cause'],
                                                              s['modes']))
    by = collections.defaultdict(float)
    for s in stalls:
        by[s['cause']] += s['duration']
    print('stalled %.1f s of %.0f s (%.1f %%): %s' % (
        sum(by.values()), total, 100.0 * sum(by.values()) / max(total, 1e-9),
        ', '.join('%s %.1f s' % kv for kv in sorted(by.items(), key=lambda kv: -kv[1])) or 'none'))


if __name__ == '__main__':
    main()
