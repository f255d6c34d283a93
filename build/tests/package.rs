//! Both packaged FMUs hold their modelDescription.xml, the one binary and
//! the documentation; a missing library is a clear error that leaves no FMU.
//! (The shipped FMUs' sizes and exported symbols: fmpy_tests/test_packaging.py.)

use gearpair::fmi::model_description::model_description;
use gearpair::fmi::model_description3::model_description3;
use gearpair_build::{fmi3_path, package_fmu, Cross, Options, PackageError, Packaged};
use std::path::{Path, PathBuf};

/// The FMU's cdylib of this test build (cargo builds it with the rlib the
/// test links: target/<profile>/deps/libgearpair.so).
fn library_path() -> PathBuf {
    let exe = std::env::current_exe().expect("current_exe");
    let deps = exe.parent().expect("target/<profile>/deps");
    let candidates = [deps.join("libgearpair.so"), deps.parent().expect("target/<profile>").join("libgearpair.so")];
    candidates.iter().find(|p| p.exists()).unwrap_or_else(|| panic!("{} not found", candidates[0].display())).clone()
}

/// Checks one packaged FMU: its description, binary folder and documentation.
fn check_fmu(path: &Path, xml: String, so: &str, fmi: &str) {
    let mut z = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let mut read = |name: &str| -> Option<Vec<u8>> {
        let mut f = z.by_name(name).ok()?;
        assert_eq!(f.compression(), zip::CompressionMethod::Deflated, "{name}");
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut f, &mut v).unwrap();
        Some(v)
    };
    assert_eq!(read("modelDescription.xml").unwrap(), xml.into_bytes());
    assert_eq!(read(so).unwrap(), std::fs::read(library_path()).unwrap(), "{so}");
    let html = String::from_utf8(read("documentation/index.html").unwrap()).unwrap();
    assert!(html.contains("<code>pinion.omega</code>") && html.contains(&format!("FMI {fmi} Co-Simulation FMU")));
    let md = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/model.md");
    match std::fs::read(&md) {
        Ok(text) => assert_eq!(read("documentation/model.md").unwrap(), text),
        Err(_) => assert!(read("documentation/model.md").is_none()),
    }
}

#[test]
fn packaged_fmus_hold_description_binary_and_documentation() {
    let dir = std::env::temp_dir().join(format!("gearpair-package-test-{}", std::process::id()));
    let out = dir.join("GearPair.fmu");
    let mut opts = Options::new(&out);
    opts.library = Some(library_path());
    opts.cross = Cross::None;
    let fmi3 = dir.join("GearPair-fmi3.fmu");
    assert_eq!(fmi3_path(&out), fmi3);
    let written = Packaged { fmi2: out.clone(), fmi3: fmi3.clone(), platforms: vec!["linux64"], left_out: vec![] };
    assert_eq!(package_fmu(&opts).unwrap(), written);
    check_fmu(&out, model_description().unwrap(), "binaries/linux64/GearPair.so", "2.0");
    check_fmu(&fmi3, model_description3().unwrap(), "binaries/x86_64-linux/GearPair.so", "3.0");
    assert!(!dir.join("GearPair.fmu.part").exists() && !dir.join("GearPair-fmi3.fmu.part").exists());
    std::fs::remove_dir_all(&dir).unwrap();
    // A missing library is a clear error, and no FMU is left behind.
    let mut bad = Options::new(&dir.join("x.fmu"));
    bad.library = Some(dir.join("missing.so"));
    bad.cross = Cross::None;
    let e = package_fmu(&bad).unwrap_err();
    assert!(matches!(e, PackageError::Library { .. }) && e.to_string().contains("cannot read the library"), "{e}");
    assert!(!dir.join("x.fmu").exists());
}
