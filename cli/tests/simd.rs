//! The batch path chosen at run time (GEARPAIR_SIMD, study::lanes): a
//! study, a sweep and a diagnosis give the same bytes on every path, and a value that names no path is refused
//! with exit code 2 before any work.

use std::path::{Path, PathBuf};
use std::process::Command;

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearpair-simd-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// `gearpair args... --out out` with GEARPAIR_SIMD=`path`.
fn gearpair(path: &str, args: &[&str], out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gearpair"))
        .args(args)
        .arg("--out")
        .arg(out)
        .env("GEARPAIR_SIMD", path)
        .output()
        .expect("gearpair runs")
}

/// A file of a run's output with the lines that hold its wall time or its
/// command line (which names the output folder) left out.
fn content(dir: &Path, file: &str) -> String {
    let text = std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(file).display()));
    text.lines().filter(|l| !l.contains("wall") && !l.contains("\"command\"")).collect::<Vec<_>>().join("\n")
}

/// The command `args` on every path: each run succeeds and its `files`
/// hold the same bytes as the vector path's.
fn same_bytes_on_every_path(name: &str, args: &[&str], files: &[&str]) {
    let runs: Vec<(&str, PathBuf)> = ["vector", "portable", "scalar"].map(|p| (p, out_dir(&format!("{name}-{p}")))).into();
    for (path, out) in &runs {
        let o = gearpair(path, args, out);
        assert!(o.status.success(), "GEARPAIR_SIMD={path}: {}", String::from_utf8_lossy(&o.stderr));
    }
    for file in files {
        let vector = content(&runs[0].1, file);
        assert!(vector.len() > 100, "{file} holds results");
        for (path, out) in &runs[1..] {
            assert!(content(out, file) == vector, "{file} differs between GEARPAIR_SIMD=vector and {path}");
        }
    }
    for (_, out) in runs {
        let _ = std::fs::remove_dir_all(out);
    }
}

/// Five realisations per case: on two threads a batch of three lanes and
/// one of two.
#[test]
fn a_study_gives_the_same_bytes_on_every_batch_path() {
    let args = ["study", "--duration", "0.2", "--nperseg", "4096", "--realisations", "5", "--min-realisations", "5"];
    let args = [&args[..], &["--cases", "A,C", "--no-step-study", "--te-sigma-scan", "2"]].concat();
    same_bytes_on_every_path("study", &args, &["results.json", "psd.csv"]);
}

/// Three realisations of each leg, a batch of three lanes each.
#[test]
fn a_sweep_gives_the_same_bytes_on_every_batch_path() {
    let args = ["sweep", "--from", "6000", "--to", "7000", "--points", "3", "--cycles", "30", "--realisations", "3"];
    same_bytes_on_every_path("sweep", &args, &["sweep.csv"]);
}

#[test]
fn a_diagnosis_gives_the_same_bytes_on_every_batch_path() {
    let args = ["diagnose", "--fault", "te.pitch_sigma", "--sizes", "0,2e-5", "--realisations", "6", "--far", "0.2", "--revolutions", "1"];
    same_bytes_on_every_path("diagnose", &[&args[..], &["--per-revolution", "256"]].concat(), &["diagnose.json", "records.csv"]);
}

#[test]
fn a_value_that_names_no_path_is_refused_before_any_work() {
    for sub in [&["study", "--no-step-study"][..], &["sweep"], &["diagnose", "--fault", "te.pitch_sigma", "--sizes", "1e-5"]] {
        let out = out_dir("bogus");
        let o = gearpair("avx2", sub, &out);
        assert_eq!(o.status.code(), Some(2), "{sub:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("GEARPAIR_SIMD=\"avx2\" names no batch path") && err.contains("vector, portable, scalar"), "{err}");
        assert!(!out.exists(), "nothing written for {sub:?}");
    }
}
