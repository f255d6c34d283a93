//! Test helper: loads the built GearPair cdylib with dlopen and drives it
//! only through the FMI 2.0 and FMI 3.0 C APIs, as an importer does
//! ([`Fmu`] for FMI 2.0, [`Fmu3`] for FMI 3.0). What the tests of the two
//! interfaces do alike is in [`both`] (re-exported here), [`fuzz`] and
//! [`xml`].

// Each test binary includes this module and uses only part of it.
#![allow(dead_code, non_snake_case)]

pub mod both;
pub mod fuzz;
pub mod xml;

// Not every test binary drives an instance through the shared helpers.
#[allow(unused_imports)]
pub use both::*;

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::path::PathBuf;
use std::ptr;
use std::sync::{Mutex, OnceLock};

pub const OK: c_int = 0;
pub const WARNING: c_int = 1;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const FATAL: c_int = 4;

pub const MODEL_EXCHANGE: c_int = 0;
pub const CO_SIMULATION: c_int = 1;

type Comp = *mut c_void;
type Vr = c_uint;

/// The logger as the test defines it: only the fixed arguments of the C
/// variadic `fmi2CallbackLogger` (ABI-compatible for reading them; the FMU
/// passes preformatted text and no further arguments).
pub type LoggerFn = extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

#[repr(C)]
pub struct Callbacks {
    pub logger: Option<LoggerFn>,
    pub allocate: Option<extern "C" fn(usize, usize) -> *mut c_void>,
    pub free: Option<extern "C" fn(*mut c_void)>,
    pub step_finished: Option<extern "C" fn(*mut c_void, c_int)>,
    pub env: *mut c_void,
}

#[derive(Clone, Debug)]
pub struct Entry {
    pub instance: String,
    /// The instance name as the FMU passed it, byte for byte.
    pub instance_bytes: Vec<u8>,
    pub status: c_int,
    pub category: String,
    pub message: String,
}

/// What one instance logged.
#[derive(Default)]
pub struct Log(pub Mutex<Vec<Entry>>);

impl Log {
    pub fn take(&self) -> Vec<Entry> {
        std::mem::take(&mut *self.0.lock().unwrap())
    }

    /// The same, for tests that look at the raw bytes.
    pub fn take_raw(&self) -> Vec<Entry> {
        self.take()
    }
}

unsafe fn s(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".into()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}

pub extern "C" fn logger(env: *mut c_void, name: *const c_char, status: c_int, category: *const c_char, message: *const c_char) {
    // SAFETY: env is the Log the test passed as componentEnvironment.
    let log = unsafe { &*(env as *const Log) };
    let bytes = if name.is_null() { Vec::new() } else { unsafe { CStr::from_ptr(name) }.to_bytes().to_vec() };
    let e = unsafe { Entry { instance: s(name), instance_bytes: bytes, status, category: s(category), message: s(message) } };
    log.0.lock().unwrap().push(e);
}

macro_rules! fns {
    ($api:ident; $($name:ident : fn($($a:ty),*) $(-> $r:ty)?;)*) => {
        pub struct $api { $(pub $name: unsafe extern "C" fn($($a),*) $(-> $r)?,)* }
        impl $api {
            /// The names of every function of the table.
            pub const NAMES: &'static [&'static str] = &[$(stringify!($name)),*];

            unsafe fn load(h: *mut c_void) -> $api {
                $api { $($name: {
                    let n = CString::new(stringify!($name)).unwrap();
                    let p = libc::dlsym(h, n.as_ptr());
                    assert!(!p.is_null(), "symbol {} missing", stringify!($name));
                    std::mem::transmute::<*mut c_void, unsafe extern "C" fn($($a),*) $(-> $r)?>(p)
                },)* }
            }
        }
    };
}

fns! {
    Api;
    fmi2GetTypesPlatform: fn() -> *const c_char;
    fmi2GetVersion: fn() -> *const c_char;
    fmi2SetDebugLogging: fn(Comp, c_int, usize, *const *const c_char) -> c_int;
    fmi2Instantiate: fn(*const c_char, c_int, *const c_char, *const c_char, *const Callbacks, c_int, c_int) -> Comp;
    fmi2FreeInstance: fn(Comp);
    fmi2SetupExperiment: fn(Comp, c_int, f64, f64, c_int, f64) -> c_int;
    fmi2EnterInitializationMode: fn(Comp) -> c_int;
    fmi2ExitInitializationMode: fn(Comp) -> c_int;
    fmi2Terminate: fn(Comp) -> c_int;
    fmi2Reset: fn(Comp) -> c_int;
    fmi2GetReal: fn(Comp, *const Vr, usize, *mut f64) -> c_int;
    fmi2GetInteger: fn(Comp, *const Vr, usize, *mut c_int) -> c_int;
    fmi2GetBoolean: fn(Comp, *const Vr, usize, *mut c_int) -> c_int;
    fmi2GetString: fn(Comp, *const Vr, usize, *mut *const c_char) -> c_int;
    fmi2SetReal: fn(Comp, *const Vr, usize, *const f64) -> c_int;
    fmi2SetInteger: fn(Comp, *const Vr, usize, *const c_int) -> c_int;
    fmi2SetBoolean: fn(Comp, *const Vr, usize, *const c_int) -> c_int;
    fmi2SetString: fn(Comp, *const Vr, usize, *const *const c_char) -> c_int;
    fmi2GetFMUstate: fn(Comp, *mut *mut c_void) -> c_int;
    fmi2SetFMUstate: fn(Comp, *mut c_void) -> c_int;
    fmi2FreeFMUstate: fn(Comp, *mut *mut c_void) -> c_int;
    fmi2SerializedFMUstateSize: fn(Comp, *mut c_void, *mut usize) -> c_int;
    fmi2SerializeFMUstate: fn(Comp, *mut c_void, *mut c_char, usize) -> c_int;
    fmi2DeSerializeFMUstate: fn(Comp, *const c_char, usize, *mut *mut c_void) -> c_int;
    fmi2GetDirectionalDerivative: fn(Comp, *const Vr, usize, *const Vr, usize, *const f64, *mut f64) -> c_int;
    fmi2SetRealInputDerivatives: fn(Comp, *const Vr, usize, *const c_int, *const f64) -> c_int;
    fmi2GetRealOutputDerivatives: fn(Comp, *const Vr, usize, *const c_int, *mut f64) -> c_int;
    fmi2DoStep: fn(Comp, f64, f64, c_int) -> c_int;
    fmi2CancelStep: fn(Comp) -> c_int;
    fmi2GetStatus: fn(Comp, c_int, *mut c_int) -> c_int;
    fmi2GetRealStatus: fn(Comp, c_int, *mut f64) -> c_int;
    fmi2GetIntegerStatus: fn(Comp, c_int, *mut c_int) -> c_int;
    fmi2GetBooleanStatus: fn(Comp, c_int, *mut c_int) -> c_int;
    fmi2GetStringStatus: fn(Comp, c_int, *mut *const c_char) -> c_int;
}

/// fmi3InstantiateCoSimulation's callbacks as the test defines them (C
/// `bool` arguments as bytes).
pub type Logger3Fn = extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);
pub type UpdateFn = extern "C" fn(*mut c_void, f64, u8, u8, u8, u8, *mut u8, *mut f64);

type B = u8;

fns! {
    Api3;
    fmi3GetVersion: fn() -> *const c_char;
    fmi3SetDebugLogging: fn(Comp, B, usize, *const *const c_char) -> c_int;
    fmi3InstantiateModelExchange: fn(*const c_char, *const c_char, *const c_char, B, B, *mut c_void, Option<Logger3Fn>) -> Comp;
    fmi3InstantiateCoSimulation: fn(*const c_char, *const c_char, *const c_char, B, B, B, B, *const Vr, usize, *mut c_void, Option<Logger3Fn>, Option<UpdateFn>) -> Comp;
    fmi3InstantiateScheduledExecution: fn(*const c_char, *const c_char, *const c_char, B, B, *mut c_void, Option<Logger3Fn>, *const c_void, *const c_void, *const c_void) -> Comp;
    fmi3FreeInstance: fn(Comp);
    fmi3EnterInitializationMode: fn(Comp, B, f64, f64, B, f64) -> c_int;
    fmi3ExitInitializationMode: fn(Comp) -> c_int;
    fmi3EnterEventMode: fn(Comp) -> c_int;
    fmi3Terminate: fn(Comp) -> c_int;
    fmi3Reset: fn(Comp) -> c_int;
    fmi3GetFloat32: fn(Comp, *const Vr, usize, *mut f32, usize) -> c_int;
    fmi3GetFloat64: fn(Comp, *const Vr, usize, *mut f64, usize) -> c_int;
    fmi3GetInt8: fn(Comp, *const Vr, usize, *mut i8, usize) -> c_int;
    fmi3GetUInt8: fn(Comp, *const Vr, usize, *mut u8, usize) -> c_int;
    fmi3GetInt16: fn(Comp, *const Vr, usize, *mut i16, usize) -> c_int;
    fmi3GetUInt16: fn(Comp, *const Vr, usize, *mut u16, usize) -> c_int;
    fmi3GetInt32: fn(Comp, *const Vr, usize, *mut i32, usize) -> c_int;
    fmi3GetUInt32: fn(Comp, *const Vr, usize, *mut u32, usize) -> c_int;
    fmi3GetInt64: fn(Comp, *const Vr, usize, *mut i64, usize) -> c_int;
    fmi3GetUInt64: fn(Comp, *const Vr, usize, *mut u64, usize) -> c_int;
    fmi3GetBoolean: fn(Comp, *const Vr, usize, *mut B, usize) -> c_int;
    fmi3GetString: fn(Comp, *const Vr, usize, *mut *const c_char, usize) -> c_int;
    fmi3GetBinary: fn(Comp, *const Vr, usize, *mut usize, *mut *const u8, usize) -> c_int;
    fmi3GetClock: fn(Comp, *const Vr, usize, *mut B) -> c_int;
    fmi3SetFloat32: fn(Comp, *const Vr, usize, *const f32, usize) -> c_int;
    fmi3SetFloat64: fn(Comp, *const Vr, usize, *const f64, usize) -> c_int;
    fmi3SetInt8: fn(Comp, *const Vr, usize, *const i8, usize) -> c_int;
    fmi3SetUInt8: fn(Comp, *const Vr, usize, *const u8, usize) -> c_int;
    fmi3SetInt16: fn(Comp, *const Vr, usize, *const i16, usize) -> c_int;
    fmi3SetUInt16: fn(Comp, *const Vr, usize, *const u16, usize) -> c_int;
    fmi3SetInt32: fn(Comp, *const Vr, usize, *const i32, usize) -> c_int;
    fmi3SetUInt32: fn(Comp, *const Vr, usize, *const u32, usize) -> c_int;
    fmi3SetInt64: fn(Comp, *const Vr, usize, *const i64, usize) -> c_int;
    fmi3SetUInt64: fn(Comp, *const Vr, usize, *const u64, usize) -> c_int;
    fmi3SetBoolean: fn(Comp, *const Vr, usize, *const B, usize) -> c_int;
    fmi3SetString: fn(Comp, *const Vr, usize, *const *const c_char, usize) -> c_int;
    fmi3SetBinary: fn(Comp, *const Vr, usize, *const usize, *const *const u8, usize) -> c_int;
    fmi3SetClock: fn(Comp, *const Vr, usize, *const B) -> c_int;
    fmi3GetNumberOfVariableDependencies: fn(Comp, Vr, *mut usize) -> c_int;
    fmi3GetVariableDependencies: fn(Comp, Vr, *mut usize, *mut Vr, *mut usize, *mut c_int, usize) -> c_int;
    fmi3GetFMUState: fn(Comp, *mut *mut c_void) -> c_int;
    fmi3SetFMUState: fn(Comp, *mut c_void) -> c_int;
    fmi3FreeFMUState: fn(Comp, *mut *mut c_void) -> c_int;
    fmi3SerializedFMUStateSize: fn(Comp, *mut c_void, *mut usize) -> c_int;
    fmi3SerializeFMUState: fn(Comp, *mut c_void, *mut u8, usize) -> c_int;
    fmi3DeserializeFMUState: fn(Comp, *const u8, usize, *mut *mut c_void) -> c_int;
    fmi3GetDirectionalDerivative: fn(Comp, *const Vr, usize, *const Vr, usize, *const f64, usize, *mut f64, usize) -> c_int;
    fmi3GetAdjointDerivative: fn(Comp, *const Vr, usize, *const Vr, usize, *const f64, usize, *mut f64, usize) -> c_int;
    fmi3EnterConfigurationMode: fn(Comp) -> c_int;
    fmi3ExitConfigurationMode: fn(Comp) -> c_int;
    fmi3GetIntervalDecimal: fn(Comp, *const Vr, usize, *mut f64, *mut c_int) -> c_int;
    fmi3GetIntervalFraction: fn(Comp, *const Vr, usize, *mut u64, *mut u64, *mut c_int) -> c_int;
    fmi3GetShiftDecimal: fn(Comp, *const Vr, usize, *mut f64) -> c_int;
    fmi3GetShiftFraction: fn(Comp, *const Vr, usize, *mut u64, *mut u64) -> c_int;
    fmi3SetIntervalDecimal: fn(Comp, *const Vr, usize, *const f64) -> c_int;
    fmi3SetIntervalFraction: fn(Comp, *const Vr, usize, *const u64, *const u64) -> c_int;
    fmi3SetShiftDecimal: fn(Comp, *const Vr, usize, *const f64) -> c_int;
    fmi3SetShiftFraction: fn(Comp, *const Vr, usize, *const u64, *const u64) -> c_int;
    fmi3EvaluateDiscreteStates: fn(Comp) -> c_int;
    fmi3UpdateDiscreteStates: fn(Comp, *mut B, *mut B, *mut B, *mut B, *mut B, *mut f64) -> c_int;
    fmi3EnterContinuousTimeMode: fn(Comp) -> c_int;
    fmi3CompletedIntegratorStep: fn(Comp, B, *mut B, *mut B) -> c_int;
    fmi3SetTime: fn(Comp, f64) -> c_int;
    fmi3SetContinuousStates: fn(Comp, *const f64, usize) -> c_int;
    fmi3GetContinuousStateDerivatives: fn(Comp, *mut f64, usize) -> c_int;
    fmi3GetEventIndicators: fn(Comp, *mut f64, usize) -> c_int;
    fmi3GetContinuousStates: fn(Comp, *mut f64, usize) -> c_int;
    fmi3GetNominalsOfContinuousStates: fn(Comp, *mut f64, usize) -> c_int;
    fmi3GetNumberOfEventIndicators: fn(Comp, *mut usize) -> c_int;
    fmi3GetNumberOfContinuousStates: fn(Comp, *mut usize) -> c_int;
    fmi3EnterStepMode: fn(Comp) -> c_int;
    fmi3GetOutputDerivatives: fn(Comp, *const Vr, usize, *const i32, *mut f64, usize) -> c_int;
    fmi3DoStep: fn(Comp, f64, f64, B, *mut B, *mut B, *mut B, *mut f64) -> c_int;
    fmi3ActivateModelPartition: fn(Comp, Vr, f64) -> c_int;
}

/// The cdylib of the build this test binary belongs to. Cargo writes it to
/// target/<profile>/deps/libgearpair.so together with the rlib the test
/// links (one rustc invocation), and hard-links it up to
/// target/<profile>/libgearpair.so, which another build may have replaced
/// since; so deps/ comes first.
///
/// GEARPAIR_TEST_LIB names another build of the library instead (for
/// example an older commit's, to show which tests it fails).
pub fn library_path() -> PathBuf {
    if let Some(p) = std::env::var_os("GEARPAIR_TEST_LIB") {
        return PathBuf::from(p);
    }
    let exe = std::env::current_exe().expect("current_exe");
    let deps = exe.parent().expect("target/<profile>/deps");
    let candidates = [deps.join("libgearpair.so"), deps.parent().expect("target/<profile>").join("libgearpair.so")];
    candidates
        .iter()
        .find(|p| p.exists())
        .unwrap_or_else(|| panic!("{} not found: cargo test builds it (crate-type cdylib)", candidates[0].display()))
        .clone()
}

pub struct Lib {
    pub api: Api,
    pub api3: Api3,
    pub guid: CString,
    /// The FMI 3.0 instantiation token.
    pub token: CString,
}

// The library handle is never closed; the function pointers are plain code.
unsafe impl Sync for Lib {}
unsafe impl Send for Lib {}

/// The library, loaded once per test process.
pub fn lib() -> &'static Lib {
    static LIB: OnceLock<Lib> = OnceLock::new();
    LIB.get_or_init(|| unsafe {
        let path = CString::new(library_path().to_str().unwrap()).unwrap();
        let h = libc::dlopen(path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL);
        assert!(!h.is_null(), "dlopen failed: {}", s(libc::dlerror()));
        Lib {
            api: Api::load(h),
            api3: Api3::load(h),
            guid: CString::new(table().guid.as_str()).unwrap(),
            token: CString::new(table().token.as_str()).unwrap(),
        }
    })
}

/// The variable table, built once per test process (the FMU builds one per
/// instance).
pub fn table() -> &'static gearpair::fmi::table::Table {
    static TABLE: OnceLock<gearpair::fmi::table::Table> = OnceLock::new();
    TABLE.get_or_init(gearpair::fmi::table::Table::build)
}

/// The value reference of `name`, from the registry.
pub fn vr(name: &str) -> Vr {
    gearpair::core::registry::by_name(name).unwrap_or_else(|| panic!("no variable {name}")).vr
}

/// The value references of the outputs of type `kind`, in registry order.
pub fn outputs_of(kind: gearpair::core::registry::Kind) -> Vec<Vr> {
    use gearpair::core::registry::{of, Causality};
    of(Causality::Output).filter(|v| v.kind == kind).map(|v| v.vr).collect()
}

pub fn real_outputs() -> Vec<Vr> {
    outputs_of(gearpair::core::registry::Kind::Real)
}

pub fn int_outputs() -> Vec<Vr> {
    outputs_of(gearpair::core::registry::Kind::Integer)
}

/// One instance with its own log.
pub struct Fmu {
    pub c: Comp,
    pub name: String,
    pub log: Box<Log>,
    _cb: Box<Callbacks>,
}

unsafe impl Send for Fmu {}

pub fn resource_uri() -> CString {
    CString::new(format!("file://{}/", std::env::temp_dir().display())).unwrap()
}

impl Fmu {
    /// Instantiates with the given arguments; None if the FMU returned NULL
    /// (the log is returned either way).
    pub fn try_new(name: &str, fmu_type: c_int, guid: &CStr, resources: Option<&CStr>, logging_on: bool) -> Result<Fmu, Vec<Entry>> {
        Fmu::try_new_c(&CString::new(name).unwrap(), fmu_type, guid, resources, logging_on)
    }

    /// [`Fmu::try_new`] with a name of any bytes.
    pub fn try_new_c(cname: &CStr, fmu_type: c_int, guid: &CStr, resources: Option<&CStr>, logging_on: bool) -> Result<Fmu, Vec<Entry>> {
        let name = cname.to_string_lossy().into_owned();
        let log = Box::new(Log::default());
        let cb = Box::new(Callbacks {
            logger: Some(logger),
            allocate: None,
            free: None,
            step_finished: None,
            env: &*log as *const Log as *mut c_void,
        });
        let c = unsafe {
            (lib().api.fmi2Instantiate)(
                cname.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                resources.map_or(ptr::null(), |r| r.as_ptr()),
                &*cb,
                0,
                logging_on as c_int,
            )
        };
        if c.is_null() {
            Err(log.take())
        } else {
            Ok(Fmu { c, name, log, _cb: cb })
        }
    }

    pub fn new(name: &str) -> Fmu {
        Fmu::try_new(name, CO_SIMULATION, &lib().guid, Some(&resource_uri()), false).expect("fmi2Instantiate")
    }

    pub fn api(&self) -> &'static Api {
        &lib().api
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> c_int {
        unsafe { (self.api().fmi2SetupExperiment)(self.c, 0, 0.0, start, stop.is_some() as c_int, stop.unwrap_or(0.0)) }
    }

    pub fn enter(&self) -> c_int {
        unsafe { (self.api().fmi2EnterInitializationMode)(self.c) }
    }

    pub fn exit(&self) -> c_int {
        unsafe { (self.api().fmi2ExitInitializationMode)(self.c) }
    }

    /// setup(0, None), enter, exit; asserts OK.
    pub fn init(&self) {
        assert_eq!(self.setup(0.0, None), OK);
        assert_eq!(self.enter(), OK);
        assert_eq!(self.exit(), OK, "{:?}", self.log.take());
    }

    pub fn step(&self, t: f64, h: f64) -> c_int {
        unsafe { (self.api().fmi2DoStep)(self.c, t, h, 0) }
    }

    pub fn terminate(&self) -> c_int {
        unsafe { (self.api().fmi2Terminate)(self.c) }
    }

    pub fn reset(&self) -> c_int {
        unsafe { (self.api().fmi2Reset)(self.c) }
    }

    pub fn get_real_status(&self, vrs: &[Vr]) -> (c_int, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        let st = unsafe { (self.api().fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (st, v)
    }

    pub fn get_real(&self, vrs: &[Vr]) -> Vec<f64> {
        let (st, v) = self.get_real_status(vrs);
        assert_eq!(st, OK, "fmi2GetReal: {:?}", self.log.take());
        v
    }

    pub fn real(&self, name: &str) -> f64 {
        self.get_real(&[vr(name)])[0]
    }

    pub fn get_int(&self, vrs: &[Vr]) -> Vec<c_int> {
        let mut v = vec![i32::MIN; vrs.len()];
        let st = unsafe { (self.api().fmi2GetInteger)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        assert_eq!(st, OK, "fmi2GetInteger: {:?}", self.log.take());
        v
    }

    pub fn set_real(&self, vrs: &[Vr], v: &[f64]) -> c_int {
        unsafe { (self.api().fmi2SetReal)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }

    pub fn set_int(&self, vrs: &[Vr], v: &[c_int]) -> c_int {
        unsafe { (self.api().fmi2SetInteger)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }

    pub fn set_bool(&self, vrs: &[Vr], v: &[c_int]) -> c_int {
        unsafe { (self.api().fmi2SetBoolean)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }

    /// Every Real output's bits, then every Integer output.
    pub fn snapshot_bits(&self) -> Vec<u64> {
        let mut b: Vec<u64> = self.get_real(&real_outputs()).iter().map(|x| x.to_bits()).collect();
        b.extend(self.get_int(&int_outputs()).iter().map(|&i| i as u32 as u64));
        b
    }

    pub fn get_state(&self) -> *mut c_void {
        let mut s = ptr::null_mut();
        let st = unsafe { (self.api().fmi2GetFMUstate)(self.c, &mut s) };
        assert_eq!(st, OK, "fmi2GetFMUstate: {:?}", self.log.take());
        s
    }

    pub fn set_state(&self, s: *mut c_void) -> c_int {
        unsafe { (self.api().fmi2SetFMUstate)(self.c, s) }
    }

    pub fn free_state(&self, mut s: *mut c_void) {
        let st = unsafe { (self.api().fmi2FreeFMUstate)(self.c, &mut s) };
        assert_eq!(st, OK);
        assert!(s.is_null());
    }

    pub fn serialize(&self, s: *mut c_void) -> Vec<u8> {
        let mut n = 0usize;
        assert_eq!(unsafe { (self.api().fmi2SerializedFMUstateSize)(self.c, s, &mut n) }, OK);
        let mut b = vec![0u8; n];
        assert_eq!(unsafe { (self.api().fmi2SerializeFMUstate)(self.c, s, b.as_mut_ptr() as *mut c_char, n) }, OK);
        b
    }

    /// Deserializes into a new FMU state.
    pub fn deserialize(&self, b: &[u8]) -> (c_int, *mut c_void) {
        let mut s = ptr::null_mut();
        let st = unsafe { (self.api().fmi2DeSerializeFMUstate)(self.c, b.as_ptr() as *const c_char, b.len(), &mut s) };
        (st, s)
    }

    /// The error messages logged since the last call.
    pub fn errors(&self) -> Vec<String> {
        self.log.take().into_iter().filter(|e| e.status == ERROR).map(|e| e.message).collect()
    }

    /// Asserts that `status` is fmi2Error and an error containing `needle`
    /// was logged with category logStatusError under this instance's name.
    #[track_caller]
    pub fn assert_error(&self, status: c_int, needle: &str) {
        let log = self.log.take();
        assert_eq!(status, ERROR, "expected fmi2Error; log {log:?}");
        assert!(
            log.iter()
                .any(|e| e.status == ERROR && e.category == "logStatusError" && e.message.contains(needle) && e.instance == self.name),
            "no error containing {needle:?} in {log:?}"
        );
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { (lib().api.fmi2FreeInstance)(self.c) }
    }
}

// ---- FMI 3.0 -------------------------------------------------------------------

/// One call of the intermediate-update callback, as the host saw it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Update {
    pub time: f64,
    pub set_requested: bool,
    pub get_allowed: bool,
    pub finished: bool,
    pub can_return_early: bool,
}

/// What the host does in the callback: with the instance and the call,
/// returns an early-return request (its time) or None.
pub type OnUpdate = Box<dyn FnMut(Comp, &Update) -> Option<f64> + Send>;

/// An FMI 3.0 host's environment (instanceEnvironment): the log, the
/// instance (for the callback) and the callback's behaviour and record.
#[derive(Default)]
pub struct Host3 {
    pub log: Log,
    pub inst: std::sync::atomic::AtomicPtr<c_void>,
    pub on_update: Mutex<Option<OnUpdate>>,
    pub updates: Mutex<Vec<Update>>,
}

pub extern "C" fn logger3(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char) {
    // SAFETY: env is the Host3 the test passed as instanceEnvironment.
    let host = unsafe { &*(env as *const Host3) };
    let e = unsafe { Entry { instance: String::new(), instance_bytes: Vec::new(), status, category: s(category), message: s(message) } };
    host.log.0.lock().unwrap().push(e);
}

pub extern "C" fn update3(env: *mut c_void, time: f64, set: u8, get: u8, fin: u8, can: u8, requested: *mut u8, t_r: *mut f64) {
    // SAFETY: env is the Host3 the test passed as instanceEnvironment.
    let host = unsafe { &*(env as *const Host3) };
    let u = Update { time, set_requested: set != 0, get_allowed: get != 0, finished: fin != 0, can_return_early: can != 0 };
    host.updates.lock().unwrap().push(u);
    let c = host.inst.load(std::sync::atomic::Ordering::SeqCst);
    let req = host.on_update.lock().unwrap().as_mut().and_then(|f| f(c, &u));
    if let Some(t) = req {
        unsafe {
            *requested = 1;
            *t_r = t;
        }
    }
}

/// fmi3InstantiateCoSimulation's arguments.
pub struct Options3 {
    pub name: CString,
    pub token: Option<CString>,
    pub resources: Option<CString>,
    pub logging_on: bool,
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
    pub required: Vec<Vr>,
    /// Give the intermediate-update callback.
    pub callback: bool,
}

impl Options3 {
    pub fn new(name: &str) -> Options3 {
        Options3 {
            name: CString::new(name).unwrap(),
            token: Some(lib().token.clone()),
            resources: Some(CString::new(format!("{}/", std::env::temp_dir().display())).unwrap()),
            logging_on: false,
            event_mode_used: false,
            early_return_allowed: false,
            required: Vec::new(),
            callback: false,
        }
    }

    /// With the callback, early return allowed, and the given required variables.
    pub fn updating(name: &str, required: &[Vr]) -> Options3 {
        Options3 { early_return_allowed: true, required: required.to_vec(), callback: true, ..Options3::new(name) }
    }
}

/// What fmi3DoStep answered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stepped {
    pub status: c_int,
    pub event_handling_needed: bool,
    pub terminate: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// One FMI 3.0 instance with its own host environment.
pub struct Fmu3 {
    pub c: Comp,
    pub host: Box<Host3>,
}

unsafe impl Send for Fmu3 {}

impl Fmu3 {
    /// Instantiates; the log when the FMU returned NULL.
    pub fn try_new(o: Options3) -> Result<Fmu3, Vec<Entry>> {
        let host = Box::new(Host3::default());
        let env = &*host as *const Host3 as *mut c_void;
        let c = unsafe {
            (lib().api3.fmi3InstantiateCoSimulation)(
                o.name.as_ptr(),
                o.token.as_ref().map_or(ptr::null(), |t| t.as_ptr()),
                o.resources.as_ref().map_or(ptr::null(), |r| r.as_ptr()),
                0,
                o.logging_on as u8,
                o.event_mode_used as u8,
                o.early_return_allowed as u8,
                if o.required.is_empty() { ptr::null() } else { o.required.as_ptr() },
                o.required.len(),
                env,
                Some(logger3),
                if o.callback { Some(update3) } else { None },
            )
        };
        if c.is_null() {
            return Err(host.log.take());
        }
        host.inst.store(c, std::sync::atomic::Ordering::SeqCst);
        Ok(Fmu3 { c, host })
    }

    pub fn new(name: &str) -> Fmu3 {
        Fmu3::try_new(Options3::new(name)).expect("fmi3InstantiateCoSimulation")
    }

    pub fn api(&self) -> &'static Api3 {
        &lib().api3
    }

    /// The callback's behaviour from now on.
    pub fn on_update(&self, f: impl FnMut(Comp, &Update) -> Option<f64> + Send + 'static) {
        *self.host.on_update.lock().unwrap() = Some(Box::new(f));
    }

    /// The callback's calls since the last time.
    pub fn updates(&self) -> Vec<Update> {
        std::mem::take(&mut *self.host.updates.lock().unwrap())
    }

    pub fn enter(&self, start: f64, stop: Option<f64>) -> c_int {
        unsafe { (self.api().fmi3EnterInitializationMode)(self.c, 0, 0.0, start, stop.is_some() as u8, stop.unwrap_or(0.0)) }
    }

    pub fn exit(&self) -> c_int {
        unsafe { (self.api().fmi3ExitInitializationMode)(self.c) }
    }

    /// enter(0, None), exit; asserts OK.
    pub fn init(&self) {
        assert_eq!(self.enter(0.0, None), OK, "{:?}", self.host.log.take());
        assert_eq!(self.exit(), OK, "{:?}", self.host.log.take());
    }

    pub fn do_step(&self, t: f64, h: f64) -> Stepped {
        let (mut e, mut term, mut early, mut last) = (7u8, 7u8, 7u8, f64::NAN);
        let status = unsafe { (self.api().fmi3DoStep)(self.c, t, h, 0, &mut e, &mut term, &mut early, &mut last) };
        Stepped { status, event_handling_needed: e != 0, terminate: term != 0, early_return: early != 0, last_successful_time: last }
    }

    /// fmi3DoStep's status.
    pub fn step(&self, t: f64, h: f64) -> c_int {
        self.do_step(t, h).status
    }

    pub fn terminate(&self) -> c_int {
        unsafe { (self.api().fmi3Terminate)(self.c) }
    }

    pub fn reset(&self) -> c_int {
        unsafe { (self.api().fmi3Reset)(self.c) }
    }

    pub fn get_f64_status(&self, vrs: &[Vr]) -> (c_int, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        let st = unsafe { (self.api().fmi3GetFloat64)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), vrs.len()) };
        (st, v)
    }

    pub fn get_f64(&self, vrs: &[Vr]) -> Vec<f64> {
        let (st, v) = self.get_f64_status(vrs);
        assert_eq!(st, OK, "fmi3GetFloat64: {:?}", self.host.log.take());
        v
    }

    pub fn real(&self, name: &str) -> f64 {
        self.get_f64(&[vr(name)])[0]
    }

    pub fn get_i32(&self, vrs: &[Vr]) -> Vec<i32> {
        let mut v = vec![i32::MIN; vrs.len()];
        let st = unsafe { (self.api().fmi3GetInt32)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), vrs.len()) };
        assert_eq!(st, OK, "fmi3GetInt32: {:?}", self.host.log.take());
        v
    }

    pub fn set_f64(&self, vrs: &[Vr], v: &[f64]) -> c_int {
        unsafe { (self.api().fmi3SetFloat64)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()) }
    }

    pub fn set_i32(&self, vrs: &[Vr], v: &[i32]) -> c_int {
        unsafe { (self.api().fmi3SetInt32)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len()) }
    }

    pub fn set_bool(&self, vrs: &[Vr], v: &[bool]) -> c_int {
        let b: Vec<u8> = v.iter().map(|&x| x as u8).collect();
        unsafe { (self.api().fmi3SetBoolean)(self.c, vrs.as_ptr(), vrs.len(), b.as_ptr(), b.len()) }
    }

    /// Every Float64 output's bits, then every Int32 output (the order of [`Fmu::snapshot_bits`]).
    pub fn snapshot_bits(&self) -> Vec<u64> {
        let mut b: Vec<u64> = self.get_f64(&real_outputs()).iter().map(|x| x.to_bits()).collect();
        b.extend(self.get_i32(&int_outputs()).iter().map(|&i| i as u32 as u64));
        b
    }

    /// The first derivatives of `vrs` (status, values).
    pub fn output_derivatives(&self, vrs: &[Vr]) -> (c_int, Vec<f64>) {
        let orders = vec![1; vrs.len()];
        let mut v = vec![f64::NAN; vrs.len()];
        let st =
            unsafe { (self.api().fmi3GetOutputDerivatives)(self.c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), v.as_mut_ptr(), v.len()) };
        (st, v)
    }

    pub fn get_state(&self) -> *mut c_void {
        let mut s = ptr::null_mut();
        let st = unsafe { (self.api().fmi3GetFMUState)(self.c, &mut s) };
        assert_eq!(st, OK, "fmi3GetFMUState: {:?}", self.host.log.take());
        s
    }

    pub fn set_state(&self, s: *mut c_void) -> c_int {
        unsafe { (self.api().fmi3SetFMUState)(self.c, s) }
    }

    pub fn free_state(&self, mut s: *mut c_void) {
        assert_eq!(unsafe { (self.api().fmi3FreeFMUState)(self.c, &mut s) }, OK);
        assert!(s.is_null());
    }

    pub fn serialize(&self, s: *mut c_void) -> Vec<u8> {
        let mut n = 0usize;
        assert_eq!(unsafe { (self.api().fmi3SerializedFMUStateSize)(self.c, s, &mut n) }, OK);
        let mut b = vec![0u8; n];
        assert_eq!(unsafe { (self.api().fmi3SerializeFMUState)(self.c, s, b.as_mut_ptr(), n) }, OK);
        b
    }

    /// Deserializes into a new FMU state.
    pub fn deserialize(&self, b: &[u8]) -> (c_int, *mut c_void) {
        let mut s = ptr::null_mut();
        let st = unsafe { (self.api().fmi3DeserializeFMUState)(self.c, b.as_ptr(), b.len(), &mut s) };
        (st, s)
    }

    /// The error messages logged since the last call.
    pub fn errors(&self) -> Vec<String> {
        self.host.log.take().into_iter().filter(|e| e.status == ERROR).map(|e| e.message).collect()
    }

    /// Asserts that `status` is fmi3Error and an error containing `needle`
    /// was logged with category logStatusError.
    #[track_caller]
    pub fn assert_error(&self, status: c_int, needle: &str) {
        let log = self.host.log.take();
        assert_eq!(status, ERROR, "expected fmi3Error; log {log:?}");
        assert!(
            log.iter().any(|e| e.status == ERROR && e.category == "logStatusError" && e.message.contains(needle)),
            "no error containing {needle:?} in {log:?}"
        );
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        unsafe { (lib().api3.fmi3FreeInstance)(self.c) }
    }
}
