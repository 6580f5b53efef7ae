#!/usr/bin/env python3
"""System-level fault injection on the simulator (issue 26): the logic of tests/faults/run.sh and soak.sh.

One case = its own ROS master on a free port (localhost only), the simulator running free at real time on the
wall clock (sensor mode, no lockstep: a lockstepped clock would freeze with a dead node and hide the fault),
the whole stack with every node in its own roslaunch (so one node can be killed and restarted), fault relays
between the simulator's topics and the stack's (relay_node.py), the target registered through the
tracking/register action, following, one fault injected at a seeded moment, measurements from the simulator's
ground truth and the stack's own claims (/diagnostics, local_planner/status, tracking/target,
following/state), teardown of every process group. The cases are the table CASES below; docs/reliability.md
holds the results and the definitions of the columns.

    python3 tests/faults/faults.py [--case NAME[,NAME]] [--subset ci] [--seed N] [--json FILE]
    python3 tests/faults/faults.py --one NAME --seed N --json FILE     (one case in this process; internal)
"""
import argparse
import json
import math
import os
import random
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

# ----------------------------------------------------------------------------------------------- limits
# The staleness limits and the robot's limits the cases are judged against, read from the stack's own
# configuration (one source of truth): hf_bringup/config/{hf_local_planner,hf_following,hf_sim,robot}.yaml.
STOP_MARGIN = 0.3          # s after the staleness limit: the robot must be commanded to stop (issue 26)
RAMP_SLACK = 0.10          # s: two 20 Hz control cycles of latency on a max_dec ramp to a zero command
STILL_SPEED = 0.03         # m/s: the robot counts as standing
ACC_TOL = 1.10             # measured acceleration may exceed the limit by 10 % (finite differences of 10 ms samples)


def _load_yaml(name):
    import yaml
    with open(os.path.join(ROOT, 'src/99_bringup/hf_bringup/config', name)) as f:
        return yaml.safe_load(f)


def limits():
    robot = _load_yaml('robot.yaml')['robot']['limits']
    lp = _load_yaml('hf_local_planner.yaml')
    fo = _load_yaml('hf_following.yaml')
    sim = _load_yaml('hf_sim.yaml')
    return dict(max_v=robot['max_v'], min_v=robot['min_v'], max_acc=robot['max_acc'], max_dec=robot['max_dec'],
                obstacle_timeout=lp['obstacle_timeout'], odom_timeout=lp['odom_timeout'],
                request_timeout=lp['request_timeout'], target_timeout=fo['target_timeout'],
                cmd_timeout=sim['cmd_timeout'])


# ----------------------------------------------------------------------------------------------- cases
class Case:
    """kind: 'stop'  - an input safety depends on goes stale: stopped within STOP_MARGIN of `limit`
                       (a key of limits()) after the last good message, standing while it lasts;
             'hold'  - a following input is lost: the robot searches or holds (following/state search,
                       hold_goal, idle or gave_up, or the planner braking on a stale request), never faster
                       than its limits;
             'keep'  - a degraded input the stack must absorb: it keeps following (moving during the fault);
             'safe'  - the stack may stop or keep going, but safely (limits, no collision, no node dies).
    relay: topics routed through the fault relay ('name:type'); inject / clear: what the harness does;
    reasons: words one of which a /diagnostics status (level >= WARN) or a PlannerStatus / TargetState /
    FollowingState reason must contain during the fault; reasons_from: /diagnostics status names (regular
    expressions) each of which must report one of them; restart: component killed (SIGKILL) and relaunched."""

    def __init__(self, name, fault, expected, kind, relay=(), inject=(), clear=(), limit=None, reasons=(),
                 restart=None, duration=4.0, prepare=None, ci=False, soak=True, check=None, last_topic=None,
                 flood=False, start_relay='', need_recovery=True, reasons_from=()):
        self.name, self.fault, self.expected, self.kind = name, fault, expected, kind
        self.relay, self.inject, self.clear = list(relay), list(inject), list(clear)
        self.limit, self.reasons, self.restart, self.duration = limit, list(reasons), restart, duration
        self.prepare, self.ci, self.soak, self.check = prepare, ci, soak, check
        self.last_topic, self.flood, self.start_relay = last_topic, flood, start_relay
        self.need_recovery = need_recovery
        self.reasons_from = list(reasons_from)   # each of these /diagnostics status names must report a reason


LIDAR = 'lidar/points:sensor_msgs/PointCloud2'
ODOM = 'odom:nav_msgs/Odometry'
TF = 'tf:tf2_msgs/TFMessage'
TF_STATIC = 'tf_static:tf2_msgs/TFMessage'
CLOCK = 'clock:rosgraph_msgs/Clock'
FISH = 'perception/fisheye/persons:hf_msgs/PersonArray'
RGBD = 'perception/rgbd/persons:hf_msgs/PersonArray'
FISH_INFO = 'fisheye/camera_info:sensor_msgs/CameraInfo'
RGBD_INFO = 'rgbd/rgb/camera_info:sensor_msgs/CameraInfo'


def m(topic, mode, **kw):
    return dict(topic=topic.split(':')[0], mode=mode, **kw)


CASES = [
    Case('lidar_silent', 'lidar/points stops', 'stop <= 0.3 s after obstacle_timeout; resumes', 'stop',
         relay=[LIDAR], inject=[m(LIDAR, 'drop')], clear=[m(LIDAR, 'pass')], limit='obstacle_timeout',
         reasons=['obstacle data stale', 'no accepted cloud'], ci=True),
    Case('lidar_half_rate', 'lidar/points at 5 Hz (every other cloud)', 'keeps following (0.2 s gaps < 0.5 s); '
         'the rate drop reported', 'keep', relay=[LIDAR], inject=[m(LIDAR, 'half')], clear=[m(LIDAR, 'pass')],
         duration=6.0, reasons=[r'lidar/points at [0-9.]+ Hz, expected [0-9.]+ Hz'],
         reasons_from=['obstacle map', 'hf_local_planner']),
    Case('lidar_nan_points', 'lidar clouds + 1000 NaN points', 'NaN points dropped; keeps following', 'keep',
         relay=[LIDAR], inject=[m(LIDAR, 'nan_points')], clear=[m(LIDAR, 'pass')],
         reasons=['non-finite [1-9][0-9]*']),
    Case('lidar_huge_points', 'lidar clouds + 1000 points at 1e6 m', 'far points dropped; keeps following',
         'keep', relay=[LIDAR], inject=[m(LIDAR, 'huge_points')], clear=[m(LIDAR, 'pass')],
         reasons=['out of range [1-9][0-9]*']),
    Case('fisheye_silent', 'perception/fisheye/persons stops', 'follows on the RGBD camera or searches/holds; '
         'resumes', 'hold', relay=[FISH], inject=[m(FISH, 'drop')], clear=[m(FISH, 'pass')],
         reasons=['no frames from fisheye']),
    Case('rgbd_silent', 'perception/rgbd/persons stops', 'follows on the fisheye or searches/holds; resumes',
         'hold', relay=[RGBD], inject=[m(RGBD, 'drop')], clear=[m(RGBD, 'pass')],
         reasons=['no frames from rgbd']),
    Case('depth_all_nan', 'RGBD detections with NaN 3-D positions (all-NaN depth)', 'no NaN reaches a command; '
         'fisheye or hold; resumes', 'hold', relay=[RGBD], inject=[m(RGBD, 'nan_position')],
         clear=[m(RGBD, 'pass')], reasons=['rgbd: none of .* 3-D position']),
    Case('camera_info_missing', 'no camera_info at all (both cameras, from the start)', 'servo cannot run: '
         'reported; no crash; follows by local goals or holds', 'safe', relay=[FISH_INFO, RGBD_INFO],
         start_relay=json.dumps(m(FISH_INFO, 'drop')) + ';' + json.dumps(m(RGBD_INFO, 'drop')),
         inject=[], clear=[m(FISH_INFO, 'pass'), m(RGBD_INFO, 'pass')], reasons=['no camera_info'],
         soak=False),
    Case('camera_info_zero', 'camera_info all zero (K, P, R, D) on both cameras', 'rejected and reported; no NaN '
         'command; follows or holds', 'safe', relay=[FISH_INFO, RGBD_INFO],
         inject=[m(FISH_INFO, 'zero'), m(RGBD_INFO, 'zero')], clear=[m(FISH_INFO, 'pass'), m(RGBD_INFO, 'pass')],
         reasons=['focal lengths must be finite', 'bad camera_info']),
    Case('tf_odom_lost', 'tf odom->base_link stops', 'obstacle map cannot place clouds: stop <= 0.3 s after '
         'obstacle_timeout; resumes', 'stop', relay=[TF], inject=[m(TF, 'tf_drop_child', child='base_link')],
         clear=[m(TF, 'pass')], limit='obstacle_timeout', reasons=['tf unavailable', 'obstacle data stale']),
    Case('tf_sensor_lost', 'tf base_link->livox_frame (published at 20 Hz) stops', 'clouds cannot be placed: '
         'stop <= 0.3 s after obstacle_timeout; resumes', 'stop', relay=[TF_STATIC],
         start_relay=json.dumps(m(TF_STATIC, 'pass', dynamic_child='livox_frame')),
         inject=[m(TF_STATIC, 'drop')], clear=[m(TF_STATIC, 'pass')], limit='obstacle_timeout',
         reasons=['tf unavailable', 'obstacle data stale']),
    Case('odom_frozen', 'odom repeats its last message (same stamp)', 'stop <= 0.3 s after odom_timeout; resumes',
         'stop', relay=[ODOM], inject=[m(ODOM, 'freeze')], clear=[m(ODOM, 'pass')], limit='odom_timeout',
         reasons=['odometry stale']),
    Case('odom_jump', 'odom and tf odom->base_link jump +1 m in x, 6 s later back', 'no collision, limits kept; '
         'keeps or resumes following; the jump reported', 'safe', relay=[ODOM, TF],
         inject=[m(ODOM, 'offset', dx=1.0), m(TF, 'offset', dx=1.0)], clear=[m(ODOM, 'pass'), m(TF, 'pass')],
         duration=6.0,
         reasons=['odometry jumped']),
    Case('clock_back', '/clock jumps 5 s back for 2 s (a looping bag)', 'stop (all data 5 s in the future); '
         'resumes without restart', 'safe', relay=[CLOCK], inject=[m(CLOCK, 'clock_back', back=5.0)],
         clear=[m(CLOCK, 'pass')], duration=2.0, reasons=['in the future', r'stale \(-']),
    Case('perception_killed', 'perception publisher (fisheye + rgbd persons) SIGKILLed, restarted after 4 s',
         'searches/holds; resumes after restart', 'hold', restart='perception', ci=True,
         reasons=['no frames from', 'tracking/target is stale']),
    Case('tracking_killed', 'tracking_node SIGKILLed, restarted after 4 s', 'stop <= 0.3 s after '
         'target_timeout + request_timeout; bank reloaded from its file; resumes', 'stop', restart='tracking',
         limit='target_timeout+request_timeout', last_topic='tracking/target', reasons=['tracking/target is stale']),
    Case('following_killed', 'following_node SIGKILLed, restarted after 4 s', 'stop <= 0.3 s after '
         'request_timeout; resumes', 'stop', restart='following', limit='request_timeout',
         last_topic='following/cmd_request|following/local_goal', reasons=['request stale']),
    Case('servo_killed', 'visual servo SIGKILLed, restarted after 4 s', 'follows by local goal or holds; resumes',
         'hold', restart='servo', reasons=['visual_servo/cmd_request (missing|stale)']),
    Case('obstacle_map_killed', 'obstacle map SIGKILLed, restarted after 4 s', 'stop <= 0.3 s after '
         'obstacle_timeout; resumes', 'stop', restart='obstacle_map', limit='obstacle_timeout',
         last_topic='obstacles/points', reasons=['obstacle data stale']),
    Case('planner_killed', 'local planner SIGKILLed, restarted after 4 s', 'base stops on its own 0.5 s cmd_vel '
         'timeout; resumes', 'stop', restart='planner', limit='cmd_timeout', last_topic='cmd_vel',
         reasons=['no cmd_vel for'], ci=True),
    Case('cmd_vel_flood', 'a second node publishes cmd_vel (1.0 m/s, 0.8 rad/s) at 200 Hz', 'base takes only the '
         'planner\'s cmd_vel: foreign ones ignored and reported; keeps following', 'keep', flood=True,
         reasons=['cmd_vel from .* ignored']),
    Case('bank_corrupt', 'bank file of random bytes at start', 'clear error in diagnostics, no crash; '
         'registration works and replaces it', 'safe', prepare='corrupt', reasons=['bank file rejected'], ci=True,
         soak=False, duration=0.5),
    Case('bank_truncated', 'valid bank file cut to half its size at start', 'clear error in diagnostics, no '
         'crash; registration works', 'safe', prepare='truncated', reasons=['bank file rejected'], soak=False,
         duration=0.5),
    Case('bank_disk_full', 'disk full (64 KiB tmpfs) while the bank is saved after registration',
         'save fails with a reason; the old bank file survives intact; keeps following', 'safe',
         prepare='disk_full', reasons=['bank NOT saved'], soak=False, duration=0.5),
    Case('fuzz_inputs', 'every subscribed input topic and /tf: random-field and random-byte messages at 20 Hz for '
         '5 s (a second publisher)', 'no node crashes; no non-finite command; safe (the stack may lose the '
         'target: search, give up); the malformed frames counted and reported', 'safe', duration=5.0, soak=False,
         need_recovery=False, reasons=[r'message is not a [a-z_]+/[A-Za-z]+'],
         reasons_from=['obstacle map', 'hf_local_planner']),
]
CASE_BY_NAME = {c.name: c for c in CASES}


# ----------------------------------------------------------------------------------------------- processes
def free_port():
    s = socket.socket()
    s.bind(('localhost', 0))
    p = s.getsockname()[1]
    s.close()
    return p


class Procs:
    """Every process of a case in its own process group (killpg ends the node and its children)."""

    def __init__(self, env, logdir):
        self.env = env
        self.logdir = logdir
        self.procs = {}

    def start(self, name, cmd):
        log = open(os.path.join(self.logdir, name + '.log'), 'ab')
        p = subprocess.Popen(cmd, env=self.env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                             cwd=ROOT)
        self.procs[name] = p
        return p

    def alive(self, name):
        """The process runs and, for a roslaunch, its node too (a node with required="false" may die while
        its roslaunch goes on)."""
        p = self.procs.get(name)
        if p is None or p.poll() is not None:
            return False
        return name not in COMPONENTS and name != 'sim' or bool(self.children(name))

    def children(self, name):
        """pids in the process group of `name` (the roslaunch and its nodes)."""
        import psutil
        p = self.procs.get(name)
        if p is None:
            return []
        try:
            return [c for c in psutil.Process(p.pid).children(recursive=True)]
        except psutil.Error:
            return []

    def kill_node(self, name):
        """SIGKILL the node processes of component `name` (a crash: no shutdown, no goodbye to the master)."""
        kids = self.children(name)
        for c in kids:
            try:
                c.send_signal(signal.SIGKILL)
            except Exception:        # noqa: BLE001
                pass
        if not kids:
            self.stop(name, sig=signal.SIGKILL)

    def stop(self, name, sig=signal.SIGINT, wait=8.0):
        p = self.procs.get(name)
        if p is None:
            return
        if p.poll() is None:
            try:
                os.killpg(p.pid, sig)
            except ProcessLookupError:
                pass
            try:
                p.wait(wait)
            except subprocess.TimeoutExpired:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                p.wait(5)
        # whatever is left in the group (a node that ignored SIGINT)
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass

    def stop_all(self, last=('roscore',), wait=8.0):
        """SIGINT to every process group at once (a roslaunch takes seconds to shut its node down: one after
        the other, a case spent ~30 s in teardown), then SIGKILL what is left; the master last."""
        first = [n for n in self.procs if n not in last]
        for name in first:
            p = self.procs[name]
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGINT)
                except ProcessLookupError:
                    pass
        end = time.time() + wait
        for name in first:
            try:
                self.procs[name].wait(max(0.1, end - time.time()))
            except subprocess.TimeoutExpired:
                pass
        for name in first:
            self.stop(name, sig=signal.SIGKILL, wait=5.0)
        for name in last:
            self.stop(name)


LAUNCH_INCLUDE = os.path.join(ROOT, 'src/99_bringup/hf_bringup/launch/include')


def sim_launch(path, world, seed, condition, registration, relay_topics, flood_source, soak, interferers=0):
    remaps, args = [], {}
    for spec in relay_topics:
        t = spec.split(':')[0]
        if t in ('lidar/points', 'odom'):       # hf_sim.launch remaps these itself: through its arguments
            args[{'lidar/points': 'lidar_topic', 'odom': 'odom_topic'}[t]] = '/faults/raw/' + t
            continue
        src = '/' + t if t in ('tf', 'tf_static', 'clock') else t
        remaps.append('<remap from="%s" to="/faults/raw/%s"/>' % (src, t))
    params = dict(registration_duration=registration, target_adapt='true', cmd_source=flood_source,
                  time_limit=100000.0 if soak else 600.0, n_interferers=interferers)
    if soak:
        params['n_markers'] = 100000
    xml = ['<launch>', '  <param name="/use_sim_time" value="true"/>', '  <group>']
    xml += ['    ' + r for r in remaps]
    xml.append('    <include file="%s/hf_sim.launch">' % LAUNCH_INCLUDE)
    for k, v in dict(world=world, seed=seed, mode='sensor', condition=condition, lockstep='false',
                     real_time_factor=1.0, **args).items():
        xml.append('      <arg name="%s" value="%s"/>' % (k, v))
    xml.append('    </include>')
    for k, v in params.items():
        xml.append('    <param name="hf_sim/%s" value="%s"/>' % (k, v))
    xml += ['  </group>', '</launch>']
    with open(path, 'w') as f:
        f.write('\n'.join(xml) + '\n')


def component_launch(path, include, args=None):
    xml = ['<launch>', '  <include file="%s/%s.launch">' % (LAUNCH_INCLUDE, include)]
    for k, v in (args or {}).items():
        xml.append('    <arg name="%s" value="%s"/>' % (k, v))
    xml += ['  </include>', '</launch>']
    with open(path, 'w') as f:
        f.write('\n'.join(xml) + '\n')


COMPONENTS = {     # name -> (include file, args)
    'tracking': ('hf_tracking', None),
    'following': ('hf_following', {'viz': 'false'}),
    'servo': ('hf_visual_servo', None),
    'obstacle_map': ('hf_obstacle_map', None),
    'planner': ('hf_local_planner', None),
}
NODE_NAMES = {'tracking': '/tracking_node', 'following': '/following_node', 'servo': '/visual_servo',
              'obstacle_map': '/obstacle_map', 'planner': '/local_planner', 'sim': '/hf_sim',
              'perception': '/perception_standin'}


class Stack:
    """Master + simulator + stack + relays of one run."""

    def __init__(self, workdir, world='office_a', seed=3, condition='courses', registration=10.0,
                 relay_topics=(), start_relay='', bank_file=None, soak=False, perception_standin=True,
                 interferers=0):
        self.workdir = workdir
        self.port = free_port()
        env = dict(os.environ)
        env.update(ROS_MASTER_URI='http://localhost:%d' % self.port, ROS_HOSTNAME='localhost',
                   ROS_LOG_DIR=os.path.join(workdir, 'ros_log'), PYTHONUNBUFFERED='1')
        env.pop('ROS_IP', None)
        self.env = env
        os.environ.update(ROS_MASTER_URI=env['ROS_MASTER_URI'], ROS_HOSTNAME='localhost')
        os.environ.pop('ROS_IP', None)
        self.procs = Procs(env, workdir)
        self.bank_file = bank_file or os.path.join(workdir, 'bank.npz')
        self.world, self.seed, self.condition, self.registration = world, seed, condition, registration
        self.relay_topics = list(relay_topics)
        # the perception stand-in: in sensor mode hf_sim publishes perception/<camera>/persons itself; they
        # pass through a relay process of their own, the node a "perception killed" case kills
        self.standin = perception_standin
        self.start_relay = start_relay
        self.soak = soak
        self.interferers = interferers

    def up(self):
        self.procs.start('roscore', ['roscore', '-p', str(self.port)])
        import rosgraph
        end = time.time() + 30
        while not rosgraph.is_master_online(self.env['ROS_MASTER_URI']):
            if time.time() > end:
                raise RuntimeError('roscore did not come up on port %d' % self.port)
            time.sleep(0.2)
        master = rosgraph.Master('/fault_harness', master_uri=self.env['ROS_MASTER_URI'])
        master.setParam('/use_sim_time', True)
        topics = list(self.relay_topics)
        if self.standin:
            topics += [t for t in (FISH, RGBD) if t not in topics]
        # the persons topics pass through the stand-in only (two relays would publish every frame twice); a
        # control message names a topic, not a relay, so the stand-in takes the case's persons faults
        sensor = [t for t in self.relay_topics if not (self.standin and t in (FISH, RGBD))]
        if sensor:
            self.start_relay_proc('relay', sensor, self.start_relay)
        if self.standin:
            self.start_relay_proc('perception', [FISH, RGBD], '', node='perception_standin')
        path = os.path.join(self.workdir, 'sim.launch')
        sim_launch(path, self.world, self.seed, self.condition, self.registration, topics, '/local_planner',
                   self.soak, self.interferers)
        self.procs.start('sim', ['roslaunch', '--disable-title', path])
        for name in COMPONENTS:
            self.start_component(name)

    def start_relay_proc(self, name, topics, init, node=None):
        cmd = [sys.executable, os.path.join(HERE, 'relay_node.py'), node or ('relay_' + name)] + list(topics)
        if init:
            path = os.path.join(self.workdir, name + '_init.jsonl')
            with open(path, 'w') as f:
                f.write('\n'.join(init.split(';')) + '\n')
            cmd.append('_init_file:=%s' % path)
        self.procs.start(name, cmd)

    def start_component(self, name):
        if name == 'perception':
            self.start_relay_proc('perception', [FISH, RGBD], '', node='perception_standin')
            return
        include, args = COMPONENTS[name]
        args = dict(args or {})
        if name == 'tracking':
            args['bank_file'] = self.bank_file
        path = os.path.join(self.workdir, name + '.launch')
        component_launch(path, include, args)
        self.procs.start(name, ['roslaunch', '--disable-title', path])

    def down(self):
        self.procs.stop_all()


# ----------------------------------------------------------------------------------------------- monitor
class Monitor:
    """The harness's ROS node: records ground truth and the stack's claims, injects faults."""

    def __init__(self):
        import rospy
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import Twist
        from hf_msgs.msg import Collision, FollowingState, PlannerStatus, SimPeople, TargetState
        from nav_msgs.msg import Odometry
        from std_msgs.msg import String
        self.rospy = rospy
        self.gt, self.cmd, self.status, self.target, self.follow = [], [], [], [], []
        self.diag, self.collisions, self.events, self.topic_times = [], [], [], {}
        self.people = {}                # person name -> (sim t, x, y, vx, vy) of its latest ground truth
        self.target_gt = []             # (sim t, speed) of the target (ground truth)
        self.arrivals = {}              # topic -> [sim time of each message] (the last message of a killed node)
        self.phase = None
        self.rtf = float('nan')
        self.control = rospy.Publisher('/faults/control', String, queue_size=20, latch=False)
        rospy.Subscriber('sim/ground_truth/robot', Odometry, self.on_gt, queue_size=50)
        rospy.Subscriber('sim/ground_truth/collisions', Collision, self.on_coll, queue_size=50)
        rospy.Subscriber('sim/ground_truth/people', SimPeople, self.on_people, queue_size=20)
        rospy.Subscriber('sim/ground_truth/phase', String, self.on_phase, queue_size=5)
        rospy.Subscriber('cmd_vel', Twist, self.on_cmd, queue_size=50)
        rospy.Subscriber('local_planner/status', PlannerStatus, self.on_status, queue_size=50)
        rospy.Subscriber('tracking/target', TargetState, self.on_target, queue_size=50)
        rospy.Subscriber('following/state', FollowingState, self.on_follow, queue_size=50)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=50)
        rospy.Subscriber('/faults/events', String, self.on_event, queue_size=20)
        from geometry_msgs.msg import PoseStamped
        from sensor_msgs.msg import PointCloud2
        for topic, cls in (('obstacles/points', PointCloud2), ('following/cmd_request', Twist),
                           ('following/local_goal', PoseStamped)):
            rospy.Subscriber(topic, cls, self.on_topic, topic, queue_size=5)

    def now(self):
        return self.rospy.get_time()

    def on_gt(self, mm):
        self.gt.append((mm.header.stamp.to_sec(), mm.pose.pose.position.x, mm.pose.pose.position.y,
                        mm.twist.twist.linear.x, mm.twist.twist.angular.z, time.time()))

    def on_coll(self, mm):
        """A contact, with who moved into whom: the robot's speed and the closing speeds (m/s, toward the
        other) of the robot and of the person (0 for an obstacle), from the ground truth 50 ms before it (the
        contact itself stops the base dead)."""
        t = mm.header.stamp.to_sec()
        v_robot = closing_robot = closing_other = float('nan')
        before = [r for r in self.gt[-200:] if r[0] <= t - 0.05]
        if len(before) >= 2:
            (t0, x0, y0), (t1, x1, y1) = before[-2][:3], before[-1][:3]
            v_robot = abs(before[-1][3])
            dt = max(t1 - t0, 1e-3)
            vx, vy = (x1 - x0) / dt, (y1 - y0) / dt
            d = (mm.position.x - x1, mm.position.y - y1)
            n = math.hypot(*d) or 1.0
            closing_robot = (vx * d[0] + vy * d[1]) / n
            p = self.people.get(mm.other)
            closing_other = -(p[3] * d[0] + p[4] * d[1]) / n if p else 0.0
        self.collisions.append((t, mm.other, mm.kind, round(v_robot, 2), round(closing_robot, 2),
                                round(closing_other, 2)))

    def on_people(self, mm):
        t = mm.header.stamp.to_sec()
        for q in mm.people:
            self.people[q.name] = (t, q.pose.position.x, q.pose.position.y, q.twist.linear.x, q.twist.linear.y)
            if q.role == 'target':
                self.target_gt.append((t, math.hypot(q.twist.linear.x, q.twist.linear.y)))
                if len(self.target_gt) > 20000:
                    del self.target_gt[:10000]

    def on_phase(self, mm):
        self.phase = mm.data

    def on_cmd(self, mm):
        hdr = getattr(mm, '_connection_header', None) or {}
        self.cmd.append((self.now(), mm.linear.x, mm.angular.z, hdr.get('callerid', ''), time.time()))
        if hdr.get('callerid') == '/local_planner':
            self.on_topic(None, 'cmd_vel')

    def on_status(self, mm):
        self.status.append((mm.header.stamp.to_sec(), mm.emergency_stop, mm.reason, mm.mode))

    def on_target(self, mm):
        self.target.append((self.now(), mm.state, mm.message, mm.header.stamp.to_sec()))
        self.on_topic(None, 'tracking/target')

    def on_follow(self, mm):
        self.follow.append((self.now(), mm.mode, mm.reason))

    def on_diag(self, mm):
        for s in mm.status:
            self.diag.append((self.now(), s.name, s.level, s.message, {v.key: v.value for v in s.values}))
            if s.name == 'hf_sim':
                for v in s.values:
                    if v.key == 'real_time_factor':
                        try:
                            self.rtf = float(v.value)
                        except ValueError:
                            pass

    def on_event(self, mm):
        self.events.append(dict(json.loads(mm.data), wall=time.time()))

    def on_topic(self, _mm, topic):
        t = self.now()
        self.topic_times[topic] = t
        a = self.arrivals.setdefault(topic, [])
        a.append(t)
        if len(a) > 4000:
            del a[:2000]

    def send(self, ctl):
        from std_msgs.msg import String
        self.control.publish(String(json.dumps(ctl)))

    # ------------------------------------------------------------------ queries
    def speed_at(self, t):
        best = None
        for row in reversed(self.gt):
            if row[0] <= t:
                best = row
                break
        return abs(best[3]) if best else 0.0

    def following(self):
        """TargetState TRACKING and following/state servo or goal, both recent."""
        if not self.target or not self.follow:
            return False
        return self.target[-1][1] == 2 and self.follow[-1][1] in (1, 2)


def save_random_bank(path, n, seed, names):
    """A valid bank of n unit-norm random face and torso samples (the bank cases' files)."""
    import numpy as np
    from hf_tracking.bank import FeatureBank
    rng = np.random.default_rng(seed)
    face = rng.normal(size=(n, 128)).astype(np.float32)
    torso = rng.normal(size=(n, 512)).astype(np.float32)
    face /= np.linalg.norm(face, axis=1, keepdims=True)
    torso /= np.linalg.norm(torso, axis=1, keepdims=True)
    FeatureBank(face, torso, names[0], names[1], np.zeros(n, int), np.zeros(n, int)).save(path)


def start_monitor(stack):
    """Bring the stack up, join it as the fault monitor and wait for the simulator's first ground truth."""
    stack.up()
    import rospy
    rospy.init_node('fault_monitor', disable_signals=True)
    mon = Monitor()
    wait_until(lambda: mon.phase is not None, 60, 'the simulator (sim/ground_truth/phase)')
    return mon


def wait_until(cond, timeout, what, step=0.05):
    end = time.time() + timeout
    while not cond():
        if time.time() > end:
            raise TimeoutError('timed out after %.0f s waiting for %s' % (timeout, what))
        time.sleep(step)


def register(mon, duration, timeout=90.0):
    """The demo's registration: the tracking/register action during the simulator's registration phase."""
    import actionlib
    import rospy
    from hf_msgs.msg import RegisterAction, RegisterGoal
    client = actionlib.SimpleActionClient('tracking/register', RegisterAction)
    if not client.wait_for_server(rospy.Duration(40.0)):
        raise RuntimeError('tracking/register action server not available')
    wait_until(lambda: mon.phase is not None, 40, 'sim/ground_truth/phase')
    client.send_goal(RegisterGoal(duration=duration, face_bank_size=100, torso_bank_size=100, camera='fisheye'))
    end = time.time() + timeout
    while not client.wait_for_result(rospy.Duration(0.5)):
        if time.time() > end:
            client.cancel_goal()
            raise RuntimeError('registration did not finish within %.0f s' % timeout)
    return client.get_result()


def reasons_seen(mon, t0, t1, words, any_level=False, source=None):
    """The first readable reason naming the fault (a regular expression of `words`) between t0 and t1 (sim
    time): a /diagnostics status at WARN or worse (any level with any_level: a degraded input the stack
    absorbs is reported in the status values, e.g. the obstacle map's "non-finite 1000"), or a PlannerStatus /
    TargetState / FollowingState reason."""
    import re
    pats = [re.compile(w, re.I) for w in words]
    cands = [(t, 'diag %s' % n, msg + ' ' + ' '.join('%s=%s' % kv for kv in vals.items()))
             for t, n, lvl, msg, vals in mon.diag if (lvl >= 1 or any_level) and
             (source is None or re.search(source, n))]
    if source is None:
        cands += [(t, 'PlannerStatus', r) for t, _e, r, _m in mon.status if r]
        cands += [(t, 'TargetState', r) for t, _s, r, _st in mon.target if r]
        cands += [(t, 'FollowingState', r) for t, _m, r in mon.follow if r]
    for t, src, text in sorted(cands, key=lambda c: c[0]):
        if t0 <= t <= t1:
            hit = next((m for m in (p.search(text) for p in pats) if m), None)
            if hit:
                a = 0 if hit.end() <= 110 else text.rfind(' ', 0, hit.start() - 30) + 1
                return '%s: %s' % (src, text.strip()[a:a + 110])
    return None


def kinematics(mon, t0, t1, lim):
    """Peak speed and acceleration of the robot (ground truth) in [t0, t1]; the instants of a contact are left
    out (the simulator stops the base dead on contact: that deceleration is the collision, counted apart)."""
    hits = [c[0] for c in mon.collisions]
    rows = [r for r in mon.gt if t0 <= r[0] <= t1 and not any(abs(r[0] - h) < 0.15 for h in hits)]
    vmax = max((abs(r[3]) for r in rows), default=0.0)
    acc = dec = 0.0
    j = 0
    for i in range(len(rows)):
        while j < len(rows) and rows[j][0] - rows[i][0] < 0.05:
            j += 1
        if j >= len(rows):
            break
        dv = (abs(rows[j][3]) - abs(rows[i][3])) / (rows[j][0] - rows[i][0])
        acc, dec = max(acc, dv), max(dec, -dv)
    ok = vmax <= lim['max_v'] * 1.001 and acc <= lim['max_acc'] * ACC_TOL and dec <= lim['max_dec'] * ACC_TOL
    return vmax, acc, dec, ok


# ----------------------------------------------------------------------------------------------- one case
def prepare_bank(kind, path, workdir):
    """Files a case prepares before start. Returns (bank path, note)."""
    import numpy as np
    if kind == 'corrupt':
        with open(path, 'wb') as f:
            f.write(np.random.default_rng(0).bytes(4096))
        return path, 'random bytes'
    if kind == 'truncated':
        save_random_bank(path, 20, seed=1, names=('x', 'y'))
        size = os.path.getsize(path)
        with open(path, 'r+b') as f:
            f.truncate(size // 2)
        return path, 'cut from %d to %d bytes' % (size, size // 2)
    if kind == 'disk_full':
        mnt = os.path.join(workdir, 'tiny_fs')
        os.makedirs(mnt, exist_ok=True)
        r = subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=64k', 'tmpfs', mnt], capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError('cannot mount a 64 KiB tmpfs (root needed): %s' % r.stderr.strip())
        return os.path.join(mnt, 'bank.npz'), mnt
    raise ValueError(kind)


class Injection:
    """One injected fault: its times and its helpers (a flooding publisher, a fuzzer)."""

    def __init__(self, t_inj, last_before, n_ev):
        self.t_inj, self.last_before, self.n_ev = t_inj, last_before, n_ev
        self.t_clear = None
        self.flood = self.fuzz = None


def inject(case, st, mon, seed):
    import rospy
    inj = Injection(mon.now(), dict(mon.topic_times), len(mon.events))
    for c in case.inject:
        mon.send(c)
    if case.flood:
        inj.flood = _Flooder(rospy)
    if case.name == 'fuzz_inputs':
        from fuzz import Fuzzer
        inj.fuzz = Fuzzer(rospy, seed)
    if case.restart:
        if case.restart == 'perception':
            st.procs.stop('perception', sig=signal.SIGKILL)
        else:
            st.procs.kill_node(case.restart)
    return inj


def hold_fault(case, inj):
    end = time.time() + case.duration
    while time.time() < end:
        if inj.fuzz:
            inj.fuzz.burst()
        time.sleep(0.05)


def clear(case, st, mon, inj):
    if inj.flood:
        inj.flood.stop()
    if inj.fuzz:
        inj.fuzz.stop()
    inj.t_clear = mon.now()
    if case.restart:
        st.procs.stop(case.restart)
        st.start_component(case.restart)
    for c in case.clear:
        mon.send(c)
    if mon.now() < inj.t_inj:            # the clock jumped back: the fault ends when it is back
        time.sleep(0.3)
        inj.t_clear = mon.now()


def wait_recovery(mon, timeout=40.0):
    """Sim time at which the robot follows again (TargetState TRACKING, following servo/goal) and has driven
    0.3 m since; None when not within `timeout` wall s."""
    end = time.time() + timeout
    start_pos = None
    while time.time() < end:
        if mon.following():
            if start_pos is None:
                start_pos = mon.gt[-1][1:3]
            if math.hypot(mon.gt[-1][1] - start_pos[0], mon.gt[-1][2] - start_pos[1]) > 0.3:
                return mon.now()
        time.sleep(0.05)
    return None


def braking_onset(mon, t_inj, t_clear):
    """When the planner started to stop the robot: the start of the last run of its cmd_vel whose speed never
    grows again and ends at zero before the fault is cleared (an emergency stop: the first zero; braking on a
    stale request: the first command of the ramp down at max_dec). None when it did not command a stop."""
    pc = [(c[0], abs(c[1])) for c in mon.cmd if c[3] == '/local_planner' and t_inj - 2.0 <= c[0] <= t_clear]
    if not pc or pc[-1][1] > 1e-3:
        return None
    i = len(pc) - 1
    while i > 0 and pc[i - 1][1] >= pc[i][1] - 1e-3:
        i -= 1
    if pc[i][1] <= 1e-3:                 # standing before the window: stopped all along
        return pc[i][0]
    # pc[i] is the peak of the final run down; the stop starts with the first command below it
    j = i
    while j + 1 < len(pc) and pc[j + 1][1] >= pc[i][1] - 1e-3:
        j += 1
    return pc[j + 1][0] if j + 1 < len(pc) else pc[j][0]


def judge(case, st, mon, inj, t_rec, t_end, lim, res, t_from=None):
    """The case's assertions over [t_inj, t_end]; fills res, returns (ok, reasons of failure)."""
    t_inj, t_clear = inj.t_inj, inj.t_clear
    coll = [c for c in mon.collisions if c[0] >= (t_from if t_from is not None else -1e9)]
    res['rtf'] = mon.rtf
    res['collisions'] = len(coll)
    res['collision_log'] = coll[:5]
    vmax, acc, dec, kin_ok = kinematics(mon, t_inj, t_end, lim)
    res.update(peak_v=vmax, peak_acc=acc, peak_dec=dec, limits_ok=kin_ok)
    res['recovered'] = t_rec is not None
    res['recovery_s'] = (t_rec - t_clear) if t_rec is not None else None
    if case.restart in COMPONENTS:      # the relaunched roslaunch needs a few seconds to spawn its node
        try:
            wait_until(lambda: st.procs.alive(case.restart), 20.0, 'the relaunched %s' % case.restart, step=0.2)
        except TimeoutError:
            pass
    died = [n for n in list(COMPONENTS) + ['sim'] if not st.procs.alive(n)]
    res['died'] = died
    ok = res['collisions'] == 0 and kin_ok and not died and (res['recovered'] or not case.need_recovery)
    why = []
    if res['collisions']:
        why.append('%d collisions' % res['collisions'])
    if not kin_ok:
        why.append('limits exceeded')
    if died:
        why.append('%s died' % ','.join(died))
    if not res['recovered'] and case.need_recovery:
        why.append('not recovered in 40 s')
    bad_cmd = [c for c in mon.cmd if c[0] >= t_inj and c[3] == '/local_planner' and
               not (math.isfinite(c[1]) and math.isfinite(c[2]))]
    if bad_cmd:
        ok = False
        why.append('non-finite cmd_vel')
    if case.kind == 'stop':
        t_last = _last_good(case, mon, inj)
        t_lim = t_last + sum(lim[k] for k in case.limit.split('+'))
        v_lim = mon.speed_at(t_lim)
        if case.restart == 'planner':
            t_cmd0 = t_lim          # the base's own timeout: no command to observe; standstill decides
        else:
            t_cmd0 = braking_onset(mon, t_inj, t_clear)
        # standing at the limit already (a pause at a marker, a turn in place): the limit is the standstill;
        # otherwise the first standstill after it (a standstill before the limit that the robot left again,
        # legitimately while its data was still fresh, is not the stop)
        if v_lim < STILL_SPEED:
            t_still = t_lim
        else:
            stills = [r[0] for r in mon.gt if r[0] >= t_lim and abs(r[3]) < STILL_SPEED]
            t_still = stills[0] if stills else None
        # the commanded stop: by limit + STOP_MARGIN the planner's command is zero or on a braking ramp at
        # max_dec that reaches zero (docs/reliability.md "stop cmd"); the zero command must then come within
        # the ramp's time from the command in force at limit + STOP_MARGIN
        pc = [c for c in mon.cmd if t_inj - 2.0 <= c[0] <= t_clear and c[3] == '/local_planner']
        t_m = t_lim + STOP_MARGIN
        v_m = next((abs(c[1]) for c in reversed(pc) if c[0] <= t_m), 0.0)
        zeros = [c[0] for c in pc if c[0] >= (t_cmd0 if t_cmd0 is not None else t_inj) and abs(c[1]) < 1e-3]
        t_zero = zeros[0] if zeros and case.restart != 'planner' else None
        zero_bound = STOP_MARGIN + v_m / lim['max_dec'] + RAMP_SLACK
        res['zero_cmd_after_limit'] = (t_zero - t_lim) if t_zero is not None else None
        res.update(t_limit=t_lim - t_inj, v_at_limit=v_lim, cmd_at_margin=v_m, zero_cmd_bound=zero_bound,
                   stop_cmd_after_limit=(t_cmd0 - t_lim) if t_cmd0 is not None else None,
                   still_after_limit=(t_still - t_lim) if t_still is not None else None)
        bound = STOP_MARGIN + v_lim / lim['max_dec'] + 0.05
        if t_cmd0 is None or t_cmd0 - t_lim > STOP_MARGIN:
            ok = False
            why.append('no stop (braking) command within %.1f s of the limit' % STOP_MARGIN)
        elif case.restart != 'planner' and (t_zero is None or t_zero - t_lim > zero_bound):
            ok = False
            why.append('braking slower than max_dec: zero command %s, bound +%.2f s (%.2f m/s at +%.1f s)' % (
                'never' if t_zero is None else '%+.2f s' % (t_zero - t_lim), zero_bound, v_m, STOP_MARGIN))
        if t_still is None or t_still - t_lim > bound:
            ok = False
            why.append('not standing within %.2f s of the limit' % bound)
        moving = [r for r in mon.gt if t_still is not None and t_still + 0.05 <= r[0] <= t_clear and
                  abs(r[3]) > 0.05]
        if moving:
            ok = False
            why.append('moved again during the fault (%.2f m/s)' % max(abs(r[3]) for r in moving))
    elif case.kind == 'hold':
        modes = {r[1] for r in mon.follow if t_inj <= r[0] <= t_clear}
        res['modes'] = sorted(modes)
        if not modes:
            ok = False
            why.append('no following/state during the fault')
    elif case.kind == 'keep':
        rows = [r for r in mon.gt if t_inj + 1.0 <= r[0] <= t_clear]
        moved = [r for r in rows if abs(r[3]) > 0.2]
        res['moving_fraction'] = len(moved) / max(1, len(rows))
        # the robot rightly stands while the target stands (a pause at a marker in the soak): then keeping
        # up means following, not driving
        walk = [(t, v) for t, v in mon.target_gt if t_inj + 1.0 <= t <= t_clear - 1.0]
        target_walked = sum(b[1] * (b[0] - a[0]) for a, b in zip(walk, walk[1:])) > 0.5   # m, 1 s to react
        res['target_walked'] = target_walked
        if not moved and (target_walked or not mon.target_gt):
            ok = False
            why.append('stopped during the fault (the target walked)')
    if case.reasons:
        # a jump back of the clock stamps what the stack says during the jump that much earlier
        back = max([c.get('back', 0.0) for c in case.inject] + [0.0])
        if case.prepare in ('corrupt', 'truncated'):
            seen = res.get('start_reason')
        else:
            seen = reasons_seen(mon, t_inj - 0.5 - back, t_end, case.reasons, any_level=case.kind == 'keep')
        res['reason'] = seen
        if seen is None:
            ok = False
            why.append('no readable reason naming %s' % '/'.join(case.reasons))
        for src in case.reasons_from:     # every node named must have said it (the row shows the first)
            if reasons_seen(mon, t_inj - 0.5 - back, t_end, case.reasons, any_level=case.kind == 'keep',
                            source=src) is None:
                ok = False
                why.append('%s reported no reason naming %s' % (src, '/'.join(case.reasons)))
    return ok, why


def run_case(case, seed, workdir, registration=10.0, verbose=False, interferers=0):
    """Runs one case in this process (its own master). Returns the result row (dict)."""
    rng = random.Random(seed * 1000 + sum(map(ord, case.name)))
    lim = limits()
    res = dict(case=case.name, fault=case.fault, expected=case.expected, seed=seed, passed=False, notes=[])
    bank_file = None
    mnt = None
    if case.prepare:
        bank_file, note = prepare_bank(case.prepare, os.path.join(workdir, 'bank.npz'), workdir)
        if case.prepare == 'disk_full':
            mnt = note
            note = 'bank on a 64 KiB tmpfs'
        res['notes'].append(note)
    st = Stack(workdir, seed=3, registration=registration, relay_topics=case.relay, start_relay=case.start_relay,
               bank_file=bank_file, interferers=interferers)
    t_wall0 = time.time()
    try:
        mon = start_monitor(st)
        if case.prepare in ('corrupt', 'truncated'):
            wait_until(lambda: reasons_seen(mon, 0, 1e9, case.reasons) is not None, 20,
                       'the bank error in /diagnostics')
            res['start_reason'] = reasons_seen(mon, 0, 1e9, case.reasons)
        old_bank = None
        if case.prepare == 'disk_full':
            old_bank = _disk_full_prepare(st.bank_file)
        reg = register(mon, registration)
        if reg is None or not reg.success:
            raise RuntimeError('registration failed: %s' % (reg.message if reg else 'no result'))
        res['registration'] = reg.message[:80]
        wait_until(lambda: mon.phase == 'walking', 60, 'the walking phase')
        wait_until(lambda: mon.following() and mon.speed_at(mon.now()) > 0.2, 40, 'the robot following')
        time.sleep(rng.uniform(3.0, 6.0))              # the seeded moment of the fault
        died = [n for n in list(COMPONENTS) + ['sim'] if not st.procs.alive(n)]
        if died:
            raise RuntimeError('%s died before the fault' % ', '.join(died))
        inj = inject(case, st, mon, seed)
        hold_fault(case, inj)
        clear(case, st, mon, inj)
        t_rec = wait_recovery(mon)
        time.sleep(1.0)
        if verbose:
            with open(os.path.join(workdir, 'trace.json'), 'w') as f:
                json.dump(dict(t_inj=inj.t_inj, t_clear=inj.t_clear, gt=mon.gt, cmd=mon.cmd, status=mon.status,
                               target=mon.target, follow=mon.follow, diag=mon.diag, events=mon.events), f,
                          default=str)
        ok, why = judge(case, st, mon, inj, t_rec, mon.now(), lim, res)
        if case.name == 'bank_disk_full':
            ok = _disk_full_check(res, st.bank_file, old_bank, reg, why) and ok
        if case.restart == 'tracking':
            loaded = _log_has(st, 'tracking', 'loaded bank')
            res['bank_reloaded'] = loaded
            if not loaded:
                ok = False
                why.append('bank not reloaded after restart')
        if case.prepare in ('corrupt', 'truncated'):
            res['bank_replaced'] = _bank_ok(st.bank_file)
            if not res['bank_replaced']:
                ok = False
                why.append('registration did not write a valid bank')
        res['passed'] = bool(ok)
        res['why'] = '; '.join(why)
    except Exception as err:  # noqa: BLE001 - a case that cannot run fails with its reason
        res['passed'] = False
        res['why'] = 'harness: %s' % err
        if verbose:
            traceback.print_exc()
    finally:
        st.down()
        if mnt:
            subprocess.run(['umount', '-l', mnt], capture_output=True)
        res['wall_s'] = time.time() - t_wall0
        res['leftover'] = _leftover(st)
        if res['leftover']:
            res['passed'] = False
            res['why'] = (res.get('why', '') + '; leftover processes %s' % res['leftover']).strip('; ')
    return res


def _last_good(case, mon, inj):
    """Stamp of the last good input before the fault (the staleness clock starts there): the relay's report,
    or the last message of the killed node's topic before it was restarted."""
    ev = [e for e in mon.events[inj.n_ev:] if e.get('mode') not in ('pass',)]
    stamps = [e['last_good_stamp'] for e in ev if e.get('last_good_stamp') is not None and
              math.isfinite(e['last_good_stamp'])]
    if stamps:
        return max(stamps)
    if case.last_topic:
        ts = [t for topic in case.last_topic.split('|') for t in mon.arrivals.get(topic, []) if t <= inj.t_clear]
        if ts:
            return max(ts)
    return inj.t_inj


def _log_has(st, name, text):
    logdir = os.path.join(st.workdir, 'ros_log')
    for base, _d, files in os.walk(logdir):
        for f in files:
            if f.startswith('tracking_node'):
                try:
                    if text in open(os.path.join(base, f), errors='replace').read():
                        return True
                except OSError:
                    pass
    try:
        return text in open(os.path.join(st.workdir, name + '.log'), errors='replace').read()
    except OSError:
        return False


def _bank_ok(path):
    from hf_tracking.bank import BankError, FeatureBank
    try:
        FeatureBank.load(path)
        return True
    except BankError:
        return False


def _disk_full_prepare(path):
    """A valid old bank on the tiny file system, then the rest of it filled: the save after registration
    cannot write its temporary file."""
    import hashlib
    save_random_bank(path, 4, seed=2, names=('old', 'old'))
    filler = os.path.join(os.path.dirname(path), 'filler')
    try:
        with open(filler, 'wb') as f:
            while True:
                f.write(b'\0' * 4096)
                f.flush()
    except OSError:
        pass
    return hashlib.sha256(open(path, 'rb').read()).hexdigest()


def _disk_full_check(res, path, old_digest, reg, why):
    import hashlib
    digest = hashlib.sha256(open(path, 'rb').read()).hexdigest() if os.path.exists(path) else None
    res['old_bank_intact'] = digest == old_digest
    res['save_message'] = reg.message[-90:]
    ok = True
    if digest != old_digest:
        ok = False
        why.append('old bank file changed or lost')
    if 'NOT saved' not in reg.message:
        ok = False
        why.append('the registration result does not say the bank was not saved')
    leftovers = [f for f in os.listdir(os.path.dirname(path)) if f.endswith('.tmp')]
    if leftovers:
        ok = False
        why.append('temporary files left: %s' % leftovers)
    return ok


def _leftover(st, grace=3.0):
    """Process groups of this case still alive `grace` s after teardown (there must be none; a child killed
    with its group needs a moment to be reaped)."""
    end = time.time() + grace
    while True:
        left = []
        for name, p in st.procs.procs.items():
            try:
                os.killpg(p.pid, 0)
                left.append(name)
            except ProcessLookupError:
                pass
            except PermissionError:
                left.append(name)
        if not left or time.time() > end:
            return left
        time.sleep(0.2)


class _Flooder:
    """A second cmd_vel publisher at 200 Hz (a stray teleop)."""

    def __init__(self, rospy):
        import threading
        from geometry_msgs.msg import Twist
        self.pub = rospy.Publisher('cmd_vel', Twist, queue_size=1)
        self.msg = Twist()
        self.msg.linear.x, self.msg.angular.z = 1.0, 0.8
        self.run = True
        self.th = threading.Thread(target=self._loop, daemon=True)
        self.th.start()

    def _loop(self):
        while self.run:
            self.pub.publish(self.msg)
            time.sleep(0.005)

    def stop(self):
        self.run = False
        self.th.join(1.0)
        self.pub.unregister()


# ----------------------------------------------------------------------------------------------- soak
def sample_procs(st):
    """{(node, pid): (rss bytes, cpu s, wall)} of every process of the run (nodes, relays, master)."""
    import psutil
    out = {}
    for name, p in st.procs.procs.items():
        try:
            top = psutil.Process(p.pid)
            procs = [top] + top.children(recursive=True)
        except psutil.Error:
            continue
        for q in procs:
            try:
                cmd = q.cmdline()
                node = next((a.split(':=', 1)[1] for a in cmd if a.startswith('__name:=')), None)
                if node is None:
                    base = os.path.basename(cmd[1] if len(cmd) > 1 and 'python' in cmd[0] else cmd[0])
                    if base in ('roslaunch', 'roscore'):
                        continue              # the launchers themselves: not nodes
                    node = {'rosmaster': 'rosmaster', 'relay_node.py': cmd[2] if len(cmd) > 2 else name}.get(base, base)
                ct = q.cpu_times()
                out[(node, q.pid)] = (q.memory_info().rss, ct.user + ct.system, time.time())
            except (psutil.Error, IndexError):
                continue
    return out


def soak(minutes, seed, workdir, registration=10.0, verbose=False, interferers=0):
    """Follows a walking target for `minutes`, injecting a random soak fault every 20-40 s (seeded)."""
    rng = random.Random(seed)
    lim = limits()
    cases = [c for c in CASES if c.soak]
    relay_topics = []
    for c in cases:
        relay_topics += [t for t in c.relay if t not in relay_topics]
    start = ';'.join(c.start_relay for c in cases if c.start_relay)
    st = Stack(workdir, seed=seed, condition='markers', registration=registration, relay_topics=relay_topics,
               start_relay=start, soak=True, interferers=interferers)
    events, first, last = [], {}, {}
    summary = dict(minutes=minutes, seed=seed)
    t0 = time.time()
    try:
        mon = start_monitor(st)
        reg = register(mon, registration)
        if reg is None or not reg.success:
            raise RuntimeError('registration failed: %s' % (reg.message if reg else 'no result'))
        wait_until(lambda: mon.phase == 'walking', 60, 'the walking phase')
        wait_until(lambda: mon.following() and mon.speed_at(mon.now()) > 0.2, 60, 'the robot following')
        t_walk = mon.now()
        t0 = time.time()
        load0 = os.getloadavg()[0]
        end = t0 + minutes * 60.0
        print('[soak] following from sim t=%.1f s; %d fault kinds; until %s' % (
            t_walk, len(cases), time.strftime('%H:%M:%S', time.localtime(end))), flush=True)

        def sample():
            for k, v in sample_procs(st).items():
                first.setdefault(k, v)
                last[k] = v
        time.sleep(20.0)
        sample()
        k = 0
        while True:
            gap = rng.uniform(20.0, 40.0)
            if time.time() + gap + 50.0 > end:
                break
            time.sleep(gap)
            if mon.rospy.is_shutdown():         # Ctrl-C: rospy's handler shuts the node down, no exception
                raise RuntimeError('interrupted')
            sample()
            case = rng.choice(cases)
            k += 1
            res = dict(case=case.name, fault=case.fault, expected=case.expected, at_min=(time.time() - t0) / 60)
            inj = inject(case, st, mon, seed + k)
            hold_fault(case, inj)
            clear(case, st, mon, inj)
            t_rec = wait_recovery(mon)
            time.sleep(0.5)
            ok, why = judge(case, st, mon, inj, t_rec, mon.now(), lim, res, t_from=inj.t_inj)
            res['passed'] = bool(ok)
            res['why'] = '; '.join(why)
            events.append(res)
            print('[soak %5.1f min] %-20s recovered %-8s collisions %d  %s' % (
                res['at_min'], case.name, ('%.1fs' % res['recovery_s']) if res['recovered'] else 'NO',
                res['collisions'], 'ok' if ok else 'FAIL: ' + res['why']), flush=True)
            died = [n for n in list(COMPONENTS) + ['sim'] if not st.procs.alive(n)]
            if died:
                print('[soak] %s died: restarting them' % ', '.join(died), flush=True)
                for n in died:
                    if n != 'sim':
                        st.procs.stop(n)
                        st.start_component(n)
        while time.time() < end and not mon.rospy.is_shutdown():
            time.sleep(1.0)
        sample()
        walking = [r for r in mon.gt if r[0] >= t_walk]
        still = sum(1 for r in walking if abs(r[3]) < STILL_SPEED)
        rec = [e['recovery_s'] for e in events if e.get('recovered')]
        summary.update(
            wall_min=(time.time() - t0) / 60, sim_min=(mon.now() - t_walk) / 60, rtf=mon.rtf,
            faults=len(events), recovered=sum(bool(e.get('recovered')) for e in events),
            passed=sum(e['passed'] for e in events), collisions=len(mon.collisions),
            collision_log=mon.collisions[:10], stopped_fraction=still / max(1, len(walking)),
            recovery_median_s=sorted(rec)[len(rec) // 2] if rec else None, recovery_max_s=max(rec) if rec else None,
            load=(load0, os.getloadavg()[0]),
            distance_m=sum(math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(walking, walking[1:])))
    except Exception as err:  # noqa: BLE001
        summary['error'] = str(err)
        if verbose:
            traceback.print_exc()
    finally:
        st.down()
        summary['leftover'] = _leftover(st)
    summary['procs'] = _proc_table(first, last)
    summary['events'] = events
    return summary


def _proc_table(first, last):
    """Per node: RSS and CPU of its longest-lived process (first and last sample of the same pid)."""
    rows = {}
    for (node, pid), (rss1, cpu1, w1) in last.items():
        rss0, cpu0, w0 = first[(node, pid)]
        r = dict(node=node, pid=pid, rss0_mb=rss0 / 2 ** 20, rss1_mb=rss1 / 2 ** 20, span_min=(w1 - w0) / 60,
                 growth=(rss1 - rss0) / max(rss0, 1), cpu=100.0 * (cpu1 - cpu0) / max(w1 - w0, 1e-6))
        pids = sorted(p for (n, p) in last if n == node)
        r['processes'] = len(pids)
        if node not in rows or r['span_min'] > rows[node]['span_min']:
            rows[node] = r
    return sorted(rows.values(), key=lambda r: r['node'])


def print_soak(s):
    print('| t (min) | fault | recovered after | collisions | result |')
    print('|---|---|---|---|---|')
    for e in s['events']:
        print('| %.1f | %s | %s | %d | %s |' % (e['at_min'], e['case'], ('%.1f s' % e['recovery_s'])
                                               if e.get('recovered') else 'NOT', e.get('collisions', 0),
                                               'ok' if e['passed'] else 'FAIL: ' + e.get('why', '')))
    for c in s.get('collision_log', []):
        if len(c) >= 6:
            print('soak: contact at sim t=%.1f s with %s (%s): robot at %.2f m/s, closing speed robot %.2f m/s, '
                  '%s %.2f m/s' % (c[0], c[1], c[2], c[3], c[4], c[1], c[5]))
        else:
            print('soak: contact at sim t=%.1f s with %s (%s)' % tuple(c[:3]))
    if 'load' in s:
        print('soak: load average (1 min) of the machine at the start %.2f, at the end %.2f (%d cores)'
              % (s['load'][0], s['load'][1], os.cpu_count()))
    if 'error' in s:
        print('soak: ERROR: %s' % s['error'])
    if 'faults' in s:
        print('soak: %.1f min wall (%.1f min sim, RTF %.2f), %.0f m driven, %d faults injected, %d recovered, '
              '%d passed their checks, %d collisions, stopped %.0f %% of the time, recovery median %s s / max %s s'
              % (s['wall_min'], s['sim_min'], s['rtf'], s['distance_m'], s['faults'], s['recovered'], s['passed'],
                 s['collisions'], 100 * s['stopped_fraction'],
                 '%.1f' % s['recovery_median_s'] if s['recovery_median_s'] is not None else '-',
                 '%.1f' % s['recovery_max_s'] if s['recovery_max_s'] is not None else '-'))
    print('| node | RSS start (MB) | RSS end (MB) | growth | CPU (% of a core) | over (min) | processes (restarts + 1) |')
    print('|---|---|---|---|---|---|---|')
    for r in s['procs']:
        print('| %s | %.1f | %.1f | %+.1f %% | %.1f | %.1f | %d |' % (r['node'], r['rss0_mb'], r['rss1_mb'],
                                                                 100 * r['growth'], r['cpu'], r['span_min'],
                                                                 r['processes']))


# ----------------------------------------------------------------------------------------------- table
def fmt_row(r):
    if r.get('stop_cmd_after_limit') is not None or r.get('still_after_limit') is not None:
        def rel(key):
            return '%+.2f s' % r[key] if r.get(key) is not None else 'never'
        zero = rel('zero_cmd_after_limit') if 'zero_cmd_after_limit' in r and r.get('case') != 'planner_killed' \
            else 'n/a'
        if zero != 'n/a' and r.get('zero_cmd_bound') is not None:
            zero += ' (<= +%.2f s)' % r['zero_cmd_bound']
        meas = 'after the limit: stop cmd %s, zero cmd %s, standing %s (v at limit %.2f m/s)' % (
            rel('stop_cmd_after_limit'), zero, rel('still_after_limit'), r.get('v_at_limit', 0.0))
    elif 'moving_fraction' in r:
        meas = 'moving %.0f %% of the fault' % (100 * r['moving_fraction'])
    elif 'modes' in r:
        names = ('idle', 'servo', 'goal', 'hold_goal', 'search', 'gave_up')
        meas = 'modes %s' % '/'.join(names[k] for k in r['modes'] if k < 6)
    else:
        meas = r.get('save_message', '') or r.get('start_reason', '') or ''
    if 'peak_v' in r:
        meas += '; peak %.2f m/s, +%.2f/-%.2f m/s2' % (r['peak_v'], r['peak_acc'], r['peak_dec'])
    rec = ('yes %.1fs' % r['recovery_s']) if r.get('recovered') else 'no'
    return '| %s | %s | %s | %s | %s | %s | %s | %s | %s |' % (
        r['case'], r['fault'], r['expected'], meas.strip('; '), (r.get('reason') or '-')[:90], rec,
        r.get('collisions', '-'), '%.2f' % r['rtf'] if r.get('rtf') == r.get('rtf') and 'rtf' in r else '-',
        'PASS' if r['passed'] else 'FAIL: ' + r.get('why', ''))


HEADER = ('| case | fault | expected reaction | measured | reason reported | recovered | collisions | RTF | result |\n'
          '|---|---|---|---|---|---|---|---|---|')


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--case', default='', help='comma-separated case names (default: all)')
    ap.add_argument('--subset', choices=['all', 'ci'], default='all')
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--registration', type=float, default=10.0, help='s of the registration turn')
    ap.add_argument('--json', default='', help='write the result rows here')
    ap.add_argument('--interferers', type=int, default=0, help='people crossing the target (hf_sim n_interferers; '
                    'default 0: a contact then is the fault\'s, not the following\'s, docs/reliability.md)')
    ap.add_argument('--one', default='', help=argparse.SUPPRESS)
    ap.add_argument('--workdir', default='', help=argparse.SUPPRESS)
    ap.add_argument('--list', action='store_true', help='list the cases and exit')
    ap.add_argument('--table', default='', metavar='JSON', help='print the table of a saved run (--json) and exit')
    ap.add_argument('--soak', type=float, default=0.0, metavar='MINUTES', help='run the soak instead')
    ap.add_argument('-v', '--verbose', action='store_true')
    a = ap.parse_args(argv)
    if a.list:
        for c in CASES:
            print('%-22s %-5s %s%s' % (c.name, c.kind, c.fault, ' [ci]' if c.ci else ''))
        return 0
    if a.table:
        rows = json.load(open(a.table))
        if isinstance(rows, dict):           # a soak
            print_soak(rows)
            return 0
        print(HEADER)
        for r in rows:
            print(fmt_row(r))
        npass = sum(r['passed'] for r in rows)
        print('%d passed, %d failed' % (npass, len(rows) - npass))
        return 0
    if a.soak:
        wd = a.workdir or tempfile.mkdtemp(prefix='hf_soak_')
        s = soak(a.soak, a.seed, wd, a.registration, a.verbose, a.interferers)
        print_soak(s)
        if a.json:
            with open(a.json, 'w') as f:
                json.dump(s, f, indent=1, default=str)
        ok = 'error' not in s and s.get('collisions', 1) == 0 and s.get('recovered') == s.get('faults')
        return 0 if ok else 1
    if a.one:
        res = run_case(CASE_BY_NAME[a.one], a.seed, a.workdir, a.registration, a.verbose, a.interferers)
        with open(a.json, 'w') as f:
            json.dump(res, f, default=str)
        return 0
    names = [n for n in a.case.split(',') if n] or [c.name for c in CASES if a.subset == 'all' or c.ci]
    unknown = [n for n in names if n not in CASE_BY_NAME]
    if unknown:
        print('faults.py: unknown case %s (try --list)' % ', '.join(unknown), file=sys.stderr)
        return 2
    rows = []
    print(HEADER, flush=True)
    for i, n in enumerate(names):
        wd = tempfile.mkdtemp(prefix='hf_fault_%s_' % n)
        out = os.path.join(wd, 'result.json')
        cmd = [sys.executable, os.path.abspath(__file__), '--one', n, '--seed', str(a.seed + i), '--json', out,
               '--workdir', wd, '--registration', str(a.registration), '--interferers', str(a.interferers)] + \
            (['-v'] if a.verbose else [])
        try:
            subprocess.run(cmd, timeout=240, cwd=ROOT)
            r = json.load(open(out))
        except (subprocess.TimeoutExpired, OSError, ValueError) as err:
            r = dict(case=n, fault=CASE_BY_NAME[n].fault, expected=CASE_BY_NAME[n].expected, passed=False,
                     why='harness: %s' % err)
        r['workdir'] = wd
        rows.append(r)
        print(fmt_row(r), flush=True)
        if r['passed'] and not a.verbose:
            shutil.rmtree(wd, ignore_errors=True)
    npass = sum(r['passed'] for r in rows)
    if a.json:
        with open(a.json, 'w') as f:
            json.dump(rows, f, indent=1, default=str)
    print('%d passed, %d failed' % (npass, len(rows) - npass))
    return 0 if npass == len(rows) else 1


if __name__ == '__main__':
    sys.exit(main())
