//! results.json: every number of the report, through serde_json.

use super::consistency::Scale;
use super::findings::{Analysis, Finding};
use super::readout::{Line, PSD_CHANNELS};
use crate::run::{channel, channel_unit};
use crate::signal::increase_pct;
use crate::step::StepStudy;
use crate::study::Variant;
use crate::{Case, CaseResult};
use gearpair::core::registry;
use serde_json::{json, Map, Value};

/// A number, or null where it is not finite (serde_json's rule for f64).
fn num(x: f64) -> Value {
    json!(x)
}

fn line(l: &Line) -> Value {
    json!({"f_peak": l.f_peak, "psd_peak": l.psd_peak, "amplitude": l.amplitude, "sideband_power": l.sideband_power, "sideband_db": l.sideband_db})
}

fn case(c: &CaseResult, a: &Analysis) -> Value {
    let r = a.r(c.case).expect("every case has a read-out");
    let sigma: Map<String, Value> = (0..6)
        .map(|k| {
            (channel(k).to_string(), json!({"mean": c.sigma[k].mean, "ci95_half_width": c.sigma[k].half_width, "unit": channel_unit(k)}))
        })
        .collect();
    let psd: Map<String, Value> = PSD_CHANNELS
        .iter()
        .map(|&k| {
            (
                channel(k).to_string(),
                json!({"f_m": line(&r[k].lines[0]), "2f_m": line(&r[k].lines[1]), "floor": r[k].floor, "f_max": r[k].f_max}),
            )
        })
        .collect();
    json!({
        "realisations": c.seeds.len(),
        "deterministic": c.deterministic,
        "converged": c.converged,
        "same_as": c.same_as.map(|o| o.to_string()),
        "seeds": c.seeds,
        "sigma": sigma,
        "psd": psd,
        "non_periodic_fraction_y": c.np_y.mean,
        "non_periodic_fraction_dte": c.np_dte.mean,
        "f_mesh_mean": c.f_mesh_mean,
        "f_mesh_std": c.f_mesh_std,
        "omega_drift": c.omega_drift,
        "contact_loss": c.contact_loss,
    })
}

fn increases(a: &Analysis) -> Map<String, Value> {
    let mut out = Map::new();
    for (x, y) in [(Case::A, Case::B), (Case::C, Case::D)] {
        let (Some(cx), Some(cy)) = (a.res.case(x), a.res.case(y)) else { continue };
        let v: Map<String, Value> = (0..6)
            .map(|k| {
                let (m, h) = increase_pct(&cx.sigma[k], &cy.sigma[k]);
                (channel(k).to_string(), json!({"pct": m, "ci95_half_width": h}))
            })
            .collect();
        out.insert(format!("{x}_vs_{y}"), Value::Object(v));
    }
    out
}

fn incs_json(v: &[(f64, f64)]) -> Value {
    let m: Map<String, Value> = (0..6).map(|k| (channel(k).to_string(), json!({"pct": v[k].0, "ci95_half_width": v[k].1}))).collect();
    Value::Object(m)
}

fn variant(a: &Analysis, v: &Variant) -> Value {
    let sig = |c: &CaseResult| -> Map<String, Value> {
        (0..6).map(|k| (channel(k).to_string(), json!({"mean": c.sigma[k].mean, "ci95_half_width": c.sigma[k].half_width}))).collect()
    };
    let cd = a.variant_incs(std::slice::from_ref(v)).pop().map(|x| x.1).unwrap_or_default();
    let ab = a.res.case(Case::B).map(|b| incs_json(&(0..6).map(|k| increase_pct(&v.a.sigma[k], &b.sigma[k])).collect::<Vec<_>>()));
    json!({"set": v.label, "realisations": [v.a.seeds.len(), v.c.seeds.len()], "sigma_A": sig(&v.a), "sigma_C": sig(&v.c), "A_vs_B": ab, "C_vs_D": incs_json(&cd)})
}

fn consistency(a: &Analysis) -> Value {
    let c = &a.consistency;
    let rows: Vec<Value> = c.rows.iter().map(|r| json!({"ratio": r.what, "unit": r.unit, "paper": r.paper, "single_force": r.single_force, "printed_eq1": r.printed, "ours": num(r.ours)})).collect();
    let sc = |s: &[Scale; 3]| s.iter().map(|x| json!({"ratio": x.ratio, "printed_half_width": x.rounding})).collect::<Vec<_>>();
    json!({"table3_ratios": rows, "table4_scales": sc(&c.t4), "table5_scales": sc(&c.t5)})
}

fn step(st: &StepStudy) -> Value {
    let rows: Vec<Value> =
        st.rows.iter().map(|r| json!({"h": r.h, "diverged_at": r.diverged, "rms_error": r.rms_error, "rel_error": r.rel_error})).collect();
    json!({
        "rows": rows,
        "largest_stable_listed": st.largest_stable_listed,
        "limit_bracket": st.limit_bracket.map(|b| vec![b.0, b.1]),
        "rk4_linear_limit": st.rk4_linear_limit,
    })
}

fn finding(f: &Finding) -> Value {
    let claims: Vec<Value> = f.claims.iter().map(|c| json!({"claim": c.what, "holds": c.holds})).collect();
    json!({"id": f.id, "text": f.text, "claims": claims, "why": f.why})
}

/// The text of results.json.
pub fn json(a: &Analysis, command: &str) -> String {
    let res = a.res;
    let cfg = &res.config;
    let set = res.param_set();
    let parameters: Map<String, Value> =
        registry::parameters().map(|v| (v.name.to_string(), num(v.param_value(&set).unwrap_or(f64::NAN)))).collect();
    let cases: Map<String, Value> = res.cases.iter().map(|c| (c.case.to_string(), case(c, a))).collect();
    let v = json!({
        "version": env!("CARGO_PKG_VERSION"),
        "command": command,
        "base_seed": cfg.base_seed,
        "t_in": res.run.t_in,
        "t_load": res.t_load,
        "f_mesh_nominal": res.f_mesh_nominal,
        "t_discard": res.run.t_discard,
        "t_record": res.run.t_record,
        "dt_sample": res.run.dt_sample,
        "nperseg": res.run.nperseg,
        "natural_frequencies_hz": res.natural_frequencies,
        "parameters": parameters,
        "cases": cases,
        "sigma_increase": increases(a),
        "step_study": res.step.as_ref().map(step),
        "sensitivity": a.sensitivity.map(|s| json!({"c_per_m2": s.c, "te_sigma_for_paper_m": s.sigma_e_for_paper, "check_predicted_pct": s.check.0, "check_computed_pct": s.check.1})),
        "paper_consistency": consistency(a),
        "calibrated": res.calibrated.as_ref().map(|v| variant(a, v)),
        "friction_ablation": res.friction_ablation.iter().map(|v| variant(a, v)).collect::<Vec<_>>(),
        "headline": a.headline(),
        "findings": a.findings.iter().map(finding).collect::<Vec<_>>(),
        "wall_time_s": res.wall,
    });
    let mut s = serde_json::to_string_pretty(&v).expect("a JSON value serializes");
    s.push('\n');
    s
}
