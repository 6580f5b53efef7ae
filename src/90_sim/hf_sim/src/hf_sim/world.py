"""World description: office layouts read from YAML (format: docs/worlds.md).

`load_world(path_or_name)` returns a `World` with every obstacle as an oriented box or a vertical
cylinder (walls are boxes), named markers, named courses (polylines) and start poses. A malformed file
raises `WorldError` naming the file, the line and the field.
"""
import math
import os
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import numpy as np
import yaml

WORLDS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'worlds')

# default heights (m) and sizes per obstacle type
TYPE_DEFAULTS = {
    'desk': {'height': 0.75, 'shape': 'box'},
    'table': {'height': 0.75, 'shape': 'box'},
    'chair': {'height': 0.90, 'shape': 'box'},
    'cabinet': {'height': 1.80, 'shape': 'box'},
    'shelf': {'height': 1.80, 'shape': 'box'},
    'box': {'height': 1.00, 'shape': 'box'},
    'pillar': {'height': None, 'shape': 'cylinder'},   # None: wall height
    'bin': {'height': 0.60, 'shape': 'cylinder'},
    'plant': {'height': 1.20, 'shape': 'cylinder'},
}
COLORS = {'wall': (0.85, 0.85, 0.80), 'desk': (0.55, 0.40, 0.25), 'table': (0.60, 0.45, 0.30),
          'chair': (0.15, 0.15, 0.20), 'cabinet': (0.50, 0.52, 0.55), 'shelf': (0.45, 0.35, 0.25),
          'box': (0.65, 0.55, 0.35), 'pillar': (0.80, 0.80, 0.80), 'bin': (0.3, 0.3, 0.3),
          'plant': (0.20, 0.50, 0.20)}


class WorldError(ValueError):
    """A world file is malformed; the message names the file, line and field."""


@dataclass
class Obstacle:
    name: str
    kind: str                 # desk, chair, cabinet, wall, pillar, ...
    shape: str                # 'box' or 'cylinder'
    center: Tuple[float, float]
    size: Tuple[float, float] = (0.0, 0.0)   # box: full length x width (before yaw)
    yaw: float = 0.0
    radius: float = 0.0       # cylinder
    height: float = 1.0
    color: Tuple[float, float, float] = (0.6, 0.6, 0.6)

    def polygon(self, n=16):
        """Outline in the floor plane (Nx2), counter-clockwise."""
        cx, cy = self.center
        if self.shape == 'cylinder':
            a = np.linspace(0, 2 * math.pi, n, endpoint=False)
            return np.c_[cx + self.radius * np.cos(a), cy + self.radius * np.sin(a)]
        hx, hy = self.size[0] / 2, self.size[1] / 2
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        pts = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
        return np.c_[cx + c * pts[:, 0] - s * pts[:, 1], cy + s * pts[:, 0] + c * pts[:, 1]]


@dataclass
class World:
    name: str
    path: str
    bounds: Tuple[float, float, float, float]   # xmin, ymin, xmax, ymax
    wall_height: float
    obstacles: List[Obstacle]
    markers: Dict[str, Tuple[float, float]]
    courses: Dict[str, List[Tuple[float, float]]]
    robot_starts: List[Tuple[float, float, float]]
    interferer_starts: List[Tuple[float, float, float]]
    description: str = ''
    _arrays: Optional[dict] = field(default=None, repr=False)

    @property
    def boxes(self):
        return [o for o in self.obstacles if o.shape == 'box']

    @property
    def cylinders(self):
        return [o for o in self.obstacles if o.shape == 'cylinder']

    def arrays(self):
        """Vectorised obstacle description for the geometry routines (cached)."""
        if self._arrays is None:
            b = self.boxes
            c = self.cylinders
            self._arrays = {
                'box_c': np.array([o.center for o in b], float).reshape(-1, 2),
                'box_h': np.array([(o.size[0] / 2, o.size[1] / 2) for o in b], float).reshape(-1, 2),
                'box_yaw': np.array([o.yaw for o in b], float),
                'box_z': np.array([o.height for o in b], float),
                'cyl_c': np.array([o.center for o in c], float).reshape(-1, 2),
                'cyl_r': np.array([o.radius for o in c], float),
                'cyl_z': np.array([o.height for o in c], float),
                'box_names': [o.name for o in b], 'cyl_names': [o.name for o in c],
            }
            A = self._arrays
            A['box_cos'], A['box_sin'] = np.cos(A['box_yaw']), np.sin(A['box_yaw'])
            half = np.hypot(A['box_h'][:, 0], A['box_h'][:, 1])[:, None]
            A['box_aabb'] = (A['box_c'] - half, A['box_c'] + half)
            A['cyl_aabb'] = (A['cyl_c'] - A['cyl_r'][:, None], A['cyl_c'] + A['cyl_r'][:, None])
        return self._arrays


# ----------------------------------------------------------------------------------- YAML parsing
class _Loader(yaml.SafeLoader):
    """SafeLoader that remembers the line of every mapping key and sequence item."""


def _construct_mapping(loader, node):
    loader.flatten_mapping(node)
    out = _LDict()
    out.line = node.start_mark.line + 1
    for knode, vnode in node.value:
        key = loader.construct_object(knode, deep=True)
        if key in out:
            raise WorldError('line %d: duplicate key %r' % (knode.start_mark.line + 1, key))
        out[key] = loader.construct_object(vnode, deep=True)
        out.lines[key] = vnode.start_mark.line + 1
    return out


def _construct_sequence(loader, node):
    out = _LList(loader.construct_object(v, deep=True) for v in node.value)
    out.line = node.start_mark.line + 1
    out.lines = [v.start_mark.line + 1 for v in node.value]
    return out


class _LDict(dict):
    def __init__(self, *a):
        super().__init__(*a)
        self.lines = {}
        self.line = 0


class _LList(list):
    line = 0
    lines = ()


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)


class _Ctx:
    def __init__(self, path):
        self.path = path

    def fail(self, line, fieldname, msg):
        raise WorldError('%s:%s: field %r: %s' % (self.path, line, fieldname, msg))

    def get(self, d, key, fieldname, required=True, default=None):
        if not isinstance(d, dict):
            self.fail(getattr(d, 'line', '?'), fieldname, 'expected a mapping')
        if key not in d:
            if required:
                self.fail(d.line, key if fieldname in ('', key) else fieldname + '.' + key, 'missing (required)')
            return default, d.line
        return d[key], d.lines.get(key, d.line)

    def number(self, v, line, fieldname, positive=False):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            self.fail(line, fieldname, 'expected a finite number, got %r' % (v,))
        if positive and v <= 0:
            self.fail(line, fieldname, 'must be > 0, got %r' % (v,))
        return float(v)

    def vec(self, v, line, fieldname, n):
        if not isinstance(v, list) or len(v) != n:
            self.fail(line, fieldname, 'expected a list of %d numbers, got %r' % (n, v))
        return tuple(self.number(x, line, fieldname) for x in v)

    def check_keys(self, d, allowed, fieldname):
        import difflib
        for k in d:
            if k not in allowed:
                close = difflib.get_close_matches(str(k), allowed, n=1)
                self.fail(d.lines.get(k, d.line), (fieldname + '.' if fieldname else '') + str(k),
                          'unknown key' + (" (did you mean '%s'?)" % close[0] if close else '')
                          + '; allowed: ' + ', '.join(allowed))


def resolve_world_path(path_or_name):
    if os.path.isfile(path_or_name):
        return path_or_name
    cand = os.path.join(WORLDS_DIR, path_or_name if path_or_name.endswith('.yaml') else path_or_name + '.yaml')
    if os.path.isfile(cand):
        return cand
    raise WorldError('world %r not found (neither a file nor one of: %s)' % (path_or_name, ', '.join(list_worlds())))


def list_worlds():
    return sorted(f[:-5] for f in os.listdir(WORLDS_DIR) if f.endswith('.yaml'))


def load_world(path_or_name) -> World:
    path = resolve_world_path(path_or_name)
    with open(path) as fh:
        text = fh.read()
    return parse_world(text, path)


def parse_world(text, path='<string>') -> World:
    """A World from the YAML text of a world file; WorldError naming the file, line and field otherwise."""
    ctx = _Ctx(path)
    doc = _load_doc(text, path)
    ctx.check_keys(doc, ['name', 'description', 'bounds', 'wall_height', 'wall_thickness', 'walls', 'obstacles',
                         'markers', 'courses', 'start'], '')
    name, line = ctx.get(doc, 'name', 'name')
    if not isinstance(name, str) or not name:
        ctx.fail(line, 'name', 'expected a non-empty string')
    desc = doc.get('description', '') or ''
    b, line = ctx.get(doc, 'bounds', 'bounds')
    bounds = ctx.vec(b, line, 'bounds', 4)
    if not (bounds[2] > bounds[0] and bounds[3] > bounds[1]):
        ctx.fail(line, 'bounds', 'expected [xmin, ymin, xmax, ymax] with xmax > xmin and ymax > ymin')
    wh, line = ctx.get(doc, 'wall_height', 'wall_height', False, 2.5)
    wall_height = ctx.number(wh, line, 'wall_height', positive=True)
    wt, line = ctx.get(doc, 'wall_thickness', 'wall_thickness', False, 0.15)
    wall_t = ctx.number(wt, line, 'wall_thickness', positive=True)
    obstacles = _parse_obstacles(ctx, doc, wall_height, _parse_walls(ctx, doc, wall_t, wall_height))

    def inside(p):
        return bounds[0] <= p[0] <= bounds[2] and bounds[1] <= p[1] <= bounds[3]

    markers, mk = _parse_markers(ctx, doc, inside)
    courses = _parse_courses(ctx, doc, markers, inside)
    starts, st = _parse_starts(ctx, doc, inside)
    world = World(name=name, path=path, bounds=bounds, wall_height=wall_height, obstacles=obstacles,
                  markers=markers, courses=courses, robot_starts=starts['robot'],
                  interferer_starts=starts['interferers'], description=str(desc))
    # semantic checks: markers and starts must be free space
    from hf_sim import geometry
    for k, p in markers.items():
        if geometry.clearance(world, np.array([p]))[0] < 0.35:
            ctx.fail(mk.lines[k], 'markers.%s' % k, 'marker %r at %r is inside or within 0.35 m of an obstacle' % (k, p))
    for j, p in enumerate(starts['robot']):
        if geometry.clearance(world, np.array([p[:2]]))[0] < 0.40:
            ctx.fail(st.lines['robot'], 'start.robot[%d]' % j, 'robot start %r is within 0.40 m of an obstacle' % (p,))
    return world


def _load_doc(text, path):
    try:
        doc = yaml.load(text, Loader=_Loader)
    except WorldError as err:
        raise WorldError('%s:%s' % (path, str(err)[5:]))
    except yaml.YAMLError as err:
        mark = getattr(err, 'problem_mark', None)
        line = mark.line + 1 if mark is not None else '?'
        raise WorldError('%s:%s: field %r: YAML syntax error: %s' % (path, line, '-', getattr(err, 'problem', err)))
    if not isinstance(doc, dict):
        raise WorldError('%s:1: field %r: the file must be a YAML mapping' % (path, '-'))
    return doc


def _solid_spans(gaps, length):
    """(start, end) spans along a wall of `length` between its door gaps [(offset, width), ...]."""
    segs, s = [], 0.0
    for off, width in sorted(gaps):
        if off > s:
            segs.append((s, off))
        s = max(s, off + width)
    if s < length:
        segs.append((s, length))
    return segs


def _parse_walls(ctx, doc, wall_t, wall_height):
    """The walls as box obstacles, one per solid span between doors."""
    obstacles = []
    walls, line = ctx.get(doc, 'walls', 'walls', False, [])
    if not isinstance(walls, list):
        ctx.fail(line, 'walls', 'expected a list')
    for i, w in enumerate(walls):
        fname = 'walls[%d]' % i
        wline = walls.lines[i] if walls.lines else line
        if not isinstance(w, dict):
            ctx.fail(wline, fname, 'expected a mapping with from/to')
        ctx.check_keys(w, ['from', 'to', 'thickness', 'height', 'doors', 'name'], fname)
        p0, l0 = ctx.get(w, 'from', fname)
        p1, l1 = ctx.get(w, 'to', fname)
        a = np.array(ctx.vec(p0, l0, fname + '.from', 2))
        bb = np.array(ctx.vec(p1, l1, fname + '.to', 2))
        length = float(np.linalg.norm(bb - a))
        if length < 1e-3:
            ctx.fail(l1, fname + '.to', 'wall has zero length')
        th, lt = ctx.get(w, 'thickness', fname, False, wall_t)
        th = ctx.number(th, lt, fname + '.thickness', positive=True)
        hh, lh = ctx.get(w, 'height', fname, False, wall_height)
        hh = ctx.number(hh, lh, fname + '.height', positive=True)
        doors, ld = ctx.get(w, 'doors', fname, False, [])
        if not isinstance(doors, list):
            ctx.fail(ld, fname + '.doors', 'expected a list of [offset, width] pairs')
        gaps = []
        for j, d in enumerate(doors):
            dd = ctx.vec(d, ld, '%s.doors[%d]' % (fname, j), 2)
            if dd[0] < 0 or dd[1] <= 0 or dd[0] + dd[1] > length + 1e-6:
                ctx.fail(ld, '%s.doors[%d]' % (fname, j), 'door [offset, width] %r must lie within the wall (length %.2f)'
                         % (list(dd), length))
            gaps.append(dd)
        u = (bb - a) / length
        yaw = math.atan2(u[1], u[0])
        wname = w.get('name', 'wall%d' % i)
        for k, (s0, s1) in enumerate(_solid_spans(gaps, length)):
            if s1 - s0 < 0.02:
                continue
            c = a + u * (s0 + s1) / 2
            obstacles.append(Obstacle(name='%s_%d' % (wname, k), kind='wall', shape='box', center=(c[0], c[1]),
                                      size=(s1 - s0 + th, th), yaw=yaw, height=hh,
                                      color=COLORS['wall']))
    return obstacles


def _parse_obstacles(ctx, doc, wall_height, walls):
    """The walls and the furniture (obstacles:, typed by TYPE_DEFAULTS); names must be unique."""
    obstacles = list(walls)
    obs, line = ctx.get(doc, 'obstacles', 'obstacles', False, [])
    if not isinstance(obs, list):
        ctx.fail(line, 'obstacles', 'expected a list')
    counts = {}
    for i, o in enumerate(obs):
        fname = 'obstacles[%d]' % i
        oline = obs.lines[i] if obs.lines else line
        if not isinstance(o, dict):
            ctx.fail(oline, fname, 'expected a mapping')
        ctx.check_keys(o, ['type', 'name', 'center', 'size', 'yaw', 'radius', 'height', 'color'], fname)
        kind, lk = ctx.get(o, 'type', fname)
        if kind not in TYPE_DEFAULTS:
            import difflib
            close = difflib.get_close_matches(str(kind), TYPE_DEFAULTS, n=1)
            ctx.fail(lk, fname + '.type', 'unknown type %r%s; known: %s' % (
                kind, " (did you mean '%s'?)" % close[0] if close else '', ', '.join(TYPE_DEFAULTS)))
        counts[kind] = counts.get(kind, 0) + 1
        obstacles.append(_parse_obstacle(ctx, o, fname, kind, o.get('name', '%s%d' % (kind, counts[kind])),
                                         wall_height))
    names = [o.name for o in obstacles]
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        ctx.fail(line, 'obstacles', 'duplicate obstacle names %s' % dup)
    return obstacles


def _parse_obstacle(ctx, o, fname, kind, nm, wall_height):
    spec = TYPE_DEFAULTS[kind]
    c, lc = ctx.get(o, 'center', fname)
    center = ctx.vec(c, lc, fname + '.center', 2)
    hh, lh = ctx.get(o, 'height', fname, False, spec['height'] or wall_height)
    height = ctx.number(hh, lh, fname + '.height', positive=True)
    col, lcol = ctx.get(o, 'color', fname, False, COLORS.get(kind, (0.6, 0.6, 0.6)))
    color = ctx.vec(list(col), lcol, fname + '.color', 3)
    if spec['shape'] == 'cylinder':
        if 'size' in o:
            ctx.fail(o.lines['size'], fname + '.size', '%s is a cylinder: give radius, not size' % kind)
        r, lr = ctx.get(o, 'radius', fname)
        return Obstacle(nm, kind, 'cylinder', center, radius=ctx.number(r, lr, fname + '.radius', True),
                        height=height, color=color)
    if 'radius' in o:
        ctx.fail(o.lines['radius'], fname + '.radius', '%s is a box: give size, not radius' % kind)
    sz, ls = ctx.get(o, 'size', fname)
    size = ctx.vec(sz, ls, fname + '.size', 2)
    if min(size) <= 0:
        ctx.fail(ls, fname + '.size', 'sizes must be > 0')
    yw, ly = ctx.get(o, 'yaw', fname, False, 0.0)
    yaw = math.radians(ctx.number(yw, ly, fname + '.yaw'))
    return Obstacle(nm, kind, 'box', center, size=size, yaw=yaw, height=height, color=color)


def _parse_markers(ctx, doc, inside):
    mk, line = ctx.get(doc, 'markers', 'markers')
    if not isinstance(mk, dict) or len(mk) < 2:
        ctx.fail(line, 'markers', 'expected a mapping of at least 2 named markers: {A: [x, y], ...}')
    markers = {}
    for k, v in mk.items():
        p = ctx.vec(v, mk.lines[k], 'markers.%s' % k, 2)
        if not inside(p):
            ctx.fail(mk.lines[k], 'markers.%s' % k, 'outside the bounds')
        markers[str(k)] = p
    return markers, mk


def _parse_courses(ctx, doc, markers, inside):
    cs, line = ctx.get(doc, 'courses', 'courses', False, {})
    if not isinstance(cs, dict):
        ctx.fail(line, 'courses', 'expected a mapping name -> list of [x, y]')
    courses = {}
    for k, v in cs.items():
        cl = cs.lines[k]
        if not isinstance(v, list) or len(v) < 2:
            ctx.fail(cl, 'courses.%s' % k, 'expected a list of at least 2 points [x, y] (or marker names)')
        pts = []
        for j, p in enumerate(v):
            pl = v.lines[j] if v.lines else cl
            if isinstance(p, str):
                if p not in markers:
                    ctx.fail(pl, 'courses.%s[%d]' % (k, j), 'unknown marker %r' % p)
                pts.append(markers[p])
            else:
                q = ctx.vec(p, pl, 'courses.%s[%d]' % (k, j), 2)
                if not inside(q):
                    ctx.fail(pl, 'courses.%s[%d]' % (k, j), 'outside the bounds')
                pts.append(q)
        courses[str(k)] = pts
    return courses


def _parse_starts(ctx, doc, inside):
    st, line = ctx.get(doc, 'start', 'start')
    ctx.check_keys(st, ['robot', 'interferers'], 'start')
    starts = {}
    for key in ('robot', 'interferers'):
        v, lv = ctx.get(st, key, 'start')
        if not isinstance(v, list) or not v or not isinstance(v[0], list):
            ctx.fail(lv, 'start.' + key, 'expected a list of poses [x, y, yaw_deg]')
        poses = []
        for j, p in enumerate(v):
            pl = v.lines[j] if v.lines else lv
            q = ctx.vec(p, pl, 'start.%s[%d]' % (key, j), 3)
            if not inside(q):
                ctx.fail(pl, 'start.%s[%d]' % (key, j), 'outside the bounds')
            poses.append((q[0], q[1], math.radians(q[2])))
        starts[key] = poses
    return starts, st
