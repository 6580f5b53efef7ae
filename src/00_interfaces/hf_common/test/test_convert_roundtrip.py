"""Round trip types <-> messages (needs the built hf_msgs, no master)."""
import math

import numpy as np
import pytest

convert = pytest.importorskip('hf_common.convert')
from hf_common import types as T  # noqa: E402


def test_person_frame_roundtrip():
    kps = np.arange(51, dtype=np.float32).reshape(17, 3)
    p = T.Person(bbox=(1, 2, 30, 60), score=0.9, keypoints=kps, track_id=7, face_bbox=(5, 5, 10, 10),
                 face_embedding=np.ones(128, np.float32) / math.sqrt(128), face_model='m',
                 torso_bbox=(3, 20, 20, 25), torso_embedding=None, position=(0.1, 0.2, 3.0))
    f = T.PersonFrame(stamp=12.5, camera='rgbd', frame_id='rgbd_optical_frame', image_width=640,
                      image_height=480, persons=[p], embeddings_computed=True)
    back = convert.frame_from_msg(convert.frame_to_msg(f))
    q = back.persons[0]
    assert back.camera == 'rgbd' and back.stamp == pytest.approx(12.5) and back.embeddings_computed
    assert q.track_id == 7 and q.bbox == (1, 2, 30, 60) and q.has_face
    np.testing.assert_allclose(q.keypoints, kps)
    assert q.face_embedding.shape == (128,) and q.torso_embedding is None
    assert q.position == pytest.approx((0.1, 0.2, 3.0))
    assert math.isnan(q.viewpoint_deg)


def test_target_roundtrip_invalid_position_is_nan():
    t = T.TargetInfo(stamp=1.0, state=T.TRACKING, target_track_id=3, bbox=(0, 0, 10, 20))
    back = convert.target_from_msg(convert.target_to_msg(t))
    assert back.state == T.TRACKING and back.target_track_id == 3 and not back.position_valid
    assert back.bbox == (0, 0, 10, 20)
