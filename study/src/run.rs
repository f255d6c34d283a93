//! One realisation of one case: a run of the physics core from static
//! equilibrium, the start-up transient dropped, outputs sampled on a fixed
//! grid, reduced to the statistics and spectra the study needs.

use crate::cancel::{self, Cancel, Never, POLL_STEPS};
use crate::signal::{non_periodic_fraction, std_dev, welch, Psd};
use crate::StudyError;
use gearpair::core::integrator::balanced_load_torque;
use gearpair::core::registry::{Access, Key};
use gearpair::core::{Inputs, Model, Outputs, ParamError, Params, Simulation};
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
    /// Start-up transient left out [s].
    pub t_discard: f64,
    /// Length of the record kept after the transient [s].
    pub t_record: f64,
    /// Output interval [s] (advance_to on this grid).
    pub dt_sample: f64,
    /// Welch segment length [samples], a power of two.
    pub nperseg: usize,
    /// Length of the time history kept for the figures [s].
    pub t_snippet: f64,
}

impl RunSpec {
    /// Sample rate [Hz].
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

/// Mean pinion angular acceleration [rad/s^2] over `window` [s] after the
/// transient `t_discard` [s] with the inputs `u`: the least-squares slope
/// of omega_p sampled every `dt` [s]. Stops when `cancel` is set.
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
/// alpha_p from [`mean_spin_up`] over `window` [s] and J_e = I_p + I_g (r_bp / r_bg)^2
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
    /// Time [s].
    pub t: Vec<f64>,
    /// The accelerations of [`CHANNELS`].
    pub acc: [Vec<f64>; 6],
    /// Pinion y displacement [m] and velocity [m/s].
    pub y_p: Vec<f64>,
    pub vy_p: Vec<f64>,
    /// Dynamic transmission error [m] and its rate [m/s].
    pub dte: Vec<f64>,
    pub dte_rate: Vec<f64>,
}

/// What one realisation gives.
#[derive(Clone, Debug)]
pub struct RunStats {
    /// Seed used.
    pub seed: u32,
    /// Standard deviation of each channel over the record, from the point
    /// samples (units of [`CHANNEL_UNITS`]).
    pub sigma: [f64; 6],
    /// Welch PSD of each channel, from the interval means of the accelerations.
    pub psd: Vec<Psd>,
    /// Mean and standard deviation of the mesh frequency over the record [Hz].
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
    let z_p = p.pinion.z as f64;
    let mut sim = Simulation::new(Arc::clone(model), seed, 0.0, run_inputs(p, spec));
    sim.equilibrium()?;
    let t0 = spec.t_discard;
    cancel::advance(&mut sim, t0, cancel)?;
    let n = spec.n_samples();
    // Samples between two polls of `cancel`: about POLL_STEPS grid steps.
    let poll_every = ((POLL_STEPS as f64 * p.h / spec.dt_sample) as usize).max(1);
    let n_snip = ((spec.t_snippet / spec.dt_sample).round() as usize).min(n);
    let mut acc: [Vec<f64>; 6] = Default::default();
    for a in &mut acc {
        a.reserve(n);
    }
    let (mut y_p, mut dte, mut phase, mut f_mesh) =
        (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    let mut snippet = Snippet::default();
    let mut omega_drift: f64 = 0.0;
    let mut lost = 0usize;
    // Interval means of the accelerations for the spectra: (v_i - v_{i-1}) / dt,
    // exact averages over each output interval (a boxcar anti-alias filter,
    // |H(f)| = sinc(f dt), 0.997 at 4.4 kHz for dt = 10 us). The accelerations
    // jump where tooth pairs enter and leave, so point samples alias high
    // mesh harmonics onto a comb below the Nyquist frequency.
    let speeds = |o: &Outputs| [o.pinion.vx, o.pinion.vy, o.pinion.omega, o.gear.vx, o.gear.vy, o.gear.omega];
    let mut v_prev = speeds(&sim.outputs());
    let mut acc_mean: [Vec<f64>; 6] = Default::default();
    for a in &mut acc_mean {
        a.reserve(n);
    }
    for i in 0..n {
        // Time on the sample grid, computed from the index (no accumulated round-off).
        let t = t0 + (i + 1) as f64 * spec.dt_sample;
        if i % poll_every == 0 {
            cancel::poll(cancel)?;
        }
        sim.advance_to(t)?;
        let o = sim.outputs();
        let c = channels_of(&o);
        let v = speeds(&o);
        for k in 0..6 {
            acc[k].push(c[k]);
            acc_mean[k].push((v[k] - v_prev[k]) / spec.dt_sample);
        }
        v_prev = v;
        let rate = o.mesh.dte_rate;
        y_p.push(o.pinion.y);
        dte.push(o.mesh.dte);
        phase.push((z_p * o.pinion.theta).rem_euclid(2.0 * PI));
        f_mesh.push(o.f_mesh);
        omega_drift = omega_drift.max((o.pinion.omega - p.omega0).abs());
        if o.mesh.contact != 1 {
            lost += 1;
        }
        if i < n_snip {
            snippet.t.push(t);
            for (a, &ck) in snippet.acc.iter_mut().zip(&c) {
                a.push(ck);
            }
            snippet.y_p.push(o.pinion.y);
            snippet.vy_p.push(o.pinion.vy);
            snippet.dte.push(o.mesh.dte);
            snippet.dte_rate.push(rate);
        }
    }
    let fs = spec.fs();
    let mut psd = Vec::with_capacity(6);
    for a in &acc_mean {
        psd.push(welch(a, fs, spec.nperseg).ok_or(StudyError::ShortRecord { samples: a.len(), nperseg: spec.nperseg })?);
    }
    let mut sigma = [0.0; 6];
    for k in 0..6 {
        sigma[k] = std_dev(&acc[k]);
    }
    Ok(RunStats {
        seed,
        sigma,
        psd,
        f_mesh_mean: crate::signal::mean(&f_mesh),
        f_mesh_std: std_dev(&f_mesh),
        omega_drift,
        np_y: non_periodic_fraction(&y_p, &phase, 256),
        np_dte: non_periodic_fraction(&dte, &phase, 256),
        contact_loss: lost as f64 / n as f64,
        snippet,
    })
}
