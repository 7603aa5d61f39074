"""Evaluation from Python: Sperling of sines and two tones against the closed form (both
methods), segment dependence, ISO 2631 gains, and a run's indices and xarray round trip."""

from __future__ import annotations

import numpy as np
import pytest

import monorail
from monorail import evaluation

FS = 200.0


def tone(parts: list[tuple[float, float]], seconds: float) -> np.ndarray:
    t = np.arange(int(seconds * FS)) / FS
    return sum(a * np.sin(2 * np.pi * f * t + 0.3) for a, f in parts)


def w_single(a: float, f: float, direction: str) -> float:
    """Closed form 3.57 (A^3 F(f) / f)^0.1, F as in docs/evaluation.md."""
    big_f = {
        "vertical": 0.325 * f**2 if f < 5.9 else (400 / f**2 if f < 20 else 1.0),
        "lateral": 0.8 * f**2 if f < 5.4 else (650 / f**2 if f < 26 else 1.0),
    }[direction]
    return 3.57 * (a**3 * big_f / f) ** 0.1


@pytest.mark.parametrize("method", ["fft", "filter"])
@pytest.mark.parametrize("direction", ["vertical", "lateral"])
@pytest.mark.parametrize("f", [1.0, 4.0, 10.0, 30.0])
def test_sperling_of_a_sine_is_the_closed_form(method: str, direction: str, f: float) -> None:
    # Line frequencies of 5 s segments: exact to round-off with the rectangular window.
    x = tone([(0.25, f)], 15.0)
    assert monorail.sperling(x, FS, direction, method=method) == pytest.approx(
        w_single(0.25, f, direction), rel=1e-10
    )
    segs = monorail.sperling_segments(x, FS, direction, method=method)
    assert segs.shape == (3,)


def test_two_tones_combine_as_the_methods_say() -> None:
    x = tone([(0.2, 2.0), (0.1, 12.0)], 10.0)
    w1, w2 = w_single(0.2, 2.0, "lateral"), w_single(0.1, 12.0, "lateral")
    assert monorail.sperling(x, FS, "lateral") == pytest.approx((w1**10 + w2**10) ** 0.1, rel=1e-10)
    # Filter: W = 4.42 a_w^0.3 with each tone's weighted share (A |H|)^2 / 2, |H| chosen so
    # that one tone gives its single-harmonic W: (A |H|)^2 / 2 = (W / 4.42)^(1/0.15).
    ms = (w1 / 4.42) ** (1 / 0.15) + (w2 / 4.42) ** (1 / 0.15)
    assert monorail.sperling(x, FS, "lateral", method="filter") == pytest.approx(
        4.42 * ms**0.15, rel=1e-10
    )


def test_segment_length_dependence_is_visible_and_grades_follow_thresholds() -> None:
    x = tone([(0.3, 2.1)], 20.0)  # a line of 10 s segments, between lines of 5 s ones
    exact = w_single(0.3, 2.1, "vertical")
    assert monorail.sperling(x, FS, "vertical", segment=10.0) == pytest.approx(exact, rel=1e-10)
    assert monorail.sperling(x, FS, "vertical", segment=5.0) < 0.99 * exact
    assert [evaluation.sperling_grade(w) for w in (2.4, 2.6, 2.9, 3.1)] == [
        "excellent",
        "good",
        "qualified",
        "failed",
    ]
    with pytest.raises(ValueError, match="segment"):
        monorail.sperling(x, FS, "vertical", segment=0.0)
    with pytest.raises(ValueError, match="direction"):
        monorail.sperling(x, FS, "sideways")  # type: ignore[arg-type]


def test_iso2631_weightings_at_tabulated_frequencies() -> None:
    # ISO 2631-1 Table 3 (x 1000): Wk 4 Hz 967, 8 Hz 1036; Wd 1 Hz 1011, 4 Hz 512.
    assert 1000 * evaluation.iso2631_gain("Wk", [4.0, 8.0]) == pytest.approx([967, 1036], abs=0.5)
    assert 1000 * evaluation.iso2631_gain("Wd", [1.0, 4.0]) == pytest.approx([1011, 512], abs=0.5)
    x = tone([(0.5, 4.0)], 10.0)
    aw = evaluation.iso2631_weighted_rms(x, FS, "Wk")
    assert aw == pytest.approx(0.5 / np.sqrt(2) * evaluation.iso2631_gain("Wk", 4.0), rel=1e-10)


def short_run(**changes: dict) -> monorail.Result:
    s = monorail.Scenario.default().replace(
        train={"cars": 1}, route={"n_spans": 2}, solver={"t_end": 4.0}
    )
    return monorail.simulate(s.replace(**changes) if changes else s)


def test_indices_have_the_fixed_keys_and_sane_values() -> None:
    r = short_run()
    ind = r.indices()
    car = ind["cars"]["MCF"]
    for key in [
        "vertical_acceleration_max",
        "lateral_acceleration_max",
        "sperling_vertical",
        "sperling_lateral",
        "running_tire_force_max",
        "guide_wheel_force_max",
        "stabilizing_wheel_force_max",
        "running_tire_unloading_max",
        "contact_loss",
        "vertical_acceleration_over_bogies_max",
    ]:
        assert key in car, key
    a = r.channel("MCF.car_body.acceleration.vertical")
    assert car["vertical_acceleration_max"] == pytest.approx(np.abs(a).max())
    f = np.array(
        [
            r.channel(f"MCF.bogie{b}.running.{p}.force")
            for b in (1, 2)
            for p in ("front_left", "front_right", "rear_left", "rear_right")
        ]
    )
    assert car["running_tire_force_max"] == pytest.approx(f.max())
    assert car["running_tire_dynamic_load_factor"] >= 1.0
    # 4 s is too short for the car to leave span 1: per span the ratio is there, but the
    # overall one (over fully crossed spans only) is None.
    assert ind["beam"]["spans"][1]["dynamic_amplification"] > 0.9
    assert not ind["beam"]["spans"][1]["fully_crossed"]
    assert ind["beam"]["dynamic_amplification"] is None
    assert ind["settings"]["sperling_segment_s"] == 5.0
    # A low-pass lowers the peaks and is reported.
    low = r.indices(lowpass_hz=5.0)
    assert low["settings"]["acceleration_lowpass_hz"] == 5.0
    assert low["cars"]["MCF"]["vertical_acceleration_max"] < car["vertical_acceleration_max"]
    text = r.summary()
    assert "Sperling W_z" in text and "MCF" in text


def test_on_smooth_straight_track_at_rest_the_safety_indices_are_neutral() -> None:
    # Straight, level, smooth, rigid ground only: nothing excites the car, so the loads stay
    # static (DLF 1, no unloading) and no tire loses contact.
    r = short_run(
        alignment={"kind": "straight"}, irregularity={"enabled": False}, route={"approach": 500.0}
    )
    car = r.indices()["cars"]["MCF"]
    assert car["running_tire_dynamic_load_factor"] == pytest.approx(1.0, abs=1e-9)
    assert car["running_tire_unloading_max"] == pytest.approx(0.0, abs=1e-9)
    assert not car["contact_loss"]
    assert car["vertical_acceleration_max"] < 1e-8


def test_to_xarray_round_trips_through_netcdf(tmp_path) -> None:
    xr = pytest.importorskip("xarray")
    r = short_run()
    ds = r.to_xarray()
    assert set(ds.dims) == {"time", "car", "position", "tire", "span"}
    assert ds["tire_force"].attrs["units"] == "N"
    path = tmp_path / "run.nc"
    r.to_netcdf(path, float32=False)  # double precision: the file holds the record bit for bit
    back = xr.open_dataset(path)
    name = "MCF.bogie1.guide.front_left"
    assert np.array_equal(back["tire_force"].sel(tire=name).values, r.channel(f"{name}.force"))
    assert np.array_equal(back["time"].values, r.t)
    assert list(back["car"].values) == ["MCF"]
    assert back["car_body_acceleration_vertical"].attrs["units"] == "m/s^2"
    assert back["midspan_torsion"].attrs["units"] == "rad"
    assert np.array_equal(
        back["midspan_lateral_deflection"].sel(span=1).values,
        r.channel("span1.midspan.lateral_deflection"),
    )
    cg = back["car_body_acceleration_vertical"].sel(car="MCF", position="cg").values
    assert np.array_equal(cg, r.channel("MCF.car_body.acceleration.vertical"))
    assert monorail.Scenario.from_dict(__import__("json").loads(back.attrs["scenario_json"])) == (
        r.scenario
    )
    back.close()


def test_progress_is_reported_and_an_exception_in_it_stops_the_run() -> None:
    s = monorail.Scenario.default().replace(
        train={"cars": 1}, route={"n_spans": 1}, solver={"t_end": 0.5}
    )
    seen: list[float] = []
    monorail.simulate(s, progress=seen.append)
    assert seen[0] == 0.0 and seen[-1] == pytest.approx(1.0, abs=0.011)
    assert all(b > a for a, b in zip(seen, seen[1:], strict=False))

    def stop(fraction: float) -> None:
        if fraction > 0.3:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        monorail.simulate(s, progress=stop)
