//! Assembles and runs coupled systems of monorail beams (and, later, trains) with the
//! integrators of `monorail-integrate`.

pub mod beam_benchmarks;
pub mod error;
pub mod moving_loads;
pub mod run;
pub mod scenario;
pub mod sprung_mass;
pub mod train_system;

pub use beam_benchmarks::{MovingForceRecord, SprungMassRecord, moving_force, moving_sprung_mass};
pub use error::SimError;
pub use moving_loads::{MovingLoad, MovingLoads};
pub use run::{NamedEvent, Record, simulate, simulate_with_progress};
pub use scenario::{BeamPreset, Scenario};
pub use sprung_mass::SprungMass;
pub use train_system::{CouplingOptions, TrainModel, TrainOnRoute};
