//! Unilateral tire contact against an independent integration of the
//! unilateral equations: an adaptive Dormand–Prince (5th order) integrator
//! with event location, written here from the second-order equations
//! `M q̈ + C_s q̇ + K_s q = Σ a_i (F_i − P_i)`, `F_i = max(0, F_lin,i)` — not
//! the solver's state space, modal form or exponentials.

mod common;

use bridgebump::comfort::{Averaging, MetricsAccumulator, Weighting};
use bridgebump::profile::{Direction, Profile};
use bridgebump::ride::{ComfortOptions, Evaluator};
use bridgebump::solver::{
    Drive, Model, Observer, Roadway, Sample, StepImpulse, TireContact, forced_response, simulate,
};
use bridgebump::vehicle::{Contact, Multibody, VehicleKind, VehicleParams};
use nalgebra::{DMatrix, DVector};

/// The crossing as the solver reports it: per sample the total tire forces,
/// the rider acceleration and the Wk-weighted one; the contact events.
#[derive(Default)]
struct Trace {
    forces: Vec<Vec<f64>>,
    rider: Vec<f64>,
    weighted: Vec<f64>,
    events: Vec<(f64, usize, bool)>,
    margin: Vec<f64>,
    p_n: Vec<f64>,
}

impl Observer for Trace {
    fn sample(&mut self, s: &Sample<'_>) {
        let nt = self.p_n.len();
        self.rider.push(s.out[0]);
        self.forces
            .push((0..nt).map(|i| self.p_n[i] + s.out[1 + i]).collect());
        if let Some(w) = s.out.get(1 + nt) {
            self.weighted.push(*w);
        }
    }
    fn contact(&mut self, t_s: f64, tire: usize, airborne: bool) {
        self.events.push((t_s, tire, airborne));
    }
    fn contact_margin(&mut self, f: &[f64]) {
        self.margin = f.to_vec();
    }
}

fn truck(kind: VehicleKind) -> Multibody {
    Multibody::preset(kind, &VehicleParams::paper_truck())
}

fn drive(profile: &Profile, lead_m: f64, duration_s: f64, contact: TireContact) -> Drive {
    common::drive(
        profile,
        Direction::Down,
        33.33,
        lead_m,
        Some(duration_s),
        contact,
    )
}

fn solver_trace(mb: &Multibody, d: &Drive, dt: f64) -> Trace {
    let model = Model::with_rider_filters(
        mb.clone(),
        Roadway::default(),
        dt,
        vec![Weighting::Wk.rider_filter()],
    )
    .unwrap();
    let mut tr = Trace {
        p_n: model.static_loads_n(),
        ..Default::default()
    };
    simulate(&model, d, &mut tr).unwrap();
    tr
}

/// The unilateral equations of a rigid-road crossing of a profile of level
/// pieces with jumps, integrated with Dormand–Prince 5(4) and the Wk filter
/// `ẋf = Af xf + bf a_rider` carried along.
struct Reference {
    m: DVector<f64>,
    cs: DMatrix<f64>,
    ks: DMatrix<f64>,
    axle: Vec<usize>,
    kt: Vec<f64>,
    ct: Vec<f64>,
    p: Vec<f64>,
    rider: usize,
    af: DMatrix<f64>,
    bf: DVector<f64>,
    cf: DVector<f64>,
    df: f64,
}

impl Reference {
    fn new(mb: &Multibody) -> Reference {
        let nt = mb.tires.len();
        let so = mb.assemble(&vec![Contact::Rigid; nt]);
        let names = mb.dof_names();
        let axle: Vec<usize> = mb
            .tires
            .iter()
            .map(|t| {
                names
                    .iter()
                    .position(|n| *n == mb.bodies[t.axle.body].bounce)
                    .unwrap()
            })
            .collect();
        let (mut cs, mut ks) = (so.c.clone(), so.k.clone());
        for (i, t) in mb.tires.iter().enumerate() {
            ks[(axle[i], axle[i])] -= t.k_n_m;
            cs[(axle[i], axle[i])] -= t.c_n_s_m;
        }
        let rider = names
            .iter()
            .position(|n| *n == mb.bodies[mb.rider.body].bounce)
            .unwrap();
        let f = Weighting::Wk.rider_filter();
        Reference {
            m: so.mass.clone(),
            cs,
            ks,
            axle,
            kt: mb.tires.iter().map(|t| t.k_n_m).collect(),
            ct: mb.tires.iter().map(|t| t.c_n_s_m).collect(),
            p: mb.tires.iter().map(|t| t.static_load_n).collect(),
            rider,
            af: f.af.clone(),
            bf: f.bf.column(0).into_owned(),
            cf: f.cf.row(0).transpose(),
            df: f.df,
        }
    }

    fn n(&self) -> usize {
        self.m.len()
    }

    fn f_lin(&self, y: &DVector<f64>, xi: &[f64], i: usize) -> f64 {
        self.f_lin_moving(y, xi, &[], i)
    }

    /// `F_lin,i = P_i + k_t(ξ_i − q_a) + c_t(ξ̇_i − q̇_a)`; `xid` empty on a
    /// level road.
    fn f_lin_moving(&self, y: &DVector<f64>, xi: &[f64], xid: &[f64], i: usize) -> f64 {
        let n = self.n();
        let a = self.axle[i];
        let road_rate = xid.get(i).copied().unwrap_or(0.0);
        self.p[i] + self.kt[i] * (xi[i] - y[a]) + self.ct[i] * (road_rate - y[n + a])
    }

    /// q̇ and q̈ of the vehicle alone under linear contact on a moving road.
    fn linear_rhs(&self, y: &DVector<f64>, xi: &[f64], xid: &[f64]) -> DVector<f64> {
        let n = self.n();
        let mut f = -(&self.ks * y.rows(0, n)) - &self.cs * y.rows(n, n);
        for i in 0..self.p.len() {
            f[self.axle[i]] += self.f_lin_moving(y, xi, xid, i) - self.p[i];
        }
        let mut d = DVector::zeros(2 * n);
        d.rows_mut(0, n).copy_from(&y.rows(n, n));
        d.rows_mut(n, n).copy_from(&f.component_div(&self.m));
        d
    }

    /// Linear contact over a road given in closed form, `road(i, t) = (ξ_i,
    /// ξ̇_i)`, by classical RK4 at steps of at most `h_s` cut at every
    /// instant of `splits_s` (where the road's slope jumps), from rest at
    /// height `z0` on a level road. Returns the tire forces `F_lin` at each
    /// sample `k·dt`, per tire the first instant its force reaches zero
    /// (linear between the substeps: within `h_s²·|F̈/Ḟ|` of it), and its
    /// least and largest force over the substeps.
    fn linear_crossing(
        &self,
        mb: &Multibody,
        road: &dyn Fn(usize, f64) -> (f64, f64),
        z0: f64,
        (n_samples, dt, h_s): (usize, f64, f64),
        splits_s: &[f64],
    ) -> LinearCrossing {
        let (n, nt) = (self.n(), self.p.len());
        let names = mb.dof_names();
        let mut y = DVector::zeros(2 * n);
        for b in &mb.bodies {
            y[names.iter().position(|d| *d == b.bounce).unwrap()] = z0;
        }
        let roads = |t: f64| -> (Vec<f64>, Vec<f64>) { (0..nt).map(|i| road(i, t)).unzip() };
        let rhs = |t: f64, y: &DVector<f64>| {
            let (xi, xid) = roads(t);
            self.linear_rhs(y, &xi, &xid)
        };
        let forces_at = |t: f64, y: &DVector<f64>| -> Vec<f64> {
            let (xi, xid) = roads(t);
            (0..nt)
                .map(|i| self.f_lin_moving(y, &xi, &xid, i))
                .collect()
        };
        let mut forces = vec![forces_at(0.0, &y)];
        let mut first_zero: Vec<Option<f64>> = vec![None; nt];
        let mut extremes: Vec<(f64, f64)> = forces[0].iter().map(|&f| (f, f)).collect();
        let mut t = 0.0;
        for k in 1..=n_samples {
            let t_end = k as f64 * dt;
            while t < t_end {
                let cut = splits_s.iter().copied().find(|&s| s > t && s < t_end);
                let stop = cut.unwrap_or(t_end).min(t + h_s);
                let h = stop - t;
                let k1 = rhs(t, &y);
                let k2 = rhs(t + 0.5 * h, &(&y + &k1 * (0.5 * h)));
                let k3 = rhs(t + 0.5 * h, &(&y + &k2 * (0.5 * h)));
                let k4 = rhs(stop, &(&y + &k3 * h));
                let y1 = &y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
                // The forces just after t and just before `stop`: the
                // road's slope may jump at either (a wheel meeting a point).
                let (f0, f1) = (forces_at(t + 1e-12, &y), forces_at(stop - 1e-12, &y1));
                for i in 0..nt {
                    if first_zero[i].is_none() && f0[i] > 0.0 && f1[i] <= 0.0 {
                        first_zero[i] = Some(t + h * f0[i] / (f0[i] - f1[i]));
                    }
                    let (lo, hi) = (f0[i].min(f1[i]), f0[i].max(f1[i]));
                    extremes[i] = (extremes[i].0.min(lo), extremes[i].1.max(hi));
                }
                (y, t) = (y1, stop);
            }
            t = t_end;
            forces.push(forces_at(t, &y));
        }
        LinearCrossing {
            forces,
            first_zero,
            extremes,
        }
    }

    /// q̈ and the rider acceleration.
    fn accel(&self, y: &DVector<f64>, xi: &[f64], contact: &[bool]) -> DVector<f64> {
        let n = self.n();
        let q = y.rows(0, n);
        let v = y.rows(n, n);
        let mut f = -(&self.ks * q) - &self.cs * v;
        for i in 0..self.p.len() {
            let fi = if contact[i] {
                self.f_lin(y, xi, i)
            } else {
                0.0
            };
            f[self.axle[i]] += fi - self.p[i];
        }
        f.component_div(&self.m)
    }

    fn rhs(&self, y: &DVector<f64>, xi: &[f64], contact: &[bool]) -> DVector<f64> {
        let n = self.n();
        let acc = self.accel(y, xi, contact);
        let nf = self.af.nrows();
        let xf = y.rows(2 * n, nf);
        let dxf = &self.af * xf + &self.bf * acc[self.rider];
        let mut d = DVector::zeros(y.len());
        d.rows_mut(0, n).copy_from(&y.rows(n, n));
        d.rows_mut(n, n).copy_from(&acc);
        d.rows_mut(2 * n, nf).copy_from(&dxf);
        d
    }

    /// One Dormand–Prince step: the 5th-order solution and the error estimate.
    fn dp_step(
        &self,
        y: &DVector<f64>,
        h: f64,
        xi: &[f64],
        contact: &[bool],
    ) -> (DVector<f64>, f64) {
        const A: [[f64; 6]; 6] = [
            [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
            [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
            [
                19372.0 / 6561.0,
                -25360.0 / 2187.0,
                64448.0 / 6561.0,
                -212.0 / 729.0,
                0.0,
                0.0,
            ],
            [
                9017.0 / 3168.0,
                -355.0 / 33.0,
                46732.0 / 5247.0,
                49.0 / 176.0,
                -5103.0 / 18656.0,
                0.0,
            ],
            [
                35.0 / 384.0,
                0.0,
                500.0 / 1113.0,
                125.0 / 192.0,
                -2187.0 / 6784.0,
                11.0 / 84.0,
            ],
        ];
        const E: [f64; 7] = [
            71.0 / 57600.0,
            0.0,
            -71.0 / 16695.0,
            71.0 / 1920.0,
            -17253.0 / 339200.0,
            22.0 / 525.0,
            -1.0 / 40.0,
        ];
        let mut k: Vec<DVector<f64>> = vec![self.rhs(y, xi, contact)];
        for a in A.iter() {
            let mut yy = y.clone();
            for (j, kj) in k.iter().enumerate() {
                if a[j] != 0.0 {
                    yy += kj * (h * a[j]);
                }
            }
            k.push(self.rhs(&yy, xi, contact));
        }
        // The 6th stage combination is the 5th-order solution (FSAL).
        let mut y5 = y.clone();
        for (j, kj) in k.iter().take(6).enumerate() {
            y5 += kj * (h * A[5][j]);
        }
        let mut err = DVector::zeros(y.len());
        for (j, kj) in k.iter().enumerate() {
            err += kj * (h * E[j]);
        }
        let norm = err
            .iter()
            .zip(y5.iter())
            .map(|(e, v)| (e / (1e-14 + 1e-12 * v.abs())).abs())
            .fold(0.0, f64::max);
        (y5, norm)
    }

    /// Integrates a crossing: level road at `heights[j]` between the jumps
    /// at `jumps_x[j]` (wheel i crosses x at (lead + behind_i + x)/v).
    /// Returns per sample (forces, rider, weighted) and the contact events.
    #[allow(clippy::type_complexity)]
    fn crossing(
        &self,
        mb: &Multibody,
        heights: &[f64],
        jumps_x: &[f64],
        lead_m: f64,
        duration_s: f64,
        dt: f64,
    ) -> (Vec<Vec<f64>>, Vec<f64>, Vec<f64>, Vec<(f64, usize, bool)>) {
        let v = 33.33;
        let n = self.n();
        let nt = self.p.len();
        let nf = self.af.nrows();
        let road = |i: usize, t: f64| {
            let s = -lead_m + v * t - mb.tires[i].behind_front_m;
            heights[jumps_x.partition_point(|&x| x <= s)]
        };
        // Jump instants of every wheel, in time order.
        let mut jumps: Vec<(f64, usize)> = Vec::new();
        for i in 0..nt {
            for &x in jumps_x {
                jumps.push(((lead_m + mb.tires[i].behind_front_m + x) / v, i));
            }
        }
        jumps.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Static equilibrium on the first level: every bounce DOF at its height.
        let mut y = DVector::zeros(2 * n + nf);
        let names = mb.dof_names();
        for b in &mb.bodies {
            let idx = names.iter().position(|d| *d == b.bounce).unwrap();
            y[idx] = heights[0];
        }
        let mut contact = vec![true; nt];
        let mut xi: Vec<f64> = (0..nt).map(|i| road(i, 0.0)).collect();
        let mut events = Vec::new();
        let (mut forces, mut rider, mut weighted) = (Vec::new(), Vec::new(), Vec::new());
        let record = |y: &DVector<f64>,
                      xi: &[f64],
                      contact: &[bool],
                      forces: &mut Vec<Vec<f64>>,
                      rider: &mut Vec<f64>,
                      weighted: &mut Vec<f64>| {
            let acc = self.accel(y, xi, contact);
            let a = acc[self.rider];
            forces.push(
                (0..nt)
                    .map(|i| {
                        if contact[i] {
                            self.f_lin(y, xi, i)
                        } else {
                            0.0
                        }
                    })
                    .collect(),
            );
            rider.push(a);
            weighted.push(self.cf.dot(&y.rows(2 * n, nf)) + self.df * a);
        };
        record(&y, &xi, &contact, &mut forces, &mut rider, &mut weighted);
        let n_samples = (duration_s / dt).round() as usize;
        let mut t = 0.0;
        let mut h: f64 = 1e-5;
        let mut next_jump = 0;
        for k in 1..=n_samples {
            let t_sample = k as f64 * dt;
            while t < t_sample - 1e-15 {
                let stop = if next_jump < jumps.len() && jumps[next_jump].0 < t_sample {
                    jumps[next_jump].0
                } else {
                    t_sample
                };
                let hh = h.min(stop - t).min(1e-4);
                let (y1, err) = self.dp_step(&y, hh, &xi, &contact);
                if err > 1.0 {
                    h = hh * (0.9 * err.powf(-0.2)).max(0.2);
                    continue;
                }
                // An event inside the step: bisect on the step length.
                let crossed = |y1: &DVector<f64>, contact: &[bool]| {
                    (0..nt).find(|&i| {
                        let f = self.f_lin(y1, &xi, i);
                        if contact[i] { f < 0.0 } else { f > 0.0 }
                    })
                };
                if let Some(i) = crossed(&y1, &contact) {
                    let (mut lo, mut hi) = (0.0, hh);
                    for _ in 0..80 {
                        let mid = 0.5 * (lo + hi);
                        let (ym, _) = self.dp_step(&y, mid, &xi, &contact);
                        if crossed(&ym, &contact) == Some(i) {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    let (ye, _) = self.dp_step(&y, hi, &xi, &contact);
                    y = ye;
                    t += hi;
                    contact[i] = !contact[i];
                    events.push((t, i, !contact[i]));
                    continue;
                }
                y = y1;
                t += hh;
                h = hh * (0.9 * err.max(1e-10).powf(-0.2)).min(5.0);
                if next_jump < jumps.len() && (t - jumps[next_jump].0).abs() < 1e-15 {
                    t = jumps[next_jump].0;
                    // Unilateral at a jump: the road falls away (no pull, no
                    // impulse on a drop); a force negative just after → airborne.
                    while next_jump < jumps.len() && jumps[next_jump].0 == t {
                        let i = jumps[next_jump].1;
                        xi[i] = road(i, t + 1e-12);
                        if contact[i] && self.f_lin(&y, &xi, i) < 0.0 {
                            contact[i] = false;
                            events.push((t, i, true));
                        }
                        next_jump += 1;
                    }
                }
            }
            t = t_sample;
            record(&y, &xi, &contact, &mut forces, &mut rider, &mut weighted);
        }
        (forces, rider, weighted, events)
    }
}

/// [`Reference::linear_crossing`]'s answer: per sample the tire forces, N;
/// per tire the first instant its force reaches zero, s, and its least and
/// largest force, N.
struct LinearCrossing {
    forces: Vec<Vec<f64>>,
    first_zero: Vec<Option<f64>>,
    extremes: Vec<(f64, f64)>,
}

fn mtvv(weighted: &[f64], dt: f64) -> f64 {
    let mut acc = MetricsAccumulator::new(Averaging::Linear, 1.0, dt);
    for &w in weighted {
        acc.push(w);
    }
    acc.metrics().mtvv_m_s2
}

fn max_abs(x: impl Iterator<Item = f64>) -> f64 {
    x.fold(0.0, |m, v| m.max(v.abs()))
}

/// Compares the solver with the reference on one crossing; returns the
/// number of contact events.
fn compare(kind: VehicleKind, heights: &[f64], jumps_x: &[f64], lead_m: f64) -> usize {
    let dt = 1e-3;
    let duration = 3.0;
    let mb = truck(kind);
    // Jumps only (the first breakpoint is the first jump, as the lead-in counts from it).
    let mut pts = Vec::new();
    for (j, &x) in jumps_x.iter().enumerate() {
        pts.push((x, heights[j]));
        pts.push((x, heights[j + 1]));
    }
    pts.push((jumps_x[jumps_x.len() - 1] + 200.0, heights[jumps_x.len()]));
    let mut profile = Profile::from_points(&pts, "test").unwrap();
    profile.pavement_from_x_m = None;
    let tr = solver_trace(
        &mb,
        &drive(&profile, lead_m, duration, TireContact::Unilateral),
        dt,
    );
    let rf = Reference::new(&mb);
    let (forces, rider, weighted, events) =
        rf.crossing(&mb, heights, jumps_x, lead_m, duration, dt);
    assert_eq!(tr.rider.len(), rider.len());
    let nt = mb.tires.len();
    for i in 0..nt {
        let peak = max_abs(forces.iter().map(|f| f[i]));
        let worst = max_abs(tr.forces.iter().zip(&forces).map(|(a, b)| a[i] - b[i]));
        eprintln!(
            "{kind:?} tire {i}: force off by {:.2e} of the peak",
            worst / peak
        );
        assert!(
            worst <= 1e-4 * peak,
            "{kind:?} tire {i}: force off by {worst} N of {peak} N"
        );
    }
    let peak = max_abs(rider.iter().copied());
    let worst = max_abs(tr.rider.iter().zip(&rider).map(|(a, b)| a - b));
    assert!(worst <= 1e-4 * peak, "{kind:?} rider: {worst} of {peak}");
    eprintln!("{kind:?} rider: off by {:.2e} of the peak", worst / peak);
    let (m_ref, m_sol) = (mtvv(&weighted, dt), mtvv(&tr.weighted, dt));
    eprintln!("{kind:?} MTVV {m_sol} vs {m_ref}; events {:?}", tr.events);
    let dmax = tr
        .events
        .iter()
        .zip(&events)
        .map(|(a, b)| (a.0 - b.0).abs())
        .fold(0.0, f64::max);
    eprintln!("{kind:?} event times within {dmax:.1e} s");
    assert!(
        (m_sol / m_ref - 1.0).abs() <= 1e-4,
        "{kind:?} MTVV {m_sol} vs {m_ref}"
    );
    assert_eq!(
        tr.events.len(),
        events.len(),
        "{kind:?}: events {:?} vs {events:?}",
        tr.events
    );
    for (a, b) in tr.events.iter().zip(&events) {
        assert_eq!((a.1, a.2), (b.1, b.2), "{:?} vs {:?}", tr.events, events);
        assert!((a.0 - b.0).abs() < 1e-6, "event at {} vs {}", a.0, b.0);
    }
    // The margin is the smallest F_lin: negative once a wheel was airborne.
    for i in 0..nt {
        let airborne = events.iter().any(|e| e.1 == i);
        assert_eq!(
            tr.margin[i] < 0.0,
            airborne,
            "tire {i}: margin {}",
            tr.margin[i]
        );
    }
    events.len()
}

/// The case: a 50 mm step down at 33.33 m/s. The five-dof truck's
/// rear tire (P = 53.7 kN, k = 1.9 MN/m: any drop above 28 mm) leaves the
/// road at the joint and lands again.
#[test]
fn five_dof_step_down_50mm_matches_the_reference() {
    let n = compare(VehicleKind::FiveDof, &[0.05, 0.0], &[0.0], 0.5);
    assert!(n >= 2, "the rear wheel hops");
}

/// The three-dof truck on the same drop (front tire: P = 38.3 kN on
/// k = 0.48 MN/m, 80 mm of static deflection: it stays on the road)...
#[test]
fn three_dof_step_down_50mm_matches_the_reference() {
    compare(VehicleKind::ThreeDof, &[0.05, 0.0], &[0.0], 0.5);
}

/// ...and on a 120 mm drop, where the whole quarter vehicle flies.
#[test]
fn three_dof_step_down_120mm_matches_the_reference() {
    let n = compare(VehicleKind::ThreeDof, &[0.12, 0.0], &[0.0], 0.5);
    assert!(n >= 2);
}

/// Simultaneous events: drops at x = 0 and x = L, so that the front wheel
/// meets the second as the rear meets the first — two jumps (and take-offs)
/// at one instant.
#[test]
fn simultaneous_jumps_match_the_reference() {
    let l = VehicleParams::paper_truck().wheelbase_m();
    let n = compare(VehicleKind::FiveDof, &[0.18, 0.12, 0.0], &[0.0, l], 0.5);
    assert!(n >= 3, "{n}");
}

/// Free flight: while the three-dof vehicle is airborne the only external
/// force deviation is −P on the axle, so its momentum Σ m·q̇ falls at
/// exactly P per second (here from the solver's dense record).
#[test]
fn airborne_momentum_falls_at_the_weight() {
    let mb = truck(VehicleKind::ThreeDof);
    let model = Model::new(mb.clone(), Roadway::default(), 1e-3).unwrap();
    let d = drive(&Profile::step(0.12, 0.0), 0.5, 1.5, TireContact::Unilateral);
    let r = forced_response(&model, &d).unwrap();
    let mut tr = Trace {
        p_n: model.static_loads_n(),
        ..Default::default()
    };
    simulate(&model, &d, &mut tr).unwrap();
    let (t_off, t_land) = (tr.events[0].0, tr.events[1].0);
    assert!(tr.events[0].2 && !tr.events[1].2);
    let masses: Vec<f64> = mb.bodies.iter().map(|b| b.mass_kg).collect();
    let p = model.static_loads_n()[0];
    let momentum = |k: usize| -> f64 {
        mb.bodies
            .iter()
            .zip(&masses)
            .map(|(b, m)| m * r.get(&format!("{}_vel_m_s", b.bounce)).unwrap()[k])
            .sum()
    };
    let k0 = (t_off / 1e-3).ceil() as usize;
    let k1 = (t_land / 1e-3).floor() as usize;
    assert!(
        k1 > k0 + 10,
        "a flight of several samples: {t_off} to {t_land}"
    );
    let p0 = momentum(k0);
    for k in k0..=k1 {
        let want = p0 - p * (k - k0) as f64 * 1e-3;
        assert!(
            (momentum(k) - want).abs() <= 1e-9 * p,
            "sample {k}: {} vs {want}",
            momentum(k)
        );
    }
    // The tire force is zero while airborne.
    let f = r.get("tire_force_front_n").unwrap();
    assert!(f[k0..=k1].iter().all(|&v| v == 0.0));
}

/// Without a downward jump and without a take-off (a slab settlement),
/// unilateral contact is the linear model to 1e-12; at a drop that does not
/// lift a wheel it is the linear model with the impulse neglected there.
#[test]
fn unilateral_is_linear_while_the_wheels_stay_down() {
    let mb = truck(VehicleKind::FiveDof);
    let dt = 1e-3;
    let same = |a: &Trace, b: &Trace| {
        let peak = max_abs(b.rider.iter().copied());
        let worst = max_abs(a.rider.iter().zip(&b.rider).map(|(x, y)| x - y));
        assert!(worst <= 1e-12 * peak, "rider {worst} of {peak}");
        for (fa, fb) in a.forces.iter().zip(&b.forces) {
            for (x, y) in fa.iter().zip(fb) {
                assert!((x - y).abs() <= 1e-12 * y.abs().max(1e4), "{x} vs {y}");
            }
        }
    };
    let slab = Profile::slab(0.005, 10.0, 0.0);
    let lin = solver_trace(&mb, &drive(&slab, 0.0, 4.0, TireContact::Linear), dt);
    let uni = solver_trace(&mb, &drive(&slab, 0.0, 4.0, TireContact::Unilateral), dt);
    assert!(uni.events.is_empty());
    same(&uni, &lin);
    let step = Profile::step(0.01, 0.0);
    let mut d = drive(&step, 0.3, 4.0, TireContact::Linear);
    d.step_impulse = StepImpulse::Neglect;
    let lin = solver_trace(&mb, &d, dt);
    let uni = solver_trace(&mb, &drive(&step, 0.3, 4.0, TireContact::Unilateral), dt);
    assert!(uni.events.is_empty());
    same(&uni, &lin);
    // Driving up the same step the impulse is the linear model's.
    let mut d = drive(&step, 0.3, 4.0, TireContact::Linear);
    d.travel = step.travel(Direction::Up);
    let lin = solver_trace(&mb, &d, dt);
    d.tire_contact = TireContact::Unilateral;
    let uni = solver_trace(&mb, &d, dt);
    same(&uni, &lin);
}

/// A grazing touch: the quarter vehicle at rest drops u = P/k, so that the
/// force just after the drop is zero and then grows (the axle accelerates
/// down onto the tire): no take-off. Just above, a take-off at the joint
/// and a landing at once after it; the response is continuous across.
#[test]
fn a_grazing_drop_is_a_touch() {
    let mb = truck(VehicleKind::QuarterCar);
    let p = mb.tires[0].static_load_n;
    let u0 = p / mb.tires[0].k_n_m;
    let run = |u: f64| {
        let d = drive(&Profile::step(u, 0.0), 0.5, 2.0, TireContact::Unilateral);
        solver_trace(&mb, &d, 1e-3)
    };
    let below = run(u0 * (1.0 - 1e-9));
    assert!(below.events.is_empty(), "{:?}", below.events);
    let at = run(u0);
    assert!(at.events.len() <= 2, "{:?}", at.events);
    let above = run(u0 * (1.0 + 1e-6));
    assert_eq!(above.events.len(), 2, "{:?}", above.events);
    let flight = above.events[1].0 - above.events[0].0;
    assert!(flight > 0.0 && flight < 1e-3, "{flight}");
    let peak = max_abs(below.rider.iter().copied());
    let worst = max_abs(below.rider.iter().zip(&above.rider).map(|(a, b)| a - b));
    assert!(worst < 1e-4 * peak, "{worst} of {peak}");
}

/// Records the tire forces handed over at breakpoint and contact instants.
#[derive(Default)]
struct EventForces {
    p_n: Vec<f64>,
    last: Vec<f64>,
    at_contact: Vec<(usize, f64)>,
    samples: Vec<Vec<f64>>,
}

impl Observer for EventForces {
    fn sample(&mut self, s: &Sample<'_>) {
        let nt = self.p_n.len();
        self.samples
            .push((0..nt).map(|i| self.p_n[i] + s.out[1 + i]).collect());
    }
    fn event(&mut self, _t: f64, out: &[f64]) {
        self.last = out.to_vec();
    }
    fn contact(&mut self, _t: f64, tire: usize, _airborne: bool) {
        // The outputs at the instant were handed to `event` just before.
        let f = self.p_n[tire] + self.last[1 + tire];
        self.at_contact.push((tire, f));
    }
}

fn event_forces(roadway: Roadway) -> EventForces {
    let mb = truck(VehicleKind::FiveDof);
    let model = Model::new(mb, roadway, 1e-3).unwrap();
    let mut o = EventForces {
        p_n: model.static_loads_n(),
        ..Default::default()
    };
    let d = drive(&Profile::step(0.05, 0.0), 0.5, 3.0, TireContact::Unilateral);
    simulate(&model, &d, &mut o).unwrap();
    o
}

/// A compliant roadway releases its node with the wheel (docs/model.md
/// §2.2): the wheel lands on the unloaded surface, so the force is zero at
/// every take-off and landing — also with a roadway node (c ≠ k·c_t/k_t) —
/// and a very stiff roadway, node or series, is the rigid road.
#[test]
fn a_released_roadway_node_lands_unloaded() {
    let rigid = event_forces(Roadway::default());
    for roadway in [
        Roadway {
            stiffness_n_m: Some(6e6),
            damping_n_s_m: Some(2e4),
            compliance: bridgebump::solver::Compliance::Switched,
        },
        Roadway {
            stiffness_n_m: Some(6e6),
            damping_n_s_m: None,
            compliance: bridgebump::solver::Compliance::Series,
        },
    ] {
        let o = event_forces(roadway);
        assert!(o.at_contact.len() >= 2, "{roadway:?}: {:?}", o.at_contact);
        for &(i, f) in &o.at_contact {
            assert!(f.abs() <= 1e-6 * o.p_n[i], "{roadway:?}: tire {i} at {f} N");
        }
    }
    for (k, c) in [(1e12, Some(1e8)), (1e12, None)] {
        let o = event_forces(Roadway {
            stiffness_n_m: Some(k),
            damping_n_s_m: c,
            compliance: bridgebump::solver::Compliance::Switched,
        });
        let peak = max_abs(rigid.samples.iter().flatten().copied());
        let worst = max_abs(
            o.samples
                .iter()
                .flatten()
                .zip(rigid.samples.iter().flatten())
                .map(|(a, b)| a - b),
        );
        assert!(
            worst <= 1e-3 * peak,
            "k = {k}, c = {c:?}: {worst} of {peak}"
        );
    }
}

/// The envelopes' tabulation converges in the results: MTVV and F_max of a
/// slab (footprint: parabolas at the kinks) and of a 20 mm step (rolling
/// circle: an arc off the edge) at chord tolerances 1e-5, 1e-6, 1e-7 m.
#[test]
fn envelope_tabulation_converges() {
    use bridgebump::profile::Envelope;
    let mb = truck(VehicleKind::FiveDof);
    let model = Model::with_rider_filters(
        mb.clone(),
        Roadway::default(),
        1e-3,
        vec![Weighting::Wk.rider_filter()],
    )
    .unwrap();
    for (profile, env) in [
        (
            Profile::slab(0.008, 10.0, 0.0),
            Envelope::Footprint { length_m: 0.3 },
        ),
        (
            Profile::step(0.02, 0.0),
            Envelope::RollingCircle { radius_m: 0.5 },
        ),
    ] {
        let results: Vec<(f64, f64)> = [1e-5, 1e-6, 1e-7]
            .iter()
            .map(|&tol| {
                let road = env.apply_with(&profile, tol, f64::INFINITY);
                let d = drive(&road, 0.5, 4.0, TireContact::Unilateral);
                let mut tr = Trace {
                    p_n: model.static_loads_n(),
                    ..Default::default()
                };
                simulate(&model, &d, &mut tr).unwrap();
                let fmax = tr.forces.iter().flatten().copied().fold(0.0, f64::max);
                (mtvv(&tr.weighted, 1e-3), fmax)
            })
            .collect();
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        let (m0, m1, m2) = (results[0].0, results[1].0, results[2].0);
        let (f0, f1, f2) = (results[0].1, results[1].1, results[2].1);
        eprintln!("{env:?}: MTVV {m0} {m1} {m2}; F_max {f0} {f1} {f2}");
        assert!(
            rel(m1, m2) < 1e-4 && rel(f1, f2) < 1e-3,
            "{env:?}: {results:?}"
        );
        assert!(
            rel(m1, m2) <= rel(m0, m2) + 1e-9,
            "{env:?}: not converging {results:?}"
        );
    }
}

/// The lowest point of a wheel of radius `r` rolling over a drop from `h`
/// to 0 at x = 0, in closed form: on the upper face `h`; resting on the
/// edge `h + √(r² − x²) − r` until it lands at `x = √(2rh − h²)`; then 0.
/// Returns the height and its slope.
fn wheel_off_an_edge(x: f64, h: f64, r: f64) -> (f64, f64) {
    let x_land = (2.0 * r * h - h * h).sqrt();
    if x <= 0.0 {
        (h, 0.0)
    } else if x < x_land {
        let c = (r * r - x * x).sqrt();
        (h + c - r, -x / c)
    } else {
        (0.0, 0.0)
    }
}

/// The rolling circle's tabulation against the wheel's path in closed form
/// (docs/model.md §2.4): the five-dof truck at 33.33 m/s over steps down
/// and up (the path mirrored), integrated by RK4 on the exact arc. The
/// tire damper feels the road's slope, so the chords must follow the arc's
/// slope as well as its height: every sampled tire force and each tire's
/// least and largest force as reported (the evaluator's, refined between
/// samples) within 3e-5 of the peak, and the crossing's first take-off
/// (unilateral contact: the first zero of the linear force) within 0.2 µs.
#[test]
fn rolling_circle_forces_follow_the_arc() {
    use bridgebump::profile::Envelope;
    let (r, dt, duration, v) = (0.5, 1e-3, 0.6, 33.33);
    let mb = truck(VehicleKind::FiveDof);
    let rf = Reference::new(&mb);
    for (step_m, dir) in [
        (0.01, Direction::Down),
        (0.02, Direction::Up),
        (0.05, Direction::Down),
        (0.05, Direction::Up),
    ] {
        let road = Envelope::RollingCircle { radius_m: r }.apply(&Profile::step(step_m, 0.0));
        let d = |contact| common::drive(&road, dir, v, 0.5, Some(duration), contact);
        let linear = solver_trace(&mb, &d(TireContact::Linear), dt);
        let model = Model::new(mb.clone(), Roadway::default(), dt).unwrap();
        let mut ev = Evaluator::new(model, ComfortOptions::default()).unwrap();
        let reported = ev.evaluate(&d(TireContact::Linear)).unwrap();
        let unilateral = ev.evaluate(&d(TireContact::Unilateral)).unwrap();
        // Travel coordinate of wheel i at t; the exact path there.
        let s0 = road.travel(dir).breaks_s_m[0] - 0.5;
        let behind: Vec<f64> = mb.tires.iter().map(|t| t.behind_front_m).collect();
        let sign = if dir == Direction::Down { 1.0 } else { -1.0 };
        let exact = |i: usize, t: f64| {
            let s = s0 + v * t - behind[i];
            let (e, slope) = wheel_off_an_edge(sign * s, step_m, r);
            (e, sign * slope * v)
        };
        let x_land = (2.0 * r * step_m - step_m * step_m).sqrt();
        let mut splits: Vec<f64> = behind
            .iter()
            .flat_map(|b| [0.0, sign * x_land].map(|s| (s - s0 + b) / v))
            .collect();
        splits.sort_by(f64::total_cmp);
        let n = linear.forces.len() - 1;
        let z0 = exact(0, 0.0).0;
        let reference = rf.linear_crossing(&mb, &exact, z0, (n, dt, 2e-6), &splits);
        let case = format!("{step_m} m {dir:?}");
        for i in 0..mb.tires.len() {
            let peak = max_abs(reference.forces.iter().map(|f| f[i]));
            let pairs = linear.forces.iter().zip(&reference.forces);
            let worst = max_abs(pairs.map(|(a, b)| a[i] - b[i]));
            let (lo, hi) = (reported.tire_min_force_n[i], reported.tire_max_force_n[i]);
            let (lo_ref, hi_ref) = reference.extremes[i];
            eprintln!(
                "{case} tire {i}: forces off by {:.1e} of the peak; least {lo:.1} N vs {lo_ref:.1} N, largest {hi:.1} N vs {hi_ref:.1} N",
                worst / peak
            );
            assert!(
                worst <= 3e-5 * peak,
                "{case} tire {i}: {worst} N of {peak} N"
            );
            for (a, b) in [(lo, lo_ref), (hi, hi_ref)] {
                assert!(
                    (a - b).abs() <= 3e-5 * peak,
                    "{case} tire {i}: {a} N vs {b} N"
                );
            }
        }
        // The first take-off: until then unilateral contact is linear.
        let earliest = |t: &[Option<f64>]| {
            (0..t.len())
                .filter_map(|i| t[i].map(|t| (t, i)))
                .min_by(|a, b| a.0.total_cmp(&b.0))
        };
        let first = earliest(&unilateral.first_take_off_s);
        let first_ref = earliest(&reference.first_zero);
        eprintln!("{case}: first take-off {first:?} vs {first_ref:?}");
        match (first, first_ref) {
            (Some(a), Some(b)) => {
                assert!(
                    a.1 == b.1 && (a.0 - b.0).abs() < 2e-7,
                    "{case}: {a:?} vs {b:?}"
                )
            }
            (None, None) => {}
            other => panic!("{case}: take-off {other:?}"),
        }
    }
}
