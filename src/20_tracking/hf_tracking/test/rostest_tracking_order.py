#!/usr/bin/env python3
"""rostest: the order in which tracking_node gives one stamp's camera frames to TargetTracker.update.

rospy runs each subscription's callbacks in its own thread, so perception/fisheye/persons and
perception/rgbd/persons of one simulator step arrive in either order. The node gives the inactive camera's
frame to the core first and the active camera's last (as hf_evaluation.runner does), so the
published tracking/target includes both: an active-camera frame waits (at most sync_wait) for the other
camera's frame of its stamp while the two cameras' stamps coincide."""
import threading
import time
import unittest

import rospy
import rostest
import tf2_ros
from hf_msgs.msg import PersonArray, TargetState
from std_msgs.msg import String

import synthetic as S
from hf_common import convert
from hf_common.ros_testing import optical_tf

CAMS = ('fisheye', 'rgbd')
SYNC_WAIT = 1.5        # tracking_node_order.test
GAP = 0.3              # s between the two frames of one stamp


class OrderTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('tracking_node_order_test')
        cls.tfb = tf2_ros.StaticTransformBroadcaster()
        cls.tfb.sendTransform([optical_tf(cam + '_optical_frame') for cam in CAMS])
        cls.lock = threading.Lock()
        cls.got = []                       # (what, stamp, wall time of arrival)
        for cam in CAMS:
            rospy.Subscriber('tracking/%s/tracks' % cam, PersonArray, cls._on, 'tracks/' + cam)
        rospy.Subscriber('tracking/target', TargetState, cls._on, 'target')
        cls.pubs = {c: rospy.Publisher('perception/%s/persons' % c, PersonArray, queue_size=5) for c in CAMS}
        cls.cam_pub = rospy.Publisher('following/active_camera', String, queue_size=1, latch=True)
        cls.cam_pub.publish(String('fisheye'))
        end = time.time() + 20.0
        while time.time() < end and not all(p.get_num_connections() for p in cls.pubs.values()):
            time.sleep(0.05)
        time.sleep(0.5)                    # active_camera delivered

    @classmethod
    def _on(cls, msg, what):
        with cls.lock:
            cls.got.append((what, round(msg.header.stamp.to_sec(), 3), time.time()))

    def send(self, cam, stamp):
        f = S.frame(stamp, [S.person(None, 320, 300, 0, emb=False)], camera=cam, emb=False)
        msg = convert.frame_to_msg(f)
        msg.header.stamp = rospy.Time.from_sec(stamp)
        self.pubs[cam].publish(msg)
        return time.time()

    def arrival(self, what, stamp, timeout):
        end = time.time() + timeout
        while True:
            with self.lock:
                hit = [t for w, s, t in self.got if w == what and abs(s - stamp) < 1e-6]
            if hit:
                return hit[0]
            if time.time() >= end:
                return None
            time.sleep(0.005)

    def pair(self, stamp, first, second, gap=0.0):
        self.send(first, stamp)
        if gap:
            time.sleep(gap)
        self.send(second, stamp)
        for c in CAMS:
            self.assertIsNotNone(self.arrival('tracks/' + c, stamp, 5.0), '%s tracks of %.2f' % (c, stamp))

    def test_order(self):
        # synchronised cameras (same stamps), both arrival orders
        for k in range(4):
            self.pair(10.0 + 0.1 * k, CAMS[k % 2], CAMS[(k + 1) % 2])

        # 1. the active camera's frame arrives first: held until the inactive one of its stamp was processed
        s = 11.0
        t_active = self.send('fisheye', s)
        time.sleep(GAP)
        self.assertIsNone(self.arrival('target', s, 0.0), 'tracking/target published before the rgbd frame '
                          'of the same stamp reached the tracker')
        self.assertIsNone(self.arrival('tracks/fisheye', s, 0.0))
        t_inactive = self.send('rgbd', s)
        t_rgbd = self.arrival('tracks/rgbd', s, 5.0)
        t_target = self.arrival('target', s, 5.0)
        t_fish = self.arrival('tracks/fisheye', s, 5.0)
        self.assertIsNotNone(t_rgbd)
        self.assertIsNotNone(t_target, 'no tracking/target for %.2f' % s)
        self.assertIsNotNone(t_fish)
        self.assertGreaterEqual(t_target, t_inactive)
        self.assertLess(t_target - t_active, SYNC_WAIT, 'held until sync_wait instead of the rgbd frame')

        # 2. the inactive camera's frame arrives first: processed at once, the active one right after
        s = 11.1
        self.send('rgbd', s)
        self.assertIsNotNone(self.arrival('tracks/rgbd', s, 1.0), 'the inactive camera must never wait')
        time.sleep(GAP)
        t0 = self.send('fisheye', s)
        t = self.arrival('target', s, 5.0)
        self.assertIsNotNone(t)
        self.assertLess(t - t0, 1.0)

        # 3. the inactive camera's frame never comes: the active one goes on after sync_wait
        s = 11.2
        t0 = self.send('fisheye', s)
        t = self.arrival('target', s, SYNC_WAIT + 5.0)
        self.assertIsNotNone(t, 'active frame lost when the other camera skipped a stamp')
        self.assertGreaterEqual(t - t0, SYNC_WAIT - 0.2)
        self.send('rgbd', s)                                   # late: still tracked
        self.assertIsNotNone(self.arrival('tracks/rgbd', s, 5.0))

        # 4. unsynchronised cameras (different stamps): no waiting at all
        self.send('rgbd', 12.0)
        self.assertIsNotNone(self.arrival('tracks/rgbd', 12.0, 5.0))
        self.send('fisheye', 12.03)
        self.assertIsNotNone(self.arrival('target', 12.03, 5.0))
        t0 = self.send('fisheye', 12.1)
        t = self.arrival('target', 12.1, 5.0)
        self.assertIsNotNone(t)
        self.assertLess(t - t0, 1.0, 'an unsynchronised camera held the active one')

        # 5. after a switch the new active camera (rgbd) waits for fisheye
        self.cam_pub.publish(String('rgbd'))
        time.sleep(0.5)
        self.pair(13.0, 'fisheye', 'rgbd')
        s = 13.1
        self.send('rgbd', s)
        time.sleep(GAP)
        self.assertIsNone(self.arrival('target', s, 0.0))
        t_inactive = self.send('fisheye', s)
        t = self.arrival('target', s, 5.0)
        self.assertIsNotNone(t)
        self.assertGreaterEqual(t, t_inactive)


if __name__ == '__main__':
    rostest.rosrun('hf_tracking', 'tracking_node_order', OrderTest)
