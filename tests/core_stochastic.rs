//! Random sources: statistics, switches, and bitwise reproducibility.

// The tests change parameters one at a time from the defaults, as a user would.
#![allow(clippy::field_reassign_with_default)]

use gearpair::core::excitation::{gaussian, Source};
use gearpair::core::integrator::balanced_load_torque;
use gearpair::core::math;
use gearpair::core::*;

/// The seed of these tests (the default).
const SEED: u32 = ParamSet::DEFAULT.seed;

fn sim_seeded(p: &Params, seed: u32) -> Simulation {
    let t_load = balanced_load_torque(p, T_IN_RATED, p.omega0).unwrap();
    Simulation::from_params(p, seed, 0.0, Inputs { t_in: T_IN_RATED, t_load, omega_in: p.omega0 }).unwrap()
}

fn sim(p: &Params) -> Simulation {
    sim_seeded(p, SEED)
}

/// States at every `dt` up to `t_end`, advancing with communication step `dt`.
fn trajectory(p: &Params, dt: f64, t_end: f64) -> Vec<(State, State)> {
    trajectory_seeded(p, SEED, dt, t_end)
}

fn trajectory_seeded(p: &Params, seed: u32, dt: f64, t_end: f64) -> Vec<(State, State)> {
    let mut s = sim_seeded(p, seed);
    let n = (t_end / dt).round() as usize;
    (1..=n)
        .map(|i| {
            s.advance_to(i as f64 * dt).unwrap();
            let st = s.state();
            (st.y, st.y_now)
        })
        .collect()
}

#[test]
fn gaussian_samples_have_the_requested_mean_and_variance() {
    let n = 200_000;
    for (seed, src) in [(1, Source::Te), (7, Source::Friction), (123_456, Source::Contact)] {
        let x: Vec<f64> = (0..n).map(|i| gaussian(seed, src, i as i64 - 1000)).collect();
        let mean = x.iter().sum::<f64>() / n as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // 4 standard errors: 1/sqrt(n) for the mean, sqrt(2/n) for the variance.
        assert!(mean.abs() < 4.0 / (n as f64).sqrt(), "mean {mean}");
        assert!((var - 1.0).abs() < 4.0 * (2.0 / n as f64).sqrt(), "variance {var}");
        // Neighbouring samples are uncorrelated.
        let r1 = x.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum::<f64>() / ((n - 1) as f64 * var);
        assert!(r1.abs() < 4.0 / (n as f64).sqrt(), "lag-1 correlation {r1}");
    }
    // Sources and seeds are independent streams.
    let a: Vec<f64> = (0..1000).map(|i| gaussian(1, Source::Te, i)).collect();
    let b: Vec<f64> = (0..1000).map(|i| gaussian(1, Source::Friction, i)).collect();
    let c: Vec<f64> = (0..1000).map(|i| gaussian(2, Source::Te, i)).collect();
    assert_ne!(a, b);
    assert_ne!(a, c);
}

#[test]
fn the_random_te_output_has_sigma_e_at_the_sample_instants() {
    // mesh.te minus the harmonic at t = i dt is sigma_e g_i.
    let mut p = Params::default();
    p.friction_random = false;
    p.contact_random = false;
    p.te_sigma = 2e-6;
    let mut s = sim(&p);
    let n = 4000;
    let mut sum2 = 0.0;
    for i in 1..=n {
        let t = i as f64 * p.noise_dt;
        s.advance_to(t).unwrap();
        let o = s.outputs();
        let harmonic = p.te_amplitude * math::sin(33.0 * o.pinion.theta + p.te_phase);
        let xi = o.mesh.te - p.te_mean - harmonic;
        let expected = p.te_sigma * gaussian(SEED, Source::Te, (t / p.noise_dt).floor() as i64);
        let next = p.te_sigma * gaussian(SEED, Source::Te, (t / p.noise_dt).floor() as i64 + 1);
        // t / dt may round to just below the integer: then xi is next to the end of the previous segment.
        assert!((xi - expected).abs() < 1e-6 * p.te_sigma || (xi - next).abs() < 1e-3 * p.te_sigma || (t / p.noise_dt).fract() > 0.999);
        sum2 += xi * xi;
    }
    let rms = (sum2 / n as f64).sqrt();
    assert!((rms / p.te_sigma - 1.0).abs() < 4.0 * (0.5 / n as f64).sqrt(), "rms {rms}");
}

#[test]
fn same_seed_bitwise_other_seed_different() {
    let p = Params::default();
    let a = trajectory(&p, 1e-4, 0.02);
    let b = trajectory(&p, 1e-4, 0.02);
    assert_eq!(a, b);
    let c = trajectory_seeded(&p, 2, 1e-4, 0.02);
    assert_ne!(a.last(), c.last());
}

#[test]
fn communication_step_does_not_change_the_trajectory() {
    let p = Params::default();
    let fine = trajectory(&p, 1e-4, 0.02);
    let coarse = trajectory(&p, 1e-3, 0.02);
    for (j, st) in coarse.iter().enumerate() {
        assert_eq!(*st, fine[10 * j + 9], "at t = {} s", (j + 1) as f64 * 1e-3);
    }
    // Off-grid communication points (partial steps on a copy) leave the grid
    // trajectory alone.
    let mut s = sim(&p);
    let mut t = 0.0;
    while t + 3.7e-5 < 0.02 {
        t += 3.7e-5;
        s.advance_to(t).unwrap();
    }
    s.advance_to(0.02).unwrap();
    assert_eq!((s.state().y, s.state().y_now), *fine.last().unwrap());
}

#[test]
fn save_and_restore_replays_bitwise() {
    let p = Params::default();
    let mut s = sim(&p);
    s.advance_to(0.0123).unwrap();
    let saved = s.state();
    s.advance_to(0.02).unwrap();
    let first = s.outputs();
    s.restore(saved);
    s.advance_to(0.02).unwrap();
    assert_eq!(s.outputs(), first);
    // A restored state in a fresh run (another cache history) replays too.
    let mut fresh = sim(&p);
    fresh.restore(saved);
    fresh.advance_to(0.02).unwrap();
    assert_eq!(fresh.outputs(), first);
}

#[test]
fn each_source_switched_off_contributes_nothing() {
    // With a source off the seed cannot matter; with it on it must.
    let base = {
        let mut p = Params::default();
        p.te_random = false;
        p.friction_random = false;
        p.contact_random = false;
        p
    };
    let end = |p: &Params, seed: u32| *trajectory_seeded(p, seed, 1e-3, 0.01).last().unwrap();
    assert_eq!(end(&base, 1), end(&base, 99), "all sources off");
    for which in 0..3 {
        let mut p = base.clone();
        match which {
            0 => p.te_random = true,
            1 => p.friction_random = true,
            _ => p.contact_random = true,
        }
        assert_ne!(end(&p, 1), end(&p, 99), "source {which} on");
        // A switched-on source with zero intensity is off too.
        match which {
            0 => p.te_sigma = 0.0,
            1 => p.mu_sigma = 0.0,
            _ => p.contact_sigma = 0.0,
        }
        assert_eq!(end(&p, 1), end(&p, 99), "source {which} at zero intensity");
    }
}

#[test]
fn random_friction_coefficient_has_mean_mu0_and_sigma_mu() {
    let mut p = Params::default();
    p.te_random = false;
    p.contact_random = false;
    let mut s = sim(&p);
    let n = 3000;
    let (mut sum, mut sum2, mut neg) = (0.0, 0.0, 0);
    for i in 1..=n {
        s.advance_to((i as f64 + 0.0) * p.noise_dt).unwrap();
        let mu = s.outputs().mesh.mu;
        neg += (mu < 0.0) as usize;
        sum += mu;
        sum2 += mu * mu;
    }
    let mean = sum / n as f64;
    let sd = (sum2 / n as f64 - mean * mean).sqrt();
    assert_eq!(neg, 0, "mu is clipped at zero");
    // Clipping at zero (mu0/sigma = 2.2 sigmas) raises the mean by < 0.001.
    assert!((mean - p.mu0).abs() < 4.0 * p.mu_sigma / (n as f64).sqrt() + 1e-3, "mean {mean}");
    assert!((sd - p.mu_sigma).abs() < 0.08 * p.mu_sigma, "sd {sd}");
}

#[test]
fn pitch_deviations_are_fixed_per_tooth_and_change_the_dynamics() {
    let mut p = Params::default();
    p.te_random = false;
    p.friction_random = false;
    p.contact_random = false;
    p.pitch_sigma = 3e-6;
    let r = Realisation::new(&p, SEED);
    assert_eq!(r.pitch_p.len(), 33);
    assert_eq!(r.pitch_g.len(), 26);
    let sd = (r.pitch_p.iter().chain(&r.pitch_g).map(|x| x * x).sum::<f64>() / 59.0).sqrt();
    assert!(sd > 1e-6 && sd < 6e-6);
    assert_eq!(r, Realisation::new(&p, SEED));
    assert_ne!(r.pitch_p, Realisation::new(&p, SEED + 1).pitch_p);
    // A simulation draws them from its seed.
    assert_eq!(sim(&p).realisation(), &r);
    // They change the dynamics.
    let with = trajectory(&p, 1e-3, 0.01);
    p.pitch_sigma = 0.0;
    let without = trajectory(&p, 1e-3, 0.01);
    assert_ne!(with.last(), without.last());
}

#[test]
fn random_contact_position_is_the_random_te_on_the_line_of_action() {
    // contact.random with contact.sigma = 0: s - s_nominal = xi_e exactly.
    let mut p = Params::default();
    p.friction_random = false;
    p.contact_sigma = 0.0;
    p.te_sigma = 5e-6;
    let mut s = sim(&p);
    let g = s.model().geo;
    let mut max_xi: f64 = 0.0;
    for i in 1..=500 {
        s.advance_to(i as f64 * 3.1e-5).unwrap();
        let o = s.outputs();
        let harmonic = p.te_mean + p.te_amplitude * math::sin(33.0 * o.pinion.theta + p.te_phase);
        let xi_e = o.mesh.te - harmonic;
        let c = g.contacts(o.pinion.theta);
        let s_nominal = c.pairs[..c.n]
            .iter()
            .map(|pc| g.s_from_t1(pc.s_t1))
            .min_by(|a, b| (a + xi_e).abs().partial_cmp(&(b + xi_e).abs()).unwrap())
            .unwrap();
        assert!((o.mesh.s - s_nominal - xi_e).abs() < 1e-12, "{} {} {}", o.mesh.s, s_nominal, xi_e);
        max_xi = max_xi.max(xi_e.abs());
    }
    assert!(max_xi > 1e-6);
    // With contact.random off the position is nominal.
    p.contact_random = false;
    let mut s = sim(&p);
    s.advance_to(0.01).unwrap();
    let o = s.outputs();
    let c = g.contacts(o.pinion.theta);
    assert!(c.pairs[..c.n].iter().any(|pc| g.s_from_t1(pc.s_t1) == o.mesh.s));
}

/// The core's ziggurat is rand_distr 0.6's StandardNormal but for where exp
/// and ln come from (the libm crate, not glibc): over a million deviates of
/// the sources' generator, tail and wedges included, every deviate is within
/// 1 ulp of rand_distr's on linux64, and all but a few are bitwise equal
/// (those of the tail, through ln; docs/fmi.md, Platforms).
#[test]
fn the_core_normal_is_rand_distr_standard_normal_within_one_ulp() {
    use rand::SeedableRng;
    use rand_distr::Distribution;
    let (mut ours, mut theirs) =
        (rand::rngs::Xoshiro256PlusPlus::seed_from_u64(0x5eed), rand::rngs::Xoshiro256PlusPlus::seed_from_u64(0x5eed));
    let (mut tail, mut differ) = (0, 0);
    for n in 0..1_000_000 {
        let a = gearpair::core::normal::standard_normal(&mut ours);
        let b: f64 = rand_distr::StandardNormal.sample(&mut theirs);
        assert!(a.to_bits().abs_diff(b.to_bits()) <= 1, "deviate {n}: {a} vs {b}");
        differ += (a != b) as u32;
        tail += (a.abs() > 3.654) as u32;
    }
    // The tail beyond R = 3.654 is 2.6e-4 of the mass: about 260 deviates.
    assert!((150..400).contains(&tail), "{tail} tail deviates");
    assert!(differ <= 20, "{differ} deviates differ in the last bit");
    eprintln!("{differ} of 1e6 deviates differ from rand_distr's by 1 ulp ({tail} in the tail)");
}
