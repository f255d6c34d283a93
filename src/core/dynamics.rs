//! Equations of motion of the 6-DOF bending-torsional spur pair (the paper's
//! eq. (1), corrected as listed in docs/model.md).
//!
//! Coordinates: x along the line of centres, y perpendicular to it, theta the
//! absolute rotation of each wheel, positive in its running direction (the
//! gear's therefore opposite in space to the pinion's). The line of action has
//! the direction n = (sin alpha_w, cos alpha_w); friction acts along
//! t = (cos alpha_w, -sin alpha_w), perpendicular to it.
//!
//! Per tooth pair i in mesh, with contact position s_i from the pitch point:
//! - delta_i = n.(u_p - u_g) + r_bp theta_p - r_bg theta_g + e(t) + e_pitch,i   \[m\]
//! - P_i = max(0, k_i delta_i + c_i d(delta_i)/dt) for delta_i > 0; back flank
//!   P_i = min(0, k_i (delta_i + j) + c_i d(delta_i)/dt) for delta_i < -j
//!   (backlash j); zero in between (contact loss)                              \[N\]
//! - with a tip relief (docs/model.md, section 2b; [`super::profile`]) the
//!   drive flank's delta_i is delta_i - C(s_i), its rate
//!   d(delta_i)/dt - C'(s_i) r_bp omega_p (Harris 1958)                       \[m\]
//! - sliding speed v_s,i = omega_p X_p,i - omega_g X_g,i - t.(v_p - v_g), arms
//!   X_p = r_bp tan(alpha_w) + s_i, X_g = r_bg tan(alpha_w) - s_i               [m/s]
//! - friction F_i = lambda_i mu |P_i|, lambda_i = v_s / sqrt(v_s^2 + v_reg^2)   \[N\]
//!   (Vaishya & Singh 2001; He, Gunda & Singh 2007)
//!
//! Forces on the pinion: -P_i n + F_i t, torque -P_i r_bp - F_i X_p,i; on the
//! gear the opposite forces and the torque +P_i r_bg + F_i X_g,i. With
//! `friction.direction` 2 or 3 (ablations of the paper's eq. (1)) the friction
//! force acts along n, or along the paper's printed (sin alpha, -cos alpha),
//! instead of t, with the same magnitude and arms.

use super::error::ParamError;
use super::excitation::{sin_cos_turns, NoiseCache, Realisation, SamplePos, Source};
use super::fault::Faults;
use super::geometry::{Geometry, PairContact, MAX_PAIRS};
pub use super::inputs::{InputRamp, Inputs};
use super::math::{self, floor_split};
use super::params::{DriveMode, FrictionDirection, Params};
use super::profile::{static_te_with, Profile, StaticTe, StaticTeError};
use super::stiffness::{mean_mesh_stiffness, PairTable};

/// Number of first-order states: 12 of the two wheels and the input-shaft
/// angle (speed-driven mode).
pub const N_STATE: usize = 13;
/// State vector [x_p, y_p, theta_p, x_g, y_g, theta_g, vx_p, vy_p, omega_p,
/// vx_g, vy_g, omega_g, theta_in] in m, rad, m/s, rad/s.
pub type State = [f64; N_STATE];

pub const XP: usize = 0;
pub const YP: usize = 1;
pub const TP: usize = 2;
pub const XG: usize = 3;
pub const YG: usize = 4;
pub const TG: usize = 5;
pub const VXP: usize = 6;
pub const VYP: usize = 7;
pub const WP: usize = 8;
pub const VXG: usize = 9;
pub const VYG: usize = 10;
pub const WG: usize = 11;
pub const TIN: usize = 12;

impl InputRamp {
    /// Constant inputs.
    pub fn constant(u: Inputs) -> InputRamp {
        InputRamp { t_ref: 0.0, u, du: Inputs::default() }
    }

    #[inline(always)]
    pub fn at(&self, t: f64) -> Inputs {
        let dt = t - self.t_ref;
        Inputs {
            t_in: self.u.t_in + self.du.t_in * dt,
            t_load: self.u.t_load + self.du.t_load * dt,
            omega_in: self.u.omega_in + self.du.omega_in * dt,
        }
    }
}

/// Everything the right-hand side computes besides the derivatives.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct MeshState {
    /// Pairs in mesh.
    pub n_pairs: usize,
    /// Total normal force sum P_i \[N\] (negative on the back flank).
    pub force: f64,
    /// Total friction force sum F_i \[N\].
    pub friction: f64,
    /// Mesh stiffness sum k_i [N/m].
    pub stiffness: f64,
    /// Dynamic transmission error n.(u_p - u_g) + r_bp theta_p - r_bg theta_g \[m\].
    pub dte: f64,
    /// Its rate d(dte)/dt = n.(v_p - v_g) + r_bp omega_p - r_bg omega_g [m/s].
    pub dte_rate: f64,
    /// Transmission error e(t) (harmonic + random, without pitch deviations) \[m\].
    pub te: f64,
    /// Friction coefficient mu(t) [-].
    pub mu: f64,
    /// Contact position s of the pair nearest the pitch point \[m\].
    pub s: f64,
    /// Contact state: 1 drive flank, 0 contact lost, -1 back flank.
    pub contact: i32,
    /// Torque on the pinion from the drive (T_in or the shaft) [N m].
    pub drive_torque: f64,
    /// Support forces on the pinion and gear \[N\]: (x_p, y_p, x_g, y_g).
    pub bearing: [f64; 4],
}

/// A smooth piece of the right-hand side: which pairs are in mesh, counted
/// from mesh cycle `cycle` (the roll distance r_bp theta_p lies in
/// [cycle p_b, (cycle + 1) p_b)), and which sample interval the random
/// processes are on. The pair stiffness jumps where a pair enters or leaves
/// contact and the random processes have kinks at their samples; between
/// those instants the right-hand side is smooth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub cycle: i64,
    pub cycles: f64,
    pub n_pairs: usize,
    pub sample: i64,
    pub sample_f: f64,
}

/// The model: parameters and everything precomputed from them. Immutable
/// once built; shared by every run with the same parameters, whatever their
/// seed (the seed and what it draws are a [`Realisation`]).
#[derive(Clone, Debug)]
pub struct Model {
    pub params: Params,
    pub geo: Geometry,
    pub k_pair: PairTable,
    /// Profile modification: the separation of a pair along the line of action.
    pub profile: Profile,
    /// Tooth faults: the pair stiffness of the pairs with a faulty tooth.
    pub faults: Faults,
    /// Mean mesh stiffness k_m [N/m].
    pub k_mean: f64,
    /// Equivalent torsional mass m_e = I_p I_g / (I_p r_bg^2 + I_g r_bp^2) \[kg\].
    pub m_e: f64,
    /// Mesh damping per unit pair stiffness c_i / k_i = c_m / k_m \[s\].
    pub beta_mesh: f64,
    /// Support damping [N s/m]: (x_p, y_p, x_g, y_g).
    pub c_bearing: [f64; 4],
    // Constants of the right-hand side (the batched one in super::batch reads them too).
    pub(super) n: [f64; 2],
    /// Unit vector of the friction force on the pinion, (x, y) (`friction.direction`).
    pub(super) friction_d: [f64; 2],
    pub(super) r_bp: f64,
    pub(super) r_bg: f64,
    pub(super) arm_p0: f64,
    pub(super) arm_g0: f64,
    pub(super) inv_mp: f64,
    pub(super) inv_mg: f64,
    pub(super) inv_ip: f64,
    pub(super) inv_ig: f64,
    pub(super) inv_noise_dt: f64,
    pub(super) zp: f64,
    /// 1 / p_b [1/m].
    pub(super) inv_p_b: f64,
    /// Phase of the TE harmonic in turns phi / (2 pi) [-].
    pub(super) phi_turns: f64,
    /// Mesh phase where the oldest pair leaves contact, g_alpha mod p_b \[m\].
    pub(super) psi_exit: f64,
    /// Gear speed at the operating point init.omega z_p / z_g [rad/s].
    pub(super) omega_g0: f64,
    /// Random contact position uses the random TE (te.random and contact.random).
    pub(super) s_from_te: bool,
}

impl Model {
    /// Builds the geometry and the stiffness table and checks the parameters.
    pub fn new(p: &Params) -> Result<Model, ParamError> {
        let geo = Geometry::new(p)?;
        let k_pair = PairTable::new(&geo, p);
        let profile = Profile::new(&geo, p)?;
        let faults = Faults::new(&geo, p)?;
        let k_mean = mean_mesh_stiffness(&geo, &k_pair);
        let (r_bp, r_bg) = (geo.pinion.r_b, geo.gear.r_b);
        let (ip, ig) = (p.pinion.inertia, p.gear.inertia);
        let m_e = ip * ig / (ip * r_bg * r_bg + ig * r_bp * r_bp);
        let c_m = 2.0 * p.zeta_mesh * (k_mean * m_e).sqrt();
        let cb = |k: f64, m: f64| 2.0 * p.zeta_bearing * (k * m).sqrt();
        let (sa, ca) = math::sin_cos(geo.alpha_w);
        Ok(Model {
            params: p.clone(),
            k_pair,
            profile,
            faults,
            k_mean,
            m_e,
            beta_mesh: c_m / k_mean,
            c_bearing: [
                cb(p.pinion.k_x, p.pinion.mass),
                cb(p.pinion.k_y, p.pinion.mass),
                cb(p.gear.k_x, p.gear.mass),
                cb(p.gear.k_y, p.gear.mass),
            ],
            n: [sa, ca],
            friction_d: match p.friction_direction {
                FrictionDirection::Tangent => [ca, -sa],
                FrictionDirection::LineOfAction => [sa, ca],
                FrictionDirection::AsPrinted => [sa, -ca],
            },
            r_bp,
            r_bg,
            arm_p0: r_bp * math::tan(geo.alpha_w),
            arm_g0: r_bg * math::tan(geo.alpha_w),
            inv_mp: 1.0 / p.pinion.mass,
            inv_mg: 1.0 / p.gear.mass,
            inv_ip: 1.0 / ip,
            inv_ig: 1.0 / ig,
            inv_noise_dt: 1.0 / p.noise_dt,
            zp: p.pinion.z as f64,
            inv_p_b: 1.0 / geo.p_b,
            phi_turns: p.te_phase / std::f64::consts::TAU,
            omega_g0: p.omega0 * p.pinion.z as f64 / p.gear.z as f64,
            psi_exit: geo.g_alpha - (geo.g_alpha / geo.p_b).floor() * geo.p_b,
            s_from_te: p.te_random && p.contact_random,
            geo,
        })
    }

    /// Dynamic transmission error n.(u_p - u_g) + r_bp theta_p - r_bg theta_g \[m\].
    #[inline(always)]
    pub fn dte(&self, y: &State) -> f64 {
        let [sa, ca] = self.n;
        sa * (y[XP] - y[XG]) + ca * (y[YP] - y[YG]) + self.r_bp * y[TP] - self.r_bg * y[TG]
    }

    /// 1 / p_b [1/m].
    #[inline(always)]
    pub fn inv_p_b(&self) -> f64 {
        self.inv_p_b
    }

    /// Mesh phase psi at which the oldest pair leaves contact, g_alpha mod p_b \[m\].
    #[inline(always)]
    pub fn psi_exit(&self) -> f64 {
        self.psi_exit
    }

    /// 1 / noise.dt [1/s].
    #[inline(always)]
    pub fn inv_noise_dt(&self) -> f64 {
        self.inv_noise_dt
    }

    /// Mesh damping coefficient c_m = 2 zeta sqrt(k_m m_e) [N s/m].
    pub fn c_mesh(&self) -> f64 {
        self.beta_mesh * self.k_mean
    }

    /// Mesh frequency z_p omega_p / (2 pi) \[Hz\] at pinion speed omega_p [rad/s].
    pub fn mesh_frequency(&self, omega_p: f64) -> f64 {
        self.zp * omega_p / (2.0 * std::f64::consts::PI)
    }

    /// The smooth piece of the right-hand side that holds at time t \[s\] and
    /// pinion angle theta_p \[rad\]: the pairs in mesh and the noise segment.
    #[inline(always)]
    pub fn frame_at(&self, t: f64, theta_p: f64) -> Frame {
        let (cycles, cycle) = floor_split(self.r_bp * theta_p * self.inv_p_b);
        let c = self.geo.contacts_in(theta_p, cycles, cycle, usize::MAX, false);
        let (sample_f, sample) = floor_split(t * self.inv_noise_dt);
        Frame { cycle, cycles, n_pairs: c.n, sample, sample_f }
    }

    /// Right-hand side dy/dt at time t \[s\] for the realisation `r`.
    /// `noise` is a cache (see [`NoiseCache`]); it never changes the result.
    #[inline(always)]
    pub fn rhs(&self, r: &Realisation, t: f64, y: &State, u: &Inputs, noise: &mut NoiseCache) -> (State, MeshState) {
        let frame = self.frame_at(t, y[TP]);
        crate::with_path!(self, D => self.rhs_in::<D>(r, t, y, u, noise, &frame))
    }

    /// Right-hand side on the smooth piece `frame`: the pairs of `frame` stay
    /// in mesh and the random processes stay on `frame`'s segment, continued
    /// linearly. Equal to [`Model::rhs`] wherever `frame` is the frame of
    /// (t, theta_p); a step that ends exactly at a contact change or a noise
    /// sample uses it so that all its stages see one smooth function.
    #[inline(always)]
    pub fn rhs_in<const GENERAL: bool>(
        &self,
        r: &Realisation,
        t: f64,
        y: &State,
        u: &Inputs,
        noise: &mut NoiseCache,
        frame: &Frame,
    ) -> (State, MeshState) {
        let p = &self.params;
        let [sa, ca] = self.n;
        let pitch = !r.pitch_p.is_empty();
        // Pairs in mesh and the mesh phase psi (in [0, p_b) on the frame's own
        // angles); the tooth indices where pitch deviations or faults need them.
        // Tooth faults only on the general path: the common path's loop is
        // that of a model without them.
        let faults = GENERAL && self.faults.on;
        let contacts = self.geo.contacts_in(y[TP], frame.cycles, frame.cycle, frame.n_pairs, pitch || faults);
        // Excitation. The harmonic's phase z_p theta_p + phi in turns is
        // psi / p_b + phi / (2 pi) (z_p p_b = 2 pi r_bp), so no libm call.
        let (sin_ph, cos_ph) = sin_cos_turns(contacts.psi * self.inv_p_b + self.phi_turns);
        // Every random process has the same sample times: t/dt split once.
        let tau = SamplePos { index: frame.sample, frac: t * self.inv_noise_dt - frame.sample_f };
        let mut e = p.te_mean + p.te_amplitude * sin_ph;
        let mut de = p.te_amplitude * cos_ph * self.zp * y[WP];
        let mut xi_e = 0.0;
        if p.te_random {
            let (g, dg) = noise.te.eval_at(r.seed, Source::Te, tau);
            xi_e = p.te_sigma * g;
            e += xi_e;
            de += p.te_sigma * dg * self.inv_noise_dt;
        }
        let mu =
            if p.friction_random { (p.mu0 + p.mu_sigma * noise.friction.eval_at(r.seed, Source::Friction, tau).0).max(0.0) } else { p.mu0 };
        let mut xi_s = 0.0;
        if p.contact_random {
            xi_s = p.contact_sigma * noise.contact.eval_at(r.seed, Source::Contact, tau).0;
            if self.s_from_te {
                xi_s += xi_e;
            }
        }
        // Kinematics along the line of action and the friction direction.
        let dte = self.dte(y);
        let d_dte = sa * (y[VXP] - y[VXG]) + ca * (y[VYP] - y[VYG]) + self.r_bp * y[WP] - self.r_bg * y[WG];
        let vt_rel = ca * (y[VXP] - y[VXG]) - sa * (y[VYP] - y[VYG]);
        let mut ms = MeshState { n_pairs: contacts.n, te: e, mu, dte, dte_rate: d_dte, ..MeshState::default() };
        let (mut p_sum, mut f_sum, mut tq_p, mut tq_g) = (0.0, 0.0, 0.0, 0.0);
        let mut s_near = f64::INFINITY;
        let mut any_drive = false;
        let mut any_back = false;
        let v2 = p.v_reg * p.v_reg;
        let d_delta = d_dte + de;
        for pc in &contacts.pairs[..contacts.n.min(MAX_PAIRS)] {
            let k = if faults { self.faults.pair_stiffness(&self.k_pair, pc) } else { self.k_pair.at_clamped(pc.s_t1) };
            let mut delta = dte + e;
            if pitch {
                delta += r.pitch_p[pc.tooth_p as usize] + r.pitch_g[pc.tooth_g as usize];
            }
            let c = self.beta_mesh * k;
            // Drive flank: a profile modification separates the pair by
            // C(s), which moves with the contact at ds/dt = r_bp omega_p.
            let (mut delta_d, mut d_delta_d) = (delta, d_delta);
            if self.profile.on {
                let (sep, slope) = self.profile.separation(pc.s_t1);
                delta_d -= sep;
                d_delta_d -= slope * self.r_bp * y[WP];
            }
            let mut force = 0.0;
            if delta_d > 0.0 {
                force = (k * delta_d + c * d_delta_d).max(0.0);
                any_drive |= force > 0.0;
            } else if delta < -p.backlash {
                force = (k * (delta + p.backlash) + c * d_delta).min(0.0);
                any_back |= force < 0.0;
            }
            let s = pc.s_t1 - self.geo.s_t1_pitch + xi_s;
            if s.abs() < s_near.abs() {
                s_near = s;
            }
            let x_p = self.arm_p0 + s;
            let x_g = self.arm_g0 - s;
            let v_s = y[WP] * x_p - y[WG] * x_g - vt_rel;
            let lambda = v_s / (v_s * v_s + v2).sqrt();
            let fric = lambda * mu * force.abs();
            p_sum += force;
            f_sum += fric;
            tq_p += -force * self.r_bp - fric * x_p;
            tq_g += force * self.r_bg + fric * x_g;
            ms.stiffness += k;
        }
        ms.force = p_sum;
        ms.friction = f_sum;
        ms.s = if s_near.is_finite() { s_near } else { 0.0 };
        ms.contact = if any_drive {
            1
        } else if any_back {
            -1
        } else {
            0
        };
        // Mesh forces on the pinion: -P n + F d (the gear gets the opposite),
        // d the friction direction's unit vector: t = (ca, -sa) unless GENERAL.
        let (fx, fy) = if GENERAL {
            let [dx, dy] = self.friction_d;
            (-p_sum * sa + f_sum * dx, -p_sum * ca + f_sum * dy)
        } else {
            (-p_sum * sa + f_sum * ca, -p_sum * ca - f_sum * sa)
        };
        let cbr = &self.c_bearing;
        let b_xp = -p.pinion.k_x * y[XP] - cbr[0] * y[VXP];
        let b_yp = -p.pinion.k_y * y[YP] - cbr[1] * y[VYP];
        let b_xg = -p.gear.k_x * y[XG] - cbr[2] * y[VXG];
        let b_yg = -p.gear.k_y * y[YG] - cbr[3] * y[VYG];
        ms.bearing = [b_xp, b_yp, b_xg, b_yg];
        let (drive, d_tin) = match p.drive_mode {
            DriveMode::Torque => (u.t_in, 0.0),
            DriveMode::Speed => (p.k_shaft * (y[TIN] - y[TP]) + p.c_shaft * (u.omega_in - y[WP]), u.omega_in),
        };
        ms.drive_torque = drive;
        let dy = [
            y[VXP],
            y[VYP],
            y[WP],
            y[VXG],
            y[VYG],
            y[WG],
            (fx + b_xp) * self.inv_mp,
            (fy + b_yp) * self.inv_mp,
            (drive + tq_p) * self.inv_ip,
            (-fx + b_xg) * self.inv_mg,
            (-fy + b_yg) * self.inv_mg,
            (tq_g - u.t_load - p.c_load * (y[WG] - self.omega_g0)) * self.inv_ig,
            d_tin,
        ];
        (dy, ms)
    }
}

/// The system linearised about the mean mesh stiffness k_m, in the six
/// coordinates q = [x_p, y_p, theta_p, x_g, y_g, theta_g]:
/// M q'' + C q' + K q = 0 with K = diag(k_bearing) + k_m v v^T,
/// C = diag(c_bearing) + c_m v v^T and v = [sin a, cos a, r_bp, -sin a, -cos a, -r_bg]
/// (the DTE's gradient). M = diag(m_p, m_p, I_p, m_g, m_g, I_g).
#[derive(Clone, Debug, PartialEq)]
pub struct Linearised {
    /// Masses and inertias (the diagonal of M) [kg, kg m^2].
    pub mass: [f64; 6],
    pub k: nalgebra::SMatrix<f64, 6, 6>,
    pub c: nalgebra::SMatrix<f64, 6, 6>,
}

impl Model {
    /// The linearised system (see [`Linearised`]).
    pub fn linearised(&self) -> Linearised {
        use nalgebra::SVector;
        let p = &self.params;
        let [sa, ca] = self.n;
        let v = SVector::<f64, 6>::from([sa, ca, self.r_bp, -sa, -ca, -self.r_bg]);
        let mass = [p.pinion.mass, p.pinion.mass, p.pinion.inertia, p.gear.mass, p.gear.mass, p.gear.inertia];
        let kb = [p.pinion.k_x, p.pinion.k_y, 0.0, p.gear.k_x, p.gear.k_y, 0.0];
        let cb = [self.c_bearing[0], self.c_bearing[1], 0.0, self.c_bearing[2], self.c_bearing[3], 0.0];
        let vv = v * v.transpose();
        let mut k = vv * self.k_mean;
        let mut c = vv * self.c_mesh();
        for i in 0..6 {
            k[(i, i)] += kb[i];
            c[(i, i)] += cb[i];
        }
        Linearised { mass, k, c }
    }

    /// Natural frequencies \[Hz\] of the undamped linearised system (6 DOF,
    /// ascending; the first is the rigid rotation, 0).
    pub fn natural_frequencies(&self) -> [f64; 6] {
        use nalgebra::SMatrix;
        let Linearised { mass, k, .. } = self.linearised();
        // Mass-normalised: M^-1/2 K M^-1/2.
        let a = SMatrix::<f64, 6, 6>::from_fn(|i, j| k[(i, j)] / (mass[i] * mass[j]).sqrt());
        let eig = a.symmetric_eigen();
        let mut f = [0.0; 6];
        for (fi, l) in f.iter_mut().zip(eig.eigenvalues.iter()) {
            *fi = l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI);
        }
        f.sort_by(|a, b| a.total_cmp(b));
        f
    }

    /// Slowest decay of the free vibration of the damped linearised system:
    /// (the smallest decay rate -Re(lambda) over the vibrating modes [1/s],
    /// the damped frequency of that mode \[Hz\]); the rigid rotation
    /// (lambda = 0) is left out.
    pub fn slowest_decay(&self) -> (f64, f64) {
        use nalgebra::SMatrix;
        let Linearised { mass, k, c } = self.linearised();
        let mut a = SMatrix::<f64, 12, 12>::zeros();
        for i in 0..6 {
            a[(i, 6 + i)] = 1.0;
            for j in 0..6 {
                a[(6 + i, j)] = -k[(i, j)] / mass[i];
                a[(6 + i, 6 + j)] = -c[(i, j)] / mass[i];
            }
        }
        let eig = a.complex_eigenvalues();
        let scale = eig.iter().map(|l| l.norm()).fold(0.0, f64::max);
        let mut best = (f64::INFINITY, 0.0);
        for l in eig.iter() {
            if l.norm() < 1e-6 * scale {
                continue;
            }
            let rate = -l.re;
            if rate < best.0 {
                best = (rate, l.im.abs() / (2.0 * std::f64::consts::PI));
            }
        }
        best
    }

    /// Time for the start-up transient to decay to 1e-3 of its initial
    /// amplitude, ln(1000) / (slowest decay rate) \[s\].
    pub fn settling_time(&self) -> f64 {
        math::ln(1000.0) / self.slowest_decay().0
    }
}

impl Model {
    /// True when the right-hand side runs its general path (see
    /// [`crate::with_path`]): a friction direction other than the tangent,
    /// or a tooth fault.
    #[inline(always)]
    pub fn general_path(&self) -> bool {
        self.params.friction_direction != FrictionDirection::Tangent || self.faults.on
    }

    /// Stiffness [N/m] of the pair `pc` in mesh, with its teeth's faults
    /// (see [`super::fault`]), holding the end values beyond the path of
    /// contact: the k_i of the right-hand side.
    pub fn pair_stiffness(&self, pc: &PairContact) -> f64 {
        if self.faults.on {
            self.faults.pair_stiffness(&self.k_pair, pc)
        } else {
            self.k_pair.at_clamped(pc.s_t1)
        }
    }

    /// Mesh stiffness sum_i k_i [N/m] at mesh phase `psi` in [0, p_b) \[m\] of
    /// mesh cycle `cycle` (the roll distance r_bp theta_p is
    /// cycle p_b + psi), with the faults of the teeth in mesh: a function of
    /// the phase and the cycle's whole number, so a fault of the pinion
    /// repeats exactly every z_p cycles, one of the gear every z_g.
    pub fn mesh_stiffness_at(&self, psi: f64, cycle: i64) -> f64 {
        let c = self.geo.contacts_at(psi, cycle, usize::MAX, true);
        c.pairs[..c.n].iter().map(|pc| self.pair_stiffness(pc)).sum()
    }

    /// Loaded static transmission error of this model's pair at drive torque
    /// `t_in` [N m], at `n` positions over one mesh cycle (see [`super::profile::static_te`]),
    /// the first: mesh cycle 0, where pinion tooth 0 and gear tooth 0 enter contact.
    pub fn static_te(&self, t_in: f64, n: usize) -> Result<StaticTe, StaticTeError> {
        self.static_te_at(t_in, n, 0)
    }

    /// [`Model::static_te`] over mesh cycle `cycle`: with tooth faults the
    /// static TE depends on which teeth are in mesh (pinion tooth cycle mod
    /// z_p and gear tooth cycle mod z_g enter at its start).
    pub fn static_te_at(&self, t_in: f64, n: usize, cycle: i64) -> Result<StaticTe, StaticTeError> {
        static_te_with(&self.geo, &self.profile, t_in, n, cycle, |pc| self.pair_stiffness(pc))
    }
}
