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
- :func:`vehicle_report` -- hand statics of the train's static tire loads, the bounce
  reference against the core's natural modes, and :func:`frequency_response_check`: the car
  body's response to one harmonic of the running surface against the frequency response of a
  vertical-plane model built by hand;
- :func:`coupled_report` -- one car crawling over one flexible span: the peak mid-span
  deflection against the static influence line of its running tires' loads;
- :func:`report` -- all three, the rows ``monorail verify`` prints.
"""

import tomllib
from dataclasses import asdict, dataclass
from typing import Any

import numpy as _np
import numpy.typing as _npt

from monorail import _checks, _native
from monorail.beam import Section, Span, moving_force

__all__ = [
    "CheckRow",
    "beam_report",
    "bounce_reference",
    "chongqing_section",
    "coupled_report",
    "frequency_response_check",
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
    with ``k = n pi / L`` for n = 1..n_modes. ``length`` (m) and ``n_modes`` in the ranges of
    :class:`monorail.beam.Span` ([0.1, 1000], [1, 200]); ``plane`` ``"vertical"`` or
    ``"lateral"``.
    """
    length, n_modes = _span_args(section, length, n_modes)
    if plane not in ("vertical", "lateral"):
        raise ValueError(f'plane: must be one of "vertical", "lateral", got {plane!r:.80}')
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


def _span_args(section: Section, length: float, n_modes: int) -> tuple[float, int]:
    """Check a closed form's span as :class:`monorail.beam.Span` checks it."""
    if not isinstance(section, Section):
        raise ValueError(f"section: must be a monorail.beam.Section, got {type(section).__name__}")
    return (
        _native.check_beam_argument("length", _checks.real(length, "length")),
        _checks.integer(n_modes, "n_modes", 1, _native.Span.MAX_MODES),
    )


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
    ``t`` (s): times from the force's entry, finite and >= 0 (any shape); the other
    arguments in the ranges of :class:`monorail.beam.Span` and :func:`monorail.beam.moving_force`.
    """
    length, n_modes = _span_args(section, length, n_modes)
    # The ranges of moving_force, checked by the core: the closed form shares only them.
    force = _native.check_beam_argument("force", _checks.real(force, "force"))
    speed = _native.check_beam_argument("speed", _checks.real(speed, "speed"))
    t = _checks.array(t, "t", ndim=None, low=0.0, unit="s")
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
        solver={"t_end": 0.1},  # the shortest record the scenario allows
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
    rows.append(frequency_response_check())
    return rows


# The frequency-response check: one car on rigid ground over one running-surface harmonic.
_FRF_SPEED = 10.0  # m/s
_FRF_AMPLITUDE = 2.0e-3  # m: far from lifting a tire
_FRF_SEED = 7
_FRF_DX = 0.05  # m, the profile grid
_FRF_TAPER = 10.0  # m
_FRF_BAND = 1.0e-4  # relative half-width of the one-bin PSD table
_MASK64 = (1 << 64) - 1


def _profile_seed(seed: int, stream: int) -> int:
    """Return the seed of irregularity profile ``stream`` (``3 * surface + part``) of ``seed``.

    The core's SplitMix64 derivation: stream 0 is the running surface's common profile.
    """
    z = (seed ^ (stream * 0x9E37_79B9_7F4A_7C15)) & _MASK64
    z = ((z ^ (z >> 30)) * 0xBF58_476D_1CE4_E5B9) & _MASK64
    z = ((z ^ (z >> 27)) * 0x94D0_49BB_1331_11EB) & _MASK64
    return z ^ (z >> 31)


def _vertical_plane(
    load_case: str, gravity: float, speed: float
) -> tuple[_npt.NDArray[_np.float64], ...]:
    """Return ``M, K, C`` and the axles of the head car's vertical-plane model, by hand.

    Coordinates ``(z_c, theta_c, z_1, theta_1, z_2, theta_2)``; a point ``(r_x, r_z)`` of a
    body moves by ``u_z = z - r_x theta``, ``u_x = r_z theta``. Air springs (vertical and
    longitudinal, left and right lumped), running axles (radial spring-dampers), the running
    tires' longitudinal creep (a pitch damper ``K_x h_b^2 / v``), the side wheels' vertical
    creep ``-K_alpha (u_z' / v + theta_b)`` (a damper and a circulatory pitch-to-bounce
    stiffness) and the static loads' geometric stiffness on the pitches. The axles are rows
    ``(d u_z / d q, offset from the train's front, k, c)``, stacked.
    """
    p = _train_preset()
    car = p["car"][p["car_types"][p["formation"][0]]]
    body = car[load_case]
    geo, bogie, sus = p["geometry"], p["bogie"], p["suspension"]
    run, guide, stab = p["running_tire"], p["guide_wheel"], p["stabilizing_wheel"]
    lc, hb, hc, hs = (
        geo["bogie_half_spacing"],
        geo["bogie_cg_height"],
        body["cg_height"],
        geo["air_spring_height"],
    )
    lf, lg = geo["running_tire_x"], geo["guide_wheel_x"]
    mc, mb = body["mass"], bogie["mass"]
    n = 6
    mass = _np.diag(
        [mc, body["pitch_inertia"], mb, bogie["pitch_inertia"], mb, bogie["pitch_inertia"]]
    )
    stiffness, damping = _np.zeros((n, n)), _np.zeros((n, n))

    def vertical(b: int, rx: float) -> _npt.NDArray[_np.float64]:
        row = _np.zeros(n)
        row[2 * b], row[2 * b + 1] = 1.0, -rx
        return row

    def longitudinal(b: int, rz: float) -> _npt.NDArray[_np.float64]:
        row = _np.zeros(n)
        row[2 * b + 1] = rz
        return row

    f_spring = mc * gravity / 4.0
    f_tire = (mb + mc / 2.0) * gravity / 4.0
    axles = []
    for b, xb in ((1, lc), (2, -lc)):
        jz = vertical(0, xb) - vertical(b, 0.0)
        jx = longitudinal(0, hs - hc) - longitudinal(b, hs - hb)
        for j, k, c in (
            (jz, body["air_spring_vertical_stiffness"], sus["air_spring_vertical_damping"]),
            (
                jx,
                sus["air_spring_longitudinal_stiffness"],
                sus["air_spring_longitudinal_damping"],
            ),
        ):
            stiffness += 2.0 * k * _np.outer(j, j)
            damping += 2.0 * c * _np.outer(j, j)
        k_run, c_run = 2.0 * run["radial_stiffness"], 2.0 * run["radial_damping"]
        for x in (lf, -lf):
            row = vertical(b, x)
            stiffness += k_run * _np.outer(row, row)
            damping += c_run * _np.outer(row, row)
            axles.append((row, -0.5 * car["length"] + xb + x, k_run, c_run))
            creep = longitudinal(b, -hb)
            damping += 2.0 * run["longitudinal_stiffness"] / speed * _np.outer(creep, creep)
        pitch = _np.zeros(n)
        pitch[2 * b + 1] = 1.0
        for x, k_alpha in (
            (lg, guide["cornering_stiffness"]),
            (-lg, guide["cornering_stiffness"]),
            (0.0, stab["cornering_stiffness"]),
        ):
            row = vertical(b, x)
            damping += 2 * k_alpha / speed * _np.outer(row, row)
            stiffness += 2 * k_alpha * _np.outer(row, pitch)  # circulatory (non-symmetric)
        stiffness[1, 1] += 2.0 * f_spring * (hs - hc)
        stiffness[2 * b + 1, 2 * b + 1] += 2.0 * (-f_spring) * (hs - hb) + 4.0 * f_tire * (-hb)
    return mass, stiffness, damping, axles


def frequency_response_check(frequency: float = 1.14) -> CheckRow:
    """Check the head car's body bounce acceleration over one harmonic against its FRF.

    One car (AW0, 36 km/h) on rigid, straight, level ground over a running-surface profile
    of a single harmonic near ``frequency`` (a one-bin PSD table, one harmonic; guide and
    stabilizing surfaces smooth). The profile is synthesized again from the scenario's seed
    and fitted; the reference is ``-omega^2 Z`` of ``(K - omega^2 M + i omega C) Z = F`` of
    :func:`_vertical_plane`, each axle excited with its own delay and the grid's
    interpolation ``sinc^2(Omega dx / 2)``; the run's steady state (after the taper and eight
    time constants of the slowest mode) is fitted at the excitation frequency over 12
    periods. Tolerance 2 % (measured about 2e-5; the budget: Zhai's discretisation at
    omega dt <= 0.02, the decayed transient 3e-4, the fit).
    """
    from monorail import Scenario, simulate
    from monorail.track import irregularity, psd_table

    v, dt, gravity = _FRF_SPEED, 5.0e-4, 9.81
    omega0 = 2.0 * _np.pi * frequency / v
    lo, hi = omega0 * (1 - _FRF_BAND), omega0 * (1 + _FRF_BAND)
    g = _FRF_AMPLITUDE**2 / (2.0 * (hi - lo))
    mass, stiffness, damping, axles = _vertical_plane("AW0", gravity, v)
    n = len(mass)
    m_inv = _np.linalg.inv(mass)
    state = _np.block([[_np.zeros((n, n)), _np.eye(n)], [-m_inv @ stiffness, -m_inv @ damping]])
    settle = 8.0 / float(-_np.linalg.eigvals(state).real.max())
    t_fit = (_FRF_TAPER - min(x for _, x, _, _ in axles)) / v + settle
    periods = 12
    t_end = t_fit + (periods + 1) / (frequency * (1.0 - _FRF_BAND))

    # The profile the run reads: fit one sinusoid to its synthesis from the derived seed.
    s, r = irregularity(
        psd_table([lo, hi], [g, g]), v * t_end + 10.0, _FRF_DX, _profile_seed(_FRF_SEED, 0), 1
    )
    # Refine the wavenumber (jittered inside its bin) by a few Gauss-Newton steps.
    w = 0.5 * (lo + hi)
    for _ in range(20):
        basis = _np.column_stack([_np.cos(w * s), _np.sin(w * s)])
        (a, b), *_ = _np.linalg.lstsq(basis, r, rcond=None)
        jac = -a * s * _np.sin(w * s) + b * s * _np.cos(w * s)
        res = r - basis @ [a, b]
        w += float(jac @ res / (jac @ jac))
    amplitude, phase = float(_np.hypot(a, b)), float(_np.arctan2(-b, a))

    scenario = Scenario.from_dict(
        {
            "train": {"cars": 1, "speed_kmh": v * 3.6, "load_case": "AW0"},
            "route": {"approach": 5000.0, "n_spans": 1, "n_modes": 1, "theory": "euler"},
            "alignment": {"kind": "straight"},
            "irregularity": {
                "seed": _FRF_SEED,
                "dx": _FRF_DX,
                "harmonics": 1,
                "taper_length": _FRF_TAPER,
                "running": {"psd": "table", "table": [[lo, g], [hi, g]]},
                "guide": {"enabled": False},
                "stabilizing": {"enabled": False},
            },
            "solver": {"dt": dt, "output_rate": 500.0, "t_end": t_end, "gravity": gravity},
        }
    )
    result = simulate(scenario)
    omega = v * w
    grid = _np.sinc(w * _FRF_DX / (2.0 * _np.pi)) ** 2
    force = _np.zeros(n, dtype=complex)
    for row, x, k, c in axles:
        force += row * (k + 1j * omega * c) * amplitude * grid * _np.exp(1j * (w * x + phase))
    dynamic = stiffness - omega**2 * mass + 1j * omega * damping
    expected = complex(-(omega**2) * _np.linalg.solve(dynamic, force)[0])

    t = result.t
    acc = result.channel(f"{result.cars[0]}.car_body.acceleration.vertical")
    window = (t >= t_fit) & (t <= t_fit + periods * 2.0 * _np.pi / omega)
    fit = _np.column_stack([_np.cos(omega * t), _np.sin(omega * t), _np.ones_like(t)])[window]
    coef, *_ = _np.linalg.lstsq(fit, acc[window], rcond=None)
    measured = complex(coef[0], -coef[1])
    return CheckRow(
        # Magnitudes shown; the error is that of the complex amplitude (phase included).
        f"head car body bounce acceleration at {frequency:g} Hz vs FRF (m/s^2)",
        abs(expected),
        abs(measured),
        abs(measured - expected) / abs(expected),
        0.02,
    )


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
