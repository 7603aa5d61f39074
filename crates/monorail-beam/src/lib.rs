//! Track beams of a straddle-type monorail: sections, simply supported spans and routes of
//! spans, and continuous girders on bearings (finite-element modes), solved by modal
//! superposition (Timoshenko or Euler-Bernoulli bending, torsion with warping and
//! shear-centre coupling, longitudinal motion).
//!
//! Units are SI throughout. The derivation of every matrix is in `docs/beam-model.md`.

pub mod error;
pub mod girder;
pub mod modal;
pub mod modes;
pub mod route;
pub mod section;
pub mod span;

pub use error::{BeamError, Range};
pub use girder::{Bearings, Girder, GirderShapes};
pub use modal::ModalBeam;
pub use modes::ModeShapes;
pub use route::{BeamRef, Opening, Route, RouteBeam, RouteShapes};
pub use section::{Section, SectionOptions};
pub use span::{
    Direction, ModeKind, ModeTerms, NaturalMode, PointEntry, PointLoad, SectionMotion, Span,
    Spectrum, Theory,
};
