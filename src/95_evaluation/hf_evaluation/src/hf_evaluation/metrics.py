"""The paper's metrics, computed from ground truth only (see docs/evaluation.md).

A `TrialRecorder` collects one row per control step of the walking phase; `trial_metrics()` turns the
rows into one trial's figures and `aggregate()` sums trials into a results.json cell.

Definitions (constants below):
* followed(t): the true target is within LOST_DISTANCE of the robot and within +-FOLLOW_FOV_DEG/2 of
  its heading (the wide fisheye sees it) - the robot is keeping up with the target.
* wrong(t): the stack claims TRACKING and its target estimate (TargetState.position, base_link ->
  map through the true robot pose) lies closer to the interferer than to the true target and within
  WRONG_MATCH_DISTANCE of the interferer - the stack is following the interferer.
* lost trial: followed(t) is false for more than LOST_TIME seconds in a row (or at the end of the
  walking phase, the target is not followed).
* wrong_person trial: wrong(t) holds for more than WRONG_TIME seconds in a row.
* avg_speed (headline): the paper's "average speed when following the target person", read as the robot's
  mean true speed over the steps in which the target walks (ground-truth speed > TARGET_WALKING_SPEED) and is
  followed (followed(t) and not wrong(t)): a person standing at the start or at a marker is not being followed
  anywhere. avg_speed_all_steps: the same over every followed step (standing included).
* avg_follow_dist (headline): the robot's own range to the person it follows, as its sensors measure it and as
  the obstacle column reads obstacles: from the lidar (robot pose + lidar mount offset) to the nearest point
  of the target's body (centre distance - body radius), mean over the followed steps.
  avg_follow_dist_centre: the robot-target centre distance over the same steps.
* avg_obstacle_dist / min_obstacle_dist: the paper's figure, "the average distance to obstacles according
  to the Livox Mid-360 lidar": mean / minimum range from the lidar to the nearest static obstacle over the
  walking phase, from ground truth (footprint clearance + `lidar_range_offset`, the footprint radius minus
  the lidar's horizontal offset from the base centre; 0.30 m on our robot, whose lidar sits on the centre).
* avg_obstacle_clearance / min_obstacle_clearance: the same from the robot footprint (0 = contact), the
  stricter figure, reported beside the paper's.
* avg_follow_dist_target_walking: the sensor range over the steps avg_speed averages (target walking and
  followed); target_avg_speed_walking: the target's own mean speed over those steps, the ceiling of avg_speed,
  and speed_ratio_walking = avg_speed / target_avg_speed_walking (1.0: the robot keeps the walker's pace).
  target_avg_speed: the walker's mean speed over all its walking steps.
* target_avg_speed_followed: the target's own mean speed over the steps avg_speed_all_steps averages.
* collisions: new contacts of the robot with a static obstacle, or with a person while the robot moves
  (|v| > MOVING_SPEED); a person walking into the stopped robot is counted apart
  (person_contacts_robot_stopped, per trial in trials.jsonl), not as a robot collision.
"""
import math

import numpy as np

from hf_common.geometry import wrap_angle

LOST_DISTANCE = 4.0        # m
FOLLOW_FOV_DEG = 180.0     # deg, fisheye field of view
LOST_TIME = 5.0            # s
WRONG_MATCH_DISTANCE = 1.0  # m
WRONG_TIME = 2.0           # s
MOVING_SPEED = 0.05        # m/s: a contact with a person counts as a robot collision above this speed
TARGET_WALKING_SPEED = 0.3  # m/s: the target walks (for the *_target_walking figures)

METRIC_KEYS = ('trials', 'avg_speed', 'avg_follow_dist', 'avg_obstacle_dist', 'min_obstacle_dist',
               'collisions', 'lost', 'wrong_person')
SECOND_READING_KEYS = ('avg_speed_all_steps', 'avg_follow_dist_centre')   # the headline's other readings
CLEARANCE_KEYS = ('avg_obstacle_clearance', 'min_obstacle_clearance')   # beside the schema
WALKING_KEYS = ('avg_follow_dist_target_walking', 'target_avg_speed_walking', 'speed_ratio_walking',
                'target_avg_speed', 'target_avg_speed_followed')  # likewise
PERSON_RADIUS = 0.22        # m: the simulated body's radius (hf_sim.people.PERSON_RADIUS; the runner passes it)


def _longest_run(flags, dt):
    best = cur = 0.0
    for f, d in zip(flags, dt):
        cur = cur + d if f else 0.0
        best = max(best, cur)
    return best


class TrialRecorder:
    """Rows of ground truth and stack claims, one per walking-phase control step."""

    def __init__(self, lidar_range_offset=0.0, lidar_xy=(0.0, 0.0), person_radius=PERSON_RADIUS):
        self.lidar_range_offset = float(lidar_range_offset)
        self.lidar_xy = (float(lidar_xy[0]), float(lidar_xy[1]))    # lidar mount in base_link
        self.person_radius = float(person_radius)
        self.rows = []
        self.collisions = 0
        self.person_contacts_stopped = 0
        self.collision_log = []

    def add(self, t, robot_xy, robot_yaw, robot_speed, target_xy, interferers_xy, stack_tracking,
            stack_target_map_xy, obstacle_dist, new_collisions=0, extra=None):
        self.rows.append(dict(t=float(t), rx=float(robot_xy[0]), ry=float(robot_xy[1]), ryaw=float(robot_yaw),
                              v=float(robot_speed), tx=float(target_xy[0]), ty=float(target_xy[1]),
                              ints=[(float(p[0]), float(p[1])) for p in interferers_xy],
                              tracking=bool(stack_tracking),
                              sx=float(stack_target_map_xy[0]) if stack_target_map_xy is not None else math.nan,
                              sy=float(stack_target_map_xy[1]) if stack_target_map_xy is not None else math.nan,
                              od=float(obstacle_dist), extra=extra or {}))
        if new_collisions:
            self.add_collision(t, '?', 'obstacle', robot_speed)

    def add_collision(self, t, other, kind, robot_speed):
        """One new contact (any phase)."""
        moving = abs(float(robot_speed)) > MOVING_SPEED
        if kind != 'person' or moving:
            self.collisions += 1
        else:
            self.person_contacts_stopped += 1
        self.collision_log.append((float(t), str(other), str(kind), round(float(robot_speed), 3)))


def step_flags(rows):
    """Per-row (followed, wrong) booleans."""
    followed, wrong = [], []
    half = math.radians(FOLLOW_FOV_DEG) / 2.0
    for r in rows:
        dx, dy = r['tx'] - r['rx'], r['ty'] - r['ry']
        d = math.hypot(dx, dy)
        bearing = abs(wrap_angle(math.atan2(dy, dx) - r['ryaw']))
        followed.append(d <= LOST_DISTANCE and bearing <= half)
        w = False
        if r['tracking'] and math.isfinite(r['sx']) and r['ints']:
            dt_ = math.hypot(r['sx'] - r['tx'], r['sy'] - r['ty'])
            di = min(math.hypot(r['sx'] - ix, r['sy'] - iy) for ix, iy in r['ints'])
            w = di < dt_ and di <= WRONG_MATCH_DISTANCE
        wrong.append(w)
    return followed, wrong


def _mean(x, mask):
    return float(x[mask].mean()) if mask.any() else math.nan


def sensor_ranges(rows, lidar_xy, person_radius):
    """Per-row range from the lidar to the nearest point of the target's body (a disc of person_radius)."""
    out = np.empty(len(rows))
    for i, r in enumerate(rows):
        c, s = math.cos(r['ryaw']), math.sin(r['ryaw'])
        lx = r['rx'] + c * lidar_xy[0] - s * lidar_xy[1]
        ly = r['ry'] + s * lidar_xy[0] + c * lidar_xy[1]
        out[i] = max(0.0, math.hypot(r['tx'] - lx, r['ty'] - ly) - person_radius)
    return out


def trial_metrics(rec: TrialRecorder):
    rows = rec.rows
    if not rows:
        raise ValueError('trial recorded no walking-phase steps')
    t = np.array([r['t'] for r in rows])
    dt = np.diff(t, prepend=t[0] - (t[1] - t[0] if len(t) > 1 else 0.05))
    followed, wrong = step_flags(rows)
    followed, wrong = np.array(followed), np.array(wrong)
    ok = followed & ~wrong
    v = np.array([abs(r['v']) for r in rows])
    fd = np.array([math.hypot(r['tx'] - r['rx'], r['ty'] - r['ry']) for r in rows])
    sr = sensor_ranges(rows, rec.lidar_xy, rec.person_radius)
    od = np.array([r['od'] for r in rows])
    od = od[np.isfinite(od)]        # footprint clearance
    rng = od + rec.lidar_range_offset
    txy = np.array([(r['tx'], r['ty']) for r in rows])
    if len(rows) > 1:
        tv = np.hypot(np.gradient(txy[:, 0], t), np.gradient(txy[:, 1], t))
    else:
        tv = np.zeros(1)
    walking = tv > TARGET_WALKING_SPEED
    okw = ok & walking
    lost_run = _longest_run(~followed, dt)
    wrong_run = _longest_run(wrong, dt)
    return {
        'duration': float(t[-1] - t[0]),
        'avg_speed': _mean(v, okw),
        'avg_speed_all_steps': _mean(v, ok),
        'avg_follow_dist': _mean(sr, ok),
        'avg_follow_dist_centre': _mean(fd, ok),
        'avg_follow_dist_target_walking': _mean(sr, okw),
        'target_avg_speed_walking': _mean(tv, okw),
        'speed_ratio_walking': _mean(v, okw) / _mean(tv, okw) if okw.any() and _mean(tv, okw) > 0 else math.nan,
        'target_avg_speed': _mean(tv, walking),
        'target_avg_speed_followed': _mean(tv, ok),
        'avg_obstacle_dist': float(rng.mean()) if od.size else math.nan,
        'min_obstacle_dist': float(rng.min()) if od.size else math.nan,
        'avg_obstacle_clearance': float(od.mean()) if od.size else math.nan,
        'min_obstacle_clearance': float(od.min()) if od.size else math.nan,
        'collisions': int(rec.collisions),
        'person_contacts_robot_stopped': int(rec.person_contacts_stopped),
        'lost': bool(lost_run > LOST_TIME or not followed[-1]),
        'wrong_person': bool(wrong_run > WRONG_TIME),
        'followed_fraction': float(followed.mean()),
        'longest_unfollowed_s': float(lost_run),
        'longest_wrong_s': float(wrong_run),
    }


def lidar_range_offset(robot_cfg):
    """m from the footprint clearance to the lidar's range: footprint radius - lidar's horizontal offset."""
    xyz = robot_cfg.get('sensors', {}).get('lidar', {}).get('xyz', [0.0, 0.0, 0.0])
    return float(robot_cfg['footprint_radius']) - math.hypot(float(xyz[0]), float(xyz[1]))


def aggregate(trials):
    """results.json cell from a list of trial_metrics() dicts (failed trials must be dropped by caller)."""
    def mean(key):
        vals = [x[key] for x in trials if math.isfinite(x.get(key, math.nan))]
        return float(np.mean(vals)) if vals else math.nan
    def minimum(key):
        vals = [x[key] for x in trials if math.isfinite(x.get(key, math.nan))]
        return float(min(vals)) if vals else math.nan
    return {
        'trials': len(trials),
        'avg_speed': mean('avg_speed'),
        'avg_speed_all_steps': mean('avg_speed_all_steps'),
        'avg_follow_dist': mean('avg_follow_dist'),
        'avg_follow_dist_centre': mean('avg_follow_dist_centre'),
        'avg_obstacle_dist': mean('avg_obstacle_dist'),
        'min_obstacle_dist': minimum('min_obstacle_dist'),
        'avg_obstacle_clearance': mean('avg_obstacle_clearance'),
        'min_obstacle_clearance': minimum('min_obstacle_clearance'),
        'avg_follow_dist_target_walking': mean('avg_follow_dist_target_walking'),
        'target_avg_speed_walking': mean('target_avg_speed_walking'),
        # the ratio of the means (pooled over trials), not the mean of per-trial ratios
        'speed_ratio_walking': (mean('avg_speed') / mean('target_avg_speed_walking')
                                if mean('target_avg_speed_walking') > 0 else math.nan),
        'target_avg_speed': mean('target_avg_speed'),
        'target_avg_speed_followed': mean('target_avg_speed_followed'),
        'collisions': int(sum(x['collisions'] for x in trials)),
        'lost': int(sum(bool(x['lost']) for x in trials)),
        'wrong_person': int(sum(bool(x['wrong_person']) for x in trials)),
    }
