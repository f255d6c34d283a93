//! The FMU's variable table: the core's registry
//! ([`crate::core::registry::VARIABLES`]) seen through FMI 2.0 and FMI 3.0,
//! with what FMI adds to it (the `initial` attribute, start values, the
//! lookup by value reference, the FMI types, the FMI 2.0 GUID and the FMI
//! 3.0 instantiation token, and FMI 3.0's independent variable `time`).
//! The lookup by value reference ([`var`]) is built at compile time; the
//! rest ([`Table::build`]: start values, GUID, token) by each instance that
//! needs it, which owns it and frees it with itself (the computed start value
//! of `T_load` takes a model, about 1 ms). So the library holds no heap
//! memory of its own: none is left once the last instance is freed.

use super::machine::Interface;
use crate::core::registry::{self, Access, Causality, Kind, Var, VARIABLES};
use crate::core::{Inputs, ParamSet};

/// The FMI types a getter or setter can ask for: FMI 2.0's four and FMI
/// 3.0's fourteen (GearPair's variables are Real/Float64, Integer/Int32 and
/// Boolean; the other types have no variables).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiType {
    Real,
    Integer,
    Boolean,
    String,
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Binary,
    Clock,
}

impl FmiType {
    /// The FMI 2.0 type of a registry kind.
    pub fn of(k: Kind) -> FmiType {
        FmiType::of_in(k, Interface::Fmi2)
    }

    /// The type of a registry kind in an interface.
    pub fn of_in(k: Kind, iface: Interface) -> FmiType {
        match (k, iface) {
            (Kind::Real, Interface::Fmi2) => FmiType::Real,
            (Kind::Integer, Interface::Fmi2) => FmiType::Integer,
            (Kind::Real, Interface::Fmi3) => FmiType::Float64,
            (Kind::Integer, Interface::Fmi3) => FmiType::Int32,
            (Kind::Boolean, _) => FmiType::Boolean,
        }
    }

    /// The element name in modelDescription.xml.
    pub fn name(self) -> &'static str {
        match self {
            FmiType::Real => "Real",
            FmiType::Integer => "Integer",
            FmiType::Boolean => "Boolean",
            FmiType::String => "String",
            FmiType::Float32 => "Float32",
            FmiType::Float64 => "Float64",
            FmiType::Int8 => "Int8",
            FmiType::UInt8 => "UInt8",
            FmiType::Int16 => "Int16",
            FmiType::UInt16 => "UInt16",
            FmiType::Int32 => "Int32",
            FmiType::UInt32 => "UInt32",
            FmiType::Int64 => "Int64",
            FmiType::UInt64 => "UInt64",
            FmiType::Binary => "Binary",
            FmiType::Clock => "Clock",
        }
    }
}

/// FMI 3.0's independent variable `time` (causality independent): value
/// reference 0, which the registry leaves free (checked at compile time, [`INDEX`]).
pub const TIME_VR: u32 = 0;
/// Its name.
pub const TIME_NAME: &str = "time";

/// The `initial` attribute; inputs have none.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    None,
    Exact,
    Calculated,
}

impl Initial {
    /// Parameters are exact, outputs calculated, inputs have none.
    pub fn of(v: &Var) -> Initial {
        match v.causality {
            Causality::Parameter => Initial::Exact,
            Causality::Output => Initial::Calculated,
            Causality::Input => Initial::None,
        }
    }
}

/// The `start` attribute.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Start {
    /// The start value as written in modelDescription.xml ("" for none).
    pub fn text(&self) -> String {
        match *self {
            Start::None => String::new(),
            Start::Real(v) => format!("{v:?}"),
            Start::Integer(v) => v.to_string(),
            Start::Boolean(v) => v.to_string(),
        }
    }
}

/// One ScalarVariable: the registry's variable and its start value.
#[derive(Clone, Copy)]
pub struct Entry {
    pub var: &'static Var,
    pub start: Start,
}

impl Entry {
    /// The FMI 2.0 type.
    pub fn fmi_type(&self) -> FmiType {
        FmiType::of(self.var.kind)
    }

    /// The FMI 3.0 type.
    pub fn fmi3_type(&self) -> FmiType {
        FmiType::of_in(self.var.kind, Interface::Fmi3)
    }

    pub fn initial(&self) -> Initial {
        Initial::of(self.var)
    }
}

/// The largest value reference of the registry.
const MAX_VR: usize = {
    let mut max = 0;
    let mut i = 0;
    while i < VARIABLES.len() {
        if VARIABLES[i].vr as usize > max {
            max = VARIABLES[i].vr as usize;
        }
        i += 1;
    }
    max
};

/// Position + 1 in [`VARIABLES`] of each value reference (0: none), built
/// at compile time: a value reference used twice, or FMI 3.0's `time`
/// ([`TIME_VR`]) used by a variable, does not compile.
static INDEX: [u8; MAX_VR + 1] = {
    let mut index = [0u8; MAX_VR + 1];
    let mut i = 0;
    assert!(VARIABLES.len() < u8::MAX as usize, "more variables than the index holds");
    while i < VARIABLES.len() {
        let vr = VARIABLES[i].vr as usize;
        assert!(vr != TIME_VR as usize, "a variable uses value reference 0, FMI 3.0's time");
        assert!(index[vr] == 0, "a value reference is used twice");
        index[vr] = (i + 1) as u8;
        i += 1;
    }
    index
};

/// The registry's variable with value reference `vr`.
#[inline]
pub fn var(vr: u32) -> Option<&'static Var> {
    match INDEX.get(vr as usize) {
        Some(&i) if i > 0 => Some(&VARIABLES[i as usize - 1]),
        _ => None,
    }
}

/// The table: the variables with their start values, GUID and token.
pub struct Table {
    /// ModelVariables order: the registry's (inputs, outputs, parameters).
    pub entries: Vec<Entry>,
    /// The inputs' start values.
    pub start_inputs: Inputs,
    /// The FMI 2.0 GUID (see [`guid_of`]).
    pub guid: String,
    /// The FMI 3.0 instantiation token (see [`token_of`]).
    pub token: String,
}

impl Table {
    /// Builds the table from the registry: parameters start at
    /// [`ParamSet::DEFAULT`], inputs at the operating point.
    pub fn build() -> Table {
        let start_inputs = registry::start_inputs();
        let defaults = ParamSet::DEFAULT;
        let entries: Vec<Entry> = VARIABLES
            .iter()
            .map(|var| {
                let start = match var.access {
                    Access::Param { get, .. } => {
                        let v = get(&defaults);
                        match var.kind {
                            Kind::Real => Start::Real(v),
                            Kind::Integer => Start::Integer(v as i32),
                            Kind::Boolean => Start::Boolean(v != 0.0),
                        }
                    }
                    Access::Input { get, .. } => Start::Real(get(&start_inputs)),
                    Access::Output(_) => Start::None,
                };
                Entry { var, start }
            })
            .collect();
        let guid = guid_of(&entries);
        let token = token_of(&entries);
        Table { entries, start_inputs, guid, token }
    }

    /// The FMI 2.0 GUID or the FMI 3.0 instantiation token.
    pub fn token_for(&self, iface: Interface) -> &str {
        match iface {
            Interface::Fmi2 => &self.guid,
            Interface::Fmi3 => &self.token,
        }
    }

    /// The variable with value reference `vr`.
    #[inline]
    pub fn get(&self, vr: u32) -> Option<&Entry> {
        match INDEX.get(vr as usize) {
            Some(&i) if i > 0 => Some(&self.entries[i as usize - 1]),
            _ => None,
        }
    }

    /// The variable called `name`.
    pub fn by_name(&self, name: &str) -> Option<&Entry> {
        self.entries.iter().find(|e| e.var.name == name)
    }
}

/// The GUID: a 128-bit FNV-1a hash of everything the table declares,
/// written as a UUID. It changes whenever a variable changes, and only then.
pub fn guid_of(entries: &[Entry]) -> String {
    hash_of("GearPair FMI 2.0 Co-Simulation; variable table format 1\n", entries)
}

/// The FMI 3.0 instantiation token: the same hash of the same variables
/// under another header, so that it differs from the GUID (a state
/// serialized by one interface is refused by the other, and an FMI 2.0
/// modelDescription.xml cannot pass for the FMI 3.0 one).
pub fn token_of(entries: &[Entry]) -> String {
    hash_of("GearPair FMI 3.0 Co-Simulation; variable table format 1\n", entries)
}

fn hash_of(header: &str, entries: &[Entry]) -> String {
    let mut text = String::from(header);
    for e in entries {
        let v = e.var;
        text.push_str(&format!(
            "{}|{}|{:?}|{:?}|{:?}|{:?}|{}|{:?}|{:?}|{}|{}|{}\n",
            v.name,
            v.vr,
            v.kind,
            v.causality,
            v.variability,
            e.initial(),
            e.start.text(),
            v.min,
            v.max,
            v.unit,
            v.display_unit,
            v.description
        ));
    }
    let h = fnv1a_128(text.as_bytes());
    let hex = format!("{h:032x}");
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}

/// 128-bit FNV-1a.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    let mut h = OFFSET;
    for &b in bytes {
        h ^= b as u128;
        h = h.wrapping_mul(PRIME);
    }
    h
}

pub(crate) fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
    }
}

pub(crate) fn variability_name(v: registry::Variability) -> &'static str {
    match v {
        registry::Variability::Fixed => "fixed",
        registry::Variability::Discrete => "discrete",
        registry::Variability::Continuous => "continuous",
    }
}

/// The variable list as a markdown table (for docs/variables.md and the FMU's
/// documentation): name, value reference, type, causality, variability,
/// start, unit, description.
pub fn markdown_table() -> String {
    let t = Table::build();
    let mut s =
        String::from("| name | vr | type | causality | variability | start | unit | description |\n|---|---|---|---|---|---|---|---|\n");
    for e in &t.entries {
        let v = e.var;
        let unit = match (v.unit, v.display_unit) {
            ("", _) => String::new(),
            (u, "") => u.to_string(),
            (u, d) => format!("{u} (display {d})"),
        };
        s.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} | {} | {} |\n",
            v.name,
            v.vr,
            e.fmi_type().name(),
            causality_name(v.causality),
            variability_name(v.variability),
            e.start.text(),
            unit,
            v.description.replace('|', "\\|")
        ));
    }
    s
}
