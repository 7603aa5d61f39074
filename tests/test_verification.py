"""Beam verification problems (moving force, sprung mass, frequencies) from Python.

Each reference is computed here, independently of the Rust core: Fryba's closed-form modal
series (monorail.verification, NumPy), a tight-tolerance adaptive solution of the sprung-mass
equations (SciPy's DOP853), the Timoshenko frequency equation, and the modal closed form of
the Timoshenko 2x2 blocks (NumPy eigen-decomposition).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from monorail.beam import Section, Span, moving_force, moving_sprung_mass
from monorail.verification import (
    chongqing_section,
    fryba_midspan_deflection,
    timoshenko_frequencies,
)

INTEGRATORS = ["zhai", "newmark", "generalized_alpha"]


def section_with_damping(xi: float) -> Section:
    return Section.rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, xi)


@pytest.mark.parametrize("integrator", INTEGRATORS)
@pytest.mark.parametrize("xi", [0.0, 0.02])
# alpha = 1 is exact resonance of mode 1 (the closed form is singular there): use 0.9.
@pytest.mark.parametrize("alpha", [0.05, 0.2, 1 / 3, 0.5, 0.9, 2.0])
def test_moving_force_matches_fryba_series(integrator: str, xi: float, alpha: float) -> None:
    section = section_with_damping(xi)
    span = Span(22.0, section, "euler", 4)
    f = span.frequencies("vertical")
    speed = alpha * 2 * f[0] * 22.0
    # omega_max dt = 0.01: phase error (omega dt)^2 / 12 ~ 1e-5 per radian of the highest
    # mode, which carries < 1 % of the response; 1e-4 of the static deflection bounds it.
    dt = 0.01 / (2 * np.pi * f[-1])
    t_end = 22.0 / speed + 1.0 / f[0]  # include free vibration after the load leaves
    res = moving_force(span, 100e3, speed, dt, integrator, t_end=t_end)
    ref = fryba_midspan_deflection(res.t, section, 22.0, 100e3, speed, 4)
    static = 100e3 * 22.0**3 / (48 * section.youngs_modulus * section.inertia_vertical)
    assert np.max(np.abs(res.midspan_deflection - ref)) < 1e-4 * static


def test_dynamic_amplification_follows_fryba_curve() -> None:
    # The peak of the mid-span deflection over the static one, as a function of alpha, rises
    # from 1 to its maximum near alpha ~ 0.6 and falls beyond (Fryba, ch. 1).
    section = section_with_damping(0.0)
    span = Span(22.0, section, "euler", 5)
    f1 = span.frequencies("vertical")[0]
    static = 100e3 * 22.0**3 / (48 * section.youngs_modulus * section.inertia_vertical)
    alphas = [0.01, 0.3, 0.6, 1.5]
    peaks = []
    for alpha in alphas:
        speed = alpha * 2 * f1 * 22.0
        res = moving_force(span, 100e3, speed, 1e-4, "newmark", t_end=22.0 / speed + 1 / f1)
        peaks.append(res.midspan_deflection.max() / static)
    # Quasi-static: within 2 % of 1 (the overshoot is ~alpha); Fryba's curve peaks at ~1.7.
    assert abs(peaks[0] - 1) < 0.02
    assert peaks[1] > peaks[0] and peaks[2] > peaks[1]
    assert 1.6 < peaks[2] < 1.8
    assert peaks[3] < peaks[2]


def test_timoshenko_frequencies_match_the_frequency_equation() -> None:
    section = chongqing_section()
    span = Span(22.0, section, "timoshenko", 8)
    for plane in ("vertical", "lateral"):
        bend, shear = timoshenko_frequencies(section, 22.0, 8, plane)
        # Two double-precision solutions of one quadratic: agreement to ~1e-12.
        np.testing.assert_allclose(span.frequencies(plane, "bending"), bend, rtol=1e-10)
        np.testing.assert_allclose(span.frequencies(plane, "shear"), shear, rtol=1e-10)


def test_euler_limit_of_timoshenko_as_beam_becomes_slender() -> None:
    section = chongqing_section()
    ratios = []
    for length in (10.0, 40.0, 160.0):
        t = Span(length, section, "timoshenko", 1).frequencies("vertical")[0]
        e = Span(length, section, "euler", 1).frequencies("vertical")[0]
        ratios.append(t / e)
    # Leading order: 1 - ratio = (pi r / L)^2 (1 + E / (kappa G)) / 2 with r^2 = I / A
    # (rotary inertia + shear), so the gap falls 16x per 4x length; at L = 160 m the next
    # term is (pi r / L)^2 ~ 7e-5 of it, so 1 % agreement there is a sharp check.
    gaps = [1 - r for r in ratios]
    assert all(g > 0 for g in gaps)
    assert gaps[1] < gaps[0] / 10 and gaps[2] < gaps[1] / 10
    r2 = section.inertia_vertical / section.area
    lead = (
        (np.pi**2 * r2 / 160.0**2)
        * (1 + section.youngs_modulus / (section.shear_coefficient * section.shear_modulus))
        / 2
    )
    assert abs(gaps[2] / lead - 1) < 0.01


def timoshenko_modal_midspan(
    t: np.ndarray, section: Section, length: float, force: float, speed: float, n_modes: int
) -> np.ndarray:
    """Mid-span deflection of an undamped Timoshenko span under a moving force, from the
    eigen-decomposition of each 2x2 block (closed form per eigenmode), while on the span."""
    rho, a, i = section.density, section.area, section.inertia_vertical
    e, kga = section.youngs_modulus, section.shear_coefficient * section.shear_modulus * a
    total = np.zeros_like(t)
    for n in range(1, n_modes + 1):
        k = n * np.pi / length
        m = np.diag([rho * a, rho * i]) * length / 2
        kk = np.array([[kga * k**2, -kga * k], [-kga * k, e * i * k**2 + kga]]) * length / 2
        lam, vec = np.linalg.eig(np.linalg.solve(m, kk))
        big_w = k * speed
        w_n = np.zeros_like(t)
        for j in range(2):
            phi = vec[:, j] / np.sqrt(vec[:, j] @ m @ vec[:, j])
            w = np.sqrt(lam[j].real)
            p = phi[0] * (-force)  # generalized force on W_n: F sin(k v t), downward
            eta = p / (w**2 - big_w**2) * (np.sin(big_w * t) - big_w / w * np.sin(w * t))
            w_n += phi[0] * eta
        total += w_n * np.sin(n * np.pi / 2)
    return -total


@pytest.mark.parametrize("integrator", ["zhai", "newmark"])
def test_timoshenko_moving_force_matches_block_closed_form(integrator: str) -> None:
    section = section_with_damping(0.0)
    span = Span(22.0, section, "timoshenko", 3)
    speed = 0.4 * 2 * span.frequencies("vertical")[0] * 22.0
    w_max = 2 * np.pi * span.frequencies("vertical", "shear")[-1]
    # The shear spectrum sets the step: omega_max dt = 0.5 resolves it coarsely, but it carries
    # ~1e-5 of the deflection; the bending modes run at omega dt < 0.03 (error ~1e-4 relative).
    dt = 0.5 / w_max
    res = moving_force(span, 100e3, speed, dt, integrator)
    ref = timoshenko_modal_midspan(res.t, section, 22.0, 100e3, speed, 3)
    assert np.max(np.abs(res.midspan_deflection - ref)) < 1e-3 * np.max(np.abs(ref))


# --- Biggs' sprung mass ------------------------------------------------------------------

BIGGS = dict(length=25.0, e=2.87e9, inertia=2.90, mu=2303.0, mass=5750.0, k=1595e3, v=100 / 3.6)
N_MODES = 5


def biggs_span() -> Span:
    b = BIGGS
    # Area 1 m^2 and density mu give rho A = mu; G, J and I_lateral do not enter vertical Euler
    # bending and are set to plausible values.
    section = Section(b["e"], b["e"] / 2.4, b["mu"], 1.0, b["inertia"], b["inertia"], 1.0)
    return Span(b["length"], section, "euler", N_MODES)


def biggs_reference(t_eval: np.ndarray, damping: float = 0.0, g: float = 9.81) -> dict:
    """The same equations as the core (modal Euler beam + sprung mass, convective contact rate),
    integrated by DOP853 at rtol 1e-11."""
    b = BIGGS
    length, v, mass, k, c = b["length"], b["v"], b["mass"], b["k"], damping
    kn = np.arange(1, N_MODES + 1) * np.pi / length
    m_modal = b["mu"] * length / 2
    k_modal = b["e"] * b["inertia"] * kn**4 * length / 2

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        q, u, qd, ud = y[:N_MODES], y[N_MODES], y[N_MODES + 1 : 2 * N_MODES + 1], y[-1]
        x = v * t
        phi = np.sin(kn * x) if x <= length else np.zeros(N_MODES)
        phi_x = kn * np.cos(kn * x) if x <= length else np.zeros(N_MODES)
        w, wd = phi @ q, phi @ qd + v * (phi_x @ q)
        spring = k * (u - w) + c * (ud - wd)
        qdd = (-k_modal * q + phi * (-mass * g + spring)) / m_modal
        udd = -spring / mass
        return np.concatenate([qd, [ud], qdd, [udd]])

    sol = solve_ivp(
        rhs,
        (0.0, t_eval[-1]),
        np.zeros(2 * N_MODES + 2),
        method="DOP853",
        t_eval=t_eval,
        rtol=1e-11,
        atol=1e-14,
    )
    assert sol.success
    q, u = sol.y[:N_MODES], sol.y[N_MODES]
    acc = np.array([rhs(t, y)[-1] for t, y in zip(sol.t, sol.y.T, strict=True)])
    return {
        "midspan_deflection": -(np.sin(kn * length / 2) @ q),
        "mass_displacement": -u,
        "mass_acceleration": -acc,
    }


@pytest.mark.parametrize("integrator", INTEGRATORS)
@pytest.mark.parametrize("damping", [0.0, 20e3])
def test_sprung_mass_matches_adaptive_reference(integrator: str, damping: float) -> None:
    b = BIGGS
    # omega_max dt = 750 rad/s x 2e-5 s = 0.015: phase error ~2e-5 per radian of mode 5
    # (which carries < 1e-3 of the deflection), ~1e-8 on mode 1 and the spring mode.
    res = moving_sprung_mass(biggs_span(), b["mass"], b["k"], b["v"], 2e-5, damping, integrator)
    ref = biggs_reference(res.t, damping)
    for name in ("midspan_deflection", "mass_displacement", "mass_acceleration"):
        got = getattr(res, name)
        scale = np.max(np.abs(ref[name]))
        # 1e-4 of each signal's peak: above the integrator error estimated above (and the
        # reference's 1e-11), below any modelling difference (a missing convective term
        # changes the mass acceleration by ~1e-2).
        assert np.max(np.abs(got - ref[name])) < 1e-4 * scale, name


def test_sprung_mass_converges_at_second_order_and_integrators_agree() -> None:
    b = BIGGS
    span = biggs_span()
    errors: dict[str, list[float]] = {}
    finals: dict[str, float] = {}
    for integrator in ("zhai", "newmark"):
        errs = []
        for dt in (8e-4, 4e-4, 2e-4):
            res = moving_sprung_mass(span, b["mass"], b["k"], b["v"], dt, 0.0, integrator)
            ref = biggs_reference(res.t)
            errs.append(float(np.max(np.abs(res.mass_displacement - ref["mass_displacement"]))))
            finals[f"{integrator}{dt}"] = float(res.mass_displacement[-1])
        errors[integrator] = errs
        orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
        # Second order: successive error ratios near 4 (order within 1.8-2.2 at these steps).
        assert np.all((orders > 1.8) & (orders < 2.2)), (integrator, errs)
    # The two integrators approach the same answer as dt shrinks.
    gaps = [abs(finals[f"zhai{dt}"] - finals[f"newmark{dt}"]) for dt in (8e-4, 4e-4, 2e-4)]
    assert gaps[2] < gaps[0] / 10


def test_sprung_mass_static_limit_is_the_weight_on_the_beam() -> None:
    # Crawling speed: the mid-span deflection with the mass at mid-span tends to the static
    # M g L^3 / (48 EI) (each mode's static part; truncation to 5 modes costs < 0.2 %).
    b = BIGGS
    v = 0.5
    res = moving_sprung_mass(biggs_span(), b["mass"], b["k"], v, 2e-3, 5e4, "newmark")
    at_mid = np.argmin(np.abs(res.t * v - b["length"] / 2))
    static = b["mass"] * 9.81 * b["length"] ** 3 / (48 * b["e"] * b["inertia"])
    assert abs(res.midspan_deflection[at_mid] / static - 1) < 5e-3


@pytest.mark.parametrize("integrator", ["zhai", "newmark"])
def test_lateral_moving_force_matches_fryba_series_with_lateral_stiffness(integrator: str) -> None:
    # The lateral plane is the vertical problem with I_lateral in place of I_vertical: the same
    # closed form applies to a section whose I_vertical is the original I_lateral.
    s = section_with_damping(0.0)
    span = Span(22.0, s, "euler", 4)
    swapped = Section(
        s.youngs_modulus,
        s.shear_modulus,
        s.density,
        s.area,
        s.inertia_lateral,
        s.inertia_vertical,
        s.torsion_constant,
    )
    f = span.frequencies("lateral")
    speed = 0.3 * 2 * f[0] * 22.0
    res = moving_force(
        span, 50e3, speed, 0.01 / (2 * np.pi * f[-1]), integrator, direction="lateral"
    )
    ref = fryba_midspan_deflection(res.t, swapped, 22.0, 50e3, speed, 4)
    static = 50e3 * 22.0**3 / (48 * s.youngs_modulus * s.inertia_lateral)
    # Same tolerance argument as the vertical case (omega_max dt = 0.01).
    assert np.max(np.abs(res.midspan_deflection - ref)) < 1e-4 * static


def test_vehicle_and_coupled_checks_pass_against_their_references() -> None:
    from monorail.verification import coupled_report, report, vehicle_report

    rows = vehicle_report() + coupled_report()
    assert rows and all(r.passed for r in rows), [r for r in rows if not r.passed]
    checks = " ".join(r.check for r in rows)
    for what in ("static running tire force", "bounce frequency", "damping ratio", "FRF", "crawl"):
        assert what in checks, what
    assert set(report()) == {"beam", "vehicle", "coupled"}


def test_the_bounce_reference_tells_load_cases_and_car_types_apart() -> None:
    # The 1e-9 tolerance of the bounce checks is discriminating: the reference of another load
    # case, or of the other car type, misses the core's AW0 head-car modes by far more.
    import monorail
    from monorail.verification import bounce_reference

    m = monorail.vehicle_modes(monorail.Scenario.default().replace(train={"cars": 1}))
    core = m["frequency"][m["label"].index("MCF car body bounce")]
    assert abs(bounce_reference("head")["car_body"][0] / core - 1) < 1e-9
    for other in (bounce_reference("head", "AW2"), bounce_reference("intermediate")):
        assert abs(other["car_body"][0] / core - 1) > 1e-3
    # A damping ratio in a plausible band for an air-sprung car body (10 to 30 %).
    assert 0.1 < bounce_reference("head")["car_body"][1] < 0.3


def test_the_frequency_response_check_resolves_the_bounce_resonance() -> None:
    # Off and on the car body's bounce resonance (1.14 Hz) the response differs by far more
    # than the check's 2 % tolerance, and the run follows the reference at each frequency.
    from monorail.verification import frequency_response_check

    rows = [frequency_response_check(f) for f in (1.0, 1.14, 1.3)]
    assert all(r.passed for r in rows), rows
    peak = rows[1].reference
    assert rows[0].reference < 0.8 * peak and rows[2].reference < 0.8 * peak
