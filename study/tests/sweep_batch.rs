//! The sweep's realisations batched in vector lanes
//! (`sweep::plan::run_batch_on`, what the local runner and a Dask task
//! run) are bitwise their tasks run one by one (`SweepTask::run_on`): every
//! figure of every speed and the grid steps, on the vector, portable and
//! scalar paths, for W - 1, W and W + 1 realisations (W = LANES) of a
//! directed sweep through the mesh resonance that loses contact; a lane
//! that diverges fails alone with its own run's error; a cancelled batch
//! stops every lane still running; the local runner counts every speed and
//! task once, in order.

use gearpair::core::batch::{BatchPath, LANES};
use gearpair::core::Model;
use gearpair_study::cancel::{Cancel, Never};
use gearpair_study::sweep::plan::{batches, run_batch_on, LocalSweep, SweepRunner, SweepTask, TaskResult};
use gearpair_study::sweep::point::CONTACT_LOSS;
use gearpair_study::sweep::{sweep_base_params, Direction, SweepError, SweepPlan, SweepSpec};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

const PATHS: [BatchPath; 3] = [BatchPath::Vector, BatchPath::Portable, BatchPath::Scalar];

/// Every bit of a task's result.
fn bits(r: &TaskResult) -> Vec<u64> {
    let mut v = vec![r.seed as u64, r.grid_steps, r.points.len() as u64];
    v.extend(r.points.iter().flat_map(|p| p.values()).map(f64::to_bits));
    v
}

/// Up through the paper pair's mesh resonance (its mode at 6767 rpm) at a
/// tenth of the rated torque, where the teeth separate: `n` realisations,
/// a few speeds, short settling and records.
fn resonance(n: usize, direction: Direction) -> SweepPlan {
    let spec = SweepSpec {
        from_rpm: 6000.0,
        to_rpm: 7200.0,
        points: 4,
        cycles: 40,
        settle: Some(0.004),
        realisations: n,
        direction,
        t_in: 0.1 * SweepSpec::default().t_in,
        progress: false,
        ..SweepSpec::default()
    };
    SweepPlan::new(&sweep_base_params(), &spec).unwrap()
}

fn refs(tasks: &[SweepTask]) -> Vec<&SweepTask> {
    tasks.iter().collect()
}

#[test]
fn a_directed_sweeps_batched_realisations_that_lose_contact_are_their_tasks_one_by_one() {
    let tasks = resonance(LANES + 1, Direction::Up).tasks();
    assert_eq!(tasks.len(), LANES + 1, "one task per realisation of the up leg");
    assert!(tasks.iter().all(|t| t.same_but_seed(&tasks[0])));
    let model = Arc::new(tasks[0].model().unwrap());
    let one_by_one: Vec<TaskResult> = tasks.iter().map(|t| t.run_on(&model, &|| (), &Never).unwrap()).collect();
    let lost = one_by_one.iter().flat_map(|r| &r.points).map(|p| p.values()[CONTACT_LOSS]).fold(0.0, f64::max);
    assert!(lost > 0.0, "no speed lost contact: the sweep does not test the contact-loss masks");
    assert_ne!(bits(&one_by_one[0])[3..], bits(&one_by_one[1])[3..], "the realisations differ");
    for path in PATHS {
        for n in [LANES - 1, LANES, LANES + 1] {
            let speeds = AtomicUsize::new(0);
            let on_speed = || {
                speeds.fetch_add(1, Ordering::Relaxed);
            };
            let got = run_batch_on(&refs(&tasks[..n]), &model, path, &on_speed, &Never);
            assert_eq!(got.len(), n);
            for (r, g) in got.iter().enumerate() {
                assert_eq!(bits(g.as_ref().unwrap()), bits(&one_by_one[r]), "{path:?}, {n} realisations, realisation {r}");
            }
            assert_eq!(speeds.into_inner(), n * tasks[0].speeds.len(), "every speed of every realisation counted once");
        }
    }
}

/// A lane's run diverges on its own: at solver.h = 0.2 ms, the edge of
/// stability (outside what a sweep's plan allows, so set on the tasks),
/// some realisations diverge and the others do not. Each lane that fails
/// fails with its task's own error, and the others are their runs.
#[test]
fn a_lane_that_diverges_fails_alone_with_its_tasks_error() {
    let spec = SweepSpec {
        from_rpm: 3000.0,
        to_rpm: 7000.0,
        points: 5,
        cycles: 40,
        settle: Some(0.004),
        realisations: 2 * LANES,
        direction: Direction::Up,
        progress: false,
        ..SweepSpec::default()
    };
    let mut tasks = SweepPlan::new(&sweep_base_params(), &spec).unwrap().tasks();
    tasks.iter_mut().for_each(|t| t.params.params.h = 2e-4);
    let model = Arc::new(tasks[0].model().unwrap());
    let one_by_one: Vec<Result<TaskResult, SweepError>> = tasks.iter().map(|t| t.run_on(&model, &|| (), &Never)).collect();
    let failed = one_by_one[..LANES].iter().filter(|r| r.is_err()).count();
    assert!(failed > 0 && failed < LANES, "{failed} of the first {LANES} realisations diverged: the case does not part the lanes");
    for path in PATHS {
        for (lanes, want) in tasks.chunks(LANES).zip(one_by_one.chunks(LANES)) {
            let got = run_batch_on(&refs(lanes), &model, path, &|| (), &Never);
            for (g, w) in got.iter().zip(want) {
                match (g, w) {
                    (Ok(g), Ok(w)) => assert_eq!(bits(g), bits(w), "{path:?}"),
                    (Err(g), Err(w)) => {
                        assert_eq!(g.to_string(), w.to_string(), "{path:?}");
                        assert!(matches!(g, SweepError::Diverged { .. }), "{g}");
                    }
                    _ => panic!("{path:?}: batched {g:?}, one by one {w:?}"),
                }
            }
        }
    }
}

/// Cancels at its `after`-th poll.
struct After {
    polls: AtomicUsize,
    after: usize,
}

impl Cancel for After {
    fn cancelled(&self) -> bool {
        self.polls.fetch_add(1, Ordering::Relaxed) + 1 >= self.after
    }
}

#[test]
fn a_cancelled_batch_stops_every_lane() {
    let tasks = resonance(LANES, Direction::Up).tasks();
    let model = Arc::new(tasks[0].model().unwrap());
    for path in PATHS {
        // The polls of the whole run, counted by a hook that never cancels.
        let count = After { polls: AtomicUsize::new(0), after: usize::MAX };
        assert!(run_batch_on(&refs(&tasks), &model, path, &|| (), &count).iter().all(Result::is_ok));
        let polls = count.polls.into_inner();
        assert!(polls > 4, "{path:?}: {polls} polls");
        for after in [1, polls / 2, polls] {
            let cancel = After { polls: AtomicUsize::new(0), after };
            let got = run_batch_on(&refs(&tasks), &model, path, &|| (), &cancel);
            assert_eq!(got.len(), LANES);
            assert!(got.iter().all(|r| matches!(r, Err(SweepError::Cancelled))), "{path:?}, cancelled at poll {after}: {got:?}");
            assert!(cancel.polls.into_inner() >= after);
        }
    }
}

/// Runs each task alone, in order: the reference of the local runner.
struct OneByOne;

impl SweepRunner for OneByOne {
    fn run(&self, tasks: &[SweepTask]) -> Result<Vec<TaskResult>, SweepError> {
        tasks.iter().map(SweepTask::run).collect()
    }
}

/// The local runner batches the realisations of each leg (and of each
/// independent speed) and gives bitwise the tasks one by one; it counts
/// every speed and every task once, in order.
#[test]
fn the_local_runner_batches_each_chain_and_counts_every_speed_and_task_once() {
    for direction in [Direction::Both, Direction::Independent] {
        let plan = resonance(LANES + 1, direction);
        let tasks = plan.tasks();
        let groups = batches(&tasks, LANES);
        let chains = if direction == Direction::Both { 2 } else { plan.speeds.len() };
        assert_eq!(groups.len(), 2 * chains, "{direction}: each chain's {} realisations in a batch of {LANES} and one of 1", LANES + 1);
        assert!(groups.iter().all(|g| g.iter().all(|&i| tasks[i].same_but_seed(&tasks[g[0]]))));
        let mut all: Vec<usize> = groups.concat();
        all.sort_unstable();
        assert_eq!(all, (0..tasks.len()).collect::<Vec<_>>(), "every task in one batch");
        let speeds = Mutex::new(Vec::new());
        let done = Mutex::new(Vec::new());
        let after_speed = |n: usize, total: usize| speeds.lock().unwrap().push((n, total));
        let after_task = |n: usize, total: usize| -> Result<(), SweepError> {
            done.lock().unwrap().push((n, total));
            Ok(())
        };
        let local = LocalSweep { after_speed: Some(&after_speed), after_task: Some(&after_task), ..LocalSweep::default() };
        let got = local.run(&tasks).unwrap();
        let want = OneByOne.run(&tasks).unwrap();
        assert_eq!(got.iter().map(bits).collect::<Vec<_>>(), want.iter().map(bits).collect::<Vec<_>>(), "{direction}");
        let n_speeds: usize = tasks.iter().map(|t| t.speeds.len()).sum();
        assert_eq!(speeds.into_inner().unwrap(), (1..=n_speeds).map(|n| (n, n_speeds)).collect::<Vec<_>>(), "{direction}");
        assert_eq!(done.into_inner().unwrap(), (1..=tasks.len()).map(|n| (n, tasks.len())).collect::<Vec<_>>(), "{direction}");
    }
}

/// Tasks that are not one chain (here two legs) run one by one, each on its own model.
#[test]
fn tasks_of_different_chains_in_one_call_run_one_by_one() {
    let tasks = resonance(2, Direction::Both).tasks();
    assert!(!tasks[0].same_but_seed(&tasks[2]), "the up and the down leg are different chains");
    let mixed = [&tasks[0], &tasks[2], &tasks[1]];
    let model = Arc::new(Model::new(&tasks[0].params.params).unwrap());
    let got = run_batch_on(&mixed, &model, BatchPath::Vector, &|| (), &Never);
    for (g, t) in got.iter().zip(mixed) {
        assert_eq!(bits(g.as_ref().unwrap()), bits(&t.run().unwrap()));
    }
}
