//! The report of a study, split into data and rendering:
//!
//! - [`paper`]: the paper's numbers, typed once;
//! - [`consistency`]: the ratios the paper's tables imply, against the models';
//! - [`readout`]: what each spectrum shows at the mesh harmonics;
//! - [`findings`]: every comparison and verdict as data, the thresholds in
//!   one place ([`findings::THRESHOLDS`]);
//! - renderers over them: [`markdown`] (report.md), [`json`] (results.json,
//!   through serde_json) and [`csv`] (psd.csv); the figures are drawn by
//!   a [`FigureWriter`] (the command line's, with plotters, in the crate
//!   gearpair-cli; [`NoFigures`] where none is drawn, as from Python).

pub mod consistency;
pub mod csv;
pub mod error;
pub mod findings;
pub mod format;
pub mod json;
pub mod markdown;
pub mod paper;
pub mod readout;
pub mod sweep;

use crate::sweep::SweepResult;
use crate::StudyResult;
pub use error::ReportError;
use findings::Analysis;
use std::path::Path;

/// The figures written into a folder: the SVG files, the PNG copies made,
/// and the messages of the figures that could not be drawn.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Drawn {
    pub svgs: Vec<String>,
    pub pngs: Vec<String>,
    pub errors: Vec<String>,
}

/// What draws the figures of a study and of a sweep into a folder.
pub trait FigureWriter {
    /// The study's figures (names from [`markdown::FIGURES`]).
    fn study(&self, dir: &Path, res: &StudyResult) -> Drawn;
    /// The sweep's figures (names from [`sweep::SWEEP_FIGURES`]).
    fn sweep(&self, dir: &Path, res: &SweepResult) -> Drawn;
}

/// Draws no figure; the report says where they come from.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoFigures;

/// Why [`NoFigures`] leaves the figures out, as the report lists it.
pub const NO_FIGURES: &str = "figures are drawn by the command line (`gearpair study`, `gearpair sweep`), not here";

impl FigureWriter for NoFigures {
    fn study(&self, _: &Path, _: &StudyResult) -> Drawn {
        Drawn { errors: vec![NO_FIGURES.to_string()], ..Drawn::default() }
    }
    fn sweep(&self, _: &Path, _: &SweepResult) -> Drawn {
        Drawn { errors: vec![NO_FIGURES.to_string()], ..Drawn::default() }
    }
}

/// Writes report.md, results.json, psd.csv and the figures (drawn by
/// `figures`) into `dir`. `command` is the command line that reproduces
/// the report.
pub fn write_report(dir: &Path, res: &StudyResult, command: &str, figures: &dyn FigureWriter) -> Result<(), ReportError> {
    std::fs::create_dir_all(dir).map_err(|source| ReportError::Folder { path: dir.to_path_buf(), source })?;
    let Drawn { svgs, pngs, errors } = figures.study(dir, res);
    let a = Analysis::new(res);
    let figs = markdown::Figures { svgs: &svgs, pngs: &pngs, errors: &errors };
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|source| ReportError::Write { path, source })
    };
    write("report.md", &markdown::markdown(&a, command, &figs))?;
    write("results.json", &json::json(&a, command))?;
    write("psd.csv", &csv::psd_csv(res))?;
    Ok(())
}
