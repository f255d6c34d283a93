//! The two settings tables together (the study's, [`crate::StudySettings`],
//! and the sweep's, [`crate::sweep::SweepSettings`]): every name, the
//! tables of docs/settings.md and the Python stub. The machinery of a table
//! is [`crate::registry`].

use crate::registry::{Name, Row, Table, T_LOAD, WINDOW};
use std::fmt::Write as _;

/// Every name of every table (and [`T_LOAD`], [`WINDOW`]), each once.
pub fn all_names() -> Vec<Name> {
    let mut names: Vec<Name> = crate::StudySettings::rows().iter().chain(crate::sweep::SweepSettings::rows()).map(|r| r.name).collect();
    names.extend([T_LOAD, WINDOW]);
    let mut seen = Vec::new();
    names.retain(|n| {
        let new = !seen.contains(n);
        seen.push(*n);
        new
    });
    names
}

/// A table of `rows` in markdown: flag, keyword, type, default, unit, allowed, doc.
pub fn markdown_table(rows: &[Row]) -> String {
    let mut s = String::from("| Flag | Python keyword | Type | Default | Unit | Allowed | Description |\n|---|---|---|---|---|---|---|\n");
    for r in rows {
        let unit = if r.unit.is_empty() { "-" } else { r.unit };
        let _ = writeln!(
            s,
            "| `{}` | `{}` | {} | {} | {unit} | {} | {} |",
            r.name.flag,
            r.name.keyword,
            r.kind.python().replace('|', "\\|"),
            r.default_text(),
            r.allowed,
            r.doc.trim()
        );
    }
    s
}

/// docs/settings.md: the tables of the study's and the sweep's settings.
pub fn markdown() -> String {
    format!(
        "# Settings of the study and the sweep\n\n\
         <!-- generated from study/src/config.rs and study/src/sweep/mod.rs (the settings! tables); \
         rewrite with: GEARPAIR_WRITE_DOCS=1 cargo test -p gearpair-study --test settings_docs -->\n\n\
         Each setting is a flag of the command line and a keyword argument of the Python\n\
         package, with the same default; a bad value is refused with the same message,\n\
         naming it as the front end does. A switch is on by default; its flag turns it off\n\
         (`--no-step-study`), its keyword takes `True` or `False`. An unset setting\n\
         (`None` in Python) is computed as the table says.\n\n\
         ## `gearpair study`, `gearpair.study(...)`\n\n{}\n\
         ## `gearpair sweep`, `gearpair.sweep(...)`\n\n{}",
        markdown_table(crate::StudySettings::rows()),
        markdown_table(crate::sweep::SweepSettings::rows())
    )
}

/// The keyword parameters of `rows` in a Python signature, with their
/// types and defaults.
fn python_parameters(rows: &[Row]) -> String {
    rows.iter().map(|r| format!("    {}: {} = {},\n", r.name.keyword, r.kind.python(), r.python_default())).collect()
}

/// python/gearpair/__init__.pyi: the package's functions with explicit
/// keyword parameters, the settings from the tables.
pub fn pyi() -> String {
    format!(
        "# Generated from the settings tables of the study crate (study/src/registry.rs);\n\
         # rewrite with: GEARPAIR_WRITE_DOCS=1 cargo test -p gearpair-study --test settings_docs\n\
         from collections.abc import Callable\n\
         from os import PathLike\n\
         from typing import Any\n\n\
         __version__: str\n\n\
         def parameters() -> list[dict[str, Any]]: ...\n\
         def inputs() -> list[dict[str, Any]]: ...\n\
         def outputs() -> list[dict[str, Any]]: ...\n\
         def simulate(\n    duration: float,\n    interval: float,\n    params: dict[str, float | int | bool] | None = None,\n    \
         outputs: list[str] | None = None,\n    inputs: dict[str, Any] | None = None,\n) -> dict[str, Any]: ...\n\
         def study(\n    *,\n    client: Any = None,\n    progress: bool | Callable[[str, int, int], object] = True,\n    \
         params: dict[str, float | int | bool] | None = None,\n{}    out: str | PathLike[str] | None = None,\n    command: str | None = None,\n\
         ) -> dict[str, Any]: ...\n\
         def sweep(\n    *,\n    client: Any = None,\n    progress: bool | Callable[[str, int, int], object] = True,\n    \
         params: dict[str, float | int | bool] | None = None,\n{}    linear_only: bool = False,\n    out: str | PathLike[str] | None = None,\n    \
         command: str | None = None,\n) -> dict[str, Any]: ...\n",
        python_parameters(crate::StudySettings::rows()),
        python_parameters(crate::sweep::SweepSettings::rows())
    )
}
