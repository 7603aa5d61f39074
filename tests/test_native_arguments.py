"""The extension's own refusals, below the Python layer's checks: counts out of range are
refused (never clamped to 0 or wrapped), and names are parsed by the core with its message:
``<argument>: must be <range>, got <value>`` as one ``ValueError``.
"""

from __future__ import annotations

import numpy as np
import pytest

from monorail import _native

SIGNAL = np.sin(2 * np.pi * 2.0 * np.arange(2000) / 200.0)


def rectangle() -> _native.Section:
    return _native.Section.rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0)


@pytest.mark.parametrize("harmonics", [-1, -2000, -(2**63)])
def test_a_negative_harmonics_count_is_refused_not_taken_as_zero(harmonics: int) -> None:
    psd = _native.Psd.preset("running")
    with pytest.raises(ValueError) as info:
        _native.irregularity(psd, 100.0, 0.05, 1, harmonics=harmonics)
    assert str(info.value) == f"harmonics: must be in [1, 1000000], got {harmonics}"


def test_zero_harmonics_is_refused_with_the_same_range() -> None:
    psd = _native.Psd.preset("running")
    with pytest.raises(ValueError, match=r"^harmonics: must be in \[1, 1000000\], got 0$"):
        _native.irregularity(psd, 100.0, 0.05, 1, harmonics=0)


def test_a_negative_mode_count_is_refused() -> None:
    with pytest.raises(ValueError, match=r"^n_modes: must be an integer in \[1, 200\], got -1$"):
        _native.Span(22.0, rectangle(), "euler", -1)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: _native.sperling(SIGNAL, 200.0, "roll", "fft", 5.0, 0.5, 40.0, "hann"),
            'direction: must be one of "vertical", "lateral", got "roll"',
        ),
        (
            lambda: _native.sperling(SIGNAL, 200.0, "vertical", "rms", 5.0, 0.5, 40.0, "hann"),
            'method: must be one of "fft", "filter", got "rms"',
        ),
        (
            lambda: _native.amplitude_spectrum(SIGNAL, 200.0, "hamming"),
            'window: must be one of "rectangular", "hann", got "hamming"',
        ),
        (
            lambda: _native.iso2631_weighted_rms(SIGNAL, 200.0, "Wb"),
            'weighting: must be one of "Wk", "Wd", got "Wb"',
        ),
        (
            lambda: _native.Span(22.0, rectangle(), "rayleigh", 3),
            'theory: must be one of "timoshenko", "euler", got "rayleigh"',
        ),
        (
            lambda: _native.Span(22.0, rectangle(), "euler", 3).frequencies("axial"),
            'direction: must be one of "vertical", "lateral", "torsion", "longitudinal", '
            'got "axial"',
        ),
        (
            lambda: _native.Span(22.0, rectangle(), "euler", 3).frequencies("vertical", "x"),
            'spectrum: must be one of "bending", "shear", got "x"',
        ),
        (
            lambda: _native.preset_text("bogie", "x"),
            'kind: must be one of "train", "beam", got "bogie"',
        ),
        (
            lambda: _native.zhai_critical_omega_h(1.0),
            "damping_ratio: must be finite and >= 0, in [0, 1), got 1.0",
        ),
    ],
)
def test_an_unknown_name_or_value_is_refused_with_the_core_message(call, message: str) -> None:
    with pytest.raises(ValueError) as info:
        call()
    assert str(info.value) == message
