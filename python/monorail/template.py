"""A commented TOML scenario, for ``monorail init``: every field with its unit and range.

The values come from the scenario given (the default one for ``monorail init``); the comments
come from :data:`FIELD_DOCS`, the core's table of fields (the one docs/scenario.md shows), which
a test keeps complete.
"""

from __future__ import annotations

import json
from typing import Any

from monorail import _native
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


def _field_docs() -> dict[str, dict[str, str]]:
    """Return each section's field comments, from the core's table of fields.

    A comment is the field's meaning, its unit, the values it allows and, when the default
    scenario's value does not show it, what its default is; the rows of list items
    (``elements[].radius``) are left to the reference.
    """
    docs: dict[str, dict[str, str]] = {}
    for row in _native.field_docs():
        if "[" in row["name"]:
            continue
        text = ", ".join(part for part in (row["doc"], row["unit"], row["allowed"]) if part)
        default = row["default"].replace("`", "")
        try:
            json.loads(default)  # a value, which the field's line shows
        except ValueError:
            text += f"; default: {default}"
        section = row["section"].replace("<surface>", "surface")
        docs.setdefault(section, {})[row["name"]] = text
    return docs


#: Each section's field comments (``"irregularity.surface"``: every surface's fields).
FIELD_DOCS: dict[str, dict[str, str]] = _field_docs()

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
