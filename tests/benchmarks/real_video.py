#!/usr/bin/env python3
"""Follow single targets through the shared real sequences with follow_video's cores; one row per target.

    python3 tests/benchmarks/real_video.py [--variants ours,wo_reid,...] [--modes online,paper] [--sequences ...]
        [--param key=value ...] [--cli] [--loso] [--cache DIR] [--doc [MD]]

Sequences (../shared, i.e. /work/shared beside the clone; the benchmark says so and exits 0 when absent):
TUD-Campus (the mp4 + mot15 gt; targets 4, 5), PETS09-S2L1 frames 1-100 (img1_first100; targets 9, 11, 12,
15, 19), PETS09-S3MF1 (mot15_extra; targets 1-7 whose first 25 frames leave >= 30 to follow). REG: the
target's gt boxes in its first 25 frames (from its first gt row). Then every later frame is scored:
recall (claims at IoU >= 0.5 with the target over the frames where it is >= 50 % unoccluded by nearer people),
precision, wrong frames (claims at IoU >= 0.5 with someone else), the longest wrong run, wrong episodes
(>= 5 frames in a row), the median frames to re-acquire after >= 10 frames hidden, and frames/s.

Perception runs once per sequence (every frame with embeddings, cached in --cache); each run then gets the
embeddings only on the frames where the nodes' timing (hf_perception.embedding_gate) computes them, which is
what follow_video does (--cli runs follow_video.sh itself for `ours` and checks its OUT.txt is identical).
frames/s = frames / (detection time + embedding time of the frames that got embeddings + tracking time).
When ../shared/tools/realvideo_score.py is there, every run's claims are scored by it too and the two must
agree (printed). --loso: leave-one-sequence-out check of the online re-id, continuity and sort/low_max_gap
settings (grid below).
--losses: where recall is lost (every visible frame without a correct claim, by what happened on it).
"""
import argparse
import copy
import hashlib
import json
import math
import os
import pickle
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
for _p in ('00_interfaces/hf_common', '10_perception/hf_perception', '20_tracking/hf_tracking',
           '30_following/hf_following'):
    sys.path.insert(0, os.path.join(ROOT, 'src', _p, 'src'))

from hf_common import types as T  # noqa: E402
from hf_common.geometry import iou  # noqa: E402
from hf_following import follow_video as FV  # noqa: E402

SHARED = os.environ.get('HF_SHARED', os.path.join(ROOT, '..', 'shared'))
if not os.path.isdir(SHARED) and os.path.isdir('/work/shared'):
    SHARED = '/work/shared'
SEQUENCES = {
    'TUD-Campus': dict(input='data/video/MOT15_TUD-Campus.mp4', gt='data/mot15/TUD-Campus/gt/gt.txt',
                       fps=25.0, last=71, targets=(4, 5)),
    'PETS09-S2L1': dict(input='data/mot15/PETS09-S2L1/img1_first100', gt='data/mot15/PETS09-S2L1/gt/gt.txt',
                        fps=7.0, last=100, targets=(9, 11, 12, 15, 19)),
    'PETS09-S3MF1': dict(input='data/mot15_extra/PETS09-S3MF1/img1', gt='data/mot15_extra/PETS09-S3MF1/gt/gt.txt',
                         fps=7.0, last=107, targets=(1, 2, 3, 4, 5, 6, 7)),
}
REG_FRAMES = 25
DOC = os.path.join(ROOT, 'docs', 'hf_tracking.md')
DOC_BEGIN, DOC_END = '<!-- REAL-VIDEO-BEGIN -->', '<!-- REAL-VIDEO-END -->'
MIN_FOLLOW = 30
VARIANTS = ('ours', 'wo_reid', 'wo_motion', 'wo_face', 'wo_torso')
MODES = ('online', 'paper')
# the online re-id settings, and the track-continuity cosine of the default torso model ({} = off; 0.31 =
# hf_perception's pairwise threshold of that model)
LOSO_GRID = [dict(online_l2=l2, online_cosine_floor=cf) for l2 in (0.003, 0.01, 0.03) for cf in (0.0, 0.05, 0.1)] + \
    [dict(continuity_thresholds=({'hf_torso_market_v1': v} if v else {})) for v in (None, 0.31, 0.4, 0.5, 0.6)]
# and how long a missed track may be re-attached by a low-score detection (sort/low_max_gap, s; 0 = ByteTrack's
# previous frame only), over the bringup yaml's other sort settings
LOW_MAX_GAPS = (0.0, 0.3, 0.5, 1.0)


def loso_grid():
    sort = dict(FV._bringup_yaml('hf_tracking.yaml').get('core', {}).get('sort', {}))
    return LOSO_GRID + [dict(sort=dict(sort, low_max_gap=g)) for g in LOW_MAX_GAPS]


# ---------------------------------------------------------------------------------------------------- scoring
def load_gt(path):
    rows = [[float(v) for v in line.split(',')[:7]] for line in open(path) if line.strip()]
    return np.asarray(rows, float).reshape(-1, 7)


def _unoccluded(box, others):
    """Share of `box` not covered by the boxes of people nearer the camera (their bottom edge lower)."""
    x, y, w, h = box
    if w <= 0 or h <= 0:
        return 0.0
    free = np.ones((max(1, int(h)), max(1, int(w))), bool)
    for o in others:
        if o[1] + o[3] <= y + h:
            continue
        c0, r0 = int(max(0, o[0] - x)), int(max(0, o[1] - y))
        c1, r1 = int(min(w, o[0] + o[2] - x)), int(min(h, o[1] + o[3] - y))
        if c1 > c0 and r1 > r0:
            free[r0:r1, c0:c1] = False
    return float(free.mean())


def score_claims(gt, target, first, claims, last):
    """claims: {frame: (x, y, w, h)}. The measures of the issue (definitions: module docstring)."""
    gt = gt[gt[:, 6] != 0]
    frames = sorted(int(f) for f in set(gt[:, 0]) if first <= f <= last)
    res = dict(frames=len(frames), visible=0, correct=0, wrong=0, stray=0)
    seq = []
    for f in frames:
        rows = gt[gt[:, 0] == f]
        mine = rows[rows[:, 1] == target]
        others = [r[2:6] for r in rows if r[1] != target]
        vis = len(mine) > 0 and _unoccluded(mine[0][2:6], others) >= 0.5
        res['visible'] += int(vis)
        c = claims.get(f)
        if c is None:
            k = '-'
        elif len(mine) and iou(c, mine[0][2:6]) >= 0.5:
            k = 'c'
        elif any(iou(c, o) >= 0.5 for o in others):
            k = 'w'
        else:
            k = 's'
        if k != '-':
            res[{'c': 'correct', 'w': 'wrong', 's': 'stray'}[k]] += 1
        seq.append((k, vis))
    n_claims = res['correct'] + res['wrong'] + res['stray']
    res['recall'] = round(sum(1 for k, v in seq if k == 'c' and v) / max(res['visible'], 1), 3)
    res['precision'] = round(res['correct'] / max(n_claims, 1), 3)
    run, longest, episodes = 0, 0, 0
    for k, _ in seq:
        run = run + 1 if k == 'w' else 0
        episodes += int(run == 5)
        longest = max(longest, run)
    res['wrong_episodes'], res['longest_wrong'] = episodes, longest
    gaps, hidden, since = [], 0, None
    for i, (k, v) in enumerate(seq):
        if since is not None:
            if k == 'c':
                gaps.append(i - since)
                since = None
            continue
        if v:
            if hidden >= 10:
                if k == 'c':
                    gaps.append(0)
                else:
                    since = i
            hidden = 0
        else:
            hidden += 1
    res['reacquire'] = float(np.median(gaps)) if gaps else None
    res['reappearances'] = len(gaps) + int(since is not None)
    return res


def reference_score(gt_path, target, first, claims_path, last):
    tool = os.path.join(SHARED, 'tools', 'realvideo_score.py')
    if not os.path.isfile(tool):
        return None
    out = subprocess.run([sys.executable, tool, gt_path, str(target), str(first), claims_path, '--last', str(last)],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)


# ---------------------------------------------------------------------------------------------------- perception
def perception_cache(name, seq, cache_dir, pcfg):
    """[(frame, PersonFrame with every embedding, detect s, embed s)] of a sequence, computed once."""
    from hf_perception.pipeline import PerceptionPipeline
    from hf_perception import models
    mdir = models.model_dir(pcfg.get('model_dir', ''))
    h = hashlib.sha256(json.dumps(pcfg, sort_keys=True).encode())
    for f in sorted(os.listdir(mdir)):          # the model contents (a re-export with equal bytes keeps the cache)
        h.update(f.encode())
        with open(os.path.join(mdir, f), 'rb') as fh:
            h.update(hashlib.sha256(fh.read()).digest())
    wdir = os.path.join(ROOT, 'src/10_perception/hf_perception/src/hf_perception/weights')
    for f in sorted(os.listdir(wdir)):          # the re-ID networks that ship in the package
        if f.endswith('.onnx'):
            with open(os.path.join(wdir, f), 'rb') as fh:
                h.update(hashlib.sha256(fh.read()).digest())
    for src in ('pipeline.py', 'torso.py', 'face.py', 'detector.py', 'geometry.py', 'models.py'):
        h.update(open(os.path.join(ROOT, 'src/10_perception/hf_perception/src/hf_perception', src), 'rb').read())
    path = os.path.join(cache_dir, '%s-%s.pkl' % (name, h.hexdigest()[:16]))
    if os.path.isfile(path):
        with open(path, 'rb') as f:
            return pickle.load(f)
    cfg = dict(pcfg, use_face=True, use_torso=True)
    pipe = PerceptionPipeline(cfg, where='real_video')
    out = []
    src = FV.FrameSource(os.path.join(SHARED, seq['input']))
    t_all = time.perf_counter()
    for n, img in src:
        if n > seq['last']:
            break
        fr = pipe.process(img, stamp=0.0, camera=FV.CAMERA, frame_id='video', compute_embeddings=True)
        tm = pipe.timings
        out.append((n, fr, tm['detect'], tm['total'] - tm['detect']))
        if n % 20 == 0:
            print('  perception %s: frame %d (%.1f s)' % (name, n, time.perf_counter() - t_all), file=sys.stderr)
    os.makedirs(cache_dir, exist_ok=True)
    with open(path + '.tmp', 'wb') as f:
        pickle.dump(out, f)
    os.replace(path + '.tmp', path)
    return out


def cached_perceive(cache, use_face, use_torso):
    by_frame = {n: (fr, td, te) for n, fr, td, te in cache}
    spent = {'s': 0.0}

    def perceive(n, stamp, emb):
        fr, td, te = by_frame[n]
        out = copy.deepcopy(fr)
        out.stamp = stamp
        out.embeddings_computed = bool(emb)
        for p in out.persons:
            if not emb or not use_face:
                p.face_embedding, p.face_model = None, ''
            if not emb or not use_torso:
                p.torso_embedding, p.torso_model = None, ''
        spent['s'] += td + (te if emb else 0.0)
        return out
    return perceive, spent


# ---------------------------------------------------------------------------------------------------- runs
def reg_rows(gt, target):
    mine = gt[gt[:, 1] == target]
    first = int(mine[:, 0].min())
    return {int(r[0]): tuple(r[2:6]) for r in mine if r[0] < first + REG_FRAMES}


def run_one(name, seq, cache, gt, target, variant, mode, params, losses=None):
    """One run; `losses` (a dict) gets the lost-recall breakdown of the run (frame_losses)."""
    from hf_perception.embedding_gate import EmbeddingGate
    from hf_tracking.target_tracker import TargetTracker
    reg = reg_rows(gt, target)
    tcfg, pcfg, gcfg = FV.make_config(variant, list(params) + ['tracker.reid_mode=' + mode], seq['fps'])
    tt = TargetTracker(tcfg)
    perceive, spent = cached_perceive(cache, pcfg['use_face'], pcfg['use_torso'])
    fol = FV.VideoFollower(tt, perceive, EmbeddingGate(gcfg['embedding_rate'], gcfg['max_embedding_rate']),
                           seq['fps'])
    source = [(n, n) for n, _, _, _ in cache if n <= seq['last']]
    note = ''
    frames = []
    try:
        rows, summ = FV.run(source, reg, fol, on_frame=(lambda r, _img: frames.append(frame_record(fol.tt, r)))
                            if losses is not None else None)
    except FV.InputError as err:          # e.g. w/o torso: no face big enough in any REG frame
        rows, summ, note = [], FV.RunSummary(frames=len(source)), str(err).split(': ', 1)[-1]
    claims = {}
    for r in rows:
        v = r.split(',')
        claims[int(v[0])] = tuple(float(x) for x in v[2:6])
    first = max(reg) + 1
    res = score_claims(gt, target, first, claims, seq['last'])
    res['fps'] = round(summ.frames / max(spent['s'] + summ.tracking_s, 1e-9), 1) if summ.frames and spent['s'] else 0.0
    res['reg_samples'] = summ.registration.torso_samples if summ.registration else 0
    res['first'] = first
    res['note'] = note
    if losses is not None:
        losses.update(frame_losses(gt, target, first, seq['last'], frames, by_frame={n: fr for n, fr, _, _ in cache}))
        res['unwritten'] = sum(1 for f in frames if f['stage'] == 'follow' and f['state'] == T.TRACKING) - len(rows)
    return res, rows


# ---------------------------------------------------------------------------------------------------- losses
LOSS_KINDS = ('correct', 'no_detection', 'no_track', 'reid_wait', 'reid_below', 'reid_rejected', 'reid_ambiguous',
              'reid_confirming', 'other_state', 'claim_low_iou', 'claim_other')
LOSS_DOC = {
    'no_detection': 'no detection (any published score) at IoU >= 0.5 with the target',
    'no_track': "the target's detection carries no confirmed track",
    'reid_wait': 're-identifying (REIDENTIFYING or SEARCHING), no embeddings on this frame',
    'reid_below': "re-identifying, the target's track scores below the threshold",
    'reid_rejected': "re-identifying, the target's track was dropped by a swap check (swap_reject_time)",
    'reid_ambiguous': "re-identifying, the target's track is above the threshold but not reid_margin ahead",
    'reid_confirming': "re-identifying, the target's track wins but awaits reid_confirmations",
    'other_state': 'neither TRACKING nor re-identifying',
    'claim_low_iou': 'claimed a box on the target at 0.1 < IoU < 0.5',
    'claim_other': 'claimed someone else or nothing',
}


def frame_record(tt, r):
    """What frame_losses needs of one frame: state, claimed box, the tracks, the target track, the status."""
    tracks = r.tracks.persons if r.tracks is not None else []
    rec = dict(frame=r.frame, stage=r.stage, state=r.info.state, bbox=r.info.bbox, emb=r.embeddings,
               message=r.info.message, target_id=tt.cameras[FV.CAMERA].target_id,
               tracks=[(tuple(p.bbox), p.track_id) for p in tracks], scores={}, margin=tt.cfg['reid_margin'])
    if r.stage == 'follow' and r.info.state in (T.REIDENTIFYING, T.SEARCHING) and tt.bank is not None:
        valid = [p for p in tracks if T.box_valid(p.bbox)]
        for p in valid:
            if p.track_id != T.NO_TRACK:
                rec['scores'][p.track_id] = tt._score(tt._embeddings(p)).excess
        rec['rejected'] = {k[1] for k, until in tt.rejected_tracks.items() if r.info.stamp < until}
    return rec


def frame_losses(gt, target, first, last, frames, by_frame):
    """Counts of LOSS_KINDS over the frames where the target is visible (the recall's denominator)."""
    gt = gt[gt[:, 6] != 0]
    out = {k: 0 for k in LOSS_KINDS}
    for rec in frames:
        f = rec['frame']
        if rec['stage'] != 'follow' or f < first or f > last:
            continue
        rows = gt[gt[:, 0] == f]
        mine = rows[rows[:, 1] == target]
        others = [r[2:6] for r in rows if r[1] != target]
        if not len(mine) or _unoccluded(mine[0][2:6], others) < 0.5:
            continue
        box = mine[0][2:6]
        if rec['state'] == T.TRACKING and rec['bbox'] is not None:
            o = iou(rec['bbox'], box)
            out['correct' if o >= 0.5 else 'claim_low_iou' if o > 0.1 else 'claim_other'] += 1
            continue
        dets = [p.bbox for p in by_frame[f].persons]
        if not dets or max(iou(d, box) for d in dets) < 0.5:
            out['no_detection'] += 1
            continue
        tb = max(rec['tracks'], key=lambda t: iou(t[0], box), default=None)
        if tb is None or iou(tb[0], box) < 0.5 or tb[1] == T.NO_TRACK:
            out['no_track'] += 1
            continue
        tid = tb[1]
        if rec['state'] not in (T.REIDENTIFYING, T.SEARCHING):
            out['other_state'] += 1
        elif not rec['emb']:
            out['reid_wait'] += 1
        elif tid in rec.get('rejected', ()):
            out['reid_rejected'] += 1
        else:
            mine_s = rec['scores'].get(tid, float('nan'))
            rest = [v for k, v in rec['scores'].items() if k != tid and math.isfinite(v)]
            if not math.isfinite(mine_s) or mine_s < 0:
                out['reid_below'] += 1
            elif rest and max(rest) > mine_s - rec['margin']:
                out['reid_ambiguous'] += 1
            else:
                out['reid_confirming'] += 1
    return out


def fmt_row(name, target, variant, mode, r):
    re_ = '-' if r['reacquire'] is None else '%g' % r['reacquire']
    return '| %s | %d | %s | %s | %d | %d | %.3f | %.3f | %d | %d | %d | %s | %.1f |%s' % (
        name, target, variant, mode if variant != 'wo_reid' else '-', r['frames'], r['visible'], r['recall'],
        r['precision'], r['wrong'], r['longest_wrong'], r['wrong_episodes'], re_, r['fps'],
        ' %s |' % r['note'] if r.get('note') else ' |')


HEADER = ('| sequence | target | variant | reid_mode | frames | visible | recall | precision | wrong | longest wrong '
          '| wrong runs >= 5 | re-acquire (frames) | frames/s | note |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|')


def summarise(results):
    """Pooled over targets: recall and precision of the pooled frames; worst longest run; episodes."""
    vis = sum(r['visible'] for r in results)
    rec = sum(r['recall'] * r['visible'] for r in results) / max(vis, 1)
    claims = sum(r['correct'] + r['wrong'] + r['stray'] for r in results)
    prec = sum(r['correct'] for r in results) / max(claims, 1)
    return dict(recall=rec, precision=prec, wrong=sum(r['wrong'] for r in results),
                longest=max([r['longest_wrong'] for r in results] or [0]),
                episodes=sum(r['wrong_episodes'] for r in results),
                min_recall=min([r['recall'] for r in results] or [0]),
                min_precision=min([r['precision'] for r in results if r['correct'] + r['wrong'] + r['stray']]
                                  or [1.0]),
                fps=float(np.mean([r['fps'] for r in results])) if results else 0.0)


def meets(s):
    return s['precision'] >= 0.97 and s['episodes'] == 0 and s['longest'] < 5 and s['recall'] >= 0.75


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--variants', default=','.join(VARIANTS))
    ap.add_argument('--modes', default=','.join(MODES))
    ap.add_argument('--sequences', default=','.join(SEQUENCES))
    ap.add_argument('--targets', default='', help='only these target ids (comma list)')
    ap.add_argument('--param', action='append', default=[], metavar='KEY=VALUE', help='as follow_video --param')
    ap.add_argument('--cache', default=os.path.join(tempfile.gettempdir(), 'hf_real_video_cache'))
    ap.add_argument('--cli', action='store_true', help='also run follow_video.sh (ours, default mode) per target '
                    'and check its OUT.txt equals the cached run')
    ap.add_argument('--loso', action='store_true', help='leave-one-sequence-out check of the online re-id and '
                    'continuity settings and sort/low_max_gap')
    ap.add_argument('--loso-grid', default='', metavar='JSON',
                    help='another grid for --loso: a JSON list of dicts of TargetTracker keys')
    ap.add_argument('--losses', action='store_true', help='also print where recall is lost (per target and '
                    'pooled: the state of each visible frame without a correct claim)')
    ap.add_argument('--json', help='write every result here')
    ap.add_argument('--doc', nargs='?', const=DOC, default='', metavar='MD',
                    help='write the tables between the REAL-VIDEO markers of this file (default docs/hf_tracking.md)')
    args = ap.parse_args()
    if not os.path.isdir(os.path.join(SHARED, 'data')):
        print('real_video: the shared data (%s) is absent: nothing measured' % SHARED)
        return 0
    _, pcfg, _ = FV.make_config('ours', args.param)
    want_targets = {int(t) for t in args.targets.split(',') if t}
    caches, gts = {}, {}
    for name in args.sequences.split(','):
        seq = SEQUENCES[name]
        caches[name] = perception_cache(name, seq, args.cache, pcfg)
        gts[name] = load_gt(os.path.join(SHARED, seq['gt']))
    jobs = []
    for name in args.sequences.split(','):
        seq = SEQUENCES[name]
        for t in seq['targets']:
            if want_targets and t not in want_targets:
                continue
            mine = gts[name][gts[name][:, 1] == t]
            if len(mine) == 0 or mine[:, 0].min() + REG_FRAMES + MIN_FOLLOW - 1 > seq['last']:
                continue
            jobs.append((name, t))
    variants, modes = args.variants.split(','), args.modes.split(',')
    print(HEADER)
    results, agree, disagree = {}, 0, []
    tmp = tempfile.mkdtemp(prefix='real_video_')
    for variant in variants:
        for mode in (modes if variant != 'wo_reid' else modes[:1]):
            for name, t in jobs:
                seq = SEQUENCES[name]
                lost = {} if args.losses else None
                res, rows = run_one(name, seq, caches[name], gts[name], t, variant, mode, args.param, lost)
                if lost is not None:
                    res['losses'] = lost
                results[(name, t, variant, mode)] = res
                print(fmt_row(name, t, variant, mode, res), flush=True)
                claims_path = os.path.join(tmp, '%s_%d_%s_%s.txt' % (name, t, variant, mode))
                with open(claims_path, 'w') as f:
                    f.write(''.join(r + '\n' for r in rows))
                ref = reference_score(os.path.join(SHARED, seq['gt']), t, res['first'], claims_path, seq['last'])
                if ref is not None:
                    keys = ('frames', 'visible', 'correct', 'wrong', 'stray', 'recall', 'precision',
                            'wrong_episodes', 'longest_wrong', 'reacquire')
                    bad = [k for k in keys if ref[k] != res[k]]
                    if bad:
                        disagree.append((name, t, variant, mode, {k: (res[k], ref[k]) for k in bad}))
                    else:
                        agree += 1
    md = ['Pooled over the %d targets (recall and precision of the pooled frames; measures: precision >= 0.97, '
          'no wrong run >= 5, recall >= 0.75):' % len(jobs), '',
          '| variant | reid_mode | recall | precision | wrong frames | longest wrong | wrong runs >= 5 | lowest '
          'recall | lowest precision | frames/s | measures met |', '|---|---|---|---|---|---|---|---|---|---|---|']
    for variant in variants:
        for mode in (modes if variant != 'wo_reid' else modes[:1]):
            s = summarise([r for (n, t, v, m), r in results.items() if v == variant and m == mode])
            md.append('| %s | %s | %.3f | %.3f | %d | %d | %d | %.3f | %.3f | %.1f | %s |' % (
                variant, mode if variant != 'wo_reid' else '-', s['recall'], s['precision'], s['wrong'],
                s['longest'], s['episodes'], s['min_recall'], s['min_precision'], s['fps'],
                'yes' if meets(s) else 'no'))
    if os.path.isfile(os.path.join(SHARED, 'tools', 'realvideo_score.py')):
        md += ['', 'reference scorer (../shared/tools/realvideo_score.py) agrees on %d of %d runs%s'
               % (agree, agree + len(disagree), '' if not disagree else ': DISAGREES on %s' % disagree)]
    if args.losses:
        md += [''] + loss_tables(results, variants, modes)
    print('\n' + '\n'.join(md))
    if args.cli:
        cli_check(jobs, caches, gts, args.param, tmp)
    if args.loso:
        lines = loso(jobs, caches, gts, args.param, json.loads(args.loso_grid) if args.loso_grid else loso_grid())
        print('\n' + '\n'.join(lines))
        md += [''] + lines
    md += ['', 'Per target:', '', HEADER] + [fmt_row(n, t, v, m, r) for (n, t, v, m), r in results.items()]
    if args.doc:
        write_doc(args.doc, md)
    if args.json:
        with open(args.json, 'w') as f:
            json.dump({'|'.join(map(str, k)): v for k, v in results.items()}, f, indent=1)
    return 1 if disagree else 0


def loss_tables(results, variants, modes):
    """Visible frames of the targets by what happened on them (LOSS_KINDS), pooled per run kind and per target."""
    head = '| variant | reid_mode | target | visible | ' + ' | '.join(LOSS_KINDS) + ' |'
    unwritten = sum(r.get('unwritten', 0) for r in results.values())
    out = ['Where recall is lost: the visible frames by what happened on them (%s). TRACKING frames without an '
           'OUT row: %d.' % ('; '.join('%s = %s' % kv for kv in LOSS_DOC.items()), unwritten), '', head,
           '|' + '---|' * (4 + len(LOSS_KINDS))]
    for variant in variants:
        for mode in (modes if variant != 'wo_reid' else modes[:1]):
            rs = [(k, r) for k, r in results.items() if k[2] == variant and k[3] == mode and 'losses' in r]
            tot = {k: sum(r['losses'][k] for _, r in rs) for k in LOSS_KINDS}
            m = mode if variant != 'wo_reid' else '-'
            out.append('| %s | %s | all | %d | ' % (variant, m, sum(tot.values())) +
                       ' | '.join(str(tot[k]) for k in LOSS_KINDS) + ' |')
            for (n, t, _, _), r in rs:
                out.append('| %s | %s | %s %d | %d | ' % (variant, m, n, t, sum(r['losses'].values())) +
                           ' | '.join(str(r['losses'][k]) for k in LOSS_KINDS) + ' |')
    return out


def cli_check(jobs, caches, gts, params, tmp):
    """follow_video.sh itself on each target (ours, default reid_mode): the same claims as the cached run."""
    print('\nfollow_video.sh (ours, default reid_mode) vs the cached run:')
    for name, t in jobs:
        seq = SEQUENCES[name]
        reg = reg_rows(gts[name], t)
        reg_path = os.path.join(tmp, 'reg_%s_%d.txt' % (name, t))
        with open(reg_path, 'w') as f:
            f.write(''.join('%d,%d,%.2f,%.2f,%.2f,%.2f,1,-1,-1,-1\n' % ((n, t) + tuple(b)) for n, b in sorted(reg.items())))
        out = os.path.join(tmp, 'cli_%s_%d.txt' % (name, t))
        inp = os.path.join(SHARED, seq['input'])
        cmd = [os.path.join(ROOT, 'launch_scripts', 'follow_video.sh'), '--input', inp, '--register', reg_path,
               '--out', out, '--fps', str(seq['fps']), '--quiet'] + sum((['--param', p] for p in params), [])
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if p.returncode != 0:
            print('  %s %d: follow_video.sh failed (%d): %s' % (name, t, p.returncode, p.stderr[-500:]))
            continue
        cli_rows = [r for r in open(out).read().splitlines() if int(r.split(',')[0]) <= seq['last']]
        _, rows = run_one(name, seq, caches[name], gts[name], t, 'ours', FV_default_mode(), params)
        same = [r.split(',')[:6] for r in cli_rows] == [r.split(',')[:6] for r in rows]
        fps_line = [ln for ln in p.stderr.splitlines() if 'frames/s' in ln]
        print('  %s target %d: %s (%d rows); %s; wall %.1f s' % (
            name, t, 'identical claims' if same else 'DIFFERENT claims (%d vs %d rows)' % (len(cli_rows), len(rows)),
            len(cli_rows), fps_line[-1].split(': ', 1)[-1] if fps_line else '', wall))


def FV_default_mode():
    from hf_tracking.target_tracker import SCHEMA
    tcfg, _, _ = FV.make_config('ours', [])
    return tcfg.get('reid_mode', SCHEMA['reid_mode'].default)


def loso(jobs, caches, gts, params, grid=None):
    """For each sequence: pick the grid setting that is best on the other sequences (most precise among those
    without wrong runs, then recall), report it on the held-out one."""
    grid = loso_grid() if grid is None else grid
    out = ['Leave-one-sequence-out (ours, online; grid %s):' % grid, '']
    grid_res = {}
    for i, g in enumerate(grid):
        extra = ['tracker.%s=%r' % kv for kv in g.items()]
        for name, t in jobs:
            grid_res[(i, name, t)], _ = run_one(name, SEQUENCES[name], caches[name], gts[name], t, 'ours', 'online',
                                                list(params) + extra)
    out += ['| held out | chosen on the others | held-out recall | precision | longest wrong | wrong runs >= 5 '
            '| default on held-out: recall | precision |', '|---|---|---|---|---|---|---|---|']
    for held in sorted({n for n, _ in jobs}):
        def key(i, names):
            s = summarise([grid_res[(i, n, t)] for n, t in jobs if n in names])
            return (s['episodes'] == 0, round(s['precision'], 3), round(s['recall'], 3))
        others = {n for n, _ in jobs if n != held}
        best = max(range(len(grid)), key=lambda i: key(i, others))
        s = summarise([grid_res[(best, n, t)] for n, t in jobs if n == held])
        d = summarise([run_one(n, SEQUENCES[n], caches[n], gts[n], t, 'ours', 'online', params)[0]
                       for n, t in jobs if n == held])
        out.append('| %s | %s | %.3f | %.3f | %d | %d | %.3f | %.3f |' % (
            held, grid[best], s['recall'], s['precision'], s['longest'], s['episodes'], d['recall'],
            d['precision']))
    return out


def write_doc(path, md):
    """Replace the text between the REAL-VIDEO markers of `path` by `md` (lines)."""
    text = open(path).read()
    if DOC_BEGIN not in text or DOC_END not in text:
        print('real_video: %s has no %s / %s markers: not written' % (path, DOC_BEGIN, DOC_END))
        return
    head, rest = text.split(DOC_BEGIN, 1)
    tail = rest.split(DOC_END, 1)[1]
    with open(path, 'w') as f:
        f.write(head + DOC_BEGIN + '\n' + '\n'.join(md) + '\n' + DOC_END + tail)
    print('real_video: tables written into %s' % path)


if __name__ == '__main__':
    sys.exit(main())
