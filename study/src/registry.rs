//! The settings of the study and the sweep, typed once: the counterpart of
//! the variables' registry (`gearpair::core::registry`). A `settings!`
//! table declares, one row per setting, the field of the unchecked
//! settings ([`crate::StudySettings`], [`crate::sweep::SweepSettings`]),
//! its default, its key, its command-line flag (the Python keyword is the
//! field's name), unit, allowed values and a one-line doc. From the rows
//! come clap's arguments (gearpair-cli), the Python keyword parsing and the
//! `.pyi` stub (python/), the names in messages ([`Naming`]), the defaults
//! and the tables of docs/settings.md (`markdown`).
//!
//! A setting that may be left unset is an `Option` (its row says what unset
//! means); the checks that make the run's settings out of the unchecked
//! ones are one `TryFrom` per table (crate::config, crate::sweep).

use crate::sweep::{Direction, Spacing};
use crate::Case;

/// The type of a setting's value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A whole number >= 0 (`usize`).
    Count,
    /// A number (`f64`).
    Real,
    /// A number, or unset (`Option<f64>`).
    OptionalReal,
    /// A seed (`u32`).
    Seed,
    /// A seed, or unset (`Option<u32>`).
    OptionalSeed,
    /// On or off (`bool`); its flag `--no-NAME` turns it off.
    Switch,
    /// A list of cases ("A".."D").
    Cases,
    /// A list of numbers.
    Reals,
    /// `lin` or `log`.
    Spacing,
    /// `up`, `down`, `both` or `independent`.
    Direction,
}

impl Kind {
    /// The type as the docs and the Python stub write it.
    pub const fn python(self) -> &'static str {
        match self {
            Kind::Count | Kind::Seed => "int",
            Kind::Real => "float",
            Kind::OptionalReal => "float | None",
            Kind::OptionalSeed => "int | None",
            Kind::Switch => "bool",
            Kind::Cases => "str | list[str]",
            Kind::Reals => "float | list[float]",
            Kind::Spacing | Kind::Direction => "str",
        }
    }

    /// Whether the setting may be unset (`None`).
    pub const fn optional(self) -> bool {
        matches!(self, Kind::OptionalReal | Kind::OptionalSeed)
    }

    /// Whether the command line takes a comma-separated list.
    pub const fn list(self) -> bool {
        matches!(self, Kind::Cases | Kind::Reals)
    }
}

/// A setting's value, of any [`Kind`].
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Count(usize),
    Real(f64),
    OptionalReal(Option<f64>),
    Seed(u32),
    OptionalSeed(Option<u32>),
    Switch(bool),
    Cases(Vec<Case>),
    Reals(Vec<f64>),
    Spacing(Spacing),
    Direction(Direction),
}

impl Value {
    pub fn kind(&self) -> Kind {
        match self {
            Value::Count(_) => Kind::Count,
            Value::Real(_) => Kind::Real,
            Value::OptionalReal(_) => Kind::OptionalReal,
            Value::Seed(_) => Kind::Seed,
            Value::OptionalSeed(_) => Kind::OptionalSeed,
            Value::Switch(_) => Kind::Switch,
            Value::Cases(_) => Kind::Cases,
            Value::Reals(_) => Kind::Reals,
            Value::Spacing(_) => Kind::Spacing,
            Value::Direction(_) => Kind::Direction,
        }
    }

    /// The value as the command line writes it (each item of a list
    /// alone), none when unset.
    pub fn items(&self) -> Option<Vec<String>> {
        let one = |s: String| Some(vec![s]);
        match self {
            Value::Count(n) => one(n.to_string()),
            Value::Real(x) | Value::OptionalReal(Some(x)) => one(x.to_string()),
            Value::Seed(s) | Value::OptionalSeed(Some(s)) => one(s.to_string()),
            Value::OptionalReal(None) | Value::OptionalSeed(None) => None,
            Value::Switch(b) => one(b.to_string()),
            Value::Cases(c) => Some(c.iter().map(|c| c.to_string()).collect()),
            Value::Reals(v) => Some(v.iter().map(|x| x.to_string()).collect()),
            Value::Spacing(s) => one(s.to_string()),
            Value::Direction(d) => one(d.to_string()),
        }
    }
}

/// A Rust type a setting can have: its [`Kind`] and its [`Value`].
pub trait SettingType: Sized {
    const KIND: Kind;
    fn into_value(self) -> Value;
    fn from_value(v: Value) -> Option<Self>;
}

macro_rules! setting_type {
    ($ty:ty, $kind:ident) => {
        impl SettingType for $ty {
            const KIND: Kind = Kind::$kind;
            fn into_value(self) -> Value {
                Value::$kind(self)
            }
            fn from_value(v: Value) -> Option<Self> {
                match v {
                    Value::$kind(x) => Some(x),
                    _ => None,
                }
            }
        }
    };
}

setting_type!(usize, Count);
setting_type!(f64, Real);
setting_type!(Option<f64>, OptionalReal);
setting_type!(u32, Seed);
setting_type!(Option<u32>, OptionalSeed);
setting_type!(bool, Switch);
setting_type!(Vec<Case>, Cases);
setting_type!(Vec<f64>, Reals);
setting_type!(Spacing, Spacing);
setting_type!(Direction, Direction);

/// How a message names a setting.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Naming {
    /// As the command line's flag, `--t-in`.
    #[default]
    Flag,
    /// As the Python keyword argument, `t_in`.
    Keyword,
}

/// How a message or a front end names a setting: its command-line flag
/// (`--t-in`, `--no-step-study`) and its Python keyword (`t_in`, `step_study`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Name {
    pub flag: &'static str,
    pub keyword: &'static str,
}

impl Name {
    /// The name as `naming` writes it.
    pub const fn get(self, naming: Naming) -> &'static str {
        match naming {
            Naming::Flag => self.flag,
            Naming::Keyword => self.keyword,
        }
    }
}

/// One setting: its names, type, default, unit, what is allowed, what
/// unset means (optional settings) and its doc.
#[derive(Clone, Copy, Debug)]
pub struct Row {
    pub name: Name,
    pub kind: Kind,
    /// The default (the command line's and the Python package's).
    pub default: fn() -> Value,
    /// SI unit, "" for none.
    pub unit: &'static str,
    /// The values allowed, as the checks enforce them.
    pub allowed: &'static str,
    /// What leaving it unset does ("" for a setting that cannot be unset).
    pub unset: &'static str,
    /// One line.
    pub doc: &'static str,
}

impl Row {
    /// The default as the docs write it.
    pub fn default_text(&self) -> String {
        match (self.default)().items() {
            Some(items) => items.join(","),
            None => format!("unset: {}", self.unset),
        }
    }

    /// The default as Python writes it.
    pub fn python_default(&self) -> String {
        match (self.default)() {
            Value::OptionalReal(None) | Value::OptionalSeed(None) => "None".into(),
            Value::Switch(b) => if b { "True" } else { "False" }.into(),
            Value::Cases(c) => format!("[{}]", c.iter().map(|c| format!("\"{c}\"")).collect::<Vec<_>>().join(", ")),
            Value::Reals(v) => format!("[{}]", v.iter().map(|x| python_float(*x)).collect::<Vec<_>>().join(", ")),
            Value::Real(x) | Value::OptionalReal(Some(x)) => python_float(x),
            Value::Spacing(s) => format!("\"{s}\""),
            Value::Direction(d) => format!("\"{d}\""),
            v => v.items().map(|i| i.join(",")).unwrap_or_default(),
        }
    }
}

/// A float as Python's repr writes it (1e-05, 2340.7, 2.0).
fn python_float(x: f64) -> String {
    let s = format!("{x:?}");
    match s.split_once('e') {
        Some((m, e)) if e.starts_with('-') && e.len() == 2 => format!("{m}e-0{}", &e[1..]),
        Some((m, e)) if !e.starts_with('-') => format!("{m}e+{e}"),
        _ => s,
    }
}

/// A [`Value`] of the wrong [`Kind`] given to a setting: a front end's
/// mistake, never the user's.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{keyword}: a value of kind {wanted:?} is needed, not {got:?}")]
pub struct WrongKind {
    pub keyword: &'static str,
    pub wanted: Kind,
    pub got: Kind,
}

/// A table of settings: its rows, and each setting read and written as a [`Value`].
pub trait Table: Default {
    /// The key of one setting.
    type Key: Copy + 'static;
    /// Every key, in the rows' order.
    const KEYS: &'static [Self::Key];
    /// The rows, in the keys' order.
    fn rows() -> &'static [Row];
    fn row(key: Self::Key) -> &'static Row;
    fn get(&self, key: Self::Key) -> Value;
    fn set(&mut self, key: Self::Key, v: Value) -> Result<(), WrongKind>;
    /// The key of the setting the Python keyword `keyword` names.
    fn key(keyword: &str) -> Option<Self::Key> {
        Self::KEYS.iter().copied().find(|&k| Self::row(k).name.keyword == keyword)
    }
}

/// Declares a table of settings: the struct of the unchecked settings (one
/// field per row, named as the Python keyword), its `Default`, the key
/// enum and the rows. A row:
///
/// ```text
/// /// One-line doc.
/// field: Type = default, Key, "--flag", unit "s", allowed "> 0", unset "";
/// ```
#[macro_export]
macro_rules! settings {
    (
        $(#[$meta:meta])*
        pub struct $name:ident, key $key:ident {
            $(
                #[doc = $doc:literal]
                $field:ident: $ty:ty = $default:expr, $variant:ident, $flag:literal,
                    unit $unit:literal, allowed $allowed:literal, unset $unset:literal;
            )+
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Debug, PartialEq)]
        // The rows' docs are the help texts too, where "[s]" is a unit.
        #[allow(rustdoc::broken_intra_doc_links)]
        pub struct $name {
            $( #[doc = $doc] pub $field: $ty, )+
        }

        #[doc = concat!("One setting of [`", stringify!($name), "`].")]
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[allow(rustdoc::broken_intra_doc_links)] // as the struct's
        pub enum $key {
            $( #[doc = $doc] $variant, )+
        }

        impl $key {
            /// The setting's flag and keyword.
            pub fn names(self) -> $crate::registry::Name {
                <$name as $crate::registry::Table>::row(self).name
            }

            /// The setting's name as `naming` writes it.
            pub fn name(self, naming: $crate::registry::Naming) -> &'static str {
                <$name as $crate::registry::Table>::row(self).name.get(naming)
            }
        }

        impl Default for $name {
            fn default() -> $name {
                $name { $( $field: $default, )+ }
            }
        }

        impl $crate::registry::Table for $name {
            type Key = $key;
            const KEYS: &'static [$key] = &[ $( $key::$variant, )+ ];

            fn rows() -> &'static [$crate::registry::Row] {
                const ROWS: &[$crate::registry::Row] = &[ $(
                    $crate::registry::Row {
                        name: $crate::registry::Name { flag: $flag, keyword: stringify!($field) },
                        kind: <$ty as $crate::registry::SettingType>::KIND,
                        default: || <$ty as $crate::registry::SettingType>::into_value($default),
                        unit: $unit,
                        allowed: $allowed,
                        unset: $unset,
                        doc: $doc,
                    },
                )+ ];
                ROWS
            }

            fn row(key: $key) -> &'static $crate::registry::Row {
                &Self::rows()[key as usize]
            }

            fn get(&self, key: $key) -> $crate::registry::Value {
                match key {
                    $( $key::$variant => $crate::registry::SettingType::into_value(self.$field.clone()), )+
                }
            }

            fn set(&mut self, key: $key, v: $crate::registry::Value) -> Result<(), $crate::registry::WrongKind> {
                let got = v.kind();
                match key {
                    $( $key::$variant => {
                        self.$field = $crate::registry::SettingType::from_value(v).ok_or($crate::registry::WrongKind {
                            keyword: stringify!($field),
                            wanted: <$ty as $crate::registry::SettingType>::KIND,
                            got,
                        })?;
                    } )+
                }
                Ok(())
            }
        }
    };
}

/// The names of the settings of `simulate` and `step-study` that no table
/// holds (their other settings are named as the study's).
pub const T_LOAD: Name = Name { flag: "--t-load", keyword: "t_load" };
pub const WINDOW: Name = Name { flag: "--window", keyword: "window" };

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnosis::diagnose::DiagnoseSettings;
    use crate::sweep::SweepSettings;
    use crate::tables::all_names;
    use crate::StudySettings;

    fn check_names<T: Table>() {
        for r in T::rows() {
            let plain = r.name.flag.trim_start_matches("--").trim_start_matches("no-").replace('-', "_");
            let keyword = r.name.keyword.trim_end_matches("_rpm");
            assert_eq!(plain, keyword, "{:?}", r.name);
            assert_eq!(r.name.flag.starts_with("--no-"), r.kind == Kind::Switch, "a switch's flag turns it off: {:?}", r.name);
            assert!(!r.doc.trim().is_empty() && !r.doc.contains('\n') && !r.allowed.is_empty(), "{:?}", r.name);
            assert_eq!(r.kind.optional(), !r.unset.is_empty(), "an optional setting says what unset means: {:?}", r.name);
        }
    }

    #[test]
    fn flags_and_keywords_are_one_name_and_every_row_is_documented() {
        check_names::<StudySettings>();
        check_names::<SweepSettings>();
        check_names::<DiagnoseSettings>();
        let names = all_names();
        let mut flags: Vec<&str> = names.iter().map(|n| n.flag).collect();
        flags.sort();
        flags.dedup();
        assert_eq!(flags.len(), names.len(), "a flag names one setting");
    }

    fn round_trip<T: Table>() {
        let mut s = T::default();
        for &k in T::KEYS {
            let r = T::row(k);
            assert_eq!(s.get(k), (r.default)(), "{:?}", r.name);
            assert_eq!(s.get(k).kind(), r.kind);
            s.set(k, (r.default)()).unwrap();
            assert_eq!(T::key(r.name.keyword).map(|k| T::row(k).name), Some(r.name));
        }
        let first = T::KEYS[0];
        let wrong = if T::row(first).kind == Kind::Switch { Value::Count(1) } else { Value::Switch(true) };
        assert!(s.set(first, wrong).is_err(), "a value of another kind is refused");
        assert!(T::key("no_such_setting").is_none());
    }

    #[test]
    fn every_setting_reads_and_writes_its_default_by_its_keyword() {
        round_trip::<StudySettings>();
        round_trip::<SweepSettings>();
        round_trip::<DiagnoseSettings>();
    }

    #[test]
    fn python_writes_floats_as_its_repr() {
        assert_eq!(python_float(1e-5), "1e-05");
        assert_eq!(python_float(2340.7), "2340.7");
        assert_eq!(python_float(2.0), "2.0");
        assert_eq!(python_float(1e300), "1e+300");
    }
}
