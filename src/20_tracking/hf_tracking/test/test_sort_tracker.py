"""SORT tracker: identities, birth/death, bad input, MOT files; scored with motmetrics on its shipped TUD data."""
import os

import motmetrics as mm
import numpy as np
import pytest

from hf_tracking.mot import MotFormatError, read_detections, run_tracker, write_results
from hf_tracking.sort_tracker import SORT_ORIGINAL, SortTracker, iou_matrix


def test_iou_matrix():
    m = iou_matrix([[0, 0, 10, 10]], [[0, 0, 10, 10], [5, 0, 10, 10], [20, 20, 5, 5]])
    assert m[0, 0] == pytest.approx(1.0)
    assert m[0, 1] == pytest.approx(50 / 150.0)
    assert m[0, 2] == 0.0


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
    trk = SortTracker(min_hits=3, max_age=2)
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


def test_cli_writes_results(tmp_path):
    from hf_tracking.mot import main
    det = tmp_path / 'det.txt'
    det.write_text(''.join('%d,-1,%d,10,20,40,0.9\n' % (f, 10 + 3 * f) for f in range(1, 11)))
    out = tmp_path / 'out.txt'
    assert main([str(det), str(out)]) == 0
    rows = np.loadtxt(str(out), delimiter=',')
    assert rows.shape == (10, 10) and set(rows[:, 1]) == {1}
    empty = tmp_path / 'empty.txt'
    empty.write_text('')
    assert main([str(empty), str(out)]) == 2
