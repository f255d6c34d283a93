//! The `gearpair` command line's arguments (clap): the subcommands and
//! their flags. The flags of `study` and `sweep` that are settings come
//! from the settings tables ([`TableArgs`]); docs/cli.md is generated from
//! [`Cli`]'s clap command (cli/tests/cli_docs.rs).

// The flags' doc comments are their help texts, where "[s]" is a unit:
// escaped for rustdoc, the backslashes would show in `--help`.
#![allow(rustdoc::broken_intra_doc_links)]

use crate::args::TableArgs;
use clap::{Args, Parser, Subcommand};
use gearpair::core::registry::{self, Causality, Var};
use gearpair::core::T_IN_RATED;
use gearpair_study::diagnosis::diagnose::DiagnoseSettings;
use gearpair_study::paramfile::parameter_list;
use gearpair_study::sweep::SweepSettings;
use gearpair_study::{config, StudySettings};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "gearpair",
    version,
    about = "Stochastic spur-gear-pair dynamics: FMU, single runs and the paper's study",
    long_about = "Stochastic spur-gear-pair dynamics (6-DOF bending-torsional model, random transmission error and random friction).\n\nWith no subcommand: builds GearPair.fmu and the Python wheel (dist/), then runs the paper's study (cases A-D) and a default speed sweep (500-9000 rpm, both directions) with the built-in defaults into ./report."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Build the Co-Simulation FMUs: GearPair.fmu (FMI 2.0) and GearPair-fmi3.fmu (FMI 3.0) next to it
    Fmu(FmuArgs),
    /// One run to CSV (one row per output interval), with the FMU's output names
    Simulate(SimulateArgs),
    /// The paper's study: cases A-D over realisations, tables, spectra, figures, report.md
    Study(StudyArgs),
    /// Step-size study of the RK4 integrator: DTE error against h/8 and the largest stable step
    StepStudy(StepArgs),
    /// Geometry, mesh stiffness (against ISO 6336), damping, natural frequencies and the balanced load of a parameter set
    Info(InfoArgs),
    /// Stepped speed sweep: DTE, dynamic factor, accelerations, contact loss and mesh lines per speed, up and down, against ISO 6336-1's resonance speed
    Sweep(SweepArgs),
    /// Loaded static transmission error over one mesh cycle (quasi-static contact with the profile modification): TE peak-to-peak, loaded contact ratio, load per pair
    StaticTe(StaticTeArgs),
    /// Probability of detection of a fault (any model parameter and its sizes): healthy and faulty realisations of case C, ten condition indicators on the pinion's time-synchronous average, thresholds at a false-alarm rate, PoD with Clopper-Pearson intervals, ROC and AUC (docs/diagnosis.md)
    Diagnose(DiagnoseArgs),
}

#[derive(Args, Debug, Clone)]
#[command(after_long_help = parameter_list())]
pub struct DiagnoseArgs {
    /// The fault: a model parameter by its name (e.g. te.pitch_sigma, pinion.C_a), whose values --sizes lists
    #[arg(long, value_name = "NAME")]
    pub fault: String,
    /// The settings of the diagnosis's table (gearpair_study::diagnosis::diagnose::DiagnoseSettings).
    #[command(flatten)]
    pub settings: TableArgs<DiagnoseSettings>,
    /// Output folder (diagnose.md, diagnose.json, records.csv, pod.csv, roc.csv)
    #[arg(long, default_value = "diagnose")]
    pub out: PathBuf,
    /// Worker threads (default: all cores)
    #[arg(long)]
    pub threads: Option<usize>,
    #[command(flatten)]
    pub params: ParamArgs,
}

#[derive(Args, Debug)]
pub struct StaticTeArgs {
    /// Drive torques on the pinion [N m], comma-separated (one summary row each; default: the paper's rated torque)
    #[arg(long, value_delimiter = ',')]
    pub t_in: Vec<f64>,
    /// Pinion positions per mesh cycle
    #[arg(long, default_value_t = 256)]
    pub points: usize,
    /// Print every position as CSV (t_in, psi, TE, pairs loaded, each pair's s and load, each pair's stiffness) instead of the summary table
    #[arg(long)]
    pub csv: bool,
    /// Mesh cycle N: the pinion's roll distance from N p_b, where pinion tooth N mod z_p and gear tooth N mod z_g enter contact (with tooth faults the TE depends on the teeth in mesh)
    #[arg(long, default_value_t = 0, allow_negative_numbers = true)]
    pub cycle: i64,
    #[command(flatten)]
    pub params: ParamArgs,
}

/// Model parameters: a TOML file and NAME=VALUE overrides.
#[derive(Args, Debug, Clone)]
pub struct ParamArgs {
    /// TOML parameter file with the structured names (nested tables such as [pinion] z = 33, or dotted keys), SI units
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
    /// Set one parameter, e.g. --set pinion.z=31 --set te.random=false (repeatable; after --params)
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

#[derive(Args, Debug)]
pub struct InfoArgs {
    /// Drive torque on the pinion [N m]
    #[arg(long, default_value_t = T_IN_RATED)]
    pub t_in: f64,
    /// Also evaluate the paper's eq. (1) as printed: delta under rigid rotation, the random walk, the static force, no damping, the 0.15 ms step (docs/model.md, section 10)
    #[arg(long, alias = "seed-equations")]
    pub paper_equations: bool,
    #[command(flatten)]
    pub params: ParamArgs,
}

#[derive(Args, Debug)]
pub struct FmuArgs {
    /// Where to write the FMI 2.0 FMU (the FMI 3.0 one goes next to it, NAME-fmi3.fmu)
    #[arg(long, short, default_value = "GearPair.fmu")]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
#[command(after_help = outputs_help())]
pub struct SimulateArgs {
    /// Simulated time [s] (rows at every multiple of --interval up to it, and a last row at it when it is no multiple)
    #[arg(long, default_value_t = 0.1)]
    pub duration: f64,
    /// Output interval [s]
    #[arg(long, default_value_t = StudySettings::default().interval)]
    pub interval: f64,
    /// Comma-separated outputs, by the FMU's names (default: all; see below)
    #[arg(long, value_delimiter = ',')]
    pub outputs: Vec<String>,
    /// Seed of the random sources (overrides the parameter `seed`)
    #[arg(long)]
    pub seed: Option<u32>,
    /// Drive torque on the pinion [N m]
    #[arg(long, default_value_t = T_IN_RATED)]
    pub t_in: f64,
    /// Load torque on the gear [N m] (default: the torque that balances T_in less the friction loss)
    #[arg(long)]
    pub t_load: Option<f64>,
    /// CSV file to write (default: standard output)
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub params: ParamArgs,
}

#[derive(Args, Debug, Clone)]
#[command(after_long_help = parameter_list())]
pub struct StudyArgs {
    /// The settings of the study's table (gearpair_study::config::StudySettings).
    #[command(flatten)]
    pub settings: TableArgs<StudySettings>,
    /// Output folder
    #[arg(long, default_value = config::OUT)]
    pub out: PathBuf,
    /// Worker threads (default: all cores)
    #[arg(long)]
    pub threads: Option<usize>,
    #[command(flatten)]
    pub params: ParamArgs,
}

#[derive(Args, Debug, Clone)]
#[command(after_long_help = parameter_list())]
pub struct SweepArgs {
    /// The settings of the sweep's table (gearpair_study::sweep::SweepSettings).
    #[command(flatten)]
    pub settings: TableArgs<SweepSettings>,
    /// Output folder (sweep.csv, sweep.md, sweep_speed.svg, sweep_mesh.svg)
    #[arg(long, default_value = "sweep")]
    pub out: PathBuf,
    /// Worker threads (default: all cores)
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print ISO 6336-1's resonance speed and the linear modes of the held pair, and do not sweep
    #[arg(long)]
    pub linear_only: bool,
    /// Also run the speeds in ISO 6336-1's main resonance range with tip relief (long linear relief on both wheels sized to the single-pair deflection at --t-in) and report the change of our peak dynamic factor beside ISO's K_v with C_a (the main job does)
    #[arg(long)]
    pub with_relief: bool,
    #[command(flatten)]
    pub params: ParamArgs,
}

#[derive(Args, Debug)]
pub struct StepArgs {
    /// Steps to try [s], comma-separated
    #[arg(long, value_delimiter = ',')]
    pub steps: Vec<f64>,
    /// Window compared after the transient [s]
    #[arg(long, default_value_t = 0.1)]
    pub window: f64,
    /// Transient left out [s] (default: from the slowest damped mode)
    #[arg(long)]
    pub discard: Option<f64>,
    /// Sample interval of the comparison [s]
    #[arg(long, default_value_t = StudySettings::default().interval)]
    pub interval: f64,
    /// Drive torque on the pinion [N m]
    #[arg(long, default_value_t = T_IN_RATED)]
    pub t_in: f64,
    #[command(flatten)]
    pub params: ParamArgs,
}

/// The outputs `simulate` writes: the registry's, by the FMU's names.
pub fn outputs() -> impl Iterator<Item = &'static Var> {
    registry::of(Causality::Output)
}

pub fn outputs_help() -> String {
    format!(
        "Outputs (columns after `time`): {}.\nParameters: see `gearpair study --help`.",
        outputs().map(|v| v.name).collect::<Vec<_>>().join(", ")
    )
}

impl StudyArgs {
    /// The `study` subcommand's defaults.
    pub fn parse_defaults() -> StudyArgs {
        #[derive(Parser)]
        struct Wrap {
            #[command(flatten)]
            a: StudyArgs,
        }
        Wrap::parse_from(["gearpair"]).a
    }
}

impl SweepArgs {
    /// The main job's sweep: the `sweep` subcommand's defaults with `--with-relief`, writing into `out`.
    pub fn parse_defaults(out: &str) -> SweepArgs {
        #[derive(Parser)]
        struct Wrap {
            #[command(flatten)]
            a: SweepArgs,
        }
        Wrap::parse_from(["gearpair", "--out", out, "--with-relief"]).a
    }
}

impl DiagnoseArgs {
    /// The main job's fault detection: a root crack on pinion tooth 0 at the
    /// paper's operating point, at the given depths [m], into `out`; the
    /// diagnosis's defaults otherwise (100 realisations, false-alarm rate 1 %).
    pub fn main_job(out: &str, sizes: &[f64]) -> DiagnoseArgs {
        #[derive(Parser)]
        struct Wrap {
            #[command(flatten)]
            a: DiagnoseArgs,
        }
        let sizes = sizes.iter().map(|q| format!("{q:e}")).collect::<Vec<_>>().join(",");
        Wrap::parse_from(["gearpair", "--fault", "pinion.crack.q", "--sizes", &sizes, "--set", "pinion.crack.tooth=0", "--out", out]).a
    }
}

/// The markers of the generated part of docs/cli.md.
pub const DOC_BEGIN: &str = "<!-- flags:begin (generated from clap's command of cli/src/cli.rs; rewrite with: GEARPAIR_WRITE_DOCS=1 cargo test -p gearpair-cli --test cli_docs) -->";
pub const DOC_END: &str = "<!-- flags:end -->";

/// One markdown table cell: no `|` and no line break.
fn cell(s: &str) -> String {
    s.trim().replace('|', "\\|").replace('\n', " ")
}

/// The flag of `a` as its help shows it: `-o, --out`.
fn flag_of(a: &clap::Arg) -> String {
    let long = a.get_long().map(|l| format!("--{l}"));
    let short = a.get_short().map(|c| format!("-{c}"));
    match (short, long) {
        (Some(s), Some(l)) => format!("`{s}`, `{l}`"),
        (None, Some(l)) => format!("`{l}`"),
        (Some(s), None) => format!("`{s}`"),
        (None, None) => format!("`<{}>`", a.get_id()),
    }
}

/// Whether `a` takes a value (`--out FILE`), not a switch (`--linear-only`).
fn takes_value(a: &clap::Arg) -> bool {
    !matches!(a.get_action(), clap::ArgAction::SetTrue | clap::ArgAction::SetFalse | clap::ArgAction::Count)
}

/// The value name of `a`, as its help shows it: `<FILE.toml>`, `<DURATION>`.
fn value_of(a: &clap::Arg) -> String {
    if !takes_value(a) {
        return String::new();
    }
    let names: Vec<String> = match a.get_value_names() {
        Some(v) => v.iter().map(|n| n.to_string()).collect(),
        None => vec![a.get_id().as_str().to_ascii_uppercase()],
    };
    names.iter().map(|n| format!("`<{n}>`")).collect::<Vec<_>>().join(" ")
}

/// The default of `a` as its help shows it (`[default: ...]`).
fn default_of(a: &clap::Arg) -> String {
    let d: Vec<String> = a.get_default_values().iter().map(|v| v.to_string_lossy().into_owned()).collect();
    if d.is_empty() || !takes_value(a) {
        String::new()
    } else {
        format!("`{}`", d.join(","))
    }
}

/// The rows' flags of a settings table, when `sub` has every one of them.
fn table_flags(sub: &clap::Command, rows: &[gearpair_study::registry::Row]) -> Option<Vec<&'static str>> {
    let ids: Vec<&'static str> = rows.iter().map(|r| r.name.keyword).collect();
    ids.iter().all(|id| sub.get_arguments().any(|a| a.get_id() == *id)).then_some(ids)
}

/// The generated part of docs/cli.md, from `cmd` (the command line's
/// [`Cli`]): the subcommands, and a table of each one's flags. The flags a
/// settings table makes are named by a link to docs/settings.md, not
/// listed twice.
pub fn flags_markdown(cmd: &clap::Command) -> String {
    use gearpair_study::registry::Table;
    use std::fmt::Write;
    let mut s = format!("{DOC_BEGIN}\n\n| Subcommand | What it does |\n|---|---|\n");
    let subs: Vec<&clap::Command> = cmd.get_subcommands().filter(|c| c.get_name() != "help").collect();
    for c in &subs {
        let _ =
            writeln!(s, "| [`{0}`](#gearpair-{0}) | {1} |", c.get_name(), cell(&c.get_about().map(|a| a.to_string()).unwrap_or_default()));
    }
    for c in &subs {
        let _ = write!(s, "\n## gearpair {}\n\n", c.get_name());
        let tables = [("study", StudySettings::rows()), ("sweep", SweepSettings::rows()), ("diagnosis", DiagnoseSettings::rows())];
        let from_table: Vec<(&str, Vec<&str>)> =
            tables.iter().filter_map(|(name, rows)| table_flags(c, rows).map(|ids| (*name, ids))).collect();
        s += "| Flag | Value | Default | Description |\n|---|---|---|---|\n";
        for a in c.get_arguments() {
            let id = a.get_id().as_str();
            if a.is_hide_set() || id == "help" || id == "version" || from_table.iter().any(|(_, ids)| ids.contains(&id)) {
                continue;
            }
            let help = a.get_help().map(|h| h.to_string()).unwrap_or_default();
            let _ = writeln!(s, "| {} | {} | {} | {} |", flag_of(a), value_of(a), default_of(a), cell(&help));
        }
        for (name, _) in from_table {
            let _ = writeln!(s, "\nAnd every setting of the {name}'s table: [settings.md](settings.md).");
        }
    }
    s + "\n" + DOC_END
}

/// `doc` with the text between [`DOC_BEGIN`] and [`DOC_END`] replaced by
/// [`flags_markdown`] of `cmd`; `None` without both markers in order.
pub fn with_flags(doc: &str, cmd: &clap::Command) -> Option<String> {
    let begin = doc.find("<!-- flags:begin")?;
    let end = doc.find(DOC_END).filter(|&e| e > begin)?;
    Some(format!("{}{}{}", &doc[..begin], flags_markdown(cmd), &doc[end + DOC_END.len()..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_main_jobs_sweep_is_the_default_sweep_with_the_relief_run() {
        let main_job = SweepArgs::parse_defaults("report");
        assert!(main_job.with_relief && !main_job.linear_only);
        assert_eq!(main_job.out, std::path::PathBuf::from("report"));
        assert_eq!(main_job.settings.0, gearpair_study::sweep::SweepSettings::defaults());
    }
}
