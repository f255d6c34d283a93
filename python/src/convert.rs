//! Python values to the study crate's types and its results to Python
//! objects: parameter dicts through the registry (the same checks and
//! messages as `--set`), input tables, and the study's figures as dicts of
//! numpy arrays.

use crate::error::Error;
use crate::settings::given;
use gearpair::core::registry::{self, Causality, Key, Kind, Var};
use gearpair::core::{Model, ParamSet};
use gearpair_study::paramfile::{apply_value, InputError, Value};
use gearpair_study::run::{channel, channel_unit, CHANNELS};
use gearpair_study::signal::{Estimate, Psd};
use gearpair_study::simulate::{self, Schedule, Signal, Table};
use gearpair_study::step::StepStudy;
use gearpair_study::study::Variant;
use gearpair_study::{Case, CaseResult, StudyResult};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString};

/// The name a registry kind has in Python's listings.
pub fn kind_name(k: Kind) -> &'static str {
    match k {
        Kind::Real => "Real",
        Kind::Integer => "Integer",
        Kind::Boolean => "Boolean",
    }
}

/// A value of kind `k` as Python has it: float, int or bool.
pub fn typed<'py>(py: Python<'py>, k: Kind, x: f64) -> PyResult<Bound<'py, PyAny>> {
    Ok(match k {
        Kind::Real => x.into_pyobject(py)?.into_any(),
        Kind::Integer => (x as i64).into_pyobject(py)?.into_any(),
        Kind::Boolean => PyBool::new(py, x != 0.0).to_owned().into_any(),
    })
}

/// One registry variable as a dict: name, kind, unit, display_unit, description.
pub fn var_dict<'py>(py: Python<'py>, v: &Var) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", v.name)?;
    d.set_item("kind", kind_name(v.kind))?;
    d.set_item("unit", v.unit)?;
    d.set_item("display_unit", v.display_unit)?;
    d.set_item("description", v.description)?;
    Ok(d)
}

/// Every parameter of `p` by its registry name, typed as its kind.
pub fn params_dict<'py>(py: Python<'py>, p: &ParamSet) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for v in registry::parameters() {
        if let Some(x) = v.param_value(p) {
            d.set_item(v.name, typed(py, v.kind, x)?)?;
        }
    }
    Ok(d)
}

/// `base` with the values of the dict `params` ({name: number or bool}),
/// each through the registry as `--set` does, then checked as a whole by
/// building the model, which is returned with them.
pub fn param_set(base: ParamSet, params: Option<&Bound<'_, PyAny>>) -> Result<(ParamSet, Model), Error> {
    let mut p = base;
    if let Some(params) = params {
        let params = params.cast::<PyDict>().map_err(|_| Error::Type {
            what: "params".into(),
            wanted: "a dict {name: value}",
            detail: format!(" (gearpair.parameters() lists the names), not {}", given(params)),
        })?;
        for (k, v) in params.iter() {
            let name: String = k.extract().map_err(|_| Error::Type {
                what: "params".into(),
                wanted: "parameter names as strings",
                detail: format!(" (gearpair.parameters() lists them), not {}", given(&k)),
            })?;
            let origin = format!("params['{name}']");
            if registry::by_name(&name).filter(|v| v.causality == Causality::Parameter).is_none() {
                let hint = did_you_mean(&name, registry::parameters().map(|v| v.name));
                return Err(Error::UnknownParam { origin, name, hint });
            }
            let value = if let Ok(b) = v.cast::<PyBool>() {
                Value::Boolean(b.is_true())
            } else if v.is_instance_of::<PyInt>() {
                match v.extract::<i64>() {
                    Ok(i) => Value::Integer(i),
                    Err(_) => Value::Float(v.extract::<f64>().map_err(|_| Error::Type {
                        what: origin.clone(),
                        wanted: "a number",
                        detail: format!(", not {}", given(&v)),
                    })?),
                }
            } else if v.is_instance_of::<PyFloat>() {
                Value::Float(v.extract::<f64>().map_err(|_| Error::Type {
                    what: origin.clone(),
                    wanted: "a number",
                    detail: String::new(),
                })?)
            } else {
                return Err(Error::Type {
                    what: origin,
                    wanted: "a number or a bool",
                    detail: format!(" (gearpair.parameters() gives its unit and bounds), not {}", given(&v)),
                });
            };
            apply_value(&mut p, &origin, &name, &value)?;
        }
    }
    let model = Model::new(&p.params).map_err(InputError::Model)?;
    Ok((p, model))
}

/// A 1-D sequence of numbers (a numpy float64 array, a list, a tuple).
fn numbers(what: &str, obj: &Bound<'_, PyAny>) -> Result<Vec<f64>, Error> {
    if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, f64>>() {
        return Ok(a.as_array().to_vec());
    }
    obj.extract::<Vec<f64>>().map_err(|_| Error::Type {
        what: what.to_string(),
        wanted: "a 1-D sequence of numbers",
        detail: format!(", not {}", given(obj)),
    })
}

/// The registry input called `name`.
fn input_var(name: &str) -> Result<&'static Var, Error> {
    simulate::inputs().find(|v| v.name == name).ok_or_else(|| Error::UnknownInput {
        name: name.to_string(),
        hint: did_you_mean(name, simulate::inputs().map(|v| v.name)),
        list: simulate::inputs().map(|v| v.name).collect::<Vec<_>>().join(", "),
    })
}

/// The courses of the dict `inputs` ({name: number or (times, values)}).
pub fn signals(inputs: Option<&Bound<'_, PyAny>>) -> Result<Vec<(&'static Var, Signal)>, Error> {
    let mut out = Vec::new();
    let Some(inputs) = inputs else { return Ok(out) };
    let inputs = inputs.cast::<PyDict>().map_err(|_| Error::Type {
        what: "inputs".into(),
        wanted: "a dict {name: value or (times, values)}",
        detail: format!(" (gearpair.inputs() lists the names), not {}", given(inputs)),
    })?;
    for (k, v) in inputs.iter() {
        let name: String = k.extract().map_err(|_| Error::Type {
            what: "inputs".into(),
            wanted: "input names as strings",
            detail: format!(" (gearpair.inputs() lists them), not {}", given(&k)),
        })?;
        let var = input_var(&name)?;
        let what = format!("inputs['{name}']");
        let signal = if (v.is_instance_of::<PyFloat>() || v.is_instance_of::<PyInt>()) && !v.is_instance_of::<PyBool>() {
            let x = v.extract::<f64>().map_err(|_| Error::Type { what: what.clone(), wanted: "a number", detail: String::new() })?;
            Signal::Constant(x)
        } else {
            let pair = v.len().ok().filter(|&n| n == 2).map(|_| (v.get_item(0), v.get_item(1)));
            let Some((Ok(t), Ok(x))) = pair else {
                return Err(Error::Type {
                    what,
                    wanted: "a number or a pair (times, values) of 1-D sequences",
                    detail: format!(", not {}", given(&v)),
                });
            };
            let t = numbers(&format!("{what} times"), &t)?;
            let x = numbers(&format!("{what} values"), &x)?;
            Signal::Table(Table::new(var.name, t, x)?)
        };
        out.push((var, signal));
    }
    Ok(out)
}

/// The schedule: the given courses over `defaults`.
pub fn schedule(defaults: gearpair::core::Inputs, given: Vec<(&'static Var, Signal)>) -> Result<Schedule, Error> {
    let mut s = Schedule::constant(defaults);
    for (v, sig) in given {
        s.set(v, sig)?;
    }
    Ok(s)
}

/// The outputs named in `names`: one name or a list of names (all, in
/// registry order, for None).
pub fn chosen_outputs(names: Option<&Bound<'_, PyAny>>) -> Result<Vec<&'static Var>, Error> {
    let all = || registry::of(Causality::Output);
    let Some(names) = names else { return Ok(all().collect()) };
    let wrong = || Error::Type {
        what: "outputs".into(),
        wanted: "an output name or a list of them",
        detail: format!(" (gearpair.outputs() lists them), not {}", given(names)),
    };
    let names: Vec<String> = if names.is_instance_of::<PyString>() {
        vec![names.extract().map_err(|_| wrong())?]
    } else {
        names.extract().map_err(|_| wrong())?
    };
    names
        .iter()
        .map(|n| {
            all()
                .find(|v| v.name == n)
                .ok_or_else(|| Error::UnknownOutput { name: n.clone(), hint: did_you_mean(n, all().map(|v| v.name)) })
        })
        .collect()
}

/// Edit distance (insertions, deletions, substitutions) between `a` and `b`.
fn edits(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (prev + usize::from(ca != cb)).min(row[j] + 1).min(row[j + 1] + 1);
            prev = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

/// "; did you mean 'x'?" for the candidate nearest `name` when it is near
/// (at most a third of its letters, and 3, edited), else "".
pub fn did_you_mean<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> String {
    let limit = (name.chars().count() / 3).clamp(1, 3);
    candidates
        .map(|c| (edits(name, c), c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| format!("; did you mean '{c}'?"))
        .unwrap_or_default()
}

fn array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// Rows of `n` values each, as a 2-D array.
fn matrix<'py>(py: Python<'py>, rows: usize, flat: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
    let cols = flat.len().checked_div(rows).unwrap_or(0);
    let a = Array2::from_shape_vec((rows, cols), flat).map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

fn estimates<'py>(py: Python<'py>, e: &[Estimate]) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
    (array(py, e.iter().map(|x| x.mean).collect()), array(py, e.iter().map(|x| x.half_width).collect()))
}

fn psd_arrays<'py>(py: Python<'py>, psd: &[Psd]) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyAny>)> {
    let nb = psd.first().map(|p| p.density.len()).unwrap_or(0);
    let freq = (0..nb).map(|k| psd[0].freq(k)).collect();
    let flat = psd.iter().flat_map(|p| p.density.iter().copied()).collect();
    Ok((array(py, freq), matrix(py, psd.len(), flat)?))
}

fn case_dict<'py>(py: Python<'py>, c: &CaseResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("case", c.case.to_string())?;
    d.set_item("description", c.case.description())?;
    d.set_item("deterministic", c.deterministic)?;
    d.set_item("same_as", c.same_as.map(|o| o.to_string()))?;
    d.set_item("converged", c.converged)?;
    d.set_item("realisations", c.seeds.len())?;
    d.set_item("seeds", c.seeds.clone().into_pyarray(py))?;
    let (mean, hw) = estimates(py, &c.sigma);
    d.set_item("sigma", mean)?;
    d.set_item("sigma_ci95_half_width", hw)?;
    d.set_item("sigma_samples", matrix(py, c.sigma_samples.len(), c.sigma_samples.iter().flatten().copied().collect())?)?;
    let (freq, psd) = psd_arrays(py, &c.psd)?;
    d.set_item("psd_frequency", freq)?;
    d.set_item("psd", psd)?;
    d.set_item("psd_segments", c.psd.first().map(|p| p.segments).unwrap_or(0))?;
    d.set_item("f_mesh_mean", c.f_mesh_mean)?;
    d.set_item("f_mesh_std", c.f_mesh_std)?;
    d.set_item("omega_drift", c.omega_drift)?;
    d.set_item("contact_loss", c.contact_loss)?;
    d.set_item("non_periodic_fraction_y", (c.np_y.mean, c.np_y.half_width))?;
    d.set_item("non_periodic_fraction_dte", (c.np_dte.mean, c.np_dte.half_width))?;
    let s = &c.snippet;
    let snip = PyDict::new(py);
    snip.set_item("time", array(py, s.t.clone()))?;
    for (k, a) in s.acc.iter().enumerate() {
        snip.set_item(channel(k), array(py, a.clone()))?;
    }
    snip.set_item(Key::PinionY.name(), array(py, s.y_p.clone()))?;
    snip.set_item(Key::PinionVy.name(), array(py, s.vy_p.clone()))?;
    snip.set_item(Key::MeshDte.name(), array(py, s.dte.clone()))?;
    snip.set_item("dte_rate", array(py, s.dte_rate.clone()))?;
    d.set_item("snippet", snip)?;
    d.set_item("wall_time_s", c.wall)?;
    Ok(d)
}

fn step_dict<'py>(py: Python<'py>, st: &StepStudy) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("h", array(py, st.rows.iter().map(|r| r.h).collect()))?;
    d.set_item("diverged_at", st.rows.iter().map(|r| r.diverged).collect::<Vec<_>>())?;
    d.set_item("rms_error", array(py, st.rows.iter().map(|r| r.rms_error).collect()))?;
    d.set_item("rel_error", array(py, st.rows.iter().map(|r| r.rel_error).collect()))?;
    d.set_item("dte_rms", st.dte_rms)?;
    d.set_item("largest_stable_listed", st.largest_stable_listed)?;
    d.set_item("limit_bracket", st.limit_bracket)?;
    d.set_item("rk4_linear_limit", st.rk4_linear_limit)?;
    Ok(d)
}

/// A variant of cases A and C: its change as `--set` writes it, its
/// parameters and both cases' figures (D is A).
fn variant_dict<'py>(py: Python<'py>, v: &Variant, seed: u32) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("set", &v.label)?;
    d.set_item("params", params_dict(py, &ParamSet { params: v.params.clone(), seed })?)?;
    let cases = PyDict::new(py);
    cases.set_item(Case::A.to_string(), case_dict(py, &v.a)?)?;
    cases.set_item(Case::C.to_string(), case_dict(py, &v.c)?)?;
    d.set_item("cases", cases)?;
    Ok(d)
}

/// The study's figures: every case (sigma with its 95 % CI, per-realisation
/// sigmas, the averaged PSD, the other statistics, the time history), the
/// sensitivity scan, the step study, the load torque and the modes.
pub fn study_dict<'py>(py: Python<'py>, r: &StudyResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("channels", CHANNELS.iter().map(|k| k.name()).collect::<Vec<_>>())?;
    d.set_item("channel_units", (0..CHANNELS.len()).map(channel_unit).collect::<Vec<_>>())?;
    let cases = PyDict::new(py);
    for c in &r.cases {
        cases.set_item(c.case.to_string(), case_dict(py, c)?)?;
    }
    d.set_item("cases", cases)?;
    let scan = PyList::empty(py);
    for (te_sigma, e) in &r.te_sigma_scan {
        let s = PyDict::new(py);
        s.set_item(Key::TeSigma.name(), *te_sigma)?;
        let (mean, hw) = estimates(py, e);
        s.set_item("sigma", mean)?;
        s.set_item("sigma_ci95_half_width", hw)?;
        s.set_item("realisations", e.first().map(|x| x.n).unwrap_or(0))?;
        scan.append(s)?;
    }
    d.set_item("te_sigma_scan", scan)?;
    d.set_item("step_study", r.step.as_ref().map(|st| step_dict(py, st)).transpose()?)?;
    d.set_item("calibrated", r.calibrated.as_ref().map(|v| variant_dict(py, v, r.config.base_seed)).transpose()?)?;
    let ablation = PyList::empty(py);
    for v in &r.friction_ablation {
        ablation.append(variant_dict(py, v, r.config.base_seed)?)?;
    }
    d.set_item("friction_ablation", ablation)?;
    d.set_item("t_load", r.t_load)?;
    d.set_item("t_load_static", r.t_load_static)?;
    d.set_item("f_mesh_nominal", r.f_mesh_nominal)?;
    d.set_item("natural_frequencies", array(py, r.natural_frequencies.to_vec()))?;
    d.set_item("slowest_decay", r.slowest_decay)?;
    let cfg = &r.config;
    let settings = PyDict::new(py);
    settings.set_item("cases", cfg.cases.iter().map(|c| c.to_string()).collect::<Vec<_>>())?;
    settings.set_item("seed", cfg.base_seed)?;
    settings.set_item("min_realisations", cfg.min_realisations)?;
    settings.set_item("realisations", cfg.max_realisations)?;
    settings.set_item("tol", cfg.rel_tol)?;
    settings.set_item("t_in", r.run.t_in)?;
    settings.set_item("duration", r.run.t_record)?;
    settings.set_item("discard", r.run.t_discard)?;
    settings.set_item("interval", r.run.dt_sample)?;
    settings.set_item("nperseg", r.run.nperseg)?;
    // What ran: asked for and possible (the calibration needs cases A, B
    // and C, the ablation A and C).
    settings.set_item("calibration", r.calibrated.is_some())?;
    settings.set_item("ablation", !r.friction_ablation.is_empty())?;
    settings.set_item("params", params_dict(py, &r.param_set())?)?;
    d.set_item("settings", settings)?;
    d.set_item("wall_time_s", r.wall)?;
    Ok(d)
}
