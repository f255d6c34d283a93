//! One run sampled on a fixed output grid, its inputs held constant or
//! following time tables (linear in between): the rows `gearpair simulate`
//! writes as CSV and the arrays the Python package's `simulate` returns.
//!
//! Row i is at t_i = i interval, i = 0..=n with n = round(duration /
//! interval), reached by `Simulation::advance_to(t_i)`.
//!
//! A table's value at time t is v_j + s_j (t - t_j) on the segment
//! t_j <= t < t_{j+1}, s_j = (v_{j+1} - v_j) / (t_{j+1} - t_j); the first
//! value holds before t_0 and the last after the last time. A time given
//! twice is a step: from that time on, the second value. The run sets the
//! input ramp (value and slope, as `fmi2SetReal` and
//! `fmi2SetRealInputDerivatives` would) at the start and at every table
//! time inside the run, advancing to that time first (a row at a table
//! time shows the inputs from then on); so an FMU host that does the same
//! at the same times gets bitwise the same run. Like the
//! FMU, the integrator applies a ramp from the grid point before its time
//! (docs/fmi.md), so a table time between grid points takes effect at the
//! grid point before it.

use crate::cancel::{self, Cancel, Halt, Never};
use gearpair::core::integrator::GRID_TOL;
use gearpair::core::registry::{self, Access, Causality, Key, Var};
use gearpair::core::{Inputs, Model, Outputs, SimError, Simulation};
use std::sync::Arc;

/// A bad input table.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ScheduleError {
    #[error("input '{name}': the table has {times} times and {values} values; it needs as many of each, at least one")]
    Lengths { name: &'static str, times: usize, values: usize },
    #[error("input '{name}': time {value} at row {row} is not finite")]
    TimeNotFinite { name: &'static str, row: usize, value: f64 },
    #[error("input '{name}': value {value} at row {row} is not finite")]
    ValueNotFinite { name: &'static str, row: usize, value: f64 },
    #[error("input '{name}': times must not decrease, but row {row} has {value} after {before}")]
    Decreasing { name: &'static str, row: usize, value: f64, before: f64 },
    #[error("input '{name}': time {value} appears more than twice (twice is a step)")]
    Repeated { name: &'static str, value: f64 },
    #[error("input '{name}': constant value {value} is not finite")]
    ConstantNotFinite { name: &'static str, value: f64 },
}

/// A time table of one input: times (not decreasing, a time at most twice)
/// and values, linear in between.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    t: Vec<f64>,
    v: Vec<f64>,
}

impl Table {
    /// Checks and makes the table of input `name`.
    pub fn new(name: &'static str, t: Vec<f64>, v: Vec<f64>) -> Result<Table, ScheduleError> {
        if t.len() != v.len() || t.is_empty() {
            return Err(ScheduleError::Lengths { name, times: t.len(), values: v.len() });
        }
        for (row, (&ti, &vi)) in t.iter().zip(&v).enumerate() {
            if !ti.is_finite() {
                return Err(ScheduleError::TimeNotFinite { name, row, value: ti });
            }
            if !vi.is_finite() {
                return Err(ScheduleError::ValueNotFinite { name, row, value: vi });
            }
            if row > 0 && ti < t[row - 1] {
                return Err(ScheduleError::Decreasing { name, row, value: ti, before: t[row - 1] });
            }
            if row > 1 && ti == t[row - 2] {
                return Err(ScheduleError::Repeated { name, value: ti });
            }
        }
        Ok(Table { t, v })
    }

    /// The value at time `tau` and the slope from `tau` on (after a step at
    /// `tau`, its second value).
    pub fn at(&self, tau: f64) -> (f64, f64) {
        // The last row with t_j <= tau.
        let j = self.t.partition_point(|&tj| tj <= tau);
        if j == 0 {
            return (self.v[0], 0.0);
        }
        let j = j - 1;
        if j + 1 == self.t.len() {
            return (self.v[j], 0.0);
        }
        let s = (self.v[j + 1] - self.v[j]) / (self.t[j + 1] - self.t[j]);
        (self.v[j] + s * (tau - self.t[j]), s)
    }

    /// Its times.
    pub fn times(&self) -> &[f64] {
        &self.t
    }
}

/// One input's course.
#[derive(Clone, Debug, PartialEq)]
pub enum Signal {
    Constant(f64),
    Table(Table),
}

impl Signal {
    /// The value at `tau` and the slope from `tau` on.
    pub fn at(&self, tau: f64) -> (f64, f64) {
        match self {
            Signal::Constant(x) => (*x, 0.0),
            Signal::Table(t) => t.at(tau),
        }
    }
}

/// The course of every input of the registry.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    signals: Vec<(Key, Signal)>,
}

/// The registry's inputs, in its order.
pub fn inputs() -> impl Iterator<Item = &'static Var> {
    registry::of(Causality::Input)
}

impl Schedule {
    /// Every input held at its value in `u`.
    pub fn constant(u: Inputs) -> Schedule {
        let signals = inputs()
            .map(|v| match v.access {
                Access::Input { get, .. } => (v.key, Signal::Constant(get(&u))),
                _ => unreachable!("registry::of(Input) yields inputs"),
            })
            .collect();
        Schedule { signals }
    }

    /// Sets the course of `input` (a registry input).
    pub fn set(&mut self, input: &'static Var, s: Signal) -> Result<(), ScheduleError> {
        if let Signal::Constant(x) = s {
            if !x.is_finite() {
                return Err(ScheduleError::ConstantNotFinite { name: input.name, value: x });
            }
        }
        if let Some(slot) = self.signals.iter_mut().find(|(k, _)| *k == input.key) {
            slot.1 = s;
        }
        Ok(())
    }

    /// The inputs at `tau` and their slopes from `tau` on.
    pub fn at(&self, tau: f64) -> (Inputs, Inputs) {
        let (mut u, mut du) = (Inputs::default(), Inputs::default());
        for (k, s) in &self.signals {
            if let Access::Input { set, .. } = k.var().access {
                let (x, dx) = s.at(tau);
                set(&mut u, x);
                set(&mut du, dx);
            }
        }
        (u, du)
    }

    /// The table times after 0 and before `end`, sorted, each once.
    fn breaks(&self, end: f64) -> Vec<f64> {
        let mut b: Vec<f64> = self
            .signals
            .iter()
            .filter_map(|(_, s)| match s {
                Signal::Table(t) => Some(t.times()),
                Signal::Constant(_) => None,
            })
            .flatten()
            .copied()
            .filter(|&t| t > 0.0 && t < end)
            .collect();
        b.sort_by(f64::total_cmp);
        b.dedup();
        b
    }
}

/// The output grid of a run of `duration` sampled every `interval` \[s\]:
/// the whole intervals n within the duration (a duration within 1e-9
/// intervals of a multiple is that multiple), and whether a last row at
/// `duration` itself follows row n (a duration that is no multiple).
pub fn intervals(duration: f64, interval: f64) -> (usize, bool) {
    let r = duration / interval;
    if (r - r.round()).abs() <= 1e-9 * r.max(1.0) {
        (r.round() as usize, false)
    } else {
        (r.floor() as usize, true)
    }
}

/// A run from static equilibrium, yielding the outputs at t_i = i interval
/// for i = 0..=n, then at the duration itself when it is no multiple of
/// the interval (the duration is honoured exactly); an error ends it.
pub struct Rows {
    sim: Simulation,
    schedule: Schedule,
    interval: f64,
    n: usize,
    /// The time of the last row when the duration is no multiple of the interval.
    tail: Option<f64>,
    i: usize,
    breaks: Vec<f64>,
    next_break: usize,
    failed: bool,
}

impl Rows {
    /// The run of realisation `seed` of `model` with the inputs of
    /// `schedule`, `duration` \[s\] sampled every `interval` \[s\] (both
    /// positive and finite: the callers check them with their own names).
    pub fn new(model: Arc<Model>, seed: u32, schedule: Schedule, duration: f64, interval: f64) -> Result<Rows, SimError> {
        let (u, du) = schedule.at(0.0);
        let mut sim = Simulation::new(model, seed, 0.0, u);
        if du != Inputs::default() {
            sim.set_input_ramp(u, du)?;
        }
        let (n, tail) = intervals(duration, interval);
        let tail = tail.then_some(duration);
        let breaks = schedule.breaks(tail.unwrap_or(n as f64 * interval));
        Ok(Rows { sim, schedule, interval, n, tail, i: 0, breaks, next_break: 0, failed: false })
    }

    /// Whether the run starts in static equilibrium: Err
    /// ([`SimError::NoEquilibrium`]) when Newton's method did not converge
    /// and the run starts from its last iterate (the callers warn).
    pub fn equilibrium(&self) -> Result<(), SimError> {
        self.sim.equilibrium()
    }

    /// Rows in all (n + 1, and the last at the duration).
    pub fn rows(&self) -> usize {
        self.n + 1 + usize::from(self.tail.is_some())
    }

    fn advance(&mut self, t_out: f64, cancel: &dyn Cancel) -> Result<Outputs, Halt> {
        // A table time at the output time (within the grid's tolerance) is
        // applied before the row: the row shows the inputs from then on.
        let reach = t_out + GRID_TOL * self.sim.model().params.h;
        while let Some(&b) = self.breaks.get(self.next_break).filter(|&&b| b <= reach) {
            cancel::advance(&mut self.sim, b, cancel)?;
            let (u, du) = self.schedule.at(b);
            self.sim.set_input_ramp(u, du)?;
            self.next_break += 1;
        }
        cancel::advance(&mut self.sim, t_out, cancel)?;
        Ok(self.sim.outputs())
    }

    /// The next row, as [`Iterator::next`], stopped with [`Halt::Cancelled`]
    /// when `cancel` is set (polled every [`cancel::POLL_STEPS`] grid steps).
    pub fn next_until(&mut self, cancel: &dyn Cancel) -> Option<Result<Outputs, Halt>> {
        if self.failed || self.i >= self.rows() {
            return None;
        }
        let i = self.i;
        self.i += 1;
        if i == 0 {
            return Some(Ok(self.sim.outputs()));
        }
        let t = match self.tail {
            Some(end) if i > self.n => end,
            _ => i as f64 * self.interval,
        };
        let r = self.advance(t, cancel);
        self.failed = r.is_err();
        Some(r)
    }
}

impl Iterator for Rows {
    type Item = Result<Outputs, SimError>;

    fn next(&mut self) -> Option<Self::Item> {
        self.next_until(&Never).map(|r| {
            r.map_err(|h| match h {
                Halt::Sim(e) => e,
                Halt::Cancelled => unreachable!("Never does not cancel"),
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gearpair::core::{ParamSet, T_IN_RATED};

    #[test]
    fn the_duration_is_honoured_exactly() {
        let p = ParamSet::DEFAULT;
        let model = Arc::new(Model::new(&p.params).unwrap());
        let u = Inputs { t_in: T_IN_RATED, t_load: 0.0, omega_in: p.params.omega0 };
        let times = |duration: f64| -> Vec<f64> {
            Rows::new(Arc::clone(&model), p.seed, Schedule::constant(u), duration, 1e-3).unwrap().map(|o| o.unwrap().t).collect()
        };
        let t = times(0.0105);
        assert_eq!(t.len(), 12);
        assert!((t[10] - 0.010).abs() < 1e-12 && (t[11] - 0.0105).abs() < 1e-12, "{t:?}");
        let t = times(0.01);
        assert_eq!(t.len(), 11);
        assert!((t[10] - 0.010).abs() < 1e-12, "{t:?}");
    }

    #[test]
    fn tables_interpolate_hold_and_step() {
        let t = Table::new("T_in", vec![0.1, 0.2, 0.2, 0.4], vec![1.0, 3.0, 5.0, 1.0]).unwrap();
        assert_eq!(t.at(0.0), (1.0, 0.0));
        assert_eq!(t.at(0.1), (1.0, 20.0));
        assert_eq!(t.at(0.15), (1.0 + 20.0 * (0.15 - 0.1), 20.0));
        assert_eq!(t.at(0.2), (5.0, -20.0), "after the step");
        assert_eq!(t.at(0.4), (1.0, 0.0));
        assert_eq!(t.at(9.0), (1.0, 0.0));
        let e = |t: Vec<f64>, v: Vec<f64>| Table::new("T_in", t, v).unwrap_err().to_string();
        assert!(e(vec![0.0, 0.1], vec![1.0]).contains("2 times and 1 values"));
        assert!(e(vec![0.2, 0.1], vec![1.0, 2.0]).contains("must not decrease"));
        assert!(e(vec![0.1, 0.1, 0.1], vec![1.0, 2.0, 3.0]).contains("more than twice"));
        assert!(e(vec![0.1, f64::NAN], vec![1.0, 2.0]).contains("not finite"));
    }

    /// The constant schedule gives the run the command line has always
    /// made: Simulation::new with the inputs, advance_to(i interval).
    #[test]
    fn constant_inputs_are_the_plain_run() {
        let p = ParamSet::DEFAULT;
        let model = Arc::new(Model::new(&p.params).unwrap());
        let u = Inputs { t_in: T_IN_RATED, t_load: 1814.88, omega_in: p.params.omega0 };
        let rows: Vec<Outputs> =
            Rows::new(Arc::clone(&model), 3, Schedule::constant(u), 0.002, 1e-4).unwrap().map(|r| r.unwrap()).collect();
        let mut sim = Simulation::new(model, 3, 0.0, u);
        assert_eq!(rows.len(), 21);
        assert_eq!(rows[0], sim.outputs());
        for (i, o) in rows.iter().enumerate().skip(1) {
            sim.advance_to(i as f64 * 1e-4).unwrap();
            assert_eq!(*o, sim.outputs(), "row {i}");
        }
    }

    /// A table applies the value and slope at each of its times, as an FMU
    /// host setting inputs and their derivatives there.
    #[test]
    fn a_table_sets_the_ramp_at_its_times() {
        let p = ParamSet::DEFAULT;
        let model = Arc::new(Model::new(&p.params).unwrap());
        let u = Inputs { t_in: T_IN_RATED, t_load: 1814.88, omega_in: p.params.omega0 };
        let mut s = Schedule::constant(u);
        let load = Table::new("T_load", vec![0.0, 5e-4, 5e-4, 1e-3], vec![1800.0, 1850.0, 2000.0, 1900.0]).unwrap();
        s.set(Key::TLoad.var(), Signal::Table(load.clone())).unwrap();
        let rows: Vec<Outputs> = Rows::new(Arc::clone(&model), 2, s, 0.0015, 1e-4).unwrap().map(|r| r.unwrap()).collect();
        let (v0, s0) = load.at(0.0);
        let mut sim = Simulation::new(model, 2, 0.0, Inputs { t_load: v0, ..u });
        sim.set_input_ramp(Inputs { t_load: v0, ..u }, Inputs { t_load: s0, ..Inputs::default() }).unwrap();
        for (i, o) in rows.iter().enumerate().skip(1) {
            let t = i as f64 * 1e-4;
            if i == 5 || i == 10 {
                let b = if i == 5 { 5e-4 } else { 1e-3 };
                sim.advance_to(b).unwrap();
                let (v, dv) = load.at(b);
                sim.set_input_ramp(Inputs { t_load: v, ..u }, Inputs { t_load: dv, ..Inputs::default() }).unwrap();
            }
            sim.advance_to(t).unwrap();
            assert_eq!(*o, sim.outputs(), "row {i}");
        }
        assert_eq!(sim.inputs().at(sim.time()).t_load, 1900.0, "held after the last time");
    }
}
