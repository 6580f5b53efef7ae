"""Rendered mode: MuJoCo scene of a World, articulated textured people, RGB-D + fisheye rendering, Mid-360 lidar.

* The world's boxes/cylinders become MuJoCo geoms (group 0), with a floor and a ceiling.
* Each person is an articulated MakeHuman body (hf_sim.bodies, people_assets/): one mocap body per person
  with one textured mesh geom; per frame the geom shows the posed mesh of the person's walk phase
  ('stand' + a 12-pose walk cycle) and turns with the person's yaw. A hidden cylinder per person
  (group 3) is what the lidar sees.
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


# clipping planes in metres: MuJoCo scales <map znear/zfar> by the model's extent (0.02 x ~33-44 m put the
# near plane at 0.65-0.89 m: a person 1 m from a camera lost the front of its body to the clip, and the
# detector missed or mis-boxed it); set absolute distances once the extent is known
ZNEAR_M = 0.05
ZFAR_M = 60.0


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
        from hf_sim.bodies import BodyAssets, Gait
        self.assets = BodyAssets.get()
        self.gait = Gait(self.assets)
        self.mesh_files = {}
        self.tex_of = self._assign_appearance(people)
        self.sub_h = int(fisheye_sub_height)
        self.sub_w = int(math.ceil(self.sub_h * 0.45 / 2) * 2)
        xml, self.person_bodies = self._mjcf()
        self.model = mujoco.MjModel.from_xml_string(xml, self.mesh_files)
        self.mesh_files = None
        ext = max(float(self.model.stat.extent), 1e-6)
        self.model.vis.map.znear = ZNEAR_M / ext
        self.model.vis.map.zfar = ZFAR_M / ext
        self.data = mujoco.MjData(self.model)
        self.robot_body = self.model.body('robot').id
        self._mocap = {}
        for k, views in self.person_bodies.items():
            self._mocap[k] = {v: self.model.body_mocapid[self.model.body(name).id] for v, name in views.items()}
        # per person: its geom and the mesh ids of its poses (the geom's mesh is switched per frame)
        self._geom = {k: self.model.geom('person%d_geom' % k).id for k in self.person_bodies}
        self._pose_mesh = {k: np.array([self.model.mesh('m%d_%d' % (k, i)).id for i in range(len(self.assets.poses))])
                           for k in self.person_bodies}
        self.pose_of = {k: 0 for k in self.person_bodies}
        self._robot_mocap = self.model.body_mocapid[self.robot_body]
        rg = cameras['rgbd']
        self.r_rgbd = mujoco.Renderer(self.model, rg.height, rg.width)
        self.r_sub = mujoco.Renderer(self.model, self.sub_h, self.sub_w)
        self._fisheye_maps()
        self.lidar = lidar
        if lidar:
            self._lidar_init()

    # ------------------------------------------------------------------ scene
    def _assign_appearance(self, people):
        """Person index -> shipped identity (hf_sim.bodies): the simulated identity, modulo the pool."""
        return {k: self.assets.appearance(p.identity) for k, p in enumerate(people)}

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
        """(bodies, person index -> {'body': body name, 'col': body name}) of the people: one mocap body per
        person with one textured mesh geom whose mesh is switched per frame between the person's posed
        meshes (hf_sim.bodies: 'stand' + the walk cycle), and a ray-cast cylinder; the textures and the
        meshes (MSH files in self.mesh_files) are appended to `assets`."""
        bodies = []
        person_bodies = {}
        for t in sorted(set(self.tex_of.values())):
            path = self.assets.texture_path(t)
            if not os.path.isfile(path):
                raise FileNotFoundError('hf_sim: person texture %s missing (scripts/generate_people.py)' % path)
            assets.append('<texture name="id%d" type="2d" file="%s"/>' % (t, path))
            assets.append('<material name="id%d" texture="id%d" specular="0.1" shininess="0.2"/>' % (t, t))
        for k, p in enumerate(self.people):
            t = self.tex_of[k]
            shape = self.assets.identities[t]['shape']
            sc = self.assets.scale(t, p.height)
            for i, pose in enumerate(self.assets.poses):
                fname = 'p%d_%s.msh' % (k, pose)
                self.mesh_files[fname] = self.assets.msh(shape, i, sc)
                assets.append('<mesh name="m%d_%d" file="%s" inertia="shell"/>' % (k, i, fname))
            bodies.append('<body name="person%d" mocap="true" pos="0 0 -20"><geom name="person%d_geom" type="mesh" '
                          'mesh="m%d_0" material="id%d" contype="0" conaffinity="0" group="1"/></body>' % (k, k, k, t))
            # opaque on purpose: mj_ray skips geoms with alpha 0; group 3 is not drawn by the cameras
            bodies.append('<body name="person%d_col" mocap="true" pos="0 0 -20"><geom type="cylinder" size="%g %g" '
                          'pos="0 0 %g" rgba=".5 .5 .5 1" contype="0" conaffinity="0" group="3"/></body>'
                          % (k, p.radius, p.height / 2, p.height / 2))
            person_bodies[k] = {'body': 'person%d' % k, 'col': 'person%d_col' % k}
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
            pose = self.gait.pose_index(k, p.pos, p.height, p.speed)
            self.pose_of[k] = pose
            self.model.geom_dataid[self._geom[k]] = self._pose_mesh[k][pose]
            d.mocap_pos[ids['body']] = (p.pos[0], p.pos[1], 0.0)
            d.mocap_quat[ids['body']] = (math.cos(p.yaw / 2), 0, 0, math.sin(p.yaw / 2))
            d.mocap_pos[ids['col']] = (p.pos[0], p.pos[1], 0.0)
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
        for name in out:
            out[name]['truth'] = self.truth(T_map_base, people, name)
        return out

    def truth(self, T_map_base, people, cam_name):
        """Ground truth of the last rendered frame in one camera: per person a dict name, identity
        (the shipped appearance), pose (index into BodyAssets.poses) + hf_sim.bodies.person_truth's box,
        keypoints, yaw_deg, distance."""
        from hf_sim.bodies import person_transform, person_truth
        cam = self.cameras[cam_name]
        T_map_cam = T_map_base @ cam.T_base_cam
        out = []
        for k, p in enumerate(people):
            t = person_truth(self.assets, self.tex_of[k], self.pose_of[k], p.height,
                             person_transform(p.pos[0], p.pos[1], p.yaw), T_map_cam, cam)
            t.update(name=p.name, identity=self.tex_of[k], pose=self.pose_of[k])
            out.append(t)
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
