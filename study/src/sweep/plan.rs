//! A sweep as independent tasks: the plan (speeds, load torques, settling,
//! seeds, and the tasks in a fixed order), a task's run (a chain of speeds
//! of one realisation), the runners, and the aggregation of the tasks'
//! results, in the plan's order, into the curves.
//!
//! Each directed leg of each realisation is one task, since each of its
//! speeds starts from the final state of the one before; each independent
//! speed of each realisation is another (a chain of one speed). A task is a
//! pure function of its [`SweepTask`], so where it runs does not change its
//! result, and a runner that runs one twice (Dask after a worker died)
//! still returns one result per task, which the plan reads once.

use super::linear::Modes;
use super::point::{self, PointStats, N_METRICS};
use super::{at_speed, check_params, load_torque, rad_per_s, settle_of, Curve, Leg, PointResult, SweepError, SweepResult, SweepSpec};
use crate::cancel::{self, Cancel, Halt, Never};
use crate::iso::{Deviations, IsoResonance};
use crate::progress::Ordered;
use crate::settings::Naming;
use crate::signal::Estimate;
use gearpair::core::batch::{BatchPath, SimBatch, LANES};
use gearpair::core::{Inputs, Model, ParamError, ParamSet, Params, SimError, Simulation};
use rayon::prelude::*;
use std::sync::Arc;
use std::time::Instant;

/// One task of a sweep, complete in itself: realisation `params.seed` of
/// `leg` over `speeds` in the order visited. The first speed starts from
/// static equilibrium at that speed, each next one from the final state of
/// the one before, reached by a linear ramp of omega_in over one settling
/// time. An independent speed is a task of one speed.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepTask {
    /// The swept parameters with init.omega at the first speed, and the
    /// realisation's seed.
    pub params: ParamSet,
    pub leg: Leg,
    /// Speeds in the order visited \[rpm\], and the balanced load torque at each [N m].
    pub speeds: Vec<f64>,
    pub t_load: Vec<f64>,
    /// Drive torque T_in [N m].
    pub t_in: f64,
    /// Mesh cycles recorded per speed.
    pub cycles: usize,
    /// Grid steps of settling per speed (and of each ramp).
    pub settle_steps: u64,
    /// Static mesh force T_in / r_bp \[N\], the dynamic factor's reference.
    pub f_static: f64,
}

/// What a task gives.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskResult {
    /// The task's seed.
    pub seed: u32,
    /// The figures of each speed, in the order visited.
    pub points: Vec<PointStats>,
    /// RK4 grid steps taken.
    pub grid_steps: u64,
}

impl SweepTask {
    /// The task's model: its parameters at its first speed.
    pub fn model(&self) -> Result<Model, ParamError> {
        Model::new(&self.params.params)
    }

    /// Runs the task, its model built here.
    pub fn run(&self) -> Result<TaskResult, SweepError> {
        self.run_on(&Arc::new(self.model()?), &|| (), &Never)
    }

    /// Runs the task on `model` (the task's [`SweepTask::model`], maybe
    /// shared with other tasks); `on_speed` is called after each speed.
    /// Stops with [`SweepError::Cancelled`] when `cancel` is set (polled
    /// every [`cancel::POLL_STEPS`] grid steps); bitwise the same otherwise.
    pub fn run_on(&self, model: &Arc<Model>, on_speed: &(dyn Fn() + Sync), cancel: &dyn Cancel) -> Result<TaskResult, SweepError> {
        let mut sim = Simulation::new(Arc::clone(model), self.params.seed, 0.0, self.inputs(0, model.params.omega0));
        sim.equilibrium().map_err(|e| self.fail(0, model.params.h, e))?;
        let mut points = Vec::with_capacity(self.speeds.len());
        for j in 0..self.speeds.len() {
            if j > 0 {
                self.ramp(&mut sim, j, cancel)?;
            }
            points.push(self.measure(&mut sim, j, cancel)?);
            on_speed();
        }
        Ok(TaskResult { seed: self.params.seed, points, grid_steps: sim.state().k })
    }

    /// Whether `other` is this task but for its seed: another realisation
    /// of the same chain (the same parameters, leg, speeds and settings),
    /// which can run beside it in a [`SimBatch`].
    pub fn same_but_seed(&self, other: &SweepTask) -> bool {
        let SweepTask { params, leg, speeds, t_load, t_in, cycles, settle_steps, f_static } = self;
        params.params == other.params.params
            && *leg == other.leg
            && *speeds == other.speeds
            && *t_load == other.t_load
            && t_in.to_bits() == other.t_in.to_bits()
            && *cycles == other.cycles
            && *settle_steps == other.settle_steps
            && f_static.to_bits() == other.f_static.to_bits()
    }

    /// The inputs at visit j with the shaft's far end at `omega_in`.
    fn inputs(&self, j: usize, omega_in: f64) -> Inputs {
        Inputs { t_in: self.t_in, t_load: self.t_load[j], omega_in }
    }

    /// Ramps omega_in linearly from visit j - 1's speed to visit j's over
    /// one settling time, with visit j's load.
    fn ramp(&self, sim: &mut Simulation, j: usize, cancel: &dyn Cancel) -> Result<(), SweepError> {
        let h = sim.model().params.h;
        self.ramp_start(sim, j)?;
        let k = sim.state().k + self.settle_steps;
        cancel::advance(sim, k as f64 * h, cancel).map_err(|e| self.halt(j, h, e))?;
        self.ramp_end(sim, j)
    }

    /// Starts the ramp to visit j: omega_in from visit j - 1's speed on,
    /// rising to visit j's over one settling time.
    fn ramp_start(&self, sim: &mut Simulation, j: usize) -> Result<(), SweepError> {
        let h = sim.model().params.h;
        let (w0, w) = (rad_per_s(self.speeds[j - 1]), rad_per_s(self.speeds[j]));
        let du = Inputs { omega_in: (w - w0) / (self.settle_steps as f64 * h), ..Inputs::default() };
        sim.set_input_ramp(self.inputs(j, w0), du).map_err(|e| self.fail(j, h, e))
    }

    /// Ends the ramp to visit j: omega_in held at visit j's speed.
    fn ramp_end(&self, sim: &mut Simulation, j: usize) -> Result<(), SweepError> {
        let h = sim.model().params.h;
        sim.set_inputs(self.inputs(j, rad_per_s(self.speeds[j]))).map_err(|e| self.fail(j, h, e))
    }

    /// Settles and records visit j.
    fn measure(&self, sim: &mut Simulation, j: usize, cancel: &dyn Cancel) -> Result<PointStats, SweepError> {
        let h = sim.model().params.h;
        let k = sim.state().k + self.settle_steps;
        cancel::advance(sim, k as f64 * h, cancel).map_err(|e| self.halt(j, h, e))?;
        let steps = self.record_steps(sim.model(), j);
        point::record(sim, steps, self.f_static, cancel).map_err(|e| self.halt(j, h, e))
    }

    /// Grid steps of the record at visit j: the whole mesh cycles asked for.
    fn record_steps(&self, model: &Model, j: usize) -> u64 {
        let f_m = model.mesh_frequency(rad_per_s(self.speeds[j]));
        ((self.cycles as f64 / f_m / model.params.h).round() as u64).max(1)
    }

    fn halt(&self, j: usize, h: f64, e: Halt) -> SweepError {
        match e {
            Halt::Sim(e) => self.fail(j, h, e),
            Halt::Cancelled => SweepError::Cancelled,
        }
    }

    fn fail(&self, j: usize, h: f64, e: SimError) -> SweepError {
        let (leg, rpm) = (self.leg.name(), self.speeds[j]);
        match e {
            SimError::Diverged { .. } | SimError::NonFiniteOutputs { .. } => SweepError::Diverged { leg, rpm, h, source: e },
            _ => SweepError::Sim { leg, rpm, source: e },
        }
    }
}

/// Runs `tasks`, realisations of one chain ([`SweepTask::same_but_seed`]
/// of the first) on `model` (their [`SweepTask::model`]), [`LANES`] at a
/// time in a [`SimBatch`] on `path`: the outcome of each, bitwise its
/// [`SweepTask::run_on`]'s. A realisation that fails stops alone, with the
/// error its own run gives (its leg and speed); when `cancel` is set every
/// one still running stops with [`SweepError::Cancelled`]. `on_speed` is
/// called after each speed of each realisation. A lone realisation takes
/// the scalar path (it would leave the other lanes idle), and tasks that are
/// not one chain run one by one, each on its own model.
pub fn run_batch_on(
    tasks: &[&SweepTask],
    model: &Arc<Model>,
    path: BatchPath,
    on_speed: &(dyn Fn() + Sync),
    cancel: &dyn Cancel,
) -> Vec<Result<TaskResult, SweepError>> {
    let Some(chain) = tasks.first() else { return Vec::new() };
    if !tasks.iter().all(|t| t.same_but_seed(chain)) {
        let own = |t: &SweepTask| t.run_on(&Arc::new(t.model()?), on_speed, cancel);
        return tasks.iter().map(|t| own(t)).collect();
    }
    let mut out = Vec::with_capacity(tasks.len());
    for lanes in tasks.chunks(LANES) {
        match lanes {
            [t] => out.push(t.run_on(model, on_speed, cancel)),
            _ => out.extend(run_lanes(lanes, model, path, on_speed, cancel)),
        }
    }
    out
}

/// [`run_batch_on`] of 2 to [`LANES`] realisations of one chain.
fn run_lanes(
    tasks: &[&SweepTask],
    model: &Arc<Model>,
    path: BatchPath,
    on_speed: &(dyn Fn() + Sync),
    cancel: &dyn Cancel,
) -> Vec<Result<TaskResult, SweepError>> {
    let chain = tasks[0];
    let h = model.params.h;
    let sims: Vec<Simulation> =
        tasks.iter().map(|t| Simulation::new(Arc::clone(model), t.params.seed, 0.0, chain.inputs(0, model.params.omega0))).collect();
    let mut lanes = Lanes {
        chain,
        model,
        path,
        failed: sims.iter().map(|s| s.equilibrium().err().map(|e| chain.fail(0, h, e))).collect(),
        points: tasks.iter().map(|_| Vec::with_capacity(chain.speeds.len())).collect(),
        sims,
    };
    let done = (0..chain.speeds.len()).try_for_each(|j| {
        lanes.visit(j, cancel)?;
        lanes.failed.iter().filter(|f| f.is_none()).for_each(|_| on_speed());
        Ok::<(), Halt>(())
    });
    let Lanes { failed, points, sims, .. } = lanes;
    let mut out = Vec::with_capacity(tasks.len());
    for ((f, points), (t, sim)) in failed.into_iter().zip(points).zip(tasks.iter().zip(sims)) {
        out.push(match f {
            Some(e) => Err(e),
            None if done.is_err() => Err(SweepError::Cancelled),
            None => Ok(TaskResult { seed: t.params.seed, points, grid_steps: sim.state().k }),
        });
    }
    out
}

/// The realisations of one chain run side by side in the lanes of a
/// batch, as they go.
struct Lanes<'a> {
    /// The chain (the first task; the others differ in their seeds alone) and its model.
    chain: &'a SweepTask,
    model: &'a Arc<Model>,
    path: BatchPath,
    /// The run of each lane (a [`SimBatch`] while it advances).
    sims: Vec<Simulation>,
    /// The error where each lane failed, and the figures of each speed it ran.
    failed: Vec<Option<SweepError>>,
    points: Vec<Vec<PointStats>>,
}

impl Lanes<'_> {
    /// The lanes still running.
    fn live(&self) -> [bool; LANES] {
        std::array::from_fn(|l| self.failed.get(l).is_some_and(Option::is_none))
    }

    /// `f` of the runs as a batch (the runs move in and out, nothing is copied).
    fn batched<T>(&mut self, f: impl FnOnce(&mut SimBatch) -> T) -> T {
        let mut b = SimBatch::new(std::mem::take(&mut self.sims), self.path).expect("1 to LANES runs of one model");
        let out = f(&mut b);
        self.sims = b.into_lanes();
        out
    }

    /// Visit j of every lane still running, as [`SweepTask::run_on`] makes
    /// it (the ramp from the visit before, the settling, the record); a
    /// lane that fails is left behind with its error. Err: cancelled.
    fn visit(&mut self, j: usize, cancel: &dyn Cancel) -> Result<(), Halt> {
        let chain = self.chain;
        if j > 0 {
            self.each(|sim| chain.ramp_start(sim, j));
            self.advance(j, cancel)?;
            self.each(|sim| chain.ramp_end(sim, j));
        }
        self.advance(j, cancel)?;
        let (live, steps) = (self.live(), chain.record_steps(self.model, j));
        let got = self.batched(|b| point::record_batch(b, live, steps, chain.f_static, cancel))?;
        for (l, r) in got.into_iter().enumerate() {
            match r {
                Some(Ok(p)) => self.points[l].push(p),
                Some(Err(e)) => self.failed[l] = Some(chain.fail(j, self.model.params.h, e)),
                None => {}
            }
        }
        Ok(())
    }

    /// `f` of the run of each lane still running; a lane whose `f` fails
    /// is left behind with its error.
    fn each(&mut self, f: impl Fn(&mut Simulation) -> Result<(), SweepError>) {
        for (sim, failed) in self.sims.iter_mut().zip(&mut self.failed).filter(|(_, f)| f.is_none()) {
            *failed = f(sim).err();
        }
    }

    /// Advances every lane still running by one settling time (the chain's
    /// settling steps) at visit j, as [`cancel::advance`] advances a run.
    fn advance(&mut self, j: usize, cancel: &dyn Cancel) -> Result<(), Halt> {
        let live = self.live();
        let Some(first) = (0..LANES).find(|&l| live[l]) else { return Ok(()) };
        let h = self.model.params.h;
        let tau = (self.sims[first].state().k + self.chain.settle_steps) as f64 * h;
        let got = self.batched(|b| cancel::advance_batch(b, tau, live, cancel))?;
        for (l, r) in got.into_iter().enumerate() {
            if let Err(e) = r {
                self.failed[l] = Some(self.chain.fail(j, h, e));
            }
        }
        Ok(())
    }
}

/// Where the tasks of a sweep run: [`LocalSweep`] on this process's rayon
/// pool, or elsewhere (the Python package's Dask runner).
pub trait SweepRunner {
    /// The result of every task, in the order of `tasks`.
    fn run(&self, tasks: &[SweepTask]) -> Result<Vec<TaskResult>, SweepError>;
}

/// Runs the tasks in parallel on rayon's pool in this process, the
/// realisations of each chain side by side in the lanes of a batch
/// ([`batches`], [`run_batch_on`]); the tasks that start at the same speed
/// share one model.
#[derive(Clone, Copy, Default)]
pub struct LocalSweep<'a> {
    /// Show the command line's progress bar (speeds done) on stderr.
    pub progress: bool,
    /// Called with (tasks done, tasks) after each task; an error stops the sweep.
    pub after_task: Option<&'a (dyn Fn(usize, usize) -> Result<(), SweepError> + Sync)>,
    /// Called with (speeds done, speeds) after each speed of any task; an
    /// error stops the sweep at the task's next speed.
    pub after_speed: Option<&'a (dyn Fn(usize, usize) + Sync)>,
    /// The caller's cancellation hook (crate::cancel): when set, the tasks
    /// stop with [`SweepError::Cancelled`].
    pub cancel: Option<&'a dyn Cancel>,
}

impl SweepRunner for LocalSweep<'_> {
    fn run(&self, tasks: &[SweepTask]) -> Result<Vec<TaskResult>, SweepError> {
        let models = shared_models(tasks)?;
        let pb = crate::progress::bar(self.progress, "sweep", "speeds", tasks.iter().map(|t| t.speeds.len() as u64).sum());
        let done = Ordered::default();
        let speeds_done = Ordered::default();
        let speeds: usize = tasks.iter().map(|t| t.speeds.len()).sum();
        let on_speed = || {
            pb.inc(1);
            if let Some(f) = self.after_speed {
                speeds_done.tick(|n| f(n, speeds));
            }
        };
        let cancel = self.cancel.unwrap_or(&Never);
        let path = crate::lanes::path()?;
        let batches = batches(tasks, crate::study::lanes_per_batch(tasks.len()));
        let run = |batch: &Vec<usize>| -> Result<Vec<TaskResult>, SweepError> {
            let lanes: Vec<&SweepTask> = batch.iter().map(|&i| &tasks[i]).collect();
            let mut out = Vec::with_capacity(lanes.len());
            for r in run_batch_on(&lanes, &models[batch[0]], path, &on_speed, cancel) {
                out.push(r?);
                if let Some(after) = self.after_task {
                    done.tick(|n| after(n, tasks.len()))?;
                }
            }
            Ok(out)
        };
        let out = batches.par_iter().map(run).collect::<Result<Vec<_>, _>>().map(|got| in_task_order(tasks.len(), &batches, got));
        pb.finish();
        out
    }
}

/// The tasks grouped for [`run_batch_on`]: the indices of the realisations
/// of each chain ([`SweepTask::same_but_seed`]), in the order of `tasks`,
/// up to `lanes` (at most [`LANES`]) to a batch; every task in one batch,
/// the batches in the order of their first tasks.
pub fn batches(tasks: &[SweepTask], lanes: usize) -> Vec<Vec<usize>> {
    let lanes = lanes.clamp(1, LANES);
    let mut out: Vec<Vec<usize>> = Vec::new();
    // The batch still filling of each chain met so far.
    let mut open: Vec<usize> = Vec::new();
    for (i, t) in tasks.iter().enumerate() {
        match open.iter_mut().find(|b| tasks[out[**b][0]].same_but_seed(t)) {
            Some(b) if out[*b].len() < lanes => out[*b].push(i),
            Some(b) => {
                *b = out.len();
                out.push(vec![i]);
            }
            None => {
                open.push(out.len());
                out.push(vec![i]);
            }
        }
    }
    out
}

/// The results of the tasks of `batches`, each batch's in its order, in
/// the order of the tasks (`n` of them, each in one batch).
pub fn in_task_order<T>(n: usize, batches: &[Vec<usize>], results: Vec<Vec<T>>) -> Vec<T> {
    let mut slots: Vec<Option<T>> = (0..n).map(|_| None).collect();
    for (b, got) in batches.iter().zip(results) {
        for (&i, r) in b.iter().zip(got) {
            slots[i] = Some(r);
        }
    }
    slots.into_iter().flatten().collect()
}

/// The model of each task, built once per distinct parameter set.
fn shared_models(tasks: &[SweepTask]) -> Result<Vec<Arc<Model>>, SweepError> {
    let mut built: Vec<(&Params, Arc<Model>)> = Vec::new();
    let mut out = Vec::with_capacity(tasks.len());
    for t in tasks {
        let model = match built.iter().find(|(p, _)| **p == t.params.params) {
            Some((_, m)) => Arc::clone(m),
            None => {
                let m = Arc::new(t.model()?);
                built.push((&t.params.params, Arc::clone(&m)));
                m
            }
        };
        out.push(model);
    }
    Ok(out)
}

/// One task's place in the sweep: its leg, the indices of the speeds it
/// visits in order, its seed.
struct Visit {
    leg: Leg,
    speeds: Vec<usize>,
    seed: u32,
}

/// Everything a sweep needs before its tasks run, checked.
#[derive(Clone, Debug)]
pub struct SweepPlan {
    pub spec: SweepSpec,
    /// The parameters swept, as given.
    pub params: Params,
    /// The model at the first speed (ISO's figures and the modes are its).
    pub base: Arc<Model>,
    /// Modes of the pair as the sweep holds it.
    pub held: Modes,
    /// Settling time per speed (and the length of each ramp) \[s\].
    pub settle: f64,
    /// Speeds, ascending \[rpm\], and the balanced load torque at each [N m].
    pub speeds: Vec<f64>,
    pub t_load: Vec<f64>,
    /// Seeds run (one for a deterministic case).
    pub seeds: Vec<u32>,
    pub deterministic: bool,
}

impl SweepPlan {
    /// The plan of the sweep of `params` (held by the speed-driven mode) as
    /// `spec` says: the settings, then the parameters against them, checked.
    pub fn new(params: &Params, spec: &SweepSpec) -> Result<SweepPlan, SweepError> {
        spec.check(Naming::Flag)?;
        let base = Arc::new(Model::new(&at_speed(params, spec.from_rpm))?);
        let held = Modes::held(&base);
        check_params(spec, params, &held)?;
        let speeds = spec.speeds();
        let t_load = speeds.iter().map(|&n| load_torque(params, spec.t_in, n)).collect::<Result<Vec<_>, _>>()?;
        let deterministic = params.is_deterministic();
        Ok(SweepPlan {
            spec: spec.clone(),
            params: params.clone(),
            settle: settle_of(spec, &held),
            seeds: (0..if deterministic { 1 } else { spec.realisations }).map(|r| spec.base_seed + r as u32).collect(),
            deterministic,
            base,
            held,
            speeds,
            t_load,
        })
    }

    /// Every task's place, in the fixed order of [`SweepPlan::tasks`].
    fn visits(&self) -> Vec<Visit> {
        let n = self.speeds.len();
        let mut out = Vec::new();
        for leg in self.spec.direction.legs() {
            let chains: Vec<Vec<usize>> = match leg {
                Leg::Up => vec![(0..n).collect()],
                Leg::Down => vec![(0..n).rev().collect()],
                Leg::Independent => (0..n).map(|i| vec![i]).collect(),
            };
            for speeds in chains {
                out.extend(self.seeds.iter().map(|&seed| Visit { leg, speeds: speeds.clone(), seed }));
            }
        }
        out
    }

    /// Every task of the sweep, in the order their results are read: each
    /// directed leg's realisations (leg by leg, seed by seed), or each
    /// independent speed's (speed by speed, seed by seed).
    pub fn tasks(&self) -> Vec<SweepTask> {
        let settle_steps = (self.settle / self.params.h).ceil() as u64;
        let f_static = self.spec.t_in / self.base.geo.pinion.r_b;
        self.visits()
            .into_iter()
            .map(|v| SweepTask {
                params: ParamSet { params: at_speed(&self.params, self.speeds[v.speeds[0]]), seed: v.seed },
                leg: v.leg,
                speeds: v.speeds.iter().map(|&i| self.speeds[i]).collect(),
                t_load: v.speeds.iter().map(|&i| self.t_load[i]).collect(),
                t_in: self.spec.t_in,
                cycles: self.spec.cycles,
                settle_steps,
                f_static,
            })
            .collect()
    }

    /// The sweep from the results of [`SweepPlan::tasks`], in that order;
    /// `start` is when the sweep started (for its wall time).
    pub fn finish(self, results: Vec<TaskResult>, start: Instant) -> Result<SweepResult, SweepError> {
        let visits = self.visits();
        if results.len() != visits.len() {
            return Err(SweepError::RunnerCount { asked: visits.len(), got: results.len() });
        }
        for (task, (v, r)) in visits.iter().zip(&results).enumerate() {
            if r.seed != v.seed || r.points.len() != v.speeds.len() {
                let (leg, seed, speeds) = (v.leg.name(), v.seed, v.speeds.len());
                return Err(SweepError::RunnerMismatch { task, leg, seed, speeds, got_seed: r.seed, got_speeds: r.points.len() });
            }
        }
        let curves = self.spec.direction.legs().into_iter().map(|leg| self.curve(leg, &visits, &results)).collect();
        Ok(SweepResult {
            iso: IsoResonance::new(&self.base, self.spec.t_in),
            deviations: Deviations::of_model(&self.params),
            free: Modes::free(&self.base),
            params: self.base.params.clone(),
            grid_steps: results.iter().map(|r| r.grid_steps).sum(),
            curves,
            spec: self.spec,
            settle: self.settle,
            held: self.held,
            seeds: self.seeds,
            deterministic: self.deterministic,
            wall: start.elapsed().as_secs_f64(),
        })
    }

    /// The curve of `leg`: at each speed, each figure's mean and CI over
    /// the realisations, taken in the tasks' order.
    fn curve(&self, leg: Leg, visits: &[Visit], results: &[TaskResult]) -> Curve {
        let mut stats: Vec<Vec<PointStats>> = vec![Vec::new(); self.speeds.len()];
        for (v, r) in visits.iter().zip(results).filter(|(v, _)| v.leg == leg) {
            for (&i, s) in v.speeds.iter().zip(&r.points) {
                stats[i].push(*s);
            }
        }
        let single = self.seeds.len() == 1;
        let z_p = self.params.pinion.z as f64;
        let points = self
            .speeds
            .iter()
            .zip(&stats)
            .map(|(&n, s)| {
                let est =
                    (0..N_METRICS).map(|k| Estimate::from_samples(&s.iter().map(|p| p.values()[k]).collect::<Vec<_>>(), single)).collect();
                PointResult { n_rpm: n, f_mesh: z_p * n / 60.0, est }
            })
            .collect();
        Curve { leg, points }
    }
}
