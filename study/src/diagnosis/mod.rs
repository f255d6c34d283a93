//! Gear diagnosis on the model's records: the time-synchronous average of a
//! signal over a wheel's revolution from its shaft angle ([`tsa()`]), the
//! regular, residual, difference and band-pass mesh signals made from it
//! ([`orders`]), the condition indicators RMS, crest factor, kurtosis, FM0,
//! FM4, NA4, NB4, M6A, M8A and SER ([`indicators`]), and the statistics that
//! judge an indicator: threshold at a false-alarm rate, probability of
//! detection with confidence intervals, ROC and AUC, the smallest size
//! detected ([`detection`]). Definitions and references: docs/diagnosis.md.
//!
//! All of it but [`diagnose`] is pure functions of sampled signals and
//! indicator values; [`diagnose`] runs the model's healthy and faulty
//! realisations (`gearpair diagnose`).

pub mod dataset;
pub mod detection;
pub mod diagnose;
pub mod error;
pub mod indicators;
pub mod orders;
pub mod tsa;

pub use error::DiagnosisError;
pub use indicators::{Indicator, Reference, Signals};
pub use orders::Mesh;
pub use tsa::{tsa, Tsa};
