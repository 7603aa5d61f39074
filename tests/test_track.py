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
    assert p(1.0) == pytest.approx(1e-4 * 0.0005 / (1 + 0.35**3), rel=1e-14)
    assert p(20.0) == 0.0
    with pytest.raises(ValueError, match="psd: must be one of"):
        track.psd("nowhere")


@pytest.mark.parametrize("name", ["running", "guide", "stabilizing", "fra6-vertical"])
def test_welch_estimate_matches_the_psd_in_band_averages(name: str) -> None:
    # Average over 8 seeds of a 2 km profile: Welch (Hann, 50 % overlap, 200 m segments) in
    # cycles/m is converted to rad/m (G_rad = G_cyc / (2 pi)) and averaged over octave bands;
    # the bands must match within +-10 %: 8 x ~19 segments give ~3 % scatter per band, the Hann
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


def test_the_default_scenario_describes_the_papers_compound_case() -> None:
    # R = 100 m with 30 m transitions after a 60 m tangent, slope change 0 -> 6 % at D = 0
    # (at ZH), balance cant at 40 km/h capped at 12 % superelevation.
    a = monorail.Scenario.default().alignment()
    pts = a.points()
    assert pts == pytest.approx({"ZH": 60.0, "HY": 90.0, "YH": 150.0, "HZ": 180.0, "SCP": 60.0})
    assert a.curvature(120.0) == pytest.approx(0.01)
    assert a.cant(120.0) == pytest.approx(-np.arctan(0.12))
    assert a.grade([0.0, 200.0]) == pytest.approx([0.0, 0.06])
    # The vertical curve of R_v = 1000 m spans T = 60 m centred on the SCP: a parabola
    # z = dG (s - 30)^2 / (2 T), 0.45 m at the SCP and dG T / 2 = 1.8 m at its end.
    assert a.elevation([60.0, 90.0]) == pytest.approx([0.45, 1.8])


def test_a_custom_alignment_round_trips_through_toml_and_is_validated(tmp_path) -> None:
    s = monorail.Scenario.default().replace(
        alignment={
            "kind": "custom",
            "elements": [
                {"type": "tangent", "length": 40.0},
                {"type": "clothoid", "length": 20.0},
                {"type": "arc", "length": 50.0, "radius": -300.0, "cant_percent": 5.0},
                {"type": "clothoid", "length": 20.0},
                {"type": "tangent", "length": 40.0},
            ],
            "initial_grade_percent": 2.0,
            "slope_changes": [{"station": 100.0, "grade_percent": -3.0}],
        }
    )
    path = tmp_path / "custom.toml"
    s.to_toml(path)
    back = monorail.Scenario.from_toml(path)
    assert back == s
    a = back.alignment()
    # Right-hand curve: negative curvature, left side raised (cant > 0).
    assert a.curvature(85.0) == pytest.approx(-1.0 / 300.0)
    assert a.cant(85.0) == pytest.approx(np.arctan(0.05))
    assert a.grade([0.0, 200.0]) == pytest.approx([0.02, -0.03])
    # A jump of curvature is named with its station.
    bad = s.to_dict()
    del bad["alignment"]["elements"][1]
    with pytest.raises(ValueError, match=r"alignment.elements\[1\].*station 40 m"):
        monorail.Scenario.from_dict(bad)
    with pytest.raises(ValueError, match="alignment.vertical_radius"):
        s.replace(alignment={"vertical_radius": -5.0})


def test_irregularities_are_reproducible_and_switchable() -> None:
    # A 3 s run of one car: the same seed gives bitwise the same forces, another seed other
    # forces, and irregularities off give a smooth run whose running loads vary far less.
    base = monorail.Scenario.default().replace(
        train={"cars": 1}, route={"n_spans": 2}, solver={"t_end": 3.0}
    )
    name = "MCF.bogie1.running.front_left.force"
    a = monorail.simulate(base).channel(name)
    b = monorail.simulate(base).channel(name)
    c = monorail.simulate(base.replace(irregularity={"seed": 2})).channel(name)
    off = monorail.simulate(base.replace(irregularity={"enabled": False})).channel(name)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    assert np.std(off) < 0.5 * np.std(a)
