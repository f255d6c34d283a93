//! A study or a sweep whose work runs elsewhere is bitwise the local one: a
//! runner that sends the realisations (two a task) or the sweep's tasks
//! through bytes (`wire`, what the Python package's Dask runner does) and finishes them in reverse
//! order gives the same figures as the local rayon runner, with each seed
//! once.

use gearpair_study::run::RunStats;
use gearpair_study::sweep::wire as sweep_wire;
use gearpair_study::sweep::{
    run_sweep, run_sweep_on, sweep_base_params, Direction, LocalSweep, SweepError, SweepPlan, SweepResult, SweepRunner, SweepSpec,
    SweepTask, TaskResult,
};
use gearpair_study::wire::{outcomes_from_bytes, run_task_bytes, Task};
use gearpair_study::{config, run_study, run_study_on, Batch, Case, Naming, Runner, StudyConfig, StudyError, StudyResult, StudySettings};
use std::sync::Mutex;

/// Runs the realisations from task bytes, two seeds a task, the last task
/// first, and keeps every batch's seeds.
struct ViaBytes {
    batches: Mutex<Vec<Vec<u32>>>,
}

impl Runner for ViaBytes {
    fn run(&self, b: &Batch<'_>) -> Result<Vec<RunStats>, StudyError> {
        self.batches.lock().unwrap().push(b.seeds.clone());
        let mut out: Vec<Vec<RunStats>> = vec![Vec::new(); b.seeds.len().div_ceil(2)];
        for (i, seeds) in b.seeds.chunks(2).enumerate().rev() {
            let task = Task { params: b.model.params.clone(), seeds: seeds.to_vec(), spec: b.spec.clone() };
            for outcome in outcomes_from_bytes(&run_task_bytes(&task.to_bytes()))? {
                out[i].push(outcome.map_err(|(message, user)| StudyError::Worker { message, user })?);
            }
        }
        Ok(out.into_iter().flatten().collect())
    }
}

/// The result with its wall times zeroed, as text ({:?} of f64 is the
/// shortest text that reads back to the same bits).
fn fingerprint(mut r: StudyResult) -> String {
    r.wall = 0.0;
    for c in &mut r.cases {
        c.wall = 0.0;
    }
    for v in r.calibrated.iter_mut().chain(r.friction_ablation.iter_mut()) {
        v.a.wall = 0.0;
        v.c.wall = 0.0;
    }
    format!(
        "{:?} {:?} {:?} {:?} {:?} {} {}",
        r.cases, r.te_sigma_scan, r.calibrated, r.friction_ablation, r.natural_frequencies, r.t_load, r.t_load_static
    )
}

fn small() -> StudyConfig {
    let mut cfg = StudyConfig::defaults(config::study_base_params());
    cfg.cases = vec![Case::A, Case::B, Case::C, Case::D];
    cfg.run.t_record = 0.1;
    cfg.run.nperseg = 1024;
    cfg.min_realisations = 3;
    cfg.max_realisations = 5;
    cfg.batch = 2;
    cfg.rel_tol = 1e-9; // never reached: every batch runs
    cfg.step_sizes.clear();
    cfg.te_sigma_scan = vec![2.0];
    cfg.progress = false;
    cfg
}

#[test]
fn realisations_run_through_bytes_give_bitwise_the_local_study() {
    let local = run_study(small()).unwrap();
    let runner = ViaBytes { batches: Mutex::new(Vec::new()) };
    let remote = run_study_on(small(), &runner).unwrap();
    let seeds: Vec<Vec<u32>> = local.cases.iter().map(|c| c.seeds.clone()).collect();
    assert_eq!(seeds, vec![vec![1, 2, 3, 4, 5], vec![1], vec![1, 2, 3, 4, 5], vec![1, 2, 3, 4, 5]]);
    assert!(local.calibrated.is_some() && local.friction_ablation.len() == 2);
    assert_eq!(fingerprint(remote), fingerprint(local));
    // A, B, C in batches (3, then 2), D reuses A, the scan runs its 3 once;
    // then A and C of the calibrated variant and of the two other friction
    // directions, each in batches of 3 and 2.
    let batches = runner.batches.into_inner().unwrap();
    let mut expected = vec![vec![1, 2, 3], vec![4, 5], vec![1], vec![1, 2, 3], vec![4, 5], vec![1, 2, 3]];
    for _ in 0..6 {
        expected.extend([vec![1, 2, 3], vec![4, 5]]);
    }
    assert_eq!(batches, expected);
}

/// The setting `batch` sets how many realisations each batch after the
/// fewest adds; 0 is refused, named as the front end names it.
#[test]
fn the_batch_setting_sizes_the_batches_after_the_fewest() {
    let settings = StudySettings {
        cases: vec![Case::A],
        realisations: 6,
        min_realisations: 2,
        tol: 1e-9,
        duration: 0.1,
        nperseg: 1024,
        ..StudySettings::default()
    };
    for (batch, expected) in [(1, vec![vec![1, 2], vec![3], vec![4], vec![5], vec![6]]), (3, vec![vec![1, 2], vec![3, 4, 5], vec![6]])] {
        let mut cfg =
            StudySettings { batch, step_study: false, calibration: false, ablation: false, te_sigma_scan: vec![], ..settings.clone() }
                .config(config::study_base_params(), Naming::Flag)
                .unwrap();
        cfg.progress = false;
        let runner = ViaBytes { batches: Mutex::new(Vec::new()) };
        run_study_on(cfg, &runner).unwrap();
        assert_eq!(runner.batches.into_inner().unwrap(), expected, "batch {batch}");
    }
    let zero = StudySettings { batch: 0, ..settings };
    assert_eq!(zero.config(config::study_base_params(), Naming::Flag).unwrap_err().to_string(), "--batch 0: at least 1");
    assert_eq!(zero.config(config::study_base_params(), Naming::Keyword).unwrap_err().to_string(), "batch 0: at least 1");
}

/// A runner that loses a result is caught, not aggregated.
#[test]
fn a_runner_returning_too_few_results_is_an_error() {
    struct Short;
    impl Runner for Short {
        fn run(&self, b: &Batch<'_>) -> Result<Vec<RunStats>, StudyError> {
            Ok(gearpair_study::Local.run(b)?.into_iter().skip(1).collect())
        }
    }
    let mut cfg = small();
    cfg.cases = vec![Case::A];
    cfg.te_sigma_scan.clear();
    let e = run_study_on(cfg, &Short).unwrap_err();
    assert!(e.to_string().contains("returned 2 results for a batch of 3"), "{e}");
}

/// Runs each sweep task from its bytes, last task first.
struct SweepViaBytes;

impl SweepRunner for SweepViaBytes {
    fn run(&self, tasks: &[SweepTask]) -> Result<Vec<TaskResult>, SweepError> {
        let mut out: Vec<Option<TaskResult>> = vec![None; tasks.len()];
        for (i, t) in tasks.iter().enumerate().rev() {
            let outcome = sweep_wire::outcome_from_bytes(&run_task_bytes(&t.to_bytes()))?;
            out[i] = Some(outcome.map_err(|(message, user)| SweepError::Worker { message, user })?);
        }
        Ok(out.into_iter().map(|s| s.expect("every slot filled")).collect())
    }
}

fn sweep_spec(direction: Direction) -> SweepSpec {
    SweepSpec {
        from_rpm: 1000.0,
        to_rpm: 3000.0,
        points: 3,
        cycles: 10,
        realisations: 2,
        direction,
        progress: false,
        ..SweepSpec::default()
    }
}

/// The sweep's figures as text ({:?} of f64 reads back to the same bits).
fn sweep_fingerprint(r: &SweepResult) -> String {
    format!("{:?} {:?} {} {:?} {:?}", r.curves, r.seeds, r.grid_steps, r.held, r.iso)
}

#[test]
fn a_sweep_whose_tasks_run_through_bytes_is_bitwise_the_local_sweep() {
    let p = sweep_base_params();
    for (direction, tasks) in [(Direction::Both, 2 * 2), (Direction::Independent, 3 * 2)] {
        let spec = sweep_spec(direction);
        assert_eq!(SweepPlan::new(&p, &spec).unwrap().tasks().len(), tasks, "{direction}: a task per chain or per speed, per realisation");
        let local = run_sweep(&p, &spec).unwrap();
        let remote = run_sweep_on(&p, &spec, &SweepViaBytes).unwrap();
        assert_eq!(sweep_fingerprint(&remote), sweep_fingerprint(&local), "{direction}");
        assert!(local.curves.iter().all(|c| c.points.iter().all(|pt| pt.est[0].half_width > 0.0)), "two realisations give CIs");
    }
}

/// A sweep runner that loses a result, or returns one of another task, is caught, not aggregated.
#[test]
fn a_sweep_runner_returning_too_few_or_wrong_results_is_an_error() {
    struct Short;
    impl SweepRunner for Short {
        fn run(&self, tasks: &[SweepTask]) -> Result<Vec<TaskResult>, SweepError> {
            Ok(LocalSweep::default().run(tasks)?.into_iter().skip(1).collect())
        }
    }
    struct Swapped;
    impl SweepRunner for Swapped {
        fn run(&self, tasks: &[SweepTask]) -> Result<Vec<TaskResult>, SweepError> {
            let mut r = LocalSweep::default().run(tasks)?;
            r.swap(0, 1);
            Ok(r)
        }
    }
    let (p, spec) = (sweep_base_params(), sweep_spec(Direction::Up));
    let e = run_sweep_on(&p, &spec, &Short).unwrap_err();
    assert!(e.to_string().contains("returned 1 results for 2 tasks") && !e.is_user_error(), "{e}");
    let e = run_sweep_on(&p, &spec, &Swapped).unwrap_err();
    assert!(e.to_string().contains("for task 0 (up, seed 1, 3 speeds), a result of seed 2"), "{e}");
}
