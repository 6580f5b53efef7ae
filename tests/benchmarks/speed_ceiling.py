#!/usr/bin/env python3
"""The highest avg_speed any follower can reach in the evaluation's scenarios: the target's own mean speed
over the walking phase, the window the paper's speed metric averages over.

A follower that ends the trial near its target covers about the target's path in the same time, so its
average speed cannot exceed the target's (beyond the catching up at the start). Here the robot stays
parked and `target_adapt` is off (an ideal follower never falls behind, so the target never slows down or
waits for it); the seeds and worlds are the harness's (trial i: seed S*1000 + i, world i mod the worlds).
No shared data; sensor level; about 2 s per course trial.

    python3 tests/benchmarks/speed_ceiling.py [--condition markers,courses] [--trials 75,15] [--seed 0]
        [--scenario '{"target_speed_min": 1.35}']
"""
import argparse
import json

import numpy as np
from tqdm import tqdm

from hf_evaluation.metrics import TARGET_WALKING_SPEED
from hf_evaluation.paper import PAPER
from hf_sim.simulation import Simulation
from hf_evaluation.paper import TUNED_WORLDS
from hf_sim.world import load_world


def target_speeds(condition, seed, world, scenario):
    """The target's true speed at every control step of the walking phase, the robot parked."""
    sc = dict(scenario, condition=condition, target_adapt=False)
    sim = Simulation(load_world(world), seed=seed, mode='sensor', scenario=sc)
    speeds = []
    while True:
        obs = sim.step(0.0, 0.0)
        if sim.phase == 'done':
            return np.array(speeds)
        if obs.t > 240.0:
            raise SystemExit('seed %d on %s: the target did not finish in 240 s' % (seed, world))
        if sim.phase == 'walking':
            target = next(p for p in sim.people if p.role == 'target')
            speeds.append(float(np.hypot(*target.vel)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--condition', default='markers,courses')
    ap.add_argument('--trials', default='75,15', help='per condition, in the order of --condition')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--scenario', default='{}', help='JSON scenario overrides (hf_sim SCENARIO_SCHEMA)')
    args = ap.parse_args()
    conditions = args.condition.split(',')
    trials = [int(x) for x in args.trials.split(',')]
    if len(trials) != len(conditions):
        ap.error('--trials needs one count per condition')
    try:
        scenario = json.loads(args.scenario)
    except ValueError as err:
        ap.error('--scenario is not JSON: %s' % err)
    worlds = list(TUNED_WORLDS)   # the rotation of the paper protocol (docs/worlds.md: tuned and held-out)
    for condition, n in zip(conditions, trials):
        phase_mean, walking_mean, walking_share = [], [], []
        for i in tqdm(range(n), desc=condition, unit='trial'):
            v = target_speeds(condition, args.seed * 1000 + i, worlds[i % len(worlds)], scenario)
            phase_mean.append(v.mean())
            walking_mean.append(v[v > TARGET_WALKING_SPEED].mean())
            walking_share.append((v > TARGET_WALKING_SPEED).mean())
        print('%s, %d trials: target speed over the walking phase %.2f m/s (the ceiling of avg_speed; paper '
              '%.2f), %.2f m/s while it walks (%.0f %% of the phase)'
              % (condition, n, np.mean(phase_mean), PAPER[condition]['ours'][0],
                 np.mean(walking_mean), 100.0 * np.mean(walking_share)))


if __name__ == '__main__':
    main()
