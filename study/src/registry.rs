//! The settings of the study and the sweep, typed once: the counterpart of
//! the variables' registry (`gearpair::core::registry`). A [`settings!`]
//! table declares, one row per setting, the field of the unchecked
//! settings ([`crate::StudySettings`], [`crate::sweep::SweepSettings`]),
//! its default, its key, its command-line flag (the Python keyword is the
//! field's name), unit, allowed values and a one-line doc. From the rows
//! come clap's arguments (gearpair-cli), the Python keyword parsing and the
//! `.pyi` stub (python/), the names in messages ([`Naming`]), the defaults
//! and the tables of docs/settings.md ([`markdown`]).
//!
//! A setting that may be left unset is an `Option` (its row says what unset
//! means); the checks that make the run's settings out of the unchecked
//! ones are one `TryFrom` per table (crate::config, crate::sweep).

use crate::settings::Naming;
use crate::sweep::{Direction, Spacing};
use crate::Case;
use std::fmt::Write as _;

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
        pub struct $name {
            $( #[doc = $doc] pub $field: $ty, )+
        }

        #[doc = concat!("One setting of [`", stringify!($name), "`].")]
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum $key {
            $( #[doc = $doc] $variant, )+
        }

        impl $key {
            /// The setting's flag and keyword.
            pub fn names(self) -> $crate::registry::Name {
                <$name as $crate::registry::Table>::row(self).name
            }

            /// The setting's name as `naming` writes it.
            pub fn name(self, naming: $crate::settings::Naming) -> &'static str {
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

/// Every name of every table (and [`T_LOAD`], [`WINDOW`]), each once.
pub fn all_names() -> Vec<Name> {
    let mut names: Vec<Name> = crate::StudySettings::rows().iter().chain(crate::sweep::SweepSettings::rows()).map(|r| r.name).collect();
    names.extend([T_LOAD, WINDOW]);
    let mut seen = Vec::new();
    names.retain(|n| {
        let new = !seen.contains(n);
        seen.push(*n);
        new
    });
    names
}

/// A table of `rows` in markdown: flag, keyword, type, default, unit, allowed, doc.
pub fn markdown_table(rows: &[Row]) -> String {
    let mut s = String::from("| Flag | Python keyword | Type | Default | Unit | Allowed | Description |\n|---|---|---|---|---|---|---|\n");
    for r in rows {
        let unit = if r.unit.is_empty() { "-" } else { r.unit };
        let _ = writeln!(
            s,
            "| `{}` | `{}` | {} | {} | {unit} | {} | {} |",
            r.name.flag,
            r.name.keyword,
            r.kind.python().replace('|', "\\|"),
            r.default_text(),
            r.allowed,
            r.doc.trim()
        );
    }
    s
}

/// docs/settings.md: the tables of the study's and the sweep's settings.
pub fn markdown() -> String {
    format!(
        "# Settings of the study and the sweep\n\n\
         <!-- generated from study/src/config.rs and study/src/sweep/mod.rs (the settings! tables); \
         rewrite with: GEARPAIR_WRITE_DOCS=1 cargo test -p gearpair-study --test settings_docs -->\n\n\
         Each setting is a flag of the command line and a keyword argument of the Python\n\
         package, with the same default; a bad value is refused with the same message,\n\
         naming it as the front end does. A switch is on by default; its flag turns it off\n\
         (`--no-step-study`), its keyword takes `True` or `False`. An unset setting\n\
         (`None` in Python) is computed as the table says.\n\n\
         ## `gearpair study`, `gearpair.study(...)`\n\n{}\n\
         ## `gearpair sweep`, `gearpair.sweep(...)`\n\n{}",
        markdown_table(crate::StudySettings::rows()),
        markdown_table(crate::sweep::SweepSettings::rows())
    )
}

/// A front end's own keyword of `gearpair.study` or `gearpair.sweep`
/// (beside the table's settings): its annotation, default and doc.
struct Front {
    keyword: &'static str,
    annotation: &'static str,
    default: &'static str,
    doc: &'static str,
}

const CLIENT: Front = Front {
    keyword: "client",
    annotation: "Any",
    default: "None",
    doc: "A ``dask.distributed.Client``: each task (a realisation, a sweep leg or speed) runs on the cluster's workers \
          (``pip install \"gearpair[dask]\"``); the figures are bitwise those of the local run. None: every core here.",
};
const PROGRESS: Front = Front {
    keyword: "progress",
    annotation: "Progress",
    default: "True",
    doc: "True: a progress bar (``tqdm.auto`` when installed, so it shows in Jupyter; else a line on stderr); \
          False: none; or a callable ``progress(label, done, total)``, called after each task.",
};
const PARAMS: Front = Front {
    keyword: "params",
    annotation: "Mapping[str, float | int | bool] | None",
    default: "None",
    doc: "Model parameters {name: value} in SI units over the base parameters, each checked against its bounds; \
          ``gearpair.parameters()`` lists the names, units, defaults and bounds.",
};
const OUT: Front = Front {
    keyword: "out",
    annotation: "str | PathLike[str] | None",
    default: "None",
    doc: "A folder for the command line's report files (written only when the run completes).",
};
const COMMAND: Front = Front {
    keyword: "command",
    annotation: "str | None",
    default: "None",
    doc: "The command the report names as its origin (default: this call).",
};
const LINEAR_ONLY: Front = Front {
    keyword: "linear_only",
    annotation: "bool",
    default: "False",
    doc: "ISO 6336-1's resonance speed and the linear modes alone, no run.",
};

/// One of the package's run functions: its name, summary, front-end
/// keywords (before and after the table's) and its table.
struct PyFunction {
    name: &'static str,
    summary: &'static str,
    before: &'static [Front],
    rows: &'static [Row],
    after: &'static [Front],
    returns: &'static str,
}

fn py_functions() -> [PyFunction; 2] {
    [
        PyFunction {
            name: "study",
            summary: "The paper's Monte Carlo study (cases A-D, Tables 3-5) as ``gearpair study`` runs it.",
            before: &[CLIENT, PROGRESS, PARAMS],
            rows: crate::StudySettings::rows(),
            after: &[OUT, COMMAND],
            returns: "StudyResult",
        },
        PyFunction {
            name: "sweep",
            summary: "The speed sweep (run-up and run-down through the mesh resonance) as ``gearpair sweep`` runs it.",
            before: &[CLIENT, PROGRESS, PARAMS],
            rows: crate::sweep::SweepSettings::rows(),
            after: &[LINEAR_ONLY, OUT, COMMAND],
            returns: "SweepResult",
        },
    ]
}

/// A row's doc for Python: the flags named by their keywords, a switch's
/// doc (written for its `--no-` flag) as what False does.
fn python_doc(r: &Row) -> String {
    let mut names = all_names();
    names.sort_by_key(|n| std::cmp::Reverse(n.flag.len()));
    let mut doc = r.doc.trim().to_string();
    for n in names {
        doc = doc.replace(n.flag, &format!("``{}``", n.keyword));
    }
    if r.kind == Kind::Switch {
        let mut c = doc.chars();
        let lower = c.next().map(|f| f.to_lowercase().chain(c).collect::<String>()).unwrap_or_default();
        doc = format!("False: {lower}");
    }
    doc
}

/// A docstring line (indented four) wrapped at 88 columns.
fn wrap(text: &str, indent: &str) -> String {
    let mut out = String::new();
    let mut line = String::new();
    for w in text.split_whitespace() {
        if !line.is_empty() && indent.len() + line.len() + 1 + w.len() > 88 {
            let _ = writeln!(out, "{indent}{line}");
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(w);
    }
    if !line.is_empty() {
        let _ = writeln!(out, "{indent}{line}");
    }
    out
}

/// The signature of `f` (from `def` to the return annotation).
fn py_signature(f: &PyFunction) -> String {
    let mut s = format!("def {}(\n    *,\n", f.name);
    let front = |s: &mut String, fr: &[Front]| {
        for a in fr {
            let _ = writeln!(s, "    {}: {} = {},", a.keyword, a.annotation, a.default);
        }
    };
    front(&mut s, f.before);
    for r in f.rows {
        let _ = writeln!(s, "    {}: {} = {},", r.name.keyword, r.kind.python(), r.python_default());
    }
    front(&mut s, f.after);
    let _ = write!(s, ") -> {}:", f.returns);
    s
}

/// The docstring of `f`: every keyword with its type, default, unit (SI)
/// and what is allowed.
fn py_docstring(f: &PyFunction) -> String {
    let mut s = format!("    \"\"\"{}\n\n    Parameters\n    ----------\n", f.summary);
    let front = |s: &mut String, fr: &[Front]| {
        for a in fr {
            let _ = writeln!(s, "    {} : {}, default {}", a.keyword, a.annotation, a.default);
            s.push_str(&wrap(a.doc, "        "));
        }
    };
    front(&mut s, f.before);
    for r in f.rows {
        let unit = if r.unit.is_empty() { String::new() } else { format!(", unit {}", r.unit) };
        let _ = writeln!(s, "    {} : {}, default {}{unit}", r.name.keyword, r.kind.python(), r.python_default());
        let unset = if r.unset.is_empty() { String::new() } else { format!(" None: {}.", r.unset) };
        s.push_str(&wrap(&format!("{}. Allowed: {}.{unset}", python_doc(r), r.allowed), "        "));
    }
    front(&mut s, f.after);
    let _ = write!(
        s,
        "\n    Returns\n    -------\n    {}\n        The figures, SI units (see its attributes); ``.to_pandas()`` for a table.\n    \"\"\"\n",
        f.returns
    );
    s
}

const GENERATED: &str = "# Generated from the settings tables of the study crate (study/src/registry.rs);\n\
                         # rewrite with: GEARPAIR_WRITE_DOCS=1 cargo test -p gearpair-study --test settings_docs\n";

/// python/gearpair/_api.py: `study` and `sweep` with one keyword per
/// setting (type, default, unit in the docstring), calling the package's
/// runner (python/gearpair/_run.py) with the settings by keyword.
pub fn python_api() -> String {
    let mut s = format!(
        "{GENERATED}\"\"\"``gearpair.study`` and ``gearpair.sweep``: one keyword per setting of the\n\
         study crate's tables (docs/settings.md), each documented with its unit.\"\"\"\n\
         from __future__ import annotations\n\n\
         from collections.abc import Mapping\n\
         from os import PathLike\n\
         from typing import Any\n\n\
         from . import _run\n\
         from ._run import Progress\n\
         from ._results import StudyResult, SweepResult\n\n\
         __all__ = [\"study\", \"sweep\"]\n"
    );
    for f in py_functions() {
        let _ = write!(s, "\n\n{}\n{}", py_signature(&f), py_docstring(&f));
        let front = |fr: &[Front]| fr.iter().map(|a| format!("{0}={0}", a.keyword)).collect::<Vec<_>>().join(", ");
        let settings: Vec<String> = f.rows.iter().map(|r| format!("{0}={0}", r.name.keyword)).collect();
        let _ = writeln!(
            s,
            "    return _run.{}(\n        {},\n        {},\n        settings=dict({}),\n    )",
            f.name,
            front(f.before),
            front(f.after),
            settings.join(", ")
        );
    }
    s
}

/// python/gearpair/__init__.pyi: the package's functions with explicit
/// keyword parameters, the settings from the tables (as python/gearpair/_api.py).
pub fn pyi() -> String {
    let mut s = format!(
        "{GENERATED}from collections.abc import Callable, Mapping, Sequence\n\
         from os import PathLike\n\
         from typing import Any, Union\n\n\
         import numpy as np\n\
         import numpy.typing as npt\n\n\
         from ._results import StudyResult as StudyResult, SweepResult as SweepResult\n\n\
         __version__: str\n\n\
         Progress = Union[bool, Callable[[str, int, int], object]]\n\n\
         def parameters() -> list[dict[str, Any]]: ...\n\
         def inputs() -> list[dict[str, Any]]: ...\n\
         def outputs() -> list[dict[str, Any]]: ...\n\
         def simulate(\n    duration: float,\n    interval: float,\n    params: Mapping[str, float | int | bool] | None = None,\n    \
         outputs: str | Sequence[str] | None = None,\n    inputs: Mapping[str, Any] | None = None,\n    progress: Progress = False,\n\
         ) -> npt.NDArray[np.void]: ...\n"
    );
    let _ = writeln!(
        s,
        "def static_te(\n    t_in: float = {:?},\n    points: int = 256,\n    params: Mapping[str, float | int | bool] | None = None,\n) -> dict[str, Any]: ...",
        gearpair::core::T_IN_RATED
    );
    for f in py_functions() {
        let _ = writeln!(s, "{} ...", py_signature(&f));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::SweepSettings;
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
    }

    #[test]
    fn python_writes_floats_as_its_repr() {
        assert_eq!(python_float(1e-5), "1e-05");
        assert_eq!(python_float(2340.7), "2340.7");
        assert_eq!(python_float(2.0), "2.0");
        assert_eq!(python_float(1e300), "1e+300");
    }
}
