//! Classical RK4 on a fixed grid, the static equilibrium that starts a run,
//! and the outputs of the current state.
//!
//! A run integrates in the time since its start, tau: the grid points are
//! tau_k = k h, and every time-dependent input (the random processes'
//! samples, the input ramps) is a function of tau. The absolute start time
//! t0 is kept for reporting only. So a run is bitwise the same whatever its
//! start time, and no precision is lost when t0 is large.
//!
//! Advancing to tau_end takes the whole grid steps up to tau_end; if tau_end
//! lies between two grid points the state reported at tau_end is one
//! partial RK4 step from the last grid point, computed on a copy. A tau_end
//! within [`GRID_TOL`] h of a grid point is that grid point. The grid
//! trajectory itself never takes a partial step, so it is bitwise the same
//! whatever the communication points are.

use super::dynamics::*;
use super::error::{Num, ParamError, SimError};
use super::excitation::{NoiseCache, Realisation};
use super::params::{DriveMode, Params};
use nalgebra::{SMatrix, SVector};
use std::sync::Arc;

/// One classical RK4 step of size `h` from (t, y) on the smooth piece
/// `frame` of the right-hand side (Kutta 1901).
#[inline(always)]
#[allow(clippy::too_many_arguments)] // the hot path: every argument is a register, not a struct to unpack
pub fn rk4_frozen<const GENERAL: bool>(
    m: &Model,
    r: &Realisation,
    t: f64,
    y: &State,
    h: f64,
    u: &InputRamp,
    noise: &mut NoiseCache,
    frame: &Frame,
) -> State {
    let f = |t: f64, y: &State, noise: &mut NoiseCache| m.rhs_in::<GENERAL>(r, t, y, &u.at(t), noise, frame).0;
    let k1 = f(t, y, noise);
    let mut yt = [0.0; N_STATE];
    for i in 0..N_STATE {
        yt[i] = y[i] + 0.5 * h * k1[i];
    }
    let k2 = f(t + 0.5 * h, &yt, noise);
    for i in 0..N_STATE {
        yt[i] = y[i] + 0.5 * h * k2[i];
    }
    let k3 = f(t + 0.5 * h, &yt, noise);
    for i in 0..N_STATE {
        yt[i] = y[i] + h * k3[i];
    }
    let k4 = f(t + h, &yt, noise);
    let mut out = [0.0; N_STATE];
    for i in 0..N_STATE {
        out[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
    out
}

/// Classical RK4 is stable for the undamped oscillator y'' = -omega^2 y
/// while omega h <= 2 sqrt(2): its stability region meets the imaginary
/// axis at +-2 sqrt(2) (Hairer & Wanner, Solving ODEs II, IV.2).
pub const RK4_STABILITY_LIMIT: f64 = 2.0 * std::f64::consts::SQRT_2;

impl Model {
    /// RK4's linear stability limit [`RK4_STABILITY_LIMIT`] / omega_max at
    /// the highest undamped natural frequency of the linearised model \[s\].
    pub fn rk4_step_limit(&self) -> f64 {
        RK4_STABILITY_LIMIT / (2.0 * std::f64::consts::PI * self.natural_frequencies()[5])
    }
}

/// Most sub-steps one step is split into (contact changes and noise samples
/// inside it); beyond that the rest of the step is taken whole.
pub(super) const MAX_SUBSTEPS: usize = 16;

/// One RK4 step of size `h` from (t, y) that is split where the right-hand
/// side is not smooth: where a pair enters or leaves contact (the pair
/// stiffness jumps) and at the samples of the random processes (their slopes
/// jump). The instants of contact change are predicted from the roll speed
/// r_bp omega_p at the start of each piece (their error, O(h^2 alpha_p / omega_p),
/// is a few 1e-12 s at 1 us steps); every piece is one RK4 step on one smooth
/// piece of the right-hand side, its frame taken at the piece's midpoint. So
/// the step keeps RK4's order through the stiffness jumps that otherwise
/// drop a fixed-step RK4 to first order.
#[inline(always)]
pub fn rk4_step<const GENERAL: bool>(
    m: &Model,
    r: &Realisation,
    t: f64,
    y: &State,
    h: f64,
    u: &InputRamp,
    noise: &mut NoiseCache,
) -> State {
    let eps = 1e-9 * h;
    let (mut t_a, mut y_a, mut left) = (t, *y, h);
    for _ in 0..MAX_SUBSTEPS {
        let tau = next_break(m, t_a, &y_a, eps).min(left);
        let piece = if left - tau <= eps { left } else { tau };
        let mid = 0.5 * piece;
        let frame = m.frame_at(t_a + mid, y_a[TP] + y_a[WP] * mid);
        y_a = rk4_frozen::<GENERAL>(m, r, t_a, &y_a, piece, u, noise, &frame);
        if piece == left {
            return y_a;
        }
        t_a += piece;
        left -= piece;
    }
    let mid = 0.5 * left;
    let frame = m.frame_at(t_a + mid, y_a[TP] + y_a[WP] * mid);
    rk4_frozen::<GENERAL>(m, r, t_a, &y_a, left, u, noise, &frame)
}

/// [`rk4_step`] on the model's path (see [`crate::with_path`]).
pub fn rk4_step_of(m: &Model, r: &Realisation, t: f64, y: &State, h: f64, u: &InputRamp, noise: &mut NoiseCache) -> State {
    crate::with_path!(m, D => rk4_step::<D>(m, r, t, y, h, u, noise))
}

/// Time from t to the next instant after t + eps where the right-hand side
/// is not smooth: the next noise sample, or the next entry (psi = 0) or exit
/// (psi = g_alpha mod p_b) of a pair at the current roll speed \[s\].
#[inline(always)]
fn next_break(m: &Model, t: f64, y: &State, eps: f64) -> f64 {
    next_break_at(m, t, y[TP], y[WP], eps)
}

/// [`next_break`] from the pinion angle theta_p \[rad\] and speed omega_p
/// [rad/s], the only components of the state it reads.
#[inline(always)]
pub(super) fn next_break_at(m: &Model, t: f64, theta_p: f64, omega_p: f64, eps: f64) -> f64 {
    let dt_noise = m.params.noise_dt;
    let (i_f, _) = super::math::floor_split((t + eps) * m.inv_noise_dt());
    let mut tau = (i_f + 1.0) * dt_noise - t;
    let v = m.geo.pinion.r_b * omega_p; // roll speed [m/s]
    if v.is_finite() && v.abs() > 0.0 {
        let p_b = m.geo.p_b;
        // Roll distance a little ahead (behind) in the direction of motion, so
        // that a boundary reached at the end of the previous piece is passed.
        let u = m.geo.pinion.r_b * theta_p + eps * v;
        let (cyc, _) = super::math::floor_split(u * m.inv_p_b());
        let psi = u - cyc * p_b;
        let exit = m.psi_exit();
        let d = if v > 0.0 {
            if psi < exit {
                exit - psi
            } else {
                p_b - psi
            }
        } else if psi > exit {
            psi - exit
        } else {
            psi
        };
        tau = tau.min(d / v.abs() + eps);
    }
    tau
}

/// A time within this fraction of the step h of a grid point is that grid
/// point ([`Simulation::advance_to`]; the FMU's communication points).
pub const GRID_TOL: f64 = 0.01;

/// Grid steps between two checks for divergence within one advance.
pub const CHECK_EVERY: u64 = 4096;

/// Most grid steps one advance may take: 100 s of simulated time at the
/// default step of 10 us, about 2 s of computing on one core. A longer
/// advance is refused before any work is done.
pub const MAX_STEPS_PER_ADVANCE: u64 = 10_000_000;

/// The whole dynamic state of a run: plain data, copied to save and restore.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimState {
    /// Absolute time of the start of the run \[s\], for reporting only.
    pub t0: f64,
    /// Grid index of `y`: the grid point tau_k = k h.
    pub k: u64,
    /// State at the grid point k h.
    pub y: State,
    /// Current time since the start tau \[s\]: k h, or between k h and (k + 1) h.
    pub t: f64,
    /// State at `t`.
    pub y_now: State,
    /// Inputs, as functions of the time since the start.
    pub inputs: InputRamp,
}

/// Outputs of one wheel.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WheelOut {
    /// Rotation \[rad\].
    pub theta: f64,
    /// Speed [rad/s].
    pub omega: f64,
    /// Angular acceleration [rad/s^2].
    pub alpha: f64,
    /// Displacements \[m\].
    pub x: f64,
    pub y: f64,
    /// Velocities [m/s].
    pub vx: f64,
    pub vy: f64,
    /// Accelerations [m/s^2].
    pub ax: f64,
    pub ay: f64,
    /// Support forces on the wheel \[N\].
    pub fbx: f64,
    pub fby: f64,
}

/// Outputs at the current time.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Outputs {
    pub t: f64,
    pub pinion: WheelOut,
    pub gear: WheelOut,
    pub mesh: MeshState,
    /// Dynamic factor: total normal force over the static one, drive torque / r_bp [-].
    pub kv: f64,
    /// Mesh frequency z_p omega_p / (2 pi) \[Hz\].
    pub f_mesh: f64,
}

impl WheelOut {
    fn is_finite(&self) -> bool {
        [self.theta, self.omega, self.alpha, self.x, self.y, self.vx, self.vy, self.ax, self.ay, self.fbx, self.fby]
            .iter()
            .all(|v| v.is_finite())
    }
}

impl Outputs {
    /// Whether every output is finite.
    pub fn is_finite(&self) -> bool {
        let m = &self.mesh;
        self.pinion.is_finite()
            && self.gear.is_finite()
            && [m.force, m.friction, m.stiffness, m.dte, m.dte_rate, m.te, m.mu, m.s, m.drive_torque, self.kv, self.f_mesh]
                .iter()
                .all(|v| v.is_finite())
    }
}

/// Outputs at (t, y).
pub fn outputs_of(m: &Model, r: &Realisation, t: f64, y: &State, u: &InputRamp) -> Outputs {
    outputs_with(m, r, t, y, u, &mut NoiseCache::default())
}

/// [`outputs_of`] with a noise cache (a warm one saves the six Gaussian
/// samples a fresh cache draws; it never changes the result).
fn outputs_with(m: &Model, r: &Realisation, t: f64, y: &State, u: &InputRamp, noise: &mut NoiseCache) -> Outputs {
    let (dy, mesh) = m.rhs(r, t, y, &u.at(t), noise);
    let wheel = |o: usize, fb: (f64, f64)| WheelOut {
        theta: y[o + 2],
        omega: y[o + 8],
        alpha: dy[o + 8],
        x: y[o],
        y: y[o + 1],
        vx: y[o + 6],
        vy: y[o + 7],
        ax: dy[o + 6],
        ay: dy[o + 7],
        fbx: fb.0,
        fby: fb.1,
    };
    let f_static = mesh.drive_torque / m.geo.pinion.r_b;
    Outputs {
        t,
        pinion: wheel(0, (mesh.bearing[0], mesh.bearing[1])),
        gear: wheel(3, (mesh.bearing[2], mesh.bearing[3])),
        kv: if f_static.abs() > 0.0 { mesh.force / f_static } else { 0.0 },
        f_mesh: m.mesh_frequency(y[WP]),
        mesh,
    }
}

/// Moves the first guess `y` of [`static_equilibrium`] into drive-flank
/// contact with about the force `p0` \[N\] where it is out of contact: at light
/// loads the TE (and the mesh damping's response to its rate) exceeds the
/// static deflection, the guess dte = p0/k_m then opens the mesh, and Newton
/// finds no gradient there. The DTE grows (theta_g falls) until the mesh
/// pushes, then moves to p0 along the mesh stiffness. A guess in contact is
/// left as it is, so results that converged from it stay bitwise the same.
fn start_in_contact(m: &Model, r: &Realisation, t: f64, inp: &Inputs, p0: f64, y: &mut State) {
    let mesh = |y: &State| m.rhs(r, t, y, inp, &mut NoiseCache::default()).1;
    let mut ms = mesh(y);
    if ms.force > 0.0 {
        return;
    }
    let mut d = p0 / m.k_mean;
    for _ in 0..CONTACT_DOUBLINGS {
        y[TG] -= d / m.geo.gear.r_b;
        d *= 2.0;
        ms = mesh(y);
        if ms.force > 0.0 {
            break;
        }
    }
    if ms.force > 0.0 && ms.stiffness > 0.0 {
        y[TG] -= (p0 - ms.force) / ms.stiffness / m.geo.gear.r_b;
    }
}

/// The most doublings of the first guess's deflection in [`start_in_contact`]
/// (2^60 times p0/k_m: any contact a gear pair can reach).
pub const CONTACT_DOUBLINGS: usize = 60;

/// The most Newton iterations of [`static_equilibrium`]. From the linear
/// estimate in contact it converges in a few; more means the inputs have no
/// equilibrium (a load torque and no drive torque) or one beyond reach.
pub const EQUILIBRIUM_MAX_ITERATIONS: usize = 30;

/// Newton has converged when every step is below this fraction of its
/// unknown's finite-difference increment (1e-9 m, 1e-9 m / r_bg) [-].
pub const EQUILIBRIUM_STEP_TOL: f64 = 1e-3;

/// The outcome of [`static_equilibrium`]: the state, and whether Newton's
/// method converged to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Equilibrium {
    /// The equilibrium, or Newton's last iterate when it did not converge.
    pub y: State,
    /// None when converged.
    pub not_converged: Option<NotConverged>,
}

/// Newton's method stopped without a step below [`EQUILIBRIUM_STEP_TOL`]:
/// after `iterations`, or at a singular Jacobian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NotConverged {
    pub iterations: usize,
    /// The largest of the accelerations that must vanish at the last
    /// iterate [m/s^2 or rad/s^2].
    pub residual: f64,
}

impl From<NotConverged> for SimError {
    fn from(nc: NotConverged) -> SimError {
        SimError::NoEquilibrium { iterations: nc.iterations, residual: nc.residual }
    }
}

impl Equilibrium {
    /// The state, or [`SimError::NoEquilibrium`] when Newton did not converge.
    pub fn converged(&self) -> Result<State, SimError> {
        self.not_converged.map_or(Ok(self.y), |nc| Err(nc.into()))
    }
}

/// Static equilibrium at t with pinion angle theta_p and speed omega_p: the
/// translations, the gear angle (and in speed-driven mode the input-shaft
/// angle) such that the translational accelerations and the pinion's angular
/// acceleration vanish (in speed-driven mode the gear's too). Newton's method
/// with a finite-difference Jacobian, at most [`EQUILIBRIUM_MAX_ITERATIONS`].
/// Speeds are rigid: omega_g = omega_p r_bp/r_bg.
pub fn static_equilibrium(m: &Model, r: &Realisation, t: f64, theta_p: f64, omega_p: f64, u: &InputRamp) -> Equilibrium {
    static_equilibrium_within(m, r, t, theta_p, omega_p, u, EQUILIBRIUM_MAX_ITERATIONS)
}

/// [`static_equilibrium`] with at most `max_iterations` Newton iterations.
pub fn static_equilibrium_within(
    m: &Model,
    r: &Realisation,
    t: f64,
    theta_p: f64,
    omega_p: f64,
    u: &InputRamp,
    max_iterations: usize,
) -> Equilibrium {
    let mut y = [0.0; N_STATE];
    y[TP] = theta_p;
    y[WP] = omega_p;
    y[WG] = omega_p * m.geo.pinion.r_b / m.geo.gear.r_b;
    let speed = m.params.drive_mode == DriveMode::Speed;
    let inp = u.at(t);
    // Start from the linear estimate: P = drive torque / r_bp.
    let t_drive = if speed { inp.t_load * m.geo.pinion.r_b / m.geo.gear.r_b } else { inp.t_in };
    let p0 = t_drive / m.geo.pinion.r_b;
    let delta0 = p0 / m.k_mean;
    y[TG] = (m.geo.pinion.r_b * theta_p - delta0) / m.geo.gear.r_b;
    if p0 > 0.0 {
        start_in_contact(m, r, t, &inp, p0, &mut y);
    }
    if speed {
        y[TIN] = theta_p + t_drive / m.params.k_shaft;
    }
    // Unknowns and residuals.
    let unk: [usize; 6] = [XP, YP, XG, YG, TG, TIN];
    let res: [usize; 6] = [VXP, VYP, VXG, VYG, WP, WG];
    let n = if speed { 6 } else { 5 };
    let scale = [1e-9, 1e-9, 1e-9, 1e-9, 1e-9 / m.geo.gear.r_b, 1e-9];
    let residual = |y: &State| {
        let mut noise = NoiseCache::default();
        let dy = m.rhs(r, t, y, &inp, &mut noise).0;
        let mut out = SVector::<f64, 6>::zeros();
        for i in 0..n {
            out[i] = dy[res[i]];
        }
        out
    };
    let mut iterations = 0;
    let mut converged = false;
    while iterations < max_iterations {
        iterations += 1;
        let r0 = residual(&y);
        let mut jac = SMatrix::<f64, 6, 6>::identity();
        for j in 0..n {
            let mut yj = y;
            yj[unk[j]] += scale[j];
            let rj = residual(&yj);
            for i in 0..n {
                jac[(i, j)] = (rj[i] - r0[i]) / scale[j];
            }
        }
        let Some(dx) = jac.lu().solve(&(-r0)) else {
            // A singular Jacobian (out of contact): converged if the residual
            // is within what a step below the tolerance could leave.
            let reach = (0..n).map(|j| (0..n).map(|i| jac[(i, j)].abs()).fold(0.0, f64::max) * EQUILIBRIUM_STEP_TOL * scale[j]);
            converged = r0.amax() <= reach.fold(0.0, f64::max);
            break;
        };
        let mut small = true;
        for j in 0..n {
            y[unk[j]] += dx[j];
            small &= dx[j].abs() < EQUILIBRIUM_STEP_TOL * scale[j];
        }
        if small {
            converged = true;
            break;
        }
    }
    let not_converged = (!converged).then(|| NotConverged { iterations, residual: residual(&y).amax() });
    Equilibrium { y, not_converged }
}

/// The grid steps up to grid index `k_end`, with a check for divergence
/// after every [`CHECK_EVERY`] steps but the last ones (the caller checks
/// the end). Err: the grid time by which the state diverged \[s\] (the state
/// is then the diverged one; the caller restores).
#[inline(always)]
fn grid_steps_body<const GENERAL: bool>(
    m: &Model,
    r: &Realisation,
    st: &mut SimState,
    noise: &mut NoiseCache,
    k_end: u64,
) -> Result<(), f64> {
    let h = m.params.h;
    while st.k < k_end {
        let stop = k_end.min(st.k.saturating_add(CHECK_EVERY));
        while st.k < stop {
            let t_k = st.k as f64 * h;
            st.y = rk4_step::<GENERAL>(m, r, t_k, &st.y, h, &st.inputs, noise);
            st.k += 1;
        }
        if st.k < k_end && !plausible(m, &st.y) {
            return Err(st.k as f64 * h);
        }
    }
    Ok(())
}

/// The same code compiled for AVX2 (VEX three-operand encoding: fewer
/// register copies and spills). No FMA contraction: the results are
/// bit-identical to the baseline x86-64 build.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn grid_steps_avx2<const GENERAL: bool>(
    m: &Model,
    r: &Realisation,
    st: &mut SimState,
    noise: &mut NoiseCache,
    k_end: u64,
) -> Result<(), f64> {
    grid_steps_body::<GENERAL>(m, r, st, noise, k_end)
}

/// [`grid_steps_body`], on AVX2 when the CPU has it; the general path (the
/// friction-direction ablations and the tooth faults) runs the baseline
/// build only, which keeps the FMU's library small (AVX2 changes speed,
/// never a result).
fn grid_steps_in<const GENERAL: bool>(
    m: &Model,
    r: &Realisation,
    st: &mut SimState,
    noise: &mut NoiseCache,
    k_end: u64,
) -> Result<(), f64> {
    #[cfg(target_arch = "x86_64")]
    if !GENERAL && std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above), the one
        // requirement of a `target_feature(enable = "avx2")` function.
        return unsafe { grid_steps_avx2::<GENERAL>(m, r, st, noise, k_end) };
    }
    grid_steps_body::<GENERAL>(m, r, st, noise, k_end)
}

/// The grid steps on the model's path (see [`crate::with_path`]).
fn grid_steps(m: &Model, r: &Realisation, st: &mut SimState, noise: &mut NoiseCache, k_end: u64) -> Result<(), f64> {
    crate::with_path!(m, D => grid_steps_in::<D>(m, r, st, noise, k_end))
}

/// Where an advance to the time since the start `tau` \[s\] ends on the grid
/// of step `h`: the last grid index at or before tau (tau within
/// [`GRID_TOL`] h below a grid point counts as on it), and whether tau is a
/// grid point (within that tolerance either side).
/// A time beyond 2^52 grid steps, or not finite, gives (u64::MAX, false).
#[inline(always)]
pub fn grid_target(tau: f64, h: f64) -> (u64, bool) {
    let tol = GRID_TOL * h;
    let reach = tau + tol;
    let (mut kf, _) = super::math::floor_split(reach / h);
    if kf.is_nan() || kf >= super::math::WHOLE {
        return (u64::MAX, false);
    }
    // The quotient is within an ulp: correct it with the grid's own
    // arithmetic k h (kf is whole, so kf + 1 and k as f64 are exact).
    if kf * h > reach {
        kf -= 1.0;
    } else if (kf + 1.0) * h <= reach {
        kf += 1.0;
    }
    let kf = kf.max(0.0);
    (kf as u64, (tau - kf * h).abs() <= tol)
}

/// Where an advance ends: the grid index `k` of the last grid point at or
/// before the end, and the end's time since the start `tau` \[s\], which is
/// k h when `on_grid`, else after k h and before (k + 1) h.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridEnd {
    pub k: u64,
    pub tau: f64,
    pub on_grid: bool,
}

impl GridEnd {
    /// The end of an advance to `tau` \[s\] on the grid of step `h`: a tau
    /// within [`GRID_TOL`] h of a grid point is that grid point ([`grid_target`]).
    pub fn snapped(tau: f64, h: f64) -> GridEnd {
        let (k, on_grid) = grid_target(tau, h);
        GridEnd { k, tau: if on_grid { k as f64 * h } else { tau }, on_grid }
    }

    /// The end at `tau` \[s\] itself, not snapped: after the last grid point
    /// at or before it (a grid point only if tau is k h exactly).
    pub fn exact(tau: f64, h: f64) -> GridEnd {
        let (mut k, _) = grid_target(tau, h);
        if k > 0 && k != u64::MAX && k as f64 * h > tau {
            k -= 1;
        }
        GridEnd { k, tau, on_grid: k as f64 * h == tau }
    }
}

/// Largest wheel-centre displacement of a plausible state \[m\].
pub const X_MAX: f64 = 0.1;
/// Largest wheel-centre velocity [m/s]: X_MAX at OMEGA_MAX.
pub const V_MAX: f64 = 1e4;
/// Largest wheel speed [rad/s].
pub const OMEGA_MAX: f64 = 1e5;
/// Largest twist of the input shaft, its angle less the pinion's in
/// speed-driven mode, its angle itself in torque-driven mode (where the
/// shaft is not modelled and its angle stays 0) \[rad\].
pub const TWIST_MAX: f64 = 1e6;
/// Largest overlap of the teeth \[m\]: 1 mm would take some 1 MN.
pub const OVERLAP_MAX: f64 = 1e-3;

/// The state components of the range check: name (the FMU's output, where
/// there is one), index, bound, unit.
const BOUNDED: [(&str, usize, f64, &str); 10] = [
    ("pinion.x", XP, X_MAX, "m"),
    ("pinion.y", YP, X_MAX, "m"),
    ("gear.x", XG, X_MAX, "m"),
    ("gear.y", YG, X_MAX, "m"),
    ("pinion.vx", VXP, V_MAX, "m/s"),
    ("pinion.vy", VYP, V_MAX, "m/s"),
    ("gear.vx", VXG, V_MAX, "m/s"),
    ("gear.vy", VYG, V_MAX, "m/s"),
    ("pinion.omega", WP, OMEGA_MAX, "rad/s"),
    ("gear.omega", WG, OMEGA_MAX, "rad/s"),
];

/// Why a state cannot belong to a gear pair: the value and its range.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum OutOfRange {
    #[error("state component {index} = {value} is not finite")]
    NotFinite { index: usize, value: f64 },
    #[error("{name} = {} {unit} is outside the physical range |{name}| < {} {unit}", Num(*.value), Num(*.max))]
    Beyond { name: &'static str, value: f64, max: f64, unit: &'static str },
    #[error("the input-shaft twist = {} rad is outside the physical range |twist| < {} rad", Num(*.twist), Num(TWIST_MAX))]
    ShaftTwist { twist: f64 },
    #[error("mesh.dte = {} m is outside the physical range [{}, {}] m (teeth overlapping by 1 mm or more)", Num(*.dte), Num(*.lo), Num(*.hi))]
    Overlap { dte: f64, lo: f64, hi: f64 },
}

/// Checks that a state can belong to a gear pair: finite, wheel centres
/// within 0.1 m of their bearings moving slower than 1e4 m/s, speeds below
/// 1e5 rad/s, the input shaft twisted by less than 1e6 rad, and teeth that
/// overlap by less than 1 mm on either flank (the DTE within [-backlash -
/// 1 mm, 1 mm + |e|]). An unstable step grows through 1e150 before it turns
/// non-finite, or, once the teeth separate, rattles at absurd amplitudes;
/// either is reported as diverged rather than as numbers.
pub fn physical_range(m: &Model, y: &State) -> Result<(), OutOfRange> {
    if let Some(index) = y.iter().position(|v| !v.is_finite()) {
        return Err(OutOfRange::NotFinite { index, value: y[index] });
    }
    if let Some(&(name, i, max, unit)) = BOUNDED.iter().find(|&&(_, i, max, _)| y[i].abs() >= max) {
        return Err(OutOfRange::Beyond { name, value: y[i], max, unit });
    }
    let p = &m.params;
    let twist = if p.drive_mode == DriveMode::Speed { y[TIN] - y[TP] } else { y[TIN] };
    if twist.abs() >= TWIST_MAX {
        return Err(OutOfRange::ShaftTwist { twist });
    }
    let e_max = p.te_mean.abs() + p.te_amplitude + 10.0 * p.te_sigma + 10.0 * p.pitch_sigma;
    let (dte, lo, hi) = (m.dte(y), -(p.backlash + OVERLAP_MAX + e_max), OVERLAP_MAX + e_max);
    if dte < hi && dte > lo {
        Ok(())
    } else {
        Err(OutOfRange::Overlap { dte, lo, hi })
    }
}

/// Whether a state can belong to a gear pair ([`physical_range`]).
pub(super) fn plausible(m: &Model, y: &State) -> bool {
    physical_range(m, y).is_ok()
}

/// A run: the model (shared), the realisation of its random sources and its
/// state.
#[derive(Clone, Debug)]
pub struct Simulation {
    pub(super) model: Arc<Model>,
    pub(super) realisation: Realisation,
    pub(super) state: SimState,
    pub(super) noise: NoiseCache,
    /// Whether the run started in static equilibrium ([`Simulation::equilibrium`]).
    start: Option<NotConverged>,
}

impl Simulation {
    /// A run of realisation `seed` starting at the absolute time t0 \[s\] in
    /// static equilibrium at the initial speed `init.omega` and pinion angle
    /// 0, with the given inputs. The run's own clock starts at 0.
    pub fn new(model: Arc<Model>, seed: u32, t0: f64, inputs: Inputs) -> Simulation {
        let realisation = Realisation::new(&model.params, seed);
        let ramp = InputRamp { t_ref: 0.0, u: inputs, du: Inputs::default() };
        let eq = static_equilibrium(&model, &realisation, 0.0, 0.0, model.params.omega0, &ramp);
        let y = eq.y;
        let state = SimState { t0, k: 0, y, t: 0.0, y_now: y, inputs: ramp };
        Simulation { model, realisation, state, noise: NoiseCache::default(), start: eq.not_converged }
    }

    /// Whether the run started in static equilibrium: Err
    /// ([`SimError::NoEquilibrium`], with Newton's residual) when Newton's
    /// method did not converge and the run starts from its last iterate.
    pub fn equilibrium(&self) -> Result<(), SimError> {
        match self.start {
            None => Ok(()),
            Some(nc) => Err(nc.into()),
        }
    }

    /// Builds the model and a run from parameters.
    pub fn from_params(p: &Params, seed: u32, t0: f64, inputs: Inputs) -> Result<Simulation, ParamError> {
        Ok(Simulation::new(Arc::new(Model::new(p)?), seed, t0, inputs))
    }

    /// The model.
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    /// The realisation of the random sources.
    pub fn realisation(&self) -> &Realisation {
        &self.realisation
    }

    /// Time since the start of the run \[s\].
    pub fn time(&self) -> f64 {
        self.state.t
    }

    /// Absolute time of the start of the run \[s\].
    pub fn start_time(&self) -> f64 {
        self.state.t0
    }

    /// The state vector at the current time (`SimState::y_now`, which is
    /// the grid state `SimState::y` only on a grid point).
    pub fn state_now(&self) -> &State {
        &self.state.y_now
    }

    /// Copy of the whole dynamic state.
    pub fn state(&self) -> SimState {
        self.state
    }

    /// Restores a state taken with [`Simulation::state`] of a run with the
    /// same model and seed (checked by [`check_state`] where it comes from
    /// outside).
    pub fn restore(&mut self, s: SimState) {
        self.state = s;
    }

    /// The current inputs.
    pub fn inputs(&self) -> InputRamp {
        self.state.inputs
    }

    /// Sets constant inputs from now on.
    pub fn set_inputs(&mut self, u: Inputs) -> Result<(), SimError> {
        self.set_input_ramp(u, Inputs::default())
    }

    /// Sets inputs u + du (tau - tau_now) from now on.
    pub fn set_input_ramp(&mut self, u: Inputs, du: Inputs) -> Result<(), SimError> {
        if !u.is_finite() || !du.is_finite() {
            return Err(SimError::NonFiniteInput { u, du });
        }
        self.state.inputs = InputRamp { t_ref: self.state.t, u, du };
        Ok(())
    }

    /// Sets inputs u + du (tau - t_ref) from the time since the start
    /// `t_ref` \[s\] on, a time at or before now and not before the current
    /// grid point (the FMI 3.0 layer's intermediate inputs, sampled at the
    /// grid points: each grid step sees its own linear piece).
    pub fn set_input_ramp_at(&mut self, t_ref: f64, u: Inputs, du: Inputs) -> Result<(), SimError> {
        let grid = self.state.k as f64 * self.model.params.h;
        if !(t_ref >= grid && t_ref <= self.state.t) {
            return Err(SimError::TimeBackwards { from: self.state.t, to: t_ref });
        }
        if !u.is_finite() || !du.is_finite() {
            return Err(SimError::NonFiniteInput { u, du });
        }
        self.state.inputs = InputRamp { t_ref, u, du };
        Ok(())
    }

    /// The grid index of the state: the last grid point at or before now.
    pub fn grid_index(&self) -> u64 {
        self.state.k
    }

    /// Grid steps an advance to the time since the start `tau` \[s\] takes.
    pub fn steps_to(&self, tau: f64) -> u64 {
        grid_target(tau, self.model.params.h).0.saturating_sub(self.state.k)
    }

    /// Advances to the time since the start `tau_end` \[s\] (a time within
    /// [`GRID_TOL`] h of a grid point is that grid point). When the state
    /// diverges (see `plausible`; checked every [`CHECK_EVERY`] steps and at
    /// the end) it returns an error and keeps the state it had before the call.
    pub fn advance_to(&mut self, tau_end: f64) -> Result<(), SimError> {
        let saved = self.state;
        self.advance_unchecked(tau_end).inspect_err(|_| self.state = saved)
    }

    /// Advances to `tau_end` \[s\] and writes the outputs there into `out`.
    /// When the state diverges or an output is not finite (a guard: a
    /// plausible state and finite inputs give finite outputs) it returns an
    /// error and keeps the state and `out` as they were.
    pub fn advance_to_outputs(&mut self, tau_end: f64, out: &mut Outputs) -> Result<(), SimError> {
        self.advance_to_end_outputs(GridEnd::snapped(tau_end, self.model.params.h), out)
    }

    /// Advances to `end` (snapped or not, see [`GridEnd`]) and writes the
    /// outputs there into `out`; on an error as [`Simulation::advance_to_outputs`].
    pub fn advance_to_end_outputs(&mut self, end: GridEnd, out: &mut Outputs) -> Result<(), SimError> {
        let saved = self.state;
        let r = self.advance_end_unchecked(end).and_then(|()| {
            let o = self.outputs();
            if o.is_finite() {
                *out = o;
                Ok(())
            } else {
                Err(SimError::NonFiniteOutputs { t: self.state.t0 + end.tau })
            }
        });
        r.inspect_err(|_| self.state = saved)
    }

    /// [`Simulation::advance_to`] without the restore on an error.
    #[inline(always)]
    fn advance_unchecked(&mut self, tau_end: f64) -> Result<(), SimError> {
        self.advance_end_unchecked(GridEnd::snapped(tau_end, self.model.params.h))
    }

    /// The advance to `end` without the restore on an error.
    #[inline(always)]
    fn advance_end_unchecked(&mut self, end: GridEnd) -> Result<(), SimError> {
        self.advance_check(&end)?;
        let (m, r) = (&*self.model, &self.realisation);
        let grid = grid_steps(m, r, &mut self.state, &mut self.noise, end.k);
        self.advance_finish(end, grid)
    }

    /// The checks before an advance to `end`, before any work: not
    /// backwards, not more than [`MAX_STEPS_PER_ADVANCE`] grid steps.
    #[inline(always)]
    pub(super) fn advance_check(&self, end: &GridEnd) -> Result<(), SimError> {
        let h = self.model.params.h;
        if end.tau.is_nan() || end.tau < self.state.t {
            return Err(SimError::TimeBackwards { from: self.state.t, to: end.tau });
        }
        let steps = end.k.saturating_sub(self.state.k);
        if steps > MAX_STEPS_PER_ADVANCE {
            return Err(SimError::TooManySteps { steps, max: MAX_STEPS_PER_ADVANCE, h });
        }
        Ok(())
    }

    /// The end of an advance to `end` once its grid steps are taken
    /// (`grid`: their outcome, Err the grid time of a divergence): the check
    /// of the last grid state, and the partial step to an end between grid
    /// points. Without the restore on an error.
    #[inline(always)]
    pub(super) fn advance_finish(&mut self, end: GridEnd, grid: Result<(), f64>) -> Result<(), SimError> {
        let h = self.model.params.h;
        let GridEnd { k: k_end, tau: tau_end, on_grid } = end;
        let (m, r) = (&*self.model, &self.realisation);
        let st = &mut self.state;
        let t0 = st.t0;
        grid.map_err(|t| SimError::Diverged { t: t0 + t })?;
        if !plausible(m, &st.y) {
            return Err(SimError::Diverged { t: t0 + st.k as f64 * h });
        }
        let t_k = k_end as f64 * h;
        if on_grid {
            st.y_now = st.y;
            st.t = t_k;
        } else {
            st.y_now = rk4_step_of(m, r, t_k, &st.y, tau_end - t_k, &st.inputs, &mut self.noise);
            st.t = tau_end;
            if !plausible(m, &st.y_now) {
                return Err(SimError::Diverged { t: t0 + tau_end });
            }
        }
        Ok(())
    }

    /// Outputs at the current time (`Outputs::t` the absolute time).
    pub fn outputs(&self) -> Outputs {
        // A copy of the run's cache: it already holds the current samples.
        let mut noise = self.noise;
        let st = &self.state;
        let mut o = outputs_with(&self.model, &self.realisation, st.t, &st.y_now, &st.inputs, &mut noise);
        o.t = st.t0 + st.t;
        o
    }
}

/// Why a state cannot be a state of a run of this model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StateInvalid {
    #[error("the start time {0} s is not finite")]
    StartTime(f64),
    #[error("the time since the start {t} s does not lie at or after grid point {k} (k h = {} s) and before the next", *.k as f64 * .h)]
    OffGrid { t: f64, k: u64, h: f64 },
    #[error("the input ramp starts at {t_ref} s, after the current time {t} s")]
    RampAfterNow { t_ref: f64, t: f64 },
    #[error("the grid state is outside the physical range of the model (see the divergence check): {0}")]
    GridState(OutOfRange),
    #[error("the state is outside the physical range of the model (see the divergence check): {0}")]
    CurrentState(OutOfRange),
    #[error("non-finite input: {0:?}")]
    Inputs(InputRamp),
}

/// Checks a state from outside (a deserialized FMU state) against `m`:
/// finite start time; current time at or after the grid point of `k`
/// and before the next; input ramp not from the future and finite; both
/// states inside the range of the divergence check.
pub fn check_state(m: &Model, s: &SimState) -> Result<(), StateInvalid> {
    let h = m.params.h;
    if !s.t0.is_finite() {
        return Err(StateInvalid::StartTime(s.t0));
    }
    let t_k = s.k as f64 * h;
    let on_or_after = s.t >= t_k && s.t < t_k + h; // false for NaN
    if !on_or_after {
        return Err(StateInvalid::OffGrid { t: s.t, k: s.k, h });
    }
    if s.inputs.t_ref.is_nan() || s.inputs.t_ref > s.t {
        return Err(StateInvalid::RampAfterNow { t_ref: s.inputs.t_ref, t: s.t });
    }
    if !s.inputs.u.is_finite() || !s.inputs.du.is_finite() || !s.inputs.t_ref.is_finite() {
        return Err(StateInvalid::Inputs(s.inputs));
    }
    physical_range(m, &s.y).map_err(StateInvalid::GridState)?;
    physical_range(m, &s.y_now).map_err(StateInvalid::CurrentState)?;
    Ok(())
}

/// The most of [`balanced_load_torque`]'s 64 positions whose equilibrium
/// may be missed: a quarter.
pub const BALANCE_MAX_FAILED: usize = 16;

/// The load torque on the gear [N m] that balances the drive torque `t_in`
/// [N m] on average over a mesh cycle at pinion speed `omega_p` [rad/s]: the
/// quasi-static gear torque of the deterministic model (random sources and
/// pitch deviations off) averaged over 64 pinion positions. It equals
/// t_in r_bg / r_bp less the mean friction loss. [`ParamError::NoBalance`]
/// when the equilibrium is not found at more than a quarter of the
/// positions ([`BALANCE_MAX_FAILED`]): a drive torque that is not positive,
/// or one so light that the mesh opens. An average over Newton's last
/// iterates there is no balance at all (1 N m gave half of it, -2340.7 N m
/// gave 0). Newton misses a few positions of some speeds at heavier loads
/// too (1 of 64 at the sweep's 4500 rpm at 2340.7 N m, up to 8 at 13600
/// rpm at a tenth of it); their last iterates stay in the average, as
/// before.
pub fn balanced_load_torque(p: &Params, t_in: f64, omega_p: f64) -> Result<f64, ParamError> {
    let q = Params { drive_mode: DriveMode::Torque, ..p.deterministic() };
    let m = Model::new(&q)?;
    let r = Realisation::new(&q, 0);
    const N: usize = 64;
    let ramp = InputRamp::constant(Inputs { t_in, t_load: 0.0, omega_in: omega_p });
    let (mut sum, mut failed, mut residual) = (0.0, 0, 0.0f64);
    for i in 0..N {
        let theta_p = (i as f64 + 0.5) / N as f64 * m.geo.p_b / m.geo.pinion.r_b;
        let eq = static_equilibrium(&m, &r, 0.0, theta_p, omega_p, &ramp);
        if let Some(nc) = eq.not_converged {
            failed += 1;
            residual = residual.max(nc.residual);
        }
        let mut noise = NoiseCache::default();
        let dy = m.rhs(&r, 0.0, &eq.y, &ramp.u, &mut noise).0;
        sum += dy[WG] * q.gear.inertia;
    }
    if failed > BALANCE_MAX_FAILED {
        return Err(ParamError::NoBalance { t_in, omega_p, failed, positions: N, residual });
    }
    Ok(sum / N as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_target_matches_the_grid_arithmetic() {
        let h = 1e-5;
        for k in [0u64, 1, 7, 10, 99, 100, 12345, 1_000_000, 999_999_999] {
            let t = k as f64 * h;
            assert_eq!(grid_target(t, h), (k, true), "k = {k}");
            // Within GRID_TOL h either side: the grid point.
            assert_eq!(grid_target(t + 0.9 * GRID_TOL * h, h), (k, true));
            if k > 0 {
                assert_eq!(grid_target(t - 0.9 * GRID_TOL * h, h), (k, true));
                assert_eq!(grid_target(t - 1.1 * GRID_TOL * h, h), (k - 1, false));
            }
            assert_eq!(grid_target(t + 1.1 * GRID_TOL * h, h), (k, false));
            assert_eq!(grid_target(t + 0.5 * h, h), (k, false));
        }
        // The last grid point at or before tau + tol, by the grid's own k h.
        for i in 0..20_000u64 {
            let tau = i as f64 * 3.7e-6;
            let (k, on) = grid_target(tau, h);
            let reach = tau + GRID_TOL * h;
            assert!(k as f64 * h <= reach && (k + 1) as f64 * h > reach, "tau = {tau}");
            assert_eq!(on, (tau - k as f64 * h).abs() <= GRID_TOL * h);
        }
        assert_eq!(grid_target(f64::NAN, h), (u64::MAX, false));
        assert_eq!(grid_target(1e300, h), (u64::MAX, false));
        assert_eq!(grid_target(-1.0, h).0, 0);
    }
}
