"""hf_torso_market_v1 and _v2 (the Market-1501-trained re-ID networks that ship with the package): loading, output,
perceive_images --crops, and clear errors for a missing or corrupt model file."""
import json
import os

import cv2
import numpy as np
import pytest

from hf_perception import torso as T
from hf_perception.models import ModelError


@pytest.fixture(scope='module')
def net():
    return T.ReidNetEmbedder()


def person_crop(seed, shirt, trousers, h=128, w=64):
    """A synthetic upright 'person' crop: background noise, a head, a shirt and trousers of given colours."""
    rng = np.random.default_rng(seed)
    im = rng.integers(90, 140, (h, w, 3)).astype(np.uint8)
    cv2.ellipse(im, (w // 2, h // 9), (w // 8, h // 14), 0, 0, 360, (120, 150, 200), -1)
    cv2.rectangle(im, (w // 5, h // 5), (4 * w // 5, h // 2), shirt, -1)
    cv2.rectangle(im, (w // 4, h // 2), (3 * w // 4, 19 * h // 20), trousers, -1)
    return im


def test_default_model_ships_and_loads(net):
    assert T.DEFAULT_TORSO_MODEL == 'hf_torso_market_v1' and net.model_id == T.DEFAULT_TORSO_MODEL
    assert os.path.isfile(net.path) and os.path.getsize(net.path) < 6e6   # fp16 weights, ~4.5 MB
    assert (net.input_h, net.input_w) == (128, 64) and net.dim == 1280 and net.crop_kind == 'body'


def test_output_shape_normalisation_and_similarity(net):
    a = person_crop(0, (40, 40, 200), (60, 40, 20))        # red shirt, dark trousers (BGR)
    a2 = cv2.resize(person_crop(1, (40, 40, 200), (60, 40, 20)), (80, 170))   # same clothes, another size
    b = person_crop(2, (200, 160, 30), (220, 220, 220))    # blue shirt, white trousers
    img = np.zeros((300, 400, 3), np.uint8)
    img[10:138, 10:74] = a
    e = net.embed(img, [(10, 10, 64, 128), None, (500, 500, 10, 10)])
    assert e[1] is None and e[2] is None
    assert e[0].shape == (1280,) and e[0].dtype == np.float32
    assert np.linalg.norm(e[0]) == pytest.approx(1.0, abs=1e-5)
    X = net.embed_crops([a, a2, b])
    assert X.shape == (3, 1280) and np.allclose(np.linalg.norm(X, axis=1), 1.0, atol=1e-5)
    assert np.allclose(X[0], e[0], atol=1e-5)                 # same pixels, same embedding
    assert float(X[0] @ X[1]) > float(X[0] @ X[2])            # same clothes closer than other clothes
    assert net.embed_crops([]).shape == (0, 1280)


def test_missing_and_corrupt_model_file(tmp_path):
    with pytest.raises(ModelError, match='missing.*hf_torso_market_v1.onnx'):
        T.ReidNetEmbedder(path=str(tmp_path / 'hf_torso_market_v1.onnx'))
    bad = tmp_path / 'bad.onnx'
    bad.write_bytes(b'not an onnx model')
    with pytest.raises(ModelError, match='cannot load %s .corrupt' % bad):
        T.ReidNetEmbedder(path=str(bad))
    with pytest.raises(ModelError, match='unknown re-ID network'):
        T.ReidNetEmbedder('osnet_x9')


def _crop_files(tmp_path):
    paths = []
    for i, (s, t) in enumerate((((40, 40, 200), (60, 40, 20)), ((200, 160, 30), (220, 220, 220)))):
        p = tmp_path / ('%04d_c%ds1_000100_01.png' % (i + 1, i + 1))
        cv2.imwrite(str(p), person_crop(i, s, t))
        paths.append(str(p))
    return paths


def test_cli_crops_mode(tmp_path, model_dir):
    from hf_perception import cli
    from hf_perception.pipeline import TORSO_THRESHOLDS
    paths = _crop_files(tmp_path)
    out = tmp_path / 'o.json'
    assert cli.main(['--crops', '--out', str(out), '--param', 'model_dir=%s' % model_dir] + paths) == 0
    d = json.loads(out.read_text())
    assert d['torso_model'] == 'hf_torso_market_v1'
    assert d['thresholds']['torso'] == TORSO_THRESHOLDS['hf_torso_market_v1']
    assert [im['path'] for im in d['images']] == paths
    for im in d['images']:
        assert (im['width'], im['height']) == (64, 128) and len(im['persons']) == 1
        p = im['persons'][0]
        assert p['bbox'] == [0.0, 0.0, 64.0, 128.0] and p['score'] == 1.0 and len(p['keypoints']) == 17
        assert len(p['torso_embedding']) == 1280 and abs(np.linalg.norm(p['torso_embedding']) - 1) < 1e-4
        assert len(p['torso_bbox']) == 4 and p['face_bbox'] is None and p['face_embedding'] is None
    # the previous model stays selectable; its threshold comes with it
    assert cli.main(['--crops', '--out', str(out), '--param', 'model_dir=%s' % model_dir,
                     '--param', 'torso_model=hf_torso_v1'] + paths[:1]) == 0
    d = json.loads(out.read_text())
    assert d['torso_model'] == 'hf_torso_v1' and d['thresholds']['torso'] == TORSO_THRESHOLDS['hf_torso_v1']
    assert len(d['images'][0]['persons'][0]['torso_embedding']) == T.TorsoEmbedder(model_dir).dim
    assert cli.main(['--crops', '--out', str(out), '--param', 'model_dir=%s' % model_dir,
                     '--param', 'torso_model=hf_torso_market_v2'] + paths[:1]) == 0
    d = json.loads(out.read_text())
    assert d['torso_model'] == 'hf_torso_market_v2' and len(d['images'][0]['persons'][0]['torso_embedding']) == 1280


def test_cli_crops_finds_a_face(tmp_path, model_dir, astronaut):
    from hf_perception import cli
    p = tmp_path / 'astronaut.png'
    cv2.imwrite(str(p), astronaut)
    out = tmp_path / 'o.json'
    assert cli.main(['--crops', '--out', str(out), '--param', 'model_dir=%s' % model_dir, str(p)]) == 0
    person = json.loads(out.read_text())['images'][0]['persons'][0]
    assert len(person['face_bbox']) == 4 and len(person['face_embedding']) == 128


def test_cli_corrupt_model_exits_2(tmp_path, model_dir, monkeypatch, capsys):
    from hf_perception import cli
    (tmp_path / 'hf_torso_market_v1.onnx').write_bytes(b'\x00garbage')
    monkeypatch.setattr(T, 'WEIGHTS_DIR', str(tmp_path))
    paths = _crop_files(tmp_path)
    assert cli.main(['--crops', '--out', str(tmp_path / 'o.json'), '--param', 'model_dir=%s' % model_dir]
                    + paths) == 2
    err = capsys.readouterr().err
    assert 'ERROR' in err and str(tmp_path / 'hf_torso_market_v1.onnx') in err and 'Traceback' not in err
