"""ROS-free decision layer of the paper's following system.

`FollowingController.update(now, target, servo_cmd, odom_pose)` is called once per control cycle
(20 Hz) with the latest `hf_common.types.TargetInfo` from tracking, the latest visual-servo request and
the robot pose in odom. It decides

* which camera is active (fisheye for short range, RGBD for long range, with hysteresis and a minimum
  dwell time so it does not chatter),
* how the robot is driven: SERVO (the visual servo's (v, omega) is forwarded as following/cmd_request)
  or GOAL (a local goal in odom `follow_distance` short of the target, for the local planner),
* what to do when the target is lost: HOLD_GOAL (RGBD: keep the last goal for `hold_goal_time`),
  then SEARCH (zero forward speed, rotate toward the side where the target was last seen), GAVE_UP
  after `give_up_time`,
* and stops the base (zero request) with a reason when the target is not registered, the target
  information is stale or the servo command is missing.

It is an explicit state machine: `State` names the states, `_transition` picks this cycle's state from
the inputs (and records what it saw), one `_on_<state>` handler per state returns the Decision.
docs/hf_following.md draws the diagram. The node (`following_node`) and the in-process evaluation call
exactly this class.
"""
import collections
import enum
import math
from dataclasses import dataclass
from typing import Optional, Tuple

from hf_common import types as T
from hf_common.geometry import equidistant_ray, fit_velocity
from hf_common.params import Param, non_negative, one_of, positive, validate

ACTION_MODES = ('both', 'servo_only', 'planner_only')
CAMERAS = ('fisheye', 'rgbd')

SCHEMA = {
    'action_mode': Param('both', str, 'ablation: both | servo_only (w/o path planning) | planner_only '
                         '(w/o visual servo)', one_of(*ACTION_MODES)),
    'initial_camera': Param('fisheye', str, 'camera active at start', one_of(*CAMERAS)),
    'switch_to_rgbd_box_fraction': Param(0.45, float, 'fisheye -> rgbd when the target box height is below '
                                         'this fraction of the image height (paper: 45 %)', positive),
    'switch_to_fisheye_distance': Param(1.5, float, 'rgbd -> fisheye when the target is closer than this '
                                        '(m, from the RGBD camera; paper: 1.5 m)', positive),
    'switch_to_rgbd_min_distance': Param(2.0, float, 'fisheye -> rgbd also needs the target at least this '
                                         'far (m) when its position is known: hysteresis band', non_negative),
    'rgbd_hfov_deg': Param(70.0, float, 'RGBD horizontal field of view (robot.yaml)', positive),
    'rgbd_fov_margin_deg': Param(8.0, float, 'switch to rgbd only if the target bearing is this far inside '
                                 'the RGBD field of view; leave rgbd when it gets closer to the edge',
                                 non_negative),
    'rgbd_camera_x': Param(0.18, float, 'RGBD camera x in base_link (robot.yaml), for its distance'),
    'min_dwell_time': Param(1.0, float, 's a camera stays active before another switch', non_negative),
    'follow_distance': Param(1.2, float, 'm: local goal placed this far short of the target', positive),
    'goal_lead_time': Param(0.8, float, 's: the local goal leads the target by its estimated velocity times '
                            'this (0 = the paper: at the target position, follow_distance short)', non_negative),
    'velocity_window': Param(1.0, float, 's of target positions (odom, one per tracker frame) whose least-squares '
                             'line gives the target velocity (goal lead, servo feed-forward, search)', positive),
    'servo_feedforward': Param(1.0, float, 'servo mode: add this fraction of the target\'s speed away from the '
                               'robot (its odom velocity from the motion tracker, projected on the robot heading) to '
                               'the servo\'s forward speed, so a walking target is followed near the desired '
                               'distance instead of a proportional lag behind it (0 = the pure servo law)',
                               non_negative),
    'servo_feedforward_max_v': Param(1.5, float, 'm/s cap on the servo forward speed with the feed-forward',
                                     positive),
    'hold_goal_mode': Param('target', str, "what the held goal is when the target is lost on rgbd: 'target' = "
                            "the target's last known position (paper), extrapolated by its velocity for up to "
                            "hold_extrapolation s and hold_goal_distance short of it; 'last' = the last goal",
                            one_of('target', 'last')),
    'hold_extrapolation': Param(1.0, float, 's of target-velocity extrapolation of the held goal', non_negative),
    'hold_goal_distance': Param(0.5, float, 'm the held goal stays short of the last known target position',
                                non_negative),
    'hold_goal_time': Param(2.0, float, 's the last goal is kept when the target is lost on rgbd (paper: 2 s)',
                            non_negative),
    'lost_grace_time': Param(0.3, float, 's the last command is kept on fisheye before searching '
                             '(bridges single missed frames)', non_negative),
    'search_omega': Param(0.8, float, 'rad/s rotation while searching', positive),
    'search_camera': Param('fisheye', str, 'camera used while searching (the fisheye sees ~180 deg)',
                           one_of(*CAMERAS)),
    'lost_switch_immediately': Param(False, bool, 'target lost on rgbd: switch to search_camera at once (the goal '
                                     'is still held for hold_goal_time); False: only after the hold'),
    'give_up_time': Param(20.0, float, 's of searching after which the robot stops (GAVE_UP)', positive),
    'search_goto_last_seen': Param(True, bool, 'search beyond the paper: drive (through the local planner, '
                                   'around obstacles) to where the target was last seen when rotating cannot '
                                   'find it - after search_rotate_time of rotation, or at once when it was '
                                   'lost in front of the robot (occluded, not out of view); False = paper'),
    'search_rotate_time': Param(4.0, float, 's of rotation before driving to the last-seen position (about half '
                                'a turn at 0.8 rad/s: with the fisheye\'s ~140 deg horizontal view the robot has '
                                'looked all around)',
                                non_negative),
    'search_goto_time': Param(8.0, float, 's at most driving to the last-seen position before rotating again',
                              positive),
    'search_occluded_bearing_deg': Param(45.0, float, 'target lost within this bearing of the heading: it went '
                                         'behind something, drive to where it was last seen first',
                                         non_negative),
    'search_toward_prediction': Param(True, bool, 'beyond the paper: the search rotates toward where the target '
                                      'should be by now (its last odom position + velocity, extrapolated for up '
                                      'to search_extrapolation s) instead of toward the side it was last seen on '
                                      '(a brisk target that left the view behind the robot\'s shoulder is the '
                                      'short way round); the direction is kept for the whole rotation'),
    'search_goal_tolerance': Param(0.5, float, 'm: last-seen position reached, rotate again', positive),
    'search_extrapolation': Param(1.5, float, 's of target-velocity extrapolation of the last-seen position',
                                  non_negative),
    'servo_blocked_time': Param(0.0, float, 'beyond the paper: s the local planner may cut a servo request '
                                'below servo_blocked_ratio before the fisheye target becomes a local goal '
                                '(the planner then goes round the obstacle instead of braking in front of '
                                'it; 0 = off, the paper)', non_negative),
    'servo_blocked_ratio': Param(0.5, float, 'planner output / requested forward speed below this = blocked',
                                 lambda x: 0.0 < x <= 1.0, 'in (0, 1]'),
    'servo_blocked_min_v': Param(0.3, float, 'm/s, servo requests slower than this are never blocked',
                                 non_negative),
    'servo_fallback_time': Param(1.5, float, 's a blocked servo stays a local goal before it is tried again',
                                 positive),
    'trust_provisional': Param(False, bool, 'remember (last-seen position, velocity, side) a TRACKING target '
                               'whose association the tracker still checks (TargetState.provisional); False: '
                               'follow it but search from where the confirmed target was last seen'),
    'provisional_trust_time': Param(1.0, float, 's a provisional association may last before it is remembered '
                                    'anyway (an impostor is rejected within a few embedding frames; a check '
                                    'that cannot run, e.g. w/o torso and no face in view, must not freeze the '
                                    'memory)', non_negative),
    'target_timeout': Param(0.5, float, 's after which tracking/target is stale: stop', positive),
    'servo_timeout': Param(0.3, float, 's after which visual_servo/cmd_request is stale: stop', positive),
    'fisheye_focal_px': Param(262.0, float, 'fisheye equidistant focal (robot.yaml), for bearings and the '
                              'ground-plane fallback', positive),
    'fisheye_camera_height': Param(0.90, float, 'fisheye height above the floor (robot.yaml), ground-plane '
                                   'fallback', positive),
    'fisheye_camera_x': Param(0.20, float, 'fisheye x in base_link (robot.yaml)'),
}


@dataclass
class Decision:
    mode: int                                   # hf_common.types.F_* (FollowingState.mode)
    active_camera: str
    cmd_request: Optional[Tuple[float, float]]  # (v, omega) for following/cmd_request, or None
    local_goal: Optional[Tuple[float, float, float]]  # (x, y, yaw) in odom for following/local_goal, or None
    reason: str
    target_distance: float = T.NAN              # m in base_link, NaN when unknown
    camera_switched: bool = False

    @property
    def mode_name(self):
        return T.FOLLOW_MODE_NAMES[self.mode]


@dataclass
class ServoCommand:
    v: float
    omega: float
    stamp: float


class State(enum.Enum):
    """The controller's states, one handler each (FollowingController._HANDLERS); docs/hf_following.md draws
    the transitions. Decision.mode (FollowingState.mode) is the coarser mode that the node publishes."""
    WAITING = 'waiting'                # no, stale or badly stamped tracking/target: stop (F_IDLE)
    REGISTERING = 'registering'        # target not registered yet, or registering: stop (F_IDLE)
    FOLLOW_SERVO = 'follow_servo'      # fisheye (or servo_only): the visual servo's (v, omega) (F_SERVO)
    FOLLOW_GOAL = 'follow_goal'        # rgbd (or planner_only): a local goal short of the target (F_GOAL)
    SERVO_BLOCKED = 'servo_blocked'    # the planner keeps cutting the servo: a local goal instead (F_GOAL)
    SWITCH_CAMERA = 'switch_camera'    # switched camera this cycle: keep the last command or goal
    HOLD_GOAL = 'hold_goal'            # lost on rgbd: keep the last goal for hold_goal_time (F_HOLD_GOAL)
    LOST_GRACE = 'lost_grace'          # lost on fisheye for < lost_grace_time: keep the last command (F_SEARCH)
    SEARCH_ROTATE = 'search_rotate'    # rotate toward the side last seen (F_SEARCH)
    SEARCH_GOTO = 'search_goto'        # beyond the paper: drive to where the target was last seen (F_SEARCH)
    GAVE_UP = 'gave_up'                # lost longer than give_up_time: stop (F_GAVE_UP)


@dataclass
class _Cycle:
    """One control cycle's inputs and what the transition function derived from them for the handler."""
    now: float
    target: Optional[T.TargetInfo]
    servo: Optional[ServoCommand]
    odom_pose: Optional[Tuple[float, float, float]]
    target_odom_pose: Optional[Tuple[float, float, float]]
    cam: str                                    # the active camera (after a switch on losing the target)
    xy: Optional[Tuple[float, float]] = None    # tracked: the target in base_link at the pose of now
    age: float = 0.0                            # tracked: s since the target's image (capped)
    bearing: Optional[float] = None             # tracked: rad in base_link
    lost_for: float = 0.0                       # lost: s since last tracked
    side: int = T.SIDE_UNKNOWN                  # lost: side where the target was last seen
    switched: bool = False                      # lost: the camera was switched this cycle
    search_goal: Optional[Tuple[float, float, float]] = None   # SEARCH_GOTO: the goal (odom)
    reason: str = ''                            # WAITING: why


def _finite(*vals):
    return all(v is not None and math.isfinite(v) for v in vals)


def rebase_xy(xy, pose_then, pose_now):
    """(x, y) in base_link at the pose `pose_then` (odom x, y, yaw) -> base_link at `pose_now`."""
    c, s = math.cos(pose_then[2]), math.sin(pose_then[2])
    wx, wy = pose_then[0] + c * xy[0] - s * xy[1], pose_then[1] + s * xy[0] + c * xy[1]
    dx, dy = wx - pose_now[0], wy - pose_now[1]
    c, s = math.cos(pose_now[2]), math.sin(pose_now[2])
    return c * dx + s * dy, -s * dx + c * dy


def fisheye_ground_point(box, image_w, image_h, focal, cam_height, cam_x, cx=None, cy=None):
    """Target (x, y) in base_link from the foot point of its fisheye box (equidistant model, camera
    looking forward, horizontal). Returns None when the feet are not below the horizon."""
    if not T.box_valid(box) or focal <= 0:
        return None
    cx = image_w / 2.0 if cx is None else cx
    cy = image_h / 2.0 if cy is None else cy
    du, dv = box[0] + box[2] / 2.0 - cx, box[1] + box[3] - cy
    if math.hypot(du, dv) / focal >= math.pi / 2 - 1e-3:
        return None
    ray = equidistant_ray(du, dv, focal)      # optical: x right, y down, z forward
    if ray[1] <= 1e-3:                        # not below the horizon
        return None
    t = cam_height / ray[1]
    fwd, left = t * ray[2], -t * ray[0]
    return cam_x + fwd, left


class FollowingController:
    def __init__(self, config=None):
        self.cfg = validate(SCHEMA, dict(config or {}), where='FollowingController')
        self.reset()

    # ------------------------------------------------------------------ state
    def reset(self):
        self.active_camera = self.cfg['initial_camera']
        self.state = State.WAITING             # this cycle's state (update)
        self._last_switch = -math.inf
        self._last_seen_time = None          # last cycle with state TRACKING
        self._last_goal = None
        self._last_cmd = (0.0, 0.0)
        self._last_side = T.SIDE_UNKNOWN
        self._last_distance = T.NAN
        self._lost_camera = None             # active camera when the target was lost
        self._tgt_odom = None                # (t, x, y): the target's last odom position and when
        self._tgt_track = collections.deque()  # (stamp, x, y) samples within velocity_window
        self._tgt_vel = (0.0, 0.0)
        self._last_bearing = None            # rad, base_link bearing of the target when last tracked
        self._search = None                  # ('rotate' | 'goto', since, goal) while searching
        self._rotate_side = None             # search_toward_prediction: the side this search rotates to
        self._servo_request_v = None         # forward speed of the last servo request (None: not in servo)
        self._blocked_since = None           # first planner feedback that cut the servo request
        self._provisional_since = None       # first cycle of the current provisional association
        self._fallback_until = -math.inf     # servo replaced by a local goal until then

    @property
    def action_mode(self):
        return self.cfg['action_mode']

    def planner_feedback(self, now: float, v_out: float):
        """The local planner's output forward speed for the last request (cmd_vel). A servo request that
        the planner keeps cutting (an obstacle between the robot and the target, a corner) is blocked."""
        req = self._servo_request_v
        c = self.cfg
        if req is None or c['servo_blocked_time'] <= 0 or req < c['servo_blocked_min_v'] \
                or not _finite(now, v_out) or v_out >= c['servo_blocked_ratio'] * req:
            self._blocked_since = None
        elif self._blocked_since is None:
            self._blocked_since = now

    # ------------------------------------------------------------------ helpers
    def _switch(self, now, camera):
        if camera == self.active_camera:
            return False
        self.active_camera = camera
        self._last_switch = now
        return True

    def _dwell_ok(self, now):
        return now - self._last_switch >= self.cfg['min_dwell_time']

    def target_xy(self, target: T.TargetInfo):
        """(x, y) of the target in base_link, or None."""
        if target.position_valid:
            return float(target.position[0]), float(target.position[1])
        if target.camera == 'fisheye' and target.bbox is not None and target.image_height > 0:
            c = self.cfg
            return fisheye_ground_point(target.bbox, target.image_width, target.image_height,
                                        c['fisheye_focal_px'], c['fisheye_camera_height'],
                                        c['fisheye_camera_x'])
        return None

    def _bearing(self, target: T.TargetInfo, xy):
        if xy is not None:
            return math.atan2(xy[1], xy[0] - self.cfg['rgbd_camera_x'])
        if target.camera == 'fisheye' and T.box_valid(target.bbox) and target.image_width > 0:
            u = target.bbox[0] + target.bbox[2] / 2.0 - target.image_width / 2.0
            return -u / self.cfg['fisheye_focal_px']
        return None

    def _update_target_velocity(self, now, xy, odom_pose, stamp=None):
        """Target position in odom from (x, y) in base_link. With a time, adds one sample per measurement
        (`stamp`, the tracker frame's time; else `now`) and refits the target velocity (odom) as the
        least-squares slope over the last velocity_window s: a finite difference of successive frames turns
        5 cm of depth noise into 1 m/s, and a search goal extrapolated from it lands behind the next wall."""
        ox, oy, oyaw = odom_pose
        c, s = math.cos(oyaw), math.sin(oyaw)
        tx_o, ty_o = ox + c * xy[0] - s * xy[1], oy + s * xy[0] + c * xy[1]
        if now is None:
            return tx_o, ty_o
        t = stamp if stamp is not None and math.isfinite(stamp) else now
        tr = self._tgt_track
        if tr and t <= tr[-1][0] + 1e-3:
            return tx_o, ty_o                 # the same tracker frame again (the controller runs faster)
        if tr and (t - tr[-1][0] > 0.5 or math.hypot(tx_o - tr[-1][1], ty_o - tr[-1][2]) > 2.5 * (t - tr[-1][0]) + 0.5):
            tr.clear()                        # a gap or a jump (another track): start a new line
        tr.append((t, tx_o, ty_o))
        while tr and tr[0][0] < t - self.cfg['velocity_window']:
            tr.popleft()
        self._tgt_odom = (now, tx_o, ty_o)
        self._tgt_vel = (0.0, 0.0)
        if len(tr) >= 3 and tr[-1][0] - tr[0][0] >= 0.25:
            vx, vy = fit_velocity(tr)
            if math.hypot(vx, vy) <= 2.5:     # faster is not a walking person: noise
                self._tgt_vel = (vx, vy)
        return tx_o, ty_o

    def _servo_feedforward(self, xy, odom_pose):
        """Forward speed to add to the servo's: the target's speed away from the robot, along the heading."""
        k = self.cfg['servo_feedforward']
        if k <= 0 or xy is None or odom_pose is None or not _finite(*odom_pose):
            return 0.0
        d = math.hypot(xy[0], xy[1])
        if d < 1e-6:
            return 0.0
        c, s = math.cos(odom_pose[2]), math.sin(odom_pose[2])
        ux, uy = (c * xy[0] - s * xy[1]) / d, (s * xy[0] + c * xy[1]) / d   # robot -> target, odom
        radial = self._tgt_vel[0] * ux + self._tgt_vel[1] * uy
        return k * max(0.0, radial) * max(0.0, xy[0] / d)

    def _goal_from(self, xy, odom_pose, now=None, age=0.0):
        """Local goal in odom, follow_distance short of the target on the robot-target line (optionally
        led by the target's velocity, goal_lead_time; plus `age`, the time since the target's image: the
        target has walked on since)."""
        ox, oy, oyaw = odom_pose
        tx_o, ty_o = self._update_target_velocity(None, xy, odom_pose)   # position only: update() sampled it
        lead = self.cfg['goal_lead_time'] + age
        if lead > 0:
            tx_o += self._tgt_vel[0] * lead
            ty_o += self._tgt_vel[1] * lead
        dx, dy = tx_o - ox, ty_o - oy
        d = math.hypot(dx, dy)
        k = max(0.0, d - self.cfg['follow_distance']) / d if d > 1e-6 else 0.0
        return (ox + dx * k, oy + dy * k, math.atan2(dy, dx) if d > 1e-6 else oyaw)

    def _camera_rules(self, now, target, xy, bearing):
        """Camera switching while the target is tracked. Returns True if switched."""
        c = self.cfg
        half_fov = math.radians(c['rgbd_hfov_deg'] / 2.0)
        margin = math.radians(c['rgbd_fov_margin_deg'])
        if not self._dwell_ok(now):
            return False
        if self.active_camera == 'fisheye' and target.camera == 'fisheye':
            if not (T.box_valid(target.bbox) and target.image_height > 0):
                return False
            small = target.bbox[3] / float(target.image_height) < c['switch_to_rgbd_box_fraction']
            far_enough = True
            if xy is not None:
                far_enough = math.hypot(xy[0] - c['rgbd_camera_x'], xy[1]) >= c['switch_to_rgbd_min_distance']
            in_fov = bearing is not None and abs(bearing) < half_fov - margin
            if small and far_enough and in_fov:
                return self._switch(now, 'rgbd')
        elif self.active_camera == 'rgbd' and target.camera == 'rgbd':
            near = xy is not None and math.hypot(xy[0] - c['rgbd_camera_x'], xy[1]) < c['switch_to_fisheye_distance']
            edge = bearing is not None and abs(bearing) > half_fov - margin / 2.0
            if near or edge:
                return self._switch(now, 'fisheye')
        return False

    def _last_seen_position(self, now):
        """Where the target was last seen (odom), extrapolated by its velocity, or None."""
        if self._tgt_odom is None:
            return None
        k = min(max(0.0, now - self._tgt_odom[0]), self.cfg['search_extrapolation'])
        return self._tgt_odom[1] + self._tgt_vel[0] * k, self._tgt_odom[2] + self._tgt_vel[1] * k

    def _search_goal(self, now, odom_pose):
        """Search phases beyond the paper's rotation: rotate for search_rotate_time, then drive to the last-seen
        position (at once when the target vanished in front of the robot), then rotate again. Returns the local
        goal (odom) while driving, None while rotating."""
        c = self.cfg
        if not c['search_goto_last_seen'] or c['action_mode'] == 'servo_only' or odom_pose is None \
                or not _finite(*odom_pose):
            return None
        if self._search is None:
            occluded = self._last_bearing is not None and \
                abs(self._last_bearing) <= math.radians(c['search_occluded_bearing_deg'])
            self._search = ('rotate', now - (c['search_rotate_time'] if occluded else 0.0), None)
        phase, since, goal = self._search
        if phase == 'rotate' and now - since >= c['search_rotate_time']:
            p = self._last_seen_position(now)
            if p is None or math.hypot(p[0] - odom_pose[0], p[1] - odom_pose[1]) <= c['search_goal_tolerance']:
                self._search = ('rotate', now, None)     # nothing to drive to: keep rotating
                return None
            yaw = math.atan2(self._tgt_vel[1], self._tgt_vel[0]) if math.hypot(*self._tgt_vel) > 0.2 else \
                math.atan2(p[1] - odom_pose[1], p[0] - odom_pose[0])
            self._search = phase, since, goal = ('goto', now, (p[0], p[1], yaw))
            self._rotate_side = None         # the next rotation decides again from where the robot got to
        if phase == 'goto':
            if now - since > c['search_goto_time'] or \
                    math.hypot(goal[0] - odom_pose[0], goal[1] - odom_pose[1]) <= c['search_goal_tolerance']:
                self._search = ('rotate', now, None)
                return None
            return goal
        return None

    # ------------------------------------------------------------------ main
    def update(self, now: float, target: Optional[T.TargetInfo], servo_cmd=None,
               odom_pose: Optional[Tuple[float, float, float]] = None,
               target_odom_pose: Optional[Tuple[float, float, float]] = None) -> Decision:
        """One control cycle: the transition function picks this cycle's State, its handler decides.

        now: seconds (sim/ROS time); target: latest TargetInfo or None; servo_cmd: ServoCommand, a tuple
        (v, omega, stamp) or (v, omega) (taken as fresh), or None; odom_pose: (x, y, yaw) of base_link in
        odom, None when tf is missing; target_odom_pose: base_link in odom at target.stamp (the image's
        time), None = odom_pose. The target's position is in base_link as it was when the image was taken:
        turning at 1.5 rad/s with 0.15 s of perception latency, the pose of now would put it 13 deg off.
        """
        self._servo_request_v = None         # set again by FOLLOW_SERVO when this cycle's request is the servo's
        cyc = _Cycle(now, target, self._servo(now, servo_cmd), odom_pose, target_odom_pose, self.active_camera)
        self.state = self._transition(cyc)
        return self._HANDLERS[self.state](self, cyc)

    def _servo(self, now, servo_cmd):
        """The servo request as a ServoCommand, None when missing, invalid or older than servo_timeout."""
        if servo_cmd is None:
            return None
        if isinstance(servo_cmd, ServoCommand):
            servo = servo_cmd
        elif len(servo_cmd) == 3:
            servo = ServoCommand(*servo_cmd)
        else:
            servo = ServoCommand(servo_cmd[0], servo_cmd[1], now)
        if not _finite(servo.v, servo.omega, servo.stamp) or now - servo.stamp > self.cfg['servo_timeout']:
            return None
        return servo

    # ------------------------------------------------------------------ transitions
    def _transition(self, cyc) -> State:
        """This cycle's state (docs/hf_following.md draws the diagram). Checked in order: the target
        information (WAITING, REGISTERING), then tracked in the active camera (_tracked_state) or not
        (_lost_state). Records what the cycle saw (target memory, camera switches, search phase) on the way."""
        c, now, target = self.cfg, cyc.now, cyc.target
        if target is None:
            cyc.reason = 'no tracking/target received'
        elif not _finite(now, target.stamp):
            cyc.reason = 'invalid time stamp'
        elif now - target.stamp > c['target_timeout']:
            cyc.reason = 'tracking/target is stale (%.2f s old)' % (now - target.stamp)
        else:
            if target.state in (T.IDLE, T.REGISTERING):
                return State.REGISTERING
            if target.state == T.TRACKING and target.camera == cyc.cam:
                return self._tracked_state(cyc)
            return self._lost_state(cyc)
        return State.WAITING

    def _tracked_state(self, cyc) -> State:
        """The target is tracked in the active camera: remember it, then switch camera, servo or goal."""
        c = self.cfg
        self._observe(cyc)
        if self._camera_rules(cyc.now, cyc.target, cyc.xy, cyc.bearing):
            return State.SWITCH_CAMERA
        mode = c['action_mode']
        if mode == 'servo_only' or (mode == 'both' and cyc.cam == 'fisheye'):
            now = cyc.now
            blocked = self._blocked_since is not None and now - self._blocked_since >= c['servo_blocked_time']
            if mode == 'both' and cyc.xy is not None and self._odom_ok(cyc.odom_pose) \
                    and (now < self._fallback_until or blocked):
                return State.SERVO_BLOCKED
            return State.FOLLOW_SERVO
        return State.FOLLOW_GOAL

    def _lost_state(self, cyc) -> State:
        """The target is not tracked in the active camera: hold the goal, bridge a gap, search or give up."""
        c, now = self.cfg, cyc.now
        if self._last_seen_time is None:
            self._last_seen_time = now  # never seen since registration: start the search clock now
        cyc.lost_for = lost_for = now - self._last_seen_time
        cyc.side = cyc.target.last_seen_side if cyc.target.last_seen_side != T.SIDE_UNKNOWN else self._last_side
        if lost_for > c['give_up_time']:
            return State.GAVE_UP
        if self._lost_camera is None:
            self._lost_camera = cyc.cam
        if cyc.cam == 'rgbd' and c['lost_switch_immediately'] and cyc.cam != c['search_camera']:
            cyc.switched = self._switch(now, c['search_camera'])
            cyc.cam = self.active_camera
        if self._lost_camera == 'rgbd' and self._last_goal is not None and lost_for <= c['hold_goal_time'] \
                and c['action_mode'] != 'servo_only':
            return State.HOLD_GOAL
        if cyc.cam == 'fisheye' and lost_for <= c['lost_grace_time']:
            return State.LOST_GRACE
        if cyc.cam != c['search_camera'] and self._dwell_ok(now):
            cyc.switched = self._switch(now, c['search_camera'])
        self._last_goal = None
        cyc.search_goal = self._search_goal(now, cyc.odom_pose)
        return State.SEARCH_ROTATE if cyc.search_goal is None else State.SEARCH_GOTO

    @staticmethod
    def _odom_ok(odom_pose):
        return odom_pose is not None and _finite(*odom_pose)

    def _observe(self, cyc):
        """Target memory of a tracked cycle: position (rebased to the pose of now), bearing, side, distance,
        velocity. A provisional association (the tracker still checks its appearance) is followed but not
        remembered: if it was the interferer, the search must go to where the *target* was last seen."""
        c, now, target, odom_pose = self.cfg, cyc.now, cyc.target, cyc.odom_pose
        xy = self.target_xy(target)
        cyc.age = min(max(0.0, now - target.stamp), c['target_timeout'])
        tpose = cyc.target_odom_pose
        if xy is not None and tpose is not None and odom_pose is not None and _finite(*tpose) \
                and _finite(*odom_pose) and tuple(tpose) != tuple(odom_pose):   # same pose: keep xy bit-exact
            xy = rebase_xy(xy, tpose, odom_pose)
        cyc.xy = xy
        cyc.bearing = bearing = self._bearing(target, xy)
        if target.provisional:
            if self._provisional_since is None:
                self._provisional_since = now
        else:
            self._provisional_since = None
        remember = c['trust_provisional'] or not target.provisional or \
            now - self._provisional_since >= c['provisional_trust_time']
        if bearing is not None and remember:
            self._last_side = T.SIDE_LEFT if bearing > 0 else T.SIDE_RIGHT
        if target.last_seen_side != T.SIDE_UNKNOWN and remember:
            self._last_side = target.last_seen_side
        self._last_distance = math.hypot(*xy) if xy is not None else T.NAN
        self._last_seen_time = now
        self._lost_camera = None
        self._search = None
        self._rotate_side = None
        if remember:
            self._last_bearing = bearing
            if xy is not None and self._odom_ok(odom_pose):
                self._update_target_velocity(now, xy, odom_pose, target.stamp)

    # ------------------------------------------------------------------ state handlers
    def _stop(self, mode, reason):
        self._last_cmd = (0.0, 0.0)
        return Decision(mode, self.active_camera, (0.0, 0.0), None, reason, self._last_distance)

    def _on_waiting(self, cyc):
        return self._stop(T.F_IDLE, cyc.reason)

    def _on_registering(self, cyc):
        self._last_seen_time = None
        self._last_goal = None
        target = cyc.target
        why = 'registering the target' if target.state == T.REGISTERING else \
            ('target not registered' + (': ' + target.message if target.message else ''))
        return self._stop(T.F_IDLE, why)

    def _on_switch_camera(self, cyc):
        # the tracker needs a frame of the new camera: keep the last command (or goal) for this cycle
        held = self._last_goal is not None
        return Decision(T.F_HOLD_GOAL if held else T.F_SERVO, self.active_camera,
                        None if held else self._last_cmd, self._last_goal,
                        'switched camera %s -> %s' % (cyc.cam, self.active_camera),
                        self._last_distance, camera_switched=True)

    def _on_servo_blocked(self, cyc):
        # the planner kept cutting the servo (an obstacle between robot and target): a local goal instead,
        # for servo_fallback_time, so the planner goes round the obstacle
        now = cyc.now
        if now >= self._fallback_until:
            self._fallback_until = now + self.cfg['servo_fallback_time']
        self._blocked_since = None
        self._last_goal = self._goal_from(cyc.xy, cyc.odom_pose, now, cyc.age)
        return Decision(T.F_GOAL, cyc.cam, None, self._last_goal,
                        'servo blocked by obstacles: local goal on %s' % cyc.cam, self._last_distance)

    def _on_follow_servo(self, cyc):
        c, servo = self.cfg, cyc.servo
        self._last_goal = None
        if servo is None:
            return self._stop(T.F_SERVO, 'visual_servo/cmd_request missing or stale')
        v = servo.v
        if c['servo_feedforward'] > 0 and cyc.xy is not None and self._odom_ok(cyc.odom_pose):
            ff = self._servo_feedforward(cyc.xy, cyc.odom_pose)
            if ff > 0:
                v = min(v + ff, max(c['servo_feedforward_max_v'], v))
        self._last_cmd = (v, servo.omega)
        self._servo_request_v = v
        return Decision(T.F_SERVO, cyc.cam, self._last_cmd, None, 'servo on %s' % cyc.cam, self._last_distance)

    def _on_follow_goal(self, cyc):
        if cyc.xy is None:
            if cyc.odom_pose is not None and self._last_goal is not None:
                return Decision(T.F_HOLD_GOAL, cyc.cam, None, self._last_goal,
                                'target position unknown: keeping the last goal', self._last_distance)
            return self._stop(T.F_GOAL, 'target position unknown (no depth / ground point)')
        if not self._odom_ok(cyc.odom_pose):
            return self._stop(T.F_GOAL, 'no odom -> base_link transform')
        self._last_goal = self._goal_from(cyc.xy, cyc.odom_pose, cyc.now, cyc.age)
        return Decision(T.F_GOAL, cyc.cam, None, self._last_goal, 'local goal on %s' % cyc.cam,
                        self._last_distance)

    def _on_hold_goal(self, cyc):
        """The paper: lost on rgbd, the last known target position stays the local goal for hold_goal_time
        ('target': extrapolated by its velocity, hold_goal_distance short of it; 'last': the last goal)."""
        c, odom_pose, lost_for = self.cfg, cyc.odom_pose, cyc.lost_for
        goal = self._last_goal
        if c['hold_goal_mode'] == 'target' and self._tgt_odom is not None and odom_pose is not None:
            k = min(lost_for, c['hold_extrapolation'])
            tx = self._tgt_odom[1] + self._tgt_vel[0] * k
            ty = self._tgt_odom[2] + self._tgt_vel[1] * k
            dx, dy = tx - odom_pose[0], ty - odom_pose[1]
            dd = math.hypot(dx, dy)
            f = max(0.0, dd - c['hold_goal_distance']) / dd if dd > 1e-6 else 0.0
            goal = (odom_pose[0] + dx * f, odom_pose[1] + dy * f, math.atan2(dy, dx) if dd > 1e-6 else odom_pose[2])
        return Decision(T.F_HOLD_GOAL, cyc.cam, None, goal,
                        'target lost %.1f s: keeping the last goal' % lost_for, self._last_distance,
                        camera_switched=cyc.switched)

    def _on_lost_grace(self, cyc):
        return Decision(T.F_SEARCH, cyc.cam, self._last_cmd, None,
                        'target lost %.2f s: keeping the last command' % cyc.lost_for, self._last_distance)

    def _on_search_goto(self, cyc):
        return Decision(T.F_SEARCH, self.active_camera, None, cyc.search_goal,
                        'target lost %.1f s: driving to where it was last seen' % cyc.lost_for,
                        self._last_distance, camera_switched=cyc.switched)

    def _on_search_rotate(self, cyc):
        """The paper's search: no forward speed, rotate toward the side where the target was last seen."""
        side = self._predicted_side(cyc)
        w = self.cfg['search_omega'] * (1.0 if side == T.SIDE_LEFT else -1.0 if side == T.SIDE_RIGHT else 1.0)
        self._last_cmd = (0.0, w)
        state = cyc.target.state
        return Decision(T.F_SEARCH, self.active_camera, self._last_cmd, None,
                        'target lost %.1f s (%s): rotating %s' % (
                            cyc.lost_for, T.STATE_NAMES[state] if 0 <= state < 5 else '?',
                            'left' if w > 0 else 'right'), self._last_distance, camera_switched=cyc.switched)

    def _predicted_side(self, cyc):
        """The side to rotate to: toward the target's predicted position (search_toward_prediction, decided once
        per search and kept so the rotation does not reverse as the robot turns), else the side last seen."""
        if self._rotate_side is not None:
            return self._rotate_side
        side = cyc.side
        p = self._last_seen_position(cyc.now) if self.cfg['search_toward_prediction'] else None
        if p is not None and self._odom_ok(cyc.odom_pose):
            ox, oy, oyaw = cyc.odom_pose
            b = math.atan2(p[1] - oy, p[0] - ox) - oyaw
            b = math.atan2(math.sin(b), math.cos(b))
            if math.hypot(p[0] - ox, p[1] - oy) > 0.3 and abs(b) > math.radians(5.0):
                side = T.SIDE_LEFT if b > 0 else T.SIDE_RIGHT
            self._rotate_side = side
        return side

    def _on_gave_up(self, cyc):
        return self._stop(T.F_GAVE_UP, 'target lost for %.1f s: gave up' % cyc.lost_for)

    _HANDLERS = {
        State.WAITING: _on_waiting,
        State.REGISTERING: _on_registering,
        State.SWITCH_CAMERA: _on_switch_camera,
        State.SERVO_BLOCKED: _on_servo_blocked,
        State.FOLLOW_SERVO: _on_follow_servo,
        State.FOLLOW_GOAL: _on_follow_goal,
        State.HOLD_GOAL: _on_hold_goal,
        State.LOST_GRACE: _on_lost_grace,
        State.SEARCH_ROTATE: _on_search_rotate,
        State.SEARCH_GOTO: _on_search_goto,
        State.GAVE_UP: _on_gave_up,
    }
