#!/usr/bin/env python3
"""rostest: local_planner_node in a closed loop with a kinematic robot simulated here.

The test node integrates cmd_vel (under the robot's acceleration limits), publishes odom, generated
obstacle clouds and the request (following/cmd_request or following/local_goal), and checks the
planner's output: it stops before a wall, passes a doorway toward a goal, stops on stale obstacle
data, rejects NaN requests and goals in unknown frames, and (without the map) stops before a wall that
only the raw lidar scan shows (lidar/points beside an empty obstacles/points: the node's lidar_obstacles)
and heads for a doorway that a detected person stands in (perception/rgbd/persons: nav_people_radius); frames
that do not deserialize are counted per topic in its diagnostics.

~with_map:=true runs it through hf_obstacle_map instead: the node then publishes lidar scans in
livox_frame plus the odom -> base_link -> livox_frame tfs, and the map node produces obstacles/points.
"""
import math
import threading
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, TransformStamped, Twist
from hf_common.ros_testing import raw_class, record, statuses_named
from hf_msgs.msg import Person, PersonArray, PlannerStatus
from nav_msgs.msg import Odometry
from sensor_msgs import point_cloud2
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header, UInt32

FOOTPRINT = 0.30
LIMITS = dict(max_acc=1.2, max_dec=2.0, max_alpha=3.0)
LIDAR_Z = 0.55


def seg_dist(seg, x, y):
    x0, y0, x1, y1 = seg
    dx, dy = x1 - x0, y1 - y0
    l2 = dx * dx + dy * dy
    u = 0.0 if l2 == 0 else max(0.0, min(1.0, ((x - x0) * dx + (y - y0) * dy) / l2))
    return math.hypot(x - (x0 + u * dx), y - (y0 + u * dy))


def wall(x, y0, y1):
    return (x, y0, x, y1)


def doorway(x, half_gap, y_extent=4.0):
    return [wall(x, -y_extent, -half_gap), wall(x, half_gap, y_extent)]


def toward(x, target, step):
    return min(x + step, target) if x < target else max(x - step, target)


class Loop(object):
    """Kinematic robot + scene + request publisher, driven by rospy timers."""

    def __init__(self, with_map):
        self.with_map = with_map
        self.lock = threading.Lock()
        self.walls = []
        self.request = None          # ('velocity', v, w) | ('goal', x, y, frame) | ('nan',)
        self.publish_clouds = True
        self.walls_in_map = True     # False: the walls only in a raw lidar/points scan, obstacles/points empty
        self.reset()
        self.cmd = (0.0, 0.0)
        self.cmds = []
        self.statuses = []
        self.interventions = 0
        self.pub_odom = rospy.Publisher('odom', Odometry, queue_size=5)
        self.pub_cloud = rospy.Publisher('lidar/points' if with_map else 'obstacles/points', PointCloud2, queue_size=2)
        self.pub_cmd = rospy.Publisher('following/cmd_request', Twist, queue_size=2)
        self.pub_goal = rospy.Publisher('following/local_goal', PoseStamped, queue_size=2)
        rospy.Subscriber('cmd_vel', Twist, self._on_cmd, queue_size=5)
        rospy.Subscriber('local_planner/status', PlannerStatus, self._on_status, queue_size=20)
        rospy.Subscriber('local_planner/interventions', UInt32, self._on_interventions, queue_size=5)
        self.pub_raw = None if with_map else rospy.Publisher('lidar/points', PointCloud2, queue_size=2)
        self.pub_persons = rospy.Publisher('perception/rgbd/persons', PersonArray, queue_size=2)
        self.tfb = tf2_ros.TransformBroadcaster()
        # tf odom -> base_link -> livox_frame (the map, and the planner's raw scan, need it)
        self.static = tf2_ros.StaticTransformBroadcaster()
        t = TransformStamped()
        t.header.stamp = rospy.Time.now()
        t.header.frame_id, t.child_frame_id = 'base_link', 'livox_frame'
        t.transform.translation.z = LIDAR_Z
        t.transform.rotation.w = 1.0
        self.static.sendTransform(t)
        self.last = rospy.Time.now()
        rospy.Timer(rospy.Duration(0.02), self._step)
        rospy.Timer(rospy.Duration(0.1), self._cloud)
        rospy.Timer(rospy.Duration(0.05), self._request)

    def reset(self, walls=(), request=None, oy=0.0):
        """Robot back to (0, oy) at rest; the scene (and a goal) shifted by oy: with the map, every test
        gets its own area because the OctoMap remembers the previous scene."""
        with self.lock:
            self.x = self.yaw = self.v = self.w = 0.0
            self.y = oy
            self.walls = [(x0, y0 + oy, x1, y1 + oy) for (x0, y0, x1, y1) in walls]
            self.people = []            # (x, y) odom: 0.25 m circles in the clouds
            self.people_detected = False  # and on perception/rgbd/persons (base_link)
            if request is not None and request[0] == 'goal':
                request = (request[0], request[1], request[2] + oy, request[3])
            self.request = request
            self.publish_clouds = True
            self.walls_in_map = True
            self.min_clear = float('inf')
            self.collided = False
            self.cmds = []
            self.statuses = []

    def clearance(self, x, y):
        d = [seg_dist(s, x, y) for s in self.walls] + [math.hypot(x - px, y - py) - 0.25 for px, py in self.people]
        return min(d) - FOOTPRINT if d else float('inf')

    def _on_cmd(self, m):
        with self.lock:
            self.cmd = (m.linear.x, m.angular.z)
            self.cmds.append((rospy.Time.now().to_sec(), m.linear.x, m.angular.z))

    def _on_status(self, m):
        with self.lock:
            self.statuses.append(m)

    def _on_interventions(self, m):
        self.interventions = m.data

    def _step(self, ev):
        now = rospy.Time.now()
        with self.lock:
            dt = min(0.1, max(0.0, (now - self.last).to_sec()))
            self.last = now
            cv, cw = self.cmd
            n = 5
            h = dt / n
            for _ in range(n):
                brake = abs(cv) < abs(self.v) or cv * self.v < 0
                v1 = toward(self.v, cv, (LIMITS['max_dec'] if brake else LIMITS['max_acc']) * h)
                w1 = toward(self.w, cw, LIMITS['max_alpha'] * h)
                vm, wm = 0.5 * (self.v + v1), 0.5 * (self.w + w1)
                self.x += vm * h * math.cos(self.yaw + 0.5 * wm * h)
                self.y += vm * h * math.sin(self.yaw + 0.5 * wm * h)
                self.yaw += wm * h
                self.v, self.w = v1, w1
                c = self.clearance(self.x, self.y)
                self.min_clear = min(self.min_clear, c)
                self.collided = self.collided or c < 0
            x, y, yaw, v, w = self.x, self.y, self.yaw, self.v, self.w
        o = Odometry()
        o.header.stamp = now
        o.header.frame_id = 'odom'
        o.child_frame_id = 'base_link'
        o.pose.pose.position.x, o.pose.pose.position.y = x, y
        o.pose.pose.orientation.z, o.pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        o.twist.twist.linear.x, o.twist.twist.angular.z = v, w
        self.pub_odom.publish(o)
        t = TransformStamped()
        t.header.stamp = now
        t.header.frame_id, t.child_frame_id = 'odom', 'base_link'
        t.transform.translation.x, t.transform.translation.y = x, y
        t.transform.rotation.z, t.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        self.tfb.sendTransform(t)

    def _cloud(self, ev):
        with self.lock:
            if not self.publish_clouds:
                return
            walls = list(self.walls)
            in_map = self.walls_in_map
            x, y, yaw = self.x, self.y, self.yaw
            people, detected = list(self.people), self.people_detected
        now = rospy.Time.now()
        if detected:
            arr = PersonArray(header=Header(frame_id='base_link', stamp=now), camera='rgbd')
            for px, py in people:
                dx, dy = px - x, py - y
                p = Person(track_id=len(arr.persons))
                p.position.x, p.position.y = math.cos(yaw) * dx + math.sin(yaw) * dy, -math.sin(yaw) * dx + math.cos(yaw) * dy
                arr.persons.append(p)
            self.pub_persons.publish(arr)
        for px, py in people:     # a person's surface as 16 segments of its circle
            a = [2 * math.pi * k / 16 for k in range(17)]
            walls += [(px + 0.25 * math.cos(a[k]), py + 0.25 * math.sin(a[k]),
                       px + 0.25 * math.cos(a[k + 1]), py + 0.25 * math.sin(a[k + 1])) for k in range(16)]
        if not self.with_map and not in_map:
            # the walls in the raw scan only (+ floor and ceiling hits and a point inside the footprint, which
            # the planner must ignore); the "map" reports free space
            raw = [(0.1, 0.0, 0.3 - LIDAR_Z), (1.0, 0.0, -LIDAR_Z), (1.0, 0.3, 2.2 - LIDAR_Z)]
            for (x0, y0, x1, y1) in walls:
                n = max(1, int(math.ceil(math.hypot(x1 - x0, y1 - y0) / 0.05)))
                for i in range(n + 1):
                    dx, dy = x0 + (x1 - x0) * i / n - x, y0 + (y1 - y0) * i / n - y
                    raw.append((math.cos(yaw) * dx + math.sin(yaw) * dy, -math.sin(yaw) * dx + math.cos(yaw) * dy, 0.0))
            self.pub_raw.publish(point_cloud2.create_cloud_xyz32(Header(frame_id='livox_frame', stamp=now), raw))
            walls = []
        pts = []
        for (x0, y0, x1, y1) in walls:
            n = max(1, int(math.ceil(math.hypot(x1 - x0, y1 - y0) / 0.05)))
            for i in range(n + 1):
                px, py = x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n
                if math.hypot(px - x, py - y) > 8.0:
                    continue
                if not self.with_map:
                    pts.append((px, py, 0.0))
                else:  # sensor frame: several heights of the wall + the floor below it
                    dx, dy = px - x, py - y
                    sx = math.cos(yaw) * dx + math.sin(yaw) * dy
                    sy = -math.sin(yaw) * dx + math.cos(yaw) * dy
                    for k in range(12):
                        pts.append((sx, sy, 0.15 + 0.1 * k - LIDAR_Z))
        if self.with_map:  # floor patch in front (rays through it clear free space)
            for i in range(20):
                for j in range(20):
                    pts.append((0.5 + 0.15 * i, -1.5 + 0.15 * j, -LIDAR_Z))
        h = Header(frame_id='livox_frame' if self.with_map else 'odom', stamp=now)
        self.pub_cloud.publish(point_cloud2.create_cloud_xyz32(h, pts))

    def _request(self, ev):
        with self.lock:
            r = self.request
        if r is None:
            return
        if r[0] == 'velocity':
            t = Twist()
            t.linear.x, t.angular.z = r[1], r[2]
            self.pub_cmd.publish(t)
        elif r[0] == 'nan':
            t = Twist()
            t.linear.x = float('nan')
            self.pub_cmd.publish(t)
        elif r[0] == 'goal':
            g = PoseStamped()
            g.header.stamp = rospy.Time.now()
            g.header.frame_id = r[3]
            g.pose.position.x, g.pose.position.y = r[1], r[2]
            g.pose.orientation.w = 1.0
            self.pub_goal.publish(g)


class TestPlannerNode(unittest.TestCase):
    loop = None

    @classmethod
    def setUpClass(cls):
        cls.with_map = rospy.get_param('~with_map', False)
        # the clearance floors are the margin the node runs with, not a copy of the yaml's value: with a
        # speed-scaled margin the one it keeps at a standstill (safety_margin_min), where it stops
        cls.margin = float(rospy.get_param('/local_planner/safety_margin'))
        margin_min = float(rospy.get_param('/local_planner/safety_margin_min', 0.0))
        if 0 < margin_min < cls.margin:
            cls.margin = margin_min
        cls.loop = Loop(cls.with_map)
        # wait for the planner to be up
        end = rospy.Time.now() + rospy.Duration(30.0)
        while rospy.Time.now() < end and cls.loop.pub_odom.get_num_connections() == 0:
            rospy.sleep(0.1)
        # and until it has fresh odometry and obstacle data (no e-stop for 1 s)
        end = rospy.Time.now() + rospy.Duration(30.0)
        while rospy.Time.now() < end:
            cls.loop.reset()
            rospy.sleep(1.0)
            with cls.loop.lock:
                st = list(cls.loop.statuses)
            if len(st) > 10 and not any(m.emergency_stop for m in st):
                break

    def run_for(self, seconds):
        end = rospy.Time.now() + rospy.Duration(seconds)
        while not rospy.is_shutdown() and rospy.Time.now() < end:
            rospy.sleep(0.05)

    def last_status(self):
        with self.loop.lock:
            return self.loop.statuses[-1] if self.loop.statuses else None

    def tolerance(self):
        # through the OctoMap (0.1 m voxels) obstacle points are voxel centres: allow their error
        return 0.08 if self.with_map else 0.02

    def test_a_stops_before_wall(self):
        self.loop.reset(walls=[wall(2.5, -3.0, 3.0)], request=('velocity', 0.8, 0.0), oy=0.0)
        self.run_for(6.0)
        L = self.loop
        self.assertFalse(L.collided, 'collision')
        self.assertGreater(L.x, 1.0, 'the robot did not move toward the wall (x=%.2f)' % L.x)
        self.assertGreaterEqual(L.min_clear, self.margin - self.tolerance(), 'clearance %.3f below the margin' % L.min_clear)
        self.assertLess(abs(L.v), 0.05, 'still moving at %.2f m/s' % L.v)
        st = self.last_status()
        self.assertIsNotNone(st)
        self.assertTrue(st.intervened, 'a request straight into the wall must be an intervention')
        self.assertGreater(st.sampled_trajectories, 500)
        self.assertGreater(L.interventions, 0)
        self.assertFalse(any(s.emergency_stop for s in L.statuses), 'the planner, not the e-stop, must stop')

    def test_b_passes_doorway(self):
        if self.with_map:  # straight through a 1.6 m doorway on a velocity request
            self.loop.reset(walls=doorway(2.5, 0.8), request=('velocity', 0.8, 0.0), oy=12.0)
        else:  # a goal behind an offset doorway
            self.loop.reset(walls=[wall(2.5, -4.0, 0.3), wall(2.5, 1.8, 4.0)],  # 1.5 m gap at y 0.3..1.8
                            request=('goal', 5.0, 0.5, 'odom'))
        self.run_for(9.0)
        L = self.loop
        self.assertFalse(L.collided, 'collision')
        self.assertGreater(L.x, 4.0, 'did not pass the doorway (x=%.2f, y=%.2f)' % (L.x, L.y))
        self.assertGreaterEqual(L.min_clear, self.margin - self.tolerance(), 'clearance %.3f' % L.min_clear)

    def test_c_stale_obstacles_stop(self):
        self.loop.reset(walls=[], request=('velocity', 0.5, 0.0), oy=-12.0)
        self.run_for(2.0)
        self.assertGreater(self.loop.v, 0.3)
        with self.loop.lock:
            self.loop.publish_clouds = False
        self.run_for(1.5)
        st = self.last_status()
        self.assertTrue(st.emergency_stop, 'no e-stop on stale obstacles: %s' % st.reason)
        self.assertIn('obstacle data stale', st.reason)
        self.assertEqual(self.loop.cmd, (0.0, 0.0))

    def test_d_nan_request_rejected(self):
        self.loop.reset(walls=[], request=('velocity', 0.6, 0.0), oy=-12.0)
        self.run_for(2.0)
        self.assertGreater(self.loop.v, 0.3)
        with self.loop.lock:
            self.loop.request = ('nan',)
        self.run_for(1.5)
        st = self.last_status()
        self.assertIn('rejected', st.reason)
        self.assertAlmostEqual(self.loop.cmd[0], 0.0, places=6)
        self.assertLess(abs(self.loop.v), 0.05)

    def test_e_goal_in_unknown_frame_rejected(self):
        oy = -24.0
        self.loop.reset(walls=[], request=('goal', 3.0, 0.0, 'nowhere'), oy=oy)
        self.run_for(2.5)
        self.assertLess(math.hypot(self.loop.x, self.loop.y - oy), 0.05, 'moved on a goal in an unknown frame')
        self.assertAlmostEqual(self.loop.cmd[0], 0.0, places=6)
        with self.loop.lock:
            self.loop.request = ('goal', 1.5, oy, 'odom')  # then a valid goal is followed
        self.run_for(5.0)
        self.assertLess(math.hypot(self.loop.x - 1.5, self.loop.y - oy), 0.25,
                        'did not reach the goal: %.2f, %.2f' % (self.loop.x, self.loop.y))

    def test_f_raw_scan_obstacle_stops(self):
        if self.with_map:
            self.skipTest('with the map the raw scan feeds both; covered by test_a')
        self.loop.reset(walls=[wall(2.5, -3.0, 3.0)], request=('velocity', 0.8, 0.0), oy=36.0)
        with self.loop.lock:
            self.loop.walls_in_map = False
        self.run_for(6.0)
        L = self.loop
        self.assertFalse(L.collided, 'collision with a wall seen only by the raw scan')
        self.assertGreater(L.x, 1.0, 'the robot did not move (x=%.2f): floor / ceiling / own-body points taken '
                           'as obstacles?' % L.x)
        self.assertGreaterEqual(L.min_clear, self.margin - self.tolerance(), 'clearance %.3f below the margin' % L.min_clear)
        self.assertLess(abs(L.v), 0.05, 'still moving at %.2f m/s' % L.v)


    def test_g_detected_person_does_not_close_the_doorway(self):
        if self.with_map:
            self.skipTest('the navigation function is the same with the map; covered without it')
        oy = 48.0
        # near door |y| < 0.75 with a person standing in it, far door at y 2.5..4.0
        # (the goal inside the 8 m navigation grid: a goal outside it is reached through the grid's border)
        walls = [wall(2.0, -8.0, -0.75), wall(2.0, 0.75, 2.5), wall(2.0, 4.0, 8.0)]
        for detected in (False, True):
            self.loop.reset(walls=walls, request=('goal', 3.8, 0.0, 'odom'), oy=oy)
            with self.loop.lock:
                self.loop.people = [(2.0, oy)]   # 1.8 m from the goal: not the followed target
                self.loop.people_detected = detected
            self.run_for(2.5)
            L = self.loop
            self.assertFalse(L.collided, 'collision')
            # the goal controller approaches at goal_max_v (1.5 m/s) and brakes to stop at the margin: one 20 ms
            # step of this loop's latency is 3 cm at that speed (test_a approaches at 0.8 m/s)
            self.assertGreaterEqual(L.min_clear, self.margin - 0.05, 'clearance %.3f (person detected: %s, '
                                    'robot at %.2f, %.2f)' % (L.min_clear, detected, L.x, L.y - oy))
            if detected:
                self.assertLess(abs(L.y - oy), 0.3, 'a detected person in the doorway: the robot should wait '
                                'in front of it, not go to the far door (y=%.2f)' % (L.y - oy))
                self.assertGreater(L.x, 0.7, 'did not approach the doorway (x=%.2f)' % L.x)
            else:
                self.assertGreater(L.y - oy, 0.4, 'the person as furniture: the path goes to the far door '
                                   '(y=%.2f)' % (L.y - oy))
            oy += 12.0

    def test_h_live_limits_through_dynamic_reconfigure(self):
        """A live max_v applies to the next commands; a max_v above the start-up value (the robot's limit) is
        capped, and one the declarations reject (0, which the .cfg slider allows) leaves the value in effect."""
        client = dynamic_reconfigure.client.Client('local_planner/live', timeout=20)
        before = client.get_configuration(timeout=5)
        try:
            self.assertAlmostEqual(client.update_configuration({'max_v': 0.4})['max_v'], 0.4)
            self.loop.reset(walls=[], request=('velocity', 0.8, 0.0), oy=24.0)
            self.run_for(3.0)
            with self.loop.lock:
                vs = [v for _, v, _ in self.loop.cmds]
            self.assertGreater(len(vs), 20)
            self.assertLessEqual(max(vs), 0.4 + 1e-6, 'a command above the live max_v')
            self.assertGreater(max(vs), 0.3, 'the robot did not drive up to the live max_v')
            self.assertLessEqual(client.update_configuration({'max_v': before['max_v'] + 1.0})['max_v'],
                                 before['max_v'] + 1e-9)
            answer = client.update_configuration({'max_v': 0.0})
            self.assertGreater(answer['max_v'], 0.0)
        finally:
            client.update_configuration({'max_v': before['max_v']})
            self.loop.reset()

    def test_i_malformed_frames_counted(self):
        """Frames of random bytes on odom and following/cmd_request do not deserialize: the node counts them per
        topic and names them in its diagnostics (WARN), and keeps driving on the good frames."""
        record(self, 'diags', 'diagnostics', DiagnosticArray, statuses_named('hf_local_planner'))
        pubs = {t: rospy.Publisher(t, raw_class(c), queue_size=5)
                for t, c in (('odom', Odometry), ('following/cmd_request', Twist))}
        end = rospy.Time.now() + rospy.Duration(10.0)
        while rospy.Time.now() < end and any(p.get_num_connections() == 0 for p in pubs.values()):
            rospy.sleep(0.1)
        self.loop.reset(walls=[], request=('velocity', 0.3, 0.0), oy=28.0)
        junk = bytes(range(7, 250, 3))          # 81 bytes: a frame_id length of 0x16130d0a, far past the end
        for _ in range(3):
            for p in pubs.values():
                p.publish(p.data_class(junk))
            rospy.sleep(0.1)

        def counted():
            with self.lock:
                vals = [{kv.key: kv.value for kv in d.values} for d in self.diags]
            return any(v.get('malformed frames (do not deserialize): /odom') == '3' and
                       v.get('malformed frames (do not deserialize): /following/cmd_request') == '3' for v in vals)
        end = rospy.Time.now() + rospy.Duration(5.0)
        while rospy.Time.now() < end and not counted():
            rospy.sleep(0.1)
        self.assertTrue(counted(), 'the malformed frames were not counted per topic')
        with self.lock:
            text = ' '.join(d.message for d in self.diags if d.level >= 1)
        # the message names the last rejection since the previous report
        self.assertRegex(text, r'81-byte message is not a (nav_msgs/Odometry|geometry_msgs/Twist)')
        with self.loop.lock:
            v = self.loop.v
        self.assertGreater(v, 0.2, 'the robot stopped on the malformed frames')
        self.loop.reset()


if __name__ == '__main__':
    rospy.init_node('test_planner_node')
    rostest.rosrun('hf_local_planner', 'test_planner_node', TestPlannerNode)
