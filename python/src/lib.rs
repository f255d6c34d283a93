//! `gearpair._native`: the Python package's native module over the
//! physics core and the study crate (python/gearpair/__init__.py is the
//! package; python/README section in the top-level README).
//!
//! - `parameters()`, `inputs()`, `outputs()`: the registry, under the FMU's names;
//! - `simulate(...)`: one run on an output grid, as `gearpair simulate`
//!   (study::simulate::Rows), returned as numpy arrays, the GIL released;
//! - `study(...)`: the paper's study as `gearpair study` runs it, its
//!   realisations on rayon's pool here or handed to a Python submitter
//!   (Dask, gearpair/_dask.py) as task bytes (study::wire);
//! - `sweep(...)`: the speed sweep as `gearpair sweep` runs it, its tasks
//!   likewise (sweep.rs, study::sweep::wire);
//! - `run_task(bytes) -> bytes`: one realisation or sweep task, what a Dask
//!   worker runs.
//!
//! The settings are checked by the study crate (StudySettings,
//! SweepSettings), as the command line's flags are; its messages name them
//! by their keywords here.
//!
//! Nothing panics across the boundary: every failure is a `Result` turned
//! into a Python exception (error.rs); PyO3 would turn a panic into a
//! `PanicException` rather than unwind into Python.

mod convert;
mod error;
mod runner;
mod settings;
mod sweep;

use convert::{chosen_outputs, param_set, schedule, signals, study_dict, typed, var_dict};
use error::Error;
use gearpair::core::registry::{self, Access, Causality, Key, Kind, Var};
use gearpair::core::{Inputs, Model, ParamSet, T_IN_RATED};
use gearpair_study::report::{write_report, NoFigures};
use gearpair_study::run::study_inputs;
use gearpair_study::settings::{finite, run_length, Naming::Keyword};
use gearpair_study::simulate::{Rows, Signal};
use gearpair_study::tables::all_names;
use gearpair_study::{config, run_study, run_study_on, StudyConfig, StudyKey, StudyResult, StudySettings};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyList};
use runner::{LocalReporting, Raised, Submit};
use std::path::PathBuf;
use std::sync::Arc;

/// The parameters of the model, in registry order: a list of dicts with
/// name, kind ("Real", "Integer", "Boolean"), unit, display_unit, default
/// (the FMU's start value), min and max (None for Booleans) and description.
/// The names are the FMU's, `--set`'s and the TOML files'.
#[pyfunction]
fn parameters(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let d = ParamSet::DEFAULT;
    let list = PyList::empty(py);
    for v in registry::parameters() {
        let item = var_dict(py, v)?;
        item.set_item("default", typed(py, v.kind, v.param_value(&d).unwrap_or(f64::NAN))?)?;
        item.set_item("min", v.min.map(|x| typed(py, v.kind, x)).transpose()?)?;
        item.set_item("max", v.max.map(|x| typed(py, v.kind, x)).transpose()?)?;
        list.append(item)?;
    }
    Ok(list)
}

/// The inputs (T_in, T_load, omega_in): dicts with name, kind, unit,
/// display_unit, description and start (the FMU's start value).
#[pyfunction]
fn inputs(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let list = PyList::empty(py);
    for v in registry::of(Causality::Input) {
        let item = var_dict(py, v)?;
        if let Access::Input { start, .. } = v.access {
            item.set_item("start", start())?;
        }
        list.append(item)?;
    }
    Ok(list)
}

/// The outputs, in registry order: dicts with name, kind, unit,
/// display_unit and description. `simulate` returns them by these names.
#[pyfunction]
fn outputs(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let list = PyList::empty(py);
    for v in registry::of(Causality::Output) {
        list.append(var_dict(py, v)?)?;
    }
    Ok(list)
}

/// One output column.
enum Column {
    Real(Vec<f64>),
    Integer(Vec<i32>),
}

/// A run's columns: the time, then the chosen outputs.
struct Columns {
    time: Vec<f64>,
    cols: Vec<(&'static Var, Column)>,
}

/// The run of `simulate`, without the GIL.
fn run_simulation(
    p: ParamSet,
    model: Model,
    chosen: Vec<&'static Var>,
    given: Vec<(&'static Var, Signal)>,
    duration: f64,
    interval: f64,
) -> Result<Columns, Error> {
    let given_value = |k: Key| given.iter().find(|(v, _)| v.key == k).map(|(_, s)| s.at(0.0).0);
    let t_in = finite("inputs['T_in']", given_value(Key::TIn).unwrap_or(T_IN_RATED))?;
    // The command line's defaults: T_load balances T_in (its value at the
    // start) less the friction loss; omega_in is init.omega.
    let defaults = match given_value(Key::TLoad) {
        Some(_) => Inputs { t_in, t_load: 0.0, omega_in: p.params.omega0 },
        None => study_inputs(&p.params, t_in)?,
    };
    let rows = Rows::new(Arc::new(model), p.seed, schedule(defaults, given)?, duration, interval).map_err(Error::Stopped)?;
    let n = rows.rows();
    let memory = || Error::Memory { rows: n, columns: chosen.len() };
    let mut time = Vec::new();
    time.try_reserve_exact(n).map_err(|_| memory())?;
    let mut cols = Vec::with_capacity(chosen.len());
    for &v in &chosen {
        let col = if v.kind == Kind::Real {
            let mut c = Vec::new();
            c.try_reserve_exact(n).map_err(|_| memory())?;
            Column::Real(c)
        } else {
            let mut c = Vec::new();
            c.try_reserve_exact(n).map_err(|_| memory())?;
            Column::Integer(c)
        };
        cols.push((v, col));
    }
    for o in rows {
        let o = o.map_err(Error::Stopped)?;
        time.push(o.t);
        for (v, col) in &mut cols {
            let Access::Output(get) = v.access else { continue };
            match col {
                Column::Real(c) => c.push(get(&o)),
                Column::Integer(c) => c.push(get(&o) as i32),
            }
        }
    }
    Ok(Columns { time, cols })
}

/// One run of `duration` seconds from static equilibrium, sampled every
/// `interval` seconds (rows at i * interval, i = 0..round(duration /
/// interval)), exactly as `gearpair simulate` writes its CSV: the same
/// parameters and seed give bitwise the same numbers, and the FMU the same
/// outputs.
///
/// - params: {name: value} over the defaults (`gearpair.parameters()`),
///   the seed as params['seed']; each is checked as `--set` checks it.
/// - outputs: names of outputs (default: all, `gearpair.outputs()`).
/// - inputs: {name: value or (times, values)}: a constant, or a time table
///   that is linear between its times, holds its first and last values
///   outside them and steps where a time appears twice. Not given: T_in =
///   2340.7 N m, T_load the torque that balances T_in (its start value)
///   less the friction loss, omega_in = init.omega (as the command line).
///
/// Returns {"time": array, name: array for each output}: float64 arrays,
/// int32 for the Integer outputs. Integrates with the GIL released.
/// Raises ValueError for bad parameters, inputs or settings (the command
/// line's messages) and RuntimeError when the run diverges.
#[pyfunction]
#[pyo3(signature = (duration, interval, params=None, outputs=None, inputs=None))]
fn simulate<'py>(
    py: Python<'py>,
    duration: f64,
    interval: f64,
    params: Option<&Bound<'py, PyDict>>,
    outputs: Option<Vec<String>>,
    inputs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (p, model) = param_set(ParamSet::DEFAULT, params)?;
    run_length((StudyKey::Duration.names(), duration), (StudyKey::Interval.names(), interval), p.params.h, Keyword).map_err(Error::from)?;
    let chosen = chosen_outputs(outputs)?;
    let given = signals(inputs)?;
    let columns = py.detach(move || run_simulation(p, model, chosen, given, duration, interval))?;
    let out = PyDict::new(py);
    out.set_item("time", PyArray1::from_vec(py, columns.time))?;
    for (v, col) in columns.cols {
        match col {
            Column::Real(c) => out.set_item(v.name, PyArray1::from_vec(py, c))?,
            Column::Integer(c) => out.set_item(v.name, PyArray1::from_vec(py, c))?,
        }
    }
    Ok(out)
}

/// The study's settings (from the keyword arguments), checked by the study
/// crate as the command line's flags are (named by their keywords).
fn study_config(params: Option<&Bound<'_, PyDict>>, settings: StudySettings) -> Result<StudyConfig, Error> {
    if let Some(p) = params {
        if p.contains(Key::Seed.name()).unwrap_or(false) {
            return Err(Error::StudySeed);
        }
    }
    let (p, _) = param_set(ParamSet::new(config::study_base_params()), params)?;
    Ok(settings.config(p.params, Keyword)?)
}

/// The paper's study as `gearpair study` runs it, with the same settings
/// under the flags' names as keyword arguments (`settings`: the rows of the
/// study crate's table, docs/settings.md; their defaults, the command
/// line's, in `gearpair._native.STUDY_DEFAULTS`): cases ("A".."D"), the
/// realisations added until every sigma's 95 % CI is within `tol`, base
/// `seed` (realisation r uses seed + r), records of `duration` s after the
/// transient `discard` (default: from the slowest mode), `te_sigma_scan`
/// multiples, the step study, `calibration` (cases A and C again at the
/// te.sigma that gives Table 4's rise; `--no-calibration`) and `ablation`
/// (A and C with each other friction.direction; `--no-ablation`).
/// `params` are set over the study's base parameters (load.c = 3) as
/// `--set` does.
///
/// progress: True shows a progress bar; a callable is called as
/// progress(label, done, total) after each realisation.
/// submit: a callable submit(label, [task bytes]) -> [outcome bytes] that
/// runs the realisations elsewhere (gearpair.study(client=...) passes
/// Dask's); each task is run by run_task. out: a folder for the command
/// line's report (report.md, results.json, psd.csv; the figures are drawn
/// by the command line only).
///
/// Returns a dict of the figures (see the README). Runs with the GIL
/// released, taking it only to call `progress` or `submit`.
#[pyfunction]
#[pyo3(signature = (*, params=None, progress=None, submit=None, out=None, command=None, **settings))]
fn study<'py>(
    py: Python<'py>,
    params: Option<&Bound<'py, PyDict>>,
    progress: Option<Bound<'py, PyAny>>,
    submit: Option<Py<PyAny>>,
    out: Option<PathBuf>,
    command: Option<String>,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let settings = settings::from_kwargs::<StudySettings>("study", settings)?;
    let mut cfg = study_config(params, settings)?;
    let callback = match &progress {
        None => {
            cfg.progress = true;
            None
        }
        Some(p) if p.is_instance_of::<PyBool>() => {
            cfg.progress = p.is_truthy()?;
            None
        }
        Some(p) if p.is_callable() => {
            cfg.progress = false;
            Some(p.clone().unbind())
        }
        Some(_) => return Err(Error::Type { what: "progress".into(), wanted: "True, False or a callable" }.into()),
    };
    let command = command.unwrap_or_else(|| "gearpair.study(...) (Python)".to_string());
    let (res, raised): (Result<StudyResult, _>, Raised) = match (submit, callback) {
        (Some(submit), _) => {
            cfg.progress = false;
            let r = Submit { submit, raised: Raised::default() };
            let res = py.detach(|| run_study_on(cfg, &r));
            (res, r.raised)
        }
        (None, Some(progress)) => {
            let r = LocalReporting { progress, raised: Raised::default() };
            let res = py.detach(|| run_study_on(cfg, &r));
            (res, r.raised)
        }
        (None, None) => (py.detach(|| run_study(cfg)), Raised::default()),
    };
    let res = match res {
        Ok(r) => r,
        Err(e) => return Err(raised.take().unwrap_or_else(|| Error::Study(e).into())),
    };
    if let Some(dir) = out {
        py.detach(|| write_report(&dir, &res, &command, &NoFigures)).map_err(|e| Error::Study(e.into()))?;
    }
    study_dict(py, &res)
}

/// Runs one realisation of a study, or one task of a sweep, from its task
/// bytes (made by `study` or `sweep` for its submitter) and returns its
/// outcome as bytes: its statistics, or its error's message. What a Dask
/// worker runs; the GIL is released.
#[pyfunction]
fn run_task<'py>(py: Python<'py>, task: &[u8]) -> Bound<'py, PyBytes> {
    let task = task.to_vec();
    let outcome = py.detach(move || gearpair_study::wire::run_task_bytes(&task));
    PyBytes::new(py, &outcome)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("STUDY_DEFAULTS", settings::defaults::<StudySettings>(m.py())?)?;
    m.add("SWEEP_DEFAULTS", settings::defaults::<gearpair_study::sweep::SweepSettings>(m.py())?)?;
    // The settings' names in messages: the command line's flag and the keyword here.
    m.add("SETTING_NAMES", all_names().iter().map(|n| (n.flag, n.keyword)).collect::<Vec<_>>())?;
    m.add_function(wrap_pyfunction!(parameters, m)?)?;
    m.add_function(wrap_pyfunction!(inputs, m)?)?;
    m.add_function(wrap_pyfunction!(outputs, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(study, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(run_task, m)?)?;
    Ok(())
}
