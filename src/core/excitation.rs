//! Stochastic excitation: band-limited Gaussian processes whose every value is
//! a pure function of (seed, source, sample index).
//!
//! A process g(t) has unit-variance Gaussian samples g_i at t_i = i dt and is
//! linear between them (the paper's "Gaussian sequence" of section 3, drawn on
//! its 0.15 ms step and made continuous so that RK4 sees a smooth input). The
//! sample g_i comes from a Xoshiro256++ generator (a portable generator of
//! `rand`) seeded with a SplitMix64 hash of (seed, source, i), turned into a
//! standard normal by the ziggurat of [`super::normal`] (rand_distr's, with
//! exp and ln from one implementation on every platform). Nothing depends on the
//! order in which samples are asked for, so results do not depend on the
//! communication step, on saving and restoring the state, or on threads.

use super::math::floor_split;
use super::normal::standard_normal;
use super::params::Params;
use rand::rngs::Xoshiro256PlusPlus;
use rand::SeedableRng;

/// The random sources; the number enters the hash.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Source {
    /// Random transmission error xi_e.
    Te = 1,
    /// Random friction coefficient xi_mu.
    Friction = 2,
    /// Independent contact-position noise.
    Contact = 3,
    /// Per-tooth pitch deviations of the pinion.
    PitchPinion = 4,
    /// Per-tooth pitch deviations of the gear.
    PitchGear = 5,
}

/// SplitMix64 finaliser (Steele, Lea & Flood 2014).
#[inline]
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The unit-variance Gaussian sample number `index` of `source` for `seed`.
pub fn gaussian(seed: u32, source: Source, index: i64) -> f64 {
    let h = mix(mix(mix(seed as u64 ^ 0x9e37_79b9_7f4a_7c15) ^ source as u64) ^ index as u64);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(h);
    standard_normal(&mut rng)
}

/// Linear interpolation between the samples of one process around the last
/// time asked for. Only a cache: its content is a function of (seed, source,
/// index) and never changes a result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    index: i64,
    g0: f64,
    g1: f64,
}

impl Segment {
    pub const EMPTY: Segment = Segment { index: i64::MIN, g0: 0.0, g1: 0.0 };

    /// g(t) and dg/dt for t in sample units (t / dt): returns (g, dg/d(t/dt)).
    #[inline(always)]
    pub fn eval(&mut self, seed: u32, source: Source, tau: f64) -> (f64, f64) {
        self.eval_at(seed, source, SamplePos::new(tau))
    }

    /// As [`Segment::eval`], at a position already split into sample index
    /// and fraction (shared by the processes, which have the same sample times).
    #[inline(always)]
    pub fn eval_at(&mut self, seed: u32, source: Source, pos: SamplePos) -> (f64, f64) {
        let (g0, slope) = self.sample(seed, source, pos.index);
        (g0 + pos.frac * slope, slope)
    }

    /// The sample `index` g_i and the slope g_(i+1) - g_i of the segment
    /// that starts there: [`Segment::eval_at`] is g_i + frac slope.
    #[inline(always)]
    pub fn sample(&mut self, seed: u32, source: Source, index: i64) -> (f64, f64) {
        if index != self.index {
            if index == self.index.wrapping_add(1) {
                self.g0 = self.g1;
            } else {
                self.g0 = gaussian(seed, source, index);
            }
            self.g1 = gaussian(seed, source, index + 1);
            self.index = index;
        }
        (self.g0, self.g1 - self.g0)
    }
}

/// A time in sample units tau = t / dt split into the sample index
/// i = floor(tau) and the fraction tau - i in [0, 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SamplePos {
    pub index: i64,
    pub frac: f64,
}

impl SamplePos {
    #[inline(always)]
    pub fn new(tau: f64) -> SamplePos {
        let (i, index) = floor_split(tau);
        SamplePos { index, frac: tau - i }
    }
}

/// The minimax polynomial of fdlibm's __kernel_sin on [-pi/4, pi/4]:
/// sin a = a + a z (S_0 + z S_1 + ... + z^5 S_5), z = a^2.
// The fdlibm coefficients are kept digit for digit as published (their
// extra digits round to the same doubles).
#[allow(clippy::excessive_precision)]
pub const SIN_POLY: [f64; 6] = [
    -1.666_666_666_666_663_243_48e-01,
    8.333_333_333_322_489_461_24e-03,
    -1.984_126_982_985_794_931_34e-04,
    2.755_731_370_707_006_767_89e-06,
    -2.505_076_025_340_686_341_95e-08,
    1.589_690_995_211_550_102_21e-10,
];

/// The minimax polynomial of fdlibm's __kernel_cos on [-pi/4, pi/4]:
/// cos a = 1 - (z/2 - z^2 (C_0 + z C_1 + ... + z^5 C_5)), z = a^2.
#[allow(clippy::excessive_precision)]
pub const COS_POLY: [f64; 6] = [
    4.166_666_666_666_660_190_37e-02,
    -1.388_888_888_887_410_957_49e-03,
    2.480_158_728_947_672_941_78e-05,
    -2.755_731_435_139_066_330_35e-07,
    2.087_572_321_298_174_827_90e-09,
    -1.135_964_755_778_819_482_65e-11,
];

/// (sin 2 pi x, cos 2 pi x) for a phase x in turns, |x| < 2^50, without a
/// libm call: x is reduced to the nearest quarter turn q/4, the remainder
/// a = 2 pi (x - q/4) in [-pi/4, pi/4] goes through the minimax polynomials
/// of fdlibm's __kernel_sin / __kernel_cos (|error| < 2^-58 on that
/// interval), and the quadrant q mod 4 swaps and negates the pair. Within
/// 2 ulp of libm (checked in the unit test below); used for the TE harmonic
/// sin(z_p theta_p + phi) from the mesh phase psi / p_b = z_p theta_p / (2 pi)
/// mod 1.
#[inline(always)]
pub fn sin_cos_turns(x: f64) -> (f64, f64) {
    let (qf, q) = floor_split(4.0 * x + 0.5);
    sin_cos_quadrant(x, qf, q)
}

/// [`sin_cos_turns`] of x given its nearest quarter turn q = floor(4 x + 1/2)
/// as `qf` and `q`.
#[inline(always)]
pub fn sin_cos_quadrant(x: f64, qf: f64, q: i64) -> (f64, f64) {
    const S: [f64; 6] = SIN_POLY;
    const C: [f64; 6] = COS_POLY;
    let a = std::f64::consts::TAU * (x - 0.25 * qf);
    let z = a * a;
    let ps = S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5]))));
    let pc = C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5]))));
    let sin_a = a + a * z * ps;
    let cos_a = 1.0 - (0.5 * z - z * z * pc);
    // Quadrant: (sin, cos) of a + q pi/2.
    let (s, c) = if q & 1 == 0 { (sin_a, cos_a) } else { (cos_a, -sin_a) };
    if q & 2 == 0 {
        (s, c)
    } else {
        (-s, -c)
    }
}

/// The caches of the three time-varying sources.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseCache {
    pub te: Segment,
    pub friction: Segment,
    pub contact: Segment,
}

impl Default for NoiseCache {
    fn default() -> Self {
        NoiseCache { te: Segment::EMPTY, friction: Segment::EMPTY, contact: Segment::EMPTY }
    }
}

/// One value per tooth, fixed for a realisation: pitch deviations \[m\].
pub fn tooth_deviations(seed: u32, source: Source, z: u32, sigma: f64) -> Vec<f64> {
    (0..z as i64).map(|i| sigma * gaussian(seed, source, i)).collect()
}

/// One realisation of the random sources of a model: its seed and the
/// per-tooth pitch deviations it draws (empty when `te.pitch_sigma` is 0).
/// The time-varying processes are drawn from the seed as they are needed.
#[derive(Clone, Debug, PartialEq)]
pub struct Realisation {
    pub seed: u32,
    /// Pitch deviation of each pinion tooth \[m\].
    pub pitch_p: Vec<f64>,
    /// Pitch deviation of each gear tooth \[m\].
    pub pitch_g: Vec<f64>,
}

impl Realisation {
    /// The realisation `seed` of the random sources of `p`.
    pub fn new(p: &Params, seed: u32) -> Realisation {
        let (pitch_p, pitch_g) = if p.pitch_sigma > 0.0 {
            (
                tooth_deviations(seed, Source::PitchPinion, p.pinion.z, p.pitch_sigma),
                tooth_deviations(seed, Source::PitchGear, p.gear.z, p.pitch_sigma),
            )
        } else {
            (Vec::new(), Vec::new())
        };
        Realisation { seed, pitch_p, pitch_g }
    }
}

#[cfg(test)]
mod tests {
    // The reference is the platform's libm (glibc on linux64).
    #![allow(clippy::disallowed_methods)]
    use super::sin_cos_turns;

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
    }

    /// Reference: libm on the exactly reduced argument 2 pi (x - q/4), then
    /// the quadrant (libm on 2 pi x itself carries the rounding of 2 pi x,
    /// up to 1e-12 relative near the zeros).
    fn reference(x: f64) -> (f64, f64) {
        let q = (4.0 * x).round();
        let (s, c) = (std::f64::consts::TAU * (x - 0.25 * q)).sin_cos();
        match (q as i64).rem_euclid(4) {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        }
    }

    #[test]
    fn sin_cos_turns_matches_libm_within_2_ulp() {
        let mut worst: f64 = 0.0;
        let n = 200_000;
        for i in 0..=n {
            for off in [0.0, -1.0, 1.0, 7.0, 1234.0] {
                let x = off + i as f64 / n as f64 * 1.0001 - 0.00005;
                let (s, c) = sin_cos_turns(x);
                let (s0, c0) = reference(x);
                worst = worst.max(ulps(s, s0)).max(ulps(c, c0));
                let (s1, c1) = (std::f64::consts::TAU * x).sin_cos();
                assert!((s - s1).abs() < 1e-12 && (c - c1).abs() < 1e-12, "x = {x}");
            }
        }
        assert!(worst <= 2.0, "worst {worst} ulp");
        assert_eq!(sin_cos_turns(0.0), (0.0, 1.0));
        assert!(sin_cos_turns(f64::NAN).0.is_nan());
    }
}
