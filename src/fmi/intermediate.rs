//! FMI 3.0 intermediate update and early return (FMI 3.0, 4.2.2 and 4.2.3):
//! fmi3DoStep with the host's intermediate-update callback.
//!
//! The FMU integrates on its own grid of step solver.h. With a callback it
//! advances grid point by grid point (each advance is bitwise the long
//! advance's piece: the grid trajectory never takes a partial step) and, at
//! every grid point t_k it reaches inside the step, calls the callback with
//! `intermediateStepFinished = true`, `intermediateVariableGetAllowed =
//! true` and `canReturnEarly = earlyReturnAllowed` (false at the step's own
//! end): the host may read the outputs of t_k, and request an early return.
//!
//! **Smooth inputs.** FMI 3.0 has no input derivatives (fmi2SetRealInputDerivatives
//! and canInterpolateInputs were removed; the standard's way is intermediate
//! update). When the host lists inputs in `requiredIntermediateVariables`,
//! the FMU asks for them before each internal step: a call at the step's
//! end time t_{k+1} with `intermediateVariableSetRequested = true` and
//! `intermediateStepFinished = false` (the solver's temporary state before
//! the step), in which the host sets the inputs' values at t_{k+1}. The step
//! then integrates with the inputs linear between their values at t_k and
//! t_{k+1}: continuous, piecewise-linear inputs
//! (`recommendedIntermediateInputSmoothness = 0`). An input the host does
//! not set continues its current line.
//!
//! **Early return.** A request (`earlyReturnRequested`) in a call with
//! `canReturnEarly` stops the step at `earlyReturnTime`: at once when that
//! time is not after the grid point of the call (or not finite), else at
//! that time (its grid point when within solver.h / 100 of one); a time at
//! or after the step's end changes nothing. fmi3DoStep then answers
//! `earlyReturn = true` and `lastSuccessfulTime` the time it stopped at.
//!
//! The callback runs while fmi3DoStep is on the stack: the host calls back
//! into the instance (Intermediate Update Mode), so the step holds no
//! reference to it across the callback ([`Reentrant`]). A call the host
//! makes there that fails ends the step with fmi3Error and the state before it.

use super::boundary::Reentrant;
use super::callback::{Callback, Ium};
use super::error::FmiError;
use super::machine::ModelState;
use super::types::*;
use crate::core::integrator::{GridEnd, GRID_TOL};
use crate::core::Inputs;

/// How a step with the callback goes: the callback and what it may do.
#[derive(Clone, Copy)]
struct Plan {
    cb: Callback,
    early_return_allowed: bool,
    sample_inputs: bool,
    /// Absolute start time of the run \[s\] and the grid step solver.h \[s\].
    t0: f64,
    h: f64,
}

/// fmi3DoStep: without a callback as fmi2DoStep; with one, grid point by
/// grid point (module documentation). Returns whether the step returned
/// early. A refused or failed step changes nothing.
pub fn do_step(r: &mut Reentrant, t_c: f64, size: f64) -> Result<bool, FmiError> {
    let Some(cb) = r.with(|i| i.cs3.callback) else {
        r.with(|i| i.do_step(t_c, size))?;
        return Ok(false);
    };
    let (planned, cp, plan) = r.with(|i| {
        let end = i.plan_step(t_c, size)?;
        let sim = i.sim_mut()?;
        let (t0, h) = (sim.start_time(), sim.model().params.h);
        let plan = Plan { cb, early_return_allowed: i.cs3.early_return_allowed, sample_inputs: i.cs3.samples_inputs(), t0, h };
        Ok::<_, FmiError>((end, i.checkpoint()?, plan))
    })?;
    let Some(planned) = planned else { return Ok(false) };
    let res = steps(r, &plan, planned);
    match res {
        Ok(end) => Ok(end.tau < planned.tau),
        Err(e) => {
            r.with(|i| i.rollback(cp));
            Err(e)
        }
    }
}

/// The grid points of the step with a callback at each; returns where it ended.
fn steps(r: &mut Reentrant, p: &Plan, planned: GridEnd) -> Result<GridEnd, FmiError> {
    let mut end = planned;
    let mut k = r.with(|i| i.ready().map(|(sim, _)| sim.grid_index()))? + 1;
    while k <= end.k {
        let t_k = k as f64 * p.h;
        if p.sample_inputs {
            sample_inputs(r, p, k - 1, t_k)?;
        }
        r.with(|i| i.advance_to(GridEnd { k, tau: t_k, on_grid: true }))?;
        let can = p.early_return_allowed && !(end.on_grid && k == end.k);
        if let Some(t_r) = step_finished(r, p, p.t0 + t_k, can)? {
            let rel = t_r - p.t0;
            if rel.is_nan() || rel <= t_k + GRID_TOL * p.h {
                end = GridEnd { tau: t_k, k, on_grid: true };
                break;
            }
            if rel < end.tau {
                end = GridEnd::snapped(rel, p.h);
            }
        }
        k += 1;
    }
    if !end.on_grid && p.sample_inputs {
        sample_inputs(r, p, end.k, end.tau)?;
    }
    r.with(|i| i.advance_to(end))?;
    Ok(end)
}

/// The call after an internal step: the host may read the outputs of
/// `t` \[s\] and, if `can`, request an early return (its time returned).
fn step_finished(r: &mut Reentrant, p: &Plan, t: f64, can: bool) -> Result<Option<f64>, FmiError> {
    let target = r.with(|i| i.current_inputs());
    let ium = Ium { time: t, set_requested: false, get_allowed: true, target };
    let (_, request) = call(r, p.cb, ium, true, can)?;
    Ok(request)
}

/// The call before the internal step from grid index `k_from` to the time
/// since the start `t_to` \[s\]: the host sets the inputs at `t_to`, and the
/// step takes them linear between their values at the grid point and there.
fn sample_inputs(r: &mut Reentrant, p: &Plan, k_from: u64, t_to: f64) -> Result<(), FmiError> {
    let target = r.with(|i| i.ready().map(|(sim, _)| sim.inputs().at(t_to)))?;
    let ium = Ium { time: p.t0 + t_to, set_requested: true, get_allowed: false, target };
    let (got, _) = call(r, p.cb, ium, false, false)?;
    let t_from = k_from as f64 * p.h;
    r.with(|i| {
        let sim = i.sim_mut()?;
        let u = sim.inputs().at(t_from);
        let dt = t_to - t_from;
        let v = got.target;
        let du = Inputs { t_in: (v.t_in - u.t_in) / dt, t_load: (v.t_load - u.t_load) / dt, omega_in: (v.omega_in - u.omega_in) / dt };
        sim.set_input_ramp_at(t_from, u, du).map_err(FmiError::from)
    })
}

/// One call of the host's callback in Intermediate Update Mode: returns
/// what the host set and, where `can`, the early-return time it asked for.
fn call(r: &mut Reentrant, cb: Callback, ium: Ium, finished: bool, can: bool) -> Result<(Ium, Option<f64>), FmiError> {
    r.with(|i| {
        i.ium = Some(ium);
        i.set_state(ModelState::IntermediateUpdateMode);
    });
    let (mut requested, mut t_r) = (fmi3False, ium.time);
    // SAFETY: the host gave this callback and its environment to
    // fmi3InstantiateCoSimulation for the life of the instance; no reference
    // to the instance is alive while it runs (`Reentrant`), so the host may
    // call back into it; the two out pointers are locals of this frame.
    unsafe {
        (cb.f)(cb.env, ium.time, ium.set_requested as u8, ium.get_allowed as u8, finished as u8, can as u8, &mut requested, &mut t_r)
    };
    let after = r.with(|i| {
        let ium = i.ium.take();
        let fine = i.state() == ModelState::IntermediateUpdateMode;
        if fine {
            i.set_state(ModelState::StepMode);
        }
        ium.filter(|_| fine)
    });
    let after = after.ok_or(FmiError::CallbackFailed { at: ium.time })?;
    Ok((after, (can && requested != fmi3False).then_some(t_r)))
}
