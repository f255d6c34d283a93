//! One realisation of one case: a run of the physics core from static
//! equilibrium, the start-up transient dropped, outputs sampled on a fixed
//! grid, reduced to the statistics and spectra the study needs.

use crate::cancel::{self, Cancel, Never, POLL_STEPS};
use crate::signal::{non_periodic_fraction, std_dev, welch, Psd};
use crate::StudyError;
use gearpair::core::batch::{BatchPath, SimBatch, LANES};
use gearpair::core::integrator::balanced_load_torque;
use gearpair::core::registry::{Access, Key};
use gearpair::core::{Inputs, Model, Outputs, ParamError, Params, SimError, Simulation};
use std::f64::consts::PI;
use std::sync::Arc;

/// The six acceleration responses of the paper's Tables 3-5: x, y and
/// angular accelerations of pinion and gear.
pub const CHANNELS: [Key; 6] = [Key::PinionAx, Key::PinionAy, Key::PinionAlpha, Key::GearAx, Key::GearAy, Key::GearAlpha];

/// The name of channel `k` (the FMU's output name).
pub fn channel(k: usize) -> &'static str {
    CHANNELS[k].name()
}

/// The unit of channel `k` as the report writes it ("m/s^2", "rad/s^2").
pub fn channel_unit(k: usize) -> String {
    pretty_unit(CHANNELS[k].var().unit)
}

/// A registry unit as prose writes it: "m/s2" as "m/s^2", "N.m" as "N m".
pub fn pretty_unit(u: &str) -> String {
    u.replace("s2", "s^2").replace('.', " ")
}

/// The six accelerations of `o`, in the order of [`CHANNELS`], through the
/// registry's accessors.
pub fn channels_of(o: &Outputs) -> [f64; 6] {
    CHANNELS.map(|k| match k.var().access {
        Access::Output(get) => get(o),
        _ => unreachable!("the channels are outputs"),
    })
}

/// How a realisation is run and sampled.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    /// Drive torque on the pinion T_in [N m].
    pub t_in: f64,
    /// Load torque on the gear T_load [N m]; NaN: [`balanced_load_torque`].
    pub t_load: f64,
    /// Start-up transient left out \[s\].
    pub t_discard: f64,
    /// Length of the record kept after the transient \[s\].
    pub t_record: f64,
    /// Output interval \[s\] (advance_to on this grid).
    pub dt_sample: f64,
    /// Welch segment length \[samples\], a power of two.
    pub nperseg: usize,
    /// Length of the time history kept for the figures \[s\].
    pub t_snippet: f64,
}

impl RunSpec {
    /// Sample rate \[Hz\].
    pub fn fs(&self) -> f64 {
        1.0 / self.dt_sample
    }

    /// Number of samples in the record.
    pub fn n_samples(&self) -> usize {
        (self.t_record / self.dt_sample).round() as usize
    }
}

/// The inputs of the study: T_in on the pinion and the load torque that
/// keeps the pair at its initial speed on average (balanced_load_torque).
pub fn study_inputs(p: &Params, t_in: f64) -> Result<Inputs, ParamError> {
    let t_load = balanced_load_torque(p, t_in, p.omega0)?;
    Ok(Inputs { t_in, t_load, omega_in: p.omega0 })
}

/// Mean pinion angular acceleration [rad/s^2] over `window` \[s\] after the
/// transient `t_discard` \[s\] with the inputs `u`: the least-squares slope
/// of omega_p sampled every `dt` \[s\]. Stops when `cancel` is set.
pub fn mean_spin_up(
    model: &Arc<Model>,
    seed: u32,
    u: Inputs,
    (t_discard, window, dt): (f64, f64, f64),
    cancel: &dyn Cancel,
) -> Result<f64, StudyError> {
    let mut sim = Simulation::new(Arc::clone(model), seed, 0.0, u);
    sim.equilibrium()?;
    cancel::advance(&mut sim, t_discard, cancel)?;
    let n = (window / dt).round() as usize;
    let (mut st, mut sw, mut stt, mut stw) = (0.0, 0.0, 0.0, 0.0);
    for i in 1..=n {
        let t = i as f64 * dt;
        cancel::advance(&mut sim, t_discard + t, cancel)?;
        let w = sim.outputs().pinion.omega;
        st += t;
        sw += w;
        stt += t * t;
        stw += t * w;
    }
    let nf = n as f64;
    Ok((nf * stw - st * sw) / (nf * stt - st * st))
}

/// The load torque [N m] that keeps the pair at its initial speed on average
/// in the dynamic run of `model` (realisation `seed`): [`balanced_load_torque`]
/// (quasi-static) corrected twice by dT_load = J_e alpha_p r_bg / r_bp, with
/// alpha_p from [`mean_spin_up`] over `window` \[s\] and J_e = I_p + I_g (r_bp / r_bg)^2
/// the inertia of the rigid rotation referred to the pinion. Returns (static, corrected).
/// Stops when `cancel` is set.
pub fn dynamic_load_torque(
    model: &Arc<Model>,
    seed: u32,
    t_in: f64,
    (t_discard, window, dt): (f64, f64, f64),
    cancel: &dyn Cancel,
) -> Result<(f64, f64), StudyError> {
    let p = &model.params;
    let t_static = balanced_load_torque(p, t_in, p.omega0)?;
    let ratio = model.geo.pinion.r_b / model.geo.gear.r_b;
    let j_e = p.pinion.inertia + p.gear.inertia * ratio * ratio;
    let mut t_load = t_static;
    for _ in 0..2 {
        let alpha = mean_spin_up(model, seed, Inputs { t_in, t_load, omega_in: p.omega0 }, (t_discard, window, dt), cancel)?;
        t_load += j_e * alpha / ratio;
    }
    Ok((t_static, t_load))
}

/// The time history kept from one realisation for the figures.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snippet {
    /// Time \[s\].
    pub t: Vec<f64>,
    /// The accelerations of [`CHANNELS`].
    pub acc: [Vec<f64>; 6],
    /// Pinion y displacement \[m\] and velocity [m/s].
    pub y_p: Vec<f64>,
    pub vy_p: Vec<f64>,
    /// Dynamic transmission error \[m\] and its rate [m/s].
    pub dte: Vec<f64>,
    pub dte_rate: Vec<f64>,
}

/// What one realisation gives.
#[derive(Clone, Debug)]
pub struct RunStats {
    /// Seed used.
    pub seed: u32,
    /// Standard deviation of each channel over the record, from the point
    /// samples (units of [`channel_unit`]).
    pub sigma: [f64; 6],
    /// Welch PSD of each channel, from the interval means of the accelerations.
    pub psd: Vec<Psd>,
    /// Mean and standard deviation of the mesh frequency over the record \[Hz\].
    pub f_mesh_mean: f64,
    pub f_mesh_std: f64,
    /// Largest |omega_p - omega_0| over the record [rad/s].
    pub omega_drift: f64,
    /// Non-periodic fraction of the pinion y displacement and of the DTE.
    pub np_y: f64,
    pub np_dte: f64,
    /// Fraction of samples with contact lost or on the back flank.
    pub contact_loss: f64,
    /// Time history for the figures.
    pub snippet: Snippet,
}

/// The inputs of a realisation: T_in and T_load of `spec`, the initial
/// speed of `p` (read only in the speed-driven mode).
pub fn run_inputs(p: &Params, spec: &RunSpec) -> Inputs {
    Inputs { t_in: spec.t_in, t_load: spec.t_load, omega_in: p.omega0 }
}

/// Runs realisation `seed` of `model` as `spec` says (its load torque resolved).
pub fn run_realisation(model: &Arc<Model>, seed: u32, spec: &RunSpec) -> Result<RunStats, StudyError> {
    run_realisation_until(model, seed, spec, &Never)
}

/// [`run_realisation`], stopped with [`StudyError::Cancelled`] when `cancel`
/// is set (polled every [`POLL_STEPS`] grid steps or so); bitwise the same
/// otherwise.
pub fn run_realisation_until(model: &Arc<Model>, seed: u32, spec: &RunSpec, cancel: &dyn Cancel) -> Result<RunStats, StudyError> {
    let p = &model.params;
    let mut sim = Simulation::new(Arc::clone(model), seed, 0.0, run_inputs(p, spec));
    sim.equilibrium()?;
    let t0 = spec.t_discard;
    cancel::advance(&mut sim, t0, cancel)?;
    let n = spec.n_samples();
    let poll_every = poll_every(p, spec);
    let mut rec = Record::new(p, spec, &sim.outputs());
    for i in 0..n {
        if i % poll_every == 0 {
            cancel::poll(cancel)?;
        }
        sim.advance_to(rec.time(i))?;
        rec.push(i, &sim.outputs());
    }
    rec.finish(seed)
}

/// Runs the realisations `seeds` of `model` as `spec` says, [`LANES`] at a
/// time in a [`SimBatch`] on `path`: the outcome of each, bitwise
/// [`run_realisation_until`]'s (a realisation that fails stops alone; when
/// `cancel` is set every one still running stops with
/// [`StudyError::Cancelled`]).
pub fn run_realisations_until(
    model: &Arc<Model>,
    seeds: &[u32],
    spec: &RunSpec,
    path: BatchPath,
    cancel: &dyn Cancel,
) -> Vec<Result<RunStats, StudyError>> {
    seeds.chunks(LANES).flat_map(|chunk| run_batch_until(model, chunk, spec, crate::lanes::for_batch(path, chunk.len()), cancel)).collect()
}

/// [`run_realisations_until`] of one batch (1 to [`LANES`] seeds).
fn run_batch_until(
    model: &Arc<Model>,
    seeds: &[u32],
    spec: &RunSpec,
    path: BatchPath,
    cancel: &dyn Cancel,
) -> Vec<Result<RunStats, StudyError>> {
    let p = &model.params;
    let u = run_inputs(p, spec);
    let sims: Vec<Simulation> = seeds.iter().map(|&s| Simulation::new(Arc::clone(model), s, 0.0, u)).collect();
    let mut failed: Vec<Option<StudyError>> = sims.iter().map(|s| s.equilibrium().err().map(StudyError::from)).collect();
    let mut batch = SimBatch::new(sims, path).expect("1 to LANES runs of one model");
    let fail = |failed: &mut Vec<Option<StudyError>>, got: [Result<(), SimError>; LANES]| {
        for (f, r) in failed.iter_mut().zip(got) {
            if let Err(e) = r {
                *f = Some(e.into());
            }
        }
    };
    let live = |failed: &Vec<Option<StudyError>>| -> [bool; LANES] { std::array::from_fn(|l| l < failed.len() && failed[l].is_none()) };
    let t0 = spec.t_discard;
    match cancel::advance_batch(&mut batch, t0, live(&failed), cancel) {
        Ok(got) => fail(&mut failed, got),
        Err(_) => return cancelled(failed),
    }
    let n = spec.n_samples();
    // A poll every POLL_STEPS grid steps of the batch's work, as a single run polls.
    let poll_every = (poll_every(p, spec) / seeds.len()).max(1);
    let mut recs: Vec<Record> = batch.lanes().iter().map(|s| Record::new(p, spec, &s.outputs())).collect();
    for i in 0..n {
        if failed.iter().all(Option::is_some) {
            break;
        }
        if i % poll_every == 0 && cancel::poll(cancel).is_err() {
            return cancelled(failed);
        }
        let got = batch.advance_lanes(recs[0].time(i), live(&failed));
        fail(&mut failed, got);
        for (l, s) in batch.lanes().iter().enumerate() {
            if failed[l].is_none() {
                recs[l].push(i, &s.outputs());
            }
        }
    }
    // A poll before each record's reduction (its spectra): the four of a
    // batch one after the other would otherwise keep a cancel waiting for
    // four reductions, where a single run keeps it waiting for one.
    let finish = |rec: Record, seed: u32| -> Result<RunStats, StudyError> {
        cancel::poll(cancel)?;
        rec.finish(seed)
    };
    recs.into_iter().zip(failed).zip(seeds).map(|((rec, f), &seed)| f.map_or_else(|| finish(rec, seed), Err)).collect()
}

/// The outcomes of a cancelled batch: its failures, and Cancelled for the rest.
fn cancelled(failed: Vec<Option<StudyError>>) -> Vec<Result<RunStats, StudyError>> {
    failed.into_iter().map(|f| Err(f.unwrap_or(StudyError::Cancelled))).collect()
}

/// Samples between two polls of a [`Cancel`] hook: about POLL_STEPS grid steps.
fn poll_every(p: &Params, spec: &RunSpec) -> usize {
    ((POLL_STEPS as f64 * p.h / spec.dt_sample) as usize).max(1)
}

/// The samples of one realisation as they come, reduced to its
/// [`RunStats`] at the end.
struct Record {
    t0: f64,
    dt: f64,
    z_p: f64,
    omega0: f64,
    n: usize,
    n_snip: usize,
    nperseg: usize,
    acc: [Vec<f64>; 6],
    acc_mean: [Vec<f64>; 6],
    v_prev: [f64; 6],
    y_p: Vec<f64>,
    dte: Vec<f64>,
    phase: Vec<f64>,
    f_mesh: Vec<f64>,
    snippet: Snippet,
    omega_drift: f64,
    lost: usize,
}

/// The speeds whose increments over an output interval give the interval
/// means of the accelerations.
fn speeds(o: &Outputs) -> [f64; 6] {
    [o.pinion.vx, o.pinion.vy, o.pinion.omega, o.gear.vx, o.gear.vy, o.gear.omega]
}

impl Record {
    /// An empty record; `start` the outputs at the end of the transient.
    fn new(p: &Params, spec: &RunSpec, start: &Outputs) -> Record {
        let n = spec.n_samples();
        let vec = || Vec::with_capacity(n);
        Record {
            t0: spec.t_discard,
            dt: spec.dt_sample,
            z_p: p.pinion.z as f64,
            omega0: p.omega0,
            n,
            n_snip: ((spec.t_snippet / spec.dt_sample).round() as usize).min(n),
            nperseg: spec.nperseg,
            acc: std::array::from_fn(|_| vec()),
            acc_mean: std::array::from_fn(|_| vec()),
            // Interval means of the accelerations for the spectra: (v_i - v_{i-1}) / dt,
            // exact averages over each output interval (a boxcar anti-alias filter,
            // |H(f)| = sinc(f dt), 0.997 at 4.4 kHz for dt = 10 us). The accelerations
            // jump where tooth pairs enter and leave, so point samples alias high
            // mesh harmonics onto a comb below the Nyquist frequency.
            v_prev: speeds(start),
            y_p: vec(),
            dte: vec(),
            phase: vec(),
            f_mesh: vec(),
            snippet: Snippet::default(),
            omega_drift: 0.0,
            lost: 0,
        }
    }

    /// Time of sample i on the sample grid, computed from the index (no
    /// accumulated round-off) \[s\].
    fn time(&self, i: usize) -> f64 {
        self.t0 + (i + 1) as f64 * self.dt
    }

    /// Adds sample i, the outputs `o` at [`Record::time`] (i).
    fn push(&mut self, i: usize, o: &Outputs) {
        let c = channels_of(o);
        let v = speeds(o);
        for k in 0..6 {
            self.acc[k].push(c[k]);
            self.acc_mean[k].push((v[k] - self.v_prev[k]) / self.dt);
        }
        self.v_prev = v;
        self.y_p.push(o.pinion.y);
        self.dte.push(o.mesh.dte);
        self.phase.push((self.z_p * o.pinion.theta).rem_euclid(2.0 * PI));
        self.f_mesh.push(o.f_mesh);
        self.omega_drift = self.omega_drift.max((o.pinion.omega - self.omega0).abs());
        if o.mesh.contact != 1 {
            self.lost += 1;
        }
        if i < self.n_snip {
            let t = self.time(i);
            let snippet = &mut self.snippet;
            snippet.t.push(t);
            for (a, &ck) in snippet.acc.iter_mut().zip(&c) {
                a.push(ck);
            }
            snippet.y_p.push(o.pinion.y);
            snippet.vy_p.push(o.pinion.vy);
            snippet.dte.push(o.mesh.dte);
            snippet.dte_rate.push(o.mesh.dte_rate);
        }
    }

    /// The statistics and spectra of the record of realisation `seed`.
    fn finish(self, seed: u32) -> Result<RunStats, StudyError> {
        let fs = 1.0 / self.dt;
        let mut psd = Vec::with_capacity(6);
        for a in &self.acc_mean {
            psd.push(welch(a, fs, self.nperseg).ok_or(StudyError::ShortRecord { samples: a.len(), nperseg: self.nperseg })?);
        }
        let sigma = std::array::from_fn(|k| std_dev(&self.acc[k]));
        Ok(RunStats {
            seed,
            sigma,
            psd,
            f_mesh_mean: crate::signal::mean(&self.f_mesh),
            f_mesh_std: std_dev(&self.f_mesh),
            omega_drift: self.omega_drift,
            np_y: non_periodic_fraction(&self.y_p, &self.phase, 256),
            np_dte: non_periodic_fraction(&self.dte, &self.phase, 256),
            contact_loss: self.lost as f64 / self.n as f64,
            snippet: self.snippet,
        })
    }
}
