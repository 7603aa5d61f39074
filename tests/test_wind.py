"""The crosswind: the [wind] keys, their errors, and the wind channels of a run with wind."""

from __future__ import annotations

import math

import numpy as np
import pytest

import monorail
from monorail.template import FIELD_DOCS, commented_toml

WIND_KEYS = {
    "speed",
    "direction",
    "ramp",
    "air_density",
    "turbulence_intensity",
    "length_scale",
    "spectrum",
}


def one_car(**sections) -> monorail.Scenario:
    return monorail.Scenario.default().replace(
        train={"cars": 1},
        route={"n_spans": 1, "approach": 500.0},
        alignment={"kind": "straight"},
        irregularity={"enabled": False},
        solver={"t_end": 3.0, "output_rate": 100.0},
        **sections,
    )


def test_the_wind_section_is_off_by_default_and_documented() -> None:
    data = monorail.Scenario.default().to_dict()
    assert set(data["wind"]) == WIND_KEYS
    assert data["wind"]["speed"] == 0.0
    assert set(FIELD_DOCS["wind"]) == WIND_KEYS
    assert "[wind]" in commented_toml()
    # The template reads back as the default scenario.
    assert "speed = 0.0" in commented_toml().split("[wind]")[1]


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"speed": math.nan}, r"^wind\.speed: must be a finite number"),
        ({"speed": 70.0}, r"^wind\.speed: must be in \[0, 60\] \(m/s\), got 70"),
        ({"direction": -200.0}, r"^wind\.direction: must be in \[-180, 180\] \(degrees\)"),
        ({"turbulence_intensity": 1.0}, r"^wind\.turbulence_intensity: must be in \[0, 0\.5\]"),
        ({"spectrum": "x"}, r"^wind\.spectrum: must be one of"),
    ],
)
def test_bad_wind_input_names_the_field(fields, message) -> None:
    with pytest.raises(ValueError, match=message):
        monorail.Scenario.default().replace(wind=fields)


def test_a_run_with_wind_records_the_wind_channels_and_one_without_refuses_them() -> None:
    with pytest.raises(ValueError, match=r"^output\.channels"):
        one_car(output={"channels": ["*.wind.*"]})
    r = monorail.simulate(
        one_car(output={"channels": ["*.wind.*"]}, wind={"speed": 20.0, "ramp": 1.0})
    )
    names = [f"MCF.wind.{q}" for q in ("side_force", "lift", "roll_moment", "pitch_moment")]
    names += ["MCF.wind.yaw_moment", "MCF.wind.relative_speed", "MCF.wind.yaw_angle"]
    assert set(names) <= set(r.channels)
    assert r.units["MCF.wind.side_force"] == "N"
    assert r.units["MCF.wind.roll_moment"] == "N m"
    # By hand: from the left at 90 degrees, after the ramp, the relative wind's speed is
    # sqrt(20^2 + (40 / 3.6)^2) and its yaw angle atan(20 / (40 / 3.6)); the car is pushed
    # to the right (side force < 0) and rolled to the right (roll moment > 0). Rounding only.
    v = 40.0 / 3.6
    assert r.channel("MCF.wind.relative_speed")[-1] == pytest.approx(math.hypot(20.0, v), 1e-12)
    assert r.channel("MCF.wind.yaw_angle")[-1] == pytest.approx(math.atan2(20.0, v), 1e-12)
    assert r.channel("MCF.wind.side_force")[-1] < 0.0 < r.channel("MCF.wind.roll_moment")[-1]
    assert np.all(r.channel("MCF.wind.side_force")[:1] == 0.0)
    # The calm run records no wind channel at all.
    calm = monorail.simulate(one_car())
    assert not [c for c in calm.channels if ".wind." in c]
