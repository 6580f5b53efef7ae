"""Online re-id (reid_mode: online): the target learnt against the other tracks seen beside it; recorded-video
registration by a given box. Synthetic embeddings, no ROS, no shared data."""
import math

import numpy as np
import pytest

import synthetic as S
from hf_common import types as T
from hf_common.params import ParamError
from hf_tracking.bank import FeatureBank
from hf_tracking.reid import OnlineClassifier
from hf_tracking.target_tracker import TargetTracker, occlusion


def _cluster(rng, centre, n, spread):
    x = centre[None, :] + rng.normal(size=(n, len(centre))) * spread / math.sqrt(len(centre))
    return (x / np.linalg.norm(x, axis=1, keepdims=True)).astype(np.float32)


def test_classifier_separates_a_lookalike_the_cosine_cannot():
    rng = np.random.default_rng(0)
    dim = 64
    a = S.unit(rng.normal(size=dim))
    b = S.unit(0.9 * a + math.sqrt(1 - 0.81) * S.unit(rng.normal(size=dim)))   # cos(a, b) = 0.9
    bank = FeatureBank(torso=_cluster(rng, a, 40, 0.3), torso_model='m')
    oc = OnlineClassifier(min_negatives=5, refit_period=0.0)
    oc.set_bank(bank)
    assert not oc.trained('torso') and math.isnan(oc.prob('torso', a))
    assert oc.excess('torso', a, 0.12) == 0.12          # untrained: the paper's cosine excess
    for v in _cluster(rng, b, 4, 0.3):
        oc.add_negative('torso', v)
    oc.fit(0.0)
    assert not oc.trained('torso')                       # 4 < min_negatives
    for v in _cluster(rng, b, 30, 0.3):
        oc.add_negative('torso', v)
    oc.fit(1.0)
    assert oc.trained('torso')
    ta, tb = _cluster(rng, a, 50, 0.3), _cluster(rng, b, 50, 0.3)
    # the cosine to the bank mean hardly tells them apart ...
    assert np.median(tb @ bank.torso_mean) > 0.8
    pa = np.array([oc.prob('torso', v) for v in ta])
    pb = np.array([oc.prob('torso', v) for v in tb])
    # ... the classifier does
    assert np.mean(pa > 0.5) > 0.95 and np.mean(pb < 0.5) > 0.95
    # the cosine floor: a candidate far below the threshold keeps its cosine excess, whatever the classifier says
    assert oc.excess('torso', ta[0], -0.3) == -0.3
    assert oc.excess('torso', ta[0], 0.01) == pytest.approx(pa[0] - 0.5)


def test_negatives_of_another_model_are_dropped_with_a_new_bank():
    rng = np.random.default_rng(1)
    oc = OnlineClassifier(min_negatives=1, refit_period=0.0)
    oc.add_negative('torso', S.unit(rng.normal(size=8)))
    oc.set_bank(FeatureBank(torso=_cluster(rng, S.unit(rng.normal(size=16)), 5, 0.2), torso_model='m'))
    assert len(oc.neg['torso']) == 0
    oc.fit(0.0)
    assert not oc.trained('torso')


def _twin_scenario(mode, torso_cos):
    """Target and a look-alike (backs to the camera, no faces) side by side, then the target leaves."""
    rng = np.random.default_rng(1)
    tgt = S.Identity(rng)
    twin = S.Identity(rng, like=tgt, torso_cos=torso_cos)
    tt = TargetTracker({'reid_mode': mode, 'use_face': False})
    res, t = S.register(tt, tgt, rng, others=((twin, 560.0, 200.0),))
    assert res.success
    for _ in range(60):
        tt.update(S.frame(t, [S.person(tgt, 250, 300, 180.0, rng=rng), S.person(twin, 450, 300, 180.0, rng=rng)]),
                  S.camera_to_base())
        t += 1 / 15.0
    cos = float(tt.bank.torso_mean @ S.person(twin, 450, 300, 180.0, rng=rng).torso_embedding)
    wrong = 0
    for _ in range(90):
        info = tt.update(S.frame(t, [S.person(twin, 450, 300, 180.0, rng=rng)]), S.camera_to_base())
        wrong += info.state == T.TRACKING
        t += 1 / 15.0
    return cos, wrong, tt


def test_online_mode_rejects_a_twin_the_paper_rule_accepts():
    cos, wrong_paper, _ = _twin_scenario('paper', 0.95)
    assert cos > 0.8                                     # above the paper's threshold for sim_torso_v1
    assert wrong_paper > 30                              # the paper's rule follows the twin
    _, wrong_online, tt = _twin_scenario('online', 0.95)
    assert wrong_online == 0
    assert tt.online.trained('torso') and tt.online.fits > 0


def test_online_mode_still_reidentifies_the_target():
    rng = np.random.default_rng(3)
    tgt, other = S.Identity(rng), S.Identity(rng)
    tt = TargetTracker({'reid_mode': 'online'})
    res, t = S.register(tt, tgt, rng, others=((other, 560.0, 200.0),))
    assert res.success
    for _ in range(45):                                  # side by side: other is a negative
        tt.update(S.frame(t, [S.person(tgt, 200, 300, 0.0, rng=rng), S.person(other, 450, 300, 0.0, rng=rng)]),
                  S.camera_to_base())
        t += 1 / 15.0
    for _ in range(30):                                  # the target is out of view
        tt.update(S.frame(t, [S.person(other, 450, 300, 0.0, rng=rng)]), S.camera_to_base())
        t += 1 / 15.0
    back = []
    for _ in range(30):                                  # it comes back elsewhere
        info = tt.update(S.frame(t, [S.person(other, 450, 300, 0.0, rng=rng), S.person(tgt, 120, 300, 30.0, rng=rng)]),
                         S.camera_to_base())
        back.append(info.state == T.TRACKING and info.bbox[0] < 300)
        assert not (info.state == T.TRACKING and info.bbox[0] > 300)
        t += 1 / 15.0
    assert sum(back) >= 20


def test_reid_mode_is_validated():
    with pytest.raises(ParamError):
        TargetTracker({'reid_mode': 'boosting'})
    assert TargetTracker({'reid_mode': 'paper'}).online is None


def test_registration_by_given_box_takes_the_less_prominent_person():
    rng = np.random.default_rng(4)
    big, small = S.Identity(rng), S.Identity(rng)
    tt = TargetTracker({'registration_min_samples': 1})
    tt.start_registration(1e9, camera='fisheye')
    t = 0.0
    for k in range(20):
        ps = [S.person(big, 320, 320, 0.0, rng=rng), S.person(small, 560, 200, 0.0, rng=rng)]
        tt.set_registration_box(ps[1].bbox if k != 5 else None)      # frame 5: no REG row
        tt.update(S.frame(t, ps), S.camera_to_base())
        t += 1 / 15.0
    res = tt.finish_registration()
    assert res.success and res.torso_samples == 19
    assert not tt.registering
    # the bank is the small person's
    s_small = float(tt.bank.torso_mean @ S.person(small, 560, 200, 0.0, rng=rng).torso_embedding)
    s_big = float(tt.bank.torso_mean @ S.person(big, 320, 320, 0.0, rng=rng).torso_embedding)
    assert s_small > 0.9 > s_big
    info = tt.update(S.frame(t, [S.person(big, 320, 320, 0.0, rng=rng), S.person(small, 560, 200, 0.0, rng=rng)]),
                     S.camera_to_base())
    assert info.state == T.TRACKING and info.bbox[0] > 400


def test_finish_registration_without_samples_fails():
    tt = TargetTracker()
    tt.start_registration(1e9, camera='fisheye')
    tt.set_registration_box((0, 0, 10, 10))
    tt.update(S.frame(0.0, []), S.camera_to_base())
    res = tt.finish_registration()
    assert not res.success and 'samples' in res.message


def test_occlusion_counts_only_nearer_people():
    far = T.Person(bbox=(100, 100, 50, 150))
    far.torso_bbox = (110, 130, 30, 45)
    near = T.Person(bbox=(120, 90, 60, 200))             # bottom 290 > 250: nearer, covers the right 20 px
    assert occlusion([far, near], 0) == pytest.approx(20 / 30.0, abs=0.05)
    assert occlusion([far, near], 1) == 0.0              # the far one cannot cover the near one
    assert occlusion([far], 0) == 0.0


def test_registration_box_over_another_track_gives_no_sample_while_the_subject_lives():
    """Recorded video: a REG box of the subject hidden behind someone overlaps that person's detection; its crop
    is the other person's, so it must not enter the bank (the subject's track still lives)."""
    rng = np.random.default_rng(5)
    subj, front = S.Identity(rng), S.Identity(rng)
    tt = TargetTracker({'registration_min_samples': 1, 'use_face': False})
    tt.start_registration(1e9, camera='fisheye')
    t = 0.0
    for k in range(16):
        ps = [S.person(subj, 200, 300, 0.0, rng=rng), S.person(front, 450, 330, 0.0, rng=rng)]
        if 10 <= k < 13:                                 # the subject is hidden: only the person in front shows
            ps = ps[1:]
        tt.set_registration_box(ps[-1].bbox if 10 <= k < 13 else ps[0].bbox)
        tt.update(S.frame(t, ps), S.camera_to_base())
        t += 1 / 15.0
    res = tt.finish_registration()
    assert res.success and res.torso_samples == 13       # 16 frames, the 3 over the other track left out
    s_subj = float(tt.bank.torso_mean @ S.person(subj, 200, 300, 0.0, rng=rng).torso_embedding)
    s_front = float(tt.bank.torso_mean @ S.person(front, 450, 330, 0.0, rng=rng).torso_embedding)
    assert s_subj > 0.9 > s_front


def test_low_score_detections_extend_the_target_track_but_start_none():
    """ByteTrack through TargetTracker (sort min_score / high_score, hf_tracking.yaml): a target the detector
    scores low for a while keeps its track; a low-scored stranger gets no track."""
    rng = np.random.default_rng(6)
    tgt = S.Identity(rng)
    stranger = S.Identity(rng)
    for sort, kept in (({'min_score': 0.03, 'high_score': 0.11}, True), ({'min_score': 0.11}, False)):
        tt = TargetTracker({'use_face': False, 'sort': sort})
        res, t = S.register(tt, tgt, rng)
        assert res.success
        tid = tt.cameras['fisheye'].target_id
        states = []
        for k in range(20):
            p = S.person(tgt, 300, 300, 0.0, rng=rng)
            p.score = 0.05                                # scored below person_score_threshold
            q = S.person(stranger, 520, 300, 0.0, rng=rng)
            q.score = 0.05
            info = tt.update(S.frame(t, [p, q]), S.camera_to_base())
            states.append(info.state == T.TRACKING and info.target_track_id == tid)
            t += 1 / 15.0
            assert tt.tracks('fisheye').persons[1].track_id == T.NO_TRACK
        assert all(states) == kept
