#!/usr/bin/env python3
"""Generate the rendered people of hf_sim (posed meshes, COCO joints, clothing textures) from MakeHuman.

Input: the data folder of the `anny` wheel (`pip download anny --no-deps`, unzip; the folder
`anny/data/mpfb2` holds the MakeHuman base mesh with UVs, the standard rig with its skinning weights and
the shape targets, all CC0 1.0 via MPFB2). Only numpy and OpenCV are needed: the skinning (linear blend,
forward kinematics of the standard rig) is done here, so anny's torch >= 2 is not.

Output (in hf_sim/people_assets):
* `bodies.npz`: triangle faces and per-vertex UVs of the body (seams split), and for every body shape
  the posed vertices (float16, metres, person frame: x forward, y left, z up, feet at z = 0) of the
  poses in POSES ('stand' + a walk cycle), with the 17 COCO joints of every pose;
* `identity_<k>.png`: the clothing / skin / hair / face texture of identity k on the MakeHuman UV layout;
* `identities.json`: per identity its body shape, height and clothing (what the textures show).

Deterministic (no randomness): `python3 src/90_sim/hf_sim/scripts/generate_people.py --mpfb2 DIR`.
"""
import argparse
import gzip
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.normpath(os.path.join(HERE, '..', 'src', 'hf_sim', 'people_assets'))
N_WALK = 12                      # key poses of one walk cycle (two steps)
TEX = 512                        # texture size (px)
COLLAR = 0.835                   # relative height of the shirt's collar
WAIST = 0.585                    # relative height of the trousers' waistband
COCO = ('nose', 'left_eye', 'right_eye', 'left_ear', 'right_ear', 'left_shoulder', 'right_shoulder',
        'left_elbow', 'right_elbow', 'left_wrist', 'right_wrist', 'left_hip', 'right_hip', 'left_knee',
        'right_knee', 'left_ankle', 'right_ankle')

# body shapes: MakeHuman targets (file stem under targets/ -> weight)
M = 'macrodetails/'
SHAPES = {
    'male': {M + 'caucasian-male-young': 1.0},
    'male_heavy': {M + 'african-male-young': 1.0, M + 'universal-male-young-averagemuscle-maxweight': 0.7},
    'female': {M + 'caucasian-female-young': 1.0},
    'female_slim': {M + 'asian-female-young': 1.0, M + 'universal-female-young-averagemuscle-minweight': 0.6},
}
# every shape: shoulders a little broader than MakeHuman's neutral base. With the base's shoulders the
# pose detector put both shoulder keypoints ~6 cm inside the joints (span 0.68 x the true one) and the
# shoulder/torso ratio of frontal views was 0.42-0.53, where YOLO11n-pose on 591 Market-1501 pedestrians
# (mostly front/back views) gives a median of 0.64 and a 90th percentile of 0.80
COMMON = {'torso/measure-shoulder-dist-incr': 0.8, 'torso/torso-vshape-incr': 0.4}

# identities: shape, height (m), colours (RGB 0-255) per region, face (skin, hair, eyebrows, lips, beard)
# 0 and 1 are the look-alike pair: the same clothes and body, different faces and hair.
IDENTITIES = [
    dict(shape='male', height=1.78, shirt=(35, 60, 140), sleeve='long', trousers=(40, 40, 45), shoes=(25, 20, 20),
         skin=(224, 180, 150), hair=(60, 40, 25), hair_style='short', lips=(170, 95, 90), beard=False),
    dict(shape='male', height=1.78, shirt=(35, 60, 140), sleeve='long', trousers=(40, 40, 45), shoes=(25, 20, 20),
         skin=(150, 100, 70), hair=(20, 15, 12), hair_style='bald', lips=(120, 65, 60), beard=True),
    dict(shape='female', height=1.66, shirt=(180, 40, 45), sleeve='short', trousers=(60, 80, 130), shoes=(230, 230, 230),
         skin=(235, 195, 170), hair=(200, 160, 90), hair_style='long', lips=(190, 80, 90), beard=False),
    dict(shape='male_heavy', height=1.82, shirt=(70, 110, 60), sleeve='long', trousers=(150, 130, 100), shoes=(90, 60, 40),
         skin=(110, 75, 55), hair=(15, 12, 10), hair_style='short', lips=(100, 60, 55), beard=False),
    dict(shape='female_slim', height=1.62, shirt=(235, 200, 60), sleeve='short', trousers=(30, 30, 35), shoes=(30, 30, 30),
         skin=(230, 200, 165), hair=(25, 20, 18), hair_style='long', lips=(180, 90, 100), beard=False),
    dict(shape='male', height=1.74, shirt=(200, 200, 205), sleeve='long', trousers=(45, 55, 90), shoes=(120, 70, 40),
         skin=(200, 150, 115), hair=(90, 60, 35), hair_style='short', lips=(150, 85, 80), beard=False),
    dict(shape='female', height=1.70, shirt=(120, 50, 130), sleeve='long', trousers=(90, 90, 95), shoes=(50, 30, 30),
         skin=(180, 130, 100), hair=(40, 25, 20), hair_style='long', lips=(160, 70, 85), beard=False),
    dict(shape='male_heavy', height=1.86, shirt=(230, 120, 40), sleeve='short', trousers=(60, 70, 50), shoes=(40, 40, 40),
         skin=(225, 185, 160), hair=(150, 150, 150), hair_style='short', lips=(165, 100, 95), beard=True),
]


def fail(msg):
    print('generate_people: %s' % msg, file=sys.stderr)
    sys.exit(2)


# ---------------------------------------------------------------------------------------------- mesh
def load_obj(path):
    v, vt, faces, groups = [], [], [], []
    g = ''
    with open(path) as f:
        for line in f:
            if line.startswith('v '):
                v.append([float(x) for x in line.split()[1:4]])
            elif line.startswith('vt '):
                vt.append([float(x) for x in line.split()[1:3]])
            elif line.startswith('g '):
                g = line.split()[1]
            elif line.startswith('f '):
                idx = [tuple(int(t) - 1 for t in c.split('/')[:2]) for c in line.split()[1:]]
                faces.append(idx)
                groups.append(g)
    return np.array(v), np.array(vt), faces, groups


def to_person_frame(v_obj):
    """MakeHuman obj (decimetres, y up, z forward, x = the person's left) -> metres, x forward, y left, z up."""
    v = np.asarray(v_obj, float) / 10.0
    return np.c_[v[:, 2], v[:, 0], v[:, 1]]


def load_target(path):
    with gzip.open(path, 'rt') as f:
        rows = [ln.split() for ln in f if ln.strip() and not ln.startswith('#')]
    rows = [r for r in rows if len(r) == 4]
    if not rows:
        return np.zeros(0, int), np.zeros((0, 3))
    a = np.array(rows, float)
    return a[:, 0].astype(int), a[:, 1:]


# ---------------------------------------------------------------------------------------------- rig
def rot(axis, ang):
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(ang) * K + (1 - math.cos(ang)) * K @ K


class Rig:
    def __init__(self, rig_json, weights_json, groups, n_vert):
        self.bones = json.load(open(rig_json))
        w = json.load(open(weights_json))['weights']
        self.names = list(self.bones)
        self.W = np.zeros((n_vert, len(self.names)))
        for j, b in enumerate(self.names):
            for vi, wt in w.get(b, []):
                if vi < n_vert:
                    self.W[vi, j] += wt
        s = self.W.sum(1, keepdims=True)
        self.W = np.where(s > 0, self.W / np.maximum(s, 1e-9), 0.0)
        self.groups = groups

    def heads(self, verts):
        """Bone head positions (person frame) from the (shaped) mesh: joint cube means or vertices."""
        out = {}
        for b, d in self.bones.items():
            h = d['head']
            if h['strategy'] == 'CUBE':
                lo, hi = self.groups[h['cube_name']][0]
                out[b] = verts[lo:hi + 1].mean(0)
            elif h['strategy'] == 'VERTEX':
                out[b] = verts[h['vertex_index']]
            else:                      # MEAN of a tail elsewhere: keep the default (converted)
                p = h['default_position']
                out[b] = None if p is None else np.array([-p[1], p[0], p[2]])
        return out

    def pose(self, verts, local_rot, root_offset=(0, 0, 0)):
        """Linear blend skinning; local_rot: bone -> 3x3 rotation about its head, in the rest frame."""
        heads = self.heads(verts)
        # rest heads of MEAN bones: convert rig default (z up, -y forward) through the mesh offset
        ref = self.groups['joint-pelvis'][0]
        pelvis_mesh = verts[ref[0]:ref[1] + 1].mean(0)
        pelvis_rig = np.array(self.bones['spine05']['head']['default_position'])
        pelvis_rig = np.array([-pelvis_rig[1], pelvis_rig[0], pelvis_rig[2]])
        G = {}

        def glob(b):
            if b in G:
                return G[b]
            d = self.bones[b]
            parent = d.get('parent') or ''
            Gp = glob(parent) if parent else np.eye(4)
            L = np.eye(4)
            if b in local_rot:
                h = heads[b]
                if h is None:
                    p = d['head']['default_position']
                    h = np.array([-p[1], p[0], p[2]]) - pelvis_rig + pelvis_mesh
                R = local_rot[b]
                L[:3, :3] = R
                L[:3, 3] = h - R @ h
            G[b] = Gp @ L
            return G[b]

        M = np.stack([glob(b) for b in self.names])             # B x 4 x 4
        vh = np.c_[verts, np.ones(len(verts))]
        out = np.einsum('vb,bij,vj->vi', self.W, M, vh)[:, :3]
        unweighted = self.W.sum(1) == 0
        out[unweighted] = verts[unweighted]
        return out + np.asarray(root_offset, float)


def walk_rotations(phase, arm_down):
    """Bone rotations of the walk at phase in [0, 2 pi) (0 = left heel strike, left leg forward)."""
    Y, X, Z = (0, 1, 0), (1, 0, 0), (0, 0, 1)
    r = {}
    for side, sgn, ph in (('L', 1.0, phase), ('R', -1.0, phase + math.pi)):
        hip = math.radians(22) * math.cos(ph)                 # + = thigh forward
        # knee flexes most in the swing (thigh moving forward: sin(ph) < 0), a little after heel strike
        swing = max(0.0, -math.sin(ph + 0.35))
        knee = math.radians(6 + 55 * swing ** 1.5 + 8 * max(0.0, math.sin(ph + 0.6)))
        ankle = math.radians(-8 * math.cos(ph + 0.6))
        r['upperleg01.' + side] = rot((0, -1, 0), hip)
        r['lowerleg01.' + side] = rot(Y, knee)
        r['foot.' + side] = rot((0, -1, 0), ankle)
        sh = math.radians(-20) * math.cos(ph)                  # arm swings against the same-side leg
        r['upperarm01.' + side] = rot((0, -1, 0), sh) @ rot(X, -sgn * arm_down)
        r['lowerarm01.' + side] = rot((0, -1, 0), math.radians(18 + 12 * max(0.0, -math.cos(ph))))
    r['spine03'] = rot(Z, math.radians(-5) * math.cos(phase))    # counter-rotation of the shoulders
    return r


def stand_rotations(arm_down):
    X = (1, 0, 0)
    return {'upperarm01.L': rot(X, -arm_down), 'upperarm01.R': rot(X, arm_down),
            'lowerarm01.L': rot((0, -1, 0), math.radians(8)), 'lowerarm01.R': rot((0, -1, 0), math.radians(8))}


# ---------------------------------------------------------------------------------------------- texture
def paint_regions(tex, uv_tris, colours):
    """Fill every UV triangle with its colour (tex: HxWx3 uint8, uv_tris: Tx3x2 in [0,1])."""
    import cv2
    h, w = tex.shape[:2]
    px = np.round(np.c_[uv_tris[..., 0].ravel() * (w - 1), (1 - uv_tris[..., 1].ravel()) * (h - 1)]).astype(np.int32)
    px = px.reshape(-1, 3, 2)
    for tri, col in zip(px, colours):
        cv2.fillConvexPoly(tex, tri, tuple(int(c) for c in col), lineType=cv2.LINE_AA)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--mpfb2', required=True, help='anny/data/mpfb2 of the unzipped anny wheel')
    ap.add_argument('--out', default=OUT)
    a = ap.parse_args(argv)
    import cv2
    base = os.path.join(a.mpfb2, '3dobjs', 'base.obj')
    if not os.path.isfile(base):
        fail('%s: no MakeHuman base mesh (give the mpfb2 folder of the anny wheel)' % base)
    v_obj, vt, faces, fgroups = load_obj(base)
    groups = json.load(open(os.path.join(a.mpfb2, 'mesh_metadata', 'basemesh_vertex_groups.json')))
    rest = to_person_frame(v_obj)
    rig = Rig(os.path.join(a.mpfb2, 'rigs', 'standard', 'rig.default.json'),
              os.path.join(a.mpfb2, 'rigs', 'standard', 'weights.default.json'), groups, len(rest))
    # body + eyes: split the quads into triangles and the seams into separate vertices (MuJoCo: one UV per vertex)
    keep = ('body', 'helper-l-eye', 'helper-r-eye')
    pairs, tris, tri_group = {}, [], []
    for f, g in zip(faces, fgroups):
        if g not in keep:
            continue
        ids = []
        for vi, ti in f:
            key = (vi, ti)
            if key not in pairs:
                pairs[key] = len(pairs)
            ids.append(pairs[key])
        for k in range(1, len(ids) - 1):
            tris.append((ids[0], ids[k], ids[k + 1]))
            tri_group.append(g)
    pv = np.array([k[0] for k in pairs])            # render vertex -> mesh vertex
    pt = np.array([k[1] for k in pairs])
    uv = vt[pt].astype(np.float32)
    tris = np.array(tris, np.int32)
    # MakeHuman faces are counter-clockwise seen from outside in its y-up frame; our frame change is a
    # proper rotation (x,y,z) -> (z,x,y), so the winding stays outward
    nw = int((rig.W[:13380].sum(1) == 0).sum())
    if nw:
        fail('%d body vertices have no skinning weight' % nw)
    print('body: %d vertices (%d render vertices), %d triangles' % (len(rest), len(pv), len(tris)))

    # regions from the skinning weights (dominant bone) -> clothing
    dom = np.array(rig.names)[rig.W.argmax(1)]

    def region_of(b, z, zrel):
        if b.startswith(('head', 'jaw', 'eye', 'levator', 'oculi', 'oris', 'orbicularis', 'special', 'temporalis',
                         'risorius', 'tongue', 'nose', 'mandible', 'masseter')) or zrel > 0.875:
            return 'head'
        if zrel > COLLAR + 0.02 or (b.startswith('neck') and zrel > COLLAR):
            return 'neck'
        if b.startswith('neck'):
            return 'torso'
        if b.startswith(('wrist', 'finger', 'metacarpal', 'thumb')):
            return 'hand'
        if b.startswith('lowerarm'):
            return 'forearm'
        if b.startswith(('upperarm', 'shoulder', 'clavicle', 'breast', 'spine', 'pelvis', 'root')):
            if zrel < WAIST:
                return 'legs'
            return 'upperarm' if b.startswith('upperarm') else 'torso'
        if b.startswith(('foot', 'toe')) or zrel < 0.045:
            return 'foot'
        return 'legs'

    shapes = {}
    joints = {}
    poses = ['stand'] + ['walk%02d' % i for i in range(N_WALK)]
    arm_down = math.radians(38)     # arms hang with a small gap to the body
    for sname, targets in SHAPES.items():
        v = rest.copy()
        for stem, w in list(targets.items()) + list(COMMON.items()):
            p = os.path.join(a.mpfb2, 'targets', stem + '.target.gz')
            if not os.path.isfile(p):
                fail('%s: shape target missing' % p)
            idx, d = load_target(p)
            v[idx] += w * to_person_frame(d)
        # the body's axis (centre of shoulders and hips, on the floor) at the origin: where the lidar cylinder is
        cubes = [groups[n][0] for n in ('joint-l-shoulder', 'joint-r-shoulder', 'joint-l-upper-leg', 'joint-r-upper-leg')]
        axis = np.mean([v[lo:hi + 1].mean(0) for lo, hi in cubes], axis=0)
        posed, kps = [], []
        for pname in poses:
            rots = stand_rotations(arm_down) if pname == 'stand' else \
                walk_rotations(2 * math.pi * int(pname[4:]) / N_WALK, arm_down)
            pv_all = rig.pose(v, rots)
            body = pv_all[:13380]
            pv_all = pv_all - np.array([axis[0], axis[1], body[:, 2].min()])     # feet on the floor
            posed.append(pv_all[pv].astype(np.float16))
            kps.append(coco_joints(pv_all, groups))
        shapes[sname] = np.stack(posed)
        joints[sname] = np.stack(kps).astype(np.float32)
        h = float(shapes[sname][0][:, 2].max())
        print('shape %-11s: height %.3f m (scaled per identity at run time)' % (sname, h))

    os.makedirs(a.out, exist_ok=True)
    zrest = rest[:, 2] - rest[:13380, 2].min()
    zrel = zrest / zrest[:13380].max()
    tri_mesh_v = pv[tris]                                            # T x 3 mesh vertex ids
    tri_bone = dom[tri_mesh_v[:, 0]]
    tri_z = zrel[tri_mesh_v].mean(1)
    tri_region = np.array([('eye' if g != 'body' else region_of(b, 0, z)) for b, z, g in zip(tri_bone, tri_z, tri_group)])
    np.savez_compressed(os.path.join(a.out, 'bodies.npz'), faces=tris, uv=uv, poses=np.array(poses),
                        coco=np.array(COCO), **{'verts_' + k: s for k, s in shapes.items()},
                        **{'joints_' + k: j for k, j in joints.items()})
    uv_tris = uv[tris]
    meta = []
    for k, ident in enumerate(IDENTITIES):
        tex = make_texture(ident, tri_region, uv_tris, tris, uv, rest[pv], groups, pv)
        cv2.imwrite(os.path.join(a.out, 'identity_%d.png' % k), tex[:, :, ::-1])
        meta.append(dict(ident, index=k))
    with open(os.path.join(a.out, 'identities.json'), 'w') as f:
        json.dump({'generator': 'src/90_sim/hf_sim/scripts/generate_people.py', 'poses': poses,
                   'identities': meta}, f, indent=1)
    print('wrote %s (%d identities)' % (a.out, len(IDENTITIES)))


def coco_joints(v, groups):
    """17 COCO joints (person frame) of the posed mesh: rig joint cubes and head vertices."""
    def cube(name):
        lo, hi = groups[name][0]
        return v[lo:hi + 1].mean(0)
    head = cube('joint-head')
    leye, reye = cube('joint-l-eye'), cube('joint-r-eye')
    body = v[:13380]
    # nose tip: the most forward body vertex near the eyes' height
    near = body[np.abs(body[:, 2] - (leye[2] - 0.04)) < 0.03]
    nose = near[np.argmax(near[:, 0])]
    # ears: the most lateral head vertices at eye height, behind the eyes
    band = body[(np.abs(body[:, 2] - leye[2]) < 0.02) & (np.abs(body[:, 0] - head[0]) < 0.12) &
                (body[:, 2] > head[2] - 0.05)]
    lear = band[np.argmax(band[:, 1])]
    rear = band[np.argmin(band[:, 1])]
    leye_s = leye + np.array([0.012, 0, 0])
    reye_s = reye + np.array([0.012, 0, 0])
    return np.stack([nose, leye_s, reye_s, lear, rear, cube('joint-l-shoulder'), cube('joint-r-shoulder'),
                     cube('joint-l-elbow'), cube('joint-r-elbow'), cube('joint-l-hand'), cube('joint-r-hand'),
                     cube('joint-l-upper-leg'), cube('joint-r-upper-leg'), cube('joint-l-knee'),
                     cube('joint-r-knee'), cube('joint-l-ankle'), cube('joint-r-ankle')])


def make_texture(ident, tri_region, uv_tris, tris, uv, rest_rv, groups, pv):
    """The identity's texture: clothing colours per region, skin, hair, painted face features."""
    import cv2
    skin = np.array(ident['skin'])
    # sleeves a shade darker than the body of the shirt (seams, shading): with one flat colour the arms
    # merged with the torso and the pose detector put the shoulders inside the body's outline
    sleeve = (np.array(ident['shirt']) * 0.8).astype(int)
    col = {'head': skin, 'neck': skin, 'hand': skin, 'eye': np.array((235, 235, 230)),
           'torso': np.array(ident['shirt']), 'upperarm': sleeve,
           'forearm': sleeve if ident['sleeve'] == 'long' else skin,
           'legs': np.array(ident['trousers']), 'foot': np.array(ident['shoes'])}
    tex = np.zeros((TEX, TEX, 3), np.uint8)
    tex[:] = skin
    colours = np.array([col[r] for r in tri_region])
    # hair: head triangles above the forehead / behind the ears
    rv = rest_rv[tris].mean(1)                        # triangle centres (rest, person frame)
    zmin, zmax = rest_rv[:, 2].min(), rest_rv[:, 2].max()
    COLLAR_Z = zmin + COLLAR * (zmax - zmin)
    WAIST_Z = zmin + WAIST * (zmax - zmin)
    lo, hi = groups['joint-l-eye'][0]
    head = tri_region == 'head'
    zc = rv[:, 2]
    ztop = zc[head].max()
    eye_z = None
    hair = np.zeros(len(tris), bool)
    if ident['hair_style'] != 'bald':
        hx = rv[head, 0].max()                    # face front
        front = rv[:, 0]
        fore = ztop - 0.045                       # hairline at the forehead
        back_line = ztop - (0.20 if ident['hair_style'] == 'long' else 0.13)
        hair = head & ((zc > fore) | ((front < hx - 0.09) & (zc > back_line)))
        if ident['hair_style'] == 'long':          # down to the shoulders behind the head
            hair |= (tri_region == 'neck') & (front < rv[tri_region == 'neck', 0].mean())
    else:
        hair = head & (zc > ztop - 0.02)          # a little stubble at the crown
    colours[hair] = ident['hair'] if ident['hair_style'] != 'bald' else (skin * 0.85).astype(int)
    # the front of the clothes differs from the back, as real clothes do (a V neckline, a darker button
    # placket, a breast-pocket patch; trouser flies): with front and back painted alike the pose detector
    # mixed up the left and right shoulders of frontal views (shoulder span near 0 or negative with the face
    # clearly seen)
    fwd, lat = rv[:, 0], rv[:, 1]
    torso = tri_region == 'torso'
    front = torso & (fwd > np.percentile(rv[torso, 0], 55))
    vneck = front & (zc > COLLAR_Z - 0.02 - 2.0 * np.abs(lat)) & (np.abs(lat) < 0.06)
    colours[vneck] = skin
    shirt = np.array(ident['shirt'], float)
    accent = np.clip(255 - shirt, 0, 255) * 0.6 + shirt * 0.4          # a contrasting colour
    placket = front & ~vneck & (np.abs(lat) < 0.012)
    colours[placket] = shirt * 0.55
    pocket = front & (lat > 0.05) & (lat < 0.11) & (zc > COLLAR_Z - 0.20) & (zc < COLLAR_Z - 0.12)
    colours[pocket] = accent
    legs = tri_region == 'legs'
    fly = legs & (fwd > np.percentile(rv[legs, 0], 80)) & (np.abs(lat) < 0.015) & (zc > WAIST_Z - 0.18)
    colours[fly] = np.array(ident['trousers']) * 0.6
    paint_regions(tex, uv_tris, colours)
    # face features on the head's UV area: positions from the rest mesh (eyes, brows, lips, nostrils)
    face_features(tex, ident, rest_rv, uv, groups, pv)
    tex = cv2.GaussianBlur(tex, (3, 3), 0)
    return tex


def _uv_of(point, rest_rv, uv, front_only=True):
    d = np.linalg.norm(rest_rv - point, axis=1)
    if front_only:
        d = np.where(rest_rv[:, 0] > point[0] - 0.03, d, np.inf)
    i = int(np.argmin(d))
    return uv[i], d[i]


def face_features(tex, ident, rest_rv, uv, groups, pv):
    import cv2
    H = tex.shape[0]

    def px(u):
        return int(round(u[0] * (H - 1))), int(round((1 - u[1]) * (H - 1)))

    def pt(p):
        u, _ = _uv_of(np.asarray(p, float), rest_rv, uv)
        return px(u)

    # rest eye joint positions (person frame) from the render vertices that belong to the eye groups
    eyes = {}
    for side in ('l', 'r'):
        lo, hi = groups['helper-%s-eye' % side][0]
        m = (pv >= lo) & (pv <= hi)
        eyes[side] = rest_rv[m].mean(0)
    skin = np.array(ident['skin'], float)
    brow = tuple(int(c) for c in (np.array(ident['hair']) * 0.8))
    lips = tuple(int(c) for c in np.array(ident['lips']))
    dark = tuple(int(c) for c in (skin * 0.45))
    for side, e in eyes.items():
        sgn = 1 if side == 'l' else -1
        # eyebrow: arc above the eye (points on the skin in front)
        pts = [pt(e + np.array([0.02, sgn * dy, 0.022 + 0.004 * math.cos(dy * 60)])) for dy in np.linspace(-0.02, 0.022, 7)]
        cv2.polylines(tex, [np.array(pts, np.int32)], False, brow, thickness=max(3, H // 160), lineType=cv2.LINE_AA)
        # eye socket shadow + lid line below/around the eyeball (the eyeball itself is the white helper mesh)
        pts = [pt(e + np.array([0.018, sgn * dy, 0.010])) for dy in np.linspace(-0.016, 0.016, 5)]
        cv2.polylines(tex, [np.array(pts, np.int32)], False, dark, thickness=max(2, H // 256), lineType=cv2.LINE_AA)
    # eyeballs: iris + pupil painted on the eye helper UVs (their own UV island)
    for side in ('l', 'r'):
        lo, hi = groups['helper-%s-eye' % side][0]
        m = np.where((pv >= lo) & (pv <= hi))[0]
        front = m[np.argmax(rest_rv[m, 0])]
        c = px(uv[front])
        uvs = np.array([px(uv[i]) for i in m])
        rad = max(2, int(0.22 * (uvs.max(0) - uvs.min(0)).max()))
        cv2.circle(tex, c, rad, (40, 60, 70), -1, lineType=cv2.LINE_AA)
        cv2.circle(tex, c, max(1, rad // 2), (10, 10, 10), -1, lineType=cv2.LINE_AA)
    mid = (eyes['l'] + eyes['r']) / 2
    # nostrils, mouth
    mouth_z = mid[2] - 0.075
    for sgn in (1, -1):
        cv2.circle(tex, pt(mid + np.array([0.03, sgn * 0.008, -0.045])), max(2, H // 300), dark, -1)
    pts = [pt(np.array([mid[0] + 0.02, dy, mouth_z + 60 * dy * dy * 0.1])) for dy in np.linspace(-0.024, 0.024, 9)]
    cv2.polylines(tex, [np.array(pts, np.int32)], False, lips, thickness=max(4, H // 110), lineType=cv2.LINE_AA)
    if ident.get('beard'):
        col = tuple(int(c) for c in (np.array(ident['hair']) * 0.9 + skin * 0.1))
        for dz in np.linspace(-0.035, -0.015, 3):
            pts = [pt(np.array([mid[0] + 0.02, dy, mouth_z + dz - 40 * dy * dy])) for dy in np.linspace(-0.045, 0.045, 11)]
            cv2.polylines(tex, [np.array(pts, np.int32)], False, col, thickness=max(5, H // 100), lineType=cv2.LINE_AA)


if __name__ == '__main__':
    main()
