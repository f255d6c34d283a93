//! Random fmi3 call sequences against an oracle of the FMI 3.0
//! Co-Simulation state machine, as tests/fmi_fuzz.rs does for
//! FMI 2.0. Each sequence runs in a child process (fork), so a crash or a
//! hang is seen as such; arguments take bad values (NULL pointers, unknown
//! or mistyped value references, NaN and huge numbers, steps out of
//! sequence, foreign or freed FMU states, corrupt serialized states), the
//! functions of what GearPair is not are called, and half the sequences
//! step with an intermediate-update callback that reads outputs, asks for
//! early returns or makes a call that is not allowed inside it.
//!
//! Passes when no sequence crashes or hangs, no call is answered fmi3OK
//! where the standard (or a bad argument) forbids it, and every call the
//! oracle deems valid is answered fmi3OK.
//!
//! `harness = false`: the forks need a single-threaded process.
//! GEARPAIR_FUZZ_SEQUENCES sets the number of sequences (default 5000).

mod common;
use common::fuzz::*;
use common::*;
use std::ffi::{c_int, c_void};
use std::ptr;
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Arc;

/// The oracle's view of the FMI 3.0 Co-Simulation state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum St {
    Instantiated,
    Configuration,
    Initialization,
    Step,
    Terminated,
    Error,
}

use St::*;

/// The states each function may be called in (FMI 3.0, 2.3 and 4.2.1;
/// no Event Mode, no clocks, no structural parameters).
fn allowed(f: &str, s: St) -> bool {
    match f {
        "SetDebugLogging" | "Reset" => true,
        "FMUstate" => s != Configuration,
        "EnterConfigurationMode" | "EnterInitializationMode" => s == Instantiated,
        "ExitConfigurationMode" => s == Configuration,
        "ExitInitializationMode" => s == Initialization,
        "Terminate" | "DoStep" => s == Step,
        "Get" => matches!(s, Initialization | Step | Terminated | Error),
        "Set" => matches!(s, Instantiated | Initialization | Step),
        "GetOutputDerivatives" => matches!(s, Step | Terminated | Error),
        "Never" => false,
        _ => panic!("unknown function {f}"),
    }
}

/// What the callback does in the next step (the host's choice).
const QUIET: u8 = 0;
const EARLY: u8 = 1;
const ILLEGAL: u8 = 2;

#[derive(Clone, Copy, Debug)]
struct Saved {
    p: *mut c_void,
    st: St,
    t: f64,
    run: bool,
    bad_geometry: bool,
}

struct Oracle {
    st: St,
    t: f64,
    /// The run is built and current.
    run: bool,
    bad_geometry: bool,
    states: Vec<Saved>,
    freed: Vec<*mut c_void>,
}

struct Seq<'a> {
    rng: Rng,
    fmu: &'a Fmu3,
    other: &'a Fmu3,
    /// The callback's behaviour (shared with the callback closure), if there is one.
    mode: Option<Arc<AtomicU8>>,
    o: Oracle,
    /// The calls made and the violations found.
    t: Tally,
}

const REAL_PARAMS: [(&str, f64, f64); 3] = [("te.sigma", 0.0, 2e-6), ("friction.mu0", 0.05, 0.15), ("load.c", 0.0, 5.0)];
const BAD_REALS: [f64; 4] = [f64::NAN, f64::INFINITY, 1e300, -1e300];

impl Seq<'_> {
    fn api(&self) -> &'static Api3 {
        &lib().api3
    }

    fn check(&mut self, call: String, expect: Expect, got: c_int) {
        self.t.check(call, expect, got, self.o.st, &self.fmu.host.log);
        if got == ERROR {
            self.o.st = Error;
        }
    }

    fn expect(&self, f: &str, valid: bool) -> Expect {
        Expect::when(allowed(f, self.o.st) && valid)
    }

    fn enter(&mut self) {
        let start = self.rng.pick(&[0.0, 0.0, 1.0, 1e6, -5.0, 1e12, f64::NAN]);
        let stop = self.rng.pick(&[None, Some(start + 10.0), Some(start - 1.0)]);
        let valid = start.is_finite() && start.abs() < 1e12 && stop.is_none_or(|s| s >= start) && !self.o.bad_geometry;
        let e = self.expect("EnterInitializationMode", valid);
        let st = self.fmu.enter(start, stop);
        self.check(format!("EnterInitializationMode({start}, {stop:?})"), e, st);
        if st == OK {
            self.o.st = Initialization;
            self.o.t = start;
            self.o.run = true;
        }
    }

    fn exit(&mut self) {
        let e = self.expect("ExitInitializationMode", !self.o.bad_geometry);
        let st = self.fmu.exit();
        self.check("ExitInitializationMode".into(), e, st);
        if st == OK {
            self.o.st = Step;
        }
    }

    fn do_step(&mut self) {
        let t = self.o.t;
        let (t_c, t_ok) = self.rng.pick(&[(t, true), (t, true), (t + 5e-8, true), (t + 5e-6, false), (f64::NAN, false)]);
        let (h, h_ok) =
            self.rng.pick(&[(1e-4, true), (1e-5, true), (3.3e-5, true), (2e-3, true), (0.0, false), (-1e-4, false), (1e300, false)]);
        let mode = self.mode.as_ref().map(|m| {
            let v = self.rng.pick(&[QUIET, QUIET, EARLY, ILLEGAL]);
            m.store(v, Ordering::SeqCst);
            v
        });
        let e = self.expect("DoStep", t_ok && h_ok && mode != Some(ILLEGAL));
        let s = self.fmu.do_step(t_c, h);
        self.check(format!("DoStep({t_c}, {h}) at {t}, callback {mode:?}"), e, s.status);
        if s.status == OK {
            // An early return only on request, before the end; else the end.
            let (end, last) = (t + h, s.last_successful_time);
            let fine = if s.early_return { mode == Some(EARLY) && last < end - 1e-7 } else { (last - end).abs() <= 1e-7 };
            if !fine || s.event_handling_needed || s.terminate {
                self.t.bad.push(format!("DoStep({t_c}, {h}) at {t}, callback {mode:?}: answered {s:?}"));
            }
            self.o.t = s.last_successful_time;
        }
    }

    fn reset(&mut self) {
        let st = self.fmu.reset();
        self.check("Reset".into(), self.expect("Reset", true), st);
        if st == OK {
            self.o = Oracle { states: std::mem::take(&mut self.o.states), freed: std::mem::take(&mut self.o.freed), ..fresh() };
        }
    }

    fn configuration(&mut self) {
        let api = self.api();
        let (f, st) = if self.rng.below(2) == 0 {
            ("EnterConfigurationMode", unsafe { (api.fmi3EnterConfigurationMode)(self.fmu.c) })
        } else {
            ("ExitConfigurationMode", unsafe { (api.fmi3ExitConfigurationMode)(self.fmu.c) })
        };
        self.check(f.into(), self.expect(f, true), st);
        if st == OK {
            self.o.st = if f == "EnterConfigurationMode" { Configuration } else { Instantiated };
        }
    }

    fn set_values(&mut self) {
        let before_init = matches!(self.o.st, Instantiated | Initialization);
        match self.rng.below(5) {
            0 | 1 => {
                let name = self.rng.pick(&["T_in", "T_load", "omega_in"]);
                let bad = self.rng.below(3) == 0;
                let v = if bad { self.rng.pick(&BAD_REALS[..2]) } else { 1000.0 + self.rng.below(1000) as f64 };
                let st = self.fmu.set_f64(&[vr(name)], &[v]);
                self.check(format!("SetFloat64({name} = {v})"), self.expect("Set", !bad), st);
                self.changed(st);
            }
            2 => {
                let (name, lo, hi) = self.rng.pick(&REAL_PARAMS);
                let bad = self.rng.below(3) == 0;
                let v = if bad { self.rng.pick(&BAD_REALS) } else { lo + (hi - lo) * self.rng.below(100) as f64 / 100.0 };
                let st = self.fmu.set_f64(&[vr(name)], &[v]);
                self.check(format!("SetFloat64({name} = {v})"), self.expect("Set", before_init && !bad), st);
                self.changed(st);
            }
            3 => {
                let bad = self.rng.below(2) == 0;
                let st = self.fmu.set_f64(&[vr("geometry.ha")], &[if bad { 0.5 } else { 1.0 }]);
                self.check(format!("SetFloat64(geometry.ha, bad {bad})"), self.expect("Set", before_init), st);
                self.changed(st);
                if st == OK {
                    self.o.bad_geometry = bad;
                }
            }
            _ => {
                let api = self.api();
                let c = self.fmu.c;
                let (what, st) = match self.rng.below(6) {
                    0 => ("SetFloat64(vr 9999)", self.fmu.set_f64(&[9999], &[1.0])),
                    1 => ("SetFloat64(time)", self.fmu.set_f64(&[0], &[1.0])),
                    2 => ("SetInt32(T_in, a Float64)", self.fmu.set_i32(&[1], &[3])),
                    3 => ("SetFloat64(nValues 0)", unsafe { (api.fmi3SetFloat64)(c, [1].as_ptr(), 1, [1.0].as_ptr(), 0) }),
                    4 => ("SetBoolean(NULL values)", unsafe { (api.fmi3SetBoolean)(c, [118].as_ptr(), 1, ptr::null(), 1) }),
                    _ => ("SetUInt64(seed)", unsafe { (api.fmi3SetUInt64)(c, [117].as_ptr(), 1, [1].as_ptr(), 1) }),
                };
                self.check(what.into(), Expect::NotOk, st);
            }
        }
    }

    fn changed(&mut self, st: c_int) {
        if st == OK && matches!(self.o.st, Instantiated | Initialization) {
            self.o.run = false;
        }
    }

    fn get_values(&mut self) {
        let api = self.api();
        let c = self.fmu.c;
        let outputs = self.o.run || (self.o.st == Initialization && !self.o.bad_geometry);
        let builds = self.o.st == Initialization && self.o.bad_geometry;
        let (what, valid, st) = match self.rng.below(7) {
            0 => ("GetFloat64(outputs, time)", outputs, self.fmu.get_f64_status(&[11, 51, 0]).0),
            1 => ("GetFloat64(parameter, input)", true, self.fmu.get_f64_status(&[116, 1]).0),
            2 => ("GetInt32(mesh.contact, seed)", outputs, unsafe { (api.fmi3GetInt32)(c, [59, 117].as_ptr(), 2, [0; 2].as_mut_ptr(), 2) }),
            3 => ("GetFloat64(vr 9999)", false, self.fmu.get_f64_status(&[9999]).0),
            4 => ("GetFloat64(NULL values)", false, unsafe { (api.fmi3GetFloat64)(c, [1].as_ptr(), 1, ptr::null_mut(), 1) }),
            5 => ("GetInt8(T_in)", false, unsafe { (api.fmi3GetInt8)(c, [1].as_ptr(), 1, [0].as_mut_ptr(), 1) }),
            _ => {
                let (vr_d, order, ok) = self.rng.pick(&[(11, 1, true), (50, 1, true), (12, 1, false), (11, 2, false), (1, 1, false)]);
                let e = self.expect("GetOutputDerivatives", ok && self.o.run);
                let st = unsafe { (api.fmi3GetOutputDerivatives)(c, [vr_d].as_ptr(), 1, [order].as_ptr(), [0.0].as_mut_ptr(), 1) };
                self.check(format!("GetOutputDerivatives(vr {vr_d}, order {order})"), e, st);
                return;
            }
        };
        let e = self.expect("Get", valid && !builds);
        self.check(what.into(), e, st);
        if st == OK && self.o.st == Initialization {
            self.o.run = true;
        }
    }

    fn fmu_states(&mut self) {
        let api = self.api();
        let c = self.fmu.c;
        match self.rng.below(7) {
            0 | 1 => {
                let mut s = ptr::null_mut();
                let st = unsafe { (api.fmi3GetFMUState)(c, &mut s) };
                self.check("GetFMUState".into(), self.expect("FMUstate", true), st);
                if st == OK {
                    let o = &self.o;
                    self.o.states.push(Saved { p: s, st: o.st, t: o.t, run: o.run, bad_geometry: o.bad_geometry });
                }
            }
            2 if !self.o.states.is_empty() => {
                let s = self.o.states[self.rng.below(self.o.states.len())];
                let st = unsafe { (api.fmi3SetFMUState)(c, s.p) };
                self.check("SetFMUState(own)".into(), self.expect("FMUstate", true), st);
                if st == OK {
                    (self.o.st, self.o.t, self.o.run, self.o.bad_geometry) = (s.st, s.t, s.run, s.bad_geometry);
                }
            }
            3 if !self.o.states.is_empty() => {
                let i = self.rng.below(self.o.states.len());
                let mut p = self.o.states[i].p;
                let st = unsafe { (api.fmi3FreeFMUState)(c, &mut p) };
                self.check("FreeFMUState(own)".into(), self.expect("FMUstate", true), st);
                if st == OK {
                    self.o.freed.push(self.o.states.swap_remove(i).p);
                }
            }
            4 if !self.o.states.is_empty() => {
                let s = self.o.states[self.rng.below(self.o.states.len())];
                let mut n = 0usize;
                let st = unsafe { (api.fmi3SerializedFMUStateSize)(c, s.p, &mut n) };
                self.check("SerializedFMUStateSize".into(), self.expect("FMUstate", true), st);
                if st != OK {
                    return;
                }
                let mut b = vec![0u8; n];
                let st = unsafe { (api.fmi3SerializeFMUState)(c, s.p, b.as_mut_ptr(), n) };
                self.check("SerializeFMUState".into(), self.expect("FMUstate", true), st);
                let damage = self.rng.damage(&mut b);
                let mut p = ptr::null_mut();
                let st = unsafe { (api.fmi3DeserializeFMUState)(c, b.as_ptr(), b.len(), &mut p) };
                self.check(format!("DeserializeFMUState(damage {damage})"), self.expect("FMUstate", damage == 0), st);
                if st == OK {
                    self.o.states.push(Saved { p, ..s });
                }
            }
            5 => {
                let foreign = self.other.get_state();
                let p = self.rng.not_own_state(&self.o.freed, self.o.states.iter().map(|s| s.p), foreign);
                let st = unsafe { (api.fmi3SetFMUState)(c, p) };
                self.check(format!("SetFMUState({p:?}, not this instance's)"), Expect::NotOk, st);
            }
            _ => {
                let garbage = [0x5au8; 40];
                let mut p = ptr::null_mut();
                let st = unsafe { (api.fmi3DeserializeFMUState)(c, garbage.as_ptr(), garbage.len(), &mut p) };
                self.check("DeserializeFMUState(garbage)".into(), Expect::NotOk, st);
            }
        }
    }

    /// The functions of what GearPair is not, and the rest: never fmi3OK but for logging.
    fn misc(&mut self) {
        let api = self.api();
        let c = self.fmu.c;
        let (what, expect, st) = match self.rng.below(8) {
            0 => ("SetDebugLogging(logEvents)", self.expect("SetDebugLogging", true), unsafe {
                (api.fmi3SetDebugLogging)(c, 1, 1, [c"logStatusError".as_ptr()].as_ptr())
            }),
            1 => ("EnterEventMode", Expect::NotOk, unsafe { (api.fmi3EnterEventMode)(c) }),
            2 => ("EnterStepMode", Expect::NotOk, unsafe { (api.fmi3EnterStepMode)(c) }),
            3 => ("GetClock", Expect::NotOk, unsafe { (api.fmi3GetClock)(c, [1].as_ptr(), 1, &mut 0) }),
            4 => ("SetTime", Expect::NotOk, unsafe { (api.fmi3SetTime)(c, 0.0) }),
            5 => ("GetNumberOfVariableDependencies", Expect::NotOk, unsafe { (api.fmi3GetNumberOfVariableDependencies)(c, 11, &mut 0) }),
            6 => ("GetDirectionalDerivative", Expect::NotOk, unsafe {
                (api.fmi3GetDirectionalDerivative)(c, [11].as_ptr(), 1, [1].as_ptr(), 1, [1.0].as_ptr(), 1, &mut 0.0, 1)
            }),
            _ => ("ActivateModelPartition", Expect::NotOk, unsafe { (api.fmi3ActivateModelPartition)(c, 1, 0.0) }),
        };
        self.check(what.into(), expect, st);
    }

    fn step(&mut self) {
        let w = self.rng.below(100);
        match (self.o.st, w) {
            (Instantiated, 0..=29) => self.enter(),
            (Initialization, 0..=39) => self.exit(),
            (Step, 0..=44) => self.do_step(),
            (_, 0..=4) => self.do_step(),
            (_, 5..=7) => {
                let st = self.fmu.terminate();
                self.check("Terminate".into(), self.expect("Terminate", true), st);
                if st == OK {
                    self.o.st = Terminated;
                }
            }
            (_, 8..=12) => self.reset(),
            (_, 13..=15) => self.configuration(),
            (_, 16..=17) => self.enter(),
            (_, 18..=19) => self.exit(),
            (_, 20..=39) => self.set_values(),
            (_, 40..=59) => self.get_values(),
            (_, 60..=79) => self.fmu_states(),
            _ => self.misc(),
        }
    }
}

fn fresh() -> Oracle {
    Oracle { st: Instantiated, t: 0.0, run: false, bad_geometry: false, states: Vec::new(), freed: Vec::new() }
}

/// The callback of a sequence: reads the pinion speed; per step, as the
/// sequence says: nothing more, an early return at the next grid point but
/// one, or a DoStep from inside (not allowed: the step fails).
fn install_callback(fmu: &Fmu3, mode: Arc<AtomicU8>) {
    fmu.on_update(move |c, u| {
        if u.get_allowed {
            let _ = unsafe { (lib().api3.fmi3GetFloat64)(c, [11].as_ptr(), 1, [0.0].as_mut_ptr(), 1) };
        }
        match mode.load(Ordering::SeqCst) {
            EARLY if u.can_return_early => {
                mode.store(QUIET, Ordering::SeqCst);
                Some(u.time + 1e-5)
            }
            ILLEGAL => {
                let (mut a, mut b, mut e, mut t) = (0u8, 0u8, 0u8, 0.0);
                let _ = unsafe { (lib().api3.fmi3DoStep)(c, u.time, 1e-5, 0, &mut a, &mut b, &mut e, &mut t) };
                None
            }
            _ => None,
        }
    });
}

fn run_sequence(seed: u64, calls: usize) -> i32 {
    let with_callback = seed % 2 == 1;
    let o = if with_callback { Options3::updating("fuzz", &[11, 1]) } else { Options3::new("fuzz") };
    let fmu = Fmu3::try_new(o).expect("instantiate");
    let other = Fmu3::new("other");
    let mode = with_callback.then(|| Arc::new(AtomicU8::new(QUIET)));
    if let Some(m) = &mode {
        install_callback(&fmu, m.clone());
    }
    let mut s = Seq { rng: Rng(seed), fmu: &fmu, other: &other, mode, o: fresh(), t: Tally::default() };
    for _ in 0..calls {
        s.step();
        if !s.t.bad.is_empty() {
            break;
        }
    }
    s.t.exit_code(seed)
}

fn main() {
    drop(Fmu3::new("warm-up"));
    fork_sequences("fmi3_fuzz", 0x6765_6172_3366_6d69, run_sequence);
}
