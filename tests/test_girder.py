"""monorail.beam.Girder: a continuous girder's modes, against closed forms written here."""

import math

import numpy as np
import pytest

from monorail.beam import Girder, Section, Span

# The elements' error at the highest kept mode is ~1e-4 (docs/girders.md): 1e-3 leaves room.
MESH = 1e-3


def chongqing() -> Section:
    return Section.rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02)


def test_one_span_has_the_simply_supported_frequencies() -> None:
    s = chongqing()
    for theory in ("timoshenko", "euler"):
        girder = Girder([22.0], s, theory=theory, n_modes=6)
        span = Span(22.0, s, theory=theory, n_modes=20)
        for direction in ("vertical", "longitudinal"):
            got = girder.frequencies(direction)
            assert len(got) == 6
            np.testing.assert_allclose(got, span.frequencies(direction)[:6], rtol=MESH)


def test_two_equal_spans_have_the_classical_roots() -> None:
    # lambda L = pi, 3.9266, 2 pi, 7.0686: omega = (lambda L)^2 / L^2 sqrt(E I / (rho A)).
    s = chongqing()
    length = 22.0
    girder = Girder([length, length], s, theory="euler", n_modes=4)
    c = math.sqrt(s.youngs_modulus * s.inertia_vertical / (s.density * s.area))
    roots = np.array([math.pi, 3.9266, 2 * math.pi, 7.0686])
    reference = roots**2 / length**2 * c / (2 * math.pi)
    np.testing.assert_allclose(girder.frequencies("vertical"), reference, rtol=MESH)


def test_a_mode_shape_is_the_normalised_sine() -> None:
    s = chongqing()
    length = 22.0
    girder = Girder([length], s, theory="euler", n_modes=3)
    x = np.linspace(0.0, length, 23)
    amplitude = math.sqrt(2.0 / (s.density * s.area * length))
    for n in (1, 2, 3):
        shape = girder.mode_shape("vertical", n, x)
        assert shape.shape == x.shape
        reference = amplitude * np.sin(n * math.pi * x / length)
        sign = np.sign(shape[1])
        np.testing.assert_allclose(sign * shape, reference, atol=MESH * amplitude)
    # A scalar station gives a 0-d array; off the girder the shape is 0.
    assert girder.mode_shape("vertical", 1, 11.0).shape == ()
    assert girder.mode_shape("vertical", 1, [30.0])[0] == 0.0


def test_soft_bearings_give_the_rigid_bounce_and_missing_keys_are_rigid() -> None:
    # k L^3 / (E I) ~ 0.01: the lowest mode is the rigid span bouncing on two springs,
    # omega^2 = 2 k / m, lower by ~1e-4 for the span's flexibility.
    s = chongqing()
    length = 22.0
    k = 1e4
    girder = Girder([length], s, theory="euler", n_modes=2, bearings={"vertical_stiffness": k})
    m = s.density * s.area * length
    bounce = math.sqrt(2 * k / m) / (2 * math.pi)
    assert girder.frequencies("vertical")[0] == pytest.approx(bounce, rel=MESH)
    bearings = girder.bearings
    assert bearings["vertical_stiffness"] == k
    assert bearings["lateral_stiffness"] == math.inf
    assert bearings["torsional_damping"] == 0.0
    assert len(bearings) == 8


def test_bad_arguments_are_named() -> None:
    s = chongqing()
    cases = [
        (lambda: Girder([], s), "spans: must be a list of 1 to 20 span lengths, got 0 spans"),
        (lambda: Girder(22.0, s), "spans: must be a sequence"),
        (lambda: Girder([22.0, math.nan], s), "spans[1]: must be finite and > 0"),
        (lambda: Girder([22.0, "a"], s), "spans[1]: must be a number"),
        (lambda: Girder([600.0, 600.0], s), "spans (total length): must be finite"),
        (lambda: Girder([22.0], s, n_modes=31), "n_modes: must be an integer in [1, 30]"),
        (lambda: Girder([22.0], s, theory="beam"), "theory: must be one of"),
        (lambda: Girder([22.0], "s"), "section: must be a monorail.beam.Section"),
        (lambda: Girder([22.0], s, bearings=[1.0]), "bearings: must be a dict"),
        (lambda: Girder([22.0], s, bearings={"vertical": 1e8}), "bearings: must have keys"),
        (
            lambda: Girder([22.0], s, bearings={"lateral_stiffness": "stiff"}),
            "lateral_stiffness: must be a number",
        ),
        (
            lambda: Girder([22.0], s, bearings={"vertical_stiffness": -1.0}),
            "vertical_stiffness: must be finite and > 0",
        ),
        (
            lambda: Girder([22.0], s, bearings={"torsional_damping": math.nan}),
            "torsional_damping: must be finite and >= 0",
        ),
        (lambda: Girder([22.0], s).mode_shape("vertical", 0, 1.0), "mode: must be an integer"),
        (lambda: Girder([22.0], s).mode_shape("vertical", True, 1.0), "mode: must be an integer"),
        (lambda: Girder([22.0], s).mode_shape("vertical", 1, [[1.0]]), "x: must be a number"),
    ]
    for build, message in cases:
        with pytest.raises(ValueError) as info:
            build()
        assert str(info.value).startswith(message), str(info.value)


def test_a_girder_is_immutable() -> None:
    girder = Girder([22.0, 22.0], chongqing(), n_modes=2)
    with pytest.raises(AttributeError):
        girder.n_modes = 3  # type: ignore[misc]
    assert girder.spans == [22.0, 22.0]
    assert girder.length == 44.0
    assert girder.n_dof == 8
    assert "Girder(spans=[22.0, 22.0]" in repr(girder)
