//! Probability of detection measured with the stochastic model: healthy
//! and faulty realisations of the paper's case C (random transmission
//! error, friction coefficient and contact position on), every indicator of
//! [`super::indicators`] per realisation on the time-synchronous average of
//! the pinion's acceleration along the line of action, and the detection
//! statistics of [`super::detection`] per indicator.
//!
//! A fault is any parameter of the variables registry and a list of sizes,
//! each a value of that parameter (its own unit); a size of 0, or the
//! parameter's value in the base parameters, is a healthy gear. The healthy
//! realisations run the base parameters.
//!
//! Seeds: the healthy realisation r has seed + r; the faulty realisation r
//! of every size has seed + R + r (R realisations each). The faulty ones are
//! independent of the healthy ones, and the sizes share their random
//! numbers (common random numbers), so the PoD curve's scatter from size to
//! size is that of the fault, not of new noise.
//!
//! Signal: the pinion's acceleration along the line of action n = (sin
//! alpha_w, cos alpha_w) (docs/model.md), a_n = n.(v_i - v_{i-1}) / dt, the
//! exact mean over each output interval (as the study's spectra: the
//! accelerations jump where tooth pairs enter and leave, and a point sample
//! would alias the high mesh harmonics), paired with the pinion angle at the
//! middle of the interval, (theta_{i-1} + theta_i) / 2. NA4 and NB4 are
//! normalised by the mean variances of the healthy realisations' residuals
//! and envelopes ([`Reference`]): the run so far was the healthy gear.

use super::detection::{self, Detection, CONFIDENCE, LEVEL};
use super::error::DiagnosisError;
use super::indicators::{Indicator, Reference, Signals};
use super::orders::Mesh;
use super::tsa::{check_per_revolution, tsa};
use crate::cancel::{self, Cancel, Halt, Never};
use crate::config::auto_discard;
use crate::error::{SettingsError, StudyError};
use crate::run::study_inputs;
use crate::settings::{finite, grid_steps, run_length, Naming, Span};
use crate::Case;
use gearpair::core::batch::{BatchPath, SimBatch, LANES};
use gearpair::core::registry::{self, Access, Causality, Key, Var};
use gearpair::core::{Inputs, Model, Outputs, ParamSet, Params, Simulation, T_IN_RATED};
use rayon::prelude::*;
use serde_json::{json, Value};
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::sync::Arc;

crate::settings! {
    /// The settings of `gearpair diagnose`, before they are checked (the
    /// fault's name is the flag `--fault`, outside the table: the tables
    /// hold numbers, lists and switches). [`DiagnoseSettings::config`]
    /// checks them.
    pub struct DiagnoseSettings, key DiagnoseKey {
        /// Fault sizes, comma-separated and increasing, each a value of the fault parameter (0 or its base value: healthy)
        sizes: Vec<f64> = Vec::new(), Sizes, "--sizes",
            unit "the fault parameter's", allowed "at least one, increasing, each within the parameter's bounds", unset "";
        /// Healthy realisations, and faulty realisations per size
        realisations: usize = 100, Realisations, "--realisations",
            unit "", allowed "floor((realisations + 1) far) >= 1 (99 for far = 0.01), seed + 2 realisations <= 2^31 - 1", unset "";
        /// False-alarm rate of each indicator's threshold
        far: f64 = detection::FAR, Far, "--far", unit "", allowed "0 < far < 0.5", unset "";
        /// Pinion revolutions averaged per realisation, after the transient
        revolutions: usize = 8, Revolutions, "--revolutions", unit "", allowed ">= 1, at most 2^23 samples a record", unset "";
        /// Samples per pinion revolution of the time-synchronous average
        per_revolution: usize = 1024, PerRevolution, "--per-revolution",
            unit "samples", allowed "a power of two >= 8 whose half exceeds pinion.z + (pinion.z - 1) / 2", unset "";
        /// Output interval [s]
        interval: f64 = 1e-5, Interval, "--interval", unit "s", allowed "> 0, at most 2^30 steps of solver.h", unset "";
        /// Start-up transient left out [s] (default: from the slowest damped mode)
        discard: Option<f64> = None, Discard, "--discard",
            unit "s", allowed ">= 0, at most 2^30 steps of solver.h",
            unset "the settling time of the slowest damped mode (to 1e-3), rounded up to 10 ms, at least 50 ms";
        /// Base seed: healthy realisation r uses seed + r, faulty realisation r of every size seed + realisations + r
        seed: u32 = 1, Seed, "--seed", unit "", allowed "seed + 2 realisations <= 2^31 - 1", unset "";
        /// Drive torque on the pinion [N m]
        t_in: f64 = T_IN_RATED, TIn, "--t-in", unit "N m", allowed "finite", unset "";
    }
}

/// The fault parameter called `name`: any parameter of the variables
/// registry but the seed.
pub fn fault_parameter(name: &str) -> Result<Key, DiagnosisError> {
    let unknown = || DiagnosisError::UnknownFault { name: name.to_string() };
    let var = registry::by_name(name.trim()).filter(|v| v.causality == Causality::Parameter && v.key != Key::Seed).ok_or_else(unknown)?;
    Ok(var.key)
}

/// The checked settings of a diagnosis.
#[derive(Clone, Debug)]
pub struct DiagnoseConfig {
    /// The healthy gear: the base parameters with case C's random sources on.
    pub params: ParamSet,
    /// The fault parameter.
    pub fault: Key,
    /// Its sizes, increasing.
    pub sizes: Vec<f64>,
    pub realisations: usize,
    pub far: f64,
    pub revolutions: usize,
    pub per_revolution: usize,
    pub interval: f64,
    pub discard: Option<f64>,
    pub seed: u32,
    pub t_in: f64,
}

impl DiagnoseSettings {
    /// The diagnosis of these settings for the fault parameter `fault` on
    /// the base parameters `base`, each setting checked; a bad one is named
    /// as `naming` says.
    pub fn config(&self, fault: &str, base: ParamSet, naming: Naming) -> Result<DiagnoseConfig, StudyError> {
        let name = |k: DiagnoseKey| k.name(naming);
        let fault = fault_parameter(fault)?;
        if self.sizes.is_empty() {
            return Err(DiagnosisError::NoSizes { name: name(DiagnoseKey::Sizes) }.into());
        }
        for w in self.sizes.windows(2) {
            if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
                return Err(DiagnosisError::Sizes { value: w[1], before: w[0] }.into());
            }
        }
        for &size in &self.sizes {
            fault.var().check(size).map_err(|source| DiagnosisError::FaultSize { name: name(DiagnoseKey::Sizes), size, source })?;
        }
        if self.realisations == 0 {
            return Err(SettingsError::Realisations { name: name(DiagnoseKey::Realisations), value: 0 }.into());
        }
        if self.seed as u64 + 2 * self.realisations as u64 > i32::MAX as u64 {
            return Err(SettingsError::SeedRange { name: name(DiagnoseKey::Seed), value: self.seed }.into());
        }
        detection::threshold_rank(self.realisations, self.far)?;
        if self.revolutions == 0 {
            return Err(DiagnosisError::Revolutions { name: name(DiagnoseKey::Revolutions), value: 0 }.into());
        }
        check_per_revolution(self.per_revolution)?;
        let mut params = base;
        params.params = Case::C.apply(&params.params);
        let h = params.params.h;
        let duration = record_length(&params.params, self.revolutions);
        run_length((DiagnoseKey::Revolutions.names(), duration), (DiagnoseKey::Interval.names(), self.interval), h, naming)?;
        finite(name(DiagnoseKey::TIn), self.t_in)?;
        if let Some(d) = self.discard {
            if !(d >= 0.0 && d.is_finite()) {
                return Err(SettingsError::Discard { name: name(DiagnoseKey::Discard) }.into());
            }
            grid_steps(name(DiagnoseKey::Discard), d, h, Span::Advance)?;
        }
        Ok(DiagnoseConfig {
            params,
            fault,
            sizes: self.sizes.clone(),
            realisations: self.realisations,
            far: self.far,
            revolutions: self.revolutions,
            per_revolution: self.per_revolution,
            interval: self.interval,
            discard: self.discard,
            seed: self.seed,
            t_in: self.t_in,
        })
    }
}

/// The record length \[s\] that holds `revolutions` pinion revolutions at the
/// initial speed, and half a revolution more for the speed's fluctuation.
pub(super) fn record_length(p: &Params, revolutions: usize) -> f64 {
    (revolutions as f64 + 0.5) * 2.0 * PI / p.omega0
}

/// The indicators of one realisation.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    pub seed: u32,
    /// Revolutions averaged.
    pub revolutions: usize,
    /// In the order of [`Indicator::ALL`].
    pub indicators: [f64; 10],
}

/// What a diagnosis gives.
#[derive(Clone, Debug)]
pub struct Diagnosis {
    /// The fault parameter.
    pub fault: Key,
    /// Its value in the healthy gear.
    pub healthy_value: f64,
    pub sizes: Vec<f64>,
    pub far: f64,
    pub confidence: f64,
    pub level: f64,
    pub per_revolution: usize,
    /// The healthy realisations.
    pub healthy: Vec<Record>,
    /// The faulty realisations, per size.
    pub faulty: Vec<Vec<Record>>,
    /// The detection statistics, per indicator of [`Indicator::ALL`].
    pub detection: Vec<Detection>,
}

/// The samples of one realisation of `model` (seed `seed`, inputs `u`):
/// `n` intervals of `dt` after `discard` seconds from static equilibrium,
/// the pinion's acceleration along the line of action (the mean over each
/// interval), the pinion angle at the middle of each interval, and each of
/// `outputs` at the end of each interval.
pub struct Samples {
    /// a_n [m/s^2].
    pub acceleration: Vec<f64>,
    /// pinion.theta at the middle of each interval \[rad\].
    pub theta: Vec<f64>,
    /// Each output of the list, its own unit.
    pub outputs: Vec<Vec<f64>>,
}

/// The [`Samples`] of one realisation.
pub fn samples(
    model: &Arc<Model>,
    seed: u32,
    u: Inputs,
    (discard, n, dt): (f64, usize, f64),
    outputs: &[&'static Var],
    cancel: &dyn Cancel,
) -> Result<Samples, StudyError> {
    let mut sim = Simulation::new(Arc::clone(model), seed, 0.0, u);
    sim.equilibrium()?;
    cancel::advance(&mut sim, discard, cancel)?;
    let mut rec = Sampler::new(model, &sim.outputs(), n, dt, outputs.len());
    for i in 0..n {
        // Bitwise the plain advance (cancel::advance), polling once a sample.
        cancel::advance(&mut sim, discard + (i + 1) as f64 * dt, cancel)?;
        rec.push(&sim.outputs(), outputs);
    }
    Ok(rec.finish())
}

/// The [`Samples`] of the realisations `seeds` (1 to [`LANES`]) of `model`,
/// advanced together in a [`SimBatch`] on `path`: each bitwise [`samples`]
/// of its seed, a realisation that fails with the error its own run gives
/// (the others go on); when `cancel` is set (polled at least once an
/// output sample) every realisation still running stops with
/// [`StudyError::Cancelled`].
pub fn samples_batch(
    model: &Arc<Model>,
    seeds: &[u32],
    u: Inputs,
    (discard, n, dt): (f64, usize, f64),
    outputs: &[&'static Var],
    path: BatchPath,
    cancel: &dyn Cancel,
) -> Vec<Result<Samples, StudyError>> {
    let sims: Vec<Simulation> = seeds.iter().map(|&s| Simulation::new(Arc::clone(model), s, 0.0, u)).collect();
    let mut failed: Vec<Option<StudyError>> = sims.iter().map(|s| s.equilibrium().err().map(StudyError::from)).collect();
    let mut batch = SimBatch::new(sims, path).expect("1 to LANES runs of one model");
    let live = |failed: &[Option<StudyError>]| -> [bool; LANES] { std::array::from_fn(|l| l < failed.len() && failed[l].is_none()) };
    let advance = |batch: &mut SimBatch, failed: &mut [Option<StudyError>], tau: f64| -> Result<(), Halt> {
        let got = cancel::advance_batch(batch, tau, live(failed), cancel)?;
        for (f, r) in failed.iter_mut().zip(got) {
            if let Err(e) = r {
                *f = Some(e.into());
            }
        }
        Ok(())
    };
    if advance(&mut batch, &mut failed, discard).is_err() {
        return cancelled(failed);
    }
    let mut recs: Vec<Sampler> = batch.lanes().iter().map(|s| Sampler::new(model, &s.outputs(), n, dt, outputs.len())).collect();
    for i in 0..n {
        if failed.iter().all(Option::is_some) {
            break;
        }
        if advance(&mut batch, &mut failed, discard + (i + 1) as f64 * dt).is_err() {
            return cancelled(failed);
        }
        for ((s, rec), f) in batch.lanes().iter().zip(&mut recs).zip(&failed) {
            if f.is_none() {
                rec.push(&s.outputs(), outputs);
            }
        }
    }
    recs.into_iter().zip(failed).map(|(rec, f)| f.map_or_else(|| Ok(rec.finish()), Err)).collect()
}

/// `each(seed, samples)` of the [`samples_batch`] of every seed of
/// `seeds`, in their order: batches of up to [`LANES`] seeds, in parallel
/// on rayon's pool when `parallel` (as the study's [`crate::Local`] runner
/// batches them), else one after the other on this thread; `each` runs
/// after a batch, for its seeds in order.
#[allow(clippy::too_many_arguments)] // a realisation's inputs, as samples takes them, and the driver's two
pub fn samples_each<T: Send>(
    model: &Arc<Model>,
    seeds: &[u32],
    u: Inputs,
    grid: (f64, usize, f64),
    outputs: &[&'static Var],
    parallel: bool,
    cancel: &dyn Cancel,
    each: &(dyn Fn(u32, Samples) -> Result<T, StudyError> + Sync),
) -> Result<Vec<T>, StudyError> {
    let path = crate::lanes::path()?;
    let batch = |chunk: &[u32]| -> Vec<Result<T, StudyError>> {
        let path = crate::lanes::for_batch(path, chunk.len());
        let out = samples_batch(model, chunk, u, grid, outputs, path, cancel);
        chunk.iter().zip(out).map(|(&seed, s)| s.and_then(|s| each(seed, s))).collect()
    };
    let batches: Vec<Vec<Result<T, StudyError>>> = if parallel {
        seeds.par_chunks(crate::study::lanes_per_batch(seeds.len())).map(batch).collect()
    } else {
        seeds.chunks(LANES).map(batch).collect()
    };
    batches.into_iter().flatten().collect()
}

/// The outcomes of a cancelled batch: its failures, and Cancelled for the rest.
fn cancelled<T>(failed: Vec<Option<StudyError>>) -> Vec<Result<T, StudyError>> {
    failed.into_iter().map(|f| Err(f.unwrap_or(StudyError::Cancelled))).collect()
}

/// The [`Samples`] of one realisation as they come: the acceleration along
/// the line of action from the speeds' increments, the pinion angle at the
/// middle of each interval, the outputs at its end.
struct Sampler {
    /// The line of action, (sin alpha_w, cos alpha_w).
    n: (f64, f64),
    dt: f64,
    v_prev: f64,
    th_prev: f64,
    s: Samples,
}

impl Sampler {
    /// An empty record of `n` samples of `dt`; `start` the outputs after the transient.
    fn new(model: &Model, start: &Outputs, n: usize, dt: f64, outputs: usize) -> Sampler {
        let alpha_w = model.geo.alpha_w;
        let (sn, cn) = (alpha_w.sin(), alpha_w.cos());
        Sampler {
            n: (sn, cn),
            dt,
            v_prev: sn * start.pinion.vx + cn * start.pinion.vy,
            th_prev: start.pinion.theta,
            s: Samples {
                acceleration: Vec::with_capacity(n),
                theta: Vec::with_capacity(n),
                outputs: (0..outputs).map(|_| Vec::with_capacity(n)).collect(),
            },
        }
    }

    /// The sample whose interval ends at the outputs `o`.
    fn push(&mut self, o: &Outputs, outputs: &[&'static Var]) {
        let v = self.n.0 * o.pinion.vx + self.n.1 * o.pinion.vy;
        self.s.acceleration.push((v - self.v_prev) / self.dt);
        self.s.theta.push(0.5 * (self.th_prev + o.pinion.theta));
        (self.v_prev, self.th_prev) = (v, o.pinion.theta);
        for (var, col) in outputs.iter().zip(&mut self.s.outputs) {
            if let Access::Output(get) = var.access {
                col.push(get(o));
            }
        }
    }

    fn finish(self) -> Samples {
        self.s
    }
}

/// The signals of one realisation of `model` (seed `seed`): the
/// time-synchronous average of its acceleration and the signals made from
/// it, and the revolutions averaged.
#[cfg(test)] // the scalar reference of the dataset's tests
pub(super) fn realisation(
    model: &Arc<Model>,
    seed: u32,
    u: Inputs,
    grid: (f64, usize, f64),
    per_rev: usize,
    cancel: &dyn Cancel,
) -> Result<(usize, Signals), StudyError> {
    let s = samples(model, seed, u, grid, &[], cancel)?;
    signals_of(model, &s, per_rev)
}

/// The time-synchronous average of the acceleration of `s` over the
/// pinion's revolution and the signals made from it.
pub(super) fn signals_of(model: &Model, s: &Samples, per_rev: usize) -> Result<(usize, Signals), StudyError> {
    let avg = tsa(&s.acceleration, &s.theta, per_rev)?;
    let mesh = Mesh::new(model.params.pinion.z as usize);
    Ok((avg.revolutions, Signals::of(&avg.samples, &mesh)?))
}

/// Runs the realisations of `cfg` (in parallel on rayon's pool) and
/// computes the detection statistics.
pub fn run_diagnose(cfg: &DiagnoseConfig) -> Result<Diagnosis, StudyError> {
    run_diagnose_until(cfg, &Never, &|_, _| Ok(()))
}

/// Realisations done and in all, told after each one (the Python
/// package's progress bar); an error stops the diagnosis.
pub type Progress<'a> = &'a (dyn Fn(usize, usize) -> Result<(), StudyError> + Sync);

/// [`run_diagnose`], stopped with [`StudyError::Cancelled`] when `cancel`
/// is set (polled once an output sample) and calling `progress(done,
/// total)` after each realisation; bitwise [`run_diagnose`].
pub fn run_diagnose_until(cfg: &DiagnoseConfig, cancel: &dyn Cancel, progress: Progress<'_>) -> Result<Diagnosis, StudyError> {
    crate::lanes::path()?; // a bad GEARPAIR_SIMD refused before any work
    let total = cfg.realisations * (1 + cfg.sizes.len());
    let done = crate::progress::Ordered::default();
    let healthy_params = cfg.params.clone();
    let healthy_model = Arc::new(Model::new(&healthy_params.params)?);
    let discard = cfg.discard.unwrap_or_else(|| auto_discard(&healthy_model));
    let n = (record_length(&healthy_params.params, cfg.revolutions) / cfg.interval).round() as usize;
    let grid = (discard, n, cfg.interval);
    let r = cfg.realisations as u32;
    let run = |model: &Arc<Model>, p: &Params, seeds: std::ops::Range<u32>| -> Result<Vec<(u32, usize, Signals)>, StudyError> {
        let u = study_inputs(p, cfg.t_in)?;
        let mesh = Mesh::new(p.pinion.z as usize);
        mesh.check(cfg.per_revolution)?;
        let seeds: Vec<u32> = seeds.collect();
        samples_each(model, &seeds, u, grid, &[], true, cancel, &|s, smp| {
            let (rev, sig) = signals_of(model, &smp, cfg.per_revolution)?;
            done.tick(|n| progress(n, total))?;
            Ok((s, rev, sig))
        })
    };
    let healthy = run(&healthy_model, &healthy_params.params, cfg.seed..cfg.seed + r)?;
    let mut faulty = Vec::with_capacity(cfg.sizes.len());
    for &size in &cfg.sizes {
        let mut p = healthy_params.clone();
        p.set(cfg.fault, size)?;
        let model = Arc::new(Model::new(&p.params)?);
        faulty.push((p.params.pinion.z as usize, run(&model, &p.params, cfg.seed + r..cfg.seed + 2 * r)?));
    }
    let signals: Vec<Signals> = healthy.iter().map(|(_, _, s)| s.clone()).collect();
    let reference = Reference::of(&signals);
    let records = |mesh: Mesh, runs: &[(u32, usize, Signals)]| -> Result<Vec<Record>, DiagnosisError> {
        runs.iter()
            .map(|(seed, revolutions, s)| {
                Ok(Record { seed: *seed, revolutions: *revolutions, indicators: s.indicators(&mesh, Some(&reference))? })
            })
            .collect()
    };
    let healthy = records(Mesh::new(healthy_params.params.pinion.z as usize), &healthy)?;
    let faulty = faulty.iter().map(|(z, runs)| records(Mesh::new(*z), runs)).collect::<Result<Vec<_>, _>>()?;
    let detection = (0..Indicator::ALL.len())
        .map(|k| {
            let h: Vec<f64> = healthy.iter().map(|r| r.indicators[k]).collect();
            let f: Vec<(f64, Vec<f64>)> =
                cfg.sizes.iter().zip(&faulty).map(|(&s, rs)| (s, rs.iter().map(|r| r.indicators[k]).collect())).collect();
            detection::detection(&h, &f, cfg.far, CONFIDENCE, LEVEL)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Diagnosis {
        fault: cfg.fault,
        healthy_value: healthy_params.get(cfg.fault),
        sizes: cfg.sizes.clone(),
        far: cfg.far,
        confidence: CONFIDENCE,
        level: LEVEL,
        per_revolution: cfg.per_revolution,
        healthy,
        faulty,
        detection,
    })
}

/// A number, or null where it is not finite (serde_json's rule for f64).
fn num(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

impl Diagnosis {
    /// The files of `gearpair diagnose` (and `gearpair.diagnose(out=...)`),
    /// by name: diagnose.md, diagnose.json, records.csv, pod.csv, roc.csv;
    /// `command` is the origin they name.
    pub fn files(&self, command: &str) -> [(&'static str, String); 5] {
        [
            ("diagnose.md", format!("# Fault detection\n\nCommand: `{command}`\n\n{}", self.markdown())),
            ("diagnose.json", self.json(command)),
            ("records.csv", self.records_csv()),
            ("pod.csv", self.pod_csv()),
            ("roc.csv", self.roc_csv()),
        ]
    }

    /// records.csv: one row per realisation, `label` healthy or faulty, the
    /// size (the healthy value for the healthy ones), the seed and the indicators.
    pub fn records_csv(&self) -> String {
        let mut s = format!("label,size,seed,revolutions,{}\n", Indicator::ALL.map(Indicator::name).join(","));
        let mut row = |label: &str, size: f64, r: &Record| {
            let v: Vec<String> = r.indicators.iter().map(|x| format!("{x:e}")).collect();
            let _ = writeln!(s, "{label},{size:e},{},{},{}", r.seed, r.revolutions, v.join(","));
        };
        for r in &self.healthy {
            row("healthy", self.healthy_value, r);
        }
        for (&size, rs) in self.sizes.iter().zip(&self.faulty) {
            for r in rs {
                row("faulty", size, r);
            }
        }
        s
    }

    /// pod.csv: one row per indicator and size: threshold, detected,
    /// trials, PoD with its interval, AUC.
    pub fn pod_csv(&self) -> String {
        let mut s = String::from("indicator,size,threshold,detected,trials,pod,pod_lo,pod_hi,auc\n");
        for (ind, d) in Indicator::ALL.iter().zip(&self.detection) {
            for (q, auc) in d.pods.iter().zip(&d.auc) {
                let _ = writeln!(
                    s,
                    "{},{:e},{:e},{},{},{},{},{},{}",
                    ind.name(),
                    q.size,
                    d.threshold,
                    q.detected,
                    q.trials,
                    q.p,
                    q.lo,
                    q.hi,
                    auc
                );
            }
        }
        s
    }

    /// roc.csv: the ROC curve of each indicator against each size.
    pub fn roc_csv(&self) -> String {
        let mut s = String::from("indicator,size,false_alarm_rate,detection_rate\n");
        for (ind, d) in Indicator::ALL.iter().zip(&self.detection) {
            for (&size, curve) in self.sizes.iter().zip(&d.roc) {
                for (fa, pd) in curve {
                    let _ = writeln!(s, "{},{size:e},{fa},{pd}", ind.name());
                }
            }
        }
        s
    }

    /// diagnose.json: the settings, and per indicator the healthy
    /// distribution (values, mean, standard deviation, quantiles), the
    /// threshold, the PoD per size with its interval, the AUC and the
    /// smallest size detected with probability `level`.
    pub fn json(&self, command: &str) -> String {
        let indicators: serde_json::Map<String, Value> = Indicator::ALL
            .iter()
            .zip(&self.detection)
            .enumerate()
            .map(|(k, (ind, d))| {
                let h: Vec<f64> = self.healthy.iter().map(|r| r.indicators[k]).collect();
                let q = |p| detection::quantile(&h, p).map(num).unwrap_or(Value::Null);
                let v = json!({
                    "healthy": {
                        "values": h.iter().map(|&x| num(x)).collect::<Vec<_>>(),
                        "mean": num(crate::signal::mean(&h)),
                        "std": num(crate::signal::std_dev(&h)),
                        "q05": q(0.05), "q50": q(0.5), "q95": q(0.95),
                    },
                    "threshold": num(d.threshold),
                    "pod": d.pods.iter().zip(&d.auc).map(|(p, a)| json!({
                        "size": num(p.size), "detected": p.detected, "trials": p.trials,
                        "pod": num(p.p), "lo": num(p.lo), "hi": num(p.hi), "auc": num(*a),
                    })).collect::<Vec<_>>(),
                    "smallest": d.smallest.map(|s| json!({"grid": num(s.grid), "interpolated": num(s.interpolated)})),
                });
                (ind.name().to_string(), v)
            })
            .collect();
        let v = json!({
            "command": command,
            "fault": self.fault.name(),
            "unit": self.fault.var().unit,
            "healthy_value": num(self.healthy_value),
            "sizes": self.sizes.iter().map(|&x| num(x)).collect::<Vec<_>>(),
            "realisations": self.healthy.len(),
            "far": num(self.far),
            "confidence": num(self.confidence),
            "level": num(self.level),
            "signal": "pinion acceleration along the line of action, interval means, time-synchronous average over the pinion revolution",
            "per_revolution": self.per_revolution,
            "indicators": indicators,
        });
        let mut s = serde_json::to_string_pretty(&v).expect("a JSON value serializes");
        s.push('\n');
        s
    }

    /// A markdown summary: per indicator the threshold, the PoD with its
    /// interval at each size, the AUC at the largest size and the smallest
    /// size detected with probability `level`.
    pub fn markdown(&self) -> String {
        let unit = if self.fault.var().unit.is_empty() { String::new() } else { format!(" [{}]", self.fault.var().unit) };
        let mut s = format!(
            "Fault `{}`{unit}, healthy value {}; {} healthy and {} faulty realisations per size; threshold at false-alarm rate {}; PoD with {} % Clopper-Pearson intervals.\n\n",
            self.fault.name(),
            self.healthy_value,
            self.healthy.len(),
            self.faulty.first().map_or(0, Vec::len),
            self.far,
            100.0 * self.confidence
        );
        // Sizes as the table prints them: 5 significant digits.
        let size = |x: f64| if x == 0.0 { "0".to_string() } else { format!("{x:.4e}") };
        let sizes: String = self.sizes.iter().map(|&x| format!(" PoD at {} |", size(x))).collect();
        let _ = writeln!(
            s,
            "| indicator | threshold |{sizes} AUC at {} | smallest at {} % (grid / interpolated) |",
            size(self.sizes.last().copied().unwrap_or(f64::NAN)),
            100.0 * self.level
        );
        let _ = writeln!(s, "|---|---:|{}---:|---:|", "---:|".repeat(self.sizes.len()));
        for (ind, d) in Indicator::ALL.iter().zip(&self.detection) {
            let pods: String = d.pods.iter().map(|q| format!(" {:.2} [{:.2}, {:.2}] |", q.p, q.lo, q.hi)).collect();
            let smallest = d.smallest.map_or("not reached".to_string(), |m| format!("{} / {:.4e}", size(m.grid), m.interpolated));
            let _ = writeln!(
                s,
                "| {} | {:.4e} |{pods} {:.3} | {smallest} |",
                ind.name(),
                d.threshold,
                d.auc.last().copied().unwrap_or(f64::NAN)
            );
        }
        s
    }
}
