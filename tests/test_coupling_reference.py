"""One car over one flexible span against an independent vertical-plane reference.

The reference is written here from the equations alone (docs/coupled-model.md sections 2-6,
docs/vehicle-model.md sections 1-6, docs/beam-model.md sections 3, 5 and 6) and integrated
with SciPy's ``solve_ivp`` at tight tolerances. Every parameter is read from the scenario and
from the TOML text of its embedded train and beam presets.

Setup: one MCF car (AW0) on straight, level, smooth track crosses one simply supported
Euler-Bernoulli span from rigid ground and runs onto rigid ground again; the model runs
Newmark's average-acceleration method.

What the reference contains (vertical plane: bounce z and pitch theta of the car body and of
both bogies, the span's vertical modes W_n and its longitudinal modes U_n):

- air springs, two per bogie, lumped: vertical stiffness and damping between the car-body
  point ``(x_b, H_s - h_c)`` and the bogie point ``(0, H_s - h_b)``, and the longitudinal
  stiffness and damping acting on their x-motion ``u_x = theta r_z`` (pitch of each body);
- running tires, two per axle side by side, lumped: radial spring-damper
  ``F = F0 + k d + c d'`` with the compression ``d = w(x) - (z_b - x_r theta_b)`` and its
  rate including the convective term ``v w_x``; the beam receives the total force
  ``F sin(k_n x)``, the bogie only ``F - F0`` (gravity and the static loads cancel);
- longitudinal creep of the running tires, ``F_x = -K_x (r_z theta_b' - u_x,beam') / v`` with
  ``r_z = -h_b`` and the surface's axial velocity from the longitudinal modes ``U_n``, which
  the creep force loads in turn;
- the guide and stabilizing wheels' creep: their rolling plane is vertical, so their side
  direction ``s = n x e_x`` is vertical and their side force ``-K_alpha alpha`` acts in this
  plane, with ``alpha = (z-velocity of the contact relative to the surface) / v + theta_b``
  for both the left and the right wheel (their aligning moment about ``n = +-y`` is a pitch
  moment, ``K_m`` times the same ``alpha``; the preset gives it ``K_m = 0``);
- the static loads' geometric stiffness on the pitch of each body, the (theta, theta) entry
  of ``(F . r) I - (F r' + r F') / 2`` summed over the static tire and air-spring forces;
- the beam: modal mass ``rho A L / 2``, stiffness ``E I k_n^4 L / 2`` (vertical) and
  ``E A k_l^2 L / 2`` (longitudinal, ``k_l = (2n - 1) pi / (2 L)``), damping
  ``2 xi omega_n`` times the modal mass (every mode at the section's ratio, the convention of
  span/mod.rs, ``modal_damping``).

What it leaves out, and why that is exact here: the lateral plane (lateral, roll and yaw of
the bodies, lateral bending and torsion of the span). Left and right tires have mirror
offsets and equal static loads, so their lateral forces and their torques about the beam axis
cancel pair by pair, and the vertical-plane motion gives them equal increments; the
cross entries of the geometric stiffness between pitch and roll or yaw cancel in the same
pairs. The guide and stabilizing wheels' radial forces (along y) stay at their preloads. The
test checks the model's lateral car-body acceleration stays at round-off to confirm it.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import tomllib
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pytest
from scipy.integrate import solve_ivp

import monorail

FloatArray = npt.NDArray[np.float64]

CAR = "MCF"
N_MODES = 5
DT = 1e-4


def scenario(speed_kmh: float, dt: float = DT) -> monorail.Scenario:
    """Return the one-car, one-span scenario of this module.

    Parameters
    ----------
    speed_kmh : float
        Running speed (km/h).
    dt : float
        Newmark time step (s).

    Returns
    -------
    monorail.Scenario
        Straight, level, smooth track; one MCF car at AW0; one 22 m Euler span with
        ``N_MODES`` modes per direction, 4 m of rigid ground before it and 4 m after it.
    """
    return monorail.Scenario.default().replace(
        train={"cars": 1, "speed_kmh": speed_kmh, "load_case": "AW0"},
        route={"n_spans": 1, "theory": "euler", "n_modes": N_MODES, "approach": 4.0, "exit": 4.0},
        alignment={"kind": "straight"},
        irregularity={"enabled": False},
        solver={"integrator": "newmark", "dt": dt, "output_rate": 1000.0},
    )


@dataclass(frozen=True)
class Parameters:
    """Everything the vertical-plane reference needs, in SI units."""

    speed: float
    gravity: float
    car_length: float
    m_c: float
    i_c: float
    h_c: float
    m_b: float
    i_b: float
    h_b: float
    l_c: float
    b_s: float
    h_s: float
    l_f: float
    b_d: float
    l_g: float
    z_g: float
    z_w: float
    w: float
    k_z: float
    c_z: float
    k_x: float
    c_x: float
    k_t: float
    c_t: float
    kx_t: float
    ka_g: float
    km_g: float
    p0_g: float
    ka_s: float
    km_s: float
    p0_s: float
    approach: float
    span: float
    n_modes: int
    rho_a: float
    ei: float
    ea: float
    xi: float

    @classmethod
    def of(cls, sc: monorail.Scenario) -> Parameters:
        """Read the parameters from a scenario and the TOML text of its presets.

        Parameters
        ----------
        sc : monorail.Scenario
            The scenario (train preset, load case, route, solver).

        Returns
        -------
        Parameters
            The values the reference uses.
        """
        train, route, solver = sc["train"], sc["route"], sc["solver"]
        tp = tomllib.loads(monorail.preset_text("train", train["preset"]))
        bp = tomllib.loads(monorail.preset_text("beam", route["beam"]))
        car_type = tp["car_types"][tp["formation"][0]]
        car = tp["car"][car_type]
        load = car[train["load_case"]]
        geo, bogie, susp = tp["geometry"], tp["bogie"], tp["suspension"]
        run, guide, stab = tp["running_tire"], tp["guide_wheel"], tp["stabilizing_wheel"]
        width, height = bp["width"], bp["height"]
        length = route["span_length"] if route["span_length"] is not None else bp["span_length"]
        return cls(
            speed=train["speed_kmh"] / 3.6,
            gravity=solver["gravity"],
            car_length=car["length"],
            m_c=load["mass"],
            i_c=load["pitch_inertia"],
            h_c=load["cg_height"],
            m_b=bogie["mass"],
            i_b=bogie["pitch_inertia"],
            h_b=geo["bogie_cg_height"],
            l_c=geo["bogie_half_spacing"],
            b_s=geo["air_spring_lateral_offset"],
            h_s=geo["air_spring_height"],
            l_f=geo["running_tire_x"],
            b_d=geo["running_tire_y"],
            l_g=geo["guide_wheel_x"],
            z_g=geo["guide_wheel_height"],
            z_w=geo["stabilizing_wheel_height"],
            w=geo["beam_half_width"],
            k_z=load["air_spring_vertical_stiffness"],
            c_z=susp["air_spring_vertical_damping"],
            k_x=susp["air_spring_longitudinal_stiffness"],
            c_x=susp["air_spring_longitudinal_damping"],
            k_t=run["radial_stiffness"],
            c_t=run["radial_damping"],
            kx_t=run["longitudinal_stiffness"],
            ka_g=guide["cornering_stiffness"],
            km_g=guide["aligning_stiffness"],
            p0_g=guide["preload"],
            ka_s=stab["cornering_stiffness"],
            km_s=stab["aligning_stiffness"],
            p0_s=stab["preload"],
            approach=route["approach"],
            span=length,
            n_modes=route["n_modes"],
            rho_a=bp["density"] * width * height,
            ei=bp["youngs_modulus"] * width * height**3 / 12.0,
            ea=bp["youngs_modulus"] * width * height,
            xi=bp["damping_ratio"],
        )


def pitch_geometric_stiffness(force: tuple[float, float, float], r: tuple[float, ...]) -> float:
    """Return the pitch-pitch entry of a dead load's geometric stiffness.

    Parameters
    ----------
    force : tuple of float
        Constant force (N, track axes) acting at the body point ``r``.
    r : tuple of float
        Offset of the point from the body's centre of gravity (m).

    Returns
    -------
    float
        ``K[theta, theta]`` of ``K = (F . r) I - (F r' + r F') / 2`` (N m/rad): the Hessian of
        ``-F . u2`` with the point's second-order motion ``u2 = Theta x (Theta x r) / 2``.
    """
    f, x = np.asarray(force), np.asarray(r)
    return float(f @ x - f[1] * x[1])


class Reference:
    """The vertical-plane equations of one car on one flexible span.

    Coordinates ``q = (z_c, theta_c, z_1, theta_1, z_2, theta_2, W_1..W_N, U_1..U_N)``: the
    bodies measured from their static equilibrium on rigid track, the span from its unloaded
    shape. Between two instants at which a contact enters or leaves the span the equations
    are linear with time-varying coefficients, ``M q'' + C(t) q' + K(t) q = f(t)``.

    Contacts are lumped left/right pairs, five per bogie: the two running axles at
    ``+-l_f``, the guide-wheel pairs at ``+-l_g`` and the stabilizing pair at 0. Each has
    three rows over ``q``: ``rho`` (tire point minus surface point, vertical:
    ``z_b - rx theta_b - sum W_n sin(k_n x)``), ``gamma`` (surface slope
    ``sum W_n k_n cos(k_n x)``, the convective rate of the gap is ``v gamma q``) and
    ``rho_x`` (longitudinal: ``-h_b theta_b - sum U_n sin(k_l x)``), with the beam entries
    zero on rigid ground.

    Parameters
    ----------
    p : Parameters
        The car, tires, suspension and span.
    convective, geometric_stiffness : bool
        Keep the convective gap rate and the static loads' geometric stiffness; ``False``
        gives the deliberately incomplete variants the test uses to show it can fail.
    """

    def __init__(
        self, p: Parameters, *, convective: bool = True, geometric_stiffness: bool = True
    ) -> None:
        self.p = p
        self.convective = convective
        self.geometric_stiffness = geometric_stiffness
        n = p.n_modes
        self.nq = 6 + 2 * n
        self.iw = 6 + np.arange(n)
        self.iu = 6 + n + np.arange(n)
        modes = np.arange(1, n + 1)
        self.k = modes * np.pi / p.span
        self.kl = (2 * modes - 1) * np.pi / (2 * p.span)
        # Car body centre and bogie centres relative to the train's front (m).
        s_car = -0.5 * p.car_length
        self.x_bogie = (p.l_c, -p.l_c)
        s_bogie = (s_car + p.l_c, s_car - p.l_c)
        # Static loads: each running tire carries its share of the bogie and half the body;
        # each air spring a quarter of the body.
        self.f0 = (p.m_b + 0.5 * p.m_c) * p.gravity / 4.0
        self.f_spring = 0.25 * p.m_c * p.gravity
        per_bogie = [
            (p.l_f, True, 0.0, 0.0),
            (-p.l_f, True, 0.0, 0.0),
            (p.l_g, False, p.ka_g, p.km_g),
            (-p.l_g, False, p.ka_g, p.km_g),
            (0.0, False, p.ka_s, p.km_s),
        ]
        bogie = np.repeat([0, 1], len(per_bogie))
        rx = np.array([c[0] for c in per_bogie] * 2)
        self.running = np.array([c[1] for c in per_bogie] * 2)
        # Coefficients of a pair (two tires or wheels).
        self.k_run = 2.0 * p.k_t * self.running
        self.c_run = 2.0 * p.c_t * self.running
        self.kx_run = 2.0 * p.kx_t * self.running
        self.f0_pair = 2.0 * self.f0 * self.running
        self.k_alpha = 2.0 * np.array([c[2] for c in per_bogie] * 2)
        self.k_m = 2.0 * np.array([c[3] for c in per_bogie] * 2)
        # Local station on the span at t = 0 of every contact.
        self.x0 = np.array([s_bogie[b] for b in bogie]) + rx - p.approach
        nc = len(rx)
        self.rho0 = np.zeros((nc, self.nq))
        self.rhox0 = np.zeros((nc, self.nq))
        self.h = np.zeros((nc, self.nq))
        for i in range(nc):
            zb, tb = 2 + 2 * bogie[i], 3 + 2 * bogie[i]
            self.rho0[i, [zb, tb]] = [1.0, -rx[i]]
            self.rhox0[i, tb] = -p.h_b
            self.h[i, tb] = 1.0
        mass = np.zeros(self.nq)
        mass[:6] = [p.m_c, p.i_c, p.m_b, p.i_b, p.m_b, p.i_b]
        mass[self.iw] = 0.5 * p.rho_a * p.span
        mass[self.iu] = 0.5 * p.rho_a * p.span
        self.mass = mass
        self.k0, self.c0 = self._constant_matrices()

    def _constant_matrices(self) -> tuple[FloatArray, FloatArray]:
        """Return the air springs, the geometric stiffness and the beam's own matrices."""
        p, nq = self.p, self.nq
        k0, c0 = np.zeros((nq, nq)), np.zeros((nq, nq))
        rz_a, rz_b = p.h_s - p.h_c, p.h_s - p.h_b
        for j in (0, 1):
            zb, tb = 2 + 2 * j, 3 + 2 * j
            # delta = u_car - u_bogie at the spring: z = z_c - x_b theta_c - z_b and
            # x = rz_a theta_c - rz_b theta_b (u_x = theta r_z); two springs per bogie.
            jz = np.zeros(nq)
            jz[[0, 1, zb]] = [1.0, -self.x_bogie[j], -1.0]
            jx = np.zeros(nq)
            jx[[1, tb]] = [rz_a, -rz_b]
            k0 += 2.0 * (p.k_z * np.outer(jz, jz) + p.k_x * np.outer(jx, jx))
            c0 += 2.0 * (p.c_z * np.outer(jz, jz) + p.c_x * np.outer(jx, jx))
        # Geometric stiffness of the static loads on the pitch of each body: the air springs
        # push the car body up below its centre; the running tires push the bogie up below
        # its centre, the air springs push it down above it; the side-wheel preloads (along
        # y) have no pitch-pitch entry, kept to show it.
        kg_car = sum(
            pitch_geometric_stiffness((0.0, 0.0, self.f_spring), (x, y, rz_a))
            for x in (p.l_c, -p.l_c)
            for y in (p.b_s, -p.b_s)
        )
        side = ((p.l_g, p.z_g, p.p0_g), (-p.l_g, p.z_g, p.p0_g), (0.0, p.z_w, p.p0_s))
        kg_bogie = (
            sum(
                pitch_geometric_stiffness((0.0, 0.0, self.f0), (x, y, -p.h_b))
                for x in (p.l_f, -p.l_f)
                for y in (p.b_d, -p.b_d)
            )
            + sum(
                pitch_geometric_stiffness((0.0, 0.0, -self.f_spring), (0.0, y, rz_b))
                for y in (p.b_s, -p.b_s)
            )
            + sum(
                pitch_geometric_stiffness((0.0, math.copysign(p0, y), 0.0), (x, y, z - p.h_b))
                for x, z, p0 in side
                for y in (p.w, -p.w)
            )
        )
        if self.geometric_stiffness:
            k0[1, 1] += kg_car
            k0[3, 3] += kg_bogie
            k0[5, 5] += kg_bogie
        # Beam: Euler vertical and longitudinal modes, each at the section's damping ratio.
        mb = 0.5 * p.rho_a * p.span
        kw = 0.5 * p.ei * self.k**4 * p.span
        ku = 0.5 * p.ea * self.kl**2 * p.span
        for idx, kk in ((self.iw, kw), (self.iu, ku)):
            k0[idx, idx] += kk
            c0[idx, idx] += 2.0 * p.xi * np.sqrt(kk / mb) * mb
        return k0, c0

    def on_span(self, t: float) -> FloatArray:
        """Which contacts are on the span at ``t`` (one on the far bearing is not)."""
        x = self.x0 + self.p.speed * t
        return (x >= 0.0) & (x < self.p.span)

    def breakpoints(self, t_end: float) -> FloatArray:
        """Times at which some contact enters or leaves the span, with 0 and ``t_end``."""
        ts = np.concatenate([-self.x0, self.p.span - self.x0]) / self.p.speed
        ts = ts[(ts > 0.0) & (ts < t_end)]
        return np.unique(np.concatenate([[0.0], ts, [t_end]]))

    def rows(self, t: float, on: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Return the rows ``rho``, ``gamma``, ``rho_x`` of every contact at ``t``.

        With ``convective=False`` the slope row is zero: no convective gap rate (and no
        slope in the aligning row), a deliberately wrong variant.
        """
        x = (self.x0 + self.p.speed * t)[:, None]
        mask = on[:, None]
        rho, rho_x = self.rho0.copy(), self.rhox0.copy()
        gamma = np.zeros_like(rho)
        rho[:, self.iw] = -np.sin(self.k * x) * mask
        if self.convective:
            gamma[:, self.iw] = self.k * np.cos(self.k * x) * mask
        rho_x[:, self.iu] = -np.sin(self.kl * x) * mask
        return rho, gamma, rho_x

    def force(self, t: float, q: FloatArray, qd: FloatArray, on: FloatArray) -> FloatArray:
        """Return the generalized force ``f - C q' - K q`` at one state.

        Running pair: ``F = F0 + k d + c d'``, ``d = -rho q``, ``d' = -rho q' + v gamma q``,
        along +z at the tire point, so the generalized force is ``rho' F``; the static ``F0``
        is removed on the bogie only, the span keeps the whole moving load. Its longitudinal
        creep ``F_x = -K_x rho_x q' / v`` along +x gives ``rho_x' F_x``.

        Side-wheel pair: each wheel ``F_z = -K_alpha (rho q' / v + theta_b)`` along +z and the
        pitch moment ``n_y M = -K_m (rho q' / v + theta_b)`` through the row
        ``a0 = e_theta_b + gamma`` (the section rotates about y by ``-w'``).
        """
        v = self.p.speed
        rho, gamma, rho_x = self.rows(t, on)
        d, d_rate = -(rho @ q), -(rho @ qd) + v * (gamma @ q)
        radial = self.k_run * d + self.c_run * d_rate
        creep = -self.kx_run * (rho_x @ qd) / v
        alpha = rho @ qd / v + self.h @ q
        side, moment = -self.k_alpha * alpha, -self.k_m * alpha
        beam_static = rho.T @ self.f0_pair
        beam_static[:6] = 0.0
        return (
            rho.T @ (radial + side)
            + rho_x.T @ creep
            + (self.h + gamma).T @ moment
            + beam_static
            - self.k0 @ q
            - self.c0 @ qd
        )

    def running_forces(self, t: float, q: FloatArray, qd: FloatArray) -> FloatArray:
        """Radial force of one tire of every running pair at one state (N)."""
        rho, gamma, _ = self.rows(t, self.on_span(t))
        d, d_rate = -(rho @ q), -(rho @ qd) + self.p.speed * (gamma @ q)
        f = self.f0 + self.p.k_t * d + self.p.c_t * d_rate
        return f[self.running]

    def solve(self, t_out: FloatArray) -> dict[str, FloatArray]:
        """Integrate from rest in static equilibrium and sample at ``t_out``.

        The run is split wherever a contact enters or leaves the span (the coefficients jump
        there); each piece is integrated by SciPy's DOP853 (explicit Runge-Kutta of order 8)
        at ``rtol = 1e-10``. Against Radau IIA with the exact Jacobian, and against
        ``rtol = 1e-8``, the sampled signals move by less than 1e-9 of their peaks.

        Returns
        -------
        dict
            ``deflection`` (mid-span, positive downward, m), ``acceleration`` (car body at its
            centre, m/s^2) and ``running_force`` (every running tire's force, N, shape
            ``(len(t_out), 4)``).
        """
        nq = self.nq
        y = np.zeros(2 * nq)
        cuts = self.breakpoints(float(t_out[-1]))
        defl = np.empty_like(t_out)
        acc = np.empty_like(t_out)
        forces = np.empty((len(t_out), int(self.running.sum())))
        mid = np.sin(self.k * 0.5 * self.p.span)
        # Tolerances: displacements are ~1e-2 m and below, velocities ~1e-1 m/s and below.
        atol = np.concatenate([np.full(nq, 1e-13), np.full(nq, 1e-11)])
        for t0, t1 in zip(cuts[:-1], cuts[1:], strict=True):
            on = self.on_span(0.5 * (t0 + t1))

            def rhs(t: float, yy: FloatArray, on: FloatArray = on) -> FloatArray:
                return np.concatenate([yy[nq:], self.force(t, yy[:nq], yy[nq:], on) / self.mass])

            sol = solve_ivp(
                rhs, (t0, t1), y, method="DOP853", rtol=1e-10, atol=atol, dense_output=True
            )
            assert sol.success, sol.message
            y = sol.y[:, -1]
            for i in np.flatnonzero((t_out >= t0) & (t_out <= t1)):
                ti = float(t_out[i])
                yi = sol.sol(ti)
                q, qd = yi[:nq], yi[nq:]
                defl[i] = -(q[self.iw] @ mid)
                # As the model does, the acceleration at t uses the contacts located at t.
                acc[i] = self.force(ti, q, qd, self.on_span(ti))[0] / self.mass[0]
                forces[i] = self.running_forces(ti, q, qd)
        return {"deflection": defl, "acceleration": acc, "running_force": forces}


# ---------------------------------------------------------------------------------- runs

RUNNING = [f"{CAR}.bogie{b}.running.{end}" for b in (1, 2) for end in ("front", "rear")]


@functools.cache
def model_run(speed_kmh: float, dt: float = DT) -> monorail.Result:
    """Run the model once per (speed, dt) for the whole module."""
    return monorail.simulate(scenario(speed_kmh, dt))


@functools.cache
def reference_run(speed_kmh: float, variant: str = "full") -> dict[str, FloatArray]:
    """Solve the reference at the model's sample times.

    Parameters
    ----------
    speed_kmh : float
        Running speed (km/h).
    variant : str
        ``"full"``, or one coupling term removed: ``"no_side_wheel_creep"``,
        ``"no_convective_rate"``, ``"no_longitudinal_creep"``,
        ``"no_air_spring_longitudinal"``, ``"no_geometric_stiffness"``.
    """
    p = Parameters.of(scenario(speed_kmh))
    options: dict[str, bool] = {}
    if variant == "no_side_wheel_creep":
        p = dataclasses.replace(p, ka_g=0.0, ka_s=0.0, km_g=0.0, km_s=0.0)
    elif variant == "no_longitudinal_creep":
        p = dataclasses.replace(p, kx_t=0.0)
    elif variant == "no_air_spring_longitudinal":
        p = dataclasses.replace(p, k_x=0.0, c_x=0.0)
    elif variant == "no_convective_rate":
        options["convective"] = False
    elif variant == "no_geometric_stiffness":
        options["geometric_stiffness"] = False
    else:
        assert variant == "full", variant
    return Reference(p, **options).solve(np.asarray(model_run(speed_kmh).t))


def peak_gaps(result: monorail.Result, ref: dict[str, FloatArray]) -> dict[str, float]:
    """Largest model-minus-reference gap of each signal over the passage, over its peak.

    The running-tire forces are compared by their dynamic part, over its largest value.
    """
    w = np.asarray(result.channel("span1.midspan.deflection"))
    a = np.asarray(result.channel(f"{CAR}.car_body.acceleration.vertical"))
    f0 = ref["running_force"][0, 0]
    gaps = {
        "deflection": np.abs(w - ref["deflection"]).max() / np.abs(ref["deflection"]).max(),
        "acceleration": np.abs(a - ref["acceleration"]).max() / np.abs(ref["acceleration"]).max(),
    }
    dynamic = np.abs(ref["running_force"] - f0).max()
    gaps["running_force"] = (
        max(
            np.abs(
                np.asarray(result.channel(f"{name}_{side}.force")) - ref["running_force"][:, j]
            ).max()
            for j, name in enumerate(RUNNING)
            for side in ("left", "right")
        )
        / dynamic
    )
    return {k: float(v) for k, v in gaps.items()}


# --------------------------------------------------------------------------------- tests

# The acceptance band: 1 % of each signal's peak over the whole passage.
ACCEPT = 0.01


@pytest.mark.parametrize("speed_kmh", [40.0, 70.0])
def test_one_car_crossing_one_span_matches_the_vertical_plane_reference(speed_kmh: float) -> None:
    result = model_run(speed_kmh)
    ref = reference_run(speed_kmh)
    assert {"span1.midspan.deflection", f"{CAR}.car_body.acceleration.vertical"} <= set(
        result.channels
    )
    # The reference's layout is the model's: the train's front at station 0 at t = 0, the
    # car body's centre half a car behind it.
    assert result.front_station == 0.0
    assert result.car_offsets[CAR] == pytest.approx(-0.5 * Parameters.of(scenario(40.0)).car_length)
    # The reference reads the same parameters: its static running-tire load is the model's
    # (the linear equilibrium solve differs only by its rounding).
    f0 = ref["running_force"][0, 0]
    for name in RUNNING:
        for side in ("left", "right"):
            assert result.static_tire_forces[f"{name}_{side}"] == pytest.approx(f0, rel=1e-12)
    # The unilateral contact never opens: no event in the model, and every running tire of
    # the reference keeps more than half its static load (it varies by less than 1 %).
    assert result.events == []
    assert ref["running_force"].min() > 0.5 * f0
    # The vertical plane decouples: left and right forces are equal and the lateral
    # acceleration stays at round-off (1e-12 m/s^2 against a vertical peak of 0.05).
    for name in RUNNING:
        left = np.asarray(result.channel(f"{name}_left.force"))
        np.testing.assert_allclose(result.channel(f"{name}_right.force"), left, rtol=0, atol=1e-6)
    assert np.abs(result.channel(f"{CAR}.car_body.acceleration.lateral")).max() < 1e-12
    # The signals are not trivial: the span deflects by millimetres under the car.
    assert np.abs(ref["deflection"]).max() > 1e-3
    gaps = peak_gaps(result, ref)
    # Measured: deflection 2.0e-7 / 3.7e-7, acceleration 1.8e-5 / 1.1e-5, running-tire
    # dynamic force 8e-5 / 5e-5 at 40 / 70 km/h: the 1 % band is met with a margin of 100
    # or more, and the reference's own integration error is below 1e-9 (Reference.solve).
    for signal, gap in gaps.items():
        assert gap < ACCEPT, (signal, gap)


def test_newmark_has_converged_at_the_comparison_step() -> None:
    # Halving dt changes the signals by far less than the 1 % band, so the comparison above
    # measures the model against the reference, not its time-stepping error. Deflection is
    # second order (Newmark's average acceleration); the car-body acceleration picks up a
    # first-order error where a running tire crosses a bearing, since the convective
    # damping force c v w' jumps there, so the step error is about twice the change below.
    # Measured: 1.5e-7 and 8.7e-6 of the peaks; both bounds leave a margin of 20 or more.
    fine = model_run(40.0, DT / 2)
    coarse = model_run(40.0)
    np.testing.assert_allclose(fine.t, coarse.t, rtol=0, atol=1e-9)
    for name, bound in (
        ("span1.midspan.deflection", 5e-6),
        (f"{CAR}.car_body.acceleration.vertical", 2e-4),
    ):
        a, b = np.asarray(fine.channel(name)), np.asarray(coarse.channel(name))
        assert np.abs(a - b).max() / np.abs(a).max() < bound, name
    # And the model approaches the reference as dt falls: the deflection gap shrinks by
    # about 4 (second order) per halving (measured 3.8).
    ref = reference_run(40.0)
    assert peak_gaps(fine, ref)["deflection"] < 0.5 * peak_gaps(coarse, ref)["deflection"]


@pytest.mark.parametrize(
    "variant",
    [
        "no_side_wheel_creep",
        "no_convective_rate",
        "no_longitudinal_creep",
        "no_air_spring_longitudinal",
        "no_geometric_stiffness",
    ],
)
def test_a_reference_without_one_coupling_term_leaves_the_band(variant: str) -> None:
    # The comparison can fail: against a reference lacking one term, the model leaves the
    # 1 % band, so the model carries each term with the reference's coefficient. Measured
    # at 40 km/h (deflection, acceleration, running-tire dynamic force, over their peaks):
    # side-wheel creep 2.5e-3, 7.1e-2, 0.41; convective gap rate 4e-5, 1.2e-2, 7.9e-2;
    # longitudinal creep 4e-5, 1.8e-3, 3.7e-2; air-spring longitudinal stiffness 3e-4,
    # 4e-3, 0.23; geometric stiffness 1e-4, 2.1e-3, 9.7e-2. The deflection and the car-body
    # acceleration alone resolve only the first two at 1 %; the tire force resolves all.
    wrong = peak_gaps(model_run(40.0), reference_run(40.0, variant))
    assert max(wrong.values()) > ACCEPT, wrong
