"""Ride comfort and running safety indices, for simulated and measured data alike.

The kernels run in the Rust core (``monorail-eval``); this module gives them NumPy arrays in
and floats out. Definitions, defaults and their sources: ``docs/evaluation.md``.
"""

from typing import Literal

import numpy as _np
import numpy.typing as _npt

from monorail import _native

__all__ = [
    "acceleration_indices",
    "amplitude_spectrum",
    "dynamic_amplification",
    "iso2631_gain",
    "iso2631_weighted_rms",
    "lowpass",
    "sperling",
    "sperling_grade",
    "sperling_segments",
    "sperling_weighting",
    "tire_indices",
]

FloatArray = _npt.NDArray[_np.float64]
Direction = Literal["vertical", "lateral"]


def _array(x: _npt.ArrayLike, name: str) -> FloatArray:
    """Return ``x`` as a contiguous 1-D float array; refuse complex and multi-dimensional input.

    A record is one channel over time: a 2-D array would be flattened into one meaningless
    signal and a complex one would lose its imaginary part, so both are errors naming ``name``.
    """
    a = _np.asarray(x)
    if _np.iscomplexobj(a):
        raise ValueError(f"{name}: must be real, got a complex array")
    if a.ndim != 1:
        raise ValueError(f"{name}: must be a 1-D array, got shape {a.shape}")
    if a.dtype.kind not in "biuf":
        raise ValueError(f"{name}: must be numbers, got dtype {a.dtype}")
    return _np.ascontiguousarray(a, dtype=float)


def sperling_segments(
    acceleration: _npt.ArrayLike,
    sample_rate: float,
    direction: Direction,
    method: Literal["fft", "filter"] = "fft",
    segment: float = 5.0,
    band: tuple[float, float] = (0.5, 40.0),
    window: Literal["rectangular", "hann"] = "rectangular",
) -> FloatArray:
    """Return the Sperling index of every segment of a car-body acceleration.

    Parameters
    ----------
    acceleration : array_like
        Car-body acceleration (m/s^2), uniformly sampled.
    sample_rate : float
        Samples per second (Hz); the band must lie below half of it.
    direction : {"vertical", "lateral"}
        Selects the frequency weighting ``F(f)``.
    method : {"fft", "filter"}
        ``"fft"``: the amplitude spectrum's lines in the band, ``W = (sum W_i^10)^(1/10)``
        with ``W_i = 3.57 (A_i^3 F(f_i) / f_i)^0.1``; ``"filter"``: ``W = 4.42 a_w^0.3``
        with the weighted RMS ``a_w``.
    segment : float
        Segment length (s), non-overlapping (GB/T 5599-2019: 5 s). A signal shorter than one
        segment is one segment.
    band : (float, float)
        Frequency band (Hz).
    window : {"rectangular", "hann"}
        Spectral window of the FFT method (amplitude-corrected).

    Returns
    -------
    ndarray
        One index per segment.
    """
    args = (sample_rate, direction, method, segment, band[0], band[1], window)
    _, segments, _ = _native.sperling(_array(acceleration, "acceleration"), *args)
    return _np.asarray(segments)


def sperling(
    acceleration: _npt.ArrayLike,
    sample_rate: float,
    direction: Direction,
    method: Literal["fft", "filter"] = "fft",
    segment: float = 5.0,
    band: tuple[float, float] = (0.5, 40.0),
    window: Literal["rectangular", "hann"] = "rectangular",
) -> float:
    """Return the Sperling index: the maximum over segments (see :func:`sperling_segments`)."""
    segs = sperling_segments(acceleration, sample_rate, direction, method, segment, band, window)
    return float(segs.max())


def sperling_grade(index: float) -> str:
    """Return the grade of a Sperling index.

    Excellent (< 2.5), good (< 2.75), qualified (<= 3.0) or failed.
    """
    return _native.sperling_grade(float(index))


def sperling_weighting(direction: Direction, frequency: _npt.ArrayLike) -> FloatArray:
    """Return the Sperling frequency weighting ``F(f)`` at ``frequency`` (Hz)."""
    f = _np.asarray(frequency, dtype=float)
    return _native.sperling_weighting(direction, f.ravel().tolist()).reshape(f.shape)


def iso2631_weighted_rms(
    acceleration: _npt.ArrayLike, sample_rate: float, weighting: Literal["Wk", "Wd"]
) -> float:
    """Return the ISO 2631-1 frequency-weighted RMS acceleration (m/s^2).

    ``"Wk"`` for vertical, ``"Wd"`` for horizontal acceleration; the mean is removed first.
    """
    return float(
        _native.iso2631_weighted_rms(_array(acceleration, "acceleration"), sample_rate, weighting)
    )


def iso2631_gain(weighting: Literal["Wk", "Wd"], frequency: _npt.ArrayLike) -> FloatArray:
    """Return ``|W(f)|`` of an ISO 2631-1 weighting at ``frequency`` (Hz)."""
    f = _np.asarray(frequency, dtype=float)
    return _native.iso2631_gain(weighting, f.ravel().tolist()).reshape(f.shape)


def lowpass(signal: _npt.ArrayLike, sample_rate: float, cutoff: float) -> FloatArray:
    """Return ``signal`` low-passed without phase shift at ``cutoff`` (Hz).

    The magnitude of an 8th-order Butterworth (a 4th-order one run forwards and backwards),
    applied to the spectrum of the signal extended by its mirror image; the first and last
    ``2 / cutoff`` seconds carry end effects.
    """
    return _native.lowpass(_array(signal, "signal"), sample_rate, cutoff)


def amplitude_spectrum(
    signal: _npt.ArrayLike,
    sample_rate: float,
    window: Literal["rectangular", "hann"] = "rectangular",
) -> tuple[FloatArray, FloatArray]:
    """Return the single-sided amplitude spectrum ``(f in Hz, peak amplitude)``, mean removed."""
    return _native.amplitude_spectrum(_array(signal, "signal"), sample_rate, window)


def tire_indices(force: _npt.ArrayLike, static_force: float) -> dict[str, float]:
    """Return the indices of a tire's radial force record.

    ``max`` and ``min`` (N), ``dynamic_load_factor`` (max / static) and ``unloading``
    ((static - min) / static).
    """
    mx, mn, dlf, unl = _native.tire_indices(_array(force, "force"), static_force)
    return {"max": mx, "min": mn, "dynamic_load_factor": dlf, "unloading": unl}


def acceleration_indices(
    acceleration: _npt.ArrayLike, sample_rate: float, cutoff: float | None = None
) -> tuple[float, float]:
    """Return the peak magnitude and RMS of an acceleration, optionally low-passed first."""
    return _native.acceleration_indices(_array(acceleration, "acceleration"), sample_rate, cutoff)


def dynamic_amplification(response: _npt.ArrayLike, reference: _npt.ArrayLike) -> float | None:
    """Return ``max(response) / max(reference)``; None when the reference never exceeds 0."""
    return _native.dynamic_amplification(
        _array(response, "response"), _array(reference, "reference")
    )


def __dir__() -> list[str]:
    """Return the module's names for ``dir()``: the public API and underscored names only."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("_"))})
