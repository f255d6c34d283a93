//! Signal processing for the study: a radix-2 FFT, Welch's power spectral
//! density, band read-outs (peaks, band power, median floor), sample
//! statistics with confidence intervals, and the mesh-synchronous residual
//! that tells a periodic orbit from a cloud.

use std::f64::consts::PI;

/// In-place iterative radix-2 decimation-in-time FFT (Cooley & Tukey 1965)
/// of the complex sequence (re, im); the length must be a power of two.
/// Forward transform X_k = sum_n x_n exp(-2 pi i k n / N), no scaling.
pub fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    assert_eq!(n, im.len(), "fft: re and im differ in length");
    assert!(n.is_power_of_two(), "fft: length {n} is not a power of two");
    // Bit-reversal permutation.
    let mut j = 0usize;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let ang = -2.0 * PI / len as f64;
        let (w_im, w_re) = ang.sin_cos();
        for start in (0..n).step_by(len) {
            let (mut cr, mut ci) = (1.0, 0.0);
            for k in 0..len / 2 {
                let a = start + k;
                let b = a + len / 2;
                let tr = re[b] * cr - im[b] * ci;
                let ti = re[b] * ci + im[b] * cr;
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
                let ncr = cr * w_re - ci * w_im;
                ci = cr * w_im + ci * w_re;
                cr = ncr;
            }
        }
        len <<= 1;
    }
}

/// A one-sided power spectral density on the frequencies k df, k = 0..=N/2.
#[derive(Clone, Debug, PartialEq)]
pub struct Psd {
    /// Frequency resolution df = fs / N \[Hz\].
    pub df: f64,
    /// Density, signal unit squared per Hz (for accelerations (m/s^2)^2/Hz).
    pub density: Vec<f64>,
    /// Number of segments averaged.
    pub segments: usize,
}

impl Psd {
    /// Frequency of bin k \[Hz\].
    pub fn freq(&self, k: usize) -> f64 {
        k as f64 * self.df
    }

    /// Bins whose frequency lies in [f_lo, f_hi], clipped to the spectrum.
    fn bins(&self, f_lo: f64, f_hi: f64) -> std::ops::RangeInclusive<usize> {
        let last = self.density.len() - 1;
        let lo = ((f_lo / self.df).ceil().max(0.0) as usize).min(last);
        let hi = ((f_hi / self.df).floor().max(0.0) as usize).min(last);
        lo..=hi
    }

    /// The largest density in [f_lo, f_hi]: (frequency \[Hz\], density).
    pub fn peak(&self, f_lo: f64, f_hi: f64) -> (f64, f64) {
        let mut best = (f64::NAN, f64::NEG_INFINITY);
        for k in self.bins(f_lo, f_hi) {
            if self.density[k] > best.1 {
                best = (self.freq(k), self.density[k]);
            }
        }
        best
    }

    /// Power in [f_lo, f_hi]: sum of density times df (signal unit squared).
    pub fn band_power(&self, f_lo: f64, f_hi: f64) -> f64 {
        self.bins(f_lo, f_hi).map(|k| self.density[k]).sum::<f64>() * self.df
    }

    /// Median density over the bins in [f_lo, f_hi] for which `keep(f)` holds.
    pub fn median_where(&self, f_lo: f64, f_hi: f64, keep: impl Fn(f64) -> bool) -> f64 {
        let mut v: Vec<f64> = self.bins(f_lo, f_hi).filter(|&k| keep(self.freq(k))).map(|k| self.density[k]).collect();
        median(&mut v)
    }

    /// Adds `other` bin by bin (for averaging over realisations).
    pub fn accumulate(&mut self, other: &Psd) {
        for (a, b) in self.density.iter_mut().zip(&other.density) {
            *a += b;
        }
        self.segments += other.segments;
    }

    /// Divides every bin by `n`.
    pub fn scale(&mut self, f: f64) {
        for a in &mut self.density {
            *a *= f;
        }
    }
}

/// Welch's PSD estimate (Welch 1967): segments of `nperseg` samples (a power
/// of two) overlapping by 50 %, each with its mean removed and a periodic
/// Hann window w_n = 0.5 - 0.5 cos(2 pi n / N), densities
/// |X_k|^2 / (fs sum w_n^2) averaged over segments, doubled on 0 < k < N/2
/// (one-sided). So the sum of the density times df equals the variance of a
/// stationary signal. `fs` is the sample rate \[Hz\]. Returns None when the
/// signal is shorter than one segment.
pub fn welch(x: &[f64], fs: f64, nperseg: usize) -> Option<Psd> {
    assert!(nperseg.is_power_of_two() && nperseg >= 8, "welch: nperseg {nperseg} must be a power of two >= 8");
    if x.len() < nperseg {
        return None;
    }
    let n = nperseg;
    let w: Vec<f64> = (0..n).map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / n as f64).cos()).collect();
    let s2: f64 = w.iter().map(|v| v * v).sum();
    let step = n / 2;
    let mut density = vec![0.0; n / 2 + 1];
    let (mut re, mut im) = (vec![0.0; n], vec![0.0; n]);
    let mut segments = 0;
    let mut start = 0;
    while start + n <= x.len() {
        let seg = &x[start..start + n];
        let mean = seg.iter().sum::<f64>() / n as f64;
        for i in 0..n {
            re[i] = (seg[i] - mean) * w[i];
            im[i] = 0.0;
        }
        fft(&mut re, &mut im);
        for k in 0..=n / 2 {
            let one_sided = if k == 0 || k == n / 2 { 1.0 } else { 2.0 };
            density[k] += one_sided * (re[k] * re[k] + im[k] * im[k]) / (fs * s2);
        }
        segments += 1;
        start += step;
    }
    for d in &mut density {
        *d /= segments as f64;
    }
    Some(Psd { df: fs / n as f64, density, segments })
}

/// Median of `v` (sorted in place); NaN for an empty slice.
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

/// Mean of `x`.
pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Population standard deviation of `x` about its mean.
pub fn std_dev(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64).sqrt()
}

/// Two-sided 95 % quantile t_{0.975, dof} of Student's t distribution
/// (tabulated to dof 30, then the series t = z + (z^3 + z)/(4 dof)
/// + (5 z^5 + 16 z^3 + 3 z)/(96 dof^2), z = 1.959964; Abramowitz & Stegun 26.7.5).
pub fn t975(dof: usize) -> f64 {
    const T: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101,
        2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
    ];
    match dof {
        0 => f64::INFINITY,
        1..=30 => T[dof - 1],
        _ => {
            let z: f64 = 1.959964;
            let d = dof as f64;
            z + (z.powi(3) + z) / (4.0 * d) + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * d * d)
        }
    }
}

/// Mean over realisations with its 95 % confidence interval.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// Mean over the realisations.
    pub mean: f64,
    /// Half-width of the 95 % confidence interval of the mean, t s / sqrt(R)
    /// with the sample standard deviation s; 0 for a deterministic quantity
    /// (one realisation stands for all).
    pub half_width: f64,
    /// Number of realisations.
    pub n: usize,
}

impl Estimate {
    /// The estimate from per-realisation values; `deterministic` when every
    /// realisation is the same by construction (no random source on).
    pub fn from_samples(x: &[f64], deterministic: bool) -> Estimate {
        let n = x.len();
        let m = mean(x);
        let half_width = if deterministic || n == 0 {
            0.0
        } else if n == 1 {
            f64::INFINITY
        } else {
            let s = (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1) as f64).sqrt();
            t975(n - 1) * s / (n as f64).sqrt()
        };
        Estimate { mean: m, half_width, n }
    }

    /// Relative half-width half_width / |mean|.
    pub fn rel(&self) -> f64 {
        if self.half_width == 0.0 {
            0.0
        } else {
            self.half_width / self.mean.abs()
        }
    }
}

/// The relative increase (a - b) / b in percent with a 95 % half-width from
/// the two independent estimates by first-order error propagation:
/// hw = 100 (a/b) sqrt((hw_a/a)^2 + (hw_b/b)^2).
pub fn increase_pct(a: &Estimate, b: &Estimate) -> (f64, f64) {
    let r = a.mean / b.mean;
    (100.0 * (r - 1.0), 100.0 * r * (a.rel().powi(2) + b.rel().powi(2)).sqrt())
}

/// Fraction of the variance of `x` that is not periodic in the mesh phase:
/// the samples are binned by phase phi_i in [0, 2 pi) into `bins` classes,
/// the mean of each class (the mesh-synchronous average) is subtracted, and
/// the remaining variance is divided by the total. 0 for a motion that repeats
/// every mesh period (a closed orbit), towards 1 for a random cloud.
pub fn non_periodic_fraction(x: &[f64], phase: &[f64], bins: usize) -> f64 {
    let mut sum = vec![0.0; bins];
    let mut cnt = vec![0usize; bins];
    let idx = |ph: f64| (((ph.rem_euclid(2.0 * PI)) / (2.0 * PI) * bins as f64) as usize).min(bins - 1);
    for (&v, &ph) in x.iter().zip(phase) {
        let b = idx(ph);
        sum[b] += v;
        cnt[b] += 1;
    }
    let m = mean(x);
    let (mut total, mut resid) = (0.0, 0.0);
    for (&v, &ph) in x.iter().zip(phase) {
        let b = idx(ph);
        let avg = sum[b] / cnt[b] as f64;
        total += (v - m) * (v - m);
        resid += (v - avg) * (v - avg);
    }
    if total > 0.0 {
        resid / total
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fft_matches_dft() {
        let n = 16;
        let x: Vec<f64> = (0..n).map(|i| ((i * 7 % 5) as f64 - 2.0) * 0.3 + (i as f64).sin()).collect();
        let (mut re, mut im) = (x.clone(), vec![0.0; n]);
        fft(&mut re, &mut im);
        for k in 0..n {
            let (mut a, mut b) = (0.0, 0.0);
            for (i, v) in x.iter().enumerate() {
                let ang = -2.0 * PI * (k * i) as f64 / n as f64;
                a += v * ang.cos();
                b += v * ang.sin();
            }
            assert!((a - re[k]).abs() < 1e-12 && (b - im[k]).abs() < 1e-12, "bin {k}");
        }
    }

    #[test]
    fn t_quantile_is_continuous_at_30() {
        assert!((t975(30) - 2.042).abs() < 1e-3);
        assert!((t975(31) - 2.040).abs() < 2e-3);
        assert!((t975(1000) - 1.962).abs() < 1e-3);
    }
}
