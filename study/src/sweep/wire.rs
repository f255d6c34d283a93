//! A sweep's tasks and their results as bytes, as the study's realisations
//! travel ([`crate::wire`]: the same layout of tag, format and version, the
//! parameters as the registry's values, every f64 as its bits), so a task
//! run in another process is bitwise the one run here.
//!
//! Task (`GPsw`): the parameters (with init.omega at the first speed and
//! the seed), the leg (u8: 0 up, 1 down, 2 independent), the speeds and
//! the load torques (f64 lists), T_in, the mesh cycles (u64), the settling
//! steps (u64), the static mesh force. Result (`GPsr`): 0, the seed (u32),
//! the grid steps (u64), the number of speeds (u64) and each speed's
//! figures ([`PointStats::values`]); or 1, whether the error is the user's,
//! and its message.

use super::plan::{SweepTask, TaskResult};
use super::point::{PointStats, N_METRICS};
use super::{Leg, SweepError};
use crate::frame::{read_outcome, read_params, write_outcome, write_params, Reader, WireError, Writer};

const TASK_TAG: &[u8; 4] = b"GPsw";
const RESULT_TAG: &[u8; 4] = b"GPsr";

/// How a sweep's task ended where it ran: its result, or its error's
/// message and whether the user's input was wrong.
pub type SweepOutcome = Result<TaskResult, (String, bool)>;

/// Whether `b` is tagged as a sweep's task.
pub fn is_sweep_task(b: &[u8]) -> bool {
    b.starts_with(TASK_TAG)
}

const LEGS: [Leg; 3] = [Leg::Up, Leg::Down, Leg::Independent];

impl SweepTask {
    /// The task as bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer::new(TASK_TAG);
        write_params(&mut w, &self.params);
        w.u8(LEGS.iter().position(|&l| l == self.leg).unwrap_or(0) as u8);
        w.f64s(&self.speeds);
        w.f64s(&self.t_load);
        w.f64(self.t_in);
        w.u64(self.cycles as u64);
        w.u64(self.settle_steps);
        w.f64(self.f_static);
        w.into_bytes()
    }

    /// A task from [`SweepTask::to_bytes`]; every parameter is checked
    /// against its kind and bounds, and there must be a load torque for
    /// each of at least one speed.
    pub fn from_bytes(b: &[u8]) -> Result<SweepTask, WireError> {
        let mut r = Reader::new(b, TASK_TAG, "sweep task")?;
        let params = read_params(&mut r)?;
        let leg = *LEGS
            .get(r.u8()? as usize)
            .ok_or(WireError::Value { what: "sweep task", detail: "a leg that is not up, down or independent" })?;
        let (speeds, t_load) = (r.f64s()?, r.f64s()?);
        if speeds.is_empty() || speeds.len() != t_load.len() {
            return Err(WireError::Value { what: "sweep task", detail: "no speed, or not one load torque per speed" });
        }
        let t_in = r.f64()?;
        let cycles = r.usize()?;
        let settle_steps = r.u64()?;
        let f_static = r.f64()?;
        r.end()?;
        Ok(SweepTask { params, leg, speeds, t_load, t_in, cycles, settle_steps, f_static })
    }
}

fn write_result(w: &mut Writer, t: &TaskResult) {
    w.u32(t.seed);
    w.u64(t.grid_steps);
    w.u64(t.points.len() as u64);
    for p in &t.points {
        for x in p.values() {
            w.f64(x);
        }
    }
}

fn read_result(r: &mut Reader<'_>) -> Result<TaskResult, WireError> {
    let seed = r.u32()?;
    let grid_steps = r.u64()?;
    let n = r.usize()?;
    // Each point needs its bytes: a count beyond what the bytes hold ends early, not in an allocation.
    let mut points = Vec::new();
    for _ in 0..n {
        let mut v = [0.0; N_METRICS];
        for x in &mut v {
            *x = r.f64()?;
        }
        points.push(PointStats::from_values(v));
    }
    Ok(TaskResult { seed, points, grid_steps })
}

/// The outcome of a sweep's task as bytes.
pub fn outcome_to_bytes(o: &Result<TaskResult, SweepError>) -> Vec<u8> {
    let o = o.as_ref().map_err(|e| (e.to_string(), e.is_user_error()));
    write_outcome(RESULT_TAG, o, write_result)
}

/// An outcome from [`outcome_to_bytes`].
pub fn outcome_from_bytes(b: &[u8]) -> Result<SweepOutcome, WireError> {
    read_outcome(b, RESULT_TAG, "sweep result", read_result)
}

/// Runs the sweep task in `task` and returns its outcome as bytes; a task
/// that cannot be read is an error outcome (not the user's).
pub fn run_task_bytes(task: &[u8]) -> Vec<u8> {
    let outcome = SweepTask::from_bytes(task).map_err(SweepError::from).and_then(|t| t.run());
    outcome_to_bytes(&outcome)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{sweep_base_params, Direction, SweepPlan, SweepSpec};

    fn plan(direction: Direction) -> SweepPlan {
        let spec = SweepSpec {
            from_rpm: 1000.0,
            to_rpm: 2000.0,
            points: 2,
            cycles: 5,
            realisations: 2,
            direction,
            progress: false,
            ..SweepSpec::default()
        };
        SweepPlan::new(&sweep_base_params(), &spec).unwrap()
    }

    fn bits(r: &TaskResult) -> Vec<u64> {
        let mut v = vec![r.seed as u64, r.grid_steps, r.points.len() as u64];
        v.extend(r.points.iter().flat_map(|p| p.values()).map(f64::to_bits));
        v
    }

    #[test]
    fn a_task_run_from_bytes_is_bitwise_the_task_run_here() {
        for direction in [Direction::Down, Direction::Independent] {
            let t = plan(direction).tasks().pop().unwrap();
            assert_eq!(SweepTask::from_bytes(&t.to_bytes()).unwrap(), t);
            let here = t.run().unwrap();
            let Ok(there) = outcome_from_bytes(&crate::wire::run_task_bytes(&t.to_bytes())).unwrap() else { panic!("the task runs") };
            assert_eq!(bits(&there), bits(&here), "{direction}");
            assert_eq!(there.points.len(), t.speeds.len());
            assert!(here.points.iter().all(|p| p.values().iter().all(|x| x.is_finite())));
        }
    }

    #[test]
    fn errors_travel_with_their_message_and_kind_and_bad_bytes_are_refused() {
        let mut t = plan(Direction::Up).tasks().remove(0);
        t.params.params.h = 1e-3; // diverges
        let here = t.run().unwrap_err();
        let Err((message, user)) = outcome_from_bytes(&run_task_bytes(&t.to_bytes())).unwrap() else { panic!("an error") };
        assert_eq!((message.as_str(), user), (here.to_string().as_str(), here.is_user_error()));
        assert!(message.contains("the up sweep diverged at 1000 rpm"), "{message}");
        let b = t.to_bytes();
        assert!(matches!(SweepTask::from_bytes(&b[..b.len() - 1]), Err(WireError::Truncated { .. })));
        let Err((message, user)) = outcome_from_bytes(&run_task_bytes(b"GPswjunk")).unwrap() else { panic!("an error") };
        assert!(!user && message.contains("GearPair sweep task"), "{message}");
        // A study's result is not a sweep's.
        assert!(matches!(outcome_from_bytes(&crate::wire::run_task_bytes(b"junk")), Err(WireError::Tag { .. })));
    }
}
