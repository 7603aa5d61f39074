"""Python-level benchmark: the Rust core against a NumPy baseline of the same beam model.

Both run the same problem -- a constant force crossing a 22 m Euler span (10 modes) with
Zhai's explicit method at the same dt -- and the script prints wall times and their ratio,
measured in one run (this machine is noisy: only ratios are meaningful). The NumPy baseline
is written here, independently: vectorised modal equations, one sin() per mode per step.

Run: ``python benches/bench_beam.py [--steps N]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from monorail.beam import Span, moving_force
from monorail.verification import chongqing_section


def numpy_zhai_moving_force(
    length: float, n_modes: int, force: float, speed: float, dt: float, n_steps: int
) -> np.ndarray:
    """Zhai (psi = phi = 1/2) on the Euler modal equations with NumPy; mid-span deflection."""
    s = chongqing_section()
    mu, ei, xi = s.density * s.area, s.youngs_modulus * s.inertia_vertical, s.damping_ratio
    k = np.arange(1, n_modes + 1) * np.pi / length
    w = k**2 * np.sqrt(ei / mu)
    mass = mu * length / 2

    def accel(t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        x = speed * t
        p = -force * np.sin(k * x) if x <= length else 0.0
        return p / mass - 2 * xi * w * v - w**2 * q

    q, v = np.zeros(n_modes), np.zeros(n_modes)
    a = accel(0.0, q, v)
    a_prev = a.copy()
    mid = np.sin(k * length / 2)
    out = np.empty(n_steps + 1)
    out[0] = 0.0
    for n in range(n_steps):
        psi = phi = 0.0 if n == 0 else 0.5
        q = q + dt * v + dt * dt * ((0.5 + psi) * a - psi * a_prev)
        v = v + dt * ((1 + phi) * a - phi * a_prev)
        a_prev, a = a, accel((n + 1) * dt, q, v)
        out[n + 1] = -(mid @ q)
    return out


def main() -> None:
    """Time both implementations and print the ratio."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=40_000)
    args = parser.parse_args()
    span = Span(22.0, chongqing_section(), "euler", 10)
    speed = 40 / 3.6
    dt = (22.0 / speed) / args.steps
    t0 = time.perf_counter()
    rust = moving_force(span, 100e3, speed, dt, "zhai")
    t_rust = time.perf_counter() - t0
    t0 = time.perf_counter()
    base = numpy_zhai_moving_force(22.0, 10, 100e3, speed, dt, len(rust.t) - 1)
    t_numpy = time.perf_counter() - t0
    agree = np.max(np.abs(rust.midspan_deflection - base)) / np.max(np.abs(base))
    print(f"steps: {len(rust.t) - 1}, modes: 10 (Euler, vertical+lateral+torsion+longitudinal)")
    print(f"rust core : {t_rust * 1e3:9.2f} ms")
    print(f"numpy     : {t_numpy * 1e3:9.2f} ms (vertical modes only)")
    print(f"speed-up  : {t_numpy / t_rust:9.1f} x   (max relative difference {agree:.1e})")


if __name__ == "__main__":
    main()
