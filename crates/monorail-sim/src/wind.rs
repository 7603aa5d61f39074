//! Crosswind on the car bodies: the mean wind raised over a ramp, a seeded gust field at the
//! cars (one longitudinal gust component per car, from a standard spectrum with Davenport
//! coherence between the cars), the relative wind each car body meets and its quasi-steady
//! aerodynamic loads. Derivation and approximations: docs/operations.md, Crosswind.
//!
//! The loads depend on time alone (the body's own motion in the relative wind is neglected),
//! so they add to the generalized forces and nothing to the tangent.

use std::f64::consts::PI;

use monorail_vehicle::{AeroCoefficients, BodyKind, Train};

use crate::error::SimError;

/// The gust spectrum of the along-wind component.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GustSpectrum {
    /// von Karman: `f S / sigma^2 = 4 n / (1 + 70.8 n^2)^(5/6)`, `n = f L / U`.
    VonKarman,
    /// Kaimal: `f S / sigma^2 = 4 n / (1 + 6 n)^(5/3)`.
    Kaimal,
}

impl GustSpectrum {
    /// The spectrum's name in `wind.spectrum`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "von_karman" => Some(Self::VonKarman),
            "kaimal" => Some(Self::Kaimal),
            _ => None,
        }
    }

    /// One-sided spectral density (m^2/s^2 per Hz) at `f` (Hz) of a gust of standard
    /// deviation `sigma` (m/s), length scale `length` (m) in a mean wind `speed` (m/s); both
    /// forms integrate to `sigma^2` over `f` in `[0, inf)`.
    pub fn density(self, f: f64, sigma: f64, length: f64, speed: f64) -> f64 {
        let n = f * length / speed;
        let shape = match self {
            Self::VonKarman => (1.0 + 70.8 * n * n).powf(-5.0 / 6.0),
            Self::Kaimal => (1.0 + 6.0 * n).powf(-5.0 / 3.0),
        };
        sigma * sigma * 4.0 * length / speed * shape
    }
}

/// Davenport's decay constant of the coherence `exp(-C f d / U)` between points `d` apart
/// across the wind (a common value for horizontal separations).
pub const COHERENCE_DECAY: f64 = 7.0;
/// The gust field's highest frequency (Hz): above the car bodies' modes and the band where
/// the quasi-steady loads hold.
pub const GUST_MAX_FREQUENCY: f64 = 5.0;
/// Its time grid's step (s): ten samples of the highest frequency's period.
pub const GUST_STEP: f64 = 0.02;
/// The stream of the scenario's seed the gust field is drawn from (the irregularity profiles
/// use streams `3 k + part`, k < 3).
pub const GUST_STREAM: u64 = 1 << 32;

/// The wind's settings (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindSpec {
    /// Mean speed (m/s), >= 0.
    pub speed: f64,
    /// Direction it blows from (rad) relative to the direction of travel, > 0 from the left.
    pub direction: f64,
    /// The mean wind rises as a raised cosine over this time from t = 0 (s); 0: a step.
    pub ramp: f64,
    /// Air density (kg/m^3).
    pub air_density: f64,
    /// Gust standard deviation over the mean speed; 0: steady.
    pub turbulence_intensity: f64,
    /// Gust length scale (m).
    pub length_scale: f64,
    pub spectrum: GustSpectrum,
}

/// One car body in the wind: its body index, its coefficients and its centre of gravity's
/// height above the running surface (m).
#[derive(Debug, Clone)]
struct CarInWind {
    body: usize,
    aero: AeroCoefficients,
    cg_height: f64,
}

/// The along-wind gust at every car on a uniform time grid, read by linear interpolation.
#[derive(Debug, Clone, PartialEq)]
pub struct Gusts {
    step: f64,
    /// Per car, the gust (m/s) at `k step`.
    series: Vec<Vec<f64>>,
}

impl Gusts {
    /// Gusts given as series on a grid of `step` (s), one per car (a test's harmonic gust).
    pub fn from_series(step: f64, series: Vec<Vec<f64>>) -> Self {
        Self { step, series }
    }

    /// The gust at car `car` at time `t` (held beyond the grid).
    pub fn at(&self, car: usize, t: f64) -> f64 {
        let s = &self.series[car];
        let x = (t / self.step).max(0.0);
        let k = (x as usize).min(s.len().saturating_sub(2));
        let w = (x - k as f64).min(1.0);
        s[k] + w * (s[k + 1] - s[k])
    }

    /// The spectral representation (Shinozuka and Deodatis, Appl Mech Rev 44(4), 1991) of
    /// the gusts at points `stations` apart along the track (m) over `[0, duration]` s: at
    /// frequencies `f_m = (m - 1/2) df` up to [`GUST_MAX_FREQUENCY`], the Cholesky factor `H`
    /// of the cross-spectral matrix `S(f) exp(-C f |x_i - x_j| / U)` and independent uniform
    /// phases: `u_i(t) = sum_j sum_m H_ij(f_m) sqrt(2 df) cos(2 pi f_m t + phi_jm)`.
    pub fn synthesize(spec: &WindSpec, stations: &[f64], duration: f64, seed: u64) -> Self {
        let n = stations.len();
        let n_t = (duration / GUST_STEP).ceil() as usize + 2;
        // df no wider than 1 / duration, so the field does not repeat within the run.
        let n_f = ((GUST_MAX_FREQUENCY * duration).ceil() as usize).max(64);
        let df = GUST_MAX_FREQUENCY / n_f as f64;
        let sigma = spec.turbulence_intensity * spec.speed;
        let mut rng = monorail_track::seeds::stream_seed(seed, GUST_STREAM);
        let mut uniform = || {
            rng = monorail_track::seeds::splitmix64(rng);
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        // Per frequency: the amplitudes H_ij sqrt(2 df) (lower triangle) and the phases.
        let mut amplitude = vec![0.0; n_f * n * n];
        let mut phase = vec![0.0; n_f * n];
        let mut c = vec![0.0; n * n];
        for m in 0..n_f {
            let f = (m as f64 + 0.5) * df;
            let s = spec
                .spectrum
                .density(f, sigma, spec.length_scale, spec.speed);
            for i in 0..n {
                for j in 0..n {
                    let d = (stations[i] - stations[j]).abs();
                    c[i * n + j] = s * (-COHERENCE_DECAY * f * d / spec.speed).exp();
                }
            }
            cholesky_in_place(&mut c, n);
            let a = &mut amplitude[m * n * n..(m + 1) * n * n];
            for (x, h) in a.iter_mut().zip(&c) {
                *x = h * (2.0 * df).sqrt();
            }
            for j in 0..n {
                phase[m * n + j] = 2.0 * PI * uniform();
            }
        }
        let mut series = vec![vec![0.0; n_t]; n];
        let mut cosines = vec![0.0; n];
        for k in 0..n_t {
            let t = k as f64 * GUST_STEP;
            for m in 0..n_f {
                let w = 2.0 * PI * (m as f64 + 0.5) * df;
                for (j, cj) in cosines.iter_mut().enumerate() {
                    *cj = (w * t + phase[m * n + j]).cos();
                }
                let a = &amplitude[m * n * n..(m + 1) * n * n];
                for (i, s) in series.iter_mut().enumerate() {
                    s[k] += (0..=i).map(|j| a[i * n + j] * cosines[j]).sum::<f64>();
                }
            }
        }
        Self {
            step: GUST_STEP,
            series,
        }
    }
}

/// The lower Cholesky factor of the symmetric positive definite `n x n` matrix `a` (row
/// major), in place (the upper triangle zeroed).
fn cholesky_in_place(a: &mut [f64], n: usize) {
    for j in 0..n {
        let d = a[j * n + j] - (0..j).map(|k| a[j * n + k].powi(2)).sum::<f64>();
        let d = d.max(0.0).sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let s = a[i * n + j] - (0..j).map(|k| a[i * n + k] * a[j * n + k]).sum::<f64>();
            a[i * n + j] = if d > 0.0 { s / d } else { 0.0 };
        }
        for i in 0..j {
            a[i * n + j] = 0.0;
        }
    }
}

/// The aerodynamic loads on one car body at one instant: the relative wind and the forces
/// (N) and moments (N m) in the car's axes about the running surface under its centre.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WindLoad {
    /// Speed of the relative wind (m/s).
    pub relative_speed: f64,
    /// Its yaw angle (rad), > 0 from the left.
    pub yaw_angle: f64,
    pub side_force: f64,
    pub lift: f64,
    pub roll_moment: f64,
    pub pitch_moment: f64,
    pub yaw_moment: f64,
}

/// The wind over a train: the settings, the cars in it and their gusts.
#[derive(Debug, Clone)]
pub struct Wind {
    spec: WindSpec,
    cars: Vec<CarInWind>,
    gusts: Option<Gusts>,
}

impl Wind {
    /// The wind of `spec` over `train`'s car bodies, every car type with its coefficients
    /// (`train.{car}.aero` otherwise); with turbulence, its gusts over `[0, duration]` from
    /// `seed`.
    pub fn new(spec: WindSpec, train: &Train, duration: f64, seed: u64) -> Result<Self, SimError> {
        let mut cars = Vec::new();
        let mut stations = Vec::new();
        for (b, body) in train.bodies().iter().enumerate() {
            if body.kind != BodyKind::CarBody {
                continue;
            }
            let car = &train.cars()[body.car];
            let aero = car.aero.clone().ok_or_else(|| {
                SimError::invalid(
                    &format!("train.{}.aero", car.name),
                    "the car type's aerodynamic coefficients when wind.speed > 0",
                    "none",
                )
            })?;
            cars.push(CarInWind {
                body: b,
                aero,
                cg_height: body.cg_height,
            });
            stations.push(body.station_offset);
        }
        let gusts = (spec.turbulence_intensity > 0.0 && spec.speed > 0.0)
            .then(|| Gusts::synthesize(&spec, &stations, duration, seed));
        Ok(Self { spec, cars, gusts })
    }

    /// Replace the gusts (one series per car body, front first).
    pub fn with_gusts(mut self, gusts: Gusts) -> Self {
        self.gusts = Some(gusts);
        self
    }

    pub fn spec(&self) -> &WindSpec {
        &self.spec
    }

    /// The gusts at the cars, if any.
    pub fn gusts(&self) -> Option<&Gusts> {
        self.gusts.as_ref()
    }

    /// Number of car bodies in the wind, front first.
    pub fn n_cars(&self) -> usize {
        self.cars.len()
    }

    /// Body index of car `car`.
    pub fn body(&self, car: usize) -> usize {
        self.cars[car].body
    }

    /// The ramp's factor at `t`: a raised cosine from 0 at t = 0 to 1 at `ramp`.
    pub fn ramp_factor(&self, t: f64) -> f64 {
        let r = self.spec.ramp;
        if t >= r {
            1.0
        } else if t <= 0.0 {
            0.0
        } else {
            0.5 * (1.0 - (PI * t / r).cos())
        }
    }

    /// The loads on car `car` at time `t` with the train running at `train_speed` (m/s).
    pub fn load(&self, car: usize, t: f64, train_speed: f64) -> WindLoad {
        let gust = self.gusts.as_ref().map_or(0.0, |g| g.at(car, t));
        let u = self.ramp_factor(t) * (self.spec.speed + gust);
        let (sb, cb) = self.spec.direction.sin_cos();
        // The air's velocity relative to the car, reversed: from ahead at V + U cos(beta),
        // from the left at U sin(beta).
        let (ahead, left) = (train_speed + u * cb, u * sb);
        let v2 = ahead * ahead + left * left;
        let psi = left.atan2(ahead);
        let a = &self.cars[car].aero;
        let q = 0.5 * self.spec.air_density * v2 * a.reference_area;
        let [side, lift, roll, pitch, yaw] = a.at(psi);
        let h = a.reference_length;
        WindLoad {
            relative_speed: v2.sqrt(),
            yaw_angle: psi,
            side_force: q * side,
            lift: q * lift,
            roll_moment: q * h * roll,
            pitch_moment: q * h * pitch,
            yaw_moment: q * h * yaw,
        }
    }

    /// The generalized forces of `load` on car `car`'s body coordinates (lateral, vertical,
    /// roll, pitch, yaw about its centre of gravity): the moments moved from the running
    /// surface up to the centre of gravity `h` above it, where the side force adds `h F_y`
    /// to the roll moment.
    pub fn generalized(&self, car: usize, load: &WindLoad) -> [f64; 5] {
        let h = self.cars[car].cg_height;
        [
            load.side_force,
            load.lift,
            load.roll_moment + h * load.side_force,
            load.pitch_moment,
            load.yaw_moment,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(spectrum: GustSpectrum) -> WindSpec {
        WindSpec {
            speed: 30.0,
            direction: 0.5 * PI,
            ramp: 0.0,
            air_density: 1.225,
            turbulence_intensity: 0.15,
            length_scale: 80.0,
            spectrum,
        }
    }

    #[test]
    fn both_spectra_hold_the_gust_variance() {
        // Closed forms: int_0^inf 4 (1 + 6 n)^(-5/3) dn = 1 (Kaimal) and int_0^inf
        // 4 (1 + 70.8 n^2)^(-5/6) dn = 4 sqrt(pi) Gamma(1/3) / (2 Gamma(5/6) sqrt(70.8)) = 1.000
        // (von Karman's 70.8 is chosen so); Kaimal's integral to F is 1 - (1 + 6 F L / U)^(-2/3).
        // Midpoint sums on a log grid to 1e4 Hz: 1e-3 bounds the quadrature and the tail.
        let (sigma, l, u) = (2.0, 80.0, 30.0);
        for s in [GustSpectrum::VonKarman, GustSpectrum::Kaimal] {
            let (mut total, mut f) = (0.0, 1e-6_f64);
            while f < 1e4 {
                let g = f * 1.001;
                total += s.density((f * g).sqrt(), sigma, l, u) * (g - f);
                f = g;
            }
            assert!(
                (total / (sigma * sigma) - 1.0).abs() < 2e-3,
                "{s:?}: {total}"
            );
        }
    }

    /// The complex amplitude of `x` (sampled at `GUST_STEP` over a whole number of periods
    /// of `f`) at frequency `f`: the discrete Fourier sum.
    fn amplitude(x: &[f64], f: f64) -> (f64, f64) {
        let n = x.len() as f64;
        let (mut re, mut im) = (0.0, 0.0);
        for (k, v) in x.iter().enumerate() {
            let p = 2.0 * PI * f * k as f64 * GUST_STEP;
            re += v * p.cos();
            im -= v * p.sin();
        }
        (2.0 * re / n, 2.0 * im / n)
    }

    #[test]
    fn the_gusts_have_the_target_spectrum_and_coherence() {
        // Two cars 6 m apart in a 30 m/s wind, 400 s of gusts. Over the first 400 s the lines
        // f_m = (m + 1/2) / 400 Hz are orthogonal, so each line's amplitude is read back by a
        // Fourier sum. In bands of 100 lines: the second car's spectrum (random, its lines'
        // powers chi-square with 2 degrees of freedom per independent phase) against the
        // target, within 0.4 of it (a line's power varies by at most 0.71 of its mean with the
        // phase difference, so 0.4 is over 5 standard errors of the band); the co-coherence
        // against the band's power-weighted exp(-7 f d / U), within 4 standard errors of a band
        // estimate, 4 sqrt((1 - gamma^2) / 200), rounded up to 0.3 sqrt(1 - gamma^2). The first
        // car's power is exact (its own phases alone): 1e-6.
        let s = spec(GustSpectrum::VonKarman);
        let (d, duration) = (6.0, 400.0);
        let g = Gusts::synthesize(&s, &[0.0, -d], duration, 7);
        let n = (duration / GUST_STEP).round() as usize;
        let (x0, x1) = (&g.series[0][..n], &g.series[1][..n]);
        let df = 1.0 / duration;
        let sigma = s.turbulence_intensity * s.speed;
        for band in 0..6 {
            let (mut p0, mut p1, mut c01, mut target, mut coh) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for m in band * 100..(band + 1) * 100 {
                let f = (m as f64 + 0.5) * df;
                let (a0, b0) = amplitude(x0, f);
                let (a1, b1) = amplitude(x1, f);
                p0 += 0.5 * (a0 * a0 + b0 * b0);
                p1 += 0.5 * (a1 * a1 + b1 * b1);
                c01 += 0.5 * (a0 * a1 + b0 * b1);
                let sf = s.spectrum.density(f, sigma, s.length_scale, s.speed) * df;
                target += sf;
                coh += sf * (-COHERENCE_DECAY * f * d / s.speed).exp();
            }
            let gamma = coh / target;
            assert!(
                (p0 / target - 1.0).abs() < 1e-6,
                "band {band}: {p0} vs {target}"
            );
            assert!(
                (p1 / target - 1.0).abs() < 0.4,
                "band {band}: {p1} vs {target}"
            );
            let est = c01 / (p0 * p1).sqrt();
            let tol = 0.3 * (1.0 - gamma * gamma).sqrt();
            assert!(
                (est - gamma).abs() < tol,
                "band {band}: {est} vs {gamma} +- {tol}"
            );
        }
    }

    #[test]
    fn every_spectrum_of_the_field_table_is_one_the_parser_takes() {
        let field = crate::scenario::fields::GUST_SPECTRUM;
        for name in field.choices() {
            assert!(GustSpectrum::from_name(name).is_some(), "{name}");
        }
        assert!(GustSpectrum::from_name("davenport").is_none());
    }

    #[test]
    fn the_ramp_is_a_raised_cosine() {
        // By hand: 0 at t = 0, 1/2 halfway, 1 from the ramp's end on.
        let w = Wind {
            spec: WindSpec {
                ramp: 4.0,
                ..spec(GustSpectrum::Kaimal)
            },
            cars: Vec::new(),
            gusts: None,
        };
        assert_eq!(w.ramp_factor(0.0), 0.0);
        assert!((w.ramp_factor(2.0) - 0.5).abs() < 1e-15);
        assert!((w.ramp_factor(1.0) - 0.5 * (1.0 - (PI / 4.0).cos())).abs() < 1e-15);
        assert_eq!(w.ramp_factor(4.0), 1.0);
        assert_eq!(w.ramp_factor(9.0), 1.0);
    }
}
