//! Golden values: a short study's results.json and psd.csv, bitwise as
//! recorded before the workspace redesign (tests/golden/README.md). Every value the
//! recorded JSON holds must be in today's, equal to the bit; new keys may
//! be added. Wall times, the version and the command line are left aside.

use serde_json::Value;
use std::path::Path;
use std::process::Command;

const ARGS: [&str; 14] = [
    "study",
    "--realisations",
    "3",
    "--min-realisations",
    "2",
    "--duration",
    "0.2",
    "--nperseg",
    "2048",
    "--no-step-study",
    "--te-sigma-scan",
    "2",
    "--threads",
    "2",
];

/// Keys whose values change from run to run or from version to version.
const VOLATILE: [&str; 3] = ["wall_time_s", "version", "command"];

/// Every leaf of `golden` equals the one at the same path in `got`.
fn compare(path: &str, golden: &Value, got: &Value, mismatches: &mut Vec<String>) {
    match (golden, got) {
        (Value::Object(g), Value::Object(o)) => {
            for (k, v) in g {
                if VOLATILE.contains(&k.as_str()) {
                    continue;
                }
                match o.get(k) {
                    Some(w) => compare(&format!("{path}.{k}"), v, w, mismatches),
                    None => mismatches.push(format!("{path}.{k}: missing")),
                }
            }
        }
        (Value::Array(g), Value::Array(o)) if g.len() == o.len() => {
            for (i, (v, w)) in g.iter().zip(o).enumerate() {
                compare(&format!("{path}[{i}]"), v, w, mismatches);
            }
        }
        (Value::Number(a), Value::Number(b)) => {
            let (x, y) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            if x.to_bits() != y.to_bits() {
                mismatches.push(format!("{path}: {y:e} instead of {x:e}"));
            }
        }
        (a, b) if a == b => {}
        (a, b) => mismatches.push(format!("{path}: {b} instead of {a}")),
    }
}

fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[test]
fn short_study_results_are_bitwise_the_recorded_ones() {
    let golden_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/golden");
    let out = std::env::temp_dir().join(format!("gearpair-golden-study-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_gearpair")).args(ARGS).arg("--out").arg(&out).output().expect("gearpair runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let read = |p: &Path| -> Value { serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap() };
    let golden = read(&golden_dir.join("study_short.json"));
    let got = read(&out.join("results.json"));
    let mut mismatches = Vec::new();
    compare("", &golden, &got, &mut mismatches);
    assert!(mismatches.is_empty(), "{} values differ from the recorded ones:\n{}", mismatches.len(), mismatches.join("\n"));
    let expected = std::fs::read_to_string(golden_dir.join("study_short_psd.fnv")).unwrap();
    let csv = std::fs::read(out.join("psd.csv")).unwrap();
    assert_eq!(format!("{:016x} {}", fnv1a64(&csv), csv.len()), expected.trim(), "psd.csv differs from the recorded one");
    let _ = std::fs::remove_dir_all(&out);
}
