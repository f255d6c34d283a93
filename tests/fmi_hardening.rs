//! The FMU's contract under careless hosts, through the C API:
//! bounded work per fmi2DoStep, time kept relative to the start, a
//! communication-point tolerance tied to solver.h, points snapped to the
//! grid, the instance name passed back byte for byte, validated FMU states,
//! and warnings where the FMU can go on. Each test fails on 0.1.0
//! (GEARPAIR_TEST_LIB=<0.1.0's libgearpair.so> cargo test --test fmi_hardening).

mod common;
use common::*;
use std::ffi::c_char;
use std::sync::mpsc;
use std::time::Duration;

/// The default solver.h [s] and the communication-point tolerance (h / 100).
const H: f64 = 1e-5;
const TOL: f64 = 0.01 * H;

/// Runs `f` on another thread and fails the test if it has not returned
/// within `secs` (a hang detector, not a timing: the bounds are 100 times
/// what the calls need).
fn within<T: Send + 'static>(secs: u64, what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(secs)).unwrap_or_else(|_| panic!("{what} did not return within {secs} s: it hangs"))
}

/// An initialized instance starting at `start` with the random sources off.
fn deterministic(name: &str, start: f64) -> Fmu {
    let fmu = Fmu::new(name);
    assert_eq!(fmu.set_bool(&[vr("te.random"), vr("friction.random"), vr("contact.random")], &[0, 0, 0]), OK);
    assert_eq!(fmu.setup(start, None), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.exit(), OK, "{:?}", fmu.log.take());
    fmu
}

#[test]
fn a_huge_step_is_refused_at_once_naming_the_limit() {
    let msgs = within(60, "fmi2DoStep(0, 1e300)", || {
        let fmu = Fmu::new("huge");
        fmu.init();
        let before = fmu.snapshot_bits();
        let mut msgs = Vec::new();
        for h in [1e300, 1e6, 100.00001 + 1e-4] {
            let st = fmu.step(0.0, h);
            let log = fmu.log.take();
            assert_eq!(st, ERROR, "H = {h}: {log:?}");
            msgs.push(log.into_iter().map(|e| e.message).collect::<Vec<_>>().join(" "));
            assert_eq!(fmu.reset(), OK);
            fmu.init();
        }
        assert_eq!(fmu.snapshot_bits(), before);
        // An honest long step, 1 s in one call, works.
        assert_eq!(fmu.step(0.0, 1.0), OK);
        msgs
    });
    for m in &msgs {
        assert!(
            m.contains("at most 10000000 are taken in one fmi2DoStep (100 s at this step)") && m.contains("step in shorter pieces"),
            "{m}"
        );
    }
    // Numbers in messages use exponent notation where they are large.
    assert!(msgs[0].contains("1e300") && !msgs[0].contains("000000000000000000000"), "{}", msgs[0]);
}

#[test]
fn divergence_within_a_long_step_returns_promptly_with_the_state_before_it() {
    let msg = within(60, "a diverging long step", || {
        let fmu = Fmu::new("diverge");
        // Beyond RK4's stability limit (0.15 ms): the run blows up within milliseconds.
        assert_eq!(fmu.set_real(&[vr("solver.h"), vr("mesh.zeta"), vr("bearing.zeta")], &[2e-4, 0.0, 0.0]), OK);
        fmu.init();
        let before = fmu.snapshot_bits();
        let st = fmu.step(0.0, 500.0);
        let log = fmu.log.take();
        assert_eq!(st, ERROR, "{log:?}");
        assert_eq!(fmu.reset(), OK);
        assert_eq!(fmu.set_real(&[vr("solver.h"), vr("mesh.zeta"), vr("bearing.zeta")], &[2e-4, 0.0, 0.0]), OK);
        fmu.init();
        assert_eq!(fmu.snapshot_bits(), before);
        log.into_iter().map(|e| e.message).collect::<Vec<_>>().join(" ")
    });
    // The divergence is found within CHECK_EVERY = 4096 steps (0.82 s at
    // 0.2 ms) of where it happens, not at the end of the 500 s step.
    let t: f64 =
        msg.split("by t = ").nth(1).and_then(|r| r.split(' ').next()).and_then(|v| v.parse().ok()).unwrap_or_else(|| panic!("{msg}"));
    assert!(t < 2.0, "divergence reported at t = {t} s: {msg}");
}

#[test]
fn the_trajectory_does_not_depend_on_the_start_time() {
    for start in [1e3, 1e6, 1e8] {
        let a = deterministic("zero", 0.0);
        let b = deterministic("late", start);
        let (mut ta, mut tb) = (0.0, start);
        for i in 1..=300 {
            assert_eq!(a.step(ta, 1e-4), OK);
            assert_eq!(b.step(tb, 1e-4), OK, "start {start}, step {i}: {:?}", b.log.take());
            ta = i as f64 * 1e-4;
            tb = start + i as f64 * 1e-4;
        }
        assert_eq!(a.snapshot_bits(), b.snapshot_bits(), "start time {start}");
    }
    // And with the random sources on: the noise samples index from the start of the run.
    let a = Fmu::new("r0");
    let b = Fmu::new("r1");
    a.init();
    assert_eq!(b.setup(1e6, None), OK);
    assert_eq!(b.enter(), OK);
    assert_eq!(b.exit(), OK);
    for i in 0..100 {
        assert_eq!(a.step(i as f64 * 1e-4, 1e-4), OK);
        assert_eq!(b.step(1e6 + i as f64 * 1e-4, 1e-4), OK);
    }
    assert_eq!(a.snapshot_bits(), b.snapshot_bits());
}

#[test]
fn start_times_the_step_cannot_resolve_are_refused() {
    for start in [1e12, 1e15, 1e18, 1e300, -1e13] {
        let fmu = Fmu::new("far");
        let st = within(60, "fmi2SetupExperiment", move || fmu.setup(start, None));
        assert_eq!(st, ERROR, "startTime {start} accepted");
    }
    let fmu = Fmu::new("far");
    fmu.assert_error(fmu.setup(1e12, None), "startTime 1e12 s is too large: doubles there are 0.0001220703125 s apart");
    // A start time that was fine for one step is checked again at
    // initialization when solver.h changed meanwhile.
    let fmu = Fmu::new("far2");
    assert_eq!(fmu.setup(1e8, None), OK);
    assert_eq!(fmu.set_real(&[vr("solver.h")], &[1e-7]), OK);
    fmu.assert_error(fmu.enter(), "startTime 100000000 s is too large");
}

#[test]
fn the_communication_point_tolerance_is_solver_h_over_100() {
    for start in [0.0, 1e4] {
        let t = start + 1e-4;
        // Offsets just inside the tolerance are the FMU's time; just outside, or
        // 5 us or 1 s off, they are refused with both times named.
        for (off, ok) in [(0.9 * TOL, true), (-0.9 * TOL, true), (1.1 * TOL, false), (-1.1 * TOL, false), (5e-6, false), (1.0, false)] {
            let fmu = deterministic("tol", start);
            assert_eq!(fmu.step(start, 1e-4), OK);
            let st = fmu.step(t + off, 1e-4);
            let log = fmu.log.take();
            if ok {
                assert_eq!(st, OK, "start {start}, offset {off}: {log:?}");
            } else {
                assert_eq!(st, ERROR, "start {start}, offset {off} accepted");
                let m = &log.iter().find(|e| e.status == ERROR).unwrap().message;
                assert!(
                    m.contains("does not match the FMU's time") && m.contains(&format!("time {t} s")) && m.contains("tolerance 1e-7 s"),
                    "{m}"
                );
            }
        }
    }
}

#[test]
fn offsets_at_the_edge_of_the_tolerance_end_at_the_hosts_end() {
    // Every point that passes the check leads to a successful step: a point
    // just below the FMU's time with a step shorter than the gap is a step of
    // no length (its end is before the FMU's time); a point 0.9 tol early
    // steps to the host's end, the grid point within tol of it.
    let fmu = deterministic("edge", 0.0);
    assert_eq!(fmu.step(0.0, 1e-4), OK);
    let before = fmu.snapshot_bits();
    let t = 1e-4;
    assert_eq!(fmu.step(t - 5e-10, 1e-10), OK, "{:?}", fmu.log.take());
    assert_eq!(fmu.snapshot_bits(), before, "a step of no length changes nothing");
    let mut last = 0.0;
    assert_eq!(unsafe { (fmu.api().fmi2GetRealStatus)(fmu.c, 2, &mut last) }, OK);
    assert_eq!(last, t);
    // From a point 0.9 TOL early, 1e-4 ends on the grid point 2e-4 all the same.
    let twin = deterministic("edge-twin", 0.0);
    assert_eq!(twin.step(0.0, 1e-4), OK);
    assert_eq!(twin.step(1e-4, 1e-4), OK);
    assert_eq!(fmu.step(t - 0.9 * TOL, 1e-4), OK);
    assert_eq!(fmu.snapshot_bits(), twin.snapshot_bits());
}

#[test]
fn a_host_summing_its_time_gets_the_outputs_of_an_integer_clock() {
    // One million steps of 1e-4 s: the double sum drifts by 2.2e-9 s from
    // n * 1e-4 (more than 0.1.0's 1e-11 s), the integer nanosecond clock does not.
    let summing = Fmu::new("sum");
    let integer = Fmu::new("ns");
    summing.init();
    integer.init();
    let (n, dt_ns) = (1_000_000u64, 100_000u64);
    let mut t_sum = 0.0f64;
    let mut differ = 0;
    for i in 0..n {
        let t_ns = i * dt_ns;
        assert_eq!(summing.step(t_sum, 1e-4), OK, "step {i} at {t_sum}: {:?}", summing.log.take());
        assert_eq!(integer.step(t_ns as f64 * 1e-9, dt_ns as f64 * 1e-9), OK);
        t_sum += 1e-4;
        if i % 1000 == 999 && summing.snapshot_bits() != integer.snapshot_bits() {
            differ += 1;
        }
    }
    assert!((t_sum - 100.0).abs() > 1e-9, "the sum drifted by {}", t_sum - 100.0);
    assert_eq!(differ, 0, "{differ} of 1000 checkpoints differ");
    assert_eq!(summing.snapshot_bits(), integer.snapshot_bits());
}

#[test]
fn the_logger_receives_the_instance_name_byte_for_byte() {
    for name in [c"gear%1", c"g\xe9ar", c"100%% load %s %n"] {
        let f = Fmu::try_new_c(name, CO_SIMULATION, &lib().guid, Some(&resource_uri()), true).unwrap();
        assert_eq!(f.step(0.0, 1e-4), ERROR); // not initialized: a logged error
        let log = f.log.take_raw();
        assert!(!log.is_empty());
        for e in &log {
            assert_eq!(e.instance_bytes, name.to_bytes(), "{e:?}");
        }
    }
}

#[test]
fn an_unknown_log_category_is_a_warning_and_the_rest_is_applied() {
    let fmu = Fmu::new("cats");
    fmu.init();
    let cats = [c"logEverything".as_ptr(), c"logEvents".as_ptr()];
    let st = unsafe { (fmu.api().fmi2SetDebugLogging)(fmu.c, 1, 2, cats.as_ptr()) };
    let log = fmu.log.take();
    assert_eq!(st, WARNING, "{log:?}");
    assert!(log.iter().any(|e| e.status == WARNING && e.message.contains("'logEverything' ignored")), "{log:?}");
    // The instance is usable and logEvents is on.
    assert_eq!(fmu.step(0.0, 1e-4), OK);
    assert_eq!(fmu.terminate(), OK);
    assert!(fmu.log.take().iter().any(|e| e.category == "logEvents" && e.message.contains("terminated")));
}

/// Offsets in a serialized state (format 2, tests/../src/fmi/state_bytes.rs).
#[derive(Clone, Copy)]
struct Layout {
    params: usize,
    t0: usize,
    k: usize,
    y: usize,
    t: usize,
}

fn layout(b: &[u8]) -> Layout {
    let guid_len = u16::from_le_bytes([b[20], b[21]]) as usize;
    let params = 22 + guid_len + 1 + 4;
    let np = u32::from_le_bytes(b[params - 4..params].try_into().unwrap()) as usize;
    let t0 = params + 8 * np + 48 + 17 + 1;
    Layout { params, t0, k: t0 + 8, y: t0 + 16, t: t0 + 16 + 8 * 13 }
}

/// Recomputes the check value (FNV-1a 64 of everything before it): it is
/// a guard against corruption, not an authentication.
fn reseal(b: &mut [u8]) {
    let n = b.len() - 8;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &x in &b[..n] {
        h ^= x as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    b[n..].copy_from_slice(&h.to_le_bytes());
}

fn put_f64(b: &mut [u8], at: usize, v: f64) {
    b[at..at + 8].copy_from_slice(&v.to_bits().to_le_bytes());
}

#[test]
fn deserialized_states_are_checked_and_leave_the_instance_untouched() {
    let fmu = Fmu::new("states");
    fmu.init();
    for i in 0..7 {
        assert_eq!(fmu.step(i as f64 * 1e-4, 1e-4), OK);
    }
    let s = fmu.get_state();
    let good = fmu.serialize(s);
    fmu.free_state(s);
    let l = layout(&good);
    let before = fmu.snapshot_bits();
    let t_now: f64 = f64::from_bits(u64::from_le_bytes(good[l.t..l.t + 8].try_into().unwrap()));
    assert!((t_now - 7e-4).abs() < 1e-15, "layout: t = {t_now}");
    type Edit<'a> = (&'static str, Box<dyn Fn(&mut Vec<u8>) + 'a>);
    let edits: Vec<Edit> = vec![
        ("does not lie at or after grid point", Box::new(move |b| put_f64(b, l.t, 1e6))),
        (
            "does not lie at or after grid point",
            Box::new(move |b| b[l.k..l.k + 8].copy_from_slice(&0x1234_5678_9abc_def0u64.to_le_bytes())),
        ),
        ("outside the physical range", Box::new(move |b| put_f64(b, l.y, 1e300))),
        ("outside the physical range", Box::new(move |b| put_f64(b, l.y + 8 * 14, 1e300))),
        // A velocity and the input-shaft angle, in the grid state and the current one.
        ("pinion.vx = 1e300 m/s is outside the physical range |pinion.vx| < 10000 m/s", Box::new(move |b| put_f64(b, l.y + 8 * 6, 1e300))),
        ("gear.vy = -1e300 m/s is outside the physical range", Box::new(move |b| put_f64(b, l.y + 8 * (14 + 10), -1e300))),
        (
            "input-shaft twist = 1e300 rad is outside the physical range |twist| < 1000000 rad",
            Box::new(move |b| put_f64(b, l.y + 8 * 12, 1e300)),
        ),
        ("input-shaft twist = 1e300 rad", Box::new(move |b| put_f64(b, l.y + 8 * (14 + 12), 1e300))),
        ("its run started at 1e300 s", Box::new(move |b| put_f64(b, l.t0, 1e300))),
        ("is outside", Box::new(move |b| put_f64(b, l.params, 5.0))), // geometry.module 5 m
    ];
    for (needle, edit) in &edits {
        let mut b = good.clone();
        edit(&mut b);
        reseal(&mut b);
        let (st, p) = within(60, "fmi2DeSerializeFMUstate", {
            let b = b.clone();
            let c = fmu.c as usize;
            move || {
                let mut p = std::ptr::null_mut();
                let st = unsafe { (lib().api.fmi2DeSerializeFMUstate)(c as _, b.as_ptr() as *const c_char, b.len(), &mut p) };
                (st, p as usize)
            }
        });
        assert!(p == 0, "{needle}: a state was made");
        fmu.assert_error(st, needle);
        // Nothing changed: the run goes on from where it was (after a reset of the Error).
        assert_eq!(fmu.reset(), OK);
        fmu.init();
        for i in 0..7 {
            assert_eq!(fmu.step(i as f64 * 1e-4, 1e-4), OK);
        }
        assert_eq!(fmu.snapshot_bits(), before, "{needle}");
    }
    // The untouched bytes still replay.
    let (st, p) = fmu.deserialize(&good);
    assert_eq!(st, OK);
    assert_eq!(fmu.set_state(p), OK);
    assert_eq!(fmu.snapshot_bits(), before);
    fmu.free_state(p);
}

#[test]
fn fmu_states_belong_to_their_instance() {
    let a = Fmu::new("a");
    let b = Fmu::new("b");
    a.init();
    b.init();
    let s = a.get_state();
    // Another instance's state is not read, whatever its address holds.
    b.assert_error(b.set_state(s), "not an FMU state of this FMU");
    let mut bogus = s;
    let st = unsafe { (b.api().fmi2FreeFMUstate)(b.c, &mut bogus) };
    b.assert_error(st, "not an FMU state of this FMU");
    a.free_state(s);
    // Freed twice: refused, not a double free.
    let mut again = s;
    let st = unsafe { (a.api().fmi2FreeFMUstate)(a.c, &mut again) };
    a.assert_error(st, "freed twice");
}
