#!/usr/bin/env python3
"""rostest: following_node's topics (stop reasons, servo forwarding, camera switch, local goal in odom)."""
import math
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from geometry_msgs.msg import PoseStamped, Twist
from hf_msgs.msg import FollowingState, TargetState
from std_msgs.msg import String


class NodeIO(unittest.TestCase):
    def setUp(self):
        self.state = self.cmd = self.goal = self.camera = None
        rospy.Subscriber('following/state', FollowingState, lambda m: setattr(self, 'state', m))
        rospy.Subscriber('following/cmd_request', Twist, lambda m: setattr(self, 'cmd', m))
        rospy.Subscriber('following/local_goal', PoseStamped, lambda m: setattr(self, 'goal', m))
        rospy.Subscriber('following/active_camera', String, lambda m: setattr(self, 'camera', m.data))
        self.pub_t = rospy.Publisher('tracking/target', TargetState, queue_size=1)
        self.pub_s = rospy.Publisher('visual_servo/cmd_request', Twist, queue_size=1)

    def wait(self, cond, timeout=8.0, feed=None):
        end = time.time() + timeout
        while time.time() < end and not rospy.is_shutdown():
            if feed:
                feed()
            if cond():
                return True
            time.sleep(0.05)
        return False

    def target(self, camera='fisheye', h=300.0, pos=None, state=TargetState.TRACKING):
        m = TargetState()
        m.header.stamp = rospy.Time.now()
        m.header.frame_id = 'base_link'
        m.state = state
        m.camera = camera
        m.target_track_id = 4
        m.bbox.x, m.bbox.y, m.bbox.width, m.bbox.height = 300.0, 100.0, h / 3, h
        m.image_width, m.image_height = 640, 480
        m.face_similarity = m.torso_similarity = float('nan')
        if pos is not None:
            m.position_valid = True
            m.position.x, m.position.y = pos
        else:
            m.position.x = m.position.y = m.position.z = float('nan')
        return m

    def test_sequence(self):
        import tf2_ros
        from geometry_msgs.msg import TransformStamped
        self.br = tf2_ros.StaticTransformBroadcaster()
        tf = TransformStamped()
        tf.header.stamp = rospy.Time.now()
        tf.header.frame_id, tf.child_frame_id = 'odom', 'base_link'
        tf.transform.translation.x, tf.transform.translation.y = 1.0, 2.0
        tf.transform.rotation.w = 1.0
        self.br.sendTransform(tf)
        self.assertTrue(self.wait(lambda: self.camera == 'fisheye'), 'no latched following/active_camera')
        # 1. nothing published: stop and say why
        self.assertTrue(self.wait(lambda: self.state is not None and self.cmd is not None))
        self.assertEqual(self.state.mode, FollowingState.IDLE)
        self.assertIn('no tracking/target', self.state.reason)
        self.assertEqual((self.cmd.linear.x, self.cmd.angular.z), (0.0, 0.0))
        # 2. not registered
        self.assertTrue(self.wait(lambda: 'not registered' in self.state.reason,
                                  feed=lambda: self.pub_t.publish(self.target(state=TargetState.IDLE))))
        # 3. tracking on fisheye, servo forwarded
        def feed_servo():
            self.pub_t.publish(self.target(h=400.0))
            tw = Twist()
            tw.linear.x, tw.angular.z = 0.6, 0.1
            self.pub_s.publish(tw)
        self.assertTrue(self.wait(lambda: self.state.mode == FollowingState.SERVO and
                                  abs(self.cmd.linear.x - 0.6) < 1e-6, feed=feed_servo), self.state.reason)
        # 4. small centred box, 3 m away -> rgbd
        self.assertTrue(self.wait(lambda: self.camera == 'rgbd',
                                  feed=lambda: self.pub_t.publish(self.target(h=150.0, pos=(3.0, 0.0)))))
        # 5. rgbd with depth -> local goal in odom, follow_distance short of the target (robot at odom (1, 2))
        self.assertTrue(self.wait(lambda: self.state.mode == FollowingState.GOAL and self.goal is not None,
                                  feed=lambda: self.pub_t.publish(self.target('rgbd', 150.0, (3.0, 0.0)))),
                        self.state.reason)
        self.assertEqual(self.goal.header.frame_id, 'odom')
        follow = rospy.get_param('/following_node/follow_distance')     # the yaml's, whatever it is
        self.assertAlmostEqual(self.goal.pose.position.x, 1.0 + 3.0 - follow, places=3)
        self.assertAlmostEqual(self.goal.pose.position.y, 2.0, places=3)
        # 6. topics go silent -> stale -> stop
        self.cmd = None
        self.assertTrue(self.wait(lambda: self.state.mode == FollowingState.IDLE and 'stale' in self.state.reason
                                  and self.cmd is not None and self.cmd.linear.x == 0.0))

    def test_live_camera_switch_thresholds(self):
        """dynamic_reconfigure changes a threshold on the running node; a value the schema rejects
        (switch_to_rgbd_box_fraction must be > 0; the slider allows 0) leaves the one in effect."""
        client = dynamic_reconfigure.client.Client('following_node', timeout=20)
        before = client.get_configuration(timeout=5)
        self.assertAlmostEqual(before['min_dwell_time'], 0.5)   # the launch file's value, not the .cfg default
        try:
            self.assertAlmostEqual(client.update_configuration({'min_dwell_time': 0.7})['min_dwell_time'], 0.7)
            self.assertAlmostEqual(rospy.get_param('/following_node/min_dwell_time'), 0.7)
            answer = client.update_configuration({'switch_to_rgbd_box_fraction': 0.0})
            self.assertAlmostEqual(answer['switch_to_rgbd_box_fraction'], before['switch_to_rgbd_box_fraction'])
        finally:
            client.update_configuration({'min_dwell_time': before['min_dwell_time']})


if __name__ == '__main__':
    rospy.init_node('following_node_io_test')
    rostest.rosrun('hf_following', 'following_node_io', NodeIO)
