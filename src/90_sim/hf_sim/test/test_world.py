"""World loading and the error messages of malformed files (no ROS)."""
import numpy as np
import pytest

from hf_sim import geometry
from hf_sim.world import WorldError, list_worlds, load_world, parse_world

GOOD = """name: t
bounds: [0, 0, 10, 8]
walls:
  - {from: [0, 0], to: [10, 0]}
  - {from: [5, 0], to: [5, 8], doors: [[2, 1.2]]}
obstacles:
  - {type: desk, center: [2, 5], size: [1.6, 0.8], yaw: 30}
  - {type: pillar, center: [8, 4], radius: 0.3}
markers: {A: [1, 1], B: [8, 7]}
courses: {c1: [A, [3, 3], B]}
start:
  robot: [[1.5, 3, 0]]
  interferers: [[9, 1, 90]]
"""


def test_shipped_worlds_load_and_are_consistent():
    names = list_worlds()
    assert len(names) >= 3
    for n in names:
        w = load_world(n)
        kinds = {o.kind for o in w.obstacles}
        assert {'wall', 'desk', 'chair', 'cabinet', 'pillar'} <= kinds, (n, kinds)
        assert len(w.markers) >= 6 and len(w.courses) >= 3
        # every course vertex and marker lies in free space with room for a person
        for c, pts in w.courses.items():
            assert (geometry.clearance(w, np.array(pts)) > 0.35).all(), (n, c)
        # doorways exist: some wall is split into several segments
        assert any(o.name.endswith('_1') for o in w.obstacles if o.kind == 'wall'), n


def test_parse_good_world():
    w = parse_world(GOOD, 'good.yaml')
    assert w.name == 't'
    walls = [o for o in w.obstacles if o.kind == 'wall']
    assert len(walls) == 3          # one plain wall + a wall split by a door
    # the doorway is free: points in the gap have clearance
    assert geometry.clearance(w, np.array([[5.0, 2.6]]))[0] > 0.4
    assert geometry.clearance(w, np.array([[5.0, 1.0]]))[0] < 0
    assert w.courses['c1'][0] == (1.0, 1.0)
    assert abs(w.robot_starts[0][2]) < 1e-9 and abs(w.interferer_starts[0][2] - np.pi / 2) < 1e-9


@pytest.mark.parametrize('old,new,line,field', [
    ('size: [1.6, 0.8], yaw: 30', 'size: [1.6], yaw: 30', 7, 'obstacles[0].size'),
    ('type: pillar', 'type: piller', 8, 'obstacles[1].type'),
    ('radius: 0.3', 'radius: -1', 8, 'obstacles[1].radius'),
    ('B: [8, 7]', 'B: [80, 7]', 9, 'markers.B'),
    ('c1: [A, [3, 3], B]', 'c1: [A, [3, 3], Q]', 10, 'courses.c1[2]'),
    ('  robot: [[1.5, 3, 0]]', '  robot: [[1.5, 3]]', 12, 'start.robot[0]'),
    ('bounds: [0, 0, 10, 8]', 'bounds: [0, 0, 10, nan]', 2, 'bounds'),
    ("doors: [[2, 1.2]]", "doors: [[7.5, 1.2]]", 5, 'walls[1].doors[0]'),
    ('{type: desk,', '{type: desk, colour: [1, 0, 0],', 7, 'obstacles[0].colour'),
    ('  robot: [[1.5, 3, 0]]', '  robot: [[2, 5, 0]]', 12, 'start.robot[0]'),   # inside the desk
])
def test_malformed_world_names_line_and_field(old, new, line, field):
    text = GOOD.replace(old, new)
    assert text != GOOD
    with pytest.raises(WorldError) as err:
        parse_world(text, 'bad.yaml')
    msg = str(err.value)
    assert msg.startswith('bad.yaml:%d:' % line), msg
    assert repr(field) in msg, msg


def test_yaml_syntax_error_has_line():
    with pytest.raises(WorldError) as err:
        parse_world(GOOD.replace('markers: {A: [1, 1]', 'markers: {A: [1, 1'), 'x.yaml')
    assert 'x.yaml:' in str(err.value) and 'syntax' in str(err.value)


def test_missing_field_and_unknown_world():
    with pytest.raises(WorldError, match="'markers'"):
        parse_world(GOOD.replace('markers: {A: [1, 1], B: [8, 7]}\n', '').replace('[A, [3, 3], B]', '[[1, 1], [3, 3]]'))
    with pytest.raises(WorldError, match='not found'):
        load_world('no_such_world')


def test_raycast_and_clearance():
    w = parse_world(GOOD)
    # from (2, 2) looking -y, the wall at y=0 (thickness 0.15) is hit at ~1.925 m
    r = geometry.raycast(w, (2.0, 2.0), np.array([[0.0, -1.0]]), 10.0)
    assert abs(r[0] - 1.925) < 1e-6
    r = geometry.raycast(w, (7.0, 4.0), np.array([[1.0, 0.0]]), 10.0)
    assert abs(r[0] - 0.7) < 1e-6          # pillar at x=8 r=0.3
    r = geometry.raycast(w, (7.0, 4.0), np.array([[0.0, 1.0]]), 3.0)
    assert np.isinf(r[0])                  # nothing within 3 m
    # 3D occlusion: the desk (0.75 m) hides the floor behind it but not a head
    blocked = geometry.segments_blocked(w, (2.0, 3.0, 1.0), np.array([[2.0, 7.0, 0.2], [2.0, 7.0, 1.6]]))
    assert blocked.tolist() == [True, False]
