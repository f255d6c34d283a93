//! The Python package as an abi3 wheel (one wheel for every CPython from
//! 3.9, PEP 384's stable ABI) written without maturin: the release cdylib
//! of python/ (gearpair-python, `cargo build --release -p gearpair-python
//! --lib` with PYO3_BUILD_EXTENSION_MODULE=1, as maturin builds it) zipped
//! with the Python sources of python/gearpair/ and a .dist-info (METADATA
//! from python/pyproject.toml, WHEEL with `Tag: cp39-abi3-linux_<arch>`,
//! RECORD with each file's sha256), PEP 427. `pip install
//! dist/gearpair-*.whl` then takes seconds.

use crate::{io, target_dir, write_zip, PackageError};
use sha2::{Digest, Sha256};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The wheel's tag: CPython's stable ABI from 3.9, on this machine's Linux.
pub fn wheel_tag() -> String {
    format!("cp39-abi3-linux_{}", std::env::consts::ARCH)
}

/// The fields of python/pyproject.toml the METADATA needs.
struct Project {
    name: String,
    summary: String,
    requires_python: String,
    license: String,
    requires: Vec<String>,
    extras: Vec<(String, Vec<String>)>,
}

fn project(root: &Path) -> Result<Project, PackageError> {
    let path = root.join("python").join("pyproject.toml");
    let text = fs::read_to_string(&path).map_err(io(&path))?;
    let doc: toml::Table = text.parse().map_err(|e: toml::de::Error| PackageError::Pyproject(e.to_string()))?;
    let missing = |what: &str| PackageError::Pyproject(format!("no {what}"));
    let p = doc.get("project").and_then(|v| v.as_table()).ok_or_else(|| missing("[project]"))?;
    let text_of = |k: &str| p.get(k).and_then(|v| v.as_str()).map(str::to_string).ok_or_else(|| missing(k));
    let list = |v: Option<&toml::Value>| -> Vec<String> {
        v.and_then(|v| v.as_array()).map(|a| a.iter().filter_map(|x| x.as_str().map(str::to_string)).collect()).unwrap_or_default()
    };
    let extras = p
        .get("optional-dependencies")
        .and_then(|v| v.as_table())
        .map(|t| t.iter().map(|(k, v)| (k.clone(), list(Some(v)))).collect())
        .unwrap_or_default();
    Ok(Project {
        name: text_of("name")?,
        summary: text_of("description")?,
        requires_python: text_of("requires-python")?,
        license: p.get("license").and_then(|l| l.get("text")).and_then(|v| v.as_str()).unwrap_or("").to_string(),
        requires: list(p.get("dependencies")),
        extras,
    })
}

/// The METADATA file (core metadata 2.1).
fn metadata(p: &Project, version: &str) -> String {
    let mut s = format!("Metadata-Version: 2.1\nName: {}\nVersion: {version}\nSummary: {}\n", p.name, p.summary);
    if !p.license.is_empty() {
        s.push_str(&format!("License: {}\n", p.license));
    }
    s.push_str(&format!("Requires-Python: {}\n", p.requires_python));
    for r in &p.requires {
        s.push_str(&format!("Requires-Dist: {r}\n"));
    }
    for (extra, reqs) in &p.extras {
        s.push_str(&format!("Provides-Extra: {extra}\n"));
        for r in reqs {
            s.push_str(&format!("Requires-Dist: {r} ; extra == '{extra}'\n"));
        }
    }
    s
}

/// URL-safe base64 without padding (RECORD's hashes, PEP 376/427).
fn base64_url(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..=chunk.len() {
            out.push(A[((n >> (18 - 6 * i)) & 63) as usize] as char);
        }
    }
    out
}

/// A RECORD line: the path, `sha256=` its digest, its size.
fn record_line(name: &str, data: &[u8]) -> String {
    format!("{name},sha256={},{}\n", base64_url(&Sha256::digest(data)), data.len())
}

/// The files of an archive: (name in it, bytes).
pub type Files = Vec<(String, Vec<u8>)>;

/// The wheel's file name and files: the package's Python files, the native
/// module `gearpair/_native.abi3.so` (`native`), and the .dist-info.
pub fn wheel_files(root: &Path, native: Vec<u8>, version: &str) -> Result<(String, Files), PackageError> {
    let p = project(root)?;
    let pkg = root.join("python").join("gearpair");
    let mut names: Vec<PathBuf> = fs::read_dir(&pkg)
        .map_err(io(&pkg))?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|f| f.is_file() && matches!(f.extension().and_then(|e| e.to_str()), Some("py" | "pyi" | "typed")))
        .collect();
    names.sort();
    let mut files = Vec::new();
    for f in names {
        let name = format!("gearpair/{}", f.file_name().and_then(|n| n.to_str()).unwrap_or_default());
        files.push((name, fs::read(&f).map_err(io(&f))?));
    }
    files.push(("gearpair/_native.abi3.so".to_string(), native));
    let dist = format!("{}-{version}.dist-info", p.name);
    let tag = wheel_tag();
    files.push((format!("{dist}/METADATA"), metadata(&p, version).into_bytes()));
    let wheel = format!("Wheel-Version: 1.0\nGenerator: gearpair-build {version}\nRoot-Is-Purelib: false\nTag: {tag}\n");
    files.push((format!("{dist}/WHEEL"), wheel.into_bytes()));
    let mut record: String = files.iter().map(|(n, d)| record_line(n, d)).collect();
    record.push_str(&format!("{dist}/RECORD,,\n"));
    files.push((format!("{dist}/RECORD"), record.into_bytes()));
    Ok((format!("{}-{version}-{tag}.whl", p.name), files))
}

/// The release cdylib of python/: built as maturin builds it, its path.
pub fn build_python_library(root: &Path) -> Result<PathBuf, PackageError> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(&cargo)
        .args(["build", "--release", "-p", "gearpair-python", "--lib"])
        .env("PYO3_BUILD_EXTENSION_MODULE", "1")
        .current_dir(root)
        .status()
        .map_err(|source| PackageError::CargoSpawn { cargo: cargo.to_string_lossy().into_owned(), source })?;
    if !status.success() {
        return Err(PackageError::CargoFailed(status));
    }
    Ok(target_dir(root).join("release").join("libgearpair_python.so"))
}

/// Builds the Python package's library and writes its wheel into `dist`
/// (written next to it and renamed, so a failed run leaves no half wheel).
/// Returns the wheel's path.
pub fn build_wheel(root: &Path, dist: &Path) -> Result<PathBuf, PackageError> {
    let lib = build_python_library(root)?;
    let native = fs::read(&lib).map_err(|source| PackageError::Library { path: lib.clone(), source })?;
    let (name, files) = wheel_files(root, native, env!("CARGO_PKG_VERSION"))?;
    fs::create_dir_all(dist).map_err(io(dist))?;
    let out = dist.join(name);
    let tmp = out.with_extension("whl.part");
    if let Err(e) = write_zip(&tmp, &files) {
        let _ = fs::remove_file(&tmp);
        return Err(e);
    }
    fs::rename(&tmp, &out).map_err(io(&out))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_is_rfc4648_url_safe_without_padding() {
        assert_eq!(base64_url(b""), "");
        assert_eq!(base64_url(b"f"), "Zg");
        assert_eq!(base64_url(b"fo"), "Zm8");
        assert_eq!(base64_url(b"foo"), "Zm9v");
        assert_eq!(base64_url(b"foob"), "Zm9vYg");
        assert_eq!(base64_url(&[0xfb, 0xff]), "-_8");
    }

    #[test]
    fn the_wheel_has_the_package_a_tag_and_a_record_of_every_file() {
        let root = crate::crate_root();
        let (name, files) = wheel_files(&root, b"native".to_vec(), "9.9.9").unwrap();
        assert_eq!(name, format!("gearpair-9.9.9-{}.whl", wheel_tag()));
        let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
        for want in ["gearpair/__init__.py", "gearpair/__init__.pyi", "gearpair/py.typed", "gearpair/_native.abi3.so"] {
            assert!(names.contains(&want), "{want} in {names:?}");
        }
        let text = |n: &str| String::from_utf8(files.iter().find(|(f, _)| f.ends_with(n)).unwrap().1.clone()).unwrap();
        assert!(text("WHEEL").contains("Tag: cp39-abi3-linux_"));
        assert!(text("METADATA").contains("Requires-Dist: numpy"));
        let record = text("RECORD");
        assert_eq!(record.lines().count(), files.len());
        assert!(record.contains(&record_line("gearpair/_native.abi3.so", b"native")));
    }
}
