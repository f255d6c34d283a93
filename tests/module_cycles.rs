//! No module of src/core, src/fmi and study/src depends, through its
//! imports, on a module that depends on it: the module graph of each crate
//! is acyclic. The graph is read from the sources: every `use` of `crate::`,
//! `super::`, `self::` or a child module, and every such path written in
//! the code (`crate::fmi::table::var(..)`), outside comments and the
//! `mod tests` blocks; a name re-exported by a module (`pub use`) counts as
//! the module that defines it, and an inline module (`pub mod arg { .. }`)
//! as its file's. A module's `mod` declarations are not edges.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

type Module = Vec<String>;

/// A token of Rust source with comments, strings and characters removed.
#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    Path, // ::
    Open,
    Close,
    Semi,
    Comma,
    Star,
    Other,
}

fn tokens(src: &str) -> Vec<Tok> {
    let b = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if c == b'/' && b.get(i + 1) == Some(&b'*') {
            i += 2;
            while i + 1 < b.len() && !(b[i] == b'*' && b[i + 1] == b'/') {
                i += 1;
            }
            i += 2;
        } else if c == b'r' && (b.get(i + 1) == Some(&b'"') || b.get(i + 1) == Some(&b'#')) && !prev_ident(b, i) {
            // A raw string r"..." or r#"..."#.
            let mut j = i + 1;
            let mut hashes = 0;
            while b.get(j) == Some(&b'#') {
                hashes += 1;
                j += 1;
            }
            if b.get(j) != Some(&b'"') {
                out.push(Tok::Ident("r".into()));
                i += 1;
                continue;
            }
            j += 1;
            let end: Vec<u8> = std::iter::once(b'"').chain(std::iter::repeat_n(b'#', hashes)).collect();
            while j < b.len() && !b[j..].starts_with(&end) {
                j += 1;
            }
            i = j + end.len();
            out.push(Tok::Other);
        } else if c == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
            out.push(Tok::Other);
        } else if c == b'\'' {
            // A character literal, or a lifetime.
            if b.get(i + 1) == Some(&b'\\') {
                i += 2;
                while i < b.len() && b[i] != b'\'' {
                    i += 1;
                }
                i += 1;
            } else if b.get(i + 2) == Some(&b'\'') {
                i += 3;
            } else {
                i += 1;
            }
            out.push(Tok::Other);
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let s = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push(Tok::Ident(src[s..i].to_string()));
        } else if c.is_ascii_whitespace() {
            i += 1;
        } else if c == b':' && b.get(i + 1) == Some(&b':') {
            out.push(Tok::Path);
            i += 2;
        } else {
            out.push(match c {
                b'{' => Tok::Open,
                b'}' => Tok::Close,
                b';' => Tok::Semi,
                b',' => Tok::Comma,
                b'*' => Tok::Star,
                _ => Tok::Other,
            });
            i += 1;
        }
    }
    out
}

fn prev_ident(b: &[u8], i: usize) -> bool {
    i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')
}

/// The paths a use tree names (`a::{b, c::*}` gives a::b and a::c::*), each
/// as its segments; `self` inside braces names the prefix.
fn expand(t: &[Tok], prefix: &[String], out: &mut Vec<Vec<String>>) {
    let mut i = 0;
    let mut cur: Vec<String> = prefix.to_vec();
    while i < t.len() {
        match &t[i] {
            Tok::Ident(s) if s == "as" => i += 1, // skip the alias
            Tok::Ident(s) if s == "self" && !cur.is_empty() && cur.len() == prefix.len() && !prefix.is_empty() => {}
            Tok::Ident(s) => cur.push(s.clone()),
            Tok::Star => cur.push("*".into()),
            Tok::Open => {
                let mut depth = 0;
                let mut j = i;
                loop {
                    match t[j] {
                        Tok::Open => depth += 1,
                        Tok::Close => {
                            depth -= 1;
                            if depth == 0 {
                                break;
                            }
                        }
                        _ => {}
                    }
                    j += 1;
                }
                // Split the inside at top-level commas.
                let inside = &t[i + 1..j];
                let mut start = 0;
                let mut d = 0;
                for (k, tok) in inside.iter().enumerate() {
                    match tok {
                        Tok::Open => d += 1,
                        Tok::Close => d -= 1,
                        Tok::Comma if d == 0 => {
                            expand(&inside[start..k], &cur, out);
                            start = k + 1;
                        }
                        _ => {}
                    }
                }
                expand(&inside[start..], &cur, out);
                return;
            }
            _ => {}
        }
        i += 1;
    }
    if cur.len() > prefix.len() || (!prefix.is_empty() && !t.is_empty()) {
        out.push(cur);
    }
}

/// One crate's modules: each file's module path, its tokens.
struct Crate {
    files: BTreeMap<Module, Vec<Tok>>,
}

impl Crate {
    fn read(root: &Path) -> Crate {
        let mut files = BTreeMap::new();
        let mut stack = vec![root.to_path_buf()];
        while let Some(dir) = stack.pop() {
            for e in fs::read_dir(&dir).unwrap() {
                let p = e.unwrap().path();
                if p.is_dir() {
                    stack.push(p);
                } else if p.extension().is_some_and(|x| x == "rs") {
                    let rel: PathBuf = p.strip_prefix(root).unwrap().with_extension("");
                    let mut m: Module = rel.iter().map(|s| s.to_string_lossy().into_owned()).collect();
                    if matches!(m.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                        m.pop();
                    }
                    if p.file_name().is_some_and(|f| f == "main.rs") || m.first().is_some_and(|f| f == "bin") {
                        continue;
                    }
                    files.insert(m, tokens(&fs::read_to_string(&p).unwrap()));
                }
            }
        }
        Crate { files }
    }

    fn is_module(&self, m: &[String]) -> bool {
        self.files.contains_key(m)
    }

    /// Every import of each module: (the module, inline module path inside
    /// it, the absolute path named).
    fn paths(&self) -> Vec<(Module, bool, Vec<String>)> {
        let mut all = Vec::new();
        for (m, toks) in &self.files {
            let mut inline: Vec<(String, usize)> = Vec::new();
            let mut depth = 0usize;
            let mut skip_until: Option<usize> = None;
            let mut i = 0;
            while i < toks.len() {
                match &toks[i] {
                    Tok::Open => depth += 1,
                    Tok::Close => {
                        depth -= 1;
                        if skip_until == Some(depth) {
                            skip_until = None;
                        }
                        if inline.last().is_some_and(|(_, d)| *d == depth) {
                            inline.pop();
                        }
                    }
                    Tok::Ident(k) if k == "mod" && skip_until.is_none() => {
                        if let (Some(Tok::Ident(name)), Some(Tok::Open)) = (toks.get(i + 1), toks.get(i + 2)) {
                            if name == "tests" {
                                skip_until = Some(depth);
                            } else {
                                inline.push((name.clone(), depth));
                            }
                            depth += 1;
                            i += 3;
                            continue;
                        }
                    }
                    _ if skip_until.is_some() => {}
                    Tok::Ident(k) if k == "use" => {
                        let is_pub = i > 0 && toks[i - 1] == Tok::Ident("pub".into());
                        let end = i + toks[i..].iter().position(|t| *t == Tok::Semi).unwrap();
                        let mut paths = Vec::new();
                        expand(&toks[i + 1..end], &[], &mut paths);
                        let here: Module = m.iter().cloned().chain(inline.iter().map(|(n, _)| n.clone())).collect();
                        for p in paths {
                            if let Some(abs) = self.absolute(&here, &p) {
                                all.push((m.clone(), is_pub && inline.is_empty(), abs));
                            }
                        }
                        i = end + 1;
                        continue;
                    }
                    Tok::Ident(k) if (k == "crate" || k == "super" || k == "self") && toks.get(i + 1) == Some(&Tok::Path) => {
                        let prev_path = i > 0 && toks[i - 1] == Tok::Path;
                        let mut p = vec![k.clone()];
                        let mut j = i + 1;
                        while toks.get(j) == Some(&Tok::Path) {
                            match toks.get(j + 1) {
                                Some(Tok::Ident(s)) => p.push(s.clone()),
                                _ => break,
                            }
                            j += 2;
                        }
                        if !prev_path {
                            let here: Module = m.iter().cloned().chain(inline.iter().map(|(n, _)| n.clone())).collect();
                            if let Some(abs) = self.absolute(&here, &p) {
                                all.push((m.clone(), false, abs));
                            }
                        }
                        i = j;
                        continue;
                    }
                    _ => {}
                }
                i += 1;
            }
        }
        all
    }

    /// `p` as a path from the crate root, None for another crate's.
    fn absolute(&self, here: &[String], p: &[String]) -> Option<Vec<String>> {
        let mut base: Vec<String> = here.to_vec();
        let mut rest = p;
        match rest.first().map(String::as_str) {
            Some("crate") => {
                base.clear();
                rest = &rest[1..];
            }
            Some("super" | "self") => {
                while let Some(s) = rest.first().map(String::as_str) {
                    match s {
                        "super" => {
                            base.pop();
                        }
                        "self" => {}
                        _ => break,
                    }
                    rest = &rest[1..];
                }
            }
            Some(first) => {
                let mut child = base.clone();
                child.push(first.to_string());
                if !self.is_module(&child) {
                    return None;
                }
            }
            None => return None,
        }
        Some(base.into_iter().chain(rest.iter().cloned()).collect())
    }

    /// The module graph: module -> the modules it imports from.
    fn graph(&self) -> BTreeMap<Module, BTreeSet<Module>> {
        let paths = self.paths();
        // Re-exports: (module, name) -> the absolute path re-exported.
        let mut reexports: BTreeMap<(Module, String), Vec<String>> = BTreeMap::new();
        for (m, is_pub, p) in &paths {
            if *is_pub {
                if let Some(name) = p.last() {
                    reexports.insert((m.clone(), name.clone()), p.clone());
                }
            }
        }
        let resolve = |p: &[String]| -> Module {
            let mut p = p.to_vec();
            for _ in 0..8 {
                let mut m: Module = Vec::new();
                let mut k = 0;
                while k < p.len() {
                    let mut next = m.clone();
                    next.push(p[k].clone());
                    if !self.is_module(&next) {
                        break;
                    }
                    m = next;
                    k += 1;
                }
                match p.get(k).and_then(|name| reexports.get(&(m.clone(), name.clone()))) {
                    Some(target) if target != &p => p = target.clone(),
                    _ => return m,
                }
            }
            panic!("re-export chain too long at {p:?}")
        };
        let mut g: BTreeMap<Module, BTreeSet<Module>> = self.files.keys().map(|m| (m.clone(), BTreeSet::new())).collect();
        for (m, _, p) in paths.iter().filter(|(_, is_pub, _)| !is_pub) {
            let to = resolve(p);
            if &to != m {
                g.get_mut(m).unwrap().insert(to);
            }
        }
        g
    }
}

/// A cycle of the graph among the modules `inside` selects, if there is one.
fn cycle(g: &BTreeMap<Module, BTreeSet<Module>>, inside: impl Fn(&Module) -> bool) -> Option<Vec<Module>> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Open,
        Done,
    }
    fn visit(
        m: &Module,
        g: &BTreeMap<Module, BTreeSet<Module>>,
        inside: &dyn Fn(&Module) -> bool,
        mark: &mut BTreeMap<Module, Mark>,
        stack: &mut Vec<Module>,
    ) -> Option<Vec<Module>> {
        mark.insert(m.clone(), Mark::Open);
        stack.push(m.clone());
        for n in g[m].iter().filter(|n| inside(n)) {
            match mark[n] {
                Mark::Open => {
                    let at = stack.iter().position(|s| s == n).unwrap();
                    let mut c = stack[at..].to_vec();
                    c.push(n.clone());
                    return Some(c);
                }
                Mark::New => {
                    if let Some(c) = visit(n, g, inside, mark, stack) {
                        return Some(c);
                    }
                }
                Mark::Done => {}
            }
        }
        stack.pop();
        mark.insert(m.clone(), Mark::Done);
        None
    }
    let mut mark: BTreeMap<Module, Mark> = g.keys().map(|m| (m.clone(), Mark::New)).collect();
    for m in g.keys().filter(|m| inside(m)) {
        if mark[m] == Mark::New {
            if let Some(c) = visit(m, g, &inside, &mut mark, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

fn show(c: &[Module]) -> String {
    c.iter().map(|m| if m.is_empty() { "crate".to_string() } else { m.join("::") }).collect::<Vec<_>>().join(" -> ")
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn no_cycles_among_the_modules_of_the_core_and_the_fmi_layer() {
    let g = Crate::read(&root().join("src")).graph();
    assert!(g.contains_key(&vec!["core".to_string(), "integrator".to_string()]), "the core's modules are read");
    for layer in ["core", "fmi"] {
        let c = cycle(&g, |m| m.first().is_some_and(|f| f == layer));
        assert!(c.is_none(), "a cycle of imports in src/{layer}: {}", show(&c.unwrap()));
    }
}

#[test]
fn no_cycles_among_the_modules_of_the_study() {
    let g = Crate::read(&root().join("study/src")).graph();
    assert!(g.contains_key(&vec!["sweep".to_string(), "wire".to_string()]), "the study's modules are read");
    let c = cycle(&g, |_| true);
    assert!(c.is_none(), "a cycle of imports in study/src: {}", show(&c.unwrap()));
}

/// The check finds a cycle where there is one: two modules of a made-up
/// crate that import each other, one through a re-export of its parent.
#[test]
fn the_check_finds_a_cycle() {
    let mut files = BTreeMap::new();
    let m = |s: &str| -> Module { s.split("::").filter(|x| !x.is_empty()).map(String::from).collect() };
    files.insert(m(""), tokens("pub mod a;\npub mod b;\npub use a::Thing;"));
    files.insert(m("a"), tokens("use super::b::{self, Other}; // use crate::nothing;\npub struct Thing;"));
    files.insert(
        m("b"),
        tokens("pub struct Other; fn f() -> crate::Thing { crate::Thing }\n#[cfg(test)] mod tests { use crate::a::Thing; }"),
    );
    let g = Crate { files: files.clone() }.graph();
    assert_eq!(g[&m("b")], BTreeSet::from([m("a")]));
    assert_eq!(show(&cycle(&g, |_| true).expect("a cycle")), "a -> b -> a");
    // Without the code path in b, and the test module's import not counted: none.
    files.insert(m("b"), tokens("pub struct Other;\n#[cfg(test)] mod tests { use crate::a::Thing; }"));
    assert!(cycle(&Crate { files }.graph(), |_| true).is_none());
}
