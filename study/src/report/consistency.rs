//! The internal consistency of the paper's Tables 3-5, computed from its
//! values as typed in [`paper`]: the ratios its tables imply, beside what a
//! single scalar force along the line of action through the base radii
//! would give, what the paper's printed eq. (1) would give (friction F_f =
//! mu k delta in the x and y equations, the radius of curvature R_p as the
//! lever), and ours.
//!
//! With one force F(t) along n = (sin a, cos a) and nothing else acting,
//! every acceleration is a fixed multiple of F: x'' = F sin(a)/m, y'' =
//! F cos(a)/m, theta'' = F r_b / I, so sigma_x/sigma_y = tan(a) and
//! sigma_theta/sigma_y = r_b m / (I cos a) on each wheel, and the gear's
//! translations are the pinion's times m_p/m_g. The printed eq. (1) folds
//! mu k delta into x with (1 - mu) and into y with (1 + mu) and uses R as
//! the lever: tan(a) (1 - mu)/(1 + mu) and R m / (I cos(a) (1 + mu)).

use super::paper::{self, Tables};
use crate::paper_equations::PaperPair;
use crate::signal::Estimate;

/// One ratio: its value from the paper's tables, from a single force along
/// the line of action through the base radius, from the printed eq. (1)
/// (contact at the pitch point, mu_0) and from our case (NaN when not run).
#[derive(Clone, Debug, PartialEq)]
pub struct RatioRow {
    pub what: &'static str,
    pub unit: &'static str,
    pub paper: f64,
    pub single_force: f64,
    pub printed: f64,
    pub ours: f64,
}

/// sigma_x/sigma_y, sigma_theta/sigma_y and the gear-to-pinion ratios of
/// Table 3 (theta over y with Table 4's four-digit sigma_A for the pinion),
/// beside the models' and ours from the sigmas `ours` of a case in the
/// order of [`crate::run::CHANNELS`] (m/s^2, rad/s^2).
pub fn table3_rows(t: &Tables, sp: &PaperPair, ours: Option<&[Estimate]>) -> Vec<RatioRow> {
    let (ta, ca) = (sp.alpha.tan(), sp.alpha.cos());
    let mu = sp.mu0;
    let (r_p, r_g) = sp.radii(0.0);
    let o = |a: usize, b: usize| ours.map(|e| e[a].mean / e[b].mean).unwrap_or(f64::NAN);
    // The paper's translations are in mm/s^2: theta over y per metre.
    let mm = 1e-3;
    let row = |what, unit, paper, single_force, printed, ours| RatioRow { what, unit, paper, single_force, printed, ours };
    vec![
        row("pinion σ_x / σ_y", "-", t.t3[0][0] / t.t3[0][1], ta, ta * (1.0 - mu) / (1.0 + mu), o(0, 1)),
        row("gear σ_x / σ_y", "-", t.t3[1][0] / t.t3[1][1], ta, ta * (1.0 - mu) / (1.0 + mu), o(3, 4)),
        row(
            "pinion σ_θ / σ_y",
            "rad/m",
            t.t4[2][0] / (t.t4[1][0] * mm),
            sp.r_bp * sp.m_p / (sp.i_p * ca),
            r_p * sp.m_p / (sp.i_p * ca * (1.0 + mu)),
            o(2, 1),
        ),
        row(
            "gear σ_θ / σ_y",
            "rad/m",
            t.t3[1][2] / (t.t3[1][1] * mm),
            sp.r_bg * sp.m_g / (sp.i_g * ca),
            r_g * sp.m_g / (sp.i_g * ca * (1.0 + mu)),
            o(5, 4),
        ),
        row("gear / pinion σ_x", "-", t.t3[1][0] / t.t3[0][0], sp.m_p / sp.m_g, sp.m_p / sp.m_g, o(3, 0)),
        row("gear / pinion σ_y", "-", t.t3[1][1] / t.t3[0][1], sp.m_p / sp.m_g, sp.m_p / sp.m_g, o(4, 1)),
        row(
            "gear / pinion σ_θ",
            "-",
            t.t3[1][2] / t.t3[0][2],
            (sp.r_bg / sp.i_g) / (sp.r_bp / sp.i_p),
            (r_g / sp.i_g) / (r_p / sp.i_p),
            o(5, 2),
        ),
    ]
}

/// One table's scaling of a direction: sigma_a / sigma_b and the half-width
/// of that ratio that the printed digits leave (half a unit of the last
/// digit of each value).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    pub ratio: f64,
    pub rounding: f64,
}

/// The per-direction factors of Table 4 or 5 (x, y, theta of the pinion).
/// A row's two sigmas are printed to the same decimals (19.20 beside 15.13),
/// so both take the finer of the two values' half-units (a typed 19.20
/// reads as 19.2).
pub fn scales(table: &[[f64; 3]; 3]) -> [Scale; 3] {
    table.map(|r| {
        let ratio = r[0] / r[1];
        let half = paper::half_unit(r[0]).min(paper::half_unit(r[1]));
        let rel = half / r[0] + half / r[1];
        Scale { ratio, rounding: ratio * rel }
    })
}

/// Whether the three factors agree within their printing precision: the
/// spread of the ratios is no more than the two widest half-widths together.
pub fn one_factor(s: &[Scale; 3]) -> bool {
    let hi = s.iter().map(|x| x.ratio).fold(f64::NEG_INFINITY, f64::max);
    let lo = s.iter().map(|x| x.ratio).fold(f64::INFINITY, f64::min);
    let mut r: Vec<f64> = s.iter().map(|x| x.rounding).collect();
    r.sort_by(|a, b| b.total_cmp(a));
    hi - lo <= r[0] + r[1]
}

#[cfg(test)]
mod tests {
    use super::*;
    use gearpair::core::{Model, Params, T_IN_RATED};

    fn sp() -> PaperPair {
        PaperPair::new(&Model::new(&Params::default()).unwrap(), T_IN_RATED)
    }

    #[test]
    fn ratios_are_computed_from_the_tables_as_typed() {
        let rows = table3_rows(&paper::PAPER, &sp(), None);
        // Worked by hand: 5.51/15.13 = 0.3642 against tan(20 deg) = 0.3640,
        // 0.1254/15.13e-3 = 8.29 rad/m against r_bp m_p/(I_p cos a) = 8.29.
        assert!((rows[0].paper - 0.3642).abs() < 5e-5 && (rows[0].single_force - 0.3640).abs() < 5e-5);
        assert!((rows[2].paper - 8.288).abs() < 5e-3 && (rows[2].single_force - 8.290).abs() < 5e-3);
        // The printed eq. (1): R_p = r_bp tan(a) at the pitch point and the (1 + mu) of its y equation.
        assert!((rows[2].printed - 2.72).abs() < 0.01, "{}", rows[2].printed);
        assert!(rows.iter().all(|r| r.ours.is_nan()));
        // Change a typed value and the figure follows: nothing is typed as a result.
        let mut t = paper::PAPER;
        t.t3[0][0] *= 2.0;
        t.t4[2][0] *= 3.0;
        let changed = table3_rows(&t, &sp(), None);
        assert_eq!(changed[0].paper, 2.0 * rows[0].paper);
        assert_eq!(changed[2].paper, 3.0 * rows[2].paper);
        assert_eq!(changed[4].paper, rows[4].paper / 2.0);
        assert_eq!(changed[0].single_force, rows[0].single_force);
    }

    #[test]
    fn tables_4_and_5_scale_every_direction_by_one_factor() {
        let s4 = scales(&paper::TABLE4);
        let s5 = scales(&paper::TABLE5);
        assert!((s4[1].ratio - 15.13 / 9.16).abs() < 1e-15);
        assert!(s4.iter().all(|s| (s.ratio - 1.651).abs() < 0.002), "{s4:?}");
        assert!(s5.iter().all(|s| (s.ratio - 1.269).abs() < 0.001), "{s5:?}");
        assert!(one_factor(&s4) && one_factor(&s5));
        // 3.34 is printed to 0.01: half a unit is 0.005, 0.15 % of it.
        assert!((s4[0].rounding / s4[0].ratio - (0.005 / 5.51 + 0.005 / 3.34)).abs() < 1e-15);
        // A spread beyond the printed digits is not one factor.
        let mut t = paper::TABLE5;
        t[0][0] *= 1.05;
        assert!(!one_factor(&scales(&t)));
    }
}
