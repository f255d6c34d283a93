//! `gearpair static-te`: the summary table, the per-position CSV, a mesh
//! cycle with a spalled tooth, and the refusals of bad relief and fault
//! parameters (exit code 2, the parameter and its allowed range in the message).

use std::process::Command;

fn gearpair(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gearpair")).args(args).output().expect("gearpair runs")
}

/// The summary rows' columns, as numbers.
fn rows(o: &std::process::Output) -> Vec<Vec<f64>> {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| T_in"))
        .map(|l| l.trim_matches('|').split('|').map(|c| c.trim().parse().unwrap()).collect())
        .collect()
}

#[test]
fn unmodified_peak_to_peak_grows_in_proportion_to_the_torque() {
    let r = rows(&gearpair(&["static-te", "--t-in", "1170.35,2340.7"]));
    assert_eq!(r.len(), 2);
    assert_eq!(r[0][0], 1170.35);
    // Columns: T_in, W, TE mean, TE p-p, loaded contact ratio, largest pair load.
    assert!((r[1][3] / r[0][3] - 2.0).abs() < 1e-3, "{} {}", r[0][3], r[1][3]);
    assert!((r[0][4] - 1.6484).abs() < 1e-4);
}

#[test]
fn linear_long_relief_cuts_the_peak_to_peak_at_the_design_load() {
    let set = ["--set", "pinion.C_a=26e-6", "--set", "gear.C_a=26.05e-6", "--set", "pinion.L_Ca=13.382e-3", "--set", "gear.L_Ca=13.382e-3"];
    let none = rows(&gearpair(&["static-te"]));
    let linear = rows(&gearpair(&[&["static-te"][..], &set[..]].concat()));
    assert!(linear[0][3] * 3.0 < none[0][3], "{} um against {} um", linear[0][3], none[0][3]);
}

#[test]
fn csv_has_one_row_per_position() {
    let o = gearpair(&["static-te", "--points", "16", "--csv", "--t-in", "100,200"]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "t_in,psi,te,n_pairs,n_loaded,s_0,load_0,s_1,load_1,s_2,load_2,k_0,k_1,k_2");
    assert_eq!(lines.len(), 1 + 2 * 16);
    assert!(lines[1].starts_with("100,"));
}

#[test]
fn bad_relief_is_refused_with_exit_code_2() {
    for (args, needle) in [
        (vec!["--set", "pinion.C_a=-1e-6"], "pinion.C_a: value -1e-6 is outside [0, 0.001] m"),
        (vec!["--set", "gear.C_a=nan"], "gear.C_a: value NaN is not finite"),
        (
            vec!["--set", "gear.C_a=1e-6", "--set", "gear.L_Ca=0.04"],
            "gear.L_Ca: 40.000000 mm reaches beyond the path of contact; allowed 0 to g_alpha = 34.046872 mm",
        ),
        (vec!["--t-in=-1"], "needs a finite torque >= 0"),
        (vec!["--points", "0"], "at least 1 is needed"),
    ] {
        let o = gearpair(&[&["static-te"][..], &args[..]].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

/// The CSV rows of `args` as numbers (empty cells NaN).
fn csv(args: &[&str]) -> Vec<Vec<f64>> {
    let o = gearpair(&[&["static-te", "--csv"][..], args].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).lines().skip(1).map(|l| l.split(',').map(|c| c.parse().unwrap_or(f64::NAN)).collect()).collect()
}

#[test]
fn a_spalled_tooth_shows_in_its_mesh_cycle_only() {
    // Pinion tooth 3, spalled over roll lengths 36 to 42 mm (around the pitch
    // point at 39.5 mm), half the width lost: in cycle 3 (tooth 3 enters) the
    // pair on the spall has half the stiffness and the TE grows; cycle 4 has
    // tooth 3 as the older pair, past the spall; cycle 5 is healthy.
    let spall = [
        "--set",
        "pinion.spall.tooth=3",
        "--set",
        "pinion.spall.L=0.036",
        "--set",
        "pinion.spall.dL=0.006",
        "--set",
        "pinion.spall.share=0.5",
    ];
    let healthy = csv(&["--points", "64"]);
    let cycle = |n: &str| csv(&[&["--points", "64", "--cycle", n][..], &spall[..]].concat());
    let (c3, c5) = (cycle("3"), cycle("5"));
    let mut on_spall = 0;
    for i in 0..64 {
        let (h, f) = (&healthy[i], &c3[i]);
        // The newest pair (pair 0, tooth 3) at s_0 from the pitch point: roll length s_0 + 39.5 mm.
        let k_ratio = f[11] / h[11];
        if (f[2] - h[2]).abs() > 0.0 {
            assert!((k_ratio - 0.5).abs() < 1e-12 || (f[12] / h[12] - 0.5).abs() < 1e-12, "row {i}: {f:?}");
            assert!(f[2] > h[2], "row {i}: a softer mesh deflects more");
            on_spall += 1;
        }
        assert_eq!(c5[i][2], h[2], "cycle 5 is healthy, row {i}");
    }
    assert!(on_spall > 10, "{on_spall} positions on the spall");
}

#[test]
fn bad_faults_are_refused_with_exit_code_2() {
    for (args, needle) in [
        (
            vec!["--set", "pinion.spall.tooth=33"],
            "pinion.spall.tooth: tooth 33 does not exist; allowed -1 (no fault) or a tooth index 0 to 32",
        ),
        (vec!["--set", "gear.spall.share=2"], "gear.spall.share: value 2 is outside [0, 1]"),
        (vec!["--set", "gear.crack.tooth=2", "--set", "gear.crack.q=0.05"], "gear.crack.q: crack depth q: 50 mm is outside [0, "),
        (
            vec!["--set", "gear.chip.tooth=1", "--set", "gear.chip.h=0.009"],
            "gear.chip.h: 9.000000 mm is higher than the addendum; allowed 0 to 7.000000 mm",
        ),
    ] {
        let o = gearpair(&[&["static-te"][..], &args[..]].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

/// `gearpair simulate` from a start without static equilibrium (a reverse
/// torque that opens the mesh into its backlash) runs on, as the FMU does,
/// and says so on stderr; from the paper's torque it says nothing. The load
/// torque is given: no load torque balances a reverse drive.
#[test]
fn simulate_warns_when_the_start_is_no_equilibrium() {
    let o = gearpair(&["simulate", "--duration", "0.001", "--interval", "1e-4", "--t-in=-100", "--outputs", "mesh.dte"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no load torque balances T_in = -100 N m"));
    let reverse = ["simulate", "--duration", "0.001", "--interval", "1e-4", "--t-in=-100", "--t-load", "0", "--outputs", "mesh.dte"];
    let o = gearpair(&reverse);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("warning: no static equilibrium at the start") && err.contains("Newton's last iterate"), "{err}");
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 12, "the header and 11 rows");
    let o = gearpair(&["simulate", "--duration", "0.001", "--interval", "1e-4", "--outputs", "mesh.dte"]);
    assert!(o.status.success() && o.stderr.is_empty(), "{}", String::from_utf8_lossy(&o.stderr));
}
