//! The study's figures as SVG (plotters), and PNG copies where the machine
//! has a converter (rsvg-convert or ImageMagick's convert; optional).

use gearpair::core::stiffness::mesh_stiffness_at;
use gearpair_study::run::Snippet;
use gearpair_study::{Case, CaseResult, StudyResult};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One curve: label, colour, points, drawn as a line or as dots.
struct Curve {
    label: String,
    color: RGBColor,
    pts: Vec<(f64, f64)>,
    dots: bool,
}

fn case_color(c: Case) -> RGBColor {
    match c {
        Case::A => RGBColor(200, 30, 30),
        Case::B => RGBColor(0, 0, 0),
        Case::C => RGBColor(30, 80, 200),
        Case::D => RGBColor(230, 140, 0),
    }
}

fn range(curves: &[Curve], f: impl Fn(&(f64, f64)) -> f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for c in curves {
        for p in &c.pts {
            let v = f(p);
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    // Also for no finite point (lo = +inf, hi = -inf).
    if lo >= hi {
        (lo - 1.0, hi + 1.0)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A figure plotters could not draw; the message is plotters'.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct FigureError(String);

pub fn err<E: std::fmt::Display>(e: E) -> FigureError {
    FigureError(e.to_string())
}

/// A panel with linear axes; `shade` are x intervals drawn as grey bands.
fn panel(area: &Area, title: &str, xl: &str, yl: &str, curves: &[Curve], shade: &[(f64, f64)]) -> Result<(), FigureError> {
    let (x0, x1) = range(curves, |p| p.0);
    let (y0, y1) = range(curves, |p| p.1);
    let mut ch = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    ch.configure_mesh().x_desc(xl).y_desc(yl).light_line_style(WHITE).draw().map_err(err)?;
    for &(a, b) in shade {
        ch.draw_series(std::iter::once(Rectangle::new([(a, y0), (b, y1)], RGBColor(200, 200, 200).mix(0.5).filled()))).map_err(err)?;
    }
    for c in curves {
        let color = c.color;
        if c.dots {
            ch.draw_series(c.pts.iter().map(|&p| Circle::new(p, 1, color.mix(0.6).filled())))
                .map_err(err)?
                .label(c.label.clone())
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
        } else {
            ch.draw_series(LineSeries::new(c.pts.iter().copied(), color.stroke_width(1)))
                .map_err(err)?
                .label(c.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
    }
    ch.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).draw().map_err(err)?;
    Ok(())
}

/// A panel with a logarithmic y axis.
fn panel_logy(area: &Area, title: &str, xl: &str, yl: &str, curves: &[Curve], x_max: f64) -> Result<(), FigureError> {
    let (mut y0, mut y1) = (f64::INFINITY, 0.0f64);
    for c in curves {
        for p in c.pts.iter().filter(|p| p.0 <= x_max && p.0 > 0.0) {
            if p.1 > 0.0 && p.1.is_finite() {
                y0 = y0.min(p.1);
                y1 = y1.max(p.1);
            }
        }
    }
    if y0 >= y1 {
        (y0, y1) = (1e-12, 1.0);
    }
    y0 = y0.max(y1 * 1e-12);
    let mut ch = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..x_max, (y0 * 0.5..y1 * 2.0).log_scale())
        .map_err(err)?;
    ch.configure_mesh().x_desc(xl).y_desc(yl).y_label_formatter(&|v| format!("{v:.0e}")).light_line_style(WHITE).draw().map_err(err)?;
    for c in curves {
        let color = c.color;
        ch.draw_series(LineSeries::new(c.pts.iter().copied().filter(|p| p.0 <= x_max && p.1 > 0.0), color.stroke_width(1)))
            .map_err(err)?
            .label(c.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    ch.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).draw().map_err(err)?;
    Ok(())
}

/// The cases to plot: all run, with a case that equals another left out.
fn distinct(res: &StudyResult) -> Vec<&CaseResult> {
    res.cases.iter().filter(|c| c.same_as.is_none()).collect()
}

fn label(c: &CaseResult, res: &StudyResult) -> String {
    let twins: Vec<String> = res.cases.iter().filter(|o| o.same_as == Some(c.case)).map(|o| o.case.to_string()).collect();
    if twins.is_empty() {
        format!("case {}", c.case)
    } else {
        format!("case {} (= {})", c.case, twins.join(", "))
    }
}

fn time_curve(c: &CaseResult, k: usize, t_max: f64, lbl: String) -> Curve {
    let s: &Snippet = &c.snippet;
    let t0 = s.t.first().copied().unwrap_or(0.0);
    let pts = s.t.iter().zip(&s.acc[k]).filter(|(t, _)| **t - t0 <= t_max).map(|(t, a)| ((t - t0) * 1e3, *a)).collect();
    Curve { label: lbl, color: case_color(c.case), pts, dots: false }
}

/// Time histories of the accelerations of two cases (the first drawn under the second).
fn time_figure(path: &Path, res: &StudyResult, first: Case, second: Case) -> Result<bool, FigureError> {
    let (Some(a), Some(b)) = (res.case(first), res.case(second)) else { return Ok(false) };
    let root = SVGBackend::new(path, (1000, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let panels = root.split_evenly((3, 1));
    let names = [(1, "pinion y acceleration", "m/s^2"), (4, "gear y acceleration", "m/s^2"), (2, "pinion angular acceleration", "rad/s^2")];
    for (area, &(k, name, unit)) in panels.iter().zip(&names) {
        let curves = [time_curve(a, k, 0.01, format!("case {first}")), time_curve(b, k, 0.01, format!("case {second}"))];
        panel(area, &format!("{name}: case {first} vs {second}"), "time after the transient [ms]", unit, &curves, &[])?;
    }
    root.present().map_err(err)?;
    Ok(true)
}

/// PSDs of channels `ks` for every distinct case.
fn psd_figure(path: &Path, res: &StudyResult, ks: &[(usize, &str)], unit: &str) -> Result<bool, FigureError> {
    let root = SVGBackend::new(path, (1000, 400 * ks.len() as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let panels = root.split_evenly((ks.len(), 1));
    let x_max = 6.0 * res.f_mesh_nominal;
    for (area, &(k, name)) in panels.iter().zip(ks) {
        let curves: Vec<Curve> = distinct(res)
            .into_iter()
            .map(|c| Curve {
                label: label(c, res),
                color: case_color(c.case),
                pts: c.psd[k].density.iter().enumerate().map(|(i, &d)| (c.psd[k].freq(i), d)).collect(),
                dots: false,
            })
            .collect();
        panel_logy(area, &format!("Welch PSD of the {name}"), "frequency [Hz]", unit, &curves, x_max)?;
    }
    root.present().map_err(err)?;
    Ok(true)
}

/// Phase portraits, one panel per distinct case: `which` 0 pinion y, 1 DTE.
fn phase_figure(path: &Path, res: &StudyResult, which: usize) -> Result<bool, FigureError> {
    let cases = distinct(res);
    let root = SVGBackend::new(path, (420 * cases.len() as u32, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let panels = root.split_evenly((1, cases.len()));
    for (area, c) in panels.iter().zip(&cases) {
        let s = &c.snippet;
        let (x, v, xl, vl, what) = if which == 0 {
            (&s.y_p, &s.vy_p, "pinion y [um]", "pinion dy/dt [mm/s]", "pinion y")
        } else {
            (&s.dte, &s.dte_rate, "DTE [um]", "d(DTE)/dt [mm/s]", "DTE")
        };
        let pts: Vec<(f64, f64)> = x.iter().zip(v).map(|(a, b)| (a * 1e6, b * 1e3)).collect();
        let curve = Curve { label: label(c, res), color: case_color(c.case), pts, dots: !c.deterministic };
        panel(area, &format!("{what}, {}", label(c, res)), xl, vl, &[curve], &[])?;
    }
    root.present().map_err(err)?;
    Ok(true)
}

/// Mesh stiffness over two mesh periods against the roll distance, with the
/// double-contact zones shaded.
fn stiffness_figure(path: &Path, res: &StudyResult) -> Result<bool, FigureError> {
    let m = &res.model;
    let g = &m.geo;
    let n = 800;
    let mut pts = Vec::with_capacity(n + 1);
    let mut shade = Vec::new();
    let mut start: Option<f64> = None;
    for i in 0..n {
        let psi = 2.0 * g.p_b * i as f64 / n as f64;
        let k = mesh_stiffness_at(g, &m.k_pair, psi.rem_euclid(g.p_b));
        let x = psi / g.p_b;
        pts.push((x, k / 1e9));
        let double = g.contacts(psi.rem_euclid(g.p_b) / g.pinion.r_b).n >= 2;
        match (double, start) {
            (true, None) => start = Some(x),
            (false, Some(s)) => {
                shade.push((s, x));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        shade.push((s, 2.0));
    }
    let root = SVGBackend::new(path, (1000, 450)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let curve = Curve { label: "k_m (grey: double contact)".into(), color: RGBColor(30, 80, 200), pts, dots: false };
    panel(
        &root,
        &format!("Mesh stiffness over two mesh periods (eps_alpha = {:.3}, mean {:.3} GN/m)", g.eps_alpha, m.k_mean / 1e9),
        "roll distance / base pitch p_b [-]",
        "k_m [GN/m]",
        &[curve],
        &shade,
    )?;
    root.present().map_err(err)?;
    Ok(true)
}

/// Writes every figure into `dir`; returns the file names written (SVG) and
/// the PNG copies made, plus the messages of figures that failed.
pub fn write_figures(dir: &Path, res: &StudyResult) -> (Vec<String>, Vec<String>, Vec<String>) {
    let mut svgs = Vec::new();
    let mut errors = Vec::new();
    type Job<'a> = (&'a str, Box<dyn Fn(&Path) -> Result<bool, FigureError> + 'a>);
    let jobs: Vec<Job> = vec![
        ("time_B_vs_A.svg", Box::new(|p: &Path| time_figure(p, res, Case::B, Case::A))),
        ("time_D_vs_C.svg", Box::new(|p: &Path| time_figure(p, res, Case::D, Case::C))),
        ("psd_y.svg", Box::new(|p: &Path| psd_figure(p, res, &[(1, "pinion y acceleration"), (4, "gear y acceleration")], "(m/s^2)^2/Hz"))),
        (
            "psd_theta.svg",
            Box::new(|p: &Path| {
                psd_figure(p, res, &[(2, "pinion angular acceleration"), (5, "gear angular acceleration")], "(rad/s^2)^2/Hz")
            }),
        ),
        ("phase_y.svg", Box::new(|p: &Path| phase_figure(p, res, 0))),
        ("phase_dte.svg", Box::new(|p: &Path| phase_figure(p, res, 1))),
        ("stiffness.svg", Box::new(|p: &Path| stiffness_figure(p, res))),
    ];
    for (name, job) in jobs {
        match job(&dir.join(name)) {
            Ok(true) => svgs.push(name.to_string()),
            Ok(false) => {}
            Err(e) => errors.push(format!("{name}: {e}")),
        }
    }
    let pngs = svgs.iter().filter_map(|s| to_png(dir, s)).collect();
    (svgs, pngs, errors)
}

/// Converts `dir/svg` to PNG with rsvg-convert or ImageMagick when one is on
/// the PATH; the PNG's name, or None.
fn to_png(dir: &Path, svg: &str) -> Option<String> {
    use std::process::{Command, Stdio};
    let png = svg.trim_end_matches(".svg").to_string() + ".png";
    let (src, dst) = (dir.join(svg), dir.join(&png));
    let tries: [(&str, Vec<std::ffi::OsString>); 2] = [
        ("rsvg-convert", vec!["-b".into(), "white".into(), "-o".into(), dst.clone().into(), src.clone().into()]),
        ("convert", vec![src.clone().into(), dst.clone().into()]),
    ];
    for (prog, args) in tries {
        let ok = Command::new(prog).args(&args).stdout(Stdio::null()).stderr(Stdio::null()).status().map(|s| s.success()).unwrap_or(false);
        if ok && std::fs::metadata(&dst).map(|m| m.len() > 0).unwrap_or(false) {
            return Some(png);
        }
    }
    None
}
