"""Reliability of the array and scalar arguments of the public Python functions.

A table of bad inputs, one per case: each is refused with a one-line ``ValueError`` that
starts with the argument's name, states what is allowed and echoes the value. Then the
scalar-in / float-out rule (as NumPy's ufuncs: a scalar in gives a Python float, an array in
an array of its shape), and valid inputs still giving their closed forms.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import monorail
from monorail import beam, evaluation, track, verification

NAN, INF = float("nan"), float("inf")
TINY = 5e-324  # the smallest subnormal
FS = 200.0
SIGNAL = np.sin(2 * np.pi * 2.0 * np.arange(2000) / FS)
SMALL = monorail.Scenario.default().replace(
    train={"cars": 1},
    route={"n_spans": 1},
    solver={"t_end": 1.0},
    irregularity={"enabled": False},
)


def section(**overrides: Any) -> beam.Section:
    args: dict[str, Any] = dict(
        youngs_modulus=3.5e10,
        shear_modulus=1.4e10,
        density=2600.0,
        area=1.2,
        inertia_vertical=0.25,
        inertia_lateral=0.08,
        torsion_constant=0.15,
    )
    args.update(overrides)
    return beam.Section(**args)


def rectangle(**overrides: Any) -> beam.Section:
    args: dict[str, Any] = dict(
        width=0.85, height=1.5, youngs_modulus=35.5e9, poisson=0.2, density=2600.0
    )
    args.update(overrides)
    return beam.Section.rectangle(**args)


def span(**overrides: Any) -> beam.Span:
    args: dict[str, Any] = dict(length=22.0, section=rectangle(), theory="euler", n_modes=3)
    args.update(overrides)
    return beam.Span(**args)


def moving_force(**overrides: Any) -> beam.MovingForceResult:
    args: dict[str, Any] = dict(span=span(), force=1e5, speed=20.0, dt=1e-3)
    args.update(overrides)
    return beam.moving_force(**args)


def sprung_mass(**overrides: Any) -> beam.SprungMassResult:
    args: dict[str, Any] = dict(span=span(), mass=1e4, stiffness=1e6, speed=20.0, dt=1e-3)
    args.update(overrides)
    return beam.moving_sprung_mass(**args)


def irregularity(**overrides: Any) -> tuple[np.ndarray, np.ndarray]:
    args: dict[str, Any] = dict(spectrum="running", length=50.0, dx=0.1, seed=1)
    args.update(overrides)
    return track.irregularity(**args)


def sperling(**overrides: Any) -> float:
    args: dict[str, Any] = dict(acceleration=SIGNAL, sample_rate=FS, direction="vertical")
    args.update(overrides)
    return monorail.sperling(**args)


_RESULT: list[monorail.Result] = []


def result() -> monorail.Result:
    """A short run (one car, one span, 1 s), made once."""
    if not _RESULT:
        _RESULT.append(monorail.simulate(SMALL))
    return _RESULT[0]


RUNNING = track.psd("running")
ALIGNMENT = track.Alignment.compound()

# (id, call, the argument the message must name, text the message must contain)
CASES: list[tuple[str, Callable[[], Any], str, str]] = [
    # --- 1. frequencies: finite and >= 0 ------------------------------------------------
    (
        "sperling weighting nan",
        lambda: evaluation.sperling_weighting("vertical", [NAN]),
        "frequency",
        "got nan",
    ),
    (
        "sperling weighting inf",
        lambda: evaluation.sperling_weighting("vertical", [1.0, INF]),
        "frequency",
        "index 1",
    ),
    (
        "sperling weighting negative",
        lambda: evaluation.sperling_weighting("lateral", -1.0),
        "frequency",
        ">= 0",
    ),
    ("iso gain nan inf", lambda: evaluation.iso2631_gain("Wk", [NAN, INF]), "frequency", "got nan"),
    ("iso gain negative", lambda: evaluation.iso2631_gain("Wd", -0.5), "frequency", "got -0.5"),
    (
        "iso gain nan 2-D",
        lambda: evaluation.iso2631_gain("Wd", [[1.0, NAN]]),
        "frequency",
        "index (0, 1)",
    ),
    # --- 3. a Sperling index is finite and >= 0 -----------------------------------------
    ("grade nan", lambda: evaluation.sperling_grade(NAN), "index", "got nan"),
    ("grade negative", lambda: evaluation.sperling_grade(-1), "index", "got -1"),
    ("grade inf", lambda: evaluation.sperling_grade(INF), "index", ">= 0"),
    ("grade string", lambda: evaluation.sperling_grade("2.5"), "index", "'2.5'"),
    ("grade bool", lambda: evaluation.sperling_grade(True), "index", "True"),
    ("grade array", lambda: evaluation.sperling_grade(np.array([2.0, 3.0])), "index", "number"),
    # --- 4. PSD: Omega in rad/m, finite and >= 0 ----------------------------------------
    ("psd negative", lambda: RUNNING(-1.0), "omega", "(rad/m)"),
    ("psd inf", lambda: RUNNING(INF), "omega", "got inf"),
    ("psd negative in array", lambda: RUNNING([1.0, -2.0]), "omega", "index 1"),
    ("psd bool", lambda: RUNNING(np.array([True])), "omega", "boolean"),
    # --- 5. dtypes and dimensions -------------------------------------------------------
    ("sperling bool", lambda: sperling(acceleration=SIGNAL > 0), "acceleration", "boolean"),
    (
        "sperling object",
        lambda: sperling(acceleration=np.array([1.0, None] * 50)),
        "acceleration",
        "dtype object",
    ),
    ("sperling strings", lambda: sperling(acceleration=["1.0"] * 100), "acceleration", "dtype <U3"),
    (
        "sperling ragged",
        lambda: sperling(acceleration=[[1.0], [1.0, 2.0]]),
        "acceleration",
        "array",
    ),
    ("sperling 2-D", lambda: sperling(acceleration=SIGNAL.reshape(2, -1)), "acceleration", "1-D"),
    (
        "sperling nan sample",
        lambda: sperling(acceleration=np.r_[SIGNAL, NAN]),
        "acceleration",
        "index 2000",
    ),
    (
        "sperling 3 samples",
        lambda: sperling(acceleration=[0.0, 1.0, 0.0]),
        "acceleration",
        "at least 8 samples",
    ),
    (
        "iso rms bool",
        lambda: evaluation.iso2631_weighted_rms(SIGNAL > 0, FS, "Wk"),
        "acceleration",
        "boolean",
    ),
    (
        "iso rms complex",
        lambda: evaluation.iso2631_weighted_rms(SIGNAL + 1j, FS, "Wk"),
        "acceleration",
        "complex",
    ),
    (
        "lowpass object",
        lambda: evaluation.lowpass(np.array(list(SIGNAL), dtype=object), FS, 10.0),
        "signal",
        "object",
    ),
    (
        "spectrum strings",
        lambda: evaluation.amplitude_spectrum(np.array(["a"] * 8), FS),
        "signal",
        "dtype",
    ),
    ("spectrum 0-D", lambda: evaluation.amplitude_spectrum(1.0, FS), "signal", "1-D"),
    ("tire bool", lambda: evaluation.tire_indices(np.ones(5, dtype=bool), 1.0), "force", "boolean"),
    ("tire empty", lambda: evaluation.tire_indices([], 1.0), "force", "at least 1"),
    (
        "acceleration inf",
        lambda: evaluation.acceleration_indices([0.0, INF], FS),
        "acceleration",
        "got inf",
    ),
    (
        "amplification bool",
        lambda: evaluation.dynamic_amplification(np.ones(3, bool), np.ones(3)),
        "response",
        "boolean",
    ),
    (
        "amplification nan",
        lambda: evaluation.dynamic_amplification(np.ones(3), [1.0, NAN]),
        "reference",
        "got nan",
    ),
    ("alignment bool", lambda: ALIGNMENT.curvature(np.array([True])), "s", "boolean"),
    ("alignment complex", lambda: ALIGNMENT.grade(1j), "s", "complex"),
    # --- 6. complex or 2-D tables and weightings: ValueError, not TypeError -------------
    ("table complex omega", lambda: track.psd_table([1.0, 2j], [1e-6, 1e-7]), "omega", "complex"),
    (
        "table 2-D omega",
        lambda: track.psd_table([[1.0, 2.0], [3.0, 4.0]], [1e-6, 1e-7]),
        "omega",
        "1-D",
    ),
    ("table complex values", lambda: track.psd_table([1.0, 2.0], [1e-6, 1j]), "values", "complex"),
    ("table 2-D values", lambda: track.psd_table([1.0, 2.0], [[1e-6, 1e-7]]), "values", "1-D"),
    ("table nan omega", lambda: track.psd_table([1.0, NAN], [1e-6, 1e-7]), "omega", "got nan"),
    (
        "weighting complex",
        lambda: evaluation.sperling_weighting("vertical", [1j]),
        "frequency",
        "complex",
    ),
    (
        "weighting strings",
        lambda: evaluation.sperling_weighting("vertical", ["1"]),
        "frequency",
        "dtype",
    ),
    (
        "gain complex",
        lambda: evaluation.iso2631_gain("Wk", np.array([1 + 1j])),
        "frequency",
        "complex",
    ),
    # --- 7. settings of the indices: physical ranges, no subnormals ---------------------
    (
        "indices lowpass subnormal",
        lambda: result().indices(lowpass_hz=TINY),
        "lowpass_hz",
        "5e-324",
    ),
    (
        "indices lowpass above nyquist",
        lambda: result().indices(lowpass_hz=600.0),
        "lowpass_hz",
        "500)",
    ),
    ("indices lowpass nan", lambda: result().indices(lowpass_hz=NAN), "lowpass_hz", "[0.1,"),
    ("indices lowpass string", lambda: result().indices(lowpass_hz="5"), "lowpass_hz", "'5'"),
    (
        "indices segment subnormal",
        lambda: result().indices(segment=TINY),
        "segment",
        "[0.001, 1e4]",
    ),
    ("indices band subnormal", lambda: result().indices(band=(TINY, 40.0)), "band", "0.1 <= low"),
    ("indices band huge", lambda: result().indices(band=(0.5, 1e308)), "band", "<= 1000"),
    ("indices band reversed", lambda: result().indices(band=(40.0, 0.5)), "band", "low < high"),
    ("indices method", lambda: result().indices(method=1), "method", '"fft"'),
    ("sperling segment subnormal", lambda: sperling(segment=TINY), "segment", "(s)"),
    ("sperling band subnormal", lambda: sperling(band=(TINY, 40.0)), "band", "(Hz)"),
    ("sperling band one value", lambda: sperling(band=(0.5,)), "band", "(0.5,)"),
    ("sperling rate negative", lambda: sperling(sample_rate=-FS), "sample_rate", "[1, 1e6]"),
    ("sperling rate inf", lambda: sperling(sample_rate=INF), "sample_rate", "got inf"),
    ("sperling rate huge", lambda: sperling(sample_rate=1e300), "sample_rate", "1e+300"),
    ("sperling direction", lambda: sperling(direction=None), "direction", "None"),
    (
        "iso rms rate subnormal",
        lambda: evaluation.iso2631_weighted_rms(SIGNAL, TINY, "Wk"),
        "sample_rate",
        "5e-324",
    ),
    ("iso weighting", lambda: evaluation.iso2631_gain(1, 1.0), "weighting", '"Wk"'),
    (
        "lowpass cutoff subnormal",
        lambda: evaluation.lowpass(SIGNAL, FS, TINY),
        "cutoff",
        "[0.1, 100)",
    ),
    ("lowpass cutoff nyquist", lambda: evaluation.lowpass(SIGNAL, FS, 100.0), "cutoff", "got 100"),
    (
        "spectrum rate subnormal",
        lambda: evaluation.amplitude_spectrum(SIGNAL, TINY),
        "sample_rate",
        "(Hz)",
    ),
    (
        "acceleration cutoff tiny",
        lambda: evaluation.acceleration_indices(SIGNAL, FS, 1e-300),
        "cutoff",
        "1e-300",
    ),
    (
        "tire static subnormal",
        lambda: evaluation.tire_indices(np.ones(4), TINY),
        "static_force",
        "(N)",
    ),
    (
        "study lowpass subnormal",
        lambda: monorail.monte_carlo(SMALL, 1, lowpass_hz=TINY, progress=False),
        "lowpass_hz",
        "5e-324",
    ),
    (
        "study segment subnormal",
        lambda: monorail.monte_carlo(SMALL, 1, segment=TINY, progress=False),
        "segment",
        "5e-324",
    ),
    (
        "study band subnormal",
        lambda: monorail.monte_carlo(SMALL, 1, band=(TINY, 40.0), progress=False),
        "band",
        "0.1 <= low",
    ),
    # --- 8. the beam API: physical ranges -----------------------------------------------
    ("E subnormal", lambda: section(youngs_modulus=TINY), "youngs_modulus", "[1e8, 1e12] (Pa)"),
    ("E huge", lambda: section(youngs_modulus=1e308), "youngs_modulus", "1e+308"),
    ("G subnormal", lambda: section(shear_modulus=TINY), "shear_modulus", "[1e7, 1e12]"),
    ("density huge", lambda: section(density=1e308), "density", "[100, 2e4] (kg/m^3)"),
    ("area huge", lambda: section(area=1e300), "area", "(m^2)"),
    ("inertia subnormal", lambda: section(inertia_vertical=1e-320), "inertia_vertical", "(m^4)"),
    ("inertia lateral huge", lambda: section(inertia_lateral=1e30), "inertia_lateral", "1e8"),
    ("torsion subnormal", lambda: section(torsion_constant=TINY), "torsion_constant", "(m^4)"),
    ("warping huge", lambda: section(warping_constant=1e300), "warping_constant", "(m^6)"),
    ("polar subnormal", lambda: section(polar_inertia=TINY), "polar_inertia", "(m^4)"),
    ("kappa subnormal", lambda: section(shear_coefficient=TINY), "shear_coefficient", "[0.1, 1.5]"),
    ("offset huge", lambda: section(shear_centre_offset=1e308), "shear_centre_offset", "(m)"),
    ("section string", lambda: section(area="1.2"), "area", "'1.2'"),
    ("section complex", lambda: section(density=2600 + 0j), "density", "real number"),
    ("width subnormal", lambda: rectangle(width=TINY), "width", "[0.01, 100] (m)"),
    ("height huge", lambda: rectangle(height=1e300), "height", "(m)"),
    ("poisson negative", lambda: rectangle(poisson=-0.9), "poisson", "[0, 0.5)"),
    ("rectangle E bool", lambda: rectangle(youngs_modulus=True), "youngs_modulus", "True"),
    ("span length huge", lambda: span(length=1e308), "length", "[0.1, 1000] (m)"),
    ("span length subnormal", lambda: span(length=TINY), "length", "5e-324"),
    ("span section", lambda: span(section="concrete"), "section", "str"),
    ("span theory", lambda: span(theory=None), "theory", '"euler"'),
    ("frequencies direction", lambda: span().frequencies(1), "direction", '"torsion"'),
    ("force huge", lambda: moving_force(force=1e308), "force", "[1, 1e8] (N)"),
    ("speed tiny", lambda: moving_force(speed=1e-300), "speed", "(m/s)"),
    ("speed huge", lambda: moving_force(speed=1e300), "speed", "1000]"),
    ("dt subnormal", lambda: moving_force(dt=TINY), "dt", "[1e-7, 1] (s)"),
    ("t_end subnormal", lambda: moving_force(t_end=TINY), "t_end", "(s)"),
    ("moving force span", lambda: beam.moving_force("span", 1e5, 20.0, 1e-3), "span", "Span"),
    ("mass huge", lambda: sprung_mass(mass=1e300), "mass", "[1, 1e6] (kg)"),
    ("stiffness subnormal", lambda: sprung_mass(stiffness=TINY), "stiffness", "(N/m)"),
    ("damping huge", lambda: sprung_mass(damping=1e300), "damping", "[0, 1e9]"),
    ("gravity huge", lambda: sprung_mass(gravity=1e300), "gravity", "[0, 100]"),
    ("zhai psi subnormal", lambda: beam.zhai_critical_omega_h(0.0, psi=TINY), "psi", "[0.01, 1]"),
    ("zhai phi string", lambda: beam.zhai_critical_omega_h(0.0, phi="0.5"), "phi", "'0.5'"),
    (
        "fryba negative time",
        lambda: verification.fryba_midspan_deflection([0.0, -1.0], rectangle(), 22.0, 1e5, 20.0, 3),
        "t",
        "index 1",
    ),
    (
        "fryba n_modes 2**64",
        lambda: verification.fryba_midspan_deflection([0.0], rectangle(), 22.0, 1e5, 20.0, 2**64),
        "n_modes",
        "[1, 200]",
    ),
    (
        "timoshenko plane",
        lambda: verification.timoshenko_frequencies(rectangle(), 22.0, 3, plane="up"),
        "plane",
        "'up'",
    ),
    # --- 9. integers out of range: ValueError (not OverflowError), the value echoed -----
    ("seed 2**64", lambda: irregularity(seed=2**64), "seed", "got 18446744073709551616"),
    ("seed negative", lambda: irregularity(seed=-1), "seed", "got -1"),
    ("seed float", lambda: irregularity(seed=1.5), "seed", "got 1.5"),
    ("seed bool", lambda: irregularity(seed=True), "seed", "got True"),
    ("harmonics 2**64", lambda: irregularity(harmonics=2**64), "harmonics", "[1, 1000000]"),
    ("harmonics -1", lambda: irregularity(harmonics=-1), "harmonics", "got -1"),
    ("harmonics 0", lambda: irregularity(harmonics=0), "harmonics", "got 0"),
    ("n_modes 2**64", lambda: span(n_modes=2**64), "n_modes", "got 18446744073709551616"),
    ("n_modes -1", lambda: span(n_modes=-1), "n_modes", "got -1"),
    ("n_modes float", lambda: span(n_modes=4.0), "n_modes", "[1, 200]"),
    (
        "n_modes numpy huge",
        lambda: span(n_modes=np.uint64(2**63)),
        "n_modes",
        "9223372036854775808",
    ),
    # --- the rest of the track API ------------------------------------------------------
    ("irregularity length tiny", lambda: irregularity(length=1e-300), "length", "[0.01, 1e6] (m)"),
    ("irregularity dx subnormal", lambda: irregularity(dx=TINY), "dx", ">= 1e-4 (m)"),
    ("irregularity scale huge", lambda: irregularity(scale=1e300), "scale", "[0, 100]"),
    ("irregularity jitter", lambda: irregularity(jitter="yes"), "jitter", "True or False"),
    ("irregularity spectrum", lambda: irregularity(spectrum=3), "spectrum", "Psd"),
    (
        "psd wavelength string",
        lambda: track.psd("running", wavelength_min="0.5"),
        "wavelength_min",
        "'0.5'",
    ),
    (
        "psd wavelength subnormal",
        lambda: track.psd("running", wavelength_max=TINY),
        "wavelength_max",
        "(m)",
    ),
    ("psd two_sided", lambda: track.psd("running", two_sided=1), "two_sided", "True or False"),
    ("psd name", lambda: track.psd(None), "psd", '"running"'),
    (
        "compound vertical radius tiny",
        lambda: track.Alignment.compound(vertical_radius=1e-300),
        "alignment.vertical_radius",
        "[10, 1e6] (m)",
    ),
    (
        "compound design speed huge",
        lambda: track.Alignment.compound(design_speed_kmh=1e300),
        "alignment.design_speed_kmh",
        "(km/h)",
    ),
    (
        "compound radius string",
        lambda: track.Alignment.compound(radius="100"),
        "alignment.radius",
        "'100'",
    ),
]


@pytest.mark.parametrize(
    ("call", "name", "text"), [c[1:] for c in CASES], ids=[c[0] for c in CASES]
)
def test_a_bad_input_is_refused_in_one_line_naming_the_argument(
    call: Callable[[], Any], name: str, text: str
) -> None:
    with pytest.raises(ValueError, match=f"^{re.escape(name)}: ") as err:
        call()
    message = str(err.value)
    assert "\n" not in message, message
    assert len(message) < 400, message
    assert "must be" in message and "got" in message, message  # the range, then the value
    assert text in message, message


def test_the_table_has_a_case_per_class_and_at_least_thirty() -> None:
    assert len(CASES) >= 30
    assert len({c[0] for c in CASES}) == len(CASES)


# --- 2. scalar in, Python float out; array in, array of the same shape out ---------------

FUNCTIONS: list[tuple[str, Callable[[Any], Any]]] = [
    ("sperling_weighting vertical", lambda f: evaluation.sperling_weighting("vertical", f)),
    ("sperling_weighting lateral", lambda f: evaluation.sperling_weighting("lateral", f)),
    ("iso2631_gain Wk", lambda f: evaluation.iso2631_gain("Wk", f)),
    ("iso2631_gain Wd", lambda f: evaluation.iso2631_gain("Wd", f)),
    ("psd running", track.psd("running")),
    ("psd fra6-vertical", track.psd("fra6-vertical")),
    ("psd table", track.psd_table([0.1, 1.0, 10.0], [1e-5, 1e-7, 1e-9])),
    ("curvature", ALIGNMENT.curvature),
    ("cant", ALIGNMENT.cant),
    ("elevation", ALIGNMENT.elevation),
    ("grade", ALIGNMENT.grade),
]
SCALARS = [1.0, 2, np.float64(1.5), np.float32(3.0), np.int64(4), np.array(5.0), np.array(6)]


@pytest.mark.parametrize("x", SCALARS, ids=[f"{type(x).__name__}({x})" for x in SCALARS])
@pytest.mark.parametrize("f", [f for _, f in FUNCTIONS], ids=[n for n, _ in FUNCTIONS])
def test_a_scalar_in_gives_a_python_float_out(f: Callable[[Any], Any], x: Any) -> None:
    y = f(x)
    assert type(y) is float
    assert y == f(np.array([x]))[0]  # the same value as the array's


@pytest.mark.parametrize("shape", [(0,), (3,), (2, 3), (1, 1, 2)])
@pytest.mark.parametrize("f", [f for _, f in FUNCTIONS], ids=[n for n, _ in FUNCTIONS])
def test_an_array_in_gives_a_float_array_of_its_shape(
    f: Callable[[Any], Any], shape: tuple[int, ...]
) -> None:
    x = np.linspace(0.5, 12.0, int(np.prod(shape))).reshape(shape)
    y = f(x)
    assert isinstance(y, np.ndarray) and y.dtype == np.float64 and y.shape == shape
    np.testing.assert_array_equal(y.ravel(), [f(v) for v in x.ravel()])
    assert f(x.tolist()).shape == shape  # nested lists as arrays


# --- valid inputs: the same results as before (their closed forms) -----------------------


def test_sperling_weighting_is_its_closed_form_at_0_1_and_10_hz() -> None:
    # docs/evaluation.md: F = k f^2 below the corner, top / f^2 below `high`, 1 above.
    np.testing.assert_array_equal(
        evaluation.sperling_weighting("vertical", [0, 1, 10, 30]), [0.0, 0.325, 4.0, 1.0]
    )
    np.testing.assert_array_equal(
        evaluation.sperling_weighting("lateral", [0, 1, 10, 30]), [0.0, 0.8, 6.5, 1.0]
    )


def iso_gain_closed_form(weighting: str, f: np.ndarray) -> np.ndarray:
    """ISO 2631-1 Annex A, as monorail-eval's iso2631.rs writes it."""

    def w(x: float) -> float:
        return 2 * np.pi * x

    s = 1j * w(1.0) * f
    q1 = 1 / np.sqrt(2)
    w1, w2 = w(0.4), w(100.0)
    hh = s**2 / (s**2 + s * w1 / q1 + w1**2)
    hl = w2**2 / (s**2 + s * w2 / q1 + w2**2)
    f3, q4 = (12.5, 0.63) if weighting == "Wk" else (2.0, 0.63)
    w3 = w4 = w(f3)
    ht = (1 + s / w3) / (1 + s / (q4 * w4) + s**2 / w4**2)
    hs = 1.0
    if weighting == "Wk":
        w5, q5, w6, q6 = w(2.37), 0.91, w(3.35), 0.91
        hs = (s**2 + s * w5 / q5 + w5**2) / (s**2 + s * w6 / q6 + w6**2)
    return np.abs(hh * hl * ht * hs)


@pytest.mark.parametrize("weighting", ["Wk", "Wd"])
def test_iso2631_gain_is_its_closed_form_at_1_and_10_hz(weighting: str) -> None:
    f = np.array([0.0, 1.0, 10.0])
    np.testing.assert_allclose(
        evaluation.iso2631_gain(weighting, f), iso_gain_closed_form(weighting, f), rtol=1e-12
    )
    # ISO 2631-1 Table 3 (x 1000): Wk at 4 Hz 967, Wd at 1 Hz 1011.
    assert 1000 * evaluation.iso2631_gain("Wk", 4.0) == pytest.approx(967, abs=0.5)
    assert 1000 * evaluation.iso2631_gain("Wd", 1.0) == pytest.approx(1011, abs=0.5)


def test_the_running_psd_is_its_closed_form_and_zero_outside_its_band() -> None:
    # paper Table 1, cm^2/(rad/m): 0.0005 / (Omega^3 + 0.35^3), times 1e-4 m^2/cm^2.
    omega = np.array([0.5, 1.0, 10.0])
    np.testing.assert_allclose(RUNNING(omega), 1e-4 * 0.0005 / (omega**3 + 0.35**3), rtol=1e-14)
    lo, hi = RUNNING.band
    assert RUNNING(0.0) == 0.0 and RUNNING(0.5 * lo) == 0.0 and RUNNING(2 * hi) == 0.0


def test_a_sine_at_the_lowest_rate_and_the_band_edges_still_gives_its_sperling_index() -> None:
    # 1 Hz amplitude 0.3 m/s^2 on a line of 10 s segments; the closed form 3.57 (A^3 F / f)^0.1.
    x = 0.3 * np.sin(2 * np.pi * 1.0 * np.arange(400) / 40.0)
    got = monorail.sperling(x, 40.0, "vertical", segment=10.0, band=(0.1, 20.0))
    assert got == pytest.approx(3.57 * (0.3**3 * 0.325 / 1.0) ** 0.1, rel=1e-10)
    assert evaluation.sperling_grade(0) == "excellent"
    assert evaluation.sperling_grade(np.float64(3.0)) == "qualified"


def test_euler_frequencies_are_the_closed_form_and_bounds_are_accepted() -> None:
    sec = rectangle()
    for length in (0.1, 22.0, 1000.0):  # both ends of the length range
        f = span(length=length, section=sec).frequencies("vertical")
        n = np.arange(1, 4)
        ei, mu = sec.youngs_modulus * sec.inertia_vertical, sec.density * sec.area
        np.testing.assert_allclose(f, n**2 * np.pi / (2 * length**2) * np.sqrt(ei / mu), rtol=1e-12)
    # the ends of the material ranges are materials still
    for e in (1e8, 1e12):
        assert np.all(span(section=rectangle(youngs_modulus=e)).frequencies("vertical") > 0)
    assert section(density=100.0).density == 100.0 and section(density=2e4).density == 2e4


def test_a_rectangle_has_the_closed_form_area_and_second_moments() -> None:
    # b h, b h^3 / 12 and h b^3 / 12 of the 0.85 m x 1.5 m rectangle the helpers build, to
    # rounding (the products of three decimals).
    sec = span().section
    b, h = 0.85, 1.5
    assert sec.area == pytest.approx(b * h, rel=1e-15)
    assert sec.inertia_vertical == pytest.approx(b * h**3 / 12, rel=1e-15)
    assert sec.inertia_lateral == pytest.approx(h * b**3 / 12, rel=1e-15)


def test_seeds_across_the_whole_unsigned_range_are_accepted() -> None:
    a = irregularity(seed=2**64 - 1)
    b = irregularity(seed=np.uint64(2**64 - 1))
    np.testing.assert_array_equal(a[1], b[1])


def test_the_indices_keep_their_values_with_valid_settings() -> None:
    r = result()
    base = r.indices()
    same = r.indices(segment=5, band=[0.5, 40], lowpass_hz=None)
    assert same["cars"] == base["cars"]
    # The lowest cut-off allowed acts: a 0.1 Hz low-pass of a few seconds of record leaves
    # only the drift of the car body, far below the unfiltered peak (the ride's energy lies
    # at its 1-2 Hz body modes and above).
    low = r.indices(lowpass_hz=0.1)
    for car, values in low["cars"].items():
        unfiltered = base["cars"][car]["vertical_acceleration_max"]
        assert values["vertical_acceleration_max"] < 0.5 * unfiltered, car
