"""Irregularity spectra and profiles, and the alignment, from Python.

References computed here: SciPy's Welch estimate (Hann, 50 % overlap) of synthesized
profiles against the PSD in band averages; the PSD's integral; the compound geometry.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import welch

import monorail
from monorail import track


def test_psd_presets_are_si_and_know_their_band() -> None:
    p = track.psd("running")
    lo, hi = p.band
    assert lo == pytest.approx(2 * np.pi / 100) and hi == pytest.approx(2 * np.pi / 0.5)
    # 0.0005 / (1 + 0.35^3) cm^2/(rad/m) at Omega = 1, times 1e-4 m^2/cm^2.
    assert p(1.0)[0] == pytest.approx(1e-4 * 0.0005 / (1 + 0.35**3), rel=1e-14)
    assert p(20.0)[0] == 0.0
    with pytest.raises(ValueError, match="psd: must be one of"):
        track.psd("nowhere")


@pytest.mark.parametrize("name", ["running", "guide", "stabilizing", "fra6-vertical"])
def test_welch_estimate_matches_the_psd_in_band_averages(name: str) -> None:
    # Average over 8 seeds of a 2 km profile: Welch (Hann, 50 % overlap, 200 m segments) in
    # cycles/m is converted to rad/m (G_rad = G_cyc / (2 pi)) and averaged over octave bands;
    # NUMERICS.md expects +-10 %: 8 x ~19 segments give ~3 % scatter per band, the Hann
    # window's leakage stays below 5 % away from the band edges.
    p = track.psd(name)
    dx = 0.05
    ratios = []
    for seed in range(8):
        s, r = track.irregularity(p, 2000.0, dx, seed)
        f, g = welch(r, fs=1 / dx, window="hann", nperseg=4000, noverlap=2000)
        omega, g_rad = 2 * np.pi * f, g / (2 * np.pi)
        ratios.append((omega, g_rad))
    omega = ratios[0][0]
    g_mean = np.mean([g for _, g in ratios], axis=0)
    lo, hi = p.band
    edges = np.geomspace(2 * lo, hi / 2, 6)
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        band = (omega >= a) & (omega < b)
        est = np.mean(g_mean[band])
        ref = np.mean(p(omega[band]))
        assert abs(est / ref - 1) < 0.10, (name, a, b, est / ref)


def test_same_seed_same_profile_different_seed_different() -> None:
    a = track.irregularity("guide", 300.0, 0.05, 5)
    b = track.irregularity("guide", 300.0, 0.05, 5)
    c = track.irregularity("guide", 300.0, 0.05, 6)
    assert np.array_equal(a[1], b[1])
    assert not np.allclose(a[1], c[1])
    with pytest.raises(ValueError, match="seed"):
        track.irregularity("guide", 300.0, 0.05, -1)
    with pytest.raises(ValueError, match="dx: must be <="):
        track.irregularity("guide", 300.0, 0.5, 1)


def test_profile_rms_matches_the_psd_integral() -> None:
    p = track.psd("running")
    lo, hi = p.band
    w = np.linspace(lo, hi, 200_001)
    var = np.trapezoid(p(w), w)
    s, r = track.irregularity(p, 5000.0, 0.05, 11)
    # A 5 km sample of a process with correlation length ~100 m: ~50 independent stretches,
    # so the sample variance scatters by ~sqrt(2/50) = 20 %; bound 30 %.
    assert abs(np.var(r) / var - 1) < 0.3


def test_compound_alignment_places_the_slope_point_at_d_from_zh() -> None:
    a = track.Alignment.compound(radius=100.0, offset_d=-10.0)
    pts = a.points()
    assert pts["SCP"] == pytest.approx(pts["ZH"] + 10.0)
    s = np.array([pts["ZH"] - 1, pts["HY"] + 1, pts["HZ"] + 1])
    k = a.curvature(s)
    assert k[0] == 0.0 and k[1] == pytest.approx(0.01) and k[2] == 0.0
    assert a.cant(pts["HY"] + 1) == pytest.approx(-np.arctan(0.12))
    assert a.grade(pts["SCP"] + 100) == pytest.approx(0.06)
    xyh = a.plan([0.0, pts["HY"]])
    assert xyh.shape == (2, 3)
    assert xyh[1, 2] == pytest.approx(30.0 / 200.0)  # heading L / (2 R) at HY
    with pytest.raises(ValueError, match="alignment.radius"):
        track.Alignment.compound(radius=1.0)
    assert monorail.track is track
