"""Prints the table of bench/run.sh from its `key value` lines
(target/bench/results.txt), with every ratio and the performance targets
(docs/performance.md)."""
import sys


def main():
    r = {}
    for line in open(sys.argv[1]):
        parts = line.split()
        if len(parts) == 2:
            try:
                r[parts[0]] = float(parts[1])
            except ValueError:
                r[parts[0]] = parts[1]
    rows = []

    def row(what, value, ref="", target=""):
        rows.append((what, value, ref, target))

    g = r.get
    steps_core = g("rk4_steps_per_s_best")
    steps_c = g("c_steps_per_s_best")
    row("machine", f"{g('machine_cpu')}, {int(g('machine_ncpu'))} cores, AVX2 {'yes' if g('machine_avx2') else 'no'}, load {g('machine_load')}")
    row("default step h (Params::default().h)", f"{g('core_h'):g} s")
    row("RK4 steps/s, one core (best / median)", f"{steps_core / 1e6:.2f} M / {g('rk4_steps_per_s_median') / 1e6:.2f} M",
        f"C loop gcc -O2: {steps_c / 1e6:.2f} M -> x{steps_core / steps_c:.2f}", ">= 2.5 M (stretch 5 M); beat C")
    row(f"cancel poll every {int(g('cancel_poll_steps'))} steps (the Python package's Ctrl-C), RK4 steps/s",
        f"polled {g('cancel_polled_steps_per_s_best') / 1e6:.2f} M, plain advance_to {g('cancel_plain_steps_per_s_best') / 1e6:.2f} M",
        f"x{g('cancel_polled_vs_plain'):.3f}", "within noise (>= 0.98)")
    ic, icb, icc = g("instr_per_step_core"), g("instr_per_step_core_baseline_x86_64"), g("instr_per_step_c_loop")
    row("instructions / RK4 step (callgrind), every random source on", f"{ic:.0f} (baseline x86-64 code: {icb:.0f})",
        f"C loop: {icc:.0f} -> x{icc / ic:.2f}", "<= 2000 (stretch 1000); beat C")
    bs, bv, bp = g("batch_scalar_realisation_steps_per_cpu_s"), g("batch_vector_realisation_steps_per_cpu_s"), g("batch_portable_realisation_steps_per_cpu_s")
    row("realisations in 4 vector lanes, realisation-steps per CPU second",
        f"vector {bv / 1e6:.2f} M (x{bv / bs:.2f}), portable {bp / 1e6:.2f} M (x{bp / bs:.2f})",
        f"scalar {bs / 1e6:.2f} M; instructions per realisation-step {g('instr_per_batch_step_vector') / 4:.0f}"
        f" (portable {g('instr_per_batch_step_portable') / 4:.0f})", ">= 2.5x (moonshot <= 600 instructions)")
    row("Model::new (geometry + stiffness table)", f"{g('setup_model_new_ms'):.2f} ms",
        f"static equilibrium {g('setup_static_equilibrium_ms'):.3f} ms, balanced_load_torque {g('setup_balanced_load_ms'):.2f} ms", "< 50 ms")
    row("memory per instance", f"Simulation {g('mem_simulation_bytes') / 1024:.1f} KiB (pitch on {g('mem_simulation_pitch_bytes') / 1024:.1f} KiB)",
        f"FMU instance RSS {g('fmu_instance_bytes') / 1024:.1f} KiB")
    e1, e2 = g("ensemble_1_threads_realisations_per_s"), g("ensemble_2_threads_realisations_per_s")
    row(f"ensemble, realisations/s ({int(g('ensemble_realisations'))} x {g('ensemble_realisation_s')} s, set-up included)",
        f"1 thread {e1:.2f}, 2 threads {e2:.2f}", f"wall-clock scaling x{g('ensemble_scaling_1_to_2'):.2f} (load {g('machine_load')})", ">= 1.8x on 2 cores")
    row("  CPU time per realisation, 1 / 2 threads", f"{1e3 * g('ensemble_1_threads_cpu_s_per_realisation'):.1f} / {1e3 * g('ensemble_2_threads_cpu_s_per_realisation'):.1f} ms",
        f"scaling on 2 idle cores x{g('ensemble_cpu_scaling_1_to_2'):.2f}")
    s1, s2 = g("sweep_1_threads_points_per_s"), g("sweep_2_threads_points_per_s")
    row(f"gearpair sweep, speeds/s ({int(g('sweep_points'))} speeds = up and down x realisations, 100 mesh cycles each, set-up included)",
        f"1 thread {s1:.1f}, 2 threads {s2:.1f}", f"scaling x{g('sweep_scaling_1_to_2'):.2f} (load {g('machine_load')})")
    row("  sweep RK4 steps per CPU second, 1 thread (outputs and statistics every step)", f"{g('sweep_1_thread_steps_per_cpu_s') / 1e6:.2f} M",
        f"plain advance_to of the held pair: {g('sweep_plain_rk4_steps_per_cpu_s') / 1e6:.2f} M -> x{g('sweep_step_cost_vs_plain'):.2f} per step")
    row("  CPU time per speed, 1 / 2 threads", f"{g('sweep_1_threads_cpu_ms_per_point'):.2f} / {g('sweep_2_threads_cpu_ms_per_point'):.2f} ms",
        f"scaling on 2 idle cores x{g('sweep_cpu_scaling_1_to_2'):.2f}")
    row(f"  sweep's {int(g('sweep_batch_tasks'))} tasks in {int(g('sweep_batch_batches'))} batches of vector lanes, CPU s, 1 thread",
        f"vector {g('sweep_batch_vector_cpu_s'):.2f} s (x{g('sweep_batch_vector_vs_scalar_cpu'):.2f}), portable {g('sweep_batch_portable_cpu_s'):.2f} s"
        f" (x{g('sweep_batch_portable_vs_scalar_cpu'):.2f})", f"one by one {g('sweep_batch_scalar_cpu_s'):.2f} s; the same bits")
    h = g("core_h")
    n3 = round(1e-3 / h)
    t_step = g("dostep_ns_1e-3") / n3  # the integration's own cost per RK4 step
    for H, n in (("1e-5", round(1e-5 / h)), ("1e-4", round(1e-4 / h)), ("1e-3", n3)):
        d = g(f"dostep_ns_{H}")
        row(f"fmi2DoStep({H} s), C API", f"{d / 1e3:.2f} us ({n} RK4 steps)", f"overhead beyond {n} steps: {(d - n * t_step) / 1e3:.3f} us",
            "< 1 us" if H == "1e-5" else "")
    i5, i3 = g("instr_per_dostep_1e-5"), g("instr_per_dostep_1e-3")
    n5 = round(1e-5 / h)
    row("fmi2DoStep(1e-5 s) instructions (callgrind)", f"{i5:.0f}", f"overhead beyond {n5} steps: {i5 - n5 * i3 / n3:.0f} instructions")
    if g("dostep3_ns_1e-3") is not None:
        t3_step = g("dostep3_ns_1e-3") / n3
        for H, n in (("1e-5", round(1e-5 / h)), ("1e-4", round(1e-4 / h)), ("1e-3", n3)):
            d3, d2 = g(f"dostep3_ns_{H}"), g(f"dostep_ns_{H}")
            row(f"fmi3DoStep({H} s), C API", f"{d3 / 1e3:.2f} us ({n} RK4 steps)",
                f"overhead beyond {n} steps: {(d3 - n * t3_step) / 1e3:.3f} us; fmi2DoStep {d2 / 1e3:.2f} us")
        j5, j3 = g("instr_per_dostep3_1e-5"), g("instr_per_dostep3_1e-3")
        row("fmi3DoStep(1e-5 s) instructions (callgrind)", f"{j5:.0f}",
            f"overhead beyond {n5} steps: {j5 - n5 * j3 / n3:.0f} instructions (fmi2DoStep: {i5 - n5 * i3 / n3:.0f})")
    for H in ("1e-5", "1e-4", "1e-3"):
        f, c = g(f"fmpy_dostep_ns_{H}"), g(f"dostep_ns_{H}")
        row(f"doStep({H} s) through fmpy", f"{f / 1e3:.2f} us (+getReal x6: {g(f'fmpy_dostep_getreal_ns_{H}') / 1e3:.2f} us)", f"C API x{f / c:.2f}")
    core_s = (1.0 / h) / steps_core  # wall s per simulated s at h
    sp = g("scipy_rk45_s_per_sim_s")
    row("SciPy solve_ivp RK45 rtol 1e-6 (NumPy RHS)", f"{sp:.1f} s per simulated s ({g('scipy_rk45_steps_per_sim_s'):.0f} steps/s sim)",
        f"core at h: {core_s:.3f} s -> x{sp / core_s:.0f}", ">= 100x at the same accuracy")
    e_sp = g("scipy_rk45_dte_max_err_m")
    errs = {k: g(f"core_h_over_{k}_dte_max_err_m") for k in (1, 2, 4, 8)}
    row("  DTE max error vs core at h/64 (SciPy window)", f"SciPy {e_sp:.2e} m", "core h: " + ", ".join(f"h/{k} {v:.2e}" for k, v in errs.items()),
        f"DTE std {g('dte_std_m'):.2e} m")
    ok = [k for k, v in errs.items() if v <= e_sp]
    if ok:
        k = ok[0]
        row(f"  same accuracy: core at h/{k} (error {errs[k]:.2e} <= SciPy's)", f"{core_s * k:.3f} s per simulated s", f"x{sp / (core_s * k):.0f} faster than SciPy")
    else:
        k = 8
        row("  no tested core step reaches SciPy's error; core at h/8", f"{core_s * k:.3f} s per simulated s", f"x{sp / (core_s * k):.0f} faster than SciPy")
    sp4, e4 = g("scipy_rk45_rtol1e-4_s_per_sim_s"), g("scipy_rk45_rtol1e-4_dte_max_err_m")
    row("SciPy RK45 at rtol 1e-4 (for the accuracy bracket)", f"{sp4:.1f} s per simulated s, DTE error {e4:.2e} m",
        f"core at h (error {errs[1]:.2e}): x{sp4 / core_s:.0f}")
    npy = g("numpy_rk4_s_per_sim_s")
    row("NumPy fixed-step RK4 at h", f"{npy:.1f} s per simulated s ({g('numpy_rk4_steps_per_s'):.0f} steps/s)", f"core x{npy / core_s:.0f}",
        f"plain RK4 (no split steps): DTE diff to the core {g('numpy_rk4_vs_core_dte_max_diff_m'):.1e} m")
    w = [max(len(x[i]) for x in rows) for i in range(4)]
    print()
    for a, b, c, d in rows:
        print(f"{a:<{w[0]}}  {b:<{w[1]}}  {c:<{w[2]}}  {d}")
    print()
    print("C loop vs core final state, max relative difference:", g("c_vs_core_max_rel_diff_at_t_end"))


if __name__ == "__main__":
    main()
