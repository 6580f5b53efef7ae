"""The fault suite's own logic (tests/faults): its measures, its fuzz messages and its relay's manglers.
No master: the ROS runs are tests/faults/run.sh (CI subset in launch_scripts/test.sh)."""
import io
import math
import os
import struct
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'faults'))
genpy = pytest.importorskip('genpy')
faults = pytest.importorskip('faults')


class _Mon:
    def __init__(self, cmd=(), gt=(), diag=(), status=(), target=(), follow=(), collisions=()):
        self.cmd, self.gt, self.diag = list(cmd), list(gt), list(diag)
        self.status, self.target, self.follow, self.collisions = list(status), list(target), list(follow), list(collisions)


def _cmds(vs, caller='/local_planner', dt=0.05):
    return [(k * dt, v, 0.0, caller, 0.0) for k, v in enumerate(vs)]


def test_braking_onset_is_the_first_command_of_the_final_stop():
    # an emergency stop: the first zero
    assert faults.braking_onset(_Mon(_cmds([1.0, 1.1, 1.2, 0, 0, 0])), 0, 10) == pytest.approx(0.15)
    # braking on a stale request: the first command of the ramp down
    assert faults.braking_onset(_Mon(_cmds([1.2, 1.2, 1.1, 0.9, 0.5, 0.1, 0, 0])), 0, 10) == pytest.approx(0.10)
    # standing all along
    assert faults.braking_onset(_Mon(_cmds([0, 0, 0])), 0, 10) == 0.0
    # never stopped, or stopped by another publisher only
    assert faults.braking_onset(_Mon(_cmds([0.5, 1.0, 1.0])), 0, 10) is None
    assert faults.braking_onset(_Mon(_cmds([1.0, 0.0], caller='/teleop')), 0, 10) is None
    # speeding up again after a dip: only the last run down counts
    assert faults.braking_onset(_Mon(_cmds([1.0, 0.5, 1.0, 1.2, 0.0])), 0, 10) == pytest.approx(0.20)


def test_kinematics_flags_speed_and_acceleration_beyond_the_limits():
    lim = dict(max_v=1.6, max_acc=1.2, max_dec=2.0)
    ok_rows = [(0.01 * k, 0, 0, min(1.0, 0.012 * k), 0, 0) for k in range(200)]      # 1.2 m/s^2
    v, acc, dec, ok = faults.kinematics(_Mon(gt=ok_rows), 0, 10, lim)
    assert ok and acc == pytest.approx(1.2, abs=0.05) and v == pytest.approx(1.0)
    hard = [(0.01 * k, 0, 0, max(0.0, 1.0 - 0.05 * k), 0, 0) for k in range(100)]      # 5 m/s^2 braking
    assert not faults.kinematics(_Mon(gt=hard), 0, 10, lim)[3]
    fast = [(0.01 * k, 0, 0, 1.7, 0, 0) for k in range(100)]
    assert not faults.kinematics(_Mon(gt=fast), 0, 10, lim)[3]
    # a contact stops the base dead: that instant is the collision, not a braking beyond the limit
    assert faults.kinematics(_Mon(gt=hard, collisions=[(0.1, 'wall', 'static')]), 0.0, 1.0, lim)[3]


def test_reasons_need_a_warning_unless_the_fault_is_absorbed():
    diag = [(5.0, 'obstacle map', 0, 'ok', {'last filter': 'input 1283, non-finite 1000'}),
            (6.0, 'hf_sim', 1, 'walking: cmd_vel from /teleop ignored', {})]
    mon = _Mon(diag=diag)
    assert faults.reasons_seen(mon, 0, 10, ['non-finite [1-9]']) is None           # OK level: not a warning
    assert 'non-finite 1000' in faults.reasons_seen(mon, 0, 10, ['non-finite [1-9]'], any_level=True)
    assert faults.reasons_seen(mon, 0, 5.5, ['cmd_vel from .* ignored']) is None     # outside the window
    assert 'teleop' in faults.reasons_seen(mon, 0, 10, ['cmd_vel from .* ignored'])
    mon = _Mon(status=[(3.0, True, 'emergency stop: obstacle data stale (0.550 s old)', 0)])
    assert faults.reasons_seen(mon, 0, 10, ['obstacle data stale']).startswith('PlannerStatus: emergency stop')


def test_every_case_is_well_formed_and_the_ci_subset_is_the_issues():
    names = [c.name for c in faults.CASES]
    assert len(names) == len(set(names)) >= 20
    assert {c.name for c in faults.CASES if c.ci} == {'lidar_silent', 'planner_killed', 'perception_killed',
                                                      'bank_corrupt'}
    lim = faults.limits()
    for c in faults.CASES:
        assert c.kind in ('stop', 'hold', 'keep', 'safe'), c.name
        if c.kind == 'stop':
            assert all(k in lim for k in c.limit.split('+')), c.name
        assert c.restart in (None, 'perception') or c.restart in faults.COMPONENTS, c.name
    assert lim['cmd_timeout'] == 0.5 and lim['obstacle_timeout'] > 0


def test_fuzz_messages_serialize_with_hostile_values():
    import numpy as np
    import roslib.message
    fuzz = pytest.importorskip('fuzz')
    rng = np.random.default_rng(0)
    odd = 0
    for _topic, type_name in fuzz.INPUTS:
        cls = roslib.message.get_message_class(type_name)
        if cls is None:
            pytest.skip('messages of %s not built' % type_name)
        for _ in range(10):
            b = io.BytesIO()
            fuzz.random_message(cls, rng).serialize(b)
            odd += b.getvalue().count(struct.pack('<f', float('nan'))) > 0
    assert odd > 0                     # some NaN made it into the wire format


def test_relay_appends_nan_and_far_points_in_the_clouds_layout():
    relay = pytest.importorskip('relay_node')
    from sensor_msgs.msg import PointCloud2, PointField
    fields = [PointField(n, 4 * i, PointField.FLOAT32, 1) for i, n in enumerate('xyz')]
    m = PointCloud2(height=1, width=2, fields=fields, point_step=12, row_step=24, is_dense=True,
                    data=struct.pack('<6f', 1, 2, 3, 4, 5, 6))
    out = relay._cloud_with(m, float('nan'), n=3)
    assert out.width == 5 and out.height == 1 and len(out.data) == 5 * 12 and not out.is_dense
    vals = struct.unpack('<15f', out.data)
    assert vals[:6] == (1, 2, 3, 4, 5, 6) and all(math.isnan(v) for v in vals[6:])
    far = struct.unpack('<15f', relay._cloud_with(m, 1e6, n=3).data)[6:]
    assert all(abs(v) == pytest.approx(1e6) for v in far)
