"""The ROS-free perception pipeline: image (+ depth / camera model) -> hf_common.types.PersonFrame.

    pipe = PerceptionPipeline({'pose_input_size': 416})      # validated with hf_common.params
    frame = pipe.process(bgr, stamp=t, camera='rgbd', frame_id='rgbd_optical_frame',
                         compute_embeddings=True, depth_m=depth, camera_model=cam)

Per frame: body + pose detection; pose-induced face and torso boxes; position (rgbd: torso median depth;
fisheye: ground plane, needs `cam_to_base`); viewpoint. With compute_embeddings: face detection around the
pose face boxes, IoU matching (one-to-one, > face_match_iou), dlib face embeddings of the matched faces and
torso embeddings (`torso_model`: the Market-1501-trained hf_torso_market_v1 on the body box by default, or
hf_torso_v1 on the pose torso box).
"""
import time
from typing import Dict, Optional

import cv2
import numpy as np

from hf_common.params import Param, ParamError, non_negative, one_of, positive, unit_interval, validate
from hf_common.types import Person, PersonFrame, box_valid
from hf_perception import geometry as G
from hf_perception.camera import CameraModel, ground_position, rgbd_position
from hf_perception.detector import PoseDetector
from hf_perception import refine as RF
from hf_perception import roi as R
from hf_perception.face import FACE_MODEL_ID, FaceDetector, FaceEmbedder
from hf_perception.torso import DEFAULT_TORSO_MODEL, TORSO_MODEL_ID, TORSO_MODELS, make_torso_embedder

# Cosine-similarity thresholds at which re-identification should accept a match of one embedding against
# another (see docs/hf_perception.md): face from dlib's 0.6 Euclidean distance rule; torso per model:
# hf_torso_v1 calibrated on MOT15 TUD-Campus tuning identities (perception_torso.py), hf_torso_market_v1 at
# 1 % false accepts on cross-camera pairs of the held-out Market-1501 identities (calibrate_torso.py).
FACE_THRESHOLD = 0.90
TORSO_THRESHOLDS = {TORSO_MODEL_ID: 0.82, 'hf_torso_market_v1': 0.31, 'hf_torso_market_v2': 0.27}
TORSO_THRESHOLD = TORSO_THRESHOLDS[TORSO_MODEL_ID]
THRESHOLDS = {'face': FACE_THRESHOLD, 'torso': TORSO_THRESHOLDS[DEFAULT_TORSO_MODEL]}


def _mult32(x):
    return x % 32 == 0 and 64 <= x <= 1280


SCHEMA = {
    'model_dir': Param('', str, 'model folder; empty = $HF_MODEL_DIR'),
    'threads': Param(2, int, 'onnxruntime intra-op threads per model', lambda x: 1 <= x <= 64, '1..64'),
    'pose_input_size': Param(448, int, 'letterbox long side for YOLO11n-pose (multiple of 32)', _mult32,
                             'multiple of 32 in [64, 1280]'),
    'pose_border': Param(32, int, 'minimum grey border (px at the network input) around the letterboxed image; '
                         'YOLO11n-pose misses people when the image touches the input edges (see docs)',
                         lambda x: 0 <= x <= 128, '0..128'),
    'person_score_threshold': Param(0.11, float, 'minimum person detection score (with input size and border '
                                    'chosen leave-one-sequence-out on PETS09-S2L1, PETS09-S3MF1, TUD-Campus; '
                                    'see docs)', unit_interval),
    'low_score_threshold': Param(1.0, float, 'ByteTrack: detections scored from this up to person_score_threshold '
                                 'are published too (their score tells them apart); the tracker only extends '
                                 'existing tracks with them (hf_tracking sort/high_score = person_score_threshold); '
                                 '>= person_score_threshold = off', unit_interval),
    'confident_score': Param(0.25, float, 'detections scored below this need low_score_min_keypoints keypoints '
                             '(confidence >= 0.3)', unit_interval),
    'low_score_min_keypoints': Param(8, int, 'keypoint support needed below confident_score',
                                     lambda x: 0 <= x <= 17, '0..17'),
    'nms_iou': Param(0.5, float, 'person NMS IoU', unit_interval),
    'max_persons': Param(20, int, 'most persons per frame', lambda x: x >= 1, '>= 1'),
    'far_roi': Param([], list, 'second detector pass on this region, [x0, y0, x1, y1] as fractions of the image '
                     '([] = off): the band around the horizon where far people are (the fisheye node: people at '
                     '7-8 m are ~33 px tall at the full pass; see docs/hf_sim.md)', R.valid_fractions,
                     '[] or 0 <= x0 < x1 <= 1, 0 <= y0 < y1 <= 1'),
    'far_roi_input_size': Param(512, int, 'letterbox long side of the far_roi pass (multiple of 32)', _mult32,
                                'multiple of 32 in [64, 1280]'),
    'keypoint_refine': Param(False, bool, 'on frames with embeddings: the keypoints of each person the full pass saw '
                             'small come from a second pose pass on its own crop (hf_perception.refine; viewpoint '
                             'bins of far people, see docs/hf_sim.md)'),
    'keypoint_refine_max_people': Param(1, int, 'keypoint_refine: at most this many people per frame, the tallest '
                                        'boxes first (the nearest, as the person being registered usually is); each '
                                        'is one more pose pass, so a crowd of small people would multiply the frame '
                                        'time (follow_video on TUD-Campus: 12.0 frames/s off, 10.5 at 1, 6.0 at 2)',
                                        lambda x: x >= 1, '>= 1'),
    'keypoint_refine_input_size': Param(320, int, 'letterbox side of the keypoint_refine crop pass (multiple of 32)',
                                        _mult32, 'multiple of 32 in [64, 1280]'),
    'min_person_height': Param(16.0, float, 'drop person boxes lower than this (pixels)', non_negative),
    'keypoint_threshold': Param(0.5, float, 'keypoint confidence needed for the face/torso boxes',
                                unit_interval),
    'face_detector': Param('crop', str, "'crop': RetinaFace on a square around each pose face box; "
                           "'full': on the whole image", one_of('crop', 'full')),
    'face_crop_scale': Param(2.0, float, 'crop side / pose face box side (crop mode)', lambda x: x >= 1.0,
                             '>= 1'),
    'face_crop_size': Param(128, int, 'crop resized to this side for RetinaFace', lambda x: 32 <= x <= 1024,
                            '32..1024'),
    'face_score_threshold': Param(0.8, float, 'RetinaFace score threshold', unit_interval),
    'face_match_iou': Param(0.3, float, 'detected face assigned to a person when IoU with the pose face box '
                            'is above this (paper: 0.75, see docs)', unit_interval),
    'min_face_size': Param(20.0, float, 'no face embedding for detected faces smaller than this (pixels)',
                           non_negative),
    'use_face': Param(True, bool, 'compute face embeddings'),
    'use_torso': Param(True, bool, 'compute torso embeddings'),
    'face_backend': Param('onnx', str, "face ResNet runtime: 'onnx' (converted, fast) or 'dlib'",
                          one_of('onnx', 'dlib')),
    'torso_model': Param(DEFAULT_TORSO_MODEL, str, "torso re-ID embedding: 'hf_torso_market_v1' or _v2 (MobileNetV2 "
                         "trained on Market-1501, on the body box) or 'hf_torso_v1' (ImageNet features + colour, on "
                         "the torso box)", one_of(*TORSO_MODELS)),
    'torso_cnn_weight': Param(0.5, float, 'weight of the CNN part of hf_torso_v1 (colour: sqrt(1-w^2))',
                              unit_interval),
    'depth_inner_fraction': Param(0.5, float, 'central fraction of the torso box used for the median depth',
                                  lambda x: 0 < x <= 1, '(0, 1]'),
    'min_depth': Param(0.2, float, 'valid depth range, metres', non_negative),
    'max_depth': Param(10.0, float, 'valid depth range, metres', positive),
    'border_px': Param(2.0, float, 'fisheye: no ground position when the box bottom is this close to the '
                       'image bottom', non_negative),
    'ground_max_range': Param(15.0, float, 'fisheye: farthest ground position, metres', positive),
    'torso_height': Param(1.0, float, 'fisheye: height above the floor reported as the torso centre, metres',
                          non_negative),
}


def _check_image(bgr):
    if not isinstance(bgr, np.ndarray) or bgr.ndim != 3 or bgr.shape[2] != 3 or bgr.dtype != np.uint8:
        raise ValueError('process() needs a BGR uint8 image of shape (H, W, 3), got %s %s'
                         % (getattr(bgr, 'shape', None), getattr(bgr, 'dtype', type(bgr).__name__)))


class PerceptionPipeline:
    face_model = FACE_MODEL_ID

    def __init__(self, config: Optional[Dict] = None, where: str = 'hf_perception'):
        self.cfg = c = validate(SCHEMA, dict(config or {}), where)
        if c['pose_border'] * 4 >= c['pose_input_size']:
            raise ParamError('%s: pose_border=%d must be < pose_input_size/4' % (where, c['pose_border']))
        self.detector = PoseDetector(c['model_dir'], c['pose_input_size'],
                                     min(c['person_score_threshold'], c['low_score_threshold']),
                                     c['nms_iou'], c['max_persons'], c['threads'], c['pose_border'],
                                     c['confident_score'], c['low_score_min_keypoints'])
        self.face_detector = FaceDetector(c['model_dir'], c['face_score_threshold'], 0.4,
                                          c['face_crop_size'], c['threads']) if c['use_face'] else None
        self.face_embedder = FaceEmbedder(c['model_dir'], c['face_backend'], c['threads']) if c['use_face'] else None
        self.torso_embedder = make_torso_embedder(c['torso_model'], c['model_dir'], c['threads'],
                                                  c['torso_cnn_weight']) if c['use_torso'] else None
        self.timings: Dict[str, float] = {}
        self.torso_model = c['torso_model']
        self.thresholds = {'face': FACE_THRESHOLD, 'torso': TORSO_THRESHOLDS[c['torso_model']]}
        # another CNN/colour weighting is another embedding space: give it another id so banks do not mix
        default_w = SCHEMA['torso_cnn_weight'].default
        if self.torso_model == TORSO_MODEL_ID and abs(c['torso_cnn_weight'] - default_w) > 1e-9:
            self.torso_model = '%s_cnn%.2f' % (TORSO_MODEL_ID, c['torso_cnn_weight'])

    # ---------------------------------------------------------------- stages
    def detect(self, bgr: np.ndarray):
        """Persons with box, score, keypoints, pose face box (in face_bbox's place: not set) and torso box."""
        c = self.cfg
        persons, pose_faces = [], []
        for d in self._detections(bgr):
            if d.bbox[3] < c['min_person_height']:
                continue
            p = Person(bbox=d.bbox, score=d.score, keypoints=d.keypoints)
            p.torso_bbox = G.pose_torso_box(d.keypoints, d.bbox, c['keypoint_threshold'])
            p.viewpoint_deg = G.viewpoint_deg(d.keypoints, c['keypoint_threshold'])
            persons.append(p)
            pose_faces.append(G.pose_face_box(d.keypoints, c['keypoint_threshold']))
        return persons, pose_faces

    def _detections(self, bgr):
        """The full-image pass, plus the zoomed far_roi pass when configured (hf_perception.roi)."""
        dets = self.detector.detect(bgr)
        H, W = bgr.shape[:2]
        box = R.roi_box(self.cfg['far_roi'], W, H)
        if box is None:
            return dets
        x0, y0, x1, y1 = box
        far = R.shift(self.detector.detect(bgr[y0:y1, x0:x1], self.cfg['far_roi_input_size']), x0, y0)
        return R.merge_roi(dets, far, box, W, H, self.cfg['nms_iou'])

    def _refine(self, bgr, persons, pose_faces):
        """keypoint_refine: new keypoints (and the boxes and viewpoint derived from them) for the people the
        crop pass magnifies; returns the pose face boxes."""
        c = self.cfg
        H, W = bgr.shape[:2]
        full_scale = (c['pose_input_size'] - 2 * c['pose_border']) / float(max(H, W))
        out = list(pose_faces)
        small = [i for i, p in enumerate(persons)
                 if RF.zoom(p.bbox, full_scale, c['keypoint_refine_input_size'], c['pose_border']) > 1.0]
        small.sort(key=lambda i: -persons[i].bbox[3])
        for i in small[:c['keypoint_refine_max_people']]:
            p = persons[i]
            k = RF.refine_keypoints(self.detector, bgr, p.bbox, c['keypoint_refine_input_size'])
            if k is None:
                continue
            p.keypoints = k
            p.torso_bbox = G.pose_torso_box(k, p.bbox, c['keypoint_threshold'])
            p.viewpoint_deg = G.viewpoint_deg(k, c['keypoint_threshold'])
            out[i] = G.pose_face_box(k, c['keypoint_threshold'])
        return out

    def faces(self, bgr, persons, pose_faces):
        """Detect faces, assign them to persons (sets face_bbox), return the assigned boxes per person."""
        c = self.cfg
        if self.face_detector is None or not any(b is not None for b in pose_faces):
            return
        if c['face_detector'] == 'crop':
            regions = [G.scale_box(b, c['face_crop_scale']) for b in pose_faces if b is not None]
            found = self.face_detector.detect(bgr, regions)
        else:
            found = self.face_detector.detect(bgr)
        match = G.match_faces(pose_faces, [f[0] for f in found], c['face_match_iou'])
        H, W = bgr.shape[:2]
        for p, j in zip(persons, match):
            if j is not None:
                b = G.clip_box(found[j][0], W, H)
                if b is not None and min(b[2], b[3]) >= c['min_face_size']:
                    p.face_bbox = b

    def embed(self, bgr, persons):
        t0 = time.perf_counter()
        if self.face_embedder is not None:
            idx = [i for i, p in enumerate(persons) if p.face_bbox is not None]
            if idx:
                rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
                for i, e in zip(idx, self.face_embedder.embed(rgb, [persons[i].face_bbox for i in idx])):
                    persons[i].face_embedding = e
                    persons[i].face_model = self.face_model
        t1 = time.perf_counter()
        if self.torso_embedder is not None:
            H, W = bgr.shape[:2]
            body = getattr(self.torso_embedder, 'crop_kind', 'torso') == 'body'
            boxes = [G.clip_box(b, W, H) if box_valid(b) else None
                     for b in ((p.bbox if body else p.torso_bbox) for p in persons)]
            for p, e in zip(persons, self.torso_embedder.embed(bgr, boxes)):
                if e is not None:
                    p.torso_embedding = e
                    p.torso_model = self.torso_model
        self.timings['face_embed'] = t1 - t0
        self.timings['torso_embed'] = time.perf_counter() - t1

    # ---------------------------------------------------------------- one person's crop
    def process_crop(self, bgr: np.ndarray, stamp: float = 0.0, camera: str = 'rgbd',
                     frame_id: str = '') -> PersonFrame:
        """One person's full-body crop (e.g. a re-ID data set image): no body/pose detection. The person's
        box is the whole image, its torso box the fixed shoulders-to-hips region (geometry.fixed_torso_box),
        no keypoints; the face, when enabled, is the best RetinaFace detection on the whole crop that is at
        least min_face_size. Embeddings are computed as in process()."""
        _check_image(bgr)
        H, W = bgr.shape[:2]
        frame = PersonFrame(stamp=stamp, camera=camera, frame_id=frame_id, image_width=W, image_height=H)
        t0 = time.perf_counter()
        p = Person(bbox=(0.0, 0.0, float(W), float(H)), score=1.0)
        p.torso_bbox = G.fixed_torso_box(p.bbox)
        if self.face_detector is not None:
            faces = [f for f in self.face_detector.detect(bgr) if G.clip_box(f[0], W, H) is not None]
            faces = [(G.clip_box(f[0], W, H), f[1]) for f in faces]
            faces = [f for f in faces if min(f[0][2], f[0][3]) >= self.cfg['min_face_size']]
            if faces:
                p.face_bbox = max(faces, key=lambda f: f[1])[0]
        self.timings = {'detect': 0.0, 'face_detect': time.perf_counter() - t0}
        self.embed(bgr, [p])
        frame.embeddings_computed = True
        frame.persons = [p]
        self.timings['total'] = time.perf_counter() - t0
        return frame

    # ---------------------------------------------------------------- whole frame
    def process(self, bgr: np.ndarray, stamp: float = 0.0, camera: str = 'rgbd', frame_id: str = '',
                compute_embeddings: bool = True, depth_m: Optional[np.ndarray] = None,
                camera_model: Optional[CameraModel] = None,
                cam_to_base: Optional[np.ndarray] = None) -> PersonFrame:
        """Run the pipeline on one BGR uint8 image (H, W, 3). `depth_m` (rgbd): float metres registered to
        the image; `camera_model`: from camera_info (positions are NaN without it); `cam_to_base` (fisheye):
        4x4 optical frame -> base_link."""
        _check_image(bgr)
        H, W = bgr.shape[:2]
        frame = PersonFrame(stamp=stamp, camera=camera, frame_id=frame_id, image_width=W, image_height=H)
        if H < 32 or W < 32:
            return frame   # too small to hold a person: an empty frame, not an error
        c = self.cfg
        t0 = time.perf_counter()
        persons, pose_faces = self.detect(bgr)
        t1 = time.perf_counter()
        cam = camera_model.scaled_to(W, H) if camera_model is not None else None
        if cam is not None:
            for p in persons:
                if camera == 'fisheye' or (depth_m is None and cam_to_base is not None):
                    p.position = ground_position(p.bbox, cam, cam_to_base, c['border_px'],
                                                 c['ground_max_range'], c['torso_height'])
                elif depth_m is not None:
                    p.position = rgbd_position(depth_m, p.torso_bbox, cam, c['depth_inner_fraction'],
                                               c['min_depth'], c['max_depth'])
        self.timings = {'detect': t1 - t0}
        if compute_embeddings and persons and c['keypoint_refine']:
            # after the positions: those stay the full pass's on every frame (the rgbd's from its torso box)
            tr = time.perf_counter()
            pose_faces = self._refine(bgr, persons, pose_faces)
            self.timings['refine'] = time.perf_counter() - tr
        if compute_embeddings and persons:
            t2 = time.perf_counter()
            self.faces(bgr, persons, pose_faces)
            self.timings['face_detect'] = time.perf_counter() - t2
            self.embed(bgr, persons)
        frame.embeddings_computed = bool(compute_embeddings)
        frame.persons = persons
        self.timings['total'] = time.perf_counter() - t0
        return frame
