//! `sweep(...)`: the speed sweep as `gearpair sweep` runs it, its tasks on
//! rayon's pool here or handed to a Python submitter (Dask,
//! gearpair/_dask.py) as task bytes (study::sweep::wire), and its figures
//! as Python objects: sweep.csv's columns per direction as numpy arrays,
//! ISO 6336-1's resonance speed and ranges, the linear modes.

use crate::convert::{param_set, params_dict};
use crate::error::Error;
use crate::interrupt::interruptible;
use crate::runner::{Raised, SubmitSweep};
use gearpair::core::ParamSet;
use gearpair_study::iso::{Deviations, IsoResonance};
use gearpair_study::report::sweep::write_sweep;
use gearpair_study::report::NoFigures;
use gearpair_study::sweep::analysis::{column, SweepAnalysis, Values};
use gearpair_study::sweep::linear::Modes;
use gearpair_study::sweep::point::METRICS;
use gearpair_study::sweep::{run_sweep_on, sweep_base_params, LocalSweep, SweepResult, SweepSettings, SweepSpec};
use gearpair_study::Naming;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList};
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::sync::Arc;

/// How the sweep reports its progress.
enum Progress {
    /// The command line's progress bar (speeds) on stderr, or none.
    Bar(bool),
    /// progress("sweep", tasks done, tasks) after each task.
    Call(Py<PyAny>),
}

fn progress_of(progress: Option<&Bound<'_, PyAny>>) -> Result<Progress, Error> {
    match progress {
        None => Ok(Progress::Bar(true)),
        Some(p) if p.is_instance_of::<PyBool>() => Ok(Progress::Bar(p.is_truthy().unwrap_or(false))),
        Some(p) if p.is_callable() => Ok(Progress::Call(p.clone().unbind())),
        Some(p) => Err(Error::Type {
            what: "progress".into(),
            wanted: "True, False or a callable progress(label, done, total)",
            detail: format!(", not {}", crate::settings::given(p)),
        }),
    }
}

/// Runs the sweep with the GIL released, taking it only to call `progress`
/// or `submit` (a submitter reports its own progress); a Python exception
/// raised there is raised again as it was.
fn run(py: Python<'_>, p: &ParamSet, mut spec: SweepSpec, progress: Progress, submit: Option<Py<PyAny>>) -> PyResult<SweepResult> {
    let raised = Raised::default();
    let threads = submit.as_ref().map_or(Ok(1), |s| crate::runner::threads_of(py, s))?;
    let res = interruptible(py, |stop| match (submit, progress) {
        (Some(submit), _) => {
            spec.progress = false;
            let r = SubmitSweep { submit, raised: &raised, cancel: Arc::clone(stop), threads };
            run_sweep_on(&p.params, &spec, &r)
        }
        (None, Progress::Bar(shown)) => {
            spec.progress = shown;
            run_sweep_on(&p.params, &spec, &LocalSweep { progress: shown, cancel: Some(&**stop), ..LocalSweep::default() })
        }
        (None, Progress::Call(f)) => {
            spec.progress = false;
            // After each speed of any run (speeds x directions x
            // realisations in all); an exception stops the sweep as Ctrl-C
            // does, and is raised.
            let after = |done: usize, total: usize| {
                if let Err(e) = Python::attach(|py| f.call1(py, ("sweep", done, total)).map(drop)) {
                    raised.keep(e);
                    stop.store(true, Ordering::Relaxed);
                }
            };
            let local = LocalSweep { progress: false, after_speed: Some(&after), cancel: Some(&**stop), ..LocalSweep::default() };
            run_sweep_on(&p.params, &spec, &local)
        }
    })?;
    res.map_err(|e| raised.take().unwrap_or_else(|| Error::Sweep(e).into()))
}

/// The speed sweep as `gearpair sweep` runs it, with the same settings
/// (keywords as the flags, `from_rpm` and `to_rpm` for --from and --to;
/// defaults as there, in `gearpair._native.SWEEP_DEFAULTS`): `points`
/// speeds from `from_rpm` to `to_rpm` ("lin" or "log" `spacing`),
/// `direction` "up", "down", "both" or "independent", `cycles` mesh cycles
/// recorded per speed after `settle` s (default: the slowest damped mode of
/// the held pair), `realisations` of a random case from base `seed`
/// (default: params['seed']), drive torque `t_in`. `params` are set over
/// the sweep's base parameters (drive.mode = 2) as `--set` does.
/// `linear_only`: ISO 6336-1's resonance speed and the linear modes alone.
///
/// progress: True shows a progress bar; a callable is called as
/// progress("sweep", done, total) after each speed run (total: speeds x
/// directions x realisations; with `submit`, the submitter reports tasks). submit: a
/// callable submit(label, [task bytes], cancelled) -> [outcome bytes] that runs the
/// tasks elsewhere (gearpair.sweep(client=...) passes Dask's); each task
/// is run by run_task. out: a folder for the command line's sweep.csv and
/// sweep.md (the figures are drawn by the command line only).
///
/// Returns a dict (gearpair.SweepResult wraps it); the numbers of "curves" are bitwise
/// those of the command line's sweep.csv.
#[pyfunction]
#[pyo3(signature = (*, params=None, linear_only=false, progress=None, submit=None, out=None, command=None, **settings))]
#[allow(clippy::too_many_arguments)] // the front end's own arguments, then the table's settings
pub fn sweep<'py>(
    py: Python<'py>,
    params: Option<&Bound<'py, PyAny>>,
    linear_only: bool,
    progress: Option<Bound<'py, PyAny>>,
    submit: Option<Py<PyAny>>,
    out: Option<PathBuf>,
    command: Option<String>,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let settings = crate::settings::from_kwargs::<SweepSettings>("sweep", settings)?;
    let (p, model) = param_set(ParamSet::new(sweep_base_params()), params)?;
    // Checked by the study crate as the command line's flags are (named by their keywords).
    let spec = settings.spec(p.seed, Naming::Keyword).map_err(Error::from)?;
    let progress = progress_of(progress.as_ref())?;
    if linear_only {
        let iso = IsoResonance::new(&model, spec.t_in);
        let d = linear_dict(py, &iso, &Deviations::of_model(&model.params), &Modes::free(&model), &Modes::held(&model))?;
        d.set_item("settings", settings_dict(py, &spec, f64::NAN)?)?;
        d.set_item("params", params_dict(py, &p)?)?;
        return Ok(d);
    }
    let res = run(py, &p, spec, progress, submit)?;
    if let Some(dir) = out {
        let command = command.unwrap_or_else(|| "gearpair.sweep(...) (Python)".to_string());
        py.detach(|| write_sweep(&dir, &res, &command, &NoFigures)).map_err(|e| Error::Study(e.into()))?;
    }
    sweep_dict(py, &res)
}

/// ISO 6336-1's figures, its ranges in pinion speed, the deviations its K_v
/// takes, and the modes.
fn linear_dict<'py>(py: Python<'py>, iso: &IsoResonance, dev: &Deviations, free: &Modes, held: &Modes) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("iso", iso_dict(py, iso)?)?;
    d.set_item("deviations", deviations_dict(py, dev)?)?;
    let modes = PyDict::new(py);
    modes.set_item("free", modes_dict(py, free)?)?;
    modes.set_item("held", modes_dict(py, held)?)?;
    d.set_item("modes", modes)?;
    Ok(d)
}

fn iso_dict<'py>(py: Python<'py>, i: &IsoResonance) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("z1", i.z1)?;
    d.set_item("c_single", i.c_single)?;
    d.set_item("c_gamma_alpha", i.c_gamma_alpha)?;
    d.set_item("m_star_pinion", i.m_star_pinion)?;
    d.set_item("m_star_gear", i.m_star_gear)?;
    d.set_item("m_red", i.m_red)?;
    d.set_item("n_e1_wheel1", i.n_e1_wheel1)?;
    d.set_item("n_e1", i.n_e1)?;
    d.set_item("f_e1", i.f_e1)?;
    d.set_item("specific_load", i.specific_load)?;
    d.set_item("n_s", i.n_s)?;
    d.set_item("eps_gamma", i.eps_gamma)?;
    let ranges = PyList::empty(py);
    for (r, lo, hi) in i.range_bands(0.0, f64::INFINITY) {
        let rd = PyDict::new(py);
        rd.set_item("range", r.name())?;
        rd.set_item("from_rpm", lo)?;
        rd.set_item("to_rpm", hi)?;
        ranges.append(rd)?;
    }
    d.set_item("ranges", ranges)?;
    Ok(d)
}

fn deviations_dict<'py>(py: Python<'py>, v: &Deviations) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("f_pb_eff", v.f_pb_eff)?;
    d.set_item("f_falpha_eff", v.f_falpha_eff)?;
    d.set_item("c_a", v.c_a)?;
    Ok(d)
}

fn modes_dict<'py>(py: Python<'py>, m: &Modes) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("frequency_hz", PyArray1::from_slice(py, &m.freq))?;
    d.set_item("mesh_share", PyArray1::from_slice(py, &m.mesh_share))?;
    d.set_item("mesh_mode_hz", m.mesh_mode())?;
    d.set_item("slowest_decay", m.slowest_decay)?;
    d.set_item("settling_time_s", m.settling_time())?;
    d.set_item("rk4_limit_s", m.rk4_limit())?;
    Ok(d)
}

/// The settings as run (`settle` resolved; NaN when nothing ran).
fn settings_dict<'py>(py: Python<'py>, s: &SweepSpec, settle: f64) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("from_rpm", s.from_rpm)?;
    d.set_item("to_rpm", s.to_rpm)?;
    d.set_item("points", s.points)?;
    d.set_item("spacing", s.spacing.to_string())?;
    d.set_item("direction", s.direction.to_string())?;
    d.set_item("cycles", s.cycles)?;
    d.set_item("settle", settle)?;
    d.set_item("realisations", s.realisations)?;
    d.set_item("seed", s.base_seed)?;
    d.set_item("t_in", s.t_in)?;
    Ok(d)
}

/// The columns of sweep.csv for each curve (as the analysis `a` holds
/// them), by the CSV's direction names.
fn curves_dict<'py>(py: Python<'py>, a: SweepAnalysis) -> PyResult<Bound<'py, PyDict>> {
    let curves = PyDict::new(py);
    for c in a.curves {
        let cols = PyDict::new(py);
        for col in c.columns {
            match col.values {
                Values::Text(v) => cols.set_item(col.name, v)?,
                Values::Plain(v) | Values::Exponent(v) => cols.set_item(col.name, v.into_pyarray(py))?,
            }
        }
        curves.set_item(c.leg.name(), cols)?;
    }
    Ok(curves)
}

/// The sweep's figures: sweep.csv's columns per curve, the figures'
/// names, units and scales, ISO's figures and the modes, the seeds.
fn sweep_dict<'py>(py: Python<'py>, r: &SweepResult) -> PyResult<Bound<'py, PyDict>> {
    let d = linear_dict(py, &r.iso, &r.deviations, &r.free, &r.held)?;
    d.set_item("curves", curves_dict(py, SweepAnalysis::new(r))?)?;
    let metrics = PyList::empty(py);
    for (k, m) in METRICS.iter().enumerate() {
        let md = PyDict::new(py);
        md.set_item("name", m.name)?;
        md.set_item("column", column(k))?;
        md.set_item("unit", m.unit)?;
        md.set_item("scale", m.scale)?;
        metrics.append(md)?;
    }
    d.set_item("metrics", metrics)?;
    d.set_item("seeds", r.seeds.clone().into_pyarray(py))?;
    d.set_item("deterministic", r.deterministic)?;
    d.set_item("grid_steps", r.grid_steps)?;
    d.set_item("settings", settings_dict(py, &r.spec, r.settle)?)?;
    d.set_item("params", params_dict(py, &ParamSet { params: r.params.clone(), seed: r.spec.base_seed })?)?;
    d.set_item("wall_time_s", r.wall)?;
    Ok(d)
}
