#!/usr/bin/env python3
"""rostest: obstacle_map_node turns generated lidar clouds into obstacles/points and survives bad input."""
import math
import random
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from hf_common.ros_testing import raw_class, record, statuses_named
from sensor_msgs import point_cloud2
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header

ROBOT_XY = (1.0, 2.0)   # odom -> base_link
LIDAR_Z = 0.55          # base_link -> livox_frame


def static_tf(parent, child, x, y, z):
    t = TransformStamped()
    t.header.stamp = rospy.Time.now()
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = x, y, z
    t.transform.rotation.w = 1.0
    return t


def scan_points(with_wall=True):
    """Sensor-frame points: a wall 3 m ahead (x = 3), the floor, the robot's own bumper, NaN/inf junk."""
    pts = []
    if with_wall:
        for i in range(41):
            for k in range(15):
                pts.append((3.0, -1.0 + 0.05 * i, -0.45 + 0.1 * k))   # base z 0.10 .. 1.50
    for i in range(30):
        for j in range(30):
            pts.append((4.5 + 0.1 * i, -1.5 + 0.1 * j, -LIDAR_Z))    # floor (base z = 0)
    pts += [(0.2, 0.0, -0.3), (0.0, -0.25, 0.1)]                     # own body
    pts += [(float('nan'), 1.0, 0.0), (1.0, float('inf'), 0.0)]     # junk
    return pts


class TestObstacleMapNode(unittest.TestCase):
    def setUp(self):
        record(self, 'clouds', 'obstacles/points', PointCloud2)
        record(self, 'diags', 'diagnostics', DiagnosticArray, statuses_named('obstacle map'))
        self.pub = rospy.Publisher('lidar/points', PointCloud2, queue_size=5)
        self.raw = raw_class(PointCloud2)
        self.pub_raw = rospy.Publisher('lidar/points', self.raw, queue_size=5)   # frames that do not deserialize

    def publish(self, pts, frame='livox_frame', age=0.0):
        h = Header(frame_id=frame, stamp=rospy.Time.now() - rospy.Duration(age))
        self.pub.publish(point_cloud2.create_cloud_xyz32(h, pts))

    def wait_for(self, cond, timeout, period=0.1, pts=None, pts_fn=None, **kw):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while not rospy.is_shutdown() and rospy.Time.now() < end:
            if pts is not None or pts_fn is not None:
                self.publish(pts if pts_fn is None else pts_fn(), **kw)
            with self.lock:
                if cond():
                    return True
            rospy.sleep(period)
        return False

    def test_obstacles_bad_input_and_recovery(self):
        # The node subscribes at start: wait until our publisher is connected.
        self.assertTrue(self.wait_for(lambda: self.pub.get_num_connections() > 0, 20.0), 'node not subscribed')

        # 1) Good clouds: the wall shows up in odom at x = 1 + 3, |y - 2| <= 1, z = 0; nothing inside the robot.
        self.assertTrue(self.wait_for(lambda: len(self.clouds) >= 3, 15.0, pts=scan_points()),
                        'no obstacles/points published')
        with self.lock:
            msg = self.clouds[-1]
        self.assertEqual(msg.header.frame_id, 'odom')
        pts = list(point_cloud2.read_points(msg, field_names=('x', 'y', 'z'), skip_nans=False))
        self.assertGreater(len(pts), 10)
        for x, y, z in pts:
            self.assertTrue(math.isfinite(x) and math.isfinite(y))
            self.assertEqual(z, 0.0)
            self.assertGreater(math.hypot(x - ROBOT_XY[0], y - ROBOT_XY[1]), 0.5, 'obstacle inside the robot')
            self.assertAlmostEqual(x, ROBOT_XY[0] + 3.0, delta=0.15)   # only the wall (floor removed)
            self.assertLess(abs(y - ROBOT_XY[1]), 1.15)

        # 2) Bad input: unknown frame, too old, empty, all-NaN, random bytes. No output for them, diagnostics
        # say why.
        rospy.sleep(0.5)   # let the last good cloud's output arrive
        with self.lock:
            n_before = len(self.clouds)
            self.diags = []
        for _ in range(3):   # spaced out: the node's queue holds 1 cloud (drops stale ones, by design)
            for kw in ({'frame': 'no_such_frame'}, {'age': 5.0}):
                self.publish(scan_points(), **kw)
                rospy.sleep(0.15)
            for bad in ([], [(float('nan'),) * 3] * 10):
                self.publish(bad)
                rospy.sleep(0.15)
            self.pub_raw.publish(self.raw(bytes(random.Random(7).getrandbits(8) for _ in range(300))))
            rospy.sleep(0.15)
        self.assertTrue(self.wait_for(lambda: any(d.level != DiagnosticStatus.OK for d in self.diags), 5.0),
                        'diagnostics did not report the rejected clouds')
        rospy.sleep(1.2)   # the next report too: the counts are cumulative
        with self.lock:
            self.assertEqual(len(self.clouds), n_before, 'a rejected cloud produced obstacles')
            text = ' '.join(d.message + ' ' + ' '.join(kv.key for kv in d.values) for d in self.diags)
            counts = {kv.key: kv.value for kv in self.diags[-1].values}
        for reason in ('unknown frame', 'too old', 'empty cloud', 'no finite points', 'malformed message'):
            self.assertIn(reason, text)
        self.assertIn('300-byte message is not a sensor_msgs/PointCloud2', text)
        self.assertEqual(counts.get('rejected: malformed message'), '3', counts)

        # 3) Still alive: the wall goes away (free space ray-cast through it from the far wall) and clears.
        # Rays to a far wall (6 m) and to the floor between 3.3 and 6 m pass through every voxel of the old wall.
        # Random points each scan, like the Mid-360's non-repetitive pattern (a fixed grid leaves ray gaps).
        rng = random.Random(1)

        def far_scene():
            pts = [(6.0, rng.uniform(-3, 3), rng.uniform(-0.5, 2.0)) for _ in range(2000)]
            return pts + [(rng.uniform(3.3, 6.0), rng.uniform(-2, 2), -LIDAR_Z) for _ in range(2000)]

        def wall_cleared():
            if len(self.clouds) <= n_before:
                return False
            last = list(point_cloud2.read_points(self.clouds[-1], field_names=('x', 'y')))
            rem = [(round(x, 2), round(y, 2)) for x, y in last if abs(x - (ROBOT_XY[0] + 3.0)) < 0.2]
            if rem: rospy.logwarn_throttle(2, "remaining %d: %s" % (len(rem), rem[:20]))
            return not rem
        self.assertTrue(self.wait_for(wall_cleared, 20.0, pts_fn=far_scene),
                        'moved-away wall did not clear')

    def test_people_voxels_decay_furniture_stays(self):
        # Two low columns 1.4 m away, left and right (base z 0.15..0.45, the height of legs), and far floor
        # points whose rays never pass the columns (|y/x| <= 0.33): nothing can clear them by ray casting. A
        # person is detected at the right column only. Once the columns are gone from the clouds, the right
        # one (a person who walked off) decays after dynamic_decay_time, the left one (furniture) stays.
        from hf_msgs.msg import Person, PersonArray
        pub_p = rospy.Publisher('perception/rgbd/persons', PersonArray, queue_size=2)
        self.assertTrue(self.wait_for(lambda: self.pub.get_num_connections() > 0 and
                                      pub_p.get_num_connections() > 0, 20.0), 'node not subscribed')
        legs = {'left': (1.0, 1.0), 'right': (1.0, -1.0)}

        def column(x, y):
            return [(x + 0.05 * i, y + 0.05 * j, z - LIDAR_Z) for i in range(3) for j in range(3)
                    for z in (0.15, 0.25, 0.35, 0.45)]

        floor = [(4.5 + 0.1 * i, -1.5 + 0.1 * j, -LIDAR_Z) for i in range(30) for j in range(30)]

        def person_msg():
            m = PersonArray()
            m.header.stamp = rospy.Time.now()
            m.header.frame_id = 'base_link'
            m.camera = 'rgbd'
            p = Person()
            p.position.x, p.position.y, p.position.z = legs['right'][0] + 0.05, legs['right'][1] + 0.05, 0.9
            m.persons.append(p)
            return m

        def near(cloud, xy):
            pts = list(point_cloud2.read_points(cloud, field_names=('x', 'y')))
            return sum(1 for x, y in pts if math.hypot(x - ROBOT_XY[0] - xy[0] - 0.05,
                                                       y - ROBOT_XY[1] - xy[1] - 0.05) < 0.2)

        def with_person():
            pub_p.publish(person_msg())
            return column(*legs['left']) + column(*legs['right']) + floor
        with self.lock:
            self.clouds = []
        self.assertTrue(self.wait_for(lambda: len(self.clouds) >= 5 and near(self.clouds[-1], legs['left']) > 0
                                      and near(self.clouds[-1], legs['right']) > 0, 15.0, pts_fn=with_person),
                        'the two columns did not show up')
        # the columns leave the clouds while the person is still detected there for 0.3 s: a cloud with the
        # column that the node took after the moved person's message would untag its voxels (a hit where
        # nobody is = furniture), and the test would race the order of two topics
        for _ in range(3):
            pub_p.publish(person_msg())
            self.publish(floor)
            rospy.sleep(0.1)
        # the person walks off (still detected, elsewhere); the columns are in no cloud any more
        def person_gone():
            m = person_msg()
            m.persons[0].position.x, m.persons[0].position.y = 3.0, -2.5
            pub_p.publish(m)
            return floor
        t0 = rospy.Time.now()
        self.assertTrue(self.wait_for(lambda: near(self.clouds[-1], legs['right']) == 0, 10.0, pts_fn=person_gone),
                        'the voxels the person left did not decay')
        decay_s = (rospy.Time.now() - t0).to_sec()
        self.assertGreater(decay_s, 0.5, 'decayed before dynamic_decay_time (1 s)')
        for _ in range(20):   # 2 more seconds: the furniture stays
            self.publish(person_gone())
            rospy.sleep(0.1)
        with self.lock:
            self.assertGreater(near(self.clouds[-1], legs['left']), 0, 'furniture decayed')


if __name__ == '__main__':
    rospy.init_node('test_obstacle_map_node')
    _tf = tf2_ros.StaticTransformBroadcaster()
    _tf.sendTransform([static_tf('odom', 'base_link', ROBOT_XY[0], ROBOT_XY[1], 0.0),
                       static_tf('base_link', 'livox_frame', 0.0, 0.0, LIDAR_Z)])
    rostest.rosrun('hf_obstacle_map', 'test_obstacle_map_node', TestObstacleMapNode)
