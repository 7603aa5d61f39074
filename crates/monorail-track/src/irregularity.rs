//! Beam-surface irregularities: one-sided power spectral densities and seeded synthesis of
//! stationary random profiles by harmonic superposition.
//!
//! Convention (stated once, used everywhere): `Omega` in rad/m, one-sided PSD `G(Omega)` in
//! m^2/(rad/m), so that `Var r = int G dOmega` over the band. The paper's Table 1 spectra
//! `gamma / (Omega^n + beta^n)` are read in cm^2/(rad/m) (docs/parameters.md says why) and
//! converted by 1e-4 m^2/cm^2.
//!
//! Synthesis (docs/alignment.md, Irregularities): `N` harmonics at `Omega_k = Omega_l + (k - 1/2) dOmega`
//! (optionally jittered within their bin so the profile does not repeat), phases uniform in
//! `[0, 2 pi)` from a ChaCha8 generator seeded by the user, amplitudes `sqrt(2 G(Omega_k) dOmega)`:
//! `r(x) = sum_k A_k cos(Omega_k x + phi_k)`, `Var r = sum_k A_k^2 / 2` exactly over a period.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

use crate::error::{TrackError, positive};

/// A one-sided PSD with its band.
#[derive(Debug, Clone, PartialEq)]
pub enum Psd {
    /// `scale * gamma / (Omega^n + beta^n)` (paper Table 1; `scale` converts to SI).
    Rational {
        gamma: f64,
        beta: f64,
        n: f64,
        scale: f64,
        band: (f64, f64),
    },
    /// US FRA track-geometry spectrum `scale * k A Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2))`.
    Fra {
        a: f64,
        omega_c: f64,
        k: f64,
        scale: f64,
        band: (f64, f64),
    },
    /// A user table `(Omega, G)` in SI, interpolated log-log; the band is the table's range.
    Table { omega: Vec<f64>, psd: Vec<f64> },
}

/// Wavelengths of a preset's band (m): from 1 cm (the tire's contact patch filters out
/// shorter ones) to 10 km (longer ones are the alignment's geometry, not irregularity).
pub const WAVELENGTH_M: (f64, f64) = (0.01, 1e4);

/// Profile length (m): 1 cm to 1000 km, longer than any line.
pub const PROFILE_LENGTH_M: (f64, f64) = (0.01, 1e6);

/// Smallest grid step (m): 0.1 mm, far below the shortest wavelength of any band (1 cm); as
/// the scenario's `irregularity.dx`. Above, the band bounds it (two samples per shortest
/// wavelength).
pub const MIN_DX_M: f64 = 1e-4;

/// Factor on a profile: up to 100 times a preset's amplitude (mm become dm), as the
/// scenario's `scale`.
pub const SCALE: (f64, f64) = (0.0, 100.0);

/// Wavelengths 0.5-100 m as a band in rad/m.
pub const DEFAULT_BAND: (f64, f64) = (
    2.0 * std::f64::consts::PI / 100.0,
    2.0 * std::f64::consts::PI / 0.5,
);

impl Psd {
    /// A named preset: `"running"`, `"guide"`, `"stabilizing"` (paper Table 1, cm^2/(rad/m),
    /// wavelengths 0.5-100 m), `"fra6-vertical"`, `"fra6-lateral"` (FRA class 6, k = 0.25).
    pub fn preset(name: &str) -> Result<Self, TrackError> {
        let cm2 = 1e-4;
        let table1 = |gamma, beta, n| Psd::Rational {
            gamma,
            beta,
            n,
            scale: cm2,
            band: DEFAULT_BAND,
        };
        Ok(match name {
            "running" => table1(0.0005, 0.35, 3.00),
            "guide" => table1(0.0006, 0.50, 2.80),
            "stabilizing" => table1(0.0006, 0.50, 2.60),
            // FRA class 6: A_v = A_a = 0.0339 cm^2 rad/m, Omega_c = 0.8245 rad/m.
            "fra6-vertical" | "fra6-lateral" => Psd::Fra {
                a: 0.0339,
                omega_c: 0.8245,
                k: 0.25,
                scale: cm2,
                band: DEFAULT_BAND,
            },
            other => {
                return Err(TrackError::invalid(
                    "psd",
                    "one of \"running\", \"guide\", \"stabilizing\", \"fra6-vertical\", \"fra6-lateral\"",
                    format!("{other:?}"),
                ));
            }
        })
    }

    /// A preset with its settings (docs/parameters.md: all four are settings): the wavelength
    /// band (m), the unit the preset's numbers are read in (`"cm2"`: cm^2/(rad/m), the
    /// default reading of Table 1; `"m2"`: m^2/(rad/m)), and whether they are two-sided (the
    /// one-sided PSD is then twice the value). Only for the analytic presets.
    pub fn preset_with(
        name: &str,
        wavelength_min: f64,
        wavelength_max: f64,
        unit: &str,
        two_sided: bool,
    ) -> Result<Self, TrackError> {
        let wavelength = |field: &str, v: f64| {
            let (low, high) = WAVELENGTH_M;
            if v.is_finite() && (low..=high).contains(&v) {
                Ok(v)
            } else {
                Err(TrackError::invalid(
                    field,
                    &format!("finite and > 0, in [{low}, {high:e}] (m)"),
                    v,
                ))
            }
        };
        let lmin = wavelength("wavelength_min", wavelength_min)?;
        let lmax = wavelength("wavelength_max", wavelength_max)?;
        if lmax <= lmin {
            return Err(TrackError::invalid(
                "wavelength_max",
                &format!("> wavelength_min = {lmin} m"),
                lmax,
            ));
        }
        let unit_scale = match unit {
            "cm2" => 1e-4,
            "m2" => 1.0,
            other => {
                return Err(TrackError::invalid(
                    "unit",
                    "one of \"cm2\", \"m2\"",
                    format!("{other:?}"),
                ));
            }
        };
        let sided = if two_sided { 2.0 } else { 1.0 };
        let new_band = (
            2.0 * std::f64::consts::PI / lmax,
            2.0 * std::f64::consts::PI / lmin,
        );
        let mut psd = Self::preset(name)?;
        match &mut psd {
            Psd::Rational { scale, band, .. } | Psd::Fra { scale, band, .. } => {
                *scale = unit_scale * sided;
                *band = new_band;
            }
            Psd::Table { .. } => unreachable!("presets are analytic"),
        }
        Ok(psd)
    }

    /// A user table, validated: at least 2 points, Omega strictly increasing and > 0, G > 0.
    pub fn table(omega: Vec<f64>, psd: Vec<f64>) -> Result<Self, TrackError> {
        if omega.len() < 2 || omega.len() != psd.len() {
            return Err(TrackError::invalid(
                "psd.table",
                "two equal-length columns of at least 2 rows",
                format!("{} and {} values", omega.len(), psd.len()),
            ));
        }
        for (i, w) in omega.windows(2).enumerate() {
            if !(w[0] > 0.0 && w[1] > w[0] && w[1].is_finite()) {
                return Err(TrackError::invalid(
                    &format!("psd.table.omega[{}]", i + 1),
                    "finite, > 0 and strictly increasing (rad/m)",
                    w[1],
                ));
            }
        }
        for (i, g) in psd.iter().enumerate() {
            positive(&format!("psd.table.psd[{i}]"), *g)?;
        }
        Ok(Psd::Table { omega, psd })
    }

    /// The band `(Omega_l, Omega_u)` (rad/m).
    pub fn band(&self) -> (f64, f64) {
        match self {
            Psd::Rational { band, .. } | Psd::Fra { band, .. } => *band,
            Psd::Table { omega, .. } => (omega[0], omega[omega.len() - 1]),
        }
    }

    /// `G(Omega)` in m^2/(rad/m); 0 outside the band.
    pub fn eval(&self, omega: f64) -> f64 {
        let (lo, hi) = self.band();
        if !(omega >= lo && omega <= hi) {
            return 0.0;
        }
        match self {
            Psd::Rational {
                gamma,
                beta,
                n,
                scale,
                ..
            } => scale * gamma / (omega.powf(*n) + beta.powf(*n)),
            Psd::Fra {
                a,
                omega_c,
                k,
                scale,
                ..
            } => {
                scale * k * a * omega_c * omega_c
                    / (omega * omega * (omega * omega + omega_c * omega_c))
            }
            Psd::Table { omega: w, psd } => {
                let i = w.partition_point(|&x| x <= omega).clamp(1, w.len() - 1);
                let t = (omega.ln() - w[i - 1].ln()) / (w[i].ln() - w[i - 1].ln());
                (psd[i - 1].ln() + t * (psd[i].ln() - psd[i - 1].ln())).exp()
            }
        }
    }
}

/// A synthesized profile on a uniform grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Station of sample 0 and the grid step (m).
    pub start: f64,
    pub dx: f64,
    /// Samples (m).
    pub values: Vec<f64>,
    /// Harmonic frequencies (rad/m) and amplitudes (m) used.
    pub omega: Vec<f64>,
    pub amplitude: Vec<f64>,
}

impl Profile {
    /// The sum of the harmonics' variances `sum A_k^2 / 2` (m^2).
    pub fn discrete_variance(&self) -> f64 {
        self.amplitude.iter().map(|a| 0.5 * a * a).sum()
    }

    /// The grid cell holding station `s` and the fraction across it; `None` outside.
    #[inline]
    fn cell(&self, s: f64) -> Option<(usize, f64)> {
        let u = (s - self.start) / self.dx;
        if u.is_nan() || u < 0.0 {
            return None;
        }
        let i = u as usize;
        (i + 1 < self.values.len()).then_some((i, u - i as f64))
    }

    /// Value at station `s` by linear interpolation (0 outside the grid).
    #[inline]
    pub fn at(&self, s: f64) -> f64 {
        self.cell(s).map_or(0.0, |(i, f)| {
            self.values[i] * (1.0 - f) + self.values[i + 1] * f
        })
    }

    /// Slope d/ds at `s` of the linear interpolation (0 outside the grid).
    #[inline]
    pub fn slope_at(&self, s: f64) -> f64 {
        self.cell(s).map_or(0.0, |(i, _)| {
            (self.values[i + 1] - self.values[i]) / self.dx
        })
    }
}

/// Synthesis settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Synthesis {
    /// Number of harmonics.
    pub harmonics: usize,
    /// Jitter each frequency uniformly within its bin (no periodicity).
    pub jitter: bool,
    /// Multiply the profile by this factor (>= 0).
    pub scale: f64,
}

impl Default for Synthesis {
    fn default() -> Self {
        Self {
            harmonics: 2000,
            jitter: true,
            scale: 1.0,
        }
    }
}

#[inline]
fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    // 53 random bits -> [0, 1)
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Synthesize a profile of `length` (m) from station `start` on a grid `dx` (m) from `psd`,
/// reproducibly from `seed`: the same inputs give bitwise the same profile on any machine.
pub fn synthesize(
    psd: &Psd,
    start: f64,
    length: f64,
    dx: f64,
    seed: u64,
    settings: Synthesis,
) -> Result<Profile, TrackError> {
    let never = &mut || false;
    let p = synthesize_cancellable(psd, start, length, dx, seed, settings, never)?;
    Ok(p.expect("never cancelled"))
}

/// Most harmonics of one synthesis. A million bins over the default 0.5-100 m band are
/// 1.25e-5 rad/m wide: without jitter the profile repeats only after 2 pi / dOmega = 500 km,
/// longer than any line, so more harmonics add time, not fidelity. (The product with the
/// samples is bounded separately, by [`MAX_WORK`].)
pub const MAX_HARMONICS: usize = 1_000_000;

/// The range of a harmonics count as the messages word it: `in [1, 1000000]`.
pub fn harmonics_allowed() -> String {
    format!("in [1, {MAX_HARMONICS}]")
}

/// Most grid samples a profile may have.
pub const MAX_SAMPLES: usize = 50_000_000;

/// Most harmonic evaluations (harmonics times samples) one profile may take (about 10 s).
pub const MAX_WORK: f64 = 1e10;

/// How often (at least) [`synthesize_cancellable`] asks whether to stop.
pub const CHECK_INTERVAL: std::time::Duration = std::time::Duration::from_millis(50);

/// [`synthesize`], asking `cancel()` at least every [`CHECK_INTERVAL`] of work (and never
/// more often) whether to stop; `Ok(None)` when it said so. The profile does not depend on
/// when or how often `cancel` is asked.
pub fn synthesize_cancellable(
    psd: &Psd,
    start: f64,
    length: f64,
    dx: f64,
    seed: u64,
    settings: Synthesis,
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Option<Profile>, TrackError> {
    let mut last = std::time::Instant::now();
    let mut stop = move || {
        if last.elapsed() >= CHECK_INTERVAL {
            last = std::time::Instant::now();
            cancel()
        } else {
            false
        }
    };
    let (min_length, max_length) = PROFILE_LENGTH_M;
    if !(length.is_finite() && (min_length..=max_length).contains(&length)) {
        return Err(TrackError::invalid(
            "length",
            &format!("finite and > 0, in [{min_length}, {max_length:e}] (m)"),
            length,
        ));
    }
    if !(dx.is_finite() && dx >= MIN_DX_M) {
        return Err(TrackError::invalid(
            "dx",
            &format!("finite and >= {MIN_DX_M:e} (m)"),
            dx,
        ));
    }
    let (lo, hi) = psd.band();
    if dx > std::f64::consts::PI / hi {
        return Err(TrackError::invalid(
            "dx",
            &format!(
                "<= pi / Omega_u = {} m (the band's shortest wavelength needs two samples)",
                std::f64::consts::PI / hi
            ),
            dx,
        ));
    }
    if !(1..=MAX_HARMONICS).contains(&settings.harmonics) {
        return Err(TrackError::invalid(
            "harmonics",
            &harmonics_allowed(),
            settings.harmonics,
        ));
    }
    let (min_scale, max_scale) = SCALE;
    if !(settings.scale.is_finite() && (min_scale..=max_scale).contains(&settings.scale)) {
        return Err(TrackError::invalid(
            "scale",
            &format!("finite and >= 0, in [{min_scale}, {max_scale}]"),
            settings.scale,
        ));
    }
    let cells = (length / dx).ceil();
    if !cells.is_finite() || cells >= MAX_SAMPLES as f64 {
        return Err(TrackError::invalid(
            "dx",
            &format!("large enough for at most 5e7 samples over {length} m"),
            dx,
        ));
    }
    let n_samples = cells as usize + 1;
    if settings.harmonics as f64 * n_samples as f64 > MAX_WORK {
        return Err(TrackError::invalid(
            "harmonics",
            &format!(
                "at most {} for {n_samples} samples (harmonics times samples <= 1e10)",
                (MAX_WORK / n_samples as f64).floor()
            ),
            settings.harmonics,
        ));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let d_omega = (hi - lo) / settings.harmonics as f64;
    let mut omega = Vec::with_capacity(settings.harmonics);
    let mut amplitude = Vec::with_capacity(settings.harmonics);
    let mut phase = Vec::with_capacity(settings.harmonics);
    for k in 0..settings.harmonics {
        let offset = if settings.jitter {
            uniform(&mut rng)
        } else {
            0.5
        };
        let w = lo + (k as f64 + offset) * d_omega;
        omega.push(w);
        amplitude.push(settings.scale * (2.0 * psd.eval(w) * d_omega).sqrt());
        phase.push(2.0 * std::f64::consts::PI * uniform(&mut rng));
    }
    // Each harmonic by the angle-addition recurrence along the grid (one sin/cos per harmonic),
    // eight harmonics at a time: along the grid the eight rotations are independent (no chain
    // of dependent multiplications), and they and the eight products vectorise.
    const LANES: usize = 8;
    let mut values = vec![0.0; n_samples];
    let anchor = |k: usize, j: usize| (omega[k] * (start + j as f64 * dx) + phase[k]).sin_cos();
    for first in (0..omega.len()).step_by(LANES) {
        if stop() {
            return Ok(None);
        }
        let lanes = (omega.len() - first).min(LANES);
        // Unused lanes have zero amplitude and a fixed rotation.
        let (mut a, mut c, mut sn) = ([0.0; LANES], [1.0; LANES], [0.0; LANES]);
        let (mut dc, mut ds) = ([1.0; LANES], [0.0; LANES]);
        for l in 0..lanes {
            let k = first + l;
            a[l] = amplitude[k];
            (ds[l], dc[l]) = (omega[k] * dx).sin_cos();
            (sn[l], c[l]) = anchor(k, 0);
        }
        for (j, v) in values.iter_mut().enumerate() {
            let p: [f64; LANES] = std::array::from_fn(|l| a[l] * c[l]);
            *v += ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
            for l in 0..LANES {
                let c_next = c[l] * dc[l] - sn[l] * ds[l];
                sn[l] = sn[l] * dc[l] + c[l] * ds[l];
                c[l] = c_next;
            }
            // Re-anchor every 4096 samples so rounding cannot accumulate.
            if j % 4096 == 4095 {
                for l in 0..lanes {
                    (sn[l], c[l]) = anchor(first + l, j + 1);
                }
            }
        }
    }
    Ok(Some(Profile {
        start,
        dx,
        values,
        omega,
        amplitude,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn synthesis_stops_when_cancelled_and_does_not_depend_on_the_checks() {
        let p = Psd::preset("running").unwrap();
        let s = Synthesis::default();
        let full = synthesize(&p, 0.0, 500.0, 0.05, 7, s).unwrap();
        let mut calls = 0;
        let asked = synthesize_cancellable(&p, 0.0, 500.0, 0.05, 7, s, &mut || {
            calls += 1;
            false
        })
        .unwrap()
        .unwrap();
        assert_eq!(asked, full); // bitwise: the checks change nothing
        let big = Synthesis {
            harmonics: 100_000,
            ..s
        };
        let t = std::time::Instant::now();
        let stopped = synthesize_cancellable(&p, 0.0, 4000.0, 0.05, 7, big, &mut || true);
        assert!(stopped.unwrap().is_none());
        // The first check comes after CHECK_INTERVAL (50 ms) of work: well under a second.
        assert!(t.elapsed().as_secs_f64() < 1.0);
        let e = synthesize(&p, 0.0, 1e6, 1e-4, 7, s)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("dx: must be large enough"), "{e}");
    }

    #[test]
    fn the_harmonics_count_is_held_to_its_range_by_name() {
        // 1 cm of profile at 1 cm spacing: two samples, so the work bound never binds here.
        let p = Psd::preset("running").unwrap();
        let run = |harmonics| {
            let s = Synthesis {
                harmonics,
                ..Synthesis::default()
            };
            synthesize(&p, 0.0, 0.01, 0.01, 7, s)
        };
        assert!(run(1).is_ok() && run(MAX_HARMONICS).is_ok());
        for bad in [0, MAX_HARMONICS + 1] {
            let e = run(bad).unwrap_err().to_string();
            assert_eq!(e, format!("harmonics: must be in [1, 1000000], got {bad}"));
        }
    }

    #[test]
    fn the_profile_length_grid_step_and_scale_are_held_to_their_ranges_by_name() {
        let p = Psd::preset("running").unwrap();
        let run = |length, dx, scale| {
            let s = Synthesis {
                harmonics: 10,
                scale,
                ..Synthesis::default()
            };
            synthesize(&p, 0.0, length, dx, 7, s).map(drop)
        };
        let (l0, l1) = PROFILE_LENGTH_M;
        // 1000 km at 0.25 m (the band's coarsest grid): 4e6 samples of 10 harmonics.
        assert!(run(l0, 0.01, 1.0).is_ok() && run(l1, 0.25, 1.0).is_ok());
        for bad in [l0 * (1.0 - 1e-12), l1 * (1.0 + 1e-12), f64::NAN] {
            let e = run(bad, 0.01, 1.0).unwrap_err().to_string();
            assert!(
                e.starts_with("length: must be finite and > 0, in [0.01, 1e6] (m), got"),
                "{e}"
            );
        }
        assert!(run(1.0, MIN_DX_M, 1.0).is_ok());
        let e = run(1.0, MIN_DX_M * (1.0 - 1e-12), 1.0)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("dx: must be finite and >= 1e-4 (m), got"),
            "{e}"
        );
        let (s0, s1) = SCALE;
        assert!(run(1.0, 0.01, s0).is_ok() && run(1.0, 0.01, s1).is_ok());
        for bad in [-1e-300, s1 * (1.0 + 1e-12), f64::INFINITY] {
            let e = run(1.0, 0.01, bad).unwrap_err().to_string();
            assert!(
                e.starts_with("scale: must be finite and >= 0, in [0, 100], got"),
                "{e}"
            );
        }
        let wl = |lmin| Psd::preset_with("running", lmin, 100.0, "cm2", false);
        assert!(wl(WAVELENGTH_M.0).is_ok());
        let e = wl(WAVELENGTH_M.0 * (1.0 - 1e-12)).unwrap_err().to_string();
        assert!(
            e.starts_with("wavelength_min: must be finite and > 0, in [0.01, 1e4] (m)"),
            "{e}"
        );
    }

    #[test]
    fn table1_presets_give_the_rms_stated_in_parameters_md() {
        // docs/parameters.md: running-surface RMS about 0.65 mm, guide/stabilizing about 0.47 mm
        // over 0.5-100 m (cm^2 reading), quoted to two digits: within 5 % (computed 0.648,
        // 0.483, 0.460 mm). Integral by the midpoint rule on 2e5 bins (1e-6 relative).
        for (name, rms) in [
            ("running", 0.65e-3),
            ("guide", 0.47e-3),
            ("stabilizing", 0.47e-3),
        ] {
            let p = Psd::preset(name).unwrap();
            let (lo, hi) = p.band();
            let n = 200_000;
            let h = (hi - lo) / n as f64;
            let var: f64 = (0..n).map(|k| p.eval(lo + (k as f64 + 0.5) * h) * h).sum();
            let got = var.sqrt();
            assert!((got / rms - 1.0).abs() < 0.05, "{name}: {got}");
        }
    }
}
