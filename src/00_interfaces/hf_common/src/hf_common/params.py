"""Strict parameter handling: a misspelled key is an error, not a silent default.

A schema maps each parameter name to a `Param(default, type, check, doc)`. `validate()` merges the
user's values over the defaults, rejects unknown keys (suggesting the closest known one), converts
ints to floats where a float is expected and runs each check.
"""
import difflib
import math
from dataclasses import dataclass
from typing import Any, Callable, Dict, Optional


class ParamError(ValueError):
    """Raised for an unknown, mistyped or out-of-range parameter."""


@dataclass(frozen=True)
class Param:
    default: Any
    type: type
    doc: str = ''
    check: Optional[Callable[[Any], bool]] = None
    check_doc: str = ''


def positive(x):
    return x > 0 and math.isfinite(x)


def non_negative(x):
    return x >= 0 and math.isfinite(x)


def unit_interval(x):
    return 0.0 <= x <= 1.0


def one_of(*choices):
    def check(x):
        return x in choices
    check.__doc__ = 'one of ' + ', '.join(map(repr, choices))
    return check


def validate(schema: Dict[str, Param], values: Dict[str, Any], where: str = '') -> Dict[str, Any]:
    prefix = (where + ': ') if where else ''
    unknown = sorted(set(values) - set(schema))
    if unknown:
        hints = []
        for key in unknown:
            close = difflib.get_close_matches(key, schema.keys(), n=1)
            hints.append(key + (" (did you mean '%s'?)" % close[0] if close else ''))
        raise ParamError(prefix + 'unknown parameter(s): ' + ', '.join(hints)
                         + '; known: ' + ', '.join(sorted(schema)))
    out = {}
    for key, spec in schema.items():
        value = values.get(key, spec.default)
        if spec.type is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if spec.type is list and isinstance(value, tuple):
            value = list(value)
        if not isinstance(value, spec.type) or (spec.type is not bool and isinstance(value, bool)):
            raise ParamError('%s%s must be %s, got %r' % (prefix, key, spec.type.__name__, value))
        if spec.check is not None and not spec.check(value):
            what = spec.check_doc or (spec.check.__doc__ or spec.check.__name__)
            raise ParamError('%s%s=%r is invalid (%s)' % (prefix, key, value, what))
        out[key] = value
    return out


def describe(schema: Dict[str, Param]):
    """Markdown rows `| name | type | default | doc |` for docs/interfaces.md."""
    return ['| `%s` | %s | `%r` | %s |' % (k, p.type.__name__, p.default, p.doc) for k, p in schema.items()]
