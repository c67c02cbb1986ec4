"""Parsing of ``--set key=value`` overrides (values are YAML scalars or lists)."""

from __future__ import annotations

from typing import Any

import yaml

from kinlearn.errors import ConfigError


def parse_value(text: str, option: str = "--set") -> Any:
    """A YAML-typed value: ``3`` -> 3, ``0.5`` -> 0.5, ``[1, 2]`` -> [1, 2], ``true`` -> True."""
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"{option} value {text!r} is not valid YAML: {exc}",
                          source="<command line>", field=option, value=text) from exc


def parse_overrides(items: list[str], option: str = "--set") -> dict[str, Any]:
    """``["a.b=1", "c=x"]`` -> ``{"a.b": 1, "c": "x"}`` (dotted keys kept as given).

    ``option`` names the command-line option in the messages (``--set``, ``--learner-set``).
    """
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"{option} expects KEY=VALUE, got {item!r}",
                              source="<command line>", field=option, value=item,
                              expected="KEY=VALUE")
        out[key.strip()] = parse_value(value, option)
    return out
