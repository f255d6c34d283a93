// The #[pyfunction]s' doc comments are their Python docstrings, where
// "[s]" is a unit: escaped for rustdoc, the backslashes would show in help().
#![allow(rustdoc::broken_intra_doc_links)]

//! `gearpair._native`: the Python package's native module over the
//! physics core and the study crate (python/gearpair/__init__.py is the
//! package; docs/python.md the user docs).
//!
//! - `parameters()`, `inputs()`, `outputs()`: the registry, under the FMU's names;
//! - `simulate(...)`: one run on an output grid, as `gearpair simulate`
//!   (study::simulate::Rows), returned as numpy arrays, the GIL released;
//! - `study(...)`: the paper's study as `gearpair study` runs it, its
//!   realisations on rayon's pool here or handed to a Python submitter
//!   (Dask, gearpair/_dask.py) as task bytes (study::wire);
//! - `sweep(...)`: the speed sweep as `gearpair sweep` runs it, its tasks
//!   likewise (sweep.rs, study::sweep::wire);
//! - `diagnose(...)`: the probability of detection of a fault as
//!   `gearpair diagnose` computes it (study::diagnosis::diagnose), its
//!   realisations on rayon's pool here, the GIL released;
//! - `static_te(...)`: the loaded static transmission error over a mesh
//!   cycle, as `gearpair static-te`;
//! - `dataset_cell(...)`: one cell of `gearpair.dataset`'s grid, checked,
//!   and its records (signals, indicators) for a list of seeds (dataset.rs);
//! - `run_task(bytes) -> bytes`: a study's task (up to four realisations,
//!   in vector lanes) or a sweep's (one task, or a batch of them), what a
//!   Dask worker runs; `tasks_in(bytes) -> int`: how many realisations or
//!   sweep tasks such bytes carry (what the submitter's progress counts).
//!
//! The settings are checked by the study crate (StudySettings,
//! SweepSettings), as the command line's flags are; its messages name them
//! by their keywords here.
//!
//! Nothing panics across the boundary: every failure is a `Result` turned
//! into a Python exception (error.rs); PyO3 would turn a panic into a
//! `PanicException` rather than unwind into Python.

mod convert;
mod dataset;
mod error;
mod interrupt;
mod runner;
mod settings;
mod sweep;

use convert::{chosen_outputs, param_set, schedule, signals, study_dict, typed, var_dict};
use error::Error;
use gearpair::core::registry::{self, Access, Causality, Key, Kind, Var};
use gearpair::core::{Inputs, Model, ParamSet, SimError, T_IN_RATED};
use gearpair_study::cancel::{Cancel, Halt};
use gearpair_study::diagnosis::diagnose::{fault_parameter, run_diagnose_until, DiagnoseSettings};
use gearpair_study::diagnosis::Indicator;
use gearpair_study::report::{write_report, NoFigures};
use gearpair_study::run::study_inputs;
use gearpair_study::settings::{finite, run_length, Naming::Keyword};
use gearpair_study::simulate::{Rows, Signal};
use gearpair_study::study::run_study_until;
use gearpair_study::tables::all_names;
use gearpair_study::{config, Local, StudyConfig, StudyKey, StudyResult, StudySettings};
use interrupt::interruptible;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyInt, PyList};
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
    /// Why the run did not start in static equilibrium (simulate warns).
    start: Option<SimError>,
}

/// The run of `simulate`, without the GIL.
fn run_simulation(
    p: ParamSet,
    model: Model,
    chosen: Vec<&'static Var>,
    given: Vec<(&'static Var, Signal)>,
    duration: f64,
    interval: f64,
    (cancel, progress): (&dyn Cancel, Option<Py<PyAny>>),
) -> Result<Columns, Error> {
    let given_value = |k: Key| given.iter().find(|(v, _)| v.key == k).map(|(_, s)| s.at(0.0).0);
    let t_in = finite("inputs['T_in']", given_value(Key::TIn).unwrap_or(T_IN_RATED))?;
    // The command line's defaults: T_load balances T_in (its value at the
    // start) less the friction loss; omega_in is init.omega.
    let defaults = match given_value(Key::TLoad) {
        Some(_) => Inputs { t_in, t_load: 0.0, omega_in: p.params.omega0 },
        None => study_inputs(&p.params, t_in)?,
    };
    let mut rows = Rows::new(Arc::new(model), p.seed, schedule(defaults, given)?, duration, interval).map_err(Error::Stopped)?;
    let n = rows.rows();
    let start = rows.equilibrium().err();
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
    let report = |done: usize| -> Result<(), Error> {
        match &progress {
            Some(f) => Python::attach(|py| f.call1(py, ("simulate", done, n)).map(drop)).map_err(Error::Python),
            None => Ok(()),
        }
    };
    let mut last = std::time::Instant::now();
    while let Some(o) = rows.next_until(cancel) {
        if progress.is_some() && time.len() % 256 == 0 && last.elapsed().as_secs_f64() >= PROGRESS_EVERY {
            report(time.len())?;
            last = std::time::Instant::now();
        }
        let o = o.map_err(|h| match h {
            Halt::Sim(e) => Error::Stopped(e),
            Halt::Cancelled => Error::Cancelled,
        })?;
        time.push(o.t);
        for (v, col) in &mut cols {
            let Access::Output(get) = v.access else { continue };
            match col {
                Column::Real(c) => c.push(get(&o)),
                Column::Integer(c) => c.push(get(&o) as i32),
            }
        }
    }
    report(time.len())?;
    Ok(Columns { time, cols, start })
}

/// Wall time between two progress reports of `simulate` \[s\].
const PROGRESS_EVERY: f64 = 0.2;

/// A number of seconds given to `what` (an int or a float, not a bool or a string).
fn seconds(what: &str, v: &Bound<'_, PyAny>) -> Result<f64, Error> {
    let number = (v.is_instance_of::<PyFloat>() || v.is_instance_of::<PyInt>()) && !v.is_instance_of::<PyBool>();
    let wrong =
        || Error::Type { what: what.to_string(), wanted: "a number of seconds", detail: format!(" (> 0), not {}", settings::given(v)) };
    if !number {
        return Err(wrong());
    }
    v.extract::<f64>().map_err(|_| wrong())
}

/// The progress argument: a callable progress(label, done, total), or None.
fn progress_callable(progress: Option<Bound<'_, PyAny>>) -> Result<Option<Py<PyAny>>, Error> {
    match progress {
        None => Ok(None),
        Some(p) if p.is_none() => Ok(None),
        Some(p) if p.is_callable() => Ok(Some(p.unbind())),
        Some(p) => Err(Error::Type {
            what: "progress".into(),
            wanted: "a callable progress(label, done, total) or None",
            detail: format!(", not {}", settings::given(&p)),
        }),
    }
}

/// One run of `duration` seconds from static equilibrium, sampled every
/// `interval` seconds (rows at i * interval up to the duration, and a last
/// row at the duration itself when it is no multiple of the interval),
/// exactly as `gearpair simulate` writes its CSV: the same
/// parameters and seed give bitwise the same numbers, and the FMU the same
/// outputs.
///
/// - params: {name: value} over the defaults (`gearpair.parameters()`),
///   the seed as params['seed']; each is checked as `--set` checks it.
/// - outputs: an output's name or a list of names (default: all, `gearpair.outputs()`).
/// - inputs: {name: value or (times, values)}: a constant, or a time table
///   that is linear between its times, holds its first and last values
///   outside them and steps where a time appears twice. Not given: T_in =
///   2340.7 N m, T_load the torque that balances T_in (its start value)
///   less the friction loss, omega_in = init.omega (as the command line).
///
/// Returns {"time": array, name: array for each output}: float64 arrays,
/// int32 for the Integer outputs. Integrates with the GIL released, on a
/// thread of its own that Ctrl-C stops (KeyboardInterrupt). progress: a
/// callable progress("simulate", rows done, rows), called every 0.2 s.
/// Raises ValueError for bad parameters, inputs or settings (the command
/// line's messages) and RuntimeError when the run diverges.
#[pyfunction]
#[pyo3(signature = (duration, interval, params=None, outputs=None, inputs=None, progress=None))]
fn simulate<'py>(
    py: Python<'py>,
    duration: &Bound<'py, PyAny>,
    interval: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyAny>>,
    outputs: Option<&Bound<'py, PyAny>>,
    inputs: Option<&Bound<'py, PyAny>>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let duration = seconds("duration", duration)?;
    let interval = seconds("interval", interval)?;
    let (p, model) = param_set(ParamSet::DEFAULT, params)?;
    run_length((StudyKey::Duration.names(), duration), (StudyKey::Interval.names(), interval), p.params.h, Keyword).map_err(Error::from)?;
    let chosen = chosen_outputs(outputs)?;
    let given = signals(inputs)?;
    let progress = progress_callable(progress)?;
    let columns = interruptible(py, move |stop| run_simulation(p, model, chosen, given, duration, interval, (&**stop, progress)))??;
    if let Some(e) = columns.start {
        // Not an error: the run goes on from Newton's last iterate, as the FMU's does.
        let msg = std::ffi::CString::new(format!("{e}; the run starts from Newton's last iterate")).unwrap_or_default();
        PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyRuntimeWarning>(), &msg, 1)?;
    }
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

/// Loaded static transmission error of the pair over one mesh cycle, as
/// `gearpair static-te` computes it (docs/model.md, section 2b): the
/// quasi-static contact solution with the tip relief of `params`, at drive
/// torque `t_in` [N m] and `points` pinion positions per mesh cycle.
///
/// Returns {"t_in", "w" (normal load [N]), "psi" (positions in the mesh
/// cycle [m]), "te" (static TE [m]), "n_loaded" (pairs carrying load, int32),
/// "load" (points x 3 array of each pair's load [N], 0 where no pair),
/// "peak_to_peak" [m], "loaded_contact_ratio", "max_pair_load" [N]}.
/// Raises ValueError for bad parameters, a negative or non-finite torque or
/// no points.
#[pyfunction]
#[pyo3(signature = (t_in=T_IN_RATED, points=256, params=None))]
fn static_te<'py>(py: Python<'py>, t_in: f64, points: i64, params: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyDict>> {
    // 0 goes on to the core, whose message says at least 1 is needed.
    let points = usize::try_from(points).map_err(|_| Error::Range {
        what: "points".to_string(),
        wanted: "a whole number of positions per mesh cycle",
        detail: format!(" (> 0), not {points}"),
    })?;
    let (_, model) = param_set(ParamSet::DEFAULT, params)?;
    let r = model.static_te(t_in, points).map_err(Error::from)?;
    let out = PyDict::new(py);
    out.set_item("t_in", r.t_in)?;
    out.set_item("w", r.w)?;
    out.set_item("psi", PyArray1::from_vec(py, r.points.iter().map(|q| q.psi).collect()))?;
    out.set_item("te", PyArray1::from_vec(py, r.points.iter().map(|q| q.te).collect()))?;
    out.set_item("n_loaded", PyArray1::from_vec(py, r.points.iter().map(|q| q.n_loaded as i32).collect()))?;
    let load: Vec<Vec<f64>> = r.points.iter().map(|q| q.load.to_vec()).collect();
    out.set_item("load", numpy::PyArray2::from_vec2(py, &load)?)?;
    out.set_item("peak_to_peak", r.peak_to_peak())?;
    out.set_item("loaded_contact_ratio", r.loaded_contact_ratio())?;
    out.set_item("max_pair_load", r.max_pair_load())?;
    Ok(out)
}

/// The study's settings (from the keyword arguments), checked by the study
/// crate as the command line's flags are (named by their keywords).
fn study_config(params: Option<&Bound<'_, PyAny>>, settings: StudySettings) -> Result<StudyConfig, Error> {
    if let Some(p) = params.and_then(|p| p.cast::<PyDict>().ok()) {
        if p.contains(Key::Seed.name()).unwrap_or(false) {
            return Err(Error::SeedParam { function: "study" });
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
/// progress(label, done, total) after each batch of lanes (up to four
/// realisations run together), done counting realisations.
/// submit: a callable submit(label, [task bytes], cancelled) ->
/// [outcome bytes] that runs the realisations elsewhere (and stops when
/// `cancelled()`, set by Ctrl-C) (gearpair.study(client=...) passes
/// Dask's); each task carries up to four realisations (`tasks_in`: how
/// many) and is run by run_task. out: a folder for the command
/// line's report (report.md, results.json, psd.csv; the figures are drawn
/// by the command line only).
///
/// Returns a dict of the figures (gearpair.StudyResult wraps it). Runs with the GIL
/// released, taking it only to call `progress` or `submit`.
#[pyfunction]
#[pyo3(signature = (*, params=None, progress=None, submit=None, out=None, command=None, **settings))]
fn study<'py>(
    py: Python<'py>,
    params: Option<&Bound<'py, PyAny>>,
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
        Some(p) => {
            return Err(Error::Type {
                what: "progress".into(),
                wanted: "True, False or a callable progress(label, done, total)",
                detail: format!(", not {}", settings::given(p)),
            }
            .into())
        }
    };
    let command = command.unwrap_or_else(|| "gearpair.study(...) (Python)".to_string());
    let threads = submit.as_ref().map_or(Ok(1), |s| runner::threads_of(py, s))?;
    let (res, raised): (Result<StudyResult, _>, Raised) = interruptible(py, move |stop| match (submit, callback) {
        (Some(submit), _) => {
            cfg.progress = false;
            let r = Submit { submit, raised: Raised::default(), cancel: Arc::clone(stop), threads };
            let res = run_study_until(cfg, &r, &**stop);
            (res, r.raised)
        }
        (None, Some(progress)) => {
            let r = LocalReporting { progress, raised: Raised::default() };
            let res = run_study_until(cfg, &r, &**stop);
            (res, r.raised)
        }
        (None, None) => (run_study_until(cfg, &Local, &**stop), Raised::default()),
    })?;
    let res = match res {
        Ok(r) => r,
        Err(e) => return Err(raised.take().unwrap_or_else(|| Error::Study(e).into())),
    };
    if let Some(dir) = out {
        py.detach(|| write_report(&dir, &res, &command, &NoFigures)).map_err(|e| Error::Study(e.into()))?;
    }
    study_dict(py, &res)
}

/// The fault parameter `fault` (any parameter of the model but the seed),
/// or the error naming the argument `origin` with the nearest name.
pub(crate) fn fault_name(origin: &'static str, fault: &str) -> Result<(), Error> {
    match fault_parameter(fault) {
        Ok(_) => Ok(()),
        Err(_) => {
            let names = registry::parameters().filter(|v| v.key != Key::Seed).map(|v| v.name);
            Err(Error::UnknownFault { origin, name: fault.to_string(), hint: convert::did_you_mean(fault.trim(), names) })
        }
    }
}

/// The probability of detection of a fault as `gearpair diagnose` computes
/// it: `realisations` healthy realisations of the paper's case C and as
/// many faulty ones per size of `fault` (a parameter's name; `sizes` its
/// values), every indicator on the time-synchronous average of the
/// pinion's acceleration along the line of action, the threshold at the
/// false-alarm rate `far`, the PoD per size with its 95 % interval, the ROC
/// and AUC (docs/diagnosis.md). The settings are the keywords of the
/// diagnosis table (docs/settings.md), checked as the command line's flags
/// are; `params` are set over the study's base parameters as `--set` does.
///
/// progress: False, or a callable progress("diagnose", done, total) after
/// each realisation. out: a folder for the command line's files
/// (diagnose.md, diagnose.json, records.csv, pod.csv, roc.csv).
///
/// Returns {"json", "markdown", "records_csv", "pod_csv", "roc_csv"}: the
/// files' text, and "indicator_units" {indicator: SI unit}; the texts bitwise the command line's for the same settings (the
/// command they name aside). Runs with the GIL released, taking it only to
/// call `progress`; Ctrl-C stops it (KeyboardInterrupt).
#[pyfunction]
#[pyo3(signature = (fault, *, params=None, progress=None, out=None, command=None, **settings))]
#[allow(clippy::too_many_arguments)] // the Python signature: each is a keyword
fn diagnose<'py>(
    py: Python<'py>,
    fault: String,
    params: Option<&Bound<'py, PyAny>>,
    progress: Option<Bound<'py, PyAny>>,
    out: Option<PathBuf>,
    command: Option<String>,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let settings = settings::from_kwargs::<DiagnoseSettings>("diagnose", settings)?;
    fault_name("fault", &fault)?;
    if let Some(p) = params.and_then(|p| p.cast::<PyDict>().ok()) {
        if p.contains(Key::Seed.name()).unwrap_or(false) {
            return Err(Error::SeedParam { function: "diagnose" }.into());
        }
    }
    let (p, _) = param_set(ParamSet::new(config::study_base_params()), params)?;
    let cfg = settings.config(&fault, p, Keyword).map_err(|e| Error::Study(e).named())?;
    let progress = match &progress {
        Some(p) if p.is_instance_of::<PyBool>() => None,
        p => progress_callable(p.clone())?,
    };
    let command = command.unwrap_or_else(|| "gearpair.diagnose(...) (Python)".to_string());
    let raised = Raised::default();
    let res = interruptible(py, |stop| {
        let report = |done: usize, total: usize| -> Result<(), gearpair_study::StudyError> {
            let Some(f) = &progress else { return Ok(()) };
            Python::attach(|py| f.call1(py, ("diagnose", done, total)).map(drop))
                .map_err(|e| gearpair_study::StudyError::Worker { message: raised.keep(e), user: false })
        };
        run_diagnose_until(&cfg, &**stop, &report)
    })?;
    let d = match res {
        Ok(d) => d,
        Err(e) => return Err(raised.take().unwrap_or_else(|| Error::Study(e).into())),
    };
    let files = d.files(&command);
    if let Some(dir) = out {
        py.detach(|| -> std::io::Result<()> {
            std::fs::create_dir_all(&dir)?;
            for (name, text) in &files {
                std::fs::write(dir.join(name), text)?;
            }
            Ok(())
        })
        .map_err(|e| Error::Write { path: dir.clone(), source: e })?;
    }
    let dict = PyDict::new(py);
    for (name, text) in files {
        let key = match name {
            "diagnose.json" => "json",
            "diagnose.md" => "markdown",
            other => &other.replace('.', "_"),
        };
        dict.set_item(key, text)?;
    }
    let units = PyDict::new(py);
    for ind in Indicator::ALL {
        units.set_item(ind.name(), ind.unit())?;
    }
    dict.set_item("indicator_units", units)?;
    Ok(dict)
}

/// Runs a study's task (its realisations, in vector lanes), or a sweep's
/// task or batch of tasks (the realisations of one chain, side by side in
/// vector lanes), from its task bytes (made by `study` or `sweep` for its
/// submitter) and returns its outcome as bytes: each realisation's or
/// task's statistics or its error's message, in order. What a Dask worker
/// runs; the GIL is released.
#[pyfunction]
fn run_task<'py>(py: Python<'py>, task: &[u8]) -> Bound<'py, PyBytes> {
    let task = task.to_vec();
    let outcome = py.detach(move || gearpair_study::wire::run_task_bytes(&task));
    PyBytes::new(py, &outcome)
}

/// The work the task bytes `task` carry: a study task's realisations, a
/// sweep batch's tasks, 1 for one sweep task (or bytes that are neither).
/// What the submitter's progress counts.
#[pyfunction]
fn tasks_in(task: &[u8]) -> usize {
    gearpair_study::wire::tasks_in(task)
}

/// "; did you mean 'x'?" for the candidate nearest `name`, or "" (the
/// package's messages for unknown names).
#[pyfunction]
fn did_you_mean(name: &str, candidates: Vec<String>) -> String {
    convert::did_you_mean(name, candidates.iter().map(String::as_str))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // numpy's C API now, at import: loaded later, by a call's first array,
    // a pending KeyboardInterrupt would fail the load (and panic).
    PyArray1::<f64>::zeros(m.py(), 0, false);
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("STUDY_DEFAULTS", settings::defaults::<StudySettings>(m.py())?)?;
    m.add("DIAGNOSE_DEFAULTS", settings::defaults::<DiagnoseSettings>(m.py())?)?;
    m.add("SWEEP_DEFAULTS", settings::defaults::<gearpair_study::sweep::SweepSettings>(m.py())?)?;
    // The settings' names in messages: the command line's flag and the keyword here.
    m.add("SETTING_NAMES", all_names().iter().map(|n| (n.flag, n.keyword)).collect::<Vec<_>>())?;
    let tables = PyDict::new(m.py());
    tables.set_item("study", settings::rows::<StudySettings>(m.py())?)?;
    tables.set_item("sweep", settings::rows::<gearpair_study::sweep::SweepSettings>(m.py())?)?;
    tables.set_item("diagnose", settings::rows::<DiagnoseSettings>(m.py())?)?;
    m.add("SETTINGS", tables)?;
    m.add_function(wrap_pyfunction!(did_you_mean, m)?)?;
    m.add_function(wrap_pyfunction!(parameters, m)?)?;
    m.add_function(wrap_pyfunction!(inputs, m)?)?;
    m.add_function(wrap_pyfunction!(outputs, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(static_te, m)?)?;
    m.add_function(wrap_pyfunction!(study, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(diagnose, m)?)?;
    m.add_function(wrap_pyfunction!(run_task, m)?)?;
    m.add_function(wrap_pyfunction!(tasks_in, m)?)?;
    m.add_function(wrap_pyfunction!(dataset::dataset_cell, m)?)?;
    Ok(())
}
