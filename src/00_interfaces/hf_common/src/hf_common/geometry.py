"""The stack's one home for small geometry (ROS-free, Python 3.8, numpy only).

* angles: `wrap_angle` (to [-pi, pi)), `yaw_from_quaternion`
* boxes: `iou`, `iou_matrix` of (x, y, w, h) pixel boxes (hf_common.types.Box; None or empty boxes give 0)
* the equidistant (fisheye) camera model r = f * theta(1 + k1 theta^2 + ... + k4 theta^8): `equidistant_ray`
  (one pixel, plain floats), `equidistant_unproject` / `equidistant_project` (arrays)
* `fit_velocity`: least-squares velocity of timed 2-D positions

The C++ twin is the header-only hf_geometry package; keep the formulas alike.
"""
import math
from typing import Optional, Sequence, Tuple

import numpy as np

TWO_PI = 2.0 * math.pi


# ------------------------------------------------------------------------------------------------ angles
def wrap_angle(a):
    """Angle (rad, float or array) wrapped to [-pi, pi): pi maps to -pi."""
    return (a + math.pi) % TWO_PI - math.pi


def yaw_from_quaternion(q) -> float:
    """Yaw (rad, about z) of a quaternion: an object with x, y, z, w (geometry_msgs) or a sequence (x, y, z, w)."""
    if hasattr(q, 'w'):
        x, y, z, w = q.x, q.y, q.z, q.w
    else:
        x, y, z, w = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


# ------------------------------------------------------------------------------------------------- boxes
def _box_array(boxes) -> np.ndarray:
    """Nx4 float array of (x, y, w, h); None or malformed entries become NaN rows (IoU 0 with anything)."""
    if isinstance(boxes, np.ndarray):
        return boxes.astype(float, copy=False).reshape(-1, 4)
    rows = [b if b is not None and len(b) == 4 else (math.nan,) * 4 for b in boxes]
    return np.asarray(rows, float).reshape(-1, 4)


def iou_matrix(boxes_a, boxes_b) -> np.ndarray:
    """IoU of every box in boxes_a against every box in boxes_b ((x, y, w, h); Nx4 arrays or sequences that may
    hold None). A missing, non-finite or empty (w or h <= 0) box has IoU 0 with every box."""
    a, b = _box_array(boxes_a), _box_array(boxes_b)
    if len(a) == 0 or len(b) == 0:
        return np.zeros((len(a), len(b)))
    ax2, ay2 = a[:, 0] + a[:, 2], a[:, 1] + a[:, 3]
    bx2, by2 = b[:, 0] + b[:, 2], b[:, 1] + b[:, 3]
    with np.errstate(invalid='ignore', divide='ignore'):
        iw = np.maximum(np.minimum(ax2[:, None], bx2[None]) - np.maximum(a[:, 0][:, None], b[:, 0][None]), 0.0)
        ih = np.maximum(np.minimum(ay2[:, None], by2[None]) - np.maximum(a[:, 1][:, None], b[:, 1][None]), 0.0)
        inter = iw * ih
        union = (a[:, 2] * a[:, 3])[:, None] + (b[:, 2] * b[:, 3])[None] - inter
        out = np.where(union > 0, inter / union, 0.0)
        good_a = np.isfinite(a).all(1) & (a[:, 2] > 0) & (a[:, 3] > 0)
        good_b = np.isfinite(b).all(1) & (b[:, 2] > 0) & (b[:, 3] > 0)
    out[~good_a] = 0.0
    out[:, ~good_b] = 0.0
    return np.nan_to_num(out)


def iou(a, b) -> float:
    """IoU of two (x, y, w, h) boxes; 0 when either is missing or empty."""
    return float(iou_matrix([a], [b])[0, 0])


# ------------------------------------------------------------------------------------ equidistant camera
def _undistort_theta(theta_d: float, D: Sequence[float]) -> float:
    """theta with theta * (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8) = theta_d (Newton)."""
    k1, k2, k3, k4 = (float(k) for k in D[:4])
    theta = theta_d
    for _ in range(20):
        t2 = theta * theta
        f = theta * (1 + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4)))) - theta_d
        df = 1 + t2 * (3 * k1 + t2 * (5 * k2 + t2 * (7 * k3 + 9 * k4 * t2)))
        step = f / df if df != 0 else 0.0
        theta -= step
        if abs(step) < 1e-10:
            break
    return theta


def equidistant_ray(du: float, dv: float, focal: float = 1.0,
                    D: Optional[Sequence[float]] = None) -> Tuple[float, float, float]:
    """Unit ray (optical frame: x right, y down, z forward) through the pixel (du, dv) from the principal
    point of an equidistant camera of focal `focal` px (pass normalised (u - cx) / fx, (v - cy) / fy with
    focal 1 when fx != fy). D = [k1, k2, k3, k4] (None or zeros: the ideal model r = f * theta). The
    principal point gives (0, 0, 1); rays past 90 degrees (z < 0) are valid."""
    r = math.hypot(du, dv)
    if r < 1e-12:
        return (0.0, 0.0, 1.0)
    theta = r / focal
    if D is not None and any(k != 0 for k in D[:4]):
        theta = _undistort_theta(theta, D)
    s = math.sin(theta)
    return (s * du / r, s * dv / r, math.cos(theta))


def equidistant_unproject(uv, fx: float, fy: float, cx: float, cy: float) -> np.ndarray:
    """Unit rays (Nx3, optical frame) through pixels uv (Nx2) of the ideal equidistant model."""
    uv = np.asarray(uv, float).reshape(-1, 2)
    mx = (uv[:, 0] - cx) / fx
    my = (uv[:, 1] - cy) / fy
    theta = np.hypot(mx, my)
    s = np.where(theta > 1e-9, np.sin(theta) / np.maximum(theta, 1e-9), 1.0)
    d = np.c_[mx * s, my * s, np.cos(theta)]
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def equidistant_project(points, fx: float, fy: float, cx: float, cy: float) -> Tuple[np.ndarray, np.ndarray]:
    """Pixels (Nx2) of points (Nx3, optical frame) under the ideal equidistant model, and each point's angle
    from the optical axis (rad, N), by which the caller decides what its lens images."""
    pc = np.asarray(points, float).reshape(-1, 3)
    x, y, z = pc[:, 0], pc[:, 1], pc[:, 2]
    rxy = np.hypot(x, y)
    theta = np.arctan2(rxy, z)
    s = np.where(rxy > 1e-9, theta / np.maximum(rxy, 1e-9), 1.0 / np.maximum(z, 1e-9))
    return np.stack([cx + fx * s * x, cy + fy * s * y], 1), theta


# -------------------------------------------------------------------------------------------- kinematics
def fit_velocity(samples) -> Tuple[float, float]:
    """Least-squares velocity (vx, vy) of timed positions [(t, x, y), ...]: the slope of the line through
    them (less noisy than a finite difference). Needs two distinct times; (0, 0) otherwise."""
    a = np.asarray(samples, float).reshape(-1, 3)
    if len(a) < 2:
        return 0.0, 0.0
    dt = a[:, 0] - a[:, 0].mean()
    den = float(dt @ dt)
    if not den > 0:
        return 0.0, 0.0
    return float(dt @ (a[:, 1] - a[:, 1].mean())) / den, float(dt @ (a[:, 2] - a[:, 2].mean())) / den
