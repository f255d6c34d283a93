//! What the `gearpair` command line adds to the study library: the figures
//! as SVG ([`figures`], [`figures_sweep`], with plotters) and the progress
//! bars on the terminal ([`bars`], with indicatif), and clap's arguments of
//! the settings tables ([`args`]), and the command line's arguments ([`cli`]). The study library, which the Python
//! package links too, carries none of them.

pub mod args;
pub mod bars;
pub mod cli;
pub mod figures;
pub mod figures_sweep;

use gearpair_study::report::{Drawn, FigureWriter};
use gearpair_study::sweep::SweepResult;
use gearpair_study::StudyResult;
use std::path::Path;

/// Draws the figures with plotters (and PNG copies where a converter is on the PATH).
#[derive(Clone, Copy, Debug, Default)]
pub struct Plotters;

impl FigureWriter for Plotters {
    fn study(&self, dir: &Path, res: &StudyResult) -> Drawn {
        let (svgs, pngs, errors) = figures::write_figures(dir, res);
        Drawn { svgs, pngs, errors }
    }

    fn sweep(&self, dir: &Path, res: &SweepResult) -> Drawn {
        let (svgs, errors) = figures_sweep::write_sweep_figures(dir, res);
        Drawn { svgs, pngs: Vec::new(), errors }
    }
}
