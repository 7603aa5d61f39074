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
//!
//! A measured surface ([`TrackIrregularity::with_measured`]) gives each side's outward
//! displacement directly, in the same sign, resampled onto the grid and not tapered.

use crate::error::{TrackError, positive};
use crate::irregularity::{Profile, Psd, Synthesis, synthesize_cancellable};
use crate::measured::MeasuredProfile;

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

impl Grid {
    /// Number of samples, at `start + j dx`: from `start` to at least `start + length` (as
    /// [`crate::synthesize`] lays them out).
    pub fn samples(&self) -> usize {
        (self.length / self.dx).ceil() as usize + 1
    }
}

#[derive(Debug, Clone)]
enum SurfaceProfiles {
    /// Synthesized: a common part signed per side, and optionally an independent part per
    /// side, weighted.
    Synthetic {
        common: Profile,
        sides: Option<[Profile; 2]>,
        w_common: f64,
        w_side: f64,
    },
    /// Each side's outward displacement as given (left, right).
    Sides([Profile; 2]),
}

/// The samples of one surface on its grid: stations and each side's outward displacement
/// (m), what [`TrackIrregularity::at`] interpolates.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceSamples {
    pub station: Vec<f64>,
    pub left: Vec<f64>,
    pub right: Vec<f64>,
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
            out.surfaces[k] = Some(SurfaceProfiles::Synthetic {
                common,
                sides,
                w_common: (1.0 - spec.independent).sqrt(),
                w_side: spec.independent.sqrt(),
            });
        }
        Ok(Some(out))
    }

    /// The same irregularity with `surface` given by a measured profile, resampled onto
    /// `grid` (linear interpolation) and multiplied by `scale`; not tapered (a profile is
    /// used as measured, or as exported with its taper already in it). The profile should
    /// cover the grid ([`MeasuredProfile::covers`]); beyond its ends it holds its end values.
    pub fn with_measured(
        mut self,
        surface: Surface,
        profile: &MeasuredProfile,
        scale: f64,
        grid: Grid,
    ) -> Self {
        let sides = profile
            .resample(grid.start, grid.dx, grid.samples(), scale)
            .map(|values| Profile {
                start: grid.start,
                dx: grid.dx,
                values,
                omega: Vec::new(),
                amplitude: Vec::new(),
            });
        self.surfaces[surface as usize] = Some(SurfaceProfiles::Sides(sides));
        self
    }

    /// Whether `surface` has a profile.
    pub fn has(&self, surface: Surface) -> bool {
        self.surfaces[surface as usize].is_some()
    }

    /// Outward displacement of `surface` on the `left` (or right) side at station `s` and its
    /// slope d/ds (m, -): linear interpolation of the grid, 0 outside it.
    #[inline]
    pub fn at(&self, surface: Surface, left: bool, s: f64) -> (f64, f64) {
        match &self.surfaces[surface as usize] {
            None => (0.0, 0.0),
            Some(SurfaceProfiles::Synthetic {
                common,
                sides,
                w_common,
                w_side,
            }) => {
                let sign = side_sign(surface, left);
                let mut r = sign * w_common * common.at(s);
                let mut slope = sign * w_common * common.slope_at(s);
                if let Some(sides) = sides {
                    let q = &sides[usize::from(!left)];
                    r += w_side * q.at(s);
                    slope += w_side * q.slope_at(s);
                }
                (r, slope)
            }
            Some(SurfaceProfiles::Sides(sides)) => {
                let q = &sides[usize::from(!left)];
                (q.at(s), q.slope_at(s))
            }
        }
    }

    /// The common profile of a synthesized surface (before side signs), if any.
    pub fn common(&self, surface: Surface) -> Option<&Profile> {
        match &self.surfaces[surface as usize] {
            Some(SurfaceProfiles::Synthetic { common, .. }) => Some(common),
            _ => None,
        }
    }

    /// The samples of `surface` on its grid, each side's value at a grid station as
    /// [`TrackIrregularity::at`] forms it there (for export: a profile read back from them
    /// is the same); `None` for a smooth surface.
    pub fn samples(&self, surface: Surface) -> Option<SurfaceSamples> {
        let (grid_of, [left, right]): (&Profile, [Vec<f64>; 2]) =
            match self.surfaces[surface as usize].as_ref()? {
                SurfaceProfiles::Synthetic {
                    common,
                    sides,
                    w_common,
                    w_side,
                } => (
                    common,
                    [true, false].map(|left| {
                        let sign = side_sign(surface, left);
                        (0..common.values.len())
                            .map(|j| {
                                let mut r = sign * w_common * common.values[j];
                                if let Some(sides) = sides {
                                    r += w_side * sides[usize::from(!left)].values[j];
                                }
                                r
                            })
                            .collect()
                    }),
                ),
                SurfaceProfiles::Sides(sides) => (
                    &sides[0],
                    [sides[0].values.clone(), sides[1].values.clone()],
                ),
            };
        let station = (0..left.len())
            .map(|j| grid_of.start + j as f64 * grid_of.dx)
            .collect();
        Some(SurfaceSamples {
            station,
            left,
            right,
        })
    }
}

/// The sign of a surface's common part on one side: the running surface's is its vertical
/// profile on both; a side face's is the beam's lateral alignment, outward on the left.
#[inline]
fn side_sign(surface: Surface, left: bool) -> f64 {
    if surface == Surface::Running || left {
        1.0
    } else {
        -1.0
    }
}
