//! Time-synchronous averaging (TSA) in the angle domain: a signal sampled
//! uniformly in time is resampled at N angles per revolution of a wheel,
//! read from the wheel's shaft angle (`pinion.theta` or `gear.theta`), and
//! the R whole revolutions of the record are averaged (Braun 1975;
//! McFadden 1987, "A revised model for the extraction of periodic waveforms
//! by time domain averaging", MSSP 1(1); Lebold et al. 2000, section
//! "Time synchronous averaging"):
//!
//! ```text
//! phi_{r,j} = theta_0 + 2 pi (r + j / N),   r = 0..R-1,  j = 0..N-1,
//! R = floor((theta_last - theta_0) / 2 pi),
//! a_j = (1 / R) sum_r x(t(phi_{r,j})).
//! ```
//!
//! Components synchronous with the wheel (its mesh harmonics, their
//! sidebands, a tooth's fault) keep their amplitude; the rest (the other
//! wheel's orders that are not multiples of this one's, random
//! excitation) falls like 1 / sqrt(R). Sample j of the average is at
//! angle 2 pi j / N from the record's first angle, so the DFT bin k of the
//! average is the shaft order k and the mesh harmonic m of a wheel with z
//! teeth is the bin m z exactly.
//!
//! Interpolation. The time t(phi) at which the shaft reaches phi is found
//! linearly between the two samples of theta around it: theta is the
//! integral of the shaft speed, smooth, and its linear interpolation errs
//! by (h^2 / 8) |theta''| at most, the angular acceleration times a step
//! squared. The signal at that (fractional) sample index is the 4-point
//! cubic Lagrange interpolant of its uniform time samples. Linear
//! interpolation of the signal would attenuate a component of f Hz sampled
//! at fs by up to 1 - cos(pi f / fs) (4.9 % at 10 samples a period, midway
//! between samples); the cubic by 1 - (9 cos(pi f / fs) - cos(3 pi f / fs)) / 8
//! (0.36 % there), at the cost of two more samples per point. The samples
//! of x are not band-limited by the model, so a higher-order (sinc) kernel
//! buys little.

use super::error::DiagnosisError;
use std::f64::consts::PI;

/// The time-synchronous average of one record over a wheel's revolution.
#[derive(Clone, Debug, PartialEq)]
pub struct Tsa {
    /// a_j, j = 0..N-1: the signal's unit (m/s^2 for an acceleration).
    pub samples: Vec<f64>,
    /// R: the whole revolutions averaged.
    pub revolutions: usize,
}

/// Checks N: a power of two >= 8 (the FFT's radix-2 length).
pub fn check_per_revolution(per_rev: usize) -> Result<usize, DiagnosisError> {
    if per_rev.is_power_of_two() && per_rev >= 8 {
        Ok(per_rev)
    } else {
        Err(DiagnosisError::PerRevolution { value: per_rev })
    }
}

/// The 4-point cubic Lagrange interpolant of the uniform samples `x` at the
/// fractional index `u` (0 <= u <= len - 1): on the samples i-1..i+2
/// around u, shifted inwards at the ends of the record.
fn cubic(x: &[f64], u: f64) -> f64 {
    let n = x.len();
    let i = (u.floor() as usize).min(n - 2);
    let s = i.saturating_sub(1).min(n - 4);
    // u relative to sample s; the nodes are 0, 1, 2, 3.
    let v = u - s as f64;
    let l0 = -(v - 1.0) * (v - 2.0) * (v - 3.0) / 6.0;
    let l1 = v * (v - 2.0) * (v - 3.0) / 2.0;
    let l2 = -v * (v - 1.0) * (v - 3.0) / 2.0;
    let l3 = v * (v - 1.0) * (v - 2.0) / 6.0;
    l0 * x[s] + l1 * x[s + 1] + l2 * x[s + 2] + l3 * x[s + 3]
}

/// The TSA of `x` over the revolutions of the shaft whose angle \[rad\] is
/// `theta` (sampled at the same, uniform, times as `x`, increasing strictly
/// from sample to sample), at `per_rev` = N samples a revolution (a power
/// of two >= 8).
pub fn tsa(x: &[f64], theta: &[f64], per_rev: usize) -> Result<Tsa, DiagnosisError> {
    let n = check_per_revolution(per_rev)?;
    if x.len() != theta.len() || x.len() < 4 {
        return Err(DiagnosisError::Lengths { signal: x.len(), angle: theta.len() });
    }
    for (what, v) in [("the signal", x), ("the shaft angle", theta)] {
        if let Some((index, &value)) = v.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(DiagnosisError::NotFinite { what, index, value });
        }
    }
    if let Some(i) = (1..theta.len()).find(|&i| theta[i] <= theta[i - 1]) {
        return Err(DiagnosisError::AngleNotIncreasing { index: i, value: theta[i], before: theta[i - 1] });
    }
    let theta0 = theta[0];
    let turns = (theta[theta.len() - 1] - theta0) / (2.0 * PI);
    let revolutions = turns.floor() as usize;
    if revolutions == 0 {
        return Err(DiagnosisError::ShortRecord { revolutions: turns });
    }
    let mut samples = vec![0.0; n];
    // The targets increase, so one pass with a moving bracket [i, i+1].
    let mut i = 0;
    for r in 0..revolutions {
        for (j, a) in samples.iter_mut().enumerate() {
            let phi = theta0 + 2.0 * PI * (r as f64 + j as f64 / n as f64);
            while i + 2 < theta.len() && theta[i + 1] <= phi {
                i += 1;
            }
            let u = i as f64 + ((phi - theta[i]) / (theta[i + 1] - theta[i])).clamp(0.0, 1.0);
            *a += cubic(x, u);
        }
    }
    for a in &mut samples {
        *a /= revolutions as f64;
    }
    Ok(Tsa { samples, revolutions })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A shaft speeding up by 20 % over the record: theta(t) = w0 t + b t^2 / 2.
    fn accelerating(steps: usize, dt: f64) -> Vec<f64> {
        let w0 = 2.0 * PI * 10.0;
        let b = 0.2 * w0 / (steps as f64 * dt);
        (0..steps).map(|k| k as f64 * dt).map(|t| w0 * t + 0.5 * b * t * t).collect()
    }

    #[test]
    fn an_order_of_the_shaft_is_recovered_at_varying_speed() {
        // Order 7 of a shaft at 10-12 Hz sampled at 5 kHz: about 60 samples
        // an order-7 period; the cubic's error there is below 1e-5.
        let dt = 2e-4;
        let theta = accelerating(5000, dt);
        let x: Vec<f64> = theta.iter().map(|&th| (7.0 * (th - theta[0])).sin() + 0.5).collect();
        let a = tsa(&x, &theta, 256).unwrap();
        assert_eq!(a.revolutions, ((theta[4999] - theta[0]) / (2.0 * PI)).floor() as usize);
        for (j, &v) in a.samples.iter().enumerate() {
            let want = (7.0 * 2.0 * PI * j as f64 / 256.0).sin() + 0.5;
            assert!((v - want).abs() < 1e-5, "sample {j}: {v} vs {want}");
        }
    }

    #[test]
    fn a_component_off_the_shaft_orders_averages_away() {
        // A frequency of 10.5 orders alternates sign from revolution to
        // revolution: over an even number of revolutions it cancels.
        let dt = 1e-4;
        let w = 2.0 * PI * 10.0;
        let theta: Vec<f64> = (0..20_050).map(|k| w * k as f64 * dt).collect();
        let x: Vec<f64> = theta.iter().map(|&th| (10.5 * th).cos()).collect();
        let a = tsa(&x, &theta, 64).unwrap();
        assert_eq!(a.revolutions, 20);
        let peak = a.samples.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(peak < 1e-4, "{peak}");
    }

    #[test]
    fn bad_records_are_refused_with_what_was_wrong() {
        let theta = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];
        let x = [0.0; 8];
        assert_eq!(tsa(&x, &theta, 12), Err(DiagnosisError::PerRevolution { value: 12 }));
        assert_eq!(tsa(&x[..7], &theta, 8), Err(DiagnosisError::Lengths { signal: 7, angle: 8 }));
        let back = [0.0, 1.0, 2.0, 1.5, 4.0, 5.0, 6.0, 7.0];
        assert_eq!(tsa(&x, &back, 8), Err(DiagnosisError::AngleNotIncreasing { index: 3, value: 1.5, before: 2.0 }));
        assert!(matches!(tsa(&x, &[0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 6.1], 8), Err(DiagnosisError::ShortRecord { .. })));
        let mut nan = x;
        nan[2] = f64::NAN;
        assert!(matches!(tsa(&nan, &theta, 8), Err(DiagnosisError::NotFinite { what: "the signal", index: 2, .. })));
        assert!(tsa(&x, &theta, 8).is_ok());
    }
}
