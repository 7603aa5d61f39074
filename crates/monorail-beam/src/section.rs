//! Cross-section and material of a track beam.

use crate::error::{BeamError, Range};

/// Material and cross-section properties of a prismatic beam, SI units.
///
/// Axes: `x` along the beam, `y` lateral (left), `z` up. "Vertical" bending is bending in the
/// x-z plane (about the y axis, second moment `inertia_vertical`); "lateral" bending is in the
/// x-y plane (second moment `inertia_lateral`).
///
/// `shear_centre_offset` is `e = z_centroid - z_shear_centre` (m): a section roll `phi` about the
/// shear centre moves the centroid laterally by `-e phi`. It couples lateral bending and torsion
/// through the mass matrix (see `docs/beam-model.md`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Shear modulus G (Pa).
    pub shear_modulus: f64,
    /// Density rho (kg/m^3).
    pub density: f64,
    /// Area A (m^2).
    pub area: f64,
    /// Second moment for vertical bending I_v (m^4).
    pub inertia_vertical: f64,
    /// Second moment for lateral bending I_l (m^4).
    pub inertia_lateral: f64,
    /// Saint-Venant torsion constant J (m^4).
    pub torsion_constant: f64,
    /// Warping constant I_w (m^6).
    pub warping_constant: f64,
    /// Polar second moment about the centroid I_p (m^4), for rotary inertia in torsion.
    pub polar_inertia: f64,
    /// Timoshenko shear coefficient kappa (-), same in both planes.
    pub shear_coefficient: f64,
    /// Modal damping ratio xi (-), applied to every mode.
    pub damping_ratio: f64,
    /// Shear-centre offset e (m), see the type docs.
    pub shear_centre_offset: f64,
}

/// Optional inputs of [`Section::new`] with their defaults.
#[derive(Debug, Clone, Copy)]
pub struct SectionOptions {
    pub warping_constant: f64,
    /// `None`: `inertia_vertical + inertia_lateral` (thin-walled or solid, about the centroid).
    pub polar_inertia: Option<f64>,
    pub shear_coefficient: f64,
    pub damping_ratio: f64,
    pub shear_centre_offset: f64,
}

impl Default for SectionOptions {
    fn default() -> Self {
        Self {
            warping_constant: 0.0,
            polar_inertia: None,
            shear_coefficient: 5.0 / 6.0,
            damping_ratio: 0.0,
            shear_centre_offset: 0.0,
        }
    }
}

// Physical ranges of a section: a concrete or steel track beam, or a laboratory model of one.
// Each bound keeps out what has no meaning (NaN, infinities, signs) and magnitudes that only
// look like numbers (a 5e-324 Pa modulus), which would end as a run that "diverged" or as
// frequencies [0, 0].

/// Young's modulus E (Pa): from 0.1 GPa (polymers, timber across the grain) to 1 TPa, above
/// every structural material (concrete 30-45 GPa, steel 210 GPa, carbon fibre ~600 GPa).
pub const YOUNGS_MODULUS_PA: Range = Range::closed(1e8, 1e12, "Pa");
/// Shear modulus G (Pa): E / (2 (1 + nu)) lies in (E / 3, E / 2] for nu in [0, 0.5); the
/// range of E with a decade's margin below for orthotropic or cracked sections.
pub const SHEAR_MODULUS_PA: Range = Range::closed(1e7, 1e12, "Pa");
/// Density (kg/m^3): from 100 (a hollow section's mass smeared over a solid outline, foams)
/// to 2e4, above the densest structural metals (steel 7850, lead 11300).
pub const DENSITY_KG_M3: Range = Range::closed(100.0, 2e4, "kg/m^3");
/// Cross-section dimensions (m): from 1 cm (a laboratory model, a plate) to 100 m, ten times
/// the deepest box girder.
pub const DIMENSION_M: Range = Range::closed(0.01, 100.0, "m");
/// Area (m^2): the squares of the dimension bounds.
pub const AREA_M2: Range = Range::closed(1e-4, 1e4, "m^2");
/// Second moments, torsion and polar constants (m^4): the fourth powers of the dimension
/// bounds, with a decade more below for thin walls and a rectangle's 1/12
/// (0.01^4 / 12 = 8e-10).
pub const INERTIA_M4: Range = Range::closed(1e-10, 1e8, "m^4");
/// Warping constant (m^6): 0 (compact sections) to the sixth power of the largest dimension.
pub const WARPING_M6: Range = Range::closed(0.0, 1e12, "m^6");
/// Timoshenko shear coefficient (-): from 0.1 (thin-walled sections, the web's share of the
/// area) to 1.5; 5/6 for a solid rectangle.
pub const SHEAR_COEFFICIENT: Range = Range::closed(0.1, 1.5, "");
/// Poisson's ratio (-): [0, 0.5); concrete ~0.2, steel 0.3. Negative ratios (down to the
/// thermodynamic -1) are auxetic foams, not beams, so the range starts at 0 rather than -1;
/// 0.5 is an incompressible material.
pub const POISSON: Range = Range::half_open(0.0, 0.5, "");
/// Modal damping ratio (-): [0, 1), the under-damped modes the model integrates.
pub const DAMPING_RATIO: Range = Range::half_open(0.0, 1.0, "");
/// Shear-centre offset (m): within the largest section dimension.
pub const SHEAR_CENTRE_OFFSET_M: Range = Range::closed(-100.0, 100.0, "m");

impl Section {
    /// A validated section: every input in its range above (the polar inertia only when
    /// given; its default, the sum of two second moments in range, needs no check).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        youngs_modulus: f64,
        shear_modulus: f64,
        density: f64,
        area: f64,
        inertia_vertical: f64,
        inertia_lateral: f64,
        torsion_constant: f64,
        options: SectionOptions,
    ) -> Result<Self, BeamError> {
        let youngs_modulus = YOUNGS_MODULUS_PA.check("youngs_modulus", youngs_modulus)?;
        let shear_modulus = SHEAR_MODULUS_PA.check("shear_modulus", shear_modulus)?;
        let density = DENSITY_KG_M3.check("density", density)?;
        let area = AREA_M2.check("area", area)?;
        let inertia_vertical = INERTIA_M4.check("inertia_vertical", inertia_vertical)?;
        let inertia_lateral = INERTIA_M4.check("inertia_lateral", inertia_lateral)?;
        let torsion_constant = INERTIA_M4.check("torsion_constant", torsion_constant)?;
        let warping_constant = WARPING_M6.check("warping_constant", options.warping_constant)?;
        let polar_inertia = match options.polar_inertia {
            Some(ip) => INERTIA_M4.check("polar_inertia", ip)?,
            None => inertia_vertical + inertia_lateral,
        };
        Ok(Self {
            youngs_modulus,
            shear_modulus,
            density,
            area,
            inertia_vertical,
            inertia_lateral,
            torsion_constant,
            warping_constant,
            polar_inertia,
            shear_coefficient: SHEAR_COEFFICIENT
                .check("shear_coefficient", options.shear_coefficient)?,
            damping_ratio: DAMPING_RATIO.check("damping_ratio", options.damping_ratio)?,
            shear_centre_offset: SHEAR_CENTRE_OFFSET_M
                .check("shear_centre_offset", options.shear_centre_offset)?,
        })
    }

    /// A solid rectangle `width` (lateral, y) x `height` (vertical, z).
    ///
    /// `G = E / (2 (1 + nu))`; `I_v = b h^3 / 12`, `I_l = h b^3 / 12`, `I_p = I_v + I_l`;
    /// Saint-Venant constant by Roark's series `J = a b^3 (1/3 - 0.21 (b/a) (1 - b^4 / (12 a^4)))`
    /// with `a >= b` the long and short sides (error below 0.5 % for every aspect ratio);
    /// warping constant 0 (negligible for a compact solid section); shear coefficient 5/6.
    /// The derived G, A, I and J of inputs in range are in their ranges.
    pub fn rectangle(
        width: f64,
        height: f64,
        youngs_modulus: f64,
        poisson: f64,
        density: f64,
        damping_ratio: f64,
    ) -> Result<Self, BeamError> {
        let b = DIMENSION_M.check("width", width)?;
        let h = DIMENSION_M.check("height", height)?;
        let e = YOUNGS_MODULUS_PA.check("youngs_modulus", youngs_modulus)?;
        let poisson = POISSON.check("poisson", poisson)?;
        let density = DENSITY_KG_M3.check("density", density)?;
        let damping_ratio = DAMPING_RATIO.check("damping_ratio", damping_ratio)?;
        let (long, short) = if h >= b { (h, b) } else { (b, h) };
        let ratio = short / long;
        let j = long * short.powi(3) * (1.0 / 3.0 - 0.21 * ratio * (1.0 - ratio.powi(4) / 12.0));
        let iv = b * h.powi(3) / 12.0;
        let il = h * b.powi(3) / 12.0;
        Self::new(
            e,
            e / (2.0 * (1.0 + poisson)),
            density,
            b * h,
            iv,
            il,
            j,
            SectionOptions {
                damping_ratio,
                ..SectionOptions::default()
            },
        )
    }

    /// Mass per unit length rho A (kg/m).
    pub fn mass_per_length(&self) -> f64 {
        self.density * self.area
    }

    /// Shear rigidity kappa G A (N).
    pub fn shear_rigidity(&self) -> f64 {
        self.shear_coefficient * self.shear_modulus * self.area
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_matches_hand_computed_chongqing_section() {
        // docs/parameters.md (Track beams): 0.85 x 1.5 m solid section; A, I_v, I_l, J and I_p computed by hand
        // from b h, b h^3/12, h b^3/12, Roark's series and I_v + I_l (4 significant digits).
        let s = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
        assert!((s.area - 1.275).abs() < 1e-12);
        assert!((s.inertia_vertical - 0.2390625).abs() < 1e-12);
        assert!((s.inertia_lateral - 0.076765625).abs() < 1e-12);
        assert!((s.torsion_constant / 0.198 - 1.0).abs() < 2e-3);
        assert!((s.polar_inertia / 0.316 - 1.0).abs() < 2e-3);
        assert!((s.shear_modulus - 35.5e9 / 2.4).abs() < 1.0);
    }

    fn general(options: SectionOptions) -> Result<Section, BeamError> {
        Section::new(3.5e10, 1.4e10, 2600.0, 1.2, 0.25, 0.08, 0.15, options)
    }

    /// Each bound of `range` accepted and the nearest float outside refused naming `field`.
    fn bounds_hold(range: Range, field: &str, build: impl Fn(f64) -> Result<Section, BeamError>) {
        assert!(build(range.low).is_ok(), "{field} = {} refused", range.low);
        let below = range.low - range.low.abs().max(f64::MIN_POSITIVE) * 1e-12;
        let e = build(below).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{field}: must be ")), "{e}");
        assert!(e.contains(&range.allowed()), "{e}");
        let above = range.high + range.high.abs() * 1e-12;
        assert!(build(above).is_err(), "{field} = {above} accepted");
        if range.high_open {
            assert!(
                build(range.high).is_err(),
                "{field} = {} accepted",
                range.high
            );
            assert!(build(range.high * (1.0 - 1e-12)).is_ok());
        } else {
            assert!(
                build(range.high).is_ok(),
                "{field} = {} refused",
                range.high
            );
        }
        assert!(build(f64::NAN).is_err());
    }

    #[test]
    fn each_section_input_is_held_to_its_range_by_name() {
        let d = SectionOptions::default;
        bounds_hold(YOUNGS_MODULUS_PA, "youngs_modulus", |x| {
            Section::new(x, 1.4e10, 2600.0, 1.2, 0.25, 0.08, 0.15, d())
        });
        bounds_hold(SHEAR_MODULUS_PA, "shear_modulus", |x| {
            Section::new(3.5e10, x, 2600.0, 1.2, 0.25, 0.08, 0.15, d())
        });
        bounds_hold(DENSITY_KG_M3, "density", |x| {
            Section::new(3.5e10, 1.4e10, x, 1.2, 0.25, 0.08, 0.15, d())
        });
        bounds_hold(AREA_M2, "area", |x| {
            Section::new(3.5e10, 1.4e10, 2600.0, x, 0.25, 0.08, 0.15, d())
        });
        bounds_hold(INERTIA_M4, "inertia_vertical", |x| {
            Section::new(3.5e10, 1.4e10, 2600.0, 1.2, x, 0.08, 0.15, d())
        });
        bounds_hold(INERTIA_M4, "inertia_lateral", |x| {
            Section::new(3.5e10, 1.4e10, 2600.0, 1.2, 0.25, x, 0.15, d())
        });
        bounds_hold(INERTIA_M4, "torsion_constant", |x| {
            Section::new(3.5e10, 1.4e10, 2600.0, 1.2, 0.25, 0.08, x, d())
        });
        bounds_hold(WARPING_M6, "warping_constant", |x| {
            general(SectionOptions {
                warping_constant: x,
                ..d()
            })
        });
        bounds_hold(INERTIA_M4, "polar_inertia", |x| {
            general(SectionOptions {
                polar_inertia: Some(x),
                ..d()
            })
        });
        bounds_hold(SHEAR_COEFFICIENT, "shear_coefficient", |x| {
            general(SectionOptions {
                shear_coefficient: x,
                ..d()
            })
        });
        bounds_hold(DAMPING_RATIO, "damping_ratio", |x| {
            general(SectionOptions {
                damping_ratio: x,
                ..d()
            })
        });
        bounds_hold(SHEAR_CENTRE_OFFSET_M, "shear_centre_offset", |x| {
            general(SectionOptions {
                shear_centre_offset: x,
                ..d()
            })
        });
    }

    #[test]
    fn each_rectangle_input_is_held_to_its_range_by_name() {
        bounds_hold(DIMENSION_M, "width", |x| {
            Section::rectangle(x, 1.5, 35.5e9, 0.2, 2600.0, 0.0)
        });
        bounds_hold(DIMENSION_M, "height", |x| {
            Section::rectangle(0.85, x, 35.5e9, 0.2, 2600.0, 0.0)
        });
        bounds_hold(YOUNGS_MODULUS_PA, "youngs_modulus", |x| {
            Section::rectangle(0.85, 1.5, x, 0.2, 2600.0, 0.0)
        });
        bounds_hold(POISSON, "poisson", |x| {
            Section::rectangle(0.85, 1.5, 35.5e9, x, 2600.0, 0.0)
        });
        bounds_hold(DENSITY_KG_M3, "density", |x| {
            Section::rectangle(0.85, 1.5, 35.5e9, 0.2, x, 0.0)
        });
        bounds_hold(DAMPING_RATIO, "damping_ratio", |x| {
            Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, x)
        });
        // The derived properties of the extreme rectangles stay in their ranges: the thinnest
        // and the largest, softest and stiffest.
        for (b, h, e, nu) in [
            (0.01, 0.01, 1e8, 0.0),
            (100.0, 100.0, 1e12, 0.4999),
            (0.01, 100.0, 1e8, 0.4999),
        ] {
            assert!(
                Section::rectangle(b, h, e, nu, 2600.0, 0.0).is_ok(),
                "{b} x {h}"
            );
        }
        // A negative Poisson's ratio is refused with the range the message states.
        let e = Section::rectangle(0.85, 1.5, 35.5e9, -0.9, 2600.0, 0.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "poisson: must be finite and >= 0, in [0, 0.5), got -0.9"
        );
    }
}
