#!/usr/bin/env python3
"""rostest: drive tracking_node with generated PersonArray messages (register -> track -> lose -> re-id)."""
import os
import threading
import unittest

import actionlib
import dynamic_reconfigure.client
import numpy as np
import rospy
import rostest
import tf2_ros
from hf_msgs.msg import PersonArray, RegisterAction, RegisterGoal, TargetState
from hf_msgs.srv import ClearBank, LoadBank, SaveBank
from std_msgs.msg import Bool, String

import synthetic as S
from hf_common import convert
from hf_common import types as T
from hf_common.ros_testing import optical_tf

BANK = '/tmp/hf_tracking_rostest_bank.npz'


class Driver:
    """Publishes one generated frame at 15 Hz; `scene(k)` -> list of (identity, cx, h, yaw)."""

    def __init__(self):
        self.pub = rospy.Publisher('perception/fisheye/persons', PersonArray, queue_size=5)
        self.need = False
        rospy.Subscriber('tracking/need_embeddings', Bool, self._on_need)
        self.scene = lambda k: []
        self.rng = np.random.default_rng(3)
        self.k = 0
        self.lock = threading.Lock()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _on_need(self, msg):
        self.need = msg.data

    def set_scene(self, fn):
        with self.lock:
            self.scene, self.k = fn, 0

    def _run(self):
        rate = rospy.Rate(15.0)
        while not rospy.is_shutdown():
            with self.lock:
                items, self.k = self.scene(self.k), self.k + 1
                emb = self.need and self.k % 2 == 0           # embeddings at ~8 Hz, only when asked
            persons = [S.person(i, cx, h, yaw, emb=emb, rng=self.rng) for i, cx, h, yaw in items]
            f = S.frame(rospy.get_time(), persons, emb=emb)
            msg = convert.frame_to_msg(f)
            msg.header.stamp = rospy.Time.now()
            self.pub.publish(msg)
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                return


class TrackingNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('tracking_node_test')
        cls.tfb = tf2_ros.StaticTransformBroadcaster()
        cls.tfb.sendTransform(optical_tf())      # base_link -> fisheye_optical_frame of robot.yaml
        if os.path.exists(BANK):
            os.unlink(BANK)
        cls.targets = []
        rospy.Subscriber('tracking/target', TargetState, lambda m: cls.targets.append(m))
        rospy.Publisher('following/active_camera', String, queue_size=1, latch=True).publish(String('fisheye'))
        for s in ('tracking/load_bank', 'tracking/save_bank', 'tracking/clear_bank'):
            rospy.wait_for_service(s, timeout=20.0)
        cls.load = rospy.ServiceProxy('tracking/load_bank', LoadBank)
        cls.save = rospy.ServiceProxy('tracking/save_bank', SaveBank)
        cls.clear = rospy.ServiceProxy('tracking/clear_bank', ClearBank)
        cls.client = actionlib.SimpleActionClient('tracking/register', RegisterAction)
        assert cls.client.wait_for_server(rospy.Duration(20.0))
        rng = np.random.default_rng(11)
        cls.tgt, cls.intf = S.Identity(rng), S.Identity(rng, like=None)
        cls.drv = Driver()

    def wait_for(self, pred, timeout, what):
        end = rospy.get_time() + timeout
        while rospy.get_time() < end and not rospy.is_shutdown():
            if self.targets and pred(self.targets[-1]):
                return self.targets[-1]
            rospy.sleep(0.05)
        last = self.targets[-1] if self.targets else None
        self.fail('timeout waiting for %s; last target state: %s' % (
            what, None if last is None else (T.STATE_NAMES[last.state], last.message)))

    def test_flow(self):
        # a bad bank file is rejected with a clear message
        with open('/tmp/hf_tracking_rostest_junk.npz', 'wb') as f:
            f.write(b'not a bank')
        r = self.load('/tmp/hf_tracking_rostest_junk.npz')
        self.assertFalse(r.success)
        self.assertIn('bank', r.message)
        self.assertFalse(self.save('').success)                  # nothing registered yet
        self.wait_for(lambda m: m.state == TargetState.IDLE, 5.0, 'IDLE')

        # 1. registration: the person turns around in front of the robot
        n = 90
        self.drv.set_scene(lambda k: [(self.tgt, 320, 300, ((360.0 * k / n + 180) % 360) - 180)])
        feedback = []
        self.client.send_goal(RegisterGoal(duration=12.0, camera='fisheye'), feedback_cb=feedback.append)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(20.0)))
        res = self.client.get_result()
        self.assertTrue(res.success, res.message)
        self.assertEqual(res.bank_file, BANK)
        self.assertTrue(os.path.isfile(BANK))
        self.assertGreaterEqual(min(res.samples_per_bin), 1)
        self.assertTrue(feedback and len(feedback[-1].bin_names) == 8 and feedback[-1].track_id >= 0)

        # 2. tracking with an interferer on the right
        self.drv.set_scene(lambda k: [(self.tgt, 200, 300, 0), (self.intf, 480, 300, 0)])
        m = self.wait_for(lambda m: m.state == TargetState.TRACKING and m.bbox.x < 200, 8.0, 'TRACKING target')
        self.assertEqual(m.header.frame_id, 'base_link')
        self.assertEqual(m.camera, 'fisheye')
        self.assertEqual(m.last_seen_side, TargetState.SIDE_LEFT, str(m))

        # 3. the target leaves: the interferer must never be taken
        self.targets[:] = []
        self.drv.set_scene(lambda k: [(self.intf, 480, 300, 0)])
        self.wait_for(lambda m: m.state == TargetState.SEARCHING, 8.0, 'SEARCHING')
        self.assertFalse(any(t.state == TargetState.TRACKING and t.bbox.x > 300 for t in self.targets))
        self.assertTrue(self.drv.need)

        # 4. it comes back elsewhere, turned away: re-identified, not the interferer
        self.targets[:] = []
        self.drv.set_scene(lambda k: [(self.tgt, 80, 300, 160), (self.intf, 480, 300, 0)])
        m = self.wait_for(lambda m: m.state == TargetState.TRACKING, 10.0, 're-identified TRACKING')
        self.assertLess(m.bbox.x, 200)
        self.assertFalse(any(t.state == TargetState.TRACKING and t.bbox.x > 300 for t in self.targets))

        # 5. services: clear -> IDLE, load the saved bank -> re-identified again
        self.assertTrue(self.clear().success)
        self.wait_for(lambda m: m.state == TargetState.IDLE, 3.0, 'IDLE after clear')
        r = self.load('')
        self.assertTrue(r.success, r.message)
        self.assertGreater(r.torso_samples, 0)
        self.wait_for(lambda m: m.state == TargetState.TRACKING and m.bbox.x < 200, 10.0, 'TRACKING after load')

    def test_live_reid_thresholds(self):
        """The re-id thresholds change on the running node (~core, ~core/thresholds), the schema's checks hold."""
        core = dynamic_reconfigure.client.Client('tracking_node/core', timeout=20)
        th = dynamic_reconfigure.client.Client('tracking_node/core/thresholds', timeout=20)
        before, th_before = core.get_configuration(timeout=5), th.get_configuration(timeout=5)
        try:
            self.assertEqual(core.update_configuration({'reid_confirmations': 4})['reid_confirmations'], 4)
            self.assertEqual(rospy.get_param('/tracking_node/core/reid_confirmations'), 4)
            self.assertAlmostEqual(th.update_configuration({'sim_torso_v1': 0.75})['sim_torso_v1'], 0.75)
            self.assertAlmostEqual(rospy.get_param('/tracking_node/core/thresholds/sim_torso_v1'), 0.75)
        finally:
            core.update_configuration({'reid_confirmations': before['reid_confirmations']})
            th.update_configuration({'sim_torso_v1': th_before['sim_torso_v1']})


if __name__ == '__main__':
    rostest.rosrun('hf_tracking', 'tracking_node_io', TrackingNodeTest)
