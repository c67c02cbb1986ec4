"""The keys the iCub scenarios had before they followed the sections of DESIGN.md.

``servo`` became ``controller``, ``scene`` became ``plant``, ``perception`` became
``task_space``, and three keys changed their names too (:data:`RENAMED`). A scenario file or a
``--set`` that still uses an old key is refused with the new key to use (:func:`check`,
:func:`check_overrides`); a results folder's ``scenario.yaml`` written before the change is read
as the same scenario (:func:`upgrade`).
"""

from __future__ import annotations

from typing import Any

from kinlearn.errors import ConfigError

SECTIONS = {"servo": "controller", "scene": "plant", "perception": "task_space"}
"""Old section -> new section."""

RENAMED = {"servo.arm_center_gain": "controller.secondary_gain", "scene.control_dt": "plant.dt",
           "perception.mode": "task_space.perception"}
"""Old dotted key -> new dotted key, for the keys whose own name changed."""

_OLD_NAME_IN_NEW_SECTION = {f"{SECTIONS[o.partition('.')[0]]}.{o.partition('.')[2]}": n
                            for o, n in RENAMED.items()}
"""``plant.control_dt`` -> ``plant.dt`` and the like: a key's old name under its new section."""


def new_key(old: str) -> str | None:
    """The new name of an old dotted key (a section or a key in one), else None.

    ``servo`` -> ``controller``, ``servo.v_max`` -> ``controller.v_max``,
    ``scene.control_dt`` and ``plant.control_dt`` -> ``plant.dt``.
    """
    section, _, rest = old.partition(".")
    key, _, tail = rest.partition(".")
    if section in SECTIONS:
        renamed = RENAMED.get(f"{section}.{key}", f"{SECTIONS[section]}.{key}")
        return ".".join(p for p in (renamed if key else SECTIONS[section], tail) if p)
    now = _OLD_NAME_IN_NEW_SECTION.get(f"{section}.{key}")
    return None if now is None else ".".join(p for p in (now, tail) if p)


def _why(old: str) -> str:
    section = old.partition(".")[0]
    if section not in SECTIONS:
        return f"`{old}` is now `{new_key(old)}`"
    pairs = [f"{old} -> {new_key(old)}"] if "." in old else []
    pairs += [f"{o} -> {n}" for o, n in RENAMED.items()
              if o.partition(".")[0] == section and o != ".".join(old.split(".")[:2])]
    return (f"`{section}` is now `{SECTIONS[section]}` ({'; '.join(pairs)}; the other keys keep "
            "their names)")


def renamed_key_error(old: str, where: str, source: str, value: Any) -> ConfigError:
    """The error for old key ``old`` found at ``where`` (a file, or ``--set KEY``)."""
    return ConfigError(f"{where}: {_why(old)}; the iCub scenarios follow the sections of "
                       "DESIGN.md (docs/icub.md, Scenario keys)", source=source, field=old,
                       value=value, expected=new_key(old))


def check(data: dict[str, Any], source: str) -> None:
    """Refuse the old keys of a scenario mapping (top-level sections and renamed keys).

    Raises:
        ConfigError: naming the old key and the new one.
    """
    for section, value in data.items():
        if section in SECTIONS:
            if isinstance(value, dict):
                inner = [k for k in value if f"{section}.{k}" in RENAMED]
                if inner:   # name the renamed key the section holds
                    raise renamed_key_error(f"{section}.{inner[0]}", source, source,
                                            value[inner[0]])
            raise renamed_key_error(section, source, source, value)
        if isinstance(value, dict):
            for key in value:
                if new_key(f"{section}.{key}") is not None:
                    raise renamed_key_error(f"{section}.{key}", source, source, value[key])


def check_overrides(overrides: dict[str, Any]) -> None:
    """Refuse a ``--set`` of an old key, naming the new one."""
    for key, value in overrides.items():
        if new_key(key) is not None:
            raise renamed_key_error(key, f"--set {key}", "<command line>", value)
        if isinstance(value, dict):   # a whole section: --set 'plant={control_dt: 0.04}'
            for inner, v in value.items():
                dotted = f"{key}.{inner}"
                if new_key(dotted) is not None:
                    raise renamed_key_error(dotted, f"--set {key}", "<command line>", v)


def upgrade(data: dict[str, Any]) -> dict[str, Any]:
    """A scenario mapping with the old keys renamed (a results folder's older record)."""
    out = dict(data)
    for old, new in SECTIONS.items():
        if old in out and new not in out:
            value = out.pop(old)
            if isinstance(value, dict):
                value = {new_key(f"{old}.{k}").rpartition(".")[2]: v for k, v in value.items()}
            out[new] = value
    return out
