//! The FMU's time follows the host's clock, in both interfaces:
//! a step ends at the host's end t_c + H, or at the grid point within tol
//! (solver.h / 100) of it when that point is after the FMU's time; steps
//! shorter than tol are partial steps; a step whose end is the FMU's time
//! within rounding is a step of no length (docs/fmi.md, Time).

mod common;
use common::fuzz::Rng;
use common::*;
use gearpair::core::math;
use std::ffi::c_int;

/// The default solver.h [s] and the tolerance of communication points [s].
const H: f64 = 1e-5;
const TOL: f64 = 0.01 * H;

/// An instance that reports lastSuccessfulTime after a step.
trait Clocked: Instance {
    /// DoStep(t, h): its status and the FMU's lastSuccessfulTime after it.
    fn step_clocked(&self, t: f64, h: f64) -> (c_int, f64);
}

impl Clocked for Fmu {
    fn step_clocked(&self, t: f64, h: f64) -> (c_int, f64) {
        let st = self.step(t, h);
        let mut last = f64::NAN;
        // 2: fmi2LastSuccessfulTime.
        assert_eq!(unsafe { (self.api().fmi2GetRealStatus)(self.c, 2, &mut last) }, OK);
        (st, last)
    }
}

impl Clocked for Fmu3 {
    fn step_clocked(&self, t: f64, h: f64) -> (c_int, f64) {
        let s = self.do_step(t, h);
        (s.status, s.last_successful_time)
    }
}

/// An FMI 3.0 instance with an intermediate-update callback (steps grid
/// point by grid point).
fn fmu3_with_callback(name: &str) -> Fmu3 {
    Fmu3::try_new(Options3 { callback: true, ..Options3::new(name) }).expect("fmi3InstantiateCoSimulation")
}

/// The spacing of doubles at `t`.
fn ulp(t: f64) -> f64 {
    f64::from_bits(t.abs().to_bits() + 1) - t.abs()
}

/// Steps of the sizes `sizes` from the host's time `t0`, each from the end
/// of the previous on the host's double clock: every one OK, and the FMU's
/// time after it within tol of the host's end. Returns the host's clock and
/// the FMU's lastSuccessfulTime at the end.
fn follow<F: Clocked>(fmu: &F, t0: f64, sizes: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (mut t, mut last) = (t0, f64::NAN);
    for (i, size) in sizes.into_iter().enumerate() {
        let (st, l) = fmu.step_clocked(t, size);
        assert_eq!(st, OK, "{}DoStep {i} ({t}, {size}): {:?}", F::FMI, fmu.take_log());
        t += size;
        last = l;
        assert!((last - t).abs() <= TOL, "{}: step {i} of {size} s ends at {last} s, the host at {t} s", F::FMI);
    }
    (t, last)
}

/// 1000 steps of 2e-8 s (each shorter than tol) reach 2e-5 s with the
/// outputs of one step of 2e-5 s; the first already advances the FMU.
fn fine_steps_add_up<F: Clocked>(fmu: &F, twin: &F) {
    fmu.init();
    let (st, last) = fmu.step_clocked(0.0, 2e-8);
    assert_eq!(st, OK, "{:?}", fmu.take_log());
    assert_eq!(last, 2e-8, "{}: a step shorter than tol is a partial step", F::FMI);
    assert!(fmu.real("pinion.theta") > 0.0, "{}: the first step of 2e-8 s turned the pinion", F::FMI);
    let (t, last) = follow(fmu, 2e-8, std::iter::repeat_n(2e-8, 999));
    assert!((t - 2e-5).abs() < 1e-18 && (last - 2e-5).abs() <= TOL, "{t} {last}");
    twin.init();
    assert_eq!(twin.step_clocked(0.0, 2e-5), (OK, 2e-5));
    // Both end on grid point 2, and the grid trajectory does not depend on
    // the communication points: the outputs are bitwise the same.
    assert_eq!(fmu.snapshot_bits(), twin.snapshot_bits(), "{}", F::FMI);
}

#[test]
fn steps_shorter_than_the_tolerance_are_partial_steps() {
    fine_steps_add_up(&Fmu::new("fine"), &Fmu::new("fine-twin"));
    fine_steps_add_up(&Fmu3::new("fine3"), &Fmu3::new("fine3-twin"));
    fine_steps_add_up(&fmu3_with_callback("fine3cb"), &fmu3_with_callback("fine3cb-twin"));
}

/// OMSimulator's run to 0.2 s: it sums 1e-4 s in doubles, arrives at
/// 0.1999999999999943 s and steps 5.7e-15 s to 0.2 s, an end that is the
/// FMU's time within rounding: OK, and nothing changes.
fn closing_step_is_of_no_length<F: Clocked>(fmu: &F) {
    fmu.init();
    let (t, last) = follow(fmu, 0.0, std::iter::repeat_n(1e-4, 2000));
    assert_eq!(t, 0.1999999999999943);
    assert!((last - 0.2).abs() <= ulp(0.2), "{}: the FMU is at grid point 0.2 s, not {last}", F::FMI);
    let before = fmu.snapshot_bits();
    assert_eq!(fmu.step_clocked(t, 0.2 - t), (OK, last), "{:?}", fmu.take_log());
    assert_eq!(fmu.snapshot_bits(), before, "{}: a step of no length changes nothing", F::FMI);
}

#[test]
fn the_closing_step_onto_the_fmus_time_is_of_no_length() {
    closing_step_is_of_no_length(&Fmu::new("close"));
    closing_step_is_of_no_length(&Fmu3::new("close3"));
    closing_step_is_of_no_length(&fmu3_with_callback("close3cb"));
}

/// Constant steps of `size` on the host's clock (i + 1) size, as a host
/// that counts its steps computes them: 10,000 steps, each OK and ending
/// within tol of the host's point.
fn constant_steps<F: Clocked>(fmu: &F, size: f64) {
    fmu.init();
    for i in 0..10_000 {
        let t = i as f64 * size;
        let next = (i + 1) as f64 * size;
        let (st, last) = fmu.step_clocked(t, next - t);
        assert_eq!(st, OK, "{}DoStep {i} of {size} s at {t} s: {:?}", F::FMI, fmu.take_log());
        assert!((last - next).abs() <= TOL, "{}: step {i} of {size} s ends at {last} s, the host at {next} s", F::FMI);
    }
}

#[test]
fn constant_steps_near_a_multiple_of_h_follow_the_hosts_clock() {
    for size in [H + 0.9 * TOL, H - 0.9 * TOL, 2.0 * H + 0.5 * TOL] {
        constant_steps(&Fmu::new("near"), size);
        constant_steps(&Fmu3::new("near3"), size);
    }
}

/// 10,000 random step sizes: a third from 1e-9 s to 1e-5 s (log-uniform),
/// a third of 1 to 3 solver.h within 2 tol, a third up to 5 solver.h.
fn random_sizes(seed: u64) -> Vec<f64> {
    let mut rng = Rng(seed);
    let mut unit = move || (rng.next() >> 11) as f64 / (1u64 << 53) as f64;
    (0..10_000)
        .map(|i| match i % 3 {
            0 => 1e-9 * math::exp(math::ln(1e4) * unit()),
            1 => (1.0 + (3.0 * unit()).floor()) * H + (unit() - 0.5) * 4.0 * TOL,
            _ => 5.0 * H * unit() + 1e-12,
        })
        .collect()
}

#[test]
fn random_step_sizes_follow_the_hosts_clock() {
    for seed in [1, 2] {
        let sizes = random_sizes(seed);
        let (f2, f3) = (Fmu::new("random"), Fmu3::new("random3"));
        f2.init();
        f3.init();
        follow(&f2, 0.0, sizes.iter().copied());
        follow(&f3, 0.0, sizes);
        // Both interfaces step alike.
        assert_eq!(f2.snapshot_bits(), f3.snapshot_bits());
    }
}
