"""The Python baseline of the benchmarks: GearPair's equations in Python with NumPy,
integrated by scipy.integrate.solve_ivp (RK45, rtol 1e-6) and by a plain
NumPy fixed-step RK4 loop at the core's step h.

The equations are those of src/core/dynamics.rs (and of bench/c_loop.c): the
6-DOF bending-torsional spur pair with a piecewise-linear mesh force with
backlash, smoothed Coulomb friction, the tabulated single-pair stiffness, the
TE harmonic E sin(z_p theta_p + phi) and three random processes linear between
Gaussian samples. Constants, the stiffness table, the samples and the core's
trajectories (at h, h/2, h/4, h/8 and at h/64, the reference) come from `perf dump`
(target/bench/model.json); run by bench/run.sh with the fmpy_tests venv.

usage: baseline.py MODEL_JSON T_SCIPY T_RK4
Prints `key value` lines: seconds per simulated second for each, and the
error of the dynamic transmission error (DTE) against the reference on the
0.1 ms output grid, for each and for the core at h.
"""
import json
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp


def load(path):
    with open(path) as f:
        d = json.load(f)
    for k in ("k_tab", "noise_te", "noise_mu", "noise_s", "y0", "traj_h", "traj_h2", "traj_h4", "traj_h8", "traj_ref"):
        d[k] = np.array(d[k])
    return d


def make_rhs(d):
    sa, ca = d["sa"], d["ca"]
    r_bp, r_bg, p_b = d["r_bp"], d["r_bg"], d["p_b"]
    k_tab, s0, inv_ds = d["k_tab"], d["tab_s0"], d["tab_inv_ds"]
    n_tab = len(k_tab)
    inv_noise_dt = 1.0 / d["noise_dt"]
    g_te, g_mu, g_s = d["noise_te"], d["noise_mu"], d["noise_s"]
    j = np.arange(3.0)
    m = np.array([d["m_p"], d["m_p"], d["i_p"], d["m_g"], d["m_g"], d["i_g"]])

    def noise(g, tau):
        i = np.floor(tau)
        k = int(i)
        slope = g[k + 1] - g[k]
        return g[k] + (tau - i) * slope, slope

    def rhs(t, y):
        tau = t * inv_noise_dt
        phase = d["zp"] * y[2] + d["te_phase"]
        g, dg = noise(g_te, tau)
        xi_e = d["te_sigma"] * g
        e = d["te_mean"] + d["te_amplitude"] * np.sin(phase) + xi_e
        de = d["te_amplitude"] * np.cos(phase) * d["zp"] * y[8] + d["te_sigma"] * dg * inv_noise_dt
        mu = max(d["mu0"] + d["mu_sigma"] * noise(g_mu, tau)[0], 0.0)
        xi_s = d["contact_sigma"] * noise(g_s, tau)[0] + xi_e
        rel = y[0:3] - y[3:6]
        vrel = y[6:9] - y[9:12]
        dte = sa * rel[0] + ca * rel[1] + r_bp * y[2] - r_bg * y[5]
        d_dte = sa * vrel[0] + ca * vrel[1] + r_bp * y[8] - r_bg * y[11]
        vt = ca * vrel[0] - sa * vrel[1]
        # Pairs in mesh: positions on the line of action from T1.
        u = r_bp * y[2]
        psi = u - np.floor(u / p_b) * p_b
        s_t1 = d["s_t1_start"] + psi + j * p_b
        s_t1 = s_t1[s_t1 <= d["s_t1_end"]]
        x = (s_t1 - s0) * inv_ds
        inside = (x >= 0.0) & (x <= n_tab - 1)
        i = np.minimum(np.where(inside, x, 0.0).astype(int), n_tab - 2)
        k = np.where(inside, k_tab[i] + (x - i) * (k_tab[i + 1] - k_tab[i]), 0.0)
        c = d["beta_mesh"] * k
        delta = dte + e
        drive = np.maximum(k * delta + c * (d_dte + de), 0.0)
        back = np.minimum(k * (delta + d["backlash"]) + c * (d_dte + de), 0.0)
        force = np.where(delta > 0.0, drive, np.where(delta < -d["backlash"], back, 0.0))
        s = s_t1 - d["s_t1_pitch"] + xi_s
        x_p, x_g = d["arm_p0"] + s, d["arm_g0"] - s
        v_s = y[8] * x_p - y[11] * x_g - vt
        fric = v_s / np.sqrt(v_s * v_s + d["v_reg"] ** 2) * mu * np.abs(force)
        p_sum, f_sum = force.sum(), fric.sum()
        tq_p = np.sum(-force * r_bp - fric * x_p)
        tq_g = np.sum(force * r_bg + fric * x_g)
        fx = -p_sum * sa + f_sum * ca
        fy = -p_sum * ca - f_sum * sa
        f = np.array([
            fx - d["k_xp"] * y[0] - d["c_xp"] * y[6],
            fy - d["k_yp"] * y[1] - d["c_yp"] * y[7],
            d["t_in"] + tq_p,
            -fx - d["k_xg"] * y[3] - d["c_xg"] * y[9],
            -fy - d["k_yg"] * y[4] - d["c_yg"] * y[10],
            tq_g - d["t_load"] - d["c_load"] * (y[11] - d["omega_g0"]),
        ])
        return np.concatenate((y[6:12], f / m, [0.0]))

    return rhs


def dte_of(d, y):
    y = np.atleast_2d(y)
    return d["sa"] * (y[:, 0] - y[:, 3]) + d["ca"] * (y[:, 1] - y[:, 4]) + d["r_bp"] * y[:, 2] - d["r_bg"] * y[:, 5]


def main():
    d = load(sys.argv[1])
    t_scipy, t_rk4 = float(sys.argv[2]), float(sys.argv[3])
    rhs = make_rhs(d)
    y0 = d["y0"]
    dt_out = d["dt_out"]
    ref = dte_of(d, d["traj_ref"])
    core = dte_of(d, d["traj_h"])
    scale = np.std(ref)
    out = {}

    # solve_ivp RK45, rtol 1e-6; atol 1e-6 of each state's magnitude
    # (displacements ~0.1 mm, speeds ~10 mm/s and ~200 rad/s).
    mag = np.array([1e-4, 1e-4, 1.0, 1e-4, 1e-4, 1.0, 1e-2, 1e-2, 200.0, 1e-2, 1e-2, 266.0, 1.0])
    n_out = int(round(t_scipy / dt_out))
    t_eval = dt_out * np.arange(1, n_out + 1)
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, t_scipy), y0, method="RK45", rtol=1e-6, atol=1e-6 * mag, t_eval=t_eval)
    dt = time.perf_counter() - t0
    err = np.max(np.abs(dte_of(d, sol.y.T) - ref[:n_out]))
    out["scipy_rk45_s_per_sim_s"] = dt / t_scipy
    out["scipy_rk45_steps_per_sim_s"] = (sol.nfev / 6.0) / t_scipy
    out["scipy_rk45_nfev"] = sol.nfev
    out["scipy_rk45_dte_max_err_m"] = err
    out["scipy_rk45_dte_max_err_rel"] = err / scale
    out["scipy_sim_s"] = t_scipy
    # The same at rtol 1e-4, nearer the fixed-step core's accuracy.
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, t_scipy), y0, method="RK45", rtol=1e-4, atol=1e-4 * mag, t_eval=t_eval)
    out["scipy_rk45_rtol1e-4_s_per_sim_s"] = (time.perf_counter() - t0) / t_scipy
    out["scipy_rk45_rtol1e-4_dte_max_err_m"] = np.max(np.abs(dte_of(d, sol.y.T) - ref[:n_out]))

    # Plain NumPy RK4 at the core's h.
    h = d["h"]
    n = int(round(t_rk4 / h))
    per_out = int(round(dt_out / h))
    y = y0.copy()
    ys = []
    t0 = time.perf_counter()
    for k in range(n):
        t = k * h
        k1 = rhs(t, y)
        k2 = rhs(t + 0.5 * h, y + 0.5 * h * k1)
        k3 = rhs(t + 0.5 * h, y + 0.5 * h * k2)
        k4 = rhs(t + h, y + h * k3)
        y = y + h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
        if (k + 1) % per_out == 0:
            ys.append(y)
    dt = time.perf_counter() - t0
    m_out = len(ys)
    out["numpy_rk4_s_per_sim_s"] = dt / t_rk4
    out["numpy_rk4_steps_per_s"] = n / dt
    out["numpy_rk4_dte_max_err_m"] = np.max(np.abs(dte_of(d, np.array(ys)) - ref[:m_out]))
    out["numpy_rk4_vs_core_dte_max_diff_m"] = np.max(np.abs(dte_of(d, np.array(ys)) - core[:m_out]))
    out["numpy_sim_s"] = t_rk4
    # The core at h, h/2, h/4, h/8 over the SciPy window (the reference is
    # the core at h/64).
    for div, key in ((1, "traj_h"), (2, "traj_h2"), (4, "traj_h4"), (8, "traj_h8")):
        e = np.max(np.abs(dte_of(d, d[key])[:n_out] - ref[:n_out]))
        out[f"core_h_over_{div}_dte_max_err_m"] = e
    out["dte_std_m"] = scale
    for k, v in out.items():
        print(k, v)


if __name__ == "__main__":
    main()
