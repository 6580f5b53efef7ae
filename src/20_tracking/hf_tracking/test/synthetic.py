"""Generated PersonFrames for the hf_tracking tests (no ROS, no shared data).

People are described by an image-plane centre x, a box height and a body yaw; the generator draws the box,
COCO keypoints consistent with that yaw (shoulder span ~ cos(yaw), face visible when facing the camera, nose
offset toward the facing side) and, when asked, noisy face/torso embeddings of the person's identity
(model names of the simulator, so the default thresholds apply).
"""
import math

import numpy as np

from hf_common import types as T

FACE_MODEL, TORSO_MODEL = 'sim_face_v1', 'sim_torso_v1'
FACE_DIM, TORSO_DIM = 128, 256
W, H = 640, 480


def unit(v):
    return (v / np.linalg.norm(v)).astype(np.float32)


class Identity:
    def __init__(self, rng, like=None, torso_cos=0.0):
        self.face = unit(rng.normal(size=FACE_DIM))
        front = unit(rng.normal(size=TORSO_DIM))
        back = 0.55 * front + math.sqrt(1 - 0.55 ** 2) * unit(rng.normal(size=TORSO_DIM))
        if like is not None:         # clothing similar to `like`
            front = torso_cos * like.torso_front * 16 + math.sqrt(1 - torso_cos ** 2) * unit(front) * 16
            back = torso_cos * like.torso_back * 16 + math.sqrt(1 - torso_cos ** 2) * unit(back) * 16
        self.torso_front, self.torso_back = unit(front), unit(back)

    def torso(self, yaw_deg):
        w = 0.5 * (1 + math.cos(math.radians(yaw_deg)))
        return unit(w * self.torso_front + (1 - w) * self.torso_back)


def keypoints(cx, top, h, yaw_deg):
    """COCO keypoints for a standing person whose box is centred at cx, from `top`, height h."""
    k = np.zeros((17, 3), np.float32)
    yaw = math.radians(yaw_deg)
    torso_len = 0.3 * h
    span = 0.75 * torso_len * math.cos(yaw)     # > 0: left shoulder on the image right (facing us)
    sy, hy = top + 0.2 * h, top + 0.5 * h
    k[T.KP['l_shoulder']] = (cx + span / 2, sy, 0.9)
    k[T.KP['r_shoulder']] = (cx - span / 2, sy, 0.9)
    k[T.KP['l_hip']] = (cx + span / 3, hy, 0.9)
    k[T.KP['r_hip']] = (cx - span / 3, hy, 0.9)
    facing = math.cos(yaw) > 0.1
    side = math.sin(yaw)                           # > 0: left side toward us, looking to the image left
    k[T.KP['nose']] = (cx - 0.08 * h * side, top + 0.08 * h, 0.9 if facing else 0.0)
    if facing:
        k[T.KP['l_eye']] = (cx + 0.02 * h, top + 0.06 * h, 0.9)
        k[T.KP['r_eye']] = (cx - 0.02 * h, top + 0.06 * h, 0.9)
    if side > 0.3:
        k[T.KP['l_ear']] = (cx, top + 0.07 * h, 0.9)
    elif side < -0.3:
        k[T.KP['r_ear']] = (cx, top + 0.07 * h, 0.9)
    return k


def person(ident, cx, h=300.0, yaw=0.0, emb=True, rng=None, noise=0.3, viewpoint_deg=math.nan,
           position=(math.nan,) * 3):
    rng = rng or np.random.default_rng()
    top = H / 2 - h / 2
    w = 0.4 * h
    p = T.Person(bbox=(cx - w / 2, top, w, h), score=0.99, keypoints=keypoints(cx, top, h, yaw),
                 viewpoint_deg=viewpoint_deg, position=position)
    if emb and ident is not None:
        if math.cos(math.radians(yaw)) > 0.3:
            p.face_bbox = (cx - 0.05 * h, top, 0.1 * h, 0.1 * h)
            p.face_embedding = unit(ident.face + rng.normal(size=FACE_DIM) * noise / math.sqrt(FACE_DIM))
            p.face_model = FACE_MODEL
        p.torso_bbox = (cx - 0.15 * h, top + 0.2 * h, 0.3 * h, 0.3 * h)
        p.torso_embedding = unit(ident.torso(yaw) + rng.normal(size=TORSO_DIM) * noise / math.sqrt(TORSO_DIM))
        p.torso_model = TORSO_MODEL
    return p


def frame(stamp, persons, camera='fisheye', emb=None):
    if emb is None:
        emb = any(p.torso_embedding is not None or p.face_embedding is not None for p in persons)
    return T.PersonFrame(stamp=stamp, camera=camera, frame_id=camera + '_optical_frame', image_width=W,
                         image_height=H, persons=list(persons), embeddings_computed=emb)


def camera_to_base(x=0.2, z=0.9):
    """Optical frame (z forward, x right, y down) -> base_link (x forward, y left, z up)."""
    Tm = np.eye(4)
    Tm[:3, :3] = np.array([[0, 0, 1], [-1, 0, 0], [0, -1, 0]], float)
    Tm[:3, 3] = (x, 0.0, z)
    return Tm


def register(tracker, ident, rng, t0=0.0, rate=15.0, seconds=20.0, cx=320.0, others=(), emb_every=2):
    """Feed a 360-degree turn of `ident` in front of the fisheye; returns (result, next stamp)."""
    tracker.start_registration(seconds, 100, 100, 'fisheye')
    n = int(seconds * rate) + 5
    t = t0
    for k in range(n):
        yaw = (360.0 * k / (n - 10)) % 360.0
        yaw = yaw - 360.0 if yaw > 180 else yaw
        e = (k % emb_every == 0)
        ps = [person(ident, cx, 300, yaw, emb=e, rng=rng)]
        for (oid, ocx, oh) in others:
            ps.append(person(oid, ocx, oh, 0.0, emb=e, rng=rng))
        tracker.update(frame(t, ps), camera_to_base())
        t += 1.0 / rate
        if tracker.registration_result() is not None:
            break
    return tracker.registration_result(), t
