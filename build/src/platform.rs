//! The platforms the FMUs carry a binary for, and how each binary is built.
//!
//! - linux64 (x86_64-unknown-linux-gnu): the native `cargo build --release`.
//! - win64 (x86_64-pc-windows-gnu) and aarch64-linux
//!   (aarch64-unknown-linux-gnu): cross builds, through the rustup target
//!   where it is installed (`rustup target add TRIPLE`), else through
//!   Debian's Rust (`rustc-web`, `cargo-web`) building the standard library
//!   from Debian's `rust-web-src` (`-Z build-std`, with `RUSTC_BOOTSTRAP=1`).
//!   Either way the C linker comes from Debian (`mingw-w64`,
//!   `gcc-aarch64-linux-gnu` with `libc6-dev-arm64-cross`).
//!
//! FMI 2.0 names no ARM platform (its folders are win32, win64, linux32,
//! linux64, darwin32, darwin64), so aarch64-linux is in the FMI 3.0 FMU only
//! (docs/fmi.md, Platforms).

use std::path::{Path, PathBuf};
use std::process::Command;

/// One platform of the FMUs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Platform {
    /// The name messages and docs use.
    pub name: &'static str,
    /// Rust's target triple.
    pub triple: &'static str,
    /// FMI 2.0's binaries folder (None: FMI 2.0 has no name for it).
    pub fmi2_dir: Option<&'static str>,
    /// FMI 3.0's platform tuple, its binaries folder.
    pub fmi3_dir: &'static str,
    /// The library's file name as cargo writes it.
    pub built: &'static str,
    /// The library's extension in the FMU (`GearPair.so`, `GearPair.dll`).
    pub ext: &'static str,
    /// The C linker of a cross build (None: the native build's own).
    pub linker: Option<&'static str>,
    /// The Debian packages of its C toolchain.
    pub c_packages: &'static str,
}

pub const LINUX64: Platform = Platform {
    name: "linux64",
    triple: "x86_64-unknown-linux-gnu",
    fmi2_dir: Some("linux64"),
    fmi3_dir: "x86_64-linux",
    built: "libgearpair.so",
    ext: "so",
    linker: None,
    c_packages: "gcc",
};

pub const WIN64: Platform = Platform {
    name: "win64",
    triple: "x86_64-pc-windows-gnu",
    fmi2_dir: Some("win64"),
    fmi3_dir: "x86_64-windows",
    built: "gearpair.dll",
    ext: "dll",
    linker: Some("x86_64-w64-mingw32-gcc"),
    c_packages: "mingw-w64",
};

pub const AARCH64_LINUX: Platform = Platform {
    name: "aarch64-linux",
    triple: "aarch64-unknown-linux-gnu",
    fmi2_dir: None,
    fmi3_dir: "aarch64-linux",
    built: "libgearpair.so",
    ext: "so",
    linker: Some("aarch64-linux-gnu-gcc"),
    c_packages: "gcc-aarch64-linux-gnu libc6-dev-arm64-cross",
};

/// Every platform, the native one first.
pub const PLATFORMS: [Platform; 3] = [LINUX64, WIN64, AARCH64_LINUX];

/// The Debian packages of the Debian route's Rust.
pub const DEBIAN_RUST: &str = "rustc-web cargo-web rust-web-src";

impl Platform {
    /// The platform this packager itself runs on (built for), if it is one.
    pub fn native() -> Option<Platform> {
        PLATFORMS.into_iter().find(|p| p.triple == NATIVE_TRIPLE)
    }

    /// Whether this is the platform the packager runs on.
    pub fn is_native(&self) -> bool {
        self.triple == NATIVE_TRIPLE
    }

    /// The command that installs what a cross build of it needs.
    pub fn install_command(&self) -> String {
        format!("sudo apt-get install {} {DEBIAN_RUST}   (or: rustup target add {})", self.c_packages, self.triple)
    }

    /// `CARGO_TARGET_<TRIPLE>_LINKER`.
    fn linker_var(&self) -> String {
        format!("CARGO_TARGET_{}_LINKER", self.triple.to_uppercase().replace('-', "_"))
    }
}

/// The target triple the packager was compiled for.
const NATIVE_TRIPLE: &str = if cfg!(all(target_arch = "x86_64", target_os = "linux", target_env = "gnu")) {
    "x86_64-unknown-linux-gnu"
} else if cfg!(all(target_arch = "aarch64", target_os = "linux", target_env = "gnu")) {
    "aarch64-unknown-linux-gnu"
} else if cfg!(all(target_arch = "x86_64", target_os = "windows", target_env = "gnu")) {
    "x86_64-pc-windows-gnu"
} else {
    "unknown"
};

/// How a cross build is made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Route {
    /// The rustup toolchain with the target's standard library installed.
    Rustup { cargo: PathBuf },
    /// Debian's rustc-web and cargo-web, building the standard library.
    DebianBuildStd { cargo: PathBuf, rustc: PathBuf },
}

/// Why a platform cannot be built here.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{platform}: {why}; install with: {install}")]
pub struct Missing {
    pub platform: &'static str,
    pub why: String,
    pub install: String,
}

/// Where the toolchains are looked for (the system's, or a test's).
#[derive(Clone, Debug)]
pub struct Probe {
    /// The directories of PATH.
    pub path: Vec<PathBuf>,
    /// The rustup (or other) cargo that builds the native library.
    pub cargo: PathBuf,
    /// Debian's rustc-web and cargo-web.
    pub debian_rustc: PathBuf,
    pub debian_cargo: PathBuf,
    /// The standard library's sources that rust-web-src installs.
    pub debian_src: PathBuf,
}

impl Probe {
    /// This machine's.
    pub fn system() -> Probe {
        let path = std::env::var_os("PATH").map(|p| std::env::split_paths(&p).collect()).unwrap_or_default();
        let cargo = std::env::var_os("CARGO").map(PathBuf::from).unwrap_or_else(|| "cargo".into());
        Probe {
            path,
            cargo,
            debian_rustc: "/usr/bin/rustc".into(),
            debian_cargo: "/usr/bin/cargo".into(),
            debian_src: "/usr/lib/rustlib/src/rust/library/std".into(),
        }
    }

    fn on_path(&self, exe: &str) -> bool {
        self.path.iter().any(|d| d.join(exe).is_file())
    }

    /// How `p` can be cross-built here, or what is missing.
    pub fn route(&self, p: &Platform) -> Result<Route, Missing> {
        let missing = |why: String| Missing { platform: p.name, why, install: p.install_command() };
        if let Some(linker) = p.linker.filter(|l| !self.on_path(l)) {
            return Err(missing(format!("no C linker {linker} on PATH")));
        }
        if self.rustup_has_target(p.triple) {
            return Ok(Route::Rustup { cargo: self.cargo.clone() });
        }
        if self.debian_rustc.is_file() && self.debian_cargo.is_file() && self.debian_src.is_dir() {
            return Ok(Route::DebianBuildStd { cargo: self.debian_cargo.clone(), rustc: self.debian_rustc.clone() });
        }
        Err(missing(format!("no Rust standard library for {} (neither a rustup target nor Debian's {DEBIAN_RUST})", p.triple)))
    }

    /// Whether the rustc next to `cargo` has the target's libstd.
    fn rustup_has_target(&self, triple: &str) -> bool {
        let rustc = self.cargo.with_file_name("rustc");
        let rustc = if rustc.is_file() { rustc } else { "rustc".into() };
        let out = Command::new(rustc).args(["--print", "target-libdir", "--target", triple]).output();
        let Some(out) = out.ok().filter(|o| o.status.success()) else { return false };
        let dir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
        std::fs::read_dir(dir).map(|d| d.flatten().any(|e| e.file_name().to_string_lossy().starts_with("libstd-"))).unwrap_or(false)
    }
}

/// Where the cross builds go: `<target>/cross`, apart from the native
/// build's files (the Debian route's compiler is another rustc).
pub fn cross_target_dir(target: &Path) -> PathBuf {
    target.join("cross")
}

/// The library a cross build of `p` writes under `target`.
pub fn cross_library(target: &Path, p: &Platform) -> PathBuf {
    cross_target_dir(target).join(p.triple).join("release").join(p.built)
}

/// The release build of the FMU's library for `p` by `route`, in `root`,
/// with its files under `target`.
pub fn cross_build_command(root: &Path, target: &Path, p: &Platform, route: &Route) -> Command {
    let (cargo, rustc) = match route {
        Route::Rustup { cargo } => (cargo, None),
        Route::DebianBuildStd { cargo, rustc } => (cargo, Some(rustc)),
    };
    let mut c = Command::new(cargo);
    c.current_dir(root)
        .args(["build", "--release", "--locked", "-p", "gearpair", "--lib", "--target", p.triple, "--target-dir"])
        .arg(cross_target_dir(target));
    if let Some(linker) = p.linker {
        c.env(p.linker_var(), linker);
    }
    if let Some(rustc) = rustc {
        // The standard library of the target is built from Debian's
        // sources, which needs cargo's unstable -Z build-std.
        c.args(["-Z", "build-std=std,panic_unwind"]).env("RUSTC_BOOTSTRAP", "1").env("RUSTC", rustc);
        // The rustup proxies' variables would point Debian's cargo at
        // rustup's toolchain.
        c.env_remove("RUSTUP_TOOLCHAIN").env_remove("RUSTC_WRAPPER").env_remove("CARGO");
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nothing() -> Probe {
        let none = PathBuf::from("/nonexistent/gearpair-probe");
        Probe {
            path: vec![],
            cargo: none.join("cargo"),
            debian_rustc: none.join("rustc"),
            debian_cargo: none.join("cargo"),
            debian_src: none.join("std"),
        }
    }

    #[test]
    fn a_missing_toolchain_names_the_platform_and_the_packages() {
        let e = nothing().route(&WIN64).unwrap_err();
        let text = e.to_string();
        assert!(text.starts_with("win64: no C linker x86_64-w64-mingw32-gcc on PATH"), "{text}");
        assert!(text.contains("apt-get install mingw-w64 rustc-web cargo-web rust-web-src"), "{text}");
        assert!(text.contains("rustup target add x86_64-pc-windows-gnu"), "{text}");
        let e = nothing().route(&AARCH64_LINUX).unwrap_err().to_string();
        assert!(e.contains("aarch64-linux-gnu-gcc") && e.contains("libc6-dev-arm64-cross"), "{e}");
    }

    #[test]
    fn a_linker_without_a_standard_library_is_still_missing() {
        let dir = std::env::temp_dir().join(format!("gearpair-probe-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("x86_64-w64-mingw32-gcc"), "").unwrap();
        let probe = Probe { path: vec![dir.clone()], ..nothing() };
        let e = probe.route(&WIN64).unwrap_err().to_string();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(e.contains("no Rust standard library for x86_64-pc-windows-gnu"), "{e}");
    }

    #[test]
    fn platform_folders_are_the_standards_names() {
        // FMI 2.0 section 2.1 (win64, linux64) and FMI 3.0 section 2.5.1.4
        // (platform tuples).
        assert_eq!(PLATFORMS.map(|p| p.fmi2_dir), [Some("linux64"), Some("win64"), None]);
        assert_eq!(PLATFORMS.map(|p| p.fmi3_dir), ["x86_64-linux", "x86_64-windows", "aarch64-linux"]);
        assert_eq!(WIN64.linker_var(), "CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER");
    }
}
