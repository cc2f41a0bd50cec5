//! Validation: measured against experiment (the Martin & Moyce dam break) and against analytic
//! solutions (the hydrostatic tank, the piston wavemaker), with the measures shared by the tests, `wgsph validate` and
//! the accuracy study.

pub mod energy;
pub mod hydrostatic;
pub mod martin_moyce;
pub mod summary;
pub mod wavemaker;
pub mod wavemaker_report;

pub use hydrostatic::{wall_contact_fraction, HydrostaticState, WallContact};
pub use martin_moyce::{
    load_front_data, load_front_data_from, surge_front, ClockFit, Compression, SurgeComparison,
    SurgeSample,
};
pub use summary::StateSummary;
