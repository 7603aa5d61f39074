//! Cross-section and material of a track beam.

use crate::error::{BeamError, non_negative, positive};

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

impl Section {
    /// A validated section. Every stiffness, inertia and the density must be > 0; the warping
    /// constant >= 0; the damping ratio in [0, 1); the shear coefficient in (0, 1.5].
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
        let polar_inertia = match options.polar_inertia {
            Some(ip) => positive("polar_inertia", ip)?,
            None => inertia_vertical + inertia_lateral,
        };
        let kappa = options.shear_coefficient;
        if !(kappa.is_finite() && kappa > 0.0 && kappa <= 1.5) {
            return Err(BeamError::invalid(
                "shear_coefficient",
                "in (0, 1.5]",
                kappa,
            ));
        }
        let xi = options.damping_ratio;
        if !(xi.is_finite() && (0.0..1.0).contains(&xi)) {
            return Err(BeamError::invalid("damping_ratio", "in [0, 1)", xi));
        }
        if !options.shear_centre_offset.is_finite() {
            return Err(BeamError::invalid(
                "shear_centre_offset",
                "finite",
                options.shear_centre_offset,
            ));
        }
        Ok(Self {
            youngs_modulus: positive("youngs_modulus", youngs_modulus)?,
            shear_modulus: positive("shear_modulus", shear_modulus)?,
            density: positive("density", density)?,
            area: positive("area", area)?,
            inertia_vertical: positive("inertia_vertical", inertia_vertical)?,
            inertia_lateral: positive("inertia_lateral", inertia_lateral)?,
            torsion_constant: positive("torsion_constant", torsion_constant)?,
            warping_constant: non_negative("warping_constant", options.warping_constant)?,
            polar_inertia,
            shear_coefficient: kappa,
            damping_ratio: xi,
            shear_centre_offset: options.shear_centre_offset,
        })
    }

    /// A solid rectangle `width` (lateral, y) x `height` (vertical, z).
    ///
    /// `G = E / (2 (1 + nu))`; `I_v = b h^3 / 12`, `I_l = h b^3 / 12`, `I_p = I_v + I_l`;
    /// Saint-Venant constant by Roark's series `J = a b^3 (1/3 - 0.21 (b/a) (1 - b^4 / (12 a^4)))`
    /// with `a >= b` the long and short sides (error below 0.5 % for every aspect ratio);
    /// warping constant 0 (negligible for a compact solid section); shear coefficient 5/6.
    pub fn rectangle(
        width: f64,
        height: f64,
        youngs_modulus: f64,
        poisson: f64,
        density: f64,
        damping_ratio: f64,
    ) -> Result<Self, BeamError> {
        let b = positive("width", width)?;
        let h = positive("height", height)?;
        if !(poisson.is_finite() && poisson > -1.0 && poisson < 0.5) {
            return Err(BeamError::invalid("poisson", "in (-1, 0.5)", poisson));
        }
        let e = positive("youngs_modulus", youngs_modulus)?;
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

    #[test]
    fn bad_values_name_the_field() {
        let err = Section::rectangle(-1.0, 1.5, 35.5e9, 0.2, 2600.0, 0.0).unwrap_err();
        assert!(err.to_string().starts_with("width: must be"), "{err}");
        let err = Section::rectangle(1.0, 1.5, 35.5e9, 0.2, 2600.0, 1.5).unwrap_err();
        assert!(err.to_string().starts_with("damping_ratio"), "{err}");
    }
}
