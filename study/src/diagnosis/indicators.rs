//! The condition indicators of a gear, each a function of a
//! time-synchronous average a (N samples of one revolution,
//! [`super::tsa()`]) or of a signal made from it ([`super::orders`]). With
//! x_bar the mean of the N samples x_i, the central moments are
//! m_p(x) = (1/N) sum_i (x_i - x_bar)^p. The formulas, their sources and
//! what each is for are in docs/diagnosis.md.

use super::error::DiagnosisError;
use super::orders::{self, Mesh};

/// The central moment m_p(x) = (1/N) sum_i (x_i - x_bar)^p.
pub fn central_moment(x: &[f64], p: i32) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    x.iter().map(|v| (v - mean).powi(p)).sum::<f64>() / n
}

/// The normalised moment m_p / m_2^(p/2) (even p): kurtosis at p = 4.
fn normalised_moment(x: &[f64], p: i32) -> f64 {
    central_moment(x, p) / central_moment(x, 2).powi(p / 2)
}

/// RMS = sqrt((1/N) sum_i x_i^2), about zero, in the signal's unit.
pub fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Crest factor CF = max_i |x_i| / RMS: sqrt 2 for a sine, sqrt N for one
/// impulse among N samples (Lebold et al. 2000).
pub fn crest_factor(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs())) / rms(x)
}

/// Kurtosis K = m_4 / m_2^2 (Pearson's, not the excess): 3 for Gaussian
/// noise, 1.5 for a sine, (N^2 - 3N + 3) / (N - 1) for one impulse among
/// N samples.
pub fn kurtosis(x: &[f64]) -> f64 {
    normalised_moment(x, 4)
}

/// FM0 = PP / sum_m A_{m z} (Stewart 1977): the peak-to-peak PP = max a -
/// min a of the average over the sum of the amplitudes of its mesh
/// harmonics m z < N/2 (m = 1, 2, ..; [`orders::amplitude`]). 2 for a pure
/// mesh harmonic; grows when a tooth's fault adds a peak the harmonics do
/// not carry.
pub fn fm0(a: &[f64], mesh: &Mesh) -> Result<f64, DiagnosisError> {
    mesh.check(a.len())?;
    let (lo, hi) = a.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    let harmonics: f64 = (1..).map(|m| m * mesh.teeth).take_while(|&o| 2 * o < a.len()).map(|o| orders::amplitude(a, o)).sum();
    Ok((hi - lo) / harmonics)
}

/// FM4 = N sum_i (d_i - d_bar)^4 / [sum_i (d_i - d_bar)^2]^2 = m_4(d) / m_2(d)^2,
/// the kurtosis of the difference signal d (Stewart 1977): 3 when d is
/// Gaussian, higher when one or two teeth add a peak.
pub fn fm4(d: &[f64]) -> f64 {
    normalised_moment(d, 4)
}

/// M6A = N^2 sum_i (d_i - d_bar)^6 / [sum_i (d_i - d_bar)^2]^3 = m_6(d) / m_2(d)^3
/// of the difference signal (Martin 1989, after Zakrajsek et al. 1993):
/// 15 for Gaussian noise, 5/2 for a sine; more sensitive to peaks than FM4.
pub fn m6a(d: &[f64]) -> f64 {
    normalised_moment(d, 6)
}

/// M8A = N^3 sum_i (d_i - d_bar)^8 / [sum_i (d_i - d_bar)^2]^4 = m_8(d) / m_2(d)^4
/// (Martin 1989): 105 for Gaussian noise, 35/8 for a sine.
pub fn m8a(d: &[f64]) -> f64 {
    normalised_moment(d, 8)
}

/// NA4 = N sum_i (r_i - r_bar)^4 / [(1/M) sum_j sum_i (r_ij - r_bar_j)^2]^2
/// = m_4(r) / [(1/M) sum_j m_2(r_j)]^2 (Zakrajsek, Townsend and Decker 1993):
/// the fourth moment of the residual signal r of this record over the
/// squared mean variance of the residuals r_j of the M records of the run
/// so far (this one included), `mean_variance`. With M = 1 it is the
/// kurtosis of r; over a run, a growing residual raises it where the
/// kurtosis of the record alone would normalise it away.
pub fn na4(r: &[f64], mean_variance: f64) -> f64 {
    central_moment(r, 4) / (mean_variance * mean_variance)
}

/// NB4 = N sum_i (E_i - E_bar)^4 / [(1/M) sum_j sum_i (E_ij - E_bar_j)^2]^2
/// (Zakrajsek, Handschuh and Decker 1994, NASA TM-106467): NA4's form on the
/// envelope E of the band-pass mesh signal ([`orders::envelope`],
/// [`orders::band_pass`]), `mean_variance` the mean variance of the M
/// records' envelopes.
pub fn nb4(e: &[f64], mean_variance: f64) -> f64 {
    central_moment(e, 4) / (mean_variance * mean_variance)
}

/// The sideband energy ratio SER = sum_{k=1}^{K} (A_{z-k} + A_{z+k}) / A_z
/// (Hanna, Hatch, Kalb, Weiss and Luo 2011, "Detection of wind turbine gear
/// tooth defects using sideband energy ratio", China Wind Power): the
/// amplitudes of the K sidebands f_m +- k f_shaft on each side of the first
/// mesh harmonic f_m = z f_shaft of the average, over the harmonic's
/// amplitude; K = 6 in Hanna et al. A healthy mesh has sidebands far below
/// its harmonic (SER << 1); a modulation A (1 + m cos theta) cos z theta gives m.
pub fn ser(a: &[f64], mesh: &Mesh, sidebands: usize) -> Result<f64, DiagnosisError> {
    let (z, n) = (mesh.teeth, a.len());
    if sidebands >= z {
        return Err(DiagnosisError::Sidebands { teeth: z, sidebands });
    }
    if z < 2 || 2 * (z + sidebands) >= n {
        return Err(DiagnosisError::Teeth { teeth: z, sidebands, nyquist: n / 2 });
    }
    let mut re = a.to_vec();
    let mut im = vec![0.0; n];
    crate::signal::fft(&mut re, &mut im);
    let amp = |o| orders::amplitude_of(&re, &im, o);
    let side: f64 = (1..=sidebands).map(|k| amp(z - k) + amp(z + k)).sum();
    Ok(side / amp(z))
}

/// The sidebands on each side that [`ser`] sums by default (Hanna et al. 2011).
pub const SER_SIDEBANDS: usize = 6;

/// The indicators, in the order of [`Indicator::ALL`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Indicator {
    Rms,
    CrestFactor,
    Kurtosis,
    Fm0,
    Fm4,
    Na4,
    Nb4,
    M6a,
    M8a,
    Ser,
}

impl Indicator {
    /// Every indicator.
    pub const ALL: [Indicator; 10] = [
        Indicator::Rms,
        Indicator::CrestFactor,
        Indicator::Kurtosis,
        Indicator::Fm0,
        Indicator::Fm4,
        Indicator::Na4,
        Indicator::Nb4,
        Indicator::M6a,
        Indicator::M8a,
        Indicator::Ser,
    ];

    /// Its SI unit: the signal's (m/s2, the acceleration) for RMS, none
    /// for the ratios.
    pub const fn unit(self) -> &'static str {
        match self {
            Indicator::Rms => "m/s2",
            _ => "",
        }
    }

    /// Its name in tables and files.
    pub const fn name(self) -> &'static str {
        match self {
            Indicator::Rms => "rms",
            Indicator::CrestFactor => "crest_factor",
            Indicator::Kurtosis => "kurtosis",
            Indicator::Fm0 => "fm0",
            Indicator::Fm4 => "fm4",
            Indicator::Na4 => "na4",
            Indicator::Nb4 => "nb4",
            Indicator::M6a => "m6a",
            Indicator::M8a => "m8a",
            Indicator::Ser => "ser",
        }
    }
}

/// The signals of one average that the indicators read.
#[derive(Clone, Debug, PartialEq)]
pub struct Signals {
    /// The average a itself.
    pub average: Vec<f64>,
    /// The residual signal r.
    pub residual: Vec<f64>,
    /// The difference signal d.
    pub difference: Vec<f64>,
    /// The envelope E of the band-pass mesh signal.
    pub envelope: Vec<f64>,
}

impl Signals {
    /// The signals of the average `a` of the wheel `mesh`.
    pub fn of(a: &[f64], mesh: &Mesh) -> Result<Signals, DiagnosisError> {
        Ok(Signals {
            average: a.to_vec(),
            residual: orders::residual(a, mesh)?,
            difference: orders::difference(a, mesh)?,
            envelope: orders::envelope(&orders::band_pass(a, mesh)?),
        })
    }

    /// Every indicator, in the order of [`Indicator::ALL`]. NA4 and NB4 are
    /// normalised by `reference`'s mean variances (the run's records so
    /// far), or by this record's own when `reference` is None (M = 1).
    pub fn indicators(&self, mesh: &Mesh, reference: Option<&Reference>) -> Result<[f64; 10], DiagnosisError> {
        let own = Reference::of(std::slice::from_ref(self));
        let reference = reference.unwrap_or(&own);
        let d = &self.difference;
        Ok([
            rms(&self.average),
            crest_factor(&self.average),
            kurtosis(&self.average),
            fm0(&self.average, mesh)?,
            fm4(d),
            na4(&self.residual, reference.residual_variance),
            nb4(&self.envelope, reference.envelope_variance),
            m6a(d),
            m8a(d),
            ser(&self.average, mesh, SER_SIDEBANDS)?,
        ])
    }
}

/// The mean variances over M records that normalise NA4 and NB4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    /// (1/M) sum_j m_2(r_j) of the residual signals.
    pub residual_variance: f64,
    /// (1/M) sum_j m_2(E_j) of the band-pass envelopes.
    pub envelope_variance: f64,
}

impl Reference {
    /// The mean variances of `records`.
    pub fn of(records: &[Signals]) -> Reference {
        let m = records.len() as f64;
        Reference {
            residual_variance: records.iter().map(|s| central_moment(&s.residual, 2)).sum::<f64>() / m,
            envelope_variance: records.iter().map(|s| central_moment(&s.envelope, 2)).sum::<f64>() / m,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gearpair::core::excitation::{gaussian, Source};
    use std::f64::consts::PI;

    fn angle(n: usize, j: usize) -> f64 {
        2.0 * PI * j as f64 / n as f64
    }

    /// 2^16 independent standard normal samples of a fixed seed.
    fn noise() -> Vec<f64> {
        (0..1 << 16).map(|i| gaussian(7, Source::Te, i)).collect()
    }

    #[test]
    fn gaussian_noise_has_kurtosis_and_fm4_three() {
        // The sample kurtosis of n Gaussian samples has standard deviation
        // sqrt(24 / n) = 0.019 at n = 2^16; 0.08 is four of them, so any
        // seed passes but for one in 10^4, while a wrong moment (an excess
        // kurtosis, a biased m_2) misses by 1 or more.
        let x = noise();
        assert!((kurtosis(&x) - 3.0).abs() < 0.08, "{}", kurtosis(&x));
        // The difference signal of white noise is the noise less ~9 % of
        // its orders, a linear filter: still Gaussian.
        let d = orders::difference(&x, &Mesh::new(33)).unwrap();
        assert!((fm4(&d) - 3.0).abs() < 0.08, "{}", fm4(&d));
        // m_6 / m_2^3 = 15 and m_8 / m_2^4 = 105, with sds sqrt(10170 / n)
        // = 0.39 and sqrt(2.3e6 / n) = 6 (the moments of the normal): five
        // of them.
        assert!((m6a(&x) - 15.0).abs() < 2.0, "{}", m6a(&x));
        assert!((m8a(&x) - 105.0).abs() < 30.0, "{}", m8a(&x));
    }

    #[test]
    fn a_sine_has_its_closed_form_moments() {
        // Order 5 on 64 samples: the discrete moments up to the 8th equal
        // the continuous ones (8 * 5 < 64), E sin^4 / (E sin^2)^2 = 3/2 etc.
        let n = 64;
        let x: Vec<f64> = (0..n).map(|j| 3.0 * (5.0 * angle(n, j) + 0.2).sin()).collect();
        assert!((rms(&x) - 3.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!((kurtosis(&x) - 1.5).abs() < 1e-12);
        assert!((m6a(&x) - 2.5).abs() < 1e-12);
        assert!((m8a(&x) - 35.0 / 8.0).abs() < 1e-12);
        // Peaks exactly on samples: CF is sqrt 2 to rounding.
        let y: Vec<f64> = (0..n).map(|j| (4.0 * angle(n, j)).cos()).collect();
        assert!((crest_factor(&y) - 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn one_impulse_has_crest_factor_sqrt_n() {
        let n = 256;
        let mut x = vec![0.0; n];
        x[17] = 4.5;
        let nf = n as f64;
        assert!((crest_factor(&x) - nf.sqrt()).abs() < 1e-12);
        assert!((kurtosis(&x) - (nf * nf - 3.0 * nf + 3.0) / (nf - 1.0)).abs() < 1e-9);
        // m_6 = h^6 (N-1) ((N-1)^5 + 1) / N^7 and m_2 = h^2 (N-1) / N^2:
        // m_6 / m_2^3 = ((N-1)^5 + 1) / (N (N-1)^2).
        let m6 = ((nf - 1.0).powi(5) + 1.0) / (nf * (nf - 1.0).powi(2));
        assert!((m6a(&x) / m6 - 1.0).abs() < 1e-12, "{} vs {m6}", m6a(&x));
    }

    #[test]
    fn fm0_of_mesh_harmonics() {
        let (n, mesh) = (256, Mesh::new(20));
        let pure: Vec<f64> = (0..n).map(|j| 1.7 * (20.0 * angle(n, j)).cos()).collect();
        assert!((fm0(&pure, &mesh).unwrap() - 2.0).abs() < 1e-12);
        // A1 cos z th + A2 cos 2z th with A1 > 4 A2: max A1 + A2 at th = 0,
        // min A2 - A1 where cos z th = -1; FM0 = 2 A1 / (A1 + A2).
        let (a1, a2) = (1.0, 0.2);
        let two: Vec<f64> = (0..n).map(|j| a1 * (20.0 * angle(n, j)).cos() + a2 * (40.0 * angle(n, j)).cos()).collect();
        assert!((fm0(&two, &mesh).unwrap() - 2.0 * a1 / (a1 + a2)).abs() < 1e-12);
    }

    #[test]
    fn ser_of_an_amplitude_modulated_mesh() {
        let (n, mesh) = (512, Mesh::new(33));
        // A (1 + m cos th) cos z th = A cos z th + (A m / 2) (cos (z-1) th + cos (z+1) th).
        let am: Vec<f64> = (0..n).map(|j| angle(n, j)).map(|th| 2.0 * (1.0 + 0.3 * th.cos()) * (33.0 * th).cos()).collect();
        assert!((ser(&am, &mesh, SER_SIDEBANDS).unwrap() - 0.3).abs() < 1e-12);
        // Sidebands of amplitudes 0.1 k at z +- k, k = 1..3, on a harmonic of 2:
        // SER = 2 (0.1 + 0.2 + 0.3) / 2 = 0.6.
        let x: Vec<f64> = (0..n)
            .map(|j| angle(n, j))
            .map(|th| {
                2.0 * (33.0 * th).sin()
                    + (1..=3).map(|k| 0.1 * k as f64 * (((33 - k) as f64 * th).cos() + ((33 + k) as f64 * th + 1.0).sin())).sum::<f64>()
            })
            .collect();
        assert!((ser(&x, &mesh, SER_SIDEBANDS).unwrap() - 0.6).abs() < 1e-12);
        assert!((ser(&x, &mesh, 1).unwrap() - 0.1).abs() < 1e-12);
        assert_eq!(ser(&x, &mesh, 33), Err(DiagnosisError::Sidebands { teeth: 33, sidebands: 33 }));
    }

    #[test]
    fn na4_of_one_record_is_the_residuals_kurtosis_and_grows_against_a_quieter_run() {
        let (n, mesh) = (512, Mesh::new(20));
        let x: Vec<f64> =
            (0..n).map(|j| angle(n, j)).map(|th| (20.0 * th).cos() + 0.1 * (7.0 * th).sin() + 0.05 * (50.0 * th).cos()).collect();
        let s = Signals::of(&x, &mesh).unwrap();
        let own = s.indicators(&mesh, None).unwrap();
        assert!((own[5] - kurtosis(&s.residual)).abs() < 1e-12);
        // The same residual against a run whose residuals had half its variance: 4 times.
        let quiet =
            Reference { residual_variance: central_moment(&s.residual, 2) / 2.0, envelope_variance: central_moment(&s.envelope, 2) };
        let against = s.indicators(&mesh, Some(&quiet)).unwrap();
        assert!((against[5] / own[5] - 4.0).abs() < 1e-12 && (against[6] - own[6]).abs() < 1e-12);
    }
}
