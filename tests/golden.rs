//! Golden values: the outputs of the FMU's default experiment through the C
//! API, for several seeds and variants, bitwise as recorded before the
//! workspace redesign (tests/golden/fmu_outputs.txt, tests/golden/README.md). A refactoring that
//! claims to keep every result must keep these.
//!
//! Regenerate (only for an intended change of results) with
//! `GEARPAIR_BLESS=1 cargo test --test golden`.

mod common;
use common::*;

const GOLDEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/fmu_outputs.txt");

/// The default experiment: 0 to 0.1 s in steps of 1e-4 s (DefaultExperiment).
const STEP: f64 = 1e-4;
const STEPS: usize = 1000;

/// A variant: a name and the start values it sets (Integer values as whole f64).
struct Variant {
    name: &'static str,
    reals: &'static [(&'static str, f64)],
    ints: &'static [(&'static str, i32)],
}

const VARIANTS: &[Variant] = &[
    Variant { name: "seed1", reals: &[], ints: &[("seed", 1)] },
    Variant { name: "seed2", reals: &[], ints: &[("seed", 2)] },
    Variant { name: "seed7", reals: &[], ints: &[("seed", 7)] },
    Variant { name: "iso_pitch_seed3", reals: &[("te.pitch_sigma", 2e-6), ("te.phase", 0.3)], ints: &[("seed", 3), ("mesh.model", 2)] },
    Variant { name: "speed_driven_seed4", reals: &[("load.c", 3.0)], ints: &[("seed", 4), ("drive.mode", 2)] },
];

/// FNV-1a 64 over little-endian u64 words.
fn fnv(words: &[u64]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for w in words {
        for b in w.to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

/// Runs a variant; returns the hash over every output at every communication
/// point and the final outputs' bits, in the order of `reals` then `ints`.
fn run_variant(v: &Variant, reals: &[&str], ints: &[&str]) -> (u64, Vec<u64>) {
    let fmu = Fmu::new(v.name);
    for &(n, x) in v.reals {
        assert_eq!(fmu.set_real(&[vr(n)], &[x]), OK, "{n}");
    }
    for &(n, x) in v.ints {
        assert_eq!(fmu.set_int(&[vr(n)], &[x]), OK, "{n}");
    }
    fmu.init();
    let rv: Vec<u32> = reals.iter().map(|n| vr(n)).collect();
    let iv: Vec<u32> = ints.iter().map(|n| vr(n)).collect();
    let bits = |fmu: &Fmu| {
        let mut b: Vec<u64> = fmu.get_real(&rv).iter().map(|x| x.to_bits()).collect();
        b.extend(fmu.get_int(&iv).iter().map(|&i| i as u32 as u64));
        b
    };
    let mut all = bits(&fmu);
    let mut t = 0.0;
    for i in 1..=STEPS {
        let next = i as f64 * STEP;
        assert_eq!(fmu.step(t, next - t), OK, "{} at {t}: {:?}", v.name, fmu.log.take());
        t = next;
        all.extend(bits(&fmu));
    }
    (fnv(&all), bits(&fmu))
}

fn output_names() -> (Vec<String>, Vec<String>) {
    use gearpair::core::registry::{of, Causality, Kind};
    let outs = || of(Causality::Output);
    let reals = outs().filter(|v| v.kind == Kind::Real).map(|v| v.name.to_string()).collect();
    let ints = outs().filter(|v| v.kind == Kind::Integer).map(|v| v.name.to_string()).collect();
    (reals, ints)
}

#[test]
fn default_experiment_outputs_are_bitwise_the_recorded_ones() {
    if std::env::var_os("GEARPAIR_BLESS").is_some() {
        let (reals, ints) = output_names();
        let r: Vec<&str> = reals.iter().map(|s| s.as_str()).collect();
        let i: Vec<&str> = ints.iter().map(|s| s.as_str()).collect();
        let mut text = String::from("# GearPair FMU, default experiment (0..0.1 s, steps of 1e-4 s): FNV-1a 64 of every output's bits at every point, and the final bits\n");
        text += &format!("real {}\nint {}\n", r.join(" "), i.join(" "));
        for v in VARIANTS {
            let (h, last) = run_variant(v, &r, &i);
            text += &format!("{} {h:016x} {}\n", v.name, last.iter().map(|b| format!("{b:x}")).collect::<Vec<_>>().join(" "));
        }
        std::fs::create_dir_all(std::path::Path::new(GOLDEN).parent().unwrap()).unwrap();
        std::fs::write(GOLDEN, text).unwrap();
        return;
    }
    let text = std::fs::read_to_string(GOLDEN).expect("tests/golden/fmu_outputs.txt");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let reals: Vec<&str> = lines.next().unwrap().strip_prefix("real ").unwrap().split(' ').collect();
    let ints: Vec<&str> = lines.next().unwrap().strip_prefix("int ").unwrap().split(' ').collect();
    let mut seen = 0;
    for line in lines {
        let mut f = line.split(' ');
        let name = f.next().unwrap();
        let v = VARIANTS.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("unknown variant {name}"));
        let hash = u64::from_str_radix(f.next().unwrap(), 16).unwrap();
        let last: Vec<u64> = f.map(|s| u64::from_str_radix(s, 16).unwrap()).collect();
        let (h, got) = run_variant(v, &reals, &ints);
        for (k, (a, b)) in got.iter().zip(&last).enumerate() {
            let n = if k < reals.len() { reals[k] } else { ints[k - reals.len()] };
            assert_eq!(a, b, "{name}: final {n} is {} instead of the recorded {}", f64::from_bits(*a), f64::from_bits(*b));
        }
        assert_eq!(h, hash, "{name}: the outputs differ from the recorded ones at some communication point");
        seen += 1;
    }
    assert_eq!(seen, VARIANTS.len());
}
