"""Differential-drive kinematics and command validation (no ROS)."""
import math

import numpy as np
import pytest

from hf_sim.robot import CommandRejected, DiffDrive, Limits, load_robot_config, validate_command


def run(dd, v, w, seconds, dt=0.01):
    for _ in range(int(round(seconds / dt))):
        vv, ww, p = dd.propose(v, w, dt)
        dd.apply(vv, ww, p, dt)


def test_limits_from_robot_yaml():
    lim = Limits.from_config(load_robot_config())
    assert lim.max_v == 1.6 and lim.min_v == -0.3 and lim.max_omega == 2.0


def test_acceleration_and_velocity_limits():
    lim = Limits()
    dd = DiffDrive(lim)
    run(dd, 5.0, 0.0, 0.5)
    assert abs(dd.v - 0.6) < 1e-6            # 1.2 m/s^2 for 0.5 s
    run(dd, 5.0, 0.0, 3.0)
    assert dd.v == pytest.approx(1.6)        # clipped to max_v
    run(dd, 0.0, 0.0, 0.5)
    assert dd.v == pytest.approx(0.6)        # braking at 2.0 m/s^2
    run(dd, -5.0, 0.0, 3.0)
    assert dd.v == pytest.approx(-0.3)
    run(dd, 0.0, 9.0, 0.5)
    assert dd.omega == pytest.approx(1.5)    # 3 rad/s^2
    run(dd, 0.0, 9.0, 2.0)
    assert dd.omega == pytest.approx(2.0)


def test_straight_line_and_circle():
    dd = DiffDrive(Limits(max_acc=1e6, max_dec=1e6, max_alpha=1e6), pose=(1.0, 2.0, math.pi / 2))
    run(dd, 1.0, 0.0, 2.0)
    assert dd.x == pytest.approx(1.0, abs=1e-9) and dd.y == pytest.approx(4.0)
    dd = DiffDrive(Limits(max_acc=1e6, max_dec=1e6, max_alpha=1e6))
    run(dd, 1.0, 1.0, 2 * math.pi)           # full circle of radius 1
    assert math.hypot(dd.x, dd.y) < 6e-3      # 628 ticks of 0.01 s ~ 2 pi s
    assert dd.odom_pose == pytest.approx(dd.pose)     # no slip: odom exact


def test_slip_makes_odom_drift_reproducibly():
    a = DiffDrive(Limits(), slip=0.05, rng=np.random.default_rng(1))
    b = DiffDrive(Limits(), slip=0.05, rng=np.random.default_rng(1))
    run(a, 1.0, 0.3, 10)
    run(b, 1.0, 0.3, 10)
    assert a.pose == b.pose
    assert math.hypot(a.x - a.ox, a.y - a.oy) > 0.01


@pytest.mark.parametrize('v,w', [(math.nan, 0), (0, math.inf), (100.0, 0), (0, -50.0), (None, 0), ('1', 0)])
def test_bad_commands_rejected(v, w):
    with pytest.raises(CommandRejected):
        validate_command(v, w)


def test_plausible_commands_pass():
    assert validate_command(3.0, -4.0) == (3.0, -4.0)   # above the limits but plausible: clipped later


def test_command_gate_brakes_after_the_cmd_vel_timeout():
    """The base's watchdog (0.5 s like real bases): a dead planner's last command does not drive on."""
    from hf_sim.robot import CommandGate
    g = CommandGate(timeout=0.5)
    assert g.command(0.0) == (0.0, 0.0)            # nothing heard yet: stand
    assert not g.timed_out(0.0)
    assert g.offer(0.8, 0.2, 10.0, '/local_planner')
    assert g.command(10.0) == (0.8, 0.2)
    assert g.command(10.5) == (0.8, 0.2)           # exactly at the limit: still held
    assert g.command(10.51) == (0.0, 0.0)
    assert g.timed_out(10.51)
    g.offer(0.3, 0.0, 11.0)
    assert g.command(11.2) == (0.3, 0.0) and not g.timed_out(11.2)
    with pytest.raises(ValueError):
        CommandGate(timeout=0.0)


def test_command_gate_takes_only_its_source():
    from hf_sim.robot import CommandGate
    g = CommandGate(timeout=0.5, source='/local_planner')
    assert g.offer(0.5, 0.0, 1.0, '/local_planner')
    assert not g.offer(1.6, 2.0, 1.1, '/teleop')
    assert not g.offer(1.6, 2.0, 1.2, '/teleop')
    assert g.command(1.2) == (0.5, 0.0)
    assert g.foreign == {'/teleop': 2}
    assert g.command(1.6) == (0.0, 0.0)            # the foreign commands do not feed the watchdog either


def test_sim_node_declares_the_cmd_vel_timeout_and_source():
    """hf_bringup's hf_sim.yaml sets 0.5 s, the schema's default (docs param table: cmd_timeout, cmd_source)."""
    import os
    import yaml
    try:
        from hf_sim.ros_node import NODE_SCHEMA
    except ImportError as err:                      # rospy / hf_msgs not built
        pytest.skip(str(err))
    assert NODE_SCHEMA['cmd_timeout'].default == 0.5
    assert NODE_SCHEMA['cmd_source'].default == ''
    here = os.path.dirname(os.path.abspath(__file__))
    cfg = yaml.safe_load(open(os.path.join(here, '../../../99_bringup/hf_bringup/config/hf_sim.yaml')))
    assert cfg['cmd_timeout'] == 0.5
