"""dynamic_reconfigure for the live subset of a `hf_common.params` schema (the Python counterpart of
hf_param_check/dynamic_params.h).

The package's cfg/<Name>.cfg offers some keys of the node's schema under the same names; a change is validated
by the same schema (`validate`) and applied as a whole or rejected (the server then shows the values in
effect). `cfg_drift` is what the packages' tests use so that a .cfg cannot drift from the schema.

    DynamicParams(CameraSwitchConfig, SCHEMA, controller.cfg, on_change, where=rospy.get_name())
"""
from hf_common.params import ParamError, validate

_CFG_TYPES = {'double': float, 'int': int, 'bool': bool, 'str': str}


def cfg_parameters(config_type):
    """[(name, python type, default, min, max)] of a generated <Name>Config module."""
    out = []
    for p in config_type.config_description['parameters']:
        out.append((p['name'], _CFG_TYPES[p['type']], config_type.defaults[p['name']], config_type.min[p['name']],
                    config_type.max[p['name']]))
    return out


def cfg_drift(config_type, schema):
    """Where the generated Config disagrees with the schema ([] when it agrees): every name must be in the
    schema with the same type and default; the schema's check must accept the default and the slider's max
    (the min may be an open bound, such as 0 for a positive value)."""
    out = []
    for name, typ, default, lo, hi in cfg_parameters(config_type):
        spec = schema.get(name)
        if spec is None:
            out.append('%s: in the .cfg but not in the schema' % name)
            continue
        if spec.type is not typ:
            out.append('%s: .cfg type %s, schema %s' % (name, typ.__name__, spec.type.__name__))
        if default != spec.default:
            out.append('%s: .cfg default %r, schema %r' % (name, default, spec.default))
        for what, value in (('default', default), ('max', hi)):
            if spec.check is not None and not spec.check(value):
                out.append('%s: the schema rejects the .cfg %s %r' % (name, what, value))
        if not lo <= default <= hi:
            out.append('%s: .cfg default %r outside [%r, %r]' % (name, default, lo, hi))
    return out


def apply_change(schema, current, changes, where=''):
    """(validated new values, {name: value} that differ from current) for `changes` over `current`; raises
    ParamError (nothing applied) when the schema rejects the result."""
    merged = dict(current)
    merged.update(changes)
    new = validate(schema, merged, where=where)
    return new, {k: new[k] for k in changes if new[k] != current.get(k)}


class DynamicParams:
    """A dynamic_reconfigure server (in `namespace`: "" = the private one, "~core" ...) for the keys of `config_type`; `on_change(changed)` gets
    each accepted change ({name: value})."""

    def __init__(self, config_type, schema, current, on_change, namespace='', where=''):
        import rospy  # ROS only here: apply_change and cfg_drift are tested without a master
        from dynamic_reconfigure.server import Server
        self._log = rospy
        self.schema, self.current, self.on_change, self.where = schema, dict(current), on_change, where
        self.names = [p[0] for p in cfg_parameters(config_type)]
        self.server = Server(config_type, self._callback, namespace=namespace)

    def _callback(self, config, level):
        try:
            new, changed = apply_change(self.schema, self.current, {k: config[k] for k in self.names}, self.where)
        except ParamError as err:
            self._log.logerr('dynamic_reconfigure change rejected: %s', err)
            for k in self.names:
                config[k] = self.current[k]
            return config
        if changed:
            self.current = new
            self.on_change(changed)
            self._log.loginfo('%s: dynamic_reconfigure: %s', self.where,
                              ' '.join('%s=%r' % kv for kv in sorted(changed.items())))
        return config
