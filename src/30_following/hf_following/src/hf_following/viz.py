"""following_viz: rviz markers for the following behaviour (text with state / camera / track id /
similarities above the robot, the target position, the robot's path). Needs only the stack's topics;
used by the rviz config of hf_bringup (sim, replay, real robot)."""
import math

import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped
from hf_msgs.msg import FollowingState, TargetState
from nav_msgs.msg import Path
from visualization_msgs.msg import Marker, MarkerArray

from hf_common import types as T

STATE_COLORS = {T.TRACKING: (0.1, 0.8, 0.1), T.REIDENTIFYING: (1.0, 0.7, 0.0), T.SEARCHING: (0.9, 0.1, 0.1),
                T.REGISTERING: (0.2, 0.4, 1.0), T.IDLE: (0.6, 0.6, 0.6)}


def describe(target, follow):
    parts = []
    if target is not None:
        parts.append('%s id %d%s' % (T.STATE_NAMES[target.state] if target.state < 5 else '?', target.target_track_id,
                                     ' (provisional: appearance check pending)' if getattr(target, 'provisional', False)
                                     else ''))
        parts.append('face %s torso %s' % tuple('%.2f' % s if math.isfinite(s) else '-' for s in
                                                 (target.face_similarity, target.torso_similarity)))
    if follow is not None:
        parts.append('%s [%s, %s]' % (T.FOLLOW_MODE_NAMES[follow.mode] if follow.mode < 6 else '?',
                                      follow.active_camera, follow.action_mode))
        if follow.reason:
            parts.append(follow.reason)
    return '\n'.join(parts) or 'no tracking/target, no following/state'


class Viz:
    def __init__(self):
        self.odom_frame = rospy.get_param('~odom_frame', 'odom')
        self.base_frame = rospy.get_param('~base_frame', 'base_link')
        self.target = None
        self.follow = None
        self.path = Path()
        self.path.header.frame_id = self.odom_frame
        self.buf = tf2_ros.Buffer()
        self.tfl = tf2_ros.TransformListener(self.buf)
        self.pub = rospy.Publisher('following/markers', MarkerArray, queue_size=1)
        self.pub_path = rospy.Publisher('following/robot_path', Path, queue_size=1, latch=True)
        rospy.Subscriber('tracking/target', TargetState, lambda m: setattr(self, 'target', m), queue_size=1)
        rospy.Subscriber('following/state', FollowingState, lambda m: setattr(self, 'follow', m), queue_size=1)
        rospy.Timer(rospy.Duration(0.2), self.tick, reset=True)        # survives a jump back of the clock

    def tick(self, _):
        arr = MarkerArray()
        text = Marker(type=Marker.TEXT_VIEW_FACING, action=Marker.ADD, ns='following', id=0)
        text.header.frame_id = self.base_frame
        text.header.stamp = rospy.Time(0)
        text.pose.position.z = 1.6
        text.pose.orientation.w = 1.0
        text.scale.z = 0.18
        c = STATE_COLORS.get(self.target.state if self.target else T.IDLE, (1, 1, 1))
        text.color.r, text.color.g, text.color.b, text.color.a = c[0], c[1], c[2], 1.0
        text.text = describe(self.target, self.follow)
        arr.markers.append(text)
        if self.target is not None and self.target.position_valid:
            m = Marker(type=Marker.CYLINDER, action=Marker.ADD, ns='following', id=1)
            m.header.frame_id = self.base_frame
            m.pose.position.x, m.pose.position.y = self.target.position.x, self.target.position.y
            m.pose.position.z = 0.9
            m.pose.orientation.w = 1.0
            m.scale.x = m.scale.y = 0.4
            m.scale.z = 1.8
            m.color.r, m.color.g, m.color.b, m.color.a = c[0], c[1], c[2], 0.5
            arr.markers.append(m)
        else:
            arr.markers.append(Marker(action=Marker.DELETE, ns='following', id=1))
        self.pub.publish(arr)
        try:
            tf = self.buf.lookup_transform(self.odom_frame, self.base_frame, rospy.Time(0))
        except tf2_ros.TransformException:
            return
        p = PoseStamped()
        p.header = tf.header
        p.pose.position.x, p.pose.position.y = tf.transform.translation.x, tf.transform.translation.y
        p.pose.orientation = tf.transform.rotation
        last = self.path.poses[-1].pose.position if self.path.poses else None
        if last is None or math.hypot(last.x - p.pose.position.x, last.y - p.pose.position.y) > 0.05:
            self.path.poses.append(p)
            self.path.poses = self.path.poses[-3000:]
            self.path.header.stamp = tf.header.stamp
            self.pub_path.publish(self.path)


def main():
    rospy.init_node('following_viz')
    Viz()
    rospy.spin()
