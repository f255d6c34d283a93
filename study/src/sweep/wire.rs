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
//!
//! A batch of tasks (`GPsB`, what one Dask task carries: the realisations
//! of a chain, run side by side in vector lanes, [`run_batch_on`]): the
//! number of tasks (u64, at least 1), then each task's bytes (u64 length,
//! then a `GPsw` task). Its outcome (`GPsR`): 0, the number of outcomes
//! (u64) and each task's outcome (u64 length, then a `GPsr` result, in the
//! order of the tasks); or 1, whether the error is the user's, and its
//! message (bytes that are not a batch).

use super::plan::{batches, in_task_order, run_batch_on, SweepTask, TaskResult};
use super::point::{PointStats, N_METRICS};
use super::{Leg, SweepError};
use crate::cancel::Never;
use crate::frame::{read_outcome, read_params, write_outcome, write_params, Reader, WireError, Writer};
use gearpair::core::batch::LANES;
use std::sync::Arc;

const TASK_TAG: &[u8; 4] = b"GPsw";
const RESULT_TAG: &[u8; 4] = b"GPsr";
const BATCH_TAG: &[u8; 4] = b"GPsB";
const BATCH_RESULT_TAG: &[u8; 4] = b"GPsR";

/// How a sweep's task ended where it ran: its result, or its error's
/// message and whether the user's input was wrong.
pub type SweepOutcome = Result<TaskResult, (String, bool)>;

/// Whether `b` is tagged as a sweep's task or batch of tasks.
pub fn is_sweep_task(b: &[u8]) -> bool {
    b.starts_with(TASK_TAG) || b.starts_with(BATCH_TAG)
}

/// The number of a sweep's tasks the task bytes `b` carry: a batch's count
/// (what a Dask task's progress counts), 1 for anything else.
pub fn tasks_in(b: &[u8]) -> usize {
    let count = || Reader::new(b, BATCH_TAG, "sweep batch")?.usize();
    count().unwrap_or(1).max(1)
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

/// A batch of tasks as bytes (see the module's layout).
pub fn batch_to_bytes(tasks: &[&SweepTask]) -> Vec<u8> {
    let mut w = Writer::new(BATCH_TAG);
    w.u64(tasks.len() as u64);
    for t in tasks {
        w.bytes(&t.to_bytes());
    }
    w.into_bytes()
}

/// The tasks of [`batch_to_bytes`], each read as [`SweepTask::from_bytes`] reads it.
pub fn batch_from_bytes(b: &[u8]) -> Result<Vec<SweepTask>, WireError> {
    let mut r = Reader::new(b, BATCH_TAG, "sweep batch")?;
    let n = r.usize()?;
    if n == 0 {
        return Err(WireError::Value { what: "sweep batch", detail: "no task" });
    }
    // Each task needs its bytes: a count beyond what the bytes hold ends early, not in an allocation.
    let mut tasks = Vec::new();
    for _ in 0..n {
        tasks.push(SweepTask::from_bytes(r.bytes()?)?);
    }
    r.end()?;
    Ok(tasks)
}

/// The outcomes of a batch's tasks, in their order, as bytes; Err: the
/// batch's bytes could not be read.
pub fn outcomes_to_bytes(o: &Result<Vec<Result<TaskResult, SweepError>>, SweepError>) -> Vec<u8> {
    let o = o.as_ref().map_err(|e| (e.to_string(), e.is_user_error()));
    write_outcome(BATCH_RESULT_TAG, o, |w, outcomes| {
        w.u64(outcomes.len() as u64);
        for x in outcomes {
            w.bytes(&outcome_to_bytes(x));
        }
    })
}

/// The outcomes from [`outcomes_to_bytes`].
pub fn outcomes_from_bytes(b: &[u8]) -> Result<Result<Vec<SweepOutcome>, (String, bool)>, WireError> {
    read_outcome(b, BATCH_RESULT_TAG, "sweep batch result", |r| {
        let n = r.usize()?;
        let mut out = Vec::new();
        for _ in 0..n {
            out.push(outcome_from_bytes(r.bytes()?)?);
        }
        Ok(out)
    })
}

/// Runs the sweep task, or the batch of tasks, in `task` and returns its
/// outcome (a batch's: the outcome of each task) as bytes; a task that
/// cannot be read is an error outcome (not the user's). A batch's
/// realisations of each chain run side by side in vector lanes
/// ([`run_batch_on`] on the worker's [`crate::lanes::path`]), bitwise as one by one.
pub fn run_task_bytes(task: &[u8]) -> Vec<u8> {
    if !task.starts_with(BATCH_TAG) {
        let outcome = SweepTask::from_bytes(task).map_err(SweepError::from).and_then(|t| t.run());
        return outcome_to_bytes(&outcome);
    }
    let outcomes = batch_from_bytes(task).map_err(SweepError::from).map(|tasks| run_batch(&tasks));
    outcomes_to_bytes(&outcomes)
}

/// The outcome of each of `tasks`, in their order: the realisations of each
/// chain side by side in lanes, [`LANES`] at a time, on the chain's model.
fn run_batch(tasks: &[SweepTask]) -> Vec<Result<TaskResult, SweepError>> {
    let batches = batches(tasks, LANES);
    // The worker's own GEARPAIR_SIMD: it changes the speed, never a result.
    let path = crate::lanes::path();
    let run = |b: &Vec<usize>| -> Vec<Result<TaskResult, SweepError>> {
        let lanes: Vec<&SweepTask> = b.iter().map(|&i| &tasks[i]).collect();
        match (lanes[0].model(), &path) {
            (Ok(model), Ok(path)) => run_batch_on(&lanes, &Arc::new(model), *path, &|| (), &Never),
            (Err(e), _) => lanes.iter().map(|_| Err(e.clone().into())).collect(),
            (_, Err(e)) => lanes.iter().map(|_| Err(e.clone().into())).collect(),
        }
    };
    in_task_order(tasks.len(), &batches, batches.iter().map(run).collect())
}

/// The sweep's tasks in the batches a worker runs ([`batches`]: the
/// realisations of each chain, up to `lanes` (at most [`LANES`]) to a
/// batch), and each batch as bytes.
pub fn batch_tasks(tasks: &[SweepTask], lanes: usize) -> (Vec<Vec<usize>>, Vec<Vec<u8>>) {
    let batches = batches(tasks, lanes);
    let bytes = batches.iter().map(|b| batch_to_bytes(&b.iter().map(|&i| &tasks[i]).collect::<Vec<_>>())).collect();
    (batches, bytes)
}

/// The result of each of the `n` tasks of [`batch_tasks`]'s `batches` from
/// the outcome bytes of each batch, in the order of the tasks; Err: the
/// first task in that order that failed (or the first batch whose bytes
/// were refused), or outcomes that are not one per task.
pub fn batch_results(n: usize, batches: &[Vec<usize>], outcomes: &[Vec<u8>]) -> Result<Vec<TaskResult>, SweepError> {
    let worker = |(message, user): (String, bool)| SweepError::Worker { message, user };
    let got = outcomes.iter().map(|o| outcomes_from_bytes(o)?.map_err(worker)).collect::<Result<Vec<_>, SweepError>>()?;
    let counted: usize = got.iter().map(Vec::len).sum();
    if got.len() != batches.len() || batches.iter().zip(&got).any(|(b, o)| b.len() != o.len()) {
        return Err(SweepError::RunnerCount { asked: n, got: counted });
    }
    in_task_order(n, batches, got).into_iter().map(|o| o.map_err(worker)).collect()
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

    #[test]
    fn a_batch_run_from_bytes_gives_each_tasks_outcome_and_counts_its_tasks() {
        // Two legs of two realisations and one task that diverges: three chains.
        let mut tasks = plan(Direction::Both).tasks();
        let mut bad = tasks[0].clone();
        bad.params.params.h = 1e-3;
        tasks.push(bad);
        let (batches, bytes) = batch_tasks(&tasks, LANES);
        assert_eq!(batches, vec![vec![0, 1], vec![2, 3], vec![4]], "each chain's realisations in one batch");
        assert_eq!(bytes.iter().map(|b| tasks_in(b)).collect::<Vec<_>>(), [2, 2, 1]);
        assert_eq!(tasks_in(&tasks[0].to_bytes()), 1);
        let refs: Vec<&SweepTask> = batches[0].iter().map(|&i| &tasks[i]).collect();
        assert_eq!(batch_from_bytes(&bytes[0]).unwrap(), refs.into_iter().cloned().collect::<Vec<_>>());
        let outcomes: Vec<Vec<u8>> = bytes.iter().map(|b| crate::wire::run_task_bytes(b)).collect();
        let Err(SweepError::Worker { message, .. }) = batch_results(tasks.len(), &batches, &outcomes) else {
            panic!("the diverging task's error")
        };
        assert!(message.contains("the up sweep diverged at 1000 rpm"), "{message}");
        let got = batch_results(4, &batches[..2], &outcomes[..2]).unwrap();
        for (t, g) in tasks.iter().zip(&got) {
            assert_eq!(bits(g), bits(&t.run().unwrap()));
        }
        // Outcomes that are not one per task are refused.
        let short = [outcomes[0].clone()];
        assert!(matches!(batch_results(4, &batches[..2], &short), Err(SweepError::RunnerCount { asked: 4, got: 2 })));
        let swapped = [outcomes[2].clone(), outcomes[1].clone()];
        assert!(matches!(batch_results(4, &batches[..2], &swapped), Err(SweepError::RunnerCount { asked: 4, got: 3 })));
    }

    #[test]
    fn bad_batch_bytes_are_an_error_outcome() {
        let tasks = plan(Direction::Up).tasks();
        let b = batch_to_bytes(&[&tasks[0], &tasks[1]]);
        assert!(matches!(batch_from_bytes(&b[..b.len() - 1]), Err(WireError::Truncated { .. })));
        let mut empty = Writer::new(BATCH_TAG);
        empty.u64(0);
        let empty = empty.into_bytes();
        assert!(matches!(batch_from_bytes(&empty), Err(WireError::Value { .. })));
        let Err((message, user)) = outcomes_from_bytes(&run_task_bytes(&empty)).unwrap() else { panic!("an error") };
        assert!(!user && message.contains("no task"), "{message}");
        // A batch claiming more tasks than its bytes hold ends early.
        let mut huge = Writer::new(BATCH_TAG);
        huge.u64(u64::MAX >> 8);
        assert!(matches!(batch_from_bytes(&huge.into_bytes()), Err(WireError::Truncated { .. })));
    }
}
