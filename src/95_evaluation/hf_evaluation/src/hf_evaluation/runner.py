"""One closed-loop trial, in process and in lockstep: simulator -> tracker -> following controller ->
visual servo -> local planner -> simulator. No ROS; the cores are the same code the nodes wrap.

`run_trial(spec)` builds the real cores (`make_components`) unless components are injected (unit tests
use small fakes), runs the registration phase and the walking phase and returns the trial's metrics
(`hf_evaluation.metrics`) plus a trace for plots. It reads hf_sim's typed observations
(`hf_sim.simulation.Observation`, `GroundTruth`) and the cores' public interfaces only.
"""
import collections
import difflib
import functools
import math
import time
import traceback
from dataclasses import dataclass, field, replace
from typing import Optional

import numpy as np

from hf_common import types as T
from hf_common.bringup_paths import bringup_config
from hf_following.controller import FollowingController
from hf_evaluation import metrics as M
from hf_evaluation.paper import VARIANT_SWITCHES
from hf_sim.simulation import Observation

CONTROL_DT = 0.05
# s a frame with embeddings takes through the re-id models before the tracker sees it (the paper runs
# re-id at 8 fps on its robot). Modelled where the target decision waits for re-id: without the motion
# model (w/o motion) every frame goes through re-id, so a frame with embeddings is held this long and the
# camera's frames meanwhile are dropped (the paper's explanation of that variant's low speed). With the
# motion model re-id runs beside the tracker at the camera rate and is not delayed here. Overrides:
# 'reid_latency' (s), 'reid_latency_all' (true: delay every variant's embedding frames, one perception
# thread; costs Ours many targets because each check stalls the motion path).
REID_LATENCY = 0.125


# TrialSpec.overrides: the sections and keys an experiment may override (a misspelled key is an error,
# not an experiment that silently ran the defaults)
OVERRIDE_SECTIONS = ('scenario', 'sim', 'tracker', 'controller', 'servo', 'planner', 'robot_limits')
OVERRIDE_VALUES = ('reid_latency', 'reid_latency_all', 'exclude_target_radius')
ROBOT_LIMIT_KEYS = ('max_v', 'min_v', 'max_omega', 'max_acc', 'max_dec', 'max_alpha')


def check_overrides(overrides):
    """Raise ValueError for an unknown top-level key, a section that is not a JSON object, or an
    unknown robot limit; the keys inside the other sections are checked by their components' schemas."""
    if not isinstance(overrides, dict):
        raise ValueError('overrides must be a JSON object, got %r' % (overrides,))
    for key, val in overrides.items():
        if key in OVERRIDE_SECTIONS:
            if not isinstance(val, dict):
                raise ValueError('override %r must be a JSON object, got %r' % (key, val))
            if key == 'robot_limits':
                bad = [k for k in val if k not in ROBOT_LIMIT_KEYS]
                if bad:
                    raise ValueError('override robot_limits: unknown limit %r (known: %s)'
                                     % (bad[0], ', '.join(ROBOT_LIMIT_KEYS)))
        elif key not in OVERRIDE_VALUES:
            near = difflib.get_close_matches(key, OVERRIDE_SECTIONS + OVERRIDE_VALUES, n=1)
            raise ValueError('unknown override %r%s (known: %s)' % (
                key, ' - did you mean %r?' % near[0] if near else '', ', '.join(OVERRIDE_SECTIONS + OVERRIDE_VALUES)))
    return overrides


@dataclass
class TrialSpec:
    variant: str
    condition: str           # 'markers' | 'courses' | 'crowd' (CONDITION_SETTINGS)
    trial: int
    seed: int
    world: str
    mode: str = 'sensor'
    max_time: float = 240.0  # s of sim time (registration + walking), safety cap
    registration_time: float = 20.0   # s given to the tracker's registration (the sim's turn lasts 20 s)
    registration_start: float = 2.0   # s: the sim's target stands still this long before turning
    record_trace: bool = False
    overrides: dict = field(default_factory=dict)   # {'tracker': {...}, 'controller': {...}, ...}


def robot_yaml_path():
    return bringup_config('robot.yaml')


@functools.lru_cache(maxsize=None)
def robot_config():
    """hf_bringup/config/robot.yaml, read once per process (the simulator and the planner get the same path)."""
    from hf_sim.robot import load_robot_config
    return load_robot_config(robot_yaml_path())


def _load_yaml(name):
    import yaml
    with open(bringup_config(name)) as f:
        return yaml.safe_load(f) or {}


def camera_intrinsics(robot):
    """(fx, fy, cx, cy, width, height, model) per camera from robot.yaml."""
    s = robot['sensors']
    fe, rg = s['fisheye'], s['rgbd']
    f_rgbd = (rg['width'] / 2.0) / math.tan(math.radians(rg['hfov_deg']) / 2.0)
    return {
        'fisheye': (fe['focal_px'], fe['focal_px'], fe['width'] / 2.0, fe['height'] / 2.0,
                    fe['width'], fe['height'], 'equidistant'),
        'rgbd': (f_rgbd, f_rgbd, rg['width'] / 2.0, rg['height'] / 2.0, rg['width'], rg['height'], 'pinhole'),
    }


# condition -> hf_sim's scenario and Simulation params of its trials (an experiment's overrides come on top, the
# condition itself stays). crowd: the target walks the courses at a brisk pace (U(1.4, 1.8) m/s) and does not wait
# for the robot; three interferers in the roles of hf_sim.scenario.CROWD_ROLES: a look-alike (torso similarity 0.9,
# a height within 3 cm), a crosser between robot and target, a companion beside the target.
CONDITION_SETTINGS = {
    'markers': {'scenario': {'condition': 'markers'}},
    'courses': {'scenario': {'condition': 'courses'}},
    'crowd': {'scenario': {'condition': 'crowd', 'target_speed_min': 1.4, 'target_speed_max': 1.8,
                           'target_adapt': False, 'n_interferers': 3},
              'sim': {'torso_similarity': 0.9}},
}


def trial_scenario(spec):
    """hf_sim's scenario of the trial: its condition's settings, then the experiment's `scenario` overrides."""
    if spec.condition not in CONDITION_SETTINGS:
        raise ValueError('unknown condition %r (known: %s)' % (spec.condition, ', '.join(CONDITION_SETTINGS)))
    base = CONDITION_SETTINGS[spec.condition]['scenario']
    return dict(base, **dict(spec.overrides.get('scenario', {}), condition=base['condition']))


def trial_sim_params(spec):
    """hf_sim's Simulation params of the trial: its condition's, then the experiment's `sim` overrides."""
    return dict(CONDITION_SETTINGS[spec.condition].get('sim', {}), **spec.overrides.get('sim', {}))


@dataclass
class Components:
    sim: object
    tracker: object
    controller: FollowingController
    servo: object               # callable(target: TargetInfo, camera) -> (v, omega) or None
    planner: object             # callable(pose, vel, request, obstacles, now, people, obstacles_stamp) -> (v, omega, status)
    intrinsics: dict
    perception: object = None   # rendered mode: callable(images dict, camera_to_base, need_embeddings) -> frames


def make_components(spec: TrialSpec) -> Components:
    """The real cores: hf_sim, hf_tracking, hf_following, hf_visual_servo, hf_local_planner."""
    from hf_sim.simulation import Simulation
    from hf_sim.world import load_world
    from hf_tracking.target_tracker import TargetTracker
    from hf_visual_servo import servo_core
    from hf_local_planner import planner_core

    sw = VARIANT_SWITCHES[spec.variant]
    # spec.overrides were checked by run_trial (check_overrides), the entry point
    # what-if experiments on the platform: the simulated base and the planner get the same limits
    limits = {k: float(v) for k, v in spec.overrides.get('robot_limits', {}).items()}
    robot = robot_config()
    intr = camera_intrinsics(robot)
    world = load_world(spec.world)
    sim = Simulation(world, seed=spec.seed, mode=spec.mode, scenario=trial_scenario(spec),
                     robot_yaml=robot_yaml_path(), params=trial_sim_params(spec))
    if limits:
        sim.robot.lim = replace(sim.robot.lim, **limits)

    tcfg = dict(_load_yaml('hf_tracking.yaml').get('core', {}))
    tcfg.update(use_reid=sw['use_reid'], use_motion=sw['use_motion'], use_face=sw['use_face'],
                use_torso=sw['use_torso'])
    tcfg.update(spec.overrides.get('tracker', {}))
    tracker = TargetTracker(tcfg)

    ccfg = {k: v for k, v in _load_yaml('hf_following.yaml').items()
            if k not in ('rate', 'odom_frame', 'base_frame', 'tf_timeout')}
    ccfg['action_mode'] = sw['action_mode']
    if 'max_v' in limits:
        ccfg['servo_feedforward_max_v'] = limits['max_v']
    ccfg.update(spec.overrides.get('controller', {}))
    controller = FollowingController(ccfg)

    # The bringup YAML also holds the nodes' own keys (frames, tf, diagnostics); the in-process core takes
    # the keys it declares. The nodes validate the whole file strictly at start-up.
    servo_keys = set(servo_core.known_params())
    scfg = {k: v for k, v in _load_yaml('hf_visual_servo.yaml').items() if k in servo_keys}
    if 'max_v' in limits:        # the servo and its feed-forward may use a faster base's top speed
        scfg['max_v'] = limits['max_v']
    scfg.update(spec.overrides.get('servo', {}))
    vs = servo_core.VisualServo(scfg)

    def servo(target, camera, camera_to_base=None):
        fx, fy, cx, cy, w, h, model = intr[camera]
        b = target.bbox
        kw = {} if camera_to_base is None else {'camera_to_base': np.asarray(camera_to_base, float)}
        return vs.compute(float(b[0]), float(b[1]), float(b[2]), float(b[3]), int(target.image_width or w),
                          int(target.image_height or h), fx, fy, cx, cy, model, **kw)

    from hf_local_planner import robot_params
    planner_keys = planner_core.defaults()
    pcfg = robot_params(robot_yaml_path())
    pcfg.update({k: v for k, v in _load_yaml('hf_local_planner.yaml').items() if k in planner_keys})
    pcfg.update(limits)
    if sw['action_mode'] == 'servo_only':
        pcfg['mode'] = 'passthrough'
    pcfg.update(spec.overrides.get('planner', {}))
    pl = planner_core.Planner(pcfg)

    def planner(pose, vel, request, obstacles, now, people=None, obstacles_stamp=None):
        kind, val = request
        req = ('goal',) + tuple(float(x) for x in val) if kind == 'goal' else \
            ('velocity', float(val[0]), float(val[1]))
        if people is None:
            pl.set_people(None, now)
            return pl.plan(tuple(pose), tuple(vel), req, obstacles, now, obstacles_stamp=obstacles_stamp)
        return pl.plan(tuple(pose), tuple(vel), req, obstacles, now, people=people[1], people_stamp=people[0],
                       obstacles_stamp=obstacles_stamp)

    perception = make_perception(intr) if spec.mode == 'rendered' else None
    return Components(sim, tracker, controller, servo, planner, intr, perception)


def make_perception(intr, config=None):
    """Rendered mode: the real hf_perception pipeline on the simulator's images."""
    from hf_perception.camera import CameraModel
    from hf_perception.pipeline import PerceptionPipeline
    pipe = PerceptionPipeline(dict(config or {'threads': 1}))
    models = {}
    for cam, (fx, fy, cx, cy, w, h, model) in intr.items():
        models[cam] = CameraModel.from_info(w, h, [fx, 0, cx, 0, fy, cy, 0, 0, 1],
                                            [0, 0, 0, 0] if model == 'equidistant' else [0, 0, 0, 0, 0],
                                            'equidistant' if model == 'equidistant' else 'plumb_bob')
    frame_ids = {'fisheye': 'fisheye_optical_frame', 'rgbd': 'rgbd_optical_frame'}

    def perceive(images, camera_to_base, need_embeddings):
        frames = {}
        for cam, im in images.items():
            bgr = np.ascontiguousarray(np.asarray(im['rgb'])[..., ::-1])
            frames[cam] = pipe.process(bgr, stamp=float(im['stamp']), camera=cam,
                                       frame_id=frame_ids[cam], compute_embeddings=need_embeddings,
                                       depth_m=im.get('depth'), camera_model=models[cam],
                                       cam_to_base=np.asarray(camera_to_base[cam], float))
        return frames
    return perceive


def _odom_to_base(odom, xy_odom):
    """odom (x, y) -> base_link through the odometry pose (x, y, yaw)."""
    dx, dy = xy_odom[0] - odom[0], xy_odom[1] - odom[1]
    c, s = math.cos(odom[2]), math.sin(odom[2])
    return c * dx + s * dy, -s * dx + c * dy


def _to_map(robot_map, robot_odom, xy_base):
    """base_link (x, y) -> map, through the true robot pose (the odom drift does not matter for
    identifying who the stack follows)."""
    x, y, yaw = robot_map
    c, s = math.cos(yaw), math.sin(yaw)
    return x + c * xy_base[0] - s * xy_base[1], y + s * xy_base[0] + c * xy_base[1]


def _target_path_clearance(sim, rec):
    """Smallest distance from the target's true path to a static obstacle (m): where it is below the robot's
    footprint radius, the robot cannot physically follow the target's route."""
    world = sim.world
    if world is None or not rec.rows:
        return math.nan
    from hf_sim.geometry import clearance
    pts = np.array([(r['tx'], r['ty']) for r in rec.rows[::4]])
    return float(np.min(clearance(world, pts)))


def _reid_delay(frames, in_reid, now, latency):
    """Frames the tracker receives this step: a frame with embeddings is held for `latency` s (the re-id
    models are busy with it) and the same camera's frames meanwhile are dropped."""
    out = {}
    for cam, fr in frames.items():
        if fr is None:
            continue
        if cam in in_reid:
            release, held = in_reid[cam]
            if now + 1e-9 >= release:
                out[cam] = held
                del in_reid[cam]
            continue
        if fr.embeddings_computed:
            in_reid[cam] = (now + latency, fr)
            continue
        out[cam] = fr
    return out


def run_trial(spec: TrialSpec, components: Optional[Components] = None):
    t_wall = time.time()
    try:
        check_overrides(spec.overrides)
        comp = components or make_components(spec)
        out = _run(spec, comp)
        out['ok'] = True
    except Exception as err:  # one broken trial must not kill the whole evaluation: report it
        out = {'ok': False, 'error': '%s: %s' % (type(err).__name__, err), 'traceback': traceback.format_exc()}
    out.update(variant=spec.variant, condition=spec.condition, trial=spec.trial, seed=spec.seed, world=spec.world,
               wall_s=time.time() - t_wall)
    return out


def people_in_odom(frame, camera_to_base, odom_pose):
    """Nx2 odom positions of the people of one PersonFrame with a finite position (camera optical frame),
    as local_planner_node does with perception/<camera>/persons through tf."""
    pts = np.array([p.position for p in frame.persons if all(math.isfinite(c) for c in p.position)],
                   float).reshape(-1, 3)
    if not len(pts):
        return np.zeros((0, 2))
    T = np.asarray(camera_to_base, float)
    base = pts @ T[:3, :3].T + T[:3, 3]
    c, s = math.cos(odom_pose[2]), math.sin(odom_pose[2])
    return np.column_stack([odom_pose[0] + c * base[:, 0] - s * base[:, 1],
                            odom_pose[1] + s * base[:, 0] + c * base[:, 1]])


def fresh_people(people, now, timeout=0.5):
    """(oldest stamp, Nx2) of the cameras whose last frame is at most `timeout` old, or None."""
    sets = [(st, xy) for st, xy in people.values() if now - st <= timeout]
    if not sets:
        return None
    return min(st for st, _ in sets), np.concatenate([xy for _, xy in sets]).reshape(-1, 2)


def _run(spec, comp):
    return _Trial(spec, comp).run()


class _Trial:
    """One trial's closed loop, in lockstep: simulator step -> (perception) -> tracker -> controller -> planner
    -> simulator step; the metrics of the walking phase are recorded on the way."""

    def __init__(self, spec, comp):
        self.spec, self.comp = spec, comp
        self.sim, self.tracker, self.ctrl = comp.sim, comp.tracker, comp.controller
        ry = robot_config()
        self.rec = M.TrialRecorder(
            lidar_range_offset=M.lidar_range_offset(dict(ry['robot'], sensors=ry.get('sensors', {}))),
            lidar_xy=ry.get('sensors', {}).get('lidar', {}).get('xyz', [0.0, 0.0])[:2])
        self.trace = []
        self.v_cmd = self.w_cmd = 0.0
        self.reg_started = False
        self.reg_done = False
        self.info = None
        self.state_counts = {}
        self.interventions = 0
        self.steps = 0
        self.last_emb = -1e9
        self.reid_latency = float(spec.overrides.get('reid_latency', REID_LATENCY))
        # without the motion model the target decision waits for re-id (the variant's switch or an override)
        sync_reid = not spec.overrides.get('tracker', {}).get('use_motion', VARIANT_SWITCHES[spec.variant]['use_motion'])
        if not (sync_reid or spec.overrides.get('reid_latency_all', False)):
            self.reid_latency = 0.0
        self.in_reid = {}             # camera -> (time its frame leaves the re-id models, frame)
        self.odom_hist = collections.deque()   # (t, odom pose) of the last 2 s
        self.detected = {}            # camera -> (stamp, Nx2 detected people in odom) for the planner
        self.scan_stamp = 0.0         # time of the latest obstacle scan

    def run(self):
        spec, sim, ctrl = self.spec, self.sim, self.ctrl
        obs = sim.step(0.0, 0.0)
        while True:
            if not isinstance(obs, Observation):
                raise TypeError('the simulator returned %s, not an hf_sim Observation' % type(obs).__name__)
            self.steps += 1
            gt = obs.truth
            phase = gt.phase
            now = float(obs.t)
            if now > spec.max_time:
                raise RuntimeError('trial exceeded %.0f s of sim time in phase %s' % (spec.max_time, phase))
            if phase == 'done':
                break
            if phase == 'registration' and not self.reg_started and now >= spec.registration_start:
                self.tracker.start_registration(spec.registration_time, 100, 100, 'fisheye')
                self.reg_started = True
            active = ctrl.active_camera
            self.tracker.set_active_camera(active)
            c2b = obs.camera_to_base
            odom = tuple(float(x) for x in obs.odom[:3])       # x, y, yaw in odom
            odom_v = (float(obs.odom[3]), float(obs.odom[4]))    # v, omega
            self._track(odom, self._frames(obs, c2b, now), c2b, active, now)
            servo_cmd = self._servo_command(active, c2b, now)
            d = ctrl.update(now, self.info, servo_cmd, odom, self._target_pose(now, odom))
            if d.local_goal is not None:
                request = ('goal', d.local_goal)
            else:
                request = ('velocity', d.cmd_request if d.cmd_request is not None else (0.0, 0.0))
            if phase == 'registration':
                request = ('velocity', (0.0, 0.0))
            obstacles = self._obstacles(obs, odom)
            if obs.obstacle_points_new:
                self.scan_stamp = now     # the scan's time, as the lidar cloud's header says in ROS
            self.v_cmd, self.w_cmd, status = self.comp.planner(odom, odom_v, request, obstacles, now,
                                                               fresh_people(self.detected, now),
                                                               obstacles_stamp=self.scan_stamp)
            ctrl.planner_feedback(now, self.v_cmd)
            if status['intervened']:
                self.interventions += 1
            for c in gt.collisions:                                # every phase; a person walking into the
                self.rec.add_collision(now, c['other'], c['kind'], gt.robot_twist[0])
            if phase == 'walking':                                # stopped robot is counted apart
                self._record(now, gt, odom, odom_v, d, request, status)
            obs = sim.step(self.v_cmd, self.w_cmd)
        return self._metrics()

    def _frames(self, obs, c2b, now):
        """This step's PersonFrames per camera: the simulator's (sensor mode) or perception's on its images."""
        frames = obs.frames
        if self.comp.perception is not None:
            images = obs.images
            if images:
                # embeddings at most at the re-id module's rate (8 Hz), as the sensor-level mode does
                due = bool(self.tracker.need_embeddings) and now - self.last_emb >= 1.0 / 8.0 - 1e-6
                if due:
                    self.last_emb = now
                frames = self.comp.perception(images, c2b, due)
        return frames

    def _track(self, odom_now, frames, c2b, active, now):
        """The planner's people, the re-id delay, the tracker (self.info) and the registration's result."""
        tracker = self.tracker
        for cam, fr in frames.items():
            # the planner's people (perception/<camera>/persons in ROS), straight from perception: the
            # re-id delay below is the tracker's
            if fr is not None:
                self.detected[cam] = (float(fr.stamp), people_in_odom(fr, c2b[cam], odom_now))
        if self.reid_latency > 0:
            frames = _reid_delay(frames, self.in_reid, now, self.reid_latency)
        # every camera's frame goes to the tracker (the inactive camera keeps its tracks linked by bearing,
        # for the hand-over); the returned TargetInfo is always the active camera's
        # the pose the frames were taken at, as tracking_node looks up odom -> base_link at the frame's stamp
        # (the target's motion is kept in odom)
        tracker.set_odom_pose(odom_now)
        for cam in sorted(frames, key=lambda c: c == active):
            if frames[cam] is not None:
                self.info = tracker.update(frames[cam], np.asarray(c2b[cam], float))
        self.sim.need_embeddings = bool(tracker.need_embeddings)
        if self.reg_started and not self.reg_done:
            res = tracker.registration_result()       # hf_tracking's RegistrationResult, None while it runs
            if res is not None:
                if not res.success:
                    raise RuntimeError('registration failed: %s' % res.message)
                self.reg_done = True

    def _servo_command(self, active, c2b, now):
        info = self.info
        if info is not None and info.state == T.TRACKING and info.bbox is not None and info.camera == active:
            r = self.comp.servo(info, active, c2b.get(active))
            if r is not None:
                return (float(r[0]), float(r[1]), now)
        return None

    def _target_pose(self, now, odom):
        """As following_node does through tf: the odom pose when the target's frame was taken (the re-id delay)."""
        hist, info = self.odom_hist, self.info
        if odom is not None:
            hist.append((now, odom))
            while hist and hist[0][0] < now - 2.0:
                hist.popleft()
        if info is not None and hist and math.isfinite(info.stamp):
            return min(hist, key=lambda h: abs(h[0] - info.stamp))[1]
        return None

    def _obstacles(self, obs, odom):
        obstacles = np.asarray(obs.obstacle_points, float).reshape(-1, 2)
        excl = float(self.spec.overrides.get('exclude_target_radius', 0.0))
        info = self.info
        if excl > 0 and info is not None and info.state == T.TRACKING and odom is not None and len(obstacles):
            # experiment: the followed person is not an obstacle for the planner (points within excl of the
            # tracked target's position dropped), so goals short of the target are reachable
            txy = self.ctrl.target_xy(info)
            if txy is not None:
                c_, s_ = math.cos(odom[2]), math.sin(odom[2])
                to = (odom[0] + c_ * txy[0] - s_ * txy[1], odom[1] + s_ * txy[0] + c_ * txy[1])
                obstacles = obstacles[np.hypot(obstacles[:, 0] - to[0], obstacles[:, 1] - to[1]) > excl]
        return obstacles

    def _record(self, now, gt, odom, odom_v, d, request, status):
        """One walking-phase step for the metrics (and the trace)."""
        info = self.info
        rp = tuple(float(x) for x in gt.robot_pose)
        tgt = [p for p in gt.people if p['role'] == 'target']
        if not tgt:
            raise RuntimeError('ground truth has no target person')
        txy = (tgt[0]['x'], tgt[0]['y'])
        self.rec.person_radius = float(tgt[0]['radius'])       # the range is to the body's surface
        ixy = [(p['x'], p['y']) for p in gt.people if p['role'] == 'interferer']
        tracking = info is not None and info.state == T.TRACKING
        sxy = None
        if tracking:
            bxy = self.ctrl.target_xy(info)
            if bxy is not None:
                sxy = _to_map(rp, odom, bxy)
        speed = abs(float(gt.robot_twist[0]))          # the true base
        self.rec.add(now, rp[:2], rp[2], speed, txy, ixy, tracking, sxy, gt.min_obstacle_distance, 0)
        self.state_counts[d.mode_name] = self.state_counts.get(d.mode_name, 0) + 1
        if self.spec.record_trace:
            self.trace.append(dict(
                t=now, robot=rp, target=txy, interferers=ixy, estimate=sxy, mode=d.mode_name,
                camera=d.active_camera, state=T.STATE_NAMES[info.state] if info else 'none',
                face=info.face_similarity if info else math.nan,
                torso=info.torso_similarity if info else math.nan, v=self.v_cmd, w=self.w_cmd,
                planner=status['reason'],
                request=request[1] if request[0] == 'velocity' else None,
                goal=_to_map(rp, odom, _odom_to_base(odom, request[1]))
                if request[0] == 'goal' and odom is not None else None,
                nominal=tuple(status['nominal']), clearance=status['min_clearance'],
                why=d.reason, tracker=info.message if info else ''))

    def _metrics(self):
        rec = self.rec
        m = M.trial_metrics(rec)
        m['target_path_clearance'] = _target_path_clearance(self.sim, rec)
        m['mode_steps'] = self.state_counts
        m['planner_interventions'] = self.interventions
        m['steps'] = self.steps
        m['collision_log'] = rec.collision_log
        if self.spec.record_trace:
            m['trace'] = self.trace
        return m
