//! docs/cli.md's tables of subcommands and flags are clap's own command
//! (cli/src/cli.rs): every flag, its value name, default and help, so that
//! no flag is typed twice. `GEARPAIR_WRITE_DOCS=1` rewrites them.

use clap::CommandFactory;
use gearpair_cli::cli::{with_flags, Cli, DOC_END};
use std::path::Path;

const PATH: &str = "docs/cli.md";

fn doc_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(PATH)
}

#[test]
fn docs_cli_md_is_the_command_line() {
    let path = doc_path();
    let got = std::fs::read_to_string(&path).unwrap_or_default();
    let want = with_flags(&got, &Cli::command()).unwrap_or_else(|| panic!("{PATH} has no flags:begin / flags:end markers"));
    if std::env::var_os("GEARPAIR_WRITE_DOCS").is_some() {
        std::fs::write(&path, &want).expect("docs/cli.md is written");
    }
    let now = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        now == want,
        "{PATH} differs from the command line's flags; rewrite it with: GEARPAIR_WRITE_DOCS=1 cargo test -p gearpair-cli --test cli_docs"
    );
}

#[test]
fn every_flag_of_simulate_and_step_study_is_in_the_doc() {
    let doc = std::fs::read_to_string(doc_path()).unwrap_or_default();
    let cmd = Cli::command();
    for name in ["simulate", "step-study", "info", "fmu"] {
        let sub = cmd.find_subcommand(name).unwrap_or_else(|| panic!("gearpair {name}"));
        let section = doc.split(&format!("## gearpair {name}\n")).nth(1).unwrap_or_else(|| panic!("{PATH}: no section {name}"));
        let section = section.split("\n## ").next().unwrap();
        for a in sub.get_arguments().filter_map(|a| a.get_long()) {
            assert!(section.contains(&format!("`--{a}`")), "{PATH}: gearpair {name} --{a} missing");
        }
    }
    // A default in the doc is clap's: simulate's --duration.
    assert!(doc.contains("| `--duration` | `<DURATION>` | `0.1` | Simulated time [s] "), "{PATH}: simulate --duration");
}

#[test]
fn an_edited_table_is_drift() {
    let cmd = Cli::command();
    let doc = with_flags(&std::fs::read_to_string(doc_path()).unwrap_or_default(), &cmd).expect("markers");
    let edited = doc.replacen("| `--duration` | `<DURATION>` | `0.1` |", "| `--duration` | `<DURATION>` | `0.2` |", 1);
    assert_ne!(edited, doc);
    assert_eq!(with_flags(&edited, &cmd).as_deref(), Some(doc.as_str()), "the edit is put back");
    assert_eq!(with_flags(&doc.replace(DOC_END, ""), &cmd), None, "an end marker is needed");
}
