"""Helpers shared by the packages' rostests (ROS: imports rospy and geometry_msgs; not used at run time)."""
import threading

import genpy
import rospy
from geometry_msgs.msg import TransformStamped


def optical_tf(child='fisheye_optical_frame', x=0.2, z=0.9, parent='base_link'):
    """The static transform parent -> a camera's optical frame at (x, 0, z) looking along the parent's x
    (optical: z forward, x right, y down; rpy = -pi/2, 0, -pi/2). Defaults: the fisheye of robot.yaml."""
    t = TransformStamped()
    t.header.stamp = rospy.Time.now()
    t.header.frame_id, t.child_frame_id = parent, child
    t.transform.translation.x, t.transform.translation.z = x, z
    t.transform.rotation.x, t.transform.rotation.y = -0.5, 0.5
    t.transform.rotation.z, t.transform.rotation.w = -0.5, 0.5
    return t


def record(owner, name, topic, msg_type, items=None):
    """Subscribe `topic` and keep its messages in the list owner.<name> under owner.lock (made if missing).
    items(msg) -> iterable keeps parts of each message instead (statuses_named). A test may reset
    owner.<name> = [] under the lock: the callback looks the list up on every message."""
    if not hasattr(owner, 'lock'):
        owner.lock = threading.Lock()
    setattr(owner, name, [])

    def keep(msg):
        with owner.lock:
            if items is None:
                getattr(owner, name).append(msg)
            else:
                getattr(owner, name).extend(items(msg))
    return rospy.Subscriber(topic, msg_type, keep)


def statuses_named(part):
    """items= for record() on /diagnostics: the statuses whose name contains `part`."""
    return lambda msg: [s for s in msg.status if part in s.name]


def raw_class(cls):
    """A message class of cls's type and md5sum carrying already serialized bytes: a typed subscriber accepts
    it (rospy.AnyMsg publishers cannot serve typed subscribers) and nothing is deserialized to pass it on. The
    fault suite's relays pass frames on with it; rostests send frames that do not deserialize with it."""
    class Raw(genpy.Message):
        _type = cls._type
        _md5sum = cls._md5sum
        _full_text = cls._full_text
        _has_header = False          # rospy would set header.seq: the bytes go out as they came
        __slots__ = ['buff']
        _slot_types = ['uint8[]']

        def __init__(self, buff=b''):
            self.buff = buff

        def serialize(self, out):
            out.write(self.buff)

        def deserialize(self, _str):
            return self
    return Raw
