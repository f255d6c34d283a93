//! What a spectrum shows at the mesh harmonics: the lines at f_m and 2 f_m,
//! their sidebands and the broadband floor.

use crate::signal::Psd;

/// Outer edge of the sideband bands beyond the line band \[Hz\].
pub const SIDEBAND_SPAN: f64 = 120.0;
/// Bands of this half-width around every mesh harmonic are left out of the floor \[Hz\].
pub const FLOOR_GUARD: f64 = 150.0;
/// The floor is the median density over this range \[Hz\].
pub const FLOOR_RANGE: (f64, f64) = (200.0, 10_000.0);
/// A line's peak is searched within this fraction of k f_m [-].
pub const HARMONIC_TOLERANCE: f64 = 0.03;

/// The PSD channels read out: pinion y, gear y, pinion theta, gear theta.
pub const PSD_CHANNELS: [usize; 4] = [1, 4, 2, 5];

/// Half-width of the line band around a mesh harmonic \[Hz\]: max(3 df, 1 % of f).
fn line_half_width(psd: &Psd, f: f64) -> f64 {
    (3.0 * psd.df).max(0.01 * f)
}

/// What the spectrum shows at one mesh harmonic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// Frequency of the largest density within +-3 % of k f_m \[Hz\].
    pub f_peak: f64,
    /// That density [unit^2/Hz].
    pub psd_peak: f64,
    /// Amplitude of the line sqrt(2 P), P the power within +-w of f_peak [unit].
    pub amplitude: f64,
    /// Power in the sideband bands w < |f - f_peak| <= w + SIDEBAND_SPAN [unit^2].
    pub sideband_power: f64,
    /// 10 log10(sideband power / line power) \[dB\].
    pub sideband_db: f64,
}

/// The read-out of one spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct Readout {
    /// The lines at f_m and 2 f_m.
    pub lines: [Line; 2],
    /// Median density over FLOOR_RANGE away from the harmonics [unit^2/Hz].
    pub floor: f64,
    /// Frequency of the largest density in FLOOR_RANGE \[Hz\].
    pub f_max: f64,
}

/// Reads the lines at f_m and 2 f_m (f_m the nominal mesh frequency \[Hz\]),
/// their sidebands and the floor out of `psd`.
pub fn readout(psd: &Psd, f_m: f64) -> Readout {
    let line = |k: f64| {
        let f = k * f_m;
        let (f_peak, psd_peak) = psd.peak((1.0 - HARMONIC_TOLERANCE) * f, (1.0 + HARMONIC_TOLERANCE) * f);
        let w = line_half_width(psd, f);
        let p_line = psd.band_power(f_peak - w, f_peak + w);
        let sideband_power = psd.band_power(f_peak - w - SIDEBAND_SPAN, f_peak - w - psd.df * 0.5)
            + psd.band_power(f_peak + w + psd.df * 0.5, f_peak + w + SIDEBAND_SPAN);
        Line { f_peak, psd_peak, amplitude: (2.0 * p_line).sqrt(), sideband_power, sideband_db: 10.0 * (sideband_power / p_line).log10() }
    };
    let floor = psd.median_where(FLOOR_RANGE.0, FLOOR_RANGE.1, |f| {
        let k = (f / f_m).round();
        k < 1.0 || (f - k * f_m).abs() > FLOOR_GUARD
    });
    let (f_max, _) = psd.peak(FLOOR_RANGE.0, FLOOR_RANGE.1);
    Readout { lines: [line(1.0), line(2.0)], floor, f_max }
}

impl Readout {
    /// The harmonic k of the spectrum's largest peak, and whether that peak
    /// lies within [`HARMONIC_TOLERANCE`] of k f_m.
    pub fn largest_harmonic(&self, f_m: f64) -> (f64, bool) {
        let k = (self.f_max / f_m).round();
        (k, k >= 1.0 && (self.f_max - k * f_m).abs() <= HARMONIC_TOLERANCE * k * f_m)
    }
}
