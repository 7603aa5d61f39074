"""Measured and exported irregularity profiles: ``irregularity.<surface>.file``,
``monorail.track.export_profiles``, ``monorail profiles`` and ``monorail.track.psd_estimate``."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import monorail
from monorail.track import export_profiles, irregularity, psd_estimate

SURFACES = ("running", "guide", "stabilizing")

# Two cars over two spans of the paper's curve, with independent side parts on the guide
# faces (so export writes sides that are not mirror images): about a second a run.
SMALL = monorail.Scenario.default().replace(
    train={"cars": 2},
    route={"n_spans": 2},
    irregularity={"guide": {"independent": 0.3}, "seed": 7},
)


def _leaves(value: Any, path: str = "") -> dict[str, Any]:
    """Return every leaf of nested dicts and lists by its path."""
    if isinstance(value, dict):
        out: dict[str, Any] = {}
        for k, v in value.items():
            out.update(_leaves(v, f"{path}.{k}"))
        return out
    if isinstance(value, list | tuple):
        out = {}
        for i, v in enumerate(value):
            out.update(_leaves(v, f"{path}[{i}]"))
        return out
    return {path: value}


def _assert_same_indices(a: dict[str, Any], b: dict[str, Any], rtol: float) -> None:
    # The provenance (creation time, the scenario) differs by design.
    la = _leaves({k: v for k, v in a.items() if k != "provenance"})
    lb = _leaves({k: v for k, v in b.items() if k != "provenance"})
    assert len(la) > 50
    assert la.keys() == lb.keys()
    for key, x in la.items():
        y = lb[key]
        if isinstance(x, float) and isinstance(y, float):
            if math.isnan(x):
                assert math.isnan(y), key
            else:
                assert abs(x - y) <= rtol * max(abs(x), abs(y)), (key, x, y)
        else:
            assert x == y, key


def _with_files(scenario: monorail.Scenario, files: dict[str, Path | str]) -> monorail.Scenario:
    irr = scenario["irregularity"]
    for name, path in files.items():
        irr[name] = {"file": str(path)}
    return scenario.replace(irregularity=irr)


@pytest.fixture(scope="module")
def synthetic_indices() -> dict[str, Any]:
    return monorail.simulate(SMALL).indices()


def test_exported_profiles_rerun_as_files_reproduce_every_index(
    tmp_path, synthetic_indices
) -> None:
    written = export_profiles(SMALL, tmp_path / "profiles")
    assert list(written) == list(SURFACES)
    head = written["guide"].read_text().splitlines()[:3]
    assert head[1] == "station_m,left_m,right_m"
    # Full precision: every value reads back to the float the run used.
    station, left, right = np.loadtxt(written["guide"], delimiter=",", comments="#", skiprows=2).T
    assert np.all(np.diff(station) > 0) and not np.allclose(left, -right)
    measured = _with_files(SMALL, written)
    assert measured["irregularity"]["guide"]["independent"] == 0.0
    # The same track wherever a tire reads it: the indices agree to rounding (1e-9 relative
    # is far above the 1e-16 of interpolating the exported sums instead of the parts).
    _assert_same_indices(monorail.simulate(measured).indices(), synthetic_indices, 1e-9)
    # The measured scenario exports the same values (a zero may lose its sign).
    again = export_profiles(measured, tmp_path / "again")
    for name in SURFACES:
        read = [
            np.loadtxt(f[name], delimiter=",", comments="#", skiprows=2) for f in (again, written)
        ]
        assert np.array_equal(*read)


def test_cli_profiles_and_relative_files_of_a_toml_scenario(tmp_path, synthetic_indices) -> None:
    toml = tmp_path / "small.toml"
    SMALL.to_toml(toml)
    out = tmp_path / "profiles"
    p = subprocess.run(
        [sys.executable, "-m", "monorail", "profiles", str(toml), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert p.returncode == 0, p.stderr
    assert "running.csv, guide.csv, stabilizing.csv" in p.stdout
    assert sorted(f.name for f in out.iterdir()) == ["guide.csv", "running.csv", "stabilizing.csv"]
    # Not replaced without --force.
    p = subprocess.run(
        [sys.executable, "-m", "monorail", "profiles", str(toml), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert p.returncode == 2 and "--force" in p.stderr
    # A scenario file beside the profiles names them relative to its own directory.
    data = SMALL.to_dict()
    text = SMALL.to_toml()
    for name in SURFACES:
        text = text.replace(
            f"[irregularity.{name}]\n", f'[irregularity.{name}]\nfile = "profiles/{name}.csv"\n'
        )
    text = text.replace("independent = 0.3", "independent = 0.0")
    rerun = tmp_path / "rerun.toml"
    rerun.write_text(text)
    measured = monorail.Scenario.from_toml(rerun)
    assert measured["irregularity"]["running"]["file"] == str(out / "running.csv")
    assert data["irregularity"]["running"]["file"] is None
    _assert_same_indices(monorail.simulate(measured).indices(), synthetic_indices, 1e-9)


def test_a_netcdf_profile_is_read_as_its_csv(tmp_path) -> None:
    h5netcdf = pytest.importorskip("h5netcdf")
    written = export_profiles(SMALL, tmp_path)
    station, left, right = np.loadtxt(written["running"], delimiter=",", comments="#", skiprows=2).T

    def write(path: Path, units: dict[str, str | None], names=("station", "left", "right")):
        with h5netcdf.File(path, "w") as f:
            f.dimensions = {"row": station.size}
            for name, values in zip(names, (station, left, right), strict=True):
                v = f.create_variable(name, ("row",), float, data=values)
                if units.get(name) is not None:
                    v.attrs["units"] = units[name]

    nc = tmp_path / "running.nc"
    write(nc, {"station": "m", "left": "m", "right": "m"})
    a = _with_files(SMALL, {"running": written["running"]})
    b = _with_files(SMALL, {"running": nc})
    assert np.array_equal(monorail.simulate(a).data, monorail.simulate(b).data)

    def error(path: Path) -> str:
        with pytest.raises(ValueError) as info:
            _with_files(SMALL, {"running": path})
        return str(info.value)

    bad = tmp_path / "mm.nc"
    write(bad, {"station": "m", "left": "mm", "right": "m"})
    assert error(bad).startswith(
        f'irregularity.running.file: {bad}: column left is in "mm"; only metres are read'
    )
    bad = tmp_path / "nounits.nc"
    write(bad, {"station": "m", "right": "m"})
    assert (
        error(bad)
        == f"irregularity.running.file: {bad}: column left has no unit (it must be in metres, m)"
    )
    bad = tmp_path / "noright.nc"
    write(bad, {"station": "m", "left": "m", "right": "m"}, names=("station", "left", "other"))
    assert error(bad).startswith(f"irregularity.running.file: {bad}: no column right")
    missing = tmp_path / "none.nc"
    assert error(missing).startswith(f"irregularity.running.file: {missing}: cannot be read")
    text = tmp_path / "text.nc"
    text.write_text("not netcdf")
    assert error(text).startswith(f"irregularity.running.file: {text}: cannot be read as NetCDF")


GOOD_HEADER = "station_m,left_m,right_m\n"


@pytest.mark.parametrize(
    ("content", "reason"),
    [
        (None, "cannot be read ("),
        ("", "empty: no header line"),
        (GOOD_HEADER + "-100,0,0\n5,0,0\n5,0,0\n", "line 4: station 5 not above the previous 5"),
        (GOOD_HEADER + "-100,0,0\n5,nan,0\n500,0,0\n", "line 3: left is NaN, not a finite number"),
        (GOOD_HEADER + "0,0,0\n10,0,0\n", "stations 0 to 10 m do not cover -"),
        ("station_mm,left_mm,right_mm\n-100,0,0\n500,0,0\n", 'column station is in "mm"'),
        ("station,left,right\n-100,0,0\n500,0,0\n", "column station has no unit"),
        ("station_m,left_m\n-100,0\n500,0\n", "no column right"),
        (GOOD_HEADER + "-100,0,0\n500,0,0,1\n", "line 3: 4 fields, the header has 3"),
        (b"\xff\xfe", "not UTF-8 text"),
    ],
)
def test_bad_profile_files_are_refused_naming_the_field_file_and_line(
    tmp_path, content: str | bytes | None, reason: str
) -> None:
    path = tmp_path / "p.csv"
    if isinstance(content, str):
        path.write_text(content)
    elif isinstance(content, bytes):
        path.write_bytes(content)
    with pytest.raises(ValueError) as info:
        _with_files(SMALL, {"running": path})
    message = str(info.value)
    assert message.startswith(f"irregularity.running.file: {path}"), message
    assert reason in message, message
    assert "\n" not in message


def test_a_file_surface_takes_scale_but_not_the_synthesis_settings(tmp_path, monkeypatch) -> None:
    path = tmp_path / "flat.csv"
    path.write_text("# units: m\nstation,left,right\n-1000,1e-3,2e-3\n1000,1e-3,2e-3\n")
    irr = SMALL["irregularity"]
    irr["running"] = {"file": str(path), "psd": "fra6-vertical"}
    with pytest.raises(ValueError, match=r"^irregularity.running.psd: must be at its default"):
        SMALL.replace(irregularity=irr)
    irr["running"] = {"file": str(path), "independent": 0.5}
    with pytest.raises(ValueError, match=r"^irregularity.running.independent: must be at its"):
        SMALL.replace(irregularity=irr)
    # In a dict scenario a relative path is from the working directory.
    monkeypatch.chdir(tmp_path)
    irr["running"] = {"file": "flat.csv", "scale": 2.0}
    scenario = SMALL.replace(irregularity=irr)
    assert scenario["irregularity"]["running"]["file"] == "flat.csv"
    # A constant profile, times scale, everywhere the grid runs: no taper.
    _, left, right = monorail._native.irregularity_samples(scenario._valid)["running"]
    assert np.all(left == 2e-3) and np.all(right == 4e-3)


def test_the_shipped_example_profile_covers_the_default_scenario() -> None:
    example = Path(__file__).parent.parent / "docs" / "data" / "running-profile.csv"
    scenario = monorail.Scenario.default().replace(irregularity={"running": {"file": str(example)}})
    station, left, right = monorail._native.irregularity_samples(scenario._valid)["running"]
    # Zero where the train stands at t = 0, as docs/profiles.md says.
    assert np.all(left[station <= 0] == 0) and np.all(right[station <= 0] == 0)
    assert np.abs(left).max() > 1e-4


# --- psd_estimate ---------------------------------------------------------------------------


def _guide_psd(omega: np.ndarray) -> np.ndarray:
    """The guide surface's Table 1 PSD, written out: 1e-4 m^2/cm^2 x 0.0006 / (W^2.8 + 0.5^2.8)
    over wavelengths 0.5-100 m (docs/parameters.md)."""
    lo, hi = 2 * np.pi / 100.0, 2 * np.pi / 0.5
    g = 1e-4 * 0.0006 / (omega**2.8 + 0.5**2.8)
    return np.where((omega >= lo) & (omega <= hi), g, 0.0)


def _band_errors(omega: np.ndarray, estimate: np.ndarray, segments: int) -> None:
    """Assert the band averages of a Welch estimate agree with the analytic PSD.

    Welch with half-overlapping Hann segments: each bin's relative standard deviation is
    sqrt(1.06 / K) for K segments (Welch 1967, overlap correction 1 + 2 c^2 with c = 0.167);
    the average over M bins of a band, neighbours correlated about 1/4 (Hann), has about
    sqrt(1.5 / M) of it. Allowed: four of those standard deviations (a Gaussian tail of 6e-5).
    The bands stay three Hann main lobes (6 bins) inside the spectrum's band, where the
    estimate's smoothing over the main lobe and its leakage are negligible.
    """
    edges = np.geomspace(0.1, 10.0, 9)
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        inside = (omega >= lo) & (omega < hi)
        m = int(inside.sum())
        got = estimate[inside].mean()
        want = _guide_psd(omega[inside]).mean()
        tol = 4.0 * math.sqrt(1.06 / segments) * math.sqrt(1.5 / m)
        assert abs(got / want - 1.0) < tol, (lo, hi, got / want, tol)


def test_psd_estimate_recovers_the_package_synthesis_psd() -> None:
    # 20 km at 0.2 m, 10 000 harmonics (5 per Welch bin of 1000 m segments): 39 segments.
    length, dx = 20_000.0, 0.2
    s, r = irregularity("guide", length, dx, seed=3, harmonics=10_000)
    omega, g = psd_estimate(s, r, segment_length=1000.0)
    assert omega[0] == 0.0 and math.isclose(omega[-1], np.pi / dx)
    assert math.isclose(omega[1], 2 * np.pi / 1000.0, rel_tol=1e-12)
    _band_errors(omega, g, segments=int((s.size - 5000) // 2500 + 1))


def test_psd_estimate_recovers_an_independent_gaussian_synthesis() -> None:
    # A Gaussian profile with one-sided PSD G written with NumPy alone: Fourier coefficients
    # c_k of variance G(W_k) dW per harmonic (E|c_k|^2 / 2 = G dW), W_k = 2 pi k / (N dx).
    rng = np.random.default_rng(11)
    n, dx = 100_000, 0.2
    k = np.arange(n // 2 + 1)
    d_omega = 2 * np.pi / (n * dx)
    sigma = np.sqrt(_guide_psd(k * d_omega) * d_omega)
    c = sigma * (rng.standard_normal(k.size) + 1j * rng.standard_normal(k.size))
    r = np.fft.irfft(c * n / 2, n=n)  # sum_k Re(c_k e^{i W_k x})
    s = np.arange(n) * dx
    omega, g = psd_estimate(s, r, segment_length=1000.0)
    _band_errors(omega, g, segments=int((n - 5000) // 2500 + 1))
    # Its variance is the PSD's integral (Parseval): within the 3 % the long waves leave.
    assert abs(np.sum(g) * (omega[1] - omega[0]) / np.var(r) - 1.0) < 0.03


def test_psd_estimate_refuses_bad_arguments() -> None:
    s = np.arange(100) * 0.1
    with pytest.raises(ValueError, match="^station: must be uniformly spaced"):
        psd_estimate(np.r_[s[:50], s[50:] + 0.01], np.zeros(100))
    with pytest.raises(ValueError, match="^profile: must have as many samples as station"):
        psd_estimate(s, np.zeros(99))
    with pytest.raises(ValueError, match=r"^segment_length: must be in \[0.8"):
        psd_estimate(s, np.zeros(100), segment_length=100.0)
    with pytest.raises(ValueError, match="^station: must be at least 64 samples"):
        psd_estimate(s[:60], np.zeros(60))


def test_cli_profiles_of_a_smooth_scenario_is_refused_and_writes_nothing(tmp_path) -> None:
    toml = tmp_path / "smooth.toml"
    toml.write_text("[irregularity]\nenabled = false\n", encoding="utf-8")
    out = tmp_path / "new" / "profiles"
    p = subprocess.run(
        [sys.executable, "-m", "monorail", "profiles", str(toml), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert p.returncode == 2, p.stderr
    assert p.stderr.strip().endswith(
        "has no irregularity profile to export (every surface is smooth)"
    )
    assert not (tmp_path / "new").exists()  # the directories it made are removed again
