//! The signals made from a time-synchronous average by keeping or removing
//! shaft orders in its spectrum (the average's DFT bin k is the shaft
//! order k, [`super::tsa()`]). A wheel of z teeth meshes at the orders m z
//! (m = 1, 2, .. below the Nyquist order N/2: the mesh harmonics); its first
//! sidebands are the orders m z +- 1. The definitions follow Zakrajsek,
//! Townsend and Decker 1993 (NASA TM-105950) and Lebold, McClintic,
//! Campbell, Byington and Maynard 2000 ("Review of vibration analysis
//! methods for gearbox diagnostics and prognostics", 54th MFPT meeting),
//! which writes them out because the literature uses the names loosely:
//!
//! - regular signal: the mesh harmonics, their first sidebands and the
//!   shaft orders 1..=S ("the shaft frequency and its harmonics");
//! - residual signal r: the average without its mean, the shaft orders
//!   1..=S and the mesh harmonics (sidebands kept; NA4's input);
//! - difference signal d: the average without its mean and the regular
//!   signal (FM4's, M6A's and M8A's input);
//! - band-pass mesh signal: the orders z - B..=z + B around the first mesh
//!   harmonic, B = floor((z - 1) / 2) by default, so the band reaches half
//!   way to the neighbouring harmonics without touching the mean (NB4's
//!   input, through its envelope [`envelope`]).
//!
//! Every component is kept or removed whole: with the filter applied as a
//! mask on the DFT of one revolution, a shaft order is exactly one bin, so
//! nothing leaks (the spectral filtering of Lebold et al., not a FIR).

use super::error::DiagnosisError;
use crate::signal::fft;

/// The orders of a wheel that define the regular, residual, difference and
/// band-pass signals.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mesh {
    /// z: the wheel's teeth, its first mesh order.
    pub teeth: usize,
    /// S: the shaft orders 1..=S counted as the shaft frequency and its
    /// harmonics (run-out, eccentricity). Default 1.
    pub shaft_orders: usize,
    /// B: the half-width in orders of the band-pass mesh signal. Default
    /// floor((z - 1) / 2).
    pub band: usize,
}

impl Mesh {
    /// The wheel with z = `teeth` and the default S and B.
    pub fn new(teeth: usize) -> Mesh {
        Mesh { teeth, shaft_orders: 1, band: teeth.saturating_sub(1) / 2 }
    }

    /// Whether `order` (>= 1) is a mesh harmonic m z.
    pub fn is_harmonic(&self, order: usize) -> bool {
        order.is_multiple_of(self.teeth)
    }

    /// Whether `order` is a first sideband m z +- 1 of a mesh harmonic.
    pub fn is_sideband(&self, order: usize) -> bool {
        let m = order % self.teeth;
        m == 1 || m + 1 == self.teeth
    }

    /// Whether `order` is one of the shaft orders 1..=S.
    pub fn is_shaft(&self, order: usize) -> bool {
        (1..=self.shaft_orders).contains(&order)
    }

    /// Checks the wheel against an average of `len` samples: z >= 2 and
    /// the first mesh harmonic's upper sideband z + 1 and band z + B below
    /// the Nyquist order len / 2.
    pub fn check(&self, len: usize) -> Result<(), DiagnosisError> {
        let nyquist = len / 2;
        let reach = self.band.max(1);
        if self.teeth < 2 || self.teeth + reach >= nyquist {
            return Err(DiagnosisError::Teeth { teeth: self.teeth, sidebands: reach, nyquist });
        }
        if self.band >= self.teeth {
            return Err(DiagnosisError::Sidebands { teeth: self.teeth, sidebands: self.band });
        }
        Ok(())
    }
}

/// The DFT (re, im) of `x`, whose length is a power of two.
fn spectrum(x: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut re = x.to_vec();
    let mut im = vec![0.0; x.len()];
    fft(&mut re, &mut im);
    (re, im)
}

/// The inverse DFT of (re, im), real part: conj(DFT(conj X)) / N.
fn inverse(mut re: Vec<f64>, mut im: Vec<f64>) -> Vec<f64> {
    let n = re.len() as f64;
    im.iter_mut().for_each(|v| *v = -*v);
    fft(&mut re, &mut im);
    re.into_iter().map(|v| v / n).collect()
}

/// `x` with only the orders 1..=N/2 for which `keep(order)` holds (each with
/// its mirror bin N - order); the mean (order 0) is always removed.
pub fn keep_orders(x: &[f64], keep: impl Fn(usize) -> bool) -> Vec<f64> {
    let n = x.len();
    let (mut re, mut im) = spectrum(x);
    for k in 0..n {
        let order = k.min(n - k);
        if order == 0 || !keep(order) {
            re[k] = 0.0;
            im[k] = 0.0;
        }
    }
    inverse(re, im)
}

/// The amplitude of the shaft order `order` in the average `x`: 2 |X_k| / N
/// for 0 < k < N/2 (a cosine of amplitude A gives A), |X_k| / N at k = 0 and
/// k = N/2.
pub fn amplitude(x: &[f64], order: usize) -> f64 {
    let (re, im) = spectrum(x);
    amplitude_of(&re, &im, order)
}

/// [`amplitude`] read from a spectrum already taken.
pub(super) fn amplitude_of(re: &[f64], im: &[f64], order: usize) -> f64 {
    let n = re.len();
    let scale = if order == 0 || 2 * order == n { 1.0 } else { 2.0 };
    scale * re[order].hypot(im[order]) / n as f64
}

/// The regular signal of the average `x`: mesh harmonics, their first
/// sidebands and the shaft orders 1..=S.
pub fn regular(x: &[f64], mesh: &Mesh) -> Result<Vec<f64>, DiagnosisError> {
    mesh.check(x.len())?;
    Ok(keep_orders(x, |o| mesh.is_harmonic(o) || mesh.is_sideband(o) || mesh.is_shaft(o)))
}

/// The residual signal r of the average `x`: without its mean, the shaft
/// orders 1..=S and the mesh harmonics.
pub fn residual(x: &[f64], mesh: &Mesh) -> Result<Vec<f64>, DiagnosisError> {
    mesh.check(x.len())?;
    Ok(keep_orders(x, |o| !(mesh.is_harmonic(o) || mesh.is_shaft(o))))
}

/// The difference signal d of the average `x`: without its mean and its
/// regular signal.
pub fn difference(x: &[f64], mesh: &Mesh) -> Result<Vec<f64>, DiagnosisError> {
    mesh.check(x.len())?;
    Ok(keep_orders(x, |o| !(mesh.is_harmonic(o) || mesh.is_sideband(o) || mesh.is_shaft(o))))
}

/// The band-pass mesh signal of the average `x`: the orders z - B..=z + B.
pub fn band_pass(x: &[f64], mesh: &Mesh) -> Result<Vec<f64>, DiagnosisError> {
    mesh.check(x.len())?;
    Ok(keep_orders(x, |o| o.abs_diff(mesh.teeth) <= mesh.band))
}

/// The envelope |x + i H\[x\]| of `x` (power-of-two length): the magnitude of
/// the analytic signal, whose spectrum is X_0, 2 X_k for 0 < k < N/2,
/// X_{N/2}, and 0 at the negative frequencies (the FFT form of the Hilbert
/// transform; Lebold et al. 2000, "Enveloping").
pub fn envelope(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let (mut re, mut im) = spectrum(x);
    for k in 1..n {
        let w = if 2 * k < n {
            2.0
        } else if 2 * k == n {
            1.0
        } else {
            0.0
        };
        re[k] *= w;
        im[k] *= w;
    }
    im.iter_mut().for_each(|v| *v = -*v);
    fft(&mut re, &mut im);
    re.iter().zip(&im).map(|(a, b)| a.hypot(*b) / n as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn order(n: usize, k: usize, a: f64, phase: f64) -> Vec<f64> {
        (0..n).map(|j| a * (2.0 * PI * (k * j) as f64 / n as f64 + phase).cos()).collect()
    }

    fn add(parts: &[Vec<f64>]) -> Vec<f64> {
        (0..parts[0].len()).map(|j| parts.iter().map(|p| p[j]).sum()).collect()
    }

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn the_signals_split_an_average_into_its_orders() {
        // z = 10 on 128 samples: shaft order 1, mesh harmonics 10 and 20,
        // sidebands 9 and 21, and orders 4 and 15 that belong to no family.
        let n = 128;
        let (shaft, h1, h2) = (order(n, 1, 0.7, 0.1), order(n, 10, 2.0, 0.3), order(n, 20, 0.5, -1.0));
        let (sb1, sb2) = (order(n, 9, 0.3, 0.5), order(n, 21, 0.2, 2.0));
        let (other, fault) = (order(n, 4, 0.1, 0.0), order(n, 15, 0.05, 1.0));
        let mean = vec![3.0; n];
        let x = add(&[mean, shaft.clone(), h1.clone(), h2.clone(), sb1.clone(), sb2.clone(), other.clone(), fault.clone()]);
        let mesh = Mesh::new(10);
        assert_eq!(mesh.band, 4);
        assert!(close(&regular(&x, &mesh).unwrap(), &add(&[shaft, h1.clone(), h2, sb1.clone(), sb2.clone()])));
        assert!(close(&residual(&x, &mesh).unwrap(), &add(&[sb1.clone(), sb2.clone(), other.clone(), fault.clone()])));
        assert!(close(&difference(&x, &mesh).unwrap(), &add(&[other, fault])));
        // Band 6..=14: the order 9 sideband and the harmonic 10.
        assert!(close(&band_pass(&x, &mesh).unwrap(), &add(&[sb1, h1])));
        assert!((amplitude(&x, 20) - 0.5).abs() < 1e-12 && (amplitude(&x, 0) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn the_envelope_of_an_am_signal_is_its_modulation() {
        let n = 256;
        let x: Vec<f64> =
            (0..n).map(|j| 2.0 * PI * j as f64 / n as f64).map(|th| (1.0 + 0.4 * (3.0 * th).cos()) * (40.0 * th).sin()).collect();
        for (j, e) in envelope(&x).iter().enumerate() {
            let want = 1.0 + 0.4 * (3.0 * 2.0 * PI * j as f64 / n as f64).cos();
            assert!((e - want).abs() < 1e-12, "{j}: {e} vs {want}");
        }
    }

    #[test]
    fn a_wheel_that_does_not_fit_the_average_is_refused() {
        assert!(matches!(Mesh::new(60).check(128), Err(DiagnosisError::Teeth { teeth: 60, nyquist: 64, .. })));
        assert!(matches!(Mesh::new(1).check(128), Err(DiagnosisError::Teeth { teeth: 1, .. })));
        let wide = Mesh { band: 10, ..Mesh::new(10) };
        assert_eq!(wide.check(128), Err(DiagnosisError::Sidebands { teeth: 10, sidebands: 10 }));
        assert!(Mesh::new(33).check(128).is_ok());
    }
}
