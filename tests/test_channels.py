"""Channels asked for by glob pattern (docs/channels.md): what a pattern selects, the beam
probes, the refusal of a pattern that matches nothing, and the tire channels against hand
statics."""

from __future__ import annotations

import fnmatch
import tomllib
from pathlib import Path

import numpy as np
import pytest

import monorail
from monorail import _native

PRESET = tomllib.loads(monorail.preset_text("train", "chongqing-line2"))
DOCS = Path(__file__).resolve().parents[1] / "docs" / "channels.md"


def one_car(**sections: dict) -> monorail.Scenario:
    """One head car over one span, short."""
    base = {
        "train": {"cars": 1},
        "route": {"n_spans": 1},
        "solver": {"t_end": 1.0},
    }
    for name, fields in sections.items():
        base[name] = {**base.get(name, {}), **fields}
    return monorail.Scenario.default().replace(**base)


@pytest.fixture(scope="module")
def plain() -> monorail.Result:
    return monorail.simulate(one_car())


def test_a_patterns_channels_follow_the_glob_after_the_unchanged_defaults(plain) -> None:
    patterns = ["MCF.bogie?.*.slip_angle", "*.velocity.bounce", "MCF.*.deflection.vertical"]
    r = monorail.simulate(one_car(output={"channels": patterns}))
    n = len(plain.channels)
    # The default set first, as without patterns, bitwise.
    assert r.channels[:n] == plain.channels
    assert np.array_equal(r.data[:n], plain.data)
    extra = r.channels[n:]
    assert extra and len(set(extra)) == len(extra)
    # fnmatch's `*` and `?` are the same globs here (no `[` in the patterns).
    assert all(any(fnmatch.fnmatchcase(c, p) for p in patterns) for c in extra)
    for p in patterns:
        assert any(fnmatch.fnmatchcase(c, p) for c in extra), p
    units = {"slip_angle": "rad", "bounce": "m/s", "vertical": "m"}
    for c in extra:
        assert r.units[c] == units[c.split(".")[-1]], c
    # The velocity of a body is the time derivative of its coordinate: against the recorded
    # displacement's central difference (1 kHz; the body's motion here is below 20 Hz, so
    # the difference is within 2 % of the peak).
    both = monorail.simulate(
        one_car(
            alignment={"kind": "straight"},
            output={"channels": ["displacement", "MCF.car_body.velocity.bounce"]},
        )
    )
    z = both.channel("MCF.car_body.displacement.bounce")
    v = both.channel("MCF.car_body.velocity.bounce")
    dz = np.gradient(z, both.t)
    assert np.max(np.abs(v)) > 0
    assert np.max(np.abs(dz - v)[1:-1]) < 0.02 * np.max(np.abs(v))


def test_the_groups_stay_aliases_and_the_default_set_is_unchanged(plain) -> None:
    grouped = monorail.simulate(one_car(output={"channels": ["displacement"]}))
    globbed = monorail.simulate(one_car(output={"channels": ["*.displacement.*"]}))
    assert grouped.channels == globbed.channels
    assert np.array_equal(grouped.data, globbed.data)
    assert monorail.Scenario.default()["output"] == {"channels": []}
    assert plain.channels == [
        *(
            f"MCF.car_body{p}.acceleration.{d}"
            for p in ("", ".over_bogie1", ".over_bogie2")
            for d in ("vertical", "lateral")
        ),
        *(c for c in plain.channels if c.endswith(".force")),
        *(
            f"span1.midspan.{w}"
            for w in (
                "deflection",
                "acceleration",
                "static_deflection",
                "lateral_deflection",
                "torsion",
            )
        ),
    ]


def test_a_probe_at_half_the_span_is_the_midspan_channel(plain) -> None:
    # Both read the span's point map at x = L/2 (0.5 * 22 = 11 exactly, the same mode-shape
    # evaluation and the same sums): the same numbers, bitwise.
    half = 0.5 * tomllib.loads(monorail.preset_text("beam", "chongqing-22m"))["span_length"]
    r = monorail.simulate(
        one_car(route={"approach": 1.0}, output={"beam_probes": [[1, half], [1, 5.5]]})
    )
    name = f"span1.x{half:g}"
    for what in ("deflection", "lateral_deflection", "torsion", "acceleration"):
        assert np.array_equal(r.channel(f"{name}.{what}"), r.channel(f"span1.midspan.{what}"))
        assert r.units[f"span1.x5.5.{what}"] == r.units[f"span1.midspan.{what}"]
    assert r.channels[: len(plain.channels)] == [c for c in r.channels if ".x" not in c]
    # A quarter of the way the first mode's share is sin(pi/4) of its mid-span value: the
    # probe deflects less than mid-span while the train is on the span.
    assert np.max(np.abs(r.channel("span1.x5.5.deflection"))) < np.max(
        np.abs(r.channel("span1.midspan.deflection"))
    )


def test_an_unknown_pattern_is_refused_with_the_nearest_names() -> None:
    with pytest.raises(ValueError) as e:
        one_car(output={"channels": ["roll", "MCF.car_body.roll.totl"]})
    msg = str(e.value)
    assert msg.startswith(
        'output.channels[1]: must be one of ["displacement", "roll", "suspension_force"], '
        "each at most once"
    )
    # One deletion away from a channel; the next nearest are other bodies' totals.
    assert 'nearest: ["MCF.car_body.roll.total"' in msg
    assert msg.endswith('got "MCF.car_body.roll.totl"')


@pytest.mark.parametrize(
    ("probe", "allowed"),
    [
        ([2, 5.0], "span an integer in [1, 1]"),
        ([1.5, 5.0], "span an integer in [1, 1]"),
        ([1, 22.5], "x in [0, 22]"),
        ([1, -1.0], "x in [0, 22]"),
    ],
)
def test_bad_probes_name_the_field_and_the_range(probe, allowed) -> None:
    with pytest.raises(ValueError, match=r"^output\.beam_probes\[1\]: ") as e:
        one_car(output={"beam_probes": [[1, 3.0], probe]})
    assert allowed in str(e.value)


def test_tire_forces_on_straight_level_smooth_track_are_the_hand_statics() -> None:
    # At rest on straight, level, smooth rigid ground (the span is far ahead) nothing moves:
    # the running tires slip neither sideways nor along (their side and longitudinal forces
    # vanish) and every guide wheel presses its face with its preload, 7 kN. What is left is
    # the static equilibrium's solve, ~1e-9 N of ~1e4 N, which the explicit steps carry.
    r = monorail.simulate(
        one_car(
            route={"approach": 200.0},
            alignment={"kind": "straight"},
            irregularity={"enabled": False},
            output={"channels": ["*.side_force", "*.longitudinal_force", "*.slip_*"]},
        )
    )
    running = [t for t in r.tires if ".running." in t]
    guide = [t for t in r.tires if ".guide." in t]
    assert len(running) == 8 and len(guide) == 8
    for t in running:
        assert r.units[f"{t}.side_force"] == "N"
        assert np.max(np.abs(r.channel(f"{t}.side_force"))) < 1e-6
        assert np.max(np.abs(r.channel(f"{t}.longitudinal_force"))) < 1e-6
        assert np.max(np.abs(r.channel(f"{t}.slip_angle"))) < 1e-12
    preload = PRESET["guide_wheel"]["preload"]
    for t in guide:
        assert r.static_tire_forces[t] == pytest.approx(preload, rel=1e-9)
        assert np.max(np.abs(r.channel(f"{t}.force") - preload)) < 1e-6 * preload


def test_docs_channels_md_is_the_catalog() -> None:
    assert DOCS.read_text() == _native.channels_markdown()
    families = _native.channel_families()
    assert [f[0] for f in families if f[2]][0].startswith("{car}.car_body.acceleration")
    for pattern, unit, _, definition in families:
        assert f"| {unit} |" in DOCS.read_text() and definition, pattern


def test_channels_outside_the_grouped_variables_are_in_the_dataset_and_the_file(
    plain, tmp_path
) -> None:
    # A pattern's channels have no variable of their own: they must still reach the dataset
    # and the NetCDF file, by name, with their values and units, none lost.
    patterns = ["MCF.bogie1.*.slip_angle", "MCF.car_body.velocity.*"]
    r = monorail.simulate(one_car(output={"channels": patterns}))
    extra = r.channels[len(plain.channels) :]
    ds = r.to_xarray()
    assert list(ds["channel"].values) == extra
    assert list(ds["channel_unit"].values) == [r.units[c] for c in extra]
    for c in extra:
        np.testing.assert_array_equal(ds["channel_data"].sel(channel=c).values, r.channel(c))
    import xarray as xr

    path = tmp_path / "r.nc"
    r.to_netcdf(path, float32=False)
    with xr.open_dataset(path) as f:
        assert list(f["channel"].values) == extra
        np.testing.assert_array_equal(f["channel_data"].values, ds["channel_data"].values)
    # Without patterns there is nothing extra, and no such variable.
    assert "channel_data" not in plain.to_xarray()
