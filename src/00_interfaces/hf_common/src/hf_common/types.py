"""ROS-free mirrors of the hf_msgs messages, the common currency of the Python cores.

The nodes convert messages to these with `hf_common.convert` (which needs ROS); the cores, their unit
tests and the in-process evaluation loop use only these. Field names and meanings follow hf_msgs.
Boxes are numpy-free tuples (x, y, w, h) in pixels, top-left origin.
"""
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

import math

import numpy as np

NAN = float('nan')
NO_TRACK = -1
COCO_KEYPOINTS = ('nose', 'l_eye', 'r_eye', 'l_ear', 'r_ear', 'l_shoulder', 'r_shoulder', 'l_elbow',
                  'r_elbow', 'l_wrist', 'r_wrist', 'l_hip', 'r_hip', 'l_knee', 'r_knee', 'l_ankle',
                  'r_ankle')
KP = {name: i for i, name in enumerate(COCO_KEYPOINTS)}

Box = Tuple[float, float, float, float]


def box_valid(box: Optional[Box]) -> bool:
    return (box is not None and len(box) == 4 and all(math.isfinite(v) for v in box)
            and box[2] > 0 and box[3] > 0)


@dataclass
class Person:
    bbox: Box
    score: float = 1.0
    keypoints: np.ndarray = field(default_factory=lambda: np.zeros((17, 3), np.float32))  # x, y, conf
    track_id: int = NO_TRACK
    face_bbox: Optional[Box] = None          # matched detected face box, None when no face
    face_embedding: Optional[np.ndarray] = None
    face_model: str = ''
    torso_bbox: Optional[Box] = None
    torso_embedding: Optional[np.ndarray] = None
    torso_model: str = ''
    position: Tuple[float, float, float] = (NAN, NAN, NAN)   # camera optical frame, metres
    viewpoint_deg: float = NAN

    @property
    def has_face(self) -> bool:
        return self.face_bbox is not None


@dataclass
class PersonFrame:
    """One camera frame of detections (PersonArray)."""
    stamp: float
    camera: str
    frame_id: str
    image_width: int
    image_height: int
    persons: List[Person] = field(default_factory=list)
    embeddings_computed: bool = False


# TargetState.state values
IDLE, REGISTERING, TRACKING, REIDENTIFYING, SEARCHING = range(5)
STATE_NAMES = ('idle', 'registering', 'tracking', 'reidentifying', 'searching')
SIDE_UNKNOWN, SIDE_LEFT, SIDE_RIGHT = 0, 1, -1


@dataclass
class TargetInfo:
    """TargetState: what tracking/re-id knows about the registered target."""
    stamp: float = 0.0
    state: int = IDLE
    camera: str = 'fisheye'
    target_track_id: int = NO_TRACK
    face_similarity: float = NAN
    torso_similarity: float = NAN
    bbox: Optional[Box] = None
    image_width: int = 0
    image_height: int = 0
    position: Tuple[float, float, float] = (NAN, NAN, NAN)  # base_link
    last_seen_side: int = SIDE_UNKNOWN
    seconds_since_seen: float = 0.0
    message: str = ''
    provisional: bool = False     # TRACKING on an association awaiting its appearance check

    @property
    def position_valid(self) -> bool:
        return all(math.isfinite(v) for v in self.position)


# FollowingState.mode values
F_IDLE, F_SERVO, F_GOAL, F_HOLD_GOAL, F_SEARCH, F_GAVE_UP = range(6)
FOLLOW_MODE_NAMES = ('idle', 'servo', 'goal', 'hold_goal', 'search', 'gave_up')
