//! Step-size study of the fixed-step RK4 integrator: for each step h, the
//! RMS error of the dynamic transmission error against a run with h/8, and
//! the largest step that does not diverge (the paper's 0.15 ms among them).

use crate::cancel::{self, Cancel, Halt, Never};
use crate::config::StudyKey;
use crate::registry::WINDOW;
use crate::run::study_inputs;
use crate::settings::{grid_steps, run_length, Naming, Span};
use crate::signal::std_dev;
use crate::StudyError;
use gearpair::core::registry::Key;
use gearpair::core::{Model, Params, SimError, Simulation};
use std::sync::Arc;

/// The step study's default steps, the default of the study's setting
/// (from 1 us to the paper's 0.15 ms), and the paper's RK4 step.
pub use crate::config::{DEFAULT_STEPS, PAPER_STEP};

/// Each step h is compared with a run with h / REF_FACTOR.
pub const REF_FACTOR: f64 = 8.0;

/// The window a study report's step study compares \[s\].
pub const STUDY_WINDOW: f64 = 0.1;

/// A displacement of 1 mm along the line of action is a blow-up for any
/// gear pair this model handles \[m\].
pub const BLOW_UP: f64 = 1e-3;

/// Bisection steps between the largest stable and the first diverging step.
const BISECTIONS: usize = 10;

/// Settings of a step-size study.
#[derive(Clone, Debug, PartialEq)]
pub struct StepSpec {
    /// Steps to try \[s\].
    pub steps: Vec<f64>,
    /// Drive torque [N m].
    pub t_in: f64,
    /// Transient left out \[s\].
    pub t_discard: f64,
    /// Window compared \[s\].
    pub t_window: f64,
    /// Sample interval of the comparison \[s\].
    pub dt_sample: f64,
    /// The reference runs with h / ref_factor ([`REF_FACTOR`] by default).
    pub ref_factor: f64,
    /// Seed of the random sources.
    pub seed: u32,
}

impl StepSpec {
    /// The step study a study report holds: the study's steps, transient,
    /// sampling (its resolved `run`) and base seed, a [`STUDY_WINDOW`] window.
    pub fn for_study(cfg: &crate::StudyConfig, run: &crate::run::RunSpec) -> StepSpec {
        StepSpec {
            steps: cfg.step_sizes.clone(),
            t_in: run.t_in,
            t_discard: run.t_discard,
            t_window: STUDY_WINDOW,
            dt_sample: run.dt_sample,
            ref_factor: REF_FACTOR,
            seed: cfg.base_seed,
        }
    }
}

/// One step size's result.
#[derive(Clone, Debug, PartialEq)]
pub struct StepRow {
    /// Step \[s\].
    pub h: f64,
    /// The run with h diverged (non-finite state or a blow-up) at this time \[s\].
    pub diverged: Option<f64>,
    /// RMS of dte(h) - dte(h/8) over the window \[m\] (NaN when either diverged).
    pub rms_error: f64,
    /// rms_error divided by the RMS of the DTE fluctuation of the reference [-].
    pub rel_error: f64,
    /// Wall time of the run with h \[s\].
    pub wall: f64,
}

/// The whole step-size study.
#[derive(Clone, Debug, PartialEq)]
pub struct StepStudy {
    pub spec: StepSpec,
    /// The random sources as run (te, friction, contact).
    pub switches: (bool, bool, bool),
    pub rows: Vec<StepRow>,
    /// RMS of the DTE fluctuation of the finest reference \[m\].
    pub dte_rms: f64,
    /// Largest step of the list that does not diverge (all smaller ones too) \[s\].
    pub largest_stable_listed: Option<f64>,
    /// Stability limit found by bisection between that step and the next one
    /// that diverges: (stable, diverged) \[s\].
    pub limit_bracket: Option<(f64, f64)>,
    /// RK4's linear limit 2 sqrt(2) / omega_max from the highest undamped natural frequency \[s\].
    pub rk4_linear_limit: f64,
}

/// How a run of the step study ended: the DTE on the sample grid over the
/// window, or the time by which it diverged \[s\].
type Record = Result<Vec<f64>, f64>;

/// The DTE record of a run with step `h`. A run whose DTE leaves
/// +-[`BLOW_UP`] of its initial value counts as diverged.
fn dte_record(p: &Params, h: f64, spec: &StepSpec, cancel: &dyn Cancel) -> Result<Record, StudyError> {
    let mut q = p.clone();
    q.set(Key::SolverH, h)?;
    let inputs = study_inputs(&q, spec.t_in)?;
    let mut sim = Simulation::new(Arc::new(Model::new(&q)?), spec.seed, 0.0, inputs);
    sim.equilibrium()?;
    let dte0 = sim.outputs().mesh.dte;
    let n_skip = (spec.t_discard / spec.dt_sample).round() as usize;
    let n = (spec.t_window / spec.dt_sample).round() as usize;
    let mut out = Vec::with_capacity(n);
    for i in 1..=n_skip + n {
        let t = i as f64 * spec.dt_sample;
        match cancel::advance(&mut sim, t, cancel) {
            Ok(()) => {}
            Err(Halt::Sim(SimError::Diverged { t })) => return Ok(Err(t)),
            Err(e) => return Err(e.into()),
        }
        let dte = sim.outputs().mesh.dte;
        if (dte - dte0).abs() > BLOW_UP {
            return Ok(Err(t));
        }
        if i > n_skip {
            out.push(dte);
        }
    }
    Ok(Ok(out))
}

/// Checks the settings: every step within solver.h's bounds, positive window,
/// interval and transient, a reference factor above 1.
fn check(spec: &StepSpec) -> Result<(), StudyError> {
    let v = Key::SolverH.var();
    for &h in &spec.steps {
        v.check(h)?;
    }
    if !(spec.t_window > 0.0 && spec.dt_sample > 0.0 && spec.t_discard >= 0.0 && spec.ref_factor > 1.0) {
        return Err(StudyError::StepSettings);
    }
    // The finest run, the reference of the smallest step, bounds the work.
    let h_ref = spec.steps.iter().copied().fold(f64::INFINITY, f64::min) / spec.ref_factor;
    run_length((WINDOW, spec.t_window), (StudyKey::Interval.names(), spec.dt_sample), h_ref, Naming::Flag)?;
    grid_steps(StudyKey::Discard.name(Naming::Flag), spec.t_discard, h_ref, Span::Run)?;
    Ok(())
}

/// One row: the run with h against its reference with h / ref_factor.
fn row(p: &Params, h: f64, spec: &StepSpec, cancel: &dyn Cancel) -> Result<(StepRow, f64), StudyError> {
    let t = std::time::Instant::now();
    let run = dte_record(p, h, spec, cancel)?;
    let wall = t.elapsed().as_secs_f64();
    let reference = dte_record(p, h / spec.ref_factor, spec, cancel)?;
    let (diverged, rms_error, rel_error, fluct) = match (&run, &reference) {
        (Ok(a), Ok(r)) => {
            let rms = (a.iter().zip(r).map(|(x, y)| (x - y) * (x - y)).sum::<f64>() / a.len() as f64).sqrt();
            let fluct = std_dev(r);
            (None, rms, rms / fluct, fluct)
        }
        (Err(t), _) => (Some(*t), f64::NAN, f64::NAN, f64::NAN),
        (Ok(_), Err(_)) => (None, f64::NAN, f64::NAN, f64::NAN),
    };
    Ok((StepRow { h, diverged, rms_error, rel_error, wall }, fluct))
}

/// Runs the step-size study on parameters `p` (solver.h is overridden).
pub fn step_study(p: &Params, spec: &StepSpec) -> Result<StepStudy, StudyError> {
    step_study_until(p, spec, &Never)
}

/// [`step_study`], stopped with [`StudyError::Cancelled`] when `cancel` is set.
pub fn step_study_until(p: &Params, spec: &StepSpec, cancel: &dyn Cancel) -> Result<StepStudy, StudyError> {
    check(spec)?;
    let model = Model::new(p)?;
    let mut rows = Vec::new();
    let mut dte_rms = f64::NAN;
    let mut h_sorted = spec.steps.clone();
    h_sorted.sort_by(|a, b| a.total_cmp(b));
    for &h in &h_sorted {
        let (r, fluct) = row(p, h, spec, cancel)?;
        if dte_rms.is_nan() && fluct.is_finite() {
            dte_rms = fluct;
        }
        rows.push(r);
    }
    let largest_stable_listed = rows.iter().take_while(|r| r.diverged.is_none()).last().map(|r| r.h);
    let first_diverged = rows.iter().find(|r| r.diverged.is_some()).map(|r| r.h);
    let limit_bracket = match (largest_stable_listed, first_diverged) {
        (Some(mut lo), Some(mut hi)) => {
            for _ in 0..BISECTIONS {
                let mid = 0.5 * (lo + hi);
                if dte_record(p, mid, spec, cancel)?.is_ok() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            Some((lo, hi))
        }
        _ => None,
    };
    Ok(StepStudy {
        spec: spec.clone(),
        switches: (p.te_random, p.friction_random, p.contact_random),
        rows,
        dte_rms,
        largest_stable_listed,
        limit_bracket,
        rk4_linear_limit: model.rk4_step_limit(),
    })
}

impl StepStudy {
    /// The table as Markdown.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        s += "| h [s] | diverged | RMS error of DTE vs h/8 [m] | relative to DTE fluctuation RMS | wall time [s] |\n";
        s += "|---:|:---|---:|---:|---:|\n";
        for r in &self.rows {
            let div = match r.diverged {
                Some(t) => format!("yes, at t = {t:.5} s"),
                None => "no".into(),
            };
            let num = |v: f64| if v.is_finite() { format!("{v:.3e}") } else { "-".to_string() };
            s += &format!("| {:.3e} | {} | {} | {} | {:.3} |\n", r.h, div, num(r.rms_error), num(r.rel_error), r.wall);
        }
        s
    }
}
