//! What one speed of a sweep measures: the outputs at every grid step of a
//! record of whole mesh cycles, reduced on the fly (no storage, no
//! allocation in the loop) to the figures of [`PointStats`].

use crate::cancel::{self, Cancel, Halt, POLL_STEPS};
use crate::run::channels_of;
use gearpair::core::batch::{SimBatch, LANES};
use gearpair::core::{Outputs, SimError, Simulation};

/// The figures of one speed. Lengths in m, accelerations in m/s^2 and
/// rad/s^2, speeds in rad/s, shares and factors dimensionless.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointStats {
    /// RMS of the DTE fluctuation about its mean \[m\].
    pub dte_rms: f64,
    /// Peak-to-peak of the DTE \[m\].
    pub dte_pp: f64,
    /// Dynamic factor: largest total normal mesh force over the static
    /// F_0 = T_in / r_bp [-].
    pub kv_peak: f64,
    /// Its RMS counterpart sqrt(mean F^2) / F_0 [-].
    pub kv_rms: f64,
    /// RMS about the mean of each acceleration of [`crate::run::CHANNELS`].
    pub acc_rms: [f64; 6],
    /// Share of the samples with the contact lost (no pair in contact) [-].
    pub contact_loss: f64,
    /// Share of the samples with back-flank contact [-].
    pub back_flank: f64,
    /// Amplitude of the DTE's line at the mesh frequency f_m and at 2 f_m \[m\],
    /// from the projection on the mesh phase z_p theta_p.
    pub line_1: f64,
    pub line_2: f64,
    /// Mean pinion speed over the record [rad/s].
    pub omega_mean: f64,
    /// Mean drive torque on the pinion (the input shaft's) [N m].
    pub drive_torque: f64,
}

impl PointStats {
    /// The figures as a flat list, in the order of [`METRICS`].
    pub fn values(&self) -> [f64; N_METRICS] {
        let a = &self.acc_rms;
        [
            self.dte_rms,
            self.dte_pp,
            self.kv_peak,
            self.kv_rms,
            a[0],
            a[1],
            a[2],
            a[3],
            a[4],
            a[5],
            self.contact_loss,
            self.back_flank,
            self.line_1,
            self.line_2,
            self.omega_mean,
            self.drive_torque,
        ]
    }
}

impl PointStats {
    /// The figures from [`PointStats::values`]'s list.
    pub fn from_values(v: [f64; N_METRICS]) -> PointStats {
        let [dte_rms, dte_pp, kv_peak, kv_rms, a0, a1, a2, a3, a4, a5, contact_loss, back_flank, line_1, line_2, omega_mean, drive_torque] =
            v;
        PointStats {
            dte_rms,
            dte_pp,
            kv_peak,
            kv_rms,
            acc_rms: [a0, a1, a2, a3, a4, a5],
            contact_loss,
            back_flank,
            line_1,
            line_2,
            omega_mean,
            drive_torque,
        }
    }
}

/// Number of figures per speed.
pub const N_METRICS: usize = 16;

/// A figure of [`PointStats`]: column name (for the CSV), unit, scale from SI
/// to that unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metric {
    pub name: &'static str,
    pub unit: &'static str,
    pub scale: f64,
}

const fn metric(name: &'static str, unit: &'static str, scale: f64) -> Metric {
    Metric { name, unit, scale }
}

/// The figures in the order of [`PointStats::values`].
pub const METRICS: [Metric; N_METRICS] = [
    metric("dte_rms", "um", 1e6),
    metric("dte_pp", "um", 1e6),
    metric("kv_peak", "", 1.0),
    metric("kv_rms", "", 1.0),
    metric("pinion_ax_rms", "m/s^2", 1.0),
    metric("pinion_ay_rms", "m/s^2", 1.0),
    metric("pinion_alpha_rms", "rad/s^2", 1.0),
    metric("gear_ax_rms", "m/s^2", 1.0),
    metric("gear_ay_rms", "m/s^2", 1.0),
    metric("gear_alpha_rms", "rad/s^2", 1.0),
    metric("contact_loss", "", 1.0),
    metric("back_flank", "", 1.0),
    metric("line_fm", "um", 1e6),
    metric("line_2fm", "um", 1e6),
    metric("speed", "rpm", 60.0 / (2.0 * std::f64::consts::PI)),
    metric("drive_torque", "N m", 1.0),
];

/// Indices into [`METRICS`].
pub const DTE_RMS: usize = 0;
pub const KV_PEAK: usize = 2;
pub const KV_RMS: usize = 3;
pub const CONTACT_LOSS: usize = 10;
pub const BACK_FLANK: usize = 11;
pub const LINE_1: usize = 12;
pub const LINE_2: usize = 13;

/// Running sums of one signal about a reference value (the first sample),
/// so that the variance of a small fluctuation on a large mean keeps its digits.
#[derive(Clone, Copy, Debug, Default)]
struct Moments {
    reference: f64,
    sum: f64,
    sum_sq: f64,
    min: f64,
    max: f64,
}

impl Moments {
    fn push(&mut self, n: usize, x: f64) {
        if n == 0 {
            *self = Moments { reference: x, min: x, max: x, ..Moments::default() };
        }
        let d = x - self.reference;
        self.sum += d;
        self.sum_sq += d * d;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
    }

    fn mean(&self, n: f64) -> f64 {
        self.reference + self.sum / n
    }

    /// Population standard deviation about the mean.
    fn std(&self, n: f64) -> f64 {
        let m = self.sum / n;
        (self.sum_sq / n - m * m).max(0.0).sqrt()
    }
}

/// The running reduction of a record.
#[derive(Clone, Copy, Debug, Default)]
struct Accumulator {
    n: usize,
    dte: Moments,
    force: Moments,
    acc: [Moments; 6],
    omega: Moments,
    drive: Moments,
    lost: usize,
    back: usize,
    /// sum of x e^{-i k phi} for k = 1, 2 (re, im), and of e^{-i k phi}.
    proj: [[f64; 2]; 2],
    basis: [[f64; 2]; 2],
}

impl Accumulator {
    fn push(&mut self, o: &Outputs, z_p: f64) {
        let n = self.n;
        let x = o.mesh.dte;
        self.dte.push(n, x);
        self.force.push(n, o.mesh.force);
        for (m, c) in self.acc.iter_mut().zip(channels_of(o)) {
            m.push(n, c);
        }
        self.omega.push(n, o.pinion.omega);
        self.drive.push(n, o.mesh.drive_torque);
        self.lost += (o.mesh.contact == 0) as usize;
        self.back += (o.mesh.contact == -1) as usize;
        let (s1, c1) = (z_p * o.pinion.theta).sin_cos();
        let (s2, c2) = (2.0 * s1 * c1, c1 * c1 - s1 * s1);
        for (k, (s, c)) in [(s1, c1), (s2, c2)].into_iter().enumerate() {
            self.proj[k][0] += x * c;
            self.proj[k][1] -= x * s;
            self.basis[k][0] += c;
            self.basis[k][1] -= s;
        }
        self.n += 1;
    }

    fn finish(&self, f_static: f64) -> PointStats {
        let n = self.n as f64;
        let dte_mean = self.dte.mean(n);
        // Amplitude of the line k: 2/N |sum (x - mean) e^{-i k phi}|.
        let line = |k: usize| {
            let re = self.proj[k][0] - dte_mean * self.basis[k][0];
            let im = self.proj[k][1] - dte_mean * self.basis[k][1];
            2.0 / n * re.hypot(im)
        };
        let f_mean = self.force.mean(n);
        let f_std = self.force.std(n);
        let force_rms = (f_mean * f_mean + f_std * f_std).sqrt();
        PointStats {
            dte_rms: self.dte.std(n),
            dte_pp: self.dte.max - self.dte.min,
            kv_peak: self.force.max / f_static,
            kv_rms: force_rms / f_static,
            acc_rms: std::array::from_fn(|k| self.acc[k].std(n)),
            contact_loss: self.lost as f64 / n,
            back_flank: self.back as f64 / n,
            line_1: line(0),
            line_2: line(1),
            omega_mean: self.omega.mean(n),
            drive_torque: self.drive.mean(n),
        }
    }
}

/// Records `steps` grid steps of `sim` from its current grid point, the
/// outputs after each, and reduces them; `f_static` is the static mesh
/// force T_in / r_bp \[N\]. Err: the run diverged (the simulation keeps the
/// state before the failing step). `cancel` is polled every [`POLL_STEPS`] steps.
pub fn record(sim: &mut Simulation, steps: u64, f_static: f64, cancel: &dyn Cancel) -> Result<PointStats, Halt> {
    let h = sim.model().params.h;
    let z_p = sim.model().params.pinion.z as f64;
    let k0 = sim.state().k;
    let mut acc = Accumulator::default();
    for j in 1..=steps {
        if j % POLL_STEPS == 0 {
            cancel::poll(cancel)?;
        }
        sim.advance_to((k0 + j) as f64 * h)?;
        acc.push(&sim.outputs(), z_p);
    }
    Ok(acc.finish(f_static))
}

/// [`record`] of the lanes of `b` where `live` is true, advanced together
/// one grid step at a time from their common grid index, with one
/// reduction per lane: each lane's figures bitwise its [`record`]'s, or
/// the error of the step where it failed (that lane stops there, the
/// others go on); None for the lanes not recorded. `cancel` is polled
/// about every [`POLL_STEPS`] grid steps of the batch's work.
pub fn record_batch(
    b: &mut SimBatch,
    live: [bool; LANES],
    steps: u64,
    f_static: f64,
    cancel: &dyn Cancel,
) -> Result<[Option<Result<PointStats, SimError>>; LANES], Halt> {
    let mut out: [Option<Result<PointStats, SimError>>; LANES] = std::array::from_fn(|_| None);
    let mut live: [bool; LANES] = std::array::from_fn(|l| live[l] && l < b.lanes().len());
    let Some(first) = (0..LANES).find(|&l| live[l]) else {
        return Ok(out);
    };
    let sim = &b.lanes()[first];
    let (h, z_p, k0) = (sim.model().params.h, sim.model().params.pinion.z as f64, sim.state().k);
    let poll_every = (POLL_STEPS / live.iter().filter(|&&l| l).count() as u64).max(1);
    let mut acc = [Accumulator::default(); LANES];
    for j in 1..=steps {
        if j % poll_every == 0 {
            cancel::poll(cancel)?;
        }
        for (l, r) in b.advance_lanes((k0 + j) as f64 * h, live).into_iter().enumerate() {
            if !live[l] {
                continue;
            }
            match r {
                Ok(()) => acc[l].push(&b.lanes()[l].outputs(), z_p),
                Err(e) => {
                    live[l] = false;
                    out[l] = Some(Err(e));
                }
            }
        }
        if !live.contains(&true) {
            break;
        }
    }
    for l in (0..LANES).filter(|&l| live[l]) {
        out[l] = Some(Ok(acc[l].finish(f_static)));
    }
    Ok(out)
}
