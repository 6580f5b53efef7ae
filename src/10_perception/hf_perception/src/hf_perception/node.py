"""ROS wrapper of PerceptionPipeline: one node per camera ('fisheye' or 'rgbd', private param `camera`).

Subscribes (relative names, docs/interfaces.md): <cam>/image_raw (fisheye) or rgbd/rgb/image_raw +
rgbd/depth/image_raw (rgbd), the matching camera_info, tracking/need_embeddings (latched Bool),
following/active_camera (latched String), and for the annotated image tracking/<cam>/tracks and tracking/target.
Publishes perception/<cam>/persons, perception/<cam>/debug_image (the annotated camera image: boxes, keypoints,
scores, track IDs and the target; drawn only when subscribed, at most debug_image_rate, scaled by
debug_image_scale), diagnostics (1 Hz).
Images are never queued: queue_size 1 with a large buff_size, so a slow frame makes the node skip to the
newest one. Depth images are queued (depth_buffer) and paired with the rgb frame by stamp.
"""
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from sensor_msgs.msg import CameraInfo, Image
from std_msgs.msg import Bool, String

from hf_common.convert import frame_to_msg
from hf_msgs.msg import PersonArray, TargetState
from hf_common.params import Param, ParamError, non_negative, one_of, positive
from hf_common.ros_params import load_private_params
from hf_perception.camera import CameraModel, CameraModelError, transform_from_xyz_quat
from hf_perception.depth_sync import DepthBuffer
from hf_perception.embedding_gate import EmbeddingGate
from hf_perception.image_convert import ImageFormatError, to_bgr, to_depth_m
from hf_perception.models import ModelError
from hf_perception.pipeline import SCHEMA as PIPELINE_SCHEMA, PerceptionPipeline

NODE_SCHEMA = {
    'camera': Param('fisheye', str, "which camera this node serves: 'fisheye' or 'rgbd'",
                    one_of('fisheye', 'rgbd')),
    'frame_id': Param('', str, 'frame of the output; empty = the image header frame_id'),
    'base_frame': Param('base_link', str, 'fisheye: floor frame for the ground-plane position (tf)'),
    'embedding_rate': Param(0.0, float, 'Hz: compute embeddings at this rate even when not needed '
                            '(0 = only while tracking/need_embeddings is true)', non_negative),
    'max_embedding_rate': Param(8.0, float, 'Hz: cap on embedding frames while needed (0 = every frame)',
                                non_negative),
    'embeddings_only_when_active': Param(True, bool, 'need-driven embeddings only on the camera named by '
                                         'following/active_camera (both until it is received)'),
    'depth_max_dt': Param(0.1, float, 'rgbd: largest |stamp difference| rgb vs depth, seconds', positive),
    'depth_wait': Param(0.05, float, 'rgbd: seconds an rgb frame waits for a depth image of its stamp that has '
                        'not arrived yet (then the nearest buffered one within depth_max_dt)', non_negative),
    'depth_buffer': Param(10, int, 'rgbd: depth images kept for pairing by stamp', positive),
    'debug_image_rate': Param(2.0, float, 'Hz cap of perception/<cam>/debug_image (0 = off)', non_negative),
    'debug_image_scale': Param(1.0, float, 'size of perception/<cam>/debug_image relative to the camera image '
                               '(the demo records 0.5: a quarter of the bytes)', lambda x: 0.05 <= x <= 1.0,
                               'in [0.05, 1]'),
    'log_timing': Param(False, bool, 'log per-stage latency every 10 s'),
}
SCHEMA = dict(NODE_SCHEMA, **PIPELINE_SCHEMA)
TOPICS = {'fisheye': {'image': 'fisheye/image_raw', 'info': 'fisheye/camera_info'},
          'rgbd': {'image': 'rgbd/rgb/image_raw', 'info': 'rgbd/rgb/camera_info',
                   'depth': 'rgbd/depth/image_raw'}}


class PerceptionNode:
    def __init__(self):
        self.p = load_private_params(SCHEMA)
        self.camera = cam = self.p['camera']
        self.pipe = None
        self.error = ''
        try:
            self.pipe = PerceptionPipeline({k: self.p[k] for k in PIPELINE_SCHEMA}, where=rospy.get_name())
        except (ModelError, ParamError, OSError, ImportError) as err:
            self.error = 'models not loaded, publishing nothing: %s' % err
            rospy.logerr(self.error)
        self.need = False
        self.active = None
        self.cam_model = None
        self.cam_to_base = None
        self.depth = DepthBuffer(self.p['depth_buffer'])   # rgb frames are paired by stamp
        self.gate = EmbeddingGate(self.p['embedding_rate'], self.p['max_embedding_rate'],
                                  self.p['embeddings_only_when_active'])
        self.last_debug = -1e9
        self.warnings = {}
        self.stats = {'frames': 0, 'published': 0, 'emb_frames': 0, 'latency': 0.0, 'dropped_bad': 0,
                      'depth_dt': 0.0}
        self.t_stats = time.time()
        self.pub = rospy.Publisher('perception/%s/persons' % cam, PersonArray, queue_size=2)
        self.pub_debug = rospy.Publisher('perception/%s/debug_image' % cam, Image, queue_size=1)
        self.pub_diag = rospy.Publisher('diagnostics', DiagnosticArray, queue_size=2)
        t = TOPICS[cam]
        rospy.Subscriber('tracking/need_embeddings', Bool, self._on_need, queue_size=1)
        rospy.Subscriber('following/active_camera', String, self._on_active, queue_size=1)
        self.tracks = []            # [(box, track_id)] of the last tracking/<cam>/tracks, for the debug image
        self.target = None          # (track_id, label) of the target when tracked on this camera
        rospy.Subscriber('tracking/%s/tracks' % cam, PersonArray, self._on_tracks, queue_size=1)
        rospy.Subscriber('tracking/target', TargetState, self._on_target, queue_size=1)
        rospy.Subscriber(t['info'], CameraInfo, self._on_info, queue_size=1)
        if 'depth' in t:
            # queued, unlike the images: the conversion is cheap, and a late rgb frame needs its own depth,
            # which a queue of 1 drops whenever the next one arrives during a conversion
            rospy.Subscriber(t['depth'], Image, self._on_depth, queue_size=self.p['depth_buffer'],
                             buff_size=1 << 25)
        if cam == 'fisheye':
            import tf2_ros
            self.tf_buffer = tf2_ros.Buffer()
            self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        rospy.Subscriber(t['image'], Image, self._on_image, queue_size=1, buff_size=1 << 25)
        self.image_topic = rospy.resolve_name(t['image'])
        self.t_image = time.time()      # the last image (or the start): a silent driver is reported, not fatal
        rospy.Timer(rospy.Duration(1.0), self._diagnostics, reset=True)      # survives a jump back of the clock
        rospy.loginfo('hf_perception (%s) ready%s', cam, '' if self.pipe else ' WITHOUT MODELS')

    # ------------------------------------------------------------------ inputs
    def _warn(self, key, text):
        self.warnings[key] = text
        rospy.logwarn_throttle(5.0, '%s: %s' % (self.camera, text))

    def _on_need(self, msg):
        self.need = bool(msg.data)

    def _on_active(self, msg):
        self.active = msg.data.strip()

    def _on_tracks(self, msg):
        self.tracks = [((p.bbox.x, p.bbox.y, p.bbox.width, p.bbox.height), p.track_id) for p in msg.persons
                       if p.track_id >= 0]

    def _on_target(self, msg):
        if msg.camera != self.camera or msg.target_track_id < 0 or msg.state != TargetState.TRACKING:
            self.target = None
            return
        sims = [('f%.2f' % v) if k == 'f' else ('t%.2f' % v) for k, v in
                (('f', msg.face_similarity), ('t', msg.torso_similarity)) if v == v]
        self.target = (msg.target_track_id, ' '.join(['TARGET'] + sims))

    def _on_info(self, msg):
        try:
            self.cam_model = CameraModel.from_info(msg.width, msg.height, msg.K, msg.D, msg.distortion_model)
            self.warnings.pop('camera_info', None)
        except CameraModelError as err:
            self.cam_model = None
            self._warn('camera_info', 'bad camera_info, positions are NaN: %s' % err)

    def _on_depth(self, msg):
        try:
            d = to_depth_m(msg.data, msg.height, msg.width, msg.step, msg.encoding, msg.is_bigendian)
            self.depth.add(msg.header.stamp.to_sec(), d)
            self.warnings.pop('depth', None)
        except ImageFormatError as err:
            self.depth.clear()
            self._warn('depth', 'depth image rejected: %s' % err)

    def _lookup_cam_to_base(self, frame_id):
        if self.cam_to_base is not None:
            return self.cam_to_base
        try:
            tr = self.tf_buffer.lookup_transform(self.p['base_frame'], frame_id, rospy.Time(0))
            t, q = tr.transform.translation, tr.transform.rotation
            self.cam_to_base = transform_from_xyz_quat((t.x, t.y, t.z), (q.x, q.y, q.z, q.w))
            self.warnings.pop('tf', None)
        except Exception as err:   # tf2 raises several exception types
            self._warn('tf', 'no tf %s -> %s yet, ground positions are NaN: %s'
                       % (frame_id, self.p['base_frame'], err))
        return self.cam_to_base

    def _want_embeddings(self, now):
        return self.gate.want(now, self.need, self.active, self.camera)

    # ------------------------------------------------------------------ main callback
    def _on_image(self, msg):
        self.stats['frames'] += 1
        self.t_image = time.time()
        if self.pipe is None:
            rospy.logerr_throttle(10.0, self.error)
            return
        try:
            bgr = to_bgr(msg.data, msg.height, msg.width, msg.step, msg.encoding, msg.is_bigendian)
            self.warnings.pop('image', None)
        except ImageFormatError as err:
            self.stats['dropped_bad'] += 1
            self._warn('image', 'image rejected: %s' % err)
            return
        t0 = time.perf_counter()
        stamp = msg.header.stamp.to_sec()
        frame_id = self.p['frame_id'] or msg.header.frame_id
        emb = self._want_embeddings(stamp)
        depth, cam_to_base = None, None
        if self.cam_model is None:
            self._warn('camera_info', 'no camera_info received: positions are NaN')
        if self.camera == 'rgbd':
            depth, dt = self.depth.match(stamp, self.p['depth_max_dt'], self.p['depth_wait'])
            if depth is not None:
                self.stats['depth_dt'] = max(self.stats['depth_dt'], dt)
                if depth.shape != bgr.shape[:2]:
                    self._warn('depth_pairing', 'depth %s and rgb %s sizes differ: positions are NaN'
                               % (depth.shape, bgr.shape[:2]))
                    depth = None
                else:
                    self.warnings.pop('depth_pairing', None)
            else:
                # its own key: a depth image arriving (which clears 'depth') does not mean it pairs
                self._warn('depth_pairing', 'no depth image within %.2f s of the rgb stamp (nearest: %s): '
                           'positions are NaN' % (self.p['depth_max_dt'],
                                                  'none received' if dt is None else '%.3f s' % dt))
        else:
            cam_to_base = self._lookup_cam_to_base(frame_id)
        if min(bgr.shape[:2]) < 32:
            self._warn('tiny', 'image %dx%d too small for detection: publishing no persons'
                       % (bgr.shape[1], bgr.shape[0]))
        try:
            frame = self.pipe.process(bgr, stamp, self.camera, frame_id, emb, depth, self.cam_model,
                                      cam_to_base)
        except Exception as err:   # keep running on any per-frame failure, but say it loudly
            rospy.logerr_throttle(5.0, '%s: frame failed: %r' % (self.camera, err))
            self.warnings['frame'] = 'frame failed: %r' % err
            return
        if emb:
            self.gate.done(stamp)
            self.stats['emb_frames'] += 1
        out = frame_to_msg(frame)
        out.header.stamp = msg.header.stamp
        out.header.frame_id = frame_id
        try:
            self.pub.publish(out)
        except rospy.ROSException:
            if rospy.is_shutdown():   # a frame that finished while the node shuts down: nothing to report
                return
            raise
        self.stats['published'] += 1
        dt = time.perf_counter() - t0
        self.stats['latency'] = 0.9 * self.stats['latency'] + 0.1 * dt if self.stats['latency'] else dt
        if self.p['log_timing']:
            rospy.loginfo_throttle(10.0, '%s timings %s' % (self.camera, {k: round(v * 1000, 1) for k, v in
                                                                         self.pipe.timings.items()}))
        self._debug(bgr, frame, msg.header)

    def _debug(self, bgr, frame, header):
        rate = self.p['debug_image_rate']
        # ROS time: in a simulation slower than real time a recorded run keeps debug_image_rate per simulated
        # second (and per second on replay); on the robot it is the wall clock
        now = rospy.get_time()
        if now < self.last_debug:
            self.last_debug = -1e9            # time went back (a restarted simulation)
        if rate <= 0 or self.pub_debug.get_num_connections() == 0 or now - self.last_debug < 1.0 / rate:
            return
        self.last_debug = now
        from hf_perception.draw import annotate
        img = annotate(bgr.copy(), frame, self.tracks, self.target, self.p['debug_image_scale'])
        m = Image(header=header, height=img.shape[0], width=img.shape[1], encoding='bgr8', is_bigendian=0,
                  step=img.shape[1] * 3, data=img.tobytes())
        self.pub_debug.publish(m)

    def _diagnostics(self, _evt):
        now = time.time()
        dt = max(1e-3, now - self.t_stats)
        s = self.stats
        st = DiagnosticStatus(name='hf_perception/%s' % self.camera, hardware_id=self.camera)
        if now - self.t_image > 3.0:
            self._warn('no_image', 'no image on %s for %.0f s' % (self.image_topic, now - self.t_image))
        else:
            self.warnings.pop('no_image', None)
        if self.pipe is None:
            st.level, st.message = DiagnosticStatus.ERROR, self.error
        elif self.warnings:
            warnings = dict(self.warnings)   # atomic copy: callbacks run in other threads
            st.level, st.message = DiagnosticStatus.WARN, '; '.join(sorted(set(warnings.values())))
        else:
            st.level, st.message = DiagnosticStatus.OK, 'ok'
        st.values = [KeyValue('input_fps', '%.1f' % (s['frames'] / dt)),
                     KeyValue('published_fps', '%.1f' % (s['published'] / dt)),
                     KeyValue('embedding_fps', '%.1f' % (s['emb_frames'] / dt)),
                     KeyValue('latency_ms', '%.1f' % (s['latency'] * 1000)),
                     KeyValue('rejected_images', str(s['dropped_bad'])),
                     KeyValue('need_embeddings', str(self.need)),
                     KeyValue('active_camera', str(self.active))]
        if self.camera == 'rgbd':   # largest |rgb - depth| stamp difference of the frames paired this period
            st.values.append(KeyValue('depth_pair_dt_ms', '%.1f' % (s['depth_dt'] * 1000)))
        for k in ('frames', 'published', 'emb_frames', 'depth_dt'):
            s[k] = 0
        self.t_stats = now
        arr = DiagnosticArray()
        arr.header.stamp = rospy.Time.now()
        arr.status = [st]
        self.pub_diag.publish(arr)
        # transient per-frame warnings are re-raised by the next frame if still true
        for k in ('frame', 'tiny'):
            self.warnings.pop(k, None)


def main():
    rospy.init_node('hf_perception')
    try:
        PerceptionNode()
    except rospy.ROSInitException:
        return 1
    rospy.spin()
    return 0
