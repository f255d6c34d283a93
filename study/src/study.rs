//! Running the study: every case over realisations (a model per case,
//! shared by its realisations), the sensitivity scan and the step study.

use crate::cancel::{self, Cancel, Never};
use crate::config::Resolved;
use crate::progress::{self, Progress};
use crate::run::{dynamic_load_torque, run_realisations_until, RunSpec, RunStats, Snippet};
use crate::signal::{self, Estimate, Psd};
use crate::step::{self, StepSpec, StepStudy};
use crate::{Case, StudyConfig, StudyError};
use gearpair::core::batch::LANES;
use gearpair::core::registry::Key;
use gearpair::core::{FrictionDirection, Model, ParamSet, Params};
use rayon::prelude::*;
use std::sync::Arc;
use std::time::Instant;

/// Realisations per scale in the sensitivity scan of case A (at most).
const SCAN_REALISATIONS: usize = 4;

/// Window and sample interval of the dynamic load-torque balance \[s\].
const LOAD_BALANCE_WINDOW: f64 = 0.2;
const LOAD_BALANCE_DT: f64 = 1e-4;

/// The result of one case.
#[derive(Clone, Debug)]
pub struct CaseResult {
    pub case: Case,
    /// The case's parameters.
    pub params: Params,
    /// No random source on: one realisation stands for all.
    pub deterministic: bool,
    /// The results were taken from this case (same settings, same seeds).
    pub same_as: Option<Case>,
    /// Seeds used.
    pub seeds: Vec<u32>,
    /// Standard deviation of each channel: mean over realisations with CI.
    pub sigma: Vec<Estimate>,
    /// Per-realisation standard deviations, \[realisation\]\[channel\].
    pub sigma_samples: Vec<[f64; 6]>,
    /// PSD of each channel, averaged over realisations.
    pub psd: Vec<Psd>,
    pub f_mesh_mean: f64,
    /// Mean over realisations of the within-run standard deviation of f_mesh \[Hz\].
    pub f_mesh_std: f64,
    /// Largest speed excursion over all realisations [rad/s].
    pub omega_drift: f64,
    pub np_y: Estimate,
    pub np_dte: Estimate,
    pub contact_loss: f64,
    /// Realisation 0's time history.
    pub snippet: Snippet,
    /// Did the target precision get reached?
    pub converged: bool,
    /// Wall time \[s\].
    pub wall: f64,
}

/// Everything the report needs.
#[derive(Clone, Debug)]
pub struct StudyResult {
    pub config: StudyConfig,
    /// How each realisation ran: the configuration's run with the transient,
    /// the load torque and the segment length resolved.
    pub run: RunSpec,
    /// The base parameters' model (the core's modal data, mesh frequency).
    pub model: Arc<Model>,
    pub cases: Vec<CaseResult>,
    pub natural_frequencies: [f64; 6],
    /// Slowest decay rate [1/s] and its mode's damped frequency \[Hz\].
    pub slowest_decay: (f64, f64),
    /// Load torque used [N m].
    pub t_load: f64,
    /// The quasi-static balance torque it was corrected from [N m].
    pub t_load_static: f64,
    /// Mesh frequency at the initial speed \[Hz\].
    pub f_mesh_nominal: f64,
    pub step: Option<StepStudy>,
    /// Case A's sigmas for larger random TE: (te.sigma \[m\], sigma per channel).
    pub te_sigma_scan: Vec<(f64, Vec<Estimate>)>,
    /// Cases A and C at the te.sigma that gives Table 4's rise of pinion y.
    pub calibrated: Option<Variant>,
    /// Cases A and C with each friction direction other than the base's.
    pub friction_ablation: Vec<Variant>,
    pub wall: f64,
}

/// Cases A and C (D is A) run again with one parameter changed: Table 5 at
/// another setting.
#[derive(Clone, Debug)]
pub struct Variant {
    /// The change, as `--set` writes it (e.g. "friction.direction=2").
    pub label: String,
    pub params: Params,
    pub a: CaseResult,
    pub c: CaseResult,
}

/// The linear law sigma_A^2 = sigma_B^2 (1 + c sigma_e^2) through cases `a`
/// and `b` run at te.sigma = `te_sigma` \[m\] (pinion y): (c [1/m^2], the
/// sigma_e \[m\] at which sigma_A / sigma_B would be `target`). None when A
/// does not rise above B.
pub fn te_sigma_for_ratio(a: &CaseResult, b: &CaseResult, te_sigma: f64, target: f64) -> Option<(f64, f64)> {
    let r = a.sigma[1].mean / b.sigma[1].mean;
    let c = (r * r - 1.0) / te_sigma.powi(2);
    (c.is_finite() && c > 0.0).then(|| (c, ((target * target - 1.0) / c).sqrt()))
}

impl StudyResult {
    pub fn case(&self, c: Case) -> Option<&CaseResult> {
        self.cases.iter().find(|r| r.case == c)
    }

    /// The base parameters with the base seed.
    pub fn param_set(&self) -> ParamSet {
        ParamSet { params: self.config.params.clone(), seed: self.config.base_seed }
    }
}

/// One batch of realisations of a case: realisation `seed` of `model`,
/// run as `spec` says, for each of `seeds`. A realisation is a pure
/// function of (model parameters, spec, seed), so a batch can run anywhere.
pub struct Batch<'a> {
    pub case: Case,
    pub model: &'a Arc<Model>,
    pub spec: &'a RunSpec,
    /// Seeds in the order the results are returned.
    pub seeds: Vec<u32>,
    /// The case's progress bar (hidden when the study shows none).
    pub progress: &'a dyn Progress,
    /// The caller's cancellation hook: a runner polls it between chunks of
    /// work (crate::cancel) and stops with [`StudyError::Cancelled`].
    pub cancel: &'a dyn Cancel,
}

/// Where the realisations of a study run: [`Local`] on this process's
/// rayon pool, or elsewhere (the Python package's Dask runner). The study
/// decides every batch from the results of the ones before, and
/// aggregates them in seed order, so the figures do not depend on the
/// runner.
pub trait Runner {
    /// The statistics of every realisation of `batch`, in the order of `batch.seeds`.
    fn run(&self, batch: &Batch<'_>) -> Result<Vec<RunStats>, StudyError>;
}

/// Runs realisations in parallel on rayon's pool in this process.
#[derive(Clone, Copy, Debug, Default)]
pub struct Local;

impl Runner for Local {
    fn run(&self, batch: &Batch<'_>) -> Result<Vec<RunStats>, StudyError> {
        // The seeds in batches of LANES, each advanced in vector lanes
        // (gearpair::core::batch; bitwise the realisations one by one).
        let path = crate::lanes::path()?;
        let outcomes: Vec<Vec<Result<RunStats, StudyError>>> = batch
            .seeds
            .par_chunks(lanes_per_batch(batch.seeds.len()))
            .map(|seeds| {
                let out = run_realisations_until(batch.model, seeds, batch.spec, path, batch.cancel);
                batch.progress.inc(seeds.len() as u64);
                out
            })
            .collect();
        outcomes.into_iter().flatten().collect()
    }
}

/// Realisations per batch of lanes for `n` realisations: [`LANES`], or
/// fewer where full batches would leave a thread of rayon's pool idle.
pub fn lanes_per_batch(n: usize) -> usize {
    lanes_for(n, rayon::current_num_threads())
}

/// Realisations per batch of lanes for `n` realisations on `threads`
/// threads (rayon's pool here, a Dask cluster's workers): [`LANES`], or
/// fewer where full batches would leave a thread idle.
pub fn lanes_for(n: usize, threads: usize) -> usize {
    n.div_ceil(threads.max(1)).clamp(1, LANES)
}

/// The worst relative CI half-width over the channels.
fn worst_rel_ci(reals: &[RunStats]) -> f64 {
    (0..6).map(|k| Estimate::from_samples(&reals.iter().map(|r| r.sigma[k]).collect::<Vec<_>>(), false).rel()).fold(0.0, f64::max)
}

/// Runs one case over realisations, adding batches until every sigma's
/// relative CI half-width is below `rel_tol` (or the cap). A deterministic
/// case runs once.
pub fn run_case(cfg: &StudyConfig, run: &RunSpec, case: Case) -> Result<CaseResult, StudyError> {
    run_case_on(cfg, run, case, &Local)
}

/// [`run_case`] with its realisations run by `runner`.
pub fn run_case_on(cfg: &StudyConfig, run: &RunSpec, case: Case, runner: &dyn Runner) -> Result<CaseResult, StudyError> {
    run_case_until(cfg, run, case, runner, &Never)
}

/// [`run_case_on`], stopped with [`StudyError::Cancelled`] when `cancel` is set.
pub fn run_case_until(
    cfg: &StudyConfig,
    run: &RunSpec,
    case: Case,
    runner: &dyn Runner,
    cancel: &dyn Cancel,
) -> Result<CaseResult, StudyError> {
    let start = Instant::now();
    let base = case.apply(&cfg.params);
    let model = Arc::new(Model::new(&base)?);
    let deterministic = base.is_deterministic();
    let pb =
        progress::bar(cfg.progress, &format!("case {case}"), "realisations", if deterministic { 1 } else { cfg.min_realisations as u64 });
    let mut reals: Vec<RunStats> = Vec::new();
    let converged = loop {
        let done = reals.len();
        let want = if deterministic {
            1
        } else if done < cfg.min_realisations {
            cfg.min_realisations - done
        } else {
            cfg.batch.min(cfg.max_realisations - done)
        };
        let seeds: Vec<u32> = (done..done + want).map(|r| cfg.base_seed + r as u32).collect();
        cancel::poll(cancel)?;
        let got = runner.run(&Batch { case, model: &model, spec: run, seeds: seeds.clone(), progress: pb.as_ref(), cancel })?;
        if got.len() != want {
            return Err(StudyError::RunnerCount { asked: want, got: got.len() });
        }
        if let Some((r, &asked)) = got.iter().zip(&seeds).find(|(r, &s)| r.seed != s) {
            return Err(StudyError::RunnerSeed { asked, got: r.seed });
        }
        reals.extend(got);
        if deterministic {
            break true;
        }
        let worst = worst_rel_ci(&reals);
        pb.set_message(format!("worst CI +-{:.2}%", 100.0 * worst));
        if worst < cfg.rel_tol {
            break true;
        }
        if reals.len() >= cfg.max_realisations {
            break false;
        }
        pb.set_length((reals.len() + cfg.batch.min(cfg.max_realisations - reals.len())) as u64);
    };
    pb.finish();
    Ok(aggregate(case, base, deterministic, reals, converged, start.elapsed().as_secs_f64()))
}

/// The result of a case from its realisations `reals` in seed order (at
/// least one): sigma with confidence intervals, the PSD averaged bin by
/// bin, and the means and extremes of the other statistics.
pub fn aggregate(case: Case, params: Params, deterministic: bool, reals: Vec<RunStats>, converged: bool, wall: f64) -> CaseResult {
    let n = reals.len() as f64;
    let col = |f: &dyn Fn(&RunStats) -> f64| reals.iter().map(f).collect::<Vec<f64>>();
    let sigma = (0..6).map(|k| Estimate::from_samples(&col(&|r| r.sigma[k]), deterministic)).collect();
    let mut psd = reals[0].psd.clone();
    for r in &reals[1..] {
        for (a, b) in psd.iter_mut().zip(&r.psd) {
            a.accumulate(b);
        }
    }
    for a in &mut psd {
        a.scale(1.0 / n);
        a.segments = reals[0].psd[0].segments;
    }
    CaseResult {
        case,
        params,
        deterministic,
        same_as: None,
        seeds: reals.iter().map(|r| r.seed).collect(),
        sigma,
        sigma_samples: reals.iter().map(|r| r.sigma).collect(),
        psd,
        f_mesh_mean: signal::mean(&col(&|r| r.f_mesh_mean)),
        f_mesh_std: signal::mean(&col(&|r| r.f_mesh_std)),
        omega_drift: col(&|r| r.omega_drift).into_iter().fold(0.0, f64::max),
        np_y: Estimate::from_samples(&col(&|r| r.np_y), deterministic),
        np_dte: Estimate::from_samples(&col(&|r| r.np_dte), deterministic),
        contact_loss: signal::mean(&col(&|r| r.contact_loss)),
        snippet: reals[0].snippet.clone(),
        converged,
        wall,
    }
}

/// Every requested case, once each in letter order; a case with the same
/// settings as one already run (as D is A) reuses its realisations, which
/// would be identical seed for seed.
fn run_cases(cfg: &StudyConfig, run: &RunSpec, runner: &dyn Runner, cancel: &dyn Cancel) -> Result<Vec<CaseResult>, StudyError> {
    let mut cases: Vec<CaseResult> = Vec::new();
    let mut order = cfg.cases.clone();
    order.sort();
    order.dedup();
    for &c in &order {
        let pc = c.apply(&cfg.params);
        if let Some(prev) = cases.iter().find(|r| r.params == pc) {
            let mut copy = prev.clone();
            copy.same_as = Some(prev.case);
            copy.case = c;
            copy.wall = 0.0;
            cases.push(copy);
            continue;
        }
        cases.push(run_case_until(cfg, run, c, runner, cancel).map_err(|e| e.in_case(c))?);
    }
    Ok(cases)
}

/// Sensitivity: case A with larger random TE, few realisations each.
fn te_sigma_scan(
    cfg: &StudyConfig,
    run: &RunSpec,
    runner: &dyn Runner,
    cancel: &dyn Cancel,
) -> Result<Vec<(f64, Vec<Estimate>)>, StudyError> {
    let mut out = Vec::new();
    for &f in &cfg.te_sigma_scan {
        let mut c = cfg.clone();
        c.params.te_sigma = cfg.params.te_sigma * f;
        c.min_realisations = cfg.min_realisations.min(SCAN_REALISATIONS);
        c.max_realisations = c.min_realisations;
        let r = run_case_until(&c, run, Case::A, runner, cancel).map_err(|e| e.in_case(Case::A))?;
        out.push((c.params.te_sigma, r.sigma));
    }
    Ok(out)
}

/// Cases A and C of `cfg` with the parameters `params`.
fn run_variant(
    cfg: &StudyConfig,
    run: &RunSpec,
    label: String,
    params: Params,
    (runner, cancel): (&dyn Runner, &dyn Cancel),
) -> Result<Variant, StudyError> {
    let mut c = cfg.clone();
    c.params = params.clone();
    let a = run_case_until(&c, run, Case::A, runner, cancel).map_err(|e| e.in_case(Case::A))?;
    let cc = run_case_until(&c, run, Case::C, runner, cancel).map_err(|e| e.in_case(Case::C))?;
    Ok(Variant { label, params, a, c: cc })
}

fn has(cases: &[CaseResult], c: Case) -> Option<&CaseResult> {
    cases.iter().find(|r| r.case == c)
}

/// Cases A and C at the te.sigma where A's rise over B is Table 4's (pinion y).
fn calibrated(
    cfg: &StudyConfig,
    run: &RunSpec,
    cases: &[CaseResult],
    runner: (&dyn Runner, &dyn Cancel),
) -> Result<Option<Variant>, StudyError> {
    let (Some(a), Some(b), Some(_)) = (has(cases, Case::A), has(cases, Case::B), has(cases, Case::C)) else { return Ok(None) };
    if !cfg.calibrate {
        return Ok(None);
    }
    let target = crate::report::paper::y_ratio(&crate::report::paper::TABLE4);
    let Some((_, sigma_e)) = te_sigma_for_ratio(a, b, cfg.params.te_sigma, target) else { return Ok(None) };
    let label = format!("{}={sigma_e:.4e}", Key::TeSigma.name());
    run_variant(cfg, run, label, Params { te_sigma: sigma_e, ..cfg.params.clone() }, runner).map(Some)
}

/// Cases A and C with every friction direction other than the base's.
fn friction_ablation(
    cfg: &StudyConfig,
    run: &RunSpec,
    cases: &[CaseResult],
    runner: (&dyn Runner, &dyn Cancel),
) -> Result<Vec<Variant>, StudyError> {
    if !cfg.friction_ablation || has(cases, Case::A).is_none() || has(cases, Case::C).is_none() {
        return Ok(Vec::new());
    }
    FrictionDirection::ALL
        .iter()
        .filter(|&&d| d != cfg.params.friction_direction)
        .map(|&d| {
            let label = format!("{}={}", Key::FrictionDirection.name(), d as i32);
            run_variant(cfg, run, label, Params { friction_direction: d, ..cfg.params.clone() }, runner)
        })
        .collect()
}

/// Runs the study: the load torque from case B's dynamic balance, every
/// requested case, the sensitivity scan, the calibrated and friction-direction
/// variants, then the step-size study.
pub fn run_study(cfg: StudyConfig) -> Result<StudyResult, StudyError> {
    run_study_on(cfg, &Local)
}

/// [`run_study`] with the realisations of the cases, the sensitivity scan
/// and the variants run by `runner`; the load balance and the step study
/// run here.
pub fn run_study_on(cfg: StudyConfig, runner: &dyn Runner) -> Result<StudyResult, StudyError> {
    run_study_until(cfg, runner, &Never)
}

/// [`run_study_on`], stopped with [`StudyError::Cancelled`] when `cancel`
/// is set: polled between chunks of integration work here and by the
/// runner (each [`Batch`] carries it); bitwise the same otherwise.
pub fn run_study_until(cfg: StudyConfig, runner: &dyn Runner, cancel: &dyn Cancel) -> Result<StudyResult, StudyError> {
    let start = Instant::now();
    crate::lanes::path()?; // a bad GEARPAIR_SIMD refused before any work
    let model = Arc::new(Model::new(&cfg.params)?);
    let Resolved { t_discard, nperseg } = cfg.resolve(&model)?;
    // One load torque for every case, from the deterministic case B's dynamic balance.
    let (t_load_static, t_load) = match cfg.run.t_load {
        Some(t_load) => (crate::run::study_inputs(&cfg.params, cfg.run.t_in)?.t_load, t_load),
        None => {
            let b = Arc::new(Model::new(&Case::B.apply(&cfg.params))?);
            dynamic_load_torque(&b, cfg.base_seed, cfg.run.t_in, (t_discard, LOAD_BALANCE_WINDOW, LOAD_BALANCE_DT), cancel)
                .map_err(|e| e.in_case(Case::B))?
        }
    };
    let run = cfg.run.spec(t_discard, t_load, nperseg);
    let cases = run_cases(&cfg, &run, runner, cancel)?;
    let te_sigma_scan = te_sigma_scan(&cfg, &run, runner, cancel)?;
    let calibrated = calibrated(&cfg, &run, &cases, (runner, cancel))?;
    let friction_ablation = friction_ablation(&cfg, &run, &cases, (runner, cancel))?;
    let step =
        if cfg.step_sizes.is_empty() { None } else { Some(step::step_study_until(&cfg.params, &StepSpec::for_study(&cfg, &run), cancel)?) };
    Ok(StudyResult {
        natural_frequencies: model.natural_frequencies(),
        slowest_decay: model.slowest_decay(),
        f_mesh_nominal: model.mesh_frequency(cfg.params.omega0),
        model,
        t_load,
        t_load_static,
        config: cfg,
        run,
        cases,
        step,
        te_sigma_scan,
        calibrated,
        friction_ablation,
        wall: start.elapsed().as_secs_f64(),
    })
}
