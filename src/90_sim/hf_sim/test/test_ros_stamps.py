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


def test_sensor_mode_cloud_lies_in_the_lidar_ray_plane():
    """The sensor-mode stand-in cloud: every hit in the lidar's horizontal plane (z = 0 in its frame), so the
    obstacle map's rays to later hits pass through the voxels a person left (hits at other heights were
    never traversed again and stayed occupied: phantom obstacles along the followed person's path)."""
    import math
    import numpy as np
    try:
        from hf_sim.ros_node import sensor_mode_cloud
    except ImportError as err:
        pytest.skip(str(err))
    yaw = 0.7
    T = np.eye(4)
    T[:3, :3] = [[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]]
    T[:3, 3] = [2.0, 5.0, 0.55]
    pts = np.array([[3.0, 5.2], [6.9, 4.0], [2.0, 9.0]])
    c = sensor_mode_cloud(pts, T)
    assert c.shape == (3, 4)
    assert np.allclose(c[:, 2], 0.0, atol=1e-6)
    back = (np.c_[c[:, :3], np.ones(3)] @ T.T)[:, :3]
    assert np.allclose(back[:, :2], pts, atol=1e-5) and np.allclose(back[:, 2], 0.55, atol=1e-6)
    assert sensor_mode_cloud(np.zeros((0, 2)), T).shape == (0, 4)
