//! Design sweeps: a grid of speeds, steps or slab slopes, slab
//! lengths and vehicles; each grid point simulated, or solved for its
//! allowable value, in parallel, rows streamed out in grid order.

use super::allowable::{Allowable, Criteria, SearchOptions, allowable, dynamic_load_factor};
use super::superposed::{Basis, MAX_BASIS_BYTES};
use crate::error::{Error, Result};
use crate::ride::{Evaluator, RunMetrics};
use crate::scenario::{Approach, Case};
use crate::vehicle::{Vehicle, VehicleKind};
use rayon::prelude::*;

/// The most points one sweep axis may have.
pub const MAX_AXIS_POINTS: usize = 10_000_000;
/// The most cases one sweep may have (at ~50 µs a case, about a week of one core).
pub const MAX_SWEEP_CASES: usize = 10_000_000_000;

/// Parses a sweep axis: `START:STOP:COUNT` or a list `a,b,c` (at most
/// [`MAX_AXIS_POINTS`] points).
pub fn parse_axis(what: &str, s: &str) -> Result<Vec<f64>> {
    parse_axis_in(what, s, None)
}

/// [`parse_axis`] whose values may carry units of `kind` (`40mph:75mph:8`,
/// `10ft,20ft`), converted to SI; a plain number is in the axis's own unit,
/// `plain_to_si` times it in SI (1/3.6 for km/h).
pub fn parse_axis_with_units(
    what: &str,
    s: &str,
    kind: crate::units::Kind,
    plain_to_si: f64,
) -> Result<Vec<f64>> {
    parse_axis_in(what, s, Some((kind, plain_to_si)))
}

fn parse_axis_in(
    what: &str,
    s: &str,
    units: Option<(crate::units::Kind, f64)>,
) -> Result<Vec<f64>> {
    let num = |v: &str| -> Result<f64> {
        let x: f64 = match (v.trim().parse::<f64>(), units) {
            (Ok(x), None) => x,
            (Ok(x), Some((_, plain))) => x * plain,
            (Err(_), Some((kind, _))) => crate::units::parse(what, v, kind)?,
            (Err(_), None) => {
                return Err(Error::invalid(what, format!("'{v}' is not a number")));
            }
        };
        if !x.is_finite() {
            return Err(Error::invalid(what, format!("{x} is not finite")));
        }
        Ok(x)
    };
    let parts: Vec<&str> = s.split(':').collect();
    match parts.len() {
        1 => s.split(',').map(num).collect(),
        3 => {
            let (start, stop) = (num(parts[0])?, num(parts[1])?);
            let count: usize = parts[2].trim().parse().map_err(|_| {
                Error::invalid(
                    what,
                    format!("COUNT '{}' must be a whole number ≥ 1", parts[2]),
                )
            })?;
            if count == 0 {
                return Err(Error::invalid(what, "COUNT must be at least 1"));
            }
            if count > MAX_AXIS_POINTS {
                return Err(Error::invalid(
                    what,
                    format!("COUNT {count} is over the limit of {MAX_AXIS_POINTS} points an axis"),
                ));
            }
            if stop < start {
                return Err(Error::invalid(
                    what,
                    format!("STOP {stop} is less than START {start}"),
                ));
            }
            if count == 1 {
                if stop != start {
                    return Err(Error::invalid(what, "COUNT 1 needs START = STOP"));
                }
                return Ok(vec![start]);
            }
            Ok((0..count)
                .map(|i| start + (stop - start) * i as f64 / (count - 1) as f64)
                .collect())
        }
        _ => Err(Error::invalid(
            what,
            format!("expected START:STOP:COUNT or a list a,b,c; got '{s}'"),
        )),
    }
}

/// The grid of a sweep; an empty axis keeps the base case's value.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Grid {
    /// Vehicles (outermost loop).
    pub vehicles: Vec<VehicleKind>,
    /// Slab lengths, m.
    pub slab_lengths_m: Vec<f64>,
    /// Step heights, m (Case I, simulation sweeps).
    pub steps_m: Vec<f64>,
    /// Slab slopes (Case II, simulation sweeps).
    pub slab_slopes: Vec<f64>,
    /// Speeds, m/s (innermost loop).
    pub speeds_m_s: Vec<f64>,
}

/// One grid point.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPoint {
    /// Row number in grid order.
    pub index: usize,
    /// The resolved case.
    pub case: Case,
}

impl Grid {
    /// Checks the grid over `base` and plans it: points are made on demand,
    /// in order vehicle → slab length → step/slope → speed (speed fastest),
    /// so a sweep of millions of cases holds only the block in progress.
    pub fn plan(&self, base: &Case) -> Result<GridPlan> {
        let or = |v: &Vec<f64>, d: f64| if v.is_empty() { vec![d] } else { v.clone() };
        let vehicles = if self.vehicles.is_empty() {
            vec![base.vehicle.clone()]
        } else if base.preset().is_none() {
            return Err(Error::invalid(
                "vehicles",
                format!(
                    "lists the paper truck's models; {} is a described vehicle and is swept alone (drop `vehicles`)",
                    base.vehicle_name()
                ),
            ));
        } else {
            let params = base.preset_params();
            self.vehicles
                .iter()
                .map(|&kind| Vehicle::preset(kind, &params))
                .collect::<Result<Vec<_>>>()?
        };
        let keep_approach = matches!(base.approach, Approach::Profile(..));
        let (is_slab, slope0, len0, step0) = match base.approach {
            Approach::Step { step_m } => (false, 0.0, 0.0, step_m),
            Approach::Slab { slope, length_m } => (true, slope, length_m, 0.0),
            Approach::Profile(..) => (false, 0.0, 0.0, 0.0),
        };
        if keep_approach {
            // A measured or surveyed road: only vehicles and speeds vary.
            for (axis, key) in [
                (&self.steps_m, "steps"),
                (&self.slab_slopes, "slab_slopes"),
                (&self.slab_lengths_m, "slab_lengths"),
            ] {
                if !axis.is_empty() {
                    return Err(Error::invalid(
                        key,
                        "a sweep over a `profile` varies only `speeds` and `vehicles`",
                    ));
                }
            }
        }
        if is_slab && !self.steps_m.is_empty() {
            return Err(Error::invalid(
                "steps",
                "a slab sweep varies `slab_slopes`, not `steps`",
            ));
        }
        if !is_slab && (!self.slab_slopes.is_empty() || !self.slab_lengths_m.is_empty()) {
            let key = if self.slab_slopes.is_empty() {
                "slab_lengths"
            } else {
                "slab_slopes"
            };
            return Err(Error::invalid(
                key,
                "a step sweep has no slab: give `approach` slab to vary slab slopes or lengths",
            ));
        }
        for &v in &self.speeds_m_s {
            crate::error::positive("speeds", v)?;
        }
        for &l in &self.slab_lengths_m {
            crate::error::positive("slab_lengths", l)?;
        }
        let n = [
            vehicles.len(),
            self.slab_lengths_m.len().max(1),
            self.steps_m.len().max(self.slab_slopes.len()).max(1),
            self.speeds_m_s.len().max(1),
        ]
        .iter()
        .try_fold(1usize, |a, &b| a.checked_mul(b))
        .filter(|&n| n <= MAX_SWEEP_CASES);
        if n.is_none() {
            return Err(Error::invalid(
                "speeds",
                format!(
                    "the grid has more than {MAX_SWEEP_CASES} cases; use fewer points per axis"
                ),
            ));
        }
        Ok(GridPlan {
            base: base.clone(),
            vehicles,
            lengths_m: or(&self.slab_lengths_m, len0),
            amounts: if is_slab {
                or(&self.slab_slopes, slope0)
            } else {
                or(&self.steps_m, step0)
            },
            speeds_m_s: or(&self.speeds_m_s, base.speed_m_s),
            is_slab,
            keep_approach,
        })
    }

    /// Every point of the grid, in grid order (for small grids; sweeps use
    /// [`GridPlan::point`] block by block).
    pub fn points(&self, base: &Case) -> Result<Vec<GridPoint>> {
        let plan = self.plan(base)?;
        Ok((0..plan.len()).map(|i| plan.point(i)).collect())
    }
}

/// A checked grid whose points are made on demand.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPlan {
    base: Case,
    vehicles: Vec<Vehicle>,
    lengths_m: Vec<f64>,
    amounts: Vec<f64>,
    speeds_m_s: Vec<f64>,
    is_slab: bool,
    /// A profile: the base approach at every point.
    keep_approach: bool,
}

impl GridPlan {
    /// The number of points.
    pub fn len(&self) -> usize {
        self.vehicles.len() * self.lengths_m.len() * self.amounts.len() * self.speeds_m_s.len()
    }

    /// Whether the grid has no point.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether rows that differ only in the step or slope may be superposed
    /// ([`super::superposed`]): a step or slab sweep with more than two
    /// amounts (two runs make every row) on a road affine in the amount
    /// ([`super::allowable::affine_in_amount`]).
    pub fn superposable(&self) -> bool {
        // Every point shares the base's envelope and kind of approach.
        !self.keep_approach
            && self.amounts.len() > 2
            && super::allowable::affine_in_amount(&self.base)
    }

    /// The grid indices of point `index` but its step or slope: (vehicle,
    /// slab length, speed).
    pub fn rest_of(&self, index: usize) -> (usize, usize, usize) {
        let ns = self.speeds_m_s.len();
        let (speed, i) = (index % ns, index / ns);
        let i = i / self.amounts.len();
        let (length, vehicle) = (i % self.lengths_m.len(), i / self.lengths_m.len());
        (vehicle, length, speed)
    }

    /// The number of speeds.
    pub fn speeds(&self) -> usize {
        self.speeds_m_s.len()
    }

    /// Point `index` in grid order (speed fastest).
    pub fn point(&self, index: usize) -> GridPoint {
        let mut i = index;
        let speed = self.speeds_m_s[i % self.speeds_m_s.len()];
        i /= self.speeds_m_s.len();
        let amount = self.amounts[i % self.amounts.len()];
        i /= self.amounts.len();
        let length_m = self.lengths_m[i % self.lengths_m.len()];
        i /= self.lengths_m.len();
        let mut case = self.base.clone();
        case.vehicle = self.vehicles[i % self.vehicles.len()].clone();
        case.speed_m_s = speed;
        case.approach = if self.keep_approach {
            self.base.approach.clone()
        } else if self.is_slab {
            Approach::Slab {
                slope: amount,
                length_m,
            }
        } else {
            Approach::Step { step_m: amount }
        };
        GridPoint { index, case }
    }
}

/// The result of one grid point.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A simulation's metrics.
    Run(RunMetrics),
    /// An allowable search's answer.
    Allowable(Allowable),
    /// The search found no answer (the message says why).
    NoSolution(String),
}

/// CSV header of a sweep.
pub fn header(allowable: bool) -> Vec<&'static str> {
    let mut h = vec![
        "vehicle",
        "speed_m_s",
        "speed_kmh",
        "step_m",
        "slab_slope",
        "slab_length_m",
        "settlement_m",
    ];
    if allowable {
        h.extend([
            "allowable_step_m",
            "allowable_slope",
            "allowable_settlement_m",
            "governing",
            "mtvv_m_s2",
            "frequency_hz",
            "max_tire_force_n",
            "dynamic_load_factor",
            "lift_off",
            "airborne_time_s",
            "tire_contact",
            "simulations",
            "method",
            "note",
        ]);
    } else {
        h.extend([
            "mtvv_m_s2",
            "frequency_hz",
            "max_tire_force_n",
            "dynamic_load_factor",
            "peak_rider_acceleration_m_s2",
            "rms_m_s2",
            "vdv_m_s1_75",
            "crest_factor",
            "lift_off",
            "airborne_time_s",
            "comfort",
        ]);
    }
    h
}

/// The largest airborne time over tires, s.
fn longest_flight_s(m: &crate::ride::RunMetrics) -> f64 {
    m.airborne_time_s.iter().copied().fold(0.0, f64::max)
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x}")).unwrap_or_default()
}

/// The CSV row of a grid point.
pub fn row(p: &GridPoint, o: &Outcome) -> Vec<String> {
    let c = &p.case;
    let (step, slope, len, settle) = match c.approach {
        Approach::Step { step_m } => (Some(step_m), None, None, Some(step_m)),
        Approach::Slab { slope, length_m } => {
            (None, Some(slope), Some(length_m), Some(slope * length_m))
        }
        Approach::Profile(..) => (None, None, None, None),
    };
    let mut r = vec![
        c.vehicle_name().to_string(),
        format!("{}", c.speed_m_s),
        // km/h rounded to 1e-9 so that 30 km/h does not print as 30.000000000000004.
        format!("{}", (c.speed_m_s * 3.6 * 1e9).round() / 1e9),
    ];
    match o {
        Outcome::Run(m) => {
            r.extend([opt(step), opt(slope), opt(len), opt(settle)]);
            r.extend([
                format!("{}", m.mtvv_m_s2),
                format!("{}", m.frequency_hz),
                format!("{}", m.max_tire_force_n),
                format!("{}", dynamic_load_factor(m)),
                format!("{}", m.peak_rider_acceleration_m_s2),
                format!("{}", m.rms_m_s2),
                format!("{}", m.vdv_m_s1_75),
                format!("{}", m.crest_factor),
                format!("{}", m.lift_off),
                format!("{}", longest_flight_s(m)),
                m.comfort.clone(),
            ]);
        }
        Outcome::Allowable(a) => {
            // The unknown's own input column is blank: it is the answer.
            r.extend([String::new(), String::new(), opt(len), String::new()]);
            r.extend([
                opt(a.allowable_step_m),
                opt(a.allowable_slope),
                opt(a.allowable_settlement_m),
                a.governing.name().to_string(),
                format!("{}", a.metrics.mtvv_m_s2),
                format!("{}", a.metrics.frequency_hz),
                format!("{}", a.metrics.max_tire_force_n),
                format!("{}", dynamic_load_factor(&a.metrics)),
                format!("{}", a.metrics.lift_off),
                format!("{}", longest_flight_s(&a.metrics)),
                a.metrics.tire_contact.to_string(),
                format!("{}", a.simulations),
                a.method.to_string(),
                String::new(),
            ]);
        }
        Outcome::NoSolution(msg) => {
            r.extend([String::new(), String::new(), opt(len), String::new()]);
            r.extend(std::iter::repeat_n(String::new(), 13));
            r.push(msg.clone());
        }
    }
    r
}

/// What a sweep does at each grid point.
#[derive(Debug, Clone, PartialEq)]
pub enum Task {
    /// Report the metrics: superposed where the response is affine in the
    /// step or slope ([`super::superposed`]), simulated otherwise.
    Simulate,
    /// Report the metrics of a simulation of every point.
    SimulateEach,
    /// Solve for the allowable value under these criteria.
    Allowable(Criteria, SearchOptions),
}

impl Task {
    /// What a sweep of `base` does: solve each point for its allowable
    /// value under `criteria` (called only then; refused on a surveyed
    /// profile, which has no single unknown), simulate each point, or
    /// superpose where it can.
    pub fn new(
        base: &crate::scenario::Case,
        allowable: bool,
        simulate_each: bool,
        criteria: impl FnOnce() -> Result<Criteria>,
    ) -> Result<Task> {
        if allowable && matches!(base.approach, Approach::Profile(..)) {
            return Err(Error::invalid(
                "allowable",
                "an allowable search needs `approach` step or slab (a surveyed profile has no single unknown)",
            ));
        }
        Ok(if allowable {
            Task::Allowable(criteria()?, SearchOptions::default())
        } else if simulate_each {
            Task::SimulateEach
        } else {
            Task::Simulate
        })
    }
}

/// Evaluators of a sweep: one slot per worker thread (and one for a caller
/// outside the pool), each with an evaluator per vehicle.
/// Per worker, an evaluator for each of the sweep's vehicles (a preset's
/// model, or `None` for the one described vehicle a sweep may drive).
type Slot = std::sync::Mutex<Vec<(Option<VehicleKind>, Evaluator)>>;
type Slots = [Slot];

/// Runs `f` on the calling worker's evaluator of `case`'s vehicle (built on
/// first use; a rayon split is not a thread, so evaluators are kept per
/// thread for the whole sweep and each worker locks only its own slot).
fn on_evaluator<T>(
    slots: &Slots,
    threads: usize,
    case: &Case,
    f: impl FnOnce(&mut Evaluator) -> Result<T>,
) -> Result<T> {
    let slot = rayon::current_thread_index().map_or(threads, |i| i.min(threads));
    let mut evs = slots[slot].lock().unwrap_or_else(|e| e.into_inner());
    // Only the vehicle differs between grid points' models.
    let i = match evs.iter().position(|(k, _)| *k == case.preset()) {
        Some(i) => i,
        None => {
            evs.push((case.preset(), case.evaluator(false)?));
            evs.len() - 1
        }
    };
    f(&mut evs[i].1)
}

/// Runs the points of `plan` in parallel on `pool` (the global rayon pool without one),
/// handing outcomes to `sink` in grid order, `block` points at a time
/// (memory stays flat in the number of points). `progress` is called with
/// the number done. Returns the number of full simulations run.
pub fn run_sweep(
    plan: &GridPlan,
    task: &Task,
    pool: Option<&rayon::ThreadPool>,
    block: usize,
    mut sink: impl FnMut(&GridPoint, &Outcome) -> Result<()>,
    mut progress: impl FnMut(usize),
) -> Result<usize> {
    use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
    let simulations = AtomicUsize::new(0);
    // Evaluator slots (see `on_evaluator`).
    let threads = pool.map_or_else(rayon::current_num_threads, |p| p.current_num_threads());
    let slots: Vec<Slot> = (0..=threads)
        .map(|_| std::sync::Mutex::new(Vec::new()))
        .collect();
    // Superposed rows: the two kept runs of each (vehicle, length, speed),
    // made when a block first needs them, dropped when the sweep moves to
    // the next vehicle or slab length (grid order: speed fastest, then the
    // amount), so at most one run pair per speed is held.
    let mut superpose = *task == Task::Simulate && plan.superposable();
    let mut bases: std::collections::HashMap<(usize, usize, usize), Basis> =
        std::collections::HashMap::new();
    if superpose {
        // The first run pair tells what one costs in memory: too many speeds
        // to hold a pair each, and every point is simulated instead.
        let first = plan.point(0);
        let b = on_evaluator(&slots, threads, &first.case, |ev| {
            Basis::of(&first.case, ev)
        })?;
        simulations.fetch_add(b.simulations(), Relaxed);
        if b.bytes().saturating_mul(plan.speeds()) > MAX_BASIS_BYTES {
            superpose = false;
        } else {
            bases.insert(plan.rest_of(0), b);
        }
    }
    // Superposed blocks hold several amounts of every speed, and their rows
    // run grouped by (length, speed), so that a run pair is read from cache
    // for consecutive rows rather than from memory for each.
    let block = if superpose {
        block
            .max(1)
            .max(plan.speeds().saturating_mul(16).min(1 << 14))
    } else {
        block.max(1)
    };
    let mut done = 0;
    let mut chunk = Vec::with_capacity(block);
    while done < plan.len() {
        chunk.clear();
        chunk.extend((done..(done + block).min(plan.len())).map(|i| plan.point(i)));
        if superpose {
            let rest = |i: usize| plan.rest_of(i);
            let (v, l, _) = rest(done);
            bases.retain(|&(bv, bl, _), _| (bv, bl) == (v, l));
            let mut missing: Vec<usize> = Vec::new();
            let mut seen = std::collections::HashSet::new();
            for p in &chunk {
                let key = rest(p.index);
                if !bases.contains_key(&key) && seen.insert(key) {
                    missing.push(p.index);
                }
            }
            let made = || -> Vec<Result<Basis>> {
                missing
                    .par_iter()
                    .map(|&i| {
                        on_evaluator(&slots, threads, &chunk[i - done].case, |ev| {
                            let b = Basis::of(&chunk[i - done].case, ev)?;
                            simulations.fetch_add(b.simulations(), Relaxed);
                            Ok(b)
                        })
                    })
                    .collect()
            };
            let made = match pool {
                Some(p) => p.install(made),
                None => made(),
            };
            for (&i, b) in missing.iter().zip(made) {
                bases.insert(rest(i), b?);
            }
        }
        let mut order: Vec<usize> = (0..chunk.len()).collect();
        if superpose {
            order.sort_by_key(|&j| (plan.rest_of(chunk[j].index), j));
        }
        let solve = || -> Vec<(usize, Result<Outcome>)> {
            order
                .par_iter()
                .with_min_len(8)
                .map(|&j| {
                    let p = &chunk[j];
                    let c = &p.case;
                    let outcome = on_evaluator(&slots, threads, c, |ev| match task {
                        Task::Simulate if superpose => {
                            let (m, sims) = bases[&plan.rest_of(p.index)].metrics(c, ev)?;
                            simulations.fetch_add(sims, Relaxed);
                            Ok(Outcome::Run(m))
                        }
                        Task::Simulate | Task::SimulateEach => {
                            simulations.fetch_add(1, Relaxed);
                            Ok(Outcome::Run(ev.evaluate(&c.drive())?))
                        }
                        Task::Allowable(cr, opts) => match allowable(c, cr, ev, *opts) {
                            Ok(a) => {
                                simulations.fetch_add(a.simulations, Relaxed);
                                Ok(Outcome::Allowable(a))
                            }
                            Err(Error::NoSolution(m)) => Ok(Outcome::NoSolution(m)),
                            Err(e) => Err(e),
                        },
                    });
                    (j, outcome)
                })
                .collect()
        };
        let mut outcomes: Vec<Option<Result<Outcome>>> = (0..chunk.len()).map(|_| None).collect();
        for (j, o) in match pool {
            Some(p) => p.install(solve),
            None => solve(),
        } {
            outcomes[j] = Some(o);
        }
        for (p, o) in chunk.iter().zip(outcomes) {
            sink(p, &o.expect("every point ran")?)?;
        }
        done += chunk.len();
        progress(done);
    }
    Ok(simulations.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ten-million-point grid is planned without making its points, and
    /// any point comes out in grid order.
    #[test]
    fn large_grids_are_made_on_demand() {
        let base = crate::paper::case_one_step_rigid().resolve().unwrap();
        let grid = Grid {
            vehicles: vec![VehicleKind::FiveDof, VehicleKind::ThreeDof],
            speeds_m_s: (1..=1000).map(f64::from).collect(),
            steps_m: (1..=5000).map(|i| i as f64 * 1e-5).collect(),
            ..Default::default()
        };
        let plan = grid.plan(&base).unwrap();
        assert_eq!(plan.len(), 10_000_000);
        let p = plan.point(plan.len() - 1);
        assert_eq!(p.case.preset(), Some(VehicleKind::ThreeDof));
        assert_eq!(p.case.speed_m_s, 1000.0);
        assert_eq!(
            p.case.approach,
            Approach::Step {
                step_m: 5000.0 * 1e-5
            }
        );
        let q = plan.point(1001); // second step, second speed
        assert_eq!(
            (q.case.speed_m_s, q.case.approach.clone()),
            (2.0, Approach::Step { step_m: 2e-5 })
        );
    }

    #[test]
    fn axes() {
        assert_eq!(
            parse_axis("speeds", "10:30:3").unwrap(),
            vec![10.0, 20.0, 30.0]
        );
        assert_eq!(parse_axis("speeds", "5,7").unwrap(), vec![5.0, 7.0]);
        assert_eq!(parse_axis("speeds", "4:4:1").unwrap(), vec![4.0]);
        for bad in ["10:30:0", "30:10:3", "nan:3:2", "1:2", "1:2:x", "1:2:-1"] {
            let e = parse_axis("speeds", bad).unwrap_err().to_string();
            assert!(e.contains("speeds"), "{bad}: {e}");
        }
    }
}
