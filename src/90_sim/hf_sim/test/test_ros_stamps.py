"""The node's sim-time stamps are exact (no master needed; skipped without rospy / built messages)."""
import pytest

rospy = pytest.importorskip('rospy')


def test_stamps_are_exact_multiples_of_the_tick():
    try:
        from hf_sim.ros_node import stamp_of
    except ImportError as err:          # hf_msgs not built
        pytest.skip(str(err))
    for tick in range(0, 200000, 7):
        t = tick * 0.01                  # how the core computes its time
        s = stamp_of(t)
        assert s.secs * 1000000000 + s.nsecs == tick * 10000000, t
    # (rospy.Time.from_sec truncates, e.g. 0.3 -> 0.299999999 s: that made sim-time timers skip steps)
