//! Which path the realisations of a run take ([`BatchPath`]): chosen at
//! run time by the environment variable [`PATH_ENV`], read where a run
//! starts its batches. Every path gives the same bytes (each lane is
//! bitwise its scalar run, study/tests/batch.rs), so the variable changes
//! speed only: it is there to measure the paths against each other and to
//! rule the vector code out when a result is in doubt, as NumPy's
//! `NPY_DISABLE_CPU_FEATURES` rules out its own. An environment variable
//! and not a flag, because it then reaches every front end the same way:
//! the command line, the Python package, and the Dask workers it starts.
//!
//! The default, `vector`, is the fastest path this CPU has: four
//! realisations in AVX2 lanes where the CPU has AVX2 (checked at run time),
//! else one after the other on the scalar path (the portable build of the
//! lanes is slower than that, docs/performance.md).

use crate::error::SettingsError;
pub use gearpair::core::batch::BatchPath;

/// The environment variable that chooses the batch path: `vector` (the
/// default), `portable` or `scalar`.
pub const PATH_ENV: &str = "GEARPAIR_SIMD";

/// The batch path [`PATH_ENV`] names ([`BatchPath::Vector`] when it is
/// unset or empty); an error naming the allowed values for another value.
pub fn path() -> Result<BatchPath, SettingsError> {
    match std::env::var(PATH_ENV) {
        Err(std::env::VarError::NotPresent) => Ok(BatchPath::Vector),
        Ok(v) if v.is_empty() => Ok(BatchPath::Vector),
        Ok(v) => BatchPath::parse(&v).ok_or(SettingsError::BatchPath { name: PATH_ENV, value: v }),
        Err(std::env::VarError::NotUnicode(v)) => Err(SettingsError::BatchPath { name: PATH_ENV, value: v.to_string_lossy().into_owned() }),
    }
}

/// The path of a batch of `n` realisations on `path`: a lone realisation
/// takes the scalar path (it would leave three lanes idle).
pub fn for_batch(path: BatchPath, n: usize) -> BatchPath {
    if n == 1 {
        BatchPath::Scalar
    } else {
        path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_path_parses_back_from_its_name() {
        for (p, n) in BatchPath::ALL {
            assert_eq!(BatchPath::parse(n), Some(p));
            assert_eq!(p.name(), n);
        }
        assert_eq!(BatchPath::parse("avx2"), None);
        assert_eq!(BatchPath::names(), "vector, portable, scalar");
    }
}
