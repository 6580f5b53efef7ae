"""keypoint_refine: a second pose pass on each small person's crop (hf_perception.refine)."""
import cv2
import numpy as np

from hf_perception.pipeline import PerceptionPipeline
from hf_perception.refine import person_crop, zoom


def test_person_crop_pads_outside_the_image():
    img = np.zeros((100, 200, 3), np.uint8)
    img[:, :] = (1, 2, 3)
    crop, x0, y0 = person_crop(img, (-10, 20, 20, 40), margin=1.5)     # 60 x 60 around (0, 40)
    assert crop.shape == (60, 60, 3) and (x0, y0) == (-30, 10)
    assert tuple(crop[30, 0]) == (114, 114, 114) and tuple(crop[30, 59]) == (1, 2, 3)
    # the full pass at 448 sees a 640 x 480 image at 0.6: a 60 px person is magnified ~4x, a 450 px one not
    assert zoom((0, 0, 20, 60), 0.6, 384, 32) > 3.0
    assert zoom((0, 0, 150, 450), 0.6, 384, 32) < 1.0


def test_refined_keypoints_only_on_embedding_frames(model_dir, astronaut):
    canvas = np.full((480, 640, 3), 120, np.uint8)
    canvas[200:320, 260:380] = cv2.resize(astronaut, (120, 120), interpolation=cv2.INTER_AREA)
    plain = PerceptionPipeline({'model_dir': model_dir})
    ref = PerceptionPipeline({'model_dir': model_dir, 'keypoint_refine': True})
    a = plain.process(canvas).persons[0]
    b = ref.process(canvas).persons[0]
    c = ref.process(canvas, compute_embeddings=False).persons[0]
    np.testing.assert_array_equal(c.keypoints, a.keypoints)          # no embeddings: the full pass's keypoints
    assert not np.array_equal(b.keypoints, a.keypoints)
    assert b.bbox == a.bbox and b.score == a.score
    # the same person: the refined nose lies within a few px of the full pass's, inside the face
    assert np.hypot(*(b.keypoints[0, :2] - a.keypoints[0, :2])) < 6.0
    assert 280 <= b.keypoints[0, 0] <= 360 and 200 <= b.keypoints[0, 1] <= 270
    assert b.has_face and b.torso_bbox is not None


def test_refine_budget_takes_the_tallest_people_first(model_dir, astronaut):
    canvas = np.full((480, 640, 3), 120, np.uint8)
    canvas[150:290, 80:220] = cv2.resize(astronaut, (140, 140), interpolation=cv2.INTER_AREA)
    canvas[200:310, 400:510] = cv2.resize(astronaut, (110, 110), interpolation=cv2.INTER_AREA)
    plain = sorted(PerceptionPipeline({'model_dir': model_dir}).process(canvas).persons, key=lambda p: p.bbox[0])
    assert len(plain) == 2
    for budget, refined in ((1, [True, False]), (2, [True, True])):
        pipe = PerceptionPipeline({'model_dir': model_dir, 'keypoint_refine': True,
                                   'keypoint_refine_max_people': budget})
        got = sorted(pipe.process(canvas).persons, key=lambda p: p.bbox[0])
        assert [not np.array_equal(g.keypoints, p.keypoints) for g, p in zip(got, plain)] == refined
