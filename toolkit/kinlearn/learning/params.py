"""Validation of keyword parameters against a plugin's params dataclass."""

from __future__ import annotations

import dataclasses
import difflib
import math
import types
import typing
from typing import Any

from kinlearn.errors import ConfigError


def _matches(value: Any, tp: Any) -> tuple[bool, Any]:
    """Return (ok, coerced value) for a value against a type annotation."""
    origin = typing.get_origin(tp)
    if tp is Any:
        return True, value
    if origin in (typing.Union, types.UnionType):
        for arg in typing.get_args(tp):
            ok, v = _matches(value, arg)
            if ok:
                return True, v
        return False, value
    if tp is type(None):
        return value is None, value
    if origin is typing.Literal:
        return value in typing.get_args(tp), value
    if tp is bool:
        return isinstance(value, bool), value
    if tp is int:
        return isinstance(value, int) and not isinstance(value, bool), value
    if tp is float:
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return True, float(value)
        return False, value
    if tp is str:
        return isinstance(value, str), value
    if origin in (tuple, list):
        if not isinstance(value, (tuple, list)):
            return False, value
        args = typing.get_args(tp)
        if origin is tuple and len(args) == 2 and args[1] is Ellipsis:
            args = (args[0],) * len(value)
        elif origin is list:
            args = (args[0] if args else Any,) * len(value)
        if len(args) != len(value):
            return False, value
        out = []
        for v, a in zip(value, args):
            ok, c = _matches(v, a)
            if not ok:
                return False, value
            out.append(c)
        return True, origin(out)
    if origin is dict:
        if not isinstance(value, dict):
            return False, value
        kt, vt = (typing.get_args(tp) + (Any, Any))[:2]
        out_d = {}
        for k, v in value.items():
            ok_k, ck = _matches(k, kt)
            ok_v, cv = _matches(v, vt)
            if not (ok_k and ok_v):
                return False, value
            out_d[ck] = cv
        return True, out_d
    if isinstance(tp, type):
        return isinstance(value, tp), value
    return True, value


def _finite(value: Any) -> bool:
    """False for a float (or one inside a tuple or list) that is inf or NaN."""
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, (tuple, list)):
        return all(_finite(v) for v in value)
    return True


def build_params(params_type: type, values: dict[str, Any], *, owner: str) -> Any:
    """Build ``params_type(**values)`` after checking names and types.

    Args:
        params_type: a dataclass type.
        values: keyword values; unknown names or ill-typed values raise.
        owner: who the params belong to, used in messages (e.g. ``"learner 'rbfn'"``).

    Raises:
        ConfigError: naming the key, the value, the expected type and the valid keys.
    """
    hints = typing.get_type_hints(params_type)
    fields = {f.name: f for f in dataclasses.fields(params_type)}
    clean: dict[str, Any] = {}
    for key, value in values.items():
        if key not in fields:
            close = difflib.get_close_matches(key, fields, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ConfigError(
                f"{owner}: unknown parameter {key!r}{hint}; valid parameters: "
                + ", ".join(sorted(fields)),
                field=key, value=value, expected="one of " + ", ".join(sorted(fields)),
            )
        tp = hints.get(key, Any)
        ok, coerced = _matches(value, tp)
        if not ok:
            if typing.get_origin(tp) is typing.Literal:
                tname = "one of " + ", ".join(repr(v) for v in typing.get_args(tp))
                what = f"is not {tname}"
            else:
                tname = getattr(tp, "__name__", None) or str(tp).replace("typing.", "")
                what = f"has the wrong type: expected {tname}"
            raise ConfigError(
                f"{owner}: parameter {key!r} = {value!r} {what}",
                field=key, value=value, expected=tname,
            )
        if not _finite(coerced):
            raise ConfigError(f"{owner}: parameter {key!r} = {value!r} is not finite",
                              field=key, value=value, expected="a finite number")
        clean[key] = coerced
    try:
        return params_type(**clean)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{owner}: invalid parameters {clean!r}: {exc}") from exc


def params_to_dict(params: Any) -> dict[str, Any]:
    """A JSON-friendly dict of a params dataclass instance."""
    out = dataclasses.asdict(params)
    return {k: list(v) if isinstance(v, tuple) else v for k, v in out.items()}
