//! The limits on the work one setting may ask for (settings.rs): a mistyped
//! length (1e300 s, a 1 ns interval, a billion speeds) is refused at once
//! by every front end with exit code 2 and a message that names the
//! setting, the limit and what it means in seconds, instead of hanging,
//! panicking on a capacity overflow or filling the disk (each of which the
//! command line did before). Settings right at a limit pass. A scan
//! multiple that puts te.sigma out of its bounds is refused the same way,
//! before the cases run rather than after them.

use gearpair::core::Params;
use gearpair_study::settings::{run_length, MAX_POINTS, MAX_RUN_STEPS, MAX_SAMPLES, MAX_STEPS_PER_ADVANCE};
use gearpair_study::sweep::{run_sweep, SweepError, SweepSettings};
use gearpair_study::{Naming, SettingsError, StudyKey, StudySettings};
use std::process::Command;

fn last_error(args: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_gearpair")).args(args).output().expect("gearpair runs");
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    err.trim_end().lines().last().unwrap_or_default().trim_start_matches("gearpair: error: ").to_string()
}

#[test]
fn every_front_end_refuses_a_run_too_long_or_too_finely_sampled() {
    let out = ["--out", "/nonexistent-never-written"];
    let cases: [(&[&str], &str); 10] = [
        (&["simulate", "--duration", "1e300"], "--duration 1e300 s is 1e305 grid steps of solver.h = 1e-5 s; at most 1073741824 (10737.41824 s at this step) are taken in one run"),
        (&["simulate", "--duration", "0.1", "--interval", "1e-9"], "--duration 0.1 s every --interval 1e-9 s is 1e8 samples; at most 8388608 (0.008389 s at this interval) are kept in one run"),
        (&["simulate", "--duration", "1000", "--interval", "200"], "--interval 200 s is 2e7 grid steps of solver.h = 1e-5 s; at most 10000000 (100 s at this step) are taken in one advance"),
        (&["study", "--duration", "1e300"], "--duration 1e300 s is 1e305 grid steps"),
        (&["study", "--discard", "1e300"], "--discard 1e300 s is 1e305 grid steps of solver.h = 1e-5 s; at most 10000000 (100 s at this step) are taken in one advance"),
        (&["study", "--interval", "1e-9"], "--duration 2 s every --interval 1e-9 s is 2e9 samples"),
        (&["sweep", "--points", "1000000000"], "--points 1000000000: at most 10000 speeds in one sweep"),
        (&["sweep", "--cycles", "1000000000000000"], "1000000000000000 mesh cycles at 500 rpm last 3.636e12 s"),
        (&["step-study", "--window", "1e300"], "--window 1e300 s is 8e306 grid steps of solver.h = 1.25e-7 s"),
        (&["study", "--te-sigma-scan", "2,1e300"], "--te-sigma-scan: the multiple 1e300 of te.sigma: te.sigma: value 7.1e293 is outside [0, 0.001] m"),
    ];
    for (args, message) in cases {
        let mut a = args.to_vec();
        if a[0] != "simulate" && a[0] != "step-study" {
            a.extend_from_slice(&out);
        }
        let got = last_error(&a);
        assert!(got.starts_with(message), "{args:?}: '{got}' is not '{message}...'");
    }
}

#[test]
fn a_run_at_the_limits_passes_and_one_step_beyond_is_refused() {
    let h = Params::default().h;
    let d = (StudyKey::Duration.names(), MAX_RUN_STEPS as f64 * h);
    assert!(run_length(d, (StudyKey::Interval.names(), d.1 / MAX_SAMPLES as f64), h, Naming::Flag).is_ok());
    let over = run_length(
        (StudyKey::Duration.names(), d.1 * (1.0 + 1e-9)),
        (StudyKey::Interval.names(), d.1 / MAX_SAMPLES as f64),
        h,
        Naming::Keyword,
    );
    assert!(matches!(over, Err(SettingsError::Steps { name: "duration", max, .. }) if max == MAX_RUN_STEPS), "{over:?}");
    let interval = MAX_STEPS_PER_ADVANCE as f64 * h;
    assert!(run_length((StudyKey::Duration.names(), 2.0 * interval), (StudyKey::Interval.names(), interval), h, Naming::Flag).is_ok());
    let fine =
        run_length((StudyKey::Duration.names(), 1.0), (StudyKey::Interval.names(), 1.0 / (MAX_SAMPLES as f64 + 1.0)), h, Naming::Flag);
    assert!(matches!(fine, Err(SettingsError::Samples { max: MAX_SAMPLES, .. })), "{fine:?}");
    // The study: the longest record at its 10 us interval, and a discard of one whole advance.
    let at = StudySettings { duration: MAX_SAMPLES as f64 * 1e-5, discard: Some(interval), ..StudySettings::defaults() };
    assert!(at.config(Params::default(), Naming::Flag).is_ok());
    let beyond = StudySettings { discard: Some(interval * 1.001), ..at };
    assert!(matches!(beyond.config(Params::default(), Naming::Flag), Err(SettingsError::Steps { name: "--discard", .. })));
}

#[test]
fn a_sweep_has_at_most_max_points_speeds_and_a_bounded_record_and_settling() {
    let at = SweepSettings { points: MAX_POINTS, ..SweepSettings::defaults() };
    assert_eq!(at.spec(1, Naming::Flag).map(|s| s.speeds().len()).ok(), Some(MAX_POINTS));
    let over = SweepSettings { points: MAX_POINTS + 1, ..at.clone() };
    assert!(matches!(over.spec(1, Naming::Keyword), Err(SettingsError::TooManyPoints { name: "points", .. })));
    // The parameters' step bounds the record and the settling time: refused before any run.
    let p = gearpair_study::sweep::sweep_base_params();
    let long = SweepSettings { cycles: 1 << 40, ..SweepSettings::defaults() }.spec(1, Naming::Flag).unwrap();
    assert!(matches!(run_sweep(&p, &long), Err(SweepError::RecordTooLong { .. })));
    let settle = SweepSettings { settle: Some(1e9), ..SweepSettings::defaults() }.spec(1, Naming::Flag).unwrap();
    assert!(matches!(run_sweep(&p, &settle), Err(SweepError::SettleTooLong { .. })));
}
