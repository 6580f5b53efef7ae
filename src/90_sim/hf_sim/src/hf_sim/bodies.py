"""Articulated people of rendered mode: posed MakeHuman meshes, identities, walk phase, ground truth.

The meshes, joints and textures in people_assets/ are made once by scripts/generate_people.py (MakeHuman
base mesh, rig and shape targets, CC0 1.0; see people_assets/LICENSE.md). Loading needs numpy only:
`bodies.npz` holds, per body shape, the vertices of the poses 'stand' + 'walk00'..'walk11' (a walk cycle
of two steps) and the 17 COCO joints of every pose, in the person frame (x forward, y left, z up, feet
at z = 0), at the shape's own height; a person is scaled to its height.

`Gait` turns a person's motion into the pose to show: the walk phase advances with the distance walked
(one cycle = two steps = STRIDE x height), standing people (speed < 0.15 m/s) blend to 'stand'.
"""
import json
import math
import os
import struct

import numpy as np

ASSET_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'people_assets')
STRIDE = 0.80          # walk cycle length (two steps) / body height; ~1.4 m for a 1.75 m adult
WALK_SPEED = 0.15      # m/s below which a person shows the standing pose


class AssetError(FileNotFoundError):
    pass


class BodyAssets:
    """The shipped people (loaded once per process)."""
    _cache = None

    def __init__(self, folder=ASSET_DIR):
        path = os.path.join(folder, 'bodies.npz')
        meta_path = os.path.join(folder, 'identities.json')
        if not (os.path.isfile(path) and os.path.isfile(meta_path)):
            raise AssetError('hf_sim: people assets missing in %s (scripts/generate_people.py)' % folder)
        z = np.load(path, allow_pickle=False)
        self.faces = z['faces'].astype(np.int32)
        self.uv = z['uv'].astype(np.float32)
        self.poses = [str(p) for p in z['poses']]
        self.coco = [str(c) for c in z['coco']]
        self.shapes = {}
        self.joints = {}
        for k in z.files:
            if k.startswith('verts_'):
                self.shapes[k[6:]] = z[k].astype(np.float32)
                self.joints[k[6:]] = z['joints_' + k[6:]].astype(np.float32)
        with open(meta_path) as f:
            self.identities = json.load(f)['identities']
        self.folder = folder
        self.n_walk = sum(1 for p in self.poses if p.startswith('walk'))
        self.shape_height = {s: float(v[0][:, 2].max()) for s, v in self.shapes.items()}
        # a subset of the vertices for the true box (every 7th + the extremes are enough at 640 px)
        self.box_idx = np.arange(0, self.shapes[next(iter(self.shapes))].shape[1], 7)

    @classmethod
    def get(cls):
        if cls._cache is None:
            cls._cache = cls()
        return cls._cache

    def texture_path(self, ident):
        return os.path.join(self.folder, 'identity_%d.png' % ident)

    def appearance(self, identity):
        """Shipped identity shown for a simulated identity index."""
        return int(identity) % len(self.identities)

    def scale(self, ident, height):
        return float(height) / self.shape_height[self.identities[ident]['shape']]

    def msh(self, shape, pose_index, scale=1.0):
        """MuJoCo MSH bytes (vertices, texcoords, faces) of one posed mesh."""
        v = (self.shapes[shape][pose_index] * scale).astype(np.float32)
        # MuJoCo texcoords: v = 0 is the first image row (OBJ's v = 0 is the last)
        tc = np.c_[self.uv[:, 0], 1.0 - self.uv[:, 1]].astype(np.float32)
        head = struct.pack('<4i', len(v), 0, len(tc), len(self.faces))
        return head + v.tobytes() + tc.tobytes() + self.faces.astype(np.int32).tobytes()

    def vertices(self, ident, pose, height):
        """Nx3 posed vertices (person frame) of identity ident at the given pose name or index."""
        s = self.identities[ident]['shape']
        i = pose if isinstance(pose, int) else self.poses.index(pose)
        return self.shapes[s][i] * self.scale(ident, height)

    def keypoints(self, ident, pose, height):
        s = self.identities[ident]['shape']
        i = pose if isinstance(pose, int) else self.poses.index(pose)
        return self.joints[s][i] * self.scale(ident, height)


class Gait:
    """Walk phase of each person from the distance it walked; pose index to show."""

    def __init__(self, assets: BodyAssets):
        self.assets = assets
        self.phase = {}
        self.last = {}

    def pose_index(self, key, pos, height, speed):
        pos = np.asarray(pos, float)
        prev = self.last.get(key)
        self.last[key] = pos.copy()
        ph = self.phase.get(key, 0.0)
        if prev is not None:
            ph = (ph + float(np.hypot(*(pos - prev))) / (STRIDE * height)) % 1.0
        self.phase[key] = ph
        if speed < WALK_SPEED:
            return 0
        return 1 + int(round(ph * self.assets.n_walk)) % self.assets.n_walk


def person_transform(x, y, yaw):
    """4x4 map <- person frame."""
    c, s = math.cos(yaw), math.sin(yaw)
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    T[0, 3], T[1, 3] = x, y
    return T


def yaw_to_camera_deg(person_xy, person_yaw, cam_xy):
    """True body yaw w.r.t. a camera in hf_tracking.viewpoint's convention: 0 = facing the camera,
    +-180 = back to it, +90 = the person's left side faces the camera."""
    to_cam = math.atan2(cam_xy[1] - person_xy[1], cam_xy[0] - person_xy[0])
    d = person_yaw - to_cam
    return -math.degrees(math.atan2(math.sin(d), math.cos(d)))


def person_truth(assets, ident, pose, height, T_map_person, T_map_cam, cam, min_px=2.0):
    """Ground truth of one person in one camera image (occlusions by other things not considered):
    dict box (x, y, w, h) of the projected posed mesh clipped to the image (None when nothing is imaged),
    keypoints 17x3 (u, v, 1 = imaged / 0 = behind the camera or outside the image), yaw_deg (see
    yaw_to_camera_deg) and distance (m, camera to the person's axis on the floor plane)."""
    T = np.linalg.inv(T_map_cam) @ T_map_person
    v = assets.vertices(ident, pose, height)[assets.box_idx]
    pc = v @ T[:3, :3].T + T[:3, 3]
    uv, ok = cam.project(pc)
    ok &= cam.in_image(uv)
    box = None
    if ok.sum() >= 3:
        x0, y0 = uv[ok].min(0)
        x1, y1 = uv[ok].max(0)
        if x1 - x0 >= min_px and y1 - y0 >= min_px:
            box = (float(x0), float(y0), float(x1 - x0), float(y1 - y0))
    kp = assets.keypoints(ident, pose, height)
    kc = kp @ T[:3, :3].T + T[:3, 3]
    kuv, kok = cam.project(kc)
    kok &= cam.in_image(kuv)
    cam_xy = T_map_cam[:2, 3]
    pxy = T_map_person[:2, 3]
    pyaw = math.atan2(T_map_person[1, 0], T_map_person[0, 0])
    return {'box': box, 'keypoints': np.c_[kuv, kok.astype(float)], 'yaw_deg': yaw_to_camera_deg(pxy, pyaw, cam_xy),
            'distance': float(np.hypot(*(pxy - cam_xy)))}
