//! The paper's equations (1) as printed, evaluated to measure why they are
//! not run as a formulation (docs/model.md, section 10). The model never
//! uses this module; each function is one hand derivation of that section
//! checked by a small computation, and `gearpair info --paper-equations`
//! prints the figures.
//!
//! The paper's eq. (1), with q = [x_p, y_p, theta_p, x_g, y_g, theta_g]:
//! - m_p x_p'' + k_xp x_p + sin(a) k delta = F_f sin(a), and so on for y and the gear;
//! - I_p theta_p'' + R_p k delta = T_p, I_g theta_g'' - R_g k delta = -T_g;
//! - delta = sin(a) (x_p - x_g) + cos(a) (y_p - y_g) + R_p theta_p - R_g theta_g + e;
//! - R_p = r_bp tan(a) + s, R_g = r_bg tan(a) - s (section 3.2), F_f = mu k delta.
//!
//! Supports and mesh stiffness are the model's (the paper gives neither).

use crate::StudyError;
use gearpair::core::excitation::{gaussian, Source};
use gearpair::core::stiffness::mesh_stiffness_at;
use gearpair::core::{Inputs, Model, Params, Simulation};
use nalgebra::{SMatrix, SVector};
use std::sync::Arc;

/// RK4's stability limit on the imaginary axis: |R(i w h)| <= 1 for
/// w h <= 2 sqrt(2) (Hairer & Wanner, Solving ODEs II, section IV.2).
pub const RK4_IMAGINARY_LIMIT: f64 = 2.0 * std::f64::consts::SQRT_2;

/// The paper's step \[s\] (section 4).
pub const PAPER_STEP: f64 = 0.15e-3;

/// The pair as the printed equations see it.
#[derive(Clone, Debug, PartialEq)]
pub struct PaperPair {
    /// Working pressure angle alpha_w \[rad\].
    pub alpha: f64,
    /// Base radii r_bp, r_bg \[m\].
    pub r_bp: f64,
    pub r_bg: f64,
    /// Masses \[kg\] and inertias [kg m^2].
    pub m_p: f64,
    pub m_g: f64,
    pub i_p: f64,
    pub i_g: f64,
    /// Support stiffnesses k_xp, k_yp, k_xg, k_yg [N/m].
    pub k_sup: [f64; 4],
    /// Mean and largest mesh stiffness over a mesh cycle [N/m].
    pub k_mean: f64,
    pub k_max: f64,
    /// Nominal friction coefficient mu_0 [-].
    pub mu0: f64,
    /// Drive torque T_p [N m].
    pub t_p: f64,
    /// Standard deviation \[m\] and sample interval \[s\] of the random contact position xi_s.
    pub sigma_s: f64,
    pub noise_dt: f64,
    /// Contact positions s at the start and the end of the path of contact \[m\].
    pub s_path: (f64, f64),
}

impl PaperPair {
    /// The pair of `m` driven by `t_p` [N m].
    pub fn new(m: &Model, t_p: f64) -> PaperPair {
        let (g, p) = (&m.geo, &m.params);
        let n = 4096;
        let k_max = (0..n).map(|i| mesh_stiffness_at(g, &m.k_pair, (i as f64 + 0.5) / n as f64 * g.p_b)).fold(0.0, f64::max);
        PaperPair {
            alpha: g.alpha_w,
            r_bp: g.pinion.r_b,
            r_bg: g.gear.r_b,
            m_p: p.pinion.mass,
            m_g: p.gear.mass,
            i_p: p.pinion.inertia,
            i_g: p.gear.inertia,
            k_sup: [p.pinion.k_x, p.pinion.k_y, p.gear.k_x, p.gear.k_y],
            k_mean: m.k_mean,
            k_max,
            mu0: p.mu0,
            t_p,
            sigma_s: p.contact_sigma,
            noise_dt: p.noise_dt,
            s_path: (g.s_t1_start - g.s_t1_pitch, g.s_t1_end - g.s_t1_pitch),
        }
    }

    /// The radii of curvature R_p(s) = r_bp tan(a) + s and R_g(s) = r_bg tan(a) - s \[m\]
    /// (the paper, section 3.2), s from the pitch point towards the pinion's tip.
    pub fn radii(&self, s: f64) -> (f64, f64) {
        let t = self.alpha.tan();
        (self.r_bp * t + s, self.r_bg * t - s)
    }

    /// The printed delta \[m\] at coordinates `q`, contact position `s` \[m\] and TE `e` \[m\].
    pub fn delta_printed(&self, q: &[f64; 6], s: f64, e: f64) -> f64 {
        let (sa, ca) = self.alpha.sin_cos();
        let (r_p, r_g) = self.radii(s);
        sa * (q[0] - q[3]) + ca * (q[1] - q[4]) + r_p * q[2] - r_g * q[5] + e
    }

    /// The model's delta \[m\]: the same with the base radii as the angles' levers.
    pub fn delta_base(&self, q: &[f64; 6], e: f64) -> f64 {
        let (sa, ca) = self.alpha.sin_cos();
        sa * (q[0] - q[3]) + ca * (q[1] - q[4]) + self.r_bp * q[2] - self.r_bg * q[5] + e
    }

    /// The rigid rotation of the pair by `phi` \[rad\] of the pinion:
    /// theta_g = phi r_bp / r_bg, no translation.
    pub fn rigid_rotation(&self, phi: f64) -> [f64; 6] {
        [0.0, 0.0, phi, 0.0, 0.0, phi * self.r_bp / self.r_bg]
    }

    /// The static mesh force of the printed torque balance R_p k delta = T_p at `s` \[N\].
    pub fn static_force_printed(&self, s: f64) -> f64 {
        self.t_p / self.radii(s).0
    }

    /// The static mesh force through the base radius, T_p / r_bp \[N\].
    pub fn static_force_base(&self) -> f64 {
        self.t_p / self.r_bp
    }

    /// The rigid pair's inertia reduced to the pinion, I_p + I_g (r_bp/r_bg)^2 [kg m^2].
    pub fn j_eq(&self) -> f64 {
        self.i_p + self.i_g * (self.r_bp / self.r_bg).powi(2)
    }

    /// phi'' per metre of xi_s [rad/s^2/m]: R_g times the pinion's torque
    /// equation plus R_p times the gear's cancels k delta for any delta,
    /// leaving R_g I_p theta_p'' + R_p I_g theta_g'' = R_g T_p - R_p T_g;
    /// with T_g = T_p r_bg / r_bp (the balance at the pitch point),
    /// R = R(0) -+ xi_s and the rigid rotation theta_g = phi r_bp / r_bg,
    /// phi'' = -xi_s T_p (r_bp + r_bg) / (r_bp r_bg tan(a) J_eq).
    pub fn rigid_gain(&self) -> f64 {
        self.t_p * (self.r_bp + self.r_bg) / (self.r_bp * self.r_bg * self.alpha.tan() * self.j_eq())
    }

    /// The rigid rotation's speed [rad/s] after `t` \[s\] driven by the paper's
    /// xi_s of the random seed `seed` (the model's contact-position process: Gaussian samples
    /// every noise.dt, linear in between, integrated exactly).
    pub fn rigid_speed(&self, seed: u32, t: f64) -> f64 {
        let n = (t / self.noise_dt).round() as i64;
        let g = |k: i64| gaussian(seed, Source::Contact, k);
        let inner: f64 = (1..n).map(g).sum();
        let integral = self.noise_dt * (inner + 0.5 * (g(0) + g(n)));
        -self.rigid_gain() * self.sigma_s * integral
    }

    /// The root mean square over `seeds` of [`PaperPair::rigid_speed`] [rad/s].
    pub fn rigid_speed_rms(&self, seeds: std::ops::Range<u32>, t: f64) -> f64 {
        let n = seeds.len() as f64;
        (seeds.map(|s| self.rigid_speed(s, t).powi(2)).sum::<f64>() / n).sqrt()
    }

    /// The printed equations' stiffness matrix with mesh stiffness `k` [N/m]
    /// at `s` \[m\] with friction coefficient `mu` (its sign the sliding
    /// direction's): K = diag(supports) + k u v^T, v the gradient of the
    /// printed delta, u = v with the friction folded in ((1 - mu) in x,
    /// (1 + mu) in y).
    pub fn stiffness(&self, k: f64, s: f64, mu: f64) -> SMatrix<f64, 6, 6> {
        let (sa, ca) = self.alpha.sin_cos();
        let (r_p, r_g) = self.radii(s);
        let v = SVector::<f64, 6>::from([sa, ca, r_p, -sa, -ca, -r_g]);
        let u = SVector::<f64, 6>::from([sa * (1.0 - mu), ca * (1.0 + mu), r_p, -sa * (1.0 - mu), -ca * (1.0 + mu), -r_g]);
        let mut kk = u * v.transpose() * k;
        for (i, &j) in [0, 1, 3, 4].iter().enumerate() {
            kk[(j, j)] += self.k_sup[i];
        }
        kk
    }

    /// The diagonal of the mass matrix [kg, kg m^2].
    pub fn mass(&self) -> [f64; 6] {
        [self.m_p, self.m_p, self.i_p, self.m_g, self.m_g, self.i_g]
    }

    /// The highest natural angular frequency of M^-1 K [rad/s] (the largest
    /// modulus of sqrt(lambda) over the complex eigenvalues lambda).
    pub fn highest_mode(&self, k: f64, s: f64, mu: f64) -> f64 {
        let mass = self.mass();
        let kk = self.stiffness(k, s, mu);
        let a = SMatrix::<f64, 6, 6>::from_fn(|i, j| kk[(i, j)] / mass[i]);
        a.complex_eigenvalues().iter().map(|l| l.norm().sqrt()).fold(0.0, f64::max)
    }

    /// The mesh stiffness [N/m] and the contact position nearest the pitch
    /// point s \[m\] of the model `m` at the pinion's rigid rotation `theta_p` \[rad\]:
    /// the printed equations' one delta, k_m(t) and s_mu(t).
    pub fn mesh_at(m: &Model, theta_p: f64) -> (f64, f64) {
        let c = m.geo.contacts(theta_p);
        let pairs = &c.pairs[..c.n];
        let k = pairs.iter().map(|pc| m.k_pair.at(pc.s_t1)).sum();
        let s = pairs.iter().map(|pc| pc.s_t1 - m.geo.s_t1_pitch).fold(f64::INFINITY, |a, b| if b.abs() < a.abs() { b } else { a });
        (k, if s.is_finite() { s } else { 0.0 })
    }

    /// Largest amplitude over `t_end` \[s\] of the undamped printed equations,
    /// unforced, with k_m(t) and s_mu(t) of `m` ([`PaperPair::mesh_at`]) along
    /// the rigid rotation at `omega` [rad/s] and friction mu_0 as printed (no
    /// reversal: F_f = mu k delta with mu > 0), integrated by RK4 with step
    /// `h` \[s\] from a 1 um displacement of y_p, relative to that displacement.
    pub fn free_growth(&self, m: &Model, omega: f64, h: f64, t_end: f64, mu: f64, moving_s: bool) -> f64 {
        let mass = self.mass();
        let f = |t: f64, y: &SVector<f64, 12>| {
            let (k, s) = Self::mesh_at(m, omega * t);
            let kk = self.stiffness(k, if moving_s { s } else { 0.0 }, mu);
            let q = y.fixed_rows::<6>(0);
            let acc = kk * q;
            SVector::<f64, 12>::from_fn(|i, _| if i < 6 { y[i + 6] } else { -acc[i - 6] / mass[i - 6] })
        };
        let mut y = SVector::<f64, 12>::zeros();
        y[1] = 1e-6;
        let mut largest: f64 = 1e-6;
        let n = (t_end / h).round() as usize;
        for i in 0..n {
            let t = i as f64 * h;
            let k1 = f(t, &y);
            let k2 = f(t + 0.5 * h, &(y + k1 * (0.5 * h)));
            let k3 = f(t + 0.5 * h, &(y + k2 * (0.5 * h)));
            let k4 = f(t + h, &(y + k3 * h));
            y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            let amp = y.fixed_rows::<6>(0).amax();
            largest = largest.max(amp);
            if !amp.is_finite() || amp > 1.0 {
                return f64::INFINITY;
            }
        }
        largest / 1e-6
    }
}

/// |R(z)| of RK4 at z = i w h: |1 + z + z^2/2 + z^3/6 + z^4/24|.
pub fn rk4_gain(omega_h: f64) -> f64 {
    let x = omega_h;
    let re = 1.0 - x * x / 2.0 + x.powi(4) / 24.0;
    let im = x - x.powi(3) / 6.0;
    (re * re + im * im).sqrt()
}

/// The standard deviation of pinion.ay over the first `windows` \[s\] of one
/// run of `p` (after `t_discard` \[s\]), sampled every `dt` \[s\], mean over
/// `seeds`: with no damping it grows with the record length.
pub fn sigma_by_record_length(
    p: &Params,
    u: Inputs,
    seeds: std::ops::Range<u32>,
    t_discard: f64,
    windows: &[f64],
    dt: f64,
) -> Result<Vec<f64>, StudyError> {
    let model = Arc::new(Model::new(p)?);
    let t_end = windows.iter().cloned().fold(0.0, f64::max);
    let n = (t_end / dt).round() as usize;
    let mut out = vec![0.0; windows.len()];
    for seed in seeds.clone() {
        let mut sim = Simulation::new(model.clone(), seed, 0.0, u);
        sim.equilibrium()?;
        sim.advance_to(t_discard)?;
        let mut ay = Vec::with_capacity(n);
        for i in 1..=n {
            sim.advance_to(t_discard + i as f64 * dt)?;
            ay.push(sim.outputs().pinion.ay);
        }
        for (o, &w) in out.iter_mut().zip(windows) {
            *o += crate::signal::std_dev(&ay[..(w / dt).round() as usize]) / seeds.len() as f64;
        }
    }
    Ok(out)
}

/// Length of the free-vibration runs \[s\].
pub const FREE_RUN: f64 = 1.0;

/// Record lengths of the undamped run \[s\].
pub const RECORD_LENGTHS: [f64; 4] = [0.25, 0.5, 1.0, 2.0];

/// Realisations of the random-walk and record-length figures.
pub const WALK_SEEDS: std::ops::Range<u32> = 1..201;
pub const UNDAMPED_SEEDS: std::ops::Range<u32> = 1..5;

/// The pinion.ay standard deviations over [`RECORD_LENGTHS`] of case A's
/// settings (random TE only, c_L = 0) with the model's damping (first) and
/// with none (second), as the paper runs it.
pub fn damped_and_undamped(p: &Params, t_in: f64) -> Result<(Vec<f64>, Vec<f64>), StudyError> {
    let base = Params { te_random: true, friction_random: false, contact_random: false, c_load: 0.0, ..p.clone() };
    let undamped = Params { zeta_mesh: 0.0, zeta_bearing: 0.0, ..base.clone() };
    let u = crate::run::study_inputs(&base, t_in)?;
    let run = |q: &Params| sigma_by_record_length(q, u, UNDAMPED_SEEDS, 0.0, &RECORD_LENGTHS, 1e-5);
    Ok((run(&base)?, run(&undamped)?))
}

/// The readout of `gearpair info --paper-equations` (markdown list).
pub fn summary(p: &Params, t_in: f64) -> Result<String, StudyError> {
    use std::fmt::Write;
    let m = Model::new(p)?;
    let sp = PaperPair::new(&m, t_in);
    let mut w = String::new();
    let um = 1e6;
    let phi = 2.0 * std::f64::consts::PI / p.pinion.z as f64;
    let q = sp.rigid_rotation(phi);
    let (s0, s1) = sp.s_path;
    let _ = writeln!(
        w,
        "The paper's eq. (1) as printed, on the model's pair (supports and mesh stiffness the model's; docs/model.md section 10):"
    );
    let _ = writeln!(
        w,
        "- 1. delta under a rigid rotation by one mesh cycle (theta_p = 2 pi / z_p = {phi:.5} rad, theta_g = theta_p r_bp/r_bg): printed delta = {:.1} / {:.1} / {:.1} um at s = {:.2} / 0 / {:.2} mm (= s theta_p (1 + r_bp/r_bg)); with the base radii {:.1e} um. Static deflection T_p/(r_bp k_m) = {:.2} um.",
        sp.delta_printed(&q, s0, 0.0) * um,
        sp.delta_printed(&q, 0.0, 0.0) * um,
        sp.delta_printed(&q, s1, 0.0) * um,
        s0 * 1e3,
        s1 * 1e3,
        sp.delta_base(&q, 0.0) * um,
        sp.static_force_base() / sp.k_mean * um
    );
    let rms = |t: f64| sp.rigid_speed_rms(WALK_SEEDS, t);
    let _ = writeln!(
        w,
        "- 2. random walk of the rigid rotation: phi'' = -xi_s T_p (r_bp + r_bg) / (r_bp r_bg tan(a) J_eq) = -{:.4e} xi_s rad/s^2 per m; with sigma_s = {} mm every {} ms, the rms speed over {} realisations after 0.25 / 1 / 4 s is {:.3} / {:.3} / {:.3} rad/s (sqrt(T): x2 per x4 in T).",
        sp.rigid_gain(),
        sp.sigma_s * 1e3,
        sp.noise_dt * 1e3,
        WALK_SEEDS.len(),
        rms(0.25),
        rms(1.0),
        rms(4.0)
    );
    let _ = writeln!(
        w,
        "- 3. static mesh force: printed torque balance T_p / R_p = {:.1} kN at the pitch point ({:.1} .. {:.1} kN along the path); through the base radius T_p / r_bp = {:.1} kN (ratio 1/tan(a) = {:.3}).",
        sp.static_force_printed(0.0) / 1e3,
        sp.static_force_printed(s1) / 1e3,
        sp.static_force_printed(s0) / 1e3,
        sp.static_force_base() / 1e3,
        sp.static_force_printed(0.0) / sp.static_force_base()
    );
    let (damped, undamped) = damped_and_undamped(p, t_in)?;
    let list = |v: &[f64]| v.iter().map(|x| format!("{x:.1}")).collect::<Vec<_>>().join(" / ");
    let lengths = RECORD_LENGTHS.map(|t| format!("{t}")).join(" / ");
    let _ = writeln!(
        w,
        "- 4. no damping, no steady state: sigma of pinion.ay [m/s^2] over the first {lengths} s of case A's settings (mean of {} realisations): {} with the model's damping; {} with none.",
        UNDAMPED_SEEDS.len(),
        list(&damped),
        list(&undamped)
    );
    let w_mean = sp.highest_mode(sp.k_mean, 0.0, 0.0);
    let w_max = sp.highest_mode(sp.k_max, 0.0, 0.0);
    let w_worst = [s0, 0.0, s1].iter().flat_map(|&s| [-sp.mu0, 0.0, sp.mu0].map(|mu| sp.highest_mode(sp.k_max, s, mu))).fold(0.0, f64::max);
    let h = PAPER_STEP;
    let _ = writeln!(
        w,
        "- 5. the paper's step h = {} ms: highest mode of the printed equations {:.0} Hz at k_m = {:.4e} N/m (w h = {:.3}), {:.0} Hz at the largest stiffness {:.4e} N/m (w h = {:.3}, RK4 gain {:.4} per step), up to {:.0} Hz with friction and s along the path (w h = {:.3}); RK4 is stable for w h <= 2 sqrt(2) = {:.3}.",
        h * 1e3,
        w_mean / (2.0 * std::f64::consts::PI),
        sp.k_mean,
        w_mean * h,
        w_max / (2.0 * std::f64::consts::PI),
        sp.k_max,
        w_max * h,
        rk4_gain(w_max * h),
        w_worst / (2.0 * std::f64::consts::PI),
        w_worst * h,
        RK4_IMAGINARY_LIMIT
    );
    let _ = writeln!(w, "  Free vibration of the undamped printed equations from 1 um of y_p, k_m(t) along the rigid rotation at init.omega, largest amplitude over {FREE_RUN} s relative to the start, for h = {}:", list_ms(&FREE_STEPS));
    for (mu, moving, what) in [
        (0.0, false, "no friction, contact at the pitch point"),
        (sp.mu0, false, "mu_0 as printed (no reversal), contact at the pitch point"),
        (sp.mu0, true, "mu_0 as printed, contact s_mu(t) nearest the pitch point"),
    ] {
        let g = FREE_STEPS.map(|hh| growth_text(sp.free_growth(&m, p.omega0, hh, FREE_RUN, mu, moving)));
        let _ = writeln!(w, "  - {what}: {}", g.join(" / "));
    }
    Ok(w)
}

/// Steps of the free-vibration runs \[s\]: the paper's, and two that resolve the mesh mode.
pub const FREE_STEPS: [f64; 3] = [PAPER_STEP, 1e-5, 5e-6];

fn list_ms(h: &[f64]) -> String {
    h.iter().map(|x| format!("{} ms", x * 1e3)).collect::<Vec<_>>().join(" / ")
}

fn growth_text(g: f64) -> String {
    if g.is_finite() {
        format!("{g:.3}")
    } else {
        "diverged (beyond 1e6)".to_string()
    }
}
