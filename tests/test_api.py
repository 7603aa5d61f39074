"""User-facing behaviour of the monorail Python API and command line (not the physics).

The physics is checked in ``test_verification.py``; here we check types, shapes, defaults,
error messages, GIL release and the ``python -m monorail`` command.
"""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
import threading
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest

import monorail
from monorail import beam
from monorail.beam import (
    MovingForceResult,
    Section,
    Span,
    SprungMassResult,
    moving_force,
    moving_sprung_mass,
    zhai_critical_omega_h,
)
from monorail.verification import fryba_midspan_deflection

REPO = Path(__file__).resolve().parents[1]
NAN = float("nan")
INF = float("inf")

# A solid 1 m x 2 m concrete rectangle; small spans keep every run in milliseconds.
WIDTH, HEIGHT, E, NU, RHO = 1.0, 2.0, 3.0e10, 0.2, 2500.0
LENGTH = 20.0
FORCE, SPEED, DT = 1.0e5, 20.0, 1.0e-4
MASS, STIFFNESS = 1.0e4, 1.0e7


def rectangle(**overrides: float) -> Section:
    args = dict(
        width=WIDTH, height=HEIGHT, youngs_modulus=E, poisson=NU, density=RHO, damping_ratio=0.02
    )
    args.update(overrides)
    return Section.rectangle(**args)


def general_section(**overrides: float | None) -> Section:
    args: dict[str, float | None] = dict(
        youngs_modulus=3.5e10,
        shear_modulus=1.4e10,
        density=2600.0,
        area=1.2,
        inertia_vertical=0.25,
        inertia_lateral=0.08,
        torsion_constant=0.15,
    )
    args.update(overrides)
    return Section(**args)


@pytest.fixture(scope="module")
def section() -> Section:
    return rectangle()


@pytest.fixture(scope="module")
def span(section: Section) -> Span:
    return Span(LENGTH, section, n_modes=4)


@pytest.fixture(scope="module")
def euler_span(section: Section) -> Span:
    return Span(LENGTH, section, theory="euler", n_modes=4)


def assert_bad_argument(err: pytest.ExceptionInfo[ValueError], field: str, allowed: str) -> None:
    """The message starts with ``field:`` and states the allowed range."""
    msg = str(err.value)
    assert msg.startswith(f"{field}: "), msg
    assert "must be" in msg, msg
    assert allowed in msg, msg


def zhai_dt_limit(span: Span) -> float:
    """An upper bound of Zhai's stability limit from the span's highest kept frequency."""
    freqs = [span.frequencies(d) for d in ("vertical", "lateral", "torsion", "longitudinal")]
    if span.theory == "timoshenko":
        freqs += [span.frequencies(d, "shear") for d in ("vertical", "lateral")]
    omega_max = 2 * math.pi * max(float(f.max()) for f in freqs)
    return zhai_critical_omega_h(span.section.damping_ratio) / omega_max


# --- package -------------------------------------------------------------------------------


def test_version_is_nonempty_string_matching_cargo_workspace_version():
    with open(REPO / "Cargo.toml", "rb") as fh:
        cargo_version = tomllib.load(fh)["workspace"]["package"]["version"]
    assert isinstance(monorail.__version__, str)
    assert monorail.__version__
    assert monorail.__version__ == cargo_version


def test_simulation_error_subclasses_runtime_error_not_value_error():
    assert issubclass(monorail.SimulationError, RuntimeError)
    assert not issubclass(monorail.SimulationError, ValueError)
    assert monorail.SimulationError is monorail._native.SimulationError


def test_beam_module_exports_its_public_names():
    for name in beam.__all__:
        assert hasattr(beam, name), name


# --- Section -------------------------------------------------------------------------------


def test_section_constructor_getters_return_the_given_values():
    s = Section(
        youngs_modulus=3.5e10,
        shear_modulus=1.4e10,
        density=2600.0,
        area=1.2,
        inertia_vertical=0.25,
        inertia_lateral=0.08,
        torsion_constant=0.15,
        warping_constant=0.01,
        polar_inertia=0.4,
        shear_coefficient=0.7,
        damping_ratio=0.03,
        shear_centre_offset=-0.2,
    )
    assert s.youngs_modulus == 3.5e10
    assert s.shear_modulus == 1.4e10
    assert s.density == 2600.0
    assert s.area == 1.2
    assert s.inertia_vertical == 0.25
    assert s.inertia_lateral == 0.08
    assert s.torsion_constant == 0.15
    assert s.warping_constant == 0.01
    assert s.polar_inertia == 0.4
    assert s.shear_coefficient == 0.7
    assert s.damping_ratio == 0.03
    assert s.shear_centre_offset == -0.2


def test_section_constructor_defaults():
    s = general_section()
    assert s.warping_constant == 0.0
    assert s.shear_coefficient == pytest.approx(5.0 / 6.0, rel=1e-15)
    assert s.damping_ratio == 0.0
    assert s.shear_centre_offset == 0.0


def test_section_polar_inertia_defaults_to_sum_of_bending_inertias():
    s = general_section()
    assert s.polar_inertia == pytest.approx(s.inertia_vertical + s.inertia_lateral, rel=1e-15)
    r = rectangle()
    assert r.polar_inertia == pytest.approx(r.inertia_vertical + r.inertia_lateral, rel=1e-15)


def test_section_rectangle_getters_follow_width_and_height():
    s = Section.rectangle(0.5, 2.0, 3.0e10, 0.25, 2400.0, 0.05)
    assert s.youngs_modulus == 3.0e10
    assert s.density == 2400.0
    assert s.damping_ratio == 0.05
    assert s.area == pytest.approx(0.5 * 2.0, rel=1e-15)
    # vertical bending is about the lateral axis: b h^3 / 12; lateral: h b^3 / 12
    assert s.inertia_vertical == pytest.approx(0.5 * 2.0**3 / 12, rel=1e-14)
    assert s.inertia_lateral == pytest.approx(2.0 * 0.5**3 / 12, rel=1e-14)
    assert s.shear_modulus == pytest.approx(3.0e10 / (2 * 1.25), rel=1e-14)
    assert s.torsion_constant > 0
    assert s.shear_centre_offset == 0.0


def test_section_rectangle_damping_ratio_defaults_to_zero():
    assert Section.rectangle(WIDTH, HEIGHT, E, NU, RHO).damping_ratio == 0.0


def test_section_repr_mentions_class_and_fields():
    text = repr(rectangle())
    assert text.startswith("Section(")
    assert "youngs_modulus=" in text
    assert "damping_ratio=" in text


def test_section_is_immutable():
    s = rectangle()
    with pytest.raises(AttributeError):
        s.area = 3.0  # type: ignore[misc]


# --- Span ----------------------------------------------------------------------------------


def test_span_getters_and_defaults(section):
    sp = Span(LENGTH, section)
    assert sp.length == LENGTH
    assert sp.theory == "timoshenko"
    assert sp.n_modes == 10
    assert isinstance(sp.n_dof, int) and sp.n_dof > 0
    assert sp.section.area == section.area
    assert sp.section.youngs_modulus == section.youngs_modulus
    eu = Span(12.5, section, theory="euler", n_modes=3)
    assert (eu.length, eu.theory, eu.n_modes) == (12.5, "euler", 3)


def test_span_n_dof_grows_with_n_modes(section):
    assert Span(LENGTH, section, n_modes=6).n_dof > Span(LENGTH, section, n_modes=3).n_dof


def test_span_repr_mentions_class_length_and_theory(span):
    text = repr(span)
    assert text.startswith("Span(")
    assert "length=20" in text
    assert "timoshenko" in text
    assert "n_modes=4" in text


@pytest.mark.parametrize(
    ("theory", "direction", "spectrum"),
    [
        ("timoshenko", "vertical", "bending"),
        ("timoshenko", "lateral", "bending"),
        ("timoshenko", "vertical", "shear"),
        ("timoshenko", "lateral", "shear"),
        ("timoshenko", "torsion", "bending"),
        ("timoshenko", "longitudinal", "bending"),
        ("euler", "vertical", "bending"),
        ("euler", "lateral", "bending"),
        ("euler", "torsion", "bending"),
        ("euler", "longitudinal", "bending"),
    ],
)
def test_span_frequencies_is_1d_float64_c_contiguous_ascending_of_length_n_modes(
    section, theory, direction, spectrum
):
    n = 5
    f = Span(LENGTH, section, theory=theory, n_modes=n).frequencies(direction, spectrum)
    assert isinstance(f, np.ndarray)
    assert f.dtype == np.float64
    assert f.ndim == 1
    assert f.shape == (n,)
    assert f.flags["C_CONTIGUOUS"]
    assert np.all(np.isfinite(f))
    assert np.all(f > 0)
    assert np.all(np.diff(f) > 0)


def test_span_frequencies_spectrum_defaults_to_bending(span):
    np.testing.assert_array_equal(
        span.frequencies("vertical"), span.frequencies("vertical", "bending")
    )


@pytest.mark.parametrize("direction", ["vertical", "lateral"])
def test_span_shear_spectrum_on_euler_span_raises_value_error_about_spectrum(euler_span, direction):
    with pytest.raises(ValueError, match="spectrum") as err:
        euler_span.frequencies(direction, spectrum="shear")
    assert str(err.value).startswith("spectrum:")


@pytest.mark.parametrize("direction", ["torsion", "longitudinal"])
def test_span_shear_spectrum_of_torsion_or_longitudinal_raises_value_error(span, direction):
    with pytest.raises(ValueError) as err:
        span.frequencies(direction, spectrum="shear")
    assert str(err.value).startswith("spectrum:")


def test_span_unknown_direction_raises_value_error_listing_allowed(span):
    with pytest.raises(ValueError) as err:
        span.frequencies("up")
    msg = str(err.value)
    assert msg.startswith("direction:")
    for allowed in ("vertical", "lateral", "torsion", "longitudinal"):
        assert f'"{allowed}"' in msg
    assert '"up"' in msg


def test_span_unknown_spectrum_raises_value_error_listing_allowed(span):
    with pytest.raises(ValueError) as err:
        span.frequencies("vertical", spectrum="axial")
    msg = str(err.value)
    assert msg.startswith("spectrum:")
    assert '"bending"' in msg and '"shear"' in msg


def test_span_unknown_theory_raises_value_error_listing_allowed(section):
    with pytest.raises(ValueError) as err:
        Span(LENGTH, section, theory="rayleigh")
    msg = str(err.value)
    assert msg.startswith("theory:")
    assert '"timoshenko"' in msg and '"euler"' in msg
    assert '"rayleigh"' in msg


def test_moving_force_unknown_integrator_raises_value_error_listing_allowed(span):
    with pytest.raises(ValueError) as err:
        moving_force(span, FORCE, SPEED, DT, integrator="rk4")
    msg = str(err.value)
    assert msg.startswith("integrator:")
    for allowed in ("zhai", "newmark", "generalized_alpha"):
        assert f'"{allowed}"' in msg


def test_moving_sprung_mass_unknown_integrator_raises_value_error_listing_allowed(span):
    with pytest.raises(ValueError) as err:
        moving_sprung_mass(span, MASS, STIFFNESS, SPEED, DT, integrator="euler")
    msg = str(err.value)
    assert msg.startswith("integrator:")
    for allowed in ("zhai", "newmark", "generalized_alpha"):
        assert f'"{allowed}"' in msg


@pytest.mark.parametrize("direction", ["up", "torsion", "longitudinal"])
def test_moving_force_bad_direction_raises_value_error_listing_vertical_and_lateral(
    span, direction
):
    with pytest.raises(ValueError) as err:
        moving_force(span, FORCE, SPEED, DT, direction=direction)
    msg = str(err.value)
    assert msg.startswith("direction:")
    assert '"vertical"' in msg and '"lateral"' in msg


# --- bad inputs: ValueError naming the argument and its range -----------------------------


@pytest.mark.parametrize(
    ("length", "n_modes", "field", "allowed"),
    [
        (0.0, 3, "length", "> 0"),
        (-5.0, 3, "length", "> 0"),
        (NAN, 3, "length", "> 0"),
        (INF, 3, "length", "finite"),
        (LENGTH, 0, "n_modes", "[1, 200]"),
        (LENGTH, 201, "n_modes", "[1, 200]"),
        (LENGTH, -1, "n_modes", "[1, 200]"),
        (LENGTH, -100, "n_modes", "[1, 200]"),
    ],
)
def test_span_bad_input_raises_value_error_naming_argument(
    section, length, n_modes, field, allowed
):
    with pytest.raises(ValueError) as err:
        Span(length, section, n_modes=n_modes)
    assert_bad_argument(err, field, allowed)


@pytest.mark.parametrize(
    ("overrides", "field", "allowed"),
    [
        ({"width": 0.0}, "width", "> 0"),
        ({"width": -1.0}, "width", "> 0"),
        ({"width": NAN}, "width", "> 0"),
        ({"height": 0.0}, "height", "> 0"),
        ({"height": NAN}, "height", "> 0"),
        ({"youngs_modulus": 0.0}, "youngs_modulus", "> 0"),
        ({"youngs_modulus": NAN}, "youngs_modulus", "> 0"),
        ({"density": -1.0}, "density", "> 0"),
        ({"poisson": 0.5}, "poisson", "[0, 0.5)"),
        ({"poisson": NAN}, "poisson", "[0, 0.5)"),
        ({"damping_ratio": 1.0}, "damping_ratio", "[0, 1)"),
        ({"damping_ratio": 1.5}, "damping_ratio", "[0, 1)"),
        ({"damping_ratio": -0.01}, "damping_ratio", "[0, 1)"),
        ({"damping_ratio": NAN}, "damping_ratio", "[0, 1)"),
    ],
)
def test_section_rectangle_bad_input_raises_value_error_naming_argument(overrides, field, allowed):
    with pytest.raises(ValueError) as err:
        rectangle(**overrides)
    assert_bad_argument(err, field, allowed)


@pytest.mark.parametrize(
    ("overrides", "field", "allowed"),
    [
        ({"youngs_modulus": 0.0}, "youngs_modulus", "> 0"),
        ({"shear_modulus": -1.0}, "shear_modulus", "> 0"),
        ({"density": NAN}, "density", "> 0"),
        ({"area": 0.0}, "area", "> 0"),
        ({"inertia_vertical": 0.0}, "inertia_vertical", "> 0"),
        ({"inertia_lateral": NAN}, "inertia_lateral", "> 0"),
        ({"torsion_constant": -0.1}, "torsion_constant", "> 0"),
        ({"warping_constant": -1.0}, "warping_constant", ">= 0"),
        ({"polar_inertia": 0.0}, "polar_inertia", "> 0"),
        ({"shear_coefficient": 0.0}, "shear_coefficient", "[0.1, 1.5]"),
        ({"damping_ratio": 1.0}, "damping_ratio", "[0, 1)"),
        ({"damping_ratio": NAN}, "damping_ratio", "[0, 1)"),
        ({"shear_centre_offset": NAN}, "shear_centre_offset", "finite"),
    ],
)
def test_section_constructor_bad_input_raises_value_error_naming_argument(
    overrides, field, allowed
):
    with pytest.raises(ValueError) as err:
        general_section(**overrides)
    assert_bad_argument(err, field, allowed)


@pytest.mark.parametrize(
    ("overrides", "field", "allowed"),
    [
        ({"force": 0.0}, "force", "> 0"),
        ({"force": -1.0e5}, "force", "> 0"),
        ({"force": NAN}, "force", "> 0"),
        ({"speed": 0.0}, "speed", "> 0"),
        ({"speed": -20.0}, "speed", "> 0"),
        ({"speed": NAN}, "speed", "> 0"),
        ({"dt": 0.0}, "dt", "> 0"),
        ({"dt": -1.0e-4}, "dt", "> 0"),
        ({"dt": NAN}, "dt", "> 0"),
        ({"t_end": 0.0}, "t_end", "> 0"),
        ({"t_end": NAN}, "t_end", "> 0"),
    ],
)
def test_moving_force_bad_input_raises_value_error_naming_argument(span, overrides, field, allowed):
    args = dict(force=FORCE, speed=SPEED, dt=DT)
    args.update(overrides)
    with pytest.raises(ValueError) as err:
        moving_force(span, **args)
    assert_bad_argument(err, field, allowed)


@pytest.mark.parametrize(
    ("overrides", "field", "allowed"),
    [
        ({"mass": 0.0}, "mass", "> 0"),
        ({"mass": -1.0}, "mass", "> 0"),
        ({"mass": NAN}, "mass", "> 0"),
        ({"stiffness": 0.0}, "stiffness", "> 0"),
        ({"stiffness": -1.0e7}, "stiffness", "> 0"),
        ({"stiffness": NAN}, "stiffness", "> 0"),
        ({"damping": -1.0}, "damping", ">= 0"),
        ({"damping": NAN}, "damping", ">= 0"),
        ({"speed": 0.0}, "speed", "> 0"),
        ({"speed": NAN}, "speed", "> 0"),
        ({"dt": 0.0}, "dt", "> 0"),
        ({"dt": NAN}, "dt", "> 0"),
        ({"gravity": -9.81}, "gravity", ">= 0"),
        ({"gravity": NAN}, "gravity", ">= 0"),
    ],
)
def test_moving_sprung_mass_bad_input_raises_value_error_naming_argument(
    span, overrides, field, allowed
):
    args = dict(mass=MASS, stiffness=STIFFNESS, speed=SPEED, dt=DT)
    args.update(overrides)
    with pytest.raises(ValueError) as err:
        moving_sprung_mass(span, **args)
    assert_bad_argument(err, field, allowed)


@pytest.mark.parametrize("damping_ratio", [1.0, 2.0, -0.1, NAN])
def test_zhai_critical_omega_h_bad_damping_ratio_raises_value_error(damping_ratio):
    with pytest.raises(ValueError) as err:
        zhai_critical_omega_h(damping_ratio)
    assert_bad_argument(err, "damping_ratio", "[0, 1)")


# --- explicit stability limit --------------------------------------------------------------


def test_moving_force_with_zhai_is_not_limited_by_the_beam_modes(euler_span, section):
    # Zhai's method advances the beam's modal blocks exactly under the linearly extrapolated
    # force, so steps of ten and five times the beam's explicit limit are stable. Reference:
    # Fryba's closed-form modal series at the same instants. What error is left (the
    # extrapolation of the modal force, the constant-force first step) is second order: halving
    # the step must cut the peak's error by at least 3 (4 in the limit; the peak moves between
    # samples) and the larger step's error stays below 1 %.
    errors = []
    for factor in (10.0, 5.0):
        res = moving_force(euler_span, FORCE, SPEED, factor * zhai_dt_limit(euler_span))
        ref = fryba_midspan_deflection(res.t, section, LENGTH, FORCE, SPEED, 4)
        errors.append(abs(np.max(res.midspan_deflection) / np.max(ref) - 1))
    assert errors[0] < 1e-2, errors
    assert errors[1] < errors[0] / 3, errors


@pytest.mark.parametrize("integrator", ["newmark", "generalized_alpha"])
def test_moving_force_dt_above_zhai_limit_runs_with_implicit_integrator(span, integrator):
    dt = 2.0 * zhai_dt_limit(span)
    res = moving_force(span, FORCE, SPEED, dt, integrator=integrator)
    assert res.t.size > 1
    assert np.all(np.isfinite(res.midspan_deflection))
    assert np.all(np.isfinite(res.midspan_acceleration))


def test_moving_sprung_mass_dt_above_zhai_limit_raises_value_error_and_runs_implicitly(span):
    # The mass on its spring stays explicit: its limit is below 2 / sqrt(k / m).
    dt = 1.5 * 2.0 / math.sqrt(STIFFNESS / MASS)
    with pytest.raises(ValueError) as err:
        moving_sprung_mass(span, MASS, STIFFNESS, SPEED, dt)
    assert str(err.value).startswith("dt:")
    assert "stability limit" in str(err.value)
    res = moving_sprung_mass(span, MASS, STIFFNESS, SPEED, dt, integrator="newmark")
    assert np.all(np.isfinite(res.mass_displacement))


def test_moving_force_dt_just_below_zhai_limit_bound_runs(span):
    # the highest frequency bounds the limit from above, so half of it must be accepted, and
    # the run must stay bounded: its peak mid-span deflection lies between the static
    # deflection of the force at mid-span on the Euler beam, F L^3 / (48 E I) (the
    # Timoshenko beam is softer still; four modes hold over 99 % of it), and twice that, the
    # bound of a moving constant force's dynamic amplification (about 1.7 at most, Fryba).
    res = moving_force(span, FORCE, SPEED, 0.5 * zhai_dt_limit(span))
    static = FORCE * LENGTH**3 / (48 * span.section.youngs_modulus * span.section.inertia_vertical)
    assert 0.99 * static < res.midspan_deflection.max() < 2.0 * static


# --- moving_force results ------------------------------------------------------------------


@pytest.mark.parametrize("integrator", ["zhai", "newmark", "generalized_alpha"])
@pytest.mark.parametrize("direction", ["vertical", "lateral"])
def test_moving_force_returns_frozen_result_of_equal_length_float_arrays(
    span, integrator, direction
):
    res = moving_force(span, FORCE, SPEED, DT, integrator=integrator, direction=direction)
    assert isinstance(res, MovingForceResult)
    assert dataclasses.is_dataclass(res)
    fields = [f.name for f in dataclasses.fields(res)]
    assert fields == ["t", "load_position", "midspan_deflection", "midspan_acceleration"]
    n = res.t.size
    assert n > 1
    for name in fields:
        arr = getattr(res, name)
        assert isinstance(arr, np.ndarray), name
        assert arr.dtype == np.float64, name
        assert arr.shape == (n,), name
        assert np.all(np.isfinite(arr)), name
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.t = np.zeros(3)  # type: ignore[misc]


@pytest.mark.parametrize(
    ("length", "speed", "dt"),
    [
        (20.0, 20.0, 1.0e-4),  # exit time an exact multiple of dt
        (20.0, 27.0, 1.1e-4),  # exit time between two steps
        (32.5, 33.3, 2.0e-4),
    ],
)
def test_moving_force_default_t_end_stops_one_step_after_the_load_leaves(
    section, length, speed, dt
):
    sp = Span(length, section, n_modes=3)
    res = moving_force(sp, FORCE, speed, dt)
    assert res.t[0] == 0.0
    assert res.load_position[0] == 0.0
    np.testing.assert_allclose(np.diff(res.t), dt, rtol=1e-9)
    np.testing.assert_allclose(res.t, np.arange(res.t.size) * dt, rtol=0, atol=1e-12)
    np.testing.assert_allclose(res.load_position, speed * res.t, rtol=1e-12, atol=1e-12)
    assert res.load_position[-1] >= length
    assert res.load_position[-1] < length + speed * dt
    assert res.load_position[-2] < length


@pytest.mark.parametrize("t_end", [0.37, 2.5])  # before and after the exit at t = 1 s
def test_moving_force_explicit_t_end_is_respected(span, t_end):
    dt = 1.0e-3
    res = moving_force(span, FORCE, SPEED, dt, integrator="newmark", t_end=t_end)
    assert res.t[0] == 0.0
    np.testing.assert_allclose(np.diff(res.t), dt, rtol=1e-9)
    assert t_end <= res.t[-1] < t_end + dt
    assert res.t[-2] < t_end
    np.testing.assert_allclose(res.load_position[-1], SPEED * res.t[-1], rtol=1e-12)


def test_moving_force_beam_starts_at_rest(span):
    res = moving_force(span, FORCE, SPEED, DT)
    assert res.midspan_deflection[0] == 0.0


def test_moving_force_deflection_is_positive_along_the_force(span):
    for direction in ("vertical", "lateral"):
        res = moving_force(span, FORCE, SPEED, DT, direction=direction)
        assert res.midspan_deflection.max() > 0
        assert res.midspan_deflection.max() > -res.midspan_deflection.min()


# --- moving_sprung_mass results ------------------------------------------------------------


@pytest.mark.parametrize("integrator", ["zhai", "newmark", "generalized_alpha"])
def test_moving_sprung_mass_returns_frozen_result_of_equal_length_float_arrays(span, integrator):
    res = moving_sprung_mass(span, MASS, STIFFNESS, SPEED, DT, damping=1.0e4, integrator=integrator)
    assert isinstance(res, SprungMassResult)
    fields = [f.name for f in dataclasses.fields(res)]
    assert fields == ["t", "midspan_deflection", "mass_displacement", "mass_acceleration"]
    n = res.t.size
    assert n > 1
    for name in fields:
        arr = getattr(res, name)
        assert isinstance(arr, np.ndarray), name
        assert arr.dtype == np.float64, name
        assert arr.shape == (n,), name
        assert np.all(np.isfinite(arr)), name
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.mass_displacement = np.zeros(3)  # type: ignore[misc]


@pytest.mark.parametrize(("speed", "dt"), [(20.0, 1.0e-4), (27.0, 1.1e-4)])
def test_moving_sprung_mass_runs_from_zero_until_the_mass_leaves(span, speed, dt):
    res = moving_sprung_mass(span, MASS, STIFFNESS, speed, dt)
    assert res.t[0] == 0.0
    np.testing.assert_allclose(np.diff(res.t), dt, rtol=1e-9)
    exit_time = span.length / speed
    assert exit_time <= res.t[-1] + 1e-12
    assert res.t[-1] < exit_time + dt
    assert res.t[-2] < exit_time
    assert res.midspan_deflection[0] == 0.0
    assert res.mass_displacement[0] == 0.0


def test_moving_sprung_mass_accepts_zero_damping_and_zero_gravity(span):
    res = moving_sprung_mass(span, MASS, STIFFNESS, SPEED, DT, damping=0.0, gravity=0.0)
    # no weight, no road roughness, starting at rest: nothing moves
    np.testing.assert_array_equal(res.midspan_deflection, 0.0)
    np.testing.assert_array_equal(res.mass_displacement, 0.0)


# --- Zhai's stability limit ----------------------------------------------------------------


def test_zhai_critical_omega_h_is_two_for_an_undamped_mode():
    assert zhai_critical_omega_h(0.0) == pytest.approx(2.0, abs=1e-6)
    assert beam.zhai_critical_omega_h(0.0, psi=0.5, phi=0.5) == pytest.approx(2.0, abs=1e-6)
    assert isinstance(zhai_critical_omega_h(0.0), float)


def test_zhai_critical_omega_h_decreases_with_damping_ratio():
    ratios = [0.0, 0.01, 0.02, 0.05, 0.1, 0.3, 0.6, 0.9, 0.99]
    limits = [zhai_critical_omega_h(xi) for xi in ratios]
    assert all(w > 0 for w in limits)
    assert all(a > b for a, b in zip(limits, limits[1:], strict=False))


# --- GIL release ---------------------------------------------------------------------------


def test_moving_force_releases_the_gil_during_a_long_run(section):
    # 250k explicit steps on 20 modes per call: a fraction of a second of native work
    long_span = Span(LENGTH, section, n_modes=20)
    count = 0
    started = threading.Event()
    stop = threading.Event()

    def spin() -> None:
        nonlocal count
        started.set()
        while not stop.is_set():
            count += 1

    worker = threading.Thread(target=spin, daemon=True)
    worker.start()
    try:
        assert started.wait(5.0)
        # calibrate: how fast does the thread count while this one sleeps (GIL released)?
        c0, t0 = count, time.perf_counter()
        time.sleep(0.1)
        rate = (count - c0) / (time.perf_counter() - t0)

        # repeat the native call until the window is long enough to judge (a faster build
        # makes one call shorter; the verdict must not depend on it)
        before, t0 = count, time.perf_counter()
        calls = 0
        while True:
            res = moving_force(long_span, FORCE, 8.0, 1.0e-5)
            calls += 1
            elapsed = time.perf_counter() - t0
            if elapsed > 0.3 or calls >= 50:
                break
        during = count - before
    finally:
        stop.set()
        worker.join(5.0)
    assert res.t.size > 200_000
    assert elapsed > 0.3, f"{calls} runs too short to tell ({elapsed:.3f} s)"
    assert during > 1000, f"counter advanced only {during} times in {elapsed:.3f} s"
    # With the GIL held the thread still gets the switch intervals around the call (measured:
    # ~4 % of its free rate, i.e. far more than 1000 counts), so also demand a real share.
    assert during > 0.2 * rate * elapsed, (during, rate, elapsed)


# --- command line --------------------------------------------------------------------------


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "monorail", *args],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )


def test_cli_json_prints_a_passing_verification_report():
    proc = run_cli("verify", "--json")
    assert proc.returncode == 0, proc.stderr
    rows = json.loads(proc.stdout)
    assert isinstance(rows, list) and rows
    keys = {"check", "reference", "computed", "relative_error", "tolerance", "passed"}
    for row in rows:
        assert isinstance(row, dict)
        assert set(row) == keys
        assert isinstance(row["check"], str)
        assert row["passed"] is True


def test_cli_version_prints_the_package_version():
    proc = run_cli("--version")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == f"monorail {monorail.__version__}"


def test_cli_table_report_passes():
    proc = run_cli("verify")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(f"monorail {monorail.__version__}")
    assert " 0 failed" in proc.stdout


def test_cli_without_a_command_prints_its_help():
    proc = run_cli()
    assert proc.returncode == 0, proc.stderr
    for command in ("run", "init", "presets", "modes", "verify"):
        assert command in proc.stdout


def test_package_namespace_holds_only_the_public_api():
    # Helper imports of the package and of the submodules it re-exports stay private.
    import importlib

    helpers = {"np", "npt", "Callable", "annotations"}
    for module in (monorail, beam, monorail.evaluation, monorail.track, monorail.verification):
        public = {n for n in dir(module) if not n.startswith("_")}
        assert not public & helpers, (module.__name__, public & helpers)
    # Every submodule shows only its __all__ (no json, Path, Any, dataclass, np ...) in dir(),
    # and each name it lists exists.
    submodules = (
        *("beam", "cli", "evaluation", "plot", "results", "scenario", "template", "track"),
        *("study", "paper", "reproduction"),
    )
    for name in (*submodules, "verification"):
        module = importlib.import_module(f"monorail.{name}")
        public = {n for n in dir(module) if not n.startswith("_")}
        assert public == set(module.__all__), (name, public ^ set(module.__all__))
        assert all(hasattr(module, n) for n in module.__all__), name
    # Everything else public at the top level is in __all__ or one of the package's modules.
    public = {n for n in dir(monorail) if not n.startswith("_")}
    modules = {n for n in public if getattr(monorail, n).__name__ == f"monorail.{n}"}
    assert public - modules <= set(monorail.__all__), public - modules - set(monorail.__all__)
    assert all(hasattr(monorail, name) for name in monorail.__all__)
