//! Packaging of the two FMUs from one library per platform: GearPair.fmu
//! (FMI 2.0: binaries/linux64/GearPair.so, binaries/win64/GearPair.dll) and
//! GearPair-fmi3.fmu (FMI 3.0: binaries/x86_64-linux/GearPair.so,
//! binaries/x86_64-windows/GearPair.dll, binaries/aarch64-linux/GearPair.so),
//! each with its modelDescription.xml (generated from the same registry) and
//! documentation/ (index.html with the variable list and docs/model.md, and
//! model.md itself). The library is the release cdylib of the root package
//! `gearpair`, which exports both the fmi2* and the fmi3* functions; the
//! platforms and their cross builds are in [`platform`]. Also the generated
//! copies checked in to the repository (modelDescription/, the variable
//! list of docs/variables.md, the value-reference list).
//!
//! Used by the `package-fmu` program (src/main.rs) and the `gearpair`
//! command line. The zip crate lives here, not in the FMU's library.

use gearpair::fmi::model_description::{model_description, XmlError, CHECKED_IN_PATH, MODEL_IDENTIFIER};
use gearpair::fmi::model_description3::{model_description3, CHECKED_IN_PATH3};
use gearpair::fmi::table::{markdown_table, Table};
pub mod platform;
pub mod wheel;

use platform::{cross_build_command, cross_library, Missing, Platform, Probe, PLATFORMS};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use zip::write::SimpleFileOptions;
use zip::CompressionMethod;

/// Why packaging failed.
#[derive(Debug, thiserror::Error)]
pub enum PackageError {
    #[error("cannot run {cargo} build --release -p gearpair --lib: {source}")]
    CargoSpawn { cargo: String, source: std::io::Error },
    #[error("cargo build --release -p gearpair --lib failed ({0})")]
    CargoFailed(std::process::ExitStatus),
    #[error("cannot read the library {}: {source} (build it with cargo build --release -p gearpair --lib)", .path.display())]
    Library { path: PathBuf, source: std::io::Error },
    #[error("{}: {source}", .path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("zip {name}: {source}")]
    Zip { name: String, source: zip::result::ZipError },
    #[error("modelDescription.xml: {0}")]
    Xml(#[from] XmlError),
    #[error("{VARIABLES_DOC_PATH}: {0}")]
    VariablesDoc(&'static str),
    #[error("value_references.txt: '{name}' was published with value reference {published}, the registry gives {now}: a published value reference never changes")]
    ValueReferenceChanged { name: String, published: u32, now: u32 },
    #[error("value_references.txt: line {line:?} is not 'name value-reference'")]
    ValueReferenceLine { line: String },
    #[error("cannot run the {platform} build ({cargo}): {source}")]
    CrossSpawn { platform: &'static str, cargo: String, source: std::io::Error },
    #[error("the {platform} build failed ({status}): {command}")]
    CrossFailed { platform: &'static str, status: std::process::ExitStatus, command: String },
    #[error("every platform was asked for, and {}", .0.iter().map(|m| m.to_string()).collect::<Vec<_>>().join("; "))]
    MissingPlatforms(Vec<Missing>),
    #[error("python/pyproject.toml: {0}")]
    Pyproject(String),
    #[error("this packager runs on none of the FMUs' platforms, so it has no native library to package")]
    NoNativePlatform,
}

pub(crate) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> PackageError + '_ {
    move |source| PackageError::Io { path: path.to_path_buf(), source }
}

/// The workspace root (where the FMU's Cargo.toml is), fixed at compile time.
pub fn crate_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("build/ lies in the workspace root").to_path_buf()
}

/// Options of [`package_fmu`].
#[derive(Clone, Debug)]
pub struct Options {
    /// Where to write the FMI 2.0 FMU.
    pub out: PathBuf,
    /// Where to write the FMI 3.0 FMU (None: next to `out`, see [`fmi3_path`]).
    pub out3: Option<PathBuf>,
    /// Run `cargo build --release --lib` first (otherwise the library must exist).
    pub build: bool,
    /// Package this library instead of the release one (implies no build).
    pub library: Option<PathBuf>,
    /// The crate root: Cargo.toml, docs/, target/.
    pub root: PathBuf,
    /// Which platforms besides the native one.
    pub cross: Cross,
}

/// The platforms besides the native one that a packaging carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cross {
    /// Every one whose toolchain is present; the others are reported.
    Available,
    /// Every one: a missing toolchain is an error (CI).
    All,
    /// None (a test's quick package of one library).
    None,
}

impl Options {
    /// Defaults: build, every available platform (every platform when the
    /// environment variable CI is `true`, so CI never ships a smaller FMU).
    pub fn new(out: &Path) -> Options {
        let cross = if std::env::var("CI").is_ok_and(|v| v == "true") { Cross::All } else { Cross::Available };
        Options { out: out.to_path_buf(), out3: None, build: true, library: None, root: crate_root(), cross }
    }

    /// Where the FMI 3.0 FMU goes.
    pub fn fmi3_out(&self) -> PathBuf {
        self.out3.clone().unwrap_or_else(|| fmi3_path(&self.out))
    }
}

/// The FMI 3.0 FMU next to the FMI 2.0 one: `<dir>/<stem>-fmi3.fmu`
/// (GearPair.fmu: GearPair-fmi3.fmu).
pub fn fmi3_path(out: &Path) -> PathBuf {
    let stem = out.file_stem().map_or("GearPair".into(), |s| s.to_string_lossy());
    out.with_file_name(format!("{stem}-fmi3.fmu"))
}

/// The two FMUs one packaging writes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Packaged {
    /// The FMI 2.0 FMU.
    pub fmi2: PathBuf,
    /// The FMI 3.0 FMU.
    pub fmi3: PathBuf,
    /// The platforms they carry.
    pub platforms: Vec<&'static str>,
    /// The platforms left out, and why ([`Cross::Available`] only).
    pub left_out: Vec<Missing>,
}

/// Builds the library in release mode and writes both FMUs: the FMI 2.0
/// one at `out` (e.g. `GearPair.fmu` at the workspace root) and the FMI 3.0
/// one next to it ([`fmi3_path`]). Returns the paths written.
pub fn build_fmu(out: &Path) -> Result<Packaged, PackageError> {
    package_fmu(&Options::new(out))
}

/// The target directory: `$CARGO_TARGET_DIR` or `<root>/target`.
pub fn target_dir(root: &Path) -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"));
    if target.is_absolute() {
        target
    } else {
        root.join(target)
    }
}

/// The native release library: the target directory's `release/libgearpair.so`.
pub fn release_library(root: &Path) -> PathBuf {
    target_dir(root).join("release").join("libgearpair.so")
}

/// Runs `cargo build --release -p gearpair --lib` in `root`.
pub fn build_release_library(root: &Path) -> Result<PathBuf, PackageError> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(&cargo)
        .args(["build", "--release", "-p", "gearpair", "--lib"])
        .current_dir(root)
        .status()
        .map_err(|source| PackageError::CargoSpawn { cargo: cargo.to_string_lossy().into_owned(), source })?;
    if !status.success() {
        return Err(PackageError::CargoFailed(status));
    }
    Ok(release_library(root))
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// documentation/index.html of the FMU of FMI version `fmi` ("2.0", "3.0"):
/// the variable list and, if present, docs/model.md.
pub fn documentation_html(model_md: Option<&str>, fmi: &str) -> String {
    let mut h = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>GearPair FMU</title>\n\
         <style>body{font-family:sans-serif;max-width:60em;margin:auto}table{border-collapse:collapse}\
         td,th{border:1px solid #bbb;padding:2px 6px;font-size:90%}pre{white-space:pre-wrap}</style>\n</head>\n<body>\n\
         <h1>GearPair</h1>\n<p>Stochastic 6-DOF bending-torsional spur gear pair as an FMI FMI_VERSION Co-Simulation FMU. \
         The model is described in <a href=\"model.md\">model.md</a> (reproduced below).</p>\n<h2>Variables</h2>\n<table>\n\
         <tr><th>name</th><th>vr</th><th>type</th><th>causality</th><th>variability</th><th>start</th><th>unit</th><th>description</th></tr>\n",
    )
    .replace("FMI_VERSION", fmi);
    for e in &Table::build().entries {
        let v = e.var;
        h.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{:?}</td><td>{:?}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            html_escape(v.name),
            v.vr,
            v.kind,
            v.causality,
            v.variability,
            html_escape(&e.start.text()),
            html_escape(v.unit),
            html_escape(v.description)
        ));
    }
    h.push_str("</table>\n");
    if let Some(md) = model_md {
        h.push_str("<h2>Model (docs/model.md)</h2>\n<pre>");
        h.push_str(&html_escape(md));
        h.push_str("</pre>\n");
    }
    h.push_str("</body>\n</html>\n");
    h
}

/// One platform's library, read.
struct Binary {
    platform: Platform,
    bytes: Vec<u8>,
}

/// The native library as `opts` say: given, built, or as it lies.
fn native_binary(opts: &Options) -> Result<Binary, PackageError> {
    let platform = Platform::native().ok_or(PackageError::NoNativePlatform)?;
    let lib = match &opts.library {
        Some(l) => l.clone(),
        None if opts.build => build_release_library(&opts.root)?,
        None => release_library(&opts.root),
    };
    let bytes = fs::read(&lib).map_err(|source| PackageError::Library { path: lib.clone(), source })?;
    Ok(Binary { platform, bytes })
}

/// The cross-built library of `p`: built when `build`, else as it lies;
/// `Ok(Err(..))` when its toolchain (or, unbuilt, its library) is missing.
fn cross_binary(opts: &Options, p: &Platform) -> Result<Result<Binary, Missing>, PackageError> {
    let target = target_dir(&opts.root);
    let lib = cross_library(&target, p);
    if opts.build {
        let route = match Probe::system().route(p) {
            Ok(r) => r,
            Err(m) => return Ok(Err(m)),
        };
        let mut cmd = cross_build_command(&opts.root, &target, p, &route);
        eprintln!("package-fmu: building {} ({}) with {:?}", p.name, p.triple, cmd.get_program());
        let status = cmd.status().map_err(|source| PackageError::CrossSpawn {
            platform: p.name,
            cargo: cmd.get_program().to_string_lossy().into_owned(),
            source,
        })?;
        if !status.success() {
            return Err(PackageError::CrossFailed { platform: p.name, status, command: format!("{cmd:?}") });
        }
    }
    match fs::read(&lib) {
        Ok(bytes) => Ok(Ok(Binary { platform: *p, bytes })),
        Err(e) if !opts.build => Ok(Err(Missing {
            platform: p.name,
            why: format!("no library at {} ({e}; --no-build builds nothing)", lib.display()),
            install: "run package-fmu without --no-build".into(),
        })),
        Err(source) => Err(PackageError::Library { path: lib, source }),
    }
}

/// Every platform's library as `opts` say, and the platforms left out.
fn binaries(opts: &Options) -> Result<(Vec<Binary>, Vec<Missing>), PackageError> {
    let mut found = vec![native_binary(opts)?];
    let mut missing = Vec::new();
    if opts.cross != Cross::None {
        for p in PLATFORMS.iter().filter(|p| !p.is_native()) {
            match cross_binary(opts, p)? {
                Ok(b) => found.push(b),
                Err(m) => missing.push(m),
            }
        }
    }
    if opts.cross == Cross::All && !missing.is_empty() {
        return Err(PackageError::MissingPlatforms(missing));
    }
    Ok((found, missing))
}

/// Writes both FMUs as `opts` say, one library per platform. Returns the
/// paths written, the platforms carried and those left out.
pub fn package_fmu(opts: &Options) -> Result<Packaged, PackageError> {
    let (bins, left_out) = binaries(opts)?;
    let md_path = opts.root.join("docs").join("model.md");
    let md = match fs::read_to_string(&md_path) {
        Ok(s) => Some(s),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(io(&md_path)(e)),
    };
    let fmi3 = opts.fmi3_out();
    let libs2: Vec<(&str, &Binary)> = bins.iter().filter_map(|b| Some((b.platform.fmi2_dir?, b))).collect();
    let libs3: Vec<(&str, &Binary)> = bins.iter().map(|b| (b.platform.fmi3_dir, b)).collect();
    write_fmu(&opts.out, fmu_files(model_description()?, &libs2, md.as_deref(), "2.0"))?;
    write_fmu(&fmi3, fmu_files(model_description3()?, &libs3, md.as_deref(), "3.0"))?;
    let platforms = bins.iter().map(|b| b.platform.name).collect();
    Ok(Packaged { fmi2: opts.out.clone(), fmi3, platforms, left_out })
}

/// The files of one FMU: its description, `binaries/<dir>/GearPair.<ext>`
/// for each (folder, library), its documentation.
fn fmu_files(xml: String, libs: &[(&str, &Binary)], md: Option<&str>, fmi: &str) -> Vec<(String, Vec<u8>)> {
    let html = documentation_html(md, fmi);
    let mut files: Vec<(String, Vec<u8>)> = vec![("modelDescription.xml".into(), xml.into_bytes())];
    for (dir, b) in libs {
        files.push((format!("binaries/{dir}/{MODEL_IDENTIFIER}.{}", b.platform.ext), b.bytes.clone()));
    }
    files.push(("documentation/index.html".into(), html.into_bytes()));
    if let Some(md) = md {
        files.push(("documentation/model.md".into(), md.as_bytes().to_vec()));
    }
    files
}

/// Writes one FMU at `out`: next to it and renamed, so a failed run leaves no half FMU.
fn write_fmu(out: &Path, files: Vec<(String, Vec<u8>)>) -> Result<(), PackageError> {
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir).map_err(io(dir))?;
    }
    let tmp = out.with_extension("fmu.part");
    if let Err(e) = write_zip(&tmp, &files) {
        let _ = fs::remove_file(&tmp);
        return Err(e);
    }
    fs::rename(&tmp, out).map_err(io(out))
}

/// A zip of `files` (deflated) at `path`.
pub(crate) fn write_zip(path: &Path, files: &[(String, Vec<u8>)]) -> Result<(), PackageError> {
    fn zip_err(name: &str) -> impl FnOnce(zip::result::ZipError) -> PackageError + '_ {
        move |source| PackageError::Zip { name: name.to_string(), source }
    }
    let f = fs::File::create(path).map_err(io(path))?;
    let mut z = zip::ZipWriter::new(f);
    let o = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    for (name, data) in files {
        z.start_file(name.as_str(), o).map_err(zip_err(name))?;
        z.write_all(data).map_err(io(path))?;
    }
    z.finish().map_err(zip_err("(central directory)"))?;
    Ok(())
}

/// Writes both checked-in model descriptions under `root` from the table:
/// modelDescription/modelDescription.xml (FMI 2.0) and
/// modelDescription/modelDescription-fmi3.xml (FMI 3.0).
pub fn write_model_description(root: &Path) -> Result<Vec<PathBuf>, PackageError> {
    let mut written = Vec::new();
    for (path, xml) in [(CHECKED_IN_PATH, model_description()?), (CHECKED_IN_PATH3, model_description3()?)] {
        let p = root.join(path);
        if let Some(d) = p.parent() {
            fs::create_dir_all(d).map_err(io(d))?;
        }
        fs::write(&p, xml).map_err(io(&p))?;
        written.push(p);
    }
    Ok(written)
}

/// Where the generated variable list lives, relative to the workspace root.
pub const VARIABLES_DOC_PATH: &str = "docs/variables.md";

/// Markers of the generated variable list in [`VARIABLES_DOC_PATH`].
pub const VARIABLES_BEGIN: &str =
    "<!-- variables:begin (generated from the variable table: cargo run -p gearpair-build --bin package-fmu -- --write-variables) -->";
pub const VARIABLES_END: &str = "<!-- variables:end -->";

/// `doc` with the text between the variable-list markers replaced by
/// [`markdown_table`].
pub fn with_variables(doc: &str) -> Result<String, PackageError> {
    let begin = doc.find("<!-- variables:begin").ok_or(PackageError::VariablesDoc("no variable-list begin marker"))?;
    let e = doc.find(VARIABLES_END).ok_or(PackageError::VariablesDoc("no variable-list end marker"))?;
    if e < begin {
        return Err(PackageError::VariablesDoc("the variable-list markers are out of order"));
    }
    Ok(format!("{}{}\n\n{}\n{}", &doc[..begin], VARIABLES_BEGIN, markdown_table(), &doc[e..]))
}

/// Regenerates the variable list in `root`/[`VARIABLES_DOC_PATH`].
pub fn write_variables(root: &Path) -> Result<PathBuf, PackageError> {
    let p = root.join(VARIABLES_DOC_PATH);
    let text = fs::read_to_string(&p).map_err(io(&p))?;
    fs::write(&p, with_variables(&text)?).map_err(io(&p))?;
    Ok(p)
}

/// Where the published value references live, relative to the workspace root.
pub const VALUE_REFERENCES_PATH: &str = "modelDescription/value_references.txt";

/// Appends the registry's variables that `root`/modelDescription/value_references.txt
/// does not list yet; refuses when a listed variable's value reference changed.
pub fn write_value_references(root: &Path) -> Result<PathBuf, PackageError> {
    let p = root.join(VALUE_REFERENCES_PATH);
    let mut text = fs::read_to_string(&p).map_err(io(&p))?;
    let mut listed = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty()) {
        let bad = || PackageError::ValueReferenceLine { line: line.to_string() };
        let (name, vr) = line.split_once(' ').ok_or_else(bad)?;
        let vr: u32 = vr.trim().parse().map_err(|_| bad())?;
        if let Some(v) = gearpair::core::registry::by_name(name) {
            if v.vr != vr {
                return Err(PackageError::ValueReferenceChanged { name: name.to_string(), published: vr, now: v.vr });
            }
        }
        listed.push(name.to_string());
    }
    for v in gearpair::core::registry::VARIABLES.iter().filter(|v| !listed.iter().any(|n| n == v.name)) {
        text.push_str(&format!("{} {}\n", v.name, v.vr));
    }
    fs::write(&p, text).map_err(io(&p))?;
    Ok(p)
}
