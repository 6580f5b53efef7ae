"""Conversions between hf_msgs messages and hf_common.types (needs the built hf_msgs)."""
import math

import numpy as np
from geometry_msgs.msg import Point
from hf_msgs.msg import BoundingBox2D, Keypoint, Person as PersonMsg, PersonArray, TargetState

from hf_common import types as T


def box_to_msg(box):
    if box is None:
        return BoundingBox2D()
    return BoundingBox2D(x=float(box[0]), y=float(box[1]), width=float(box[2]), height=float(box[3]))


def box_from_msg(msg):
    return None if msg.width <= 0 or msg.height <= 0 else (msg.x, msg.y, msg.width, msg.height)


def _vec(arr):
    return [] if arr is None else np.asarray(arr, np.float32).ravel().tolist()


def _arr(lst):
    return np.asarray(lst, np.float32) if len(lst) else None


def person_to_msg(p: T.Person) -> PersonMsg:
    m = PersonMsg()
    m.track_id = int(p.track_id)
    m.bbox = box_to_msg(p.bbox)
    m.score = float(p.score)
    kps = np.asarray(p.keypoints, np.float32).reshape(17, 3)
    m.keypoints = [Keypoint(x=float(k[0]), y=float(k[1]), confidence=float(k[2])) for k in kps]
    m.has_face = p.face_bbox is not None
    m.face_bbox = box_to_msg(p.face_bbox)
    m.face_embedding = _vec(p.face_embedding)
    m.face_model = p.face_model
    m.torso_bbox = box_to_msg(p.torso_bbox)
    m.torso_embedding = _vec(p.torso_embedding)
    m.torso_model = p.torso_model
    m.position = Point(*[float(v) for v in p.position])
    m.viewpoint_deg = float(p.viewpoint_deg)
    return m


def person_from_msg(m: PersonMsg) -> T.Person:
    kps = np.array([[k.x, k.y, k.confidence] for k in m.keypoints], np.float32).reshape(-1, 3)
    if kps.shape != (17, 3):
        kps = np.zeros((17, 3), np.float32)
    return T.Person(
        bbox=(m.bbox.x, m.bbox.y, m.bbox.width, m.bbox.height), score=m.score, keypoints=kps,
        track_id=m.track_id, face_bbox=box_from_msg(m.face_bbox) if m.has_face else None,
        face_embedding=_arr(m.face_embedding), face_model=m.face_model,
        torso_bbox=box_from_msg(m.torso_bbox), torso_embedding=_arr(m.torso_embedding),
        torso_model=m.torso_model, position=(m.position.x, m.position.y, m.position.z),
        viewpoint_deg=m.viewpoint_deg)


def frame_to_msg(f: T.PersonFrame, header=None) -> PersonArray:
    import rospy
    msg = PersonArray()
    if header is not None:
        msg.header = header
    else:
        msg.header.stamp = rospy.Time.from_sec(f.stamp)
        msg.header.frame_id = f.frame_id
    msg.camera = f.camera
    msg.image_width, msg.image_height = int(f.image_width), int(f.image_height)
    msg.embeddings_computed = bool(f.embeddings_computed)
    msg.persons = [person_to_msg(p) for p in f.persons]
    return msg


def frame_from_msg(msg: PersonArray) -> T.PersonFrame:
    return T.PersonFrame(stamp=msg.header.stamp.to_sec(), camera=msg.camera, frame_id=msg.header.frame_id,
                         image_width=msg.image_width, image_height=msg.image_height,
                         persons=[person_from_msg(p) for p in msg.persons],
                         embeddings_computed=msg.embeddings_computed)


def target_to_msg(t: T.TargetInfo, frame_id='base_link') -> TargetState:
    import rospy
    m = TargetState()
    m.header.stamp = rospy.Time.from_sec(t.stamp)
    m.header.frame_id = frame_id
    m.state = t.state
    m.camera = t.camera
    m.target_track_id = int(t.target_track_id)
    m.face_similarity = float(t.face_similarity)
    m.torso_similarity = float(t.torso_similarity)
    m.bbox = box_to_msg(t.bbox)
    m.image_width, m.image_height = int(t.image_width), int(t.image_height)
    m.position_valid = t.position_valid
    m.position = Point(*[float(v) for v in t.position])
    m.last_seen_side = int(t.last_seen_side)
    m.seconds_since_seen = float(t.seconds_since_seen)
    m.message = t.message
    m.provisional = bool(t.provisional)
    return m


def target_from_msg(m: TargetState) -> T.TargetInfo:
    pos = (m.position.x, m.position.y, m.position.z) if m.position_valid else (math.nan,) * 3
    return T.TargetInfo(stamp=m.header.stamp.to_sec(), state=m.state, camera=m.camera,
                        target_track_id=m.target_track_id, face_similarity=m.face_similarity,
                        torso_similarity=m.torso_similarity, bbox=box_from_msg(m.bbox),
                        image_width=m.image_width, image_height=m.image_height, position=pos,
                        last_seen_side=m.last_seen_side, seconds_since_seen=m.seconds_since_seen,
                        message=m.message, provisional=bool(m.provisional))
