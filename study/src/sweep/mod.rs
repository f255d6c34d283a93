//! `gearpair sweep`: a stepped speed sweep of the pair, as on a test rig.
//!
//! Each speed is held by the **speed-driven mode** (`drive.mode = 2`): the
//! input `omega_in` turns the far end of the input shaft (`shaft.k`,
//! `shaft.c`), and the gear carries the load torque that balances the drive
//! torque T_in less the friction loss at that speed
//! ([`balanced_load_torque`]), so the shaft delivers T_in on average. Why
//! not the speed-regulating load (`load.c`): its reference speed is a
//! parameter (`init.omega`) fixed when the model is built, so a directed
//! sweep could not move from one speed to the next within one run; the
//! speed-driven mode moves by its input alone, holds the mean speed exactly
//! (the shaft winds up instead of drifting) and is what the FMU's run-ups use.
//! The shaft adds a mode (the pair rotating against it) and stiffens the
//! pinion's rotation; [`linear::Modes::held`] gives the modes with it.
//!
//! Directions: `up` and `down` are directed sweeps: each speed starts from
//! the final state of the previous one, reached by a linear ramp of
//! `omega_in` over one settling time, then held for another before the
//! record, so the hysteresis of a mesh that loses contact shows. `both`
//! runs the two directions in parallel. `independent` starts every speed from
//! static equilibrium at that speed, and runs the speeds in parallel.
//!
//! Per speed: settle for the decay time of the slowest damped mode of the
//! held pair (to 1e-3, rounded up to 10 ms, as the study's transient), then
//! record a whole number of mesh cycles at every grid step ([`point`]).
//! Random cases run `realisations` times (seed = base + r) and give each
//! figure's mean with its 95 % confidence interval.
//!
//! The work falls into independent tasks ([`plan`]): each directed leg of
//! each realisation is one (its speeds depend on each other), each
//! independent speed of each realisation another. A task is a pure function
//! of its [`SweepTask`], which can travel as bytes ([`wire`]), so a
//! [`SweepRunner`] may run them anywhere (rayon's pool here, Dask workers
//! from Python); the results are aggregated in the plan's fixed order.

pub mod analysis;
pub mod choice;
pub mod linear;
pub mod plan;
pub mod point;
pub mod relief;
pub mod wire;

use crate::error::{SettingsError, Short};
use crate::iso::{Deviations, IsoResonance};
use crate::settings::{Naming, MAX_POINTS, MAX_RUN_STEPS, MAX_STEPS_PER_ADVANCE};
use crate::signal::Estimate;
pub use choice::{Direction, Leg, Spacing, UnknownChoice};
use gearpair::core::integrator::balanced_load_torque;
use gearpair::core::{DriveMode, ParamError, Params, SimError, T_IN_RATED};
use linear::Modes;
pub use plan::{LocalSweep, SweepPlan, SweepRunner, SweepTask, TaskResult};
use std::f64::consts::PI;
use std::time::Instant;

/// Fewest RK4 steps per mesh cycle: the mesh force's peak and the DTE's
/// line at 2 f_m need at least ten samples of each mesh cycle.
pub const MIN_STEPS_PER_MESH_CYCLE: f64 = 10.0;

/// rpm to rad/s.
pub fn rad_per_s(n_rpm: f64) -> f64 {
    n_rpm * 2.0 * PI / 60.0
}

/// Settings of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSpec {
    /// Lowest and highest pinion speed \[rpm\].
    pub from_rpm: f64,
    pub to_rpm: f64,
    /// Number of speeds.
    pub points: usize,
    pub spacing: Spacing,
    pub direction: Direction,
    /// Mesh cycles recorded per speed.
    pub cycles: usize,
    /// Settling time per speed, and the length of each ramp between speeds
    /// \[s\]; None: [`auto_settle`].
    pub settle: Option<f64>,
    /// Realisations of a random case (a deterministic one runs once).
    pub realisations: usize,
    /// Realisation r uses seed base_seed + r.
    pub base_seed: u32,
    /// Drive torque T_in [N m] (the static mesh force is T_in / r_bp).
    pub t_in: f64,
    /// Show a progress bar on stderr.
    pub progress: bool,
}

impl Default for SweepSpec {
    /// The defaults of `gearpair sweep` ([`SweepSettings::default`]) with
    /// the default parameters' seed (1) as the base seed.
    fn default() -> SweepSpec {
        let d = SweepSettings::default();
        SweepSpec {
            from_rpm: d.from_rpm,
            to_rpm: d.to_rpm,
            points: d.points,
            spacing: d.spacing,
            direction: d.direction,
            cycles: d.cycles,
            settle: d.settle,
            realisations: d.realisations,
            base_seed: d.seed.unwrap_or(1),
            t_in: d.t_in,
            progress: true,
        }
    }
}

impl SweepSpec {
    /// The speeds \[rpm\], ascending.
    pub fn speeds(&self) -> Vec<f64> {
        let (a, b) = (self.from_rpm, self.to_rpm);
        let last = (self.points - 1).max(1) as f64;
        (0..self.points)
            .map(|i| {
                let x = i as f64 / last;
                match self.spacing {
                    Spacing::Lin => a + (b - a) * x,
                    Spacing::Log => a * (b / a).powf(x),
                }
            })
            .collect()
    }
}

/// The base parameters of a sweep: the defaults, held by the speed-driven mode.
pub fn sweep_base_params() -> Params {
    Params { drive_mode: DriveMode::Speed, ..Params::default() }
}

crate::settings! {
    /// The settings of a sweep as a front end takes them (the flags of
    /// `gearpair sweep`, the keyword arguments of `gearpair.sweep`), before
    /// they are checked: one row per setting, its default the command
    /// line's (the paper's pair from 500 to 9000 rpm in 100 rpm steps, its
    /// mesh mode of 3722 Hz at 6767 rpm, both directions, 100 mesh cycles
    /// per speed, 8 realisations). [`SweepSpec::try_from`] checks them.
    pub struct SweepSettings, key SweepKey {
        /// Lowest pinion speed [rpm]
        from_rpm: f64 = 500.0, From, "--from", unit "rpm", allowed "> 0, finite, below to_rpm", unset "";
        /// Highest pinion speed [rpm]
        to_rpm: f64 = 9000.0, To, "--to",
            unit "rpm", allowed "finite, above from_rpm, at least 10 steps of solver.h per mesh cycle", unset "";
        /// Number of speeds from --from to --to
        points: usize = 86, Points, "--points", unit "", allowed "2 to 10000", unset "";
        /// Spacing of the speeds: lin or log
        spacing: Spacing = Spacing::Lin, Spacing, "--spacing", unit "", allowed "lin, log", unset "";
        /// up or down (each speed from the final state of the previous one), both (the two in parallel), or independent (each speed from static equilibrium, the speeds in parallel)
        direction: Direction = Direction::Both, Direction, "--direction", unit "", allowed "up, down, both, independent", unset "";
        /// Mesh cycles recorded per speed
        cycles: usize = 100, Cycles, "--cycles", unit "", allowed ">= 1, the record at from_rpm within 2^30 steps of solver.h", unset "";
        /// Settling time per speed, and length of the ramp between speeds [s] (default: the slowest damped mode of the held pair to 1e-3)
        settle: Option<f64> = None, Settle, "--settle",
            unit "s", allowed ">= 0, finite, within 2^30 steps of solver.h",
            unset "the settling time of the slowest damped mode of the held pair (to 1e-3), rounded up to 10 ms";
        /// Realisations of a random case (a deterministic case runs once)
        realisations: usize = 8, Realisations, "--realisations", unit "", allowed ">= 1, seed + realisations <= 2^31 - 1", unset "";
        /// Base seed: realisation r uses seed + r (default: the parameter `seed`)
        seed: Option<u32> = None, Seed, "--seed", unit "", allowed "seed + realisations <= 2^31 - 1", unset "the parameter `seed`";
        /// Drive torque on the pinion [N m]: the gear's load balances it at every speed
        t_in: f64 = T_IN_RATED, TIn, "--t-in", unit "N m", allowed "> 0, finite", unset "";
    }
}

/// Unchecked settings of a sweep, with the parameter `seed` (the base seed
/// unless `seed` is set), to be named in messages as `naming` says: what
/// [`SweepSpec::try_from`] checks.
#[derive(Clone, Debug, PartialEq)]
pub struct Unchecked {
    pub settings: SweepSettings,
    pub param_seed: u32,
    pub naming: Naming,
}

impl SweepSettings {
    /// The command line's defaults.
    pub fn defaults() -> SweepSettings {
        SweepSettings::default()
    }

    /// The sweep of these settings, each checked ([`SweepSpec::try_from`]).
    pub fn spec(&self, param_seed: u32, naming: Naming) -> Result<SweepSpec, SettingsError> {
        SweepSpec::try_from(Unchecked { settings: self.clone(), param_seed, naming })
    }
}

impl TryFrom<Unchecked> for SweepSpec {
    type Error = SettingsError;

    /// Checks every setting ([`SweepSpec::check`]) and makes the sweep's
    /// settings. The parameters are checked against them when the sweep runs.
    fn try_from(u: Unchecked) -> Result<SweepSpec, SettingsError> {
        let s = u.settings;
        let spec = SweepSpec {
            from_rpm: s.from_rpm,
            to_rpm: s.to_rpm,
            points: s.points,
            spacing: s.spacing,
            direction: s.direction,
            cycles: s.cycles,
            settle: s.settle,
            realisations: s.realisations,
            base_seed: s.seed.unwrap_or(u.param_seed),
            t_in: s.t_in,
            progress: true,
        };
        spec.check(u.naming)?;
        Ok(spec)
    }
}

impl SweepSpec {
    /// Checks the settings alone (the parameters are checked against them
    /// by [`plan::SweepPlan::new`]); a bad one is named as `naming` says.
    pub fn check(&self, naming: Naming) -> Result<(), SettingsError> {
        let name = |k: SweepKey| k.name(naming);
        for (k, value) in [(SweepKey::From, self.from_rpm), (SweepKey::To, self.to_rpm)] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(SettingsError::Speed { name: name(k), value });
            }
        }
        if self.from_rpm >= self.to_rpm {
            let (from, to, direction) = (name(SweepKey::From), name(SweepKey::To), name(SweepKey::Direction));
            return Err(SettingsError::Range { from, to, direction, from_rpm: self.from_rpm, to_rpm: self.to_rpm });
        }
        if self.points < 2 {
            return Err(SettingsError::Points { name: name(SweepKey::Points), value: self.points });
        }
        if self.points > MAX_POINTS {
            return Err(SettingsError::TooManyPoints { name: name(SweepKey::Points), value: self.points, max: MAX_POINTS });
        }
        if self.cycles == 0 {
            return Err(SettingsError::Cycles { name: name(SweepKey::Cycles), value: self.cycles });
        }
        if self.realisations == 0 {
            return Err(SettingsError::Realisations { name: name(SweepKey::Realisations), value: self.realisations });
        }
        if let Some(value) = self.settle.filter(|v| !(*v >= 0.0 && v.is_finite())) {
            return Err(SettingsError::Settle { name: name(SweepKey::Settle), value });
        }
        if !(self.t_in > 0.0 && self.t_in.is_finite()) {
            return Err(SettingsError::Torque { name: name(SweepKey::TIn), value: self.t_in });
        }
        if self.base_seed as u64 + self.realisations as u64 > i32::MAX as u64 {
            return Err(SettingsError::SeedRange { name: name(SweepKey::Seed), value: self.base_seed });
        }
        Ok(())
    }
}

/// Why a sweep cannot run or stopped. Everything but a failed run, a
/// runner that broke its contract and bytes that cannot be read is the
/// user's input (exit code 2 on the command line).
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error(transparent)]
    Param(#[from] ParamError),
    #[error(transparent)]
    Settings(#[from] SettingsError),
    #[error("drive.mode = 1: the sweep holds each speed through the speed-driven mode (drive.mode = 2); leave drive.mode at 2")]
    DriveMode,
    #[error("load.c = {0} N m s/rad: a speed-regulating load pulls every speed back to init.omega; the sweep holds the speed through the input shaft, so load.c must be 0")]
    LoadDamping(f64),
    #[error("solver.h = {h:e} s exceeds RK4's stability limit {limit:.3e} s for the highest mode of the held pair ({f_max:.0} Hz): choose solver.h below {limit:.3e} s")]
    StepUnstable { h: f64, limit: f64, f_max: f64 },
    #[error("at {rpm} rpm a mesh cycle lasts {period_us:.1} us, {steps:.1} steps of solver.h = {h:e} s; the sweep needs at least {min} steps per mesh cycle: sweep up to {max_rpm:.0} rpm, or choose solver.h <= {h_max:.3e} s", min = MIN_STEPS_PER_MESH_CYCLE)]
    MeshUnresolved { rpm: f64, period_us: f64, steps: f64, h: f64, max_rpm: f64, h_max: f64 },
    #[error("a settling time of {} s per speed is {} grid steps of solver.h = {h:e} s; at most {max} ({} s at this step) are taken in one advance: choose a shorter settling time", Short(*settle), Short(settle / h), Short(*max as f64 * h))]
    SettleTooLong { settle: f64, h: f64, max: u64 },
    #[error("{cycles} mesh cycles at {} rpm last {} s, {} grid steps of solver.h = {h:e} s; at most {max} ({} s at this step) are recorded per speed: record fewer mesh cycles", Short(*rpm), Short(*record), Short(record / h), Short(*max as f64 * h))]
    RecordTooLong { cycles: usize, rpm: f64, record: f64, h: f64, max: u64 },
    #[error("the {leg} sweep diverged at {rpm:.0} rpm ({source}): solver.h = {h:e} s is unstable there; choose a smaller solver.h or another range")]
    Diverged { leg: &'static str, rpm: f64, h: f64, source: SimError },
    #[error("the {leg} sweep stopped at {rpm:.0} rpm: {source}")]
    Sim { leg: &'static str, rpm: f64, source: SimError },
    #[error("a sweep runner returned {got} results for {asked} tasks")]
    RunnerCount { asked: usize, got: usize },
    #[error("a sweep runner returned, for task {task} ({leg}, seed {seed}, {speeds} speeds), a result of seed {got_seed} with {got_speeds} speeds")]
    RunnerMismatch { task: usize, leg: &'static str, seed: u32, speeds: usize, got_seed: u32, got_speeds: usize },
    /// A task failed where it ran (another process): its message, and
    /// whether it was the user's input.
    #[error("{message}")]
    Worker { message: String, user: bool },
    #[error(transparent)]
    Wire(#[from] crate::wire::WireError),
    /// Stopped by the caller's cancellation hook (crate::cancel).
    #[error("the sweep was cancelled")]
    Cancelled,
}

impl SweepError {
    /// True when the user's input is wrong (exit 2), false when a run failed (exit 1).
    pub fn is_user_error(&self) -> bool {
        match self {
            SweepError::Sim { .. }
            | SweepError::RunnerCount { .. }
            | SweepError::RunnerMismatch { .. }
            | SweepError::Wire(_)
            | SweepError::Cancelled => false,
            SweepError::Worker { user, .. } => *user,
            _ => true,
        }
    }
}

/// Checks the parameters against the settings and the model of the first
/// speed (the settings alone: [`SweepSpec::check`]).
fn check_params(spec: &SweepSpec, p: &Params, modes: &Modes) -> Result<(), SweepError> {
    if p.drive_mode != DriveMode::Speed {
        return Err(SweepError::DriveMode);
    }
    if p.c_load != 0.0 {
        return Err(SweepError::LoadDamping(p.c_load));
    }
    let settle = settle_of(spec, modes);
    if settle / p.h > MAX_STEPS_PER_ADVANCE as f64 {
        return Err(SweepError::SettleTooLong { settle, h: p.h, max: MAX_STEPS_PER_ADVANCE });
    }
    // The longest record: the cycles at the lowest speed.
    let record = spec.cycles as f64 * 60.0 / (p.pinion.z as f64 * spec.from_rpm);
    if record / p.h > MAX_RUN_STEPS as f64 {
        return Err(SweepError::RecordTooLong { cycles: spec.cycles, rpm: spec.from_rpm, record, h: p.h, max: MAX_RUN_STEPS });
    }
    if p.h > modes.rk4_limit() {
        return Err(SweepError::StepUnstable { h: p.h, limit: modes.rk4_limit(), f_max: modes.highest() });
    }
    let f_m = p.pinion.z as f64 * spec.to_rpm / 60.0;
    let steps = 1.0 / (f_m * p.h);
    if steps < MIN_STEPS_PER_MESH_CYCLE {
        let h_max = 1.0 / (f_m * MIN_STEPS_PER_MESH_CYCLE);
        let max_rpm = 60.0 / (p.pinion.z as f64 * MIN_STEPS_PER_MESH_CYCLE * p.h);
        return Err(SweepError::MeshUnresolved { rpm: spec.to_rpm, period_us: 1e6 / f_m, steps, h: p.h, max_rpm, h_max });
    }
    Ok(())
}

/// The settling time per speed \[s\]: the one `spec` sets, or [`auto_settle`].
pub fn settle_of(spec: &SweepSpec, held: &Modes) -> f64 {
    spec.settle.unwrap_or_else(|| auto_settle(held))
}

/// The settling time of a sweep's speeds: the slowest damped mode of the
/// held pair to 1e-3, rounded up to 10 ms \[s\].
pub fn auto_settle(modes: &Modes) -> f64 {
    (modes.settling_time() / 0.01).ceil() * 0.01
}

/// One speed of a curve: its figures over the realisations.
#[derive(Clone, Debug, PartialEq)]
pub struct PointResult {
    /// Pinion speed set \[rpm\].
    pub n_rpm: f64,
    /// Mesh frequency at that speed z_p n / 60 \[Hz\].
    pub f_mesh: f64,
    /// Each figure of [`point::METRICS`], in SI units: mean over the
    /// realisations with its 95 % confidence interval.
    pub est: Vec<Estimate>,
}

impl PointResult {
    /// Mean of figure `k` (an index into [`point::METRICS`]).
    pub fn mean(&self, k: usize) -> f64 {
        self.est[k].mean
    }
}

/// One curve: a leg's speeds in ascending order.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pub leg: Leg,
    pub points: Vec<PointResult>,
}

/// Everything a sweep gives.
#[derive(Clone, Debug)]
pub struct SweepResult {
    pub spec: SweepSpec,
    /// The parameters swept (init.omega is that of the first speed).
    pub params: Params,
    /// Settling time used per speed (and the length of each ramp) \[s\].
    pub settle: f64,
    /// ISO 6336-1's resonance speed and ranges at the drive torque.
    pub iso: IsoResonance,
    /// The deviations ISO's K_v is evaluated with.
    pub deviations: Deviations,
    /// Modes of the pair as the sweep holds it, and of the free pair (`info`).
    pub held: Modes,
    pub free: Modes,
    /// Seeds run (one for a deterministic case).
    pub seeds: Vec<u32>,
    pub deterministic: bool,
    pub curves: Vec<Curve>,
    /// RK4 grid steps taken, over every run.
    pub grid_steps: u64,
    /// Wall time \[s\].
    pub wall: f64,
}

impl SweepResult {
    pub fn curve(&self, leg: Leg) -> Option<&Curve> {
        self.curves.iter().find(|c| c.leg == leg)
    }
}

/// The load torque on the gear that balances `t_in` [N m] less the friction
/// loss at `n_rpm` ([`balanced_load_torque`] at that speed).
pub fn load_torque(p: &Params, t_in: f64, n_rpm: f64) -> Result<f64, ParamError> {
    balanced_load_torque(p, t_in, rad_per_s(n_rpm))
}

/// The parameters with the initial speed `n_rpm`.
fn at_speed(p: &Params, n_rpm: f64) -> Params {
    Params { omega0: rad_per_s(n_rpm), ..p.clone() }
}

/// Runs the sweep of `params` (held by the speed-driven mode) as `spec`
/// says, its tasks on rayon's pool here.
pub fn run_sweep(params: &Params, spec: &SweepSpec) -> Result<SweepResult, SweepError> {
    run_sweep_on(params, spec, &LocalSweep { progress: spec.progress, ..LocalSweep::default() })
}

/// [`run_sweep`] with its tasks run by `runner`: the plan and the
/// aggregation here, the tasks wherever the runner sends them; the result
/// does not depend on the runner.
pub fn run_sweep_on(params: &Params, spec: &SweepSpec, runner: &dyn SweepRunner) -> Result<SweepResult, SweepError> {
    let start = Instant::now();
    crate::lanes::path()?; // a bad GEARPAIR_SIMD refused before any work
    let plan = SweepPlan::new(params, spec)?;
    let results = runner.run(&plan.tasks())?;
    plan.finish(results, start)
}
