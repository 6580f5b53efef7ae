"""follow_video's core (ROS-free): REG parsing, frame sources, the registration/follow loop with the nodes'
embedding timing, OUT rows only while TRACKING, and exit code 2 with file:line on bad input. Synthetic
PersonFrames stand in for perception, so no video, no shared data (the models are only loaded by the
corrupt-model and no-match tests, which need what setup.sh prepares)."""
import math
import os

import cv2
import numpy as np
import pytest

from hf_common import types as T
from hf_following import follow_video as FV
from hf_perception.embedding_gate import EmbeddingGate
from hf_tracking.target_tracker import TargetTracker

DIM = 64


def _unit(v):
    return (v / np.linalg.norm(v)).astype(np.float32)


class World:
    """Two people walking across a 640x480 image: the target left to right, the other right to left; they
    cross around frame 40 (the other one in front). Torso embeddings: each identity plus noise."""

    def __init__(self, seed=0):
        self.rng = np.random.default_rng(seed)
        self.id = {1: _unit(self.rng.normal(size=DIM)), 2: _unit(self.rng.normal(size=DIM))}
        self.calls = []

    def boxes(self, n):
        return {1: (60 + 6.0 * n, 140, 60, 180), 2: (560 - 6.0 * n, 150, 62, 190)}

    def perceive(self, n, stamp, emb):
        self.calls.append((n, emb))
        persons = []
        for pid, b in self.boxes(n).items():
            p = T.Person(bbox=b, score=0.9)
            p.torso_bbox = (b[0] + 12, b[1] + 35, 36, 60)
            if emb:
                p.torso_embedding = _unit(self.id[pid] + self.rng.normal(size=DIM) * 0.2 / math.sqrt(DIM))
                p.torso_model = 'sim_torso_v1'
            persons.append(p)
        return T.PersonFrame(stamp, 'rgbd', 'video', 640, 480, persons, emb)


def _follower(world, fps=15.0, **cfg):
    base = {'use_face': False, 'cameras': {'rgbd': {'rate_hz': fps}}, 'registration_min_samples': 1}
    base.update(cfg)
    return FV.VideoFollower(TargetTracker(base), world.perceive, EmbeddingGate(0.0, 8.0), fps)


def test_parse_reg(tmp_path):
    p = tmp_path / 'reg.txt'
    p.write_text('# comment\n1,7,10,20,30,40,1,-1,-1,-1\n\n2,7,11,21,30,40\n')
    assert FV.parse_reg(str(p)) == {1: (10, 20, 30, 40), 2: (11, 21, 30, 40)}
    for text, where in (('1,7,10,20,30,40\n2,8,10,20,30,40\n', ':2: id 8'), ('1,7,10,20\n', ':1: bad row'),
                        ('1,7,a,20,30,40\n', ':1: bad row'), ('0,7,1,2,3,4\n', ':1: frame'),
                        ('1,7,1,2,0,4\n', ':1: box'), ('1,7,1,2,3,4\n1,7,1,2,3,4\n', ':2: frame 1 appears twice'),
                        ('\n# nothing\n', 'no rows')):
        p.write_text(text)
        with pytest.raises(FV.InputError) as e:
            FV.parse_reg(str(p))
        assert str(p) in str(e.value) and where in str(e.value), str(e.value)
    with pytest.raises(FV.InputError):
        FV.parse_reg(str(tmp_path / 'missing.txt'))


def test_frame_sources(tmp_path):
    d = tmp_path / 'img'
    d.mkdir()
    for n in (3, 4, 10):
        cv2.imwrite(str(d / ('%06d.png' % n)), np.full((40, 50, 3), n, np.uint8))
    src = FV.FrameSource(str(d))
    assert src.numbers == [3, 4, 10] and src.fps is None
    assert [(n, int(img[0, 0, 0])) for n, img in src] == [(3, 3), (4, 4), (10, 10)]
    # names without a unique number: the 1-based position
    e = tmp_path / 'named'
    e.mkdir()
    for name in ('b.png', 'a.png'):
        cv2.imwrite(str(e / name), np.zeros((40, 50, 3), np.uint8))
    assert FV.FrameSource(str(e)).numbers == [1, 2]
    (d / '000011.jpg').write_bytes(b'not a jpeg')
    with pytest.raises(FV.InputError, match='000011.jpg'):
        list(FV.FrameSource(str(d)))
    empty = tmp_path / 'empty'
    empty.mkdir()
    with pytest.raises(FV.InputError, match='no images'):
        FV.FrameSource(str(empty))
    video = str(tmp_path / 'v.avi')
    w = cv2.VideoWriter(video, cv2.VideoWriter_fourcc(*'MJPG'), 10.0, (64, 48))
    for k in range(5):
        w.write(np.full((48, 64, 3), 40 * k, np.uint8))
    w.release()
    src = FV.FrameSource(video)
    assert [n for n, _ in src] == [1, 2, 3, 4, 5] and src.fps == pytest.approx(10.0)
    bad = tmp_path / 'bad.mp4'
    bad.write_bytes(b'\0' * 100)
    with pytest.raises(FV.InputError, match='bad.mp4'):
        FV.FrameSource(str(bad))
    with pytest.raises(FV.InputError, match='no such'):
        FV.FrameSource(str(tmp_path / 'nothing'))


def test_registration_then_follow_with_node_timing():
    world = World()
    fol = _follower(world)
    reg = {n: world.boxes(n)[1] for n in range(1, 16)}
    frames = [(n, n) for n in range(1, 81)]
    rows, summ = FV.run(frames, reg, fol)
    assert summ.registration.success and summ.reg_matched == 15
    emb = dict(world.calls)
    assert all(emb[n] for n in range(1, 16))              # every registration frame is embedded
    # afterwards the nodes' timing: embeddings only while the tracker asks, at most 8 Hz of frame time
    stamps = [n / 15.0 for n in range(16, 81) if emb[n]]
    assert 0 < len(stamps) < 65
    assert min(np.diff(stamps)) >= 1 / 8.0 - 1e-3
    claimed = {int(r.split(',')[0]): [float(v) for v in r.split(',')[2:6]] for r in rows}
    assert min(claimed) >= 16                             # no row for the registration frames
    for r in rows:                                        # frame,1,x,y,w,h,score,-1,-1,-1
        v = r.split(',')
        assert len(v) == 10 and v[1] == '1' and v[7:] == ['-1', '-1', '-1']
    # the claimed box is the target's, also after the crossing
    for n, b in claimed.items():
        assert abs(b[0] - world.boxes(n)[1][0]) < 15, (n, b)
    assert len(claimed) >= 50 and max(claimed) >= 75


def test_rows_only_while_tracking():
    world = World(1)
    fol = _follower(world)
    reg = {n: world.boxes(n)[1] for n in range(1, 11)}
    states = []

    def on_frame(r, _img):
        states.append((r.frame, r.info.state, FV.out_row(r) is not None))
    base = world.perceive

    def gone(n, stamp, emb):                              # the target leaves the view at frame 30
        f = base(n, stamp, emb)
        if n >= 30:
            f.persons = f.persons[1:]
        return f
    fol.perceive = gone
    rows, _ = FV.run([(n, n) for n in range(1, 60)], reg, fol, on_frame=on_frame)
    assert all(has == (s == T.TRACKING and n > 10) for n, s, has in states)
    assert any(s != T.TRACKING for n, s, _ in states if n >= 35)
    assert all(int(r.split(',')[0]) < 31 for r in rows)


def test_bank_instead_of_registration(tmp_path):
    world = World(2)
    fol = _follower(world)
    FV.run([(n, n) for n in range(1, 16)], {n: world.boxes(n)[1] for n in range(1, 16)}, fol)
    path = fol.tt.save_bank(str(tmp_path / 'bank.npz'))
    world2 = World(2)
    tt = TargetTracker({'use_face': False, 'cameras': {'rgbd': {'rate_hz': 15.0}}})
    tt.load_bank(path)
    fol2 = FV.VideoFollower(tt, world2.perceive, EmbeddingGate(0.0, 8.0), 15.0)
    rows, summ = FV.run([(n, n) for n in range(20, 60)], None, fol2)
    assert summ.registration is None and summ.follow_frames == 40
    assert len(rows) >= 30
    for r in rows:
        n, x = int(r.split(',')[0]), float(r.split(',')[2])
        assert abs(x - world2.boxes(n)[1][0]) < 15


def test_registration_errors_name_the_lines():
    world = World(3)
    fol = _follower(world)
    reg = {n: (600.0, 0.0, 20.0, 20.0) for n in range(1, 6)}          # nobody there
    with pytest.raises(FV.InputError, match=r'REG.txt:2,3,4,5,6: no detected person'):
        FV.run([(n, n) for n in range(1, 10)], reg, fol, reg_path='REG.txt', reg_lines={n: n + 1 for n in reg})
    fol = _follower(World(3))
    reg = {n: World(3).boxes(n)[1] for n in (1, 2, 20)}
    with pytest.raises(FV.InputError, match=r'REG.txt:9: frame 20 is not in the input'):
        FV.run([(n, n) for n in range(1, 10)], reg, fol, reg_path='REG.txt', reg_lines={1: 1, 2: 2, 20: 9})


def test_variants_are_the_evaluation_switches():
    from hf_following.variants import VARIANT_SWITCHES
    for v in FV.VIDEO_VARIANTS:
        tcfg, pcfg, gcfg = FV.make_config(v, [], 7.0)
        for k in ('use_reid', 'use_motion', 'use_face', 'use_torso'):
            assert tcfg[k] == VARIANT_SWITCHES[v][k]
        assert tcfg['cameras']['rgbd']['rate_hz'] == 7.0
        assert pcfg['use_face'] == VARIANT_SWITCHES[v]['use_face']
    tcfg, pcfg, gcfg = FV.make_config('ours', ['reid_mode=paper', 'pose_input_size=320', 'max_embedding_rate=4',
                                               'tracker.use_face=false'])
    assert tcfg['reid_mode'] == 'paper' and pcfg['pose_input_size'] == 320 and gcfg['max_embedding_rate'] == 4.0
    assert not tcfg['use_face'] and not pcfg['use_face']
    from hf_common.params import ParamError
    for bad in (['use_face=false'], ['no_such_key=1'], ['novalue'], ['reid_mode={x']):
        with pytest.raises(ParamError):
            FV.make_config('ours', bad)


def _images(folder, n=3, size=(96, 128)):
    os.makedirs(folder, exist_ok=True)
    for k in range(1, n + 1):
        cv2.imwrite(os.path.join(folder, '%06d.png' % k), np.full(size + (3,), 90, np.uint8))


def _cli(capsys, *args):
    code = FV.main(list(args) + ['--quiet'])
    return code, capsys.readouterr().err


def test_cli_bad_input_exits_2_naming_the_file(tmp_path, capsys):
    d = str(tmp_path / 'frames')
    _images(d)
    reg = tmp_path / 'reg.txt'
    out = str(tmp_path / 'out.txt')
    reg.write_text('1,1,10,10,20,40\n5,1,10,10,20,40\n')
    code, err = _cli(capsys, '--input', d, '--register', str(reg), '--out', out)
    assert code == 2 and '%s:2: frame 5 is not in the input' % reg in err and 'Traceback' not in err
    reg.write_text('1,1,10,10,20,40\n2,2,10,10,20,40\n')
    code, err = _cli(capsys, '--input', d, '--register', str(reg), '--out', out)
    assert code == 2 and '%s:2: id 2' % reg in err
    code, err = _cli(capsys, '--input', str(tmp_path / 'missing'), '--register', str(reg), '--out', out)
    assert code == 2 and 'missing' in err
    reg.write_text('1,1,10,10,20,40\n')
    code, err = _cli(capsys, '--input', d, '--register', str(reg), '--out', out, '--param', 'bogus=1')
    assert code == 2 and 'bogus' in err
    # a corrupt model file: named, exit 2
    m = tmp_path / 'models'
    m.mkdir()
    (m / 'yolo11n-pose.onnx').write_bytes(b'garbage' * 100)
    code, err = _cli(capsys, '--input', d, '--register', str(reg), '--out', out, '--param', 'model_dir=%s' % m)
    assert code == 2 and 'yolo11n-pose.onnx' in err and 'Traceback' not in err
    assert not os.path.exists(out)


def test_cli_no_person_matches_the_reg_box(tmp_path, capsys):
    from hf_perception import models
    try:
        models.model_path('yolo11n-pose.onnx')
    except models.ModelError as err:
        pytest.skip('models not prepared (launch_scripts/setup.sh): %s' % err)
    d = str(tmp_path / 'frames')
    _images(d)                                          # grey images: nobody
    reg = tmp_path / 'reg.txt'
    reg.write_text('1,1,10,10,20,40\n2,1,10,10,20,40\n')
    code, err = _cli(capsys, '--input', d, '--register', str(reg), '--out', str(tmp_path / 'o.txt'))
    assert code == 2 and '%s:1,2: no detected person overlaps the REG box' % reg in err
