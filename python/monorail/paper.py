"""The parameter studies of Xu et al. (Machines 2022, Section 3), with statistics.

The paper draws each conclusion from one run per case; here every case is a Monte Carlo study
over irregularity realizations (:func:`monorail.sweep`), evaluated on the leading car (MCF)
at 40 km/h, as the paper does:

- :func:`radius_study`: curve radius 100-1000 m on level track (paper Figs 9-10);
- :func:`grade_study`: a slope change from level to 1-6 % on straight track, as a vertical
  curve (our default) or as a sharp change (Figs 11-12);
- :func:`compound_study`: the R x G grid without irregularities, the slope change at ZH
  (Fig 13);
- :func:`offset_study`: the offset D = station(ZH) - station(SCP) from -15 to 20 m at
  R = 100 m and G = 6 % (Figs 14-15);
- :func:`reproduce`: all of them, with plots, CSV tables and ``reproduction.md``, which sets
  the paper's claims beside what this model finds (``monorail reproduce`` on the command line).

Scenarios are the default compound scenario (docs/scenario.md) with the studied fields
changed; where the paper is silent (transition lengths, vertical-curve radius, cant) the
defaults of docs/parameters.md hold.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from monorail.scenario import Scenario
from monorail.study import _statistics
from monorail.sweeps import sweep

if TYPE_CHECKING:
    import pandas

__all__ = [
    "GRADES",
    "INDICES",
    "OFFSETS",
    "RADII",
    "compound_study",
    "grade_study",
    "offset_study",
    "radius_study",
    "reproduce",
    "summarize",
]

#: The paper's cases.
RADII = (100.0, 300.0, 500.0, 800.0, 1000.0)
GRADES = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
OFFSETS = (-15.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0)
#: The evaluated car: the leading one, as in the paper.
CAR = "MCF"
#: Plotted indices of the evaluated car: column suffix -> (label, unit, scale to the unit).
INDICES: dict[str, tuple[str, str, float]] = {
    "running_tire_force_max": ("running tire force, peak", "kN", 1e-3),
    "guide_wheel_force_max": ("guide wheel force, peak", "kN", 1e-3),
    "vertical_acceleration_max": ("car body vertical acceleration, peak", "m/s²", 1.0),
    "lateral_acceleration_max": ("car body lateral acceleration, peak", "m/s²", 1.0),
    "sperling_vertical": ("Sperling index W_z", "", 1.0),
    "sperling_lateral": ("Sperling index W_y", "", 1.0),
}
#: Station of the slope change on straight track (m from the train's front at t = 0): where
#: the compound scenario has its ZH, on the second span.
_SLOPE_CHANGE_STATION = 60.0


def _base() -> Scenario:
    return Scenario.default()


def radius_study(
    n_samples: int = 10, radii: Sequence[float] = RADII, **options: Any
) -> pandas.DataFrame:
    """Run the curve radius on level track: the compound alignment with both grades 0.

    Returns :func:`monorail.sweep`'s table, indexed by ``alignment.radius`` and ``sample``.
    """
    scenario = _base().replace(alignment={"grade_before_percent": 0.0, "grade_after_percent": 0.0})
    return sweep(scenario, "alignment.radius", list(radii), n_samples, **options)


def _straight_with_slope_change(sharp: bool) -> Scenario:
    change = {"station": _SLOPE_CHANGE_STATION, "grade_percent": 1.0, "sharp": sharp}
    return _base().replace(
        alignment={
            "kind": "custom",
            "elements": [{"type": "tangent", "length": 400.0}],
            "initial_grade_percent": 0.0,
            "slope_changes": [change],
            "allow_sharp_slope_change": sharp,
        }
    )


def grade_study(
    n_samples: int = 10, grades: Sequence[float] = GRADES, sharp: bool = False, **options: Any
) -> pandas.DataFrame:
    """Run straight track, level, then grade ``G`` after a slope change at station 60 m.

    ``sharp=False``: the change is a vertical curve of ``alignment.vertical_radius``
    (1000 m); ``sharp=True``: a kink (the grade jumps). Indexed by ``grade_percent`` and
    ``sample``.
    """
    field = "alignment.slope_changes.0.grade_percent"
    table = sweep(_straight_with_slope_change(sharp), field, list(grades), n_samples, **options)
    return table.rename_axis(index={field: "grade_percent"})


def compound_study(
    radii: Sequence[float] = RADII,
    grades: Sequence[float] = GRADES,
    irregularity: bool = False,
    n_samples: int = 1,
    **options: Any,
) -> pandas.DataFrame:
    """Run the R x G grid of the compound alignment, the slope change at ZH (D = 0).

    Without irregularities by default, as the paper (one deterministic run per case).
    Indexed by ``alignment.radius``, ``alignment.grade_after_percent`` and ``sample``.
    """
    scenario = _base().replace(irregularity={"enabled": bool(irregularity)})
    return sweep(
        scenario,
        ["alignment.radius", "alignment.grade_after_percent"],
        [list(radii), list(grades)],
        n_samples,
        **options,
    )


def offset_study(
    n_samples: int = 10,
    offsets: Sequence[float] = OFFSETS,
    radius: float = 100.0,
    grade_percent: float = 6.0,
    **options: Any,
) -> pandas.DataFrame:
    """Run the offset D = station(ZH) - station(SCP) (D < 0: the slope change after ZH).

    Indexed by ``alignment.offset_d`` and ``sample``.
    """
    scenario = _base().replace(alignment={"radius": radius, "grade_after_percent": grade_percent})
    return sweep(scenario, "alignment.offset_d", list(offsets), n_samples, **options)


def summarize(table: pandas.DataFrame, by: str | Sequence[str]) -> pandas.DataFrame:
    """Return mean, std, p5, p50 and p95 of the plotted indices per case.

    Columns are a (index, statistic) MultiIndex; failed samples are left out.
    """
    import pandas as pd

    by = [by] if isinstance(by, str) else list(by)
    columns = [f"{CAR}.{k}" for k in INDICES]
    groups = table[columns].groupby(level=by)
    out = pd.concat(_statistics(groups), axis=1).swaplevel(0, 1, axis=1)
    return out.sort_index(axis=1, level=0, sort_remaining=False)


# ------------------------------------------------------------------------------- reproduce


def _plot_study(
    summaries: dict[str, pandas.DataFrame], x_label: str, title: str, path: Path
) -> None:
    """One panel per index: the mean of every series and its p5-p95 band."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from monorail._files import atomic_write

    fig, axes = plt.subplots(2, 3, figsize=(13, 7), layout="constrained")
    for ax, (key, (label, unit, scale)) in zip(axes.flat, INDICES.items(), strict=True):
        col = f"{CAR}.{key}"
        for name, s in summaries.items():
            x = np.asarray(s.index.get_level_values(0), dtype=float)
            mean = s[(col, "mean")].to_numpy() * scale
            (line,) = ax.plot(x, mean, "o-", label=f"{name} mean" if name else "mean")
            lo, hi = s[(col, "p5")].to_numpy() * scale, s[(col, "p95")].to_numpy() * scale
            if np.any(hi > lo):
                band = f"{name} p5-p95" if name else "p5-p95"
                ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.2, label=band)
        ax.set_title(label, fontsize=10)
        ax.set_xlabel(x_label)
        ax.set_ylabel(unit or "index")
        ax.grid(alpha=0.3)
    axes.flat[0].legend(fontsize=8)
    fig.suptitle(title)
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=110, format="png"))
    plt.close(fig)


def _write_csv(frame: pandas.DataFrame, path: Path) -> None:
    from monorail._files import atomic_write

    text = frame.to_csv()
    atomic_write(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))


#: The files :func:`reproduce` writes under its output directory.
STUDIES = ("radius", "grade", "grade-sharp", "compound", "offset")
OUTPUTS = (
    "reproduction.md",
    *(f"figures/reproduction-{s}.png" for s in ("radius", "grade", "compound", "offset")),
    *(f"data/reproduction-{s}.csv" for s in STUDIES),
    *(f"data/reproduction-{s}-summary.csv" for s in STUDIES),
)


def reproduce(
    out: str | Path,
    n_samples: int = 10,
    workers: int | None = None,
    executor: Any = None,
    progress: bool | Callable[[int, int], object] = True,
    seed: int = 0,
    checkpoint: str | Path | None = None,
    cases: dict[str, Sequence[float]] | None = None,
) -> dict[str, pandas.DataFrame]:
    """Run every study of the paper's Section 3 and write plots, tables and the report.

    Parameters
    ----------
    out : path
        Directory for ``reproduction.md``, ``figures/reproduction-*.png`` and
        ``data/reproduction-*.csv`` (every sample, and per case a summary).
    n_samples : int
        Samples per case of the studies with irregularities (the compound grid runs once
        per case, without irregularities, as in the paper).
    workers, executor, progress, seed, checkpoint
        As :func:`monorail.monte_carlo`.
    cases : dict, optional
        Replace the paper's cases: keys ``"radii"``, ``"grades"``, ``"offsets"``.

    Returns
    -------
    dict of str to DataFrame
        The sample tables of ``STUDIES``.
    """
    from monorail.reproduction import facts_of, write_report

    out = Path(out)
    cases = cases or {}
    radii = list(cases.get("radii", RADII))
    grades = list(cases.get("grades", GRADES))
    offsets = list(cases.get("offsets", OFFSETS))
    options = {
        "workers": workers,
        "executor": executor,
        "progress": progress,
        "seed": seed,
        "checkpoint": checkpoint,
    }
    started = time.perf_counter()
    tables = {
        "radius": radius_study(n_samples, radii, **options),
        "grade": grade_study(n_samples, grades, sharp=False, **options),
        "grade-sharp": grade_study(n_samples, grades, sharp=True, **options),
        "compound": compound_study(radii, grades, **options),
        "offset": offset_study(n_samples, offsets, **options),
    }
    # The Sperling index against the irregularity's amplitude, at D = 0: how large the
    # irregularities would have to be for the paper's W > 2.5; and Table 1 read per cycle/m.
    base = _base()
    scales = (1.0, 2.0, 4.0)
    tables_scale = sweep(base, "irregularity.running.scale", list(scales), n_samples, **options)
    per_cycle = base.replace(
        irregularity={"running": {"psd": "table", "table": _per_cycle_table()}}
    )
    alternative = sweep(per_cycle, "alignment.offset_d", [0.0], n_samples, **options)
    # The offset study's W_z with one Sperling segment over the whole record: what the 5 s
    # segments' placement contributes to its variation with D.
    whole_record = offset_study(n_samples, offsets, segment=1e4, **options)
    # ... and without irregularities (one deterministic run per D): what is left is the
    # alignment's own interplay of the vertical curve with the curve and the spans.
    smooth = sweep(
        base.replace(irregularity={"enabled": False}), "alignment.offset_d", offsets, 1, **options
    )
    elapsed = time.perf_counter() - started
    levels = {
        "radius": "alignment.radius",
        "grade": "grade_percent",
        "grade-sharp": "grade_percent",
        "compound": ["alignment.radius", "alignment.grade_after_percent"],
        "offset": "alignment.offset_d",
    }
    summaries = {k: summarize(t, levels[k]) for k, t in tables.items()}
    (out / "figures").mkdir(parents=True, exist_ok=True)
    (out / "data").mkdir(parents=True, exist_ok=True)
    for k, t in tables.items():
        _write_csv(t, out / "data" / f"reproduction-{k}.csv")
        _write_csv(summaries[k], out / "data" / f"reproduction-{k}-summary.csv")
    fig = out / "figures"
    _plot_study(
        {"": summaries["radius"]},
        "curve radius R (m)",
        "Curve radius, level track (paper Figs 9-10)",
        fig / "reproduction-radius.png",
    )
    _plot_study(
        {"vertical curve": summaries["grade"], "sharp change": summaries["grade-sharp"]},
        "grade after the slope change G (%)",
        "Grade on straight track (paper Figs 11-12)",
        fig / "reproduction-grade.png",
    )
    compound = summaries["compound"]
    by_grade = {
        f"G = {g:g} %": compound.xs(g, level=1) for g in compound.index.get_level_values(1).unique()
    }
    _plot_study(
        by_grade,
        "curve radius R (m)",
        "Compound R x G, no irregularities (paper Fig 13)",
        fig / "reproduction-compound.png",
    )
    _plot_study(
        {"": summaries["offset"]},
        "offset D = station(ZH) - station(SCP) (m)",
        "Offset D at R = 100 m, G = 6 % (paper Figs 14-15)",
        fig / "reproduction-offset.png",
    )
    write_report(
        out / "reproduction.md",
        summaries,
        summarize(tables_scale, "irregularity.running.scale"),
        summarize(alternative, "alignment.offset_d"),
        summarize(whole_record, "alignment.offset_d"),
        summarize(smooth, "alignment.offset_d"),
        tables["offset"],
        n_samples=n_samples,
        elapsed=elapsed,
        workers=workers,
        facts=facts_of(base),
    )
    return tables


#: The paper's Table 1 for the running surface: gamma, beta, n of gamma / (Omega^n + beta^n).
TABLE1_RUNNING = (0.0005, 0.35, 3.0)


def _per_cycle_table() -> list[list[float]]:
    """Return Table 1's running-surface PSD read with Omega in cycles/m, as a rad/m table.

    S_c(k) = gamma / (k^n + beta^n) in cm^2/(cycle/m) at k = Omega / 2 pi; per rad/m the
    density is S_c / (2 pi); in m^2: 1e-4. Over the default band, 0.5-100 m wavelengths.
    """
    gamma, beta, n = TABLE1_RUNNING
    omega = np.geomspace(2 * np.pi / 100.0, 2 * np.pi / 0.5, 200)
    k = omega / (2 * np.pi)
    g = 1e-4 * gamma / (k**n + beta**n) / (2 * np.pi)
    return [[float(o), float(v)] for o, v in zip(omega, g, strict=True)]


def __dir__() -> list[str]:
    """Return the module's names for ``dir()``: the public API and underscored names only."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("_"))})
