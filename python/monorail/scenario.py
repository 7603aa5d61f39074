"""Scenarios: everything a run needs, validated in the Rust core.

A :class:`Scenario` holds a plain nested dict with the sections ``train``, ``route``,
``alignment``, ``irregularity``, ``solver`` and ``output`` (every field, unit, default and
range is listed in ``docs/scenario.md``), and the core's validated form of it, which a run
uses as it is (a scenario is validated once, when it is made). It is immutable;
:meth:`Scenario.replace` returns a changed copy, validated again. km/h appears only in
``train.speed_kmh``; everything else is SI.
"""

from __future__ import annotations

import copy
import json
import math
import os
import stat
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as _np

from monorail import _native

if TYPE_CHECKING:
    from monorail.track import Alignment

__all__ = ["Scenario"]

#: Largest scenario file read (bytes), as the core's limit for preset files.
_MAX_FILE_BYTES = 1 << 20


def _read_text_file(path: str | Path, field: str = "scenario") -> str:
    """Return the text of a regular UTF-8 file of at most 1 MB.

    FIFOs, devices and directories are refused before they are read (a FIFO would block,
    ``/dev/zero`` never ends); errors are :class:`ValueError` naming ``field``.
    """
    shown = repr(str(path))
    shown = shown if len(shown) <= 80 else shown[:77] + "..."
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise ValueError(f"{field}: no such file: {shown}") from None
    except (OSError, ValueError) as err:  # ValueError: an embedded NUL
        why = err.strerror if isinstance(err, OSError) else str(err)
        raise ValueError(f"{field}: cannot read {shown} ({why})") from None
    if not stat.S_ISREG(info.st_mode):
        raise ValueError(f"{field}: must be a regular file, got {shown}")
    if info.st_size > _MAX_FILE_BYTES:
        raise ValueError(f"{field}: must be at most 1 MB, got {shown} of {info.st_size} bytes")
    try:
        with open(path, "rb") as f:
            data = f.read(_MAX_FILE_BYTES + 1)
    except OSError as err:
        raise ValueError(f"{field}: cannot read {shown} ({err.strerror})") from None
    if len(data) > _MAX_FILE_BYTES:
        raise ValueError(f"{field}: must be at most 1 MB, got {shown} of more")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise ValueError(f"{field}: must be UTF-8 text, got {shown}") from None


#: Bounds on a scenario's shape, checked before any of it is converted: the schema nests
#: four levels and its longest lists (a PSD table, alignment elements) hold at most 10 000
#: items, so a deeper or longer value is a mistake, refused at once rather than after seconds
#: of conversion (or a RecursionError).
_MAX_DEPTH = 16
_MAX_ITEMS = 100_000


def _key(k: str) -> str:
    """Return a key as a message names it: cut to 37 characters and "..." beyond 40.

    The core cuts the keys of its field paths the same way.
    """
    return k if len(k) <= 40 else k[:37] + "..."


def _plain(value: Any, path: str, depth: int = 0) -> Any:
    """Return ``value`` as plain JSON data, refusing what JSON cannot carry, by field path.

    NumPy scalars become Python numbers; NaN and infinities are refused here (JSON has no
    spelling for them) with the field's path.
    """
    where = path or "scenario"
    if depth > _MAX_DEPTH:
        raise ValueError(f"{where}: must be nested at most {_MAX_DEPTH} levels deep")
    if isinstance(value, dict | list | tuple) and len(value) > _MAX_ITEMS:
        raise ValueError(f"{where}: must hold at most {_MAX_ITEMS} items, got {len(value)}")
    if isinstance(value, _np.generic):
        value = value.item()
    if isinstance(value, bool | str) or value is None:
        return value
    if isinstance(value, int):
        return value
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"{where}: must be a finite number, got {value!r}")
        return value
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise ValueError(f"{where}: keys must be strings, got {k!r:.80}")
            key = _key(k)
            out[k] = _plain(v, f"{path}.{key}" if path else key, depth + 1)
        return out
    if isinstance(value, list | tuple):
        return [_plain(v, f"{where}[{i}]", depth + 1) for i, v in enumerate(value)]
    raise ValueError(
        f"{where}: must be a number, string, boolean, list or dict, got {type(value).__name__}"
    )


class Scenario:
    """A validated simulation scenario.

    Build one with :meth:`default`, :meth:`from_toml` or :meth:`from_dict`; every constructor
    validates in Rust and raises :class:`ValueError` naming the field path and its allowed
    range, e.g. ``train.speed_kmh: must be > 0 and <= 200, got -5``.
    """

    __slots__ = ("_data", "_valid")

    def __init__(self, data: dict[str, Any]) -> None:
        if not isinstance(data, dict):
            raise ValueError(f"scenario: must be a dict of sections, got {type(data).__name__}")
        self._hold(_native.ValidScenario.from_json(json.dumps(_plain(data, ""))))

    def _hold(self, valid: _native.ValidScenario) -> None:
        """Keep the core's validated scenario and its dict, every default filled in."""
        self._valid = valid
        self._data = json.loads(valid.to_json())

    @classmethod
    def default(cls) -> Scenario:
        """Return the default scenario.

        The six-car Chongqing train at 40 km/h, AW0, over ten 22 m Timoshenko spans, Zhai's
        method at its default step (1 ms).
        """
        return cls(json.loads(_native.scenario_default()))

    @classmethod
    def from_toml(cls, path: str | Path) -> Scenario:
        """Read a TOML scenario file; missing fields take their defaults.

        Only a regular UTF-8 file of at most 1 MB is read. A relative
        ``irregularity.<surface>.file`` is read from the file's directory, and the scenario
        holds it joined to that directory (:meth:`to_dict` shows the full path); in a dict or
        string scenario it is read from the working directory.
        """
        text = _read_text_file(path)
        scenario = cls.__new__(cls)
        # Relative profile files (irregularity.<surface>.file) are the file's neighbours.
        base = Path(path).absolute().parent
        scenario._hold(_native.ValidScenario.from_toml(text, str(base)))
        return scenario

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Scenario:
        """Build a scenario from a nested dict; missing fields take their defaults."""
        return cls(data)

    def to_dict(self) -> dict[str, Any]:
        """Return a deep copy of the scenario as a nested dict (every field present)."""
        return copy.deepcopy(self._data)

    def to_toml(self, path: str | Path | None = None) -> str:
        """Return the scenario as TOML text, and write it to ``path`` when one is given.

        The file is written atomically: never a partial file under ``path``.
        """
        text = self._valid.to_toml()
        if path is not None:
            from monorail._files import atomic_write

            atomic_write(Path(path), lambda tmp: tmp.write_text(text, encoding="utf-8"))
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
                shown = _key(name)
                raise ValueError(f"{shown}: must be one of {sorted(data)}, got {shown!r}")
            if not isinstance(fields, dict):
                raise ValueError(f"{name}: must be a dict of fields, got {type(fields).__name__}")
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

        return Alignment(self._valid.alignment())

    def __getitem__(self, section: str) -> dict[str, Any]:
        """Return a copy of one section, e.g. ``scenario["train"]``."""
        return copy.deepcopy(self._data[section])

    def __reduce__(self) -> tuple[type[Scenario], tuple[dict[str, Any]]]:
        # The core's validated form does not pickle: the dict does, validated again when
        # loaded.
        return (Scenario, (self.to_dict(),))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self._data == other._data

    def __repr__(self) -> str:
        return f"Scenario({self._data!r})"


def __dir__() -> list[str]:
    """Return the module's names for ``dir()``: the public API and underscored names only."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("_"))})
