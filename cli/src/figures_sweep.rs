//! The sweep's figures as SVG (plotters): the response against the pinion
//! speed and against the mesh frequency, up and down sweeps in their own
//! colours, the natural frequencies of the held pair and ISO 6336-1's
//! resonance speed n_E1 marked, ISO's four speed ranges shaded.

use crate::figures::{err, Area, FigureError};
use gearpair_study::iso::Range;
use gearpair_study::report::sweep::SWEEP_FIGURES;
use gearpair_study::sweep::point::{BACK_FLANK, CONTACT_LOSS, DTE_RMS, KV_PEAK, KV_RMS, LINE_1, LINE_2, METRICS};
use gearpair_study::sweep::{Curve, Leg, SweepResult};
use plotters::prelude::*;
use std::path::Path;

/// The x axis of a figure: pinion speed \[rpm\] or mesh frequency \[Hz\].
#[derive(Clone, Copy, PartialEq)]
enum Axis {
    Speed,
    Mesh,
}

impl Axis {
    fn label(self) -> &'static str {
        match self {
            Axis::Speed => "pinion speed [rpm]",
            Axis::Mesh => "mesh frequency f_m = z_p n / 60 [Hz]",
        }
    }

    /// x of a pinion speed \[rpm\].
    fn x(self, res: &SweepResult, n_rpm: f64) -> f64 {
        match self {
            Axis::Speed => n_rpm,
            Axis::Mesh => res.params.pinion.z as f64 * n_rpm / 60.0,
        }
    }
}

/// The colour of a leg's first (`second` false) or second figure in a panel.
fn leg_color(leg: Leg, second: bool) -> RGBColor {
    match (leg, second) {
        (Leg::Up, false) => RGBColor(200, 30, 30),
        (Leg::Up, true) => RGBColor(240, 150, 30),
        (Leg::Down, false) => RGBColor(30, 80, 200),
        (Leg::Down, true) => RGBColor(40, 180, 200),
        (Leg::Independent, false) => RGBColor(0, 0, 0),
        (Leg::Independent, true) => RGBColor(120, 120, 120),
    }
}

fn range_color(r: Range) -> RGBColor {
    match r {
        Range::Subcritical => RGBColor(235, 245, 235),
        Range::MainResonance => RGBColor(255, 215, 190),
        Range::Intermediate => RGBColor(255, 240, 200),
        Range::Supercritical => RGBColor(225, 235, 250),
    }
}

/// One series of a panel: figure k of a curve, with a label suffix; the
/// panel's second figure is drawn dashed in a second colour.
struct Series<'a> {
    curve: &'a Curve,
    k: usize,
    what: &'a str,
    second: bool,
}

/// y range over the series (means and CIs), padded; starts at 0.
fn y_range(series: &[Series]) -> (f64, f64) {
    let mut hi: f64 = 0.0;
    for s in series {
        for p in &s.curve.points {
            let e = &p.est[s.k];
            let v = (e.mean + if e.half_width.is_finite() { e.half_width } else { 0.0 }) * METRICS[s.k].scale;
            if v.is_finite() {
                hi = hi.max(v);
            }
        }
    }
    (0.0, if hi > 0.0 { 1.08 * hi } else { 1.0 })
}

/// One panel: the series against `axis`, the ranges shaded, the marks drawn
/// (and named in the legend when `legend_marks`).
fn panel(
    area: &Area,
    res: &SweepResult,
    axis: Axis,
    title: &str,
    y_label: &str,
    series: &[Series],
    legend_marks: bool,
) -> Result<(), FigureError> {
    let (x0, x1) = (axis.x(res, res.spec.from_rpm), axis.x(res, res.spec.to_rpm));
    let (y0, y1) = y_range(series);
    let mut ch = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    ch.configure_mesh()
        .x_desc(axis.label())
        .y_desc(y_label)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .light_line_style(WHITE)
        .draw()
        .map_err(err)?;
    for (r, a, b) in res.iso.range_bands(res.spec.from_rpm, res.spec.to_rpm) {
        if b > a {
            let (a, b) = (axis.x(res, a), axis.x(res, b));
            let band = ch.draw_series(std::iter::once(Rectangle::new([(a, y0), (b, y1)], range_color(r).filled()))).map_err(err)?;
            if legend_marks {
                band.label(format!("ISO {}", r.name()))
                    .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], range_color(r).filled()));
            }
        }
    }
    marks(&mut ch, res, axis, (y0, y1), legend_marks)?;
    for s in series {
        let color = leg_color(s.curve.leg, s.second);
        let scale = METRICS[s.k].scale;
        let pts: Vec<(f64, f64)> = s.curve.points.iter().map(|p| (axis.x(res, p.n_rpm), p.mean(s.k) * scale)).collect();
        let style = color.stroke_width(2);
        let label = format!("{}{}", s.curve.leg.name(), s.what);
        if s.second {
            ch.draw_series(DashedLineSeries::new(pts.iter().copied(), 8, 4, style))
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        } else {
            ch.draw_series(LineSeries::new(pts.iter().copied(), style))
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        ch.draw_series(pts.iter().map(|&p| Circle::new(p, 2, color.filled()))).map_err(err)?;
        let bars = s.curve.points.iter().filter(|p| p.est[s.k].half_width > 0.0 && p.est[s.k].half_width.is_finite()).map(|p| {
            let (x, e) = (axis.x(res, p.n_rpm), &p.est[s.k]);
            PathElement::new(vec![(x, (e.mean - e.half_width) * scale), (x, (e.mean + e.half_width) * scale)], color.stroke_width(1))
        });
        ch.draw_series(bars).map_err(err)?;
    }
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    Ok(())
}

type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>;

/// The natural frequencies of the held pair (grey, dashed) and ISO's n_E1
/// (black, dashed), named in the legend when `legend`.
fn marks(ch: &mut Chart, res: &SweepResult, axis: Axis, (y0, y1): (f64, f64), legend: bool) -> Result<(), FigureError> {
    let z_p = res.params.pinion.z as f64;
    let (lo, hi) = (res.spec.from_rpm, res.spec.to_rpm);
    let grey = RGBColor(110, 110, 110);
    let mut first = legend;
    for &f in &res.held.freq {
        let n = 60.0 * f / z_p;
        if n < lo || n > hi {
            continue;
        }
        let x = axis.x(res, n);
        let a = ch.draw_series(DashedLineSeries::new([(x, y0), (x, y1)], 6, 4, grey.stroke_width(1))).map_err(err)?;
        if first {
            a.label("natural frequencies (held pair)")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(1)));
            first = false;
        }
    }
    if res.iso.n_e1 >= lo && res.iso.n_e1 <= hi {
        let x = axis.x(res, res.iso.n_e1);
        let a = ch.draw_series(DashedLineSeries::new([(x, y0), (x, y1)], 10, 4, BLACK.stroke_width(2))).map_err(err)?;
        if legend {
            a.label(format!("ISO 6336-1 n_E1 = {:.0} rpm", res.iso.n_e1))
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        }
    }
    Ok(())
}

fn series_of<'a>(res: &'a SweepResult, k: usize, what: &'static str, second: bool) -> Vec<Series<'a>> {
    res.curves.iter().map(|c| Series { curve: c, k, what, second }).collect()
}

/// The response figure against `axis`: DTE RMS, dynamic factors, contact
/// loss, mesh-frequency lines.
fn response_figure(path: &Path, res: &SweepResult, axis: Axis) -> Result<(), FigureError> {
    let root = SVGBackend::new(path, (1100, 1500)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let panels = root.split_evenly((4, 1));
    panel(&panels[0], res, axis, "DTE fluctuation, RMS", "DTE RMS [um]", &series_of(res, DTE_RMS, "", false), true)?;
    let mut kv = series_of(res, KV_PEAK, " peak", false);
    kv.extend(series_of(res, KV_RMS, " RMS", true));
    panel(&panels[1], res, axis, "Dynamic factor: mesh force over T_in / r_bp", "K_v [-]", &kv, false)?;
    let mut loss = series_of(res, CONTACT_LOSS, " contact lost", false);
    loss.extend(series_of(res, BACK_FLANK, " back flank", true));
    panel(&panels[2], res, axis, "Share of time without drive-flank contact", "share [-]", &loss, false)?;
    let mut lines = series_of(res, LINE_1, " f_m", false);
    lines.extend(series_of(res, LINE_2, " 2 f_m", true));
    panel(&panels[3], res, axis, "DTE lines at the mesh frequency and its second harmonic", "amplitude [um]", &lines, false)?;
    root.present().map_err(err)?;
    Ok(())
}

/// Writes the sweep's figures into `dir`; returns the names written and the
/// messages of the figures that failed.
pub fn write_sweep_figures(dir: &Path, res: &SweepResult) -> (Vec<String>, Vec<String>) {
    let mut ok = Vec::new();
    let mut errors = Vec::new();
    for (name, axis) in [(SWEEP_FIGURES[0].0, Axis::Speed), (SWEEP_FIGURES[1].0, Axis::Mesh)] {
        match response_figure(&dir.join(name), res, axis) {
            Ok(()) => ok.push(name.to_string()),
            Err(e) => errors.push(format!("{name}: {e}")),
        }
    }
    (ok, errors)
}
