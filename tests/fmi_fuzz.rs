//! Random fmi2 call sequences against an oracle of the FMI 2.0
//! Co-Simulation state machine. Each sequence runs in a child
//! process (fork), so a crash or a hang is seen as such; every argument
//! takes bad values too (NULL pointers, unknown or mistyped value
//! references, NaN and huge numbers, steps out of sequence, foreign or freed
//! FMU states, corrupt serialized states, unknown log categories, bad GUIDs).
//!
//! Passes when no sequence crashes or hangs, no call is answered fmi2OK
//! where the standard (or a bad argument) forbids it, and every call the
//! oracle deems valid is answered fmi2OK.
//!
//! `harness = false`: the forks need a single-threaded process.
//! GEARPAIR_FUZZ_SEQUENCES sets the number of sequences (default 5000).

mod common;
use common::fuzz::*;
use common::*;
use std::ffi::{c_char, c_int, c_void, CStr};
use std::ptr;

/// The oracle's view of the Co-Simulation state machine (FMI 2.0, 4.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum St {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
}

use St::*;

/// The states each function may be called in (FMI 2.0, the table of
/// section 4.2.4, Co-Simulation; StepInProgress, StepFailed and
/// StepCanceled cannot occur with a synchronous fmi2DoStep).
fn allowed(f: &str, s: St) -> bool {
    let all_but_fatal = true;
    match f {
        "SetDebugLogging" | "Reset" | "FMUstate" => all_but_fatal,
        "SetupExperiment" | "EnterInitializationMode" => s == Instantiated,
        "ExitInitializationMode" => s == InitializationMode,
        "Terminate" => s == StepComplete,
        "Get" | "GetDirectionalDerivative" => s != Instantiated,
        "Set" | "SetRealInputDerivatives" => matches!(s, Instantiated | InitializationMode | StepComplete),
        "GetRealOutputDerivatives" => matches!(s, StepComplete | Terminated | Error),
        "DoStep" => s == StepComplete,
        "CancelStep" => false,
        "GetStatus" => matches!(s, StepComplete | Terminated),
        _ => panic!("unknown function {f}"),
    }
}

/// What the oracle knows of one FMU state.
#[derive(Clone, Copy, Debug)]
struct Saved {
    p: *mut c_void,
    st: St,
    t: f64,
    bad_geometry: bool,
    bad_start: bool,
    run: bool,
}

struct Oracle {
    st: St,
    /// The FMU's time as the oracle tracks it (read back with fmi2GetRealStatus).
    t: f64,
    /// A parameter set that does not make a gear pair (set before initialization).
    bad_geometry: bool,
    /// A start time too large to resolve.
    bad_start: bool,
    /// The run is built and current (outputs can be read).
    run: bool,
    states: Vec<Saved>,
    freed: Vec<*mut c_void>,
}

const REAL_PARAMS: [(&str, f64, f64); 4] =
    [("te.sigma", 0.0, 2e-6), ("friction.mu0", 0.05, 0.15), ("mesh.zeta", 0.05, 0.1), ("load.c", 0.0, 5.0)];
const BAD_REALS: [f64; 5] = [f64::NAN, f64::INFINITY, -f64::INFINITY, 1e300, -1e300];

struct Seq<'a> {
    rng: Rng,
    fmu: &'a Fmu,
    other: &'a Fmu,
    o: Oracle,
    /// The calls made and the violations found.
    t: Tally,
}

impl Seq<'_> {
    fn api(&self) -> &'static Api {
        &lib().api
    }

    /// Records a call: checks the answer against the expectation and moves
    /// the oracle to Error when the FMU answered fmi2Error.
    fn check(&mut self, call: String, expect: Expect, got: c_int) {
        self.t.check(call, expect, got, self.o.st, &self.fmu.log);
        if got == ERROR {
            self.o.st = Error;
        }
    }

    /// Expect for a call of `f` whose arguments are `valid`.
    fn expect(&self, f: &str, valid: bool) -> Expect {
        Expect::when(allowed(f, self.o.st) && valid)
    }

    fn time_now(&mut self) -> f64 {
        if self.o.st != StepComplete {
            return self.o.t;
        }
        let mut t = f64::NAN;
        let st = unsafe { (self.api().fmi2GetRealStatus)(self.fmu.c, 2, &mut t) };
        self.check("GetRealStatus(LastSuccessfulTime)".into(), Expect::Ok, st);
        if st == OK {
            self.o.t = t;
        }
        self.o.t
    }

    fn setup(&mut self) {
        // 1e12 s: doubles there are 1.2e-4 s apart, coarser than the tolerance.
        let starts = [0.0, 0.0, 1.0, 1e6, -5.0, 1e12, f64::NAN];
        let start = self.rng.pick(&starts);
        let stop = match self.rng.below(4) {
            0 => None,
            1 => Some(start + 10.0),
            2 => Some(start - 1.0),
            _ => Some(f64::NAN),
        };
        let valid = start.is_finite() && start.abs() < 1e12 && stop.is_none_or(|s| s >= start);
        let e = self.expect("SetupExperiment", valid);
        let st = unsafe { (self.api().fmi2SetupExperiment)(self.fmu.c, 0, 0.0, start, stop.is_some() as c_int, stop.unwrap_or(0.0)) };
        self.check(format!("SetupExperiment({start}, {stop:?})"), e, st);
        if st == OK {
            self.o.t = start;
            self.o.bad_start = start.abs() >= 1e12;
            self.o.run = false;
        }
    }

    fn enter(&mut self) {
        let valid = !self.o.bad_geometry && !self.o.bad_start;
        let e = self.expect("EnterInitializationMode", valid);
        let st = self.fmu.enter();
        self.check("EnterInitializationMode".into(), e, st);
        if st == OK {
            self.o.st = InitializationMode;
            self.o.run = true;
        }
    }

    fn exit(&mut self) {
        let e = self.expect("ExitInitializationMode", !self.o.bad_geometry);
        let st = self.fmu.exit();
        self.check("ExitInitializationMode".into(), e, st);
        if st == OK {
            self.o.st = StepComplete;
            self.o.run = true;
        }
    }

    fn do_step(&mut self) {
        let t = self.time_now();
        let tol = 1e-7;
        let (t_c, t_ok) = match self.rng.below(8) {
            0 => (t + 5e-6, false),
            1 => (t - 1.0, false),
            2 => (f64::NAN, false),
            3 => (t + 0.5 * tol, true),
            _ => (t, true),
        };
        let (h, h_ok) = self.rng.pick(&[
            (1e-4, true),
            (1e-4, true),
            (1e-5, true),
            (3.3e-5, true),
            (2e-3, true),
            (0.0, false),
            (-1e-4, false),
            (f64::NAN, false),
            (f64::INFINITY, false),
            (1e300, false),
            (1e6, false),
        ]);
        let e = self.expect("DoStep", t_ok && h_ok);
        let st = self.fmu.step(t_c, h);
        self.check(format!("DoStep({t_c}, {h}) at {t}"), e, st);
        if st == OK {
            self.o.t = t + h;
        }
    }

    fn terminate(&mut self) {
        let e = self.expect("Terminate", true);
        let st = self.fmu.terminate();
        self.check("Terminate".into(), e, st);
        if st == OK {
            self.o.st = Terminated;
        }
    }

    fn reset(&mut self) {
        let e = self.expect("Reset", true);
        let st = self.fmu.reset();
        self.check("Reset".into(), e, st);
        if st == OK {
            self.o.st = Instantiated;
            self.o.t = 0.0;
            self.o.bad_geometry = false;
            self.o.bad_start = false;
            self.o.run = false;
        }
    }

    /// A parameter or input set before initialization ends makes the run stale.
    fn changed(&mut self, st: c_int) {
        if st == OK && matches!(self.o.st, Instantiated | InitializationMode) {
            self.o.run = false;
        }
    }

    /// A value reference: valid for the kind, of another kind, or unknown.
    fn set_values(&mut self) {
        let before_init = matches!(self.o.st, Instantiated | InitializationMode);
        match self.rng.below(6) {
            0 | 1 => {
                // An input, finite or not.
                let name = self.rng.pick(&["T_in", "T_load", "omega_in"]);
                let bad = self.rng.chance(0.3);
                let v = if bad { self.rng.pick(&BAD_REALS[..3]) } else { 1000.0 + self.rng.below(1000) as f64 };
                let e = self.expect("Set", !bad);
                let st = self.fmu.set_real(&[vr(name)], &[v]);
                self.check(format!("SetReal({name} = {v})"), e, st);
                self.changed(st);
            }
            2 => {
                // A Real parameter: fixed after initialization.
                let (name, lo, hi) = self.rng.pick(&REAL_PARAMS);
                let bad = self.rng.chance(0.3);
                let v = if bad { self.rng.pick(&BAD_REALS) } else { lo + (hi - lo) * self.rng.below(100) as f64 / 100.0 };
                let e = self.expect("Set", before_init && !bad);
                let st = self.fmu.set_real(&[vr(name)], &[v]);
                self.check(format!("SetReal({name} = {v})"), e, st);
                self.changed(st);
            }
            3 => {
                // Integer parameters: seed, pinion.z out of bounds, mesh.model.
                let (name, v, ok) = self.rng.pick(&[
                    ("seed", 7, true),
                    ("seed", -1, false),
                    ("pinion.z", 5, false),
                    ("mesh.model", 2, true),
                    ("mesh.model", 3, false),
                ]);
                let e = self.expect("Set", before_init && ok);
                let st = self.fmu.set_int(&[vr(name)], &[v]);
                self.check(format!("SetInteger({name} = {v})"), e, st);
                self.changed(st);
            }
            4 => {
                // A geometry that meshes, or one that does not (refused at initialization).
                let bad = self.rng.chance(0.5);
                let v = if bad { 0.5 } else { 1.0 };
                let e = self.expect("Set", before_init);
                let st = self.fmu.set_real(&[vr("geometry.ha")], &[v]);
                self.check(format!("SetReal(geometry.ha = {v})"), e, st);
                self.changed(st);
                if st == OK {
                    self.o.bad_geometry = bad;
                }
            }
            _ => {
                // Bad references, kinds and pointers.
                let api = self.api();
                let c = self.fmu.c;
                let (what, st) = match self.rng.below(6) {
                    0 => ("SetReal(vr 9999)", self.fmu.set_real(&[9999], &[1.0])),
                    1 => ("SetReal(output mesh.force)", self.fmu.set_real(&[vr("mesh.force")], &[1.0])),
                    2 => ("SetReal(seed, an Integer)", self.fmu.set_real(&[vr("seed")], &[3.0])),
                    3 => ("SetReal(NULL vr, n 2)", unsafe { (api.fmi2SetReal)(c, ptr::null(), 2, [1.0, 2.0].as_ptr()) }),
                    4 => ("SetBoolean(NULL values)", unsafe { (api.fmi2SetBoolean)(c, [vr("te.random")].as_ptr(), 1, ptr::null()) }),
                    _ => ("SetString(vr 1)", unsafe { (api.fmi2SetString)(c, [1].as_ptr(), 1, [c"x".as_ptr()].as_ptr()) }),
                };
                self.check(what.into(), Expect::NotOk, st);
            }
        }
    }

    fn get_values(&mut self) {
        let api = self.api();
        let c = self.fmu.c;
        let mut out = [0.0f64; 4];
        let mut iout = [0 as c_int; 4];
        // Outputs exist once the run is built; Initialization Mode builds it on demand.
        let outputs = self.o.run || (self.o.st == InitializationMode && !self.o.bad_geometry && !self.o.bad_start);
        let (what, valid, st) = match self.rng.below(7) {
            0 => ("GetReal(outputs)", outputs, unsafe {
                (api.fmi2GetReal)(c, [vr("pinion.omega"), vr("mesh.force")].as_ptr(), 2, out.as_mut_ptr())
            }),
            1 => ("GetReal(parameter, input)", true, unsafe {
                (api.fmi2GetReal)(c, [vr("solver.h"), vr("T_in")].as_ptr(), 2, out.as_mut_ptr())
            }),
            2 => ("GetInteger(mesh.contact, seed)", outputs, unsafe {
                (api.fmi2GetInteger)(c, [vr("mesh.contact"), vr("seed")].as_ptr(), 2, iout.as_mut_ptr())
            }),
            3 => ("GetReal(vr 9999)", false, unsafe { (api.fmi2GetReal)(c, [9999].as_ptr(), 1, out.as_mut_ptr()) }),
            4 => ("GetReal(NULL value)", false, unsafe { (api.fmi2GetReal)(c, [1].as_ptr(), 1, ptr::null_mut()) }),
            5 => ("GetBoolean(T_in, a Real)", false, unsafe { (api.fmi2GetBoolean)(c, [1].as_ptr(), 1, iout.as_mut_ptr()) }),
            _ => ("GetString(vr 2)", false, unsafe { (api.fmi2GetString)(c, [2].as_ptr(), 1, [ptr::null()].as_mut_ptr()) }),
        };
        // Reading in Initialization Mode builds the run: a bad geometry fails there.
        let builds = self.o.st == InitializationMode && self.o.bad_geometry;
        let e = self.expect("Get", valid && !builds);
        self.check(what.into(), e, st);
        if st == OK && self.o.st == InitializationMode {
            self.o.run = true;
        }
        if st == OK && what.starts_with("GetReal(outputs)") && !out[..2].iter().all(|v| v.is_finite()) {
            self.t.bad.push(format!("{what}: non-finite outputs {out:?}"));
        }
    }

    fn fmu_states(&mut self) {
        let api = self.api();
        let c = self.fmu.c;
        match self.rng.below(9) {
            0 | 1 => {
                let mut s = ptr::null_mut();
                let e = self.expect("FMUstate", true);
                let st = unsafe { (api.fmi2GetFMUstate)(c, &mut s) };
                self.check("GetFMUstate".into(), e, st);
                if st == OK {
                    let o = &self.o;
                    self.o.states.push(Saved { p: s, st: o.st, t: o.t, bad_geometry: o.bad_geometry, bad_start: o.bad_start, run: o.run });
                }
            }
            2 | 3 if !self.o.states.is_empty() => {
                let s = self.o.states[self.rng.below(self.o.states.len())];
                let e = self.expect("FMUstate", true);
                let st = unsafe { (api.fmi2SetFMUstate)(c, s.p) };
                self.check("SetFMUstate(own)".into(), e, st);
                if st == OK {
                    self.o.st = s.st;
                    self.o.t = s.t;
                    self.o.bad_geometry = s.bad_geometry;
                    self.o.bad_start = s.bad_start;
                    self.o.run = s.run;
                }
            }
            4 if !self.o.states.is_empty() => {
                let i = self.rng.below(self.o.states.len());
                let mut p = self.o.states[i].p;
                let e = self.expect("FMUstate", true);
                let st = unsafe { (api.fmi2FreeFMUstate)(c, &mut p) };
                self.check("FreeFMUstate(own)".into(), e, st);
                if st == OK {
                    self.o.freed.push(self.o.states.swap_remove(i).p);
                }
            }
            5 if !self.o.states.is_empty() => {
                // Serialize, then deserialize the bytes as they are or damaged.
                let s = self.o.states[self.rng.below(self.o.states.len())];
                let mut n = 0usize;
                let e = self.expect("FMUstate", true);
                let st = unsafe { (api.fmi2SerializedFMUstateSize)(c, s.p, &mut n) };
                self.check("SerializedFMUstateSize".into(), e, st);
                if st != OK {
                    return;
                }
                let mut b = vec![0u8; n];
                let st = unsafe { (api.fmi2SerializeFMUstate)(c, s.p, b.as_mut_ptr() as *mut c_char, n) };
                self.check("SerializeFMUstate".into(), self.expect("FMUstate", true), st);
                if st != OK {
                    return;
                }
                let damage = self.rng.damage(&mut b);
                let mut p = ptr::null_mut();
                let e = self.expect("FMUstate", damage == 0);
                let st = unsafe { (api.fmi2DeSerializeFMUstate)(c, b.as_ptr() as *const c_char, b.len(), &mut p) };
                self.check(format!("DeSerializeFMUstate(damage {damage})"), e, st);
                if st == OK {
                    self.o.states.push(Saved { p, ..s });
                }
            }
            6 => {
                // A freed state, another instance's, NULL: never read, always refused.
                let foreign = {
                    let mut s = ptr::null_mut();
                    let _ = unsafe { (api.fmi2GetFMUstate)(self.other.c, &mut s) };
                    s
                };
                let p = self.rng.not_own_state(&self.o.freed, self.o.states.iter().map(|s| s.p), foreign);
                let st = unsafe { (api.fmi2SetFMUstate)(c, p) };
                self.check(format!("SetFMUstate({p:?}, not this instance's)"), Expect::NotOk, st);
            }
            7 => {
                let st = unsafe { (api.fmi2GetFMUstate)(c, ptr::null_mut()) };
                self.check("GetFMUstate(NULL)".into(), Expect::NotOk, st);
            }
            _ => {
                let garbage = [0x5au8; 40];
                let mut p = ptr::null_mut();
                let st = unsafe { (api.fmi2DeSerializeFMUstate)(c, garbage.as_ptr() as *const c_char, garbage.len(), &mut p) };
                self.check("DeSerializeFMUstate(garbage)".into(), Expect::NotOk, st);
            }
        }
    }

    fn misc(&mut self) {
        let api = self.api();
        let c = self.fmu.c;
        let mut v = 0.0;
        let mut iv: c_int = 0;
        match self.rng.below(9) {
            0 => {
                let known = self.rng.chance(0.5);
                let cat: &CStr = if known { c"logEvents" } else { c"logNothing" };
                let on = self.rng.below(2) as c_int;
                let e = if !allowed("SetDebugLogging", self.o.st) {
                    Expect::NotOk
                } else if known {
                    Expect::Ok
                } else {
                    Expect::Warning
                };
                let st = unsafe { (api.fmi2SetDebugLogging)(c, on, 1, [cat.as_ptr()].as_ptr()) };
                self.check(format!("SetDebugLogging({on}, {cat:?})"), e, st);
                // Keep errors visible: the oracle reads the log on a violation.
                let _ = unsafe { (api.fmi2SetDebugLogging)(c, 1, 1, [c"logStatusError".as_ptr()].as_ptr()) };
            }
            1 => {
                let st = unsafe { (api.fmi2SetDebugLogging)(c, 1, 3, ptr::null()) };
                self.check("SetDebugLogging(NULL categories, n 3)".into(), Expect::NotOk, st);
            }
            2 => {
                let (order, ok) = self.rng.pick(&[(1, true), (2, false), (0, false)]);
                let value = if self.rng.chance(0.2) { f64::NAN } else { 10.0 };
                let e = self.expect("SetRealInputDerivatives", ok && value.is_finite());
                let st = unsafe { (api.fmi2SetRealInputDerivatives)(c, [vr("T_in")].as_ptr(), 1, [order].as_ptr(), [value].as_ptr()) };
                self.check(format!("SetRealInputDerivatives(order {order}, {value})"), e, st);
                self.changed(st);
            }
            3 => {
                // maxOutputDerivativeOrder = 1: pinion.omega's first derivative
                // exists once the run is built; pinion.alpha has none; order 2 never.
                let (vr_d, order, ok) = self.rng.pick(&[(11, 1, true), (10, 1, true), (12, 1, false), (11, 2, false)]);
                let e = self.expect("GetRealOutputDerivatives", ok && self.o.run);
                let st = unsafe { (api.fmi2GetRealOutputDerivatives)(c, [vr_d].as_ptr(), 1, [order].as_ptr(), &mut v) };
                self.check(format!("GetRealOutputDerivatives(vr {vr_d}, order {order})"), e, st);
            }
            4 => {
                let st = unsafe { (api.fmi2GetDirectionalDerivative)(c, [51].as_ptr(), 1, [1].as_ptr(), 1, [1.0].as_ptr(), &mut v) };
                self.check("GetDirectionalDerivative".into(), Expect::NotOk, st);
            }
            5 => {
                let st = unsafe { (api.fmi2CancelStep)(c) };
                self.check("CancelStep".into(), Expect::NotOk, st);
            }
            6 => {
                let e = self.expect("GetStatus", true);
                let st = unsafe { (api.fmi2GetBooleanStatus)(c, 3, &mut iv) };
                self.check("GetBooleanStatus(Terminated)".into(), e, st);
            }
            7 => {
                // Status kinds the slave has no value for: never fmi2OK.
                let st = unsafe { (api.fmi2GetStatus)(c, 0, &mut iv) };
                self.check("GetStatus(DoStepStatus)".into(), Expect::NotOk, st);
                if st == ERROR {
                    self.o.st = Error;
                }
            }
            _ => {
                let st = unsafe { (api.fmi2GetRealStatus)(c, 2, ptr::null_mut()) };
                self.check("GetRealStatus(NULL)".into(), Expect::NotOk, st);
            }
        }
    }

    /// Instantiation with bad arguments: NULL, never a crash.
    fn instantiate_badly(&mut self) {
        let g = &lib().guid;
        let (name, ty, guid, ok): (&CStr, c_int, &CStr, bool) = match self.rng.below(4) {
            0 => (c"", CO_SIMULATION, g, false),
            1 => (c"x", MODEL_EXCHANGE, g, false),
            2 => (c"x", CO_SIMULATION, c"{not-the-guid}", false),
            _ => (c"x%s%n", CO_SIMULATION, g, true),
        };
        let r = Fmu::try_new_c(name, ty, guid, Some(c"http://nowhere/"), false);
        self.t.calls += 1;
        if r.is_ok() != ok {
            self.t.bad.push(format!("Instantiate({name:?}, {ty}, {guid:?}): {}", if ok { "refused" } else { "accepted" }));
        }
    }

    fn step(&mut self) {
        // Sequences mostly follow the life cycle, with every other call mixed in.
        let w = self.rng.below(100);
        match (self.o.st, w) {
            (Instantiated, 0..=29) => {
                if self.rng.chance(0.3) {
                    self.setup();
                }
                self.enter();
            }
            (InitializationMode, 0..=39) => self.exit(),
            (StepComplete, 0..=44) => self.do_step(),
            (_, 0..=4) => self.do_step(),
            (_, 5..=7) => self.terminate(),
            (_, 8..=12) => self.reset(),
            (_, 13..=14) => self.setup(),
            (_, 15..=16) => self.enter(),
            (_, 17..=18) => self.exit(),
            (_, 19..=34) => self.set_values(),
            (_, 35..=49) => self.get_values(),
            (_, 50..=69) => self.fmu_states(),
            (_, 70..=94) => self.misc(),
            _ => self.instantiate_badly(),
        }
    }
}

/// One sequence in this (child) process; the exit code says how it went.
fn run_sequence(seed: u64, calls: usize) -> i32 {
    let fmu = Fmu::try_new("fuzz", CO_SIMULATION, &lib().guid, Some(&resource_uri()), false).expect("instantiate");
    let other = Fmu::new("other");
    let o = Oracle { st: Instantiated, t: 0.0, bad_geometry: false, bad_start: false, run: false, states: Vec::new(), freed: Vec::new() };
    let mut s = Seq { rng: Rng(seed), fmu: &fmu, other: &other, o, t: Tally::default() };
    for _ in 0..calls {
        s.step();
        if !s.t.bad.is_empty() {
            break;
        }
    }
    // Half the sequences leave their FMU states to fmi2FreeInstance.
    if seed.is_multiple_of(2) {
        for st in std::mem::take(&mut s.o.states) {
            let mut p = st.p;
            let _ = unsafe { (lib().api.fmi2FreeFMUstate)(fmu.c, &mut p) };
        }
    }
    s.t.exit_code(seed)
}

fn main() {
    // Load the library and build the variable table before forking.
    drop(Fmu::new("warm-up"));
    fork_sequences("fmi_fuzz", 0x6765_6172_7061_6972, run_sequence);
}
