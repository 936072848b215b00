"""The units of the output columns (README "Case files", host/src/run.rs and run/turbine.rs)."""

from __future__ import annotations

import re
from typing import Any

_BODY = {
    "x": "m", "y": "m", "z": "m", "rx": "rad", "ry": "rad", "rz": "rad",
    "vx": "m/s", "vy": "m/s", "vz": "m/s", "wx": "rad/s", "wy": "rad/s", "wz": "rad/s",
}
_REACTION = {"Fx": "N", "Fy": "N", "Fz": "N", "Mx": "N·m", "My": "N·m", "Mz": "N·m"}
_NAMED = {
    "time": "s",
    "eta": "m",
    "rotor.speed": "rad/s",
    "rotor.rpm": "rpm",
    "rotor.azimuth": "deg",
    "rotor.thrust": "N",
    "rotor.torque": "N·m",
    "rotor.power": "W",
    "generator.speed": "rad/s",
    "generator.torque": "N·m",
    "generator.power": "W",
    "blade.pitch": "rad",
    "wind.speed": "m/s",
}
_FORCE = re.compile(r"\.F_(hs|rad|exc|visc)\[([1-6])\]$")
_BLADE = {"root_Moop": "N·m", "root_Mip": "N·m", "tip_oop": "m", "tip_ip": "m"}


def column_units(columns: list[str], case: dict[str, Any]) -> dict[str, str]:
    """The unit of each output column ("" when the name is not one documented)."""
    rotational = {
        p.get("name", f"pto{k + 1}")
        for k, p in enumerate(case.get("ptos", []))
        if p.get("type") == "rotational"
    }
    return {c: unit(c, rotational) for c in columns}


def unit(column: str, rotational_ptos: set[str] = frozenset()) -> str:
    """The unit of one column; ``rotational_ptos`` names the PTOs of type "rotational"."""
    if column in _NAMED:
        return _NAMED[column]
    m = _FORCE.search(column)
    if m:
        return "N" if int(m.group(2)) <= 3 else "N·m"
    owner, _, key = column.rpartition(".")
    if key in _BODY:
        return _BODY[key]
    if key in _REACTION:
        return _REACTION[key]
    if key in ("tension_a", "tension_b"):
        return "N"
    end = re.fullmatch(r"(base|top)_(Fx|Fy|Fz|Mx|My|Mz)", key)
    if end:
        return _REACTION[end.group(2)]
    if re.fullmatch(r"blade\d+", owner) and key in _BLADE:
        return _BLADE[key]
    rot = owner in rotational_ptos
    pto = {
        "power": "W",
        "force": "N·m" if rot else "N",
        "stroke": "rad" if rot else "m",
        "rate": "rad/s" if rot else "m/s",
    }
    return pto.get(key, "")
