import pytest

from hf_common.params import Param, ParamError, positive, one_of, validate

SCHEMA = {
    'rate': Param(10.0, float, 'Hz', positive),
    'camera': Param('fisheye', str, '', one_of('fisheye', 'rgbd')),
    'enabled': Param(True, bool),
}


def test_defaults_and_int_to_float():
    out = validate(SCHEMA, {'rate': 5})
    assert out == {'rate': 5.0, 'camera': 'fisheye', 'enabled': True}
    assert isinstance(out['rate'], float)


def test_unknown_key_suggests_closest():
    with pytest.raises(ParamError, match="did you mean 'rate'"):
        validate(SCHEMA, {'rtae': 3.0})


@pytest.mark.parametrize('values', [{'rate': -1.0}, {'rate': float('nan')}, {'camera': 'kinect'},
                                    {'enabled': 1}, {'rate': 'fast'}, {'rate': True}])
def test_rejects_bad_values(values):
    with pytest.raises(ParamError):
        validate(SCHEMA, values)
