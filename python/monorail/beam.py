"""Track-beam tools: sections, simply supported spans, and the beam verification problems.

Axes: ``x`` along the beam, ``y`` lateral (left), ``z`` up; SI units throughout.

- :class:`Section` -- material and cross-section. ``Section.rectangle(width, height,
  youngs_modulus, poisson, density, damping_ratio=0.0)`` builds a solid rectangle.
- :class:`Span` -- a simply supported span solved by modal superposition
  (``theory="timoshenko"`` or ``"euler"``, ``n_modes`` per direction).
  ``span.frequencies(direction, spectrum="bending")`` returns the natural frequencies in Hz,
  ascending, for ``direction`` in ``"vertical" | "lateral" | "torsion" | "longitudinal"`` and
  ``spectrum`` in ``"bending" | "shear"`` (``"shear"``: the Timoshenko upper spectrum).
- :func:`moving_force` -- a constant force crossing a span (Fryba's problem).
- :func:`moving_sprung_mass` -- a sprung mass crossing a span (Biggs' problem).

Every bad input raises :class:`ValueError` naming the argument and its allowed range; a run
that diverges raises :class:`monorail.SimulationError` saying when and in which coordinate.
"""

from dataclasses import dataclass
from typing import Literal

import numpy as _np
import numpy.typing as _npt

from monorail import _native
from monorail._native import Section, Span

__all__ = [
    "Integrator",
    "MovingForceResult",
    "Section",
    "Span",
    "SprungMassResult",
    "moving_force",
    "moving_sprung_mass",
    "zhai_critical_omega_h",
]

Integrator = Literal["zhai", "newmark", "generalized_alpha"]
FloatArray = _npt.NDArray[_np.float64]


@dataclass(frozen=True)
class MovingForceResult:
    """Time histories of a moving-force run, one sample per time step.

    Attributes
    ----------
    t : ndarray
        Time (s), from 0.
    load_position : ndarray
        Station of the load on the span (m); beyond ``span.length`` it has left.
    midspan_deflection : ndarray
        Mid-span deflection along the force (m), positive in the force's direction.
    midspan_acceleration : ndarray
        Mid-span acceleration along the force (m/s^2).
    """

    t: FloatArray
    load_position: FloatArray
    midspan_deflection: FloatArray
    midspan_acceleration: FloatArray


@dataclass(frozen=True)
class SprungMassResult:
    """Time histories of a moving sprung-mass run; every quantity positive downward.

    Attributes
    ----------
    t : ndarray
        Time (s), from the entry of the mass at the left support until it leaves the span.
    midspan_deflection : ndarray
        Mid-span deflection (m), positive downward.
    mass_displacement : ndarray
        Displacement of the mass from its static equilibrium on rigid ground (m), downward.
    mass_acceleration : ndarray
        Acceleration of the mass (m/s^2), downward.
    """

    t: FloatArray
    midspan_deflection: FloatArray
    mass_displacement: FloatArray
    mass_acceleration: FloatArray


def moving_force(
    span: Span,
    force: float,
    speed: float,
    dt: float,
    integrator: Integrator = "zhai",
    t_end: float | None = None,
    direction: Literal["vertical", "lateral"] = "vertical",
) -> MovingForceResult:
    """Run a constant force across a simply supported span.

    The force enters at the left support at ``t = 0`` and moves at constant ``speed``; the
    beam starts at rest. For ``direction="vertical"`` it acts downward, for ``"lateral"``
    towards +y.

    Parameters
    ----------
    span : Span
        The span, with its theory and number of modes.
    force : float
        Magnitude of the force (N), > 0.
    speed : float
        Speed of the force (m/s), > 0.
    dt : float
        Fixed time step (s), > 0; for ``"zhai"`` below its stability limit, which is set by
        the highest mode kept (for Timoshenko spans the shear spectrum).
    integrator : {"zhai", "newmark", "generalized_alpha"}
        Explicit Zhai (psi = phi = 1/2), Newmark average acceleration, or generalized-alpha
        (rho_inf = 0.8).
    t_end : float, optional
        End time (s); by default the time at which the force leaves the span.
    direction : {"vertical", "lateral"}
        Plane of the force.

    Returns
    -------
    MovingForceResult
        NumPy time histories sampled at every step.

    Raises
    ------
    ValueError
        A bad argument, or ``dt`` above the explicit stability limit (the message gives it).
    monorail.SimulationError
        The run diverged.
    """
    out = _native.moving_force(span, force, speed, dt, integrator, t_end, direction)
    return MovingForceResult(**out)


def moving_sprung_mass(
    span: Span,
    mass: float,
    stiffness: float,
    speed: float,
    dt: float,
    damping: float = 0.0,
    integrator: Integrator = "zhai",
    gravity: float = 9.81,
) -> SprungMassResult:
    """Run a sprung mass across a simply supported span.

    The mass rides on a vertical spring-dashpot whose foot follows the beam's top surface
    (including the convective rate ``v dw/dx``). It enters at the left support at ``t = 0``
    in static equilibrium on rigid ground, and the run ends when it leaves the span.

    Parameters
    ----------
    span : Span
        The span.
    mass : float
        Sprung mass (kg), > 0.
    stiffness : float
        Spring stiffness (N/m), > 0.
    speed : float
        Speed (m/s), > 0.
    dt : float
        Fixed time step (s), > 0.
    damping : float
        Dashpot coefficient (N s/m), >= 0.
    integrator : {"zhai", "newmark", "generalized_alpha"}
        Time integrator.
    gravity : float
        Gravitational acceleration (m/s^2), >= 0; the weight ``mass * gravity`` loads the beam.

    Returns
    -------
    SprungMassResult
        NumPy time histories sampled at every step, positive downward.

    Raises
    ------
    ValueError
        A bad argument, or ``dt`` above the explicit stability limit.
    monorail.SimulationError
        The run diverged.
    """
    out = _native.moving_sprung_mass(span, mass, stiffness, speed, dt, damping, integrator, gravity)
    return SprungMassResult(**out)


def zhai_critical_omega_h(damping_ratio: float, psi: float = 0.5, phi: float = 0.5) -> float:
    """Return the largest ``omega * dt`` for which Zhai's method is stable on one mode.

    Parameters
    ----------
    damping_ratio : float
        Damping ratio of the mode, in [0, 1).
    psi, phi : float
        Zhai's parameters, in (0, 1].

    Returns
    -------
    float
        The critical ``omega * dt`` (2 for an undamped mode with the default parameters).
    """
    return _native.zhai_critical_omega_h(damping_ratio, psi, phi)


def __dir__() -> list[str]:
    """Return the module's names for ``dir()``: the public API and underscored names only."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("_"))})
