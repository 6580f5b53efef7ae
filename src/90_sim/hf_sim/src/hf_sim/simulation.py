"""The simulation loop (ROS-free): robot, people, sensors, ground truth; sensor-level or rendered.

    from hf_sim.world import load_world
    from hf_sim.simulation import Simulation
    sim = Simulation(load_world('office_a'), seed=3, mode='sensor', scenario={'condition': 'markers'})
    while sim.phase != 'done':
        obs = sim.step(v, omega)        # advances CONTROL_PERIOD (0.05 s)
"""
import logging
import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import numpy as np

from hf_common.params import Param, non_negative, positive, validate
from hf_sim import geometry
from hf_sim.appearance import EmbeddingModel, make_identities
from hf_sim.people import ROBOT_RADIUS, Crowd, RoutePlanner
from hf_sim.robot import CommandRejected, DiffDrive, Limits, load_robot_config, validate_command
from hf_sim.scenario import Scenario, scenario_config
from hf_sim.sensors import DetectorModel, PersonSensor, load_cameras, transform

log = logging.getLogger('hf_sim')

TICK = 0.01          # s, internal integration step of the base
CONTROL_PERIOD = 0.05

SIM_SCHEMA = {
    'slip': Param(0.0, float, 'wheel-slip noise (relative velocity error, OU process); 0 = odom exact', non_negative),
    'lidar_rays': Param(360, int, 'sensor mode: azimuth rays of the 2D obstacle scan', lambda x: x >= 8),
    'obstacle_range': Param(8.0, float, 'm, range of obstacle_points (what the obstacle map keeps)', positive),
    'obstacle_voxel': Param(0.05, float, 'm, grid obstacle_points are rounded to', positive),
    'embedding_rate': Param(8.0, float, 'Hz, max rate of frames with embeddings per camera (re-id rate)', positive),
    'torso_similarity': Param(0.80, float, 'cosine between interferer and target clothing', lambda x: -1 <= x <= 1),
    'detect_p_max': Param(0.97, float, 'detection probability of a fully visible person', lambda x: 0 <= x <= 1),
    'max_cmd_v': Param(5.0, float, 'm/s, |cmd_vel.linear.x| above this is rejected as implausible', positive),
    'max_cmd_omega': Param(10.0, float, 'rad/s, |cmd_vel.angular.z| above this is rejected', positive),
    'render_lidar': Param(True, bool, 'rendered mode: cast the Mid-360 pattern with mj_multiRay'),
    'render_cameras': Param(True, bool, 'rendered mode: render the two cameras'),
}


@dataclass
class GroundTruth:
    robot_pose: tuple                 # x, y, yaw in map
    robot_twist: tuple                # v, omega (base_link)
    people: List[dict]                # name, role, identity, x, y, yaw, vx, vy, height
    collisions: List[dict]            # new contacts this step: other, kind, position (x, y)
    phase: str
    min_obstacle_distance: float      # m, robot footprint -> nearest static obstacle (negative = penetration)
    nearest_obstacle: str
    in_contact: List[str]


@dataclass
class Observation:
    t: float
    frames: Dict[str, object]                     # camera -> PersonFrame (only cameras with a frame this step)
    obstacle_points: np.ndarray                   # Nx2 odom (latest scan)
    obstacle_points_new: bool                     # a new scan arrived this step
    odom: tuple                                   # x, y, yaw, v, omega (odom)
    odom_samples: List[tuple]                     # (t, x, y, yaw, v, omega) at 50 Hz within the step
    camera_to_base: Dict[str, np.ndarray]
    truth: GroundTruth
    cmd_rejected: Optional[str] = None
    truth_samples: List[tuple] = field(default_factory=list)  # true robot (x, y, yaw) in map at odom_samples times
    images: Dict[str, dict] = field(default_factory=dict)    # rendered: camera -> {rgb, depth?, stamp}
    lidar_points: Optional[np.ndarray] = None                  # rendered: Nx4 (x, y, z, intensity) livox_frame


class Simulation:
    CONTROL_PERIOD = CONTROL_PERIOD

    def __init__(self, world, seed=0, mode='sensor', scenario=None, robot_yaml=None, params=None):
        if mode not in ('sensor', 'rendered'):
            raise ValueError("mode must be 'sensor' or 'rendered', got %r" % (mode,))
        self.world = world
        self.seed = int(seed)
        self.mode = mode
        self.p = validate(SIM_SCHEMA, dict(params or {}), where='hf_sim')
        if isinstance(scenario, str):        # shorthand: the condition name
            scenario = {'condition': scenario}
        self.scn_cfg = scenario_config(scenario)
        self.robot_cfg = load_robot_config(robot_yaml)
        ss = np.random.SeedSequence(self.seed)
        r_scn, r_sens, r_robot, r_id = (np.random.default_rng(s) for s in ss.spawn(4))
        self.rng_sensor = r_sens
        self.planner = _planner_for(world)
        self.scenario = Scenario(self.scn_cfg, world, self.planner, r_scn)
        start = self.scenario.robot_start()
        self.robot = DiffDrive(Limits.from_config(self.robot_cfg), start, slip=self.p['slip'], rng=r_robot)
        self.robot_radius = float(self.robot_cfg['robot']['footprint_radius'])
        self.cameras = load_cameras(self.robot_cfg)
        ls = self.robot_cfg['sensors']['lidar']
        self.T_base_lidar = transform(ls['xyz'], ls['rpy'])
        self.lidar_rate = float(ls['rate'])
        self.people = self.scenario.make_people(start, self.scn_cfg['n_identities'])
        self.crowd = Crowd(world, self.planner, r_scn)
        self.crowd.people = self.people
        self.embedder = EmbeddingModel(torso_similarity=self.p['torso_similarity'])
        tid = self.people[0].identity
        pairs = [(tid, per.identity) for per in self.people[1:2]]
        # identities are seeded by the appearance pool, not the trial seed: participant k looks the same
        # in every trial (banks saved in one trial stay valid in the next)
        self.identities = make_identities(self.scn_cfg['n_identities'], 12345, self.embedder, pairs)
        self.sensor = PersonSensor(self.cameras, DetectorModel(p_max=self.p['detect_p_max']), self.embedder,
                                   self.identities, r_sens)
        self.need_embeddings = False
        # cameras simulated in sensor mode; a harness that only uses the active camera's frames may set
        # e.g. sim.cameras_enabled = {'fisheye'} to save time (rendered mode renders both regardless)
        self.cameras_enabled = set(self.cameras)
        self._tick = 0
        self._last_emb = {c: 0.0 for c in self.cameras}
        self._emb_tokens = {c: 1.0 for c in self.cameras}
        self._cmd = (0.0, 0.0)
        self._contacts = set()
        self._near_static = self._near_people = True
        self._obstacle_points = np.zeros((0, 2))
        self.phase = self.scenario.phase(0.0)
        self.crossings = 0
        self._side = None
        self.renderer = None
        if mode == 'rendered':
            from hf_sim.render import Renderer
            self.renderer = Renderer(world, self.people, self.robot_cfg, self.cameras, seed=self.seed,
                                     lidar=self.p['render_lidar'])

    # ------------------------------------------------------------------ helpers
    @property
    def t(self):
        return self._tick * TICK

    def camera_to_base(self):
        return {n: c.T_base_cam.copy() for n, c in self.cameras.items()}

    def T_map_base(self):
        x, y, yaw = self.robot.pose
        T = np.eye(4)
        c, s = math.cos(yaw), math.sin(yaw)
        T[:2, :2] = [[c, -s], [s, c]]
        T[:2, 3] = x, y
        return T

    def T_odom_base(self):
        x, y, yaw = self.robot.odom_pose
        T = np.eye(4)
        c, s = math.cos(yaw), math.sin(yaw)
        T[:2, :2] = [[c, -s], [s, c]]
        T[:2, 3] = x, y
        return T

    def _people_circles(self):
        return (np.array([p.pos for p in self.people]).reshape(-1, 2), np.array([p.radius for p in self.people]))

    def _crossed(self, k0, k1, rate):
        return math.floor(k1 * TICK * rate + 1e-9) > math.floor(k0 * TICK * rate + 1e-9)

    # ------------------------------------------------------------------ stepping
    def step(self, v=0.0, omega=0.0) -> Observation:
        """One control period: validate the command, move the people, drive the robot tick by tick (contacts),
        then the sensors that are due."""
        rejected = None
        try:
            self._cmd = validate_command(v, omega, self.p['max_cmd_v'], self.p['max_cmd_omega'])
        except CommandRejected as err:
            rejected = str(err)
            log.warning('%s: braking instead', rejected)
            self._cmd = (0.0, 0.0)
        k0 = self._tick
        # people move once per control period (their dynamics are slow); the target first adapts its
        # pace to the robot (scenario target_adapt)
        self.scenario.adapt_target(self, self.t, CONTROL_PERIOD)
        self.crowd.step(self, self.t, CONTROL_PERIOD, self.robot.pose[:2])
        self.scenario.update(self, self.t + CONTROL_PERIOD)
        new_contacts, odom_samples, truth_samples = self._drive()
        t = self.t
        self._count_crossings()
        self.phase = self.scenario.phase(t)
        Tmb = self.T_map_base()
        frames, images = self._cameras(k0, t, Tmb)
        lidar = None
        lidar_due = self._crossed(k0, self._tick, self.lidar_rate)
        if lidar_due:
            self._obstacle_points = self._scan(Tmb)
            if self.mode == 'rendered' and self.p['render_lidar']:
                lidar = self.renderer.render_lidar(Tmb @ self.T_base_lidar, self.people)
        truth = self._truth(new_contacts)
        ox, oy, oyaw = self.robot.odom_pose
        return Observation(t=t, frames=frames, obstacle_points=self._obstacle_points, obstacle_points_new=lidar_due,
                           odom=(ox, oy, oyaw, self.robot.v, self.robot.omega), odom_samples=odom_samples,
                           camera_to_base=self.camera_to_base(), truth=truth, cmd_rejected=rejected,
                           truth_samples=truth_samples,
                           images=images, lidar_points=lidar)

    def _drive(self):
        """The robot's ticks of one control period with the current command; returns (new contacts, odom
        samples, true poses) (samples every 2 ticks)."""
        n_ticks = int(round(CONTROL_PERIOD / TICK))
        new_contacts, odom_samples, truth_samples = [], [], []
        pc, pr = self._people_circles()
        # contacts are only possible this step when something is within reach (cheap pre-check)
        xy0 = np.array(self.robot.pose[:2])
        reach = self.robot_radius + self.robot.lim.max_v * CONTROL_PERIOD + 0.05
        self._near_static = (geometry.clearance(self.world, xy0[None])[0] < reach) or bool(self._contacts)
        self._near_people = bool(len(pc)) and (
            float((np.hypot(pc[:, 0] - xy0[0], pc[:, 1] - xy0[1]) - pr).min()) < reach or bool(self._contacts))
        near = self._near_static or self._near_people
        for _ in range(n_ticks):
            vv, ww, new_pose = self.robot.propose(self._cmd[0], self._cmd[1], TICK)
            contacts = self._contacts_at(new_pose[:2], pc, pr) if near else []
            blocked = bool(contacts)
            self.robot.apply(vv, ww, new_pose, TICK, blocked=blocked)
            self._tick += 1
            for c in contacts:
                if c['other'] not in self._contacts:
                    new_contacts.append(c)
            # a contact lasts until the robot is 3 cm clear of that object again (no repeated events
            # while it creeps along / pushes against it)
            still = {c['other'] for c in self._contacts_at(self.robot.pose[:2], pc, pr, margin=0.03)} if near else set()
            self._contacts = {c['other'] for c in contacts} | (self._contacts & still)
            if self._tick % 2 == 0:
                ox, oy, oyaw = self.robot.odom_pose
                odom_samples.append((self.t, ox, oy, oyaw, self.robot.v, self.robot.omega))
                truth_samples.append(self.robot.pose)
        return new_contacts, odom_samples, truth_samples

    def _cameras(self, k0, t, Tmb):
        """(PersonFrames, images) of the cameras due since tick k0: sensor mode simulates the detections
        (embeddings at most at embedding_rate per camera), rendered mode renders the images."""
        frames, images = {}, {}
        cams_due = [n for n, c in self.cameras.items() if self._crossed(k0, self._tick, c.rate)]
        if not cams_due:
            return frames, images
        if self.mode == 'sensor':
            cams_due = [n for n in cams_due if n in self.cameras_enabled]
            emb = {}
            for n in cams_due:
                # token bucket per camera: on average at most embedding_rate frames/s carry embeddings
                tok = min(1.5, self._emb_tokens[n] + (t - self._last_emb[n]) * self.p['embedding_rate'])
                self._last_emb[n] = t
                emb[n] = bool(self.need_embeddings) and tok >= 1.0 - 1e-9
                self._emb_tokens[n] = tok - 1.0 if emb[n] else tok
            with_emb = [n for n in cams_due if emb[n]]
            without = [n for n in cams_due if not emb[n]]
            if with_emb:
                frames.update(self.sensor.observe(self.world, with_emb, t, Tmb, self.people, None, True))
            if without:
                frames.update(self.sensor.observe(self.world, without, t, Tmb, self.people, None, False))
        elif self.p['render_cameras']:
            images = self.renderer.render_cameras(Tmb, self.people, cams_due, t)
        return frames, images

    def _contacts_at(self, xy, pc, pr, margin=0.0):
        out = []
        r = self.robot_radius + margin
        name, clr = geometry.nearest_obstacle(self.world, xy, within=r + 0.05) if self._near_static else (None, np.inf)
        if clr < r:
            out.append({'other': name, 'kind': 'obstacle', 'position': tuple(xy)})
        if len(pc) and self._near_people:
            d = np.hypot(pc[:, 0] - xy[0], pc[:, 1] - xy[1]) - pr - r
            for k in np.nonzero(d < 0)[0]:
                p = self.people[k]
                u = (p.pos - np.asarray(xy)) / (np.linalg.norm(p.pos - np.asarray(xy)) + 1e-9)
                out.append({'other': p.name, 'kind': 'person', 'position': tuple(np.asarray(xy) + u * r)})
        return out

    def _scan(self, Tmb):
        """What hf_obstacle_map would publish: lidar hits (obstacles + people) on the floor, in odom."""
        T_map_lidar = Tmb @ self.T_base_lidar
        o = T_map_lidar[:2, 3]
        n = self.p['lidar_rays']
        rng, d = geometry.raycast_fan(self.world, o, self.robot.yaw - math.pi, n, self.p['obstacle_range'],
                                      self._people_circles())
        hit = np.isfinite(rng)
        pts_map = o[None] + d[hit] * rng[hit, None]
        # map -> odom (differs from identity only with wheel slip)
        T = self.T_odom_base() @ rigid_inverse(Tmb)
        pts = pts_map @ T[:2, :2].T + T[:2, 3]
        vox = self.p['obstacle_voxel']
        q = np.round(pts / vox).astype(np.int64)
        key = np.unique(q[:, 0] * 1000003 + q[:, 1])
        qx = np.round(key / 1000003.0).astype(np.int64)
        return np.stack([qx, key - qx * 1000003], 1).astype(float) * vox

    def _count_crossings(self):
        if len(self.people) < 2 or self.phase != 'walking':
            self._side = None
            return
        r = np.array(self.robot.pose[:2])
        t = self.people[0].pos
        i = self.people[1].pos
        d = t - r
        L = np.linalg.norm(d)
        if L < 1e-6:
            return
        u = d / L
        s = float(np.cross(u, i - r))
        along = float(np.dot(i - r, u))
        side = 1 if s > 0 else -1
        if self._side is not None and side != self._side and 0 < along < L:
            self.crossings += 1
        self._side = side

    def _truth(self, new_contacts):
        x, y, yaw = self.robot.pose
        clr = geometry.clearance(self.world, np.array([[x, y]]))[0] - self.robot_radius
        name = geometry.nearest_obstacle(self.world, (x, y))[0] if clr < 1.0 else ''
        people = [{'name': p.name, 'role': p.role, 'identity': p.identity, 'x': float(p.pos[0]),
                   'y': float(p.pos[1]), 'yaw': float(p.yaw), 'vx': float(p.vel[0]), 'vy': float(p.vel[1]),
                   'yaw_rate': float(p.yaw_rate), 'height': p.height, 'radius': float(p.radius)} for p in self.people]
        return GroundTruth(robot_pose=(x, y, yaw), robot_twist=(self.robot.v, self.robot.omega), people=people,
                           collisions=new_contacts, phase=self.phase, min_obstacle_distance=float(clr),
                           nearest_obstacle=name or '', in_contact=sorted(self._contacts))

    def close(self):
        if self.renderer is not None:
            self.renderer.close()
            self.renderer = None


def rigid_inverse(T):
    out = np.eye(4)
    R = T[:3, :3]
    out[:3, :3] = R.T
    out[:3, 3] = -R.T @ T[:3, 3]
    return out


_PLANNERS = {}


def _planner_for(world):
    key = (world.path, world.name, len(world.obstacles))
    if key not in _PLANNERS:
        _PLANNERS[key] = RoutePlanner(world)
    return _PLANNERS[key]
