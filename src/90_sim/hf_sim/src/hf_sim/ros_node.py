"""Thin ROS wrapper around hf_sim.simulation.Simulation: /clock, lockstep, sensors, ground truth."""
import math
import struct
import time

import numpy as np
import rospy
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, Pose, Quaternion, TransformStamped, Twist, Vector3
from hf_msgs.msg import Collision, PersonArray, SimPeople, SimPerson
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, PointCloud2, PointField
from std_msgs.msg import Bool, Header, String

from hf_common import convert
from hf_common.params import Param, non_negative, one_of, positive
from hf_common.ros_params import load_private_params
from hf_sim.robot import CommandGate
from hf_sim.scenario import SCENARIO_SCHEMA
from hf_sim.simulation import Simulation
from hf_sim.world import WorldError, load_world

NODE_SCHEMA = {
    'world': Param('office_a', str, 'world name (file in hf_sim/worlds) or path of a world YAML'),
    'seed': Param(0, int, 'seed of the trial (people, noise); same seed = same run'),
    'mode': Param('sensor', str, "'sensor' (PersonArrays from ground truth) or 'rendered' (images, depth, lidar)",
                  one_of('sensor', 'rendered')),
    'condition': Param('markers', str, "target behaviour after registration: 'markers' or 'courses'",
                       one_of('markers', 'courses')),
    'course': Param('', str, "course name for condition 'courses' ('' = by seed)"),
    'n_markers': Param(5, int, 'markers the target visits (condition markers)', lambda x: x >= 1),
    'time_limit': Param(240.0, float, 's of sim time after which the phase is done', positive),
    'registration_duration': Param(20.0, float, 's of the target\'s 360-degree turn', positive),
    'target_adapt': Param(True, bool, 'the target slows down / waits when the robot falls > 3 m behind or loses '
                          'sight of it (scenario target_adapt)'),
    # the walker's pace: the scenario's defaults (one source of truth with the evaluation)
    'target_speed_min': Param(SCENARIO_SCHEMA['target_speed_min'].default, float,
                              'm/s, slowest preferred walking speed of the target (scenario)', positive),
    'target_speed_max': Param(SCENARIO_SCHEMA['target_speed_max'].default, float,
                              'm/s, fastest preferred walking speed of the target (scenario)', positive),
    'n_interferers': Param(SCENARIO_SCHEMA['n_interferers'].default, int, 'people who cross / pass the target '
                           '(scenario n_interferers, 0-4)', lambda x: 0 <= x <= 4),
    'torso_similarity': Param(0.80, float, 'cosine between interferer and target clothing (sensor mode)',
                              lambda x: -1 <= x <= 1),
    'slip': Param(0.0, float, 'wheel-slip noise of the base (0 = odom exact)', non_negative),
    'robot_yaml': Param('', str, "robot description ('' = hf_bringup/config/robot.yaml)"),
    'lockstep': Param(True, bool, 'wait for the stack (cmd_vel, rendered: perception) after every step'),
    'lockstep_timeout': Param(2.0, float, 'wall s to wait for cmd_vel / perception before stepping anyway', positive),
    'wait_for_perception': Param(True, bool, 'rendered + lockstep: also wait for perception/<camera>/persons'),
    'wait_for_stack': Param(True, bool, 'lockstep: also wait for obstacles/points and tracking/<camera>/tracks '
                            'answering this step\'s lidar cloud / detections (once those topics have spoken), so the '
                            'stack never sees stale data because of CPU load'),
    'real_time_factor': Param(1.0, float, 'free-run pace (sim s per wall s); 0 = as fast as possible',
                              non_negative),
    'cmd_timeout': Param(0.5, float, 'sim s without cmd_vel after which the base brakes (the watchdog of real '
                         'bases: it stops with a dead planner)', positive),
    'cmd_source': Param('', str, "only cmd_vel from this node (caller id, e.g. /local_planner) drives the base; "
                        "others are ignored and reported in diagnostics ('' = any publisher)"),
    'exit_when_done': Param(False, bool, 'shut the node down 2 s (sim) after the phase becomes done'),
}


def stamp_of(t):
    """Exact ROS time of a sim time (rospy.Time.from_sec truncates, e.g. 0.3 s -> 0.299999999 s, which
    makes sim-time timers of other nodes miss their deadline for a whole step)."""
    ns = int(round(t * 1e9))
    return rospy.Time(ns // 1000000000, ns % 1000000000)


def _quat(yaw):
    return Quaternion(0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def _quat_from_matrix(R):
    w = math.sqrt(max(0.0, 1 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + R[0, 0] - R[1, 1] - R[2, 2])) / 2, R[2, 1] - R[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1 - R[0, 0] + R[1, 1] - R[2, 2])) / 2, R[0, 2] - R[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1 - R[0, 0] - R[1, 1] + R[2, 2])) / 2, R[1, 0] - R[0, 1])
    return Quaternion(x, y, z, w)


def cloud_msg(points, frame, stamp):
    """PointCloud2 with float32 x, y, z, intensity from an Nx4 array."""
    pts = np.ascontiguousarray(points, np.float32).reshape(-1, 4)
    msg = PointCloud2()
    msg.header = Header(stamp=stamp, frame_id=frame)
    msg.height, msg.width = 1, len(pts)
    msg.fields = [PointField(n, 4 * i, PointField.FLOAT32, 1) for i, n in enumerate(('x', 'y', 'z', 'intensity'))]
    msg.is_bigendian = False
    msg.point_step, msg.row_step = 16, 16 * len(pts)
    msg.is_dense = True
    msg.data = pts.tobytes()
    return msg


def image_msg(arr, encoding, frame, stamp):
    msg = Image()
    msg.header = Header(stamp=stamp, frame_id=frame)
    msg.height, msg.width = arr.shape[:2]
    msg.encoding = encoding
    msg.is_bigendian = 0
    msg.step = arr.strides[0]
    msg.data = np.ascontiguousarray(arr).tobytes()
    return msg


def camera_info_msg(cam, stamp):
    m = CameraInfo()
    m.header = Header(stamp=stamp, frame_id=cam.frame)
    m.width, m.height = cam.width, cam.height
    m.distortion_model = 'equidistant' if cam.model == 'equidistant' else 'plumb_bob'
    m.D = [0.0, 0.0, 0.0, 0.0] if cam.model == 'equidistant' else [0.0] * 5
    m.K = cam.K()
    m.R = [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0]
    m.P = [cam.fx, 0.0, cam.cx, 0.0, 0.0, cam.fy, cam.cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    return m


def sensor_mode_cloud(obs_points_map, T_map_lidar):
    """Sensor mode: a light stand-in for the Mid-360: the hits of the 2D scan, in the lidar's horizontal plane
    (z = 0 in the lidar frame; 0.55 m above the floor).

    Every point lies in the plane of the rays that hit it, so hf_obstacle_map's ray casting clears what it
    marked: once a person has walked on, the next scans' rays pass through the voxels the person occupied.
    (The earlier stand-in put the hits at 0.15, 0.5 and 0.9 m: a ray to a hit at 0.15 m only comes down to
    that height near its end, so the low and high voxels a person left near the robot were never traversed
    again and stayed occupied; the followed person left a wall of phantom obstacles along its path.)"""
    if not len(obs_points_map):
        return np.zeros((0, 4), np.float32)
    P = np.c_[obs_points_map, np.full(len(obs_points_map), T_map_lidar[2, 3])]
    inv_R = T_map_lidar[:3, :3].T
    local = (P - T_map_lidar[:3, 3]) @ inv_R.T
    return np.c_[local, np.full(len(local), 100.0)].astype(np.float32)


class SimNode:
    def __init__(self):
        self.p = load_private_params(NODE_SCHEMA)
        p = self.p
        try:
            world = load_world(p['world'])
        except WorldError as err:
            rospy.logfatal(str(err))
            raise rospy.ROSInitException(str(err))
        scenario = {'condition': p['condition'], 'course': p['course'], 'n_markers': p['n_markers'],
                    'time_limit': p['time_limit'], 'registration_duration': p['registration_duration'],
                    'target_adapt': p['target_adapt'], 'target_speed_min': p['target_speed_min'],
                    'target_speed_max': p['target_speed_max'], 'n_interferers': p['n_interferers']}
        try:
            self.sim = Simulation(world, seed=p['seed'], mode=p['mode'], scenario=scenario,
                                  robot_yaml=p['robot_yaml'] or None,
                                  params={'torso_similarity': p['torso_similarity'], 'slip': p['slip']})
        except (ValueError, KeyError, FileNotFoundError) as err:
            rospy.logfatal('hf_sim: %s' % err)
            raise rospy.ROSInitException(str(err))
        rospy.loginfo('hf_sim: world %s, seed %d, mode %s, %s%s, lockstep %s', world.name, p['seed'], p['mode'],
                      p['condition'], (' ' + self.sim.scenario.course_name) if self.sim.scenario.course_name else '',
                      p['lockstep'])
        self.clock_pub = rospy.Publisher('/clock', Clock, queue_size=50)
        self.odom_pub = rospy.Publisher('odom', Odometry, queue_size=50)
        self.gt_robot_pub = rospy.Publisher('sim/ground_truth/robot', Odometry, queue_size=50)
        self.gt_people_pub = rospy.Publisher('sim/ground_truth/people', SimPeople, queue_size=50)
        self.gt_coll_pub = rospy.Publisher('sim/ground_truth/collisions', Collision, queue_size=20)
        self.phase_pub = rospy.Publisher('sim/ground_truth/phase', String, queue_size=1, latch=True)
        self.diag_pub = rospy.Publisher('diagnostics', DiagnosticArray, queue_size=20)
        self.info_pubs = {'fisheye': rospy.Publisher('fisheye/camera_info', CameraInfo, queue_size=20),
                          'rgbd': rospy.Publisher('rgbd/rgb/camera_info', CameraInfo, queue_size=20)}
        self.lidar_pub = rospy.Publisher('lidar/points', PointCloud2, queue_size=20)
        if p['mode'] == 'sensor':
            self.persons_pubs = {c: rospy.Publisher('perception/%s/persons' % c, PersonArray, queue_size=5)
                                 for c in ('fisheye', 'rgbd')}
        else:
            self.image_pubs = {'fisheye': rospy.Publisher('fisheye/image_raw', Image, queue_size=20),
                               'rgbd': rospy.Publisher('rgbd/rgb/image_raw', Image, queue_size=20)}
            self.depth_pub = rospy.Publisher('rgbd/depth/image_raw', Image, queue_size=20)
            self.perc_stamp = {'fisheye': -1.0, 'rgbd': -1.0}
            for c in ('fisheye', 'rgbd'):
                rospy.Subscriber('perception/%s/persons' % c, PersonArray, self._on_persons, c, queue_size=5)
        self.tf = tf2_ros.TransformBroadcaster()
        self.static_tf = tf2_ros.StaticTransformBroadcaster()
        self.cmd = (0.0, 0.0)
        self.gate = CommandGate(p['cmd_timeout'], rospy.resolve_name(p['cmd_source']) if p['cmd_source'] else '')
        self.cmd_count = 0
        self.cmd_timeouts = 0           # times the base braked on its cmd_vel watchdog
        self._timed_out = False
        self._foreign_seen = {}
        self.cmd_wall = 0.0
        self.rejected = 0
        rospy.Subscriber('cmd_vel', Twist, self._on_cmd, queue_size=5)
        rospy.Subscriber('tracking/need_embeddings', Bool, self._on_need, queue_size=20)
        # Answers of the stack to this step's data (lockstep + wait_for_stack). A topic is waited for only after
        # its first message, so the simulator alone never waits.
        self.answer_stamp = {}
        if p['lockstep'] and p['wait_for_stack']:
            rospy.Subscriber('obstacles/points', PointCloud2, self._on_answer, 'obstacles', queue_size=5,
                             buff_size=2 ** 22)
            for c in ('fisheye', 'rgbd'):
                rospy.Subscriber('tracking/%s/tracks' % c, PersonArray, self._on_answer, 'tracks/' + c, queue_size=5)
        self.asked = {}
        self.last_phase = None
        self.timeouts = 0
        self.steps = 0
        self.wall0 = time.time()
        self._publish_static()

    # ------------------------------------------------------------------ callbacks
    def _on_cmd(self, msg):
        caller = (getattr(msg, '_connection_header', None) or {}).get('callerid', '')
        if not self.gate.offer(msg.linear.x, msg.angular.z, self.sim.t, caller):
            rospy.logwarn_throttle(2.0, 'hf_sim: cmd_vel from %s ignored (only %s drives the base)'
                                   % (caller, self.gate.source))
            return
        self.cmd = (msg.linear.x, msg.angular.z)
        self.cmd_count += 1
        self.cmd_wall = time.time()

    def _on_need(self, msg):
        self.sim.need_embeddings = bool(msg.data)

    def _on_answer(self, msg, key):
        self.answer_stamp[key] = max(self.answer_stamp.get(key, -1.0), msg.header.stamp.to_sec())

    def _on_persons(self, msg, cam):
        self.perc_stamp[cam] = max(self.perc_stamp[cam], msg.header.stamp.to_sec())

    # ------------------------------------------------------------------ publishing
    def _publish_static(self):
        now = rospy.Time(0)
        tfs = [self._tf_msg('map', 'odom', np.eye(4), now)]
        for cam in self.sim.cameras.values():
            tfs.append(self._tf_msg('base_link', cam.frame, cam.T_base_cam, now))
        tfs.append(self._tf_msg('base_link', self.sim.robot_cfg['sensors']['lidar']['frame'], self.sim.T_base_lidar, now))
        self.static_tf.sendTransform(tfs)

    @staticmethod
    def _tf_msg(parent, child, T, stamp):
        m = TransformStamped()
        m.header.stamp = stamp
        m.header.frame_id = parent
        m.child_frame_id = child
        m.transform.translation = Vector3(*[float(v) for v in T[:3, 3]])
        m.transform.rotation = _quat_from_matrix(T[:3, :3])
        return m

    def publish(self, obs):
        t = stamp_of(obs.t)
        gt = obs.truth
        # The planner's inputs of this step (odom + tf, and in sensor mode the lidar scan) go out BEFORE /clock:
        # the local planner's 20 Hz cycle fires on /clock, and with the scan published after it, the cycle at a
        # scan's time planned with the previous scan (0.1 s older; measured on closed_loop.test seed 1: the
        # cycle at t = 47.0 s used the 46.9 s scan). The in-process evaluation plans each step with that step's
        # scan.
        for ts, x, y, yaw, v, w in obs.odom_samples:
            st = stamp_of(ts)
            od = Odometry()
            od.header = Header(stamp=st, frame_id='odom')
            od.child_frame_id = 'base_link'
            od.pose.pose = Pose(Point(x, y, 0.0), _quat(yaw))
            od.twist.twist = Twist(Vector3(v, 0, 0), Vector3(0, 0, w))
            self.odom_pub.publish(od)
            tfm = TransformStamped()
            tfm.header = od.header
            tfm.child_frame_id = 'base_link'
            tfm.transform.translation = Vector3(x, y, 0.0)
            tfm.transform.rotation = _quat(yaw)
            self.tf.sendTransform(tfm)
        if self.p['mode'] == 'sensor' and obs.obstacle_points_new:
            self.asked['obstacles'] = t.to_sec()
            T_map_lidar = self.sim.T_map_base() @ self.sim.T_base_lidar
            # obstacle_points are in odom; with slip the map differs, but the stand-in cloud is built in map
            T_om = self.sim.T_odom_base() @ np.linalg.inv(self.sim.T_map_base())
            pm = (obs.obstacle_points - T_om[:2, 3]) @ T_om[:2, :2]
            self.lidar_pub.publish(cloud_msg(sensor_mode_cloud(pm, T_map_lidar),
                                             self.sim.robot_cfg['sensors']['lidar']['frame'], t))
        if self.p['mode'] != 'sensor' and obs.lidar_points is not None:
            self.lidar_pub.publish(cloud_msg(obs.lidar_points, self.sim.robot_cfg['sensors']['lidar']['frame'], t))
            self.asked['obstacles'] = t.to_sec()
        self.clock_pub.publish(Clock(clock=t))
        for k, (ts, x, y, yaw, v, w) in enumerate(obs.odom_samples):
            st = stamp_of(ts)
            tx, ty, tyaw = obs.truth_samples[k]
            g = Odometry()
            g.header = Header(stamp=st, frame_id='map')
            g.child_frame_id = 'base_link'
            g.pose.pose = Pose(Point(tx, ty, 0.0), _quat(tyaw))
            g.twist.twist = Twist(Vector3(v, 0, 0), Vector3(0, 0, w))
            self.gt_robot_pub.publish(g)
            sp = SimPeople()
            sp.header = Header(stamp=st, frame_id='map')
            for p in gt.people:
                sp.people.append(SimPerson(name=p['name'], role=p['role'],
                                           pose=Pose(Point(p['x'], p['y'], 0.0), _quat(p['yaw'])),
                                           twist=Twist(Vector3(p['vx'], p['vy'], 0), Vector3(0, 0, p['yaw_rate']))))
            self.gt_people_pub.publish(sp)
        for c in gt.collisions:
            self.gt_coll_pub.publish(Collision(header=Header(stamp=t, frame_id='map'), other=c['other'], kind=c['kind'],
                                               position=Point(c['position'][0], c['position'][1], 0.0)))
            rospy.logwarn('hf_sim: collision with %s %s at t=%.2f', c['kind'], c['other'], obs.t)
        if gt.phase != self.last_phase:
            self.phase_pub.publish(String(gt.phase))
            rospy.loginfo('hf_sim: phase %s at t=%.2f', gt.phase, obs.t)
            self.last_phase = gt.phase
        cams = list(obs.frames) if self.p['mode'] == 'sensor' else list(obs.images)
        for c in cams:
            self.info_pubs[c].publish(camera_info_msg(self.sim.cameras[c], t))
        if self.p['mode'] == 'sensor':
            for c, f in obs.frames.items():
                self.persons_pubs[c].publish(convert.frame_to_msg(f, Header(stamp=stamp_of(f.stamp), frame_id=f.frame_id)))
                self.asked['tracks/' + c] = stamp_of(f.stamp).to_sec()
        else:
            for c, img in obs.images.items():
                self.image_pubs[c].publish(image_msg(img['rgb'], 'rgb8', self.sim.cameras[c].frame, t))
                if 'depth' in img:
                    self.depth_pub.publish(image_msg(img['depth'], '32FC1', self.sim.cameras[c].frame, t))
        if self.steps % 20 == 0:
            self._diag(t)

    def _diag(self, stamp):
        wall = time.time() - self.wall0
        st = DiagnosticStatus(level=DiagnosticStatus.OK, name='hf_sim', message=self.last_phase or '')
        st.values = [KeyValue('sim_time', '%.2f' % self.sim.t), KeyValue('real_time_factor', '%.2f' % (self.sim.t / max(wall, 1e-6))),
                     KeyValue('lockstep_timeouts', str(self.timeouts)), KeyValue('rejected_cmd_vel', str(self.rejected)),
                     KeyValue('interferer_crossings', str(self.sim.crossings)),
                     KeyValue('cmd_vel_timeouts', str(self.cmd_timeouts))]
        problems = []
        if self.rejected:
            problems.append('%d cmd_vel rejected (non-finite or implausible)' % self.rejected)
        if self.gate.foreign:
            st.values.append(KeyValue('foreign_cmd_vel', ', '.join('%s: %d' % kv for kv in sorted(self.gate.foreign.items()))))
            # only publishers heard since the last report: a stray teleop that stopped is history
            new = sorted(k for k, n in self.gate.foreign.items() if n != self._foreign_seen.get(k))
            self._foreign_seen = dict(self.gate.foreign)
            if new:
                problems.append('cmd_vel from %s ignored (only %s drives the base)' % (', '.join(new), self.gate.source))
        if self.gate.timed_out(self.sim.t):
            problems.append('no cmd_vel for %.2f s (timeout %.2f s): base braking'
                            % (self.sim.t - self.gate.stamp, self.gate.timeout))
        if problems:
            st.level = DiagnosticStatus.WARN
            st.message = '%s: %s' % (self.last_phase or '', '; '.join(problems))
        self.diag_pub.publish(DiagnosticArray(header=Header(stamp=stamp), status=[st]))

    # ------------------------------------------------------------------ main loop
    def spin(self):
        p = self.p
        done_at = None
        while not rospy.is_shutdown():
            v, w = self.gate.command(self.sim.t)
            timed_out = self.gate.timed_out(self.sim.t)
            if timed_out and not self._timed_out:
                self.cmd_timeouts += 1
                rospy.logwarn('hf_sim: no cmd_vel for %.2f s: base braking', self.sim.t - self.gate.stamp)
            self._timed_out = timed_out
            t_wall = time.time()
            obs = self.sim.step(v, w)
            if obs.cmd_rejected:
                self.rejected += 1
                rospy.logwarn_throttle(2.0, 'hf_sim: rejected cmd_vel (%s): braking' % obs.cmd_rejected)
                self.gate.cmd = self.cmd = (0.0, 0.0)
            self.steps += 1
            published_at = time.time()        # just before /clock goes out: answers come after this
            self.publish(obs)
            if p['lockstep']:
                self._wait(published_at, obs)
            elif p['real_time_factor'] > 0:
                rest = self.sim.CONTROL_PERIOD / p['real_time_factor'] - (time.time() - t_wall)
                if rest > 0:
                    time.sleep(rest)
            if obs.truth.phase == 'done' and p['exit_when_done']:
                done_at = done_at or obs.t
                if obs.t - done_at > 2.0:
                    rospy.signal_shutdown('trial done')
        self.sim.close()

    def _wait(self, published_at, obs):
        """Until a cmd_vel arrived after this step was published (the stack's answer to this clock tick;
        commands that arrived while the step was computed answered the previous one) and, in rendered
        mode, the perception results for this step's images."""
        deadline = time.time() + self.p['lockstep_timeout']
        want = {}
        if self.p['mode'] == 'rendered' and self.p['wait_for_perception']:
            want = {c: obs.t for c in obs.images}
        while not rospy.is_shutdown():
            got_cmd = self.cmd_wall >= published_at
            got_perc = all(self.perc_stamp[c] >= s - 1e-6 for c, s in want.items())
            got_answers = all(self.answer_stamp[k] >= s - 1e-6 for k, s in self.asked.items()
                              if k in self.answer_stamp)
            if got_cmd and got_perc and got_answers:
                self.asked.clear()
                return
            if time.time() > deadline:
                self.timeouts += 1
                self.asked.clear()
                return
            time.sleep(0.001)


def main():
    rospy.init_node('hf_sim')
    try:
        node = SimNode()
    except rospy.ROSInitException:
        raise SystemExit(1)
    node.spin()
