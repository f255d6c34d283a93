//! The generated copies of the settings tables stay equal to the tables
//! (study/src/registry.rs): docs/settings.md and the Python package's stub
//! python/gearpair/__init__.pyi and the signatures of `gearpair.study` and
//! `gearpair.sweep` (python/gearpair/_api.py). `GEARPAIR_WRITE_DOCS=1` rewrites them.

use gearpair_study::tables::{markdown, pyi, python_api};
use std::path::Path;

fn check(relative: &str, want: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(relative);
    if std::env::var_os("GEARPAIR_WRITE_DOCS").is_some() {
        std::fs::write(&path, want).expect("the generated file is written");
    }
    let got = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        got == want,
        "{relative} differs from the settings tables; rewrite it with: GEARPAIR_WRITE_DOCS=1 cargo test -p gearpair-study --test settings_docs"
    );
}

#[test]
fn docs_settings_md_is_the_tables() {
    check("docs/settings.md", &markdown());
}

#[test]
fn the_python_stub_is_the_tables() {
    check("python/gearpair/__init__.pyi", &pyi());
}

#[test]
fn the_python_signatures_are_the_tables() {
    check("python/gearpair/_api.py", &python_api());
}
