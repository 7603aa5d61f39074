"""Closed-form references for the beam model, and the beam verification report.

Everything here is written in NumPy from the textbook formulas, independently of the Rust
core, so that comparing the two is a real check:

- :func:`timoshenko_frequencies` -- roots of the Timoshenko frequency equation of a simply
  supported beam (both spectra);
- :func:`fryba_midspan_deflection` -- Fryba's modal series for a constant force crossing a
  simply supported Euler-Bernoulli beam (damped or not), including free vibration after exit;
- :func:`beam_report` -- runs both against the core and returns one row per check;
- :func:`bounce_reference` -- the two-mass bounce model of one car on rigid track (car body
  on its air springs, both bogies on their running tires), frequencies and damping ratios;
- :func:`vehicle_report` -- hand statics of the train's static tire loads and the bounce
  reference against the core's natural modes;
- :func:`coupled_report` -- one car crawling over one flexible span: the peak mid-span
  deflection against the static influence line of its running tires' loads;
- :func:`report` -- all three, the rows ``monorail verify`` prints.
"""

import tomllib
from dataclasses import asdict, dataclass
from typing import Any

import numpy as _np
import numpy.typing as _npt

from monorail.beam import Section, Span, moving_force

__all__ = [
    "CheckRow",
    "beam_report",
    "bounce_reference",
    "chongqing_section",
    "coupled_report",
    "fryba_midspan_deflection",
    "report",
    "timoshenko_frequencies",
    "vehicle_report",
]


def chongqing_section() -> Section:
    """Return the default solid PC track-beam section (0.85 m x 1.5 m, C55, 2 % damping)."""
    return Section.rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02)


def timoshenko_frequencies(
    section: Section, length: float, n_modes: int, plane: str = "vertical"
) -> tuple[_npt.NDArray[_np.float64], _npt.NDArray[_np.float64]]:
    """Return the bending and shear spectra (Hz) of a simply supported Timoshenko beam.

    Solves ``(rho I)(rho A) w^4 - [rho A (EI k^2 + kGA) + rho I kGA k^2] w^2 + kGA EI k^4 = 0``
    with ``k = n pi / L`` for n = 1..n_modes.
    """
    inertia = section.inertia_vertical if plane == "vertical" else section.inertia_lateral
    rho, area, e = section.density, section.area, section.youngs_modulus
    kga = section.shear_coefficient * section.shear_modulus * area
    k = _np.arange(1, n_modes + 1) * _np.pi / length
    qa = rho * inertia * rho * area
    qb = -(rho * area * (e * inertia * k**2 + kga) + rho * inertia * kga * k**2)
    qc = kga * e * inertia * k**4
    upper = (-qb + _np.sqrt(qb**2 - 4 * qa * qc)) / (2 * qa)
    lower = qc / (qa * upper)
    return _np.sqrt(lower) / (2 * _np.pi), _np.sqrt(upper) / (2 * _np.pi)


def fryba_midspan_deflection(
    t: _npt.ArrayLike,
    section: Section,
    length: float,
    force: float,
    speed: float,
    n_modes: int,
) -> _npt.NDArray[_np.float64]:
    """Mid-span deflection (m, downward) of an Euler beam under a moving constant force.

    Each mode ``q_j'' + 2 xi w_j q_j' + w_j^2 q_j = (2 P / (mu L)) sin(j pi v t / L)`` is solved
    in closed form from rest; after the force leaves (``t > L / v``) the mode vibrates freely.
    """
    t = _np.asarray(t, dtype=float)
    mu = section.density * section.area
    ei = section.youngs_modulus * section.inertia_vertical
    xi = section.damping_ratio
    t_leave = length / speed
    total = _np.zeros_like(t)
    for j in range(1, n_modes + 1):
        w = (j * _np.pi / length) ** 2 * _np.sqrt(ei / mu)
        big_w = j * _np.pi * speed / length
        p = 2 * force / (mu * length)
        wd = w * _np.sqrt(1 - xi**2)
        den = (w**2 - big_w**2) ** 2 + (2 * xi * w * big_w) ** 2
        xs = p * (w**2 - big_w**2) / den
        yc = -p * 2 * xi * w * big_w / den
        a = -yc
        b = (-xs * big_w + xi * w * a) / wd

        coeffs = (w, wd, xi, a, b, xs, yc, big_w)
        x_in, _ = _forced_response(_np.minimum(t, t_leave), *coeffs)
        x0, v0 = _forced_response(_np.array(t_leave), *coeffs)
        tau = _np.maximum(t - t_leave, 0.0)
        env = _np.exp(-xi * w * tau)
        x_out = env * (x0 * _np.cos(wd * tau) + (v0 + xi * w * x0) / wd * _np.sin(wd * tau))
        total += _np.where(t <= t_leave, x_in, x_out) * _np.sin(j * _np.pi / 2)
    return total


def _forced_response(
    tt: _npt.NDArray[_np.float64],
    w: float,
    wd: float,
    xi: float,
    a: float,
    b: float,
    xs: float,
    yc: float,
    big_w: float,
) -> tuple[_np.ndarray, _np.ndarray]:
    """Displacement and velocity of ``q'' + 2 xi w q' + w^2 q = p sin(big_w t)`` from rest.

    ``a, b`` are the homogeneous amplitudes and ``xs, yc`` the particular ones.
    """
    env = _np.exp(-xi * w * tt)
    s, c = _np.sin(wd * tt), _np.cos(wd * tt)
    x = env * (a * c + b * s) + xs * _np.sin(big_w * tt) + yc * _np.cos(big_w * tt)
    v = (
        env * (-xi * w * (a * c + b * s) + wd * (-a * s + b * c))
        + xs * big_w * _np.cos(big_w * tt)
        - yc * big_w * _np.sin(big_w * tt)
    )
    return x, v


@dataclass(frozen=True)
class CheckRow:
    """One verification check: what, the reference, our value, and the verdict."""

    check: str
    reference: float
    computed: float
    relative_error: float
    tolerance: float

    @property
    def passed(self) -> bool:
        """Whether the relative error is within the tolerance."""
        return bool(self.relative_error <= self.tolerance)

    def to_dict(self) -> dict[str, float | str | bool]:
        """Return the row as a plain dict (for JSON)."""
        return {**asdict(self), "passed": self.passed}


def beam_report(integrators: tuple[str, ...] = ("zhai", "newmark")) -> list[CheckRow]:
    """Run the beam verification problems and compare with their closed forms.

    Checks the first three Timoshenko frequencies of the 22 m Chongqing span (both spectra,
    both planes) against the frequency equation, and the peak mid-span deflection of a
    moving force at speed parameters 0.1, 0.25, 0.5, 0.9 against Fryba's series, for each
    integrator. Tolerances: 1e-9 for the frequencies (two solutions of the same quadratic),
    1e-3 of the peak for the moving force (second-order integration at omega_max dt = 0.02).
    """
    rows: list[CheckRow] = []
    section = chongqing_section()
    span = Span(22.0, section, "timoshenko", 10)
    for plane in ("vertical", "lateral"):
        bend_ref, shear_ref = timoshenko_frequencies(section, 22.0, 3, plane)
        bend = span.frequencies(plane, "bending")[:3]
        shear = span.frequencies(plane, "shear")[:3]
        for n in range(3):
            for name, ref, got in (
                ("bending", bend_ref[n], bend[n]),
                ("shear", shear_ref[n], shear[n]),
            ):
                rows.append(
                    CheckRow(
                        f"Timoshenko {plane} {name} f{n + 1} (Hz)",
                        float(ref),
                        float(got),
                        float(abs(got / ref - 1)),
                        1e-9,
                    )
                )
    euler = Span(22.0, section, "euler", 3)
    f1 = float(euler.frequencies("vertical")[0])
    w_max = 2 * _np.pi * float(euler.frequencies("vertical")[-1])
    force = 100e3
    for alpha in (0.1, 0.25, 0.5, 0.9):
        speed = alpha * 2 * f1 * 22.0
        for integrator in integrators:
            res = moving_force(euler, force, speed, 0.02 / w_max, integrator)
            ref = fryba_midspan_deflection(res.t, section, 22.0, force, speed, 3)
            peak_ref = float(_np.max(ref))
            peak = float(_np.max(res.midspan_deflection))
            rows.append(
                CheckRow(
                    f"moving force alpha={alpha} peak deflection (m), {integrator}",
                    peak_ref,
                    peak,
                    abs(peak / peak_ref - 1),
                    1e-3,
                )
            )
    return rows


def _train_preset() -> dict[str, Any]:
    from monorail import preset_text

    return tomllib.loads(preset_text("train", "chongqing-line2"))


def bounce_reference(car_type: str, load_case: str = "AW0") -> dict[str, tuple[float, float]]:
    """Return the bounce modes of one car of the embedded train on rigid track, by hand.

    Fore/aft and left/right symmetry leave the car body's bounce coupled only to both bogies
    bouncing in phase: ``M = diag(m_c, 2 m_b)``, the four air springs ``K_s = 4 k_s`` between
    them and the eight running tires ``K_t = 8 k_t`` under the bogies, likewise the dampers
    ``C_s = 4 c_s`` and ``C_t = 8 c_t``. Each mode's damping ratio is the modal one,
    ``phi' C phi / (2 omega phi' M phi)``.

    Parameters
    ----------
    car_type : str
        ``"head"`` or ``"intermediate"``.
    load_case : str
        ``"AW0"``, ``"AW2"`` or ``"AW3"``.

    Returns
    -------
    dict
        ``{"car_body": (f, zeta), "bogies": (f, zeta)}`` with f in Hz.
    """
    p = _train_preset()
    car = p["car"][car_type][load_case]
    tire = p["running_tire"]
    m_c, m_b = car["mass"], p["bogie"]["mass"]
    k_s, c_s = (
        4 * car["air_spring_vertical_stiffness"],
        4 * p["suspension"]["air_spring_vertical_damping"],
    )
    k_t, c_t = 8 * tire["radial_stiffness"], 8 * tire["radial_damping"]
    mass = _np.diag([m_c, 2 * m_b])
    stiffness = _np.array([[k_s, -k_s], [-k_s, k_s + k_t]])
    damping = _np.array([[c_s, -c_s], [-c_s, c_s + c_t]])
    # Generalized symmetric eigenproblem through M^{-1/2} K M^{-1/2}.
    scale = 1 / _np.sqrt(_np.diag(mass))
    w2, y = _np.linalg.eigh(stiffness * _np.outer(scale, scale))
    out = []
    for k in range(2):
        phi = y[:, k] * scale
        omega = float(_np.sqrt(w2[k]))
        zeta = float(phi @ damping @ phi / (2 * omega * (phi @ mass @ phi)))
        out.append((omega / (2 * _np.pi), zeta))
    return {"car_body": out[0], "bogies": out[1]}


def _row(check: str, reference: float, computed: float, tolerance: float) -> CheckRow:
    return CheckRow(check, reference, computed, abs(computed / reference - 1), tolerance)


def vehicle_report() -> list[CheckRow]:
    """Check the train's statics and bounce modes against hand calculations.

    A head and an intermediate car (AW0) on level rigid track: every running tire's static
    force against ``(m_c / 2 + m_b) g / 4`` (the car body's weight shared by its two bogies,
    each bogie's by its four running tires) and the weight they carry together; the car
    body's and the bogies' bounce frequency and damping ratio against
    :func:`bounce_reference` (the core's bogie bounce mode nearest it: the in-phase one; the
    anti-phase one couples with the car body's pitch). Tolerance 1e-9: the same linear
    algebra done twice, to rounding.
    """
    from monorail import Scenario, simulate, vehicle_modes

    p = _train_preset()
    s = Scenario.default().replace(
        train={"cars": 2},
        route={"n_spans": 1, "approach": 20.0},
        alignment={"kind": "straight"},
        irregularity={"enabled": False},
        solver={"t_end": 1e-3},
    )
    g = s["solver"]["gravity"]
    r = simulate(s)
    modes = vehicle_modes(s)
    rows: list[CheckRow] = []
    weight = 0.0
    for car in r.cars:
        kind = p["car_types"][car]
        m_c, m_b = p["car"][kind]["AW0"]["mass"], p["bogie"]["mass"]
        weight += (m_c + 2 * m_b) * g
        ref = (m_c / 2 + m_b) * g / 4
        mine = [n for n in r.tires if n.startswith(f"{car}.") and ".running." in n]
        running = [r.static_tire_forces[n] for n in mine]
        worst = max(running, key=lambda f: abs(f / ref - 1))
        rows.append(_row(f"{car} ({kind}) static running tire force, worst (N)", ref, worst, 1e-9))
        bounce = bounce_reference(kind)
        labels = list(modes["label"])
        f = _np.asarray(modes["frequency"])
        zeta = _np.asarray(modes["damping_ratio"])
        body = labels.index(f"{car} car body bounce")
        bogie = [i for i, lab in enumerate(labels) if lab.startswith(f"{car} bogie ")]
        bogie = [i for i in bogie if labels[i].endswith(" bounce")]
        nearest = min(bogie, key=lambda i: abs(f[i] - bounce["bogies"][0]))
        for what, i, (f_ref, z_ref) in (
            ("car body", body, bounce["car_body"]),
            ("bogies in-phase", nearest, bounce["bogies"]),
        ):
            rows.append(_row(f"{car} {what} bounce frequency (Hz)", f_ref, float(f[i]), 1e-9))
            rows.append(_row(f"{car} {what} bounce damping ratio", z_ref, float(zeta[i]), 1e-9))
    total = sum(f for n, f in r.static_tire_forces.items() if ".running." in n)
    rows.append(_row("train weight on the running tires (N)", weight, total, 1e-9))
    return rows


def coupled_report() -> list[CheckRow]:
    """Check the coupled model: one car crawling over one flexible span.

    The head car (AW0, smooth surfaces) at 10 km/h over one 22 m Euler-Bernoulli span with
    10 modes: its peak mid-span deflection against the static influence line of its eight
    running tires' static loads, ``P a (3 L^2 - 4 a^2) / (48 E I)`` per tire at its
    distance ``a <= L / 2`` from the nearer support, summed at every sample. The speed
    parameter ``v / (2 f_1 L) = 0.012`` leaves a dynamic increment of about 3e-4 and the modal
    truncation 1e-6: tolerance 2e-3.
    """
    from monorail import Scenario, preset_text, simulate

    beam = tomllib.loads(preset_text("beam", "chongqing-22m"))
    length = beam["span_length"]
    ei = beam["youngs_modulus"] * beam["width"] * beam["height"] ** 3 / 12
    approach = 2.0
    s = Scenario.default().replace(
        train={"cars": 1, "speed_kmh": 10.0},
        route={"n_spans": 1, "theory": "euler", "n_modes": 10, "approach": approach, "exit": 2.0},
        alignment={"kind": "straight"},
        irregularity={"enabled": False},
        solver={"output_rate": 100.0},
    )
    r = simulate(s)

    def influence(x: _npt.NDArray[_np.float64]) -> _npt.NDArray[_np.float64]:
        a = _np.minimum(x, length - x)
        on = (x >= 0) & (x <= length)
        return _np.where(on, a * (3 * length**2 - 4 * a**2) / (48 * ei), 0.0)

    running = [n for n in r.tires if ".running." in n]
    static = sum(r.static_tire_forces[n] * influence(r.tire_station(n) - approach) for n in running)
    peak = float(_np.max(r.channel("span1.midspan.deflection")))
    return [
        _row(
            "one car crawling over a span: peak mid-span deflection (m)",
            float(_np.max(static)),
            peak,
            2e-3,
        )
    ]


def report() -> dict[str, list[CheckRow]]:
    """Return every verification check, by part: ``beam``, ``vehicle`` and ``coupled``."""
    return {"beam": beam_report(), "vehicle": vehicle_report(), "coupled": coupled_report()}


def __dir__() -> list[str]:
    """Return the module's names for ``dir()``: the public API and underscored names only."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("_"))})
