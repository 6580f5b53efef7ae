"""The ROS-free half of hf_common.dynamic_params: live changes validated by the schema, .cfg drift found."""
import types

import pytest

from hf_common.dynamic_params import apply_change, cfg_drift
from hf_common.params import Param, ParamError, positive

SCHEMA = {'gain': Param(1.0, float, 'a gain', positive), 'n': Param(3, int, 'count', lambda x: x >= 1),
          'frame': Param('odom', str, 'not live')}


def fake_config(params, defaults, lo, hi):
    return types.SimpleNamespace(config_description={'parameters': params}, defaults=defaults, min=lo, max=hi)


def test_apply_change_all_or_nothing():
    current = {'gain': 1.0, 'n': 3, 'frame': 'odom'}
    new, changed = apply_change(SCHEMA, current, {'gain': 2.0, 'n': 3})
    assert new['gain'] == 2.0 and changed == {'gain': 2.0}
    with pytest.raises(ParamError, match='gain'):
        apply_change(SCHEMA, current, {'gain': 0.0, 'n': 5})
    assert current['n'] == 3


def test_cfg_drift():
    good = fake_config([{'name': 'gain', 'type': 'double'}, {'name': 'n', 'type': 'int'}],
                       {'gain': 1.0, 'n': 3}, {'gain': 0.0, 'n': 1}, {'gain': 10.0, 'n': 20})
    assert cfg_drift(good, SCHEMA) == []
    bad = fake_config([{'name': 'gain', 'type': 'double'}, {'name': 'gian', 'type': 'double'},
                       {'name': 'n', 'type': 'double'}],
                      {'gain': 1.5, 'gian': 1.0, 'n': 3.0}, {'gain': 0.0, 'gian': 0.0, 'n': 1.0},
                      {'gain': 10.0, 'gian': 1.0, 'n': 20.0})
    drift = cfg_drift(bad, SCHEMA)
    assert 'gain: .cfg default 1.5, schema 1.0' in drift
    assert 'gian: in the .cfg but not in the schema' in drift
    assert 'n: .cfg type float, schema int' in drift
