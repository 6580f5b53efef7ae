"""Feature bank persistence and validation."""
import os

import numpy as np
import pytest

from hf_tracking.bank import BankError, FeatureBank, check_embedding


def _bank(rng, nf=20, nt=30, fm='sim_face_v1', tm='sim_torso_v1'):
    f = rng.normal(size=(nf, 128)).astype(np.float32)
    t = rng.normal(size=(nt, 256)).astype(np.float32)
    f /= np.linalg.norm(f, axis=1, keepdims=True)
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    return FeatureBank(f, t, fm, tm, list(range(nf)), [i % 8 for i in range(nt)])


def test_roundtrip(tmp_path):
    b = _bank(np.random.default_rng(0))
    path = b.save(str(tmp_path / 'sub' / 'bank.npz'))
    assert os.path.isfile(path)
    assert not [n for n in os.listdir(tmp_path / 'sub') if n.startswith('.bank-')]  # no temp file left
    c = FeatureBank.load(path)
    assert np.array_equal(c.face, b.face) and np.array_equal(c.torso, b.torso)
    assert (c.face_model, c.torso_model, c.face_dim, c.torso_dim) == ('sim_face_v1', 'sim_torso_v1', 128, 256)
    assert np.allclose(c.torso_mean, b.torso_mean)
    assert list(c.torso_bins) == list(b.torso_bins)


def test_missing_truncated_and_garbage(tmp_path):
    with pytest.raises(BankError, match='does not exist'):
        FeatureBank.load(str(tmp_path / 'nope.npz'))
    path = _bank(np.random.default_rng(1)).save(str(tmp_path / 'bank.npz'))
    data = open(path, 'rb').read()
    trunc = tmp_path / 'trunc.npz'
    trunc.write_bytes(data[:len(data) // 2])
    with pytest.raises(BankError, match='truncated'):
        FeatureBank.load(str(trunc))
    junk = tmp_path / 'junk.npz'
    junk.write_bytes(b'hello world')
    with pytest.raises(BankError):
        FeatureBank.load(str(junk))
    other = tmp_path / 'other.npz'
    np.savez(str(other), a=np.zeros(3))
    with pytest.raises(BankError, match='not a feature bank'):
        FeatureBank.load(str(other))


def test_other_model_rejected(tmp_path):
    path = _bank(np.random.default_rng(2)).save(str(tmp_path / 'bank.npz'))
    with pytest.raises(BankError, match='face model'):
        FeatureBank.load(path, face_model='dlib_resnet_v1')
    with pytest.raises(BankError, match='torso model'):
        FeatureBank.load(path, torso_model='other_torso')
    FeatureBank.load(path, face_model='sim_face_v1', torso_model='sim_torso_v1')


def test_save_is_atomic_on_failure(tmp_path):
    rng = np.random.default_rng(3)
    path = _bank(rng).save(str(tmp_path / 'bank.npz'))
    before = open(path, 'rb').read()
    with pytest.raises(BankError, match='empty'):
        FeatureBank().save(path)
    assert open(path, 'rb').read() == before
    with pytest.raises(BankError, match='cannot save'):
        _bank(rng).save('/proc/hf_tracking_no_such_dir/bank.npz')


def test_invalid_content():
    with pytest.raises(BankError, match='model'):
        FeatureBank(np.ones((2, 4), np.float32), None, '', '')
    with pytest.raises(BankError, match='NaN'):
        FeatureBank(None, np.full((2, 4), np.nan, np.float32), '', 't')
    with pytest.raises(BankError, match='zero'):
        FeatureBank(None, np.zeros((2, 4), np.float32), '', 't')


def test_check_embedding():
    assert check_embedding(None, 4)[0] is None
    assert check_embedding(np.zeros(4), 4)[1] == 'all zeros'
    assert 'length' in check_embedding(np.ones(3), 4)[1]
    assert check_embedding([np.nan, 1, 1, 1], 4)[1] == 'not finite'
    v, _ = check_embedding([3.0, 4.0], 2)
    assert np.allclose(v, [0.6, 0.8])


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _two_view_person(rng, dim=256, front_back_cos=0.5):
    """Torso appearance with a shared part and a front / back part, like a jacket seen from both sides."""
    shared, uf, ub = _unit(rng.normal(size=(3, dim)))
    beta = np.sqrt(1.0 / front_back_cos - 1.0)
    return _unit(shared + beta * uf), _unit(shared + beta * ub)


def _views(rng, front, back, n, noise=0.3):
    w = rng.uniform(0, 1, size=(n, 1))             # 1 = front, 0 = back (a 360-degree turn)
    base = _unit(w * front + (1 - w) * back)
    return _unit(base + rng.normal(size=base.shape) * noise / np.sqrt(base.shape[1])).astype(np.float32)


def test_similarity_topk_compares_a_view_with_the_banks_views_of_it():
    rng = np.random.default_rng(3)
    front, back = _two_view_person(rng)
    bank = FeatureBank(np.zeros((0, 128), np.float32), _views(rng, front, back, 100), '', 'sim_torso_v1')
    seen_from_behind = _views(rng, back, back, 1)[0]
    by_mean = bank.similarity('torso', seen_from_behind)
    by_top10 = bank.similarity('torso', seen_from_behind, topk=10)
    assert by_mean == pytest.approx(float(bank.torso_mean @ seen_from_behind))
    assert by_top10 > by_mean + 0.05, (by_mean, by_top10)       # the 360-degree mean lies between the views
    # topk >= bank size = the mean of all single cosines
    assert bank.similarity('torso', seen_from_behind, topk=1000) == pytest.approx(
        float((bank.torso @ seen_from_behind).mean()), abs=1e-6)


def test_topk_separates_the_target_from_a_look_alike_better_than_the_mean():
    from hf_tracking import reid
    rng = np.random.default_rng(4)
    front, back = _two_view_person(rng)
    # the look-alike: both views at cosine 0.8 to the target's
    other = [_unit(0.8 * v + 0.6 * _unit(rng.normal(size=256) - (rng.normal(size=256) @ v) * v)) for v in (front, back)]
    bank = FeatureBank(np.zeros((0, 128), np.float32), _views(rng, front, back, 100), '', 'sim_torso_v1')
    th = {'sim_torso_v1': 0.8}
    gaps = {}
    for k in (0, 10):
        topk = {'sim_torso_v1': k}
        target = [reid.score_candidate(bank, None, e, th, topk=topk).torso for e in _views(rng, back, back, 50)]
        look_alike = [reid.score_candidate(bank, None, e, th, topk=topk).torso
                      for e in _views(rng, other[1], other[1], 50)]
        gaps[k] = np.mean(target) - np.mean(look_alike)
    assert gaps[10] > gaps[0] + 0.02, gaps
    # models not listed keep the paper's bank mean
    e = _views(rng, back, back, 1)[0]
    assert reid.score_candidate(bank, None, e, th, topk={'other_model': 10}).torso == pytest.approx(
        float(bank.torso_mean @ e), abs=1e-6)


def test_bank_topk_parameter_is_validated():
    from hf_common.params import ParamError
    from hf_tracking.target_tracker import TargetTracker
    for bad in ({'sim_torso_v1': -1}, {'sim_torso_v1': 2.5}, {'sim_torso_v1': True}):
        with pytest.raises(ParamError, match='bank_topk'):
            TargetTracker({'bank_topk': bad})
    assert TargetTracker({'bank_topk': {'sim_torso_v1': 10}}).cfg['bank_topk'] == {'sim_torso_v1': 10}


def test_crafted_files_are_bank_errors(tmp_path):
    """Whatever a file holds, loading it raises BankError with the reason (the node reports it and goes on),
    never another exception; numpy loads without pickle, so an object array is refused too."""
    import json
    from hf_tracking import bank as B
    good = _bank(np.random.default_rng(5))
    hdr = dict(format=B.FORMAT, face_model='m', torso_model='m', face_samples=2, torso_samples=2, face_dim=3,
               torso_dim=3, sha256='x', meta={})
    cases = {
        'strings': dict(face=np.array([['a', 'b', 'c']] * 2), torso=np.ones((2, 3), np.float32),
                        face_bins=np.zeros(2, np.int16), torso_bins=np.zeros(2, np.int16)),
        'bins_2d': dict(face=np.ones((2, 3), np.float32), torso=np.ones((2, 3), np.float32),
                        face_bins=np.zeros((2, 2), np.int16), torso_bins=np.zeros(2, np.int16)),
        'bins_short': dict(face=np.ones((2, 3), np.float32), torso=np.ones((2, 3), np.float32),
                           face_bins=np.zeros(1, np.int16), torso_bins=np.zeros(2, np.int16)),
        'objects': dict(face=np.array([None, 1], dtype=object), torso=np.ones((2, 3), np.float32),
                        face_bins=np.zeros(2, np.int16), torso_bins=np.zeros(2, np.int16)),
        'header_not_json': dict(face=good.face, torso=good.torso, face_bins=good.face_bins,
                                torso_bins=good.torso_bins),
    }
    for name, arrays in cases.items():
        p = tmp_path / (name + '.npz')
        header = np.array('{not json' if name == 'header_not_json' else json.dumps(hdr))
        np.savez(str(p), header=header, **arrays)
        with pytest.raises(BankError):
            FeatureBank.load(str(p))


def test_disk_full_while_saving_keeps_the_old_bank(tmp_path, monkeypatch):
    """ENOSPC while the new bank is written: BankError naming it, the old file byte-for-byte intact, no
    temporary file left (the write goes to a temporary file, fsync, os.replace)."""
    import errno
    rng = np.random.default_rng(6)
    path = _bank(rng).save(str(tmp_path / 'bank.npz'))
    before = open(path, 'rb').read()
    real_savez = np.savez

    def full(f, **arrays):
        real_savez(f, **arrays)              # part of the archive written, then the disk is full
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    monkeypatch.setattr(np, 'savez', full)
    with pytest.raises(BankError, match='No space left'):
        _bank(rng).save(path)
    monkeypatch.undo()
    assert open(path, 'rb').read() == before
    assert FeatureBank.load(path).face.shape == (20, 128)
    assert [n for n in os.listdir(tmp_path)] == ['bank.npz']
