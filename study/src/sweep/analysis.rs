//! What a sweep shows, as data: peaks, hysteresis bands and their jumps,
//! the superharmonic resonance, ISO 6336-1's K_v beside ours, and a
//! first-harmonic estimate of the speed at which the mesh starts to lose
//! contact, and the columns of sweep.csv. [`SweepAnalysis::new`] computes
//! them once per sweep; the report (markdown and CSV) and the Python
//! package's results read it.

use super::point::{BACK_FLANK, CONTACT_LOSS, DTE_RMS, KV_PEAK, KV_RMS, LINE_2, METRICS};
use super::{Curve, Leg, PointResult, SweepResult};
use crate::iso::{self, IsoResonance, Range};
use gearpair::core::stiffness::mesh_stiffness_at;
use gearpair::core::Model;
use std::f64::consts::PI;

/// The CSV column of a figure: its name and unit ("dte_rms_um", "kv_peak").
pub fn column(k: usize) -> String {
    let m = &METRICS[k];
    let unit = m.unit.replace("/s^2", "_s2").replace(' ', "");
    if unit.is_empty() {
        m.name.to_string()
    } else {
        format!("{}_{unit}", m.name)
    }
}

/// The values of one column of sweep.csv.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    Text(Vec<&'static str>),
    /// Numbers the CSV writes in their shortest form (`{}`) and in exponent
    /// form (`{:e}`); either reads back to the same double.
    Plain(Vec<f64>),
    Exponent(Vec<f64>),
}

/// One column of sweep.csv over one curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    pub name: String,
    pub values: Values,
}

/// The columns of sweep.csv for the curve `c` (one row per speed,
/// ascending), after `direction`: the speed, the mesh frequency, ISO's
/// resonance ratio, range and K_v, then each figure's mean and the
/// half-width of its 95 % confidence interval (0 for a deterministic case)
/// in the unit of [`METRICS`].
pub fn curve_columns(res: &SweepResult, c: &Curve) -> Vec<Column> {
    let col = |name: &str, values: Values| Column { name: name.to_string(), values };
    let of = |f: &dyn Fn(&PointResult) -> f64| c.points.iter().map(f).collect::<Vec<f64>>();
    let mut out = vec![
        col("speed_set_rpm", Values::Plain(of(&|p| p.n_rpm))),
        col("f_mesh_hz", Values::Plain(of(&|p| p.f_mesh))),
        col("iso_ratio_N", Values::Plain(of(&|p| res.iso.ratio(p.n_rpm)))),
        col("iso_range", Values::Text(c.points.iter().map(|p| res.iso.range(p.n_rpm).name()).collect())),
        col("iso_kv", Values::Plain(of(&|p| iso::k_v(&res.iso, &res.deviations, res.iso.ratio(p.n_rpm))))),
    ];
    for (k, m) in METRICS.iter().enumerate() {
        let name = column(k);
        out.push(col(&name, Values::Exponent(of(&|p| p.est[k].mean * m.scale))));
        out.push(col(&format!("{name}_ci95"), Values::Exponent(of(&|p| p.est[k].half_width * m.scale))));
    }
    out
}

/// The figures whose peaks the report lists, in its order: DTE RMS, the
/// peak and the RMS dynamic factor.
pub const PEAKS: [usize; 3] = [DTE_RMS, KV_PEAK, KV_RMS];

/// What one curve shows.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveAnalysis {
    pub leg: Leg,
    /// Its number of speeds.
    pub points: usize,
    /// The peak of each figure of [`PEAKS`], with the figure's index.
    pub peaks: Vec<(usize, Peak)>,
    /// The speeds where drive-flank contact is lost (lost or on the back flank) \[rpm\], ascending.
    pub loss_rpm: Vec<f64>,
    /// The largest share of samples without drive-flank contact ([`max_contact_loss`]).
    pub max_contact_loss: f64,
    /// ISO's K_v beside ours in each of ISO's ranges with contact kept.
    pub kv: Vec<KvComparison>,
    /// sweep.csv's columns of the curve ([`curve_columns`]).
    pub columns: Vec<Column>,
}

/// Everything the sweep shows beyond its curves, computed once.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepAnalysis {
    /// One per curve, in the result's order.
    pub curves: Vec<CurveAnalysis>,
    /// The hysteresis bands; None unless both directions ran.
    pub bands: Option<Vec<Band>>,
    /// The pinion speed at which the mesh frequency is the held pair's mesh mode \[rpm\].
    pub n_mode: f64,
    /// The superharmonic resonance of the up curve (else the first), with
    /// that curve's leg; None without a curve.
    pub superharmonic: Option<(Leg, Option<Superharmonic>)>,
    /// The linear estimate of the loss of contact; None when the model cannot be built.
    pub onset: Option<OnsetEstimate>,
}

impl CurveAnalysis {
    fn new(res: &SweepResult, c: &Curve) -> CurveAnalysis {
        let ranges = [Range::Subcritical, Range::MainResonance, Range::Intermediate, Range::Supercritical];
        CurveAnalysis {
            leg: c.leg,
            points: c.points.len(),
            peaks: PEAKS.iter().map(|&k| (k, peak(c, k, &res.iso))).collect(),
            loss_rpm: c.points.iter().filter(|p| p.mean(CONTACT_LOSS) + p.mean(BACK_FLANK) > 0.0).map(|p| p.n_rpm).collect(),
            max_contact_loss: max_contact_loss(c),
            kv: ranges.iter().filter_map(|&r| kv_comparison(res, c, r)).collect(),
            columns: curve_columns(res, c),
        }
    }
}

impl SweepAnalysis {
    /// The analysis of `res`.
    pub fn new(res: &SweepResult) -> SweepAnalysis {
        let n_mode = 60.0 * res.held.mesh_mode() / res.params.pinion.z as f64;
        let both = res.curve(Leg::Up).is_some() && res.curve(Leg::Down).is_some();
        SweepAnalysis {
            curves: res.curves.iter().map(|c| CurveAnalysis::new(res, c)).collect(),
            bands: both.then(|| bands(res)),
            n_mode,
            superharmonic: res.curve(Leg::Up).or(res.curves.first()).map(|c| (c.leg, superharmonic(c, n_mode))),
            onset: Model::new(&res.params).ok().map(|m| onset_estimate(&m, res.spec.t_in)),
        }
    }
}

/// Up and down sweeps separate at a speed where their DTE RMS differ by more
/// than this fraction of the larger and by more than their confidence
/// intervals together.
pub const BAND_TOL: f64 = 0.05;

/// The superharmonic resonance is looked for between these fractions of the
/// mesh mode's speed (the stiffness's second harmonic 2 f_m on the mode at
/// half its speed).
pub const SUPERHARMONIC_WINDOW: (f64, f64) = (0.35, 0.65);

/// The largest value of one figure along a curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    /// Pinion speed \[rpm\].
    pub n_rpm: f64,
    /// ISO's resonance ratio N = n / n_E1 [-].
    pub ratio: f64,
    /// The figure's mean there (SI).
    pub value: f64,
}

/// The peak of figure `k` along `c`.
pub fn peak(c: &Curve, k: usize, iso: &IsoResonance) -> Peak {
    let p = c.points.iter().max_by(|a, b| a.mean(k).total_cmp(&b.mean(k))).expect("a curve has points");
    Peak { n_rpm: p.n_rpm, ratio: iso.ratio(p.n_rpm), value: p.mean(k) }
}

/// Largest share of samples without drive-flank contact (lost or on the back flank) along `c`.
pub fn max_contact_loss(c: &Curve) -> f64 {
    c.points.iter().map(|p| p.mean(CONTACT_LOSS) + p.mean(BACK_FLANK)).fold(0.0, f64::max)
}

/// A change of the DTE RMS between two neighbouring speeds of a directed
/// sweep, in the order the sweep visited them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jump {
    /// From and to which speed \[rpm\].
    pub from_rpm: f64,
    pub to_rpm: f64,
    /// DTE RMS before and after \[m\].
    pub before: f64,
    pub after: f64,
}

/// A band of speeds over which the up and down sweeps separate.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// Lowest and highest separated speed \[rpm\].
    pub lo_rpm: f64,
    pub hi_rpm: f64,
    /// Number of separated speeds.
    pub points: usize,
    /// Largest |up - down| / max(up, down) of the DTE RMS in the band [-].
    pub max_rel_diff: f64,
    /// The larger-amplitude branch in the band came from this direction:
    /// down for a softening response (Kahraman & Singh 1990), up for a hardening one.
    pub high_branch: Leg,
    /// Contact-loss share (lost plus back flank) of the up and down sweeps
    /// along the band: (smallest, largest) [-].
    pub loss_up: (f64, f64),
    pub loss_down: (f64, f64),
    /// The largest relative change of each sweep next to and in the band.
    pub jump_up: Jump,
    pub jump_down: Jump,
}

impl Band {
    /// Softening: the large-amplitude branch extends to lower speeds, so the
    /// down sweep holds it through the band.
    pub fn softening(&self) -> bool {
        self.high_branch == Leg::Down
    }
}

/// Whether the up and down sweeps separate at speed index i.
fn separated(u: &PointResult, d: &PointResult) -> bool {
    let (a, b) = (&u.est[DTE_RMS], &d.est[DTE_RMS]);
    let diff = (a.mean - b.mean).abs();
    diff > BAND_TOL * a.mean.max(b.mean) && diff > a.half_width + b.half_width
}

/// The loss share of speed index range `r` of `c`: (smallest, largest).
fn loss_range(c: &Curve, r: std::ops::RangeInclusive<usize>) -> (f64, f64) {
    r.map(|i| c.points[i].mean(CONTACT_LOSS) + c.points[i].mean(BACK_FLANK))
        .fold((f64::INFINITY, 0.0), |(lo, hi), x| (lo.min(x), hi.max(x)))
}

/// The largest relative change of the DTE RMS between neighbours among the
/// indices `lo..=hi` of `c`, in the order `leg` visits them.
fn largest_jump(c: &Curve, leg: Leg, lo: usize, hi: usize) -> Jump {
    let mut best: Option<(f64, Jump)> = None;
    for i in lo..hi {
        let (a, b) = (&c.points[i], &c.points[i + 1]);
        let (first, second) = if leg == Leg::Down { (b, a) } else { (a, b) };
        let (x, y) = (first.mean(DTE_RMS), second.mean(DTE_RMS));
        let rel = (y - x).abs() / x.max(y);
        if best.as_ref().is_none_or(|(r, _)| rel > *r) {
            best = Some((rel, Jump { from_rpm: first.n_rpm, to_rpm: second.n_rpm, before: x, after: y }));
        }
    }
    best.map(|(_, j)| j).expect("a band has a neighbour")
}

/// The bands over which the up and down sweeps of `res` separate (none
/// unless both were run).
pub fn bands(res: &SweepResult) -> Vec<Band> {
    let (Some(up), Some(down)) = (res.curve(Leg::Up), res.curve(Leg::Down)) else { return Vec::new() };
    let n = up.points.len();
    let sep: Vec<bool> = up.points.iter().zip(&down.points).map(|(u, d)| separated(u, d)).collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < n {
        if !sep[i] {
            i += 1;
            continue;
        }
        let start = i;
        while i + 1 < n && sep[i + 1] {
            i += 1;
        }
        let (lo, hi) = (start.saturating_sub(1), (i + 1).min(n - 1));
        let rel = (start..=i)
            .map(|j| {
                let (a, b) = (up.points[j].mean(DTE_RMS), down.points[j].mean(DTE_RMS));
                (a - b).abs() / a.max(b)
            })
            .fold(0.0, f64::max);
        let down_higher = (start..=i).filter(|&j| down.points[j].mean(DTE_RMS) > up.points[j].mean(DTE_RMS)).count() * 2 > i + 1 - start;
        out.push(Band {
            lo_rpm: up.points[start].n_rpm,
            hi_rpm: up.points[i].n_rpm,
            points: i + 1 - start,
            max_rel_diff: rel,
            high_branch: if down_higher { Leg::Down } else { Leg::Up },
            loss_up: loss_range(up, start..=i),
            loss_down: loss_range(down, start..=i),
            jump_up: largest_jump(up, Leg::Up, lo, hi.max(lo + 1).min(n - 1)),
            jump_down: largest_jump(down, Leg::Down, lo, hi.max(lo + 1).min(n - 1)),
        });
        i += 1;
    }
    out
}

/// The superharmonic resonance: the stiffness's second harmonic (2 f_m) on
/// the mesh mode at about half its speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Superharmonic {
    /// Speed of the largest 2 f_m line in [`SUPERHARMONIC_WINDOW`] \[rpm\] and
    /// its fraction of the mesh mode's speed [-].
    pub n_rpm: f64,
    pub of_mode: f64,
    /// The 2 f_m line there and at the window's lower edge \[m\].
    pub line_2: f64,
    pub line_2_edge: f64,
    /// DTE RMS there \[m\].
    pub dte_rms: f64,
    /// Whether the largest 2 f_m line is inside the window (a peak), not at its edge.
    pub interior: bool,
}

/// The superharmonic resonance along `c` with the mesh mode at `n_mode` rpm;
/// None when the sweep does not cover the window.
pub fn superharmonic(c: &Curve, n_mode: f64) -> Option<Superharmonic> {
    let (a, b) = (SUPERHARMONIC_WINDOW.0 * n_mode, SUPERHARMONIC_WINDOW.1 * n_mode);
    let inside: Vec<&PointResult> = c.points.iter().filter(|p| p.n_rpm >= a && p.n_rpm <= b).collect();
    if inside.len() < 3 {
        return None;
    }
    let (i, p) = inside.iter().enumerate().max_by(|x, y| x.1.mean(LINE_2).total_cmp(&y.1.mean(LINE_2)))?;
    Some(Superharmonic {
        n_rpm: p.n_rpm,
        of_mode: p.n_rpm / n_mode,
        line_2: p.mean(LINE_2),
        line_2_edge: inside[0].mean(LINE_2),
        dte_rms: p.mean(DTE_RMS),
        interior: i > 0 && i + 1 < inside.len(),
    })
}

/// Our dynamic factors beside ISO's K_v over one of ISO's ranges, at the
/// speeds where the mesh keeps contact (ISO 6336-1:2019, 6.2.6: method B does
/// not hold where the flanks separate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KvComparison {
    pub range: Range,
    /// Speeds of the curve in the range with contact kept, and with contact lost (left out).
    pub points: usize,
    pub lost: usize,
    /// ISO's K_v (its formula, before the floor of 1.0) at the range's
    /// first and last speed [-].
    pub iso_first: f64,
    pub iso_last: f64,
    /// Our peak and RMS dynamic factors: (smallest, largest) over the range [-].
    pub ours_peak: (f64, f64),
    pub ours_rms: (f64, f64),
}

/// The comparison with ISO's K_v along `c` in `range` (None: no speed there
/// with contact kept).
pub fn kv_comparison(res: &SweepResult, c: &Curve, range: Range) -> Option<KvComparison> {
    let kept = |p: &PointResult| p.mean(CONTACT_LOSS) + p.mean(BACK_FLANK) == 0.0;
    let all: Vec<&PointResult> = c.points.iter().filter(|p| res.iso.range(p.n_rpm) == range).collect();
    let pts: Vec<&PointResult> = all.iter().copied().filter(|p| kept(p)).collect();
    let (first, last) = (pts.first()?, pts.last()?);
    let mm = |k: usize| pts.iter().map(|p| p.mean(k)).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    let kv = |p: &PointResult| iso::k_v(&res.iso, &res.deviations, res.iso.ratio(p.n_rpm));
    Some(KvComparison {
        range,
        points: pts.len(),
        lost: all.len() - pts.len(),
        iso_first: kv(first),
        iso_last: kv(last),
        ours_peak: mm(KV_PEAK),
        ours_rms: mm(KV_RMS),
    })
}

/// A first-harmonic estimate of where a linear mesh would start to lose
/// contact: the compression x = DTE + e of an oscillator m_e x'' + c x' +
/// k(psi) x = F + m_e e'' (F = T_in / r_bp), linearised about the mean
/// compression, has the mesh-frequency amplitude
/// |X| = |X_qs - N^2 E_1| / |1 - N^2 + 2 i zeta N|, with X_qs the fundamental
/// of the quasi-static compression F / k(psi) (the stiffness variation) and
/// E_1 that of the TE harmonic; contact is lost where |X| reaches the mean
/// compression. N is the mesh frequency over the mesh mode's frequency.
/// Friction is left out (its torque moves the normal force by a few per
/// cent over a cycle), and so are the higher harmonics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnsetEstimate {
    /// Mean mesh stiffness over the single- and the double-contact zones of
    /// a cycle [N/m], and the variation (k_d - k_s) / (k_d + k_s) about their middle [-].
    pub k_single: f64,
    pub k_double: f64,
    pub variation: f64,
    /// Mean quasi-static compression \[m\] and the amplitude of its fundamental \[m\].
    pub delta_mean: f64,
    pub a_stiffness: f64,
    /// The TE harmonic's amplitude E \[m\].
    pub a_te: f64,
    /// N at which |X| reaches delta_mean: the stiffness variation alone, and
    /// with the TE harmonic (None: not below N = 1).
    pub n_stiffness: Option<f64>,
    pub n_with_te: Option<f64>,
}

/// Fundamental (complex amplitude, cos and sin parts) of f over one mesh cycle.
fn fundamental(n: usize, f: impl Fn(f64) -> f64) -> (f64, f64) {
    let (mut re, mut im) = (0.0, 0.0);
    for j in 0..n {
        let x = (j as f64 + 0.5) / n as f64;
        let (s, c) = (2.0 * PI * x).sin_cos();
        let v = f(x);
        re += 2.0 * v * c / n as f64;
        im -= 2.0 * v * s / n as f64;
    }
    (re, im)
}

/// The onset estimate for `model` driven by `t_in` [N m].
pub fn onset_estimate(model: &Model, t_in: f64) -> OnsetEstimate {
    const N: usize = 4096;
    let g = &model.geo;
    let p = &model.params;
    let f = t_in / g.pinion.r_b;
    let k = |x: f64| mesh_stiffness_at(g, &model.k_pair, x * g.p_b);
    let xs: Vec<f64> = (0..N).map(|j| (j as f64 + 0.5) / N as f64).collect();
    let ks: Vec<f64> = xs.iter().map(|&x| k(x)).collect();
    let zone_mean = |pairs: usize| {
        let v: Vec<f64> = xs.iter().zip(&ks).filter(|(x, _)| g.contacts(**x * g.p_b / g.pinion.r_b).n == pairs).map(|(_, k)| *k).collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    let (k_single, k_double) = (zone_mean(1), zone_mean(2));
    let delta_mean = ks.iter().map(|k| f / k).sum::<f64>() / N as f64;
    let x_qs = fundamental(N, |x| f / k(x));
    let e_1 = fundamental(N, |x| p.te_amplitude * (2.0 * PI * x + p.te_phase).sin());
    let zeta = p.zeta_mesh;
    let onset = |with_te: bool| {
        let amp = |n: f64| {
            let w = if with_te { n * n } else { 0.0 };
            let (re, im) = (x_qs.0 - w * e_1.0, x_qs.1 - w * e_1.1);
            re.hypot(im) / (1.0 - n * n).hypot(2.0 * zeta * n)
        };
        (1..1000).map(|i| i as f64 / 1000.0).find(|&n| amp(n) >= delta_mean)
    };
    OnsetEstimate {
        k_single,
        k_double,
        variation: (k_double - k_single) / (k_double + k_single),
        delta_mean,
        a_stiffness: x_qs.0.hypot(x_qs.1),
        a_te: p.te_amplitude,
        n_stiffness: onset(false),
        n_with_te: onset(true),
    }
}
