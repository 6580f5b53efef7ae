"""Vectorised 2D/2.5D geometry against a World's boxes and cylinders (numpy only).

Obstacles are vertical prisms from the floor to their height: oriented boxes and cylinders. Extra
(moving) cylinders (people) are passed as arrays `circles` = (centers Kx2, radii K, heights K).
"""
import math

import numpy as np


def subset(world, lo, hi):
    """Arrays of only the obstacles whose bounding box overlaps the axis-aligned box [lo, hi]."""
    a = world.arrays()
    bl, bh = a['box_aabb']
    cl, ch = a['cyl_aabb']
    mb = (bl[:, 0] <= hi[0]) & (bh[:, 0] >= lo[0]) & (bl[:, 1] <= hi[1]) & (bh[:, 1] >= lo[1])
    mc = (cl[:, 0] <= hi[0]) & (ch[:, 0] >= lo[0]) & (cl[:, 1] <= hi[1]) & (ch[:, 1] >= lo[1])
    out = {k: a[k][mb] for k in ('box_c', 'box_h', 'box_yaw', 'box_z', 'box_cos', 'box_sin')}
    out.update({k: a[k][mc] for k in ('cyl_c', 'cyl_r', 'cyl_z')})
    return out


def _mask_box(world, c, r):
    bl, bh = world.arrays()['box_aabb']
    return (bl[:, 0] <= c[0] + r) & (bh[:, 0] >= c[0] - r) & (bl[:, 1] <= c[1] + r) & (bh[:, 1] >= c[1] - r)


def _mask_cyl(world, c, r):
    cl, ch = world.arrays()['cyl_aabb']
    return (cl[:, 0] <= c[0] + r) & (ch[:, 0] >= c[0] - r) & (cl[:, 1] <= c[1] + r) & (ch[:, 1] >= c[1] - r)


def _arr(world, a):
    return world.arrays() if a is None else a


def _box_local(world, pts, a=None):
    a = _arr(world, a)
    c, s = a['box_cos'], a['box_sin']
    d = pts[:, None, :] - a['box_c'][None]          # N x B x 2
    lx = c[None] * d[..., 0] + s[None] * d[..., 1]
    ly = -s[None] * d[..., 0] + c[None] * d[..., 1]
    return lx, ly, a['box_h']


def clearance(world, pts, circles=None):
    """Signed distance (m) from each point (Nx2) to the nearest obstacle surface (negative inside)."""
    pts = np.asarray(pts, float).reshape(-1, 2)
    a = world.arrays()
    best = np.full(len(pts), np.inf)
    if len(a['box_c']):
        lx, ly, h = _box_local(world, pts)
        qx = np.abs(lx) - h[None, :, 0]
        qy = np.abs(ly) - h[None, :, 1]
        outside = np.hypot(np.maximum(qx, 0), np.maximum(qy, 0))
        inside = np.minimum(np.maximum(qx, qy), 0)
        best = np.minimum(best, (outside + inside).min(axis=1))
    if len(a['cyl_c']):
        d = np.linalg.norm(pts[:, None] - a['cyl_c'][None], axis=2) - a['cyl_r'][None]
        best = np.minimum(best, d.min(axis=1))
    if circles is not None and len(circles[0]):
        d = np.linalg.norm(pts[:, None] - np.asarray(circles[0])[None], axis=2) - np.asarray(circles[1])[None]
        best = np.minimum(best, d.min(axis=1))
    return best


def nearest_obstacle(world, p, within=None):
    """(name, signed distance) of the static obstacle nearest to point p; with `within` only obstacles
    whose bounding box is within that distance are considered ((None, inf) when there is none)."""
    p = np.asarray(p, float).reshape(1, 2)
    if within is not None:
        a = subset(world, p[0] - within, p[0] + within)
        a['box_names'] = [n for n, m in zip(world.arrays()['box_names'], _mask_box(world, p[0], within)) if m]
        a['cyl_names'] = [n for n, m in zip(world.arrays()['cyl_names'], _mask_cyl(world, p[0], within)) if m]
    else:
        a = world.arrays()
    names, dists = [], []
    if len(a['box_c']):
        lx, ly, h = _box_local(world, p, a)
        qx = np.abs(lx) - h[None, :, 0]
        qy = np.abs(ly) - h[None, :, 1]
        d = np.hypot(np.maximum(qx, 0), np.maximum(qy, 0)) + np.minimum(np.maximum(qx, qy), 0)
        names += a['box_names']
        dists += list(d[0])
    if len(a['cyl_c']):
        d = np.linalg.norm(p - a['cyl_c'], axis=1) - a['cyl_r']
        names += a['cyl_names']
        dists += list(d)
    if not dists:
        return None, math.inf
    i = int(np.argmin(dists))
    return names[i], float(dists[i])


def _ray_boxes(world, o, d, a=None):
    """Entry/exit parameters (R x B) of rays o + t d (o: Rx2 or 2, d: Rx2) through the boxes; inf when missed."""
    a = _arr(world, a)
    if not len(a['box_c']):
        return np.zeros((len(d), 0)), np.zeros((len(d), 0))
    o = np.broadcast_to(np.asarray(o, float).reshape(-1, 2), d.shape)
    c, s = a['box_cos'], a['box_sin']
    rel = o[:, None, :] - a['box_c'][None]
    ox = c * rel[..., 0] + s * rel[..., 1]
    oy = -s * rel[..., 0] + c * rel[..., 1]
    dx = c[None] * d[:, None, 0] + s[None] * d[:, None, 1]
    dy = -s[None] * d[:, None, 0] + c[None] * d[:, None, 1]
    hx, hy = a['box_h'][None, :, 0], a['box_h'][None, :, 1]
    with np.errstate(divide='ignore', invalid='ignore'):
        inv_x = 1.0 / np.where(np.abs(dx) < 1e-12, 1e-12, dx)
        inv_y = 1.0 / np.where(np.abs(dy) < 1e-12, 1e-12, dy)
        t1, t2 = (-hx - ox) * inv_x, (hx - ox) * inv_x
        t3, t4 = (-hy - oy) * inv_y, (hy - oy) * inv_y
    tmin = np.maximum(np.minimum(t1, t2), np.minimum(t3, t4))
    tmax = np.minimum(np.maximum(t1, t2), np.maximum(t3, t4))
    miss = (tmax < tmin) | (tmax < 0)
    tmin = np.where(miss, np.inf, tmin)
    tmax = np.where(miss, np.inf, tmax)
    return tmin, tmax


def _ray_circles(o, d, centers, radii):
    if not len(centers):
        return np.zeros((len(d), 0)), np.zeros((len(d), 0))
    o = np.broadcast_to(np.asarray(o, float).reshape(-1, 2), d.shape)
    rel = o[:, None, :] - np.asarray(centers)[None]            # R x K x 2
    aa = (d ** 2).sum(1)[:, None]
    bb = 2 * (rel * d[:, None, :]).sum(2)
    cc = (rel ** 2).sum(2) - np.asarray(radii)[None] ** 2
    disc = bb ** 2 - 4 * aa * cc
    ok = disc >= 0
    sq = np.sqrt(np.where(ok, disc, 0))
    t0 = (-bb - sq) / (2 * aa)
    t1 = (-bb + sq) / (2 * aa)
    miss = ~ok | (t1 < 0)
    return np.where(miss, np.inf, t0), np.where(miss, np.inf, t1)


def raycast(world, origin, directions, max_range, circles=None, cull=True):
    """2D ray cast from origin (2,) along unit directions (Rx2); returns ranges (R,), inf when nothing is hit
    within max_range. Obstacles are treated as full prisms (every obstacle is taller than a lidar's
    lowest beam within a few metres), people as circles."""
    d = np.asarray(directions, float)
    best = np.full(len(d), np.inf)
    o2 = np.asarray(origin, float)[:2]
    a = subset(world, o2 - max_range, o2 + max_range) if cull else world.arrays()
    tmin, _ = _ray_boxes(world, origin, d, a)
    if tmin.size:
        best = np.minimum(best, np.where(tmin < 0, 0.0, tmin).min(1))
    if len(a['cyl_c']):
        t0, _ = _ray_circles(origin, d, a['cyl_c'], a['cyl_r'])
        best = np.minimum(best, np.where(t0 < 0, 0.0, t0).min(1))
    if circles is not None and len(circles[0]):
        t0, _ = _ray_circles(origin, d, circles[0], circles[1])
        best = np.minimum(best, np.where(t0 < 0, 0.0, t0).min(1))
    best[best > max_range] = np.inf
    return best


def segments_blocked(world, p0, p1, circles=None, circle_ids=None, skip_id=None):
    """For 3D segments p0 (3,) or (Mx3) -> p1 (Mx3): True where a prism (obstacle of its height, or a person
    circle (center, radius, height)) blocks the segment. Persons with id == skip_id are ignored."""
    p1 = np.asarray(p1, float).reshape(-1, 3)
    p0 = np.broadcast_to(np.asarray(p0, float).reshape(-1, 3), p1.shape)
    d2 = p1[:, :2] - p0[:, :2]
    z0, dz = p0[:, 2:3], (p1[:, 2] - p0[:, 2])
    blocked = np.zeros(len(p1), bool)

    def check(tin, tout, heights):
        if not tin.size:
            return np.zeros(len(p1), bool)
        ti = np.clip(tin, 0, 1)
        to = np.clip(tout, 0, 1)
        valid = (tin < 1) & (tout > 0) & np.isfinite(tin) & (to > ti + 1e-9)
        zlow = np.minimum(z0 + dz[:, None] * ti, z0 + dz[:, None] * to)
        return (valid & (zlow < heights[None])).any(1)

    allp = np.concatenate([p0[:, :2], p1[:, :2]])
    a = subset(world, allp.min(0), allp.max(0))
    tin, tout = _ray_boxes(world, p0[:, :2], d2, a)
    blocked |= check(tin, tout, a['box_z'])
    if len(a['cyl_c']):
        tin, tout = _ray_circles(p0[:, :2], d2, a['cyl_c'], a['cyl_r'])
        blocked |= check(tin, tout, a['cyl_z'])
    if circles is not None and len(circles[0]):
        centers, radii, heights = (np.asarray(c, float) for c in circles)
        keep = np.ones(len(centers), bool)
        if skip_id is not None and circle_ids is not None:
            keep = np.array([cid != skip_id for cid in circle_ids])
        if keep.any():
            tin, tout = _ray_circles(p0[:, :2], d2, centers[keep], radii[keep])
            blocked |= check(tin, tout, heights[keep])
    return blocked


def occupancy_grid(world, resolution=0.1, inflate=0.0):
    """Boolean grid (ny, nx) of cells whose centre is within `inflate` of an obstacle, plus its origin."""
    x0, y0, x1, y1 = world.bounds
    nx = int(math.ceil((x1 - x0) / resolution))
    ny = int(math.ceil((y1 - y0) / resolution))
    xs = x0 + (np.arange(nx) + 0.5) * resolution
    ys = y0 + (np.arange(ny) + 0.5) * resolution
    gx, gy = np.meshgrid(xs, ys)
    pts = np.c_[gx.ravel(), gy.ravel()]
    clr = np.concatenate([clearance(world, pts[i:i + 20000]) for i in range(0, len(pts), 20000)])
    clr = clr.reshape(ny, nx)
    return clr, (x0, y0, resolution)


def raycast_fan(world, origin, start_angle, n, max_range, circles=None):
    """Ranges of n rays from origin at angles start_angle + k 2 pi / n (a full fan, like a spinning lidar),
    inf when nothing is hit within max_range. Same result as `raycast` but each obstacle is only tested
    against the rays inside its angular extent (~10x fewer ray/obstacle pairs in an office)."""
    o = np.asarray(origin, float)[:2]
    da = 2 * math.pi / n
    ang = start_angle + np.arange(n) * da
    dirs = np.stack([np.cos(ang), np.sin(ang)], 1)
    best = np.full(n, np.inf)
    a = subset(world, o - max_range, o + max_range)

    def pairs(center_ang, half):
        # ray index ranges [k0, k0 + cnt) (mod n) covering [center - half, center + half]
        rel = np.mod(center_ang - start_angle, 2 * math.pi)
        k0 = np.floor((rel - half) / da).astype(int)
        k1 = np.ceil((rel + half) / da).astype(int)
        cnt = np.minimum(k1 - k0 + 1, n)
        owner = np.repeat(np.arange(len(cnt)), cnt)
        start = np.repeat(np.cumsum(cnt) - cnt, cnt)
        ray = np.mod(k0[owner] + (np.arange(len(owner)) - start), n)
        return owner, ray

    if len(a['box_c']):
        c, s = a['box_cos'], a['box_sin']
        h = a['box_h']
        rel_c = a['box_c'] - o[None]
        dist_c = np.hypot(rel_c[:, 0], rel_c[:, 1])
        rad = np.hypot(h[:, 0], h[:, 1])
        inside = dist_c <= rad + 1e-9
        half = np.where(inside, math.pi, np.arcsin(np.clip(rad / np.maximum(dist_c, 1e-9), 0, 1)))
        owner, ray = pairs(np.arctan2(rel_c[:, 1], rel_c[:, 0]), half)
        d = dirs[ray]
        cc, ss = c[owner], s[owner]
        ox = -(cc * rel_c[owner, 0] + ss * rel_c[owner, 1])
        oy = -(-ss * rel_c[owner, 0] + cc * rel_c[owner, 1])
        dx = cc * d[:, 0] + ss * d[:, 1]
        dy = -ss * d[:, 0] + cc * d[:, 1]
        hx, hy = h[owner, 0], h[owner, 1]
        with np.errstate(divide='ignore', invalid='ignore'):
            ix = 1.0 / np.where(np.abs(dx) < 1e-12, 1e-12, dx)
            iy = 1.0 / np.where(np.abs(dy) < 1e-12, 1e-12, dy)
            t1, t2 = (-hx - ox) * ix, (hx - ox) * ix
            t3, t4 = (-hy - oy) * iy, (hy - oy) * iy
        tmin = np.maximum(np.minimum(t1, t2), np.minimum(t3, t4))
        tmax = np.minimum(np.maximum(t1, t2), np.maximum(t3, t4))
        hit = (tmax >= tmin) & (tmax >= 0)
        np.minimum.at(best, ray[hit], np.maximum(tmin[hit], 0.0))
    cyl_c, cyl_r = a['cyl_c'], a['cyl_r']
    if circles is not None and len(circles[0]):
        cyl_c = np.concatenate([cyl_c, np.asarray(circles[0], float).reshape(-1, 2)])
        cyl_r = np.concatenate([cyl_r, np.asarray(circles[1], float)])
    if len(cyl_c):
        rel_c = cyl_c - o[None]
        dist_c = np.hypot(rel_c[:, 0], rel_c[:, 1])
        inside = dist_c <= cyl_r
        half = np.where(inside, math.pi, np.arcsin(np.clip(cyl_r / np.maximum(dist_c, 1e-9), 0, 1)))
        owner, ray = pairs(np.arctan2(rel_c[:, 1], rel_c[:, 0]), half)
        d = dirs[ray]
        rx, ry = -rel_c[owner, 0], -rel_c[owner, 1]
        bb = 2 * (rx * d[:, 0] + ry * d[:, 1])
        cc2 = rx * rx + ry * ry - cyl_r[owner] ** 2
        disc = bb * bb - 4 * cc2
        ok = disc >= 0
        sq = np.sqrt(np.where(ok, disc, 0))
        t0 = (-bb - sq) / 2
        t1 = (-bb + sq) / 2
        hit = ok & (t1 >= 0)
        np.minimum.at(best, ray[hit], np.maximum(t0[hit], 0.0))
    best[best > max_range] = np.inf
    return best, dirs
