//! The paper's study (sections 4 and 5, Tables 3-5) on the GearPair physics
//! core: cases A-D by Monte Carlo over realisations, standard deviations of
//! the accelerations with confidence intervals, Welch spectra with the mesh
//! harmonics, sidebands and noise floor read out, phase portraits and a
//! report; a step-size study of the RK4 integrator; the speed sweep. The
//! `gearpair` command line and the figures are the crate gearpair-cli
//! (cli/); this library, which the Python package links, carries no
//! command-line, terminal, plotting or packaging crate.
//!
//! Cases (each a transformation of the parameters, [`Case::apply`]):
//! - B: deterministic transmission error only (te, friction, contact random off);
//! - A: random transmission error xi_e, deterministic friction;
//! - C: random transmission error, friction coefficient xi_mu and contact position xi_s;
//! - D: the paper's "deterministic friction parameters with random error", the
//!   same settings as A.
//!
//! One [`gearpair::core::Model`] is built per case and shared by its
//! realisations, which differ only in their seed.

pub mod cancel;
pub mod cases;
pub mod config;
pub mod diagnosis;
pub mod error;
pub mod frame;
pub mod info;
pub mod iso;
pub mod lanes;
pub mod paper_equations;
pub mod paramfile;
pub mod progress;
pub mod registry;
pub mod report;
pub mod run;
pub mod settings;
pub mod signal;
pub mod simulate;
pub mod step;
pub mod study;
pub mod sweep;
pub mod tables;
pub mod wire;

pub use cases::Case;
pub use config::{StudyConfig, StudyKey, StudySettings};
pub use error::{SettingsError, StudyError};
pub use registry::{Name, Table};
pub use settings::Naming;
pub use study::{aggregate, run_case, run_case_on, run_study, run_study_on, Batch, CaseResult, Local, Runner, StudyResult};
