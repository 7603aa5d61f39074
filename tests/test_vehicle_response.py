"""The car body's response to one harmonic of running-surface irregularity.

One car (MCF, AW0) runs at constant speed on rigid, straight, level ground (the first span is
kilometres ahead) over a running surface whose profile is a single harmonic; the guide and
stabilizing surfaces are smooth. In the steady state the car body's vertical acceleration at
its centre of gravity must be the vehicle's frequency response to that harmonic, computed here
from the preset's parameters with vertical-plane matrices derived in this file (not taken from
the core):

- coordinates ``q = (z_c, theta_c, z_1, theta_1, z_2, theta_2)``: bounce and pitch of the car
  body and of bogies 1 (front) and 2 (rear); the lateral plane (y, roll, yaw) is decoupled
  from them on straight track by the left/right symmetry and is not excited by a running
  profile common to both sides;
- a point at ``(r_x, r_z)`` from a body's centre of gravity moves by ``u_z = z - r_x theta``
  and ``u_x = r_z theta`` (docs/vehicle-model.md section 1.1 with roll and yaw zero);
- air springs (left/right pair lumped) between ``(+-l_c, H_s - h_c)`` on the car body and
  ``(0, H_s - h_b)`` on the bogie, vertical and longitudinal stiffness and damping
  (``K = J' diag(k) J``, section 4);
- running tires (twin tires of an axle lumped) at ``x = +-l_f`` on each bogie, compression
  ``d = -u_z + r`` and force ``k d + c d'`` (docs/alignment-coupling.md section 2.2), so the
  profile enters as ``k r + c r'`` with each axle's own phase, ``r_i(t) = a cos(Omega (s_0 +
  v t + x_i) + phi)``, ``x_i <= 0`` its offset from the train's front;
- longitudinal creep of the running tires, ``F_x = -K_x u_x' / v`` at ``r_z = -h_b``: a pitch
  damper ``K_x h_b^2 / v`` per tire (docs/coupled-model.md section 5.3);
- cornering creep of the guide and stabilizing wheels: their side direction is vertical
  (``s = n x e_x = -+e_z``), so a bogie bouncing or pitching makes them slip vertically; with
  ``alpha = s . u' / v - s . (0, psi, -theta)`` and ``F_a = -K_alpha alpha`` both sides push
  the bogie by ``-K_alpha (u_z' / v + theta_b)`` (coupled-model.md section 5.1): a vertical
  damper and a circulatory (non-symmetric) pitch-to-bounce stiffness. Fore/aft symmetry would
  otherwise decouple the car body's bounce from every pitch coordinate; this term, which
  depends on the direction of travel, couples them, so the pitch terms below matter too;
- geometric stiffness of the static loads (dead loads in track axes): on the pitch of each
  body ``sum F_z r_z`` (vehicle-model.md section 6, the theta-theta entry of
  ``(F . r) I - (F r' + r F') / 2``);
- the tires read the profile by linear interpolation of its grid (alignment-coupling.md
  section 6): the interpolant of ``cos(Omega s)`` sampled every ``dx`` holds the harmonic
  ``Omega`` with the amplitude ``sinc^2(Omega dx / 2)`` (the hat kernel's transform) and
  otherwise only images near ``2 pi / dx`` (200 Hz at 10 m/s, far above the car body).

The single harmonic comes from the scenario itself: a flat PSD table over a band of relative
width 2e-4 and ``harmonics = 1`` give one harmonic of amplitude ``sqrt(2 G dOmega)`` at a
frequency inside the band. The profile is read back with :func:`monorail.track.irregularity`
from the running surface's derived seed and checked to be one sinusoid; its fitted amplitude,
wavenumber and phase feed the reference.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import pytest
from scipy.optimize import least_squares

import monorail
from monorail import track

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]

SPEED = 10.0  # m/s (36 km/h)
AMPLITUDE = 2.0e-3  # m: far from lifting a running tire (the run reports no contact event)
SEED = 7
DX = 0.05  # m, the scenario's default grid
TAPER = 10.0  # m
BAND = 1.0e-4  # relative half-width of the PSD table around the chosen wavenumber
DT = 5.0e-4  # s, Zhai (below its limit with one Euler mode per direction on the far span)
OUTPUT_RATE = 500.0  # Hz
N_PERIODS = 12  # whole periods of the fitted steady state
CAR = "MCF"
GRAVITY = 9.81  # m/s^2

# Coordinates of the vertical-plane model.
Z_C, THETA_C = 0, 1
N_Q = 6

_MASK64 = (1 << 64) - 1


def _splitmix64(seed: int, stream: int) -> int:
    """Return the seed of one irregularity profile derived from the scenario's seed.

    Parameters
    ----------
    seed : int
        ``irregularity.seed``.
    stream : int
        ``3 * surface + part`` (surface 0 running, 1 guide, 2 stabilizing; part 0 the common
        profile, 1 and 2 the independent sides), as in ``crates/monorail-track/src/surfaces.rs``.

    Returns
    -------
    int
        The 64-bit seed of that profile's ChaCha8 generator.
    """
    z = (seed ^ (stream * 0x9E37_79B9_7F4A_7C15)) & _MASK64
    z = ((z ^ (z >> 30)) * 0xBF58_476D_1CE4_E5B9) & _MASK64
    z = ((z ^ (z >> 27)) * 0x94D0_49BB_1331_11EB) & _MASK64
    return z ^ (z >> 31)


def _band(frequency: float) -> tuple[float, float, float]:
    """Return the PSD table ``(Omega_lo, Omega_hi, G)`` of one harmonic near ``frequency``.

    Parameters
    ----------
    frequency : float
        Target excitation frequency ``v Omega / (2 pi)`` (Hz).

    Returns
    -------
    tuple of float
        Band edges (rad/m) and the flat one-sided PSD (m^2/(rad/m)) giving ``AMPLITUDE``.
    """
    omega = 2.0 * np.pi * frequency / SPEED
    lo, hi = omega * (1.0 - BAND), omega * (1.0 + BAND)
    return lo, hi, AMPLITUDE**2 / (2.0 * (hi - lo))


@dataclass(frozen=True)
class Harmonic:
    """One harmonic of a profile, ``r(s) = amplitude cos(wavenumber s + phase)``."""

    amplitude: float
    wavenumber: float
    phase: float
    max_residual: float


def _read_back(frequency: float, length: float) -> Harmonic:
    """Synthesize the scenario's running profile again and fit one sinusoid to it.

    The synthesis evaluates every harmonic at the absolute station
    (``cos(Omega_k s + phi_k)``), so a grid starting at 0 reproduces the scenario's grid
    (which starts behind the train) station by station; the taper is left out here.

    Parameters
    ----------
    frequency : float
        Target excitation frequency (Hz) of the PSD table.
    length : float
        Length of profile to read (m).

    Returns
    -------
    Harmonic
        Fitted amplitude (m), wavenumber (rad/m), phase (rad) and the largest residual (m).
    """
    lo, hi, g = _band(frequency)
    spectrum = track.psd_table([lo, hi], [g, g])
    s, r = track.irregularity(spectrum, length, DX, _splitmix64(SEED, 0), harmonics=1)
    mid = 0.5 * (lo + hi)

    def residual(p: FloatArray) -> FloatArray:
        return p[0] * np.cos(p[2] * s) + p[1] * np.sin(p[2] * s) - r

    fit = least_squares(
        residual,
        [r[0], 0.0, mid],
        x_scale=[AMPLITUDE, AMPLITUDE, mid * BAND],
        xtol=1e-15,
        ftol=1e-15,
        gtol=1e-15,
    )
    a, b, w = fit.x
    return Harmonic(
        amplitude=float(np.hypot(a, b)),
        wavenumber=float(w),
        phase=float(np.arctan2(-b, a)),
        max_residual=float(np.abs(fit.fun).max()),
    )


def _preset() -> dict[str, Any]:
    """Return the embedded train preset, parsed."""
    return tomllib.loads(monorail.preset_text("train", "chongqing-line2"))


@dataclass(frozen=True)
class VerticalPlane:
    """Linear vertical-plane model of one car on rigid track (coordinates as in the module).

    Attributes
    ----------
    mass, stiffness, circulatory, damping : ndarray
        ``M``; the conservative stiffness (suspension, tires, geometric); the side wheels'
        non-symmetric pitch-to-bounce stiffness; the damping (dampers and creep), 6 x 6.
    axles : list of tuple
        Per running axle: its row ``d u_z / d q``, its offset from the train's front (m) and
        its radial stiffness and damping (both tires of the axle).
    static_running_load : float
        Static force of one running tire (N).
    """

    mass: FloatArray
    stiffness: FloatArray
    circulatory: FloatArray
    damping: FloatArray
    axles: list[tuple[FloatArray, float, float, float]]
    static_running_load: float

    def acceleration(self, wavenumber: float, amplitude: float, phase: float) -> ComplexArray:
        """Return the complex acceleration amplitudes for ``r(s) = a cos(Omega s + phase)``.

        Solves ``(K - omega^2 M + i omega C) Z = F`` with ``omega = v Omega`` and each axle's
        ``F = row' (k + i omega c) R_i``, ``R_i = a sinc^2(Omega dx / 2) exp(i (Omega x_i +
        phase))`` (the train's front at station 0 at t = 0).

        Parameters
        ----------
        wavenumber : float
            ``Omega`` (rad/m).
        amplitude : float
            ``a`` (m).
        phase : float
            ``phi`` (rad).

        Returns
        -------
        ndarray
            ``-omega^2 Z``: coordinate ``j`` is ``Re(A_j exp(i omega t))`` (m/s^2, rad/s^2).
        """
        omega = SPEED * wavenumber
        grid = np.sinc(wavenumber * DX / (2.0 * np.pi)) ** 2
        force = np.zeros(N_Q, dtype=complex)
        for row, x, k, c in self.axles:
            r = amplitude * grid * np.exp(1j * (wavenumber * x + phase))
            force += row * (k + 1j * omega * c) * r
        dynamic = (
            self.stiffness + self.circulatory - omega**2 * self.mass + 1j * omega * self.damping
        )
        return -(omega**2) * np.linalg.solve(dynamic, force)

    def slowest_decay(self) -> float:
        """Return the smallest decay rate ``-Re(lambda)`` of the free motion (1/s)."""
        m_inv = np.linalg.inv(self.mass)
        a = np.block(
            [
                [np.zeros((N_Q, N_Q)), np.eye(N_Q)],
                [-m_inv @ (self.stiffness + self.circulatory), -m_inv @ self.damping],
            ]
        )
        return float(-np.linalg.eigvals(a).real.max())


def _vertical_plane(load_case: str, gravity: float) -> VerticalPlane:
    """Build the vertical-plane model of the first car of the preset (see the module docs).

    Parameters
    ----------
    load_case : str
        ``"AW0"``, ``"AW2"`` or ``"AW3"``.
    gravity : float
        Gravitational acceleration (m/s^2), for the static loads of the geometric stiffness.

    Returns
    -------
    VerticalPlane
        Matrices and excitation rows.
    """
    p = _preset()
    assert p["formation"][0] == CAR
    car = p["car"][p["car_types"][CAR]]
    body = car[load_case]
    geo, bogie, sus = p["geometry"], p["bogie"], p["suspension"]
    run, guide, stab = p["running_tire"], p["guide_wheel"], p["stabilizing_wheel"]
    # A side wheel's aligning moment acts about its normal (+-y): a pitch moment this model
    # leaves out. The preset has none; a preset with one needs it added here.
    assert guide["aligning_stiffness"] == 0.0 and stab["aligning_stiffness"] == 0.0
    # A running tire's preload would change the static loads below (the preset has none).
    assert run["preload"] == 0.0

    length, lc, hb = car["length"], geo["bogie_half_spacing"], geo["bogie_cg_height"]
    hc, hs = body["cg_height"], geo["air_spring_height"]
    lf, lg = geo["running_tire_x"], geo["guide_wheel_x"]
    mc, mb = body["mass"], bogie["mass"]
    mass = np.diag(
        [mc, body["pitch_inertia"], mb, bogie["pitch_inertia"], mb, bogie["pitch_inertia"]]
    )
    stiffness = np.zeros((N_Q, N_Q))
    circulatory = np.zeros((N_Q, N_Q))
    damping = np.zeros((N_Q, N_Q))

    def vertical(b: int, rx: float) -> FloatArray:
        # d u_z / d q of the point r_x ahead of body b's centre: u_z = z - r_x theta.
        row = np.zeros(N_Q)
        row[2 * b], row[2 * b + 1] = 1.0, -rx
        return row

    def longitudinal(b: int, rz: float) -> FloatArray:
        # d u_x / d q of the point r_z above body b's centre: u_x = r_z theta.
        row = np.zeros(N_Q)
        row[2 * b + 1] = rz
        return row

    # Static loads: each air spring carries a quarter of the car body, each running tire a
    # quarter of its bogie plus an eighth of the car body (equilibrium by symmetry).
    f_spring = mc * gravity / 4.0
    f_tire = (mb + mc / 2.0) * gravity / 4.0
    axles: list[tuple[FloatArray, float, float, float]] = []
    for b, xb in ((1, lc), (2, -lc)):
        # Air springs, left and right: delta = u_a - u_b, K = J' diag(k) J.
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
            stiffness += 2.0 * k * np.outer(j, j)
            damping += 2.0 * c * np.outer(j, j)
        # Running axles: radial spring-dampers and the longitudinal creep dampers.
        k_run, c_run = 2.0 * run["radial_stiffness"], 2.0 * run["radial_damping"]
        for x in (lf, -lf):
            row = vertical(b, x)
            stiffness += k_run * np.outer(row, row)
            damping += c_run * np.outer(row, row)
            axles.append((row, -0.5 * length + xb + x, k_run, c_run))
            creep = longitudinal(b, -hb)
            damping += 2.0 * run["longitudinal_stiffness"] / SPEED * np.outer(creep, creep)
        # Side wheels' vertical creep: -K_alpha (u_z' / v + theta_b) on each wheel.
        pitch = np.zeros(N_Q)
        pitch[2 * b + 1] = 1.0
        for x, n, k_alpha in (
            (lg, 2, guide["cornering_stiffness"]),
            (-lg, 2, guide["cornering_stiffness"]),
            (0.0, 2, stab["cornering_stiffness"]),
        ):
            row = vertical(b, x)
            damping += n * k_alpha / SPEED * np.outer(row, row)
            circulatory += n * k_alpha * np.outer(row, pitch)
        # Geometric stiffness on the pitches, sum F_z r_z: the springs push the car body up
        # below its centre and the bogie down above its centre; the tires push the bogie up
        # below its centre.
        stiffness[THETA_C, THETA_C] += 2.0 * f_spring * (hs - hc)
        stiffness[2 * b + 1, 2 * b + 1] += 2.0 * (-f_spring) * (hs - hb) + 4.0 * f_tire * (-hb)
    return VerticalPlane(mass, stiffness, circulatory, damping, axles, f_tire)


def _scenario(frequency: float, t_end: float, integrator: str = "zhai") -> monorail.Scenario:
    """Return the one-car run over one harmonic near ``frequency`` (Hz) until ``t_end`` (s)."""
    lo, hi, g = _band(frequency)
    return monorail.Scenario.from_dict(
        {
            "train": {"cars": 1, "speed_kmh": SPEED * 3.6, "load_case": "AW0"},
            # The only span lies 5 km ahead: the whole run is on rigid ground. One Euler mode
            # per direction keeps Zhai's limit above DT; the span never carries a tire.
            "route": {"approach": 5000.0, "n_spans": 1, "n_modes": 1, "theory": "euler"},
            "alignment": {"kind": "straight"},
            "irregularity": {
                "seed": SEED,
                "dx": DX,
                "harmonics": 1,
                "taper_length": TAPER,
                "running": {"psd": "table", "table": [[lo, g], [hi, g]]},
                "guide": {"enabled": False},
                "stabilizing": {"enabled": False},
            },
            "solver": {
                "integrator": integrator,
                "dt": DT,
                "output_rate": OUTPUT_RATE,
                "t_end": t_end,
                "gravity": GRAVITY,
            },
        }
    )


def _fit_harmonic(t: FloatArray, x: FloatArray, omega: float) -> tuple[complex, float]:
    """Least-squares fit of ``Re(A exp(i omega t)) + offset`` at a known frequency.

    Parameters
    ----------
    t, x : ndarray
        Sample times (s) and values.
    omega : float
        Angular frequency (rad/s).

    Returns
    -------
    (complex, float)
        The complex amplitude ``A`` and the RMS of the fit's residual.
    """
    basis = np.column_stack([np.cos(omega * t), np.sin(omega * t), np.ones_like(t)])
    c, *_ = np.linalg.lstsq(basis, x, rcond=None)
    rms = float(np.sqrt(np.mean((x - basis @ c) ** 2)))
    return complex(c[0], -c[1]), rms


def test_a_one_bin_psd_table_with_one_harmonic_is_one_sinusoid() -> None:
    """The scenario's way to a single harmonic: amplitude ``sqrt(2 G dOmega)``, in band."""
    lo, hi, _ = _band(1.14)
    h = _read_back(1.14, 400.0)
    # One harmonic is exact up to the recurrence's round-off (re-anchored every 4096
    # samples, ~1e-16 relative): any second component above 1e-9 of the amplitude would show.
    assert h.max_residual < 1e-9 * AMPLITUDE, h
    # A_k = sqrt(2 G dOmega) with a flat table (log-log interpolation of equal values):
    # round-off only, 1e-9.
    assert h.amplitude == pytest.approx(AMPLITUDE, rel=1e-9)
    # The (jittered) frequency lies inside its only bin.
    assert lo <= h.wavenumber <= hi, (lo, h.wavenumber, hi)


def test_the_vertical_plane_matrices_give_the_vehicles_rigid_track_modes() -> None:
    """The hand-built ``(K, M)`` has exactly the six vertical-plane modes of the core."""
    scenario = _scenario(1.14, 1.0)
    plane = _vertical_plane("AW0", GRAVITY)
    modes = monorail.vehicle_modes(scenario)
    core = np.sort(
        [
            f
            for f, label in zip(modes["frequency"], modes["label"], strict=True)
            if label.endswith(("bounce", "pitch"))
        ]
    )
    # vehicle_modes leaves out dampers and creep (conservative K = K_s + K_tires + K_g).
    w2 = np.linalg.eigvals(np.linalg.solve(plane.mass, plane.stiffness)).real
    ours = np.sort(np.sqrt(w2) / (2.0 * np.pi))
    assert len(core) == N_Q, modes["label"]
    # Same matrices in a different assembly and eigensolver: round-off only, 1e-9.
    np.testing.assert_allclose(ours, core, rtol=1e-9)


@pytest.mark.parametrize("integrator", ["zhai", "newmark"])
@pytest.mark.parametrize("frequency", [1.0, 1.14, 1.3])
def test_car_body_bounce_acceleration_is_the_frequency_response(
    frequency: float, integrator: str
) -> None:
    """Steady-state CG vertical acceleration of the car body vs the reference, within 2 %."""
    plane = _vertical_plane("AW0", GRAVITY)
    # The last axle (offset x_min <= 0) meets the full profile once the front has run
    # TAPER - x_min; then the free motion decays for 8 time constants of its slowest mode
    # (e^-8 = 3e-4 of a transient at most comparable to the steady state).
    x_last = min(x for _, x, _, _ in plane.axles)
    settle = 8.0 / plane.slowest_decay()
    t_fit = (TAPER - x_last) / SPEED + settle
    period = 1.0 / (frequency * (1.0 - BAND))  # the longest the band allows
    t_end = t_fit + (N_PERIODS + 1) * period

    h = _read_back(frequency, SPEED * t_end + 10.0)
    assert h.max_residual < 1e-9 * AMPLITUDE, h
    result = monorail.simulate(_scenario(frequency, t_end, integrator))
    assert result.front_station == 0.0 and result.speed == pytest.approx(SPEED, rel=1e-12)
    # Linear run: no tire ever leaves its face.
    assert result.events == []
    # The static running loads of the geometric stiffness are the core's (1e-9: round-off
    # of its linear equilibrium solve).
    running = [v for k, v in result.static_tire_forces.items() if ".running." in k]
    np.testing.assert_allclose(running, plane.static_running_load, rtol=1e-9)

    omega = SPEED * h.wavenumber
    t = result.t
    acc = result.channel(f"{CAR}.car_body.acceleration.vertical")
    window = (t >= t_fit) & (t <= t_fit + N_PERIODS * 2.0 * np.pi / omega)
    measured, rms = _fit_harmonic(t[window], acc[window], omega)
    expected = plane.acceleration(h.wavenumber, h.amplitude, h.phase)[Z_C]

    # Tolerance 2 %. Error budget, all far below it: the fit at the exact (read-back)
    # frequency over 12 whole periods of about 5000 noise-free samples (its residual is
    # asserted below); the decayed transient (3e-4); Zhai's or Newmark's discretisation
    # (Newmark's period error is (omega dt)^2 / 12), omega dt = 4e-3
    # at the excitation and 0.02 at the bogie modes (errors of order (omega dt)^2, 1e-4 at
    # most); the profile's grid interpolation, included in the reference (sinc^2, 1e-4).
    # Measured: about 2e-5.
    assert abs(measured) == pytest.approx(abs(expected), rel=0.02), (measured, expected)
    # The same 2 % on the complex amplitude: the phase (each axle's delay, the read-back
    # profile being the scenario's) agrees as well (2 % of the amplitude is 0.02 rad).
    assert abs(measured - expected) <= 0.02 * abs(expected), (measured, expected)
    # A pure steady sinusoid: no transient, no contact non-linearity, no drift. The residual
    # would carry any of them; 0.2 % of the amplitude bounds the budget above.
    assert rms <= 2e-3 * abs(measured), (rms, measured)
