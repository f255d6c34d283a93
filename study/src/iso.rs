//! ISO 6336-1:2019, method B: the resonance speed of a gear pair, its
//! resonance ratio, running speed ranges and internal dynamic factor K_v
//! (clause 6.5, Formulae (6) to (22) and Table 8), for a solid spur pair.
//!
//! ISO counts its wheel 1 as the one with fewer teeth. In GearPair the
//! driving wheel (the "pinion", 33 teeth by default) has more teeth than the
//! driven one (26), so ISO's wheel 1 is our gear. A resonance is a mesh
//! frequency, f_m = z_1 n_1 / 60 = z_p n_p / 60, so every speed here is also
//! given as the speed of our pinion, the wheel the sweeps are counted in;
//! the resonance ratio N = n_1 / n_E1 = n_p / n_E1,p is the same either way.
//!
//! Units follow ISO where its formulae need them (N/(mm um), kg/mm, N/mm,
//! um, rpm) and are named in every field.

use gearpair::core::stiffness::iso6336;
use gearpair::core::{Model, Params};
use std::f64::consts::PI;

/// Upper limit of the main resonance range, N <= 1.15 (ISO 6336-1:2019, Formula (10)).
pub const N_MAIN_UPPER: f64 = 1.15;

/// Lower limit of the supercritical range, N >= 1.5 (ISO 6336-1:2019, 6.5.3 d) and 6.5.6).
pub const N_SUPER: f64 = 1.5;

/// N_S for specific loads at or above 100 N/mm (ISO 6336-1:2019, Formula (12)).
pub const N_S_HIGH_LOAD: f64 = 0.85;

/// ISO's running speed ranges (ISO 6336-1:2019, 6.5.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Range {
    /// N <= N_S.
    Subcritical,
    /// N_S < N <= 1.15.
    MainResonance,
    /// 1.15 < N < 1.5.
    Intermediate,
    /// N >= 1.5.
    Supercritical,
}

impl Range {
    /// The range's name as ISO writes it.
    pub fn name(self) -> &'static str {
        match self {
            Range::Subcritical => "subcritical",
            Range::MainResonance => "main resonance",
            Range::Intermediate => "intermediate",
            Range::Supercritical => "supercritical",
        }
    }
}

/// ISO 6336-1 method B applied to one parameter set and drive torque.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsoResonance {
    /// Teeth of ISO's wheel 1 (the one with fewer teeth) z_1 [-].
    pub z1: u32,
    /// Single stiffness c' [N/(mm um)] (clause 9.3.2).
    pub c_single: f64,
    /// Mesh stiffness c_gamma_alpha [N/(mm um)] (clause 9.3.3).
    pub c_gamma_alpha: f64,
    /// Masses per unit face width referred to the line of action,
    /// m* = J / (r_b^2 b), of our pinion and gear [kg/mm] (Formula (8)).
    pub m_star_pinion: f64,
    pub m_star_gear: f64,
    /// Reduced mass m_red = m1* m2* / (m1* + m2*) [kg/mm] (Formula (7)).
    pub m_red: f64,
    /// Resonance speed of ISO's wheel 1, n_E1 = 30000 / (pi z_1) sqrt(c_gamma_alpha / m_red) \[rpm\] (Formula (6)).
    pub n_e1_wheel1: f64,
    /// The same resonance as the speed of our pinion (driving wheel), n_E1 z_1 / z_p \[rpm\].
    pub n_e1: f64,
    /// Its mesh frequency z_1 n_E1 / 60 \[Hz\].
    pub f_e1: f64,
    /// Specific load F_t K_A K_gamma / b with K_A = K_gamma = 1 [N/mm];
    /// F_t = T_in / r_p, the tangential load at the reference circle.
    pub specific_load: f64,
    /// Lower limit of the main resonance range N_S [-] (Formulae (11), (12)).
    pub n_s: f64,
    /// Transverse contact ratio, which is eps_gamma for a spur pair [-].
    pub eps_gamma: f64,
}

/// N_S of ISO 6336-1:2019: 0.5 + 0.35 sqrt(w / 100) for a specific load
/// w = F_t K_A K_gamma / b below 100 N/mm (Formula (11)), 0.85 above (Formula (12)).
pub fn n_s(specific_load: f64) -> f64 {
    if specific_load < 100.0 {
        0.5 + 0.35 * (specific_load / 100.0).sqrt()
    } else {
        N_S_HIGH_LOAD
    }
}

impl IsoResonance {
    /// ISO's resonance speed and ranges for the pair of `model` driven by
    /// `t_in` [N m] on our pinion.
    pub fn new(model: &Model, t_in: f64) -> IsoResonance {
        let (g, p) = (&model.geo, &model.params);
        let iso = iso6336(g, p);
        let b_mm = p.b * 1e3;
        // Formula (8): m* = J* / r_b^2 with J* = J / b, per mm of face width.
        let m_star = |inertia: f64, r_b: f64| inertia / (r_b * r_b * b_mm);
        let m_p = m_star(p.pinion.inertia, g.pinion.r_b);
        let m_g = m_star(p.gear.inertia, g.gear.r_b);
        let m_red = m_p * m_g / (m_p + m_g);
        let z1 = p.pinion.z.min(p.gear.z);
        let n_e1_wheel1 = 30000.0 / (PI * z1 as f64) * (iso.c_gamma_alpha / m_red).sqrt();
        let specific_load = t_in.abs() / g.pinion.r / b_mm;
        IsoResonance {
            z1,
            c_single: iso.c_single,
            c_gamma_alpha: iso.c_gamma_alpha,
            m_star_pinion: m_p,
            m_star_gear: m_g,
            m_red,
            n_e1_wheel1,
            n_e1: n_e1_wheel1 * z1 as f64 / p.pinion.z as f64,
            f_e1: z1 as f64 * n_e1_wheel1 / 60.0,
            specific_load,
            n_s: n_s(specific_load),
            eps_gamma: g.eps_alpha,
        }
    }

    /// Resonance ratio N = n / n_E1 of our pinion's speed `n_rpm` (Formula (9)).
    pub fn ratio(&self, n_rpm: f64) -> f64 {
        n_rpm / self.n_e1
    }

    /// The range of the pinion speed `n_rpm`.
    pub fn range(&self, n_rpm: f64) -> Range {
        let n = self.ratio(n_rpm);
        if n <= self.n_s {
            Range::Subcritical
        } else if n <= N_MAIN_UPPER {
            Range::MainResonance
        } else if n < N_SUPER {
            Range::Intermediate
        } else {
            Range::Supercritical
        }
    }

    /// The four ranges as pinion-speed intervals \[rpm\], clipped to [lo, hi].
    pub fn range_bands(&self, lo: f64, hi: f64) -> [(Range, f64, f64); 4] {
        let n = self.n_e1;
        let clip = |a: f64, b: f64| (a.clamp(lo, hi), b.clamp(lo, hi));
        let b = [
            (Range::Subcritical, clip(lo, self.n_s * n)),
            (Range::MainResonance, clip(self.n_s * n, N_MAIN_UPPER * n)),
            (Range::Intermediate, clip(N_MAIN_UPPER * n, N_SUPER * n)),
            (Range::Supercritical, clip(N_SUPER * n, hi)),
        ];
        b.map(|(r, (a, b))| (r, a, b))
    }
}

/// The factors C_v1 .. C_v7 of ISO 6336-1:2019 Table 8 for the total contact ratio `eps_gamma`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CvFactors {
    pub c_v: [f64; 7],
}

impl CvFactors {
    /// Table 8.
    pub fn new(eps_gamma: f64) -> CvFactors {
        let e = eps_gamma;
        let low = e <= 2.0;
        let c_v1 = 0.32;
        let c_v2 = if low { 0.34 } else { 0.57 / (e - 0.3) };
        let c_v3 = if low { 0.23 } else { 0.096 / (e - 1.56) };
        let c_v4 = if low { 0.90 } else { (0.57 - 0.05 * e) / (e - 1.44) };
        let c_v5 = 0.47;
        let c_v6 = if low { 0.47 } else { 0.12 / (e - 1.74) };
        let c_v7 = if e <= 1.5 {
            0.75
        } else if e <= 2.5 {
            0.125 * (PI * (e - 2.0)).sin() + 0.875
        } else {
            1.0
        };
        CvFactors { c_v: [c_v1, c_v2, c_v3, c_v4, c_v5, c_v6, c_v7] }
    }
}

/// The deviations K_v of method B takes (ISO 6336-1:2019, 6.5.4), in um.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deviations {
    /// Effective base pitch deviation f_pb,eff = f_pb - y_p \[um\] (Formula (18)).
    pub f_pb_eff: f64,
    /// Effective profile form deviation f_falpha,eff = f_falpha - y_f \[um\] (Formula (19)).
    pub f_falpha_eff: f64,
    /// Tip relief C_a (or C_ay from running-in) \[um\] of Formula (17): the
    /// larger of the two wheels' design amounts ([`Deviations::tip_relief`]).
    pub c_a: f64,
}

impl Deviations {
    /// The deviations GearPair's transmission error corresponds to: the
    /// harmonic E sin(z_p theta_p) repeats on every tooth, as a profile form
    /// deviation does, so f_falpha,eff = 2 E (its peak-to-peak); the model has
    /// no base pitch deviation unless `te.pitch_sigma` > 0, taken as
    /// f_pb,eff = 2 sigma_pitch (the standard deviation of the change of
    /// e_p + e_g from one pair to the next, four independent deviations), no
    /// running-in (y_p = y_f = 0, C_ay = 0) and the tip relief of the
    /// profile modification ([`Deviations::tip_relief`]; 0 when it is off).
    pub fn of_model(p: &Params) -> Deviations {
        Deviations { f_pb_eff: 2.0 * p.pitch_sigma * 1e6, f_falpha_eff: 2.0 * p.te_amplitude * 1e6, c_a: Deviations::tip_relief(p) * 1e6 }
    }

    /// C_a of ISO 6336-1:2019, Formula (17) \[m\]: the design amount of tip
    /// relief, which where pinion and wheel differ is the larger of the two
    /// (the key to Formula (17), 6.5.4; C_ay of running-in stands in only when
    /// no relief is specified, and the model has no running-in). ISO measures
    /// it as GearPair's `pinion.C_a` and `gear.C_a` are, normal to the profile,
    /// i.e. along the line of action; it takes the amount alone, not the length
    /// or the shape of the relief.
    pub fn tip_relief(p: &Params) -> f64 {
        p.pinion.tip_relief.c_a.max(p.gear.tip_relief.c_a)
    }
}

/// K_v of method B at resonance ratio `n` (ISO 6336-1:2019, 6.5.4 to 6.5.7):
/// Formula (13) up to N_S, (20) up to 1.15, (22) up to 1.5, (21) above.
/// Returns the formula's value; ISO uses 1.0 where it is below 1.0 (6.3).
pub fn k_v(iso: &IsoResonance, dev: &Deviations, n: f64) -> f64 {
    let cv = CvFactors::new(iso.eps_gamma).c_v;
    let w = iso.specific_load;
    // Formulae (15) to (17), with K_A = K_gamma = 1.
    let b_p = iso.c_single * dev.f_pb_eff / w;
    let b_f = iso.c_single * dev.f_falpha_eff / w;
    let b_k = (1.0 - iso.c_single * dev.c_a / w).abs();
    let main = cv[0] * b_p + cv[1] * b_f + cv[3] * b_k + 1.0; // (20)
    let sup = cv[4] * b_p + cv[5] * b_f + cv[6]; // (21)
    if n <= iso.n_s {
        n * (cv[0] * b_p + cv[1] * b_f + cv[2] * b_k) + 1.0 // (13), (14)
    } else if n <= N_MAIN_UPPER {
        main
    } else if n < N_SUPER {
        sup + (main - sup) / (N_SUPER - N_MAIN_UPPER) * (N_SUPER - n) // (22)
    } else {
        sup
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gearpair::core::params::{ReliefShape, TipRelief};

    #[test]
    fn iso_units_reduce_to_the_si_torsional_frequency() {
        // Formula (6) in ISO's units (N/(mm um), kg/mm, rpm) is the SI
        // frequency sqrt(k / m_e) / (2 pi) of a mesh spring k = c_gamma_alpha b
        // on the equivalent mass m_e = I_p I_g / (I_p r_bg^2 + I_g r_bp^2).
        let m = Model::new(&Params::default()).unwrap();
        let iso = IsoResonance::new(&m, 2340.7);
        let k = iso.c_gamma_alpha * 1e9 * m.params.b;
        let f_si = (k / m.m_e).sqrt() / (2.0 * PI);
        assert!((iso.f_e1 / f_si - 1.0).abs() < 1e-12, "ISO {} Hz, SI {} Hz", iso.f_e1, f_si);
        assert!((iso.n_e1 * m.params.pinion.z as f64 / 60.0 / f_si - 1.0).abs() < 1e-12);
        // ISO's wheel 1 is the one with fewer teeth: our gear.
        assert_eq!(iso.z1, m.params.gear.z);
    }

    #[test]
    fn n_s_meets_at_100_n_per_mm() {
        assert!((n_s(100.0 - 1e-9) - N_S_HIGH_LOAD).abs() < 1e-9);
        assert_eq!(n_s(293.7), 0.85);
        assert!((n_s(25.0) - 0.675).abs() < 1e-12);
    }

    #[test]
    fn c_v7_is_continuous_over_its_three_columns() {
        for (a, b) in [(1.5, 1.5 + 1e-9), (2.5, 2.5 + 1e-9)] {
            let (x, y) = (CvFactors::new(a).c_v[6], CvFactors::new(b).c_v[6]);
            assert!((x - y).abs() < 1e-6, "C_v7 jumps at eps {a}: {x} -> {y}");
        }
    }

    #[test]
    fn k_v_is_continuous_where_formula_22_joins_its_neighbours() {
        let m = Model::new(&Params::default()).unwrap();
        let iso = IsoResonance::new(&m, 2340.7);
        let dev = Deviations::of_model(&m.params);
        for n in [N_MAIN_UPPER, N_SUPER] {
            let (a, b) = (k_v(&iso, &dev, n - 1e-9), k_v(&iso, &dev, n + 1e-9));
            assert!((a - b).abs() < 1e-6, "K_v jumps at N = {n}: {a} -> {b}");
        }
        // Below resonance K_v grows from 1 with N; the main resonance is its largest.
        assert!((k_v(&iso, &dev, 0.0) - 1.0).abs() < 1e-12);
        assert!(k_v(&iso, &dev, 1.0) > k_v(&iso, &dev, 0.8) && k_v(&iso, &dev, 0.8) > k_v(&iso, &dev, 0.4));
    }

    fn relieved(c_a_p: f64, c_a_g: f64) -> Params {
        let mut p = Params::default();
        let l_a = Model::new(&p).unwrap().geo.double_zone();
        p.pinion.tip_relief = TipRelief { c_a: c_a_p, l_a, shape: ReliefShape::Linear };
        p.gear.tip_relief = TipRelief { c_a: c_a_g, l_a, shape: ReliefShape::Parabolic };
        p
    }

    #[test]
    fn without_tip_relief_the_k_v_row_is_unchanged() {
        // C_a = 0 (a length of relief set, no amount): B_k = 1, every K_v
        // bitwise that of the unmodified pair, as before the relief existed.
        let m = Model::new(&Params::default()).unwrap();
        let iso = IsoResonance::new(&m, 2340.7);
        let dev = Deviations::of_model(&m.params);
        assert_eq!(dev.c_a.to_bits(), 0.0f64.to_bits());
        let zero = Deviations::of_model(&relieved(0.0, 0.0));
        assert_eq!(zero, dev);
        for i in 0..=40 {
            let n = i as f64 * 0.05;
            assert_eq!(k_v(&iso, &zero, n).to_bits(), k_v(&iso, &dev, n).to_bits(), "N = {n}");
        }
    }

    #[test]
    fn tip_relief_lowers_k_v_by_the_closed_form_of_b_k() {
        let m = Model::new(&Params::default()).unwrap();
        let iso = IsoResonance::new(&m, 2340.7);
        let none = Deviations::of_model(&m.params);
        let cv = CvFactors::new(iso.eps_gamma).c_v;
        // The larger of the two wheels' amounts counts (Formula (17)'s key).
        let dev = Deviations::of_model(&relieved(20e-6, 26e-6));
        assert!((dev.c_a - 26.0).abs() < 1e-9, "{}", dev.c_a);
        assert_eq!(Deviations::of_model(&relieved(26e-6, 20e-6)), dev);
        // B_k = |1 - c' C_a / (F_t K_A K_gamma / b)| (Formula (17)) in (0, 1):
        // K_v falls by C_v4 (1 - B_k) in the main resonance range (20), by
        // N C_v3 (1 - B_k) below it (13), and not at all above 1.5 (21).
        let b_k = (1.0 - iso.c_single * 26.0 / iso.specific_load).abs();
        assert!(b_k > 0.0 && b_k < 1.0, "B_k = {b_k}");
        let n_main = 1.0;
        let fall = k_v(&iso, &none, n_main) - k_v(&iso, &dev, n_main);
        assert!((fall - cv[3] * (1.0 - b_k)).abs() < 1e-12, "{fall}");
        let n_sub = 0.5 * iso.n_s;
        let fall = k_v(&iso, &none, n_sub) - k_v(&iso, &dev, n_sub);
        assert!((fall - n_sub * cv[2] * (1.0 - b_k)).abs() < 1e-12, "{fall}");
        assert_eq!(k_v(&iso, &none, 2.0), k_v(&iso, &dev, 2.0));
        // The relief that balances the load, c' C_a = F_t / b, removes the
        // B_k term: K_v = 1 + C_v1 B_p + C_v2 B_f in the main resonance range.
        let c_opt = iso.specific_load / iso.c_single * 1e-6;
        let opt = Deviations::of_model(&relieved(c_opt, 0.0));
        let b_f = iso.c_single * opt.f_falpha_eff / iso.specific_load;
        assert!((k_v(&iso, &opt, n_main) - (1.0 + cv[1] * b_f)).abs() < 1e-12);
        // More relief than that raises K_v again (B_k = |...|).
        assert!(k_v(&iso, &Deviations::of_model(&relieved(2.0 * c_opt, 0.0)), n_main) > k_v(&iso, &opt, n_main));
    }
}
