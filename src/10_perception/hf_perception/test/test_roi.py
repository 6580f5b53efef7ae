"""The zoomed far_roi detector pass (hf_perception.roi + PerceptionPipeline far_roi)."""
import cv2
import numpy as np
import pytest

from hf_common.params import ParamError
from hf_perception.detector import Detection
from hf_perception.pipeline import PerceptionPipeline
from hf_perception.roi import merge_roi, roi_box, shift, valid_fractions


def _det(x, y, w, h, score):
    return Detection((float(x), float(y), float(w), float(h)), score, np.zeros((17, 3), np.float32))


def test_roi_box_and_fractions():
    assert roi_box([], 640, 480) is None
    assert roi_box([0.09, 0.33, 0.91, 0.67], 640, 480) == (58, 158, 582, 322)
    assert roi_box([0.5, 0.5, 0.52, 0.52], 640, 480) is None        # no room for a person
    assert valid_fractions([]) and valid_fractions([0, 0.2, 1, 0.8])
    for bad in ([0.5, 0.2, 0.4, 0.8], [0, 0, 1], [0, 0, 1.2, 1], 'x', [0, 0, True, 1]):
        assert not valid_fractions(bad)
    with pytest.raises(ParamError, match='far_roi'):
        PerceptionPipeline({'far_roi': [0.2, 0.2, 0.1, 0.8]})


def test_merge_keeps_inner_drops_cut_and_duplicates():
    box = (100, 100, 500, 300)
    full = [_det(300, 150, 20, 60, 0.2)]
    roi = [_det(302, 151, 19, 59, 0.7),    # the same far person, better scored: replaces the full pass's
           _det(400, 100, 50, 150, 0.9),   # cut by the band's top edge: a near person, the full pass's job
           _det(150, 200, 15, 50, 0.4)]    # a far person only the zoomed pass found
    out = merge_roi(full, roi, box, 640, 480)
    assert [d.score for d in out] == [0.7, 0.4]
    # an edge of the band that is the image edge does not cut
    assert len(merge_roi([], [_det(0, 150, 20, 60, 0.5)], (0, 100, 640, 300), 640, 480)) == 1
    d = shift([_det(1, 2, 3, 4, 0.5)], 10, 20)[0]
    assert d.bbox == (11.0, 22.0, 3.0, 4.0) and d.keypoints[0, 0] == 10 and d.keypoints[0, 1] == 20


def test_far_person_found_only_by_the_zoomed_pass(model_dir, astronaut):
    """A person ~60 px tall in a 1600 x 1200 image: ~16 px at the full pass's 448 input, missed there."""
    canvas = np.full((1200, 1600, 3), 120, np.uint8)
    canvas[568:632, 768:832] = cv2.resize(astronaut, (64, 64), interpolation=cv2.INTER_AREA)
    plain = PerceptionPipeline({'model_dir': model_dir}).process(canvas, compute_embeddings=False)
    assert plain.persons == []
    zoom = PerceptionPipeline({'model_dir': model_dir, 'far_roi': [0.35, 0.35, 0.65, 0.65]})
    f = zoom.process(canvas, compute_embeddings=False)
    assert len(f.persons) == 1
    x, y, w, h = f.persons[0].bbox
    assert 760 <= x + w / 2 <= 840 and 560 <= y + h / 2 <= 640
