"""Parameter sweeps: a Monte Carlo study over the values of one scenario field, or a grid of two.

:func:`sweep` runs :func:`monorail.study.monte_carlo`'s machinery (the same seeds, chunks,
executors, checkpoints) once per case and joins the tables under an index of the swept
values. Its values are normalised and refused when two are equal after normalisation, and a
field named twice is refused, before any sample runs.
"""

from __future__ import annotations

import itertools
import json
import os
import threading
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import TYPE_CHECKING, Any

import numpy as np

from monorail._checks import echo
from monorail.scenario import Scenario
from monorail.study import (
    MAX_SAMPLES,
    _checked_executor,
    _checked_progress,
    _chunk_size,
    _count,
    _executor_threads,
    _Progress,
    _run_on,
    _settings,
    _Study,
    _study_args,
)

if TYPE_CHECKING:
    import pandas

__all__ = ["sweep"]


def _set_field(data: dict[str, Any], dotted: str, value: Any) -> None:
    """Set a dotted scenario field.

    Tables by name, lists by index: ``"alignment.radius"``, ``"irregularity.running.scale"``,
    ``"alignment.slope_changes.0.grade_percent"``.
    """
    if not isinstance(dotted, str) or "." not in dotted:
        raise ValueError(
            f"parameter: must be a dotted field like 'alignment.radius', got {echo(dotted)}"
        )
    if dotted == "irregularity.seed":
        raise ValueError(
            "parameter: irregularity.seed is set per sample from the study's seed; "
            "sweep the study's seed instead (monte_carlo(seed=...))"
        )
    *path, name = dotted.split(".")
    table: Any = data
    for k, part in enumerate(path):
        where = ".".join(path[: k + 1])
        if isinstance(table, list) and part.isdigit() and len(part) < 19 and int(part) < len(table):
            table = table[int(part)]
        elif isinstance(table, dict) and isinstance(table.get(part), dict | list):
            table = table[part]
        else:
            raise ValueError(f"parameter: the scenario has no table {echo(where)}")
    if not isinstance(table, dict) or name not in table:
        known = ", ".join(sorted(table)) if isinstance(table, dict) else "a list"
        raise ValueError(
            f"parameter: {'.'.join(path)} has no field {echo(name[:40])} (fields: {known})"
        )
    table[name] = value.item() if isinstance(value, np.generic) else value


#: Options of :func:`sweep`, as :func:`monte_carlo` takes them (its kept channels excepted:
#: a sweep returns one table of indices).
_SWEEP_OPTIONS = (
    "seed", "workers", "executor", "progress", "checkpoint", "chunk_size",
    "segment", "band", "method", "lowpass_hz",
)  # fmt: skip


def sweep(
    scenario: Scenario,
    parameter: str | Sequence[str],
    values: Sequence[Any] | Sequence[Sequence[Any]],
    n_samples: int = 1,
    **monte_carlo_options: Any,
) -> pandas.DataFrame:
    """Run a study at every value of a scenario field (or every pair of a grid of two).

    Parameters
    ----------
    scenario : Scenario
        The base scenario.
    parameter : str or list of two str
        Dotted scenario fields, e.g. ``"alignment.radius"``, ``"alignment.grade_after_percent"``,
        ``"alignment.offset_d"``, ``"train.speed_kmh"``, ``"irregularity.running.scale"``,
        ``"alignment.slope_changes.0.grade_percent"`` (lists by index); two for a grid.
        ``irregularity.seed`` is refused: every sample sets it from the study's seed.
    values : list, or a list of two lists
        The field's values (in the field's own unit, no value twice), or one list per field
        of a grid.
    n_samples : int
        Samples per value (each case uses the same study seed, so case ``k`` and case ``j``
        see the same irregularities: differences between cases are the parameter's).
    **monte_carlo_options
        ``seed``, ``workers``, ``executor``, ``progress``, ``checkpoint``, ``chunk_size`` and
        the index settings ``segment``, ``band``, ``method``, ``lowpass_hz``, as
        :func:`monte_carlo` (kept channels are not offered: use :func:`monte_carlo` per case).
        Without an executor, the cases run side by side on a pool of ``workers`` threads
        (default: one per core), one thread each.

    Returns
    -------
    pandas.DataFrame
        One row per (value, sample), indexed by the field name(s) and ``sample``; failed
        samples are rows of NaN, and the column ``failed`` holds their messages (None).
    """
    import pandas as pd

    names, grids = _sweep_grid(parameter, values)
    unknown = set(monte_carlo_options) - set(_SWEEP_OPTIONS)
    if unknown:
        raise ValueError(
            f"sweep: unknown option(s) {echo(sorted(unknown))}; allowed: {_SWEEP_OPTIONS}"
        )
    options = dict(monte_carlo_options)
    n = _count(n_samples, "n_samples", 1, MAX_SAMPLES)
    workers = options.get("workers")
    workers = None if workers is None else _count(workers, "workers", 1, 1024)
    size = _chunk_size(options.get("chunk_size"))
    executor = _checked_executor(options.get("executor"))
    progress = _checked_progress(options.get("progress", True))
    settings = _settings(
        **{k: options[k] for k in ("segment", "band", "method", "lowpass_hz") if k in options}
    )
    cases = list(itertools.product(*grids))
    scenarios = []
    for case in cases:
        data = scenario.to_dict()
        for name, value in zip(names, case, strict=True):
            _set_field(data, name, value)
        try:
            scenarios.append(Scenario(data))
        except ValueError as err:
            case_text = ", ".join(f"{k} = {echo(v)}" for k, v in zip(names, case, strict=True))
            raise ValueError(f"{case_text}: {err}") from None
    bar = _Progress(len(cases) * n, progress, "sweep")
    seed, checkpoint = options.get("seed", 0), options.get("checkpoint")
    studies = [_Study(*_study_args(sc, n, seed, checkpoint, settings), bar) for sc in scenarios]
    if executor is None:
        # The cases are different models: run them side by side, one thread each, on a
        # thread pool (the core releases the GIL), rather than one after another.
        stop = threading.Event()
        with ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
            _run_on(pool, studies, size, 1, stop)
    else:
        _run_on(executor, studies, size, workers or 1, _executor_threads(executor))
    frames = []
    recomputed = []
    for case, study in zip(cases, studies, strict=True):
        result = study.result()
        frame = result.indices.copy()
        frame["failed"] = [result.failed.get(i) for i in frame.index]
        for name, value in zip(names, case, strict=True):
            frame[name] = value
        frames.append(frame.reset_index())
        recomputed += [(*case, i, why) for i, why in result.recomputed.items()]
    table = pd.concat(frames, ignore_index=True).set_index([*names, "sample"])
    # The samples whose checkpoint files were not read (run again), by case and sample.
    table.attrs["recomputed"] = recomputed
    return table


def _field_key(dotted: Any) -> Any:
    """Return a dotted field as it names a field: list indices as numbers (``0`` = ``00``)."""
    if not isinstance(dotted, str):
        return dotted
    return ".".join((p.lstrip("0") or "0") if p.isdigit() else p for p in dotted.split("."))


def _normalized(value: Any) -> Any:
    """Return a sweep value as the scenario takes it.

    A NumPy scalar becomes a Python one, -0.0 becomes 0.0 (the same field value: an index
    holding both would not be unique).
    """
    value = value.item() if isinstance(value, np.generic) else value
    if isinstance(value, float) and value == 0.0:
        return 0.0
    return value


def _value_key(value: Any) -> Any:
    """Return what makes two sweep values the same field value: 100 and 100.0 are."""
    if isinstance(value, bool):
        return ("bool", value)
    if isinstance(value, int | float):
        if isinstance(value, float) and value.is_integer():
            return ("number", int(value))
        return ("number", value)
    return ("other", json.dumps(value, sort_keys=True, default=repr))


def _sweep_grid(parameter: Any, values: Any) -> tuple[list[str], list[list[Any]]]:
    """Return the swept fields and their value lists, checked (naming what is wrong).

    Refused before anything runs: a field named twice (or inside another swept field), and
    a value given twice, after normalization (``100`` and ``100.0``, ``-0.0`` and ``0.0``
    are one value: the table's index would not be unique).
    """
    if isinstance(parameter, str):
        names, grids = [parameter], [values]
    elif isinstance(parameter, list | tuple) and len(parameter) == 2:
        names = list(parameter)
        if not (isinstance(values, list | tuple) and len(values) == 2):
            raise ValueError(
                f"values: must be two lists for the fields {echo(names)}, got {echo(values)}"
            )
        grids = list(values)
        a, b = (_field_key(n) for n in names)
        if isinstance(a, str) and isinstance(b, str):
            if a == b:
                raise ValueError(f"parameter: must name two fields, got {echo(names[0])} twice")
            if a.startswith(b + ".") or b.startswith(a + "."):
                raise ValueError(
                    f"parameter: must name two separate fields, got {echo(names)} "
                    "(one is inside the other)"
                )
    else:
        raise ValueError(f"parameter: must be one field or a list of two, got {echo(parameter)}")
    out = []
    for name, grid in zip(names, grids, strict=True):
        if isinstance(grid, str | bytes) or not isinstance(grid, Sequence | np.ndarray):
            raise ValueError(f"values: must be a list of values for {name}, got {echo(grid)}")
        grid = [_normalized(v) for v in grid]
        if not grid:
            raise ValueError(f"values: must not be empty for {name}")
        seen: dict[Any, Any] = {}
        for v in grid:
            key = _value_key(v)
            if key in seen:
                raise ValueError(
                    f"values: must not repeat a value for {name}, got {echo(seen[key])} and "
                    f"{echo(v)} (the same value)"
                )
            seen[key] = v
        out.append(grid)
    return names, out


def __dir__() -> list[str]:
    """Return the module's names for ``dir()``: the public API and underscored names only."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("_"))})
