"""Track tools: irregularity spectra and profiles, and the spatial alignment.

- :func:`psd` -- a one-sided PSD by name (``"running"``, ``"guide"``, ``"stabilizing"`` from
  the paper's Table 1, read in cm^2/(rad/m) over 0.5-100 m wavelengths; ``"fra6-vertical"``,
  ``"fra6-lateral"``), or :func:`psd_table` for a user table. Callable on Omega (rad/m),
  returning G in m^2/(rad/m); ``.band`` gives its band.
- :func:`irregularity` -- a seeded random profile ``(s, r)`` in metres by harmonic
  superposition; the same seed gives bitwise the same profile.
- :class:`Alignment` -- plan and profile of a line: ``curvature(s)``, ``cant(s)``,
  ``elevation(s)``, ``grade(s)``, ``plan(s)``, ``points()``; :meth:`Alignment.compound` builds
  the paper's curve-plus-grade case.
"""

import numpy as _np
import numpy.typing as _npt

from monorail import _native

__all__ = ["Alignment", "Psd", "irregularity", "psd", "psd_table"]

FloatArray = _npt.NDArray[_np.float64]

#: Farthest station an alignment is evaluated at (m).
_MAX_STATION = 1e7


def _real(x: _npt.ArrayLike, name: str) -> _npt.NDArray[_np.float64]:
    """Return ``x`` as a float array; refuse complex values and NaN."""
    a = _np.asarray(x)
    if _np.iscomplexobj(a):
        raise ValueError(f"{name}: must be real, got a complex array")
    try:
        a = a.astype(float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be numbers, got dtype {a.dtype}") from None
    if _np.isnan(a).any():
        i = int(_np.flatnonzero(_np.isnan(a.ravel()))[0])
        raise ValueError(f"{name}: must not be NaN, got NaN at index {i}")
    return a


class Psd:
    """A one-sided irregularity PSD, SI: ``G(Omega)`` in m^2/(rad/m), Omega in rad/m."""

    __slots__ = ("_native",)

    def __init__(self, native: _native.Psd) -> None:
        self._native = native

    @property
    def band(self) -> tuple[float, float]:
        """The band ``(Omega_l, Omega_u)`` in rad/m; G is 0 outside it."""
        return self._native.band

    @property
    def name(self) -> str:
        """The preset name, or ``"table"``."""
        return self._native.name

    def __call__(self, omega: _npt.ArrayLike) -> FloatArray | float:
        """Evaluate G at ``omega`` (rad/m): array in, array out; scalar in, float out."""
        w = _real(omega, "omega")
        g = self._native.evaluate(_np.atleast_1d(w).ravel().tolist())
        return float(g[0]) if w.ndim == 0 else g.reshape(w.shape)

    def __repr__(self) -> str:
        return repr(self._native)


def psd(
    name: str,
    wavelength_min: float = 0.5,
    wavelength_max: float = 100.0,
    unit: str = "cm2",
    two_sided: bool = False,
) -> Psd:
    """Return a PSD preset by name (see the module docs).

    Parameters
    ----------
    name : str
        ``"running"``, ``"guide"``, ``"stabilizing"`` (paper Table 1), ``"fra6-vertical"``,
        ``"fra6-lateral"`` (FRA class 6).
    wavelength_min, wavelength_max : float
        The band as wavelengths (m), ``0 < min < max``.
    unit : str
        The unit the preset's numbers are read in: ``"cm2"`` (cm^2/(rad/m), the reading of
        Table 1 that docs/parameters.md explains) or ``"m2"`` (m^2/(rad/m)).
    two_sided : bool
        Read the numbers as a two-sided PSD (the one-sided one returned is twice as large).
    """
    return Psd(_native.Psd.preset(name, wavelength_min, wavelength_max, unit, two_sided))


def psd_table(omega: _npt.ArrayLike, values: _npt.ArrayLike) -> Psd:
    """Return a user PSD from a table (Omega in rad/m, G in m^2/(rad/m)), log-log interpolated."""
    w = _np.asarray(omega, dtype=float).tolist()
    g = _np.asarray(values, dtype=float).tolist()
    return Psd(_native.Psd.table(w, g))


def irregularity(
    spectrum: str | Psd,
    length: float,
    dx: float,
    seed: int,
    harmonics: int = 2000,
    jitter: bool = True,
    scale: float = 1.0,
) -> tuple[FloatArray, FloatArray]:
    """Synthesize a random profile by harmonic superposition.

    Parameters
    ----------
    spectrum : str or Psd
        A preset name or a :class:`Psd`.
    length : float
        Profile length (m), > 0.
    dx : float
        Grid step (m), at most ``pi / Omega_u`` (two samples per shortest wavelength).
    seed : int
        Seed (>= 0) of the ChaCha8 generator drawing phases and frequency jitter.
    harmonics : int
        Number of harmonics over the band.
    jitter : bool
        Place each harmonic at a random frequency within its bin (no periodicity).
    scale : float
        Factor on the profile (>= 0).

    Returns
    -------
    (s, r) : tuple of ndarray
        Stations and profile values, metres.
    """
    p = spectrum if isinstance(spectrum, Psd) else psd(spectrum)
    if not isinstance(seed, int | _np.integer) or seed < 0:
        raise ValueError(f"seed: must be an integer >= 0, got {seed!r}")
    return _native.irregularity(p._native, length, dx, int(seed), harmonics, jitter, scale)


class Alignment:
    """A spatial alignment: plan (curvature, cant, coordinates) and profile (elevation, grade).

    Stations ``s`` are arc lengths (m) along the running-surface centreline; curvature > 0 for a
    left-hand curve; cant < 0 on a left-hand curve (outer side raised); grade is rise over run.
    """

    __slots__ = ("_native",)

    def __init__(self, native: _native.Alignment) -> None:
        self._native = native

    @classmethod
    def compound(
        cls,
        radius: float = 100.0,
        transition_length: float = 30.0,
        arc_length: float = 60.0,
        lead_tangent: float = 60.0,
        exit_tangent: float = 60.0,
        grade_before: float = 0.0,
        grade_after: float = 0.06,
        offset_d: float = 0.0,
        vertical_radius: float | None = 1000.0,
        allow_sharp: bool = False,
        cant: float | None = None,
        design_speed_kmh: float = 40.0,
        smooth_cant_ramp: bool = False,
        gravity: float = 9.81,
    ) -> "Alignment":
        """Build the paper's compound case (Section 3.4).

        A curve of signed ``radius`` (m, > 0 left) with clothoid transitions, and a
        slope-changing point at ``D = offset_d`` from the straight-slowing point ZH (the
        paper's sign: D < 0 when the slope-changing point lies after ZH). ``cant=None`` gives
        the balance cant at ``design_speed_kmh``, capped at 12 % superelevation.
        """
        return cls(
            _native.Alignment.compound(
                radius,
                transition_length,
                arc_length,
                lead_tangent,
                exit_tangent,
                grade_before,
                grade_after,
                offset_d,
                vertical_radius,
                allow_sharp,
                cant,
                design_speed_kmh / 3.6,
                smooth_cant_ramp,
                gravity,
            )
        )

    @staticmethod
    def _stations(s: _npt.ArrayLike) -> tuple[list[float], tuple[int, ...]]:
        """Return stations as a list and their shape; refuse NaN, infinities and far stations.

        A station has a meaning only on the line: NaN has none, and beyond 1e7 m from its
        start (a hundred times the longest alignment) none either.
        """
        a = _real(s, "s")
        if not (_np.abs(a) <= _MAX_STATION).all():
            bad = a.ravel()[~(_np.abs(a.ravel()) <= _MAX_STATION)][0]
            raise ValueError(f"s: must be stations within +-1e7 m, got {bad}")
        return _np.atleast_1d(a).ravel().tolist(), a.shape

    @staticmethod
    def _out(values: FloatArray, shape: tuple[int, ...]) -> FloatArray | float:
        return float(values[0]) if shape == () else values.reshape(shape)

    def curvature(self, s: _npt.ArrayLike) -> FloatArray | float:
        """Horizontal curvature (1/m) at stations ``s`` (scalar in, float out)."""
        v, shape = self._stations(s)
        return self._out(self._native.curvature(v), shape)

    def cant(self, s: _npt.ArrayLike) -> FloatArray | float:
        """Cant (rad) at stations ``s`` (scalar in, float out)."""
        v, shape = self._stations(s)
        return self._out(self._native.cant(v), shape)

    def elevation(self, s: _npt.ArrayLike) -> FloatArray | float:
        """Elevation (m) of the running surface at stations ``s`` (scalar in, float out)."""
        v, shape = self._stations(s)
        return self._out(self._native.elevation(v), shape)

    def grade(self, s: _npt.ArrayLike) -> FloatArray | float:
        """Grade (rise over run) at stations ``s`` (scalar in, float out)."""
        v, shape = self._stations(s)
        return self._out(self._native.grade(v), shape)

    def plan(self, s: _npt.ArrayLike) -> FloatArray:
        """Plan coordinates, shape ``(..., 3)``: x (m), y (m), heading (rad)."""
        v, shape = self._stations(s)
        return self._native.plan(v).reshape((*shape, 3))

    def points(self) -> dict[str, float]:
        """Named stations (m): ZH, HY, YH, HZ and the slope-changing point SCP."""
        return dict(self._native.points())


def __dir__() -> list[str]:
    """Return the module's names for ``dir()``: the public API and underscored names only."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("_"))})
