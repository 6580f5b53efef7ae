#!/usr/bin/env python3
"""Fault-injection relay: a ROS node between the simulator's topic and the stack's.

    relay_node.py NAME TOPIC:TYPE [TOPIC:TYPE ...]

For each TOPIC it subscribes /faults/raw/TOPIC (where the harness remaps the simulator's publisher) and
republishes on /TOPIC. Faults are switched on /faults/control (std_msgs/String, JSON
{"relay": NAME, "topic": TOPIC, "mode": MODE, ...}); every switch is answered on /faults/events with the stamp
of the last message passed unchanged, so the harness knows when the input became stale.

Modes: pass, drop (silent), half (every other message), freeze (the last good message again, same stamp),
nan_points / huge_points (PointCloud2: 1000 NaN or 1e6 m points appended), offset (Odometry / tf odom->base_link:
+1 m in x), zero (CameraInfo all zero), nan_position (PersonArray: every 3-D position NaN, what perception
publishes from an all-NaN depth image), clock_back (/clock 5 s behind), tf_drop_child (tf: drop transforms whose
child frame is `child`), static_to_dynamic (tf_static: the transform to `child` leaves /tf_static and is
published at 20 Hz on /tf instead, like a robot_state_publisher's joint; `drop` of that topic stops it),
random_fields (fuzz: every message replaced by one with random field values).
Pass-through is byte-for-byte (rospy.AnyMsg); a message is only deserialized while a mangling mode is on.
"""
import copy
import io
import json
import math
import struct
import sys
import threading

import genpy
import numpy as np
import roslib.message
import rospy
from hf_common.ros_testing import raw_class
from std_msgs.msg import String


def _stamp_of(msg):
    h = getattr(msg, 'header', None)
    if h is not None:
        return h.stamp.to_sec()
    if hasattr(msg, 'clock'):
        return msg.clock.to_sec()
    if hasattr(msg, 'transforms') and msg.transforms:
        return max(t.header.stamp.to_sec() for t in msg.transforms)
    return float('nan')


def _cloud_with(msg, value, n=1000):
    """The cloud plus n points at `value` (x, y, z) in the cloud's own layout (other fields zero)."""
    out = copy.deepcopy(msg)
    step = msg.point_step
    offs = {f.name: f.offset for f in msg.fields if f.datatype == 7}      # FLOAT32
    pt = bytearray(step)
    rng = np.random.default_rng(0)
    extra = bytearray()
    for i in range(n):
        for k, name in enumerate(('x', 'y', 'z')):
            if name in offs:
                v = value if not math.isfinite(value) else value * (1 if rng.random() < 0.5 else -1)
                struct.pack_into('<f' if not msg.is_bigendian else '>f', pt, offs[name], v)
        extra += pt
    out.data = bytes(msg.data) + bytes(extra)
    out.width = msg.width * msg.height + n
    out.height = 1
    out.row_step = out.width * step
    out.is_dense = False
    return out


def _bytes(msg):
    b = io.BytesIO()
    msg.serialize(b)
    return b.getvalue()


class Channel:
    def __init__(self, relay, topic, type_name):
        self.relay = relay
        self.topic = topic.strip('/')
        self.cls = roslib.message.get_message_class(type_name)
        if self.cls is None:
            raise SystemExit('relay_node: unknown message type %s' % type_name)
        self.mode = 'pass'
        self.opts = {}
        self.count = 0
        self.last_raw = None           # the last message passed unchanged (its bytes)
        self.frozen = None             # freeze: that message, decoded once
        self.last_good_stamp = float('nan')
        self.lock = threading.Lock()
        self.raw = raw_class(self.cls)
        self.pub = rospy.Publisher('/' + self.topic, self.raw, queue_size=20, latch=self.topic == 'tf_static')
        self.sub = rospy.Subscriber('/faults/raw/' + self.topic, rospy.AnyMsg, self.on_msg, queue_size=20)
        self.static_tfs = []           # static_to_dynamic: the transforms kept back from /tf_static
        self.tf_pub = None

    def publish_raw(self, raw):
        self.pub.publish(self.raw(raw._buff))

    def publish_msg(self, msg):
        self.pub.publish(self.raw(_bytes(msg)))

    def decode(self, raw):
        m = self.cls()
        m.deserialize(raw._buff)
        return m

    def on_msg(self, raw):
        with self.lock:
            mode, opts = self.mode, self.opts
            self.count += 1
        if self.topic == 'tf_static' and opts.get('dynamic_child'):
            self._static_split(raw, opts['dynamic_child'])
            return
        if mode == 'pass':
            self._good(raw)
            self.publish_raw(raw)
            return
        if mode == 'drop':
            return
        if mode == 'half':
            if self.count % 2 == 0:
                self._good(raw)
                self.publish_raw(raw)
            return
        if mode == 'freeze':
            if self.frozen is not None:
                self.publish_raw(self.frozen)
            return
        m = self.decode(raw)
        if mode == 'nan_points':
            m = _cloud_with(m, float('nan'))
        elif mode == 'huge_points':
            m = _cloud_with(m, 1e6)
        elif mode == 'offset':
            dx = float(opts.get('dx', 1.0))
            if hasattr(m, 'pose'):
                m.pose.pose.position.x += dx
            else:
                for t in m.transforms:
                    if t.child_frame_id == opts.get('child', 'base_link'):
                        t.transform.translation.x += dx
        elif mode == 'zero':
            m.K = [0.0] * 9
            m.P = [0.0] * 12
            m.R = [0.0] * 9
            m.D = [0.0] * len(m.D)
        elif mode == 'nan_position':
            for p in m.persons:
                p.position.x = p.position.y = p.position.z = float('nan')
        elif mode == 'clock_back':
            m.clock = m.clock - rospy.Duration(float(opts.get('back', 5.0)))
        elif mode == 'tf_drop_child':
            m.transforms = [t for t in m.transforms if t.child_frame_id != opts.get('child')]
        elif mode == 'random_fields':
            from fuzz import random_message
            m = random_message(self.cls, self.relay.rng)
        self.publish_msg(m)

    def _good(self, raw):
        # the bytes only: decoding every cloud would cost the relay its pace; decoded when a fault needs it
        with self.lock:
            self.last_raw = raw

    def last_good(self):
        """The last message passed unchanged, decoded, or None."""
        if self.last_raw is None:
            return None
        try:
            return self.decode(self.last_raw)
        except Exception:            # noqa: BLE001 - a relay never dies of its input
            return None

    def _static_split(self, raw, child):
        m = self.decode(raw)
        keep = [t for t in m.transforms if t.child_frame_id != child]
        dyn = [t for t in m.transforms if t.child_frame_id == child]
        if dyn:
            self.static_tfs = dyn
        m.transforms = keep
        self.publish_msg(m)

    def tick(self):
        """static_to_dynamic: republish the kept-back transforms on /tf, future-dated by 0.1 s like the old tf
        static_transform_publisher, so lookups at the latest sensor stamps succeed."""
        with self.lock:
            child = self.opts.get('dynamic_child')
            dropped = self.relay.channels.get('tf_static_dyn_drop', False)
        if not child or not self.static_tfs or dropped:
            return
        from tf2_msgs.msg import TFMessage
        if self.tf_pub is None:
            self.tf_pub = rospy.Publisher('/tf', TFMessage, queue_size=20)
        now = rospy.Time.now()
        tfs = []
        for t in self.static_tfs:
            t = copy.deepcopy(t)
            t.header.stamp = now + rospy.Duration(0.1)
            tfs.append(t)
        with self.lock:
            self.last_good_stamp = now.to_sec() + 0.1
        self.tf_pub.publish(TFMessage(transforms=tfs))

    def set_mode(self, mode, opts):
        m = self.last_good()
        if m is not None:
            st = _stamp_of(m)
            if math.isfinite(st):
                self.last_good_stamp = st
        with self.lock:
            self.frozen = self.last_raw if mode == 'freeze' else None
            if 'dynamic_child' in opts or self.topic != 'tf_static':
                keep = self.opts.get('dynamic_child')
                self.mode, self.opts = mode, dict(opts)
                if keep and 'dynamic_child' not in opts:
                    self.opts['dynamic_child'] = keep
            else:
                self.mode = mode
                self.opts.update(opts)
            return self.last_good_stamp


class Relay:
    def __init__(self, name, specs):
        self.name = name
        self.rng = np.random.default_rng(int(rospy.get_param('~seed', 0)))
        self.channels = {}
        self.ev = rospy.Publisher('/faults/events', String, queue_size=20)
        for spec in specs:
            topic, type_name = spec.rsplit(':', 1)
            ch = Channel(self, topic, type_name)
            self.channels[ch.topic] = ch
        # faults on from the start (e.g. camera_info missing): a file of control lines (JSON, one a line)
        init = rospy.get_param('~init_file', '')
        if init:
            with open(init) as f:
                for item in filter(None, (line.strip() for line in f)):
                    self.control(String(item))
        rospy.Subscriber('/faults/control', String, self.control, queue_size=20)
        if 'tf_static' in self.channels:
            # reset=True: a jump back of the clock (clock_back) must not end the republishing thread
            rospy.Timer(rospy.Duration(0.05), lambda _e: self.channels['tf_static'].tick(), reset=True)

    def control(self, msg):
        try:
            c = json.loads(msg.data)
        except ValueError:
            rospy.logwarn('relay %s: bad control %r', self.name, msg.data)
            return
        if c.get('relay') not in (None, self.name):
            return
        ch = self.channels.get(str(c.get('topic', '')).strip('/'))
        if ch is None:
            return
        mode = c.get('mode', 'pass')
        opts = {k: v for k, v in c.items() if k not in ('relay', 'topic', 'mode')}
        if ch.topic == 'tf_static' and mode in ('drop', 'pass') and ch.opts.get('dynamic_child'):
            self.channels['tf_static_dyn_drop'] = mode == 'drop'
            last = ch.last_good_stamp
        else:
            last = ch.set_mode(mode, opts)
        self.ev.publish(String(json.dumps(dict(relay=self.name, topic=ch.topic, mode=mode,
                                               last_good_stamp=last, at=rospy.get_time()))))
        rospy.loginfo('relay %s: %s -> %s', self.name, ch.topic, mode)


def main():
    argv = rospy.myargv(sys.argv)
    if len(argv) < 3:
        raise SystemExit(__doc__)
    rospy.init_node(argv[1])
    sys.path.insert(0, __import__('os').path.dirname(__file__))
    Relay(argv[1], argv[2:])
    rospy.spin()


if __name__ == '__main__':
    main()
