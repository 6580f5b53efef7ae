"""Differential-drive base: velocity/acceleration limits, command validation, optional wheel slip."""
import math
from dataclasses import dataclass

import numpy as np
import yaml

from hf_common.bringup_paths import bringup_config
from hf_common.geometry import wrap_angle


def default_robot_yaml():
    """Path of hf_bringup/config/robot.yaml, through the ROS package path."""
    return bringup_config('robot.yaml')


def load_robot_config(path=None):
    path = path or default_robot_yaml()
    with open(path) as fh:
        cfg = yaml.safe_load(fh)
    for key in ('robot', 'sensors'):
        if key not in cfg:
            raise ValueError('%s: missing section %r' % (path, key))
    return cfg


@dataclass
class Limits:
    max_v: float = 1.6
    min_v: float = -0.3
    max_omega: float = 2.0
    max_acc: float = 1.2
    max_dec: float = 2.0
    max_alpha: float = 3.0

    @classmethod
    def from_config(cls, cfg):
        lim = cfg['robot']['limits']
        return cls(**{k: float(lim[k]) for k in ('max_v', 'min_v', 'max_omega', 'max_acc', 'max_dec', 'max_alpha')})


class CommandRejected(ValueError):
    pass


def validate_command(v, omega, reject_abs_v=5.0, reject_abs_omega=10.0):
    """Raise CommandRejected for NaN/inf or absurd values (more than ~3x the limits)."""
    for name, val, lim in (('linear.x', v, reject_abs_v), ('angular.z', omega, reject_abs_omega)):
        if val is None or not isinstance(val, (int, float, np.floating)) or not math.isfinite(val):
            raise CommandRejected('cmd_vel %s=%r is not finite' % (name, val))
        if abs(val) > lim:
            raise CommandRejected('cmd_vel %s=%r exceeds the plausibility bound %.1f' % (name, val, lim))
    return float(v), float(omega)


def _approach(cur, target, up, down, dt):
    """Move `cur` toward `target` with rate `up` when speeding up (|.| grows) and `down` when slowing."""
    if cur * target < 0 or abs(target) < abs(cur):
        rate = down
    else:
        rate = up
    step = rate * dt
    if abs(target - cur) <= step:
        return target
    return cur + math.copysign(step, target - cur)


class CommandGate:
    """What a real base does with cmd_vel before its motor controller: a watchdog and one source.

    The last accepted command holds for `timeout` s (the 0.5 s cmd_vel timeout of real bases), then the base
    brakes (command 0, reached with the deceleration limit). With `source` set, only cmd_vel from that node
    (its caller id) drives the base; any other publisher is ignored and named in `foreign` (a stray teleop
    or a second planner must not take over). Times are the caller's clock (the simulator: sim s)."""

    def __init__(self, timeout=0.5, source=''):
        if not timeout > 0:
            raise ValueError('cmd_vel timeout must be > 0, not %r' % timeout)
        self.timeout = float(timeout)
        self.source = source
        self.cmd = (0.0, 0.0)
        self.stamp = -math.inf
        self.accepted = 0
        self.foreign = {}                 # caller id -> commands ignored

    def offer(self, v, omega, t, caller=''):
        """A cmd_vel arrived at time t from `caller`; False when it is ignored (not the source)."""
        if self.source and caller != self.source:
            self.foreign[caller] = self.foreign.get(caller, 0) + 1
            return False
        self.cmd = (v, omega)
        self.stamp = t
        self.accepted += 1
        return True

    def command(self, t):
        """The command the base follows at time t: the last accepted one, or (0, 0) after the timeout."""
        if t - self.stamp > self.timeout:
            return 0.0, 0.0
        return self.cmd

    def timed_out(self, t):
        return self.accepted > 0 and t - self.stamp > self.timeout


class DiffDrive:
    """True pose (map) and odometry (odom) of a unicycle base.

    The commanded velocity is clipped to the limits and reached with the acceleration limits. With
    `slip` > 0 the true motion differs from the wheel odometry by a random multiplicative error (per
    second, fraction of the distance), so odom drifts from the ground truth.
    """

    def __init__(self, limits: Limits, pose=(0.0, 0.0, 0.0), slip=0.0, rng=None):
        self.lim = limits
        self.x, self.y, self.yaw = map(float, pose)
        self.ox, self.oy, self.oyaw = self.x, self.y, self.yaw   # odom (starts equal to map: map->odom = I)
        self.v = 0.0
        self.omega = 0.0
        self.slip = float(slip)
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self._slip_v = 1.0
        self._slip_w = 1.0

    @property
    def pose(self):
        return self.x, self.y, self.yaw

    @property
    def odom_pose(self):
        return self.ox, self.oy, self.oyaw

    def clip_command(self, v, omega):
        return (min(max(v, self.lim.min_v), self.lim.max_v),
                min(max(omega, -self.lim.max_omega), self.lim.max_omega))

    def propose(self, v_cmd, w_cmd, dt):
        """Velocities and true pose after dt (not applied: the simulation checks collisions first)."""
        v_cmd, w_cmd = self.clip_command(v_cmd, w_cmd)
        v = _approach(self.v, v_cmd, self.lim.max_acc, self.lim.max_dec, dt)
        w = _approach(self.omega, w_cmd, self.lim.max_alpha, self.lim.max_alpha, dt)
        if self.slip > 0:
            # slowly varying slip factors (Ornstein-Uhlenbeck around 1)
            k = min(1.0, dt / 1.0)
            self._slip_v += k * (1.0 - self._slip_v) + self.slip * math.sqrt(dt) * self.rng.normal()
            self._slip_w += k * (1.0 - self._slip_w) + 2 * self.slip * math.sqrt(dt) * self.rng.normal()
        vt, wt = v * self._slip_v, w * self._slip_w
        yaw_mid = self.yaw + 0.5 * wt * dt
        nx = self.x + vt * math.cos(yaw_mid) * dt
        ny = self.y + vt * math.sin(yaw_mid) * dt
        nyaw = wrap_angle(self.yaw + wt * dt)
        return v, w, (nx, ny, nyaw)

    def apply(self, v, w, new_pose, dt, blocked=False):
        if blocked:
            # contact: the base stops (the wheels may still turn in place)
            self.v = 0.0
            self.omega = w
            nyaw = wrap_angle(self.yaw + w * self._slip_w * dt)
            self.yaw = nyaw
            self.oyaw = wrap_angle(self.oyaw + w * dt)
            return
        self.v, self.omega = v, w
        self.x, self.y, self.yaw = new_pose
        oyaw_mid = self.oyaw + 0.5 * w * dt
        self.ox += v * math.cos(oyaw_mid) * dt
        self.oy += v * math.sin(oyaw_mid) * dt
        self.oyaw = wrap_angle(self.oyaw + w * dt)

