"""TargetTracker: registration coverage, re-id decisions (interferer), swap check, hand-over, ablations."""
import math
import time

import numpy as np
import pytest

import synthetic as S
from hf_common import types as T
from hf_common.params import ParamError
from hf_tracking.bank import BankError
from hf_tracking.target_tracker import TargetTracker
from hf_tracking.viewpoint import BIN_NAMES, FrontalRatio, viewpoint, viewpoint_bin

C2B = S.camera_to_base()


@pytest.fixture
def world():
    rng = np.random.default_rng(7)
    tgt = S.Identity(rng)
    intf = S.Identity(rng, like=tgt, torso_cos=0.6)    # similar clothes
    return rng, tgt, intf


def step(tt, t, persons, camera='fisheye'):
    return tt.update(S.frame(t, persons, camera), C2B), t + 1.0 / 15


def test_viewpoint_bins_from_keypoints():
    for yaw, name in [(0, 'front'), (45, 'front_left'), (90, 'left'), (135, 'back_left'), (180, 'back'),
                      (-135, 'back_right'), (-90, 'right'), (-45, 'front_right')]:
        p = S.person(None, 320, 300, yaw, emb=False)
        assert BIN_NAMES[viewpoint_bin(viewpoint(p))] == name, (yaw, viewpoint(p))
    p = S.person(None, 320, 300, 90, emb=False, viewpoint_deg=100.0)   # unsigned from perception + side
    assert BIN_NAMES[viewpoint_bin(viewpoint(p))] == 'left'
    assert viewpoint_bin(float('nan')) == -1


def test_viewpoint_with_the_persons_own_frontal_ratio():
    # narrower shoulders than the fixed 0.75 x torso (0.6: what YOLO11n-pose gives on hf_sim's rendered
    # people): the fixed ratio reads the frontal view as ~37 deg, which is no bin without a side
    def narrow(yaw):
        p = S.person(None, 320, 300, yaw, emb=False)
        k = p.keypoints
        for j in ('l_shoulder', 'r_shoulder', 'l_hip', 'r_hip'):
            k[T.KP[j], 0] = 320 + (k[T.KP[j], 0] - 320) * 0.6 / 0.75
        return p
    assert viewpoint_bin(viewpoint(narrow(0))) != 0
    fr = FrontalRatio()
    assert fr.value is None
    for yaw in range(0, 360, 15):                  # one 360-degree turn
        fr.add(narrow(yaw).keypoints)
    assert fr.value == pytest.approx(0.6, abs=0.03)
    for yaw, name in [(0, 'front'), (45, 'front_left'), (90, 'left'), (135, 'back_left'), (180, 'back'),
                      (-135, 'back_right'), (-90, 'right'), (-45, 'front_right')]:
        v = viewpoint(narrow(yaw), frontal_ratio=fr.value)
        assert BIN_NAMES[viewpoint_bin(v)] == name, (yaw, v)


def test_registration_covers_bins_and_builds_bank(world):
    rng, tgt, _ = world
    tt = TargetTracker()
    assert tt.need_embeddings is False
    tt.start_registration(20, 100, 100, 'fisheye')
    assert tt.need_embeddings and tt.registration_result() is None
    t0 = time.perf_counter()
    res, t = S.register(tt, tgt, rng, emb_every=1)
    assert res.success, res.message
    assert all(n >= 3 for n in res.samples_per_bin)
    assert res.torso_samples == 100 and 0 < res.face_samples <= 100
    assert tt.bank.torso_model == 'sim_torso_v1' and tt.bank.face_dim == 128
    assert time.perf_counter() - t0 < 5.0          # generous: per-frame cost is in the benchmark
    info, t = step(tt, t, [S.person(tgt, 320, 300, 0, rng=rng)])
    assert info.state == T.TRACKING and info.target_track_id >= 0


def test_registration_timeout_reports_missing_bins(world):
    rng, tgt, _ = world
    tt = TargetTracker()
    tt.start_registration(3.0, 0, 0, '')
    t = 0.0
    while tt.registration_result() is None and t < 10:
        fb = tt.registration_feedback()
        _, t = step(tt, t, [S.person(tgt, 320, 300, 0, rng=rng)])     # never turns
    res = tt.registration_result()
    assert res.success and 'not covered' in res.message and 'back' in res.message
    assert fb.bin_names == list(BIN_NAMES) and fb.track_id >= 0 and 0 < fb.progress <= 1
    tt = TargetTracker({'registration_require_all_bins': True})
    tt.start_registration(2.0)
    t = 0.0
    while tt.registration_result() is None and t < 10:
        _, t = step(tt, t, [S.person(tgt, 320, 300, 0, rng=rng)])
    assert not tt.registration_result().success


def test_registration_refuses_two_comparable_people(world):
    rng, tgt, intf = world
    tt = TargetTracker()
    res, _ = S.register(tt, tgt, rng, cx=300, others=[(intf, 360, 290)])
    assert not res.success and 'comparably' in res.message
    assert tt.bank is None
    # a clearly farther, off-centre bystander is fine
    tt = TargetTracker()
    res, _ = S.register(tt, tgt, rng, others=[(intf, 600, 120)])
    assert res.success, res.message


def test_registration_nobody(world):
    tt = TargetTracker()
    tt.start_registration(1.0)
    t = 0.0
    for _ in range(30):
        _, t = step(tt, t, [])
    assert not tt.registration_result().success and 'nobody' in tt.registration_result().message


def _registered(world, config=None):
    rng, tgt, intf = world
    tt = TargetTracker(config or {})
    res, t = S.register(tt, tgt, rng)
    assert res.success, res.message
    return tt, t


def test_lose_and_reidentify_target_not_interferer(world):
    rng, tgt, intf = world
    tt, t = _registered(world)
    for k in range(20):
        info, t = step(tt, t, [S.person(tgt, 200, 300, 0, rng=rng), S.person(intf, 450, 300, 0, rng=rng)])
    assert info.state == T.TRACKING
    tid = info.target_track_id
    # the target leaves; the interferer stays, with embeddings on every frame: never taken
    for k in range(40):
        info, t = step(tt, t, [S.person(intf, 450, 300, 0, rng=rng)])
        assert info.state in (T.REIDENTIFYING, T.SEARCHING)
        assert tt.need_embeddings
    assert info.state == T.SEARCHING and info.seconds_since_seen > 2.0
    # it comes back far away (new track), back to the camera: re-identified after 2 confirmations
    states = []
    for k in range(10):
        e = k % 2 == 0                     # embeddings only on some frames
        info, t = step(tt, t, [S.person(tgt, 60, 300, 170, emb=e, rng=rng),
                               S.person(intf, 450, 300, 0, emb=e, rng=rng)])
        states.append(info.state)
    assert info.state == T.TRACKING and info.target_track_id != tid
    assert info.bbox[0] < 100              # the target's box, not the interferer's
    assert states[0] != T.TRACKING         # not on the first frame: confirmations needed


def test_similar_interferer_alone_never_accepted(world):
    """An interferer dressed like the target (clothes cos 0.85, as hf_sim's interferer) seen from the back
    (torso only, no face) while the target is away: never accepted."""
    rng, tgt, _ = world
    lookalike = S.Identity(rng, like=tgt, torso_cos=0.85)
    tt, t = _registered(world)
    tracked = 0
    for k in range(90):
        info, t = step(tt, t, [S.person(lookalike, 560, 300, 180, rng=rng)])
        tracked += info.state == T.TRACKING
    assert tracked == 0, info.message
    assert info.state == T.SEARCHING


def test_twin_next_to_target_never_wins(world):
    """Near-identical clothes (cos 0.97), both from the back, target present: the margin keeps re-id from
    choosing between them; once the target shows its face it is re-identified; the twin never is."""
    rng, tgt, _ = world
    twin = S.Identity(rng, like=tgt, torso_cos=0.97)
    tt, t = _registered(world)
    for k in range(45):
        info, t = step(tt, t, [S.person(tgt, 200, 300, 180, rng=rng), S.person(twin, 450, 300, 180, rng=rng)])
        assert info.state != T.TRACKING      # indistinguishable from the back: no choice is made
    assert 'ambiguous' in info.message
    for k in range(15):                      # the target turns around: its face decides
        info, t = step(tt, t, [S.person(tgt, 200, 300, 0, rng=rng), S.person(twin, 450, 300, 180, rng=rng)])
        assert not (info.state == T.TRACKING and info.bbox[0] > 300)
    assert info.state == T.TRACKING and info.bbox[0] < 300


def test_silent_id_swap_is_caught(world):
    """The interferer walks into the target's place while the target leaves: SORT hands the target's track
    to the interferer; the appearance check must drop it within a few embedding frames."""
    rng, tgt, intf = world
    tt, t = _registered(world)
    for k in range(10):
        info, t = step(tt, t, [S.person(tgt, 300, 300, 0, rng=rng)])
    tid = info.target_track_id
    swapped_frames = 0
    for k in range(40):
        e = k % 2 == 0
        info, t = step(tt, t, [S.person(intf, 300 + k, 300, 0, emb=e, rng=rng)])   # same place, same size
        if info.state == T.TRACKING:
            swapped_frames += 1
            assert info.target_track_id == tid
    assert info.state != T.TRACKING
    assert swapped_frames <= 8             # caught within ~0.5 s
    assert 'swap' in ' '.join(tt.pop_warnings())


def test_bad_embeddings_and_frames_are_rejected(world):
    rng, tgt, intf = world
    tt, t = _registered(world)
    p = S.person(tgt, 300, 300, 0, rng=rng)
    p.torso_embedding = np.zeros(256, np.float32)
    p.face_embedding = np.ones(64, np.float32)
    info, t = step(tt, t, [p])
    q = S.person(intf, 300, 300, 0, rng=rng)
    q.torso_model = 'other_model'
    q.face_model = 'other_face'
    info, t = step(tt, t, [q])
    w = ' '.join(tt.pop_warnings())
    assert 'all zeros' in w and 'length 64' in w and "'other_model'" in w
    # out-of-order frame: rejected, state unchanged
    info2 = tt.update(S.frame(t - 1.0, [S.person(intf, 100, 300, 0, rng=rng)]), C2B)
    assert info2 is info and 'out of order' in ' '.join(tt.pop_warnings())
    # NaN / negative boxes are ignored
    bad = S.person(tgt, 300, 300, 0, rng=rng)
    bad.bbox = (np.nan, 1, 2, 3)
    neg = S.person(tgt, 300, 300, 0, rng=rng)
    neg.bbox = (10, 10, -5, 20)
    info, t = step(tt, t, [bad, neg])
    assert info.bbox is None and 'invalid box' in ' '.join(tt.pop_warnings())
    # a broken transform: no position, no crash
    info = tt.update(S.frame(t, [S.person(tgt, 300, 300, 0, rng=rng)]), np.full((4, 4), np.nan))
    assert not info.position_valid
    info = tt.update(S.frame(t + 0.1, [], camera='thermal'), C2B)
    assert 'unknown camera' in ' '.join(tt.pop_warnings())


def test_position_and_side(world):
    rng, tgt, _ = world
    tt, t = _registered(world)
    for k in range(5):
        info, t = step(tt, t, [S.person(tgt, 150, 300, 0, rng=rng, position=(-0.5, 0.0, 2.0))])
    assert info.position == pytest.approx((2.2, 0.5, 0.9))
    assert info.last_seen_side == T.SIDE_LEFT


def test_handover_between_cameras_by_bearing(world):
    rng, tgt, intf = world
    tt, t = _registered(world)
    for k in range(5):
        info, t = step(tt, t, [S.person(tgt, 250, 300, 0, rng=rng, emb=False),
                               S.person(intf, 560, 300, 0, rng=rng, emb=False)])
    assert info.state == T.TRACKING
    tt.set_active_camera('rgbd')
    # in the pinhole RGBD (f 457 px) the target's bearing maps to another pixel column
    b = math.atan2(-(250 - 320), 262.0)          # equidistant: theta = r / f
    u = 320 - 457.0 * math.tan(b)
    for k in range(4):
        info, t = step(tt, t, [S.person(tgt, u, 150, 0, rng=rng, emb=False),
                               S.person(intf, 620, 150, 0, rng=rng, emb=False)], camera='rgbd')
    assert info.camera == 'rgbd' and info.state == T.TRACKING and abs(info.bbox[0] + info.bbox[2] / 2 - u) < 2
    assert tt.need_embeddings               # the hand-over is confirmed by re-id
    assert info.provisional                 # ... and until then it is reported as provisional
    for k in range(3):
        info, t = step(tt, t, [S.person(tgt, u, 150, 0, rng=rng, emb=True),
                               S.person(intf, 620, 150, 0, rng=rng, emb=True)], camera='rgbd')
    assert info.state == T.TRACKING and not info.provisional, info.message
    with pytest.raises(ValueError):
        tt.set_active_camera('thermal')


def test_bank_save_load_through_tracker(world, tmp_path):
    rng, tgt, _ = world
    tt, t = _registered(world)
    path = tt.save_bank(str(tmp_path / 'b.npz'))
    tt2 = TargetTracker()
    tt2.load_bank(path)
    assert tt2.registered and tt2.need_embeddings
    t2 = 0.0
    for _ in range(3):                      # reid_confirmations frames with embeddings
        info, t2 = step(tt2, t2, [S.person(tgt, 300, 300, 0, rng=rng)])
    assert info.state == T.TRACKING
    tt3 = TargetTracker()
    with pytest.raises(BankError):
        tt3.load_bank(str(tmp_path / 'missing.npz'))
    assert not tt3.registered
    # a tracker that already sees another torso model rejects the bank and keeps its state
    p = S.person(tgt, 300, 300, 0, rng=rng)
    p.torso_model = 'osnet_x0_25'
    tt3.update(S.frame(0.0, [p]), C2B)
    with pytest.raises(BankError, match='torso model'):
        tt3.load_bank(path)
    tt.clear_bank()
    assert tt.bank is None and not tt.need_embeddings


def test_ablation_without_reid_adopts_nearest(world):
    rng, tgt, intf = world
    tt, t = _registered(world, {'use_reid': False})
    assert tt.bank is None and not tt.need_embeddings
    for k in range(10):
        info, t = step(tt, t, [S.person(tgt, 300, 300, 0, rng=rng), S.person(intf, 550, 300, 0, rng=rng)])
    assert info.state == T.TRACKING and info.bbox[0] < 400
    for k in range(20):                     # target gone: after the grace the interferer is adopted
        info, t = step(tt, t, [S.person(intf, 550, 300, 0, rng=rng)])
    assert info.state == T.TRACKING and info.bbox[0] > 400   # the paper's wrong-person baseline


def test_ablation_without_motion(world):
    rng, tgt, intf = world
    tt, t = _registered(world, {'use_motion': False})
    assert tt.need_embeddings
    info, t = step(tt, t, [S.person(tgt, 200, 300, 0, rng=rng), S.person(intf, 450, 300, 0, rng=rng)])
    assert info.state == T.TRACKING and info.bbox[0] < 300 and info.target_track_id == -1
    info, t = step(tt, t, [S.person(tgt, 200, 300, 0, rng=rng, emb=False),
                           S.person(intf, 450, 300, 0, rng=rng, emb=False)])
    assert info.state == T.REIDENTIFYING and info.bbox is None


def test_ablation_face_or_torso_only(world):
    rng, tgt, intf = world
    tt, t = _registered(world, {'use_face': False})
    assert tt.bank.face_model == '' and len(tt.bank.torso) > 0
    tt, t = _registered(world, {'use_torso': False})
    assert tt.bank.torso_model == '' and len(tt.bank.face) > 0
    with pytest.raises(ParamError):
        TargetTracker({'use_face': False, 'use_torso': False})
    with pytest.raises(ParamError, match='did you mean'):
        TargetTracker({'use_moton': False})


def test_reid_over_ten_candidates_is_fast(world):
    rng, tgt, intf = world
    tt, t = _registered(world)
    others = [S.Identity(rng) for _ in range(9)]
    frames = [S.frame(t + k / 15., [S.person(o, 30 + 60 * i, 200, 0, rng=rng) for i, o in enumerate(others)]
                      + [S.person(tgt, 600, 200, 0, rng=rng)]) for k in range(10)]
    for f in frames:
        info = tt.update(f, C2B)
    assert info.state == T.TRACKING and info.bbox[0] > 550


def test_face_veto_rejects_look_alike_with_another_face(world):
    """Clothes matching the target's bank (torso = the bank mean + noise) but a different face, facing the
    camera: the face vetoes the torso match (beyond the paper's max(face, torso))."""
    rng, tgt, _ = world
    other = S.Identity(rng)
    tt, t = _registered(world)
    mean = tt.bank.torso_mean

    def twin(cx):
        p = S.person(other, cx, 300, 0, rng=rng)
        p.torso_embedding = S.unit(mean + rng.normal(size=mean.size) * 0.01)
        return p
    s = tt._score(tt._embeddings(twin(300)))
    assert s.torso > 0.95 and s.face < 0.3 and s.excess < -0.3
    tracked = 0
    for k in range(80):       # SORT may first re-attach the target's track to it: the jump check drops it
        info, t = step(tt, t, [twin(560)])
        tracked += info.state == T.TRACKING
    assert tracked <= 3 and info.state != T.TRACKING
    tt2, t2 = _registered(world, {'face_veto': 10.0})           # paper behaviour: the torso alone accepts
    s = tt2._score(tt2._embeddings(twin(300)))
    assert s.excess > 0.1


def _switch_to_rgbd_with(tt, t, rng, tgt, make_person, frames=20):
    """Track the target on the fisheye at u = 250, switch to rgbd where only make_person(u) stands at the
    target's bearing; returns the last TargetInfo and how many rgbd frames were TRACKING."""
    for k in range(5):
        info, t = step(tt, t, [S.person(tgt, 250, 300, 0, rng=rng, emb=False)])
    tt.set_active_camera('rgbd')
    b = math.atan2(-(250 - 320), 262.0)
    u = 320 - 457.0 * math.tan(b)
    tracked = 0
    for k in range(frames):
        info, t = step(tt, t, [make_person(u)], camera='rgbd')
        tracked += info.state == T.TRACKING
    return info, tracked


def test_wrong_handover_is_dropped_by_the_reid_check(world):
    """On the switch only the interferer stands at the target's bearing in the new camera: the bearing
    hand-over takes it provisionally, the re-id check (embeddings requested) drops it."""
    rng, tgt, intf = world
    tt, t = _registered(world)
    info, tracked = _switch_to_rgbd_with(
        tt, t, rng, tgt, lambda u: S.person(intf, u, 150, 0, rng=rng, emb=tt.need_embeddings))
    assert info.state != T.TRACKING and tracked <= 4
    assert any('swap' in w for w in tt.pop_warnings())


def test_provisional_handover_needs_the_acceptance_bar(world):
    """The bearing hand-over takes a look-alike seen from behind (no face) whose torso scores just below the
    threshold (excess -0.02: within the tolerance an established track gets). As a provisional association
    it must reach the threshold (verify_min_excess 0): dropped. With the old tolerance it is kept."""
    rng, tgt, _ = world

    def run(config):
        tt, t = _registered(world, config)
        mean = S.unit(tt.bank.torso_mean)
        orth = S.unit(rng.normal(size=mean.size) - mean * float(np.dot(rng.normal(size=mean.size), mean)))
        orth = S.unit(orth - mean * float(np.dot(orth, mean)))
        c = tt.cfg['thresholds']['sim_torso_v1'] - 0.02

        def look_alike(u):
            p = S.person(None, u, 150, 180, emb=False)
            if tt.need_embeddings:
                p.torso_embedding = S.unit(c * mean + math.sqrt(1 - c * c) * orth)
                p.torso_model = 'sim_torso_v1'
            return p
        return _switch_to_rgbd_with(tt, t, rng, tgt, look_alike)
    info, tracked = run({})
    assert info.state != T.TRACKING and tracked <= 4
    info, tracked = run({'verify_min_excess': -0.05})
    assert info.state == T.TRACKING and tracked >= 15


def test_without_the_motion_model_nothing_is_provisional(world):
    """w/o motion every TRACKING frame is a re-id decision; a provisional flag would never be cleared."""
    rng, tgt, intf = world
    tt, t = _registered(world, {'use_motion': False})
    tt.set_active_camera('rgbd')
    tt.set_active_camera('fisheye')             # a camera switch sets the hand-over check
    seen = 0
    for k in range(12):
        info, t = step(tt, t, [S.person(tgt, 250, 300, 0, rng=rng, emb=True),
                               S.person(intf, 560, 300, 0, rng=rng, emb=True)])
        seen += info.state == T.TRACKING
        assert not info.provisional
    assert seen > 0


def _walk_with_gap(tt, t, rng, tgt, shift_after_gap=0.0, v=-25.0, gap=2):
    """The target walks from where it registered at v px/frame, is not detected for `gap` frames and comes back
    where its motion puts it (plus `shift_after_gap` px); no embeddings, so a due check stays pending."""
    cx = 320.0
    for k in range(9):
        _, t = step(tt, t, [S.person(tgt, cx, 300, 0, emb=False, rng=rng)])
        cx += v
    assert not tt.check_due
    for k in range(gap):
        _, t = step(tt, t, [])
        cx += v
    info, t = step(tt, t, [S.person(tgt, cx + shift_after_gap, 300, 0, emb=False, rng=rng)])
    assert info.state == T.TRACKING
    return t


def test_walking_on_through_a_short_gap_is_no_jump(world):
    """A target that walked on for the 2 frames it was not detected comes back 75 px from its last box (IoU
    0.23 < jump_iou) but where its motion put it: no appearance check (the gap is below reattach_check_frames).
    Compared with the last box instead, every short detector miss of a walking person became a provisional
    association whose check a turned person fails (real video: the target dropped and not re-identified)."""
    rng, tgt, _ = world
    tt, t = _registered(world, {'swap_check_period': 100.0})
    _walk_with_gap(tt, t, rng, tgt)
    assert not tt.check_due, tt.pop_warnings()


def test_a_box_away_from_the_prediction_is_a_jump(world):
    rng, tgt, _ = world
    tt, t = _registered(world, {'swap_check_period': 100.0})
    _walk_with_gap(tt, t, rng, tgt, shift_after_gap=150.0)     # 75 px behind its last box: not where it was going
    assert tt.check_due and tt.check_reason == 'jump'


def _changed_look(tgt, rng, cos):
    """The target's front torso with a new component (a jacket taken off): cosine `cos` to its old front."""
    v = cos * tgt.torso_front + math.sqrt(1 - cos ** 2) * S.unit(rng.normal(size=S.TORSO_DIM))
    return S.unit(v)


def _track_changed_look(config, others=()):
    rng = np.random.default_rng(3)
    tgt = S.Identity(rng)
    cfg = dict({'use_face': False, 'reid_mode': 'paper'}, **config)
    tt, t = _registered((rng, tgt, None), cfg)
    for k in range(20):                  # confirmed from the front: that look is the track's reference
        info, t = step(tt, t, [S.person(tgt, 320, 300, 0, rng=rng)] +
                       [S.person(o, cx, 300, 0, rng=rng) for o, cx in others])
    assert info.state == T.TRACKING
    new = _changed_look(tgt, rng, 0.75)
    states = []
    for k in range(60):                  # 4 s, a check every second
        p = S.person(tgt, 320, 300, 0, rng=rng)
        p.torso_embedding = S.unit(new + rng.normal(size=S.TORSO_DIM) * 0.3 / math.sqrt(S.TORSO_DIM))
        ps = [p]
        for o, cx in others:
            q = S.person(o, cx, 300, 0, rng=rng)
            if o is None:
                q.torso_embedding = S.unit(new + rng.normal(size=S.TORSO_DIM) * 0.3 / math.sqrt(S.TORSO_DIM))
                q.torso_model = S.TORSO_MODEL
            ps.append(q)
        info, t = step(tt, t, ps)
        states.append(info.state)
        tt.pop_warnings()
    bank_cos = float(np.dot(new, tt.bank.torso_mean / np.linalg.norm(tt.bank.torso_mean)))
    return states, bank_cos


def test_continuity_keeps_a_target_whose_look_changed():
    """The bank no longer matches (cosine ~0.6 < 0.8 - swap_margin), but the track looks as it did at its last
    confirmation (cosine ~0.75 >= 0.6): kept with continuity_thresholds, dropped without."""
    states, bank_cos = _track_changed_look({'continuity_thresholds': {S.TORSO_MODEL: 0.6}})
    assert bank_cos < 0.8 - 0.05
    assert all(s == T.TRACKING for s in states)
    states, _ = _track_changed_look({'continuity_thresholds': {}})
    assert states[-1] != T.TRACKING


def test_continuity_needs_the_track_to_match_its_reference_better_than_anyone():
    """Someone beside the target looks as much like the track's reference: no rescue, the check fails."""
    rng = np.random.default_rng(5)
    states, _ = _track_changed_look({'continuity_thresholds': {S.TORSO_MODEL: 0.6}},
                                    others=((S.Identity(rng), 80.0), (None, 560.0)))
    assert states[-1] != T.TRACKING


# ---------------------------------------------------------------- the target's motion in odom (crowd)
def _opt(x_base, y_base):
    """Optical-frame position of a torso at (x, y) in base_link (C2B: camera 0.2 m ahead, 0.9 m up)."""
    return (-y_base, 0.0, x_base - 0.2)


def _walk_then_fragment(world, config, others=()):
    """The target walks left at 1.2 m/s, 2 m ahead; its box then halves (a new SORT track: no IoU, size ratio
    2) while its position goes on along the same line; frames without embeddings from then on."""
    rng, tgt, intf = world
    tt, t = _registered(world, config)
    tt.set_odom_pose((0.0, 0.0, 0.0))
    y = 0.0
    for k in range(15):
        info, t = step(tt, t, [S.person(tgt, 320 - 4 * k, 300, 180, rng=rng, position=_opt(2.0, y))])
        y += 1.2 / 15
    assert info.state == T.TRACKING
    old = info.target_track_id
    states = []
    for k in range(8):
        ps = [S.person(tgt, 262 - 4 * k, 150, 180, emb=False, rng=rng, position=_opt(2.0, y))]
        ps += [S.person(o, 420, 300, 180, emb=False, rng=rng, position=_opt(2.0, y + dy)) for o, dy in others]
        info, t = step(tt, t, ps)
        states.append(info.state)
        y += 1.2 / 15
    return tt, info, old, states


def test_fragmented_track_inherits_the_target_by_motion(world):
    """A new track born where the target's track ends, on its predicted path, is the target at once
    (provisional), without waiting for three re-id confirmations (no embeddings come here)."""
    tt, info, old, states = _walk_then_fragment(world, {'motion_reacquire': True})
    assert info.state == T.TRACKING and info.target_track_id != old
    assert info.provisional              # its appearance is still to be checked
    assert 'inherits the target by motion' in info.message or tt.check_due
    off = TargetTracker({'motion_reacquire': False})
    assert off.cfg['motion_reacquire'] is False
    _, info_off, _, _ = _walk_then_fragment(world, {'motion_reacquire': False})
    assert info_off.state != T.TRACKING  # without it: re-id needs embeddings


def test_motion_inheritance_waits_when_someone_else_is_near_the_prediction(world):
    rng, tgt, intf = world
    tt, info, old, states = _walk_then_fragment(world, {'motion_reacquire': True}, others=[(intf, 0.3)])
    assert T.TRACKING not in states[3:], info.message


def test_reid_candidate_out_of_reach_is_not_the_target(world):
    """0.3 s after the target was lost 2 m ahead, someone in its clothes 9 m away cannot be it (2 m/s + 1 m)."""
    rng, tgt, intf = world
    for reach, expect in ((2.0, False), (0.0, True)):
        tt, t = _registered(world, {'reach_speed': reach, 'reid_mode': 'paper'})
        tt.set_odom_pose((0.0, 0.0, 0.0))
        for k in range(10):
            info, t = step(tt, t, [S.person(tgt, 320, 300, 180, rng=rng, position=_opt(2.0, 0.0))])
        for k in range(4):
            info, t = step(tt, t, [])
        tracked = False
        for k in range(8):
            info, t = step(tt, t, [S.person(tgt, 330, 70, 180, rng=rng, position=_opt(9.0, 0.0))])
            tracked |= info.state == T.TRACKING
        assert tracked == expect, (reach, info.message)
        if not expect:
            assert 'within reach' in info.message


def test_lookalike_seen_beside_the_target_needs_the_face(world):
    """Someone in the target's clothes (torso cos 0.97: above the threshold) walked beside the target; the
    target leaves and the look-alike stays, seen from the back: clothes alone never re-identify it (the paper's
    torso rule would); once the real target shows its face it is re-identified."""
    rng, tgt, _ = world
    twin = S.Identity(rng, like=tgt, torso_cos=0.97)
    for required in (True, False):
        tt, t = _registered(world, {'lookalike_face_required': required, 'reid_mode': 'paper'})
        for k in range(20):
            info, t = step(tt, t, [S.person(tgt, 200, 300, 0, rng=rng), S.person(twin, 450, 300, 180, rng=rng)])
        assert info.state == T.TRACKING and info.bbox[0] < 300
        wrong = 0
        for k in range(45):
            info, t = step(tt, t, [S.person(twin, 450, 300, 180, rng=rng)])
            wrong += info.state == T.TRACKING
        if not required:
            assert wrong > 0                 # the paper's rule: the look-alike's clothes pass
            continue
        assert wrong == 0, info.message
        assert 'waiting for its face' in info.message
        for k in range(15):
            info, t = step(tt, t, [S.person(tgt, 200, 300, 0, rng=rng), S.person(twin, 450, 300, 180, rng=rng)])
        assert info.state == T.TRACKING and info.bbox[0] < 300


def test_clothes_still_decide_when_they_score_clearly_above_the_lookalike(world):
    """An interferer whose torso just passes the threshold (cos 0.88 to the target's clothes) walked beside the
    target; the target comes back alone from behind (torso only): its clothes score well above the interferer's
    best, so it is re-identified without its face (a twin in the same clothes makes it wait: test above)."""
    rng, tgt, _ = world
    near = S.Identity(rng, like=tgt, torso_cos=0.88)
    tt, t = _registered(world, {'reid_mode': 'paper'})
    for k in range(20):
        info, t = step(tt, t, [S.person(tgt, 200, 300, 0, rng=rng), S.person(near, 450, 300, 180, rng=rng)])
    assert info.state == T.TRACKING
    assert tt.lookalike_seen is not None          # its torso passed: the face rule is engaged
    for k in range(10):
        info, t = step(tt, t, [])
    tracked = 0
    for k in range(30):
        info, t = step(tt, t, [S.person(tgt, 320, 300, 180, rng=rng)])
        tracked += info.state == T.TRACKING
    assert tracked > 0, info.message


def _frames_until_dropped(score):
    """The target's track goes on with a stranger's look at detection score `score` (sort/high_score 0.5):
    frames until it is no longer TRACKING."""
    rng = np.random.default_rng(11)
    tgt, stranger = S.Identity(rng), S.Identity(rng)
    tt, t = _registered((rng, tgt, None), {'use_face': False, 'sort': {'min_score': 0.1, 'high_score': 0.5}})
    for k in range(20):
        info, t = step(tt, t, [S.person(tgt, 320, 300, 0, rng=rng)])
    assert info.state == T.TRACKING
    for k in range(120):
        p = S.person(stranger, 320, 300, 0, rng=rng)
        p.score = score
        info, t = step(tt, t, [p])
        if info.state != T.TRACKING:
            return k
    return None


def test_a_low_score_crop_defers_a_failing_check_for_at_most_a_period():
    """A low-score detection's crop (ByteTrack's second pass: often a cut or blurred person) may confirm the
    target but not fail its check at once: the drop waits up to swap_check_period (1 s = 15 frames) for a
    high-score crop, and then comes on the low-score crops (bounded: a look-alike on low-score boxes is
    still dropped)."""
    high = _frames_until_dropped(0.99)
    low = _frames_until_dropped(0.3)
    assert high is not None and low is not None
    assert 14 <= low - high <= 17, (high, low)
