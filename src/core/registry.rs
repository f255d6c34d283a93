//! THE registry of the model's variables: every parameter, input and output
//! with its key, structured name, kind, causality, variability, unit and
//! display unit, bounds, description, a stable value reference and where
//! its value lives.
//!
//! Everything that names a variable is made from [`VARIABLES`]: the FMU's
//! modelDescription.xml, GUID and get/set dispatch, the serialized FMU state,
//! the command line's `--set`, TOML files and `simulate` columns, the report's
//! parameter table and the variable list of docs/variables.md. Value references are
//! written here, one per variable, and never derived from a position;
//! `modelDescription/value_references.txt` (tests/registry.rs) fails a build
//! that changes one.
//!
//! The vocabulary (parameter, input, output; fixed, discrete, continuous) is
//! that of any model description; the FMI layer maps it onto FMI's.

use super::error::ParamError;
use super::integrator::{balanced_load_torque, Outputs};
use super::params::{DriveMode, FrictionDirection, ParamSet, Params, StiffnessModel, T_IN_RATED};
use super::profile::ReliefShape;
use super::Inputs;

/// The type of a variable's value. Every value travels as f64: Integer
/// values as whole numbers, Boolean ones as 0 or 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Set before a run starts, fixed during it.
    Parameter,
    /// Set by the environment at any time.
    Input,
    /// Computed by the model.
    Output,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Discrete,
    Continuous,
}

/// Where a variable's value lives.
#[derive(Clone, Copy)]
pub enum Access {
    /// A parameter: a field of [`ParamSet`].
    Param { get: fn(&ParamSet) -> f64, set: fn(&mut ParamSet, f64) },
    /// An input, with the start value of the operating point (computed:
    /// the load torque that balances the rated drive torque takes a model).
    Input { get: fn(&Inputs) -> f64, set: fn(&mut Inputs, f64), start: fn() -> f64 },
    /// An output, computed from the outputs of the current state; its exact
    /// first time derivative, where the model has one, is [`Var::derivative`].
    Output(fn(&Outputs) -> f64),
}

/// One variable.
#[derive(Clone, Copy)]
pub struct Var {
    pub key: Key,
    /// Value reference: stable, never reused.
    pub vr: u32,
    /// Structured name (FMI name, TOML key, `--set` name, CSV column).
    pub name: &'static str,
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Variability,
    /// SI unit ("" for dimensionless).
    pub unit: &'static str,
    /// Display unit for hosts ("" for none).
    pub display_unit: &'static str,
    /// Inclusive bounds (parameters other than Booleans).
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: &'static str,
    pub access: Access,
    /// An output's exact first time derivative, from the same outputs (an
    /// angle's is its speed, a speed's its acceleration, a displacement's its
    /// velocity, a velocity's its acceleration, the DTE's its rate); None
    /// for every other variable.
    pub derivative: Option<fn(&Outputs) -> f64>,
}

/// Placeholder overwritten by `registry!`.
const KEY_UNSET: Key = Key::TIn;

const fn input(
    vr: u32,
    name: &'static str,
    unit: &'static str,
    display_unit: &'static str,
    description: &'static str,
    access: Access,
) -> Var {
    Var {
        key: KEY_UNSET,
        vr,
        name,
        kind: Kind::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        unit,
        display_unit,
        min: None,
        max: None,
        description,
        access,
        derivative: None,
    }
}

const fn output(
    vr: u32,
    name: &'static str,
    kind: Kind,
    unit: &'static str,
    display_unit: &'static str,
    description: &'static str,
    get: fn(&Outputs) -> f64,
) -> Var {
    let variability = match kind {
        Kind::Real => Variability::Continuous,
        _ => Variability::Discrete,
    };
    Var {
        key: KEY_UNSET,
        vr,
        name,
        kind,
        causality: Causality::Output,
        variability,
        unit,
        display_unit,
        min: None,
        max: None,
        description,
        access: Access::Output(get),
        derivative: None,
    }
}

impl Var {
    /// The output with the exact first derivative `d`.
    const fn with_derivative(self, d: fn(&Outputs) -> f64) -> Var {
        Var { derivative: Some(d), ..self }
    }
}

#[allow(clippy::too_many_arguments)] // one argument per column of the table
const fn param(
    vr: u32,
    name: &'static str,
    kind: Kind,
    unit: &'static str,
    display_unit: &'static str,
    bounds: Option<(f64, f64)>,
    description: &'static str,
    get: fn(&ParamSet) -> f64,
    set: fn(&mut ParamSet, f64),
) -> Var {
    let (min, max) = match bounds {
        Some((a, b)) => (Some(a), Some(b)),
        None => (None, None),
    };
    Var {
        key: KEY_UNSET,
        vr,
        name,
        kind,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        unit,
        display_unit,
        min,
        max,
        description,
        access: Access::Param { get, set },
        derivative: None,
    }
}

/// A Real output `o.$path`, optionally with its exact first derivative `o.$dpath`.
macro_rules! real_out {
    ($vr:literal, $name:literal, $unit:literal, $du:literal, $desc:expr, $($f:ident).+) => {
        output($vr, $name, Kind::Real, $unit, $du, $desc, |o| o.$($f).+)
    };
    ($vr:literal, $name:literal, $unit:literal, $du:literal, $desc:expr, $($f:ident).+; d = $($d:ident).+) => {
        output($vr, $name, Kind::Real, $unit, $du, $desc, |o| o.$($f).+).with_derivative(|o| o.$($d).+)
    };
}

/// A parameter stored in the field `s.$path` of a [`ParamSet`].
macro_rules! field {
    ($vr:literal, $name:literal, Real, $unit:literal, $du:literal, $min:expr, $max:expr, $desc:expr, $($f:ident).+) => {
        param($vr, $name, Kind::Real, $unit, $du, Some(($min, $max)), $desc, |s| s.$($f).+, |s, v| s.$($f).+ = v)
    };
    ($vr:literal, $name:literal, Integer, $min:expr, $max:expr, $desc:expr, $($f:ident).+) => {
        param($vr, $name, Kind::Integer, "", "", Some(($min, $max)), $desc, |s| s.$($f).+ as f64, |s, v| s.$($f).+ = v as _)
    };
    ($vr:literal, $name:literal, Boolean, $desc:expr, $($f:ident).+) => {
        param($vr, $name, Kind::Boolean, "", "", None, $desc, |s| if s.$($f).+ { 1.0 } else { 0.0 }, |s, v| s.$($f).+ = v != 0.0)
    };
}

/// The key enum and the table, from one list: `Key: entry,`.
macro_rules! registry {
    ($($key:ident: $var:expr,)*) => {
        /// The typed key of every variable, in the order of [`VARIABLES`].
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Key { $($key),* }

        /// Every variable in ModelVariables order: inputs, outputs, parameters.
        pub static VARIABLES: &[Var] = &[$(Var { key: Key::$key, ..$var }),*];
    };
}

registry! {
    TIn: input(1, "T_in", "N.m", "", "Drive torque on the pinion (torque-driven mode, drive.mode = 1)",
        Access::Input { get: |u| u.t_in, set: |u, v| u.t_in = v, start: || T_IN_RATED }),
    TLoad: input(2, "T_load", "N.m", "",
        "Load torque on the gear, opposing its rotation; the start value balances T_in = 2340.7 N.m at 2000 rpm (T_in r_bg / r_bp less the mean friction loss)",
        Access::Input { get: |u| u.t_load, set: |u, v| u.t_load = v, start: rated_load_torque }),
    OmegaIn: input(3, "omega_in", "rad/s", "rpm", "Speed of the input shaft's far end (speed-driven mode, drive.mode = 2)",
        Access::Input { get: |u| u.omega_in, set: |u, v| u.omega_in = v, start: || Params::DEFAULT.omega0 }),

    PinionTheta: real_out!(10, "pinion.theta", "rad", "deg", "Rotation of the pinion (positive in its running direction)", pinion.theta; d = pinion.omega),
    PinionOmega: real_out!(11, "pinion.omega", "rad/s", "rpm", "Speed of the pinion", pinion.omega; d = pinion.alpha),
    PinionAlpha: real_out!(12, "pinion.alpha", "rad/s2", "", "Angular acceleration of the pinion", pinion.alpha),
    PinionX: real_out!(13, "pinion.x", "m", "um", "Displacement of the pinion along x (line of centres)", pinion.x; d = pinion.vx),
    PinionY: real_out!(14, "pinion.y", "m", "um", "Displacement of the pinion along y", pinion.y; d = pinion.vy),
    PinionVx: real_out!(15, "pinion.vx", "m/s", "", "Velocity of the pinion along x", pinion.vx; d = pinion.ax),
    PinionVy: real_out!(16, "pinion.vy", "m/s", "", "Velocity of the pinion along y", pinion.vy; d = pinion.ay),
    PinionAx: real_out!(17, "pinion.ax", "m/s2", "", "Acceleration of the pinion along x", pinion.ax),
    PinionAy: real_out!(18, "pinion.ay", "m/s2", "", "Acceleration of the pinion along y", pinion.ay),
    PinionFbx: real_out!(19, "pinion.Fbx", "N", "", "Support (bearing) force on the pinion along x", pinion.fbx),
    PinionFby: real_out!(20, "pinion.Fby", "N", "", "Support (bearing) force on the pinion along y", pinion.fby),
    GearTheta: real_out!(30, "gear.theta", "rad", "deg", "Rotation of the gear (positive in its running direction)", gear.theta; d = gear.omega),
    GearOmega: real_out!(31, "gear.omega", "rad/s", "rpm", "Speed of the gear", gear.omega; d = gear.alpha),
    GearAlpha: real_out!(32, "gear.alpha", "rad/s2", "", "Angular acceleration of the gear", gear.alpha),
    GearX: real_out!(33, "gear.x", "m", "um", "Displacement of the gear along x (line of centres)", gear.x; d = gear.vx),
    GearY: real_out!(34, "gear.y", "m", "um", "Displacement of the gear along y", gear.y; d = gear.vy),
    GearVx: real_out!(35, "gear.vx", "m/s", "", "Velocity of the gear along x", gear.vx; d = gear.ax),
    GearVy: real_out!(36, "gear.vy", "m/s", "", "Velocity of the gear along y", gear.vy; d = gear.ay),
    GearAx: real_out!(37, "gear.ax", "m/s2", "", "Acceleration of the gear along x", gear.ax),
    GearAy: real_out!(38, "gear.ay", "m/s2", "", "Acceleration of the gear along y", gear.ay),
    GearFbx: real_out!(39, "gear.Fbx", "N", "", "Support (bearing) force on the gear along x", gear.fbx),
    GearFby: real_out!(40, "gear.Fby", "N", "", "Support (bearing) force on the gear along y", gear.fby),
    MeshDte: real_out!(50, "mesh.dte", "m", "um", "Dynamic transmission error along the line of action", mesh.dte; d = mesh.dte_rate),
    MeshForce: real_out!(51, "mesh.force", "N", "", "Total normal mesh force (negative on the back flank)", mesh.force),
    MeshFriction: real_out!(52, "mesh.friction", "N", "", "Total friction force", mesh.friction),
    MeshStiffness: real_out!(53, "mesh.stiffness", "N/m", "", "Mesh stiffness (sum over the pairs in mesh)", mesh.stiffness),
    MeshTe: real_out!(54, "mesh.te", "m", "um", "Transmission error excitation e(t), harmonic plus random", mesh.te),
    MeshMu: real_out!(55, "mesh.mu", "", "", "Friction coefficient mu(t)", mesh.mu),
    MeshS: real_out!(56, "mesh.s", "m", "mm", "Contact position of the pair nearest the pitch point, from the pitch point", mesh.s),
    MeshKv: real_out!(57, "mesh.kv", "", "", "Dynamic factor: total normal force over the static one (drive torque / r_bp)", kv),
    MeshF: real_out!(58, "mesh.f", "Hz", "", "Mesh frequency z_p omega_p / (2 pi)", f_mesh),
    MeshContact: output(59, "mesh.contact", Kind::Integer, "", "", "Contact state: 1 drive flank, 0 contact lost, -1 back flank",
        |o| o.mesh.contact as f64),
    MeshNPairs: output(60, "mesh.n_pairs", Kind::Integer, "", "", "Number of tooth pairs in the contact zone", |o| o.mesh.n_pairs as f64),
    ShaftTorque: real_out!(70, "shaft.torque", "N.m", "",
        "Drive torque on the pinion: T_in (torque-driven) or the input-shaft torque (speed-driven)", mesh.drive_torque),

    GeometryModule: field!(100, "geometry.module", Real, "m", "mm", 1e-4, 0.1, "Module m", params.module),
    GeometryAlpha0: field!(101, "geometry.alpha0", Real, "rad", "deg", 0.17, 0.62, "Standard pressure angle alpha0", params.alpha0),
    GeometryB: field!(102, "geometry.b", Real, "m", "mm", 1e-4, 2.0, "Face width b", params.b),
    GeometryHa: field!(103, "geometry.ha", Real, "", "", 0.5, 1.5, "Addendum coefficient h_a*", params.h_a),
    GeometryHf: field!(104, "geometry.hf", Real, "", "", 0.8, 1.6, "Dedendum coefficient h_f* (addendum of the generating rack)", params.h_f),
    GeometryRho: field!(105, "geometry.rho", Real, "", "", 0.0, 0.5, "Tip radius coefficient of the generating rack rho_fP*", params.rho_f),
    MaterialE: field!(106, "material.E", Real, "Pa", "", 1e9, 1e12, "Young's modulus E of both wheels", params.e_mod),
    MaterialNu: field!(107, "material.nu", Real, "", "", 0.0, 0.49, "Poisson's ratio nu of both wheels", params.nu),
    MeshModel: param(108, "mesh.model", Kind::Integer, "", "", Some((1.0, 2.0)),
        "Single-pair stiffness: 1 potential energy method, 2 ISO 6336-1 method B",
        |s| s.params.stiffness_model as i32 as f64,
        |s, v| s.params.stiffness_model = if v == 2.0 { StiffnessModel::Iso6336 } else { StiffnessModel::PotentialEnergy }),
    MeshZeta: field!(109, "mesh.zeta", Real, "", "", 0.0, 1.0, "Mesh damping ratio zeta_m", params.zeta_mesh),
    BearingZeta: field!(110, "bearing.zeta", Real, "", "", 0.0, 1.0, "Support damping ratio zeta_b", params.zeta_bearing),
    MeshBacklash: field!(111, "mesh.backlash", Real, "m", "um", 0.0, 0.01, "Total backlash along the line of action", params.backlash),
    InitOmega: field!(112, "init.omega", Real, "rad/s", "rpm", -1e4, 1e4, "Initial pinion speed (negative: turning backwards)", params.omega0),
    DriveMode: param(113, "drive.mode", Kind::Integer, "", "", Some((1.0, 2.0)),
        "Drive mode: 1 torque-driven (T_in on the pinion), 2 speed-driven (omega_in through the input shaft)",
        |s| s.params.drive_mode as i32 as f64,
        |s, v| s.params.drive_mode = if v == 2.0 { DriveMode::Speed } else { DriveMode::Torque }),
    ShaftK: field!(114, "shaft.k", Real, "N.m/rad", "", 1.0, 1e12, "Torsional stiffness of the input shaft (speed-driven mode)", params.k_shaft),
    ShaftC: field!(115, "shaft.c", Real, "N.m.s/rad", "", 0.0, 1e9, "Torsional damping of the input shaft (speed-driven mode)", params.c_shaft),
    SolverH: field!(116, "solver.h", Real, "s", "", 1e-9, 1e-3, "Fixed RK4 step h", params.h),
    Seed: field!(117, "seed", Integer, 0.0, 2147483647.0, "Seed of every random source", seed),
    TeRandom: field!(118, "te.random", Boolean, "Random transmission error xi_e on", params.te_random),
    FrictionRandom: field!(119, "friction.random", Boolean, "Random friction coefficient xi_mu on", params.friction_random),
    ContactRandom: field!(120, "contact.random", Boolean, "Random contact position xi_s on", params.contact_random),
    TeMean: field!(121, "te.mean", Real, "m", "um", -1e-3, 1e-3, "Mean transmission error e_m", params.te_mean),
    TeAmplitude: field!(122, "te.amplitude", Real, "m", "um", 0.0, 1e-3,
        "Amplitude E of the transmission error harmonic E sin(z_p theta_p + phi)", params.te_amplitude),
    TePhase: field!(123, "te.phase", Real, "rad", "deg", -1e3, 1e3, "Phase phi of the transmission error harmonic", params.te_phase),
    TeSigma: field!(124, "te.sigma", Real, "m", "um", 0.0, 1e-3, "Standard deviation of the random transmission error xi_e", params.te_sigma),
    TePitchSigma: field!(125, "te.pitch_sigma", Real, "m", "um", 0.0, 1e-3,
        "Standard deviation of the per-tooth pitch deviations (0: off)", params.pitch_sigma),
    FrictionMu0: field!(126, "friction.mu0", Real, "", "", 0.0, 1.0, "Mean friction coefficient mu_0", params.mu0),
    FrictionSigma: field!(127, "friction.sigma", Real, "", "", 0.0, 1.0, "Standard deviation sigma_mu of the friction coefficient", params.mu_sigma),
    ContactSigma: field!(128, "contact.sigma", Real, "m", "um", 0.0, 0.01,
        "Standard deviation of the independent contact-position noise", params.contact_sigma),
    NoiseDt: field!(129, "noise.dt", Real, "s", "", 1e-7, 1.0,
        "Sample interval of the random processes (linear interpolation between samples)", params.noise_dt),
    LoadC: field!(130, "load.c", Real, "N.m.s/rad", "", 0.0, 1e6,
        "Speed-regulating load damping: the gear feels T_load + load.c (omega_g - init.omega z_p/z_g)", params.c_load),
    FrictionVReg: field!(131, "friction.v_reg", Real, "m/s", "", 1e-6, 10.0,
        "Sliding speed below which the friction direction is smoothed", params.v_reg),
    PinionZ: field!(132, "pinion.z", Integer, 12.0, 400.0, "Number of teeth of the pinion", params.pinion.z),
    PinionXShift: field!(133, "pinion.x_shift", Real, "", "", -0.8, 1.2, "Profile shift coefficient of the pinion", params.pinion.x_shift),
    PinionM: field!(134, "pinion.m", Real, "kg", "", 1e-3, 1e5, "Mass of the pinion", params.pinion.mass),
    PinionI: field!(135, "pinion.I", Real, "kg.m2", "", 1e-8, 1e5, "Polar moment of inertia of the pinion", params.pinion.inertia),
    PinionRHub: field!(136, "pinion.r_hub", Real, "m", "mm", 1e-4, 10.0,
        "Hub (bore) radius of the pinion for the fillet-foundation compliance", params.pinion.r_hub),
    PinionKx: field!(137, "pinion.k_x", Real, "N/m", "", 1e3, 1e13, "Support stiffness of the pinion along x (line of centres)", params.pinion.k_x),
    PinionKy: field!(138, "pinion.k_y", Real, "N/m", "", 1e3, 1e13, "Support stiffness of the pinion along y", params.pinion.k_y),
    GearZ: field!(139, "gear.z", Integer, 12.0, 400.0, "Number of teeth of the gear", params.gear.z),
    GearXShift: field!(140, "gear.x_shift", Real, "", "", -0.8, 1.2, "Profile shift coefficient of the gear", params.gear.x_shift),
    GearM: field!(141, "gear.m", Real, "kg", "", 1e-3, 1e5, "Mass of the gear", params.gear.mass),
    GearI: field!(142, "gear.I", Real, "kg.m2", "", 1e-8, 1e5, "Polar moment of inertia of the gear", params.gear.inertia),
    GearRHub: field!(143, "gear.r_hub", Real, "m", "mm", 1e-4, 10.0,
        "Hub (bore) radius of the gear for the fillet-foundation compliance", params.gear.r_hub),
    GearKx: field!(144, "gear.k_x", Real, "N/m", "", 1e3, 1e13, "Support stiffness of the gear along x (line of centres)", params.gear.k_x),
    GearKy: field!(145, "gear.k_y", Real, "N/m", "", 1e3, 1e13, "Support stiffness of the gear along y", params.gear.k_y),
    FrictionDirection: param(146, "friction.direction", Kind::Integer, "", "", Some((1.0, 3.0)),
        "Friction force direction: 1 perpendicular to the line of action (the flanks' tangent), 2 along the line of action, 3 as the paper's eq. (1) prints it, (sin, -cos) of the pressure angle (2 and 3 are ablations)",
        |s| s.params.friction_direction as i32 as f64,
        |s, v| s.params.friction_direction = FrictionDirection::from_number(v).unwrap_or(FrictionDirection::Tangent)),
    PinionTipRelief: field!(147, "pinion.C_a", Real, "m", "um", 0.0, 1e-3,
        "Tip relief C_a of the pinion along the line of action (ISO 21771; 0: off)", params.pinion.tip_relief.c_a),
    PinionTipReliefLength: field!(148, "pinion.L_Ca", Real, "m", "mm", 0.0, 0.1,
        "Length of the pinion's tip relief along the path of contact, from the end of contact at the pinion tip (at most the path of contact g_alpha)",
        params.pinion.tip_relief.l_a),
    PinionTipReliefShape: param(149, "pinion.Ca_shape", Kind::Integer, "", "", Some((1.0, 2.0)),
        "Shape of the pinion's tip relief along the path of contact: 1 linear, 2 parabolic",
        |s| s.params.pinion.tip_relief.shape as i32 as f64,
        |s, v| s.params.pinion.tip_relief.shape = ReliefShape::from_number(v).unwrap_or(ReliefShape::Linear)),
    GearTipRelief: field!(150, "gear.C_a", Real, "m", "um", 0.0, 1e-3,
        "Tip relief C_a of the gear along the line of action (ISO 21771; 0: off)", params.gear.tip_relief.c_a),
    GearTipReliefLength: field!(151, "gear.L_Ca", Real, "m", "mm", 0.0, 0.1,
        "Length of the gear's tip relief along the path of contact, from the start of contact at the gear tip (at most the path of contact g_alpha)",
        params.gear.tip_relief.l_a),
    GearTipReliefShape: param(152, "gear.Ca_shape", Kind::Integer, "", "", Some((1.0, 2.0)),
        "Shape of the gear's tip relief along the path of contact: 1 linear, 2 parabolic",
        |s| s.params.gear.tip_relief.shape as i32 as f64,
        |s, v| s.params.gear.tip_relief.shape = ReliefShape::from_number(v).unwrap_or(ReliefShape::Linear)),
    PinionSpallTooth: field!(153, "pinion.spall.tooth", Integer, -1.0, 399.0,
        "Index of the pinion tooth with a spall (pit) on its flank, 0 to pinion.z - 1 (-1: no spall)", params.pinion.faults.spall.tooth),
    PinionSpallL: field!(154, "pinion.spall.L", Real, "m", "mm", 0.0, 1.0,
        "Root end of the spall on the pinion tooth's flank, as a roll length sqrt(r^2 - r_b^2) (within the active profile)",
        params.pinion.faults.spall.l_start),
    PinionSpallDl: field!(155, "pinion.spall.dL", Real, "m", "mm", 0.0, 1.0,
        "Extent of the pinion's spall in roll length, from pinion.spall.L towards the tip (within the active profile)", params.pinion.faults.spall.l_len),
    PinionSpallShare: field!(156, "pinion.spall.share", Real, "", "", 0.0, 1.0,
        "Share of the face width the pinion's spall takes from the contact where the contact lies on it", params.pinion.faults.spall.share),
    PinionChipTooth: field!(157, "pinion.chip.tooth", Integer, -1.0, 399.0,
        "Index of the pinion tooth with a chipped or broken tip, 0 to pinion.z - 1 (-1: none)", params.pinion.faults.chip.tooth),
    PinionChipH: field!(158, "pinion.chip.h", Real, "m", "mm", 0.0, 0.1,
        "Height lost at the chipped pinion tooth's tip, radially (at most the addendum)", params.pinion.faults.chip.h),
    GearSpallTooth: field!(159, "gear.spall.tooth", Integer, -1.0, 399.0,
        "Index of the gear tooth with a spall (pit) on its flank, 0 to gear.z - 1 (-1: no spall)", params.gear.faults.spall.tooth),
    GearSpallL: field!(160, "gear.spall.L", Real, "m", "mm", 0.0, 1.0,
        "Root end of the spall on the gear tooth's flank, as a roll length sqrt(r^2 - r_b^2) (within the active profile)",
        params.gear.faults.spall.l_start),
    GearSpallDl: field!(161, "gear.spall.dL", Real, "m", "mm", 0.0, 1.0,
        "Extent of the gear's spall in roll length, from gear.spall.L towards the tip (within the active profile)", params.gear.faults.spall.l_len),
    GearSpallShare: field!(162, "gear.spall.share", Real, "", "", 0.0, 1.0,
        "Share of the face width the gear's spall takes from the contact where the contact lies on it", params.gear.faults.spall.share),
    GearChipTooth: field!(163, "gear.chip.tooth", Integer, -1.0, 399.0,
        "Index of the gear tooth with a chipped or broken tip, 0 to gear.z - 1 (-1: none)", params.gear.faults.chip.tooth),
    GearChipH: field!(164, "gear.chip.h", Real, "m", "mm", 0.0, 0.1,
        "Height lost at the chipped gear tooth's tip, radially (at most the addendum)", params.gear.faults.chip.h),
    PinionCrackTooth: field!(165, "pinion.crack.tooth", Integer, -1.0, 399.0,
        "Index of the pinion tooth with a root crack, 0 to pinion.z - 1 (-1: none)", params.pinion.faults.crack.tooth),
    PinionCrackQ: field!(166, "pinion.crack.q", Real, "m", "mm", 0.0, 0.1,
        "Depth of the pinion tooth's root crack along its path from the root of the flank (at most where its tip reaches the tooth centreline)",
        params.pinion.faults.crack.q),
    PinionCrackNu: field!(167, "pinion.crack.nu", Real, "rad", "deg", 0.0, std::f64::consts::FRAC_PI_2,
        "Angle of the pinion tooth's root crack from the tooth centreline, in (0, pi/2]", params.pinion.faults.crack.nu),
    GearCrackTooth: field!(168, "gear.crack.tooth", Integer, -1.0, 399.0,
        "Index of the gear tooth with a root crack, 0 to gear.z - 1 (-1: none)", params.gear.faults.crack.tooth),
    GearCrackQ: field!(169, "gear.crack.q", Real, "m", "mm", 0.0, 0.1,
        "Depth of the gear tooth's root crack along its path from the root of the flank (at most where its tip reaches the tooth centreline)",
        params.gear.faults.crack.q),
    GearCrackNu: field!(170, "gear.crack.nu", Real, "rad", "deg", 0.0, std::f64::consts::FRAC_PI_2,
        "Angle of the gear tooth's root crack from the tooth centreline, in (0, pi/2]", params.gear.faults.crack.nu),
}

/// The load torque [N m] that balances the rated drive torque at the
/// default initial speed (2000 rpm), rounded to 1e-6 N m so that the start
/// value in modelDescription.xml (and the GUID) does not depend on the last
/// bits of the platform's libm. The start value of `T_load`: the standalone
/// FMU stays at the paper's operating point.
pub fn rated_load_torque() -> f64 {
    let p = Params::DEFAULT;
    let t = balanced_load_torque(&p, T_IN_RATED, p.omega0).expect("the default parameters are valid");
    format!("{t:.6}").parse().expect("a formatted f64 parses")
}

impl Key {
    /// The variable of this key.
    pub fn var(self) -> &'static Var {
        &VARIABLES[self as usize]
    }

    /// Its structured name.
    pub fn name(self) -> &'static str {
        self.var().name
    }
}

/// The variable called `name`.
pub fn by_name(name: &str) -> Option<&'static Var> {
    VARIABLES.iter().find(|v| v.name == name)
}

/// The variables of one causality, in registry order.
pub fn of(causality: Causality) -> impl Iterator<Item = &'static Var> {
    VARIABLES.iter().filter(move |v| v.causality == causality)
}

/// Every parameter, in registry order (the order of the serialized FMU state).
pub fn parameters() -> impl Iterator<Item = &'static Var> {
    of(Causality::Parameter)
}

/// The inputs' start values: the rated drive torque, the load that balances
/// it (a model is built: about 1 ms) and the default speed.
pub fn start_inputs() -> Inputs {
    let mut u = Inputs::default();
    for v in of(Causality::Input) {
        if let Access::Input { set, start, .. } = v.access {
            set(&mut u, start());
        }
    }
    u
}

impl Var {
    /// The value of a parameter in `s`; None for other variables.
    pub fn param_value(&self, s: &ParamSet) -> Option<f64> {
        match self.access {
            Access::Param { get, .. } => Some(get(s)),
            _ => None,
        }
    }

    /// Checks `v` against this variable's kind and bounds.
    pub fn check(&self, v: f64) -> Result<(), ParamError> {
        let name = self.name;
        if !v.is_finite() {
            return Err(ParamError::NotFinite { name, value: v });
        }
        if self.kind != Kind::Real && v.fract() != 0.0 {
            return Err(ParamError::NotWhole { name, value: v });
        }
        if let (Some(min), Some(max)) = (self.min, self.max) {
            if v < min || v > max {
                return Err(ParamError::OutOfBounds { name, value: v, min, max, unit: self.unit });
            }
        }
        Ok(())
    }

    /// Checks `v` and stores it in `s` (parameters only).
    pub fn set_param(&self, s: &mut ParamSet, v: f64) -> Result<(), ParamError> {
        let Access::Param { set, .. } = self.access else {
            let role = if self.causality == Causality::Input { "input" } else { "output" };
            return Err(ParamError::NotAParameter { name: self.name, role });
        };
        self.check(v)?;
        set(s, v);
        Ok(())
    }
}

impl ParamSet {
    /// The value of parameter `key`.
    pub fn get(&self, key: Key) -> f64 {
        key.var().param_value(self).unwrap_or(f64::NAN)
    }

    /// Sets parameter `key`, checked against its kind and bounds.
    pub fn set(&mut self, key: Key, v: f64) -> Result<(), ParamError> {
        key.var().set_param(self, v)
    }

    /// Sets the parameter called `name`.
    pub fn set_by_name(&mut self, name: &str, v: f64) -> Result<(), ParamError> {
        by_name(name).ok_or_else(|| ParamError::Unknown(name.to_string()))?.set_param(self, v)
    }

    /// The value of the parameter called `name`.
    pub fn get_by_name(&self, name: &str) -> Option<f64> {
        by_name(name)?.param_value(self)
    }

    /// Checks every value against its bounds (fields set directly bypass
    /// [`ParamSet::set`]). Checks that need the geometry (contact ratio,
    /// undercut) are made by [`crate::core::geometry::Geometry::new`].
    pub fn validate(&self) -> Result<(), ParamError> {
        parameters().try_for_each(|v| v.check(v.param_value(self).unwrap_or(f64::NAN)))
    }
}

impl Params {
    /// Checks every model parameter against its bounds (see [`ParamSet::validate`]).
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamSet::new(self.clone()).validate()
    }

    /// Sets the parameter `key` (not the seed), checked.
    pub fn set(&mut self, key: Key, v: f64) -> Result<(), ParamError> {
        let mut s = ParamSet::new(self.clone());
        s.set(key, v)?;
        *self = s.params;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_index_the_table_and_names_are_unique() {
        for (i, v) in VARIABLES.iter().enumerate() {
            assert_eq!(v.key as usize, i, "{}", v.name);
            assert_eq!(v.key.var().name, v.name);
            assert_eq!(VARIABLES.iter().filter(|w| w.name == v.name).count(), 1, "{}", v.name);
            assert_eq!(VARIABLES.iter().filter(|w| w.vr == v.vr).count(), 1, "vr {}", v.vr);
        }
    }

    #[test]
    fn defaults_lie_within_their_bounds_and_round_trip() {
        let d = ParamSet::DEFAULT;
        d.validate().unwrap();
        for v in parameters() {
            let x = v.param_value(&d).unwrap();
            let mut s = d.clone();
            v.set_param(&mut s, x).unwrap();
            assert_eq!(s, d, "{}", v.name);
        }
        let mut s = d.clone();
        s.set(Key::PinionZ, 31.0).unwrap();
        assert_eq!(s.params.pinion.z, 31);
        assert!(matches!(s.set(Key::PinionZ, 31.5), Err(ParamError::NotWhole { .. })));
        assert!(matches!(s.set(Key::SolverH, 1.0), Err(ParamError::OutOfBounds { .. })));
        assert!(matches!(s.set(Key::TIn, 1.0), Err(ParamError::NotAParameter { .. })));
        assert!(matches!(s.set_by_name("pinion.zz", 1.0), Err(ParamError::Unknown(_))));
    }
}
