"""Walking people: grid route planning (skimage MCP) + a social-force term, scripted behaviours.

Each person follows a queue of actions ('goto' a fixed or moving goal, 'pause' with a turn, 'turn' in
place). The scenario (hf_sim.scenario) fills the queues: the target's 360-degree registration turn,
markers or a course; the interferer's random walk with deliberate crossings between robot and target.
"""
import math
from dataclasses import dataclass, field
from typing import Callable, List, Optional

import numpy as np


def _norm(v):
    return math.hypot(v[0], v[1])
from skimage.graph import MCP_Geometric

from hf_common.geometry import wrap_angle
from hf_sim import geometry

PERSON_RADIUS = 0.22      # body radius for collisions / avoidance
ROBOT_RADIUS = 0.30


def _path_length(start, route):
    pts = [np.asarray(start, float)] + [np.asarray(p, float) for p in route]
    return float(sum(_norm(b - a) for a, b in zip(pts[:-1], pts[1:])))


class RoutePlanner:
    """Minimum-cost routes on a 0.1 m grid; cost grows near obstacles so people keep a natural distance.

    Routes keep a clearance of at least `clearances[0]` (default 0.65 m: the robot, r = 0.30 m plus its
    0.25 m safety margin, can follow a person along it) from obstacles: the grid is inflated by that
    radius; where no route exists at that clearance (a marker beside a desk) the next, smaller inflation
    of `clearances` is tried, down to the body radius + 5 cm.

    People do not walk round a building to avoid a door: a route at a smaller clearance, down to
    `detour_floor` (0.5 m: a 1.0 m gap, which the robot still passes), is taken instead of the wider one
    when the wider one is longer than `detour_ratio` x its length + `detour_extra` m (office_a's 1.4 m
    doorway has 0.575 m of clearance: without this rule the 2.5 m walk through it became 11 m round the
    partition, and the target turned back into the robot that followed it)."""

    def __init__(self, world, resolution=0.1, body_radius=PERSON_RADIUS, comfort=0.45,
                 clearances=(0.65, 0.5, 0.4), detour_floor=0.5, detour_ratio=1.3, detour_extra=0.5):
        self.world = world
        if not (detour_ratio >= 1.0 and detour_extra >= 0.0):
            raise ValueError('RoutePlanner: detour_ratio must be >= 1 and detour_extra >= 0')
        self.detour_floor, self.detour_ratio, self.detour_extra = float(detour_floor), float(detour_ratio), \
            float(detour_extra)
        clr, (x0, y0, res) = geometry.occupancy_grid(world, resolution)
        self.clr = clr
        self.x0, self.y0, self.res = x0, y0, res
        self.min_clearance = body_radius + 0.05
        self.free = clr > self.min_clearance
        if any(c <= 0 for c in clearances):
            raise ValueError('RoutePlanner: clearances must be > 0, got %r' % (clearances,))
        levels = sorted({max(float(c), self.min_clearance) for c in clearances}, reverse=True)
        if levels[-1] > self.min_clearance:
            levels.append(self.min_clearance)
        self.clearances = tuple(levels)
        cost = 1.0 + 4.0 * np.exp(-np.maximum(clr - body_radius, 0) / comfort)
        self._costs = {}
        for c in self.clearances:
            k = cost.copy()
            k[~(clr > c)] = np.inf
            self._costs[c] = k
        self.cost = self._costs[self.min_clearance]
        self.route_clearance = None          # clearance level of the last route (for tests / logs)
        gy, gx = np.gradient(clr, res)
        self.grad = np.stack([gx, gy], -1)

    def cell(self, p):
        i = int((p[1] - self.y0) / self.res)
        j = int((p[0] - self.x0) / self.res)
        return min(max(i, 0), self.clr.shape[0] - 1), min(max(j, 0), self.clr.shape[1] - 1)

    def point(self, ij):
        return np.array([self.x0 + (ij[1] + 0.5) * self.res, self.y0 + (ij[0] + 0.5) * self.res])

    def nearest_free(self, p, clearance=None):
        free = self.free if clearance is None else self.clr > clearance
        i, j = self.cell(p)
        if free[i, j]:
            return i, j
        fi, fj = np.nonzero(free)
        if not len(fi):
            return None
        k = int(np.argmin((fi - i) ** 2 + (fj - j) ** 2))
        return int(fi[k]), int(fj[k])

    def clearance_at(self, p):
        return float(self.clr[self.cell(p)])

    def gradient_at(self, p):
        return self.grad[self.cell(p)]

    def segment_free(self, a, b, margin=PERSON_RADIUS + 0.05):
        n = max(2, int(_norm(np.subtract(b, a)) / (self.res * 0.8)))
        ts = np.linspace(0, 1, n)
        pts = np.asarray(a)[None] + ts[:, None] * (np.asarray(b) - np.asarray(a))[None]
        ii = np.clip(((pts[:, 1] - self.y0) / self.res).astype(int), 0, self.clr.shape[0] - 1)
        jj = np.clip(((pts[:, 0] - self.x0) / self.res).astype(int), 0, self.clr.shape[1] - 1)
        return bool((self.clr[ii, jj] > margin).all())

    def segment_clear(self, a, b, clearance=None):
        """Line of sight a -> b keeping `clearance` (default: the planner's first level) from obstacles,
        except near an end point that itself lies closer to an obstacle: there the required clearance
        is that point's clearance plus the distance from it (a person may leave or reach a spot beside a
        desk, but not walk along the desk). Never below the body radius + 5 cm."""
        c = self.clearances[0] if clearance is None else float(clearance)
        a = np.asarray(a, float)
        b = np.asarray(b, float)
        L = float(_norm(b - a))
        n = max(2, int(L / (self.res * 0.8)))
        ts = np.linspace(0, 1, n)
        pts = a[None] + ts[:, None] * (b - a)[None]
        ii = np.clip(((pts[:, 1] - self.y0) / self.res).astype(int), 0, self.clr.shape[0] - 1)
        jj = np.clip(((pts[:, 0] - self.x0) / self.res).astype(int), 0, self.clr.shape[1] - 1)
        clr = self.clr[ii, jj]
        need = np.minimum(c, np.minimum(clr[0] + ts * L, clr[-1] + (1 - ts) * L))
        need = np.maximum(need, self.min_clearance)
        return bool((clr > need - 1e-9).all())

    def route(self, start, goal):
        """List of waypoints (2,) from start to goal, shortened by line-of-sight; [] if unreachable.

        Tries the clearance levels in order (largest first), a wider one losing to a narrower one (down to
        detour_floor) that is much shorter; `route_clearance` tells which one gave it."""
        self.route_clearance = None
        straight = _norm(np.subtract(goal, start))
        found = []                                   # (clearance, route, length) at levels >= detour_floor
        for c in self.clearances:
            if found and c < self.detour_floor - 1e-9:
                break
            r = self._route_at(start, goal, c)
            if not r:
                continue
            length = _path_length(start, r)
            if c < self.detour_floor - 1e-9 or \
                    not found and length <= self.detour_ratio * straight + self.detour_extra:
                self.route_clearance = c             # nothing wider exists, or no route can be much shorter
                return r
            found.append((c, r, length))
        if not found:
            return []
        shortest = min(f[2] for f in found)
        c, r, _ = next(f for f in found if f[2] <= self.detour_ratio * shortest + self.detour_extra)
        self.route_clearance = c
        return r

    def _route_at(self, start, goal, clearance):
        s = self.nearest_free(start, clearance)
        g = self.nearest_free(goal, clearance)
        if s is None or g is None:
            return []
        # the inflated grid may only be reachable far from the real start / goal (another room): reject
        if _norm(self.point(s) - np.asarray(start)) > clearance + 0.6 or \
                _norm(self.point(g) - np.asarray(goal)) > clearance + 0.6:
            return []
        mcp = MCP_Geometric(self._costs[clearance])
        costs, _ = mcp.find_costs([s], [g])
        if not np.isfinite(costs[g]):
            return []
        cells = mcp.traceback(g)
        pts = [self.point(c) for c in cells]
        # legs between the real end points and the inflated grid: straight, and must not cross a wall
        if not self.segment_free(start, pts[0], self.min_clearance * 0.8) or \
                not self.segment_free(pts[-1], goal, self.min_clearance * 0.8):
            return []
        pts = [np.asarray(start, float)] + pts
        if self.free[self.cell(goal)]:
            if self.clr[self.cell(goal)] > clearance:
                pts[-1] = np.asarray(goal, float)
            else:
                pts.append(np.asarray(goal, float))      # last short leg to a spot beside furniture
        # line-of-sight shortcutting at the same clearance, keeping the cost-aware shape
        out = [pts[0]]
        i = 0
        while i < len(pts) - 1:
            j = min(len(pts) - 1, i + 40)
            while j > i + 1 and not self.segment_clear(out[-1], pts[j], clearance):
                j -= 1
            out.append(pts[j])
            i = j
        return out[1:]

    def random_free_point(self, rng, min_clearance=0.6):
        fi, fj = np.nonzero(self.clr > min_clearance)
        k = rng.integers(len(fi))
        return self.point((fi[k], fj[k])) + rng.uniform(-0.04, 0.04, 2)


@dataclass
class Action:
    kind: str                                 # 'goto', 'pause', 'turn', 'stand'
    goal: Optional[np.ndarray] = None         # goto: fixed goal
    goal_fn: Optional[Callable] = None        # goto: moving goal (called with the sim) -> (2,)
    duration: float = 0.0                     # pause / turn / timeout for goto
    yaw_rate: float = 0.0                     # turn
    final_yaw: Optional[float] = None         # pause: turn toward this yaw
    tag: str = ''                             # for logging / scenario bookkeeping
    tolerance: float = 0.35
    speed: Optional[float] = None
    started: Optional[float] = None
    route: List[np.ndarray] = field(default_factory=list)
    last_plan: float = -1e9
    los: bool = False
    los_time: Optional[float] = None
    route_clearance: Optional[float] = None


@dataclass
class Person:
    name: str
    role: str                   # 'target' or 'interferer'
    identity: int               # appearance index (hf_sim.appearance)
    pos: np.ndarray
    yaw: float
    height: float = 1.75
    pref_speed: float = 1.2
    radius: float = PERSON_RADIUS
    vel: np.ndarray = field(default_factory=lambda: np.zeros(2))
    yaw_rate: float = 0.0
    actions: List[Action] = field(default_factory=list)
    done_tags: List[str] = field(default_factory=list)
    stuck_time: float = 0.0
    speed_factor: float = 1.0   # scales the walking speed (the target slows down / waits for the robot)

    @property
    def speed(self):
        return float(_norm(self.vel))


class Crowd:
    """Integrates all people with social forces; each person executes its action queue."""

    def __init__(self, world, planner: RoutePlanner, rng, params=None):
        self.world = world
        self.planner = planner
        self.rng = rng
        p = {'tau': 0.45, 'A_people': 4.0, 'B_people': 0.35, 'A_robot': 3.0, 'B_robot': 0.4,
             'A_wall': 3.0, 'B_wall': 0.15, 'max_yaw_rate': 4.0, 'replan_period': 2.0,
             'lookahead': 0.35}
        p.update(params or {})
        self.p = p
        self.people: List[Person] = []

    # ---------------------------------------------------------------- steering
    def _goal_of(self, act, sim):
        if act.goal_fn is not None:
            g = act.goal_fn(sim)
            if g is not None:
                return np.asarray(g, float)
        return act.goal

    def _desired(self, person, act, sim, now):
        goal = self._goal_of(act, sim)
        if goal is None:
            return np.zeros(2), True
        to_goal = goal - person.pos
        dist = float(_norm(to_goal))
        if dist < act.tolerance:
            return np.zeros(2), True
        # line of sight to the goal, re-checked every 0.25 s (people walk <= 0.4 m in that time)
        if act.los_time is None or now - act.los_time >= 0.25 or act.goal_fn is not None and now - act.los_time >= 0.1:
            act.los = self.planner.segment_clear(person.pos, goal)
            act.los_time = now
        if act.los:
            act.route = []
            target = goal
        else:
            if not act.route or now - act.last_plan > self.p['replan_period'] * (3 if act.goal_fn is None else 1):
                act.route = self.planner.route(person.pos, goal) or [goal]
                act.route_clearance = self.planner.route_clearance
                act.last_plan = now
            while len(act.route) > 1 and (_norm(act.route[0] - person.pos) < self.p['lookahead']
                                          or self.planner.segment_clear(person.pos, act.route[1],
                                                                        act.route_clearance)):
                act.route.pop(0)
            target = act.route[0]
        d = target - person.pos
        n = float(_norm(d))
        speed = act.speed if act.speed is not None else person.pref_speed
        # slow down near the final goal
        speed = min(speed, max(0.3, dist / 0.8 * speed))
        speed *= person.speed_factor
        return (d / max(n, 1e-6)) * speed, False

    def _separate(self, robot_xy=None):
        """Hard constraint: bodies never overlap (resolves what the social force did not)."""
        for k in range(len(self.people)):
            for m in range(k + 1, len(self.people)):
                a, b = self.people[k], self.people[m]
                d = a.pos - b.pos
                dist = _norm(d)
                need = a.radius + b.radius + 0.02
                if dist < need:
                    u = d / dist if dist > 1e-9 else np.array([1.0, 0.0])
                    push = 0.5 * (need - dist) * u
                    for per, sgn in ((a, 1.0), (b, -1.0)):
                        new = per.pos + sgn * push
                        if self.planner.clearance_at(new) >= per.radius * 0.8:
                            per.pos = new

    def step(self, sim, now, dt, robot_xy):
        """Advance everyone by dt: each person's current action gives a desired velocity (or a turn), the
        social forces (people, the robot, walls) steer it, then the move keeps out of obstacles and the robot."""
        n = len(self.people)
        desired = [np.zeros(2) for _ in range(n)]
        turning = [None] * n
        for k, per in enumerate(self.people):
            des, turning[k] = self._current_action(per, sim, now, dt)
            if des is not None:
                desired[k] = des
        forces = [self._social_force(k, per, desired[k], robot_xy) for k, per in enumerate(self.people)]
        for k, per in enumerate(self.people):
            self._move(per, forces[k], desired[k], turning[k], dt, robot_xy)
        self._separate(robot_xy)

    def _current_action(self, per, sim, now, dt):
        """(desired velocity or None, the pause/turn/stand action or None) of the person's first unfinished
        action; finished ones are popped (their tags recorded)."""
        while per.actions:
            act = per.actions[0]
            if act.started is None:
                act.started = now
            elapsed = now - act.started
            if act.kind == 'goto':
                if per.speed_factor <= 0.0:
                    # waiting (for the robot): stand, the goal's timeout does not run meanwhile
                    act.started += dt
                    return None, None
                des, reached = self._desired(per, act, sim, now)
                if reached or (act.duration > 0 and elapsed > act.duration):
                    per.done_tags.append(act.tag)
                    per.actions.pop(0)
                    continue
                return des, None
            if act.kind in ('pause', 'turn'):
                if elapsed >= act.duration:
                    per.done_tags.append(act.tag)
                    per.actions.pop(0)
                    continue
                return None, act
            if act.kind == 'stand':
                return None, act
            return None, None
        return None, None

    def _social_force(self, k, per, desired, robot_xy):
        p = self.p
        f = (desired - per.vel) / p['tau']
        for m, other in enumerate(self.people):
            if m == k:
                continue
            d = per.pos - other.pos
            dist = float(_norm(d)) + 1e-9
            if dist < 3.0:
                nrm = d / dist
                # anisotropy: people react more to what is in front of them
                heading = desired / (_norm(desired) + 1e-9)
                w = 0.4 + 0.6 * (1 + float(np.dot(-nrm, heading))) / 2
                f += w * p['A_people'] * math.exp((per.radius + other.radius - dist) / p['B_people']) * nrm
        d = per.pos - np.asarray(robot_xy)
        dist = float(_norm(d)) + 1e-9
        if dist < 3.0:
            f += p['A_robot'] * math.exp((per.radius + ROBOT_RADIUS - dist) / p['B_robot']) * d / dist
        clr = self.planner.clearance_at(per.pos)
        if clr < 1.0:
            g = self.planner.gradient_at(per.pos)
            f += p['A_wall'] * math.exp((per.radius - clr) / p['B_wall']) * g
        return f if _norm(desired) > 0 or _norm(per.vel) > 0.05 else f * 0.0

    def _move(self, per, force, desired, turning, dt, robot_xy):
        if turning is not None and not np.any(desired):
            per.vel = per.vel * max(0.0, 1 - dt / 0.25)   # stop quickly
        else:
            per.vel = per.vel + force * dt
        sp = float(_norm(per.vel))
        vmax = 1.3 * per.pref_speed
        if sp > vmax:
            per.vel *= vmax / sp
        new = per.pos + per.vel * dt
        if self.planner.clearance_at(new) < per.radius * 0.8:
            # slide along the obstacle instead of entering it
            g = self.planner.gradient_at(per.pos)
            gn = g / (_norm(g) + 1e-9)
            into = float(np.dot(per.vel, gn))
            if into < 0:
                per.vel = per.vel - into * gn
            new = per.pos + per.vel * dt
            if self.planner.clearance_at(new) < per.radius * 0.8:
                new = per.pos
                per.vel = np.zeros(2)
        new = self._keep_off_robot(per, new, robot_xy)
        if _norm(desired) > 0 and _norm(new - per.pos) < 0.05 * dt:
            per.stuck_time += dt
        else:
            per.stuck_time = 0.0
        per.pos = new
        self._orient(per, turning, dt)
        if per.stuck_time > 4.0 and per.actions and per.actions[0].kind == 'goto':
            # give up this goal (blocked by the robot or someone else) and let the scenario pick another
            per.done_tags.append(per.actions[0].tag + ':stuck')
            per.actions.pop(0)
            per.stuck_time = 0.0

    @staticmethod
    def _keep_off_robot(per, new, robot_xy):
        """People do not walk into the robot (a contact is always the robot's doing): no step that brings a
        person closer than touching distance + 3 cm; the step keeps only its tangential part."""
        dr = new - np.asarray(robot_xy, float)
        need = per.radius + ROBOT_RADIUS + 0.03
        if _norm(dr) < need and _norm(dr) < _norm(per.pos - np.asarray(robot_xy, float)):
            u = dr / (_norm(dr) + 1e-9)
            step_v = new - per.pos
            tang = step_v - float(np.dot(step_v, u)) * u
            new = per.pos + tang
            inward = float(np.dot(per.vel, u))
            if inward < 0:
                per.vel = per.vel - inward * u
        return new

    def _orient(self, per, act, dt):
        old = per.yaw
        if act is not None and act.kind == 'turn':
            per.yaw = wrap_angle(per.yaw + act.yaw_rate * dt)
        elif act is not None and act.kind == 'pause' and act.final_yaw is not None:
            per.yaw = wrap_angle(per.yaw + float(np.clip(wrap_angle(act.final_yaw - per.yaw), -1.5 * dt, 1.5 * dt)))
        elif act is not None and act.kind == 'stand' and act.final_yaw is not None:
            per.yaw = wrap_angle(per.yaw + float(np.clip(wrap_angle(act.final_yaw - per.yaw), -2.0 * dt, 2.0 * dt)))
        elif float(_norm(per.vel)) > 0.25:
            want = math.atan2(per.vel[1], per.vel[0])
            mr = self.p['max_yaw_rate'] * dt
            per.yaw = wrap_angle(per.yaw + float(np.clip(wrap_angle(want - per.yaw), -mr, mr)))
        per.yaw_rate = wrap_angle(per.yaw - old) / dt
