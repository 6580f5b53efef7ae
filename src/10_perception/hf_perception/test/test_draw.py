"""The annotated camera image (perception/<cam>/debug_image): boxes, track IDs, the target, the scale."""
import numpy as np

from hf_common.types import Person, PersonFrame
from hf_perception.draw import annotate, track_ids


def frame(*boxes):
    return PersonFrame(0.0, 'fisheye', 'cam', 640, 480, [Person(b, score=0.9) for b in boxes])


def test_track_ids_match_by_overlap():
    f = frame((100, 100, 50, 120), (300, 100, 50, 120), (500, 300, 40, 80))
    tracks = [((302, 104, 50, 118), 7), ((98, 100, 52, 120), 3)]
    assert track_ids(f, tracks) == [3, 7, None]
    assert track_ids(f, []) == [None, None, None]
    assert track_ids(frame(), tracks) == []


def test_annotate_draws_ids_target_and_scales():
    f = frame((100, 100, 80, 200), (350, 100, 80, 200))
    tracks = [((100, 100, 80, 200), 3), ((350, 100, 80, 200), 7)]
    blank = np.zeros((480, 640, 3), np.uint8)
    plain = annotate(blank.copy(), f)
    with_ids = annotate(blank.copy(), f, tracks, (7, 'TARGET t0.80'))
    assert plain.shape == (480, 640, 3) and plain.any()
    # the target's box is drawn red (BGR), thicker; the other person's box stays green only
    red = (with_ids[..., 2] > 200) & (with_ids[..., 1] < 50) & (with_ids[..., 0] < 50)
    assert red[95:305, 345:435].sum() > 500
    assert red[95:305, 95:185].sum() == 0
    # the ID labels add pixels below the boxes
    assert (with_ids != plain).any()
    small = annotate(blank.copy(), f, tracks, (7, 'TARGET'), scale=0.5)
    assert small.shape == (240, 320, 3) and small.any()
