//! Tip relief through the FMI 2.0 C API: bad values are refused at
//! fmi2SetReal / fmi2SetInteger with the allowed range, a relief that does
//! not fit the path of contact at initialization with its reason, and a
//! relief that fits runs.

mod common;
use common::*;

#[test]
fn tip_relief_parameters_through_the_c_api() {
    let fmu = Fmu::new("relief");
    fmu.assert_error(fmu.set_real(&[vr("pinion.C_a")], &[-1e-6]), "pinion.C_a: value -1e-6 is outside [0, 0.001] m");
    assert_recovers(&fmu);
    fmu.assert_error(fmu.set_real(&[vr("gear.L_Ca")], &[f64::NAN]), "gear.L_Ca: value NaN is not finite");
    assert_recovers(&fmu);
    fmu.assert_error(fmu.set_int(&[vr("gear.Ca_shape")], &[3]), "gear.Ca_shape: value 3 is outside [1, 2]");
    assert_recovers(&fmu);
    // Longer than the path of contact (34.047 mm): refused when the model is built.
    assert_eq!(fmu.set_real(&[vr("pinion.C_a"), vr("pinion.L_Ca")], &[20e-6, 0.05]), OK);
    assert_eq!(fmu.setup(0.0, None), OK);
    fmu.assert_error(fmu.enter(), "pinion.L_Ca: 50.000000 mm reaches beyond the path of contact; allowed 0 to g_alpha = 34.04");
    assert_recovers(&fmu);
    // A relief that fits: the run goes on, and differs from the unmodified one.
    let plain = Fmu::new("plain");
    plain.init();
    assert_eq!(fmu.set_real(&[vr("pinion.C_a"), vr("pinion.L_Ca")], &[20e-6, 10e-3]), OK);
    assert_eq!(fmu.set_int(&[vr("pinion.Ca_shape")], &[2]), OK);
    fmu.init();
    assert_eq!(fmu.step(0.0, 1e-3), OK);
    assert_eq!(plain.step(0.0, 1e-3), OK);
    assert_ne!(fmu.real("mesh.force"), plain.real("mesh.force"));
    assert_eq!(fmu.real("pinion.L_Ca"), 10e-3);
}
