//! docs/variables.md's variable list is the registry's (one source of truth).

use gearpair::core::registry::VARIABLES;
use gearpair_build::{crate_root, with_variables, VARIABLES_DOC_PATH, VARIABLES_END};

fn checked_in() -> String {
    let path = crate_root().join(VARIABLES_DOC_PATH);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn variables_doc_matches_the_registry() {
    let text = checked_in();
    let expected = with_variables(&text).expect("markers");
    assert!(
        text == expected,
        "{VARIABLES_DOC_PATH}'s variable list differs from the registry; regenerate it with\n    cargo run -p gearpair-build --bin package-fmu -- --write-variables"
    );
    for v in VARIABLES {
        assert!(text.contains(&format!("| `{}` |", v.name)), "{} missing", v.name);
    }
}

#[test]
fn an_edited_row_is_drift() {
    // A start value changed by hand inside the markers is put back.
    let text = checked_in();
    let edited = text.replacen(
        "| `solver.h` | 116 | Real | parameter | fixed | 1e-5 |",
        "| `solver.h` | 116 | Real | parameter | fixed | 2e-5 |",
        1,
    );
    assert_ne!(edited, text, "the row of solver.h is in {VARIABLES_DOC_PATH}");
    assert_eq!(with_variables(&edited).expect("markers"), with_variables(&text).expect("markers"));
    // Without its end marker the list is refused, not appended.
    let cut = text.replace(VARIABLES_END, "");
    assert_eq!(with_variables(&cut).unwrap_err().to_string(), format!("{VARIABLES_DOC_PATH}: no variable-list end marker"));
}

#[test]
fn the_readme_links_the_list_and_holds_no_copy() {
    let readme = std::fs::read_to_string(crate_root().join("README.md")).expect("README.md");
    assert!(readme.contains("(docs/variables.md)"), "README.md links docs/variables.md");
    assert!(!readme.contains("<!-- variables:begin"), "README.md holds no second copy of the variable list");
}
