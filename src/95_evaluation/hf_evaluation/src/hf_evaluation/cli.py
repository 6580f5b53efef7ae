"""evaluate: the paper's Table in simulation (launch_scripts/evaluate.sh wraps this).

    python -m hf_evaluation.cli --condition markers,courses,crowd --variants ours,wo_reid \
        --trials N --seed S --world tuned|heldout|NAME[,NAME] --mode sensor --jobs J --out DIR

Writes DIR/results.json ({variant: {condition: {...}}}; trials in held-out worlds under 'CONDITION@heldout'),
DIR/trials.jsonl (one line per trial), DIR/table.md (our figures beside the paper's) and DIR/*.png plots. Each
trial of a condition uses the same seed for every variant (paired comparison): trial i runs with seed
S*1000 + i on world i mod len(worlds).
"""
import argparse
import json
import math
import os
import sys
import time

from hf_evaluation import distribute, metrics as M
from hf_evaluation.paper import (CONDITIONS, DEFAULT_TRIALS, HELDOUT, HELDOUT_WORLDS, LABELS, PAPER, PAPER_TRIALS,
                                 TITLES, TUNED_WORLDS, VARIANTS, world_group)
from hf_evaluation.runner import TrialSpec, check_overrides, run_trial


def fail(msg):
    """Bad input or an unusable backend: the message alone (no traceback) and exit status 2."""
    print(msg, file=sys.stderr, flush=True)
    raise SystemExit(2)


def _csv(s):
    return [x.strip() for x in s.split(',') if x.strip()]


def parse_args(argv=None):
    ap = argparse.ArgumentParser(prog='evaluate.sh', description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--condition', default='markers,courses', help='comma list of ' + ', '.join(CONDITIONS))
    ap.add_argument('--variants', default=','.join(VARIANTS), help='comma list of ' + ', '.join(VARIANTS))
    ap.add_argument('--trials', default='0', help="trials per condition: N, or one N per --condition "
                    "(e.g. 30,15); 0 = the paper's 75 / 15, crowd 45")
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--world', default='tuned', help='comma list of world names or paths of world files, or a group: '
                    'tuned (%s, the default), heldout (%s; reported apart)' % (', '.join(TUNED_WORLDS),
                                                                               ', '.join(HELDOUT_WORLDS)))
    ap.add_argument('--mode', default='sensor', choices=('sensor', 'rendered'))
    ap.add_argument('--jobs', type=int, default=max(1, (os.cpu_count() or 2)))
    ap.add_argument('--ray', default='', metavar='ADDRESS|local',
                    help='run every trial as a Ray task: on the running cluster at ADDRESS (HOST:PORT of '
                    '`ray start --head`), or "local" to start one of --jobs CPUs for this run')
    ap.add_argument('--out', default='eval_output')
    ap.add_argument('--max-time', type=float, default=240.0, help='sim-time cap per trial (s)')
    ap.add_argument('--override', default='{}', help='JSON overrides for experiments, e.g. '
                    '\'{"controller": {"goal_lead_time": 0}, "exclude_target_radius": 0.6}\'')
    ap.add_argument('--no-plots', action='store_true')
    ap.add_argument('--aggregate-only', action='store_true',
                    help='do not run: rebuild results.json, table.md and plots from DIR/trials.jsonl')
    args = ap.parse_args(argv)
    args.condition = _csv(args.condition)
    args.variants = _csv(args.variants)
    bad = [c for c in args.condition if c not in CONDITIONS]
    if bad:
        ap.error('unknown condition(s) %s; known: %s' % (', '.join(bad), ', '.join(CONDITIONS)))
    bad = [v for v in args.variants if v not in VARIANTS]
    if bad:
        ap.error('unknown variant(s) %s; known: %s' % (', '.join(bad), ', '.join(VARIANTS)))
    try:
        n = [int(x) for x in _csv(args.trials)]
    except ValueError:
        ap.error('--trials must be N or N,M (integers)')
    if len(n) == 1:
        n = n * len(args.condition)
    if len(n) != len(args.condition) or min(n) < 0 or args.jobs < 1:
        ap.error('--trials needs one value or one per condition, all >= 0; --jobs >= 1')
    args.trials = dict(zip(args.condition, n))
    try:
        args.override = json.loads(args.override)
    except ValueError as e:
        ap.error('--override is not JSON: %s' % e)
    try:
        check_overrides(args.override)
    except ValueError as e:
        ap.error('--override: %s' % e)
    return args


def select_worlds(spec):
    """--world: groups expanded, every world loaded once (a world that does not load: exit 2 before any trial)."""
    names = []
    for w in _csv(spec):
        names += list({'tuned': TUNED_WORLDS, HELDOUT: HELDOUT_WORLDS}.get(w, [w]))
    if not names:
        fail('evaluate: --world names no world')
    try:
        from hf_sim.world import load_world
    except ImportError as err:
        raise SystemExit('evaluate: hf_sim is not importable (%s); run launch_scripts/setup.sh and '
                         'source launch_scripts/env.bash' % err)
    for w in names:
        try:
            load_world(w)
        except Exception as err:
            fail('evaluate: world %r does not load: %s' % (w, err))
    return names


def _world(trial):
    """The world of a trial record (records of runs before the world was recorded: the tuned rotation)."""
    return trial.get('world', TUNED_WORLDS[0])


def cell_key(condition, world):
    """results.json's key of a trial: its condition, with '@heldout' for a world the stack was not tuned in."""
    return condition if world_group(world) == 'tuned' else '%s@%s' % (condition, HELDOUT)


def make_specs(args, worlds):
    specs = []
    for cond in args.condition:
        n = args.trials[cond] or DEFAULT_TRIALS[cond]
        for i in range(n):
            for v in args.variants:
                specs.append(TrialSpec(variant=v, condition=cond, trial=i, seed=args.seed * 1000 + i,
                                       world=worlds[i % len(worlds)], mode=args.mode, max_time=args.max_time,
                                       overrides=args.override))
    # interleave: trial index first, so a run stopped early still has balanced variants and conditions
    specs.sort(key=lambda s: (s.trial / float(args.trials[s.condition] or DEFAULT_TRIALS[s.condition]),
                              s.condition, s.variant))
    return specs


def fmt(x, nd=2):
    return '–' if x is None or (isinstance(x, float) and not math.isfinite(x)) else ('%.*f' % (nd, x))


def table_keys(results, conditions):
    """The cells of a run, in table order: each condition in the tuned worlds, then in the held-out ones."""
    have = {k for r in results.values() for k in r}
    return [k for c in conditions for k in (c, '%s@%s' % (c, HELDOUT)) if k in have]


def _title(key, worlds=None):
    cond, _, group = key.partition('@')
    t = '%s (%s)' % (TITLES[cond], cond)
    if group:
        t += ', held-out worlds' + (' (%s)' % ', '.join(worlds) if worlds else '') + ': not tuned in'
    return t


def table_markdown(results, variants, conditions, worlds=None):
    """worlds: {cell key: world names} for the titles (optional)."""
    lines = []
    for key in table_keys(results, conditions):
        cond = key.partition('@')[0]
        lines.append('\n### %s\n' % _title(key, (worlds or {}).get(key)))
        lines.append('| Variant | Avg. speed while the target walks (m/s) ours / paper | Avg. following dist., '
                     'lidar range to the body (m) ours / paper | Avg. dist. to obstacles, lidar range (m) ours / '
                     'paper | Footprint clearance avg / min (m) | Collisions | # losing target ours / paper | '
                     '# following wrong person ours / paper | Speed ratio to the target while it walks | '
                     "Target's speed while walking (m/s) | Following dist. while walking (m) | "
                     'Avg. speed, all followed steps (m/s) | Centre distance (m) |')
        lines.append('|---|---|---|---|---|---|---|---|---|---|---|---|---|')
        for v in [x for x in VARIANTS if x in variants]:
            r = results.get(v, {}).get(key)
            if r is None:
                continue
            p = PAPER.get(cond, {}).get(v)
            pt = PAPER_TRIALS.get(cond)
            n = r['trials']
            g = lambda k: fmt(r.get(k, math.nan))  # noqa: E731
            pp = (lambda i, nd: ' / %.*f' % (nd, p[i])) if p else (lambda i, nd: ' / –')  # noqa: E731
            pc = (lambda i: ' / %d/%d' % (p[i], pt)) if p else (lambda i: ' / –')  # noqa: E731
            lines.append('| %s | %s%s | %s%s | %s%s | %s / %s | %d | %d/%d%s | %d/%d%s | %s | %s | %s | %s | %s |' % (
                LABELS[v], g('avg_speed'), pp(0, 2), g('avg_follow_dist'), pp(1, 1), g('avg_obstacle_dist'), pp(2, 2),
                g('avg_obstacle_clearance'), g('min_obstacle_clearance'), r['collisions'], r['lost'], n, pc(3),
                r['wrong_person'], n, pc(4), g('speed_ratio_walking'), g('target_avg_speed_walking'),
                g('avg_follow_dist_target_walking'), g('avg_speed_all_steps'), g('avg_follow_dist_centre')))
    return '\n'.join(lines) + '\n'


def world_table_markdown(trials, variants, conditions):
    """One row per variant, condition and world: where a figure comes from (held-out worlds one by one)."""
    ok = [t for t in trials if t.get('ok')]
    worlds = []
    for t in ok:
        if _world(t) not in worlds:
            worlds.append(_world(t))
    if len(worlds) < 2:
        return ''
    lines = ['\n### Per world\n', '| Variant | Condition | World | Group | Trials | Avg. speed while walking (m/s) | '
             'Following dist., lidar range (m) | Lost | Wrong person | Collisions |', '|---|---|---|---|---|---|---|---|---|---|']
    for c in conditions:
        for v in [x for x in VARIANTS if x in variants]:
            for w in worlds:
                ts = [t for t in ok if t['variant'] == v and t['condition'] == c and _world(t) == w]
                if not ts:
                    continue
                a = M.aggregate(sorted(ts, key=lambda t: t['trial']))
                lines.append('| %s | %s | %s | %s | %d | %s | %s | %d/%d | %d/%d | %d |' % (
                    LABELS[v], c, w, world_group(w), a['trials'], fmt(a['avg_speed']), fmt(a['avg_follow_dist']),
                    a['lost'], a['trials'], a['wrong_person'], a['trials'], a['collisions']))
    return '\n'.join(lines) + '\n'


def plots(results, trials, variants, conditions, out):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    vs = [x for x in VARIANTS if x in variants]
    keys = [('avg_speed', 'avg. speed, target walking (m/s)', 0),
            ('avg_follow_dist', 'avg. following distance, lidar range (m)', 1),
            ('avg_obstacle_dist', 'avg. distance to obstacles (m)', 2), ('lost', '# lost', 3),
            ('wrong_person', '# wrong person', 4)]
    for key in table_keys(results, conditions):
        cond = key.partition('@')[0]
        fig, axes = plt.subplots(1, len(keys), figsize=(4 * len(keys), 4))
        for ax, (k, label, pi) in zip(axes, keys):
            ours = [results.get(v, {}).get(key, {}).get(k, math.nan) for v in vs]
            paper = [PAPER[cond][v][pi] if cond in PAPER else math.nan for v in vs]
            if k in ('lost', 'wrong_person'):
                ours = [o / max(1, results.get(v, {}).get(key, {}).get('trials', 1)) for o, v in zip(ours, vs)]
                paper = [p / PAPER_TRIALS[cond] if cond in PAPER else math.nan for p in paper]
                label = label + ' (fraction of trials)'
            x = range(len(vs))
            ax.bar([i - 0.2 for i in x], ours, 0.4, label='simulation')
            ax.bar([i + 0.2 for i in x], paper, 0.4, label='paper')
            if k == 'avg_speed':     # the target's own speed over the same steps: no follower gets above it
                ceiling = [results.get(v, {}).get(key, {}).get('target_avg_speed_walking', math.nan) for v in vs]
                ax.scatter([i - 0.2 for i in x], ceiling, marker='_', s=300, color='k', zorder=3,
                           label="target's own speed")
            ax.set_xticks(list(x))
            ax.set_xticklabels([LABELS[v].replace('Ours_', '') for v in vs], rotation=60, fontsize=8)
            ax.set_title(label, fontsize=9)
        axes[0].legend(fontsize=8)
        fig.suptitle('condition: %s' % key)
        fig.tight_layout()
        fig.savefig(os.path.join(out, 'table_%s.png' % key.replace('@', '_')), dpi=90)
        plt.close(fig)
    # per-trial distributions of speed and following distance
    for key in table_keys(results, conditions):
        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        for ax, k in zip(axes, ('avg_speed', 'avg_follow_dist')):
            data = [[t[k] for t in trials if t.get('ok') and t['variant'] == v and
                     cell_key(t['condition'], _world(t)) == key and math.isfinite(t[k])] for v in vs]
            ax.boxplot([d if d else [math.nan] for d in data], labels=[LABELS[v].replace('Ours_', '') for v in vs])
            ax.tick_params(axis='x', rotation=60, labelsize=8)
            ax.set_title('%s per trial (%s)' % (k, key), fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(out, 'trials_%s.png' % key.replace('@', '_')), dpi=90)
        plt.close(fig)


def main(argv=None):
    args = parse_args(argv)
    worlds = select_worlds(args.world)
    os.makedirs(args.out, exist_ok=True)
    if args.aggregate_only:
        return write_outputs(args, [json.loads(l) for l in open(os.path.join(args.out, 'trials.jsonl'))
                                    if l.strip()], None, argv)
    specs = make_specs(args, worlds)
    if args.ray and args.ray != 'local':
        try:   # before any trial: an unreachable head is a message, not a hang
            distribute.check_reachable(args.ray)
        except distribute.BackendError as err:
            fail('evaluate: %s' % err)
    # preflight: every real core must import and build for each variant and condition, with the overrides (a
    # misspelled key inside a section is a message and exit 2 instead of 630 failed trials)
    from hf_evaluation.runner import make_components
    try:
        for v, c in sorted({(s.variant, s.condition) for s in specs}):
            make_components(next(s for s in specs if s.variant == v and s.condition == c)).sim.close()
    except ImportError as err:
        raise SystemExit('evaluate: a core module cannot be imported (%s); build the workspace '
                         '(launch_scripts/setup.sh) and source launch_scripts/env.bash' % err)
    except Exception as err:
        fail('evaluate: cannot build the cores: %s: %s' % (type(err).__name__, err))
    print('evaluate: %d trials (%s x %s, worlds %s, mode %s) on %s -> %s' % (
        len(specs), ','.join(args.variants), ','.join(args.condition), ','.join(worlds), args.mode,
        ('Ray at %s' % args.ray) if args.ray else '%d job(s)' % args.jobs, args.out), flush=True)
    try:
        from tqdm import tqdm
    except ImportError:
        tqdm = None
    t0 = time.time()
    trials = []
    with open(os.path.join(args.out, 'trials.jsonl'), 'w') as log:
        try:
            it = distribute.run_trials(specs, args.jobs, args.ray or None)
        except distribute.BackendError as err:
            fail('evaluate: %s' % err)
        bar = tqdm(total=len(specs), unit='trial', file=sys.stderr) if tqdm else None
        try:
            for r in it:
                trials.append(r)
                log.write(json.dumps({k: v for k, v in r.items() if k != 'trace'}) + '\n')
                log.flush()
                if bar:
                    bar.update(1)
                    bar.set_postfix_str('%s/%s #%d %s' % (r['variant'], r['condition'], r['trial'],
                                                          'ok' if r['ok'] else 'FAILED'))
                if not r['ok']:
                    print('\nevaluate: trial %s/%s #%d (seed %d) failed: %s' % (
                        r['variant'], r['condition'], r['trial'], r['seed'], r['error']), file=sys.stderr, flush=True)
                    if r['error'].startswith('ImportError'):
                        raise SystemExit('evaluate: aborting: a core stopped importing mid-run (%s)' % r['error'])
        except distribute.BackendError as err:
            fail('evaluate: %s' % err)
        finally:
            it.close()
            if bar:
                bar.close()
    return write_outputs(args, trials, time.time() - t0, argv)


def write_outputs(args, trials, wall, argv):
    failed = [t for t in trials if not t['ok']]
    results = {}
    worlds = {}
    for t in trials:
        if t['ok']:
            key = cell_key(t['condition'], _world(t))
            if _world(t) not in worlds.setdefault(key, []):
                worlds[key].append(_world(t))
    for v in args.variants:
        for c in args.condition:
            for key in (c, '%s@%s' % (c, HELDOUT)):
                # in trial order: the same figures whichever backend ran them and in whatever order they finished
                ok = sorted((t for t in trials if t['ok'] and t['variant'] == v and t['condition'] == c and
                             cell_key(c, _world(t)) == key), key=lambda t: t['trial'])
                if ok:
                    results.setdefault(v, {})[key] = M.aggregate(ok)
    with open(os.path.join(args.out, 'results.json'), 'w') as f:
        json.dump(results, f, indent=2, sort_keys=True)
    md = ['# Evaluation: simulation vs. paper', '',
          'Command: `launch_scripts/evaluate.sh %s`' % ' '.join(argv if argv is not None else sys.argv[1:]),
          ('Wall time: %.0f s on %d job(s); ' % (wall, args.jobs) if wall is not None else
           'Aggregated from trials.jsonl; ') + '%d trials, %d failed.' % (len(trials), len(failed)),
          table_markdown(results, args.variants, args.condition, worlds),
          world_table_markdown(trials, args.variants, args.condition)]
    with open(os.path.join(args.out, 'table.md'), 'w') as f:
        f.write('\n'.join(md))
    if not args.no_plots and results:
        plots(results, trials, args.variants, args.condition, args.out)
    print('\n'.join(md))
    print('evaluate: wrote %s/results.json, table.md%s' % (args.out, '' if args.no_plots else ', plots'))
    if failed:
        print('evaluate: %d trial(s) failed; first error: %s' % (len(failed), failed[0]['error']),
              file=sys.stderr)
        return 2
    return 0


if __name__ == '__main__':
    sys.exit(main())
