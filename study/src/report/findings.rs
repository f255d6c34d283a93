//! The study's findings as data: every comparison with the paper computed
//! from the numbers, every verdict against a threshold named once in
//! [`THRESHOLDS`]. The renderers (markdown, JSON) only format them.

use super::consistency::{one_factor, scales, table3_rows, RatioRow, Scale};
use super::format::{list, sig};
use super::paper;
use super::readout::{readout, Readout, FLOOR_RANGE, PSD_CHANNELS};
use crate::paper_equations::PaperPair;
use crate::run::channel;
use crate::signal::{increase_pct, Estimate};
use crate::study::{te_sigma_for_ratio, Variant};
use crate::{Case, CaseResult, StudyResult};

/// Every threshold a verdict uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    /// The rise from random TE matches the paper's when every pinion
    /// increase is within this many points of it [%].
    pub te_rise_band: f64,
    /// The same for random friction [%].
    pub friction_rise_band: f64,
    /// Pinion increases within this spread count as uniform \[points\].
    pub uniform_spread: f64,
    /// Sidebands are "more developed" when the sideband-to-line power rises
    /// by more than this in every response \[dB\].
    pub sideband_rise_db: f64,
    /// The floor is "raised" when it rises by more than this in every response \[dB\].
    pub floor_rise_db: f64,
    /// Below this sideband-to-line power the deterministic case has no sidebands \[dB\].
    pub no_sidebands_db: f64,
    /// Non-periodic fraction below which a portrait is a closed orbit [-].
    pub closed_orbit: f64,
    /// Non-periodic fraction above which a portrait is a cloud [-].
    pub cloud: f64,
    /// The speed wanders when the within-run std of f_mesh in C exceeds D's by this factor [-].
    pub speed_wander: f64,
    /// A table's ratio matches a model's when within this relative difference [-].
    pub ratio_match: f64,
}

/// The thresholds of every verdict in the report.
pub const THRESHOLDS: Thresholds = Thresholds {
    te_rise_band: 15.0,
    friction_rise_band: 10.0,
    uniform_spread: 5.0,
    sideband_rise_db: 1.0,
    floor_rise_db: 3.0,
    no_sidebands_db: -30.0,
    closed_orbit: 0.01,
    cloud: 0.1,
    speed_wander: 1.5,
    ratio_match: 0.01,
};

/// A claim of the paper checked against the numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    pub what: String,
    pub holds: bool,
}

/// One finding: its numbers in a sentence, the claims it checks, and why
/// (where a claim fails and the numbers say why).
#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    /// Stable identifier (the JSON key).
    pub id: &'static str,
    pub text: String,
    pub claims: Vec<Claim>,
    pub why: Option<String>,
}

/// The paper's findings by topic, as the report's first paragraph names them.
pub const TOPICS: [(&str, &str); 13] = [
    ("gear_above_pinion", "the gear above the pinion"),
    ("y_above_x", "y above x"),
    ("te_rise", "Table 4's rise with random TE"),
    ("friction_rise", "Table 5's rise with random friction"),
    ("te_stronger_than_friction", "random TE stronger than random friction"),
    ("mesh_harmonic_peaks", "spectral peaks at the mesh harmonics"),
    ("line_rise_te", "line growth with random TE"),
    ("line_rise_friction", "line growth with random friction"),
    ("sidebands_te", "sidebands and floor with random TE"),
    ("sidebands_friction", "sidebands and floor with random friction"),
    ("portrait_orbit_to_cloud", "phase portraits from orbit to cloud"),
    ("portrait_friction_diffuse", "random friction diffusing the portrait"),
    ("speed_wander", "the speed wander (ours)"),
];

/// Findings that are our measurements rather than claims of the paper.
pub const MEASUREMENTS: [&str; 3] = ["paper_tables_single_force", "friction_at_calibrated_te", "friction_direction_ablation"];

fn claim(what: impl Into<String>, holds: bool) -> Claim {
    Claim { what: what.into(), holds }
}

fn finding(id: &'static str, text: String, claims: Vec<Claim>) -> Finding {
    Finding { id, text, claims, why: None }
}

/// The linear-response estimate of the random TE the paper's rise needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensitivity {
    /// c in sigma_A^2 = sigma_B^2 (1 + c sigma_e^2), from the base run (pinion y) [1/m^2].
    pub c: f64,
    /// The sigma_e that gives the paper's pinion-y ratio \[m\].
    pub sigma_e_for_paper: f64,
    /// On the largest scanned sigma_e: predicted and computed increases [%].
    pub check: (f64, f64),
}

/// The paper's tables against a single force and the printed eq. (1).
#[derive(Clone, Debug, PartialEq)]
pub struct Consistency {
    /// Table 3's ratios ([`table3_rows`]), ours from case C.
    pub rows: Vec<RatioRow>,
    /// The per-direction factors of Tables 4 and 5 with their printing precision.
    pub t4: [Scale; 3],
    pub t5: [Scale; 3],
}

impl Consistency {
    /// Whether Tables 4 and 5 each scale the three directions by one factor.
    pub fn one_factor(&self) -> (bool, bool) {
        (one_factor(&self.t4), one_factor(&self.t5))
    }
}

/// Everything the renderers need beyond the raw results.
pub struct Analysis<'a> {
    pub res: &'a StudyResult,
    /// The read-out of every channel of every case.
    pub read: Vec<(Case, Vec<Readout>)>,
    pub findings: Vec<Finding>,
    pub sensitivity: Option<Sensitivity>,
    pub consistency: Consistency,
}

impl<'a> Analysis<'a> {
    pub fn new(res: &'a StudyResult) -> Analysis<'a> {
        let f_m = res.f_mesh_nominal;
        let read = res.cases.iter().map(|c| (c.case, (0..6).map(|k| readout(&c.psd[k], f_m)).collect())).collect();
        let sp = PaperPair::new(&res.model, res.run.t_in);
        let t = paper::PAPER;
        let consistency =
            Consistency { rows: table3_rows(&t, &sp, res.case(Case::C).map(|c| &c.sigma[..])), t4: scales(&t.t4), t5: scales(&t.t5) };
        let mut a = Analysis { res, read, findings: Vec::new(), sensitivity: None, consistency };
        a.sensitivity = a.sensitivity_estimate();
        a.findings = a.all_findings();
        a
    }

    pub fn r(&self, c: Case) -> Option<&Vec<Readout>> {
        self.read.iter().find(|(k, _)| *k == c).map(|(_, r)| r)
    }

    /// The increase of sigma from case b to case a in channel k [%] with its half-width.
    pub fn inc(&self, a: Case, b: Case, k: usize) -> Option<(f64, f64)> {
        Some(increase_pct(&self.res.case(a)?.sigma[k], &self.res.case(b)?.sigma[k]))
    }

    /// All six increases from case b to case a.
    pub fn incs(&self, a: Case, b: Case) -> Option<Vec<(f64, f64)>> {
        (0..6).map(|k| self.inc(a, b, k)).collect()
    }

    fn all_findings(&self) -> Vec<Finding> {
        let mut out = Vec::new();
        out.extend(self.orderings());
        out.extend(self.te_rise());
        out.extend(self.friction_rise());
        out.extend(self.table_consistency());
        out.extend(self.calibrated_friction());
        out.extend(self.friction_directions());
        out.extend(self.te_against_friction());
        out.extend(self.mesh_peaks());
        out.extend(self.line_rises());
        out.extend(self.sidebands_and_floor());
        out.extend(self.speed_wander());
        out.extend(self.portraits());
        out
    }

    /// Table 3's orderings: gear above pinion, y above x.
    fn orderings(&self) -> Vec<Finding> {
        let Some(c) = self.res.case(Case::C) else { return Vec::new() };
        let sep = |a: &Estimate, b: &Estimate| a.mean - a.half_width > b.mean + b.half_width;
        let names = ["x", "y", "θ"];
        let gt: Vec<bool> = (0..3).map(|j| sep(&c.sigma[3 + j], &c.sigma[j])).collect();
        let yx: Vec<bool> = (0..2).map(|w| sep(&c.sigma[3 * w + 1], &c.sigma[3 * w])).collect();
        vec![
            finding(
                "gear_above_pinion",
                format!(
                    "Driven gear above the pinion (Table 3, case C): gear/pinion σ ratios {} ({} of 3 directions significantly higher for the gear).",
                    list(0..3, |j| format!("{} {:.2}", names[j], c.sigma[3 + j].mean / c.sigma[j].mean)),
                    gt.iter().filter(|&&b| b).count()
                ),
                vec![claim("the driven gear vibrates more in every direction", gt.iter().all(|&b| b))],
            ),
            finding(
                "y_above_x",
                format!(
                    "y above x (line of action direction dominates): σ_y/σ_x = {:.2} for the pinion and {:.2} for the gear.",
                    c.sigma[1].mean / c.sigma[0].mean,
                    c.sigma[4].mean / c.sigma[3].mean
                ),
                vec![claim("y above x on both wheels", yx.iter().all(|&b| b))],
            ),
        ]
    }

    fn increases_text(v: &[(f64, f64)]) -> String {
        format!(
            "pinion x {:+.1}%, y {:+.1}%, θ {:+.1}%, gear x {:+.1}%, y {:+.1}%, θ {:+.1}%",
            v[0].0, v[1].0, v[2].0, v[3].0, v[4].0, v[5].0
        )
    }

    /// Table 4: the rise of sigma with random TE.
    fn te_rise(&self) -> Vec<Finding> {
        let Some(ab) = self.incs(Case::A, Case::B) else { return Vec::new() };
        let t = THRESHOLDS;
        let paper_rise = paper::mean_increase(&paper::TABLE4);
        let pin: Vec<f64> = ab[..3].iter().map(|v| v.0).collect();
        let spread = pin.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - pin.iter().cloned().fold(f64::INFINITY, f64::min);
        let near = pin.iter().all(|v| (v - paper_rise).abs() <= t.te_rise_band);
        let mut f = finding(
            "te_rise",
            format!("Random TE raises every σ (Table 4): {}; pinion spread {spread:.1} points.", Self::increases_text(&ab)),
            vec![
                claim("a significant rise in every direction", ab.iter().all(|v| v.0 - v.1 > 0.0)),
                claim(format!("the paper's size, about {paper_rise:.0}% (within ±{} points)", t.te_rise_band), near),
                claim(
                    format!("the paper's uniformity across directions (spread below {} points)", t.uniform_spread),
                    spread < t.uniform_spread,
                ),
            ],
        );
        let p = &self.res.config.params;
        if !near && p.te_amplitude > 0.0 {
            f.why = Some(format!(
                "The rise is {} than the paper's: the random TE has σ_e = {} µm against the harmonic's amplitude E = {} µm, so it adds σ_e² / (E²/2) = {:.1}% to the variance of the TE itself; the response is close to linear (drive-flank contact lost in {:.2}% of the samples of case A), so the accelerations' variance grows by a similar small share, shaped by the modes. The paper's stated variance of 5e-7 m² (σ_e = 0.71 mm) cannot be meant literally; the rise scales with σ_e²/E² (try --set te.sigma=...).",
                if ab[1].0 < paper_rise { "far smaller" } else { "larger" },
                sig(p.te_sigma * 1e6, 3),
                sig(p.te_amplitude * 1e6, 3),
                100.0 * p.te_sigma.powi(2) / (p.te_amplitude.powi(2) / 2.0),
                100.0 * self.res.case(Case::A).map(|c| c.contact_loss).unwrap_or(f64::NAN)
            ));
        }
        vec![f]
    }

    /// Table 5: the rise of sigma with random friction and contact position.
    fn friction_rise(&self) -> Vec<Finding> {
        let Some(cd) = self.incs(Case::C, Case::D) else { return Vec::new() };
        let t = THRESHOLDS;
        let paper_rise = paper::mean_increase(&paper::TABLE5);
        let near = cd[..3].iter().all(|v| (v.0 - paper_rise).abs() <= t.friction_rise_band);
        let mut f = finding(
            "friction_rise",
            format!(
                "Random friction coefficient and contact position raise σ (Table 5): {} (±{:.1} or less).",
                Self::increases_text(&cd),
                cd.iter().map(|v| v.1).fold(0.0, f64::max)
            ),
            vec![
                claim("a significant rise in every direction", cd.iter().all(|v| v.0 - v.1 > 0.0)),
                claim(format!("the paper's size, about {paper_rise:.0}% (within ±{} points)", t.friction_rise_band), near),
            ],
        );
        if let Some(c) = self.res.case(Case::C) {
            let p = &c.params;
            let (sa, ca) = self.res.model.geo.alpha_w.sin_cos();
            f.why = Some(format!(
                "The x direction gains most from random friction (x {:+.1}% against y {:+.1}%): friction acts along t = (cos α_w, -sin α_w) = ({ca:.3}, {:.3}), mostly along x, while the normal force along n = ({sa:.3}, {ca:.3}) drives y and the rotations; with μ_0 = {} and σ_μ = {} the friction force is a tenth of the normal force, so its fluctuation shows in x and hardly in y and θ.{}",
                cd[0].0, cd[1].0, -sa, p.mu0, p.mu_sigma,
                self.variant_incs(&self.res.friction_ablation).iter().map(|(v, inc)| format!(" Measured with {}: x {:+.1}%, y {:+.1}%, θ {:+.1}%.", v.label, inc[0].0, inc[1].0, inc[2].0)).collect::<String>()
            ));
        }
        vec![f]
    }

    /// Range of the pinion's three values of `v` [%]: (min, max).
    fn pinion_range(v: &[(f64, f64)]) -> (f64, f64) {
        v[..3].iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x.0), hi.max(x.0)))
    }

    /// The report's first paragraph: which of the paper's findings hold,
    /// which do not, and what the measurements say about where its numbers
    /// can and cannot come from. Every figure is one of the findings'.
    pub fn headline(&self) -> String {
        let topic = |id: &str| TOPICS.iter().find(|t| t.0 == id).map(|t| t.1).unwrap_or("");
        let paper: Vec<&Finding> = self.findings.iter().filter(|f| !MEASUREMENTS.contains(&f.id) && !f.claims.is_empty()).collect();
        let all = |f: &&&Finding, v: bool| f.claims.iter().all(|c| c.holds == v);
        let holds: Vec<&&Finding> = paper.iter().filter(|f| all(f, true)).collect();
        let fails: Vec<&&Finding> = paper.iter().filter(|f| all(f, false)).collect();
        let partly: Vec<&&Finding> = paper.iter().filter(|f| !all(f, true) && !all(f, false)).collect();
        let failing = |f: &Finding| list(f.claims.iter().filter(|c| !c.holds), |c| c.what.clone());
        let mut s = format!(
            "**In short.** Of the paper's findings, these hold in our model: {}. These hold in part: {}. These do not: {}.",
            list(&holds, |f| topic(f.id).to_string()),
            list(&partly, |f| format!("{} (not: {})", topic(f.id), failing(f))),
            list(&fails, |f| topic(f.id).to_string())
        );
        if let (Some(ab), Some(cd)) = (self.incs(Case::A, Case::B), self.incs(Case::C, Case::D)) {
            let ((a0, a1), (c0, c1)) = (Self::pinion_range(&ab), Self::pinion_range(&cd));
            s += &format!(
                " Random TE raises the pinion's σ by {a0:+.1} to {a1:+.1}% (paper {:.0}%), random friction by {c0:+.1} to {c1:+.1}% (paper {:.0}%).",
                paper::mean_increase(&paper::TABLE4),
                paper::mean_increase(&paper::TABLE5)
            );
        }
        s += &self.headline_consistency();
        s += &self.headline_variants();
        s += " The printed equations themselves are not a runnable formulation (docs/model.md, section 10; `gearpair info --paper-equations`).";
        s
    }

    fn headline_consistency(&self) -> String {
        let c = &self.consistency;
        let holds = |id: &str, i: usize| self.findings.iter().find(|f| f.id == id).map(|f| f.claims[i].holds).unwrap_or(false);
        let (single, printed, one) =
            (holds("paper_tables_single_force", 0), holds("paper_tables_single_force", 1), holds("paper_tables_single_force", 2));
        let is = |b: bool| if b { "are" } else { "are not" };
        let r = |i: usize| &c.rows[i];
        format!(
            " The paper's own tables {} those of one scalar force along the line of action through the base radii (pinion σ_x/σ_y {} against tan α_w = {}, σ_θ/σ_y {} against {} rad/m) and {} those of its printed eq. (1) ({} and {} rad/m); Tables 4 and 5 {} scale x, y and θ by one factor each ({:.3} and {:.3}), as one scalar force does; ours, where friction and the supports act in other directions than the normal force, do not (C vs D, pinion: {}).",
            is(single),
            sig(r(0).paper, 4),
            sig(r(0).single_force, 4),
            sig(r(2).paper, 3),
            sig(r(2).single_force, 3),
            is(printed),
            sig(r(0).printed, 3),
            sig(r(2).printed, 3),
            if one { "do" } else { "do not" },
            c.t4[1].ratio,
            c.t5[1].ratio,
            self.incs(Case::C, Case::D).map(|v| list(&v[..3], |x| format!("{:+.1}%", x.0))).unwrap_or_else(|| "not run".into())
        )
    }

    fn headline_variants(&self) -> String {
        let mut s = String::new();
        if let Some((v, cd)) = self.res.calibrated.as_ref().and_then(|v| self.variant_incs(std::slice::from_ref(v)).pop()) {
            let (lo, hi) = Self::pinion_range(&cd);
            let holds = self.findings.iter().find(|f| f.id == "friction_at_calibrated_te").is_some_and(|f| f.claims[1].holds);
            s += &format!(
                " At {} µm of random TE, where the TE effect is the paper's, random friction adds {lo:+.1} to {hi:+.1}% (pinion), {} the paper's {:.0}%.",
                sig(v.params.te_sigma * 1e6, 3),
                if holds { "as" } else { "not" },
                paper::mean_increase(&paper::TABLE5)
            );
        }
        for (v, inc) in self.variant_incs(&self.res.friction_ablation) {
            let (lo, hi) = Self::pinion_range(&inc);
            s += &format!(" With {}: {lo:+.1} to {hi:+.1}%.", v.label);
        }
        s
    }

    /// The six increases of C over D (= A) of each variant.
    pub fn variant_incs<'v>(&self, vs: &'v [Variant]) -> Vec<(&'v Variant, Vec<(f64, f64)>)> {
        vs.iter().map(|v| (v, (0..6).map(|k| increase_pct(&v.c.sigma[k], &v.a.sigma[k])).collect())).collect()
    }

    /// Where the paper's tables can come from: their ratios against one
    /// force along the line of action and against the printed eq. (1).
    fn table_consistency(&self) -> Vec<Finding> {
        let c = &self.consistency;
        let tol = THRESHOLDS.ratio_match;
        let near = |a: f64, b: f64| (a / b - 1.0).abs() <= tol;
        let (f4, f5) = c.one_factor();
        let spread = |s: &[Scale; 3]| {
            let r = s.map(|x| x.ratio);
            (r.iter().cloned().fold(f64::INFINITY, f64::min), r.iter().cloned().fold(f64::NEG_INFINITY, f64::max))
        };
        let ((a4, b4), (a5, b5)) = (spread(&c.t4), spread(&c.t5));
        vec![finding(
            "paper_tables_single_force",
            format!(
                "The paper's tables against two models of where their numbers come from (paper / one force along the line of action through the base radii / the printed eq. (1)): {}. Table 4 scales x, y and θ by {:.4}-{:.4} (printed digits allow ±{:.4}), Table 5 by {:.4}-{:.4} (±{:.4}).",
                list(&c.rows, |r| format!("{} {} / {} / {}", r.what, sig(r.paper, 4), sig(r.single_force, 4), sig(r.printed, 4))),
                a4,
                b4,
                c.t4.iter().map(|x| x.rounding).fold(0.0, f64::max),
                a5,
                b5,
                c.t5.iter().map(|x| x.rounding).fold(0.0, f64::max)
            ),
            vec![
                claim(
                    format!("Table 3's ratios are those of one force along the line of action through the base radii (each within {}%)", 100.0 * tol),
                    c.rows.iter().all(|r| near(r.paper, r.single_force)),
                ),
                claim(
                    format!("Table 3's ratios are those of the printed eq. (1) (each within {}%)", 100.0 * tol),
                    c.rows.iter().all(|r| near(r.paper, r.printed)),
                ),
                claim("Tables 4 and 5 each scale the three directions by one factor, within their printed digits", f4 && f5),
            ],
        )]
    }

    /// Table 5 at the te.sigma that reproduces Table 4's rise.
    fn calibrated_friction(&self) -> Vec<Finding> {
        let (Some(v), Some(cb)) = (&self.res.calibrated, self.res.case(Case::B)) else { return Vec::new() };
        let t = THRESHOLDS;
        let ab: Vec<(f64, f64)> = (0..6).map(|k| increase_pct(&v.a.sigma[k], &cb.sigma[k])).collect();
        let cd = &self.variant_incs(std::slice::from_ref(v))[0].1;
        let (r4, r5) = (paper::mean_increase(&paper::TABLE4), paper::mean_increase(&paper::TABLE5));
        vec![finding(
            "friction_at_calibrated_te",
            format!(
                "With {} (σ_e/E = {:.2}), where random TE gives the paper's rise (A vs B: {}), random friction and contact give (C vs D): {}.",
                v.label,
                v.params.te_sigma / v.params.te_amplitude,
                Self::increases_text(&ab),
                Self::increases_text(cd)
            ),
            vec![
                claim(format!("random TE then rises by the paper's {r4:.0}% (within ±{} points, pinion)", t.te_rise_band), ab[..3].iter().all(|x| (x.0 - r4).abs() <= t.te_rise_band)),
                claim(
                    format!("random friction then rises by the paper's {r5:.0}% (within ±{} points, pinion)", t.friction_rise_band),
                    cd[..3].iter().all(|x| (x.0 - r5).abs() <= t.friction_rise_band),
                ),
            ],
        )]
    }

    /// Table 5 with every friction direction.
    fn friction_directions(&self) -> Vec<Finding> {
        let Some(base) = self.incs(Case::C, Case::D) else { return Vec::new() };
        if self.res.friction_ablation.is_empty() {
            return Vec::new();
        }
        let t = THRESHOLDS;
        let r5 = paper::mean_increase(&paper::TABLE5);
        let all: Vec<(String, Vec<(f64, f64)>)> =
            std::iter::once((format!("friction.direction={}", self.res.config.params.friction_direction as i32), base))
                .chain(self.variant_incs(&self.res.friction_ablation).into_iter().map(|(v, i)| (v.label.clone(), i)))
                .collect();
        let uniform = |v: &[(f64, f64)]| {
            let p: Vec<f64> = v[..3].iter().map(|x| x.0).collect();
            p.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - p.iter().cloned().fold(f64::INFINITY, f64::min) < t.uniform_spread
        };
        vec![finding(
            "friction_direction_ablation",
            format!(
                "Table 5's increases (C vs D) with each friction direction: {}.",
                list(&all, |(l, v)| format!("{l}: {}", Self::increases_text(v)))
            ),
            vec![
                claim(
                    format!("some friction direction gives the paper's {r5:.0}% (within ±{} points, pinion)", t.friction_rise_band),
                    all.iter().any(|(_, v)| v[..3].iter().all(|x| (x.0 - r5).abs() <= t.friction_rise_band)),
                ),
                claim(
                    format!("some friction direction gives the paper's uniform rise (spread below {} points)", t.uniform_spread),
                    all.iter().any(|(_, v)| uniform(v)),
                ),
            ],
        )]
    }

    fn te_against_friction(&self) -> Vec<Finding> {
        let (Some(ab), Some(cd)) = (self.incs(Case::A, Case::B), self.incs(Case::C, Case::D)) else { return Vec::new() };
        let m_ab = ab.iter().map(|v| v.0).sum::<f64>() / 6.0;
        let m_cd = cd.iter().map(|v| v.0).sum::<f64>() / 6.0;
        vec![finding(
            "te_stronger_than_friction",
            format!("Mean increase {m_ab:.1}% (A vs B) against {m_cd:.1}% (C vs D)."),
            vec![claim("random TE stronger than random friction", m_ab > m_cd)],
        )]
    }

    /// Case B's spectra: their peaks at the mesh harmonics.
    fn mesh_peaks(&self) -> Vec<Finding> {
        let Some(rb) = self.r(Case::B) else { return Vec::new() };
        let f_m = self.res.f_mesh_nominal;
        let hs: Vec<(f64, bool)> = PSD_CHANNELS.iter().map(|&k| rb[k].largest_harmonic(f_m)).collect();
        let db = |k: usize, l: usize| 10.0 * (rb[k].lines[l].psd_peak / rb[k].floor).log10();
        let at_12 = hs.iter().all(|&(k, ok)| ok && (k == 1.0 || k == 2.0));
        let mut f = finding(
            "mesh_harmonic_peaks",
            format!(
                "Peaks at the mesh harmonics (case B): the largest density over {}-{} Hz lies at {} for {}. The lines at f_m / 2 f_m stand above the floor by {}.",
                FLOOR_RANGE.0,
                FLOOR_RANGE.1,
                list(PSD_CHANNELS, |k| format!("{:.0} Hz = {:.2} f_m", rb[k].f_max, rb[k].f_max / f_m)),
                list(PSD_CHANNELS, |k| channel(k).to_string()),
                list(PSD_CHANNELS, |k| format!("{} {:.0}/{:.0} dB", channel(k), db(k, 0), db(k, 1)))
            ),
            vec![
                claim("the spectrum's peaks are mesh harmonics", hs.iter().all(|&(_, ok)| ok)),
                claim("f_m and 2 f_m are the dominant ones", at_12),
            ],
        );
        if !at_12 {
            let mode = self.res.natural_frequencies[5];
            f.why = Some(format!(
                "Accelerations weight the displacement spectrum by (2 pi f)^2, and the mesh-dominated mode at {mode:.0} Hz = {:.2} f_m amplifies the harmonics around it ({:.0} f_m and {:.0} f_m).",
                mode / f_m,
                (mode / f_m).floor(),
                (mode / f_m).ceil()
            ));
        }
        vec![f]
    }

    /// Sections 5.1 and 5.2: the rise of the line amplitudes.
    fn line_rises(&self) -> Vec<Finding> {
        let cases = [
            (Case::A, Case::B, "line_rise_te", paper::TE_LINE_RISE),
            (Case::C, Case::D, "line_rise_friction", [paper::FRICTION_LINE_RISE.0; 2]),
        ];
        let mut out = Vec::new();
        for (a, b, id, lo) in cases {
            let (Some(ra), Some(rb)) = (self.r(a), self.r(b)) else { continue };
            let rise = |f: &dyn Fn(&Readout) -> f64| PSD_CHANNELS.map(|k| 100.0 * (f(&ra[k]) / f(&rb[k]) - 1.0));
            let amp = [rise(&|r| r.lines[0].amplitude), rise(&|r| r.lines[1].amplitude)];
            let peak = [rise(&|r| r.lines[0].psd_peak), rise(&|r| r.lines[1].psd_peak)];
            let pairs = |v: &[[f64; 4]; 2]| list(0..4, |i| format!("{} {:+.1}% / {:+.1}%", channel(PSD_CHANNELS[i]), v[0][i], v[1][i]));
            let holds = (0..4).all(|i| amp[0][i] >= lo[0] && amp[1][i] >= lo[1]);
            let what = if a == Case::A {
                format!("random TE raises the line amplitude by over {:.0}% at f_m and {:.0}% at 2 f_m (the paper)", lo[0], lo[1])
            } else {
                format!(
                    "random friction raises the line amplitudes by {:.0}-{:.0}% (the paper)",
                    paper::FRICTION_LINE_RISE.0,
                    paper::FRICTION_LINE_RISE.1
                )
            };
            let mut f = finding(
                id,
                format!("{} vs {}, amplitude at f_m / 2 f_m: {}; PSD peak values: {}.", a, b, pairs(&amp), pairs(&peak)),
                vec![claim(what, holds)],
            );
            if !holds {
                f.why = Some(if a == Case::C {
                    "The random friction and contact position are zero-mean and not locked to the mesh phase, so they add no coherent power at k f_m; in addition they make the speed wander (below), which spreads each line over neighbouring bins.".to_string()
                } else {
                    "The random sources are zero-mean and not locked to the mesh phase, so they add no coherent power at k f_m; what they add near a line is the broadband density times the narrow line band, small next to the deterministic line. The lines grow only as much as the response is nonlinear (contact loss, friction reversal), which these loads barely reach.".to_string()
                });
            }
            out.push(f);
        }
        out
    }

    fn sidebands_and_floor(&self) -> Vec<Finding> {
        let t = THRESHOLDS;
        let mut out = Vec::new();
        for (a, b, id) in [(Case::A, Case::B, "sidebands_te"), (Case::C, Case::D, "sidebands_friction")] {
            let (Some(ra), Some(rb)) = (self.r(a), self.r(b)) else { continue };
            let sb = PSD_CHANNELS.map(|k| ra[k].lines[0].sideband_db - rb[k].lines[0].sideband_db);
            let fl = PSD_CHANNELS.map(|k| 10.0 * (ra[k].floor / rb[k].floor).log10());
            let mut f = finding(
                id,
                format!(
                    "Sidebands around f_m, {a} against {b} (sideband-to-line power, change in dB): {}. Broadband floor change: {} dB.",
                    list(0..4, |i| format!("{} {:+.1}", channel(PSD_CHANNELS[i]), sb[i])),
                    list(0..4, |i| format!("{} {:+.1}", channel(PSD_CHANNELS[i]), fl[i]))
                ),
                vec![
                    claim(
                        format!("more developed sidebands (a rise of more than {} dB in every response)", t.sideband_rise_db),
                        sb.iter().all(|&v| v > t.sideband_rise_db),
                    ),
                    claim(
                        format!("a raised floor (a rise of more than {} dB in every response)", t.floor_rise_db),
                        fl.iter().all(|&v| v > t.floor_rise_db),
                    ),
                ],
            );
            if b == Case::B && rb[1].lines[0].sideband_db < t.no_sidebands_db {
                if let Some(cb) = self.res.case(Case::B) {
                    f.why = Some(format!(
                        "The deterministic case has almost no sidebands (pinion y: {:.1} dB): with pitch deviations off (te.pitch_sigma = {}) the deterministic excitation repeats every mesh period, and the speed barely varies (f_mesh std {:.3} Hz), so nothing modulates the lines at the shaft frequencies; the sideband bands of the random cases hold broadband noise and the speed wander of the torque-driven pair.",
                        rb[1].lines[0].sideband_db, cb.params.pitch_sigma, cb.f_mesh_std
                    ));
                }
            }
            out.push(f);
        }
        out
    }

    /// Not in the paper: random friction torque makes the speed wander.
    fn speed_wander(&self) -> Vec<Finding> {
        let (Some(cc), Some(cd)) = (self.res.case(Case::C), self.res.case(Case::D)) else { return Vec::new() };
        if cc.f_mesh_std <= THRESHOLDS.speed_wander * cd.f_mesh_std {
            return Vec::new();
        }
        let drop = match (self.r(Case::C), self.r(Case::D)) {
            (Some(rc), Some(rd)) => format!(
                "; the pinion y line at 2 f_m has {:+.0}% PSD peak but {:+.1}% amplitude",
                100.0 * (rc[1].lines[1].psd_peak / rd[1].lines[1].psd_peak - 1.0),
                100.0 * (rc[1].lines[1].amplitude / rd[1].lines[1].amplitude - 1.0)
            ),
            _ => String::new(),
        };
        vec![finding(
            "speed_wander",
            format!(
                "Not in the paper: random friction makes the torque-driven pair's speed wander. The random friction torque has no restoring counterpart in the rigid rotation, so the speed drifts like a random walk: the mesh frequency's standard deviation within a run is {:.2} Hz in C against {:.2} Hz in D, the largest speed excursion {} rad/s against {} rad/s. This smears the lines over neighbouring bins, so PSD peak values fall while the line power is kept{drop}.",
                cc.f_mesh_std,
                cd.f_mesh_std,
                sig(cc.omega_drift, 3),
                sig(cd.omega_drift, 3)
            ),
            Vec::new(),
        )]
    }

    fn portraits(&self) -> Vec<Finding> {
        let t = THRESHOLDS;
        let class = |f: f64| {
            if f < t.closed_orbit {
                "closed orbit"
            } else if f <= t.cloud {
                "thickened orbit"
            } else {
                "cloud"
            }
        };
        let mut out = Vec::new();
        if let Some(cb) = self.res.case(Case::B) {
            let rnd: Vec<&CaseResult> = self.res.cases.iter().filter(|c| !c.deterministic && c.same_as.is_none()).collect();
            if !rnd.is_empty() {
                out.push(finding(
                    "portrait_orbit_to_cloud",
                    format!(
                        "Non-periodic fraction of pinion y {} in case B ({}) against {} in the random cases (closed orbit below {}, thickened orbit up to {}, cloud above).",
                        sig(cb.np_y.mean, 3),
                        class(cb.np_y.mean),
                        list(&rnd, |c| format!("{} {} ({})", c.case, sig(c.np_y.mean, 3), class(c.np_y.mean))),
                        t.closed_orbit,
                        t.cloud
                    ),
                    vec![claim("the phase portrait goes from a closed orbit to a cloud", cb.np_y.mean < t.closed_orbit && rnd.iter().all(|c| c.np_y.mean > t.cloud))],
                ));
            }
        }
        if let (Some(cc), Some(cd)) = (self.res.case(Case::C), self.res.case(Case::D)) {
            out.push(finding(
                "portrait_friction_diffuse",
                format!("Non-periodic fraction {} (C) against {} (D).", sig(cc.np_y.mean, 3), sig(cd.np_y.mean, 3)),
                vec![claim("random friction makes the portrait more diffuse than random TE alone", cc.np_y.mean > cd.np_y.mean)],
            ));
        }
        out
    }

    /// If the response were linear in the random TE, sigma_A^2 = sigma_B^2
    /// (1 + c sigma_e^2); c from the base run (pinion y), the sigma_e of the
    /// paper's ratio, and a check of the law on the largest scanned row.
    fn sensitivity_estimate(&self) -> Option<Sensitivity> {
        let (ca, cb) = (self.res.case(Case::A)?, self.res.case(Case::B)?);
        let last = self.res.te_sigma_scan.last()?;
        let (c, sigma_e_for_paper) = te_sigma_for_ratio(ca, cb, self.res.config.params.te_sigma, paper::y_ratio(&paper::TABLE4))?;
        Some(Sensitivity {
            c,
            sigma_e_for_paper,
            check: (100.0 * ((1.0 + c * last.0.powi(2)).sqrt() - 1.0), increase_pct(&last.1[1], &cb.sigma[1]).0),
        })
    }
}
