"""SORT tracker: identities, birth/death, bad input, MOT files; scored with motmetrics on its shipped TUD data;
the association steps from ByteTrack and OC-SORT on synthetic tracks; time-based ages."""
import os
import re

import motmetrics as mm
import numpy as np
import pytest

from hf_tracking.mot import MotFormatError, read_detections, run_tracker, write_results
from hf_tracking.sort_tracker import SORT_ORIGINAL, SORT_SCHEMA, BoxKalman, SortTracker, box_to_z, \
    sort_original


def test_two_crossing_people_keep_ids():
    trk = SortTracker()
    ids = {}
    for f in range(60):
        a = [20 + 8 * f, 100, 40, 100]
        b = [500 - 8 * f, 300, 40, 100]       # separated vertically: never overlap
        out = trk.update(np.array([a, b]))
        for o in out:
            ids.setdefault(o.det_index, set()).add(o.track_id)
    assert ids[0] == {1} and ids[1] == {2}


def test_birth_needs_min_hits_and_death_after_max_age():
    trk = SortTracker(min_hits=3, max_age=2.0, dt_nominal=1.0)
    box = np.array([[10, 10, 20, 40]])
    for _ in range(5):
        out = trk.update(box)
    assert [o.track_id for o in out] == [1]
    for _ in range(3):
        assert trk.update(np.zeros((0, 4))) == []
    assert trk.tracks == []
    trk.update(box + 200)
    trk.update(box + 200)
    assert trk.update(box + 200)[0].track_id == 2   # a new identity, reported after min_hits


def test_reattach_after_occlusion():
    """A person missing for 5 frames gets the old ID back (original SORT would start a new one)."""
    def run(tracker):
        seen = []
        for f in range(40):
            if 15 <= f < 20:
                dets = np.zeros((0, 4))
            else:
                dets = np.array([[100 + 5 * f, 100, 40, 100]])
            seen += [o.track_id for o in tracker.update(dets)]
        return set(seen)
    assert run(SortTracker()) == {1}
    assert len(run(SortTracker(SORT_ORIGINAL))) == 2


def test_bad_boxes_are_skipped_not_tracked():
    trk = SortTracker()
    dets = np.array([[10, 10, 20, 40], [np.nan, 1, 2, 3], [5, 5, -1, 10], [50, 50, 20, 0]])
    for _ in range(4):
        out = trk.update(dets)
    assert [o.det_index for o in out] == [0]
    assert trk.rejected_boxes == 12
    with pytest.raises(ValueError):
        trk.update(dets, dt=-1.0)
    with pytest.raises(ValueError):
        trk.update(dets, scores=[1.0])


def test_unknown_parameter_is_rejected():
    with pytest.raises(ValueError, match='max_age'):
        SortTracker(max_agee=3)


def test_det_file_errors(tmp_path):
    empty = tmp_path / 'empty.txt'
    empty.write_text('')
    with pytest.raises(MotFormatError, match='empty'):
        read_detections(str(empty))
    unordered = tmp_path / 'unordered.txt'
    unordered.write_text('2,-1,1,1,10,10,1\n1,-1,1,1,10,10,1\n')
    with pytest.raises(MotFormatError, match='out of order'):
        read_detections(str(unordered))
    bad = tmp_path / 'bad.txt'
    bad.write_text('1,-1,nan,1,10,10,1\n1,-1,1,1,-5,10,1\n2,-1,1,1,10,10,1\n')
    frames, n_bad = read_detections(str(bad))
    assert n_bad == 2 and len(frames[1][0]) == 0 and len(frames[2][0]) == 1
    garbage = tmp_path / 'garbage.txt'
    garbage.write_text('1,-1,a,b,c,d\n')
    with pytest.raises(MotFormatError, match='not a number'):
        read_detections(str(garbage))


def _motmetrics_data():
    return os.path.join(os.path.dirname(mm.__file__), 'data', 'TUD-Campus')


def test_tud_campus_from_noisy_ground_truth(tmp_path):
    """Detections = motmetrics' shipped TUD-Campus ground truth with jitter, 10 % misses and false positives;
    the tracker must recover the identities far better than frame-by-frame IDs would."""
    gt_path = os.path.join(_motmetrics_data(), 'gt.txt')
    gt = np.loadtxt(gt_path, delimiter=',')
    rng = np.random.default_rng(0)
    lines = []
    for fr in range(1, int(gt[:, 0].max()) + 1):
        for r in gt[gt[:, 0] == fr]:
            if rng.random() < 0.1:
                continue
            b = r[2:6] + rng.normal(scale=2.0, size=4)
            lines.append('%d,-1,%.1f,%.1f,%.1f,%.1f,0.9' % (fr, b[0], b[1], b[2], b[3]))
        if rng.random() < 0.1:
            lines.append('%d,-1,%.1f,%.1f,40,100,0.6' % (fr, rng.uniform(0, 600), rng.uniform(0, 380)))
    det = tmp_path / 'det.txt'
    det.write_text('\n'.join(lines) + '\n')
    frames, _ = read_detections(str(det))
    results, _ = run_tracker(frames, SortTracker())
    out = tmp_path / 'res.txt'
    write_results(str(out), results)
    acc = mm.utils.compare_to_groundtruth(mm.io.loadtxt(gt_path, fmt='mot15-2D'),
                                          mm.io.loadtxt(str(out), fmt='mot15-2D'), 'iou', distth=0.5)
    s = mm.metrics.create().compute(acc, metrics=['mota', 'idf1', 'num_switches'])
    assert s['mota'].iloc[0] > 0.7
    assert s['idf1'].iloc[0] > 0.8
    assert s['num_switches'].iloc[0] <= 3


def test_cli_writes_results(tmp_path, capsys):
    from hf_tracking.mot import main
    seq = tmp_path / 'SEQ'
    (seq / 'det').mkdir(parents=True)
    det = seq / 'det' / 'det.txt'
    det.write_text(''.join('%d,-1,%d,10,20,40,0.9\n' % (f, 10 + 3 * f) for f in range(1, 11)))
    out = tmp_path / 'out.txt'
    assert main([str(det), str(out)]) == 2                       # no seqinfo.ini and no --fps
    assert 'seqinfo.ini: not found' in capsys.readouterr().err
    (seq / 'seqinfo.ini').write_text('[Sequence]\nname=SEQ\nframeRate=25\nseqLength=10\n')
    assert main([str(det), str(out)]) == 0
    assert 'at 25 frames/s' in capsys.readouterr().out
    rows = np.loadtxt(str(out), delimiter=',')
    assert rows.shape == (10, 10) and set(rows[:, 1]) == {1}
    assert main([str(det), str(out), '--fps', '7', '--original-sort', '--param', 'min_hits=1']) == 0
    assert 'at 7 frames/s' in capsys.readouterr().out
    assert main([str(det), str(out), '--param', 'max_agee=1']) == 2
    assert "did you mean 'max_age'" in capsys.readouterr().err
    assert main([str(det), str(out), '--param', 'ocr=maybe']) == 2
    (seq / 'seqinfo.ini').write_text('[Sequence]\nname=SEQ\n')
    assert main([str(det), str(out)]) == 2
    assert 'frameRate' in capsys.readouterr().err
    empty = tmp_path / 'empty.txt'
    empty.write_text('')
    assert main([str(empty), str(out), '--fps', '10']) == 2


def test_kalman_is_filterpys():
    """BoxKalman is SORT's filterpy filter written out: same state and covariance on a random sequence."""
    from filterpy.kalman import KalmanFilter
    kf = KalmanFilter(dim_x=7, dim_z=4)
    kf.F = np.eye(7)
    kf.H = np.eye(4, 7)
    kf.R[2:, 2:] *= 10.0
    kf.P[4:, 4:] *= 1000.0
    kf.P *= 10.0
    kf.Q[-1, -1] *= 0.01
    kf.Q[4:, 4:] *= 0.01
    z = box_to_z([10, 20, 30, 60])
    kf.x[:4] = z
    ours = BoxKalman(z.ravel())
    rng = np.random.default_rng(1)
    for i in range(60):
        step = float(rng.choice([0.5, 1.0, 2.0]))
        kf.F[0, 4] = kf.F[1, 5] = kf.F[2, 6] = step
        kf.predict()
        ours.predict(step)
        if rng.random() < 0.7:
            z = box_to_z([10 + 3 * i + rng.normal(), 20 + rng.normal(), 30 + rng.normal(), 60])
            kf.update(z)
            ours.update(z.ravel())
    np.testing.assert_allclose(ours.x, kf.x.ravel(), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(ours.P, kf.P, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize('fps', [10.0, 30.0])
def test_max_age_is_time_not_frames(fps):
    """max_age 0.5 s: a track outlives 5 missed frames at 10 fps and 15 at 30 fps, not one more."""
    trk = SortTracker(max_age=0.5, dt_nominal=1.0 / fps, min_hits=1)
    box = np.array([[100, 100, 40, 100]])
    for _ in range(3):
        trk.update(box, dt=1.0 / fps)
    n_survive = int(round(0.5 * fps))
    for _ in range(n_survive):
        trk.update(np.zeros((0, 4)), dt=1.0 / fps)
    assert len(trk.tracks) == 1
    trk.update(np.zeros((0, 4)), dt=1.0 / fps)
    assert trk.tracks == []


def test_original_sort_keeps_one_missed_frame_at_any_rate():
    for fps in (7.0, 25.0):
        trk = SortTracker(sort_original(fps))
        box = np.array([[100, 100, 40, 100]])
        for _ in range(3):
            trk.update(box, dt=1.0 / fps)
        trk.update(np.zeros((0, 4)), dt=1.0 / fps)
        assert len(trk.tracks) == 1
        trk.update(np.zeros((0, 4)), dt=1.0 / fps)
        assert trk.tracks == []


def test_byte_second_pass_extends_a_track_with_low_score_detections():
    """ByteTrack: a person whose score drops to 0.3 (partly occluded) keeps its track and is reported; with the
    0.6 threshold applied to all detections the track goes unreported; low scores alone never start a track."""
    def run(**cfg):
        trk = SortTracker(**cfg)
        ids = []
        for f in range(20):
            score = 0.9 if f < 8 else 0.3
            out = trk.update(np.array([[100 + 4 * f, 100, 40, 100]]), scores=[score])
            ids.append([(o.track_id, o.det_index) for o in out])
        return ids
    byte = run(high_score=0.6, min_score=0.1)
    assert all(frame == [(1, 0)] for frame in byte[2:])
    plain = run(min_score=0.6)
    assert all(frame == [] for frame in plain[8:])
    trk = SortTracker(high_score=0.6)
    for f in range(10):
        assert trk.update(np.array([[300, 100, 40, 100]]), scores=[0.3]) == []
    assert trk.tracks == []


def test_low_score_pass_reattaches_a_track_missed_for_a_short_time():
    """low_max_gap: a confirmed track missed for two frames is re-attached (and reported) by a low-score
    detection at its predicted place; with 0 (ByteTrack) it is not, and a low-score detection never starts a
    track; a gap longer than low_max_gap, a detection away from the prediction, or a track never confirmed is
    not re-attached either."""
    def run(gap, miss=(8, 9), far=0.0, first_high=8, **cfg):
        trk = SortTracker(high_score=0.6, min_score=0.1, low_max_gap=gap, dt_nominal=0.1, **cfg)
        out = []
        for f in range(14):
            box = np.array([[100 + 4 * f + (far if f > miss[-1] else 0.0), 100, 40, 100]])
            if f in miss:
                out.append(trk.update(np.zeros((0, 4))))
            else:
                out.append(trk.update(box, scores=[0.9 if f < first_high else 0.3]))
        return [[(o.track_id, o.det_index) for o in frame] for frame in out]
    on = run(0.3)
    assert on[10:] == [[(1, 0)]] * 4                      # re-attached after 0.2 s missed, reported
    off = run(0.0)
    assert off[10:] == [[]] * 4                           # ByteTrack: only tracks seen last frame
    assert run(0.15)[10:] == [[]] * 4                     # missed longer than low_max_gap
    assert run(0.3, far=60.0)[10:] == [[]] * 4            # the low-score box is not where the track went
    assert run(0.3, miss=(2, 3), first_high=2)[4:] == [[]] * 10   # never confirmed (2 hits < min_hits 3)


def test_observation_centric_recovery_refinds_a_track_by_its_last_box():
    """OC-SORT's OCR: a person who stops while hidden is re-found by the IoU of the last observed box, although
    the coasting prediction ran past them (one IoU pass alone gives a new identity)."""
    def run(**cfg):
        trk = SortTracker(cascade=False, max_age=2.0, dt_nominal=0.1, **cfg)
        ids = set()
        for f in range(30):
            if f < 12:
                x = 100 + 12 * f
            elif f < 18:
                trk.update(np.zeros((0, 4)))
                continue
            else:
                x = 100 + 12 * 11 + 3                # stopped just after being hidden
            ids |= {o.track_id for o in trk.update(np.array([[x, 100, 40, 100]]))}
        return ids
    assert run(ocr=True) == {1}
    assert len(run(ocr=False)) == 2


def test_observation_centric_reupdate_replays_the_gap():
    """OC-SORT's ORU: after a gap the filter equals one that saw a virtual trajectory interpolated from the last
    detection to the new one, so the velocity learnt before the gap (12 px/frame) does not persist after the
    person slowed down (2 px/frame) while hidden."""
    def run(oru):
        trk = SortTracker(cascade=False, ocr=True, oru=oru, max_age=2.0, dt_nominal=0.1)
        for f in range(30):
            if 12 <= f < 18:
                trk.update(np.zeros((0, 4)))
                continue
            x = 100 + 12 * f if f < 12 else 100 + 12 * 11 + 2 * (f - 11)
            out = trk.update(np.array([[x, 100, 40, 100]]))
            if f == 18:
                return trk.tracks[0], out
    t_oru, out = run(True)
    assert [o.track_id for o in out] == [1]
    t_plain, _ = run(False)
    assert abs(t_oru.kf.x[4] - 2.0) < abs(t_plain.kf.x[4] - 2.0)
    # the same filter by hand: 12 updates, then predict + update along the interpolated path to frame 18
    ref = BoxKalman(box_to_z([100, 100, 40, 100]).ravel())
    for f in range(1, 12):
        ref.predict(1.0)
        ref.update(box_to_z([100 + 12 * f, 100, 40, 100]).ravel())
    last, new = 100 + 12 * 11, 100 + 12 * 11 + 2 * 7
    for k in range(1, 8):
        ref.predict(1.0)
        ref.update(box_to_z([last + (new - last) * k / 7.0, 100, 40, 100]).ravel())
    np.testing.assert_allclose(t_oru.kf.x, ref.x, atol=1e-6)


@pytest.mark.parametrize('order', [0, 1])
def test_direction_consistency_prefers_the_detection_along_the_motion(order):
    """OC-SORT's direction term: of two detections with the same IoU with the prediction, the track takes the
    one that continues its direction of motion (diagonal down-right), whatever their order."""
    trk = SortTracker(direction_weight=0.2, min_hits=1, direction_window=0.3, dt_nominal=0.1)
    for f in range(6):
        trk.update(np.array([[100 + 6 * f, 100 + 6 * f, 40, 100]]))
    pred = trk.tracks[0].kf.x[:2] + trk.tracks[0].kf.x[4:6]     # next predicted centre
    along = [pred[0] - 20 + 4, pred[1] - 50 + 4, 40, 100]      # further along the motion
    across = [pred[0] - 20 + 4, pred[1] - 50 - 4, 40, 100]     # same IoU, off the direction (up)
    dets = np.array([along, across] if order == 0 else [across, along])
    out = {o.track_id: o.det_index for o in trk.update(dets)}
    assert out[1] == (0 if order == 0 else 1)


def test_sort_parameter_rows_of_the_docs_match_the_schema():
    """docs/hf_tracking.md's `core/sort/*` rows are SORT_SCHEMA (type, default, doc), derived keys excluded."""
    doc = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', '..', 'docs', 'hf_tracking.md')
    if not os.path.isfile(doc):
        pytest.skip('docs not in this tree')
    rows = {}
    for line in open(doc):
        m = re.match(r'\| tracking_node \| `core/sort/(\w+)` \| (\w+) \| `([^`]*)` \| (.*) \|$', line.strip())
        if m:
            rows[m.group(1)] = (m.group(2), m.group(3), m.group(4))
    want = {k: (p.type.__name__, repr(p.default), p.doc) for k, p in SORT_SCHEMA.items()
            if k not in ('max_age', 'dt_nominal')}
    assert rows == want
