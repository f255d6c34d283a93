//! A small version of the paper's study: report structure, finite numbers,
//! the orderings the physics guarantees, Welch's PSD against Parseval, and
//! the command line's exit codes.

use gearpair::core::registry;
use gearpair::core::Params;
use gearpair_study::report::readout::readout;
use gearpair_study::report::write_report;
use gearpair_study::run::channel;
use gearpair_study::signal::welch;
use gearpair_study::tables::all_names;
use gearpair_study::{run_study, Case, Naming, StudyConfig, StudyResult, StudySettings};
use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearpair-study-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The small study, run once and shared by the tests: 0.45 s records, three
/// realisations per random case, a two-step step study.
fn small() -> &'static (StudyResult, PathBuf) {
    static S: OnceLock<(StudyResult, PathBuf)> = OnceLock::new();
    S.get_or_init(|| {
        let mut cfg = StudyConfig::defaults(Params::default());
        cfg.run.t_record = 0.45;
        cfg.min_realisations = 3;
        cfg.max_realisations = 3;
        cfg.batch = 3;
        cfg.progress = false;
        cfg.step_sizes = vec![5e-6, 1.5e-4];
        let res = run_study(cfg).expect("the small study runs");
        let dir = tmp_dir("report");
        write_report(&dir, &res, "cargo test --test study", &gearpair_cli::Plotters).expect("the report is written");
        (res, dir)
    })
}

#[test]
fn report_gives_the_loaded_static_te_of_model_static_te() {
    let (res, dir) = small();
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    let line = md.lines().find(|l| l.contains("Loaded static transmission error")).expect("the static TE line");
    let num = |after: &str| -> f64 {
        let rest = &line[line.find(after).unwrap() + after.len()..];
        rest.split(|c: char| !(c.is_ascii_digit() || c == '.')).next().unwrap().trim_end_matches('.').parse().unwrap()
    };
    let r = res.model.static_te(res.run.t_in, gearpair_study::info::STATIC_TE_POSITIONS).unwrap();
    assert!((num("peak-to-peak ") / (r.peak_to_peak() * 1e6) - 1.0).abs() < 5e-4, "{line}");
    assert!((num("loaded contact ratio ") - r.loaded_contact_ratio()).abs() < 5e-5, "{line}");
    // The unmodified pair: every pair in the zone carries load.
    assert!((r.loaded_contact_ratio() - res.model.geo.eps_alpha).abs() < 1.0 / 256.0);
}

#[test]
fn report_has_files_tables_and_parameters() {
    let (res, dir) = small();
    for f in [
        "report.md",
        "results.json",
        "psd.csv",
        "time_B_vs_A.svg",
        "time_D_vs_C.svg",
        "psd_y.svg",
        "psd_theta.svg",
        "phase_y.svg",
        "phase_dte.svg",
        "stiffness.svg",
    ] {
        let m = std::fs::metadata(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(m.len() > 100, "{f} is nearly empty");
    }
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for heading in [
        "## Table 3",
        "## Table 4",
        "## Table 5",
        "## Spectra",
        "## Phase portraits",
        "## Discussion",
        "## Step-size study",
        "## Parameters used",
    ] {
        assert!(md.contains(heading), "report.md lacks {heading}");
    }
    // The paper's numbers stand beside ours.
    for paper in ["15.13", "21.59", "0.0759", "19.2", "65.2%", "26.8%"] {
        assert!(md.contains(paper), "report.md lacks the paper's {paper}");
    }
    for v in registry::parameters() {
        assert!(md.contains(&format!("| {} |", v.name)), "parameter {} missing", v.name);
    }
    assert!(md.contains("cargo test --test study"), "the reproducing command is missing");
    assert!(md.contains(env!("CARGO_PKG_VERSION")));
    // Every verdict is computed, so each finding carries one.
    let discussion = &md[md.find("## Discussion").unwrap()..md.find("## Step-size study").unwrap()];
    let n_verdicts = discussion.matches("**holds**").count() + discussion.matches("**does not hold**").count();
    assert!(n_verdicts >= 10, "only {n_verdicts} verdicts in the discussion");
    // D is A: the same settings and seeds, so reused.
    let (a, d) = (res.case(Case::A).unwrap(), res.case(Case::D).unwrap());
    assert_eq!(d.same_as, Some(Case::A));
    assert_eq!(a.sigma, d.sigma);
    // The SVGs are SVG.
    let svg = std::fs::read_to_string(dir.join("psd_y.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("polyline"), "psd_y.svg has no curve");
}

#[test]
fn every_number_is_finite() {
    let (res, dir) = small();
    for c in &res.cases {
        assert!(!c.seeds.is_empty());
        for (k, e) in c.sigma.iter().enumerate() {
            assert!(e.mean.is_finite() && e.mean > 0.0 && e.half_width.is_finite(), "case {:?} {}: {e:?}", c.case, channel(k));
        }
        for p in &c.psd {
            assert!(p.density.iter().all(|v| v.is_finite() && *v >= 0.0), "case {:?}: non-finite PSD", c.case);
            let r = readout(p, res.f_mesh_nominal);
            for l in r.lines {
                assert!(l.f_peak.is_finite() && l.psd_peak.is_finite() && l.amplitude.is_finite() && l.sideband_db.is_finite(), "{l:?}");
            }
            assert!(r.floor.is_finite() && r.floor > 0.0);
        }
        assert!(c.np_y.mean.is_finite() && c.f_mesh_mean.is_finite() && c.omega_drift.is_finite());
    }
    let words = |text: &str| -> Vec<String> { text.split(|c: char| !c.is_alphanumeric()).map(|w| w.to_ascii_lowercase()).collect() };
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    let json = std::fs::read_to_string(dir.join("results.json")).unwrap();
    for (name, text) in [("report.md", &md), ("results.json", &json)] {
        for w in words(text) {
            assert!(w != "nan" && w != "inf" && w != "infinity", "{name} holds a non-finite number ({w})");
        }
    }
    // null only where a value is absent by design: a case that is not a copy,
    // a step that diverged, or no bracket when no listed step diverged.
    let nulls = json.matches("null").count();
    let allowed = json.matches("\"same_as\": null").count()
        + json.matches("\"diverged_at\": null").count()
        + 2 * json.matches("\"rms_error\": null").count()
        + json.matches("\"why\": null").count()
        + json.matches("\"limit_bracket\": null").count();
    assert_eq!(nulls, allowed, "unexpected nulls in results.json");
}

#[test]
fn random_te_raises_every_sigma() {
    let (res, _) = small();
    let (a, b) = (res.case(Case::A).unwrap(), res.case(Case::B).unwrap());
    assert!(b.deterministic && b.seeds.len() == 1, "case B runs once");
    for k in 0..6 {
        assert!(
            a.sigma[k].mean - a.sigma[k].half_width > b.sigma[k].mean,
            "{}: sigma_A {:?} not above sigma_B {:?}",
            channel(k),
            a.sigma[k],
            b.sigma[k]
        );
    }
}

#[test]
fn case_b_spectrum_peaks_at_the_mesh_frequency() {
    let (res, _) = small();
    let b = res.case(Case::B).unwrap();
    let f_m = res.f_mesh_nominal;
    assert!((f_m - 1100.0).abs() < 1e-9, "f_m = {f_m}");
    for k in [1, 4] {
        // The largest density between 0.5 f_m and 1.5 f_m lies within 3% of f_m.
        let (f, _) = b.psd[k].peak(0.5 * f_m, 1.5 * f_m);
        assert!((f - f_m).abs() <= 0.03 * f_m, "{}: peak at {f} Hz", channel(k));
        let r = readout(&b.psd[k], f_m);
        assert!(r.lines[0].psd_peak > 1e3 * r.floor, "{}: line only {} over floor {}", channel(k), r.lines[0].psd_peak, r.floor);
        assert!((r.lines[1].f_peak - 2.0 * f_m).abs() <= 0.03 * 2.0 * f_m);
    }
}

/// The paper's 0.15 ms step lies beyond RK4's linear stability limit of the
/// highest mode (0.121 ms). With the model's damping its run either blows up
/// or stays bounded with a DTE error far beyond the DTE fluctuation itself:
/// which of the two depends on the last bits of the arithmetic (glibc's libm
/// blew up at 13.3 ms, the libm crate's stays bounded at about 10 times the
/// fluctuation; docs/model.md, section 9). Either way it is unusable, while
/// 5 us is accurate to 5 %.
#[test]
fn step_study_finds_the_papers_step_unusable() {
    let (res, _) = small();
    let st = res.step.as_ref().unwrap();
    let fine = st.rows.iter().find(|r| r.h == 5e-6).unwrap();
    assert!(fine.diverged.is_none() && fine.rel_error < 0.05, "{fine:?}");
    let paper = st.rows.iter().find(|r| r.h == 1.5e-4).unwrap();
    assert!(
        paper.diverged.is_some() || paper.rel_error > 1.0,
        "0.15 ms should diverge or be off by more than the DTE fluctuation: {paper:?}"
    );
    assert!(st.rk4_linear_limit < 1.5e-4, "linear limit {}", st.rk4_linear_limit);
    if let Some((lo, hi)) = st.limit_bracket {
        assert!(lo >= 5e-6 && hi <= 1.5e-4 && lo < hi);
    }
}

#[test]
fn welch_psd_satisfies_parseval_on_a_sine() {
    let fs = 1e5;
    let (a, f0, n) = (3.0, 1234.5, 200_000);
    let x: Vec<f64> = (0..n).map(|i| a * (2.0 * std::f64::consts::PI * f0 * i as f64 / fs).sin() + 0.5).collect();
    let p = welch(&x, fs, 8192).unwrap();
    assert_eq!(p.density.len(), 4097);
    assert_eq!(p.segments, 2 * n / 8192 - 1);
    let total = p.band_power(0.0, fs / 2.0);
    let var = a * a / 2.0;
    assert!((total / var - 1.0).abs() < 0.01, "integral {total} against variance {var}");
    let (fp, _) = p.peak(0.0, fs / 2.0);
    assert!((fp - f0).abs() <= p.df, "peak at {fp}");
    // Almost all the power sits within a few bins of the line.
    assert!(p.band_power(f0 - 3.0 * p.df, f0 + 3.0 * p.df) > 0.99 * var);
    // White noise: flat density sigma^2 / (fs / 2).
    let mut s: u64 = 12345;
    let mut uni = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let w: Vec<f64> = (0..n).map(|_| (uni() - 0.5) * 12f64.sqrt()).collect();
    let pw = welch(&w, fs, 1024).unwrap();
    let total = pw.band_power(0.0, fs / 2.0);
    assert!((total - 1.0).abs() < 0.02, "white noise power {total}");
    let mid = pw.density[100..400].iter().sum::<f64>() / 300.0;
    assert!((mid / (1.0 / (fs / 2.0)) - 1.0).abs() < 0.05, "white level {mid}");
}

fn gearpair(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gearpair")).args(args).output().expect("gearpair runs")
}

#[test]
fn cli_bad_flag_exits_2() {
    let o = gearpair(&["study", "--no-such-flag"]);
    assert_eq!(o.status.code(), Some(2));
    let o = gearpair(&["simulate", "--duration", "abc"]);
    assert_eq!(o.status.code(), Some(2));
    let o = gearpair(&["study", "--cases", "A,Q"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown case 'Q'"));
    let o = gearpair(&["simulate", "--set", "pinion.z=5"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("pinion.z"));
    for sub in ["fmu", "simulate", "study", "step-study"] {
        let o = gearpair(&[sub, "--help"]);
        assert_eq!(o.status.code(), Some(0), "{sub} --help");
        assert!(String::from_utf8_lossy(&o.stdout).contains("Usage"));
    }
}

/// A drive torque so light that no load torque balances it quasi-statically
/// is refused with the reason and the way out (the load torque given), which
/// then runs.
#[test]
fn cli_a_drive_torque_with_no_balance_needs_the_load_torque_given() {
    let o = gearpair(&["simulate", "--t-in", "1", "--duration", "1e-4"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("no load torque balances T_in = 1 N m at 2000 rpm") && err.contains("--t-load"), "{err}");
    let o = gearpair(&["simulate", "--t-in", "1", "--t-load", "0.78", "--duration", "1e-4"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 1 + 11, "a header and 11 rows");
}

/// The command line refuses bad study settings with exit code 2 and the
/// study crate's message for them (the one the Python package gives, with
/// the keyword's name), which says what was given and what is allowed.
#[test]
fn cli_bad_study_settings_exit_2_with_the_study_crates_message() {
    let base = StudySettings::defaults;
    let cases: [(&str, StudySettings, &str); 6] = [
        ("--tol=nan", StudySettings { tol: f64::NAN, ..base() }, "--tol must be positive"),
        ("--duration=0", StudySettings { duration: 0.0, ..base() }, "--duration must be a positive number of seconds, not 0"),
        ("--discard=-1", StudySettings { discard: Some(-1.0), ..base() }, "--discard must be >= 0"),
        ("--nperseg=1000", StudySettings { nperseg: 1000, ..base() }, "--nperseg 1000 must be a power of two >= 8"),
        ("--te-sigma-scan=-1", StudySettings { te_sigma_scan: vec![-1.0], ..base() }, "--te-sigma-scan: multiples must be >= 0"),
        ("--t-in=inf", StudySettings { t_in: f64::INFINITY, ..base() }, "--t-in must be finite, not inf"),
    ];
    for (flag, settings, message) in cases {
        let e = settings.config(Params::default(), Naming::Flag).unwrap_err();
        assert_eq!(e.to_string(), message);
        let o = gearpair(&["study", flag, "--out", "/nonexistent-never-written"]);
        assert_eq!(o.status.code(), Some(2), "{flag}");
        assert_eq!(String::from_utf8_lossy(&o.stderr).trim_end().lines().last(), Some(format!("gearpair: error: {message}").as_str()));
        let keyword = settings.config(Params::default(), Naming::Keyword).unwrap_err().to_string();
        assert_eq!(format!("--{}", keyword.replace("te_sigma_scan", "te-sigma-scan").replace("t_in", "t-in")), message);
    }
}

/// Every setting a message can name is a flag of the command line.
#[test]
fn every_setting_named_in_messages_is_a_flag_of_the_command_line() {
    let help: String = ["study", "sweep", "simulate", "step-study", "diagnose"]
        .iter()
        .map(|sub| String::from_utf8_lossy(&gearpair(&[sub, "--help"]).stdout).into_owned())
        .collect();
    // An option line of the help starts with the flag, then its value or its doc.
    let is_option =
        |flag: &str| help.lines().map(str::trim_start).any(|l| l.strip_prefix(flag).is_some_and(|r| r.is_empty() || r.starts_with(' ')));
    for n in all_names() {
        let flag = n.get(Naming::Flag);
        assert!(is_option(flag), "{flag} is not a flag of the command line");
    }
    assert!(!is_option("--no-such-flag"));
}

#[test]
fn cli_bad_toml_exits_2_naming_file_and_key() {
    let dir = tmp_dir("toml");
    let cases = [
        ("unknown.toml", "[pinion]\nteeth = 33\n", "pinion.teeth"),
        ("type.toml", "[gear]\nm = \"heavy\"\n", "gear.m"),
        ("bounds.toml", "mesh.zeta = 3.0\n", "mesh.zeta"),
        ("syntax.toml", "[pinion\nz = 33\n", "not a valid TOML"),
    ];
    for (name, text, needle) in cases {
        let f = dir.join(name);
        std::fs::write(&f, text).unwrap();
        let o = gearpair(&["simulate", "--duration", "0.001", "--params", f.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(name) && err.contains(needle), "{name}: message '{err}'");
    }
    let o = gearpair(&["simulate", "--params", dir.join("missing.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    // A good file runs and shapes the CSV.
    let good = dir.join("good.toml");
    std::fs::write(&good, "seed = 4\nte.random = false\n[pinion]\nz = 33\n").unwrap();
    let o = gearpair(&[
        "simulate",
        "--duration",
        "0.001",
        "--interval",
        "1e-4",
        "--outputs",
        "pinion.ay,mesh.dte,mesh.contact",
        "--params",
        good.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "time,pinion.ay,mesh.dte,mesh.contact");
    assert!(lines[1..].iter().all(|l| l.ends_with(",1")), "Integer outputs as integers: {csv}");
    assert_eq!(lines.len(), 12, "{csv}");
    assert!(lines[1..].iter().all(|l| l.split(',').all(|v| v.parse::<f64>().map(|x| x.is_finite()).unwrap_or(false))));
    let _ = std::fs::remove_dir_all(&dir);
}

fn results_json() -> serde_json::Value {
    let (_, dir) = small();
    serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap()
}

#[test]
fn table_consistency_is_computed_from_the_papers_values_as_typed() {
    use gearpair_study::report::format::sig;
    use gearpair_study::report::paper::{TABLE3, TABLE4};
    let (res, dir) = small();
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    let j = results_json();
    let rows = &j["paper_consistency"]["table3_ratios"];
    let c = res.case(Case::C).unwrap();
    // The paper's column is the typed values' quotient, bit for bit; ours is case C's.
    let paper_xy = TABLE3[0][0] / TABLE3[0][1];
    assert_eq!(rows[0]["paper"].as_f64(), Some(paper_xy));
    assert_eq!(rows[2]["paper"].as_f64(), Some(TABLE4[2][0] / (TABLE4[1][0] * 1e-3)));
    assert_eq!(rows[0]["ours"].as_f64(), Some(c.sigma[0].mean / c.sigma[1].mean));
    // One force along n: tan(alpha_w) of the model's geometry.
    assert_eq!(rows[0]["single_force"].as_f64(), Some(res.model.geo.alpha_w.tan()));
    assert!(md.contains(&format!("| pinion σ_x / σ_y | - | {} | {} |", sig(paper_xy, 4), sig(res.model.geo.alpha_w.tan(), 4))));
    assert!(md.contains("## Where the paper's numbers can come from"));
    // The report opens with the summary paragraph, before the set-up.
    let first = md.find("**In short.**").expect("the summary paragraph");
    assert!(first < md.find("## Set-up").unwrap());
    assert_eq!(j["headline"].as_str().map(|h| md.contains(h)), Some(true));
}

#[test]
fn calibration_and_friction_directions_are_run_and_reported() {
    use gearpair::core::FrictionDirection;
    use gearpair_study::signal::increase_pct;
    let (res, dir) = small();
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    // The te.sigma that reproduces Table 4's pinion-y rise, by the linear law, does reproduce it.
    let cal = res.calibrated.as_ref().expect("the calibrated variant");
    let rise = increase_pct(&cal.a.sigma[1], &res.case(Case::B).unwrap().sigma[1]);
    assert!((rise.0 - 65.2).abs() < 5.0, "A vs B at {}: {rise:?}", cal.label);
    assert!(cal.params.te_sigma > 4.0 * res.config.params.te_sigma);
    // Every other friction direction, with its own parameters.
    let dirs: Vec<FrictionDirection> = res.friction_ablation.iter().map(|v| v.params.friction_direction).collect();
    assert_eq!(dirs, [FrictionDirection::LineOfAction, FrictionDirection::AsPrinted]);
    assert_eq!(res.friction_ablation[0].label, "friction.direction=2");
    // Friction turned off the x axis (along n) no longer lifts x most: x's
    // rise falls below the base direction's, beyond both CIs.
    let base = increase_pct(&res.case(Case::C).unwrap().sigma[0], &res.case(Case::D).unwrap().sigma[0]);
    let v = &res.friction_ablation[0];
    let along = increase_pct(&v.c.sigma[0], &v.a.sigma[0]);
    assert!(along.0 + along.1 < base.0 - base.1, "x: {along:?} with friction along n against {base:?}");
    for h in ["## Random friction where the random TE has the paper's effect", "## Friction direction: Table 5"] {
        assert!(md.contains(h), "report.md lacks {h}");
    }
}
