//! The FMU's library carries only what the FMU needs at run time: its
//! normal dependency tree holds none of the study's, the command line's or
//! the packaging's crates.

use std::process::Command;

/// Crates that belong to the study, the command line or the packaging.
const FORBIDDEN: [&str; 9] = ["clap", "plotters", "rayon", "indicatif", "toml", "zip", "serde_json", "pyo3", "numpy"];

/// What the FMU may use at run time (and what those pull in).
const DIRECT: [&str; 5] = ["nalgebra", "rand", "libm", "quick-xml", "thiserror"];

#[test]
fn the_fmu_library_depends_on_no_study_crate() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["tree", "--locked", "-p", "gearpair", "-e", "normal", "--prefix", "depth", "--format", "{p}"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo tree runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "cargo tree failed: {}", String::from_utf8_lossy(&out.stderr));
    let crates: Vec<(usize, &str)> = text
        .lines()
        .filter_map(|l| {
            let depth_end = l.find(|c: char| !c.is_ascii_digit())?;
            let depth: usize = l[..depth_end].parse().ok()?;
            Some((depth, l[depth_end..].split_whitespace().next()?))
        })
        .collect();
    assert_eq!(crates.first().map(|c| c.1), Some("gearpair"), "{text}");
    for (_, name) in &crates {
        assert!(!FORBIDDEN.contains(name), "{name} is in the FMU library's dependency tree:\n{text}");
    }
    let direct: Vec<&str> = crates.iter().filter(|c| c.0 == 1).map(|c| c.1).collect();
    for d in &direct {
        assert!(DIRECT.contains(d), "{d} is a direct dependency of the FMU library; allowed: {DIRECT:?}");
    }
}
