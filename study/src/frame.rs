//! The framing of the study's byte formats ([`crate::wire`] for a study's
//! realisations, [`crate::sweep::wire`] for a sweep's tasks): a 4-byte tag,
//! the format number (u32), the crate version (u32 length, UTF-8), then the
//! fields, little-endian through the root crate's codec ([`gearpair::codec`],
//! the one of the FMU's serialized states too); the parameters as the
//! registry's values in registry order, checked again on arrival; an
//! outcome as a result or an error's message. A task or a result from
//! another version is refused rather than read wrongly.

use gearpair::codec::{LeReader, LeWriter, Short};
use gearpair::core::registry::{self, Key, Var};
use gearpair::core::{ParamSet, Params};

/// 2: a study's task carries a batch of seeds, its result an outcome for each.
pub(crate) const FORMAT: u32 = 2;
const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Bytes that are not a task or a result of this version.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WireError {
    #[error("not a GearPair {what}: the bytes do not start with its tag")]
    Tag { what: &'static str },
    #[error("a GearPair {what} of format {found}; this version reads format {FORMAT}")]
    Format { what: &'static str, found: u32 },
    #[error("a GearPair {what} from version {found}; this is version {VERSION}: run the same gearpair version everywhere")]
    Version { what: &'static str, found: String },
    #[error("a GearPair {what} ends early, at byte {at} of {len}")]
    Truncated { what: &'static str, at: usize, len: usize },
    #[error("a GearPair {what} has {extra} bytes after its end")]
    Trailing { what: &'static str, extra: usize },
    #[error("a GearPair task carries {found} parameters; this version has {expected}")]
    ParamCount { found: usize, expected: usize },
    #[error("a GearPair task's parameters: {0}")]
    Param(#[from] gearpair::core::ParamError),
    #[error("a GearPair {what} holds a bad value: {detail}")]
    Value { what: &'static str, detail: &'static str },
}

/// A task's or a result's bytes being written: the root crate's codec
/// ([`gearpair::codec`]) after the header.
pub(crate) struct Writer(pub(crate) LeWriter);

impl Writer {
    pub(crate) fn new(tag: &[u8; 4]) -> Writer {
        let mut w = Writer(LeWriter::default());
        w.0.bytes(tag);
        w.u32(FORMAT);
        w.str(VERSION);
        w
    }
    pub(crate) fn u8(&mut self, x: u8) {
        self.0.u8(x);
    }
    pub(crate) fn u32(&mut self, x: u32) {
        self.0.u32(x);
    }
    pub(crate) fn u64(&mut self, x: u64) {
        self.0.u64(x);
    }
    pub(crate) fn f64(&mut self, x: f64) {
        self.0.f64(x);
    }
    pub(crate) fn f64s(&mut self, x: &[f64]) {
        self.u64(x.len() as u64);
        for &v in x {
            self.f64(v);
        }
    }
    pub(crate) fn str(&mut self, s: &str) {
        self.u32(s.len() as u32);
        self.0.bytes(s.as_bytes());
    }
    /// Bytes of their own framing (a batch's tasks), after their length (u64).
    pub(crate) fn bytes(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.0.bytes(b);
    }
    /// The bytes written.
    pub(crate) fn into_bytes(self) -> Vec<u8> {
        self.0 .0
    }
}

/// A task's or a result's bytes being read; a read past the end is
/// [`WireError::Truncated`].
pub(crate) struct Reader<'a> {
    r: LeReader<'a>,
    what: &'static str,
}

impl<'a> Reader<'a> {
    /// Reads the tag, format and version of a `what`.
    pub(crate) fn new(b: &'a [u8], tag: &[u8; 4], what: &'static str) -> Result<Reader<'a>, WireError> {
        if b.get(..4) != Some(tag.as_slice()) {
            return Err(WireError::Tag { what });
        }
        let mut r = Reader { r: LeReader::new(b, 4), what };
        let format = r.u32()?;
        if format != FORMAT {
            return Err(WireError::Format { what, found: format });
        }
        let version = r.str()?;
        if version != VERSION {
            return Err(WireError::Version { what, found: version });
        }
        Ok(r)
    }
    fn short(&self, e: Short) -> WireError {
        WireError::Truncated { what: self.what, at: e.at, len: e.len }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], WireError> {
        self.r.take(n).map_err(|e| self.short(e))
    }
    pub(crate) fn u8(&mut self) -> Result<u8, WireError> {
        self.r.u8().map_err(|e| self.short(e))
    }
    pub(crate) fn u32(&mut self) -> Result<u32, WireError> {
        self.r.u32().map_err(|e| self.short(e))
    }
    pub(crate) fn u64(&mut self) -> Result<u64, WireError> {
        self.r.u64().map_err(|e| self.short(e))
    }
    pub(crate) fn usize(&mut self) -> Result<usize, WireError> {
        usize::try_from(self.u64()?).map_err(|_| WireError::Value { what: self.what, detail: "a count beyond this machine's range" })
    }
    pub(crate) fn f64(&mut self) -> Result<f64, WireError> {
        self.r.f64().map_err(|e| self.short(e))
    }
    pub(crate) fn f64s(&mut self) -> Result<Vec<f64>, WireError> {
        let n = self.usize()?;
        // The bytes must be there before anything is allocated for them.
        let short = Short { at: self.r.at(), len: self.r.len() };
        let bytes = self.take(n.checked_mul(8).ok_or(self.short(short))?)?;
        let mut b = LeReader::new(bytes, 0);
        (0..n).map(|_| b.f64().map_err(|e| self.short(e))).collect()
    }
    pub(crate) fn str(&mut self) -> Result<String, WireError> {
        let n = self.u32()? as usize;
        let bytes = self.take(n)?;
        String::from_utf8(bytes.to_vec()).map_err(|_| WireError::Value { what: self.what, detail: "text that is not UTF-8" })
    }
    /// What [`Writer::bytes`] wrote.
    pub(crate) fn bytes(&mut self) -> Result<&'a [u8], WireError> {
        let n = self.usize()?;
        self.take(n)
    }
    pub(crate) fn end(&self) -> Result<(), WireError> {
        match self.r.remaining() {
            0 => Ok(()),
            extra => Err(WireError::Trailing { what: self.what, extra }),
        }
    }
}

/// The registry's parameters, the seed among them or not (a study's task
/// carries its seeds apart).
fn params(with_seed: bool) -> impl Iterator<Item = &'static Var> {
    registry::parameters().filter(move |v| with_seed || v.key != Key::Seed)
}

/// Writes the registry's parameter values of `p` (the seed among them).
pub(crate) fn write_params(w: &mut Writer, p: &ParamSet) {
    write_vars(w, p, true);
}

/// Reads what [`write_params`] wrote, each parameter checked against its
/// kind and bounds.
pub(crate) fn read_params(r: &mut Reader<'_>) -> Result<ParamSet, WireError> {
    read_vars(r, true)
}

/// Writes the registry's parameter values of `p` but the seed.
pub(crate) fn write_model_params(w: &mut Writer, p: &Params) {
    write_vars(w, &ParamSet { params: p.clone(), ..ParamSet::DEFAULT }, false);
}

/// Reads what [`write_model_params`] wrote, each parameter checked against
/// its kind and bounds.
pub(crate) fn read_model_params(r: &mut Reader<'_>) -> Result<Params, WireError> {
    Ok(read_vars(r, false)?.params)
}

/// Reads a seed, checked against the registry's bounds of `seed`.
pub(crate) fn read_seed(r: &mut Reader<'_>) -> Result<u32, WireError> {
    let seed = r.u32()?;
    Key::Seed.var().check(f64::from(seed))?;
    Ok(seed)
}

fn write_vars(w: &mut Writer, p: &ParamSet, with_seed: bool) {
    w.u32(params(with_seed).count() as u32);
    for v in params(with_seed) {
        w.f64(v.param_value(p).unwrap_or(f64::NAN));
    }
}

fn read_vars(r: &mut Reader<'_>, with_seed: bool) -> Result<ParamSet, WireError> {
    let n = r.u32()? as usize;
    let expected = params(with_seed).count();
    if n != expected {
        return Err(WireError::ParamCount { found: n, expected });
    }
    let mut p = ParamSet::DEFAULT;
    for v in params(with_seed) {
        v.set_param(&mut p, r.f64()?)?;
    }
    Ok(p)
}

/// An outcome as bytes under `tag`: 0 and the result as `write` writes
/// it, or 1, whether the error is the user's, and its message.
pub(crate) fn write_outcome<T>(tag: &[u8; 4], o: Result<&T, (String, bool)>, write: impl FnOnce(&mut Writer, &T)) -> Vec<u8> {
    let mut w = Writer::new(tag);
    write_outcome_fields(&mut w, o, write);
    w.into_bytes()
}

/// The fields of an outcome, after the header ([`write_outcome`]); a batch's
/// result writes one after another.
pub(crate) fn write_outcome_fields<T>(w: &mut Writer, o: Result<&T, (String, bool)>, write: impl FnOnce(&mut Writer, &T)) {
    match o {
        Ok(x) => {
            w.u8(0);
            write(w, x);
        }
        Err((message, user)) => {
            w.u8(1);
            w.u8(user as u8);
            w.str(&message);
        }
    }
}

/// An outcome from [`write_outcome`], its result read by `read`.
pub(crate) fn read_outcome<T>(
    b: &[u8],
    tag: &[u8; 4],
    what: &'static str,
    read: impl FnOnce(&mut Reader<'_>) -> Result<T, WireError>,
) -> Result<Result<T, (String, bool)>, WireError> {
    let mut r = Reader::new(b, tag, what)?;
    let out = read_outcome_fields(&mut r, read)?;
    r.end()?;
    Ok(out)
}

/// The fields of an outcome as [`write_outcome_fields`] wrote them.
pub(crate) fn read_outcome_fields<T>(
    r: &mut Reader<'_>,
    read: impl FnOnce(&mut Reader<'_>) -> Result<T, WireError>,
) -> Result<Result<T, (String, bool)>, WireError> {
    match r.u8()? {
        0 => Ok(Ok(read(r)?)),
        1 => {
            let user = r.u8()? != 0;
            Ok(Err((r.str()?, user)))
        }
        _ => Err(WireError::Value { what: r.what, detail: "an outcome that is neither a result nor an error" }),
    }
}
