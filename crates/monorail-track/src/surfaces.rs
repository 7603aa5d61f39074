//! The irregularities every tire reads: one set of profiles per beam surface (running, guide,
//! stabilizing), each a common part on both sides plus, optionally, an independent part per
//! side, generated reproducibly from one seed.
//!
//! Sign: a profile value is the displacement of the surface along its outward normal (a bump
//! into the tire is positive). The running surface's common part is its vertical profile; a
//! side face's common part is the lateral alignment of the beam (left positive), which moves
//! the left face outward and the right face inward: `r_left = +r_c`, `r_right = -r_c`.
//! With an independent share `f` of the variance, each side reads
//! `sqrt(1 - f) r_c (+-) + sqrt(f) r_side`, so every side keeps the surface's PSD.

use crate::error::{TrackError, positive};
use crate::irregularity::{Profile, Psd, Synthesis, synthesize_cancellable};

/// A beam surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Surface {
    Running = 0,
    Guide = 1,
    Stabilizing = 2,
}

impl Surface {
    pub const ALL: [Surface; 3] = [Surface::Running, Surface::Guide, Surface::Stabilizing];

    pub fn name(self) -> &'static str {
        match self {
            Self::Running => "running",
            Self::Guide => "guide",
            Self::Stabilizing => "stabilizing",
        }
    }
}

/// How one surface's profile is made.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceSpec {
    pub psd: Psd,
    /// Multiplies the profile, >= 0.
    pub scale: f64,
    /// Share of the variance independent per side, in [0, 1] (0: both sides common).
    pub independent: f64,
}

/// The grid every profile is synthesized on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// First station and length (m).
    pub start: f64,
    pub length: f64,
    /// Step (m).
    pub dx: f64,
    /// Harmonics per profile.
    pub harmonics: usize,
    /// Profiles are zero before `taper_start` and reach full amplitude over `taper_length`
    /// (half-cosine), so a train can start in equilibrium on smooth track.
    pub taper_start: f64,
    pub taper_length: f64,
}

#[derive(Debug, Clone)]
struct SurfaceProfiles {
    common: Profile,
    sides: Option<[Profile; 2]>,
    w_common: f64,
    w_side: f64,
}

/// Irregularity profiles of all surfaces (a surface without a spec is smooth).
#[derive(Debug, Clone, Default)]
pub struct TrackIrregularity {
    surfaces: [Option<SurfaceProfiles>; 3],
}

impl TrackIrregularity {
    /// Smooth surfaces everywhere.
    pub fn none() -> Self {
        Self::default()
    }

    /// Generate the profiles of every surface with a spec, from `seed`: the same inputs give
    /// bitwise the same profiles. Errors name `irregularity.<surface>.<field>`.
    pub fn generate(
        specs: &[Option<SurfaceSpec>; 3],
        grid: Grid,
        seed: u64,
    ) -> Result<Self, TrackError> {
        let never = &mut || false;
        Ok(Self::generate_cancellable(specs, grid, seed, never)?.expect("never cancelled"))
    }

    /// [`TrackIrregularity::generate`], asking `cancel()` every 50 ms of synthesis whether to
    /// stop (`Ok(None)` when it said so); the profiles do not depend on it.
    pub fn generate_cancellable(
        specs: &[Option<SurfaceSpec>; 3],
        grid: Grid,
        seed: u64,
        cancel: &mut dyn FnMut() -> bool,
    ) -> Result<Option<Self>, TrackError> {
        positive("irregularity.taper_length", grid.taper_length)?;
        if !grid.taper_start.is_finite() {
            return Err(TrackError::invalid(
                "irregularity.taper_start",
                "finite (m)",
                grid.taper_start,
            ));
        }
        let mut out = Self::default();
        for (k, spec) in specs.iter().enumerate() {
            let Some(spec) = spec else { continue };
            let name = Surface::ALL[k].name();
            if !(spec.independent.is_finite() && (0.0..=1.0).contains(&spec.independent)) {
                return Err(TrackError::invalid(
                    &format!("irregularity.{name}.independent"),
                    "in [0, 1]",
                    spec.independent,
                ));
            }
            let settings = Synthesis {
                harmonics: grid.harmonics,
                jitter: true,
                scale: spec.scale,
            };
            let mut make = |part: u64| -> Result<Option<Profile>, TrackError> {
                let Some(mut p) = synthesize_cancellable(
                    &spec.psd,
                    grid.start,
                    grid.length,
                    grid.dx,
                    crate::seeds::stream_seed(seed, 3 * k as u64 + part),
                    settings,
                    cancel,
                )
                .map_err(|e| e.within(&format!("irregularity.{name}")))?
                else {
                    return Ok(None);
                };
                for (j, v) in p.values.iter_mut().enumerate() {
                    let s = p.start + j as f64 * p.dx;
                    let f = ((s - grid.taper_start) / grid.taper_length).clamp(0.0, 1.0);
                    *v *= 0.5 * (1.0 - (std::f64::consts::PI * f).cos());
                }
                Ok(Some(p))
            };
            let sides = if spec.independent > 0.0 {
                let Some(left) = make(1)? else {
                    return Ok(None);
                };
                let Some(right) = make(2)? else {
                    return Ok(None);
                };
                Some([left, right])
            } else {
                None
            };
            let Some(common) = make(0)? else {
                return Ok(None);
            };
            out.surfaces[k] = Some(SurfaceProfiles {
                common,
                sides,
                w_common: (1.0 - spec.independent).sqrt(),
                w_side: spec.independent.sqrt(),
            });
        }
        Ok(Some(out))
    }

    /// Whether `surface` has a profile.
    pub fn has(&self, surface: Surface) -> bool {
        self.surfaces[surface as usize].is_some()
    }

    /// Outward displacement of `surface` on the `left` (or right) side at station `s` and its
    /// slope d/ds (m, -): linear interpolation of the grid, 0 outside it.
    #[inline]
    pub fn at(&self, surface: Surface, left: bool, s: f64) -> (f64, f64) {
        let Some(p) = &self.surfaces[surface as usize] else {
            return (0.0, 0.0);
        };
        let sign = if surface == Surface::Running || left {
            1.0
        } else {
            -1.0
        };
        let mut r = sign * p.w_common * p.common.at(s);
        let mut slope = sign * p.w_common * p.common.slope_at(s);
        if let Some(sides) = &p.sides {
            let q = &sides[usize::from(!left)];
            r += p.w_side * q.at(s);
            slope += p.w_side * q.slope_at(s);
        }
        (r, slope)
    }

    /// The common profile of a surface (before side signs), if any.
    pub fn common(&self, surface: Surface) -> Option<&Profile> {
        self.surfaces[surface as usize].as_ref().map(|p| &p.common)
    }
}
