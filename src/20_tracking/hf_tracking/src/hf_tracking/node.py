"""Thin ROS wrapper of `hf_tracking.target_tracker.TargetTracker` (tracking_node)."""
import os
import threading
import time

import actionlib
import numpy as np
import rospy
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from hf_msgs.msg import PersonArray, RegisterAction, RegisterFeedback, RegisterResult, TargetState
from hf_msgs.srv import ClearBank, ClearBankResponse, LoadBank, LoadBankResponse, SaveBank, SaveBankResponse
from std_msgs.msg import Bool, String

from hf_common import convert
from hf_common import types as T
from hf_common.dynamic_params import DynamicParams
from hf_common.params import Param, ParamError, non_negative, positive, validate
from hf_tracking.bank import BankError
from hf_tracking.cfg import ReidConfig, ReidThresholdsConfig
from hf_tracking.target_tracker import SCHEMA as CORE_SCHEMA, TargetTracker

NODE_SCHEMA = {
    'core': Param({}, dict, 'TargetTracker parameters (see the core table)'),
    'bank_file': Param('', str, 'feature bank file: loaded at start when it exists, saved after registration '
                       'and by tracking/save_bank with an empty path ("" = none)'),
    'base_frame': Param('base_link', str, 'frame of tracking/target positions'),
    'tf_timeout': Param(0.1, float, 's to wait for camera -> base_frame', positive),
    'subscribe_cameras': Param(['fisheye', 'rgbd'], list, 'subscribes perception/<camera>/persons for each'),
    'sync_wait': Param(0.1, float, 'wall s an active-camera frame waits for the other cameras\' frames of the same '
                       'stamp, so those go to the tracker first (as in the in-process evaluation); only while '
                       'the cameras\' stamps coincide (simulator, synchronised cameras); 0 = arrival order',
                       non_negative),
    'camera_timeout': Param(1.0, float, 's without a frame from a subscribed camera after which diagnostics '
                            'report that camera silent (WARN, with its name and age)', positive),
}


def _matrix(tf):
    t, q = tf.transform.translation, tf.transform.rotation
    x, y, z, w = q.x, q.y, q.z, q.w
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    M = np.eye(4)
    M[:3, :3] = R
    M[:3, 3] = (t.x, t.y, t.z)
    return M


class TrackingNode:
    def __init__(self):
        raw = rospy.get_param('~', {})
        try:
            self.p = validate(NODE_SCHEMA, raw, where=rospy.get_name())
            self.core = TargetTracker(self.p['core'])
        except (ParamError, ValueError) as err:
            rospy.logfatal(str(err))
            raise rospy.ROSInitException(str(err))
        # One lock around the core and everything published from it: rospy runs each subscription's callbacks
        # in its own thread, so the two cameras' frames arrive concurrently and in either order. The condition
        # lets an active-camera frame wait (sync_wait) for the other cameras' frames of its stamp.
        self.lock = threading.RLock()
        self.cv = threading.Condition(self.lock)
        self._start_reconfigure()
        self._done_stamp = {}           # camera -> stamp of its last frame given to the core
        self._sync_timeouts = 0         # active frames that stopped waiting for another camera
        self.bank_file = os.path.expanduser(self.p['bank_file'])
        self.tf_buffer = tf2_ros.Buffer(rospy.Duration(10.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.tf_cache = {}
        self.pub_target = rospy.Publisher('tracking/target', TargetState, queue_size=5)
        self.pub_need = rospy.Publisher('tracking/need_embeddings', Bool, queue_size=1, latch=True)
        self.pub_tracks = {c: rospy.Publisher('tracking/%s/tracks' % c, PersonArray, queue_size=5)
                           for c in self.p['subscribe_cameras']}
        self.pub_diag = rospy.Publisher('diagnostics', DiagnosticArray, queue_size=1)
        self._need = None
        self._last_diag = rospy.Time(0)
        self._last_info = None
        self._last_frame = {}           # camera -> rospy time of its last frame (silent cameras in diagnostics)
        self._positions = {}            # camera -> (detections, detections without a 3-D position) since the last report
        self._start = rospy.get_time()
        self._bank_problem = ''         # why the bank file was not loaded / saved: in diagnostics until it is
        if self.bank_file and os.path.exists(self.bank_file):
            try:
                b = self.core.load_bank(self.bank_file)
                rospy.loginfo('tracking: loaded bank %s (%s)', self.bank_file, b)
            except BankError as err:
                self._bank_problem = 'bank file rejected: %s; register the target (tracking/register)' % err
                rospy.logerr('tracking: ignoring bank_file: %s', err)
        self._publish_need()
        rospy.Subscriber('following/active_camera', String, self.on_camera, queue_size=1)
        for c in self.p['subscribe_cameras']:
            rospy.Subscriber('perception/%s/persons' % c, PersonArray, self.on_persons, callback_args=c,
                             queue_size=2)
        rospy.Service('tracking/clear_bank', ClearBank, self.on_clear)
        rospy.Service('tracking/save_bank', SaveBank, self.on_save)
        rospy.Service('tracking/load_bank', LoadBank, self.on_load)
        self.action = actionlib.SimpleActionServer('tracking/register', RegisterAction, self.on_register,
                                                   auto_start=False)
        self.action.start()
        # diagnostics also while no frame arrives (all cameras silent); reset=True: a jump back of the clock
        # (a looping bag) restarts the timer instead of ending its thread
        rospy.Timer(rospy.Duration(1.0), lambda _e: self._diagnostics(), reset=True)
        rospy.loginfo('tracking_node: use_reid=%s use_motion=%s use_face=%s use_torso=%s, cameras %s',
                      self.core.cfg['use_reid'], self.core.cfg['use_motion'], self.core.cfg['use_face'],
                      self.core.cfg['use_torso'], ', '.join(self.p['subscribe_cameras']))

    def _start_reconfigure(self):
        """The re-id decision thresholds (~core, cfg/Reid.cfg) and the cosine thresholds per model
        (~core/thresholds, cfg/ReidThresholds.cfg), live; each change is validated by the core's schema."""
        where = rospy.get_name() + '/core'
        thresholds = self.core.cfg['thresholds']
        th_schema = {k: Param(v, float, 'cosine threshold', lambda x: -1.0 <= x <= 1.0)
                     for k, v in thresholds.items()}

        def apply(target):
            def on_change(changed):
                with self.lock:
                    target.update(changed)
            return on_change
        self.dyn = [DynamicParams(ReidConfig, CORE_SCHEMA, self.core.cfg, apply(self.core.cfg), '~core', where),
                    DynamicParams(ReidThresholdsConfig, th_schema, thresholds, apply(thresholds), '~core/thresholds',
                                  where + '/thresholds')]

    # ------------------------------------------------------------------ inputs
    def camera_to_base(self, frame_id):
        if frame_id in self.tf_cache:
            return self.tf_cache[frame_id]
        try:
            tf = self.tf_buffer.lookup_transform(self.p['base_frame'], frame_id, rospy.Time(0),
                                                 rospy.Duration(self.p['tf_timeout']))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException,
                tf2_ros.TransformException) as err:
            rospy.logwarn_throttle(5.0, 'tracking: no tf %s -> %s (%s): positions unknown'
                                   % (frame_id, self.p['base_frame'], err))
            return None
        M = _matrix(tf)
        self.tf_cache[frame_id] = M      # camera mounts are static
        return M

    def on_camera(self, msg):
        with self.lock:
            try:
                self.core.set_active_camera(msg.data)
            except ValueError as err:
                rospy.logwarn('tracking: following/active_camera: %s', err)
            self._publish_need()

    def _others_pending(self, camera, stamp):
        """Cameras synchronised with `camera` (their last frame had its last stamp) whose frame of `stamp`
        has not reached the core yet."""
        mine = self._done_stamp.get(camera)
        if mine is None:
            return []
        return [c for c, s in self._done_stamp.items() if c != camera and s == mine and s < stamp]

    def _wait_for_others(self, camera, stamp):
        """Called with the lock held: the frames of one stamp go to the core inactive cameras first, the
        active camera last (the evaluation's order), so its TargetInfo includes this step's other frames."""
        if self.p['sync_wait'] <= 0 or camera != self.core.active:
            return
        deadline = time.monotonic() + self.p['sync_wait']
        while self._others_pending(camera, stamp) and not rospy.is_shutdown():
            left = deadline - time.monotonic()
            if left <= 0:
                self._sync_timeouts += 1
                rospy.logdebug('tracking: %s frame %.3f stopped waiting for %s', camera, stamp,
                               ', '.join(self._others_pending(camera, stamp)))
                return
            self.cv.wait(left)

    def on_persons(self, msg, camera):
        if msg.camera and msg.camera != camera:
            rospy.logwarn_throttle(5.0, 'tracking: PersonArray on perception/%s/persons says camera %r: '
                                   'using %s' % (camera, msg.camera, camera))
        self._last_frame[camera] = rospy.get_time()
        n_pos = sum(1 for q in msg.persons if np.isfinite([q.position.x, q.position.y, q.position.z]).all())
        seen, without = self._positions.get(camera, (0, 0))
        self._positions[camera] = (seen + len(msg.persons), without + len(msg.persons) - n_pos)
        frame = convert.frame_from_msg(msg)
        frame.camera = camera
        M = self.camera_to_base(msg.header.frame_id)
        stamp = float(frame.stamp)
        with self.cv:
            self._wait_for_others(camera, stamp)
            info = self.core.update(frame, M)
            self._done_stamp[camera] = max(stamp, self._done_stamp.get(camera, -float('inf')))
            self.cv.notify_all()
            tracks = self.core.tracks(camera)
            warnings = self.core.pop_warnings()
            active = self.core.active
            for w in warnings:
                rospy.logwarn('tracking: %s', w)
            # published under the lock: tracking/target goes out in the order the core produced it
            if tracks is not None and tracks.stamp == frame.stamp and camera in self.pub_tracks:
                self.pub_tracks[camera].publish(convert.frame_to_msg(tracks, header=msg.header))
            if camera == active:
                out = convert.target_to_msg(info, self.p['base_frame'])
                out.header.stamp = msg.header.stamp
                self.pub_target.publish(out)
                self._last_info = info
            self._publish_need()
        self._diagnostics()

    def _publish_need(self):
        with self.lock:
            need = bool(self.core.need_embeddings)
        if need != self._need:
            self._need = need
            self.pub_need.publish(Bool(need))

    def _diagnostics(self):
        now = rospy.Time.now()
        if (now - self._last_diag).to_sec() < 1.0:
            return
        self._last_diag = now
        info = self._last_info
        ds = DiagnosticStatus(name='hf_tracking', hardware_id='tracking_node')
        state = T.STATE_NAMES[info.state] if info else 'no frames'
        ds.level = DiagnosticStatus.OK if info and info.state in (T.TRACKING, T.REGISTERING) else DiagnosticStatus.WARN
        ds.message = '%s: %s' % (state, info.message if info else '')
        if self._bank_problem:
            ds.level = max(ds.level, DiagnosticStatus.ERROR if self.core.bank is None else DiagnosticStatus.WARN)
            ds.message += ' (%s)' % self._bank_problem
        t = now.to_sec()
        silent = []
        for cam in self.p['subscribe_cameras']:
            age = t - self._last_frame.get(cam, self._start)
            if age > self.p['camera_timeout']:
                silent.append('no frames from %s for %.1f s' % (cam, age))
        # every detection of a camera without a 3-D position (an all-NaN depth image, a bad camera_info)
        positions, self._positions = self._positions, {}
        for cam, (n, bad) in sorted(positions.items()):
            if n and bad == n:
                silent.append('%s: none of %d detections has a 3-D position (depth invalid?)' % (cam, n))
        if silent:
            ds.level = max(ds.level, DiagnosticStatus.WARN)
            ds.message += '; ' + '; '.join(silent)
        with self.lock:
            ds.values = [KeyValue('active_camera', self.core.active),
                         KeyValue('sync_timeouts', str(self._sync_timeouts)),
                         KeyValue('bank', repr(self.core.bank)),
                         KeyValue('rejected', repr(self.core.rejected))]
        arr = DiagnosticArray(status=[ds])
        arr.header.stamp = now
        self.pub_diag.publish(arr)

    # ------------------------------------------------------------------ services
    def _path(self, path):
        return os.path.expanduser(path) if path else self.bank_file

    def on_clear(self, _req):
        with self.lock:
            self.core.clear_bank()
        self._publish_need()
        return ClearBankResponse(True, 'bank and target cleared (file on disk kept)')

    def on_save(self, req):
        path = self._path(req.path)
        if not path:
            return SaveBankResponse(False, 'no path given and no bank_file configured', '')
        try:
            with self.lock:
                out = self.core.save_bank(path)
        except BankError as err:
            return SaveBankResponse(False, str(err), '')
        return SaveBankResponse(True, 'saved', out)

    def on_load(self, req):
        path = self._path(req.path)
        if not path:
            return LoadBankResponse(False, 'no path given and no bank_file configured', 0, 0)
        try:
            with self.lock:
                b = self.core.load_bank(path)
        except BankError as err:
            rospy.logwarn('tracking: load_bank rejected: %s', err)
            return LoadBankResponse(False, str(err) + ' (current bank kept)', 0, 0)
        self._bank_problem = ''
        self._publish_need()
        return LoadBankResponse(True, 'loaded %s' % path, len(b.face), len(b.torso))

    # ------------------------------------------------------------------ registration action
    def on_register(self, goal):
        try:
            with self.lock:
                self.core.start_registration(goal.duration, goal.face_bank_size, goal.torso_bank_size, goal.camera)
        except ValueError as err:
            self.action.set_aborted(RegisterResult(success=False, message=str(err)))
            return
        self._publish_need()
        rate = rospy.Rate(10.0, reset=True)        # a jump back of the clock must not end the registration
        res = None
        while not rospy.is_shutdown():
            with self.lock:
                res = self.core.registration_result()
                fb = self.core.registration_feedback()
            if res is not None:
                break
            if self.action.is_preempt_requested():
                with self.lock:
                    self.core.cancel_registration('registration cancelled by the client')
                    res = self.core.registration_result()
                self._publish_need()
                self.action.set_preempted(self._result(res))
                return
            if fb is not None:
                self.action.publish_feedback(RegisterFeedback(progress=fb.progress, bin_names=fb.bin_names,
                                                              samples_per_bin=fb.samples_per_bin,
                                                              track_id=fb.track_id, message=fb.message))
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                return
        if res is None:
            return
        self._publish_need()
        out = self._result(res)
        if res.success and self.bank_file:
            try:
                with self.lock:
                    if self.core.bank is not None:
                        out.bank_file = self.core.save_bank(self.bank_file)
                self._bank_problem = ''
            except BankError as err:
                # the bank is used from memory; the file on disk (an older bank, if any) is left as it was
                out.message += '; NOT saved: %s' % err
                self._bank_problem = 'bank NOT saved: %s (in use from memory; the file keeps the old bank)' % err
        (rospy.loginfo if res.success else rospy.logwarn)('tracking: registration %s: %s',
                                                          'succeeded' if res.success else 'failed', out.message)
        if res.success:
            self.action.set_succeeded(out)
        else:
            self.action.set_aborted(out)

    @staticmethod
    def _result(res):
        return RegisterResult(success=res.success, message=res.message, bank_file=res.bank_file,
                              face_samples=res.face_samples, torso_samples=res.torso_samples,
                              samples_per_bin=list(res.samples_per_bin))


def main():
    rospy.init_node('tracking_node')
    try:
        TrackingNode()
    except rospy.ROSInitException:
        return 1
    rospy.spin()
    return 0
