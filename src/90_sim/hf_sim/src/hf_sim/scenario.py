"""Trial scenario: registration turn, then markers or a course for the target; disruptive interferers.

Condition `crowd`: the target walks a course as in `courses`; the interferers have fixed roles, in this order:
a look-alike (the identity whose clothes resemble the target's, `Simulation(params={'torso_similarity'})`, and a
height within `lookalike_height_delta` of the target's) that walks around like the interferer of the other
conditions, a crosser that cuts between the robot and the target again and again, and a companion that walks
beside the target for `companion_min..max` s at a time (then wanders off and comes back)."""
import math

import numpy as np

from hf_common.geometry import wrap_angle
from hf_common.params import Param, non_negative, one_of, positive, validate
from hf_sim.people import Action, Person

SCENARIO_SCHEMA = {
    'condition': Param('markers', str, 'target behaviour after registration: markers | courses | crowd (a course '
                       'with interferers in roles: look-alike, crosser, companion)', one_of('markers', 'courses', 'crowd')),
    'course': Param('', str, "course name for condition 'courses' ('' = chosen by the seed)"),
    'n_markers': Param(1, int, 'markers visited in condition markers (the paper: one trial = one walk to a '
                       'random marker, 5 participants x 15 markers = 75 trials)', lambda x: x >= 1),
    'pause_min': Param(1.0, float, 's, shortest pause at a marker', non_negative),
    'pause_max': Param(3.0, float, 's, longest pause at a marker', non_negative),
    'registration_distance': Param(1.5, float, 'm in front of the robot where the target registers', positive),
    'registration_duration': Param(20.0, float, 's for the 360-degree turn', positive),
    'registration_lead': Param(2.0, float, 's standing still, facing the robot, before the turn', non_negative),
    'registration_tail': Param(1.0, float, 's standing still after the turn', non_negative),
    'time_limit': Param(240.0, float, 's of sim time after which the trial is done', positive),
    'done_hold': Param(3.0, float, 's the trial continues after the target finished', non_negative),
    'target_speed_min': Param(1.2, float, 'm/s, slowest preferred walking speed of the target (adults\' '
                              'comfortable pace 1.2-1.5 m/s; the paper\'s robot averaged 1.24 m/s on courses)', positive),
    'target_speed_max': Param(1.5, float, 'm/s, fastest preferred walking speed of the target', positive),
    'target_adapt': Param(True, bool, 'the target adapts to the robot like a study participant: slows down '
                          'when the robot falls behind, waits when it is far behind or out of sight'),
    'adapt_slow_distance': Param(2.0, float, 'm, robot-target distance above which the target slows down', positive),
    'adapt_wait_distance': Param(3.0, float, 'm, distance above which the target stops and waits', positive),
    'adapt_resume_distance': Param(2.0, float, 'm, a waiting target walks on when the robot is closer and sees it',
                                   positive),
    'adapt_min_factor': Param(0.5, float, 'speed factor just before the wait distance (linear from 1 at the '
                              'slow distance)', lambda x: 0 < x <= 1),
    'adapt_sight_timeout': Param(1.5, float, 's the robot may not see the target before it waits', non_negative),
    'adapt_max_wait': Param(30.0, float, 's after which a waiting target walks on anyway', positive),
    'interferer_speed_min': Param(1.0, float, 'm/s', positive),
    'interferer_speed_max': Param(1.4, float, 'm/s', positive),
    'n_interferers': Param(1, int, 'number of interferers', lambda x: 0 <= x <= 4),
    'cross_weight': Param(0.4, float, 'probability weight of a crossing between robot and target', non_negative),
    'pass_close_weight': Param(0.25, float, 'weight of passing close to the target', non_negative),
    'wander_weight': Param(0.35, float, 'weight of walking to a random marker', non_negative),
    'target_identity': Param(-1, int, 'appearance of the target (0..n_identities-1, -1 = by seed)', lambda x: x >= -1),
    'n_identities': Param(6, int, 'size of the appearance pool (participants)', lambda x: x >= 2),
    'robot_start': Param(-1, int, 'index into the world start.robot list (-1 = by seed)', lambda x: x >= -1),
    'lookalike_height_delta': Param(0.03, float, 'condition crowd: m, the look-alike\'s height is the target\'s '
                                    '+- U(0, this)', non_negative),
    'companion_min': Param(8.0, float, 'condition crowd: s, shortest walk beside the target', positive),
    'companion_max': Param(15.0, float, 'condition crowd: s, longest walk beside the target', positive),
    'companion_offset': Param(0.8, float, 'condition crowd: m, centre distance of the companion beside the target',
                              positive),
}

CROWD_ROLES = ('lookalike', 'crosser', 'companion')


def scenario_config(values=None):
    cfg = validate(SCENARIO_SCHEMA, dict(values or {}), where='scenario')
    if cfg['pause_max'] < cfg['pause_min']:
        raise ValueError('scenario: pause_max < pause_min')
    if cfg['target_speed_max'] < cfg['target_speed_min'] or cfg['interferer_speed_max'] < cfg['interferer_speed_min']:
        raise ValueError('scenario: speed max < min')
    if cfg['companion_max'] < cfg['companion_min']:
        raise ValueError('scenario: companion_max < companion_min')
    if not cfg['adapt_resume_distance'] <= cfg['adapt_wait_distance'] or \
            not cfg['adapt_slow_distance'] <= cfg['adapt_wait_distance']:
        raise ValueError('scenario: adapt_resume_distance and adapt_slow_distance must be <= adapt_wait_distance')
    return cfg


class Scenario:
    def __init__(self, cfg, world, planner, rng):
        self.cfg = cfg
        self.world = world
        self.planner = planner
        self.rng = rng
        self.reg_end = cfg['registration_lead'] + cfg['registration_duration'] + cfg['registration_tail']
        self.target_finished_at = None
        self.course_name = ''
        self.markers_visited = []
        self.behaviours = []     # interferer behaviour log: (time, name, kind)
        self.last_kind = {}
        self.roles = {}          # condition crowd: interferer name -> role (CROWD_ROLES)
        # target adaptation (participant waits for the robot): log of waits [start, end, reason]
        self.target_waits = []
        self._waiting_since = None
        self._unseen_since = None
        self._last_sight_check = -1e9
        self._seen = True

    # --------------------------------------------------------------------------- set-up
    def robot_start(self):
        starts = self.world.robot_starts
        i = self.cfg['robot_start']
        if i >= len(starts):
            raise ValueError('scenario: robot_start %d but world %s has %d start poses' % (i, self.world.name, len(starts)))
        return starts[i if i >= 0 else int(self.rng.integers(len(starts)))]

    def make_people(self, robot_pose, identities_available):
        cfg, rng = self.cfg, self.rng
        n_id = cfg['n_identities']
        tid = cfg['target_identity'] if cfg['target_identity'] >= 0 else int(rng.integers(n_id))
        if tid >= n_id:
            raise ValueError('scenario: target_identity %d >= n_identities %d' % (tid, n_id))
        rx, ry, ryaw = robot_pose
        d = cfg['registration_distance']
        tpos = np.array([rx + d * math.cos(ryaw), ry + d * math.sin(ryaw)])
        if self.planner.clearance_at(tpos) < 0.3:
            raise ValueError('world %s: registration spot %s (%.1f m in front of the robot start) is not free'
                             % (self.world.name, np.round(tpos, 2), d))
        face_robot = wrap_angle(ryaw + math.pi)
        target = Person('target', 'target', tid, tpos, face_robot, height=float(rng.uniform(1.65, 1.85)),
                        pref_speed=float(rng.uniform(cfg['target_speed_min'], cfg['target_speed_max'])))
        target.actions = [
            Action('pause', duration=cfg['registration_lead'], final_yaw=face_robot, tag='reg_lead'),
            Action('turn', duration=cfg['registration_duration'],
                   yaw_rate=2 * math.pi / cfg['registration_duration'], tag='reg_turn'),
            Action('pause', duration=cfg['registration_tail'], final_yaw=face_robot, tag='reg_tail'),
        ]
        target.actions += self._target_walk(target)
        people = [target]
        # interferers: start where the robot cannot see them (behind it or behind a wall)
        others = [i for i in range(n_id) if i != tid]
        starts = list(self.world.interferer_starts)
        rng.shuffle(starts)
        # prefer starts the robot's cameras cannot see (behind a wall or outside the +-80 deg fisheye view)
        starts.sort(key=lambda s: self._visible_from(robot_pose, s))
        for k in range(cfg['n_interferers']):
            sx, sy, syaw = starts[k % len(starts)]
            pos = np.array([sx, sy]) + (rng.uniform(-0.3, 0.3, 2) if k >= len(starts) else 0.0)
            ident = others[0] if k == 0 else others[(k + int(rng.integers(len(others) - 1))) % len(others)]
            height = float(rng.uniform(1.65, 1.85))
            name = 'interferer%d' % (k + 1) if cfg['n_interferers'] > 1 else 'interferer'
            if cfg['condition'] == 'crowd':
                role = CROWD_ROLES[k % len(CROWD_ROLES)]
                self.roles[name] = role
                if role == 'lookalike':          # identity others[0]: the clothes the simulation made similar
                    d = cfg['lookalike_height_delta']
                    height = target.height + float(rng.uniform(-d, d))
            it = Person(name, 'interferer', ident, pos, syaw, height=height,
                        pref_speed=float(rng.uniform(cfg['interferer_speed_min'], cfg['interferer_speed_max'])))
            if self.roles.get(name) == 'companion':   # keeps the target's pace while beside it
                it.pref_speed = max(it.pref_speed, target.pref_speed)
            it.actions = [Action('pause', duration=self.reg_end + float(rng.uniform(0.0, 3.0)), final_yaw=syaw,
                                 tag='wait_registration')]
            people.append(it)
        return people

    def _visible_from(self, robot_pose, start):
        from hf_sim import geometry
        rx, ry, ryaw = robot_pose
        bearing = math.atan2(start[1] - ry, start[0] - rx) - ryaw
        if abs(wrap_angle(bearing)) > math.radians(80):
            return False
        ends = np.array([[start[0], start[1], z] for z in (0.3, 1.0, 1.6)])
        return not geometry.segments_blocked(self.world, (rx, ry, 1.0), ends).all()

    def _target_walk(self, target):
        cfg, rng, w = self.cfg, self.rng, self.world
        acts = []
        if cfg['condition'] in ('courses', 'crowd'):
            if not w.courses:
                raise ValueError('world %s has no courses' % w.name)
            names = sorted(w.courses)
            name = cfg['course'] or names[int(rng.integers(len(names)))]
            if name not in w.courses:
                raise ValueError("world %s has no course %r (has: %s)" % (w.name, name, ', '.join(names)))
            self.course_name = name
            for j, p in enumerate(w.courses[name]):
                acts.append(Action('goto', goal=np.array(p, float), tag='course:%s:%d' % (name, j), tolerance=0.5,
                                   duration=90.0))
            return acts
        names = sorted(w.markers)
        last = None
        pos = target.pos
        for j in range(cfg['n_markers']):
            cands = [m for m in names if m != last and np.linalg.norm(np.subtract(w.markers[m], pos)) > 3.0]
            if not cands:
                cands = [m for m in names if m != last]
            m = cands[int(rng.integers(len(cands)))]
            pos = np.array(w.markers[m], float)
            acts.append(Action('goto', goal=pos, tag='marker:%s' % m, tolerance=0.3, duration=90.0))
            acts.append(Action('pause', duration=float(rng.uniform(cfg['pause_min'], cfg['pause_max'])),
                               final_yaw=float(rng.uniform(-math.pi, math.pi)), tag='pause:%s' % m))
            self.markers_visited.append(m)
            last = m
        return acts

    # --------------------------------------------------------------------------- runtime
    def robot_sees(self, robot_pose, person):
        """Ground truth: the person is within +-90 deg of the robot's heading (the fisheye's view) and
        the line from the camera height to its torso/head is not blocked by an obstacle."""
        from hf_sim import geometry
        rx, ry, ryaw = robot_pose
        bearing = math.atan2(person.pos[1] - ry, person.pos[0] - rx) - ryaw
        if abs(wrap_angle(bearing)) > math.pi / 2:
            return False
        ends = np.array([[person.pos[0], person.pos[1], z] for z in (1.0, 1.5)])
        return not geometry.segments_blocked(self.world, (rx, ry, 1.0), ends).all()

    def adapt_target(self, sim, now, dt):
        """Set the target's speed factor: 1 within adapt_slow_distance of the robot, falling linearly to
        adapt_min_factor at adapt_wait_distance; 0 (waiting) when the robot is farther than
        adapt_wait_distance or has not seen the target for adapt_sight_timeout, until the robot is within
        adapt_resume_distance and sees it (or adapt_max_wait has passed). Only while the target walks
        to a marker / along its course."""
        cfg = self.cfg
        target = sim.people[0]
        act = target.actions[0] if target.actions else None
        walking = act is not None and act.kind == 'goto' and now >= self.reg_end
        if not cfg['target_adapt'] or not walking:
            target.speed_factor = 1.0
            if self._waiting_since is not None:
                self._end_wait(now)
            self._unseen_since = None
            return
        pose = sim.robot.pose
        d = float(np.hypot(target.pos[0] - pose[0], target.pos[1] - pose[1]))
        if now - self._last_sight_check >= 0.2 - 1e-9:
            self._seen = self.robot_sees(pose, target)
            self._last_sight_check = now
        if self._seen:
            self._unseen_since = None
        elif self._unseen_since is None:
            self._unseen_since = now
        unseen = self._unseen_since is not None and now - self._unseen_since >= cfg['adapt_sight_timeout']
        if self._waiting_since is not None:
            if (d <= cfg['adapt_resume_distance'] and self._seen) or now - self._waiting_since >= cfg['adapt_max_wait']:
                self._end_wait(now)
            else:
                target.speed_factor = 0.0
                return
        elif d > cfg['adapt_wait_distance'] or unseen:
            self._waiting_since = now
            self.target_waits.append([now, None, 'far' if d > cfg['adapt_wait_distance'] else 'unseen'])
            target.speed_factor = 0.0
            return
        lo, hi = cfg['adapt_slow_distance'], cfg['adapt_wait_distance']
        f = 1.0 if d <= lo or hi <= lo else 1.0 - (1.0 - cfg['adapt_min_factor']) * min(1.0, (d - lo) / (hi - lo))
        target.speed_factor = float(f)

    def _end_wait(self, now):
        self.target_waits[-1][1] = now
        self._waiting_since = None
        self._unseen_since = None

    def target_wait_time(self, now=None):
        """Total s the target waited for the robot (an open wait counts until `now`)."""
        tot = 0.0
        for a, b, _ in self.target_waits:
            end = b if b is not None else (now if now is not None else a)
            tot += end - a
        return tot

    def update(self, sim, now):
        """Refill the interferers' queues with a new behaviour when they are idle."""
        target = sim.people[0]
        for per in sim.people[1:]:
            if per.actions:
                continue
            self._next_behaviour(sim, per, target, now)
        if self.target_finished_at is None and not target.actions and now >= self.reg_end:
            self.target_finished_at = now

    def _next_behaviour(self, sim, per, target, now):
        cfg, rng, pl = self.cfg, self.rng, self.planner
        w = np.array([cfg['wander_weight'], cfg['cross_weight'], cfg['pass_close_weight']])
        if w.sum() <= 0:
            w = np.array([1.0, 0, 0])
        kind = ['wander', 'cross', 'pass_close'][int(rng.choice(3, p=w / w.sum()))]
        role = self.roles.get(per.name)
        if role == 'crosser':
            kind = 'cross'          # again and again, at the midpoint of the robot and the target
        elif role == 'companion':
            # beside the target, then off to a random marker, then beside it again
            kind = 'wander' if self.last_kind.get(per.name) == 'companion' else 'companion'
        elif per.name not in self.last_kind and cfg['cross_weight'] > 0:
            kind = 'cross'          # the first thing after registration: cut between robot and target
        elif kind != 'wander' and self.last_kind.get(per.name) == kind and rng.random() < 0.5:
            kind = 'wander'
        self.last_kind[per.name] = kind
        self.behaviours.append((now, per.name, kind))
        if kind == 'wander':
            names = sorted(self.world.markers)
            m = names[int(rng.integers(len(names)))]
            per.actions = [Action('goto', goal=np.array(self.world.markers[m], float), tag='wander:%s' % m,
                                  duration=40.0),
                           Action('pause', duration=float(rng.uniform(0.3, 2.0)),
                                  final_yaw=float(rng.uniform(-math.pi, math.pi)), tag='wander_pause')]
            return
        if kind == 'companion':
            per.actions = [Action('goto', goal=per.pos.copy(), goal_fn=self._beside_target(per), tag='companion',
                                  tolerance=0.0, duration=float(rng.uniform(cfg['companion_min'],
                                                                            cfg['companion_max'])))]
            return
        state = {}

        def meet(s):
            r = np.array(s.robot.pose[:2])
            t = s.people[0].pos
            if kind == 'cross':
                g = 0.5 * (r + t)
            else:
                # a point beside the target, on the interferer's side of it
                d = t - r
                n = np.array([-d[1], d[0]]) / (np.linalg.norm(d) + 1e-9)
                side = 1.0 if np.dot(per.pos - t, n) >= 0 else -1.0
                g = t + side * 0.75 * n
            if pl.clearance_at(g) < 0.3:
                return None
            return g

        def beyond(s):
            if 'goal' not in state:
                d = per.vel / (np.linalg.norm(per.vel) + 1e-9) if np.linalg.norm(per.vel) > 0.2 else \
                    np.array([math.cos(per.yaw), math.sin(per.yaw)])
                g = per.pos + 2.5 * d
                state['goal'] = pl.point(pl.nearest_free(g))
            return state['goal']

        first = meet(sim)
        per.actions = [Action('goto', goal=first if first is not None else per.pos.copy(), goal_fn=meet,
                              tag=kind, tolerance=0.45, duration=25.0),
                       Action('goto', goal=None, goal_fn=beyond, tag=kind + '_beyond', tolerance=0.4, duration=8.0),
                       Action('pause', duration=float(rng.uniform(0.0, 1.5)), tag=kind + '_pause')]

    def _beside_target(self, per):
        """Moving goal of a companion: `companion_offset` beside the target (on the companion's side of its walking
        direction, the other side where that is not free), a little ahead by the target's velocity so it keeps
        pace; the goal does not end by arrival (tolerance 0), only by the action's duration."""
        pl, off = self.planner, self.cfg['companion_offset']

        def goal(s):
            t = s.people[0]
            v = np.asarray(t.vel, float)
            sp = float(np.hypot(v[0], v[1]))
            h = v / sp if sp > 0.2 else np.array([math.cos(t.yaw), math.sin(t.yaw)])
            n = np.array([-h[1], h[0]])
            side = 1.0 if np.dot(per.pos - t.pos, n) >= 0 else -1.0
            for sgn in (side, -side):
                g = t.pos + sgn * off * n + 0.4 * v
                if pl.clearance_at(g) >= 0.3:
                    return g
            return t.pos - off * h          # behind it where neither side is free (a doorway)
        return goal

    def phase(self, now):
        if now >= self.cfg['time_limit']:
            return 'done'
        if now < self.reg_end:
            return 'registration'
        if self.target_finished_at is not None and now >= self.target_finished_at + self.cfg['done_hold']:
            return 'done'
        return 'walking'
