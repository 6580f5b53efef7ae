"""Drive and watch one simulated run through ROS (demo.sh and the closed-loop rostest).

RunMonitor registers the target with the tracking/register action when the simulator enters the
registration phase, records the ground truth (sim/ground_truth/*) and the stack's claims
(tracking/target, following/state) during the walking phase, and computes the same metrics as the
in-process evaluation (hf_evaluation.metrics). Every wait has a timeout with a clear message.
"""
import math
import sys
import time

import actionlib
import rospy
from geometry_msgs.msg import Twist
from hf_msgs.msg import (Collision, FollowingState, RegisterAction, RegisterGoal, SimPeople, TargetState)
from nav_msgs.msg import Odometry
from std_msgs.msg import String

from hf_common import types as T
from hf_common.geometry import yaw_from_quaternion
from hf_evaluation import metrics as M


class RunError(RuntimeError):
    pass


# a bin counts as covered with this many samples: hf_tracking's registration_min_per_bin default
MIN_PER_BIN = 3


def registration_bins(result, min_per_bin=MIN_PER_BIN):
    """Names of the viewpoint bins a Register result covered (hf_tracking.viewpoint.BIN_NAMES order)."""
    from hf_tracking.viewpoint import BIN_NAMES
    return [BIN_NAMES[i] for i, n in enumerate(result.samples_per_bin) if i < len(BIN_NAMES) and n >= min_per_bin]


class RunMonitor:
    def __init__(self, world=None, registration_time=20.0, progress=True):
        self.world = world
        self.registration_time = registration_time
        self.progress = progress
        self.phase = None
        self.people = None
        self.robot = None
        self.target = None
        self.follow = None
        self.cmd = (0.0, 0.0)
        self.new_collisions = 0
        self.collisions = []
        from hf_evaluation.runner import robot_config
        robot_yaml = robot_config()
        robot_cfg = dict(robot_yaml['robot'], sensors=robot_yaml.get('sensors', {}))
        self.footprint_radius = float(robot_cfg['footprint_radius'])
        self.rec = M.TrialRecorder(lidar_range_offset=M.lidar_range_offset(robot_cfg))
        self.trace = []
        self.reg_result = None
        self.reg_feedback = None
        self._last_t = -1.0
        rospy.Subscriber('sim/ground_truth/phase', String, self._on_phase, queue_size=5)
        rospy.Subscriber('sim/ground_truth/people', SimPeople, self._on_people, queue_size=1)
        rospy.Subscriber('sim/ground_truth/robot', Odometry, self._on_robot, queue_size=1)
        rospy.Subscriber('sim/ground_truth/collisions', Collision, self._on_collision, queue_size=20)
        rospy.Subscriber('tracking/target', TargetState, lambda m: setattr(self, 'target', m), queue_size=1)
        rospy.Subscriber('following/state', FollowingState, lambda m: setattr(self, 'follow', m), queue_size=1)
        rospy.Subscriber('cmd_vel', Twist, lambda m: setattr(self, 'cmd', (m.linear.x, m.angular.z)), queue_size=1)

    # ---------------------------------------------------------------- callbacks
    def _on_phase(self, m):
        if m.data != self.phase:
            self.say('phase: %s' % m.data)
        self.phase = m.data

    def _on_people(self, m):
        self.people = m

    def _on_collision(self, m):
        v = self.robot.twist.twist.linear.x if self.robot is not None else 0.0
        self.rec.add_collision(rospy.get_time(), m.other, m.kind, v)
        self.say('CONTACT with %s (%s), robot speed %.2f m/s' % (m.other, m.kind, v))

    def _on_robot(self, m):
        self.robot = m
        if self.phase == 'walking':
            self._record()

    def say(self, msg):
        if self.progress:
            print('[run %7.1f s] %s' % (rospy.get_time(), msg), flush=True)

    # ---------------------------------------------------------------- recording
    def _record(self):
        now = self.robot.header.stamp.to_sec() or rospy.get_time()
        if now - self._last_t < 0.049 or self.people is None:
            return
        self._last_t = now
        p = self.robot.pose.pose
        rp = (p.position.x, p.position.y, yaw_from_quaternion(p.orientation))
        tw = self.robot.twist.twist
        speed = math.hypot(tw.linear.x, tw.linear.y)
        tgt = [q for q in self.people.people if q.role == 'target']
        ints = [(q.pose.position.x, q.pose.position.y) for q in self.people.people if q.role == 'interferer']
        if not tgt:
            return
        txy = (tgt[0].pose.position.x, tgt[0].pose.position.y)
        tracking = self.target is not None and self.target.state == TargetState.TRACKING
        sxy = None
        if tracking and self.target.position_valid:
            c, s = math.cos(rp[2]), math.sin(rp[2])
            bx, by = self.target.position.x, self.target.position.y
            sxy = (rp[0] + c * bx - s * by, rp[1] + s * bx + c * by)
        od = math.nan
        if self.world is not None:
            from hf_sim.geometry import clearance
            od = float(clearance(self.world, [rp[:2]])[0]) - self.footprint_radius
        self.rec.add(now, rp[:2], rp[2], speed, txy, ints, tracking, sxy, od, 0)
        t = self.target
        f = self.follow
        self.trace.append(dict(t=now, robot=rp, target=txy, interferers=ints,
                               mode=T.FOLLOW_MODE_NAMES[f.mode] if f is not None and f.mode < 6 else 'idle',
                               camera=f.active_camera if f is not None else 'fisheye',
                               state=T.STATE_NAMES[t.state] if t is not None and t.state < 5 else 'none',
                               face=t.face_similarity if t is not None else math.nan,
                               torso=t.torso_similarity if t is not None else math.nan,
                               v=self.cmd[0], w=self.cmd[1]))
        if self.progress and len(self.trace) % 100 == 0:
            d = math.hypot(txy[0] - rp[0], txy[1] - rp[1])
            self.say('walking: tracking=%s following=%s camera=%s dist=%.2f m v=%.2f m/s' % (
                self.trace[-1]['state'], self.trace[-1]['mode'], self.trace[-1]['camera'], d, speed))

    # ---------------------------------------------------------------- driving
    def wait_for(self, cond, timeout_wall, what):
        end = time.time() + timeout_wall
        while not cond():
            if rospy.is_shutdown():
                raise RunError('ROS shut down while waiting for ' + what)
            if time.time() > end:
                raise RunError('timed out after %.0f s (wall) waiting for %s' % (timeout_wall, what))
            time.sleep(0.05)

    def register(self, timeout_wall=120.0):
        client = actionlib.SimpleActionClient('tracking/register', RegisterAction)
        self.say('waiting for the tracking/register action server')
        if not client.wait_for_server(rospy.Duration(30.0)):
            raise RunError('tracking/register action server not available after 30 s (is hf_tracking running?)')
        self.wait_for(lambda: self.phase is not None, 60.0, 'sim/ground_truth/phase (is hf_sim running?)')
        goal = RegisterGoal(duration=self.registration_time, face_bank_size=100, torso_bank_size=100,
                            camera='fisheye')
        self.say('registering the target (%.0f s 360-degree turn)' % self.registration_time)

        last = [-1.0]

        def fb(f):
            self.reg_feedback = f
            if self.progress and f.progress - last[0] >= 0.1:
                last[0] = f.progress
                print('[registration] %3.0f %%  bins %s  %s' % (100 * f.progress, list(f.samples_per_bin),
                                                               f.message[:60]), flush=True)
        client.send_goal(goal, feedback_cb=fb)
        end = time.time() + timeout_wall
        while not client.wait_for_result(rospy.Duration(0.5)):
            if rospy.is_shutdown() or time.time() > end:
                client.cancel_goal()
                raise RunError('registration did not finish within %.0f s (wall)' % timeout_wall)
        res = client.get_result()
        if res is None or not res.success:
            raise RunError('registration failed: %s' % (res.message if res else 'no result'))
        self.reg_result = res
        names = registration_bins(res)
        self.say('registered: %d face + %d torso samples, %d/8 viewpoint bins covered (%s) (%s)'
                 % (res.face_samples, res.torso_samples, len(names), ', '.join(names) or 'none', res.message))
        return res

    def registration_metrics(self):
        """registration_bins_covered (0-8), the bins' names and the face / torso sample counts (for metrics.json)."""
        res = self.reg_result
        if res is None:
            return {}
        names = registration_bins(res)
        return {'registration_bins_covered': len(names), 'registration_bins': names,
                'registration_samples_per_bin': [int(b) for b in res.samples_per_bin],
                'registration_face_samples': int(res.face_samples),
                'registration_torso_samples': int(res.torso_samples)}

    def run(self, timeout_wall=600.0):
        self.wait_for(lambda: self.phase in ('walking', 'done'), 120.0, 'the walking phase')
        self.say('following...')
        self.wait_for(lambda: self.phase == 'done', timeout_wall, 'the end of the course (phase done)')
        if not self.rec.rows:
            raise RunError('no ground truth recorded during the walking phase '
                           '(sim/ground_truth/robot or sim/ground_truth/people silent)')
        m = M.trial_metrics(self.rec)
        m['collision_log'] = self.rec.collision_log
        return m
