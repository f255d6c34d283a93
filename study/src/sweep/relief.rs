//! The sweep again with tip relief, over ISO 6336-1's main resonance range:
//! how much a profile modification lowers our dynamic factor there, beside
//! how much it lowers ISO's K_v (its B_k term, Formula (17), takes C_a).
//!
//! The relief is Harris's long linear relief (docs/validation.md, "Harris's
//! map"): on both wheels, each spanning its double-contact zone,
//! L_Ca = (eps_alpha - 1) p_b, its amount the single-pair deflection at the
//! sweep's load W_d = T_in / r_bp where single contact begins on that
//! wheel's side (where its relief starts): C_a = W_d / k(s). With it the
//! loaded static TE at W_d has its minimum over load (Harris 1958).

use super::analysis::kv_comparison;
use super::point::KV_PEAK;
use super::{run_sweep, Leg, SweepError, SweepResult, SweepSpec};
use crate::iso::{self, Range};
use gearpair::core::params::{ReliefShape, TipRelief};
use gearpair::core::{Model, ParamError, Params};

/// Harris's long linear relief of both wheels of `p`, sized for the drive
/// torque `t_in` [N m]: the parameters with it, and its amounts and length.
#[derive(Clone, Debug, PartialEq)]
pub struct LongRelief {
    /// The parameters with the relief set.
    pub params: Params,
    /// Design load W_d = T_in / r_bp \[N\].
    pub w_d: f64,
    /// C_a of the pinion and of the gear \[m\].
    pub c_a_pinion: f64,
    pub c_a_gear: f64,
    /// L_Ca of both, the double-contact zone (eps_alpha - 1) p_b \[m\].
    pub l_a: f64,
}

impl LongRelief {
    /// The relief for `p` at `t_in` [N m] (see the module's doc).
    pub fn new(p: &Params, t_in: f64) -> Result<LongRelief, ParamError> {
        let m = Model::new(p)?;
        let g = &m.geo;
        let w_d = t_in.abs() / g.pinion.r_b;
        // Single contact begins one base pitch inside each end of the path:
        // the pinion's tip is at s_E (the end), the gear's at s_A (the start).
        let c_a_pinion = w_d / m.k_pair.at(g.s_t1_end - g.p_b);
        let c_a_gear = w_d / m.k_pair.at(g.s_t1_start + g.p_b);
        let l_a = g.double_zone();
        let mut params = p.clone();
        params.pinion.tip_relief = TipRelief { c_a: c_a_pinion, l_a, shape: ReliefShape::Linear };
        params.gear.tip_relief = TipRelief { c_a: c_a_gear, l_a, shape: ReliefShape::Linear };
        Ok(LongRelief { params, w_d, c_a_pinion, c_a_gear, l_a })
    }
}

/// The speeds of `base` in ISO's main resonance range, as a sweep of their
/// own (same spacing, direction, cycles, settling, realisations and seeds);
/// None when fewer than two of them are in the range.
pub fn main_range_spec(base: &SweepResult) -> Option<SweepSpec> {
    let inside: Vec<f64> = base.spec.speeds().into_iter().filter(|&n| base.iso.range(n) == Range::MainResonance).collect();
    if inside.len() < 2 {
        return None;
    }
    Some(SweepSpec { from_rpm: inside[0], to_rpm: inside[inside.len() - 1], points: inside.len(), ..base.spec.clone() })
}

/// The relief sweep of `base`: its relief and result; None when `base`
/// has fewer than two speeds in ISO's main resonance range.
#[derive(Clone, Debug)]
pub struct ReliefSweep {
    pub relief: LongRelief,
    pub result: SweepResult,
}

/// Runs `base`'s sweep again with [`LongRelief`] over ISO's main resonance
/// range ([`main_range_spec`]).
pub fn run_relief_sweep(base: &SweepResult) -> Result<Option<ReliefSweep>, SweepError> {
    let Some(spec) = main_range_spec(base) else { return Ok(None) };
    let relief = LongRelief::new(&base.params, base.spec.t_in)?;
    let result = run_sweep(&relief.params, &spec)?;
    Ok(Some(ReliefSweep { relief, result }))
}

/// One leg's peak dynamic factor in ISO's main resonance range without and
/// with the relief, beside ISO's K_v there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReliefChange {
    pub leg: Leg,
    /// Speeds in the range, and those with contact lost, without and with relief.
    pub speeds: usize,
    pub lost: (usize, usize),
    /// Our largest peak dynamic factor over the range's speeds (contact lost
    /// or not), without and with relief [-].
    pub ours: (f64, f64),
    /// The same over the speeds where contact is kept (None: lost at every one).
    pub ours_kept: (Option<f64>, Option<f64>),
    /// ISO's K_v in the range (Formula (20), one value over it), without and
    /// with C_a [-].
    pub iso: (f64, f64),
}

impl ReliefChange {
    /// Relative change of our peak, and of ISO's K_v: with / without - 1.
    pub fn changes(&self) -> (f64, f64) {
        (self.ours.1 / self.ours.0 - 1.0, self.iso.1 / self.iso.0 - 1.0)
    }
}

/// The change per leg of `relief` (the legs `base` also has).
pub fn relief_changes(base: &SweepResult, relief: &SweepResult) -> Vec<ReliefChange> {
    let largest = |res: &SweepResult, leg: Leg| {
        let c = res.curve(leg)?;
        c.points.iter().filter(|p| res.iso.range(p.n_rpm) == Range::MainResonance).map(|p| p.mean(KV_PEAK)).reduce(f64::max)
    };
    let kept = |res: &SweepResult, leg: Leg| res.curve(leg).and_then(|c| kv_comparison(res, c, Range::MainResonance));
    let n_main = 1.0;
    relief
        .curves
        .iter()
        .filter_map(|c| {
            let leg = c.leg;
            let (none, with) = (largest(base, leg)?, largest(relief, leg)?);
            let (k0, k1) = (kept(base, leg), kept(relief, leg));
            let speeds = c.points.iter().filter(|p| relief.iso.range(p.n_rpm) == Range::MainResonance).count();
            Some(ReliefChange {
                leg,
                speeds,
                lost: (k0.map_or(speeds, |k| k.lost), k1.map_or(speeds, |k| k.lost)),
                ours: (none, with),
                ours_kept: (k0.map(|k| k.ours_peak.1), k1.map(|k| k.ours_peak.1)),
                iso: (iso::k_v(&base.iso, &base.deviations, n_main), iso::k_v(&relief.iso, &relief.deviations, n_main)),
            })
        })
        .collect()
}
