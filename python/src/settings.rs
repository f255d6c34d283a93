//! The keyword arguments of `study` and `sweep`, parsed by the study
//! crate's settings tables (gearpair_study::registry): each keyword is a
//! row's, its value extracted as the row's kind says; the defaults are the
//! rows' (the command line's).

use crate::error::Error;
use gearpair_study::registry::{Kind, Row, Table, Value};
use gearpair_study::sweep::{Direction, Spacing};
use gearpair_study::Case;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::str::FromStr;

/// The settings of table `T` from the keyword arguments of `function`:
/// an unknown keyword is a `TypeError`, as Python's own; `None` leaves a
/// setting at its default (unset, for one that may be).
pub fn from_kwargs<T: Table>(function: &str, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<T> {
    let mut settings = T::default();
    for (k, v) in kwargs.map(|d| d.iter().collect::<Vec<_>>()).unwrap_or_default() {
        let keyword: String = k.extract()?;
        let Some(key) = T::key(&keyword) else {
            return Err(PyTypeError::new_err(format!("{function}() got an unexpected keyword argument '{keyword}'")));
        };
        if v.is_none() {
            continue;
        }
        let value = value_of(T::row(key), &v)?;
        settings.set(key, value).map_err(|e| PyTypeError::new_err(e.to_string()))?;
    }
    Ok(settings)
}

/// A `TypeError` named after the keyword, as PyO3 names an argument it cannot
/// extract; other errors (OverflowError for a negative count) stay as they are.
fn named(keyword: &str, e: PyErr) -> PyErr {
    Python::attach(|py| {
        if e.is_instance_of::<PyTypeError>(py) {
            PyTypeError::new_err(format!("argument '{keyword}': {}", e.value(py)))
        } else {
            e
        }
    })
}

/// The value of `v` as the setting of `row`.
fn value_of(row: &Row, v: &Bound<'_, PyAny>) -> PyResult<Value> {
    let kw = row.name.keyword;
    let wrap = |e: PyErr| named(kw, e);
    let choice = |e| PyErr::from(Error::Choice(e));
    Ok(match row.kind {
        Kind::Count => Value::Count(v.extract().map_err(wrap)?),
        Kind::Real => Value::Real(v.extract().map_err(wrap)?),
        Kind::OptionalReal => Value::OptionalReal(Some(v.extract().map_err(wrap)?)),
        Kind::Seed => Value::Seed(v.extract().map_err(wrap)?),
        Kind::OptionalSeed => Value::OptionalSeed(Some(v.extract().map_err(wrap)?)),
        Kind::Switch => Value::Switch(v.extract().map_err(wrap)?),
        Kind::Cases => {
            let names: Vec<String> = v.extract().map_err(wrap)?;
            Value::Cases(names.iter().map(|c| Case::from_str(c)).collect::<Result<_, _>>().map_err(Error::from)?)
        }
        Kind::Reals => Value::Reals(v.extract().map_err(wrap)?),
        Kind::Spacing => Value::Spacing(Spacing::from_str(&v.extract::<String>().map_err(wrap)?).map_err(choice)?),
        Kind::Direction => Value::Direction(Direction::from_str(&v.extract::<String>().map_err(wrap)?).map_err(choice)?),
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
