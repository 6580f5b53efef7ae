import threading
import time

import pytest

from hf_perception.depth_sync import DepthBuffer


def test_nearest_stamp_not_newest():
    buf = DepthBuffer(5)
    for k in range(4):
        buf.add(10.0 + k / 15.0, 'd%d' % k)
    depth, dt = buf.match(10.0 + 1 / 15.0, max_dt=0.1)
    assert depth == 'd1' and dt == pytest.approx(0.0)
    depth, dt = buf.match(10.0 + 1.4 / 15.0, max_dt=0.1)   # between frames 1 and 2: the nearer one
    assert depth == 'd1'


def test_too_far_gives_none_with_the_gap_and_empty_gives_none():
    buf = DepthBuffer(3)
    assert buf.match(1.0, max_dt=0.1) == (None, None)
    buf.add(1.0, 'a')
    depth, dt = buf.match(1.5, max_dt=0.1)
    assert depth is None and dt == pytest.approx(0.5)


def test_old_frames_drop_out_and_time_going_back_clears():
    buf = DepthBuffer(2)
    for k in range(3):
        buf.add(float(k), k)
    assert buf.match(0.0, max_dt=0.5) == (None, 1.0)     # frame 0 fell out of the 2-frame buffer
    buf.add(0.2, 'restart')                              # a bag loop / sim restart: stamps jump back
    assert buf.newest_stamp() == pytest.approx(0.2)
    assert buf.match(1.0, max_dt=0.5)[0] is None


def test_waits_for_the_depth_of_this_frame_then_takes_it():
    buf = DepthBuffer(5)
    buf.add(1.0, 'previous')
    threading.Timer(0.05, buf.add, (1.1, 'this')).start()
    t0 = time.monotonic()
    depth, dt = buf.match(1.1, max_dt=0.2, wait=2.0)
    assert depth == 'this' and dt == pytest.approx(0.0)
    assert time.monotonic() - t0 < 1.5                    # woken by the arrival, not by the timeout


def test_no_wait_when_the_depth_is_there_and_timeout_falls_back_to_nearest():
    buf = DepthBuffer(5)
    buf.add(1.0, 'previous')
    t0 = time.monotonic()
    depth, _ = buf.match(1.05, max_dt=0.1, wait=0.05)      # nothing newer arrives: the nearest within 0.1 s
    assert depth == 'previous' and time.monotonic() - t0 >= 0.04
    buf.add(1.1, 'next')
    t0 = time.monotonic()
    assert buf.match(1.05, max_dt=0.1, wait=5.0)[0] in ('previous', 'next')
    assert time.monotonic() - t0 < 1.0


def test_size_must_be_positive():
    with pytest.raises(ValueError):
        DepthBuffer(0)
