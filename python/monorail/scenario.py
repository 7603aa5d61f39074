"""Scenarios: everything a run needs, validated in the Rust core.

A :class:`Scenario` holds a plain nested dict with the sections ``train``, ``route``,
``alignment``, ``irregularity``, ``solver`` and ``output`` (every field, unit, default and
range is listed in ``docs/scenario.md``). It is immutable; :meth:`Scenario.replace` returns a
changed copy, validated again. km/h appears only in ``train.speed_kmh``; everything else is SI.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from monorail import _native

if TYPE_CHECKING:
    from monorail.track import Alignment

__all__ = ["Scenario"]


class Scenario:
    """A validated simulation scenario.

    Build one with :meth:`default`, :meth:`from_toml` or :meth:`from_dict`; every constructor
    validates in Rust and raises :class:`ValueError` naming the field path and its allowed
    range, e.g. ``train.speed_kmh: must be > 0 and <= 200, got -5``.
    """

    __slots__ = ("_data",)

    def __init__(self, data: dict[str, Any]) -> None:
        self._data = json.loads(_native.scenario_validate(json.dumps(data)))

    @classmethod
    def default(cls) -> Scenario:
        """Return the default scenario.

        The six-car Chongqing train at 40 km/h, AW0, over ten 22 m Timoshenko spans, Zhai's
        method at its default step (1 ms).
        """
        return cls(json.loads(_native.scenario_default()))

    @classmethod
    def from_toml(cls, path: str | Path) -> Scenario:
        """Read a TOML scenario file; missing fields take their defaults."""
        text = Path(path).read_text(encoding="utf-8")
        return cls(json.loads(_native.scenario_from_toml(text)))

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Scenario:
        """Build a scenario from a nested dict; missing fields take their defaults."""
        return cls(data)

    def to_dict(self) -> dict[str, Any]:
        """Return a deep copy of the scenario as a nested dict (every field present)."""
        return copy.deepcopy(self._data)

    def to_toml(self, path: str | Path | None = None) -> str:
        """Return the scenario as TOML text, and write it to ``path`` when one is given."""
        text = _native.scenario_to_toml(json.dumps(self._data))
        if path is not None:
            Path(path).write_text(text, encoding="utf-8")
        return text

    def to_json(self) -> str:
        """Return the scenario as a JSON string (the form the core consumes)."""
        return json.dumps(self._data)

    def replace(self, **sections: dict[str, Any]) -> Scenario:
        """Return a copy with fields of some sections changed.

        Example: ``scenario.replace(train={"speed_kmh": 60}, solver={"integrator": "newmark"})``.
        """
        data = self.to_dict()
        for name, fields in sections.items():
            if name not in data:
                raise ValueError(f"{name}: must be one of {sorted(data)}, got {name!r}")
            data[name].update(fields)
        return Scenario(data)

    @property
    def step(self) -> float:
        """The run's time step (s): ``solver.dt``, or the default step when it is not set."""
        dt = self.to_dict()["solver"].get("dt")
        return float(_native.DEFAULT_STEP if dt is None else dt)

    def alignment(self) -> Alignment:
        """Return the alignment (plan and profile) this scenario describes.

        Stations are measured from the train's front at t = 0; see
        :class:`monorail.track.Alignment` for curvature, cant, elevation, grade and the named
        points (ZH, HY, YH, HZ, SCP).
        """
        from monorail.track import Alignment

        return Alignment(_native.scenario_alignment(self.to_json()))

    def __getitem__(self, section: str) -> dict[str, Any]:
        """Return a copy of one section, e.g. ``scenario["train"]``."""
        return copy.deepcopy(self._data[section])

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self._data == other._data

    def __repr__(self) -> str:
        return f"Scenario({self._data!r})"


def __dir__() -> list[str]:
    """Return the module's names for ``dir()``: the public API and underscored names only."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("_"))})
