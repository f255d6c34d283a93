//! The settings of a study, typed once: the table [`StudySettings`] (one
//! row per setting: its default, flag, keyword, unit, allowed values and
//! doc; [`crate::registry`]), and the checked [`StudyConfig`] it becomes
//! through one `TryFrom`.

use crate::error::SettingsError;
use crate::run::RunSpec;
use crate::settings::{finite, grid_steps, run_length, Naming, Span};
use crate::{Case, StudyError};
use gearpair::core::{Key, Model, Params, T_IN_RATED};

/// Speed-regulating load damping of the study [N m s/rad]: the paper runs at
/// a constant 2000 rpm, which a torque-driven free pair only keeps on average;
/// random friction torque makes its speed a random walk that smears the mesh
/// lines. c_L = J_g,eq / tau with J_g,eq = I_g + I_p (z_g/z_p)^2 = 0.153 kg m^2
/// and tau = 50 ms holds the mean speed and leaves every mode above 300 Hz alone.
pub const STUDY_LOAD_C: f64 = 3.0;

/// Steps the step study tries by default \[s\]: from 1 us to the paper's 0.15 ms.
pub const DEFAULT_STEPS: [f64; 9] = [1e-6, 2e-6, 5e-6, 1e-5, 2e-5, 4e-5, 6e-5, 1e-4, PAPER_STEP];

/// The paper's RK4 step (section 4) \[s\].
pub const PAPER_STEP: f64 = 0.15e-3;

/// Time history kept for the figures \[s\].
pub const SNIPPET: f64 = 0.03;

/// The output folder of `gearpair study` and of the main job.
pub const OUT: &str = "report";

crate::settings! {
    /// The settings of a study as a front end takes them (the flags of
    /// `gearpair study`, the keyword arguments of `gearpair.study`), before
    /// they are checked: one row per setting, its default the command
    /// line's. [`StudyConfig::try_from`] checks them.
    pub struct StudySettings, key StudyKey {
        /// Most realisations per random case (realisations are added until every sigma is known within --tol)
        realisations: usize = 64, Realisations, "--realisations",
            unit "", allowed ">= 2, seed + realisations <= 2^31 - 1", unset "";
        /// Fewest realisations per random case
        min_realisations: usize = 12, MinRealisations, "--min-realisations",
            unit "", allowed ">= 2 (capped at realisations)", unset "";
        /// Realisations added at a time after the fewest, until --tol is met (more keep more Dask workers busy)
        batch: usize = 8, Batch, "--batch", unit "", allowed ">= 1", unset "";
        /// Target relative 95% half-width of every sigma
        tol: f64 = 0.02, Tol, "--tol", unit "", allowed "> 0", unset "";
        /// Record length per realisation after the transient [s]
        duration: f64 = 2.0, Duration, "--duration",
            unit "s", allowed "> 0, at most 2^30 steps of solver.h and 2^23 samples", unset "";
        /// Start-up transient left out [s] (default: from the slowest damped mode)
        discard: Option<f64> = None, Discard, "--discard",
            unit "s", allowed ">= 0, at most 2^30 steps of solver.h",
            unset "the settling time of the slowest damped mode (to 1e-3), rounded up to 10 ms, at least 50 ms";
        /// Output interval [s]
        interval: f64 = 1e-5, Interval, "--interval", unit "s", allowed "> 0, at most 2^30 steps of solver.h", unset "";
        /// Base seed: realisation r uses seed + r
        seed: u32 = 1, Seed, "--seed", unit "", allowed "seed + realisations <= 2^31 - 1", unset "";
        /// Cases to run, comma-separated, from A, B, C, D
        cases: Vec<Case> = Case::ALL.to_vec(), Cases, "--cases", unit "", allowed "A, B, C, D (at least one)", unset "";
        /// Drive torque on the pinion [N m]
        t_in: f64 = T_IN_RATED, TIn, "--t-in", unit "N m", allowed "finite", unset "";
        /// Welch segment length [samples], a power of two
        nperseg: usize = 16384, Nperseg, "--nperseg",
            unit "samples", allowed "a power of two >= 8 (halved for a record too short)", unset "";
        /// Leave the step-size study out of the report
        step_study: bool = true, StepStudy, "--no-step-study", unit "", allowed "true, false", unset "";
        /// Leave out cases A and C at the te.sigma that reproduces Table 4's rise
        calibration: bool = true, Calibration, "--no-calibration", unit "", allowed "true, false", unset "";
        /// Leave out cases A and C with the other friction directions (friction.direction ablation)
        ablation: bool = true, Ablation, "--no-ablation", unit "", allowed "true, false", unset "";
        /// Multiples of te.sigma for the sensitivity of case A's rise (comma-separated; 0 or empty list: none)
        te_sigma_scan: Vec<f64> = vec![2.0, 4.0, 8.0], TeSigmaScan, "--te-sigma-scan",
            unit "", allowed ">= 0 each, te.sigma times each within te.sigma's bounds", unset "";
    }
}

/// The study's base parameters: the defaults with `load.c` = [`STUDY_LOAD_C`]
/// (a dynamometer holding the operating point); `--set load.c=0` undoes it.
pub fn study_base_params() -> Params {
    Params { c_load: STUDY_LOAD_C, ..Params::default() }
}

/// Settings of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyConfig {
    /// Base parameters (each case switches the random sources).
    pub params: Params,
    /// Cases to run.
    pub cases: Vec<Case>,
    /// Realisation r uses seed = base_seed + r.
    pub base_seed: u32,
    /// Fewest realisations of a random case.
    pub min_realisations: usize,
    /// Most realisations of a random case.
    pub max_realisations: usize,
    /// Realisations are added in batches of this many.
    pub batch: usize,
    /// Target relative half-width of every sigma's 95 % confidence interval.
    pub rel_tol: f64,
    /// How each realisation is run, as set (the transient and the load
    /// torque may be left to the study: [`StudyConfig::resolve`]).
    pub run: RunSettings,
    /// Step sizes of the step-size study in the report (empty: none).
    pub step_sizes: Vec<f64>,
    /// Multiples of te.sigma for the sensitivity of case A's rise over B
    /// (empty: none).
    pub te_sigma_scan: Vec<f64>,
    /// Run cases A and C again at the te.sigma that gives Table 4's rise.
    pub calibrate: bool,
    /// Run cases A and C again with every other friction direction.
    pub friction_ablation: bool,
    /// Show a progress bar on stderr (hidden anyway when stderr is not a terminal).
    pub progress: bool,
}

/// How each realisation is to be run, before the study resolves what is
/// left unset ([`RunSettings::spec`] makes the [`RunSpec`] it runs).
#[derive(Clone, Debug, PartialEq)]
pub struct RunSettings {
    /// Drive torque on the pinion T_in [N m].
    pub t_in: f64,
    /// Load torque on the gear [N m]; None: from case B's dynamic balance.
    pub t_load: Option<f64>,
    /// Start-up transient left out \[s\]; None: [`auto_discard`].
    pub t_discard: Option<f64>,
    /// Length of the record kept after the transient \[s\].
    pub t_record: f64,
    /// Output interval \[s\].
    pub dt_sample: f64,
    /// Welch segment length \[samples\], a power of two (shortened for a short record).
    pub nperseg: usize,
    /// Length of the time history kept for the figures \[s\].
    pub t_snippet: f64,
}

impl RunSettings {
    /// The run with the transient, the load torque and the segment length resolved.
    pub fn spec(&self, t_discard: f64, t_load: f64, nperseg: usize) -> RunSpec {
        RunSpec {
            t_in: self.t_in,
            t_load,
            t_discard,
            t_record: self.t_record,
            dt_sample: self.dt_sample,
            nperseg,
            t_snippet: self.t_snippet,
        }
    }
}

/// The transient and the Welch segment length a study runs with ([`StudyConfig::resolve`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resolved {
    pub t_discard: f64,
    pub nperseg: usize,
}

impl StudyConfig {
    /// The defaults ([`StudySettings::default`]) on parameters `params`;
    /// the transient and the load torque are resolved when the study runs.
    pub fn defaults(params: Params) -> StudyConfig {
        let d = StudySettings::default();
        StudyConfig {
            params,
            cases: d.cases,
            base_seed: d.seed,
            min_realisations: d.min_realisations,
            max_realisations: d.realisations,
            batch: d.batch,
            rel_tol: d.tol,
            run: RunSettings {
                t_in: d.t_in,
                t_load: None,
                t_discard: d.discard,
                t_record: d.duration,
                dt_sample: d.interval,
                nperseg: d.nperseg,
                t_snippet: SNIPPET,
            },
            step_sizes: DEFAULT_STEPS.to_vec(),
            te_sigma_scan: d.te_sigma_scan,
            calibrate: d.calibration,
            friction_ablation: d.ablation,
            progress: true,
        }
    }

    /// Checks the settings, and resolves the transient (unset:
    /// [`auto_discard`]) and the segment length (shortened for a record too short).
    pub fn resolve(&self, model: &Model) -> Result<Resolved, StudyError> {
        let t_discard = self.run.t_discard.unwrap_or_else(|| auto_discard(model));
        if self.cases.is_empty() {
            return Err(StudyError::NoCase);
        }
        if !(self.run.dt_sample > 0.0 && self.run.dt_sample.is_finite()) {
            return Err(StudyError::Interval(self.run.dt_sample));
        }
        let discard_ok = t_discard >= 0.0; // false for NaN too
        if !(self.run.t_record > 0.0 && self.run.t_record.is_finite() && discard_ok) {
            return Err(StudyError::Durations);
        }
        let n = (self.run.t_record / self.run.dt_sample).round() as usize;
        let mut nperseg = self.run.nperseg;
        if nperseg > n {
            // Shorter records: the largest power of two giving at least 4 half-overlapping segments.
            let mut s = 8;
            while s * 2 * 5 / 2 <= n {
                s *= 2;
            }
            if s > n {
                return Err(StudyError::TooShort(n));
            }
            nperseg = s;
        }
        if self.min_realisations < 2 || self.max_realisations < self.min_realisations || self.batch == 0 {
            return Err(StudyError::Realisations { min: self.min_realisations, max: self.max_realisations });
        }
        if self.base_seed as u64 + self.max_realisations as u64 > i32::MAX as u64 {
            return Err(StudyError::SeedRange(self.base_seed));
        }
        Ok(Resolved { t_discard, nperseg })
    }
}

/// Unchecked settings of a study, on its base parameters, to be named in
/// messages as `naming` says: what [`StudyConfig::try_from`] checks.
#[derive(Clone, Debug, PartialEq)]
pub struct Unchecked {
    pub settings: StudySettings,
    pub params: Params,
    pub naming: Naming,
}

impl StudySettings {
    /// The command line's defaults.
    pub fn defaults() -> StudySettings {
        StudySettings::default()
    }

    /// The study of these settings on the base parameters `params`, each
    /// setting checked ([`StudyConfig::try_from`]); a bad one is named as `naming` says.
    pub fn config(&self, params: Params, naming: Naming) -> Result<StudyConfig, SettingsError> {
        StudyConfig::try_from(Unchecked { settings: self.clone(), params, naming })
    }
}

impl TryFrom<Unchecked> for StudyConfig {
    type Error = SettingsError;

    /// Checks every setting and makes the study's configuration.
    fn try_from(u: Unchecked) -> Result<StudyConfig, SettingsError> {
        let (s, params, naming) = (&u.settings, u.params, u.naming);
        let name = |k: StudyKey| k.name(naming);
        let (h, te_sigma) = (params.h, params.te_sigma);
        let mut cfg = StudyConfig::defaults(params);
        cfg.cases = s.cases.clone();
        cfg.base_seed = s.seed;
        cfg.min_realisations = s.min_realisations.min(s.realisations);
        cfg.max_realisations = s.realisations;
        if s.batch == 0 {
            return Err(SettingsError::Realisations { name: name(StudyKey::Batch), value: s.batch });
        }
        cfg.batch = s.batch;
        if s.tol.is_nan() || s.tol <= 0.0 {
            return Err(SettingsError::Tol { name: name(StudyKey::Tol) });
        }
        cfg.rel_tol = s.tol;
        run_length((StudyKey::Duration.names(), s.duration), (StudyKey::Interval.names(), s.interval), h, naming)?;
        cfg.run.t_record = s.duration;
        cfg.run.dt_sample = s.interval;
        cfg.run.t_in = finite(name(StudyKey::TIn), s.t_in)?;
        if let Some(d) = s.discard {
            if !(d >= 0.0 && d.is_finite()) {
                return Err(SettingsError::Discard { name: name(StudyKey::Discard) });
            }
            grid_steps(name(StudyKey::Discard), d, h, Span::Advance)?;
            cfg.run.t_discard = Some(d);
        }
        if !s.nperseg.is_power_of_two() || s.nperseg < 8 {
            return Err(SettingsError::Nperseg { name: name(StudyKey::Nperseg), value: s.nperseg });
        }
        cfg.run.nperseg = s.nperseg;
        if !s.step_study {
            cfg.step_sizes.clear();
        }
        cfg.calibrate = s.calibration;
        cfg.friction_ablation = s.ablation;
        if s.te_sigma_scan.iter().any(|f| !(f.is_finite() && *f >= 0.0)) {
            return Err(SettingsError::Scan { name: name(StudyKey::TeSigmaScan) });
        }
        cfg.te_sigma_scan = s.te_sigma_scan.iter().copied().filter(|f| *f > 0.0).collect();
        for &multiple in &cfg.te_sigma_scan {
            // Each multiple's te.sigma within the parameter's bounds, before any case runs.
            Key::TeSigma.var().check(te_sigma * multiple).map_err(|source| SettingsError::ScanBounds {
                name: name(StudyKey::TeSigmaScan),
                multiple,
                source,
            })?;
        }
        Ok(cfg)
    }
}

/// Transient to leave out: the settling time of the slowest damped mode
/// (to 1e-3, [`Model::settling_time`]) rounded up to 10 ms, at least 50 ms.
pub fn auto_discard(m: &Model) -> f64 {
    ((m.settling_time() / 0.01).ceil() * 0.01).max(0.05)
}
