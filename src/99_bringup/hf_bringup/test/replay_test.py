#!/usr/bin/env python3
"""rostest (replay.test): replay.launch stack:=false plays a bag on one clock and shows its annotated images."""
import os
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np
import rosbag
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped
from hf_msgs.msg import FollowingState, TargetState
from rosgraph_msgs.msg import Clock, Log
from sensor_msgs.msg import Image
from tf2_msgs.msg import TFMessage

from hf_common.types import Person, PersonFrame
from hf_perception.draw import annotate

T0, DURATION = 1000.0, 4.0
ALARMS = ('jump back in time', 'TF_REPEATED_DATA', 'Clearing TF buffer')


def _tf(t, x):
    m = TransformStamped()
    m.header.stamp = rospy.Time.from_sec(t)
    m.header.frame_id, m.child_frame_id = 'odom', 'base_link'
    m.transform.translation.x = x
    m.transform.rotation.w = 1.0
    return TFMessage([m])


def _image(t, k):
    """An annotated camera image as the perception node draws it (two people, track IDs, the target)."""
    frame = PersonFrame(t, 'fisheye', 'fisheye_optical_frame', 640, 480,
                        [Person((100 + 5 * k, 120, 80, 220), 0.9), (Person((380, 110, 90, 240), 0.8))])
    img = annotate(np.full((480, 640, 3), 60, np.uint8), frame,
                   [((100 + 5 * k, 120, 80, 220), 3), ((380, 110, 90, 240), 7)], (3, 'TARGET t0.80'), 0.5)
    m = Image(height=img.shape[0], width=img.shape[1], encoding='bgr8', step=img.shape[1] * 3, data=img.tobytes())
    m.header.stamp, m.header.frame_id = rospy.Time.from_sec(t), 'fisheye_optical_frame'
    return m


def write_bag(path):
    """DURATION s: /clock at 100 Hz recorded 5 ms after its time (as rosbag record receives it), /tf at 50 Hz,
    tracking/target and following/state at 10 Hz, the annotated fisheye image at 2 Hz."""
    with rosbag.Bag(path, 'w') as bag:
        for i in range(int(DURATION * 100)):
            t = T0 + i * 0.01
            bag.write('/clock', Clock(rospy.Time.from_sec(t)), rospy.Time.from_sec(t + 0.005))
            if i % 2 == 0:
                bag.write('/tf', _tf(t, 0.01 * i), rospy.Time.from_sec(t + 0.001))
            if i % 10 == 0:
                st = TargetState(state=TargetState.TRACKING, camera='fisheye', target_track_id=3)
                st.header.stamp = rospy.Time.from_sec(t)
                bag.write('/tracking/target', st, rospy.Time.from_sec(t + 0.002))
                fs = FollowingState()
                fs.header.stamp = rospy.Time.from_sec(t)
                bag.write('/following/state', fs, rospy.Time.from_sec(t + 0.002))
            if i % 50 == 0:
                bag.write('/perception/fisheye/debug_image', _image(t, i // 50), rospy.Time.from_sec(t + 0.004))


class Replay(unittest.TestCase):
    def test_one_clock_and_images(self):
        bag = os.path.join(tempfile.mkdtemp(prefix='hf_replay_'), 'run.bag')
        write_bag(bag)
        clocks, images, alarms, lock = [], [], [], threading.Lock()

        def on_clock(m):
            with lock:
                clocks.append(m.clock.to_sec())

        def on_log(m):
            if any(a in m.msg for a in ALARMS):
                alarms.append('%s: %s' % (m.name, m.msg))

        rospy.Subscriber('/clock', Clock, on_clock, queue_size=1000)
        rospy.Subscriber('/rosout', Log, on_log, queue_size=100)
        rospy.Subscriber('/perception/fisheye/debug_image', Image, lambda m: images.append((m.width, m.height)),
                         queue_size=10)
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)   # clears its buffer (and logs it) on every jump back, as rviz does
        proc = subprocess.Popen(['roslaunch', 'hf_bringup', 'replay.launch', 'bag:=' + bag, 'stack:=false',
                                 'rviz:=false'], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        try:
            out, _ = proc.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGINT)
            out, _ = proc.communicate(timeout=20)
            self.fail('replay.launch did not finish within 60 s:\n' + out.decode(errors='replace')[-2000:])
        time.sleep(0.5)
        log = out.decode(errors='replace')
        self.assertEqual(proc.returncode, 0, log[-2000:])
        with lock:
            c = np.array(clocks)
        self.assertGreater(len(c), 100, 'only %d /clock messages' % len(c))
        back = np.diff(c) < 0
        self.assertFalse(back.any(), '/clock went back %d times (largest %.4f s): two clocks'
                         % (back.sum(), -np.diff(c).min()))
        self.assertGreater(c[-1] - c[0], 0.8 * DURATION)
        self.assertEqual(alarms, [], 'time jumps logged on /rosout')
        self.assertFalse([a for a in ALARMS if a in log], log[-2000:])
        # the bag holds 8 images (2 Hz for 4 s); the first may go out before the subscription connects
        self.assertGreaterEqual(len(images), 6, 'only %d annotated images arrived' % len(images))
        self.assertEqual(images[0], (320, 240))


if __name__ == '__main__':
    rospy.init_node('replay_test')
    rostest.rosrun('hf_bringup', 'replay', Replay)
