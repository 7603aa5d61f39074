"""A commented TOML scenario, for ``monorail init``: every field with its unit and range.

The values come from the scenario given (the default one for ``monorail init``); the comments
come from :data:`FIELD_DOCS`, which a test keeps complete.
"""

from __future__ import annotations

from typing import Any

from monorail.scenario import Scenario

__all__ = ["FIELD_DOCS", "commented_toml"]

SECTION_DOCS = {
    "train": "Which train, how loaded, how fast.",
    "route": "The flexible spans and the rigid ground around them.",
    "alignment": (
        'The line from station 0 (the train\'s front at t = 0). kind = "compound" is the\n'
        '# paper\'s curve with a slope change at D from ZH; "straight"; or "custom" (elements).'
    ),
    "irregularity": "Beam-surface irregularities, seeded (the same seed gives the same run).",
    "solver": "Integrator, step and recording.",
    "output": "Optional channel groups, off by default (docs/scenario.md, [output]).",
}

FIELD_DOCS: dict[str, dict[str, str]] = {
    "train": {
        "preset": "train preset name (monorail presets)",
        "preset_file": "a train preset TOML file of your own; replaces preset",
        "load_case": '"AW0" (empty), "AW2" (rated) or "AW3" (crush)',
        "cars": "first N cars of the formation (default: all)",
        "speed_kmh": "constant speed, km/h, in (0, 200]",
    },
    "route": {
        "beam": "beam preset name (monorail presets)",
        "n_spans": "identical simply supported spans, in [1, 1000]",
        "span_length": "span length override, m, <= 100 (default: the preset's)",
        "theory": '"timoshenko" or "euler"',
        "n_modes": "modes per direction, in [1, 200]",
        "approach": "rigid ground before the first span, m, >= 0",
        "exit": "rigid ground the whole train reaches after the last span, m, >= 0",
    },
    "alignment": {
        "kind": '"compound", "straight" or "custom"',
        "radius": "compound: signed curve radius, m, |R| in [10, 1e5], > 0 left-hand",
        "transition_length": "compound: each clothoid, m, > 0",
        "arc_length": "compound: circular arc, m, > 0",
        "lead_tangent": "compound: tangent before ZH, m, > 0",
        "exit_tangent": "compound: tangent after HZ, m, > 0",
        "grade_before_percent": "compound: grade before the slope-changing point, %, [-10, 10]",
        "grade_after_percent": "compound: grade after it, %, [-10, 10]",
        "offset_d": "compound: D = station(ZH) - station(SCP), m (D < 0: SCP after ZH)",
        "cant_percent": "superelevation on the arc, %, [-20, 20] (default: balance, <= 12)",
        "design_speed_kmh": "speed the default superelevation balances (default: train speed)",
        "vertical_radius": "vertical-curve radius, m, [10, 1e6]",
        "allow_sharp_slope_change": "slope changes without a vertical curve",
        "cant_ramp": '"linear" or "smooth" along transitions',
        "elements": (
            'custom: [{type = "tangent", length = 50.0}, {type = "clothoid", length = 30.0}, '
            '{type = "arc", length = 60.0, radius = 100.0, cant_percent = 12.0}, ...]'
        ),
        "initial_grade_percent": "custom: grade at station 0, %",
        "slope_changes": "custom: [{station = 100.0, grade_percent = 3.0, radius = 1000.0}]",
        "allow_curvature_jumps": "custom: allow a tangent straight into an arc",
    },
    "irregularity": {
        "enabled": "all surfaces on or off",
        "seed": "seed of every profile, in [0, 2^63)",
        "dx": "profile grid, m, [1e-4, pi / Omega_max]",
        "harmonics": "harmonics per profile, in [1, 100000]",
        "taper_length": "profiles fade in over this length from station 0, m, > 0",
    },
    "irregularity.surface": {
        "enabled": "this surface on or off",
        "psd": '"running", "guide", "stabilizing", "fra6-vertical", "fra6-lateral" or "table"',
        "table": '[[Omega (rad/m), G (m^2/(rad/m))], ...] for psd = "table"',
        "scale": "multiplies the profile, in [0, 100]",
        "independent": "share of the variance independent per side, in [0, 1]",
        "wavelength_min": "band of a preset: shortest wavelength, m",
        "wavelength_max": "band of a preset: longest wavelength, m",
        "unit": '"cm2" (Table 1 read in cm^2/(rad/m)) or "m2"',
        "two_sided": "the preset's numbers are a two-sided PSD",
    },
    "solver": {
        "integrator": '"zhai" (explicit), "newmark" or "generalized_alpha" (implicit)',
        "dt": "fixed step, s, [1e-7, 0.01] (default: 1e-3 for every integrator)",
        "output_rate": "recorded samples per second, Hz, [80, 1/dt]",
        "gravity": "m/s^2, [1, 20]",
        "t_end": "end time, s, [0.1, 1e4] (default: when the train has left the route)",
    },
    "output": {
        "channels": (
            'extra channel groups: any of "displacement" (bodies from their rest pose), '
            '"roll" (bodies\' roll), "suspension_force"'
        ),
    },
}

_SURFACES = ("running", "guide", "stabilizing")


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_value(x)}" for k, x in v.items() if x is not None) + "}"
    raise TypeError(f"cannot write {v!r} as TOML")


def _fields(values: dict[str, Any], docs: dict[str, str]) -> list[str]:
    lines = []
    for key, doc in docs.items():
        v = values.get(key)
        lines.append(f"# {doc}")
        lines.append(f"# {key} = ..." if v is None else f"{key} = {_value(v)}")
    return lines


def commented_toml(scenario: Scenario | None = None) -> str:
    """Return ``scenario`` (default: the default scenario) as TOML, every field commented."""
    data = (scenario or Scenario.default()).to_dict()
    out = [
        "# A monorail scenario (monorail run FILE.toml). Every field is optional: a missing",
        "# field takes its default. Units are SI unless the name says _kmh or _percent.",
        "# Reference: docs/scenario.md.",
    ]
    for section in ("train", "route", "alignment", "irregularity", "solver", "output"):
        out += ["", f"# {SECTION_DOCS[section]}", f"[{section}]"]
        out += _fields(data[section], FIELD_DOCS[section])
        if section == "irregularity":
            for surface in _SURFACES:
                out += ["", f"[irregularity.{surface}]"]
                out += _fields(data[section][surface], FIELD_DOCS["irregularity.surface"])
    return "\n".join(out) + "\n"


def __dir__() -> list[str]:
    """Return the module's names for ``dir()``: the public API and underscored names only."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("_"))})
