"""Camera models, the person body model and the sensor-level person detector (no rendering).

Optical frames: z forward, x right, y down. Camera poses come from robot.yaml (body pose of each
sensor in base_link; the optical rotation is applied here).
"""
import math
from dataclasses import dataclass

import numpy as np

from hf_common.geometry import equidistant_project, equidistant_unproject
from hf_common.types import KP, Person, PersonFrame
from hf_sim import geometry
from hf_sim.appearance import FACE_MODEL, TORSO_MODEL

# optical axes expressed in the sensor body frame (columns: optical x, y, z)
R_BODY_OPTICAL = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def transform(xyz, rpy):
    T = np.eye(4)
    T[:3, :3] = rpy_matrix(*rpy)
    T[:3, 3] = xyz
    return T


@dataclass
class Camera:
    name: str
    frame: str
    model: str                 # 'equidistant' or 'pinhole'
    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    T_base_cam: np.ndarray     # 4x4 optical frame in base_link
    rate: float
    max_theta: float = math.radians(96.0)   # equidistant: largest angle from the axis that is imaged
    max_depth: float = 10.0

    @classmethod
    def from_config(cls, name, s):
        T = transform(s['xyz'], s['rpy'])
        T[:3, :3] = T[:3, :3] @ R_BODY_OPTICAL
        w, h = int(s['width']), int(s['height'])
        if name == 'fisheye':
            f = float(s['focal_px'])
            return cls(name, s['frame'], 'equidistant', w, h, f, f, w / 2.0, h / 2.0, T, float(s['rate']))
        f = (w / 2.0) / math.tan(math.radians(float(s['hfov_deg'])) / 2)
        return cls(name, s['frame'], 'pinhole', w, h, f, f, w / 2.0, h / 2.0, T, float(s['rate']),
                   max_depth=float(s.get('max_depth', 10.0)))

    def K(self):
        return [self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0]

    def project(self, pc):
        """Pixels (Nx2) of points in the optical frame (Nx3) and a mask of points that are imaged."""
        pc = np.asarray(pc, float).reshape(-1, 3)
        x, y, z = pc[:, 0], pc[:, 1], pc[:, 2]
        if self.model == 'pinhole':
            ok = z > 0.05
            zz = np.where(ok, z, 1.0)
            u = self.cx + self.fx * x / zz
            v = self.cy + self.fy * y / zz
            return np.stack([u, v], 1), ok
        uv, theta = equidistant_project(pc, self.fx, self.fy, self.cx, self.cy)
        return uv, theta < self.max_theta

    def unproject(self, uv):
        """Unit rays (Nx3, optical frame) through pixels (Nx2)."""
        if self.model != 'pinhole':
            return equidistant_unproject(uv, self.fx, self.fy, self.cx, self.cy)
        uv = np.asarray(uv, float).reshape(-1, 2)
        d = np.c_[(uv[:, 0] - self.cx) / self.fx, (uv[:, 1] - self.cy) / self.fy, np.ones(len(uv))]
        return d / np.linalg.norm(d, axis=1, keepdims=True)

    def in_image(self, uv, margin=0.0):
        return ((uv[:, 0] >= -margin) & (uv[:, 0] < self.width + margin)
                & (uv[:, 1] >= -margin) & (uv[:, 1] < self.height + margin))


def load_cameras(robot_cfg):
    s = robot_cfg['sensors']
    return {'fisheye': Camera.from_config('fisheye', s['fisheye']), 'rgbd': Camera.from_config('rgbd', s['rgbd'])}


# ------------------------------------------------------------------------------------ body model
# COCO keypoints in the person frame (x forward = facing, y left, z up) for a 1.75 m person.
_KP_BODY = np.array([
    [0.10, 0.0, 1.62],    # nose
    [0.085, 0.035, 1.665], [0.085, -0.035, 1.665],   # eyes l, r
    [0.0, 0.078, 1.635], [0.0, -0.078, 1.635],       # ears l, r
    [0.0, 0.19, 1.45], [0.0, -0.19, 1.45],           # shoulders
    [0.03, 0.22, 1.15], [0.03, -0.22, 1.15],         # elbows
    [0.06, 0.21, 0.88], [0.06, -0.21, 0.88],         # wrists
    [0.0, 0.11, 0.95], [0.0, -0.11, 0.95],           # hips
    [0.02, 0.11, 0.52], [0.02, -0.11, 0.52],         # knees
    [0.0, 0.11, 0.08], [0.0, -0.11, 0.08],           # ankles
])
_FACE_KP = [KP['nose'], KP['l_eye'], KP['r_eye']]
_EARS = [KP['l_ear'], KP['r_ear']]
_LEFT_LIMBS = [i for i in range(5, 17) if i % 2 == 1]
_RIGHT_LIMBS = [i for i in range(5, 17) if i % 2 == 0]
_TORSO = [KP['l_shoulder'], KP['r_shoulder'], KP['l_hip'], KP['r_hip']]
# keypoints + head centre, head top, head bottom, torso centre
_KPX = np.concatenate([_KP_BODY, [[0.0, 0.0, 1.62], [0.0, 0.0, 1.73], [0.0, 0.0, 1.51], [0.0, 0.0, 1.2]]])


def _hull_body():
    pts = []
    for z, r in ((0.02, 0.16), (0.7, 0.19), (1.45, 0.24)):
        for a in np.linspace(0, 2 * math.pi, 6, endpoint=False):
            pts.append([r * math.cos(a), r * math.sin(a), z])
    for a in np.linspace(0, 2 * math.pi, 4, endpoint=False):
        pts.append([0.1 * math.cos(a), 0.1 * math.sin(a), 1.62])
    pts.append([0.0, 0.0, 1.75])
    return np.array(pts)


_HULL = _hull_body()
# points whose visibility decides the visible fraction (head, torso, legs)
_VIS = np.array([[0, 0, 1.62], [0, 0, 1.3], [0, 0.13, 1.3], [0, -0.13, 1.3], [0, 0, 1.05], [0, 0.1, 0.75],
                 [0, -0.1, 0.75], [0, 0.1, 0.35], [0, -0.1, 0.35], [0, 0, 0.1]])
TORSO_CENTER_Z = 1.2 / 1.75
_ALL = np.concatenate([_VIS, _HULL])
_KP_NEAR = np.abs(_KP_BODY[:, 2][:, None] - _VIS[:, 2][None]).argmin(1)   # nearest visibility sample


def body_points(person_pos, yaw, height, pts):
    s = height / 1.75
    c, sn = math.cos(yaw), math.sin(yaw)
    x = person_pos[0] + c * pts[:, 0] - sn * pts[:, 1]
    y = person_pos[1] + sn * pts[:, 0] + c * pts[:, 1]
    return np.stack([x, y, pts[:, 2] * s], 1)


@dataclass
class DetectorModel:
    p_max: float = 0.97                # detection probability of a fully visible, large person
    min_visible: float = 0.25          # visible fraction below which nobody is detected
    full_visible: float = 0.6
    min_box_px: float = 22.0           # box height below which nobody is detected
    box_sigma_base: float = 0.5        # px
    box_sigma_rel: float = 0.025       # fraction of the box height ...
    box_sigma_per_m: float = 0.08      # ... growing with distance
    kp_sigma_rel: float = 0.012
    viewpoint_sigma_deg: float = 12.0
    rgbd_pos_sigma: float = 0.015      # m, plus rgbd_pos_sigma_sq * d^2 (stereo depth error)
    rgbd_pos_sigma_sq: float = 0.006
    fisheye_pos_sigma: float = 0.05    # m, plus fisheye_pos_sigma_per_m * d
    fisheye_pos_sigma_per_m: float = 0.06
    false_positive_rate: float = 0.0   # per frame (a spurious low-score box)


class PersonSensor:
    """Synthetic detector for one or more cameras: FOV, occlusion, noise, misses, keypoints, embeddings."""

    def __init__(self, cameras, detector: DetectorModel, embedder, identities, rng):
        self.cameras = cameras
        self.det = detector
        self.emb = embedder
        self.ids = identities
        self.rng = rng

    def observe(self, world, cam_names, stamp, T_map_base, people, robot_circle, embeddings):
        """PersonFrame per camera in cam_names. people: list of hf_sim.people.Person."""
        frames = {}
        nP = len(people)
        n_vis, n_hull = len(_VIS), len(_HULL)
        per_person = n_vis + n_hull
        T_cams = [T_map_base @ self.cameras[n].T_base_cam for n in cam_names]
        blocked_all = None
        if nP:
            pts = np.concatenate([body_points(p.pos, p.yaw, p.height, _ALL) for p in people])
            kpx = np.concatenate([body_points(p.pos, p.yaw, p.height, _KPX) for p in people])
            M = len(pts)
            origins = np.array([T[:3, 3] for T in T_cams])
            # the cameras sit within a few cm of each other: one occlusion test from their mean position
            # serves all of them (halves the cost); otherwise one test per camera
            shared = len(origins) > 1 and np.ptp(origins, axis=0).max() < 0.25
            if shared:
                origins = origins.mean(0, keepdims=True)
            P0 = np.repeat(origins, M, axis=0)
            P1 = np.tile(pts, (len(origins), 1))
            # occlusion by static obstacles, then by the other people (a person never occludes itself)
            blocked_all = geometry.segments_blocked(world, P0, P1)
            if nP > 1:
                circ_c = np.array([p.pos for p in people]).reshape(-1, 2)
                circ_r = np.array([p.radius for p in people])
                circ_h = np.array([p.height for p in people])
                d2 = P1[:, :2] - P0[:, :2]
                tin, tout = geometry._ray_circles(P0[:, :2], d2, circ_c, circ_r)
                ti, to = np.clip(tin, 0, 1), np.clip(tout, 0, 1)
                valid = (tin < 0.97) & np.isfinite(tin) & (to > ti + 1e-9)
                z0 = P0[:, 2:3]
                dz = P1[:, 2:3] - z0
                zlow = np.minimum(z0 + dz * ti, z0 + dz * to)
                occ = valid & (zlow < circ_h[None])
                owner = np.tile(np.repeat(np.arange(nP), per_person), len(origins))
                occ[np.arange(len(P1)), owner] = False
                blocked_all |= occ.any(1)
        for ci, name in enumerate(cam_names):
            cam = self.cameras[name]
            T_map_cam = T_cams[ci]
            origin = T_map_cam[:3, 3]
            R_cm = T_map_cam[:3, :3].T
            persons = []
            if nP:
                blocked = blocked_all[:M] if shared else blocked_all[ci * M:(ci + 1) * M]
                pc = (pts - origin[None]) @ R_cm.T
                uv, ok = cam.project(pc)
                inimg = ok & cam.in_image(uv)
                kp_c = (kpx - origin[None]) @ R_cm.T
                kp_uv, kp_ok = cam.project(kp_c)
                kp_in = kp_ok & cam.in_image(kp_uv)
                nk = len(_KPX)
                for k, per in enumerate(people):
                    sl = slice(k * per_person, (k + 1) * per_person)
                    ks = slice(k * nk, (k + 1) * nk)
                    p = self._person(cam, per, uv[sl], inimg[sl], blocked[sl], origin, embeddings,
                                     (kp_c[ks], kp_uv[ks], kp_ok[ks], kp_in[ks]))
                    if p is not None:
                        persons.append((per, p))
            frame = PersonFrame(stamp=stamp, camera=name, frame_id=cam.frame, image_width=cam.width,
                                image_height=cam.height, persons=[p for _, p in persons],
                                embeddings_computed=bool(embeddings))
            frame.truth = [per.name for per, _ in persons]   # ground truth identity of each detection
            frames[name] = frame
        return frames

    def _person(self, cam, per, uv, inimg, blocked, origin, embeddings, kp):
        det, rng = self.det, self.rng
        nv = len(_VIS)
        vis = inimg[:nv] & ~blocked[:nv]
        frac = float(vis.mean())
        if frac < det.min_visible:
            return None
        hull_ok = inimg[nv:] & ~blocked[nv:]
        huv = uv[nv:][hull_ok]
        if len(huv) < 4:
            return None
        x0, y0 = huv.min(0)
        x1, y1 = huv.max(0)
        x0, y0 = max(0.0, x0), max(0.0, y0)
        x1, y1 = min(cam.width - 1.0, x1), min(cam.height - 1.0, y1)
        h_px = y1 - y0
        if h_px < det.min_box_px or x1 - x0 < 4:
            return None
        dist = float(np.linalg.norm(per.pos - origin[:2]))
        p_det = det.p_max * min(1.0, (frac - det.min_visible) / (det.full_visible - det.min_visible))
        p_det *= min(1.0, (h_px - det.min_box_px) / det.min_box_px)
        if rng.random() > p_det:
            return None
        sig = det.box_sigma_base + det.box_sigma_rel * h_px * (1 + det.box_sigma_per_m * dist)
        e = rng.normal(size=4) * sig
        bx0, by0 = x0 + e[0], y0 + e[1]
        bx1, by1 = x1 + e[2], y1 + e[3]
        bx0, by0 = min(max(0.0, bx0), cam.width - 2.0), min(max(0.0, by0), cam.height - 2.0)
        bx1, by1 = min(max(bx0 + 1, bx1), cam.width - 1.0), min(max(by0 + 1, by1), cam.height - 1.0)
        bbox = (float(bx0), float(by0), float(bx1 - bx0), float(by1 - by0))
        # viewpoint: 0 when the person faces the camera
        to_cam = math.atan2(origin[1] - per.pos[1], origin[0] - per.pos[0])
        vp = math.atan2(math.sin(per.yaw - to_cam), math.cos(per.yaw - to_cam))
        vp_deg = math.degrees(vp)
        # keypoints (+ head centre, head top/bottom and torso centre in one projection)
        kp_c, kp_uv, kp_ok, _ = kp
        kps = self._keypoints(kp, vis, vp, h_px)
        torso_bbox = _torso_box(kps)
        face_bbox = self._face_box(kp_uv, kp_ok, vis, abs(vp_deg), dist)
        position = self._position(cam, kp_c[20], vis, dist)
        ident = self.ids[per.identity]
        face_emb = torso_emb = None
        if embeddings:
            if face_bbox is not None:
                face_emb = self.emb.face_embedding(rng, ident, dist, vp)
            if torso_bbox is not None and torso_bbox[3] >= self.emb.torso_min_px * 0.5 and h_px >= self.emb.torso_min_px:
                torso_emb = self.emb.torso_embedding(rng, ident, dist, vp)
        return Person(bbox=bbox, score=float(min(0.99, 0.5 + 0.5 * p_det + rng.normal() * 0.03)), keypoints=kps,
                      face_bbox=face_bbox, face_embedding=face_emb, face_model=FACE_MODEL if face_emb is not None else '',
                      torso_bbox=torso_bbox, torso_embedding=torso_emb,
                      torso_model=TORSO_MODEL if torso_emb is not None else '', position=position,
                      viewpoint_deg=float(vp_deg + rng.normal() * det.viewpoint_sigma_deg))

    def _keypoints(self, kp, vis, vp, h_px):
        """COCO keypoints (17x3) with the visibility of the body samples, the viewpoint (a face seen from behind,
        the far ear and limbs in a profile) and pixel noise."""
        det, rng = self.det, self.rng
        _, kp_uv, _, kp_in = kp
        kp_in = kp_in[:17]
        # keypoint occlusion approximated by the visibility sample at the nearest height
        conf = np.where(kp_in & vis[_KP_NEAR], 0.9, 0.0)
        avp = abs(math.degrees(vp))
        sv = math.sin(vp)
        if avp > 85:
            conf[_FACE_KP] = 0.0
        if avp > 135:
            conf[_EARS] = 0.0
        elif avp > 45:
            # in a profile the ear (and the limbs) on the far side are hidden (partly)
            if sv > 0.3:
                conf[KP['l_ear']] = 0.0
            elif sv < -0.3:
                conf[KP['r_ear']] = 0.0
            if sv > 0.5:
                conf[_LEFT_LIMBS] *= 0.55
            elif sv < -0.5:
                conf[_RIGHT_LIMBS] *= 0.55
        ks = det.kp_sigma_rel * h_px
        noise = rng.normal(size=(17, 2)) * ks
        jitter = 0.9 + 0.1 * rng.random(17)
        kps = np.zeros((17, 3), np.float32)
        on = conf > 0
        kps[on, :2] = kp_uv[:17][on] + noise[on]
        kps[on, 2] = conf[on] * jitter[on]
        return kps

    def _face_box(self, kp_uv, kp_ok, vis, avp, dist):
        """The face box from the head's projection (centre, top, bottom) when the face is seen near enough."""
        if avp < self.emb.face_max_yaw_deg and vis[0] and dist <= self.emb.face_max_dist and kp_ok[17:20].all():
            fh = float(abs(kp_uv[19, 1] - kp_uv[18, 1]))
            if fh >= self.emb.face_min_px:
                return (float(kp_uv[17, 0] - 0.4 * fh), float(kp_uv[17, 1] - 0.5 * fh), 0.8 * fh, fh)
        return None

    def _position(self, cam, pos_c, vis, dist):
        """Torso centre in the optical frame with the camera's noise (rgbd: depth, NaN beyond max_depth or when
        the torso is hidden; fisheye: the ground-plane estimate's)."""
        det, rng = self.det, self.rng
        if cam.name == 'rgbd':
            if dist <= cam.max_depth and vis[1:5].any():
                s = det.rgbd_pos_sigma + det.rgbd_pos_sigma_sq * dist ** 2
                rng_dir = pos_c / np.linalg.norm(pos_c)
                pos = pos_c + rng_dir * rng.normal() * s + rng.normal(size=3) * det.rgbd_pos_sigma
                return tuple(float(v) for v in pos)
            return (math.nan,) * 3
        s = det.fisheye_pos_sigma + det.fisheye_pos_sigma_per_m * dist
        pos = pos_c + np.array([rng.normal() * s, 0.0, rng.normal() * s])
        return tuple(float(v) for v in pos)


def _torso_box(kps):
    """The torso box from the visible shoulders and hips (at least 3), or None."""
    tv = kps[_TORSO, 2] > 0
    if tv.sum() < 3:
        return None
    t = kps[_TORSO][tv][:, :2]
    tx0, ty0 = t.min(0)
    tx1, ty1 = t.max(0)
    pad = 0.1 * max(tx1 - tx0, 5.0)
    return (float(tx0 - pad), float(ty0), float(tx1 - tx0 + 2 * pad), float(max(ty1 - ty0, 2.0)))
