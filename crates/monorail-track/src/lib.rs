//! Track geometry of a straddle monorail line: the horizontal alignment (tangents, clothoid
//! transitions, circular arcs) with its cant, the vertical profile (grades joined by parabolic
//! vertical curves), named stations (ZH, HY, YH, HZ, slope-changing points) and the compound
//! placement the paper studies.
//!
//! Frames (docs/alignment.md, Frames and signs): arc length `s` along the design centreline of the running
//! surface; plan coordinates `(X, Y)` with heading `theta` measured anticlockwise from X;
//! curvature `kappa > 0` for a left-hand curve; cant `phi_t < 0` on a left-hand curve (outer,
//! right side raised); elevation `z` up; grade `dz/ds` (small). Derivations:
//! `docs/alignment.md`.

pub mod compound;
pub mod error;
pub mod horizontal;
pub mod irregularity;
pub mod joints;
pub mod measured;
pub mod seeds;
pub mod surfaces;
pub mod track;
pub mod vertical;

pub use compound::{
    CompoundSpec, DESIGN_SPEED_KMH, VERTICAL_RADIUS_M, balance_cant, cant_of_superelevation,
    compound, design_speed_of_kmh, superelevation_of_cant,
};
pub use error::{MAX_ECHO, MAX_LENGTH, MAX_STATION, TrackError, check_stations, echo};
pub use horizontal::{CantRamp, Element, HorizontalAlignment, PlanPoint, PlanState, Relative};
pub use irregularity::{
    MAX_HARMONICS, MIN_DX_M, PROFILE_LENGTH_M, Profile, Psd, SCALE, Synthesis, WAVELENGTH_M,
    harmonics_allowed, synthesize, synthesize_cancellable,
};
pub use measured::{Column, MeasuredProfile, ProfileError};
pub use surfaces::{Grid, Surface, SurfaceSamples, SurfaceSpec, TrackIrregularity};
pub use track::Track;
pub use vertical::{SlopeChange, VerticalProfile};
