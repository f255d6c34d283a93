//! package-fmu: builds the FMU's library in release mode, natively and for
//! every other platform whose toolchain is present (src/platform.rs), and
//! writes both FMUs of it, GearPair.fmu (FMI 2.0) and GearPair-fmi3.fmu
//! (FMI 3.0). A platform left out is named on stderr with the command that
//! installs its toolchain; with --all-platforms (or CI=true) it is an error.
//!
//! ```text
//! cargo run -p gearpair-build --bin package-fmu                         # GearPair.fmu and GearPair-fmi3.fmu at the workspace root
//! cargo run -p gearpair-build --bin package-fmu -- --out /tmp/G.fmu    # elsewhere (/tmp/G.fmu, /tmp/G-fmi3.fmu)
//! cargo run -p gearpair-build --bin package-fmu -- --out3 /tmp/G3.fmu  # the FMI 3.0 one elsewhere
//! cargo run -p gearpair-build --bin package-fmu -- --all-platforms     # every platform or an error (CI)
//! cargo run -p gearpair-build --bin package-fmu -- --native-only       # linux64 alone
//! cargo run -p gearpair-build --bin package-fmu -- --no-build          # use the libraries in target/ as they are
//! cargo run -p gearpair-build --bin package-fmu -- --library L.so      # package another build of the library
//! cargo run -p gearpair-build --bin package-fmu -- --write-model-description   # refresh modelDescription/modelDescription.xml and modelDescription-fmi3.xml
//! cargo run -p gearpair-build --bin package-fmu -- --write-variables   # refresh the variable list in docs/variables.md
//! cargo run -p gearpair-build --bin package-fmu -- --write-value-references   # record new variables' value references
//! cargo run -p gearpair-build --bin package-fmu -- --wheel             # the Python package's abi3 wheel into dist/ (as the main job)
//! ```

use gearpair_build::{
    crate_root, package_fmu, write_model_description, write_value_references, write_variables, Cross, Options, PackageError,
};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str =
    "usage: package-fmu [--out PATH] [--out3 PATH] [--all-platforms | --native-only] [--no-build | --library LIB.so] | --write-model-description | --write-variables | --write-value-references | --wheel";

fn main() -> ExitCode {
    let mut opts = Options::new(&crate_root().join("GearPair.fmu"));
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => match args.next() {
                Some(p) => opts.out = PathBuf::from(p),
                None => {
                    eprintln!("--out needs a path\n{USAGE}");
                    return ExitCode::from(2);
                }
            },
            "--out3" => match args.next() {
                Some(p) => opts.out3 = Some(PathBuf::from(p)),
                None => {
                    eprintln!("--out3 needs a path\n{USAGE}");
                    return ExitCode::from(2);
                }
            },
            "--no-build" => opts.build = false,
            "--all-platforms" => opts.cross = Cross::All,
            "--native-only" => opts.cross = Cross::None,
            "--library" => match args.next() {
                Some(p) => opts.library = Some(PathBuf::from(p)),
                None => {
                    eprintln!("--library needs a path\n{USAGE}");
                    return ExitCode::from(2);
                }
            },
            "--write-model-description" => return report(write_model_description(&opts.root)),
            "--write-variables" => return report(write_variables(&opts.root).map(|p| vec![p])),
            "--write-value-references" => return report(write_value_references(&opts.root).map(|p| vec![p])),
            "--wheel" => return report(gearpair_build::wheel::build_wheel(&opts.root, &opts.root.join("dist")).map(|p| vec![p])),
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            other => {
                eprintln!("unknown argument {other}\n{USAGE}");
                return ExitCode::from(2);
            }
        }
    }
    report(package_fmu(&opts).map(|p| {
        for m in &p.left_out {
            eprintln!("package-fmu: left out {m}");
        }
        println!("platforms: {}", p.platforms.join(", "));
        vec![p.fmi2, p.fmi3]
    }))
}

fn report(r: Result<Vec<PathBuf>, PackageError>) -> ExitCode {
    match r {
        Ok(paths) => {
            for p in paths {
                println!("wrote {}", p.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("package-fmu: {e}");
            ExitCode::FAILURE
        }
    }
}
