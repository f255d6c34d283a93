//! Tooth faults on chosen teeth of the pinion and the gear: a root crack, a
//! spall (pit) and a broken or chipped tip, each as that tooth's own pair
//! stiffness k_i(s) where it is in mesh (docs/model.md, section 2d).
//!
//! Positions on a tooth's flank are its roll length L = sqrt(r^2 - r_b^2)
//! (ISO 21771), the distance from the wheel's tangency point along the line
//! of action: for the pinion L = s_t1, for the gear L = T1T2 - s_t1.
//!
//! - **Root crack** (depth q, angle nu): the cracked tooth's compliances by
//!   the potential energy of its cracked section ([`super::crack`]: Tian
//!   2004; Wu, Zuo & Parey 2008, J. Sound Vib. 317:608), the pair stiffness
//!   1/k = 1/k_h + (cracked tooth) + (healthy mate) tabulated like the
//!   healthy pair's (potential energy method only).
//! - **Spall** (roll lengths [L_s, L_s + dL], share a of the face width
//!   lost): where the contact lies on the spall the pair touches on the
//!   width b (1 - a) only (Chaari, Baccar, Abbes & Haddar 2008, Eur. J. Mech.
//!   A/Solids 27:691, "Effect of spalling or tooth breakage on gearmesh
//!   stiffness and dynamic response of a one-stage spur gear transmission").
//!   Every term of the pair's compliance, Hertz's and each tooth's bending,
//!   shear, compression and foundation terms, is a compliance of a slice of
//!   unit width over the width (slice model), so k_spall(s) = (1 - a) k(s)
//!   on the spall and k(s) elsewhere.
//! - **Chipped or broken tip** (height h lost): the tooth ends at
//!   r_a' = r_a - h, and a pair is in contact only where its contact point
//!   lies below both tip circles (ISO 21771; Litvin & Fuentes 2004, ch. 10),
//!   so on that tooth L <= sqrt(r_a'^2 - r_b^2); as Chaari et al. (2008) do
//!   for tooth breakage, the missing material carries no load. Below r_a'
//!   the shortened tooth's compliance is the whole tooth's: the potential
//!   energy method integrates the strain energy between the load point and
//!   the root (Yang & Lin 1987; Tian 2004), and the material above the load
//!   point stores none.
//!
//! Spalls on both teeth of a pair are taken to start at the same face end,
//! so the contact width is b (1 - max(a_p, a_g)). A faulty tooth whose
//! compliance differs from the healthy one's gets its own table; a pair of
//! two such teeth adds their extra compliances, 1/k = 1/k_p' + 1/k_g' - 1/k
//! (exact for the potential energy method, where 1/k is the sum of Hertz's
//! and the two teeth's compliances).

use super::crack::{cracked_tooth_compliance, Crack};
use super::error::{CrackError, FaultError};
use super::geometry::{Geometry, PairContact, Wheel};
use super::params::{ChipFault, CrackFault, Params, SpallFault, StiffnessModel, ToothFaults};
use super::stiffness::{hertz_compliance, tooth_compliance, PairTable, Quadrature};

pub use super::params::NO_TOOTH;

/// One faulty tooth, ready for the right-hand side.
#[derive(Clone, Debug, PartialEq)]
struct FaultyTooth {
    /// Tooth index 0..z-1.
    tooth: u32,
    /// The pair stiffness of this tooth with a healthy mate where it differs
    /// from the healthy pair's (a crack); None: the healthy table.
    k: Option<Box<PairTable>>,
    /// Spall on the line of action, [s_lo, s_hi] from T1 \[m\], and the width
    /// kept 1 - a [-]; an empty range when there is none.
    spall_lo: f64,
    spall_hi: f64,
    width: f64,
    /// The contact on this tooth is lost beyond this position: s_t1 >
    /// `cut_hi` (a chipped pinion tip) or s_t1 < `cut_lo` (a chipped gear tip) \[m\].
    cut_lo: f64,
    cut_hi: f64,
}

impl FaultyTooth {
    fn healthy(tooth: u32) -> FaultyTooth {
        FaultyTooth { tooth, k: None, spall_lo: 0.0, spall_hi: -1.0, width: 1.0, cut_lo: f64::NEG_INFINITY, cut_hi: f64::INFINITY }
    }

    /// The share of the face width in contact at `s_t1` [-].
    #[inline(always)]
    fn width_at(&self, s_t1: f64) -> f64 {
        if s_t1 >= self.spall_lo && s_t1 <= self.spall_hi {
            self.width
        } else {
            1.0
        }
    }

    #[inline(always)]
    fn cut(&self, s_t1: f64) -> bool {
        s_t1 < self.cut_lo || s_t1 > self.cut_hi
    }
}

/// The faulty teeth of one wheel.
#[derive(Clone, Debug, PartialEq, Default)]
struct WheelFaults {
    teeth: Vec<FaultyTooth>,
}

impl WheelFaults {
    #[inline(always)]
    fn find(&self, tooth: u32) -> Option<&FaultyTooth> {
        self.teeth.iter().find(|f| f.tooth == tooth)
    }

    fn entry(&mut self, tooth: u32) -> &mut FaultyTooth {
        let i = match self.teeth.iter().position(|f| f.tooth == tooth) {
            Some(i) => i,
            None => {
                self.teeth.push(FaultyTooth::healthy(tooth));
                self.teeth.len() - 1
            }
        };
        &mut self.teeth[i]
    }
}

/// Which wheel, for the checks and the line-of-action coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    Pinion,
    Gear,
}

impl Side {
    fn name(self) -> &'static str {
        match self {
            Side::Pinion => "pinion",
            Side::Gear => "gear",
        }
    }

    fn wheel(self, g: &Geometry) -> Wheel {
        match self {
            Side::Pinion => g.pinion,
            Side::Gear => g.gear,
        }
    }

    /// Roll length L on this wheel's flank of the contact at `s_t1` \[m\].
    fn roll_length(self, g: &Geometry, s_t1: f64) -> f64 {
        match self {
            Side::Pinion => s_t1,
            Side::Gear => g.l_t1t2 - s_t1,
        }
    }

    /// The active profile of this wheel's flank as roll lengths \[m\]: from
    /// the lowest point of contact (the mate's tip) to the tip.
    fn active_profile(self, g: &Geometry) -> (f64, f64) {
        let (a, b) = (self.roll_length(g, g.s_t1_start), self.roll_length(g, g.s_t1_end));
        (a.min(b), a.max(b))
    }
}

/// Parameter names of one wheel's faults, for the messages.
struct Names {
    crack_tooth: &'static str,
    crack_q: &'static str,
    crack_nu: &'static str,
    spall_tooth: &'static str,
    spall_l: &'static str,
    spall_dl: &'static str,
    chip_tooth: &'static str,
    chip_h: &'static str,
}

impl Side {
    fn names(self) -> Names {
        match self {
            Side::Pinion => Names {
                crack_tooth: "pinion.crack.tooth",
                crack_q: "pinion.crack.q",
                crack_nu: "pinion.crack.nu",
                spall_tooth: "pinion.spall.tooth",
                spall_l: "pinion.spall.L",
                spall_dl: "pinion.spall.dL",
                chip_tooth: "pinion.chip.tooth",
                chip_h: "pinion.chip.h",
            },
            Side::Gear => Names {
                crack_tooth: "gear.crack.tooth",
                crack_q: "gear.crack.q",
                crack_nu: "gear.crack.nu",
                spall_tooth: "gear.spall.tooth",
                spall_l: "gear.spall.L",
                spall_dl: "gear.spall.dL",
                chip_tooth: "gear.chip.tooth",
                chip_h: "gear.chip.h",
            },
        }
    }
}

/// The tooth index of a fault, checked: None for [`NO_TOOTH`].
fn tooth_of(name: &'static str, tooth: i32, z: u32) -> Result<Option<u32>, FaultError> {
    if tooth == NO_TOOTH {
        return Ok(None);
    }
    if tooth < 0 || tooth as u32 >= z {
        return Err(FaultError::ToothOutOfRange { name, tooth, z });
    }
    Ok(Some(tooth as u32))
}

/// The tooth faults of the pair on the line of action.
#[derive(Clone, Debug, PartialEq)]
pub struct Faults {
    /// Any fault set on either wheel; when false every pair has the healthy
    /// stiffness and the right-hand side skips the faults.
    pub on: bool,
    pinion: WheelFaults,
    gear: WheelFaults,
}

impl Faults {
    /// The faults of `p` on the pair, checked against the geometry.
    pub fn new(g: &Geometry, p: &Params) -> Result<Faults, FaultError> {
        let pinion = Self::wheel(g, p, Side::Pinion, &p.pinion.faults)?;
        let gear = Self::wheel(g, p, Side::Gear, &p.gear.faults)?;
        Ok(Faults { on: !(pinion.teeth.is_empty() && gear.teeth.is_empty()), pinion, gear })
    }

    fn wheel(g: &Geometry, p: &Params, side: Side, f: &ToothFaults) -> Result<WheelFaults, FaultError> {
        let w = side.wheel(g);
        let n = side.names();
        let wheel = side.name();
        let ToothFaults { crack, spall, chip } = *f;
        let crack_tooth = tooth_of(n.crack_tooth, crack.tooth, w.z)?;
        let spall_tooth = tooth_of(n.spall_tooth, spall.tooth, w.z)?;
        let chip_tooth = tooth_of(n.chip_tooth, chip.tooth, w.z)?;
        let mut out = WheelFaults::default();
        // Chipped tip: the tooth ends at r_a' = r_a - h, at most the addendum below the tip.
        let mut tip_roll = f64::INFINITY;
        if let Some(t) = chip_tooth {
            let ChipFault { h, .. } = chip;
            let addendum = w.r_a - w.r;
            if !(0.0..=addendum).contains(&h) {
                return Err(FaultError::ChipAboveAddendum { name: n.chip_h, h, addendum });
            }
            if h > 0.0 {
                let r_cut = w.r_a - h;
                tip_roll = if r_cut > w.r_b { (r_cut * r_cut - w.r_b * w.r_b).sqrt() } else { 0.0 };
                let e = out.entry(t);
                match side {
                    Side::Pinion => e.cut_hi = tip_roll,
                    Side::Gear => e.cut_lo = g.l_t1t2 - tip_roll,
                }
            }
        }
        if let Some(t) = spall_tooth {
            let SpallFault { l_start, l_len, share, .. } = spall;
            let (lo, hi) = side.active_profile(g);
            let end = l_start + l_len;
            if l_len <= 0.0 {
                return Err(FaultError::SpallZeroLength { name: n.spall_dl, lo, hi });
            }
            if l_start < lo || end > hi {
                return Err(FaultError::SpallOutsideProfile { name: n.spall_l, start: l_start, end, lo, hi });
            }
            if chip_tooth == Some(t) && end > tip_roll {
                return Err(FaultError::SpallOnChip { wheel, tooth: t, end, tip: tip_roll });
            }
            if share > 0.0 {
                let e = out.entry(t);
                let (s_a, s_b) = match side {
                    Side::Pinion => (l_start, end),
                    Side::Gear => (g.l_t1t2 - end, g.l_t1t2 - l_start),
                };
                e.spall_lo = s_a;
                e.spall_hi = s_b;
                e.width = 1.0 - share;
            }
        }
        if let Some(t) = crack_tooth {
            let CrackFault { q, nu, .. } = crack;
            let c = Crack { q, nu };
            c.validate(&w).map_err(|source| {
                let name = if matches!(source, CrackError::AngleOutOfRange { .. }) { n.crack_nu } else { n.crack_q };
                FaultError::Crack { name, source }
            })?;
            if q > 0.0 {
                if p.stiffness_model != StiffnessModel::PotentialEnergy {
                    return Err(FaultError::CrackNeedsPotentialEnergy { name: n.crack_tooth });
                }
                out.entry(t).k = Some(Box::new(cracked_pair_table(g, p, side, &c)));
            }
        }
        Ok(out)
    }

    /// Pair stiffness [N/m] of the pair `pc` in mesh: the healthy pair's
    /// `k_healthy` at its position unless one of its teeth is faulty. Holds
    /// the end values beyond the path of contact, as
    /// [`PairTable::at_clamped`].
    #[inline(always)]
    pub fn pair_stiffness(&self, k_healthy: &PairTable, pc: &PairContact) -> f64 {
        let s = pc.s_t1;
        let fp = self.pinion.find(pc.tooth_p);
        let fg = self.gear.find(pc.tooth_g);
        let (fp, fg) = match (fp, fg) {
            (None, None) => return k_healthy.at_clamped(s),
            other => other,
        };
        let mut k = match (fp.and_then(|f| f.k.as_deref()), fg.and_then(|f| f.k.as_deref())) {
            (None, None) => k_healthy.at_clamped(s),
            (Some(a), None) | (None, Some(a)) => a.at_clamped(s),
            (Some(a), Some(b)) => 1.0 / (1.0 / a.at_clamped(s) + 1.0 / b.at_clamped(s) - 1.0 / k_healthy.at_clamped(s)),
        };
        let (mut width, mut cut) = (1.0_f64, false);
        for f in [fp, fg].into_iter().flatten() {
            width = width.min(f.width_at(s));
            cut |= f.cut(s);
        }
        if cut {
            return 0.0;
        }
        if width < 1.0 {
            k *= width;
        }
        k
    }
}

/// The pair stiffness table of a tooth of `side` with the root crack
/// `crack` meshing with a healthy tooth: 1/k = 1/k_h + the cracked tooth's
/// compliance + the mate's, at the load angles of
/// [`super::stiffness::pe_pair_stiffness`] (whose table this is for q = 0).
fn cracked_pair_table(g: &Geometry, p: &Params, side: Side, crack: &Crack) -> PairTable {
    let q = Quadrature::new();
    let h = hertz_compliance(p.e_mod, p.nu, p.b);
    PairTable::from_fn(g, |s_t1| {
        let a1p = s_t1 / g.pinion.r_b - g.pinion.alpha2;
        let a1g = (g.l_t1t2 - s_t1) / g.gear.r_b - g.gear.alpha2;
        let (cp, cg) = match side {
            Side::Pinion => (
                cracked_tooth_compliance(&q, &g.pinion, a1p, p.e_mod, p.nu, p.b, p.pinion.r_hub, crack),
                tooth_compliance(&q, &g.gear, a1g, p.e_mod, p.nu, p.b, p.gear.r_hub),
            ),
            Side::Gear => (
                tooth_compliance(&q, &g.pinion, a1p, p.e_mod, p.nu, p.b, p.pinion.r_hub),
                cracked_tooth_compliance(&q, &g.gear, a1g, p.e_mod, p.nu, p.b, p.gear.r_hub, crack),
            ),
        };
        1.0 / (h + cp.total() + cg.total())
    })
}
