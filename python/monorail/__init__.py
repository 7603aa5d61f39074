"""monorail: straddle-type monorail trains on flexible track beams, with a Rust core.

- :class:`Scenario` and :func:`simulate`: the six-car train over flexible spans;
- :func:`vehicle_modes`: the train's natural frequencies on rigid track;
- :func:`presets` / :func:`preset_text`: the embedded train and beam presets;
- :meth:`Result.indices`, :meth:`Result.to_xarray`: the paper's indices, labelled arrays;
- :func:`sperling`, :func:`sperling_segments` and :mod:`monorail.evaluation`: indices of any
  acceleration record; :mod:`monorail.plot`: figures;
- :mod:`monorail.track`: alignment geometry and irregularity spectra;
- :mod:`monorail.beam`: beam-only tools (moving force, moving sprung mass);
- :mod:`monorail.verification`: closed-form references and the beam verification report;
- :func:`monte_carlo` and :func:`sweep` (:mod:`monorail.study`): studies over irregularity
  realizations and scenario fields, threaded, on executors, resumable;
  :mod:`monorail.paper`: the parameter studies of Xu et al. (2022) with statistics.

SI units everywhere; km/h and % only in scenario fields that say so (``speed_kmh``, ``_percent``).
"""

from collections.abc import Callable as _Callable

import numpy as _np
import numpy.typing as _npt

from monorail import _native, beam, evaluation, paper, study, track, verification
from monorail._native import SimulationError, __version__
from monorail.evaluation import sperling, sperling_segments
from monorail.results import ContactEvent, Result
from monorail.scenario import Scenario
from monorail.study import MonteCarloResult, monte_carlo, sample_seed
from monorail.sweeps import sweep

__all__ = [
    "ContactEvent",
    "MonteCarloResult",
    "Result",
    "Scenario",
    "SimulationError",
    "__version__",
    "beam",
    "evaluation",
    "monte_carlo",
    "paper",
    "preset_text",
    "presets",
    "sample_seed",
    "simulate",
    "sperling",
    "sperling_segments",
    "study",
    "sweep",
    "track",
    "vehicle_modes",
    "verification",
]


def simulate(scenario: Scenario, progress: _Callable[[float], object] | None = None) -> Result:
    """Run a scenario (the GIL is released while the core runs).

    Parameters
    ----------
    scenario : Scenario
        What to run.
    progress : callable, optional
        Called with the fraction done (0 to 1) about a hundred times; an exception it raises
        stops the run and propagates. Ctrl-C stops a run as well.

    Raises
    ------
    ValueError
        A bad scenario field, or ``solver.dt`` above the explicit stability limit.
    SimulationError
        The run diverged (the message says when and in which coordinate) or an implicit
        step did not converge.
    """
    return Result(_native.simulate(scenario._valid, progress), scenario)


def presets() -> dict[str, list[str]]:
    """Return the names of the embedded presets by kind (``"train"``, ``"beam"``)."""
    return {k: list(v) for k, v in _native.presets().items()}


def preset_text(kind: str, name: str) -> str:
    """Return the TOML text of an embedded preset, with every value's source tag."""
    return _native.preset_text(kind, name)


def vehicle_modes(scenario: Scenario) -> dict[str, _npt.NDArray[_np.float64] | list[str]]:
    """Return the natural modes of the scenario's train on rigid track.

    Returns
    -------
    dict
        ``frequency`` (Hz, ascending), ``label`` (e.g. ``"MCF car body bounce"``),
        ``dominant`` (the coordinate with the largest kinetic-energy share), ``share`` and
        ``damping_ratio`` (the modal damping of the suspension dampers and the tires' radial
        damping, creep left out).
    """
    return dict(_native.vehicle_modes(scenario._valid))
