//! Model parameters, in SI units, and the paper's operating point.
//!
//! [`Params`] holds everything a [`crate::core::Model`] is built from;
//! [`ParamSet`] adds the seed of the random sources, which is not part of the
//! model: one model serves every realisation. The registry
//! ([`crate::core::registry`]) names, bounds and describes every field.
//!
//! Defaults are the paper's Table 1 (33/26 teeth, m = 7 mm, 20 deg,
//! b = 69 mm, 10.6/7.43 kg, 147670/61426 kg mm^2, 2000 rpm, 2340.7 N m) plus
//! the values the paper leaves out, each chosen and justified in docs/model.md.

use std::f64::consts::PI;

/// The paper's input torque T_p (Table 1) [N m].
pub const T_IN_RATED: f64 = 2340.7;

/// The paper's input speed (Table 1) \[rpm\].
pub const N_RATED_RPM: f64 = 2000.0;

/// How the pinion is driven.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DriveMode {
    /// The input `T_in` acts on the pinion directly.
    Torque = 1,
    /// The input `omega_in` drives the pinion through a torsional shaft
    /// (stiffness `shaft.k`, damping `shaft.c`).
    Speed = 2,
}

/// The direction of the tooth friction force.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrictionDirection {
    /// In the common tangent plane of the flanks, perpendicular to the line
    /// of action: t = (cos alpha_w, -sin alpha_w) on the pinion (Vaishya &
    /// Singh 2001; He, Gunda & Singh 2007). The model's default.
    Tangent = 1,
    /// Along the line of action, n = (sin alpha_w, cos alpha_w) on the
    /// pinion, one reading of the paper's eq. (1) (its
    /// F_f sin(alpha) in the x equation), with the same magnitude law and
    /// torque arms: an ablation of the paper's form (docs/model.md, section 10).
    LineOfAction = 2,
    /// The paper's eq. (1) letter by letter: (sin alpha_w, -cos alpha_w) on the
    /// pinion, which is n mirrored in y and neither along nor across the line
    /// of action; same magnitude law and torque arms.
    AsPrinted = 3,
}

/// Evaluates `$body` with `$d` a `const bool`: false for the model's common
/// path (the default friction direction, the tangent, compiled with its
/// components as constants of the loop, and no tooth fault), true for the
/// general path that the friction-direction ablations 2 and 3 and the tooth
/// faults share, one compiled loop that reads the direction from the model
/// and looks up each pair's faulty teeth ([`crate::core::Model::general_path`]).
/// The one dispatch from the runtime parameters to the hot path's const
/// generic: the common path's loop is the same whatever the general path adds.
#[macro_export]
macro_rules! with_path {
    ($model:expr, $d:ident => $body:expr) => {
        if $model.general_path() {
            const $d: bool = true;
            $body
        } else {
            const $d: bool = false;
            $body
        }
    };
}

impl FrictionDirection {
    /// Every direction, in the order of their numbers.
    pub const ALL: [FrictionDirection; 3] = [Self::Tangent, Self::LineOfAction, Self::AsPrinted];

    /// The direction numbered `v` as `friction.direction` numbers them.
    pub fn from_number(v: f64) -> Option<Self> {
        Self::ALL.into_iter().find(|d| *d as i32 as f64 == v)
    }
}

/// Which single-pair stiffness the mesh uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StiffnessModel {
    /// Potential energy method (Yang & Lin 1987, Tian 2004, Sainsot et al. 2004).
    PotentialEnergy = 1,
    /// ISO 6336-1 method B: c' in single contact, a double-contact value
    /// that makes the mean equal to c_gamma_alpha.
    Iso6336 = 2,
}

/// Parameters of one wheel (pinion or gear).
#[derive(Clone, Debug, PartialEq)]
pub struct WheelParams {
    /// Number of teeth z [-].
    pub z: u32,
    /// Profile shift coefficient x [-].
    pub x_shift: f64,
    /// Mass m \[kg\].
    pub mass: f64,
    /// Polar mass moment of inertia I [kg m^2].
    pub inertia: f64,
    /// Hub (bore) radius R_hub used by the fillet-foundation term \[m\].
    pub r_hub: f64,
    /// Support stiffness along x (line of centres) k_x [N/m].
    pub k_x: f64,
    /// Support stiffness along y (perpendicular to the line of centres) k_y [N/m].
    pub k_y: f64,
    /// Tip relief (ISO 21771; off by default), see [`crate::core::profile`].
    pub tip_relief: TipRelief,
    /// Tooth faults (off by default), see [`crate::core::fault`].
    pub faults: ToothFaults,
}

/// All parameters of the gear pair's model, in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Module m \[m\].
    pub module: f64,
    /// Standard pressure angle alpha0 \[rad\].
    pub alpha0: f64,
    /// Face width b \[m\].
    pub b: f64,
    /// Addendum coefficient h_a* [-] (tip radius r_a = r + m (h_a* + x)).
    pub h_a: f64,
    /// Dedendum coefficient h_f* [-] (root radius r_f = r - m (h_f* - x)); also the
    /// generating rack's addendum h_fP.
    pub h_f: f64,
    /// Tip radius coefficient of the generating rack rho_fP* [-].
    pub rho_f: f64,
    /// Young's modulus E \[Pa\].
    pub e_mod: f64,
    /// Poisson's ratio nu [-].
    pub nu: f64,
    /// Driving wheel.
    pub pinion: WheelParams,
    /// Driven wheel.
    pub gear: WheelParams,
    /// Single-pair stiffness model.
    pub stiffness_model: StiffnessModel,
    /// Mesh damping ratio zeta_m [-]: c_m = 2 zeta_m sqrt(k_mean m_e).
    pub zeta_mesh: f64,
    /// Support damping ratio zeta_b [-]: c = 2 zeta_b sqrt(k m).
    pub zeta_bearing: f64,
    /// Total backlash along the line of action \[m\].
    pub backlash: f64,
    /// Initial pinion speed omega_p(0) [rad/s].
    pub omega0: f64,
    /// Drive mode.
    pub drive_mode: DriveMode,
    /// Torsional stiffness of the input shaft (speed-driven mode) [N m/rad].
    pub k_shaft: f64,
    /// Torsional damping of the input shaft (speed-driven mode) [N m s/rad].
    pub c_shaft: f64,
    /// RK4 step h \[s\].
    pub h: f64,
    /// Random transmission error switch (the paper's xi_e).
    pub te_random: bool,
    /// Random friction coefficient switch (the paper's xi_mu).
    pub friction_random: bool,
    /// Random contact position switch (the paper's xi_s).
    pub contact_random: bool,
    /// Mean transmission error e_m \[m\].
    pub te_mean: f64,
    /// Amplitude of the transmission error harmonic E \[m\].
    pub te_amplitude: f64,
    /// Phase of the transmission error harmonic phi \[rad\].
    pub te_phase: f64,
    /// Standard deviation of the random transmission error sigma_e \[m\].
    pub te_sigma: f64,
    /// Standard deviation of the per-tooth pitch deviations \[m\] (0: off).
    pub pitch_sigma: f64,
    /// Mean friction coefficient mu_0 [-].
    pub mu0: f64,
    /// Standard deviation of the friction coefficient sigma_mu [-].
    pub mu_sigma: f64,
    /// Standard deviation of the independent contact-position noise \[m\].
    pub contact_sigma: f64,
    /// Sample interval of every random process \[s\].
    pub noise_dt: f64,
    /// Sliding speed below which the friction direction is smoothed [m/s].
    pub v_reg: f64,
    /// Direction of the friction force.
    pub friction_direction: FrictionDirection,
    /// Speed-regulating damping of the load c_L [N m s/rad]: the gear feels
    /// T_load + c_L (omega_g - omega_g0), omega_g0 = init.omega z_p / z_g
    /// (a dynamometer holding the operating point; 0: pure torque port).
    pub c_load: f64,
}

/// Bore radius of a wheel sitting on a solid shaft sized for the rated torque
/// with 50 MPa allowable shear stress, d = (16 T / (pi tau))^(1/3): pinion
/// 2340.7 N m -> d = 62 mm, gear 1844 N m -> d = 57 mm (see docs/model.md).
const R_HUB_P: f64 = 0.031;
const R_HUB_G: f64 = 0.029;

impl Params {
    /// The defaults: the paper's pair at its operating point.
    pub const DEFAULT: Params = Params {
        module: 7.0e-3,
        alpha0: 20.0_f64.to_radians(),
        b: 69.0e-3,
        h_a: 1.0,
        h_f: 1.25,
        rho_f: 0.38,
        e_mod: 206.0e9,
        nu: 0.3,
        pinion: WheelParams {
            z: 33,
            x_shift: 0.0,
            mass: 10.6,
            inertia: 147_670.0e-6,
            r_hub: R_HUB_P,
            k_x: 2.0e8,
            k_y: 2.0e8,
            tip_relief: TipRelief::NONE,
            faults: ToothFaults::NONE,
        },
        gear: WheelParams {
            z: 26,
            x_shift: 0.0,
            mass: 7.43,
            inertia: 61_426.0e-6,
            r_hub: R_HUB_G,
            k_x: 2.0e8,
            k_y: 2.0e8,
            tip_relief: TipRelief::NONE,
            faults: ToothFaults::NONE,
        },
        stiffness_model: StiffnessModel::PotentialEnergy,
        zeta_mesh: 0.07,
        zeta_bearing: 0.03,
        backlash: 0.25e-3,
        omega0: N_RATED_RPM * 2.0 * PI / 60.0,
        drive_mode: DriveMode::Torque,
        k_shaft: 1.0e6,
        c_shaft: 50.0,
        h: 1.0e-5,
        te_random: true,
        friction_random: true,
        contact_random: true,
        te_mean: 0.0,
        te_amplitude: 5.0e-6,
        te_phase: 0.0,
        te_sigma: 0.71e-6,
        pitch_sigma: 0.0,
        mu0: 0.109,
        mu_sigma: 0.05,
        contact_sigma: 0.1e-3,
        noise_dt: 0.15e-3,
        v_reg: 0.2,
        friction_direction: FrictionDirection::Tangent,
        c_load: 0.0,
    };

    /// True when no random source is on, so every seed gives the same run.
    pub fn is_deterministic(&self) -> bool {
        !self.te_random && !self.friction_random && !self.contact_random && self.pitch_sigma == 0.0
    }

    /// The same parameters with every random source off (the paper's
    /// deterministic case B).
    pub fn deterministic(&self) -> Params {
        Params { te_random: false, friction_random: false, contact_random: false, pitch_sigma: 0.0, ..self.clone() }
    }
}

impl Default for Params {
    fn default() -> Self {
        Params::DEFAULT
    }
}

/// Every parameter of a run: the model's and the seed of its random sources.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamSet {
    pub params: Params,
    /// Seed of every random source [-].
    pub seed: u32,
}

impl ParamSet {
    /// The defaults: [`Params::DEFAULT`] and seed 1.
    pub const DEFAULT: ParamSet = ParamSet { params: Params::DEFAULT, seed: 1 };

    /// `params` with seed 1.
    pub fn new(params: Params) -> ParamSet {
        ParamSet { params, seed: ParamSet::DEFAULT.seed }
    }
}

impl Default for ParamSet {
    fn default() -> Self {
        ParamSet::DEFAULT
    }
}

/// Shape of a tip relief along the path of contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReliefShape {
    /// C = C_a x (ISO 21771: linear tip relief).
    Linear = 1,
    /// C = C_a x^2 (ISO 21771: progressive tip relief, here parabolic).
    Parabolic = 2,
}

impl ReliefShape {
    /// The shape numbered `v` as `pinion.Ca_shape` numbers them.
    pub fn from_number(v: f64) -> Option<Self> {
        [Self::Linear, Self::Parabolic].into_iter().find(|d| *d as i32 as f64 == v)
    }
}

/// Tip relief of one wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TipRelief {
    /// Amount of relief at the tip C_a, along the line of action \[m\] (0: off).
    pub c_a: f64,
    /// Length of relief L_Ca along the path of contact, from the end of the
    /// path at this wheel's tip \[m\].
    pub l_a: f64,
    /// Shape of the relief.
    pub shape: ReliefShape,
}

impl TipRelief {
    /// No relief.
    pub const NONE: TipRelief = TipRelief { c_a: 0.0, l_a: 0.0, shape: ReliefShape::Linear };
}

/// No tooth: the value of a fault's `tooth` when the fault is off.
pub const NO_TOOTH: i32 = -1;

/// A root crack of one tooth (see [`crate::core::crack`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrackFault {
    /// Index of the cracked tooth, 0..z-1, or [`NO_TOOTH`] [-].
    pub tooth: i32,
    /// Crack depth q along its path from the root point of the flank \[m\] (0: no crack).
    pub q: f64,
    /// Crack angle nu between the crack path and the tooth centreline \[rad\].
    pub nu: f64,
}

/// A spall (pit) on the flank of one tooth: a stretch of the profile,
/// given by its roll length L = sqrt(r^2 - r_b^2) (ISO 21771), where a share
/// of the face width carries no load (see [`crate::core::fault`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpallFault {
    /// Index of the spalled tooth, 0..z-1, or [`NO_TOOTH`] [-].
    pub tooth: i32,
    /// Roll length of the spall's start, towards the root \[m\].
    pub l_start: f64,
    /// Extent of the spall in roll length, towards the tip \[m\].
    pub l_len: f64,
    /// Share of the face width lost over the spall [-].
    pub share: f64,
}

/// A broken or chipped tip: the tooth is shortened by `h` (see [`crate::core::fault`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChipFault {
    /// Index of the chipped tooth, 0..z-1, or [`NO_TOOTH`] [-].
    pub tooth: i32,
    /// Height lost at the tip, radially \[m\].
    pub h: f64,
}

/// The tooth faults of one wheel: at most one of each kind, on any teeth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToothFaults {
    pub crack: CrackFault,
    pub spall: SpallFault,
    pub chip: ChipFault,
}

impl ToothFaults {
    /// No fault.
    pub const NONE: ToothFaults = ToothFaults {
        // 45 deg: the crack angle of the crack's table in docs/validation.md (mesh stiffness against depth).
        crack: CrackFault { tooth: NO_TOOTH, q: 0.0, nu: std::f64::consts::FRAC_PI_4 },
        spall: SpallFault { tooth: NO_TOOTH, l_start: 0.0, l_len: 0.0, share: 0.0 },
        chip: ChipFault { tooth: NO_TOOTH, h: 0.0 },
    };
}
