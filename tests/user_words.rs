//! Docs, code and tests speak to users: no references to the project's
//! issue numbers ("issue 12" means nothing outside the project) and no
//! placeholder section numbers such as "2.2.?". CHANGELOG.md is left out
//! only for its history before 0.2.0; everything else in the tree is read.
//! (The source paper is "the paper"; `gearpair info --seed-equations` is
//! kept as an alias only, cli/tests/info.rs.)

use std::path::{Path, PathBuf};

const ROOTS: &[&str] = &["README.md", "docs", "src", "study", "cli", "build", "python", "tests", "bench", "examples", "fmpy_tests"];
const TEXT: &[&str] = &["rs", "md", "py", "pyi", "sh", "c", "h", "toml", "txt"];

fn files(p: &Path, out: &mut Vec<PathBuf>) {
    if p.is_dir() {
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if name == "target" || name.starts_with('.') || name == "__pycache__" {
            return;
        }
        for e in std::fs::read_dir(p).expect("a readable folder").flatten() {
            files(&e.path(), out);
        }
    } else if p.extension().and_then(|e| e.to_str()).is_some_and(|e| TEXT.contains(&e)) {
        out.push(p.to_path_buf());
    }
}

/// "issue" followed by spaces and a digit, in any case.
fn issue_reference(line: &str) -> bool {
    let lower = line.to_ascii_lowercase();
    lower.match_indices("issue").any(|(i, _)| {
        let rest = lower[i + 5..].trim_start_matches([' ', '#']);
        rest.len() < lower.len() - i - 5 && rest.starts_with(|c: char| c.is_ascii_digit())
    })
}

#[test]
fn no_issue_numbers_and_no_placeholder_sections() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut all = Vec::new();
    for r in ROOTS {
        files(&root.join(r), &mut all);
    }
    assert!(all.len() > 100, "the tree is read: {} files", all.len());
    let me = root.join("tests/user_words.rs");
    let mut found = Vec::new();
    for f in all.iter().filter(|f| **f != me) {
        let Ok(text) = std::fs::read_to_string(f) else { continue };
        for (n, line) in text.lines().enumerate() {
            if issue_reference(line) || line.contains(".?)") || line.contains(".?,") {
                found.push(format!("{}:{}: {}", f.strip_prefix(root).unwrap_or(f).display(), n + 1, line.trim()));
            }
        }
    }
    assert!(found.is_empty(), "say what is meant instead:\n{}", found.join("\n"));
}

#[test]
fn the_check_sees_a_reference() {
    assert!(issue_reference("as issue 12 asked"));
    assert!(issue_reference("(Issue #7)"));
    assert!(!issue_reference("an issue with the host"));
    assert!(!issue_reference("issues"));
}
