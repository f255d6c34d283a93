//! Serialized FMU states (fmi2SerializeFMUstate / fmi2DeSerializeFMUstate,
//! fmi3SerializeFMUState / fmi3DeserializeFMUState). The GUID an FMI 2.0
//! instance writes is its GUID, an FMI 3.0 one's its instantiation token, so
//! a state of one interface is refused by the other.
//!
//! Layout, little-endian, fixed size for a given variable table:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `GPFMUSTA` |
//! | 4 | format version (u32) |
//! | 8 | total length in bytes, check value included (u64) |
//! | 2 + n | GUID of the FMU that wrote it (u16 length, UTF-8) |
//! | 1 | instance state (ModelState) |
//! | 4 + 8 n | number of parameters (u32), then every parameter as f64 bits, in table order |
//! | 48 | inputs and input derivatives (T_in, T_load, omega_in) |
//! | 17 | start time, stop time defined (u8), stop time |
//! | 1 + 8 * 36 | run present (u8); t0 (absolute start), k (u64), y\[13\], t (since the start), y_now\[13\], input ramp (t_ref since the start, u\[3\], du\[3\]): 36 words of 8 bytes |
//! | 8 | check value: FNV-1a 64 of everything before |
//!
//! Every f64 is stored bit-exactly, so a deserialized state replays bitwise.

use super::machine::{Interface, ModelState};
use super::snapshot::{Settings, Snapshot};
use crate::codec::{LeReader, LeWriter};
use crate::core::dynamics::{InputRamp, N_STATE};
use crate::core::registry::parameters;
use crate::core::{Inputs, ParamError, ParamSet, SimState};

const MAGIC: &[u8; 8] = b"GPFMUSTA";
/// 2: the run's times are times since its start (0.1.0 wrote version 1,
/// with absolute times).
pub const FORMAT_VERSION: u32 = 2;

/// Why serialized bytes are not a state of this FMU.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StateError {
    #[error("truncated: {0} bytes is shorter than the header")]
    ShortHeader(usize),
    #[error("truncated: needs more than {0} bytes")]
    Truncated(usize),
    #[error("not a serialized GearPair FMU state (bad magic)")]
    Magic,
    #[error("format version {0}; this FMU reads version {FORMAT_VERSION}")]
    Version(u32),
    #[error("length mismatch: the state declares {declared} bytes, {given} were given (truncated or padded)")]
    Length { declared: u64, given: usize },
    #[error("check value mismatch: the serialized state is corrupt")]
    Check,
    #[error("written by an FMU with GUID {theirs}, this one is {ours}")]
    Guid { theirs: String, ours: String },
    #[error("unknown instance state {0}")]
    UnknownState(u8),
    #[error("instance state {0:?} cannot be restored")]
    NotRestorable(ModelState),
    #[error("instance state {0:?} is not a state of the {1:?} state machine")]
    OtherInterface(ModelState, Interface),
    #[error("{given} parameters, this FMU has {ours}")]
    ParameterCount { given: usize, ours: usize },
    #[error("parameter {0}")]
    Parameter(ParamError),
    #[error("{what} = {value} is not finite")]
    NotFinite { what: &'static str, value: f64 },
    #[error("bad {what} flag {value}")]
    Flag { what: &'static str, value: u8 },
    #[error("{0} unexpected bytes after the state")]
    Trailing(usize),
    #[error("inconsistent: state {0:?} without a run")]
    NoRun(ModelState),
}

/// FNV-1a, 64 bits.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn write_inputs(w: &mut LeWriter, u: &Inputs) {
    w.f64(u.t_in);
    w.f64(u.t_load);
    w.f64(u.omega_in);
}

/// The bytes of `snap`, tagged with `guid`.
pub fn serialize(snap: &Snapshot, guid: &str) -> Vec<u8> {
    let s = &snap.settings;
    let mut w = LeWriter::with_capacity(1024);
    w.bytes(MAGIC);
    w.u32(FORMAT_VERSION);
    w.u64(0); // total length, patched below
    w.u16(guid.len() as u16);
    w.bytes(guid.as_bytes());
    w.u8(s.state as u8);
    w.u32(parameters().count() as u32);
    for v in parameters() {
        w.f64(v.param_value(&s.params).unwrap_or(f64::NAN));
    }
    write_inputs(&mut w, &s.inputs);
    write_inputs(&mut w, &s.du);
    w.f64(s.start_time);
    w.u8(s.stop_time.is_some() as u8);
    w.f64(s.stop_time.unwrap_or(0.0));
    let none = SimState { t0: 0.0, k: 0, y: [0.0; N_STATE], t: 0.0, y_now: [0.0; N_STATE], inputs: InputRamp::default() };
    let sim = snap.run.unwrap_or(none);
    w.u8(snap.run.is_some() as u8);
    w.f64(sim.t0);
    w.u64(sim.k);
    sim.y.iter().for_each(|&v| w.f64(v));
    w.f64(sim.t);
    sim.y_now.iter().for_each(|&v| w.f64(v));
    w.f64(sim.inputs.t_ref);
    write_inputs(&mut w, &sim.inputs.u);
    write_inputs(&mut w, &sim.inputs.du);
    let len = (w.0.len() + 8) as u64;
    w.0[12..20].copy_from_slice(&len.to_le_bytes());
    let check = fnv1a64(&w.0);
    w.u64(check);
    w.0
}

/// The codec's reader; a read past the end is [`StateError::Truncated`].
struct Reader<'a>(LeReader<'a>);

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], StateError> {
        self.0.take(n).map_err(|e| StateError::Truncated(e.len))
    }
    fn u8(&mut self) -> Result<u8, StateError> {
        self.0.u8().map_err(|e| StateError::Truncated(e.len))
    }
    fn u16(&mut self) -> Result<u16, StateError> {
        self.0.u16().map_err(|e| StateError::Truncated(e.len))
    }
    fn u32(&mut self) -> Result<u32, StateError> {
        self.0.u32().map_err(|e| StateError::Truncated(e.len))
    }
    fn u64(&mut self) -> Result<u64, StateError> {
        self.0.u64().map_err(|e| StateError::Truncated(e.len))
    }
    fn f(&mut self) -> Result<f64, StateError> {
        Ok(f64::from_bits(self.u64()?))
    }
    fn finite(&mut self, what: &'static str) -> Result<f64, StateError> {
        let value = self.f()?;
        if value.is_finite() {
            Ok(value)
        } else {
            Err(StateError::NotFinite { what, value })
        }
    }
    fn flag(&mut self, what: &'static str) -> Result<bool, StateError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            value => Err(StateError::Flag { what, value }),
        }
    }
    fn inputs(&mut self, what: &'static str) -> Result<Inputs, StateError> {
        Ok(Inputs { t_in: self.finite(what)?, t_load: self.finite(what)?, omega_in: self.finite(what)? })
    }
    fn states(&mut self, what: &'static str) -> Result<[f64; N_STATE], StateError> {
        let mut y = [0.0; N_STATE];
        for v in &mut y {
            *v = self.finite(what)?;
        }
        Ok(y)
    }
}

/// Checks the header (magic, version, length, check value, GUID); returns
/// the body after the GUID.
fn open<'a>(b: &'a [u8], guid: &str) -> Result<Reader<'a>, StateError> {
    if b.len() < 28 {
        return Err(StateError::ShortHeader(b.len()));
    }
    if &b[0..8] != MAGIC {
        return Err(StateError::Magic);
    }
    let mut head = Reader(LeReader::new(b, 8));
    let version = head.u32()?;
    if version != FORMAT_VERSION {
        return Err(StateError::Version(version));
    }
    let declared = head.u64()?;
    if declared != b.len() as u64 {
        return Err(StateError::Length { declared, given: b.len() });
    }
    let (body, check) = b.split_at(b.len() - 8);
    if fnv1a64(body) != Reader(LeReader::new(check, 0)).u64()? {
        return Err(StateError::Check);
    }
    let mut r = Reader(LeReader::new(body, 20));
    let n = r.u16()? as usize;
    let g = r.take(n)?;
    if g != guid.as_bytes() {
        return Err(StateError::Guid { theirs: String::from_utf8_lossy(g).into_owned(), ours: guid.to_string() });
    }
    Ok(r)
}

/// The parameters, in registry order, each checked against its bounds.
fn read_params(r: &mut Reader) -> Result<ParamSet, StateError> {
    let np = r.u32()? as usize;
    let ours = parameters().count();
    if np != ours {
        return Err(StateError::ParameterCount { given: np, ours });
    }
    let mut params = ParamSet::DEFAULT;
    for v in parameters() {
        let x = r.f()?;
        v.set_param(&mut params, x).map_err(StateError::Parameter)?;
    }
    Ok(params)
}

/// The instance state of a serialized FMU state of `iface`: one of its
/// state machine's, and one an FMU state can be taken in.
fn restorable(st: u8, iface: Interface) -> Result<ModelState, StateError> {
    use ModelState::*;
    let state = ModelState::from_u8(st).ok_or(StateError::UnknownState(st))?;
    if !iface.has(state) {
        return Err(StateError::OtherInterface(state, iface));
    }
    if matches!(state, StartAndEnd | Fatal | StepInProgress | ConfigurationMode | IntermediateUpdateMode) {
        return Err(StateError::NotRestorable(state));
    }
    Ok(state)
}

/// Reads bytes written by [`serialize`] for an FMU of interface `iface`
/// with this `guid`. Anything wrong (truncated, corrupt, other version or
/// FMU, values out of bounds, inconsistent) is an error with a message.
pub fn deserialize(b: &[u8], guid: &str, iface: Interface) -> Result<Snapshot, StateError> {
    let mut r = open(b, guid)?;
    let state = restorable(r.u8()?, iface)?;
    let params = read_params(&mut r)?;
    let inputs = r.inputs("an input")?;
    let du = r.inputs("an input derivative")?;
    let start_time = r.finite("the start time")?;
    let has_stop = r.flag("stop-time")?;
    let stop = r.finite("the stop time")?;
    let stop_time = has_stop.then_some(stop);
    let has_run = r.flag("run")?;
    let t0 = r.finite("t0")?;
    let k = r.u64()?;
    let y = r.states("the grid state")?;
    let t = r.finite("the time")?;
    let y_now = r.states("the state")?;
    let t_ref = r.finite("the input ramp time")?;
    let u = r.inputs("an input")?;
    let du_run = r.inputs("an input derivative")?;
    let run = has_run.then_some(SimState { t0, k, y, t, y_now, inputs: InputRamp { t_ref, u, du: du_run } });
    if r.0.remaining() != 0 {
        return Err(StateError::Trailing(r.0.remaining()));
    }
    let needs_run = matches!(
        state,
        ModelState::StepComplete
            | ModelState::StepFailed
            | ModelState::StepCanceled
            | ModelState::Terminated
            | ModelState::StepMode
            | ModelState::StepDiscarded
            | ModelState::EventMode
    );
    if needs_run && run.is_none() {
        return Err(StateError::NoRun(state));
    }
    let settings = Settings { state, params, inputs, du, start_time, stop_time };
    Ok(Snapshot::new(settings, run))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Snapshot {
        let mut params = ParamSet::DEFAULT;
        params.seed = 7;
        let mut y = [0.0; N_STATE];
        for (i, v) in y.iter_mut().enumerate() {
            *v = 0.1 * i as f64 - 1e-300;
        }
        let settings = Settings {
            state: ModelState::StepComplete,
            params,
            inputs: Inputs { t_in: 1.0, t_load: 2.0, omega_in: 3.0 },
            du: Inputs::default(),
            start_time: 0.0,
            stop_time: Some(0.5),
        };
        Snapshot::new(settings, Some(SimState { t0: 0.0, k: 12, y, t: 2.4e-5, y_now: y, inputs: InputRamp::default() }))
    }

    #[test]
    fn the_layout_is_the_documented_one() {
        let b = serialize(&sample(), "{g}");
        let np = parameters().count();
        assert_eq!(b.len(), 8 + 4 + 8 + (2 + 3) + 1 + (4 + 8 * np) + 48 + 17 + (1 + 8 * 36) + 8);
    }

    #[test]
    fn round_trip_and_damage() {
        let s = sample();
        let b = serialize(&s, "{g}");
        assert_eq!(deserialize(&b, "{g}", Interface::Fmi2).unwrap(), s);
        assert!(matches!(deserialize(&b, "{other}", Interface::Fmi2), Err(StateError::Guid { .. })));
        // StepComplete is FMI 2.0's: refused by an FMI 3.0 instance even with the same token.
        assert!(matches!(deserialize(&b, "{g}", Interface::Fmi3), Err(StateError::OtherInterface(ModelState::StepComplete, _))));
        for i in 0..b.len() {
            let mut c = b.clone();
            c[i] ^= 0x10;
            assert!(deserialize(&c, "{g}", Interface::Fmi2).is_err(), "flipped byte {i} accepted");
        }
        for n in 0..b.len() {
            assert!(deserialize(&b[..n], "{g}", Interface::Fmi2).is_err(), "truncated to {n} accepted");
        }
    }
}
