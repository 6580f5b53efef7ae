#!/usr/bin/env python3
"""rostest: servo_node publishes visual_servo/cmd_request with the right signs, only for usable TRACKING boxes."""
import math
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist
from hf_common.ros_testing import optical_tf, record, statuses_named
from hf_msgs.msg import TargetState
from sensor_msgs.msg import CameraInfo

W, H, F = 640, 480, 262.0
F_RGBD = (W / 2.0) / math.tan(math.radians(35.0))


def camera_info(frame, f, model, D):
    m = CameraInfo()
    m.header.frame_id = frame
    m.width, m.height = W, H
    m.distortion_model = model
    m.D = D
    m.K = [f, 0, W / 2.0, 0, f, H / 2.0, 0, 0, 1]
    m.P = [f, 0, W / 2.0, 0, 0, f, H / 2.0, 0, 0, 0, 1, 0]
    return m


class TestServoNode(unittest.TestCase):
    def setUp(self):
        record(self, 'cmds', 'visual_servo/cmd_request', Twist)
        record(self, 'diag', 'diagnostics', DiagnosticArray, statuses_named('visual servo'))
        self.pub_t = rospy.Publisher('tracking/target', TargetState, queue_size=10)
        self.pub_f = rospy.Publisher('fisheye/camera_info', CameraInfo, queue_size=1, latch=True)
        self.pub_r = rospy.Publisher('rgbd/rgb/camera_info', CameraInfo, queue_size=1, latch=True)
        self.pub_f.publish(camera_info('fisheye_optical_frame', F, 'equidistant', [0.0, 0.0, 0.0, 0.0]))
        self.pub_r.publish(camera_info('rgbd_optical_frame', F_RGBD, 'plumb_bob', [0.0] * 5))

    def target(self, box, camera='fisheye', state=TargetState.TRACKING):
        m = TargetState()
        m.header.stamp = rospy.Time.now()
        m.header.frame_id = 'base_link'
        m.state = state
        m.camera = camera
        m.bbox.x, m.bbox.y, m.bbox.width, m.bbox.height = box
        m.image_width, m.image_height = W, H
        return m

    def commands_for(self, msg, n=3, timeout=5.0):
        """Publishes msg at 10 Hz until n new commands arrived (or timeout); returns the new commands."""
        with self.lock:
            start = len(self.cmds)
        end = rospy.Time.now() + rospy.Duration(timeout)
        while not rospy.is_shutdown() and rospy.Time.now() < end:
            msg.header.stamp = rospy.Time.now()
            self.pub_t.publish(msg)
            rospy.sleep(0.1)
            with self.lock:
                if len(self.cmds) - start >= n:
                    break
        with self.lock:
            return self.cmds[start:]

    def test_signs_and_rejections(self):
        end = rospy.Time.now() + rospy.Duration(20)
        while self.pub_t.get_num_connections() == 0 and rospy.Time.now() < end:
            rospy.sleep(0.1)
        self.assertGreater(self.pub_t.get_num_connections(), 0, 'servo_node not subscribed')

        # Far (small box) and to the right of the image centre: forward, turn right (omega < 0).
        cmds = self.commands_for(self.target((400.0, 180.0, 30.0, 100.0)))
        self.assertGreaterEqual(len(cmds), 3, 'no command for a TRACKING target')
        max_v, max_omega = rospy.get_param('/visual_servo/max_v'), rospy.get_param('/visual_servo/max_omega')
        for c in cmds:
            self.assertGreater(c.linear.x, 0.0)
            self.assertLess(c.angular.z, 0.0)
            self.assertLessEqual(c.linear.x, max_v + 1e-9)   # the limits of the yaml the node loaded
            self.assertLessEqual(abs(c.angular.z), max_omega + 1e-9)
        # Too close (box 95 % of the height) and left: reverse (bounded), turn left.
        cmds = self.commands_for(self.target((150.0, 12.0, 150.0, 0.95 * H)))
        self.assertGreaterEqual(len(cmds), 3)
        for c in cmds:
            self.assertLess(c.linear.x, 0.0)
            self.assertGreaterEqual(c.linear.x, -0.25 - 1e-9)
            self.assertGreater(c.angular.z, 0.0)
        # rgbd camera (pinhole camera_info), small centred box: forward, no turn.
        cmds = self.commands_for(self.target((305.0, 190.0, 30.0, 100.0), camera='rgbd'))
        self.assertGreaterEqual(len(cmds), 3)
        for c in cmds:
            self.assertGreater(c.linear.x, 0.0)
            self.assertAlmostEqual(c.angular.z, 0.0, places=6)

        # Not TRACKING, NaN box, empty box, unknown camera: no command at all.
        for bad in (self.target((400.0, 180.0, 30.0, 100.0), state=TargetState.SEARCHING),
                    self.target((float('nan'), 180.0, 30.0, 100.0)),
                    self.target((400.0, 180.0, 0.0, 0.0)),
                    self.target((400.0, 180.0, 30.0, 100.0), camera='thermal')):
            self.assertEqual(self.commands_for(bad, n=1, timeout=1.0), [], 'command for a rejected target')
        with self.lock:
            self.diag = []
        rospy.sleep(1.5)
        with self.lock:
            text = ' '.join(kv.key for d in self.diag for kv in d.values)
        self.assertIn('NaN', text)
        self.assertIn('empty box', text)
        self.assertIn('unknown camera', text)

    def test_live_limits_through_dynamic_reconfigure(self):
        """A live change (max_v) applies to the next commands; a change the declarations reject (gain_v = 0,
        allowed by the .cfg slider) leaves the values in effect."""
        client = dynamic_reconfigure.client.Client('visual_servo', timeout=20)
        before = client.get_configuration(timeout=5)
        try:
            client.update_configuration({'max_v': 0.3})
            cmds = self.commands_for(self.target((400.0, 180.0, 30.0, 100.0)))
            self.assertGreaterEqual(len(cmds), 3)
            self.assertTrue(all(0.0 < c.linear.x <= 0.3 + 1e-9 for c in cmds), [c.linear.x for c in cmds])
            answer = client.update_configuration({'gain_v': 0.0})
            self.assertAlmostEqual(answer['gain_v'], before['gain_v'])
        finally:
            client.update_configuration({'max_v': before['max_v'], 'gain_v': before['gain_v']})


if __name__ == '__main__':
    rospy.init_node('test_visual_servo_node')
    _tf = tf2_ros.StaticTransformBroadcaster()
    _tf.sendTransform([optical_tf('fisheye_optical_frame', 0.20, 0.90), optical_tf('rgbd_optical_frame', 0.18, 1.00)])
    rostest.rosrun('hf_visual_servo', 'test_visual_servo_node', TestServoNode)
