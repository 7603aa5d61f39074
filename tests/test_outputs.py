"""What a run hands back and writes: optional channel groups, stations, sample rate,
provenance, the compressed NetCDF file, the indices the table prints."""

from __future__ import annotations

import json
import math
import tomllib
from datetime import UTC, datetime

import numpy as np
import pytest

import monorail

PRESET = tomllib.loads(monorail.preset_text("train", "chongqing-line2"))
BEAM = tomllib.loads(monorail.preset_text("beam", "chongqing-22m"))


def one_car(**sections: dict) -> monorail.Scenario:
    """One head car over two spans at the default speed, short unless told otherwise."""
    base = {
        "train": {"cars": 1},
        "route": {"n_spans": 2},
        "solver": {"t_end": 2.0},
    }
    for name, fields in sections.items():
        base[name] = {**base.get(name, {}), **fields}
    return monorail.Scenario.default().replace(**base)


@pytest.fixture(scope="module")
def groups_run() -> monorail.Result:
    # Straight, level rigid ground for the first 4 s (the span starts 60 m ahead), surfaces
    # rough: the bodies move, the suspension works.
    s = one_car(
        route={"n_spans": 1, "approach": 60.0},
        alignment={"kind": "straight"},
        solver={"t_end": 4.0},
        output={"channels": ["displacement", "roll", "suspension_force"]},
    )
    return monorail.simulate(s)


def test_optional_channel_groups_are_off_by_default_and_named_when_on(groups_run) -> None:
    assert monorail.Scenario.default()["output"] == {"channels": []}
    r = groups_run
    plain = monorail.simulate(r.scenario.replace(output={"channels": []}))
    assert not [c for c in plain.channels if ".displacement." in c or ".roll." in c]
    assert not [c for c in plain.channels if ".force." in c]
    bodies = ["MCF.car_body", "MCF.bogie1", "MCF.bogie2"]
    for b in bodies:
        for what, unit in (("lateral", "m"), ("bounce", "m"), ("pitch", "rad"), ("yaw", "rad")):
            assert r.units[f"{b}.displacement.{what}"] == unit
        assert r.units[f"{b}.roll.relative"] == r.units[f"{b}.roll.total"] == "rad"
    springs = [c for c in r.channels if ".air_spring." in c and c.endswith(".force.vertical")]
    assert len(springs) == 4 and all(r.units[c] == "N" for c in springs)
    # The groups come after the default channels and change none of them.
    common = plain.channels
    assert r.channels[: len(common)] == common
    assert np.array_equal(r.data[: len(common)], plain.data)


def test_suspension_forces_balance_the_car_body_in_bounce(groups_run) -> None:
    # On straight level track the car body's vertical acceleration at its centre is moved only
    # by the dynamic vertical forces of its air springs (the lateral dampers act sideways):
    # m_c z'' = -sum F_z (the channels give the force on the bogie). Newton's law to the
    # rounding of the recorded sums: 1e-9 of the peak.
    r = groups_run
    m_c = PRESET["car"]["head"]["AW0"]["mass"]
    a = r.channel("MCF.car_body.acceleration.vertical")
    f = sum(r.channel(c) for c in r.channels if c.endswith(".force.vertical"))
    assert np.max(np.abs(a)) > 0.01  # the surfaces do excite the car
    assert np.max(np.abs(m_c * a + f)) < 1e-9 * np.max(np.abs(m_c * a))
    # The static part is removed: at rest (t = 0) every dynamic force is zero (the static
    # equilibrium's solve leaves 1e-9 N of ~70 kN).
    forces = [c for c in r.channels if ".force." in c and not c.endswith(".force")]
    assert max(abs(r.channel(c)[0]) for c in forces) < 1e-6


def test_displacements_start_at_the_rest_pose_and_roll_total_is_relative_plus_cant() -> None:
    # On the default compound curve the rest pose rolls every body by the cant: the total
    # roll minus the roll from the rest pose is the alignment's cant at the body's station.
    s = one_car(
        solver={"t_end": 9.0, "output_rate": 100.0},
        output={"channels": ["roll", "displacement"]},
    )
    r = monorail.simulate(s)
    cant = s.alignment().cant(r.car_station("MCF"))
    assert np.max(np.abs(cant)) > 0.05  # the car is on the canted arc by the end
    rest = r.channel("MCF.car_body.roll.total") - r.channel("MCF.car_body.roll.relative")
    # Both are the core's double-precision cant at the same station: to rounding.
    assert np.max(np.abs(rest - cant)) < 1e-12
    # At t = 0 on the straight, every body rests in its rest pose.
    for c in r.channels:
        if ".displacement." in c:
            assert abs(r.channel(c)[0]) < 1e-12, c


def test_bad_output_groups_name_the_field() -> None:
    with pytest.raises(ValueError, match=r"^output\.channels\[1\]: must be one of .*got \"x\""):
        one_car(output={"channels": ["roll", "x"]})
    with pytest.raises(ValueError, match=r"^output\.channels\[1\]: .*each at most once"):
        one_car(output={"channels": ["roll", "roll"]})


@pytest.mark.parametrize(("dt", "rate"), [(1e-4, 1000.0), (3e-4, 1000.0), (2.5e-4, 400.0)])
def test_sample_rate_is_the_integer_recording_interval(dt: float, rate: float) -> None:
    # Newmark: any dt (the larger ones are above Zhai's limit).
    solver = {"dt": dt, "output_rate": rate, "t_end": 0.3, "integrator": "newmark"}
    r = monorail.simulate(one_car(solver=solver))
    k = round(1 / (rate * dt))
    if abs(k * dt * rate - 1) < 1e-9:
        # The interval gives the requested rate: reported as given, exactly.
        assert r.sample_rate == rate
    else:
        assert r.sample_rate == pytest.approx(1 / (k * dt), rel=1e-15)
    # Whatever the rate, the recorded times are spaced by 1 / rate (to their rounding).
    assert np.allclose(np.diff(r.t), 1 / r.sample_rate, rtol=1e-9, atol=0)


def test_tire_stations_follow_the_preset_geometry_on_level_track() -> None:
    r = monorail.simulate(one_car(alignment={"kind": "straight"}, solver={"t_end": 0.5}))
    geo = PRESET["geometry"]
    car = r.car_station("MCF")
    assert np.allclose(np.diff(car), r.speed / r.sample_rate, rtol=1e-9)
    assert np.allclose(r.station() + r.car_offsets["MCF"], car)
    for bogie, sign in (("bogie1", 1), ("bogie2", -1)):
        for pos, x in (("front_left", 1), ("rear_right", -1)):
            gap = r.tire_station(f"MCF.{bogie}.running.{pos}") - car
            ref = sign * geo["bogie_half_spacing"] + x * geo["running_tire_x"]
            assert np.allclose(gap, ref, atol=1e-9), (bogie, pos)


def test_the_front_tire_station_is_where_the_core_puts_it_on_a_grade() -> None:
    # On a 6 % grade (the default compound's after SCP) the core places tires at horizontal
    # stations; the quasi-static mid-span deflection becomes non-zero at the sample where the
    # first running tire has passed the span's start, wherever tire_station puts it.
    s = one_car(
        route={"n_spans": 1, "approach": 30.0},
        alignment={"kind": "custom", "elements": [{"type": "tangent", "length": 200.0}]}
        | {"initial_grade_percent": 6.0},
        irregularity={"enabled": False},
        solver={"t_end": 3.5},
    )
    r = monorail.simulate(s)
    running = [n for n in r.tires if ".running." in n]
    front = np.max([r.tire_station(n) for n in running], axis=0)
    loaded = r.channel("span1.midspan.static_deflection") > 0
    on = front > s["route"]["approach"]
    assert loaded.any() and not loaded.all()
    assert np.array_equal(loaded, on)
    # Against a level-track placement the graded stations are shorter by cos(atan 0.06).
    geo = PRESET["geometry"]
    level = geo["bogie_half_spacing"] + geo["running_tire_x"]
    gap = r.tire_station("MCF.bogie1.running.front_left") - r.car_station("MCF")
    assert np.allclose(gap, level * np.cos(np.arctan(0.06)), rtol=1e-9)


def test_netcdf_is_compressed_float32_chunked_with_stations_and_provenance(
    tmp_path, groups_run
) -> None:
    import h5py
    import xarray as xr

    r = groups_run
    p = tmp_path / "r.nc"
    before = datetime.now(UTC).replace(microsecond=0)
    r.to_netcdf(p)
    ds = xr.open_dataset(p)
    mem = r.to_xarray()
    for name in ("tire_force", "car_body_acceleration_vertical", "suspension_force", "body_roll"):
        assert ds[name].dtype == np.float32, name
        # float32 keeps 24 bits: relative rounding 2^-24 = 6e-8, within 1.2e-7 of each value.
        np.testing.assert_allclose(ds[name].values, mem[name].values, rtol=1.2e-7, atol=0)
        assert ds[name].attrs["units"] == mem[name].attrs["units"]
    assert ds["time"].dtype == np.float64 and ds["station"].dtype == np.float64
    np.testing.assert_allclose(ds["tire_station"].values, mem["tire_station"].values, rtol=1.2e-7)
    # Plotting against the line: each tire's station rides along its force.
    sel = ds["tire_force"].sel(tire="MCF.bogie1.running.front_left")
    assert "tire_station" in sel.coords
    with h5py.File(p) as f:
        v = f["tire_force"]
        assert v.compression == "gzip" and v.shuffle
        assert v.chunks[0] == len(r.tires) and v.chunks[1] <= 4096
    # Provenance: version, the scenario as TOML (it reads back as the same scenario), seed
    # and the date it was made.
    assert ds.attrs["version"] == monorail.__version__
    assert ds.attrs["sample_rate"] == r.sample_rate
    back = tmp_path / "back.toml"
    back.write_text(ds.attrs["scenario_toml"])
    assert monorail.Scenario.from_toml(back) == r.scenario
    assert ds.attrs["seed"] == r.scenario["irregularity"]["seed"]
    created = datetime.fromisoformat(ds.attrs["created"])
    assert before.timestamp() - 3600 < created.timestamp() <= datetime.now(UTC).timestamp()
    # The step and end time the run used (the scenario may leave both automatic).
    assert ds.attrs["step"] == r.step and ds.attrs["t_end"] == r.t[-1]
    ind = r.indices()
    assert ind["provenance"]["created"] == ds.attrs["created"]
    assert ind["provenance"]["scenario_toml"] == ds.attrs["scenario_toml"]
    assert ind["provenance"]["step"] == r.step and ind["provenance"]["t_end"] == r.t[-1]
    json.dumps(ind)  # all of it serializes
    ds.close()


def test_beam_amplification_only_over_spans_the_train_fully_crossed() -> None:
    # One car over three 22 m spans, stopped when its rear has left span 1 but not span 2.
    approach = 10.0
    s = one_car(route={"n_spans": 3, "approach": approach}, solver={"t_end": 5.0})
    r = monorail.simulate(s)
    ind = r.indices()["beam"]
    length = BEAM["span_length"]
    rear = min(r.tire_station(n)[-1] for n in r.tires if ".running." in n)
    front = max(r.tire_station(n)[-1] for n in r.tires if ".running." in n)
    crossed = [k for k in (1, 2, 3) if rear > approach + k * length]
    assert crossed == [1] and front > approach + length  # the geometry of this test
    assert [k for k, v in ind["spans"].items() if v["fully_crossed"]] == crossed
    assert ind["dynamic_amplification_spans"] == crossed
    assert ind["dynamic_amplification"] == ind["spans"][1]["dynamic_amplification"]
    table = r.summary()
    assert "over the 1 spans the train fully crossed (spans 1-1)" in table


def test_the_table_has_a_header_every_index_with_units_and_names_lost_wheels() -> None:
    # One car at the default speed loses a stabilizing wheel's contact on the curve.
    s = one_car(solver={"t_end": 8.0})
    r = monorail.simulate(s)
    ind = r.indices()
    table = r.summary()
    lines = table.splitlines()
    assert lines[0].startswith("train: 1 cars of chongqing-line2 (AW0) at 40 km/h")
    assert "min radius" in lines[1] and "grade +0.00 % to" in lines[1]
    assert lines[2].startswith(f"solver: zhai, dt = {s.step:g} s")
    rows = {line.split(" (")[0]: line for line in lines if " (" in line and ")  " in line}
    from monorail.results import _SUMMARY_ROWS

    keys = {key for _, key, _, _ in _SUMMARY_ROWS}
    car = ind["cars"]["MCF"]
    scalar = {k for k, v in car.items() if not isinstance(v, list | bool)}
    assert scalar == keys  # every scalar index of the JSON has its row
    for label, key, unit, _ in _SUMMARY_ROWS:
        assert f"{label} ({unit})" in rows[label], label
        cell = rows[label].split()[-1]  # this car's value, as printed
        value = car[key]
        if isinstance(value, str):
            assert cell == value, label
        else:
            # Printed to 3 decimals at most (1 in kN): within half a unit of the last digit.
            shown = float(cell) * (1e3 if unit == "kN" else 1.0)
            assert abs(shown - value) <= 0.5 * (100.0 if unit == "kN" else 0.01), label
    dlf = rows["running tire dynamic load factor"].split()[-1]
    assert float(dlf) == pytest.approx(car["running_tire_dynamic_load_factor"], abs=5e-4)
    wk = rows["ISO 2631 vertical Wk RMS"].split()[-1]
    assert float(wk) == pytest.approx(car["iso2631_vertical_wk"], abs=5e-4)
    lost = car["contact_loss_tires"]
    assert lost, "this scenario is chosen for a contact loss"
    assert {e["tire"] for e in ind["events"] if e["lost"]} == set(lost)
    for tire in lost:
        assert tire.removeprefix("MCF.") in table


def test_the_deck_band_is_the_en1990_rule_on_the_closed_form_frequencies() -> None:
    # Euler beam, simply supported: f_n = (n pi / L)^2 sqrt(E I / (rho A)) / (2 pi), from the
    # default beam's section by hand (a solid 0.85 m x 1.5 m C55 rectangle, 22 m spans). The
    # band is max(30 Hz, 1.5 f1, f3) (EN 1990 Annex A2); the modal model's frequencies are the
    # closed form to rounding, so 1e-9.
    s = monorail.Scenario.default().replace(
        train={"cars": 1}, route={"n_spans": 1, "theory": "euler"}, solver={"t_end": 0.2}
    )
    r = monorail.simulate(s)
    b, h, e, rho, length = 0.85, 1.5, 35.5e9, 2600.0, 22.0
    c = math.sqrt(e * b * h**3 / 12 / (rho * b * h))
    f = [(n * math.pi / length) ** 2 * c / (2 * math.pi) for n in (1, 3)]
    expected = max(30.0, 1.5 * f[0], f[1])
    assert abs(r.deck_band[0] / expected - 1) < 1e-9, (r.deck_band, expected)
    band = r.indices()["beam"]["spans"][1]["acceleration_band_hz"]
    assert band == r.deck_band[0]


def test_written_files_get_the_mode_a_plain_open_gives(groups_run, tmp_path) -> None:
    # Written through a private temporary file and renamed: the result must still be as
    # readable as any file the user's umask allows (not 0600), so it can be shared.
    path = tmp_path / "r.nc"
    groups_run.to_netcdf(path)
    plain = tmp_path / "plain.txt"
    plain.write_text("x")
    assert (path.stat().st_mode & 0o777) == (plain.stat().st_mode & 0o777)


def test_recorded_times_are_the_decimal_sample_times(groups_run) -> None:
    # At an exact rate the k-th sample is at k / rate, the time a user types (7.906 s, not
    # 7.906000000000001 s), within an ulp of the steps' own times.
    r = groups_run
    k = np.arange(len(r.t))
    assert np.array_equal(r.t, k / r.sample_rate)
    assert np.allclose(r.t, k * r.step, rtol=1e-15, atol=0.0)


def test_the_recorded_rate_is_never_below_the_one_asked_for() -> None:
    # 80 Hz at the 1 ms step: every 12th step is recorded (1000 / 12 = 83.3 Hz), not every
    # 13th (76.9 Hz, below the 80 Hz the indices' 40 Hz band needs), and the indices follow.
    r = monorail.simulate(one_car(solver={"t_end": 2.0, "output_rate": 80.0}))
    assert r.step == 1e-3
    assert r.sample_rate == pytest.approx(1000.0 / 12.0, rel=1e-12)
    assert np.allclose(np.diff(r.t), 12e-3, rtol=1e-9, atol=0.0)
    assert math.isfinite(r.indices()["cars"]["MCF"]["sperling_vertical"])
