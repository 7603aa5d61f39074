"""Track tools: irregularity spectra and profiles, and the spatial alignment.

- :func:`psd` -- a one-sided PSD by name (``"running"``, ``"guide"``, ``"stabilizing"`` from
  the paper's Table 1, read in cm^2/(rad/m) over 0.5-100 m wavelengths; ``"fra6-vertical"``,
  ``"fra6-lateral"``), or :func:`psd_table` for a user table. Callable on Omega (rad/m),
  returning G in m^2/(rad/m); ``.band`` gives its band.
- :func:`irregularity` -- a seeded random profile ``(s, r)`` in metres by harmonic
  superposition; the same seed gives bitwise the same profile.
- :func:`export_profiles` -- a scenario's irregularity profiles, as its run reads them, in
  the CSV format its ``irregularity.<surface>.file`` reads (docs/profiles.md).
- :func:`psd_estimate` -- the one-sided PSD of a profile (Welch), in the convention of
  :class:`Psd`.
- :class:`Alignment` -- plan and profile of a line: ``curvature(s)``, ``cant(s)``,
  ``elevation(s)``, ``grade(s)``, ``plan(s)``, ``points()``; :meth:`Alignment.compound` builds
  the paper's curve-plus-grade case.
"""

import os as _os
import stat as _stat
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, overload

import numpy as _np
import numpy.typing as _npt

from monorail import _checks, _native

if TYPE_CHECKING:
    from monorail.scenario import Scenario

__all__ = [
    "Alignment",
    "Psd",
    "export_profiles",
    "irregularity",
    "psd",
    "psd_estimate",
    "psd_table",
]

FloatArray = _npt.NDArray[_np.float64]


# The physical ranges of the synthesis and the spectra (profile length, grid step, scale,
# band, harmonics) are the core's (monorail-track's irregularity): it checks them and words
# the messages. Here only types, and integers that fit.
#: Seeds of the ChaCha8 generator: every unsigned 64-bit integer.
_MAX_SEED = 2**64 - 1
#: The PSD presets by name.
_PRESETS = ("running", "guide", "stabilizing", "fra6-vertical", "fra6-lateral")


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

    @overload
    def __call__(self, omega: float) -> float: ...
    @overload
    def __call__(self, omega: _npt.ArrayLike) -> FloatArray: ...
    def __call__(self, omega: _npt.ArrayLike) -> FloatArray | float:
        """Evaluate G (m^2/(rad/m)) at ``omega``: array in, array out; scalar in, float out.

        ``omega`` is the spatial angular frequency in rad/m (``2 pi`` over the wavelength, not
        cycles per metre): finite and >= 0; G is 0 outside :attr:`band`.
        """
        return _checks.elementwise(self._native.evaluate, omega, "omega", unit="rad/m")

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
        The band as wavelengths (m), in [0.01, 1e4], ``min < max``.
    unit : str
        The unit the preset's numbers are read in: ``"cm2"`` (cm^2/(rad/m), the reading of
        Table 1 that docs/parameters.md explains) or ``"m2"`` (m^2/(rad/m)).
    two_sided : bool
        Read the numbers as a two-sided PSD (the one-sided one returned is twice as large).
    """
    return Psd(
        _native.Psd.preset(
            _checks.text(name, "psd", _PRESETS),
            _checks.real(wavelength_min, "wavelength_min"),
            _checks.real(wavelength_max, "wavelength_max"),
            _checks.text(unit, "unit", ("cm2", "m2")),
            _checks.boolean(two_sided, "two_sided"),
        )
    )


def psd_table(omega: _npt.ArrayLike, values: _npt.ArrayLike) -> Psd:
    """Return a user PSD from a table, log-log interpolated.

    Parameters
    ----------
    omega : array_like
        Spatial angular frequencies (rad/m): 1-D, finite, > 0 and strictly increasing, at
        least 2 rows; the table's first and last rows are its band.
    values : array_like
        G at each ``omega`` (m^2/(rad/m)): 1-D, finite and > 0, as many rows as ``omega``.
    """
    w = _checks.array(omega, "omega").tolist()
    g = _checks.array(values, "values").tolist()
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
        Profile length (m), in [0.01, 1e6].
    dx : float
        Grid step (m), >= 1e-4 and at most ``pi / Omega_u`` (two samples per shortest
        wavelength); at most 5e7 samples over ``length``.
    seed : int
        Seed of the ChaCha8 generator drawing phases and frequency jitter, an integer in
        [0, 2^64 - 1].
    harmonics : int
        Number of harmonics over the band, an integer in [1, 1000000] (and harmonics times
        samples at most 1e10).
    jitter : bool
        Place each harmonic at a random frequency within its bin (no periodicity).
    scale : float
        Factor on the profile, in [0, 100].

    Returns
    -------
    (s, r) : tuple of ndarray
        Stations and profile values, metres.
    """
    if isinstance(spectrum, Psd):
        p = spectrum
    elif isinstance(spectrum, str):
        p = psd(spectrum)
    else:
        raise ValueError(
            f"spectrum: must be a preset name or a monorail.track.Psd, got {_checks.echo(spectrum)}"
        )
    return _native.irregularity(
        p._native,
        _checks.real(length, "length"),
        _checks.real(dx, "dx"),
        _checks.integer(seed, "seed", 0, _MAX_SEED),
        # An int that fits the core's; its bound read from the core.
        _checks.integer(harmonics, "harmonics", 1, _native.MAX_HARMONICS),
        _checks.boolean(jitter, "jitter"),
        _checks.real(scale, "scale"),
    )


#: The variables of a profile file, as the core names its columns.
_PROFILE_COLUMNS = ("station", "left", "right")


def _netcdf_columns(path: str) -> list[tuple[str, str | None, list[float]]]:
    """Return the profile variables of a NetCDF file as ``(name, units, values)`` columns.

    The core checks them (units, lengths, finite values, increasing stations) as it checks a
    CSV file's columns; here only what reading needs: a regular file, HDF5-based NetCDF (as
    :mod:`h5netcdf` reads it) and 1-D variables. A ``ValueError`` says why without the path,
    which the core's message names.
    """
    try:
        info = _os.stat(path)
    except OSError as err:
        raise ValueError(f"cannot be read ({err.strerror})") from None
    if not _stat.S_ISREG(info.st_mode):
        raise ValueError("not a regular file")
    try:
        import h5netcdf
    except ImportError:  # pragma: no cover - a dependency of the package
        raise ValueError("reading NetCDF needs h5netcdf (pip install h5netcdf)") from None
    columns = []
    try:
        with h5netcdf.File(path, "r") as f:
            for name in _PROFILE_COLUMNS:
                if name not in f.variables:
                    continue
                v = f.variables[name]
                if v.ndim != 1:
                    raise ValueError(f"variable {name} must be 1-D, got shape {v.shape}")
                units = v.attrs.get("units")
                if isinstance(units, bytes):
                    units = units.decode("utf-8", "replace")
                values = _np.asarray(v[...], dtype=float).tolist()
                columns.append((name, None if units is None else str(units), values))
    except OSError as err:
        raise ValueError(f"cannot be read as NetCDF ({' '.join(str(err).split())[:80]})") from None
    return columns


def export_profiles(scenario: "Scenario", directory: str | _os.PathLike[str]) -> dict[str, Path]:
    """Write a scenario's irregularity profiles as CSV files its ``file`` entries read.

    Every surface with a profile (synthesized from ``irregularity.seed``, or read from a
    file) is written on the run's own grid, as the run reads it: ``running.csv``,
    ``guide.csv``, ``stabilizing.csv`` with columns ``station_m,left_m,right_m``, each side's
    outward displacement in metres at full precision (the taper and ``scale`` already in the
    values). A scenario whose surfaces name these files (``scale`` 1, docs/profiles.md) runs
    the same track.

    Parameters
    ----------
    scenario : Scenario
        The scenario whose realization is written.
    directory : str or os.PathLike
        Where the files go (created if missing); files of the same names are replaced, each
        atomically.

    Returns
    -------
    dict of str to Path
        The file written for each surface, by surface name.
    """
    from monorail._files import atomic_write
    from monorail.scenario import Scenario

    if not isinstance(scenario, Scenario):
        raise ValueError(f"scenario: must be a monorail.Scenario, got {_checks.echo(scenario)}")
    samples = _native.irregularity_samples(scenario._valid)
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    written = {}
    for name, (station, left, right) in samples.items():
        path = out / f"{name}.csv"
        atomic_write(path, partial(_write_profile, station, left, right))
        written[name] = path
    return written


def _write_profile(station: FloatArray, left: FloatArray, right: FloatArray, tmp: Path) -> None:
    """Write one profile to ``tmp`` in the CSV format the core reads (at full precision)."""
    _native.write_profile_csv(str(tmp), station, left, right)


def psd_estimate(
    station: _npt.ArrayLike,
    profile: _npt.ArrayLike,
    segment_length: float | None = None,
    window: str = "hann",
) -> tuple[FloatArray, FloatArray]:
    """Estimate a profile's one-sided PSD by Welch's method.

    The convention of :class:`Psd` and :func:`psd`: ``Omega`` in rad/m (``2 pi`` over the
    wavelength) and ``G(Omega)`` in m^2/(rad/m), so that the profile's variance is the
    integral of ``G`` over ``Omega``. Segments of ``segment_length`` overlap by half, each
    tapered by ``window`` and its mean removed (:func:`scipy.signal.welch`).

    Parameters
    ----------
    station : array_like
        Stations (m): 1-D, uniformly spaced and increasing (resample an irregular survey
        first, e.g. with :func:`numpy.interp`), at least 64 samples.
    profile : array_like
        The profile (m) at each station.
    segment_length : float, optional
        Length of one Welch segment (m), from 8 samples to the profile's length. The
        resolution in Omega is ``2 pi / segment_length``; the relative standard deviation of
        each estimate is about ``1 / sqrt(K)`` for ``K`` segments. Default: an eighth of the
        profile (some 15 half-overlapping segments).
    window : str
        The window of each segment, a name :func:`scipy.signal.get_window` takes.

    Returns
    -------
    (omega, G) : tuple of ndarray
        Spatial angular frequency (rad/m) from 0 to the Nyquist ``pi / dx``, and the
        one-sided PSD (m^2/(rad/m)).
    """
    from scipy import signal

    # 64 samples: the default eighth is a segment of at least 8.
    s = _checks.array(station, "station", unit="m", min_size=64)
    r = _checks.array(profile, "profile", unit="m")
    if r.size != s.size:
        raise ValueError(f"profile: must have as many samples as station ({s.size}), got {r.size}")
    dx = (s[-1] - s[0]) / (s.size - 1)
    steps = _np.diff(s)
    # Uniform to the rounding of stations written as start + j dx.
    if not (dx > 0 and _np.all(_np.abs(steps - dx) <= 1e-6 * dx)):
        worst = int(_np.argmax(_np.abs(steps - dx)))
        raise ValueError(
            f"station: must be uniformly spaced and increasing, got a step of {steps[worst]} m "
            f"at index {worst + 1} against the mean {dx} m (resample first, e.g. numpy.interp)"
        )
    length = dx * (s.size - 1)
    if segment_length is None:
        nperseg = s.size // 8
    else:
        seg = _checks.real(segment_length, "segment_length")
        if not (8 * dx <= seg <= length + 0.5 * dx):
            raise ValueError(
                f"segment_length: must be in [{8 * dx}, {length}] (m: 8 samples to the "
                f"profile's length), got {seg}"
            )
        nperseg = int(round(seg / dx))
    f, g = signal.welch(
        r,
        fs=1.0 / dx,
        window=_checks.text(window, "window", ("hann",)),
        nperseg=nperseg,
        noverlap=nperseg // 2,
        detrend="constant",
        scaling="density",
        return_onesided=True,
    )
    # Per cycle/m to per rad/m: Omega = 2 pi f and G dOmega = S df.
    return 2.0 * _np.pi * f, g / (2.0 * _np.pi)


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
        exit_tangent: float = 40.0,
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
        the balance cant at ``design_speed_kmh``, capped at 12 % superelevation. ``cant`` is
        in radians in :meth:`cant`'s convention (a roll about the forward tangent: < 0 raises
        the outer side of a left-hand curve), not the scenario's ``cant_percent``. The
        defaults are the scenario's ``[alignment]`` defaults.

        Ranges (as the scenario's ``[alignment]``): ``|radius| >= 10`` m; the four lengths in
        [0.01, 1e5] m; grades ``|G| <= 0.10``; ``offset_d`` in [-1e5, 1e5] m;
        ``vertical_radius`` None (a sharp change, with ``allow_sharp``) or in [10, 1e6] m;
        ``|cant| <= 0.2`` rad; ``design_speed_kmh`` in [0.1, 200]; ``gravity`` in (0, 100]
        m/s^2. Every bad argument raises :class:`ValueError` naming it.
        """
        real = _checks.real
        # Types only: the core checks every range, naming the argument as the scenario does,
        # and converts the design speed from km/h.
        return cls(
            _native.Alignment.compound(
                real(radius, "alignment.radius"),
                real(transition_length, "alignment.transition_length"),
                real(arc_length, "alignment.arc_length"),
                real(lead_tangent, "alignment.lead_tangent"),
                real(exit_tangent, "alignment.exit_tangent"),
                real(grade_before, "alignment.grade_before"),
                real(grade_after, "alignment.grade_after"),
                real(offset_d, "alignment.offset_d"),
                None
                if vertical_radius is None
                else real(vertical_radius, "alignment.vertical_radius"),
                _checks.boolean(allow_sharp, "alignment.allow_sharp"),
                None if cant is None else real(cant, "alignment.cant"),
                real(design_speed_kmh, "alignment.design_speed_kmh"),
                _checks.boolean(smooth_cant_ramp, "alignment.smooth_cant_ramp"),
                real(gravity, "gravity"),
            )
        )

    @staticmethod
    def _stations(s: _npt.ArrayLike) -> tuple[list[float], tuple[int, ...]]:
        """Return stations as a list and their shape (real numbers, any shape).

        The core refuses NaN, infinities and stations beyond 1e7 m of the line's start.
        """
        a = _checks.array(s, "s", ndim=None)
        return _np.atleast_1d(a).ravel().tolist(), a.shape

    @staticmethod
    def _out(values: FloatArray, shape: tuple[int, ...]) -> FloatArray | float:
        return float(values[0]) if shape == () else values.reshape(shape)

    def curvature(self, s: _npt.ArrayLike) -> FloatArray | float:
        """Horizontal curvature (1/m) at stations ``s`` (scalar in, float out)."""
        v, shape = self._stations(s)
        return self._out(self._native.curvature(v), shape)

    def cant(self, s: _npt.ArrayLike) -> FloatArray | float:
        """Cant (rad) at stations ``s`` (scalar in, float out).

        The cant is the section's roll about the forward tangent, right-handed (x forward,
        y left, z up): ``cant < 0`` raises the right side, the outer side of a left-hand curve
        (``radius > 0``). The scenario's ``cant_percent`` is the superelevation instead
        (``> 0`` raises the outer side whatever the hand), as the plots show it;
        :func:`monorail.plot.superelevation` converts this cant to it.
        """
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
