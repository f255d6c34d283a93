//! The FMU's library carries only what the FMU needs at run time: its
//! normal dependency tree holds none of the study's, the command line's or
//! the packaging's crates. The Python package links the study library but
//! none of the command line's crates (gearpair-cli): no argument parser,
//! terminal bars, plotting or packaging.

use std::process::Command;

/// Crates that belong to the study, the command line or the packaging.
const FORBIDDEN: [&str; 9] = ["clap", "plotters", "rayon", "indicatif", "toml", "zip", "serde_json", "pyo3", "numpy"];

/// What the FMU may use at run time (and what those pull in).
const DIRECT: [&str; 5] = ["nalgebra", "rand", "libm", "quick-xml", "thiserror"];

/// Crates of the command line that the Python package must not link.
const NOT_IN_PYTHON: [&str; 6] = ["clap", "indicatif", "plotters", "zip", "gearpair-cli", "gearpair-build"];

/// The normal dependency tree of `package`: (depth, crate name) per line.
fn tree(package: &str) -> (Vec<(usize, String)>, String) {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["tree", "--locked", "-p", package, "-e", "normal", "--prefix", "depth", "--format", "{p}"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo tree runs");
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(out.status.success(), "cargo tree failed: {}", String::from_utf8_lossy(&out.stderr));
    let crates = text
        .lines()
        .filter_map(|l| {
            let depth_end = l.find(|c: char| !c.is_ascii_digit())?;
            let depth: usize = l[..depth_end].parse().ok()?;
            Some((depth, l[depth_end..].split_whitespace().next()?.to_string()))
        })
        .collect();
    (crates, text)
}

#[test]
fn the_fmu_library_depends_on_no_study_crate() {
    let (crates, text) = tree("gearpair");
    assert_eq!(crates.first().map(|c| c.1.as_str()), Some("gearpair"), "{text}");
    for (_, name) in &crates {
        assert!(!FORBIDDEN.contains(&name.as_str()), "{name} is in the FMU library's dependency tree:\n{text}");
    }
    let direct: Vec<&str> = crates.iter().filter(|c| c.0 == 1).map(|c| c.1.as_str()).collect();
    for d in &direct {
        assert!(DIRECT.contains(d), "{d} is a direct dependency of the FMU library; allowed: {DIRECT:?}");
    }
}

#[test]
fn the_python_package_links_no_crate_of_the_command_line() {
    let (crates, text) = tree("gearpair-python");
    assert_eq!(crates.first().map(|c| c.1.as_str()), Some("gearpair-python"), "{text}");
    assert!(crates.iter().any(|c| c.1 == "gearpair-study"), "the Python package links the study library:\n{text}");
    for (_, name) in &crates {
        assert!(!NOT_IN_PYTHON.contains(&name.as_str()), "{name} is in the Python package's dependency tree:\n{text}");
    }
}
