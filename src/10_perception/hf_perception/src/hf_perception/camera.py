"""Camera models and 3D person positions (ROS-free).

* `CameraModel` from camera_info fields (K, D, distortion_model): 'equidistant' (fisheye, D = [k1..k4],
  r_d = f * theta_d(theta), valid past 90 deg) or 'plumb_bob' / pinhole.
* `rgbd_position`: median depth of the central part of the torso box, deprojected through K.
* `ground_position`: ray through the bottom centre of the body box intersected with the floor (z = 0 of
  base_link) using the camera pose from tf; NaN when the box bottom touches the image border.
"""
import math
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import numpy as np

from hf_common.geometry import equidistant_ray
from hf_common.types import Box, box_valid

NAN = float('nan')
NAN3 = (NAN, NAN, NAN)


class CameraModelError(ValueError):
    pass


@dataclass
class CameraModel:
    width: int
    height: int
    K: np.ndarray           # 3x3
    D: np.ndarray           # distortion coefficients
    model: str              # 'equidistant' | 'plumb_bob' | 'pinhole'

    @classmethod
    def from_info(cls, width, height, K, D, distortion_model):
        K = np.asarray(K, np.float64).reshape(-1)
        if K.size != 9 or not np.all(np.isfinite(K)) or K[0] <= 0 or K[4] <= 0:
            raise CameraModelError('camera_info K must be 9 finite values with fx, fy > 0, got %s'
                                   % K.tolist())
        D = np.asarray(D, np.float64).reshape(-1)
        model = (distortion_model or 'plumb_bob').strip()
        if model == 'equidistant':
            if D.size not in (0, 4):
                raise CameraModelError('equidistant camera_info needs D = [k1, k2, k3, k4], got %d values'
                                       % D.size)
            D = np.zeros(4) if D.size == 0 else D
        elif model in ('plumb_bob', 'rational_polynomial', 'pinhole', ''):
            model = 'plumb_bob'
        else:
            raise CameraModelError('unsupported distortion_model %r (equidistant or plumb_bob)'
                                   % distortion_model)
        if int(width) <= 0 or int(height) <= 0:
            raise CameraModelError('camera_info width/height must be > 0')
        return cls(int(width), int(height), K.reshape(3, 3), D, model)

    @property
    def fx(self):
        return self.K[0, 0]

    @property
    def fy(self):
        return self.K[1, 1]

    @property
    def cx(self):
        return self.K[0, 2]

    @property
    def cy(self):
        return self.K[1, 2]

    def scaled_to(self, width, height):
        """The same camera for an image of another size (e.g. camera_info for a resized image)."""
        if width == self.width and height == self.height:
            return self
        sx, sy = width / self.width, height / self.height
        K = self.K.copy()
        K[0] *= sx
        K[1] *= sy
        return CameraModel(width, height, K, self.D, self.model)

    def pixel_ray(self, u: float, v: float) -> np.ndarray:
        """Unit ray (optical frame: z forward, x right, y down) through pixel (u, v)."""
        xd, yd = (u - self.cx) / self.fx, (v - self.cy) / self.fy
        if self.model == 'equidistant':
            return np.array(equidistant_ray(xd, yd, 1.0, self.D))
        if np.any(self.D[:5] != 0):
            import cv2
            pt = cv2.undistortPoints(np.array([[[u, v]]], np.float64), self.K, self.D).reshape(2)
            xd, yd = float(pt[0]), float(pt[1])
        r = np.array([xd, yd, 1.0])
        return r / np.linalg.norm(r)


def rgbd_position(depth_m: np.ndarray, torso: Optional[Box], cam: CameraModel, inner: float = 0.5,
                  min_depth: float = 0.2, max_depth: float = 10.0, min_valid: int = 10) -> Tuple[float, float, float]:
    """Torso centre in the optical frame from the median of the valid depths (finite, in [min_depth,
    max_depth]) of the central `inner` fraction of the torso box. NaN when too few valid pixels."""
    if depth_m is None or not box_valid(torso):
        return NAN3
    h, w = depth_m.shape[:2]
    cx, cy = torso[0] + torso[2] / 2.0, torso[1] + torso[3] / 2.0
    hw, hh = max(1.0, torso[2] * inner / 2.0), max(1.0, torso[3] * inner / 2.0)
    x0, x1 = int(max(0, math.floor(cx - hw))), int(min(w, math.ceil(cx + hw)))
    y0, y1 = int(max(0, math.floor(cy - hh))), int(min(h, math.ceil(cy + hh)))
    if x1 <= x0 or y1 <= y0:
        return NAN3
    patch = depth_m[y0:y1, x0:x1].astype(np.float64).ravel()
    patch = patch[np.isfinite(patch) & (patch >= min_depth) & (patch <= max_depth)]
    if patch.size < min(min_valid, (x1 - x0) * (y1 - y0)):
        return NAN3
    z = float(np.median(patch))
    u, v = min(max(cx, 0.0), w - 1.0), min(max(cy, 0.0), h - 1.0)
    ray = cam.pixel_ray(u, v)
    if ray[2] <= 1e-6:
        return NAN3
    p = ray * (z / ray[2])
    return (float(p[0]), float(p[1]), float(p[2]))


def ground_position(body: Optional[Box], cam: CameraModel, cam_to_base: np.ndarray, border_px: float = 2.0,
                    max_range: float = 15.0, height_above_floor: float = 0.0) -> Tuple[float, float, float]:
    """Point `height_above_floor` metres above the floor under the person, in the camera optical frame.

    The ray through the bottom centre of the body box (the feet) is intersected with the plane z = 0 of
    base_link; `cam_to_base` is the 4x4 transform optical frame -> base_link (from tf). NaN when the box
    bottom touches the image border (feet not visible), the ray does not hit the floor in front of the
    camera or the hit is farther than max_range.
    """
    if not box_valid(body) or cam_to_base is None:
        return NAN3
    T = np.asarray(cam_to_base, np.float64).reshape(4, 4)
    u, v = body[0] + body[2] / 2.0, body[1] + body[3]
    if v >= cam.height - border_px:
        return NAN3
    ray = cam.pixel_ray(u, v)
    d = T[:3, :3] @ ray
    o = T[:3, 3]
    if d[2] >= -1e-6 or o[2] <= 0:
        return NAN3
    s = -o[2] / d[2]
    foot = o + s * d
    if math.hypot(foot[0] - o[0], foot[1] - o[1]) > max_range:
        return NAN3
    foot[2] += height_above_floor
    R, t = T[:3, :3], T[:3, 3]
    p = R.T @ (foot - t)
    return (float(p[0]), float(p[1]), float(p[2]))


def transform_from_xyz_quat(xyz: Sequence[float], quat_xyzw: Sequence[float]) -> np.ndarray:
    x, y, z, w = [float(q) for q in quat_xyzw]
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if n < 1e-9:
        raise CameraModelError('zero quaternion')
    x, y, z, w = x / n, y / n, z / n, w / n
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = [float(v) for v in xyz]
    return T


def optical_to_base(xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)) -> np.ndarray:
    """4x4 optical frame -> base_link for a camera body at xyz/rpy (robot.yaml convention: the optical frame
    is the body frame rotated so that z is forward, x right, y down)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    Rb = np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                   [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                   [-sp, cp * sr, cp * cr]])
    R_opt = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])   # optical axes in body frame
    T = np.eye(4)
    T[:3, :3] = Rb @ R_opt
    T[:3, 3] = xyz
    return T
