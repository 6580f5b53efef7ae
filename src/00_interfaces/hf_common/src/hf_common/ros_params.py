"""Read a node's private parameters once, validate them against a schema, fail loudly."""
import rospy

from hf_common.params import ParamError, validate


def _flatten(d, prefix=''):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flatten(v, prefix + k + '/'))
        else:
            out[prefix + k] = v
    return out


def load_private_params(schema, ignore=()):
    """Return the validated private parameters of this node, or raise rospy.ROSInitException."""
    ns = rospy.get_name() + '/'
    raw = {}
    for name in rospy.get_param_names():
        if name.startswith(ns):
            key = name[len(ns):]
            if key in ignore:
                continue
            raw[key] = rospy.get_param(name)
    try:
        return validate(schema, raw, where=rospy.get_name())
    except ParamError as err:
        rospy.logfatal(str(err))
        raise rospy.ROSInitException(str(err))
