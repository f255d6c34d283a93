//! The transcendental functions of the core, from one implementation on
//! every platform: the `libm` crate, a Rust port of musl's libm (itself from
//! FreeBSD's msun), compiled into the library rather than taken from the
//! platform's C library (glibc on Linux, msvcrt and mingw-w64 on Windows),
//! whose results differ in the last bit from one platform to the next.
//! With these, and with no fused multiply-add anywhere (Rust never contracts
//! `a * b + c` by itself), the same parameters, inputs and seeds give bitwise
//! the same results on linux64, win64 and aarch64-linux (docs/fmi.md,
//! Platforms). `sqrt`, `abs`, `floor` and the arithmetic operators are
//! correctly rounded by IEEE 754 everywhere and stay the standard library's;
//! `powi` with a constant exponent is expanded into multiplications by the
//! compiler. clippy.toml refuses the standard library's own transcendental
//! functions in the core and the FMI layer.

/// 2^52: every double of at least this magnitude is a whole number (the
/// limit of [`floor_split`], and of grid indices that count steps exactly).
pub const WHOLE: f64 = 4_503_599_627_370_496.0;

/// floor(x) as (f64, i64) without a libm call (the x86-64 baseline has no
/// `roundsd`, so `f64::floor` is a call into libm on the hot path). Equal to
/// `(x.floor(), x.floor() as i64)` for |x| < 2^52 ([`WHOLE`]), except that -0.0 gives
/// +0.0; beyond that x is already whole and is returned as is (NaN too, with
/// the saturating `as` conversion for the integer).
#[inline(always)]
pub fn floor_split(x: f64) -> (f64, i64) {
    if x.abs() < WHOLE {
        // SAFETY: |x| < 2^52 and not NaN, so x truncates to an i64 exactly.
        let i: i64 = unsafe { x.to_int_unchecked() };
        let i = i - ((i as f64) > x) as i64;
        (i as f64, i)
    } else {
        (x, x as i64)
    }
}

/// sin x, x in rad.
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// cos x, x in rad.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// (sin x, cos x), x in rad; bitwise (sin(x), cos(x)).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// tan x, x in rad.
#[inline]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

/// asin x in rad.
#[inline]
pub fn asin(x: f64) -> f64 {
    libm::asin(x)
}

/// acos x in rad.
#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

/// The real cube root of x.
#[inline]
pub fn cbrt(x: f64) -> f64 {
    libm::cbrt(x)
}

/// e^x.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// The natural logarithm of x.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

#[cfg(test)]
mod tests {
    // The reference is the platform's libm (glibc on linux64), which the
    // tests may use.
    #![allow(clippy::disallowed_methods)]
    use super::*;

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
    }

    /// libm's functions against the platform's: within 1 ulp over the
    /// arguments the core uses them for (angles to 2 pi, pressure angles,
    /// ratios in (-1, 1), exponents of the normal density, logarithms of
    /// (0, 1)); sin_cos is bitwise sin and cos.
    #[test]
    fn libm_agrees_with_the_platform_within_one_ulp() {
        let mut worst: f64 = 0.0;
        for i in 1..20_000 {
            let t = i as f64 / 20_000.0;
            let a = t * std::f64::consts::TAU;
            let r = 2.0 * t - 1.0;
            let checks = [
                (sin(a), a.sin()),
                (cos(a), a.cos()),
                (tan(0.5 * t), (0.5 * t).tan()),
                (asin(r), r.asin()),
                (acos(r), r.acos()),
                (cbrt(3.0 * t), (3.0 * t).cbrt()),
                (exp(-20.0 * t), (-20.0 * t).exp()),
                (ln(t), t.ln()),
            ];
            for (ours, std) in checks {
                worst = worst.max(ulps(ours, std));
            }
            assert_eq!(sin_cos(a), (sin(a), cos(a)), "a = {a}");
        }
        assert!(worst <= 1.0, "worst {worst} ulp");
    }
}
