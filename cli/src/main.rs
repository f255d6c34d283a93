//! `gearpair`: the command line. With no subcommand it builds GearPair.fmu and
//! the Python package's abi3 wheel (dist/gearpair-*.whl), then
//! runs the paper's study on the built-in defaults into `report/` and a
//! default speed sweep of the paper's pair into the same folder (a `Speed
//! sweep` section of report.md).

use clap::Parser;
use gearpair::core::profile::StaticTeError;
use gearpair::core::registry::{self, Access, Kind, Var};
use gearpair::core::{Inputs, Model, ParamError, ParamSet, SimError, T_IN_RATED};
use gearpair_build::PackageError;
use gearpair_cli::cli::{
    outputs, outputs_help, Cli, Command, DiagnoseArgs, InfoArgs, ParamArgs, SimulateArgs, StaticTeArgs, StepArgs, StudyArgs, SweepArgs,
};
use gearpair_cli::Plotters;
use gearpair_study::diagnosis::diagnose::run_diagnose;
use gearpair_study::paramfile::{load_params, InputError};
use gearpair_study::registry::{T_LOAD, WINDOW};
use gearpair_study::report::sweep::{append_to_report, linear_summary, write_sweep_with};
use gearpair_study::report::{write_report, ReportError};
use gearpair_study::run::{channel, study_inputs};
use gearpair_study::settings::{finite, run_length, seconds, Naming::Flag};
use gearpair_study::step::{step_study, StepSpec, DEFAULT_STEPS, REF_FACTOR};
use gearpair_study::sweep::relief::run_relief_sweep;
use gearpair_study::sweep::{run_sweep, sweep_base_params, SweepError, SweepSpec};
use gearpair_study::{config, run_study, SettingsError, StudyConfig, StudyError, StudyKey, StudyResult};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

/// Why a command failed; exit code 2 for bad input, 1 for a failed run.
#[derive(Debug, thiserror::Error)]
enum CliError {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error(transparent)]
    Param(#[from] ParamError),
    #[error(transparent)]
    Study(#[from] StudyError),
    #[error(transparent)]
    Sweep(#[from] SweepError),
    #[error(transparent)]
    Report(#[from] ReportError),
    #[error(transparent)]
    Settings(#[from] SettingsError),
    #[error("--t-in/--points: {0}")]
    StaticTe(#[from] StaticTeError),
    #[error("--outputs: unknown output '{name}'. {}", outputs_help())]
    UnknownOutput { name: String },
    #[error("{}: {source}", .path.display())]
    Create { path: PathBuf, source: std::io::Error },
    #[error("writing the CSV: {0}")]
    Csv(std::io::Error),
    #[error("simulation stopped: {0}")]
    Stopped(SimError),
    #[error("building {}: {source}", .path.display())]
    Fmu { path: PathBuf, source: PackageError },
}

impl CliError {
    fn exit_code(&self) -> u8 {
        match self {
            CliError::Study(e) if !e.is_user_error() => 1,
            CliError::Sweep(e) if !e.is_user_error() => 1,
            CliError::Report(_) => 1,
            CliError::Csv(_) | CliError::Stopped(_) | CliError::Fmu { .. } => 1,
            _ => 2,
        }
    }
}

fn params_of(a: &ParamArgs, base: ParamSet) -> Result<ParamSet, CliError> {
    Ok(load_params(base, a.params.as_deref(), &a.set)?)
}

/// The command line's name of the study's setting `k`.
fn flag(k: StudyKey) -> &'static str {
    k.name(Flag)
}

/// The chosen outputs (all when none is named).
fn chosen_outputs(names: &[String]) -> Result<Vec<&'static Var>, CliError> {
    if names.is_empty() {
        return Ok(outputs().collect());
    }
    names.iter().map(|n| outputs().find(|v| v.name == n.trim()).ok_or_else(|| CliError::UnknownOutput { name: n.clone() })).collect()
}

/// One CSV cell: Integer outputs as integers, Real ones in the shortest
/// form that reads back to the same double.
fn cell(v: &Var, o: &gearpair::core::Outputs) -> String {
    let Access::Output(get) = v.access else { unreachable!("outputs only") };
    let x = get(o);
    if v.kind == Kind::Real {
        format!("{x:e}")
    } else {
        format!("{}", x as i64)
    }
}

fn simulate(a: SimulateArgs) -> Result<(), CliError> {
    let mut p = params_of(&a.params, ParamSet::DEFAULT)?;
    if let Some(s) = a.seed {
        p.set(registry::Key::Seed, s as f64)?;
    }
    run_length((StudyKey::Duration.names(), a.duration), (StudyKey::Interval.names(), a.interval), p.params.h, Flag)?;
    finite(flag(StudyKey::TIn), a.t_in)?;
    let chosen = chosen_outputs(&a.outputs)?;
    // T_load balances T_in less the friction loss, unless it is given.
    let inputs = match a.t_load {
        Some(t_load) => Inputs { t_in: a.t_in, t_load: finite(T_LOAD.flag, t_load)?, omega_in: p.params.omega0 },
        None => study_inputs(&p.params, a.t_in)?,
    };
    let schedule = gearpair_study::simulate::Schedule::constant(inputs);
    let rows = gearpair_study::simulate::Rows::new(Arc::new(Model::new(&p.params)?), p.seed, schedule, a.duration, a.interval)
        .map_err(CliError::Stopped)?;
    if let Err(e) = rows.equilibrium() {
        eprintln!("gearpair simulate: warning: {e}; the run starts from Newton's last iterate");
    }
    let mut out: Box<dyn Write> = match &a.out {
        Some(f) => {
            Box::new(std::io::BufWriter::new(std::fs::File::create(f).map_err(|source| CliError::Create { path: f.clone(), source })?))
        }
        None => Box::new(std::io::BufWriter::new(std::io::stdout().lock())),
    };
    let names: Vec<&str> = std::iter::once("time").chain(chosen.iter().map(|v| v.name)).collect();
    writeln!(out, "{}", names.join(",")).map_err(CliError::Csv)?;
    for o in rows {
        let o = o.map_err(CliError::Stopped)?;
        let row: Vec<String> = std::iter::once(format!("{:e}", o.t)).chain(chosen.iter().map(|v| cell(v, &o))).collect();
        writeln!(out, "{}", row.join(",")).map_err(CliError::Csv)?;
    }
    out.flush().map_err(CliError::Csv)
}

/// The study's settings from the command line, checked by the study crate.
fn study_config(a: &StudyArgs) -> Result<StudyConfig, CliError> {
    let p = params_of(&a.params, ParamSet::new(config::study_base_params()))?;
    Ok(a.settings.0.config(p.params, Flag)?)
}

fn study(a: StudyArgs, command: &str) -> Result<(), CliError> {
    let cfg = study_config(&a)?;
    set_threads(a.threads);
    let s = &a.settings.0;
    let cases: Vec<String> = s.cases.iter().map(|c| c.to_string()).collect();
    eprintln!(
        "gearpair study: cases {}, up to {} realisations, {} s records, output {}",
        cases.join(","),
        s.realisations,
        s.duration,
        a.out.display()
    );
    let res = run_study(cfg)?;
    write_report(&a.out, &res, command, &Plotters).map_err(StudyError::from)?;
    print_summary(&res);
    eprintln!("report written to {} ({:.1} s)", a.out.join("report.md").display(), res.wall);
    Ok(())
}

fn print_summary(res: &StudyResult) {
    println!("{:<5} {:>4} {}", "case", "R", (0..6).map(|k| format!("{:>22}", channel(k))).collect::<String>());
    for c in &res.cases {
        let cells: String = c.sigma.iter().map(|e| format!("{:>22}", format!("{:.4} ±{:.2}%", e.mean, 100.0 * e.rel()))).collect();
        println!("{:<5} {:>4} {}", c.case, c.seeds.len(), cells);
    }
}

fn step(a: StepArgs) -> Result<(), CliError> {
    let p = params_of(&a.params, ParamSet::DEFAULT)?;
    seconds(WINDOW.flag, a.window)?;
    seconds(flag(StudyKey::Interval), a.interval)?;
    let model = Model::new(&p.params)?;
    let spec = StepSpec {
        steps: if a.steps.is_empty() { DEFAULT_STEPS.to_vec() } else { a.steps.clone() },
        t_in: a.t_in,
        t_discard: a.discard.unwrap_or_else(|| config::auto_discard(&model)),
        t_window: a.window,
        dt_sample: a.interval,
        ref_factor: REF_FACTOR,
        seed: p.seed,
    };
    let st = step_study(&p.params, &spec)?;
    println!("{}", st.markdown());
    println!("DTE fluctuation RMS (reference): {:e} m", st.dte_rms);
    match st.largest_stable_listed {
        Some(h) => println!("largest listed step that does not diverge: {h:e} s"),
        None => println!("every listed step diverges"),
    }
    if let Some((lo, hi)) = st.limit_bracket {
        println!("stability limit (bisection): between {lo:.4e} and {hi:.4e} s");
    }
    println!("RK4 linear limit 2 sqrt(2)/omega_max: {:.4e} s", st.rk4_linear_limit);
    Ok(())
}

/// Builds the FMI 2.0 FMU at `out` and the FMI 3.0 one next to it
/// (GearPair.fmu: GearPair-fmi3.fmu) through the packaging crate, which
/// builds the release library first, natively and for every platform whose
/// toolchain is present; the others are named with how to install them.
fn fmu(out: &Path) -> Result<(), CliError> {
    let written = gearpair_build::build_fmu(out).map_err(|source| CliError::Fmu { path: out.to_path_buf(), source })?;
    for m in &written.left_out {
        eprintln!("left out {m}");
    }
    eprintln!("wrote {} and {} ({})", written.fmi2.display(), written.fmi3.display(), written.platforms.join(", "));
    Ok(())
}

/// Builds the Python package's library and writes its abi3 wheel into `dist`.
fn python_wheel(dist: &Path) -> Result<(), CliError> {
    let root = gearpair_build::crate_root();
    let path =
        gearpair_build::wheel::build_wheel(&root, &root.join(dist)).map_err(|source| CliError::Fmu { path: dist.to_path_buf(), source })?;
    eprintln!("wrote {} (pip install {})", path.display(), path.display());
    Ok(())
}

fn command_line() -> String {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quoted: Vec<String> = args
        .iter()
        .map(|a| {
            if a.chars().any(|c| c.is_whitespace() || "\"'$\\".contains(c)) {
                format!("'{}'", a.replace('\'', "'\\''"))
            } else {
                a.clone()
            }
        })
        .collect();
    if quoted.is_empty() {
        "cargo run --release".to_string()
    } else {
        format!("cargo run --release -- {}", quoted.join(" "))
    }
}

fn set_threads(threads: Option<usize>) {
    if let Some(t) = threads {
        // Fails only when the global pool exists already; then the default pool is used.
        let _ = rayon::ThreadPoolBuilder::new().num_threads(t.max(1)).build_global();
    }
}

/// The sweep's settings and parameters from the command line, checked by the study crate.
fn sweep_config(a: &SweepArgs) -> Result<(ParamSet, SweepSpec), CliError> {
    let p = params_of(&a.params, ParamSet::new(sweep_base_params()))?;
    let spec = a.settings.0.spec(p.seed, Flag)?;
    Ok((p, spec))
}

/// Runs a sweep into `a.out`; returns its markdown section. With
/// `--with-relief`, runs it again with tip relief over ISO's main resonance
/// range ([`run_relief_sweep`]) and reports the change in the same section.
fn sweep(a: &SweepArgs, command: &str) -> Result<String, CliError> {
    let (p, spec) = sweep_config(a)?;
    set_threads(a.threads);
    if a.linear_only {
        let model = Model::new(&p.params)?;
        print!("{}", linear_summary(&model, spec.t_in));
        return Ok(String::new());
    }
    eprintln!(
        "gearpair sweep: {} speeds {}..{} rpm ({}), direction {}, {} mesh cycles each, output {}",
        spec.points,
        spec.from_rpm,
        spec.to_rpm,
        spec.spacing,
        spec.direction,
        spec.cycles,
        a.out.display()
    );
    let res = run_sweep(&p.params, &spec)?;
    let with_relief = if a.with_relief { run_relief_sweep(&res)? } else { None };
    if let Some(r) = &with_relief {
        eprintln!(
            "gearpair sweep: with tip relief, {} speeds in ISO's main resonance range ({:.1} s)",
            r.result.spec.points, r.result.wall
        );
    }
    let md = write_sweep_with(&a.out, &res, with_relief.as_ref(), command, &Plotters)?;
    eprintln!("sweep written to {} ({:.1} s)", a.out.join("sweep.md").display(), res.wall);
    Ok(md)
}

/// The main job's sweep: the defaults into `report/`, its section appended
/// to report.md, with the run with tip relief over ISO's main resonance range.
fn main_job_sweep(command: &str) -> Result<(), CliError> {
    let a = SweepArgs::parse_defaults(config::OUT);
    let md = sweep(&a, &format!("{command}   # the main job; alone: cargo run --release -- sweep --with-relief --out {}", config::OUT))?;
    Ok(append_to_report(&a.out, &md)?)
}

/// Depths of the main job's pinion root crack, as shares of the deepest
/// crack the model supports at the default crack angle (docs/validation.md's
/// table of the mesh stiffness against the depth has the same shares).
const MAIN_JOB_CRACK_SHARES: [f64; 4] = [0.0, 0.25, 0.5, 0.75];

/// The main job's fault detection: `gearpair diagnose` of a root crack on
/// pinion tooth 0 at the paper's operating point into `report/diagnose/`,
/// its section appended to report.md.
fn main_job_diagnose(command: &str) -> Result<(), CliError> {
    let p = config::study_base_params();
    let pinion = Model::new(&p)?.geo.pinion;
    let q_max = gearpair::core::crack::crack_depth_limit(&pinion, p.pinion.faults.crack.nu);
    let sizes: Vec<f64> = MAIN_JOB_CRACK_SHARES.iter().map(|s| s * q_max).collect();
    let out = format!("{}/diagnose", config::OUT);
    let a = DiagnoseArgs::main_job(&out, &sizes);
    let alone =
        format!("cargo run --release -- diagnose --fault pinion.crack.q --sizes {} --set pinion.crack.tooth=0 --out {out}", csv_of(&sizes));
    let md = diagnose_into(a, &format!("{command}   # the main job; alone: {alone}"))?;
    let shares = MAIN_JOB_CRACK_SHARES.map(|s| format!("{:.0} %", 100.0 * s)).join(", ");
    let intro = format!(
        "A root crack on pinion tooth 0 (crack angle {:.0} deg) at {shares} of the deepest crack the model supports ({:.4} mm); files in `{out}/` (docs/diagnosis.md).\n\n",
        p.pinion.faults.crack.nu.to_degrees(),
        q_max * 1e3
    );
    let section = md.replacen("\n\n", &format!("\n\n{intro}"), 1);
    Ok(append_to_report(Path::new(config::OUT), &section.replacen("# Fault detection", "## Fault detection: a pinion root crack", 1))?)
}

fn csv_of(v: &[f64]) -> String {
    v.iter().map(|q| format!("{q:e}")).collect::<Vec<_>>().join(",")
}

fn info(a: InfoArgs) -> Result<(), CliError> {
    let p = params_of(&a.params, ParamSet::DEFAULT)?;
    finite(flag(StudyKey::TIn), a.t_in)?;
    print!("{}", gearpair_study::info::summary(&p.params, a.t_in)?);
    if a.paper_equations {
        print!("\n{}", gearpair_study::paper_equations::summary(&p.params, a.t_in)?);
    }
    Ok(())
}

fn static_te(a: StaticTeArgs) -> Result<(), CliError> {
    let p = params_of(&a.params, ParamSet::DEFAULT)?;
    let m = Model::new(&p.params)?;
    let torques = if a.t_in.is_empty() { vec![T_IN_RATED] } else { a.t_in.clone() };
    let runs = torques.iter().map(|&t| m.static_te_at(t, a.points, a.cycle)).collect::<Result<Vec<_>, _>>()?;
    let mut out = std::io::stdout().lock();
    let mut w = |line: String| writeln!(out, "{line}").map_err(CliError::Csv);
    if a.csv {
        w("t_in,psi,te,n_pairs,n_loaded,s_0,load_0,s_1,load_1,s_2,load_2,k_0,k_1,k_2".into())?;
        for r in &runs {
            for q in &r.points {
                let mut line = format!("{},{},{},{},{}", r.t_in, q.psi, q.te, q.n_pairs, q.n_loaded);
                for j in 0..q.s.len() {
                    if j < q.n_pairs {
                        line += &format!(",{},{}", q.s[j], q.load[j]);
                    } else {
                        line += ",,";
                    }
                }
                for j in 0..q.k.len() {
                    line += ",";
                    if j < q.n_pairs {
                        line += &q.k[j].to_string();
                    }
                }
                w(line)?;
            }
        }
        return Ok(());
    }
    w(format!("Loaded static transmission error, {} positions per mesh cycle (SI units; TE in um)", a.points))?;
    w("| T_in [N m] | W [N] | TE mean [um] | TE peak-to-peak [um] | loaded contact ratio | largest pair load [N] |".into())?;
    w("|---:|---:|---:|---:|---:|---:|".into())?;
    for r in &runs {
        w(format!(
            "| {} | {:.1} | {:.4} | {:.4} | {:.4} | {:.1} |",
            r.t_in,
            r.w,
            r.mean() * 1e6,
            r.peak_to_peak() * 1e6,
            r.loaded_contact_ratio(),
            r.max_pair_load()
        ))?;
    }
    Ok(())
}

/// Runs a diagnosis into `a.out`: diagnose.md (also printed), diagnose.json,
/// records.csv, pod.csv and roc.csv.
fn diagnose(a: DiagnoseArgs, command: &str) -> Result<(), CliError> {
    print!("{}", diagnose_into(a, command)?);
    Ok(())
}

/// Runs a diagnosis into `a.out` and returns its diagnose.md.
fn diagnose_into(a: DiagnoseArgs, command: &str) -> Result<String, CliError> {
    let p = params_of(&a.params, ParamSet::new(config::study_base_params()))?;
    let cfg = a.settings.0.config(&a.fault, p, Flag)?;
    set_threads(a.threads);
    eprintln!(
        "gearpair diagnose: fault {} at {} sizes, {} realisations healthy and per size, {} pinion revolutions each, output {}",
        cfg.fault.name(),
        cfg.sizes.len(),
        cfg.realisations,
        cfg.revolutions,
        a.out.display()
    );
    let d = run_diagnose(&cfg)?;
    let mut files = d.files(command);
    std::fs::create_dir_all(&a.out).map_err(|source| CliError::Create { path: a.out.clone(), source })?;
    for (name, text) in &files {
        let path = a.out.join(name);
        std::fs::write(&path, text).map_err(|source| CliError::Create { path, source })?;
    }
    Ok(std::mem::take(&mut files[0].1))
}

fn main() -> ExitCode {
    gearpair_study::progress::install(gearpair_cli::bars::make);
    let cli = Cli::parse();
    let command = command_line();
    let r = match cli.command {
        Some(Command::Fmu(a)) => fmu(&a.out),
        Some(Command::Simulate(a)) => simulate(a),
        Some(Command::Study(a)) => study(a, &command),
        Some(Command::StepStudy(a)) => step(a),
        Some(Command::Info(a)) => info(a),
        Some(Command::StaticTe(a)) => static_te(a),
        Some(Command::Sweep(a)) => sweep(&a, &command).map(|md| print!("{md}")),
        Some(Command::Diagnose(a)) => diagnose(a, &command),
        None => {
            // The FMU first; a failure there is reported but does not stop the study.
            let built = fmu(Path::new("GearPair.fmu"));
            if let Err(e) = &built {
                eprintln!("gearpair: error: {e}; running the study anyway");
            }
            // The Python package's abi3 wheel into dist/ (pip install dist/gearpair-*.whl);
            // reported like the FMU, not stopping the study.
            let wheel = python_wheel(Path::new("dist"));
            if let Err(e) = &wheel {
                eprintln!("gearpair: error: {e}; running the study anyway");
            }
            study(StudyArgs::parse_defaults(), &command)
                .and_then(|()| main_job_sweep(&command))
                .and_then(|()| main_job_diagnose(&command))
                .and(built)
                .and(wheel)
        }
    };
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gearpair: error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
