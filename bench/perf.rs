//! GearPair performance benchmarks of the physics core. Run by
//! `bash bench/run.sh`, which also runs the C loop, the FMU and the Python
//! baselines and prints every ratio; this binary is `cargo bench --bench perf`
//! (harness = false) and takes a sub-command:
//!
//! - `h`                 the default step Params::default().h [s]
//! - `rk4 T REPS`        RK4 steps/s of one core, T s simulated (median, best of REPS)
//! - `cancel T REPS`     RK4 steps/s of advance_to against the Python package's
//!   cancellable advance (study::cancel::advance polling an AtomicBool), interleaved
//! - `count N`           N RK4 steps through advance_to (for callgrind)
//! - `count-baseline N`  the same through rk4_step compiled for baseline x86-64
//! - `batch T REPS`      realisation-steps per CPU second of LANES realisations of T s:
//!   one after the other (scalar) against one SimBatch (vector, and the portable
//!   fallback), interleaved, best of REPS each; the lanes checked bitwise
//! - `count-batch N`     N grid steps of each of LANES realisations in one batch (for
//!   callgrind); `count-batch-portable N`, `count-batch-scalar N` on those paths
//! - `setup REPS`        Model::new and Simulation::new times, memory per instance
//! - `ensemble N T`      N realisations of T s of one shared model on 1 and on 2 threads (rayon)
//! - `sweep P R`         `gearpair sweep` of the paper's pair, P speeds up and down, R realisations,
//!   on 1 and 2 threads: speeds per second, beside plain RK4 steps of the held model
//! - `sweep-batch P R REPS` the tasks of `gearpair sweep` (P speeds up and down, R
//!   realisations; 86 8 is the default sweep) on one thread: one by one (scalar)
//!   against the realisations of each leg batched in lanes (vector, portable),
//!   interleaved, CPU and wall seconds, best of REPS each; the results checked bitwise
//! - `dump DIR T`        constants, stiffness table, Gaussian samples and
//!   reference trajectories for the C loop and the Python baselines
//! - `fingerprint T`     the state after T s as bit patterns (bit-identity checks)
//!
//! The operating point is the paper's: `Params::default()` (every random
//! source on), T_in = 2340.7 N m, T_load = `balanced_load_torque`.

use gearpair::core::batch::{BatchPath, SimBatch, LANES};
use gearpair::core::excitation::{gaussian, Source};
use gearpair::core::integrator::balanced_load_torque;
use gearpair::core::{Inputs, Model, ParamSet, Params, Simulation, N_STATE, T_IN_RATED};
use gearpair_study::cancel::Never;
use gearpair_study::sweep::plan::{batches, run_batch_on, SweepTask};
use gearpair_study::sweep::{run_sweep, sweep_base_params, SweepPlan, SweepSpec};
use rayon::prelude::*;
use std::hint::black_box;
use std::io::Write;
use std::sync::Arc;
use std::time::Instant;

const T_IN: f64 = T_IN_RATED;

/// The seed of every single run here (the default).
const SEED: u32 = ParamSet::DEFAULT.seed;

fn inputs(p: &Params) -> Inputs {
    let t_load = balanced_load_torque(p, T_IN, p.omega0).expect("balanced load");
    Inputs { t_in: T_IN, t_load, omega_in: p.omega0 }
}

fn sim(p: &Params) -> Simulation {
    Simulation::from_params(p, SEED, 0.0, inputs(p)).expect("model")
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn arg<T: std::str::FromStr>(a: &[String], i: usize, default: T) -> T {
    a.get(i).and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// Steps per second of `advance_to(t_sim)` from static equilibrium.
fn rk4(t_sim: f64, reps: usize) {
    let p = Params::default();
    let n_steps = (t_sim / p.h).round();
    let mut rates = Vec::new();
    for _ in 0..reps {
        let mut s = sim(&p);
        let t0 = Instant::now();
        s.advance_to(black_box(t_sim)).expect("run");
        let dt = t0.elapsed().as_secs_f64();
        black_box(s.state_now());
        rates.push(n_steps / dt);
    }
    let best = rates.iter().cloned().fold(0.0, f64::max);
    let med = median(&mut rates);
    println!("rk4_steps_per_s_median {med:.0}");
    println!("rk4_steps_per_s_best {best:.0}");
    println!("rk4_steps {n_steps:.0}");
    println!("core_h {:e}", p.h);
}

/// The cost of polling a cancel flag every `POLL_STEPS` grid steps (the
/// Python package's Ctrl-C): `advance_to(t_sim)` against
/// `cancel::advance(t_sim)` with an `AtomicBool`, interleaved so that both see
/// the same machine load; best of `reps` each. Both end in the same state,
/// bit for bit (checked here, and by study::cancel's tests).
fn cancel(t_sim: f64, reps: usize) {
    use gearpair_study::cancel::advance;
    use std::sync::atomic::AtomicBool;
    let p = Params::default();
    let n_steps = (t_sim / p.h).round();
    let flag = AtomicBool::new(false);
    let (mut plain, mut polled) = (0.0f64, 0.0f64);
    for _ in 0..reps {
        let mut a = sim(&p);
        let t0 = Instant::now();
        a.advance_to(black_box(t_sim)).expect("run");
        plain = plain.max(n_steps / t0.elapsed().as_secs_f64());
        let mut b = sim(&p);
        let t0 = Instant::now();
        advance(&mut b, black_box(t_sim), &flag).expect("run");
        polled = polled.max(n_steps / t0.elapsed().as_secs_f64());
        assert_eq!(a.state_now().map(f64::to_bits), b.state_now().map(f64::to_bits), "the polled advance left the plain one's path");
    }
    println!("cancel_plain_steps_per_s_best {plain:.0}");
    println!("cancel_polled_steps_per_s_best {polled:.0}");
    println!("cancel_poll_steps {}", gearpair_study::cancel::POLL_STEPS);
    println!("cancel_polled_vs_plain {:.4}", polled / plain);
}

/// N RK4 steps by calling `rk4_step` from this crate's code, compiled for
/// the baseline x86-64 target (advance_to takes the AVX2 copy when it can).
fn count_baseline(n: u64) {
    use gearpair::core::excitation::NoiseCache;
    use gearpair::core::integrator::rk4_step;
    let p = Params::default();
    let s = sim(&p);
    let st = s.state();
    let mut y = st.y;
    let mut noise = NoiseCache::default();
    for k in 0..n {
        y = rk4_step::<false>(s.model(), s.realisation(), k as f64 * p.h, &y, p.h, &st.inputs, &mut noise);
    }
    black_box(y);
}

/// N grid steps in one advance_to call; set-up is the same for every N.
fn count(n: u64) {
    let p = Params::default();
    let mut s = sim(&p);
    s.advance_to(n as f64 * p.h).expect("run");
    black_box(s.state_now());
}

/// N grid steps of one realisation, one per advance with the outputs
/// after each (as the study and the sweep record).
fn count_sampled(n: u64) {
    let p = Params::default();
    let mut s = sim(&p);
    let mut sum = 0.0;
    for k in 1..=n {
        s.advance_to(k as f64 * p.h).expect("run");
        sum += s.outputs().mesh.dte;
    }
    black_box(sum);
}

/// [`count_sampled`] of LANES realisations in one SimBatch on `path`.
fn count_batch_sampled(n: u64, path: BatchPath) {
    let p = Params::default();
    let model = Arc::new(Model::new(&p).expect("model"));
    let mut b = SimBatch::from_seeds(&model, &batch_seeds(), 0.0, inputs(&p), path).expect("batch");
    let mut sum = 0.0;
    for k in 1..=n {
        b.advance_to(k as f64 * p.h).iter().for_each(|r| r.as_ref().map(|_| ()).expect("run"));
        sum += b.lanes().iter().map(|s| s.outputs().mesh.dte).sum::<f64>();
    }
    black_box(sum);
}

/// The seeds of a batch here: SEED and the next LANES - 1.
fn batch_seeds() -> [u32; LANES] {
    std::array::from_fn(|l| SEED + l as u32)
}

/// Realisation-steps per CPU second of the calling thread (one core):
/// LANES realisations of `t_sim` s of one model from static equilibrium,
/// advanced to `t_sim` one after the other (the scalar path) and as one
/// [`SimBatch`] on the vector path and on the portable fallback,
/// interleaved so that all see the same machine load, best of `reps` each.
/// Every lane ends bitwise in its scalar run's state (checked).
fn batch(t_sim: f64, reps: usize) {
    let p = Params::default();
    let model = Arc::new(Model::new(&p).expect("model"));
    let u = inputs(&p);
    let steps = (t_sim / p.h).round() * LANES as f64;
    let runs = || -> Vec<Simulation> { batch_seeds().iter().map(|&s| Simulation::new(Arc::clone(&model), s, 0.0, u)).collect() };
    let paths = [("scalar", BatchPath::Scalar), ("vector", BatchPath::Vector), ("portable", BatchPath::Portable)];
    let mut best = [0.0f64; 3];
    let mut ends: Vec<Vec<[u64; N_STATE]>> = vec![Vec::new(); 3];
    for _ in 0..reps {
        for (i, &(_, path)) in paths.iter().enumerate() {
            let mut b = SimBatch::new(runs(), path).expect("batch");
            let c0 = thread_cpu();
            let r = b.advance_to(black_box(t_sim));
            let cpu = thread_cpu() - c0;
            r.iter().for_each(|r| r.as_ref().map(|_| ()).expect("run"));
            best[i] = best[i].max(steps / cpu);
            ends[i] = b.lanes().iter().map(|s| s.state_now().map(f64::to_bits)).collect();
        }
        assert!(ends[1] == ends[0] && ends[2] == ends[0], "a lane left its scalar run");
    }
    for (i, (name, _)) in paths.iter().enumerate() {
        println!("batch_{name}_realisation_steps_per_cpu_s {:.0}", best[i]);
    }
    println!("batch_vector_vs_scalar {:.3}", best[1] / best[0]);
    println!("batch_portable_vs_scalar {:.3}", best[2] / best[0]);
    println!("batch_lanes {LANES}");
    println!("batch_avx2 {}", is_x86_feature_detected!("avx2") as u8);
    batch_sampled(&model, u, t_sim / 10.0, reps);
}

/// [`batch`]'s runs as the study and the sweep take them: one grid step
/// per advance and the outputs of every lane after each (the study's
/// output interval is its step), scalar against the vector path, best of
/// `reps`, over `t_sim` s.
fn batch_sampled(model: &Arc<Model>, u: Inputs, t_sim: f64, reps: usize) {
    let h = model.params.h;
    let n = (t_sim / h).round() as u64;
    let mut best = [0.0f64; 2];
    for _ in 0..reps {
        for (i, path) in [BatchPath::Scalar, BatchPath::Vector].into_iter().enumerate() {
            let mut b = SimBatch::from_seeds(model, &batch_seeds(), 0.0, u, path).expect("batch");
            let mut sum = 0.0;
            let c0 = thread_cpu();
            for k in 1..=n {
                b.advance_to(k as f64 * h).iter().for_each(|r| r.as_ref().map(|_| ()).expect("run"));
                sum += b.lanes().iter().map(|s| s.outputs().mesh.dte).sum::<f64>();
            }
            let cpu = thread_cpu() - c0;
            black_box(sum);
            best[i] = best[i].max((n * LANES as u64) as f64 / cpu);
        }
    }
    println!("batch_sampled_scalar_realisation_steps_per_cpu_s {:.0}", best[0]);
    println!("batch_sampled_vector_realisation_steps_per_cpu_s {:.0}", best[1]);
    println!("batch_sampled_vector_vs_scalar {:.3}", best[1] / best[0]);
}

/// N grid steps of each of LANES realisations in one SimBatch advance on
/// `path`; set-up is the same for every N.
fn count_batch(n: u64, path: BatchPath) {
    let p = Params::default();
    let model = Arc::new(Model::new(&p).expect("model"));
    let u = inputs(&p);
    let sims = batch_seeds().iter().map(|&s| Simulation::new(Arc::clone(&model), s, 0.0, u)).collect();
    let mut b = SimBatch::new(sims, path).expect("batch");
    b.advance_to(n as f64 * p.h).iter().for_each(|r| r.as_ref().map(|_| ()).expect("run"));
    black_box(b.lanes()[0].state_now());
}

fn setup(reps: usize) {
    let p = Params::default();
    let mut t_model = Vec::new();
    let mut t_sim = Vec::new();
    let u = inputs(&p);
    for _ in 0..reps {
        let t0 = Instant::now();
        let m = Model::new(black_box(&p)).expect("model");
        t_model.push(t0.elapsed().as_secs_f64());
        let t0 = Instant::now();
        let s = Simulation::new(Arc::new(m), SEED, 0.0, u);
        t_sim.push(t0.elapsed().as_secs_f64());
        black_box(&s);
    }
    let mut t_bal = Vec::new();
    for _ in 0..reps.min(5) {
        let t0 = Instant::now();
        black_box(balanced_load_torque(&p, T_IN, p.omega0).unwrap());
        t_bal.push(t0.elapsed().as_secs_f64());
    }
    println!("setup_model_new_ms {:.3}", 1e3 * median(&mut t_model));
    println!("setup_static_equilibrium_ms {:.3}", 1e3 * median(&mut t_sim));
    println!("setup_balanced_load_ms {:.3}", 1e3 * median(&mut t_bal));
    // A run: its own state and realisation, plus the model it shares.
    let bytes = |s: &Simulation| {
        let r = s.realisation();
        std::mem::size_of::<Simulation>() + std::mem::size_of::<Model>() + (r.pitch_p.capacity() + r.pitch_g.capacity()) * 8
    };
    println!("mem_simulation_bytes {}", bytes(&sim(&p)));
    println!("mem_model_bytes {}", std::mem::size_of::<Model>());
    let mut q = p.clone();
    q.pitch_sigma = 1e-6;
    println!("mem_simulation_pitch_bytes {}", bytes(&sim(&q)));
}

/// One realisation of the shared model: static equilibrium, T s sampled
/// every 10 us through `outputs()` (as the study does).
fn realisation(model: &Arc<Model>, u: Inputs, seed: u32, t: f64) -> f64 {
    let mut s = Simulation::new(Arc::clone(model), seed, 0.0, u);
    let n = (t / 1e-5).round() as usize;
    let mut acc = 0.0;
    for i in 0..n {
        s.advance_to((i + 1) as f64 * 1e-5).expect("run");
        acc += s.outputs().pinion.alpha.abs();
    }
    acc
}

/// CPU time of the calling thread [s].
fn thread_cpu() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: a valid clock id and a valid pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

/// CPU time of the whole process, every thread [s].
fn process_cpu() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: a valid clock id and a valid pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

/// Realisations/s on 1 and 2 threads (wall clock), and the CPU time each
/// realisation took on its thread: on a shared machine the wall-clock
/// scaling also measures the other users, the CPU-time ratio only what the
/// threads cost each other (caches, memory bandwidth, frequency).
fn ensemble(n: usize, t: f64) {
    let ncpu = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let mut res = Vec::new();
    let mut threads: Vec<usize> = vec![1, 2];
    if ncpu > 2 {
        threads.push(ncpu);
    }
    for &nt in &threads {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(nt).build().unwrap();
        // Warm-up (thread start, page faults), then the measured run.
        let warm = Arc::new(Model::new(&Params::default()).expect("model"));
        let u = inputs(&warm.params);
        pool.install(|| (0..nt as u32).into_par_iter().map(|s| realisation(&warm, u, 1000 + s, t * 0.1)).sum::<f64>());
        let t0 = Instant::now();
        // One model and one balanced load for the ensemble, as the study does.
        let model = Arc::new(Model::new(&Params::default()).expect("model"));
        let u = inputs(&model.params);
        let (r, cpu): (f64, f64) = pool.install(|| {
            (0..n as u32)
                .into_par_iter()
                .map(|s| {
                    let c0 = thread_cpu();
                    let r = realisation(&model, u, s + 1, t);
                    (r, thread_cpu() - c0)
                })
                .reduce(|| (0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1))
        });
        let dt = t0.elapsed().as_secs_f64();
        black_box(r);
        res.push((nt, n as f64 / dt, cpu / n as f64));
        println!("ensemble_{nt}_threads_realisations_per_s {:.3}", n as f64 / dt);
        println!("ensemble_{nt}_threads_cpu_s_per_realisation {:.5}", cpu / n as f64);
    }
    println!("ensemble_realisations {n}");
    println!("ensemble_realisation_s {t}");
    println!("ensemble_scaling_1_to_2 {:.3}", res[1].1 / res[0].1);
    println!("ensemble_cpu_scaling_1_to_2 {:.3}", 2.0 * res[0].2 / res[1].2);
    println!("ncpu {ncpu}");
}

/// The sweep's throughput: speeds (points) per second of `gearpair sweep`
/// over the default range, `points` speeds up and down with `reals`
/// realisations (every random source on), on 1 and on 2 threads, set-up
/// included; and, as the baseline in the same command, plain `advance_to`
/// steps per second of the held pair on one thread, so the sweep's cost per
/// RK4 step (outputs and statistics at every step) shows as a ratio (of
/// steps per CPU second, which other users of the machine do not change).
fn sweep(points: usize, reals: usize) {
    let p = sweep_base_params();
    let spec = SweepSpec { points, realisations: reals, progress: false, ..SweepSpec::default() };
    let mut rates = Vec::new();
    for nt in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(nt).build().unwrap();
        let warm = SweepSpec { points: 2, realisations: nt, cycles: 10, ..spec.clone() };
        pool.install(|| run_sweep(&p, &warm)).expect("warm-up sweep");
        let (t0, c0) = (Instant::now(), process_cpu());
        let res = pool.install(|| run_sweep(&p, &spec)).expect("sweep");
        let (dt, cpu) = (t0.elapsed().as_secs_f64(), process_cpu() - c0);
        let n = (res.curves.iter().map(|c| c.points.len()).sum::<usize>() * res.seeds.len()) as f64;
        println!("sweep_{nt}_threads_points_per_s {:.2}", n / dt);
        println!("sweep_{nt}_threads_cpu_ms_per_point {:.3}", 1e3 * cpu / n);
        println!("sweep_{nt}_threads_steps_per_s {:.0}", res.grid_steps as f64 / dt);
        rates.push((n / dt, res.grid_steps as f64 / cpu, n as usize, res.grid_steps, n / cpu));
    }
    // Baseline: the held pair's plain RK4 steps, one thread, no outputs.
    let model = Arc::new(Model::new(&p).expect("model"));
    let u = Inputs { t_in: T_IN, t_load: balanced_load_torque(&p, T_IN, p.omega0).unwrap(), omega_in: p.omega0 };
    let mut s = Simulation::new(model, SEED, 0.0, u);
    let (t0, c0) = (Instant::now(), process_cpu());
    s.advance_to(black_box(1.0)).expect("run");
    let (dt, cpu) = (t0.elapsed().as_secs_f64(), process_cpu() - c0);
    let plain = (1.0 / p.h).round() / dt;
    let plain_cpu = (1.0 / p.h).round() / cpu;
    println!("sweep_points {}", rates[0].2);
    println!("sweep_grid_steps {}", rates[0].3);
    println!("sweep_scaling_1_to_2 {:.3}", rates[1].0 / rates[0].0);
    println!("sweep_cpu_scaling_1_to_2 {:.3}", 2.0 * rates[1].4 / rates[0].4);
    println!("sweep_plain_rk4_steps_per_s {plain:.0}");
    // Per CPU second, so that other users of the machine drop out.
    println!("sweep_plain_rk4_steps_per_cpu_s {plain_cpu:.0}");
    println!("sweep_1_thread_steps_per_cpu_s {:.0}", rates[0].1);
    println!("sweep_step_cost_vs_plain {:.3}", plain_cpu / rates[0].1);
}

/// The tasks of the sweep of `points` speeds up and down and `reals`
/// realisations (otherwise `gearpair sweep`'s defaults) on the calling
/// thread: each task alone ([`SweepTask::run_on`], the scalar path)
/// against the realisations of each leg in the lanes of a batch
/// ([`run_batch_on`] on the vector path and on the portable fallback),
/// interleaved so that all see the same machine load; CPU seconds of the
/// thread and wall seconds, best of `reps` each. Every task's figures are
/// bitwise the scalar run's (checked).
fn sweep_batch(points: usize, reals: usize, reps: usize) {
    let spec = SweepSpec { points, realisations: reals, progress: false, ..SweepSpec::default() };
    let plan = SweepPlan::new(&sweep_base_params(), &spec).expect("plan");
    let tasks = plan.tasks();
    let groups = batches(&tasks, LANES);
    let bits = |r: &gearpair_study::sweep::plan::TaskResult| -> Vec<u64> {
        let mut v: Vec<u64> = r.points.iter().flat_map(|p| p.values()).map(f64::to_bits).collect();
        v.push(r.grid_steps);
        v
    };
    // Each leg's model built once, for its realisations, on either path.
    let run = |path: Option<BatchPath>| -> Vec<Vec<u64>> {
        let mut out = vec![Vec::new(); tasks.len()];
        for g in &groups {
            let lanes: Vec<&SweepTask> = g.iter().map(|&i| &tasks[i]).collect();
            let m = Arc::new(lanes[0].model().expect("model"));
            let got = match path {
                None => lanes.iter().map(|t| t.run_on(&m, &|| (), &Never)).collect(),
                Some(path) => run_batch_on(&lanes, &m, path, &|| (), &Never),
            };
            for (&i, r) in g.iter().zip(got) {
                out[i] = bits(&r.expect("task"));
            }
        }
        out
    };
    let paths = [("scalar", None), ("vector", Some(BatchPath::Vector)), ("portable", Some(BatchPath::Portable))];
    let (mut cpu, mut wall) = ([f64::INFINITY; 3], [f64::INFINITY; 3]);
    let mut want = Vec::new();
    for _ in 0..reps {
        for (i, &(_, path)) in paths.iter().enumerate() {
            let (t0, c0) = (Instant::now(), thread_cpu());
            let got = black_box(run(path));
            cpu[i] = cpu[i].min(thread_cpu() - c0);
            wall[i] = wall[i].min(t0.elapsed().as_secs_f64());
            if path.is_none() {
                want = got;
            } else {
                assert!(got == want, "a batched task left its scalar run");
            }
        }
    }
    println!("sweep_batch_tasks {}", tasks.len());
    println!("sweep_batch_batches {}", groups.len());
    for (i, (name, _)) in paths.iter().enumerate() {
        println!("sweep_batch_{name}_cpu_s {:.3}", cpu[i]);
        println!("sweep_batch_{name}_wall_s {:.3}", wall[i]);
    }
    println!("sweep_batch_vector_vs_scalar_cpu {:.3}", cpu[0] / cpu[1]);
    println!("sweep_batch_portable_vs_scalar_cpu {:.3}", cpu[0] / cpu[2]);
    println!("sweep_batch_vector_vs_scalar_wall {:.3}", wall[0] / wall[1]);
}

/// The state after T s as bit patterns, at the operating point and in two
/// variants that take the other branches of the right-hand side (pitch
/// deviations on and a TE phase; speed-driven with a regulating load).
fn fingerprint(t: f64) {
    let p = Params::default();
    let mut q = p.clone();
    q.pitch_sigma = 2e-6;
    q.te_phase = 0.7;
    let mut r = p.clone();
    r.drive_mode = gearpair::core::DriveMode::Speed;
    r.c_load = 5.0;
    r.contact_random = false;
    for p in [p, q, r] {
        let mut s = sim(&p);
        s.advance_to(t).expect("run");
        for v in s.state_now() {
            print!("{:016x} ", v.to_bits());
        }
        println!();
    }
}

/// Writes `DIR/model.json` (for Python) and `DIR/model.h` (for C): the
/// constants of the right-hand side, the stiffness table, the Gaussian samples
/// covering T s, the initial state, and the states of the core on a 0.1 ms
/// grid at h, h/2, h/4, h/8 and at h/64 (the reference) up to T.
fn dump(dir: &str, t_end: f64) {
    let p = Params::default();
    let u = inputs(&p);
    let m = Arc::new(Model::new(&p).unwrap());
    let s0 = Simulation::new(Arc::clone(&m), SEED, 0.0, u);
    let y0 = *s0.state_now();
    let g = &m.geo;
    let (sa, ca) = g.alpha_w.sin_cos();
    let n_noise = (t_end / p.noise_dt).ceil() as i64 + 3;
    let noise = |src: Source| (0..n_noise).map(|i| gaussian(SEED, src, i)).collect::<Vec<f64>>();
    let (n_te, n_mu, n_s) = (noise(Source::Te), noise(Source::Friction), noise(Source::Contact));
    let dt_out = 1e-4;
    let n_out = (t_end / dt_out).round() as usize;
    let traj = |h: f64| {
        let mut q = p.clone();
        q.h = h;
        let mut s = Simulation::from_params(&q, SEED, 0.0, u).unwrap();
        let mut out = Vec::new();
        for i in 0..n_out {
            s.advance_to((i + 1) as f64 * dt_out).unwrap();
            out.push(*s.state_now());
        }
        out
    };
    let tr_h = traj(p.h);
    let tr_h2 = traj(p.h / 2.0);
    let tr_h4 = traj(p.h / 4.0);
    let tr_h8 = traj(p.h / 8.0);
    let tr_ref = traj(p.h / 64.0);
    let consts: Vec<(&str, f64)> = vec![
        ("sa", sa),
        ("ca", ca),
        ("r_bp", g.pinion.r_b),
        ("r_bg", g.gear.r_b),
        ("p_b", g.p_b),
        ("s_t1_start", g.s_t1_start),
        ("s_t1_end", g.s_t1_end),
        ("s_t1_pitch", g.s_t1_pitch),
        ("arm_p0", g.pinion.r_b * g.alpha_w.tan()),
        ("arm_g0", g.gear.r_b * g.alpha_w.tan()),
        ("tab_s0", g.s_t1_start),
        ("tab_inv_ds", 1.0 / m.k_pair.ds()),
        ("beta_mesh", m.beta_mesh),
        ("c_xp", m.c_bearing[0]),
        ("c_yp", m.c_bearing[1]),
        ("c_xg", m.c_bearing[2]),
        ("c_yg", m.c_bearing[3]),
        ("k_xp", p.pinion.k_x),
        ("k_yp", p.pinion.k_y),
        ("k_xg", p.gear.k_x),
        ("k_yg", p.gear.k_y),
        ("m_p", p.pinion.mass),
        ("m_g", p.gear.mass),
        ("i_p", p.pinion.inertia),
        ("i_g", p.gear.inertia),
        ("zp", p.pinion.z as f64),
        ("te_mean", p.te_mean),
        ("te_amplitude", p.te_amplitude),
        ("te_phase", p.te_phase),
        ("te_sigma", p.te_sigma),
        ("mu0", p.mu0),
        ("mu_sigma", p.mu_sigma),
        ("contact_sigma", p.contact_sigma),
        ("noise_dt", p.noise_dt),
        ("v_reg", p.v_reg),
        ("backlash", p.backlash),
        ("c_load", p.c_load),
        ("omega_g0", p.omega0 * p.pinion.z as f64 / p.gear.z as f64),
        ("h", p.h),
        ("t_in", u.t_in),
        ("t_load", u.t_load),
        ("t_end", t_end),
        ("dt_out", dt_out),
    ];
    std::fs::create_dir_all(dir).unwrap();
    let arr = |v: &[f64]| v.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(",");
    let arr2 = |v: &[[f64; N_STATE]]| v.iter().map(|y| format!("[{}]", arr(y))).collect::<Vec<_>>().join(",");
    let mut j = std::fs::File::create(format!("{dir}/model.json")).unwrap();
    write!(j, "{{").unwrap();
    for (k, v) in &consts {
        write!(j, "\"{k}\":{v:e},").unwrap();
    }
    write!(j, "\"k_tab\":[{}],", arr(m.k_pair.values())).unwrap();
    write!(j, "\"noise_te\":[{}],\"noise_mu\":[{}],\"noise_s\":[{}],", arr(&n_te), arr(&n_mu), arr(&n_s)).unwrap();
    write!(j, "\"y0\":[{}],\"traj_h\":[{}],\"traj_h2\":[{}],\"traj_h4\":[{}],", arr(&y0), arr2(&tr_h), arr2(&tr_h2), arr2(&tr_h4)).unwrap();
    write!(j, "\"traj_h8\":[{}],\"traj_ref\":[{}]}}", arr2(&tr_h8), arr2(&tr_ref)).unwrap();
    let mut c = std::fs::File::create(format!("{dir}/model.h")).unwrap();
    writeln!(c, "/* Generated by `cargo bench --bench perf -- dump`: the paper's operating point. */").unwrap();
    for (k, v) in &consts {
        writeln!(c, "#define C_{} {v:e}", k.to_uppercase()).unwrap();
    }
    writeln!(c, "#define N_TAB {}", m.k_pair.values().len()).unwrap();
    writeln!(c, "static const double K_TAB[N_TAB] = {{{}}};", arr(m.k_pair.values())).unwrap();
    writeln!(c, "#define N_NOISE {n_noise}").unwrap();
    writeln!(c, "static const double NOISE_TE[N_NOISE] = {{{}}};", arr(&n_te)).unwrap();
    writeln!(c, "static const double NOISE_MU[N_NOISE] = {{{}}};", arr(&n_mu)).unwrap();
    writeln!(c, "static const double NOISE_S[N_NOISE] = {{{}}};", arr(&n_s)).unwrap();
    writeln!(c, "static const double Y0[13] = {{{}}};", arr(&y0)).unwrap();
    writeln!(c, "static const double Y_END[13] = {{{}}};", arr(tr_h.last().unwrap())).unwrap();
}

fn main() {
    // `cargo bench` passes --bench; drop flags.
    let a: Vec<String> = std::env::args().skip(1).filter(|s| !s.starts_with("--")).collect();
    match a.first().map(|s| s.as_str()) {
        Some("rk4") => rk4(arg(&a, 1, 1.0), arg(&a, 2, 3)),
        Some("cancel") => cancel(arg(&a, 1, 1.0), arg(&a, 2, 5)),
        Some("h") => println!("{:e}", Params::default().h),
        Some("count") => count(arg(&a, 1, 10000)),
        Some("count-sampled") => count_sampled(arg(&a, 1, 10000)),
        Some("count-batch-sampled") => count_batch_sampled(arg(&a, 1, 10000), BatchPath::Vector),
        Some("count-batch-sampled-scalar") => count_batch_sampled(arg(&a, 1, 10000), BatchPath::Scalar),
        Some("count-baseline") => count_baseline(arg(&a, 1, 10000)),
        Some("setup") => setup(arg(&a, 1, 20)),
        Some("batch") => batch(arg(&a, 1, 0.2), arg(&a, 2, 3)),
        Some("count-batch") => count_batch(arg(&a, 1, 10000), BatchPath::Vector),
        Some("count-batch-portable") => count_batch(arg(&a, 1, 10000), BatchPath::Portable),
        Some("count-batch-scalar") => count_batch(arg(&a, 1, 10000), BatchPath::Scalar),
        Some("ensemble") => ensemble(arg(&a, 1, 16), arg(&a, 2, 0.1)),
        Some("dump") => dump(&arg(&a, 1, "target/bench".to_string()), arg(&a, 2, 0.02)),
        Some("fingerprint") => fingerprint(arg(&a, 1, 0.1)),
        Some("sweep") => sweep(arg(&a, 1, 18), arg(&a, 2, 4)),
        Some("sweep-batch") => sweep_batch(arg(&a, 1, 18), arg(&a, 2, 8), arg(&a, 3, 2)),
        _ => {
            eprintln!("usage: perf h | rk4 T REPS | cancel T REPS | count N | count-sampled N | count-batch-sampled[-scalar] N | count-baseline N | batch T REPS | count-batch[-portable|-scalar] N | setup REPS | ensemble N T | sweep P R | sweep-batch P R REPS | dump DIR T | fingerprint T");
            std::process::exit(2);
        }
    }
}
