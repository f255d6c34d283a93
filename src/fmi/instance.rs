//! One FMU instance: the FMI 2.0 or FMI 3.0 Co-Simulation state machine
//! over a [`Simulation`]. The C boundary ([`super::boundary`]) has already
//! checked the instance pointer, its interface and the call's allowed
//! states when a method here runs; each method returns its status or an
//! [`FmiError`], which the boundary sends down the one error path
//! ([`Instance::fail`]). Both interfaces share every method; what differs
//! is named by [`Interface`] (the stepping state, type names, the token).
//! FMI 3.0's intermediate update is in [`super::intermediate`].
//!
//! What an instance holds is listed once, in [`Settings`] (what the host
//! set) and the run's [`SimState`]: an FMU state ([`Snapshot`]) is the two,
//! fmi2Reset goes back to [`Settings::instantiated`], and the serialized
//! state ([`super::state_bytes`]) writes the two.

use super::callback::{Cs3, Ium};
use super::error::{FmiError, IntermediateWhy};
use super::log::{Cat, Logger};
use super::machine::{Interface, Mask, ModelState};
use super::snapshot::{Settings, Snapshot};
use super::table::{self, FmiType, Table, TIME_NAME, TIME_VR};
use super::types::Status;
use crate::core::integrator::{check_state, physical_range, GridEnd, GRID_TOL, MAX_STEPS_PER_ADVANCE};
use crate::core::registry::{Access, Causality, Var};
use crate::core::{Inputs, Model, Outputs, ParamSet, Params, SimState, Simulation};
use std::ffi::c_void;
use std::path::PathBuf;
use std::sync::Arc;

/// The tolerance of communication points \[s\]: [`GRID_TOL`] of the step
/// solver.h, whatever the time. A point within it of the FMU's time is that
/// time, and a step's end within it of a grid point is that grid point.
pub fn time_tol(params: &Params) -> f64 {
    GRID_TOL * params.h
}

/// The spacing of doubles at `t` \[s\]: ulp(|t|).
fn spacing(t: f64) -> f64 {
    let a = t.abs();
    f64::from_bits(a.to_bits() + 1) - a
}

/// Checks that times around `t` \[s\] can be told apart to the tolerance
/// `tol` \[s\] in double precision (for times below some 2e8 s at the default
/// step).
fn resolvable(what: &'static str, t: f64, tol: f64) -> Result<(), FmiError> {
    if !t.is_finite() {
        return Err(FmiError::TimeNotFinite { what, t });
    }
    let ulp = spacing(t);
    if ulp > 0.5 * tol {
        return Err(FmiError::TimeUnresolvable { what, t, ulp, tol });
    }
    Ok(())
}

/// The instance's run: built once the settings are complete (Initialization
/// Mode), dropped when they change before initialization ends.
// One per instance, built once and stepped in place: boxing the run would
// only add an indirection to every DoStep.
#[allow(clippy::large_enum_variant)]
enum Run {
    /// No run of the current settings. `cache` is the model of the last run,
    /// reused while the parameters are the same (a pure function of them).
    Unbuilt { cache: Option<Arc<Model>> },
    /// The run of the current settings and its outputs at the current time.
    Ready { sim: Simulation, out: Outputs },
}

/// What a value reference names in an interface.
#[derive(Clone, Copy)]
enum Target {
    /// A variable of the registry.
    Var(&'static Var),
    /// FMI 3.0's independent variable `time`: the FMU's time.
    Time,
}

pub struct Instance {
    /// [`Instance::MAGIC`] while the instance lives (see [`super::boundary::instance`]).
    pub(crate) magic: u64,
    pub log: Logger,
    pub resource_dir: Option<PathBuf>,
    /// The interface that made the instance (fixed for its life).
    pub iface: Interface,
    /// FMI 3.0: the host's intermediate-update callback and its requests.
    pub cs3: Cs3,
    /// While the intermediate-update callback runs: what the call allows.
    pub(crate) ium: Option<Ium>,
    /// The variable table (start values, GUID, token): the instance's own,
    /// freed with it, so that the library keeps no heap memory of its own.
    table: Table,
    s: Settings,
    /// The run of the settings, once built.
    run: Run,
    /// The FMU states handed out and not yet freed; fmi2FreeInstance frees
    /// the rest. The host's fmi2FMUstate is the address of one of them.
    // Boxed so that the address a host holds stays put while the Vec grows.
    #[allow(clippy::vec_box)]
    states: Vec<Box<Snapshot>>,
}

impl Instance {
    pub(crate) const MAGIC: u64 = 0x4750_494e_5354_414e; // "GPINSTAN"

    /// A just-instantiated instance of interface `iface` with its `table`.
    pub fn new(iface: Interface, log: Logger, resource_dir: Option<PathBuf>, cs3: Cs3, table: Table) -> Instance {
        Instance {
            magic: Instance::MAGIC,
            log,
            resource_dir,
            iface,
            cs3,
            ium: None,
            s: Settings::instantiated(&table),
            table,
            run: Run::Unbuilt { cache: None },
            states: Vec::new(),
        }
    }

    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0) of this FMU.
    pub fn guid(&self) -> &str {
        self.table.token_for(self.iface)
    }

    pub fn state(&self) -> ModelState {
        self.s.state
    }

    /// Marks the instance as freed (fmi2FreeInstance, before the memory goes).
    pub fn invalidate(&mut self) {
        self.magic = 0;
    }

    /// THE error path: logs `func: message` with the error's status. An
    /// error (fmi2Error) moves the instance to Error, from which fmi2Reset,
    /// fmi2FreeInstance, the getters and fmi2SetFMUstate work (a Fatal
    /// instance stays Fatal); a warning or a status the slave cannot give
    /// (fmi2Discard) leaves the instance as it is.
    pub fn fail(&mut self, func: &str, e: &FmiError) -> Status {
        let status = e.status();
        let cat = match status {
            Status::Discard => Cat::Discard,
            Status::Warning => Cat::Warning,
            _ => Cat::Error,
        };
        self.log.log(cat, status, &format!("{func}: {e}"));
        if status == Status::Error && self.s.state != ModelState::Fatal {
            self.s.state = ModelState::Error;
        }
        status
    }

    /// After a panic: logs and moves the instance to Fatal, where only
    /// fmi2FreeInstance is allowed.
    pub fn fatal(&mut self, func: &str, msg: &str) -> Status {
        self.s.state = ModelState::Fatal;
        self.log.log(Cat::Fatal, Status::Fatal, &format!("{func}: internal error, the instance is unusable: {msg}"));
        Status::Fatal
    }

    pub fn event(&self, msg: impl FnOnce() -> String) {
        if self.log.enabled(Cat::Events) {
            self.log.log(Cat::Events, Status::OK, &msg());
        }
    }

    /// The state machine's check of a call (made by the C boundary): a
    /// function of the instance's interface, allowed in its state.
    #[inline(always)]
    pub fn check_call(&self, iface: Interface, allowed: Mask) -> Result<(), FmiError> {
        if iface != self.iface {
            return Err(FmiError::WrongInterface { made_by: self.iface, called: iface });
        }
        if allowed.allows(self.s.state) {
            Ok(())
        } else {
            Err(FmiError::IllegalCall { state: self.s.state, allowed })
        }
    }

    /// Moves the instance to state `s` (the FMI 3.0 modes without a method here).
    pub(crate) fn set_state(&mut self, s: ModelState) {
        self.s.state = s;
    }

    /// The FMU's time \[s\]: the start time plus the run's time since the start.
    pub(crate) fn time(&self) -> f64 {
        match &self.run {
            Run::Ready { sim, .. } => sim.start_time() + sim.time(),
            Run::Unbuilt { .. } => self.s.start_time,
        }
    }

    /// The run and its outputs; an error before the run is built (which
    /// the state masks keep from the calls that step).
    pub(crate) fn ready(&self) -> Result<(&Simulation, &Outputs), FmiError> {
        match &self.run {
            Run::Ready { sim, out } => Ok((sim, out)),
            Run::Unbuilt { .. } => Err(FmiError::NoRun),
        }
    }

    /// [`Instance::ready`] for changing the run.
    pub(crate) fn ready_mut(&mut self) -> Result<(&mut Simulation, &mut Outputs), FmiError> {
        match &mut self.run {
            Run::Ready { sim, out } => Ok((sim, out)),
            Run::Unbuilt { .. } => Err(FmiError::NoRun),
        }
    }

    /// The run of an instance that is stepping.
    pub(crate) fn sim_mut(&mut self) -> Result<&mut Simulation, FmiError> {
        self.ready_mut().map(|(sim, _)| sim)
    }

    /// Drops the run (the settings changed); its model stays as the cache.
    fn unbuild(&mut self) {
        if let Run::Ready { sim, .. } = &self.run {
            self.run = Run::Unbuilt { cache: Some(Arc::clone(sim.model())) };
        }
    }

    /// A run for `params` from `t0` with `inputs`, reusing the current or
    /// cached model when its parameters are the same.
    fn new_run(&self, params: &ParamSet, t0: f64, inputs: Inputs) -> Result<Simulation, crate::core::ParamError> {
        let current = match &self.run {
            Run::Ready { sim, .. } => Some(sim.model()),
            Run::Unbuilt { cache } => cache.as_ref(),
        };
        let model = match current {
            Some(m) if m.params == params.params => Arc::clone(m),
            _ => Arc::new(Model::new(&params.params)?),
        };
        Ok(Simulation::new(model, params.seed, t0, inputs))
    }

    /// Builds the run from the parameters and inputs if they changed: static
    /// equilibrium at the start time, outputs computed.
    fn ensure_sim(&mut self) -> Result<(&mut Simulation, &mut Outputs), FmiError> {
        if let Run::Unbuilt { .. } = self.run {
            self.build()?;
        }
        self.ready_mut()
    }

    /// Builds the run of the settings ([`Instance::ensure_sim`]).
    fn build(&mut self) -> Result<(), FmiError> {
        let tol = time_tol(&self.s.params.params);
        resolvable("startTime", self.s.start_time, tol)?;
        if let Some(stop) = self.s.stop_time {
            resolvable("stopTime", stop, tol)?;
        }
        let mut sim = self.new_run(&self.s.params, self.s.start_time, self.s.inputs).map_err(FmiError::InvalidParameters)?;
        if self.s.du != Inputs::default() {
            sim.set_input_ramp(self.s.inputs, self.s.du)?;
        }
        let out = sim.outputs();
        if !out.is_finite() {
            return Err(FmiError::InitialNotFinite(format!("{out:?}")));
        }
        if let Err(e) = sim.equilibrium() {
            // The run goes on from Newton's last iterate, as the host may want
            // (a start out of equilibrium is a transient, not a wrong result).
            self.log.log(Cat::Warning, Status::Warning, &format!("{e}; the run starts from Newton's last iterate"));
        }
        self.run = Run::Ready { sim, out };
        Ok(())
    }

    // ---- life cycle ---------------------------------------------------

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Result<Status, FmiError> {
        if !start.is_finite() {
            return Err(FmiError::StartTime(start));
        }
        if let Some(t) = stop {
            if !t.is_finite() || t < start {
                return Err(FmiError::StopTime { start, stop: t });
            }
        }
        let tol = time_tol(&self.s.params.params);
        resolvable("startTime", start, tol)?;
        if let Some(t) = stop {
            resolvable("stopTime", t, tol)?;
        }
        self.s.start_time = start;
        self.s.stop_time = stop;
        self.unbuild();
        let h = self.s.params.params.h;
        self.event(|| {
            format!(
                "setup: startTime {start} s, stopTime {}{}",
                stop.map_or("undefined".to_string(), |t| format!("{t} s")),
                tolerance.map_or(String::new(), |t| format!(", tolerance {t} ignored (fixed-step RK4, solver.h = {h} s)"))
            )
        });
        Ok(Status::OK)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<Status, FmiError> {
        self.ensure_sim()?;
        self.s.state = ModelState::InitializationMode;
        Ok(Status::OK)
    }

    /// Leaves Initialization Mode once the initial state is checked: one
    /// outside the physical range of the divergence check (an absurd
    /// torque's static equilibrium) is refused, and the instance keeps no
    /// run of it.
    pub fn exit_initialization_mode(&mut self) -> Result<Status, FmiError> {
        let (sim, out) = self.ensure_sim()?;
        let w = out.pinion.omega;
        if let Err(e) = physical_range(sim.model(), sim.state_now()) {
            self.unbuild();
            return Err(FmiError::InitialOutOfRange(e));
        }
        self.s.state = self.iface.stepping();
        let t = self.time();
        self.event(|| format!("initialized at t = {t} s, static equilibrium at pinion speed {w} rad/s"));
        Ok(Status::OK)
    }

    pub fn terminate(&mut self) -> Result<Status, FmiError> {
        self.s.state = ModelState::Terminated;
        let t = self.time();
        self.event(|| format!("terminated at t = {t} s"));
        Ok(Status::OK)
    }

    /// Back to exactly the just-instantiated instance (same name, logger and
    /// loggingOn). The run's model stays as a cache (a pure function of the
    /// parameters, reused if they are equal).
    pub fn reset(&mut self) -> Result<Status, FmiError> {
        self.s = Settings::instantiated(&self.table);
        self.unbuild();
        self.log.reset();
        self.event(|| "reset: back to the just-instantiated instance".to_string());
        Ok(Status::OK)
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<Status, FmiError> {
        self.log.set(on, categories)?;
        Ok(Status::OK)
    }

    // ---- values -------------------------------------------------------

    /// The variable `vr` of type `asked` in this instance's interface; FMI
    /// 3.0's `time` is [`Target::Time`].
    fn lookup(&self, vr: u32, asked: FmiType) -> Result<Target, FmiError> {
        if vr == TIME_VR && self.iface == Interface::Fmi3 {
            return match asked {
                FmiType::Float64 => Ok(Target::Time),
                _ => Err(FmiError::WrongType { vr, name: TIME_NAME, is: FmiType::Float64, asked }),
            };
        }
        let v = table::var(vr).ok_or(FmiError::UnknownVr(vr))?;
        let is = FmiType::of_in(v.kind, self.iface);
        if is != asked {
            return Err(FmiError::WrongType { vr, name: v.name, is, asked });
        }
        Ok(Target::Var(v))
    }

    /// Inside the intermediate-update callback: whether the host may read `vr`.
    fn check_intermediate_get(&self, vr: u32, name: &'static str) -> Result<(), FmiError> {
        let Some(ium) = &self.ium else { return Ok(()) };
        let why = if !ium.get_allowed {
            IntermediateWhy::GetNotAllowed
        } else if !self.cs3.requires(vr) {
            IntermediateWhy::NotRequired
        } else {
            return Ok(());
        };
        Err(FmiError::Intermediate { vr, name, why })
    }

    /// The current inputs (after initialization: the ramp at the current time).
    pub(crate) fn current_inputs(&self) -> Inputs {
        match &self.run {
            Run::Ready { sim, .. } => sim.inputs().at(sim.time()),
            Run::Unbuilt { .. } => self.s.inputs,
        }
    }

    /// Reads values of type `asked` into `put(i, value)`; Integer and
    /// Boolean values travel as whole f64.
    pub fn get_values(&mut self, asked: FmiType, vrs: &[u32], mut put: impl FnMut(usize, f64)) -> Result<Status, FmiError> {
        if self.s.state == ModelState::InitializationMode {
            self.ensure_sim()?;
        }
        for (i, &vr) in vrs.iter().enumerate() {
            let v = match self.lookup(vr, asked)? {
                Target::Time => {
                    self.check_intermediate_get(vr, TIME_NAME)?;
                    put(i, self.time());
                    continue;
                }
                Target::Var(v) => v,
            };
            self.check_intermediate_get(vr, v.name)?;
            let x = match v.access {
                Access::Param { get, .. } => get(&self.s.params),
                Access::Input { get, .. } => get(&self.current_inputs()),
                Access::Output(get) => match &self.run {
                    Run::Ready { out, .. } => get(out),
                    Run::Unbuilt { .. } => return Err(FmiError::NotInitialized { vr, name: v.name }),
                },
            };
            put(i, x);
        }
        Ok(Status::OK)
    }

    /// The variable a setter names: FMI 3.0's `time` cannot be set.
    fn settable(&self, vr: u32, asked: FmiType) -> Result<&'static Var, FmiError> {
        match self.lookup(vr, asked)? {
            Target::Time => Err(FmiError::Independent { vr, name: TIME_NAME }),
            Target::Var(v) => Ok(v),
        }
    }

    /// Sets values of type `asked`: all or nothing. Inside the
    /// intermediate-update callback the values are the inputs the host
    /// gives for the requested time ([`Instance::set_intermediate`]).
    pub fn set_values(&mut self, asked: FmiType, vrs: &[u32], get: impl Fn(usize) -> f64) -> Result<Status, FmiError> {
        if self.ium.is_some() {
            return self.set_intermediate(asked, vrs, get);
        }
        let stepping = self.s.state.is_stepping();
        let mut params = self.s.params.clone();
        let mut u = self.current_inputs();
        let (mut params_changed, mut inputs_changed) = (false, false);
        for (i, &vr) in vrs.iter().enumerate() {
            let v = self.settable(vr, asked)?;
            let x = get(i);
            match (v.causality, v.access) {
                (Causality::Parameter, _) if stepping => {
                    return Err(FmiError::FixedParameter { vr, name: v.name, fmi: self.iface.prefix() })
                }
                (Causality::Parameter, _) => {
                    v.set_param(&mut params, x)?;
                    params_changed = true;
                }
                (Causality::Input, Access::Input { set, .. }) => {
                    if !x.is_finite() {
                        return Err(FmiError::InputNotFinite { vr, name: v.name, value: x });
                    }
                    set(&mut u, x);
                    inputs_changed = true;
                }
                _ => return Err(FmiError::NotSettable { vr, name: v.name }),
            }
        }
        if params_changed {
            self.s.params = params;
            self.unbuild();
        }
        if inputs_changed {
            if stepping {
                // FMI 3.0 has no input derivatives: a set input holds its value.
                let keep_slopes = self.iface == Interface::Fmi2;
                let (sim, out) = self.ready_mut()?;
                let du = if keep_slopes { sim.inputs().du } else { Inputs::default() };
                sim.set_input_ramp(u, du)?;
                *out = sim.outputs();
            } else {
                self.s.inputs = u;
                self.unbuild();
            }
        }
        Ok(Status::OK)
    }

    /// Inside the intermediate-update callback with inputs requested: the
    /// host's inputs at the requested time, kept as the sample the next
    /// internal step ends at. All or nothing.
    fn set_intermediate(&mut self, asked: FmiType, vrs: &[u32], get: impl Fn(usize) -> f64) -> Result<Status, FmiError> {
        let Some(ium) = self.ium else { return Ok(Status::OK) };
        let mut target = ium.target;
        for (i, &vr) in vrs.iter().enumerate() {
            let v = self.settable(vr, asked)?;
            let why = match v.access {
                _ if !ium.set_requested => Some(IntermediateWhy::SetNotRequested),
                Access::Input { .. } if !self.cs3.requires(vr) => Some(IntermediateWhy::NotRequired),
                Access::Input { .. } => None,
                _ => Some(IntermediateWhy::NotAnInput),
            };
            if let Some(why) = why {
                return Err(FmiError::Intermediate { vr, name: v.name, why });
            }
            let x = get(i);
            if !x.is_finite() {
                return Err(FmiError::InputNotFinite { vr, name: v.name, value: x });
            }
            if let Access::Input { set, .. } = v.access {
                set(&mut target, x);
            }
        }
        self.ium = Some(Ium { target, ..ium });
        Ok(Status::OK)
    }

    /// fmi2GetRealOutputDerivatives, fmi3GetOutputDerivatives: the exact
    /// first derivatives of outputs at the current time
    /// ([`crate::core::registry::Var::derivative`]); any other output or
    /// order is an error naming the variable.
    pub fn output_derivatives(
        &self,
        asked: FmiType,
        vrs: &[u32],
        orders: &[i32],
        mut put: impl FnMut(usize, f64),
    ) -> Result<Status, FmiError> {
        for (i, (&vr, &order)) in vrs.iter().zip(orders).enumerate() {
            let Target::Var(v) = self.lookup(vr, asked)? else {
                return Err(FmiError::NotAnOutput { vr, name: TIME_NAME });
            };
            let Access::Output(_) = v.access else {
                return Err(FmiError::NotAnOutput { vr, name: v.name });
            };
            let Run::Ready { out, .. } = &self.run else {
                return Err(FmiError::NotInitialized { vr, name: v.name });
            };
            self.check_intermediate_get(vr, v.name)?;
            if order != 1 {
                return Err(FmiError::OutputDerivativeOrder { vr, name: v.name, order });
            }
            let d = v.derivative.ok_or(FmiError::NoDerivative { vr, name: v.name })?;
            put(i, d(out));
        }
        Ok(Status::OK)
    }

    /// fmi2SetRealInputDerivatives: order 1 only; the ramp starts now.
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Result<Status, FmiError> {
        let stepping = self.s.state.is_stepping();
        let mut du = match &self.run {
            Run::Ready { sim, .. } if stepping => sim.inputs().du,
            _ => self.s.du,
        };
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            let v = self.settable(vr, FmiType::Real)?;
            let Access::Input { set, .. } = v.access else {
                return Err(FmiError::NotAnInput { vr, name: v.name });
            };
            if order != 1 {
                return Err(FmiError::DerivativeOrder { name: v.name, order });
            }
            if !value.is_finite() {
                return Err(FmiError::DerivativeNotFinite { name: v.name, value });
            }
            set(&mut du, value);
        }
        if stepping {
            let sim = self.sim_mut()?;
            let u = sim.inputs().at(sim.time());
            sim.set_input_ramp(u, du)?;
        } else {
            self.s.du = du;
            self.unbuild();
        }
        Ok(Status::OK)
    }

    // ---- stepping -----------------------------------------------------

    /// Checks a step of length `h` from the host's `t_c`, which must match
    /// the FMU's time within [`time_tol`], and returns where it ends
    /// ([`Instance::step_end`]; None: a step of no length). The work is
    /// bounded (`MAX_STEPS_PER_ADVANCE`), the end resolvable and not past the
    /// stop time, the inputs finite up to it.
    pub(crate) fn plan_step(&self, t_c: f64, h: f64) -> Result<Option<GridEnd>, FmiError> {
        let tol = time_tol(&self.s.params.params);
        let t = self.time();
        if !t_c.is_finite() || (t_c - t).abs() > tol {
            return Err(FmiError::CommunicationPoint { given: t_c, time: t, tol });
        }
        if !h.is_finite() || h <= 0.0 {
            return Err(FmiError::StepSize(h));
        }
        let (sim, _) = self.ready()?;
        let Some(end) = Self::step_end(sim, t_c, h) else { return Ok(None) };
        let steps = end.k.saturating_sub(sim.grid_index());
        if steps > MAX_STEPS_PER_ADVANCE {
            let fmi = self.iface.prefix();
            return Err(FmiError::StepTooLong { size: h, steps, max: MAX_STEPS_PER_ADVANCE, h: sim.model().params.h, fmi });
        }
        let target = sim.start_time() + end.tau;
        resolvable("the step's end", target, tol)?;
        if let Some(stop) = self.s.stop_time {
            if target > stop + tol {
                return Err(FmiError::PastStopTime { from: t, to: target, stop });
            }
        }
        let ramp = sim.inputs();
        if !ramp.at(end.tau).is_finite() {
            return Err(FmiError::InputsNotFinite { at: target, u: ramp.at(end.tau) });
        }
        Ok(Some(end))
    }

    /// Where the step of length `h` from the host's `t_c` ends: at the
    /// host's end t_c + h (as a time since the start: the FMU's time plus h
    /// plus the host's offset t_c - time, so that no offset survives the
    /// step), or at the grid point within [`time_tol`] of it when that grid
    /// point is after the FMU's time. None when that end is not after the
    /// FMU's time beyond rounding (4 ulps): a step of no length.
    fn step_end(sim: &Simulation, t_c: f64, h: f64) -> Option<GridEnd> {
        let (now, grid_h) = (sim.time(), sim.model().params.h);
        let t = sim.start_time() + now;
        let ahead = h + (t_c - t);
        let rounding = 4.0 * spacing(t.abs().max(now.abs()).max((t_c + h).abs()));
        if ahead <= rounding {
            return None;
        }
        let tau = (now + h) + (t_c - t);
        let snapped = GridEnd::snapped(tau, grid_h);
        let end = if snapped.on_grid && snapped.tau <= now { GridEnd::exact(tau, grid_h) } else { snapped };
        (end.tau > now).then_some(end)
    }

    /// fmi2DoStep, and fmi3DoStep without an intermediate-update callback:
    /// the step from the host's `t_c` by `h` to its end ([`Instance::plan_step`]);
    /// a step of no length changes nothing. A refused or failed step changes nothing.
    pub fn do_step(&mut self, t_c: f64, h: f64) -> Result<Status, FmiError> {
        if let Some(end) = self.plan_step(t_c, h)? {
            self.advance_to(end)?;
        }
        Ok(Status::OK)
    }

    /// Advances the run to `end` with the outputs there; on an error the
    /// run and the outputs stay as they were.
    pub(crate) fn advance_to(&mut self, end: GridEnd) -> Result<(), FmiError> {
        let (sim, out) = self.ready_mut()?;
        sim.advance_to_end_outputs(end, out)?;
        Ok(())
    }

    /// The run and the outputs, to go back to when a step fails.
    pub(crate) fn checkpoint(&self) -> Result<(SimState, Outputs), FmiError> {
        self.ready().map(|(sim, out)| (sim.state(), *out))
    }

    /// Goes back to a [`Instance::checkpoint`].
    pub(crate) fn rollback(&mut self, cp: (SimState, Outputs)) {
        if let Run::Ready { sim, out } = &mut self.run {
            sim.restore(cp.0);
            *out = cp.1;
        }
    }

    pub fn last_successful_time(&self) -> f64 {
        self.time()
    }

    // ---- FMU state ----------------------------------------------------

    /// The current state as an FMU state. Before initialization ends the
    /// run is a cache of the settings: one that setting the state would
    /// refuse (outside the physical range, which fmi2ExitInitializationMode
    /// refuses too) is left out, so that every FMU state handed out restores.
    pub fn snapshot(&self) -> Snapshot {
        let run = match &self.run {
            Run::Ready { sim, .. } if check_state(sim.model(), &sim.state()).is_ok() => Some(sim.state()),
            _ => None,
        };
        Snapshot::new(self.s.clone(), run)
    }

    /// Checks `snap` as a state of this FMU: its settings (times) and its
    /// run against the model of its parameters (grid index and time,
    /// physical range). Returns the run built from it.
    fn run_of(&self, snap: &Snapshot) -> Result<Option<Simulation>, FmiError> {
        let s = &snap.settings;
        let tol = time_tol(&s.params.params);
        if let Some(stop) = s.stop_time {
            if stop.is_nan() || stop < s.start_time {
                return Err(FmiError::StopTime { start: s.start_time, stop });
            }
        }
        let Some(run) = snap.run else { return Ok(None) };
        resolvable("the FMU state's start time", s.start_time, tol)?;
        let mut sim = self.new_run(&s.params, run.t0, run.inputs.u).map_err(FmiError::StateParameters)?;
        if run.t0 != s.start_time {
            return Err(FmiError::StateTimes { t0: run.t0, start: s.start_time });
        }
        check_state(sim.model(), &run)?;
        resolvable("the FMU state's time", run.t0 + run.t, tol)?;
        sim.restore(run);
        Ok(Some(sim))
    }

    /// Makes `snap` the current state once it is checked ([`Instance::run_of`]).
    /// On an error nothing changes.
    pub fn restore(&mut self, snap: &Snapshot) -> Result<Status, FmiError> {
        let sim = self.run_of(snap)?;
        self.s = snap.settings.clone();
        match sim {
            Some(sim) => self.run = Run::Ready { out: sim.outputs(), sim },
            None => self.unbuild(),
        }
        let (st, t) = (self.s.state, self.time());
        self.event(|| format!("FMU state restored: {st:?} at t = {t} s"));
        Ok(Status::OK)
    }

    /// Checks a deserialized state as [`Instance::restore`] would.
    pub fn check_snapshot(&self, snap: &Snapshot) -> Result<(), FmiError> {
        self.run_of(snap).map(|_| ())
    }

    // ---- FMU states handed to the host ----------------------------------

    /// The FMU state behind the host's pointer, if it is one of this instance's.
    pub fn fmu_state(&mut self, p: *const Snapshot) -> Option<&mut Snapshot> {
        self.states.iter_mut().find(|b| std::ptr::eq(&***b, p)).map(|b| &mut **b)
    }

    /// Hands out `snap` as a new FMU state; its address is the fmi2FMUstate.
    pub fn new_fmu_state(&mut self, snap: Snapshot) -> *mut Snapshot {
        let mut b = Box::new(snap);
        let p: *mut Snapshot = &mut *b;
        self.states.push(b);
        p
    }

    /// Frees the FMU state behind `p`; false if it is not one of this instance's.
    pub fn free_fmu_state(&mut self, p: *const Snapshot) -> bool {
        match self.states.iter().position(|b| std::ptr::eq(&**b, p)) {
            Some(i) => {
                self.states.swap_remove(i);
                true
            }
            None => false,
        }
    }

    /// FMU states the host has not freed (fmi2FreeInstance frees them).
    pub fn live_fmu_states(&self) -> usize {
        self.states.len()
    }

    // ---- the FMU-state functions of both interfaces ----------------------

    /// Puts `snap` into the host's `*slot`: a new FMU state if it is NULL,
    /// else into the FMU state it points to (Get may reuse a previous one).
    fn store(&mut self, slot: &mut *mut c_void, snap: Snapshot) -> Result<Status, FmiError> {
        if slot.is_null() {
            *slot = self.new_fmu_state(snap) as *mut c_void;
        } else {
            *self.fmu_state(*slot as *const Snapshot).ok_or(FmiError::ForeignFmuState)? = snap;
        }
        Ok(Status::OK)
    }

    /// fmi2GetFMUstate, fmi3GetFMUState.
    pub fn get_fmu_state(&mut self, slot: &mut *mut c_void) -> Result<Status, FmiError> {
        let snap = self.snapshot();
        self.store(slot, snap)
    }

    /// fmi2SetFMUstate, fmi3SetFMUState: one of this instance's states
    /// (compared by address, never read through an unknown pointer).
    pub fn set_fmu_state(&mut self, p: *mut c_void) -> Result<Status, FmiError> {
        let snap = self.fmu_state(p as *const Snapshot).ok_or(FmiError::NotAnFmuState)?.clone();
        self.restore(&snap)
    }

    /// fmi2FreeFMUstate, fmi3FreeFMUState: NULL is ignored; the slot is set to NULL.
    pub fn free_fmu_state_slot(&mut self, slot: &mut *mut c_void) -> Result<Status, FmiError> {
        if slot.is_null() {
            return Ok(Status::OK);
        }
        if !self.free_fmu_state(*slot as *const Snapshot) {
            return Err(FmiError::FreedFmuState);
        }
        *slot = std::ptr::null_mut();
        Ok(Status::OK)
    }

    /// The bytes of the FMU state `p` (one of this instance's).
    pub fn serialized(&mut self, p: *mut c_void) -> Result<Vec<u8>, FmiError> {
        let s = self.states.iter().find(|b| std::ptr::eq(&***b, p as *const Snapshot)).ok_or(FmiError::NotAnFmuState)?;
        Ok(super::state_bytes::serialize(s, self.guid()))
    }

    /// fmi2DeSerializeFMUstate, fmi3DeserializeFMUState: the bytes are
    /// checked as setting the state would check it, then stored in `*slot`.
    pub fn deserialize_into(&mut self, bytes: &[u8], slot: &mut *mut c_void) -> Result<Status, FmiError> {
        let snap = super::state_bytes::deserialize(bytes, self.guid(), self.iface)?;
        self.check_snapshot(&snap)?;
        self.store(slot, snap)
    }
}
