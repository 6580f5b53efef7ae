"""The evaluation harness (metrics + lockstep loop) against small fakes: no ROS, no shared data.
The real cores are exercised by tests/evaluation (CI subset) and the closed-loop rostest."""
import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from hf_common import types as T
from hf_following.controller import FollowingController
from hf_evaluation import metrics as M
from hf_evaluation.cli import table_markdown
from hf_evaluation.runner import (Components, TrialSpec, _reid_delay, fresh_people, people_in_odom,
                                  run_trial)
from hf_sim.simulation import GroundTruth, Observation
from hf_tracking.target_tracker import RegistrationResult


def rows_rec(n=200, dt=0.05, dist=1.5, tracking=True, stack_on='target', behind_after=None, lidar_offset=0.0):
    rec = M.TrialRecorder(lidar_range_offset=lidar_offset)
    for i in range(n):
        t = i * dt
        tx, ty = 2.0 + t, 0.0
        rx = tx - dist
        if behind_after is not None and t > behind_after:
            rx = tx - 6.0
        ix, iy = tx, 3.0
        s = (tx, ty) if stack_on == 'target' else (ix, iy)
        rec.add(t, (rx, 0.0), 0.0, 1.0, (tx, ty), [(ix, iy)], tracking, s, 0.8 + 0.1 * math.sin(t))
    return rec


def test_metrics_follow_ok():
    m = M.trial_metrics(rows_rec())
    assert m['avg_speed'] == pytest.approx(1.0)
    assert m['avg_follow_dist_centre'] == pytest.approx(1.5)
    assert m['avg_follow_dist'] == pytest.approx(1.5 - M.PERSON_RADIUS)
    assert not m['lost'] and not m['wrong_person']
    assert m['min_obstacle_dist'] == pytest.approx(0.7, abs=0.02)
    assert m['min_obstacle_clearance'] == pytest.approx(0.7, abs=0.02)


def test_obstacle_distance_is_the_lidar_range_and_clearance_is_kept():
    """The paper's figure is a lidar range (sensor origin -> obstacle): clearance + footprint radius for a
    lidar on the base centre; the footprint clearance stays beside it."""
    m = M.trial_metrics(rows_rec(lidar_offset=0.3))
    assert m['min_obstacle_dist'] == pytest.approx(1.0, abs=0.02)
    assert m['avg_obstacle_dist'] == pytest.approx(m['avg_obstacle_clearance'] + 0.3)
    assert m['min_obstacle_clearance'] == pytest.approx(0.7, abs=0.02)
    robot = {'footprint_radius': 0.3, 'sensors': {'lidar': {'xyz': [0.0, 0.0, 0.55]}}}
    assert M.lidar_range_offset(robot) == pytest.approx(0.3)
    robot['sensors']['lidar']['xyz'] = [0.1, 0.0, 0.55]        # off-centre lidar: nearer the front obstacles
    assert M.lidar_range_offset(robot) == pytest.approx(0.2)
    a = M.aggregate([m, M.trial_metrics(rows_rec())])
    assert a['min_obstacle_clearance'] == pytest.approx(0.7, abs=0.02)
    assert a['min_obstacle_dist'] == pytest.approx(0.7, abs=0.02)


def test_target_walking_figures_leave_out_the_standing():
    """The target walks 1.2 m/s for 5 s with the robot 1.5 m behind at its speed, then both stand 5 s,
    the robot 1.0 m from it: the headline speed counts only the walking, the all-steps reading the standing too."""
    rec = M.TrialRecorder(person_radius=0.2)
    dt = 0.05
    for i in range(200):
        t = i * dt
        tx = 1.2 * min(t, 5.0)
        rx = tx - 1.5 if t <= 5.0 else tx - 1.0
        v = 1.2 if t <= 5.0 else 0.0
        rec.add(t, (rx, 0.0), 0.0, v, (tx, 0.0), [(0.0, 5.0)], True, (tx, 0.0), 1.0)
    m = M.trial_metrics(rec)
    assert m['avg_speed'] == pytest.approx(1.2, abs=1e-6)
    assert m['avg_speed_all_steps'] == pytest.approx(0.6, abs=0.02)
    assert m['avg_follow_dist_centre'] == pytest.approx(1.25, abs=0.02)
    assert m['avg_follow_dist'] == pytest.approx(1.05, abs=0.02)           # to the body's surface
    assert m['avg_follow_dist_target_walking'] == pytest.approx(1.3, abs=1e-6)
    assert m['target_avg_speed'] == pytest.approx(1.2, abs=0.02)
    assert m['target_avg_speed_walking'] == pytest.approx(1.2, abs=0.02)
    assert m['speed_ratio_walking'] == pytest.approx(1.0, abs=0.02)
    # the target's own speed over all followed steps (it stands half the trial)
    assert m['target_avg_speed_followed'] == pytest.approx(0.6, abs=0.03)
    a = M.aggregate([m, m])
    assert a['avg_speed'] == pytest.approx(1.2, abs=1e-6)
    assert a['speed_ratio_walking'] == pytest.approx(1.0, abs=0.02)
    row = table_markdown({'ours': {'markers': a}}, ['ours'], ['markers']).strip().splitlines()[-1]
    assert row.startswith('| Ours | 1.20 / ') and row.endswith('| %.2f | %.2f | 1.30 | %.2f | %.2f |' % (
        a['speed_ratio_walking'], a['target_avg_speed_walking'], a['avg_speed_all_steps'],
        a['avg_follow_dist_centre']))


def test_follow_distance_is_the_lidar_range_to_the_body():
    """An off-centre lidar 0.2 m ahead and a 0.25 m body: 2.0 m centre to centre reads 1.55 m."""
    rec = M.TrialRecorder(lidar_xy=(0.2, 0.0), person_radius=0.25)
    for i in range(40):
        t = 0.05 * i
        rec.add(t, (t, 0.0), 0.0, 1.0, (t + 2.0, 0.0), [], True, (t + 2.0, 0.0), 1.0)
    m = M.trial_metrics(rec)
    assert m['avg_follow_dist'] == pytest.approx(1.55)
    assert m['avg_follow_dist_centre'] == pytest.approx(2.0)
    # facing away (yaw pi): the mount is 0.2 m behind the centre, the range grows
    assert M.sensor_ranges([dict(rx=0.0, ry=0.0, ryaw=math.pi, tx=2.0, ty=0.0)], (0.2, 0.0), 0.25)[0] == \
        pytest.approx(1.95)


def test_metrics_lost_and_wrong():
    m = M.trial_metrics(rows_rec(n=400, behind_after=8.0))    # 12 s far behind
    assert m['lost']
    m = M.trial_metrics(rows_rec(stack_on='interferer'))
    assert m['wrong_person']
    m = M.trial_metrics(rows_rec(stack_on='interferer', tracking=False))   # not claiming tracking
    assert not m['wrong_person']


def test_aggregate_and_table():
    a = M.aggregate([M.trial_metrics(rows_rec()), M.trial_metrics(rows_rec(stack_on='interferer'))])
    assert a['trials'] == 2 and a['wrong_person'] == 1 and a['lost'] == 0
    assert set(a) == set(M.METRIC_KEYS) | set(M.SECOND_READING_KEYS) | set(M.CLEARANCE_KEYS) | set(M.WALKING_KEYS)
    md = table_markdown({'ours': {'markers': a}}, ['ours'], ['markers'])
    assert '| Ours |' in md and '/ 0.92' in md
    json.dumps(a)


# ---------------------------------------------------------------- fakes for the lockstep loop
class FakeSim:
    """Target walks along +x at 1.4 m/s after a 1 s registration phase; an interferer crosses."""

    def __init__(self, walk_time=15.0, wall_y=-1.5):
        self.t = 0.0
        self.robot = [0.0, 0.0, 0.0]
        self.v = self.w = 0.0
        self.walk_time = walk_time
        self.wall_y = wall_y
        self.need_embeddings = False
        self.world = None

    def people(self):
        tw = max(0.0, self.t - 1.0)
        target = (1.8 + 1.4 * tw, 0.0, 0.0)
        inter = (10.0, 4.0 - 0.8 * tw, -math.pi / 2)
        return target, inter

    def step(self, v, w):
        dt = 0.05
        self.t += dt
        self.v, self.w = v, w
        x, y, yaw = self.robot
        self.robot = [x + v * math.cos(yaw) * dt, y + v * math.sin(yaw) * dt, yaw + w * dt]
        target, inter = self.people()
        phase = 'registration' if self.t < 1.0 else ('walking' if self.t < 1.0 + self.walk_time else 'done')
        x, y, yaw = self.robot
        persons = []
        for name, p in (('target', target), ('interferer', inter)):
            dx, dy = p[0] - x, p[1] - y
            bx = math.cos(yaw) * dx + math.sin(yaw) * dy
            by = -math.sin(yaw) * dx + math.cos(yaw) * dy
            d = math.hypot(bx, by)
            if bx <= 0.1:
                continue
            h = min(470.0, 262.0 * 1.75 / d)
            u = 320 - 262.0 * math.atan2(by, bx)
            persons.append(T.Person(bbox=(u - h / 6, 240 - h / 2, h / 3, h), position=(bx, by, 0.0),
                                    track_id=1 if name == 'target' else 2))
        frame = T.PersonFrame(stamp=self.t, camera='fisheye', frame_id='fisheye_optical_frame',
                              image_width=640, image_height=480, persons=persons)
        rgbd = T.PersonFrame(stamp=self.t, camera='rgbd', frame_id='rgbd_optical_frame',
                             image_width=640, image_height=480, persons=persons)
        # hf_sim's own types: the runner reads their fields, nothing else
        gt = GroundTruth(phase=phase, robot_pose=tuple(self.robot), robot_twist=(v, w),
                         people=[dict(name='t', role='target', x=target[0], y=target[1], yaw=target[2], radius=0.22),
                                 dict(name='i', role='interferer', x=inter[0], y=inter[1], yaw=inter[2],
                                      radius=0.22)],
                         collisions=[], min_obstacle_distance=abs(y - self.wall_y) - 0.3, nearest_obstacle='',
                         in_contact=[])
        return Observation(t=self.t, frames={'fisheye': frame, 'rgbd': rgbd}, obstacle_points=np.zeros((0, 2)),
                           obstacle_points_new=True, odom=(x, y, yaw, v, w), odom_samples=[],
                           camera_to_base={'fisheye': np.eye(4), 'rgbd': np.eye(4)}, truth=gt)


class FakeTracker:
    """Perfect tracker: person with track_id 1 is the target (or 2 when `swap`)."""

    def __init__(self, swap=False):
        self.camera = 'fisheye'
        self.registered = False
        self.want = 2 if swap else 1
        self.need_embeddings = False

    def set_odom_pose(self, pose):
        self.odom_pose = pose             # the runner passes the odom pose of the frames (TargetTracker's API)

    def start_registration(self, *a):
        self.registered = True

    def registration_result(self):
        return RegistrationResult(True, 'registered') if self.registered else None

    def set_active_camera(self, cam):
        self.camera = cam

    def update(self, frame, c2b):
        if frame.camera != self.camera:
            return getattr(self, 'info', T.TargetInfo(stamp=frame.stamp))
        self.info = self._update(frame)
        return self.info

    def _update(self, frame):
        for p in frame.persons:
            if p.track_id == self.want:
                return T.TargetInfo(stamp=frame.stamp, state=T.TRACKING, camera=frame.camera, target_track_id=1,
                                    bbox=p.bbox, image_width=640, image_height=480, position=p.position)
        return T.TargetInfo(stamp=frame.stamp, state=T.REIDENTIFYING, camera=frame.camera)


def fake_servo(info, camera, camera_to_base=None):
    d = math.hypot(info.position[0], info.position[1])
    return (max(0.0, min(1.6, 1.2 * (d - 1.3))), 1.5 * math.atan2(info.position[1], info.position[0]))


def fake_planner(pose, vel, request, obstacles, now, people=None, obstacles_stamp=None):
    kind, val = request
    status = {'intervened': False, 'reason': '', 'nominal': (math.nan, math.nan), 'min_clearance': math.nan}
    if kind == 'velocity':
        return val[0], val[1], status
    dx, dy = val[0] - pose[0], val[1] - pose[1]
    err = math.atan2(dy, dx) - pose[2]
    err = (err + math.pi) % (2 * math.pi) - math.pi
    d = math.hypot(dx, dy)
    return min(1.6, 1.2 * d) * max(0.0, math.cos(err)), 2.0 * err, status


def comps(swap=False, action_mode='both', **controller):
    return Components(FakeSim(), FakeTracker(swap), FollowingController(dict(action_mode=action_mode, **controller)),
                      fake_servo, fake_planner, {})


@pytest.mark.parametrize('action_mode', ['both', 'servo_only', 'planner_only'])
def test_closed_loop_with_fakes_follows(action_mode):
    r = run_trial(TrialSpec('ours', 'markers', 0, 0, 'fake', record_trace=True), comps(action_mode=action_mode))
    assert r['ok'], r.get('traceback')
    assert not r['lost'] and not r['wrong_person'] and r['collisions'] == 0
    assert 0.8 < r["avg_speed"] < 1.6
    assert 0.8 < r['avg_follow_dist'] < 3.0
    if action_mode == 'both':
        # the servo feed-forward keeps the robot close enough that it stays on the fisheye; the pure servo
        # law lags, the box shrinks below 45 % and the controller switches to rgbd
        assert {s['camera'] for s in r['trace']} == {'fisheye'}
        r0 = run_trial(TrialSpec('ours', 'markers', 0, 0, 'fake', record_trace=True),
                       comps(action_mode=action_mode, servo_feedforward=0.0))
        assert r0['ok'] and not r0['lost'], r0.get('traceback')
        assert {s['camera'] for s in r0['trace']} == {'fisheye', 'rgbd'}
        assert r['avg_follow_dist'] < r0['avg_follow_dist'] - 0.1


def test_closed_loop_detects_wrong_person():
    r = run_trial(TrialSpec('ours', 'markers', 0, 0, 'fake'), comps(swap=True))
    assert r['ok'], r.get('traceback')
    assert r['wrong_person']


def test_broken_component_is_reported_not_raised():
    c = comps()
    c.tracker = None
    r = run_trial(TrialSpec('ours', 'markers', 0, 0, 'fake'), c)
    assert not r['ok'] and 'AttributeError' in r['error']


def test_report_files(tmp_path):
    from hf_evaluation import report
    r = run_trial(TrialSpec('ours', 'courses', 0, 0, 'fake', record_trace=True), comps())
    out = report.write_metrics(str(tmp_path / 'metrics.json'), r)
    assert set(out['ours']['courses']) == (set(M.METRIC_KEYS) | set(M.SECOND_READING_KEYS) | set(M.CLEARANCE_KEYS)
                                           | set(M.WALKING_KEYS))
    report.plot_paths(str(tmp_path / 'p.png'), r['trace'])
    report.plot_timeline(str(tmp_path / 't.png'), r['trace'])
    assert (tmp_path / 'p.png').stat().st_size > 1000 and (tmp_path / 't.png').stat().st_size > 1000


def test_reid_latency_holds_embedding_frames_and_drops_the_camera_meanwhile():
    fr = lambda t, emb: SimpleNamespace(stamp=t, embeddings_computed=emb)
    busy = {}
    out = _reid_delay({'fisheye': fr(0.0, False), 'rgbd': fr(0.0, True)}, busy, 0.0, 0.125)
    assert list(out) == ['fisheye'] and 'rgbd' in busy          # the rgbd frame is in the re-id models
    out = _reid_delay({'fisheye': fr(0.05, True), 'rgbd': fr(0.05, False)}, busy, 0.05, 0.125)
    assert out == {}                                            # rgbd frame dropped, fisheye now busy
    out = _reid_delay({'fisheye': fr(0.10, False), 'rgbd': fr(0.10, False)}, busy, 0.10, 0.125)
    assert out == {}
    out = _reid_delay({'fisheye': fr(0.15, False), 'rgbd': fr(0.15, False)}, busy, 0.15, 0.125)
    assert out['rgbd'].stamp == 0.0 and 'fisheye' not in out    # released with its own (old) stamp
    out = _reid_delay({'fisheye': fr(0.20, False), 'rgbd': fr(0.20, False)}, busy, 0.20, 0.125)
    assert out['fisheye'].stamp == 0.05 and out['rgbd'].stamp == 0.20 and not busy


def test_people_for_the_planner_are_the_detections_in_odom():
    """The planner's people: every finite detection of a fresh camera frame, camera -> base -> odom."""
    c2b = np.eye(4)
    c2b[:3, :3] = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]       # optical (z forward, x right) -> base
    c2b[:3, 3] = [0.2, 0.0, 0.9]
    fr = T.PersonFrame(stamp=3.0, camera='rgbd', frame_id='rgbd_optical_frame', image_width=640,
                       image_height=480, persons=[T.Person(bbox=(0, 0, 1, 1), position=(0.5, 0.0, 2.0)),
                                                  T.Person(bbox=(0, 0, 1, 1))])   # NaN position: skipped
    xy = people_in_odom(fr, c2b, (1.0, 2.0, math.pi / 2))
    # base (2.2, -0.5) rotated by 90 deg -> (0.5, 2.2), + (1, 2)
    assert xy.shape == (1, 2) and xy[0] == pytest.approx([1.5, 4.2])
    assert fresh_people({'rgbd': (3.0, xy)}, 3.4)[1].shape == (1, 2)
    assert fresh_people({'rgbd': (3.0, xy)}, 3.6) is None
    both = fresh_people({'rgbd': (3.0, xy), 'fisheye': (3.2, np.zeros((0, 2)))}, 3.4)
    assert both[0] == 3.0 and both[1].shape == (1, 2)

    seen = []

    def recording_planner(pose, vel, request, obstacles, now, people=None, obstacles_stamp=None):
        seen.append((tuple(pose), people))
        return fake_planner(pose, vel, request, obstacles, now)

    c = comps()
    c = Components(c.sim, c.tracker, c.controller, c.servo, recording_planner, {})
    r = run_trial(TrialSpec('ours', 'markers', 0, 0, 'fake', record_trace=True), c)
    assert r['ok'], r.get('traceback')
    with_people = [p for _, p in seen if p is not None and len(p[1])]
    assert len(with_people) > 0.9 * len(seen)
    # the fake sim's target (world = odom there) is among them
    last = r['trace'][-1]
    assert np.min(np.hypot(*(with_people[-1][1] - np.asarray(last['target'])).T)) < 0.3


def test_overrides_are_checked_a_misspelled_key_is_an_error():
    from hf_evaluation.runner import check_overrides
    ok = {'controller': {'goal_lead_time': 0.0}, 'robot_limits': {'max_acc': 2.0}, 'reid_latency': 0.1}
    assert check_overrides(ok) is ok
    with pytest.raises(ValueError, match="did you mean 'controller'"):
        check_overrides({'controler': {'goal_lead_time': 0.0}})
    with pytest.raises(ValueError, match="unknown limit 'max_ac'"):
        check_overrides({'robot_limits': {'max_ac': 2.0}})
    with pytest.raises(ValueError, match='must be a JSON object'):
        check_overrides({'planner': 1.0})
    # run_trial reports it as a failed trial, it does not run the defaults
    r = run_trial(TrialSpec('ours', 'markers', 0, 0, 'fake', overrides={'scenaro': {}}), comps())
    assert not r['ok'] and 'scenaro' in r['error']


def test_cli_rejects_a_misspelled_override():
    from hf_evaluation.cli import parse_args
    with pytest.raises(SystemExit):
        parse_args(['--override', '{"contoller": {}}'])
    assert parse_args(['--override', '{"robot_limits": {"max_acc": 2.0}}']).override == {'robot_limits': {'max_acc': 2.0}}



def test_camera_grab_puts_the_cameras_side_by_side(tmp_path):
    import cv2
    from hf_evaluation import report
    fe = np.full((480, 640, 3), 40, np.uint8)
    rg = np.full((240, 320, 3), 200, np.uint8)
    shape = report.write_camera_grab(str(tmp_path / 'cameras.png'), [fe, rg], ['fisheye', 'rgbd'])
    im = cv2.imread(str(tmp_path / 'cameras.png'))
    assert shape == im.shape == (480, 1280, 3)
    assert abs(int(im[400, 100, 0]) - 40) <= 1 and abs(int(im[400, 1000, 0]) - 200) <= 1
    assert report.write_camera_grab(str(tmp_path / 'none.png'), []) is None
    with pytest.raises(ValueError):
        report.write_camera_grab(str(tmp_path / 'bad.png'), [np.zeros((4, 4), np.uint8)])


def test_registration_bins_named_for_the_demo_metrics():
    pytest.importorskip('rospy')
    pytest.importorskip('actionlib')
    from hf_evaluation.run_monitor import registration_bins
    res = SimpleNamespace(samples_per_bin=[3, 0, 5, 2, 3, 3, 3, 9])
    assert registration_bins(res) == ['front', 'left', 'back', 'back_right', 'right', 'front_right']
    assert registration_bins(res, min_per_bin=6) == ['front_right']

def test_crowd_condition_settings_and_overrides_on_top():
    from hf_evaluation.runner import trial_scenario, trial_sim_params
    spec = TrialSpec('ours', 'crowd', 0, 0, 'office_a')
    scn = trial_scenario(spec)
    assert scn['condition'] == 'crowd' and scn['n_interferers'] == 3 and not scn['target_adapt']
    assert (scn['target_speed_min'], scn['target_speed_max']) == (1.4, 1.8)
    assert trial_sim_params(spec) == {'torso_similarity': 0.9}
    ov = TrialSpec('ours', 'crowd', 0, 0, 'office_a', overrides={'scenario': {'condition': 'markers', 'n_interferers': 2},
                                                                   'sim': {'slip': 0.1}})
    assert trial_scenario(ov)['condition'] == 'crowd' and trial_scenario(ov)['n_interferers'] == 2
    assert trial_sim_params(ov) == {'torso_similarity': 0.9, 'slip': 0.1}
    assert trial_scenario(TrialSpec('ours', 'courses', 0, 0, 'office_a')) == {'condition': 'courses'}
    with pytest.raises(ValueError, match='unknown condition'):
        trial_scenario(TrialSpec('ours', 'crowdy', 0, 0, 'office_a'))


def test_the_runner_takes_hf_sims_observation_only():
    c = comps()

    class Untyped(FakeSim):
        def step(self, v, w):
            return SimpleNamespace(**vars(super().step(v, w)))
    c.sim = Untyped()
    r = run_trial(TrialSpec('ours', 'markers', 0, 0, 'fake'), c)
    assert not r['ok'] and 'not an hf_sim Observation' in r['error']


def test_cli_bad_input_is_exit_2_before_any_trial(tmp_path, capsys):
    from hf_evaluation import cli
    out = tmp_path / 'out'
    for argv, msg in ((['--condition', 'crowdd'], 'unknown condition'), (['--variants', 'ours,wo_x'], 'unknown variant'),
                      (['--world', 'office_z'], "world 'office_z' does not load"),
                      (['--override', '{"scenaro": {}}'], "did you mean 'scenario'")):
        with pytest.raises(SystemExit) as e:
            cli.main(argv + ['--trials', '1', '--out', str(out)])
        assert e.value.code == 2, argv
        assert msg in capsys.readouterr().err, argv
        assert not out.exists(), argv            # nothing ran, nothing written


def test_world_groups_and_heldout_cells():
    from hf_evaluation import cli
    from hf_evaluation.paper import HELDOUT_WORLDS, TUNED_WORLDS
    assert cli.select_worlds('tuned') == list(TUNED_WORLDS)
    assert cli.select_worlds('heldout,office_a') == list(HELDOUT_WORLDS) + ['office_a']
    assert cli.cell_key('markers', 'office_b') == 'markers' and cli.cell_key('crowd', 'lab_doors') == 'crowd@heldout'
    assert cli.cell_key('courses', '/somewhere/their_world.yaml') == 'courses@heldout'
    a = M.aggregate([M.trial_metrics(rows_rec())])
    md = cli.table_markdown({'ours': {'markers': a, 'markers@heldout': a, 'crowd': a}}, ['ours'], ['markers', 'crowd'],
                            {'markers@heldout': ['lab_doors']})
    heads = [l for l in md.splitlines() if l.startswith('### ')]
    assert heads == ['### Target walking to random markers (markers)',
                     '### Target walking to random markers (markers), held-out worlds (lab_doors): not tuned in',
                     '### Crowd: brisk target on the courses, look-alike, crosser and companion (crowd)']
    crowd_row = md.strip().splitlines()[-1]
    assert crowd_row.startswith('| Ours | 1.00 / – |') and '| 0/1 / – |' in crowd_row
    trials = [dict(M.trial_metrics(rows_rec()), ok=True, variant='ours', condition='markers', trial=i, world=w)
              for i, w in enumerate(['office_a', 'lab_doors', 'lab_doors'])]
    wt = cli.world_table_markdown(trials, ['ours'], ['markers'])
    assert '| Ours | markers | lab_doors | heldout | 2 |' in wt and '| Ours | markers | office_a | tuned | 1 |' in wt
