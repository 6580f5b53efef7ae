"""Thin ROS wrapper of `hf_following.controller.FollowingController` (following_node)."""
import math
import threading

import rospy
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped, Twist
from hf_msgs.msg import FollowingState, TargetState
from std_msgs.msg import String

from hf_common import convert
from hf_common import types as T
from hf_common.dynamic_params import DynamicParams
from hf_common.geometry import yaw_from_quaternion
from hf_common.params import Param, positive
from hf_common.ros_params import load_private_params
from hf_following.cfg import CameraSwitchConfig
from hf_following.controller import SCHEMA as CORE_SCHEMA, FollowingController, ServoCommand

NODE_SCHEMA = {
    'rate': Param(20.0, float, 'Hz of the decision loop (following/cmd_request, local_goal, state)', positive),
    'odom_frame': Param('odom', str, 'frame of the local goal'),
    'base_frame': Param('base_link', str, 'robot frame'),
    'tf_timeout': Param(0.2, float, 's to wait for the odom -> base_link transform', positive),
}


class FollowingNode:
    def __init__(self):
        schema = dict(CORE_SCHEMA)
        schema.update(NODE_SCHEMA)
        params = load_private_params(schema)
        self.p = {k: params[k] for k in NODE_SCHEMA}
        self.core = FollowingController({k: params[k] for k in CORE_SCHEMA})
        self.target = None
        self.servo = None
        self.lock = threading.Lock()        # the core is driven by the timer and the cmd_vel feedback
        # the camera-switch thresholds, live (cfg/CameraSwitch.cfg; validated by the core's schema)
        self.dyn = DynamicParams(CameraSwitchConfig, CORE_SCHEMA, self.core.cfg, self.on_reconfigure,
                                 where=rospy.get_name())
        self.tf_buffer = tf2_ros.Buffer(rospy.Duration(5.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.pub_camera = rospy.Publisher('following/active_camera', String, queue_size=1, latch=True)
        self.pub_cmd = rospy.Publisher('following/cmd_request', Twist, queue_size=1)
        self.pub_goal = rospy.Publisher('following/local_goal', PoseStamped, queue_size=1)
        self.pub_state = rospy.Publisher('following/state', FollowingState, queue_size=1)
        self.pub_diag = rospy.Publisher('diagnostics', DiagnosticArray, queue_size=1)
        self.pub_camera.publish(String(self.core.active_camera))
        self._published_camera = self.core.active_camera
        self._last_reason = None
        self._last_diag = rospy.Time(0)
        rospy.Subscriber('tracking/target', TargetState, self.on_target, queue_size=1)
        rospy.Subscriber('visual_servo/cmd_request', Twist, self.on_servo, queue_size=1)
        # the local planner's output: a servo request it keeps cutting becomes a local goal (servo_blocked_*)
        rospy.Subscriber('cmd_vel', Twist, self.on_cmd_vel, queue_size=1)
        # reset=True: a jump back of the clock (a looping bag, a restarted simulator) restarts the timer; without
        # it rospy ends the timer thread and the node stops deciding while it looks alive
        self.timer = rospy.Timer(rospy.Duration(1.0 / self.p['rate']), self.on_timer, reset=True)
        rospy.loginfo('following_node: action_mode=%s, initial camera %s', self.core.action_mode,
                      self.core.active_camera)

    def on_reconfigure(self, changed):
        with self.lock:
            self.core.cfg.update(changed)

    def on_target(self, msg):
        self.target = convert.target_from_msg(msg)
        # the node's clock decides staleness: use the receive time if the stamp is zero
        if self.target.stamp <= 0:
            self.target.stamp = rospy.get_time()

    def on_cmd_vel(self, msg):
        with self.lock:
            self.core.planner_feedback(rospy.get_time(), msg.linear.x)

    def on_servo(self, msg):
        self.servo = ServoCommand(msg.linear.x, msg.angular.z, rospy.get_time())

    def odom_pose(self, stamp=None):
        """base_link in odom, now (stamp None: the newest tf, waiting up to tf_timeout) or at `stamp`
        (no waiting; None when the buffer does not cover it)."""
        try:
            if stamp is None:
                tf = self.tf_buffer.lookup_transform(self.p['odom_frame'], self.p['base_frame'], rospy.Time(0),
                                                     rospy.Duration(self.p['tf_timeout']))
            else:
                tf = self.tf_buffer.lookup_transform(self.p['odom_frame'], self.p['base_frame'],
                                                     rospy.Time.from_sec(stamp))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException,
                tf2_ros.TransformException):
            return None
        t = tf.transform.translation
        return (t.x, t.y, yaw_from_quaternion(tf.transform.rotation))

    def on_timer(self, _evt):
        now = rospy.get_time()
        pose = self.odom_pose()
        with self.lock:
            target = self.target
        # the pose when the target's image was taken (its position is in base_link of that instant)
        target_pose = self.odom_pose(target.stamp) if pose is not None and target is not None \
            and target.stamp > 0 else None
        with self.lock:
            d = self.core.update(now, target, self.servo, pose, target_pose)
        reason = d.reason
        if pose is None and d.local_goal is not None:
            # never hand out a goal computed without tf: stop instead
            d.local_goal, d.cmd_request = None, (0.0, 0.0)
            reason = 'tf %s -> %s missing: stopped' % (self.p['odom_frame'], self.p['base_frame'])
        elif pose is None and d.mode in (T.F_GOAL, T.F_HOLD_GOAL):
            reason += ' (tf missing)'
        if d.active_camera != self._published_camera:
            self.pub_camera.publish(String(d.active_camera))
            self._published_camera = d.active_camera
            rospy.loginfo('following: active camera -> %s', d.active_camera)
        stamp = rospy.Time.from_sec(now) if now > 0 else rospy.Time.now()
        if d.cmd_request is not None:
            tw = Twist()
            tw.linear.x, tw.angular.z = float(d.cmd_request[0]), float(d.cmd_request[1])
            self.pub_cmd.publish(tw)
        if d.local_goal is not None:
            g = PoseStamped()
            g.header.stamp = stamp
            g.header.frame_id = self.p['odom_frame']
            g.pose.position.x, g.pose.position.y = d.local_goal[0], d.local_goal[1]
            g.pose.orientation.z = math.sin(d.local_goal[2] / 2.0)
            g.pose.orientation.w = math.cos(d.local_goal[2] / 2.0)
            self.pub_goal.publish(g)
        st = FollowingState()
        st.header.stamp = stamp
        st.mode = d.mode
        st.active_camera = d.active_camera
        st.action_mode = self.core.action_mode
        st.target_distance = d.target_distance
        st.reason = reason
        self.pub_state.publish(st)
        if reason != self._last_reason and d.mode in (T.F_IDLE, T.F_GAVE_UP):
            rospy.logwarn('following: %s (%s), base stopped', T.FOLLOW_MODE_NAMES[d.mode], reason)
        self._last_reason = reason
        if (rospy.Time.now() - self._last_diag).to_sec() >= 1.0:
            self._last_diag = rospy.Time.now()
            ds = DiagnosticStatus(name='hf_following', hardware_id='following_node', message=reason)
            ds.level = DiagnosticStatus.OK if d.mode in (T.F_SERVO, T.F_GOAL) else DiagnosticStatus.WARN
            ds.values = [KeyValue('mode', T.FOLLOW_MODE_NAMES[d.mode]), KeyValue('camera', d.active_camera),
                         KeyValue('action_mode', self.core.action_mode)]
            arr = DiagnosticArray()
            arr.header.stamp = stamp
            arr.status = [ds]
            self.pub_diag.publish(arr)


def main():
    rospy.init_node('following_node')
    try:
        FollowingNode()
    except rospy.ROSInitException:
        raise SystemExit(1)
    rospy.spin()
