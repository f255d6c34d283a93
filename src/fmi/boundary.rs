//! THE C boundary of both interfaces: every exported `fmi2*` and `fmi3*`
//! function that acts on an instance goes through [`call`] (by way of
//! [`fmi_function!`]), which
//!
//! 1. turns the component pointer into the instance, refusing NULL and
//!    anything that is not a live instance of this FMU;
//! 2. checks that the instance was made by the function's interface, and
//!    the function's allowed-state mask ([`super::machine::mask`],
//!    [`super::machine::mask3`]);
//! 3. runs the body inside a panic boundary: a panic becomes fmi2Fatal /
//!    fmi3Fatal with a logged message and never unwinds into the host;
//! 4. takes the one error path: a body's `Err` is logged under the function's
//!    name and moves the instance to Error ([`Instance::fail`]).
//!
//! The status converts to the interface's fmi2Status or fmi3Status at the
//! very end. fmi3DoStep, which calls the host back while it runs, goes
//! through [`call_reentrant`], the same construct for a body that holds the
//! instance only between the host's calls ([`Reentrant`]).
//!
//! Pointer arguments are turned into references and slices in one checked
//! place, [`arg`], as rustls-ffi does with `try_slice!`; the bodies use them
//! with `?`. The construct follows the Reference FMUs' `BEGIN_FUNCTION` /
//! `CALL` / `END_FUNCTION` (one token gives a function's name and its mask)
//! and rustls-ffi's `ffi_panic_boundary!`.

use super::error::FmiError;
use super::instance::Instance;
use super::machine::{Interface, Mask};
use super::types::Status;
use std::any::Any;
use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The text of a panic's payload.
pub fn panic_text(e: &(dyn Any + Send)) -> String {
    if let Some(s) = e.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = e.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic".to_string()
    }
}

/// Runs `f` inside a panic boundary; `on_panic` is the result after a panic.
pub fn guard<T>(on_panic: T, f: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(on_panic)
}

/// The instance behind a component pointer, or None for NULL and for a
/// pointer whose magic number is not a live instance's (a freed instance has
/// its magic cleared: a defence against a host's use after free, not a
/// guarantee).
///
/// # Safety
/// `c` is NULL or points to memory readable as an [`Instance`]: one returned
/// by `fmi2Instantiate` or `fmi3InstantiateCoSimulation` and not yet freed.
/// No other reference to it is alive.
#[inline(always)]
pub unsafe fn instance<'a>(c: *mut c_void) -> Option<&'a mut Instance> {
    let p = c as *mut Instance;
    if p.is_null() {
        return None;
    }
    // SAFETY: p is not NULL and, by the contract, readable as an Instance;
    // the magic is read through a raw place, without a reference.
    let magic = unsafe { std::ptr::addr_of!((*p).magic).read() };
    // SAFETY: a live instance (its magic is set) and by the contract no
    // other reference to it exists.
    (magic == Instance::MAGIC).then(|| unsafe { &mut *p })
}

/// The end of every entry on an instance: the body's result down the one
/// error path, a panic to Fatal.
fn finish(inst: &mut Instance, func: &'static str, r: std::thread::Result<Result<Status, FmiError>>) -> Status {
    match r {
        Ok(Ok(s)) => s,
        Ok(Err(e)) => guard(Status::Fatal, || inst.fail(func, &e)),
        Err(p) => {
            let msg = panic_text(&*p);
            guard(Status::Fatal, || inst.fatal(func, &msg))
        }
    }
}

/// The one construct of every entry on an instance: pointer check,
/// interface and state mask, panic boundary, error path (see the module
/// documentation).
///
/// # Safety
/// As [`instance`]: `c` is NULL or a live instance that no other thread is
/// calling at the same time (FMI 2.0, 2.1.5; FMI 3.0, 2.2.2).
pub unsafe fn call(
    func: &'static str,
    iface: Interface,
    allowed: Mask,
    c: *mut c_void,
    body: impl FnOnce(&mut Instance) -> Result<Status, FmiError>,
) -> Status {
    // SAFETY: the caller's contract is this function's.
    let Some(inst) = (unsafe { instance(c) }) else {
        return Status::Error;
    };
    let r = catch_unwind(AssertUnwindSafe(|| {
        inst.check_call(iface, allowed)?;
        body(inst)
    }));
    finish(inst, func, r)
}

/// An instance that the host calls back into while a call runs: the body
/// holds no reference to it, only this handle, and borrows the instance
/// for the length of each [`Reentrant::with`] (never across a host callback,
/// which cannot be made from inside `with`: the closure has the instance,
/// not the handle). A call the host makes meanwhile borrows it the same
/// way, through [`instance`].
pub struct Reentrant(*mut Instance);

impl Reentrant {
    /// Runs `f` on the instance.
    pub fn with<T>(&mut self, f: impl FnOnce(&mut Instance) -> T) -> T {
        // SAFETY: the pointer is the live instance `call_reentrant` was
        // given (the host cannot free it during the call: fmi3FreeInstance
        // is refused in Intermediate Update Mode); no other reference to it
        // is alive, because the host's calls back into the instance have
        // returned whenever the body runs, and `&mut self` keeps `with`
        // from nesting.
        f(unsafe { &mut *self.0 })
    }
}

/// [`call`] for a body that calls the host back while it runs (fmi3DoStep
/// with an intermediate-update callback): the same checks, panic boundary
/// and error path, with the instance as a [`Reentrant`] handle.
///
/// # Safety
/// As [`call`].
pub unsafe fn call_reentrant(
    func: &'static str,
    iface: Interface,
    allowed: Mask,
    c: *mut c_void,
    body: impl FnOnce(&mut Reentrant) -> Result<Status, FmiError>,
) -> Status {
    {
        // SAFETY: the caller's contract is this function's. The reference
        // lives for this block only: it is gone before the body can call
        // the host back.
        let Some(inst) = (unsafe { instance(c) }) else {
            return Status::Error;
        };
        if let Err(e) = inst.check_call(iface, allowed) {
            return guard(Status::Fatal, || inst.fail(func, &e));
        }
    }
    // SAFETY (of every later use of `p`): `p` is the host's own pointer `c`,
    // not one derived from a `&mut Instance`, so it has the provenance the
    // host's pointer has. A call the host makes back into the instance turns
    // its copy of that same pointer into a `&mut` ([`instance`]), which under
    // Rust's aliasing rules invalidates references derived from `p` but not
    // `p` itself; `Reentrant::with` makes a fresh `&mut` from `p` for each
    // borrow and lets it go before the host can be called back, and the
    // last use below comes after the body (and with it every callback) has
    // returned.
    let p = c.cast::<Instance>();
    let mut handle = Reentrant(p);
    let r = catch_unwind(AssertUnwindSafe(|| body(&mut handle)));
    // SAFETY: `p` is the live instance checked above (fmi3FreeInstance is
    // refused in Intermediate Update Mode, so the host cannot have freed it),
    // and the body has returned: no other reference to it remains.
    finish(unsafe { &mut *p }, func, r)
}

/// The FMI interface a function of [`fmi_function!`] belongs to, named by
/// its C return type: `fmi2Status` for FMI 2.0 (`fmi2*`, on an
/// `fmi2Component`), `fmi3Status` for FMI 3.0 (`fmi3*`, on an
/// `fmi3Instance`). Both handles are `void *` in C; the macro checks at
/// compile time that the function's name has the interface's prefix.
pub trait Api: From<Status> {
    /// The instance handle of the interface's C API.
    type Handle;
    const IFACE: Interface;
    /// The prefix of the interface's function names.
    const PREFIX: &'static str;
}

impl Api for super::types::fmi2Status {
    type Handle = super::types::fmi2Component;
    const IFACE: Interface = Interface::Fmi2;
    const PREFIX: &'static str = "fmi2";
}

impl Api for super::types::fmi3Status {
    type Handle = super::types::fmi3Instance;
    const IFACE: Interface = Interface::Fmi3;
    const PREFIX: &'static str = "fmi3";
}

/// Whether `name` starts with `prefix` (at compile time, for [`fmi_function!`]).
pub const fn has_prefix(name: &str, prefix: &str) -> bool {
    let (n, p) = (name.as_bytes(), prefix.as_bytes());
    if n.len() < p.len() {
        return false;
    }
    let mut i = 0;
    while i < p.len() {
        if n[i] != p[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// Defines an exported function on an instance. The function's name (also
/// the name its messages carry), its interface and its allowed-state mask
/// are given once; the body runs with the instance bound to the given name
/// and returns `Result<Status, FmiError>`. Every use names its C return
/// type, `-> fmi2Status` or `-> fmi3Status`, which is its interface
/// ([`Api`]): the instance handle's type (`fmi2Component`, `fmi3Instance`)
/// and the interface checked follow from it, a use without one does not
/// compile, nor does one whose name lacks the interface's prefix.
macro_rules! fmi_function {
    (
        $(#[$doc:meta])*
        fn $name:ident($c:ident $(, $arg:ident: $ty:ty)* $(,)?) -> $ret:ident [$mask:expr] |$inst:ident| $body:block
    ) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// The instance pointer is NULL or a live instance of this FMU that no
        /// other thread calls at the same time; every pointer argument is NULL
        /// or valid for the element counts given with it, for the duration of
        /// the call (FMI 2.0, 2.1; FMI 3.0, 2.2).
        #[no_mangle]
        pub unsafe extern "C" fn $name($c: <$ret as crate::fmi::boundary::Api>::Handle $(, $arg: $ty)*) -> $ret {
            const _: () = assert!(
                crate::fmi::boundary::has_prefix(stringify!($name), <$ret as crate::fmi::boundary::Api>::PREFIX),
                concat!(stringify!($name), ": the name does not match the interface of its return type")
            );
            let body = |$inst: &mut crate::fmi::instance::Instance| -> Result<Status, crate::fmi::error::FmiError> { $body };
            // SAFETY: this function's contract is `call`'s.
            unsafe {
                crate::fmi::boundary::call(
                    stringify!($name),
                    <$ret as crate::fmi::boundary::Api>::IFACE,
                    $mask,
                    $c,
                    body,
                )
            }
            .into()
        }
    };
}
pub(crate) use fmi_function;

/// Pointer arguments as references and slices, each checked once; a NULL
/// pointer where the call needs one is an error that names the argument.
pub mod arg {
    use super::FmiError;
    use std::borrow::Cow;
    use std::ffi::{c_char, CStr};

    /// Longest array a host may pass: `slice::from_raw_parts` requires the
    /// size in bytes to fit an isize.
    fn check_len<T>(n: usize, arg: &'static str) -> Result<(), FmiError> {
        if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
            return Err(FmiError::TooLong { arg, n });
        }
        Ok(())
    }

    /// `p[..n]` (empty for n = 0, whatever `p`).
    ///
    /// # Safety
    /// For n > 0, `p` is NULL or valid for reads of n values of T, not
    /// written to while the slice lives.
    pub unsafe fn slice<'a, T>(p: *const T, n: usize, arg: &'static str) -> Result<&'a [T], FmiError> {
        check_len::<T>(n, arg)?;
        if n == 0 {
            return Ok(&[]);
        }
        if p.is_null() {
            return Err(FmiError::Null(arg));
        }
        // SAFETY: p is not NULL, valid for n reads by the contract, and n
        // values of T fit in an isize (checked above).
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }

    /// `p[..n]` for writing.
    ///
    /// # Safety
    /// For n > 0, `p` is NULL or valid for writes of n values of T, not
    /// accessed otherwise while the slice lives.
    pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, arg: &'static str) -> Result<&'a mut [T], FmiError> {
        check_len::<T>(n, arg)?;
        if n == 0 {
            return Ok(&mut []);
        }
        if p.is_null() {
            return Err(FmiError::Null(arg));
        }
        // SAFETY: p is not NULL, valid for n writes by the contract, and n
        // values of T fit in an isize (checked above).
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }

    /// `*p` for writing.
    ///
    /// # Safety
    /// `p` is NULL or valid for a write of one T.
    pub unsafe fn out<'a, T>(p: *mut T, arg: &'static str) -> Result<&'a mut T, FmiError> {
        // SAFETY: by the contract a non-NULL p is valid for a write of one T.
        unsafe { p.as_mut() }.ok_or(FmiError::Null(arg))
    }

    /// The C string `p` as it is, or None for NULL.
    ///
    /// # Safety
    /// `p` is NULL or a NUL-terminated string that lives for the call.
    pub unsafe fn cstr<'a>(p: *const c_char) -> Option<&'a CStr> {
        // SAFETY: a non-NULL p is a NUL-terminated string by the contract.
        (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
    }

    /// The C string `p` (invalid UTF-8 replaced), or None for NULL.
    ///
    /// # Safety
    /// `p` is NULL or a NUL-terminated string that lives for the call.
    pub unsafe fn text<'a>(p: *const c_char) -> Option<Cow<'a, str>> {
        // SAFETY: a non-NULL p is a NUL-terminated string by the contract.
        (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy())
    }

    /// The C string `p`; NULL is an error naming `arg`.
    ///
    /// # Safety
    /// As [`text`].
    pub unsafe fn string<'a>(p: *const c_char, arg: &'static str) -> Result<Cow<'a, str>, FmiError> {
        // SAFETY: the contract is text's.
        unsafe { text(p) }.ok_or(FmiError::Null(arg))
    }
}
