#!/usr/bin/env python3
"""rostest: the robot turns to and fro in place (yaw 0.4 sin(2 pi t / 4): up to 0.63 rad/s; tf odom -> base_link
at 50 Hz) in front of a target standing at (3, 0) in odom; the TargetState says where the target was in
base_link 0.4 s ago (its image's stamp). The local goal must lie on the line to (3, 0): with the pose of now
it is up to 0.25 rad off (the goal's y up to 0.5 m)."""
import math
import threading
import time
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseStamped, TransformStamped
from hf_msgs.msg import FollowingState, TargetState

AMPLITUDE, PERIOD, LATENCY, TARGET = 0.4, 4.0, 0.4, (3.0, 0.0)


class Latency(unittest.TestCase):
    def setUp(self):
        self.goals, self.state = [], None
        rospy.Subscriber('following/local_goal', PoseStamped, self.goals.append)
        rospy.Subscriber('following/state', FollowingState, lambda m: setattr(self, 'state', m))
        self.pub = rospy.Publisher('tracking/target', TargetState, queue_size=1)
        self.br = tf2_ros.TransformBroadcaster()
        self.t0 = rospy.get_time()
        self.stop = False
        threading.Thread(target=self._tf_loop, daemon=True).start()

    def tearDown(self):
        self.stop = True

    def yaw(self, t):
        return AMPLITUDE * math.sin(2.0 * math.pi * (t - self.t0) / PERIOD)

    def _tf_loop(self):
        r = rospy.Rate(50)
        while not self.stop and not rospy.is_shutdown():
            now = rospy.Time.now()
            tf = TransformStamped()
            tf.header.stamp = now
            tf.header.frame_id, tf.child_frame_id = 'odom', 'base_link'
            a = self.yaw(now.to_sec())
            tf.transform.rotation.z, tf.transform.rotation.w = math.sin(a / 2), math.cos(a / 2)
            self.br.sendTransform(tf)
            r.sleep()

    def target(self):
        stamp = rospy.Time.now() - rospy.Duration(LATENCY)
        a = self.yaw(stamp.to_sec())
        m = TargetState()
        m.header.stamp, m.header.frame_id = stamp, 'base_link'
        m.state, m.camera, m.target_track_id = TargetState.TRACKING, 'rgbd', 2
        m.bbox.x, m.bbox.y, m.bbox.width, m.bbox.height = 300.0, 150.0, 50.0, 150.0
        m.image_width, m.image_height = 640, 480
        m.face_similarity = m.torso_similarity = float('nan')
        m.position_valid = True
        # the standing target in base_link at the image's time
        m.position.x = math.cos(a) * TARGET[0] + math.sin(a) * TARGET[1]
        m.position.y = -math.sin(a) * TARGET[0] + math.cos(a) * TARGET[1]
        return m

    def test_goal_uses_the_pose_of_the_image(self):
        time.sleep(1.0 + LATENCY)                  # tf history older than the first target stamp
        follow = rospy.get_param('/following_node/follow_distance')
        end = time.time() + 15.0
        goals = []
        while time.time() < end and len(goals) < 80 and not rospy.is_shutdown():   # 80 goals: one 4 s period
            n = len(self.goals)
            self.pub.publish(self.target())
            time.sleep(0.05)
            if self.state is not None and self.state.mode == FollowingState.GOAL and len(self.goals) > n:
                self.assertEqual(self.goals[-1].header.frame_id, 'odom')
                goals.append(self.goals[-1].pose.position)
        self.assertGreaterEqual(len(goals), 40, 'too few local goals (state: %s)' % (self.state.reason if self.state else None))
        worst = max(goals, key=lambda g: abs(g.y))
        print('latency test: %d goals, worst (%.3f, %.3f)' % (len(goals), worst.x, worst.y))
        self.assertLess(abs(worst.y), 0.15, 'goal (%.2f, %.2f): the target was put at the pose of now' % (worst.x, worst.y))
        for g in goals:
            self.assertAlmostEqual(g.x, TARGET[0] - follow, delta=0.15)


if __name__ == '__main__':
    rospy.init_node('following_node_latency_test')
    rostest.rosrun('hf_following', 'following_node_latency', Latency)
