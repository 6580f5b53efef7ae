#!/usr/bin/env python3
"""rostest: the closed loop (sim + stack) follows the target, never the interferer, never collides."""
import json
import math
import os
import unittest

import rospy
import rostest

from hf_evaluation import report
from hf_evaluation.run_monitor import RunMonitor


class ClosedLoop(unittest.TestCase):
    def test_follow_course(self):
        world = None
        name = rospy.get_param('~world', 'office_a')
        try:
            from hf_sim.world import load_world
            world = load_world(name)
        except ImportError:
            pass
        mon = RunMonitor(world, registration_time=20.0, progress=True)
        res = mon.register(timeout_wall=120.0)
        self.assertTrue(res.success, res.message)
        m = mon.run(timeout_wall=120.0)
        out = os.environ.get('HF_TEST_OUTPUT')
        if out:
            d = os.path.join(out, 'closed_loop')
            os.makedirs(d, exist_ok=True)
            report.write_metrics(os.path.join(d, 'metrics.json'), m)
            report.plot_paths(os.path.join(d, 'paths.png'), mon.trace, world)
        print(json.dumps({k: v for k, v in m.items() if k != 'trace'}, default=float))
        path = sum(math.hypot(b['robot'][0] - a['robot'][0], b['robot'][1] - a['robot'][1])
                   for a, b in zip(mon.trace, mon.trace[1:]))
        print(json.dumps({'path_m': path, 'followed_fraction': m['followed_fraction'], 'avg_speed': m['avg_speed'],
                          'avg_follow_dist': m['avg_follow_dist']}, default=float))
        self.assertEqual(m['collisions'], 0, 'robot collided: %s' % m.get('collision_log'))
        self.assertFalse(m['wrong_person'], 'the robot followed the interferer for %.1f s' % m['longest_wrong_s'])
        # "follows the target" as a regression floor: it drives after the target (path length, speed, distance,
        # time with the target within 4 m and in view). "Never lost" is NOT asserted: the stack still loses the
        # target in some simulated trials. Measured for this seed through ROS (2 cores, loaded) after the
        # sensor-mode lidar stand-in fix (hf_sim: hits in the lidar's ray plane, so the obstacle map clears what
        # a walking person leaves): followed 0.74-1.00, avg speed 0.55-0.85 m/s, avg distance 2.3-2.6 m in 5
        # runs; before it (phantom obstacles along the target's path): followed 0.41, 0.13-0.27 m/s, the robot
        # drove ~1-2 m. In process (hf_evaluation.runner, same seed, target_adapt off): 0.50-0.74.
        # The floors sit well below the measured range (a ROS run is not deterministic) and well above the
        # phantom-obstacle failure.
        self.assertGreater(path, 5.0, 'the robot drove only %.1f m' % path)
        self.assertGreater(m['followed_fraction'], 0.55, 'followed only %.0f %% of the walk' % (100 * m['followed_fraction']))
        self.assertGreater(m['avg_speed'], 0.35, 'average speed only %.2f m/s while following' % m['avg_speed'])
        self.assertLess(m['avg_follow_dist'], 3.2)


if __name__ == '__main__':
    rospy.init_node('closed_loop_test')
    rostest.rosrun('hf_bringup', 'closed_loop', ClosedLoop)
