"""Closed-form references for the beam model, and the beam verification report.

Everything here is written in NumPy from the textbook formulas, independently of the Rust
core, so that comparing the two is a real check:

- :func:`timoshenko_frequencies` -- roots of the Timoshenko frequency equation of a simply
  supported beam (both spectra);
- :func:`fryba_midspan_deflection` -- Fryba's modal series for a constant force crossing a
  simply supported Euler-Bernoulli beam (damped or not), including free vibration after exit;
- :func:`beam_report` -- runs both against the core and returns one row per check.
"""

from dataclasses import asdict, dataclass

import numpy as _np
import numpy.typing as _npt

from monorail.beam import Section, Span, moving_force

__all__ = [
    "CheckRow",
    "beam_report",
    "chongqing_section",
    "fryba_midspan_deflection",
    "timoshenko_frequencies",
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
