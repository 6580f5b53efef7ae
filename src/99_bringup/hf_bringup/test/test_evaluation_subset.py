"""CI subset of the paper's evaluation with the REAL cores (hf_sim sensor mode, hf_tracking,
hf_following, hf_visual_servo, hf_local_planner) in process: a few seeded trials of Ours and of one
ablation, plus 2 trials of the crowd condition, so regressions show. The full tables: launch_scripts/evaluate.sh
(docs/evaluation.md)."""
import math

import pytest

from hf_evaluation.metrics import aggregate
from hf_evaluation.runner import TrialSpec, run_trial

SEEDS = (11, 12)


def _trials(variant, condition, world='office_a'):
    out = []
    for i, s in enumerate(SEEDS):
        r = run_trial(TrialSpec(variant, condition, i, s, world))
        assert r['ok'], r.get('traceback', r.get('error'))
        out.append(r)
    return out


@pytest.fixture(scope='module')
def ours():
    return _trials('ours', 'courses') + _trials('ours', 'markers', 'office_b')


def test_ours_follows_safely(ours):
    agg = aggregate(ours)
    assert agg['collisions'] == 0, [t['collision_log'] for t in ours]
    assert agg['wrong_person'] == 0
    # regression floors, not the paper's targets (those are in docs/evaluation.md): over the first 24 full-run
    # trials of Ours the followed fraction was 0.30..1.0, mean 0.59
    assert min(t['followed_fraction'] for t in ours) > 0.15, [t['followed_fraction'] for t in ours]
    assert sum(t['followed_fraction'] for t in ours) / len(ours) > 0.35
    assert agg['avg_speed'] > 0.25
    assert 0.8 < agg['avg_follow_dist'] < 3.0
    assert agg['min_obstacle_clearance'] > 0.0
    assert agg['min_obstacle_dist'] == pytest.approx(agg['min_obstacle_clearance'] + 0.30)


def test_ablation_runs_and_differs(ours):
    ab = _trials('wo_pathplanning', 'courses')
    agg = aggregate(ab)
    assert agg['trials'] == len(SEEDS)
    for k in ('avg_speed', 'avg_follow_dist', 'avg_obstacle_dist'):
        assert math.isfinite(agg[k])
    # the planner passthrough must change the driving: not the same trajectory as Ours
    assert any(abs(a['avg_obstacle_dist'] - b['avg_obstacle_dist']) > 1e-6 for a, b in zip(ab, ours[:len(SEEDS)]))


def test_crowd_trials_run_with_the_crowd_and_follow_safely():
    """2 trials of the crowd condition (brisk target that does not wait, look-alike, crosser, companion), Ours."""
    from hf_evaluation.runner import make_components
    comp = make_components(TrialSpec('ours', 'crowd', 0, SEEDS[0], 'office_b'))
    assert comp.sim.scenario.roles == {'interferer1': 'lookalike', 'interferer2': 'crosser', 'interferer3': 'companion'}
    assert 1.4 <= comp.sim.people[0].pref_speed <= 1.8 and not comp.sim.scenario.cfg['target_adapt']
    assert comp.sim.embedder.torso_similarity == pytest.approx(0.9)
    crowd = [run_trial(TrialSpec('ours', 'crowd', 0, SEEDS[0], 'office_b'), comp),
             run_trial(TrialSpec('ours', 'crowd', 1, SEEDS[1], 'office_c'))]
    assert all(t['ok'] for t in crowd), [t.get('traceback') for t in crowd]
    agg = aggregate(crowd)
    assert agg['collisions'] == 0, [t['collision_log'] for t in crowd]
    # regression floors (docs/evaluation.md has the 45-trial figures): the brisk target is still followed
    assert sum(t['followed_fraction'] for t in crowd) / len(crowd) > 0.35, [t['followed_fraction'] for t in crowd]
    assert agg['avg_speed'] > 0.5


def test_robot_limits_override_reaches_the_simulated_base_and_the_servo():
    from hf_evaluation.runner import make_components
    base = make_components(TrialSpec('ours', 'markers', 0, 1, 'office_a'))
    fast = make_components(TrialSpec('ours', 'markers', 0, 1, 'office_a',
                                     overrides={'robot_limits': {'max_acc': 2.0, 'max_v': 2.0}}))
    assert base.sim.robot.lim.max_acc == pytest.approx(1.2) and fast.sim.robot.lim.max_acc == pytest.approx(2.0)
    assert fast.sim.robot.lim.max_v == pytest.approx(2.0)
    assert fast.controller.cfg['servo_feedforward_max_v'] == pytest.approx(2.0)
    # one control period from rest: the base speeds up at the new acceleration and is capped at the new top speed
    assert fast.sim.robot.propose(5.0, 0.0, 0.05)[0] == pytest.approx(0.10)
    assert base.sim.robot.propose(5.0, 0.0, 0.05)[0] == pytest.approx(0.06)
    fast.sim.robot.v = 1.99
    assert fast.sim.robot.propose(5.0, 0.0, 0.05)[0] == pytest.approx(2.0)


def test_sim_override_reaches_the_simulator():
    """--override '{"sim": {...}}' sets hf_sim's Simulation params (e.g. a look-alike interferer); a misspelled
    one is an error from hf_sim's schema, not a silent default."""
    from hf_evaluation.runner import check_overrides, make_components
    ov = check_overrides({'sim': {'torso_similarity': 0.95}})
    comp = make_components(TrialSpec('ours', 'markers', 0, 0, 'office_a', overrides=ov))
    assert comp.sim.embedder.torso_similarity == pytest.approx(0.95)
    assert make_components(TrialSpec('ours', 'markers', 0, 0, 'office_a')).sim.embedder.torso_similarity == \
        pytest.approx(0.8)
    r = run_trial(TrialSpec('ours', 'markers', 0, 0, 'office_a', overrides={'sim': {'torso_similarty': 0.9}}))
    assert not r['ok'] and 'torso_similarty' in r['error']
