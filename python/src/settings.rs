//! The keyword arguments of `study` and `sweep`, parsed by the study
//! crate's settings tables (gearpair_study::registry): each keyword is a
//! row's, its value extracted as the row's kind says; the defaults are the
//! rows' (the command line's).

use crate::convert::did_you_mean;
use crate::error::Error;
use gearpair_study::registry::{Kind, Row, Table, Value};
use gearpair_study::sweep::{Direction, Spacing, UnknownChoice};
use gearpair_study::Case;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::str::FromStr;

/// The settings of table `T` from the keyword arguments of `function`:
/// an unknown keyword is a `TypeError`, as Python's own, with the nearest
/// keyword; `None` leaves a setting at its default (unset, for one that may
/// be).
pub fn from_kwargs<T: Table>(function: &str, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<T> {
    let mut settings = T::default();
    for (k, v) in kwargs.map(|d| d.iter().collect::<Vec<_>>()).unwrap_or_default() {
        let keyword: String = k.extract()?;
        let Some(key) = T::key(&keyword) else {
            let hint = did_you_mean(&keyword, T::rows().iter().map(|r| r.name.keyword));
            return Err(PyTypeError::new_err(format!(
                "{function}() got an unexpected keyword argument '{keyword}'{hint} (help(gearpair.{function}) lists the settings)"
            )));
        };
        if v.is_none() {
            continue;
        }
        let value = value_of(T::row(key), &v)?;
        settings.set(key, value).map_err(|e| PyTypeError::new_err(e.to_string()))?;
    }
    Ok(settings)
}

/// What a value of `kind` is, in a message.
fn wanted(kind: Kind) -> &'static str {
    match kind {
        Kind::Count | Kind::Seed | Kind::OptionalSeed => "a whole number",
        Kind::Real | Kind::OptionalReal => "a number",
        Kind::Switch => "True or False",
        Kind::Cases => "a case name or a list of them",
        Kind::Reals => "a number or a list of numbers",
        Kind::Spacing | Kind::Direction => "a name",
    }
}

/// The `TypeError` for `v`, not a value of `row`: the keyword, what it
/// takes (unit, allowed values) and what was given.
fn wrong_type(row: &Row, v: &Bound<'_, PyAny>) -> PyErr {
    Error::Type { what: row.name.keyword.to_string(), wanted: wanted(row.kind), detail: describe(row, v) }.into()
}

/// ", allowed: ...; got str '8'": the row's unit and allowed values, and the value given.
fn describe(row: &Row, v: &Bound<'_, PyAny>) -> String {
    let unit = if row.unit.is_empty() { String::new() } else { format!(" [{}]", row.unit) };
    format!("{unit} ({}), not {}", row.allowed, given(v))
}

/// The value given, for a message: its type and its repr.
pub fn given(v: &Bound<'_, PyAny>) -> String {
    let ty = v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "object".into());
    let repr = v.repr().map(|r| r.to_string()).unwrap_or_default();
    let repr: String = if repr.chars().count() > 40 { repr.chars().take(37).chain("...".chars()).collect() } else { repr };
    format!("{ty} {repr}")
}

/// A whole number of the range of `T` (not a bool, not a float).
fn whole<T: TryFrom<i128>>(row: &Row, v: &Bound<'_, PyAny>) -> PyResult<T> {
    if v.is_instance_of::<PyBool>() || !v.is_instance_of::<PyInt>() {
        return Err(wrong_type(row, v));
    }
    let n: i128 = v.extract().map_err(|_| wrong_type(row, v))?;
    T::try_from(n)
        .map_err(|_| Error::Range { what: row.name.keyword.to_string(), wanted: wanted(row.kind), detail: describe(row, v) }.into())
}

/// A number (an int or a float, not a bool or a string).
fn real(row: &Row, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if v.is_instance_of::<PyBool>() || !(v.is_instance_of::<PyInt>() || v.is_instance_of::<PyFloat>()) {
        return Err(wrong_type(row, v));
    }
    v.extract().map_err(|_| wrong_type(row, v))
}

/// One item (a str, a number) or a list or tuple of items.
fn items<'py>(v: &Bound<'py, PyAny>) -> Vec<Bound<'py, PyAny>> {
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        v.try_iter().map(|it| it.filter_map(Result::ok).collect()).unwrap_or_default()
    } else {
        vec![v.clone()]
    }
}

/// The value of `v` as the setting of `row`.
fn value_of(row: &Row, v: &Bound<'_, PyAny>) -> PyResult<Value> {
    let text = |v: &Bound<'_, PyAny>| -> PyResult<String> {
        if v.is_instance_of::<PyString>() {
            v.extract()
        } else {
            Err(wrong_type(row, v))
        }
    };
    let choice = |e: UnknownChoice| PyErr::from(Error::Choice(e));
    Ok(match row.kind {
        Kind::Count => Value::Count(whole(row, v)?),
        Kind::Real => Value::Real(real(row, v)?),
        Kind::OptionalReal => Value::OptionalReal(Some(real(row, v)?)),
        Kind::Seed => Value::Seed(whole(row, v)?),
        Kind::OptionalSeed => Value::OptionalSeed(Some(whole(row, v)?)),
        Kind::Switch => Value::Switch(v.cast::<PyBool>().map_err(|_| wrong_type(row, v))?.is_true()),
        Kind::Cases => {
            let mut cases = Vec::new();
            for item in items(v) {
                let name = text(&item).map_err(|_| wrong_type(row, v))?;
                cases.push(Case::from_str(&name).map_err(Error::from)?);
            }
            Value::Cases(cases)
        }
        Kind::Reals => Value::Reals(items(v).iter().map(|x| real(row, x).map_err(|_| wrong_type(row, v))).collect::<PyResult<_>>()?),
        Kind::Spacing => Value::Spacing(Spacing::from_str(&text(v)?).map_err(choice)?),
        Kind::Direction => Value::Direction(Direction::from_str(&text(v)?).map_err(choice)?),
    })
}

/// A value as a Python object: lists as lists, choices and cases by name,
/// an unset one as what unset means (`row.unset`).
fn py_value<'py>(py: Python<'py>, row: &Row, v: Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Count(n) => n.into_pyobject(py)?.into_any(),
        Value::Real(x) | Value::OptionalReal(Some(x)) => x.into_pyobject(py)?.into_any(),
        Value::Seed(s) | Value::OptionalSeed(Some(s)) => s.into_pyobject(py)?.into_any(),
        Value::OptionalReal(None) | Value::OptionalSeed(None) => row.unset.into_pyobject(py)?.into_any(),
        Value::Switch(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Cases(c) => PyList::new(py, c.iter().map(|c| c.to_string()))?.into_any(),
        Value::Reals(v) => PyList::new(py, v)?.into_any(),
        Value::Spacing(s) => s.to_string().into_pyobject(py)?.into_any(),
        Value::Direction(d) => d.to_string().into_pyobject(py)?.into_any(),
    })
}

/// The defaults of table `T` by keyword (`STUDY_DEFAULTS`, `SWEEP_DEFAULTS`).
pub fn defaults<T: Table>(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    let settings = T::default();
    for &k in T::KEYS {
        let row = T::row(k);
        d.set_item(row.name.keyword, py_value(py, row, settings.get(k))?)?;
    }
    Ok(d)
}

/// The rows of table `T` (`SETTINGS["study"]`, `SETTINGS["sweep"]`): per
/// setting its keyword, flag, type, default, unit, allowed values, what
/// unset means and its doc.
pub fn rows<T: Table>(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let list = PyList::empty(py);
    for &k in T::KEYS {
        let row = T::row(k);
        let d = PyDict::new(py);
        d.set_item("keyword", row.name.keyword)?;
        d.set_item("flag", row.name.flag)?;
        d.set_item("type", row.kind.python())?;
        d.set_item("default", py_value(py, row, (row.default)())?)?;
        d.set_item("unit", row.unit)?;
        d.set_item("allowed", row.allowed)?;
        d.set_item("unset", row.unset)?;
        d.set_item("doc", row.doc.trim())?;
        list.append(d)?;
    }
    Ok(list)
}
