"""Track-beam tools: sections, spans, continuous girders and the beam verification problems.

Axes: ``x`` along the beam, ``y`` lateral (left), ``z`` up; SI units throughout.

- :class:`Section` -- material and cross-section. ``Section.rectangle(width, height,
  youngs_modulus, poisson, density, damping_ratio=0.0)`` builds a solid rectangle.
- :class:`Span` -- a simply supported span solved by modal superposition
  (``theory="timoshenko"`` or ``"euler"``, ``n_modes`` per direction).
  ``span.frequencies(direction, spectrum="bending")`` returns the natural frequencies in Hz,
  ascending, for ``direction`` in ``"vertical" | "lateral" | "torsion" | "longitudinal"`` and
  ``spectrum`` in ``"bending" | "shear"`` (``"shear"``: the Timoshenko upper spectrum).
- :class:`Girder` -- a girder continuous over its inner supports, on rigid or elastic
  bearings, its modes by finite elements (``docs/girders.md``); ``girder.frequencies`` as a
  span's, and ``girder.mode_shape(direction, mode, x)``.
- :func:`moving_force` -- a constant force crossing a span (Fryba's problem).
- :func:`moving_sprung_mass` -- a sprung mass crossing a span (Biggs' problem).

Every bad input raises :class:`ValueError` naming the argument and its allowed range; a run
that diverges raises :class:`monorail.SimulationError` saying when and in which coordinate.
"""

from dataclasses import dataclass
from typing import Any, Literal

import numpy as _np
import numpy.typing as _npt

from monorail import _checks, _native

__all__ = [
    "Girder",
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

# The physical ranges of every argument are the core's (monorail-beam's sections and spans,
# monorail-sim's beam benchmarks): it checks them and words the messages. Here only types.

_THEORIES = ("timoshenko", "euler")
_DIRECTIONS = ("vertical", "lateral", "torsion", "longitudinal")
_SPECTRA = ("bending", "shear")
#: The bearings' fields (N/m, N s/m; N m/rad, N m s/rad for the torsional pair).
_BEARING_KEYS = (
    "vertical_stiffness",
    "vertical_damping",
    "lateral_stiffness",
    "lateral_damping",
    "longitudinal_stiffness",
    "longitudinal_damping",
    "torsional_stiffness",
    "torsional_damping",
)
_INTEGRATORS = ("zhai", "newmark", "generalized_alpha")


class Section:
    """Material and cross-section of a track beam (SI units), immutable.

    Axes: ``x`` along the beam, ``y`` lateral (left), ``z`` up. "Vertical" bending is in the
    x-z plane (second moment ``inertia_vertical``), "lateral" bending in the x-y plane.

    Parameters
    ----------
    youngs_modulus : float
        Young's modulus E (Pa), in [1e8, 1e12].
    shear_modulus : float
        Shear modulus G (Pa), in [1e7, 1e12].
    density : float
        Density (kg/m^3), in [100, 2e4].
    area : float
        Area (m^2), in [1e-4, 1e4].
    inertia_vertical, inertia_lateral : float
        Second moments for vertical and lateral bending (m^4), in [1e-10, 1e8].
    torsion_constant : float
        Saint-Venant torsion constant J (m^4), in [1e-10, 1e8].
    warping_constant : float
        Warping constant (m^6), in [0, 1e12].
    polar_inertia : float, optional
        Polar second moment about the centroid (m^4), in [1e-10, 1e8]; by default
        ``inertia_vertical + inertia_lateral``.
    shear_coefficient : float
        Timoshenko shear coefficient (-), in [0.1, 1.5].
    damping_ratio : float
        Modal damping ratio of every mode (-), in [0, 1).
    shear_centre_offset : float
        ``z_centroid - z_shear_centre`` (m), in [-100, 100].

    Raises
    ------
    ValueError
        A bad argument, named, with its allowed range and the value given.
    """

    __slots__ = ("_native",)

    _native: _native.Section

    def __init__(
        self,
        youngs_modulus: float,
        shear_modulus: float,
        density: float,
        area: float,
        inertia_vertical: float,
        inertia_lateral: float,
        torsion_constant: float,
        warping_constant: float = 0.0,
        polar_inertia: float | None = None,
        shear_coefficient: float = 5.0 / 6.0,
        damping_ratio: float = 0.0,
        shear_centre_offset: float = 0.0,
    ) -> None:
        real = _checks.real
        native = _native.Section(
            real(youngs_modulus, "youngs_modulus"),
            real(shear_modulus, "shear_modulus"),
            real(density, "density"),
            real(area, "area"),
            real(inertia_vertical, "inertia_vertical"),
            real(inertia_lateral, "inertia_lateral"),
            real(torsion_constant, "torsion_constant"),
            real(warping_constant, "warping_constant"),
            None if polar_inertia is None else real(polar_inertia, "polar_inertia"),
            real(shear_coefficient, "shear_coefficient"),
            real(damping_ratio, "damping_ratio"),
            real(shear_centre_offset, "shear_centre_offset"),
        )
        object.__setattr__(self, "_native", native)

    @classmethod
    def rectangle(
        cls,
        width: float,
        height: float,
        youngs_modulus: float,
        poisson: float,
        density: float,
        damping_ratio: float = 0.0,
    ) -> "Section":
        """Return a solid rectangle ``width`` (lateral, y) x ``height`` (vertical, z).

        ``G = E / (2 (1 + nu))``, ``I_v = b h^3 / 12``, ``I_l = h b^3 / 12``, Roark's torsion
        constant, no warping, shear coefficient 5/6.

        Parameters
        ----------
        width, height : float
            Sides (m), in [0.01, 100].
        youngs_modulus : float
            Young's modulus E (Pa), in [1e8, 1e12].
        poisson : float
            Poisson's ratio (-), in [0, 0.5).
        density : float
            Density (kg/m^3), in [100, 2e4].
        damping_ratio : float
            Modal damping ratio (-), in [0, 1).
        """
        real = _checks.real
        native = _native.Section.rectangle(
            real(width, "width"),
            real(height, "height"),
            real(youngs_modulus, "youngs_modulus"),
            real(poisson, "poisson"),
            real(density, "density"),
            real(damping_ratio, "damping_ratio"),
        )
        return cls._wrap(native)

    @classmethod
    def _wrap(cls, native: _native.Section) -> "Section":
        section = cls.__new__(cls)
        object.__setattr__(section, "_native", native)
        return section

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"Section is immutable: cannot set {name!r}")

    @property
    def youngs_modulus(self) -> float:
        """Young's modulus E (Pa)."""
        return self._native.youngs_modulus

    @property
    def shear_modulus(self) -> float:
        """Shear modulus G (Pa)."""
        return self._native.shear_modulus

    @property
    def density(self) -> float:
        """Density (kg/m^3)."""
        return self._native.density

    @property
    def area(self) -> float:
        """Area (m^2)."""
        return self._native.area

    @property
    def inertia_vertical(self) -> float:
        """Second moment for vertical bending (m^4)."""
        return self._native.inertia_vertical

    @property
    def inertia_lateral(self) -> float:
        """Second moment for lateral bending (m^4)."""
        return self._native.inertia_lateral

    @property
    def torsion_constant(self) -> float:
        """Saint-Venant torsion constant J (m^4)."""
        return self._native.torsion_constant

    @property
    def warping_constant(self) -> float:
        """Warping constant (m^6)."""
        return self._native.warping_constant

    @property
    def polar_inertia(self) -> float:
        """Polar second moment about the centroid (m^4)."""
        return self._native.polar_inertia

    @property
    def shear_coefficient(self) -> float:
        """Timoshenko shear coefficient (-)."""
        return self._native.shear_coefficient

    @property
    def damping_ratio(self) -> float:
        """Modal damping ratio (-)."""
        return self._native.damping_ratio

    @property
    def shear_centre_offset(self) -> float:
        """Shear-centre offset ``z_centroid - z_shear_centre`` (m)."""
        return self._native.shear_centre_offset

    def __repr__(self) -> str:
        return repr(self._native)


class Span:
    """A simply supported span solved by modal superposition, immutable.

    Parameters
    ----------
    length : float
        Span length (m), in [0.1, 1000].
    section : Section
        Material and cross-section.
    theory : {"timoshenko", "euler"}
        Beam theory of the bending modes.
    n_modes : int
        Modes per direction, an integer in [1, 200] (``monorail._native.Span.MAX_MODES``).

    Raises
    ------
    ValueError
        A bad argument, named, with its allowed range and the value given.
    """

    __slots__ = ("_native", "_section")

    _native: _native.Span
    _section: Section

    def __init__(
        self, length: float, section: Section, theory: str = "timoshenko", n_modes: int = 10
    ) -> None:
        if not isinstance(section, Section):
            raise ValueError(
                f"section: must be a monorail.beam.Section, got {type(section).__name__}"
            )
        native = _native.Span(
            _checks.real(length, "length"),
            section._native,
            _checks.text(theory, "theory", _THEORIES),
            # An int that fits the core's; its bound read from the core.
            _checks.integer(n_modes, "n_modes", 1, _native.Span.MAX_MODES),
        )
        object.__setattr__(self, "_native", native)
        object.__setattr__(self, "_section", section)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"Span is immutable: cannot set {name!r}")

    @property
    def length(self) -> float:
        """Span length (m)."""
        return self._native.length

    @property
    def section(self) -> Section:
        """The section."""
        return self._section

    @property
    def theory(self) -> str:
        """``"timoshenko"`` or ``"euler"``."""
        return self._native.theory

    @property
    def n_modes(self) -> int:
        """Modes per direction."""
        return self._native.n_modes

    @property
    def n_dof(self) -> int:
        """Modal coordinates in total."""
        return self._native.n_dof

    def frequencies(self, direction: str, spectrum: str = "bending") -> FloatArray:
        """Return the natural frequencies (Hz, ascending) of one direction.

        Parameters
        ----------
        direction : {"vertical", "lateral", "torsion", "longitudinal"}
            Which modes.
        spectrum : {"bending", "shear"}
            ``"shear"``: the Timoshenko upper spectrum (vertical and lateral of a Timoshenko
            span only).
        """
        return self._native.frequencies(
            _checks.text(direction, "direction", _DIRECTIONS),
            _checks.text(spectrum, "spectrum", _SPECTRA),
        )

    def __repr__(self) -> str:
        return repr(self._native)


class Girder:
    """A girder continuous over its inner supports, on bearings; immutable.

    Its modes are computed by finite elements (``docs/girders.md``).

    Parameters
    ----------
    spans : sequence of float
        Span lengths (m), 1 to 20 of them (``monorail._native.Girder.MAX_SPANS``), each in
        [0.1, 1000], in total at most 1000 m. One span: a simply supported span.
    section : Section
        Material and cross-section.
    theory : {"timoshenko", "euler"}
        Beam theory of the bending modes.
    n_modes : int
        Modes kept per direction, an integer in [1, 30] (``monorail._native.Girder.MAX_MODES``):
        ``n_modes`` vertical, ``2 * n_modes`` lateral-torsion and ``n_modes`` longitudinal.
    bearings : dict, optional
        The bearings, the same at every support: any of ``vertical_stiffness``,
        ``vertical_damping``, ``lateral_stiffness``, ``lateral_damping``,
        ``longitudinal_stiffness``, ``longitudinal_damping``, ``torsional_stiffness``,
        ``torsional_damping`` (N/m, N s/m; N m/rad, N m s/rad). A missing stiffness is rigid
        (``inf``), a missing damping 0. The longitudinal bearing holds the first support only.

    Raises
    ------
    ValueError
        A bad argument, named, with its allowed range and the value given.
    """

    __slots__ = ("_native", "_section")

    _native: _native.Girder
    _section: Section

    def __init__(
        self,
        spans: Any,
        section: Section,
        theory: str = "timoshenko",
        n_modes: int = 10,
        bearings: dict[str, float] | None = None,
    ) -> None:
        if not isinstance(section, Section):
            raise ValueError(
                f"section: must be a monorail.beam.Section, got {type(section).__name__}"
            )
        if isinstance(spans, str | bytes) or not hasattr(spans, "__len__"):
            raise ValueError(
                f"spans: must be a sequence of span lengths, got {_checks.echo(spans)}"
            )
        if isinstance(spans, _np.ndarray) and spans.ndim != 1:
            raise ValueError(f"spans: must be a 1-D sequence, got shape {spans.shape}")
        lengths = [_checks.real(length, f"spans[{i}]") for i, length in enumerate(spans)]
        if bearings is None:
            bearings = {}
        if not isinstance(bearings, dict):
            raise ValueError(
                f"bearings: must be a dict of the keys {', '.join(_BEARING_KEYS)}, "
                f"got {_checks.echo(bearings)}"
            )
        for key in bearings:
            if key not in _BEARING_KEYS:
                raise ValueError(
                    f"bearings: must have keys among {', '.join(_BEARING_KEYS)}, got {key!r}"
                )
        native = _native.Girder(
            lengths,
            section._native,
            _checks.text(theory, "theory", _THEORIES),
            _checks.integer(n_modes, "n_modes", 1, _native.Girder.MAX_MODES),
            {key: _checks.real(value, key) for key, value in bearings.items()},
        )
        object.__setattr__(self, "_native", native)
        object.__setattr__(self, "_section", section)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"Girder is immutable: cannot set {name!r}")

    @property
    def spans(self) -> list[float]:
        """Span lengths (m)."""
        return self._native.spans

    @property
    def length(self) -> float:
        """Total length (m)."""
        return self._native.length

    @property
    def section(self) -> Section:
        """The section."""
        return self._section

    @property
    def theory(self) -> str:
        """``"timoshenko"`` or ``"euler"``."""
        return self._native.theory

    @property
    def n_modes(self) -> int:
        """Modes kept per direction (the lateral-torsion family keeps twice as many)."""
        return self._native.n_modes

    @property
    def n_dof(self) -> int:
        """Modal coordinates in total, ``4 * n_modes``."""
        return self._native.n_dof

    @property
    def n_elements(self) -> int:
        """Finite elements along the girder."""
        return self._native.n_elements

    @property
    def bearings(self) -> dict[str, float]:
        """The bearings, every field (``inf``: rigid)."""
        return self._native.bearings

    def frequencies(self, direction: str, spectrum: str = "bending") -> FloatArray:
        """Return the natural frequencies (Hz, ascending) of one direction among the kept modes.

        The arguments are those of :meth:`Span.frequencies`. A lateral-torsion mode counts as
        ``"torsion"`` when the roll holds most of its kinetic energy, else as ``"lateral"``.
        """
        return self._native.frequencies(
            _checks.text(direction, "direction", _DIRECTIONS),
            _checks.text(spectrum, "spectrum", _SPECTRA),
        )

    def mode_shape(self, direction: str, mode: int, x: Any) -> FloatArray:
        """Return the mass-normalised shape of one mode at the stations ``x``.

        Parameters
        ----------
        direction : {"vertical", "lateral", "torsion", "longitudinal"}
            Which modes: the field returned is ``w``, ``v`` (shear centre), the roll ``phi``
            or ``u``.
        mode : int
            1-based, in the order of :meth:`frequencies` (bending spectrum).
        x : float or 1-D array of float
            Stations (m from the girder's start); off the girder the shape is 0.
        """
        stations = _checks.array(x, "x", ndim=None)
        if stations.ndim > 1:
            raise ValueError(f"x: must be a number or a 1-D array, got shape {stations.shape}")
        if isinstance(mode, bool | _np.bool_) or not isinstance(mode, int | _np.integer):
            raise ValueError(f"mode: must be an integer >= 1, got {_checks.echo(mode)}")
        shape = self._native.mode_shape(
            _checks.text(direction, "direction", _DIRECTIONS),
            int(mode),
            stations.ravel().tolist(),
        )
        return shape.reshape(stations.shape)

    def __repr__(self) -> str:
        return repr(self._native)


def _span(span: Any) -> _native.Span:
    """Return the core's span of ``span`` (a :class:`Span`)."""
    if isinstance(span, Span):
        return span._native
    if isinstance(span, _native.Span):
        return span
    raise ValueError(f"span: must be a monorail.beam.Span, got {type(span).__name__}")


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
        Magnitude of the force (N), in [1, 1e8].
    speed : float
        Speed of the force (m/s), in [0.1 km/h = 0.0278, 1000].
    dt : float
        Fixed time step (s), in [1e-7, 1] and at most 5e7 steps to ``t_end``; for ``"zhai"``
        below its stability limit, which is set by the highest mode kept (for Timoshenko
        spans the shear spectrum).
    integrator : {"zhai", "newmark", "generalized_alpha"}
        Explicit Zhai (psi = phi = 1/2), Newmark average acceleration, or generalized-alpha
        (rho_inf = 0.8).
    t_end : float, optional
        End time (s), in [1e-6, 1e4]; by default the time at which the force leaves the span.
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
    real = _checks.real
    out = _native.moving_force(
        _span(span),
        real(force, "force"),
        real(speed, "speed"),
        real(dt, "dt"),
        _checks.text(integrator, "integrator", _INTEGRATORS),
        None if t_end is None else real(t_end, "t_end"),
        _checks.text(direction, "direction", ("vertical", "lateral")),
    )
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
        Sprung mass (kg), in [1, 1e6].
    stiffness : float
        Spring stiffness (N/m), in [1e3, 1e10].
    speed : float
        Speed (m/s), in [0.1 km/h = 0.0278, 1000].
    dt : float
        Fixed time step (s), in [1e-7, 1] and at most 5e7 steps across the span; for
        ``"zhai"`` below its stability limit, set by the mass on its spring coupled to the
        span's modes (``sqrt(k / mass + k * n_modes / (rho A L / 2))``, held to
        ``2 / sqrt(1 + 2 share)`` with ``share`` the span's part: docs/integrators.md).
    damping : float
        Dashpot coefficient (N s/m), in [0, 1e9].
    integrator : {"zhai", "newmark", "generalized_alpha"}
        Time integrator.
    gravity : float
        Gravitational acceleration (m/s^2), in [0, 100]; the weight ``mass * gravity`` loads
        the beam.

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
    real = _checks.real
    out = _native.moving_sprung_mass(
        _span(span),
        real(mass, "mass"),
        real(stiffness, "stiffness"),
        real(speed, "speed"),
        real(dt, "dt"),
        real(damping, "damping"),
        _checks.text(integrator, "integrator", _INTEGRATORS),
        real(gravity, "gravity"),
    )
    return SprungMassResult(**out)


def zhai_critical_omega_h(damping_ratio: float, psi: float = 0.5, phi: float = 0.5) -> float:
    """Return the largest ``omega * dt`` for which Zhai's method is stable on one mode.

    Parameters
    ----------
    damping_ratio : float
        Damping ratio of the mode, in [0, 1).
    psi, phi : float
        Zhai's parameters, in [0.01, 1].

    Returns
    -------
    float
        The critical ``omega * dt`` (2 for an undamped mode with the default parameters).
    """
    return _native.zhai_critical_omega_h(
        _checks.real(damping_ratio, "damping_ratio"),
        _checks.real(psi, "psi"),
        _checks.real(phi, "phi"),
    )


def __dir__() -> list[str]:
    """Return the module's names for ``dir()``: the public API and underscored names only."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("_"))})
