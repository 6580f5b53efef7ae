"""Fuzzing the stack's inputs: random-field and random-byte messages of every subscribed type (issue 26).

random_message(cls, rng) fills every field of a genpy message class with random values (NaN, inf, huge and
negative numbers, random strings and frame ids, arrays of random length, byte blobs whose length disagrees
with the declared sizes). Fuzzer publishes those, and frames of random bytes that do not even deserialize, on
every input topic of the stack as a second publisher, while the real publishers go on.
"""
import io

import genpy
import numpy as np
import roslib.message

from relay_node import raw_class

# every topic a node of the stack subscribes (docs/interfaces.md), with its type
INPUTS = [
    ('lidar/points', 'sensor_msgs/PointCloud2'),
    ('odom', 'nav_msgs/Odometry'),
    ('perception/fisheye/persons', 'hf_msgs/PersonArray'),
    ('perception/rgbd/persons', 'hf_msgs/PersonArray'),
    ('fisheye/camera_info', 'sensor_msgs/CameraInfo'),
    ('rgbd/rgb/camera_info', 'sensor_msgs/CameraInfo'),
    ('tracking/target', 'hf_msgs/TargetState'),
    ('tracking/need_embeddings', 'std_msgs/Bool'),
    ('following/active_camera', 'std_msgs/String'),
    ('following/cmd_request', 'geometry_msgs/Twist'),
    ('following/local_goal', 'geometry_msgs/PoseStamped'),
    ('visual_servo/cmd_request', 'geometry_msgs/Twist'),
    ('obstacles/points', 'sensor_msgs/PointCloud2'),
    ('cmd_vel', 'geometry_msgs/Twist'),
    ('/tf', 'tf2_msgs/TFMessage'),          # every node's tf listener (/clock is left out: clock_back is its case)
]

_INT = {'int8': (-2 ** 7, 2 ** 7), 'uint8': (0, 2 ** 8), 'byte': (-2 ** 7, 2 ** 7), 'char': (0, 2 ** 8),
        'int16': (-2 ** 15, 2 ** 15), 'uint16': (0, 2 ** 16), 'int32': (-2 ** 31, 2 ** 31),
        'uint32': (0, 2 ** 32), 'int64': (-2 ** 63, 2 ** 63), 'uint64': (0, 2 ** 64)}
_FLOATS = [float('nan'), float('inf'), -float('inf'), 1e6, -1e6, 1e38, 0.0, -0.0, 1e-30]
_FRAMES = ['', 'base_link', 'odom', 'map', 'livox_frame', 'fisheye_optical_frame', 'nonexistent', '/', '\x00', 'é' * 3]


def _float(rng):
    return float(_FLOATS[rng.integers(len(_FLOATS))]) if rng.random() < 0.4 else float(rng.normal() * 10 ** rng.integers(0, 4))


def _int(kind, rng):
    lo, hi = _INT[kind]
    if rng.random() < 0.3:
        return int([lo, hi - 1, 0][rng.integers(3)])
    return int(rng.integers(max(lo, -1000), min(hi, 1000)))


def _value(t, rng, field=''):
    if t.endswith(']'):
        base, n = t[:t.index('[')], t[t.index('[') + 1:-1]
        if base in ('uint8', 'char', 'byte'):
            ln = int(n) if n else int(rng.integers(0, 4096))
            return rng.bytes(ln)
        ln = int(n) if n else int(rng.integers(0, 8 if '/' in base or base in _MSG_TYPES else 64))
        return [_value(base, rng) for _ in range(ln)]
    if t == 'bool':
        return bool(rng.random() < 0.5)
    if t in _INT:
        return _int(t, rng)
    if t in ('float32', 'float64'):
        return _float(rng)
    if t == 'string':
        if 'frame' in field:
            return _FRAMES[rng.integers(len(_FRAMES))]
        return ''.join(chr(int(c)) for c in rng.integers(32, 0x250, rng.integers(0, 20)))
    if t in ('time', 'duration'):
        cls = genpy.Time if t == 'time' else genpy.Duration
        return cls(int(rng.integers(0, 2 ** 31 - 1)) if rng.random() < 0.5 else int(rng.integers(0, 100)),
                   int(rng.integers(0, 999999999)))
    return random_message(roslib.message.get_message_class(t if '/' in t else 'std_msgs/' + t), rng)


_MSG_TYPES = ('Header',)


def random_message(cls, rng):
    m = cls()
    for name, t in zip(cls.__slots__, cls._slot_types):
        setattr(m, name, _value(t, rng, name))
    return m


class Fuzzer:
    """Publishes a random-field or random-byte message on every input topic per burst() call."""

    def __init__(self, rospy, seed=0, topics=INPUTS):
        self.rng = np.random.default_rng(seed)
        self.pubs = []
        for topic, type_name in topics:
            cls = roslib.message.get_message_class(type_name)
            raw = raw_class(cls)
            self.pubs.append((cls, raw, rospy.Publisher(topic, raw, queue_size=5)))
        self.sent = 0

    def burst(self):
        for cls, raw, pub in self.pubs:
            try:
                if self.rng.random() < 0.5:
                    b = io.BytesIO()
                    random_message(cls, self.rng).serialize(b)
                    pub.publish(raw(b.getvalue()))
                else:
                    pub.publish(raw(self.rng.bytes(int(self.rng.integers(0, 2048)))))
                self.sent += 1
            except Exception:      # noqa: BLE001 - a value genpy refuses to serialise: another one next time
                pass

    def stop(self):
        for _cls, _raw, pub in self.pubs:
            pub.unregister()
