"""The whole ROS-free pipeline on real images shipped by packages."""
import json
import math

import cv2
import numpy as np
import pytest

from hf_common.params import ParamError
from hf_perception.camera import CameraModel
from hf_perception.pipeline import FACE_THRESHOLD, PerceptionPipeline


def test_astronaut_full_path(pipeline, astronaut):
    f = pipeline.process(astronaut, stamp=3.5, camera='rgbd', frame_id='rgbd_optical_frame')
    assert f.embeddings_computed and f.image_width == 512 and f.stamp == 3.5
    assert len(f.persons) == 1
    p = f.persons[0]
    assert p.has_face and p.face_model == 'dlib_resnet_v1' and p.torso_model == 'hf_torso_market_v1'
    fx, fy, fw, fh = p.face_bbox
    nose = p.keypoints[0]
    assert fx < nose[0] < fx + fw and fy < nose[1] < fy + fh
    tx, ty, tw, th = p.torso_bbox
    for i in (5, 6):   # shoulders inside the torso box
        assert tx <= p.keypoints[i, 0] <= tx + tw and ty <= p.keypoints[i, 1] <= ty + th
    assert p.face_embedding.shape == (128,) and p.torso_embedding.ndim == 1
    assert p.viewpoint_deg < 45
    assert all(math.isnan(v) for v in p.position)    # no depth, no camera model


def test_two_people_each_get_their_own_face(pipeline, astronaut, grace_hopper):
    g = cv2.resize(grace_hopper, (427, 500))
    canvas = np.full((520, 960, 3), 90, np.uint8)
    canvas[8:520, 0:512] = astronaut
    canvas[20:520, 520:947] = g
    f = pipeline.process(canvas)
    faced = [p for p in f.persons if p.has_face]
    assert len(faced) == 2
    a, b = sorted(faced, key=lambda p: p.bbox[0])
    ref_a = pipeline.process(astronaut).persons[0].face_embedding
    assert float(a.face_embedding @ ref_a) > FACE_THRESHOLD
    assert float(b.face_embedding @ ref_a) < FACE_THRESHOLD


def test_detection_only_and_rgbd_position(pipeline, astronaut):
    cam = CameraModel.from_info(512, 512, [400, 0, 256, 0, 400, 256, 0, 0, 1], [0] * 5, 'plumb_bob')
    depth = np.full((512, 512), 1.8, np.float32)
    f = pipeline.process(astronaut, compute_embeddings=False, depth_m=depth, camera_model=cam)
    p = f.persons[0]
    assert not f.embeddings_computed and p.face_embedding is None and p.torso_embedding is None
    assert p.position[2] == pytest.approx(1.8)
    bad = pipeline.process(astronaut, compute_embeddings=False, depth_m=np.zeros_like(depth), camera_model=cam)
    assert all(math.isnan(v) for v in bad.persons[0].position)


def test_back_view_has_torso_but_no_face(pipeline, astronaut):
    """A person facing away: keypoints without a face -> no face box, torso embedding only. Simulated by
    blanking the face region (the detector then reports no usable face keypoints or RetinaFace finds none)."""
    img = astronaut.copy()
    img[60:200, 150:300] = 40
    f = pipeline.process(img)
    assert f.persons and not f.persons[0].has_face and f.persons[0].torso_embedding is not None


def test_empty_tiny_and_wrong_images(pipeline):
    assert pipeline.process(np.zeros((480, 640, 3), np.uint8)).persons == []
    assert pipeline.process(np.zeros((8, 8, 3), np.uint8)).persons == []
    with pytest.raises(ValueError, match='BGR uint8'):
        pipeline.process(np.zeros((480, 640), np.uint8))
    with pytest.raises(ValueError, match='BGR uint8'):
        pipeline.process(np.zeros((480, 640, 3), np.float32))


def test_unknown_parameter_names_closest(model_dir):
    with pytest.raises(ParamError, match="did you mean 'pose_input_size'"):
        PerceptionPipeline({'pose_input_sise': 320, 'model_dir': model_dir})
    with pytest.raises(ParamError, match='pose_input_size'):
        PerceptionPipeline({'pose_input_size': 333, 'model_dir': model_dir})


def test_cli_schema(tmp_path, astronaut, model_dir, monkeypatch):
    from hf_perception import cli
    monkeypatch.setenv('HF_MODEL_DIR', model_dir)
    png = tmp_path / 'a.png'
    cv2.imwrite(str(png), astronaut)
    out = tmp_path / 'o.json'
    assert cli.main(['--out', str(out), str(png)]) == 0
    d = json.loads(out.read_text())
    assert set(d['thresholds']) == {'face', 'torso'}
    im = d['images'][0]
    assert (im['width'], im['height']) == (512, 512) and len(im['persons']) == 1
    p = im['persons'][0]
    assert len(p['bbox']) == 4 and len(p['keypoints']) == 17 and len(p['keypoints'][0]) == 3
    assert len(p['face_bbox']) == 4 and len(p['face_embedding']) == 128 and len(p['torso_bbox']) == 4
    assert abs(np.linalg.norm(p['torso_embedding']) - 1) < 1e-4
    assert cli.main(['--out', str(out), str(tmp_path / 'missing.jpg')]) == 1
    assert json.loads(out.read_text())['images'][0]['error']


def test_low_score_detections_are_published_only_with_low_score_threshold(model_dir, astronaut):
    """ByteTrack's low-score detections: below person_score_threshold, kept down to low_score_threshold."""
    strict = PerceptionPipeline({'model_dir': model_dir, 'person_score_threshold': 0.995, 'use_face': False,
                                 'use_torso': False})
    assert strict.process(astronaut).persons == []
    low = PerceptionPipeline({'model_dir': model_dir, 'person_score_threshold': 0.995, 'low_score_threshold': 0.03,
                              'use_face': False, 'use_torso': False})
    ps = low.process(astronaut).persons
    assert len(ps) == 1 and 0.03 <= ps[0].score < 0.995
