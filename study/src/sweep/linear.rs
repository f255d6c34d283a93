//! The linear modes of the pair as a sweep holds it: the core's linearised
//! 6-DOF system ([`Model::linearised`], about the mean mesh stiffness) with,
//! in the speed-driven mode, the input shaft's stiffness k_s and damping c_s
//! between the pinion and the shaft's far end, whose speed is prescribed
//! (so its perturbation is zero): K_33 += k_s, C_33 += c_s.

use gearpair::core::integrator::RK4_STABILITY_LIMIT;
use gearpair::core::{DriveMode, Linearised, Model};
use nalgebra::{SMatrix, SVector};
use std::f64::consts::PI;

/// Index of theta_p in the linearised coordinates [x_p, y_p, theta_p, x_g, y_g, theta_g].
const THETA_P: usize = 2;

/// The modes of a held pair.
#[derive(Clone, Debug, PartialEq)]
pub struct Modes {
    /// Undamped natural frequencies \[Hz\], ascending (a rigid rotation, if
    /// free, is the 0 Hz first one).
    pub freq: [f64; 6],
    /// Share of each mode's strain energy that sits in the mesh spring,
    /// k_m (v . phi)^2 / (phi^T K phi) [-], in the order of `freq`.
    pub mesh_share: [f64; 6],
    /// Slowest decay rate of the damped vibrating modes [1/s].
    pub slowest_decay: f64,
}

impl Modes {
    /// The modes of `model` with its speed held as the sweep holds it
    /// (the input shaft added in the speed-driven mode).
    pub fn held(model: &Model) -> Modes {
        let mut l = model.linearised();
        if model.params.drive_mode == DriveMode::Speed {
            l.k[(THETA_P, THETA_P)] += model.params.k_shaft;
            l.c[(THETA_P, THETA_P)] += model.params.c_shaft;
        }
        Modes::of(&l, model)
    }

    /// The modes of the free pair, as `gearpair info` lists them.
    pub fn free(model: &Model) -> Modes {
        Modes::of(&model.linearised(), model)
    }

    fn of(l: &Linearised, model: &Model) -> Modes {
        let (freq, mesh_share) = undamped(l, model);
        Modes { freq, mesh_share, slowest_decay: slowest_decay(l) }
    }

    /// The mesh mode: the one whose strain energy is most in the mesh \[Hz\].
    pub fn mesh_mode(&self) -> f64 {
        let i = (0..6).max_by(|&a, &b| self.mesh_share[a].total_cmp(&self.mesh_share[b])).unwrap_or(5);
        self.freq[i]
    }

    /// Highest natural frequency \[Hz\].
    pub fn highest(&self) -> f64 {
        self.freq[5]
    }

    /// RK4's linear stability limit 2 sqrt(2) / omega_max \[s\].
    pub fn rk4_limit(&self) -> f64 {
        RK4_STABILITY_LIMIT / (2.0 * PI * self.highest())
    }

    /// Time for the slowest mode to decay to 1e-3, ln(1000) / rate \[s\].
    pub fn settling_time(&self) -> f64 {
        1000f64.ln() / self.slowest_decay
    }
}

/// The DTE's gradient v in the linearised coordinates (see [`Linearised`]).
fn dte_gradient(model: &Model) -> SVector<f64, 6> {
    let (s, c) = model.geo.alpha_w.sin_cos();
    SVector::from([s, c, model.geo.pinion.r_b, -s, -c, -model.geo.gear.r_b])
}

/// Undamped frequencies \[Hz\] (ascending) and each mode's mesh energy share.
fn undamped(l: &Linearised, model: &Model) -> ([f64; 6], [f64; 6]) {
    let m = l.mass;
    let a = SMatrix::<f64, 6, 6>::from_fn(|i, j| l.k[(i, j)] / (m[i] * m[j]).sqrt());
    let eig = a.symmetric_eigen();
    let v = dte_gradient(model);
    let mut modes: Vec<(f64, f64)> = (0..6)
        .map(|j| {
            // Mode shape in physical coordinates: phi = M^-1/2 u.
            let phi = SVector::<f64, 6>::from_fn(|i, _| eig.eigenvectors[(i, j)] / m[i].sqrt());
            let strain = (phi.transpose() * l.k * phi)[(0, 0)];
            let mesh = model.k_mean * v.dot(&phi).powi(2);
            let f = eig.eigenvalues[j].max(0.0).sqrt() / (2.0 * PI);
            (f, if strain > 0.0 { mesh / strain } else { 0.0 })
        })
        .collect();
    modes.sort_by(|a, b| a.0.total_cmp(&b.0));
    (std::array::from_fn(|i| modes[i].0), std::array::from_fn(|i| modes[i].1))
}

/// Smallest decay rate -Re(lambda) over the vibrating modes of the damped
/// system [1/s]; a rigid rotation (lambda = 0) is left out.
fn slowest_decay(l: &Linearised) -> f64 {
    let mut a = SMatrix::<f64, 12, 12>::zeros();
    for i in 0..6 {
        a[(i, 6 + i)] = 1.0;
        for j in 0..6 {
            a[(6 + i, j)] = -l.k[(i, j)] / l.mass[i];
            a[(6 + i, 6 + j)] = -l.c[(i, j)] / l.mass[i];
        }
    }
    let eig = a.complex_eigenvalues();
    let scale = eig.iter().map(|z| z.norm()).fold(0.0, f64::max);
    eig.iter().filter(|z| z.norm() >= 1e-6 * scale).map(|z| -z.re).fold(f64::INFINITY, f64::min)
}
