"""Rendered mode: MuJoCo scene of a World, photo-textured people, RGB-D + fisheye rendering, Mid-360 lidar.

* The world's boxes/cylinders become MuJoCo geoms (group 0), with a floor and a ceiling.
* Each person is a set of silhouette meshes textured with a photo cut-out (textures/person<k>_*.png,
  made by hf_sim.make_textures): front, back, left and right views. The view matching the person's
  yaw relative to the robot is placed facing the robot (a view-dependent billboard), the others are
  parked under the floor. A hidden cylinder per person (group 3) is what the lidar sees.
* RGB-D: one pinhole render (colour + depth, so depth is registered to rgb); depth in metres along
  the optical axis, NaN beyond max_depth.
* Fisheye: three pinhole renders (yaw -60, 0, +60 deg, 110 deg vertical FOV) remapped to the
  equidistant model with cv2.remap.
* Lidar: mujoco-lidar's Livox Mid-360 pattern (scan_mode/mid360.npy), points_per_scan rays per scan
  taken consecutively from the pattern, cast with mj_multiRay against groups 0 and 3.
Needs MUJOCO_GL=egl (set here when unset) and Mesa/EGL.
"""
import math
import os

import numpy as np

TEXTURE_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'textures')
VIEWS = ('front', 'back', 'left', 'right')
GRID = (36, 100)        # silhouette mesh cells (x, y)


def _load_rgba(path):
    import cv2
    im = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if im is None or im.ndim != 3 or im.shape[2] != 4:
        raise FileNotFoundError('person texture %s missing or not RGBA (run python3 -m hf_sim.make_textures)' % path)
    return im


def silhouette_mesh(alpha, height, mirror=False):
    """Vertices (Nx3, plane x=0 facing +x, y to the viewer's right = +y) , faces, texcoords of the cells
    of the alpha mask that are at least half opaque. Returns (vertex, face, texcoord, width_m)."""
    import cv2
    h, w = alpha.shape
    width = height * w / float(h)
    gx, gy = GRID
    cov = cv2.resize((alpha > 127).astype(np.float32), (gx, gy), interpolation=cv2.INTER_AREA)
    if mirror:
        cov = cov[:, ::-1]
    vid = -np.ones((gy + 1, gx + 1), int)
    verts, tex, faces = [], [], []

    def v(i, j):
        if vid[i, j] < 0:
            vid[i, j] = len(verts)
            u = j / gx
            verts.append((0.0, (u - 0.5) * width, height * (1 - i / gy)))
            tex.append((1 - u if mirror else u, i / gy))
        return vid[i, j]

    for i in range(gy):
        for j in range(gx):
            if cov[i, j] >= 0.5:
                a, b, c, d = v(i, j), v(i, j + 1), v(i + 1, j + 1), v(i + 1, j)
                # counter-clockwise seen from +x (the viewer): normal +x
                faces += [(a, d, c), (a, c, b)]
    return np.array(verts), np.array(faces), np.array(tex), width


def _fmt(a):
    return ' '.join('%.5g' % x for x in np.asarray(a).ravel())


class Renderer:
    def __init__(self, world, people, robot_cfg, cameras, seed=0, lidar=True, fisheye_sub_height=640):
        os.environ.setdefault('MUJOCO_GL', 'egl')
        import mujoco
        self.mj = mujoco
        self.world = world
        self.people = people
        self.cameras = cameras
        self.robot_cfg = robot_cfg
        self.rng = np.random.default_rng(seed)
        self.tex_of = self._assign_textures(people)
        self.sub_h = int(fisheye_sub_height)
        self.sub_w = int(math.ceil(self.sub_h * 0.45 / 2) * 2)
        xml, self.person_bodies = self._mjcf()
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        self.robot_body = self.model.body('robot').id
        self._mocap = {}
        for k, views in self.person_bodies.items():
            self._mocap[k] = {v: self.model.body_mocapid[self.model.body(name).id] for v, name in views.items()}
        self._robot_mocap = self.model.body_mocapid[self.robot_body]
        rg = cameras['rgbd']
        self.r_rgbd = mujoco.Renderer(self.model, rg.height, rg.width)
        self.r_sub = mujoco.Renderer(self.model, self.sub_h, self.sub_w)
        self._fisheye_maps()
        self.lidar = lidar
        if lidar:
            self._lidar_init()

    # ------------------------------------------------------------------ scene
    @staticmethod
    def _assign_textures(people):
        n_tex = len([f for f in os.listdir(TEXTURE_DIR) if f.endswith('_front.png')]) if os.path.isdir(TEXTURE_DIR) else 0
        if n_tex < 2:
            raise FileNotFoundError('hf_sim: person textures missing in %s (python3 -m hf_sim.make_textures)' % TEXTURE_DIR)
        out = {}
        nxt = 1
        for k, p in enumerate(people):
            if p.role == 'target':
                out[k] = 0
            else:
                out[k] = nxt % n_tex if nxt % n_tex != 0 else 1
                nxt += 1
        return out

    def _mjcf(self):
        """The MJCF model of the world, the people's view billboards and the robot with its cameras; returns
        (xml, person index -> {view: body name})."""
        w = self.world
        x0, y0, x1, y1 = w.bounds
        cxw, cyw = (x0 + x1) / 2, (y0 + y1) / 2
        assets, geoms = self._room_xml()
        bodies, person_bodies = self._people_xml(assets)
        bodies.append(self._robot_xml())
        xml = ('<mujoco model="hf_%s"><compiler angle="radian" balanceinertia="true" boundmass="0.001" boundinertia="0.0001"/>'
               '<visual><global offwidth="1280" offheight="1280"/><quality shadowsize="0" offsamples="0"/>'
               '<map znear="0.02" zfar="60"/><headlight ambient=".45 .45 .45" diffuse=".35 .35 .35" specular="0 0 0"/>'
               '</visual><asset>%s</asset><worldbody>'
               '<light directional="true" pos="%g %g 6" dir="0.3 0.2 -1" diffuse=".5 .5 .5" castshadow="false"/>'
               '%s%s</worldbody></mujoco>') % (w.name, ''.join(assets), cxw, cyw, ''.join(geoms), ''.join(bodies))
        return xml, person_bodies

    def _room_xml(self):
        """(assets, geoms) of the floor, the ceiling and the obstacles."""
        w = self.world
        x0, y0, x1, y1 = w.bounds
        cxw, cyw = (x0 + x1) / 2, (y0 + y1) / 2
        sx, sy = (x1 - x0) / 2 + 1, (y1 - y0) / 2 + 1
        assets = ['<texture name="floor" type="2d" builtin="checker" rgb1=".62 .60 .56" rgb2=".55 .53 .50" '
                  'width="512" height="512" mark="edge" markrgb=".45 .45 .45"/>',
                  '<material name="floor" texture="floor" texrepeat="%g %g" specular="0.1"/>' % (sx, sy),
                  '<texture name="wall" type="2d" builtin="flat" rgb1=".86 .85 .80" width="64" height="64" '
                  'random="0.02" rgb2=".80 .80 .76"/>',
                  '<material name="wall" texture="wall" texrepeat="4 1"/>']
        geoms = ['<geom name="floor" type="plane" pos="%g %g 0" size="%g %g 0.1" material="floor" group="0"/>'
                 % (cxw, cyw, sx, sy),
                 '<geom name="ceiling" type="box" pos="%g %g %g" size="%g %g 0.02" rgba=".93 .93 .92 1" group="0"/>'
                 % (cxw, cyw, w.wall_height + 0.02, sx, sy)]
        for o in w.obstacles:
            col = '%g %g %g 1' % tuple(o.color)
            mat = ' material="wall"' if o.kind == 'wall' else ' rgba="%s"' % col
            if o.shape == 'box':
                geoms.append('<geom name="%s" type="box" pos="%g %g %g" size="%g %g %g" euler="0 0 %g"%s group="0"/>'
                             % (o.name, o.center[0], o.center[1], o.height / 2, o.size[0] / 2, o.size[1] / 2,
                                o.height / 2, o.yaw, mat))
            else:
                geoms.append('<geom name="%s" type="cylinder" pos="%g %g %g" size="%g %g"%s group="0"/>'
                             % (o.name, o.center[0], o.center[1], o.height / 2, o.radius, o.height / 2, mat))
        return assets, geoms

    def _people_xml(self, assets):
        """(bodies, person index -> {view: body name}) of the people's textured view billboards (one mocap body
        per view) and their ray-cast cylinders; their textures and meshes are appended to `assets`."""
        bodies = []
        person_bodies = {}
        used = sorted(set(self.tex_of.values()))
        for t in used:
            for view, fname in (('front', 'front'), ('back', 'back'), ('side', 'side')):
                path = os.path.join(TEXTURE_DIR, 'person%d_%s.png' % (t, fname))
                _load_rgba(path)
                assets.append('<texture name="p%d_%s" type="2d" file="%s"/>' % (t, view, path))
                assets.append('<material name="p%d_%s" texture="p%d_%s" specular="0.05" shininess="0.1"/>'
                              % (t, view, t, view))
        for k, p in enumerate(self.people):
            t = self.tex_of[k]
            views = {}
            for view in VIEWS:
                src = 'side' if view in ('left', 'right') else view
                al = _load_rgba(os.path.join(TEXTURE_DIR, 'person%d_%s.png' % (t, src)))[:, :, 3]
                vert, face, tex, _ = silhouette_mesh(al, p.height, mirror=(view == 'right'))
                mname = 'm%d_%s' % (k, view)
                assets.append('<mesh name="%s" vertex="%s" face="%s" texcoord="%s" inertia="shell"/>'
                              % (mname, _fmt(vert), ' '.join(str(int(i)) for i in face.ravel()), _fmt(tex)))
                bname = 'person%d_%s' % (k, view)
                bodies.append('<body name="%s" mocap="true" pos="0 0 -20"><geom type="mesh" mesh="%s" '
                              'material="p%d_%s" contype="0" conaffinity="0" group="1"/></body>'
                              % (bname, mname, t, 'side' if view in ('left', 'right') else view))
                views[view] = bname
            # opaque on purpose: mj_ray skips geoms with alpha 0; group 3 is not drawn by the cameras
            bodies.append('<body name="person%d_col" mocap="true" pos="0 0 -20"><geom type="cylinder" size="%g %g" '
                          'pos="0 0 %g" rgba=".5 .5 .5 1" contype="0" conaffinity="0" group="3"/></body>'
                          % (k, p.radius, p.height / 2, p.height / 2))
            views['col'] = 'person%d_col' % k
            person_bodies[k] = views
        return bodies, person_bodies

    def _robot_xml(self):
        """The robot's body with its cameras (MuJoCo cameras look along -z, x right, y up)."""
        cams = []
        for name, cam in self.cameras.items():
            pos = cam.T_base_cam[:3, 3]
            if name == 'rgbd':
                fovy = math.degrees(2 * math.atan(cam.height / 2.0 / cam.fy))
                cams.append('<camera name="rgbd" pos="%g %g %g" xyaxes="%s" fovy="%.6f"/>'
                            % (pos[0], pos[1], pos[2], _fmt(np.r_[cam.T_base_cam[:3, 0], -cam.T_base_cam[:3, 1]]), fovy))
            else:
                for j, yaw in enumerate((-60.0, 0.0, 60.0)):
                    R = cam.T_base_cam[:3, :3] @ _rot_y_optical(math.radians(yaw))
                    cams.append('<camera name="fe%d" pos="%g %g %g" xyaxes="%s" fovy="118"/>'
                                % (j, pos[0], pos[1], pos[2], _fmt(np.r_[R[:, 0], -R[:, 1]])))
        r = self.robot_cfg['robot']
        return ('<body name="robot" mocap="true"><geom type="cylinder" size="%g 0.25" pos="0 0 0.25" '
                'rgba=".2 .2 .25 1" contype="0" conaffinity="0" group="2"/>%s</body>'
                % (r['footprint_radius'], ''.join(cams)))

    def _update(self, T_map_base, people):
        d = self.data
        x, y = T_map_base[0, 3], T_map_base[1, 3]
        yaw = math.atan2(T_map_base[1, 0], T_map_base[0, 0])
        d.mocap_pos[self._robot_mocap] = (x, y, 0.0)
        d.mocap_quat[self._robot_mocap] = (math.cos(yaw / 2), 0, 0, math.sin(yaw / 2))
        for k, p in enumerate(people):
            ids = self._mocap[k]
            to_robot = math.atan2(y - p.pos[1], x - p.pos[0])
            vp = math.atan2(math.sin(p.yaw - to_robot), math.cos(p.yaw - to_robot))
            a = abs(math.degrees(vp))
            view = 'front' if a < 50 else 'back' if a > 130 else ('left' if vp > 0 else 'right')
            for v, mid in ids.items():
                if v == 'col':
                    d.mocap_pos[mid] = (p.pos[0], p.pos[1], 0.0)
                elif v == view:
                    d.mocap_pos[mid] = (p.pos[0], p.pos[1], 0.0)
                    d.mocap_quat[mid] = (math.cos(to_robot / 2), 0, 0, math.sin(to_robot / 2))
                else:
                    d.mocap_pos[mid] = (p.pos[0], p.pos[1], -20.0)
        self.mj.mj_forward(self.model, d)

    # ------------------------------------------------------------------ cameras
    def _fisheye_maps(self):
        fe = self.cameras['fisheye']
        u, v = np.meshgrid(np.arange(fe.width) + 0.0, np.arange(fe.height) + 0.0)
        rays = fe.unproject(np.c_[u.ravel(), v.ravel()])            # optical frame of the fisheye
        f = self.sub_h / 2.0 / math.tan(math.radians(59))
        best = np.full(len(rays), -np.inf)
        mx = np.zeros(len(rays), np.float32)
        my = np.zeros(len(rays), np.float32)
        for j, yaw in enumerate((-60.0, 0.0, 60.0)):
            R = _rot_y_optical(math.radians(yaw))                     # sub-camera optical axes in fisheye optical
            loc = rays @ R                                             # ray in the sub-camera optical frame
            z = loc[:, 2]
            better = z > best
            best = np.where(better, z, best)
            zz = np.maximum(z, 1e-6)
            su = self.sub_w / 2.0 + f * loc[:, 0] / zz + j * self.sub_w
            sv = self.sub_h / 2.0 + f * loc[:, 1] / zz
            mx = np.where(better, su, mx)
            my = np.where(better, sv, my)
        self.map_x = (mx.reshape(fe.height, fe.width) - 0.5).astype(np.float32)
        self.map_y = (my.reshape(fe.height, fe.width) - 0.5).astype(np.float32)
        theta = np.arccos(np.clip(rays[:, 2], -1, 1)).reshape(fe.height, fe.width)
        self.fe_valid = theta < fe.max_theta

    def render_cameras(self, T_map_base, people, cams, stamp):
        import cv2
        self._update(T_map_base, people)
        out = {}
        if 'rgbd' in cams:
            r = self.r_rgbd
            r.update_scene(self.data, camera='rgbd')
            rgb = r.render().copy()
            r.enable_depth_rendering()
            depth = r.render().astype(np.float32)
            r.disable_depth_rendering()
            depth[(depth <= 0.02) | (depth > self.cameras['rgbd'].max_depth)] = np.nan
            out['rgbd'] = {'rgb': rgb, 'depth': depth, 'stamp': stamp}
        if 'fisheye' in cams:
            subs = []
            for j in range(3):
                self.r_sub.update_scene(self.data, camera='fe%d' % j)
                subs.append(self.r_sub.render())
            big = np.concatenate(subs, axis=1)
            img = cv2.remap(big, self.map_x, self.map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
            img[~self.fe_valid] = 0
            out['fisheye'] = {'rgb': img, 'stamp': stamp}
        return out

    # ------------------------------------------------------------------ lidar
    def _lidar_init(self):
        import mujoco_lidar
        path = os.path.join(os.path.dirname(mujoco_lidar.__file__), 'scan_mode', 'mid360.npy')
        ang = np.load(path, allow_pickle=False).astype(np.float64)   # (theta azimuth, phi elevation)
        th, ph = ang[:, 0], ang[:, 1]
        self.lidar_dirs = np.c_[np.cos(ph) * np.cos(th), np.cos(ph) * np.sin(th), np.sin(ph)]
        ls = self.robot_cfg['sensors']['lidar']
        self.lidar_n = int(ls['points_per_scan'])
        self.lidar_min, self.lidar_max = float(ls['min_range']), float(ls['max_range'])
        self.lidar_idx = 0
        self.geomgroup = np.array([1, 0, 0, 1, 0, 0], np.uint8)

    def render_lidar(self, T_map_lidar, people):
        """Nx4 float32 (x, y, z, intensity) in the lidar frame for one scan."""
        if not self.lidar:
            return None
        n = self.lidar_n
        idx = (self.lidar_idx + np.arange(n)) % len(self.lidar_dirs)
        self.lidar_idx = int((self.lidar_idx + n) % len(self.lidar_dirs))
        local = self.lidar_dirs[idx]
        # the people move between camera frames: place their lidar cylinders where they are now
        for k, p in enumerate(people):
            self.data.mocap_pos[self._mocap[k]['col']] = (p.pos[0], p.pos[1], 0.0)
        self.mj.mj_kinematics(self.model, self.data)
        R = T_map_lidar[:3, :3]
        vec = np.ascontiguousarray((local @ R.T).ravel())
        pnt = np.ascontiguousarray(T_map_lidar[:3, 3], np.float64)
        geomid = np.zeros(n, np.int32)
        dist = np.zeros(n, np.float64)
        self.mj.mj_multiRay(self.model, self.data, pnt, vec, self.geomgroup, 1, self.robot_body, geomid, dist,
                            None, n, self.lidar_max)
        ok = (dist >= self.lidar_min) & (dist <= self.lidar_max)
        pts = local[ok] * dist[ok, None]
        inten = np.where(self.model.geom_group[geomid[ok]] == 3, 40.0, 100.0) + self.rng.normal(0, 5, ok.sum())
        pts = pts + self.rng.normal(0, 0.01, pts.shape)       # ~2 cm (1 sigma) range noise, like the Mid-360
        return np.c_[pts, inten].astype(np.float32)

    def close(self):
        for r in (getattr(self, 'r_rgbd', None), getattr(self, 'r_sub', None)):
            if r is not None:
                r.close()


def _rot_y_optical(yaw_left):
    """Rotation of a sub-camera's optical frame w.r.t. the parent optical frame, turned by yaw_left to the
    left (about the optical -y axis, which is 'up')."""
    c, s = math.cos(yaw_left), math.sin(yaw_left)
    # turning left = rotating about optical -y: new z = (-s, 0, c), new x = (c, 0, s)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
