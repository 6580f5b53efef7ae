#!/usr/bin/env python3
"""rostest: the closed loop (sim + stack) follows the target, never the interferer, never collides."""
import json
import os
import unittest

import rospy
import rostest

from hf_following.evaluation import report
from hf_following.run_monitor import RunMonitor


class ClosedLoop(unittest.TestCase):
    def test_follow_course(self):
        world = None
        name = rospy.get_param('~world', 'office_a')
        try:
            from hf_sim.world import load_world
            world = load_world(name)
        except ImportError:
            pass
        mon = RunMonitor(world, registration_time=10.0, progress=True)
        res = mon.register(timeout_wall=90.0)
        self.assertTrue(res.success, res.message)
        m = mon.run(timeout_wall=120.0)
        out = os.environ.get('HF_TEST_OUTPUT')
        if out:
            d = os.path.join(out, 'closed_loop')
            os.makedirs(d, exist_ok=True)
            report.write_metrics(os.path.join(d, 'metrics.json'), m)
            report.plot_paths(os.path.join(d, 'paths.png'), mon.trace, world)
        print(json.dumps({k: v for k, v in m.items() if k != 'trace'}, default=float))
        self.assertEqual(m['collisions'], 0, 'robot collided: %s' % m.get('collision_log'))
        self.assertFalse(m['wrong_person'], 'the robot followed the interferer for %.1f s' % m['longest_wrong_s'])
        self.assertFalse(m['lost'], 'target not followed for %.1f s' % m['longest_unfollowed_s'])
        self.assertGreater(m['followed_fraction'], 0.8)
        self.assertGreater(m['avg_speed'], 0.3)


if __name__ == '__main__':
    rospy.init_node('closed_loop_test')
    rostest.rosrun('hf_bringup', 'closed_loop', ClosedLoop)
