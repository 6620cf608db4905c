//! Engine checks against independent references: the paper's appendix
//! matrices written out literally, and a fixed-step RK4 integration of the
//! paper's eqs. (1)–(5) written out literally.

mod common;

use bridgebump::profile::{Direction, Profile};
use bridgebump::solver::{Compliance, Model, Roadway, StateSpace, forced_response};
use bridgebump::vehicle::{Contact, Multibody, VehicleKind, VehicleParams};
use nalgebra::{Complex, DMatrix, DVector};

type C = Complex<f64>;

/// The paper's appendix [M(s)], element by element.
fn paper_m(p: &VehicleParams, s: C) -> DMatrix<C> {
    let (m1, m2, m3, m, j) = (p.m1, p.m2, p.m3, p.m, p.j);
    let (k1, k2, k3, k4, k5) = (p.k1, p.k2, p.k3, p.k4, p.k5);
    let (c1, c2, c3, c4, c5) = (p.c1, p.c2, p.c3, p.c4, p.c5);
    let (a, b, d) = (p.a, p.b, p.d);
    let mut mm = DMatrix::from_element(5, 5, C::new(0.0, 0.0));
    mm[(0, 0)] = s * s * m1 + k1 + s * c1;
    mm[(0, 3)] = -(s * c1 + k1);
    mm[(0, 4)] = s * c1 * a + k1 * a;
    mm[(1, 1)] = s * s * m2 + k2 + k3 + s * c2 + s * c3;
    mm[(1, 3)] = -(s * c2 + k2);
    mm[(1, 4)] = s * d * c2 + d * k2;
    mm[(2, 2)] = s * s * m3 + k4 + k5 + s * c4 + s * c5;
    mm[(2, 3)] = -(s * c4 + k4);
    mm[(2, 4)] = -(s * c4 * b + k4 * b);
    mm[(3, 0)] = -(s * c1 + k1);
    mm[(3, 1)] = -(s * c2 + k2);
    mm[(3, 2)] = -(s * c4 + k4);
    mm[(3, 3)] = s * s * m + k1 + k2 + k4 + s * c1 + s * c2 + s * c4;
    mm[(3, 4)] = -(s * a * c1 + s * d * c2 - s * b * c4 + a * k1 + d * k2 - b * k4);
    mm[(4, 0)] = s * a * c1 + a * k1;
    mm[(4, 1)] = s * d * c2 + d * k2;
    mm[(4, 2)] = -(s * b * c4 + b * k4);
    mm[(4, 3)] = -(s * a * c1 + s * d * c2 - s * b * c4 + a * k1 + d * k2 - b * k4);
    mm[(4, 4)] = s * s * j
        + a * a * k1
        + d * d * k2
        + b * b * k4
        + s * a * a * c1
        + s * d * d * c2
        + s * b * b * c4;
    mm
}

/// The paper's appendix [K(s)] (5 × 10) acting on {Y(0)} of eq. (11).
fn paper_k(p: &VehicleParams, s: C) -> DMatrix<C> {
    let (m1, m2, m3, m, j) = (p.m1, p.m2, p.m3, p.m, p.j);
    let (c1, c2, c3, c4, c5) = (p.c1, p.c2, p.c3, p.c4, p.c5);
    let (a, b, d) = (p.a, p.b, p.d);
    let z = C::new(0.0, 0.0);
    let r = |v: f64| C::new(v, 0.0);
    let mut k = DMatrix::from_element(5, 10, z);
    k[(0, 0)] = s * m1 + c1;
    k[(0, 1)] = r(m1);
    k[(0, 6)] = r(-c1);
    k[(0, 8)] = r(c1 * a);
    k[(1, 2)] = s * m2 + c2 + c3;
    k[(1, 3)] = r(m2);
    k[(1, 6)] = r(-c2);
    k[(1, 8)] = r(c2 * d);
    k[(2, 4)] = s * m3 + c4 + c5;
    k[(2, 5)] = r(m3);
    k[(2, 6)] = r(-c4);
    k[(2, 8)] = r(-c4 * b);
    k[(3, 0)] = r(-c1);
    k[(3, 2)] = r(-c2);
    k[(3, 4)] = r(-c4);
    k[(3, 6)] = s * m + c1 + c2 + c4;
    k[(3, 7)] = r(m);
    k[(3, 8)] = r(-(a * c1 + d * c2 - b * c4));
    k[(4, 0)] = r(a * c1);
    k[(4, 2)] = r(d * c2);
    k[(4, 4)] = r(-b * c4);
    k[(4, 6)] = r(-(a * c1 + d * c2 - b * c4));
    k[(4, 8)] = s * j + a * a * c1 + d * d * c2 + b * b * c4;
    k[(4, 9)] = r(j);
    k
}

fn five_dof_ss(p: &VehicleParams) -> (StateSpace, Multibody) {
    let mb = Multibody::preset(VehicleKind::FiveDof, p);
    let so = mb.assemble(&[Contact::Rigid, Contact::Rigid]);
    (StateSpace::new(&so).unwrap(), mb)
}

#[test]
fn appendix_m_matches_state_space_transfer() {
    let p = VehicleParams::paper_truck();
    let (ss, _) = five_dof_ss(&p);
    for s in [
        C::new(0.0, 3.0),
        C::new(-1.0, 10.0),
        C::new(2.0, 0.5),
        C::new(0.3, 40.0),
    ] {
        let mm = paper_m(&p, s);
        // {Pave} per unit road input under each tire (zero initial state).
        let mut pave = DMatrix::from_element(5, 2, C::new(0.0, 0.0));
        pave[(1, 0)] = s * p.c3 + p.k3;
        pave[(2, 1)] = s * p.c5 + p.k5;
        let y_paper = mm.lu().solve(&pave).unwrap();
        let y_ss = ss.transfer(s);
        let scale = y_paper.iter().map(|v| v.norm()).fold(0.0, f64::max);
        for (a, b) in y_paper.iter().zip(y_ss.iter()) {
            assert!((a - b).norm() <= 1e-9 * scale, "s = {s}: {a} vs {b}");
        }
    }
}

#[test]
fn appendix_k_matches_state_space_free_response() {
    // Free response from initial conditions, road at 0:
    // paper Y(s) = M⁻¹ K Y(0); state space Y(s) = Pos·(sI − A)⁻¹ z0.
    let p = VehicleParams::paper_truck();
    let (ss, _) = five_dof_ss(&p);
    let y0 = [
        0.01, -0.2, 0.004, 0.3, -0.006, 0.1, 0.002, -0.05, 0.003, 0.07,
    ];
    let q = DVector::from_iterator(5, (0..5).map(|i| y0[2 * i]));
    let v = DVector::from_iterator(5, (0..5).map(|i| y0[2 * i + 1]));
    let z0 = ss.encode(&q, &v, &DVector::zeros(2));
    let nz = ss.nz();
    for s in [C::new(0.0, 5.0), C::new(-0.5, 20.0), C::new(1.5, 1.0)] {
        let y0c = DVector::from_iterator(10, y0.iter().map(|v| C::new(*v, 0.0)));
        let y_paper = paper_m(&p, s).lu().solve(&(paper_k(&p, s) * y0c)).unwrap();
        let a_c = ss.a.map(|v| C::new(v, 0.0));
        let si = DMatrix::<C>::identity(nz, nz) * s - a_c;
        let zs = si.lu().solve(&z0.map(|v| C::new(v, 0.0))).unwrap();
        let y_ss = ss.pos.columns(0, nz).map(|v| C::new(v, 0.0)) * zs;
        let scale = y_paper.iter().map(|v| v.norm()).fold(0.0, f64::max);
        for (a, b) in y_paper.iter().zip(y_ss.iter()) {
            assert!((a - b).norm() <= 1e-9 * scale, "s = {s}: {a} vs {b}");
        }
    }
}

/// Road under a wheel: height and slope at travel position `s` (m).
fn road(profile: &Profile, s: f64) -> (f64, f64) {
    let h = 1e-6;
    // A forward slope is exact for a piecewise-linear road (right limit at a break).
    let z = profile.height_m(s);
    let slope = (profile.height_m(s + 2.0 * h) - profile.height_m(s + h)) / h;
    (z, slope)
}

/// The paper's eqs. (1)–(5) as q̈ = f(q, q̇, ξ, ξ̇), written out literally.
fn paper_accel(
    p: &VehicleParams,
    q: &[f64; 5],
    qd: &[f64; 5],
    xi: [f64; 2],
    xid: [f64; 2],
) -> [f64; 5] {
    let [y1, y2, y3, y, ph] = *q;
    let [y1d, y2d, y3d, yd, phd] = *qd;
    let (k1, k2, k3, k4, k5) = (p.k1, p.k2, p.k3, p.k4, p.k5);
    let (c1, c2, c3, c4, c5) = (p.c1, p.c2, p.c3, p.c4, p.c5);
    let (a, b, d) = (p.a, p.b, p.d);
    let e1 = k1 * y1 - k1 * y + k1 * a * ph + c1 * y1d - c1 * yd + c1 * a * phd;
    let e2 = (k2 + k3) * y2 - k2 * y + k2 * d * ph + (c2 + c3) * y2d - c2 * yd + c2 * d * phd
        - k3 * xi[0]
        - c3 * xid[0];
    let e3 = (k4 + k5) * y3 - k4 * y - k4 * b * ph + (c4 + c5) * y3d
        - c4 * yd
        - c4 * b * phd
        - k5 * xi[1]
        - c5 * xid[1];
    let e4 =
        (k1 + k2 + k4) * y - (a * k1 + d * k2 - b * k4) * ph - (a * c1 + d * c2 - b * c4) * phd
            + (c1 + c2 + c4) * yd
            - k1 * y1
            - c1 * y1d
            - k2 * y2
            - c2 * y2d
            - k4 * y3
            - c4 * y3d;
    let e5 = -(a * k1 + d * k2 - b * k4) * y - (a * c1 + d * c2 - b * c4) * yd
        + (a * a * k1 + d * d * k2 + b * b * k4) * ph
        + (a * a * c1 + d * d * c2 + b * b * c4) * phd
        + a * k1 * y1
        + a * c1 * y1d
        + d * k2 * y2
        + d * c2 * y2d
        - b * k4 * y3
        - b * c4 * y3d;
    [-e1 / p.m1, -e2 / p.m2, -e3 / p.m3, -e4 / p.m, -e5 / p.j]
}

struct Rk4Out {
    rider_acc: Vec<f64>,
    force_front: Vec<f64>,
    force_rear: Vec<f64>,
}

/// RK4 at `sub` substeps per `dt`, splitting at every breakpoint crossing;
/// road jumps give the axle the damper impulse `c_t·Δ/m_axle` (with the
/// damping in force after the jump). `roadway = Some((k, series))`: on the
/// pavement (x ≥ its start) — or everywhere when `series` — each tire is the
/// series tire `n/(n+1)·(k_t, c_t)`, n = k/k_t, and on the pavement the road
/// sits `P_static/k` lower (docs/model.md §2).
fn rk4_reference(
    p: &VehicleParams,
    profile: &Profile,
    v: f64,
    dt: f64,
    n: usize,
    sub: usize,
    roadway: Option<(f64, bool)>,
) -> Rk4Out {
    let l = p.b + p.d;
    let loads = p.static_loads_n(VehicleKind::FiveDof);
    let x_pave = profile.pavement_from_x_m.unwrap_or(f64::INFINITY);
    let on_pavement = |x: f64| roadway.is_some() && x >= x_pave;
    // Tire (k, c) of wheel i at position x, and the road offset there.
    let tire_at = |i: usize, x: f64| -> (f64, f64, f64) {
        let (kt, ct) = if i == 0 { (p.k3, p.c3) } else { (p.k5, p.c5) };
        match roadway {
            Some((k, series)) if series || on_pavement(x) => {
                let f = (k / kt) / (k / kt + 1.0);
                let off = if on_pavement(x) { -loads[i] / k } else { 0.0 };
                (f * kt, f * ct, off)
            }
            _ => (kt, ct, 0.0),
        }
    };
    let with_tires = |x0: f64, x1: f64| -> VehicleParams {
        let (a, b) = (tire_at(0, x0), tire_at(1, x1));
        VehicleParams {
            k3: a.0,
            c3: a.1,
            k5: b.0,
            c5: b.1,
            ..*p
        }
    };
    let breaks: Vec<f64> = profile.breaks.iter().map(|b| b.x_m).collect();
    let s0 = breaks[0];
    let pos = |t: f64, i: usize| s0 + v * t - if i == 0 { 0.0 } else { l };
    let mut events: Vec<(f64, usize, f64)> = Vec::new(); // (time, wheel, jump)
    for (bi, &x) in breaks.iter().enumerate() {
        let jump = profile.breaks[bi].z_after_m - profile.breaks[bi].z_before_m;
        for wheel in 0..2 {
            let off = tire_at(wheel, x + 1e-9).2 - tire_at(wheel, x - 1e-9).2;
            events.push((
                (x - s0 + if wheel == 0 { 0.0 } else { l }) / v,
                wheel,
                jump + off,
            ));
        }
    }
    events.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Initial state: at rest on the level deck, height under the wheels.
    let z0 = profile.breaks[0].z_before_m;
    let mut q = [z0; 5];
    q[4] = 0.0;
    let mut qd = [0.0; 5];
    let xi_at = |t: f64, eps: f64| -> ([f64; 2], [f64; 2]) {
        let mut xi = [0.0; 2];
        let mut xid = [0.0; 2];
        for i in 0..2 {
            let x = pos(t, i) + eps;
            let (z, sl) = road(profile, x);
            xi[i] = z + tire_at(i, x).2;
            xid[i] = sl * v;
        }
        (xi, xid)
    };
    let f = |q: &[f64; 5], qd: &[f64; 5], t: f64, mid: f64| {
        // `mid` picks the segment: evaluate the road at a time inside the step.
        let (mut xi, xid) = xi_at(mid, 0.0);
        for i in 0..2 {
            xi[i] += xid[i] * (t - mid);
        }
        paper_accel(&with_tires(pos(mid, 0), pos(mid, 1)), q, qd, xi, xid)
    };
    let mut out = Rk4Out {
        rider_acc: Vec::new(),
        force_front: Vec::new(),
        force_rear: Vec::new(),
    };
    let mut t = 0.0;
    let mut ev = 0;
    let apply_events = |t: f64, ev: &mut usize, qd: &mut [f64; 5]| {
        while *ev < events.len() && events[*ev].0 <= t + 1e-12 {
            let (te, wheel, jump) = events[*ev];
            let c_after = tire_at(wheel, pos(te, wheel) + 1e-9).1;
            if wheel == 0 {
                qd[1] += c_after * jump / p.m2;
            } else {
                qd[2] += c_after * jump / p.m3;
            }
            *ev += 1;
        }
    };
    let record = |t: f64, q: &[f64; 5], qd: &[f64; 5], out: &mut Rk4Out| {
        let (xi, xid) = xi_at(t, 1e-9);
        let pe = with_tires(pos(t, 0) + 1e-9, pos(t, 1) + 1e-9);
        let acc = paper_accel(&pe, q, qd, xi, xid);
        out.rider_acc.push(acc[0]);
        out.force_front
            .push(loads[0] + pe.k3 * (xi[0] - q[1]) + pe.c3 * (xid[0] - qd[1]));
        out.force_rear
            .push(loads[1] + pe.k5 * (xi[1] - q[2]) + pe.c5 * (xid[1] - qd[2]));
    };
    apply_events(0.0, &mut ev, &mut qd);
    record(0.0, &q, &qd, &mut out);
    for k in 1..n {
        let t_end = k as f64 * dt;
        // Sub-intervals split at events.
        let mut stops = Vec::new();
        if ev < events.len() && events[ev].0 < t_end - 1e-12 {
            stops.push(events[ev].0);
        }
        stops.push(t_end);
        for &stop in &stops {
            let span = stop - t;
            if span > 1e-15 {
                let m = ((span / dt) * sub as f64).ceil().max(1.0) as usize;
                let h = span / m as f64;
                let mid = 0.5 * (t + stop);
                for _ in 0..m {
                    let add = |a: &[f64; 5], b: &[f64; 5], s: f64| {
                        let mut r = [0.0; 5];
                        for i in 0..5 {
                            r[i] = a[i] + s * b[i];
                        }
                        r
                    };
                    let k1v = qd;
                    let k1a = f(&q, &qd, t, mid);
                    let (q2, v2) = (add(&q, &k1v, h / 2.0), add(&qd, &k1a, h / 2.0));
                    let k2a = f(&q2, &v2, t + h / 2.0, mid);
                    let (q3, v3) = (add(&q, &v2, h / 2.0), add(&qd, &k2a, h / 2.0));
                    let k3a = f(&q3, &v3, t + h / 2.0, mid);
                    let (q4, v4) = (add(&q, &v3, h), add(&qd, &k3a, h));
                    let k4a = f(&q4, &v4, t + h, mid);
                    for i in 0..5 {
                        q[i] += h / 6.0 * (k1v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
                        qd[i] += h / 6.0 * (k1a[i] + 2.0 * k2a[i] + 2.0 * k3a[i] + k4a[i]);
                    }
                    t += h;
                }
                t = stop;
            }
            apply_events(t, &mut ev, &mut qd);
        }
        record(t, &q, &qd, &mut out);
    }
    out
}

fn max_rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().map(|v| v.abs()).fold(0.0, f64::max);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

fn dynamic(a: &[f64], load: f64) -> Vec<f64> {
    a.iter().map(|v| v - load).collect()
}

fn check_against_rk4(profile: Profile, duration: f64, roadway: Option<(f64, bool)>) {
    let p = VehicleParams::paper_truck();
    let v = 33.33;
    let dt = 1e-3;
    let rw = match roadway {
        None => Roadway::default(),
        Some((k, series)) => Roadway {
            stiffness_n_m: Some(k),
            damping_n_s_m: None,
            compliance: if series {
                Compliance::Series
            } else {
                Compliance::Switched
            },
        },
    };
    let model = Model::new(Multibody::preset(VehicleKind::FiveDof, &p), rw, dt).unwrap();
    let drive = common::drive(
        &profile,
        Direction::Down,
        v,
        0.0,
        Some(duration),
        bridgebump::solver::TireContact::Linear,
    );
    let resp = forced_response(&model, &drive).unwrap();
    let n = resp.time_s.len();
    let rk = rk4_reference(&p, &profile, v, dt, n, 40, roadway);

    let loads = p.static_loads_n(VehicleKind::FiveDof);
    let acc = max_rel_diff(&rk.rider_acc, resp.get("rider_acc_m_s2").unwrap());
    let ff = max_rel_diff(
        &dynamic(&rk.force_front, loads[0]),
        &dynamic(resp.get("tire_force_front_n").unwrap(), loads[0]),
    );
    let fr = max_rel_diff(
        &dynamic(&rk.force_rear, loads[1]),
        &dynamic(resp.get("tire_force_rear_n").unwrap(), loads[1]),
    );
    assert!(
        acc < 1e-6 && ff < 1e-6 && fr < 1e-6,
        "rider {acc:e}, front {ff:e}, rear {fr:e}"
    );
}

#[test]
fn exact_solver_matches_rk4_case_one_step() {
    check_against_rk4(Profile::step(0.01, 0.0), 3.0, None);
}

#[test]
fn exact_solver_matches_rk4_on_compliant_roadways() {
    for series in [false, true] {
        check_against_rk4(Profile::step(0.01, 0.0), 3.0, Some((6e6, series)));
        check_against_rk4(Profile::slab(0.005, 10.0, 0.0), 3.0, Some((6e6, series)));
    }
}

#[test]
fn exact_solver_matches_rk4_case_two_slab() {
    check_against_rk4(Profile::slab(0.005, 10.0, 0.0), 3.0, None);
}

fn run(
    kind: VehicleKind,
    p: &VehicleParams,
    profile: &Profile,
    dir: Direction,
    roadway: Roadway,
) -> bridgebump::solver::TimeResponse {
    let model = Model::new(Multibody::preset(kind, p), roadway, 1e-3).unwrap();
    let drive = common::drive(
        profile,
        dir,
        20.0,
        0.0,
        Some(4.0),
        bridgebump::solver::TireContact::Linear,
    );
    forced_response(&model, &drive).unwrap()
}

#[test]
fn static_equilibrium_at_rest() {
    // A level road with a lead-in long enough to reach nothing: the tire
    // forces stay at their static loads and nothing accelerates.
    let p = VehicleParams::paper_truck();
    for kind in VehicleKind::ALL {
        let model = Model::new(Multibody::preset(kind, &p), Roadway::default(), 1e-3).unwrap();
        let drive = common::drive(
            &Profile::step(0.0, 0.0),
            Direction::Down,
            10.0,
            100.0,
            Some(2.0),
            bridgebump::solver::TireContact::Linear,
        );
        let r = forced_response(&model, &drive).unwrap();
        let loads = p.static_loads_n(kind);
        for (i, t) in ["front", "rear"].iter().enumerate().take(loads.len()) {
            let f = r.get(&format!("tire_force_{t}_n")).unwrap();
            assert!(
                f.iter().all(|v| (v - loads[i]).abs() < 1e-9 * loads[i]),
                "{kind:?}"
            );
        }
        assert!(
            r.get("rider_acc_m_s2")
                .unwrap()
                .iter()
                .all(|a| a.abs() < 1e-12)
        );
    }
}

#[test]
fn doubling_the_step_doubles_the_response() {
    let p = VehicleParams::paper_truck();
    let a = run(
        VehicleKind::FiveDof,
        &p,
        &Profile::step(0.01, 0.0),
        Direction::Down,
        Roadway::default(),
    );
    let b = run(
        VehicleKind::FiveDof,
        &p,
        &Profile::step(0.02, 0.0),
        Direction::Down,
        Roadway::default(),
    );
    let (ra, rb) = (
        a.get("rider_acc_m_s2").unwrap(),
        b.get("rider_acc_m_s2").unwrap(),
    );
    let peak = ra.iter().map(|v| v.abs()).fold(0.0, f64::max);
    for (x, y) in ra.iter().zip(rb) {
        assert!((2.0 * x - y).abs() <= 1e-9 * peak);
    }
}

#[test]
fn slab_up_mirrors_down_on_level_deck() {
    // Up the slab: the road seen by the wheels is the down road reversed in
    // x. On a level deck with a rigid roadway the up response to slope θ
    // equals the down response to the same shape shifted: driving up a
    // slab of slope θ from pavement at −Δh is, up to a constant height,
    // driving down a slab of slope −θ onto a pavement at +Δh.
    let p = VehicleParams::paper_truck();
    let up = run(
        VehicleKind::FiveDof,
        &p,
        &Profile::slab(0.005, 10.0, 0.0),
        Direction::Up,
        Roadway::default(),
    );
    let down_neg = run(
        VehicleKind::FiveDof,
        &p,
        &Profile::slab(-0.005, 10.0, 0.0),
        Direction::Down,
        Roadway::default(),
    );
    for sig in ["rider_acc_m_s2", "tire_force_front_n", "tire_force_rear_n"] {
        let (u, d) = (up.get(sig).unwrap(), down_neg.get(sig).unwrap());
        let d = max_rel_diff(&dynamic(d, d[0]), &dynamic(u, u[0]));
        assert!(d < 1e-9, "{sig}: {d:e}");
    }
}

#[test]
fn pitch_inertia_to_zero_is_continuous() {
    let profile = Profile::slab(0.005, 10.0, 0.0);
    let mut p = VehicleParams::paper_truck();
    p.j = 0.0;
    let r0 = run(
        VehicleKind::FiveDof,
        &p,
        &profile,
        Direction::Down,
        Roadway::default(),
    );
    let mut prev = f64::INFINITY;
    for j in [10.0, 1.0, 0.1] {
        p.j = j;
        let rj = run(
            VehicleKind::FiveDof,
            &p,
            &profile,
            Direction::Down,
            Roadway::default(),
        );
        let d = max_rel_diff(
            r0.get("rider_acc_m_s2").unwrap(),
            rj.get("rider_acc_m_s2").unwrap(),
        );
        assert!(
            d < prev,
            "J = {j}: difference {d:e} did not shrink (was {prev:e})"
        );
        prev = d;
    }
    assert!(prev < 1e-3, "J = 0.1 differs from J = 0 by {prev:e}");
}

#[test]
fn proportional_roadway_damping_equals_series_formula() {
    // With c/c_t = k/k_t the node model and the series formula are the same
    // system; use the rear tire's ratio on a quarter car (front tire only).
    let p = VehicleParams::paper_truck();
    let k = 6e6;
    let c_prop = k * p.c3 / p.k3;
    let profile = Profile::step(0.01, 0.0);
    let series = run(
        VehicleKind::QuarterCar,
        &p,
        &profile,
        Direction::Down,
        Roadway {
            stiffness_n_m: Some(k),
            damping_n_s_m: None,
            compliance: Compliance::Switched,
        },
    );
    // A damping a hair off proportional forces the node model.
    let node = run(
        VehicleKind::QuarterCar,
        &p,
        &profile,
        Direction::Down,
        Roadway {
            stiffness_n_m: Some(k),
            damping_n_s_m: Some(c_prop * (1.0 + 1e-7)),
            compliance: Compliance::Switched,
        },
    );
    for sig in ["rider_acc_m_s2", "tire_force_front_n"] {
        let d = max_rel_diff(series.get(sig).unwrap(), node.get(sig).unwrap());
        assert!(d < 1e-5, "{sig}: {d:e}");
    }
}

/// Collects the per-sample outputs; `dense` forces the dense path.
struct Outs {
    dense: bool,
    v: Vec<f64>,
}

impl bridgebump::solver::Observer for Outs {
    fn wants_state(&self) -> bool {
        self.dense
    }
    fn sample(&mut self, s: &bridgebump::solver::Sample<'_>) {
        self.v.extend_from_slice(s.out);
        self.v.extend_from_slice(s.xi);
    }
}

#[test]
fn modal_stepping_equals_dense_stepping() {
    use bridgebump::solver::simulate;
    let mut pj0 = VehicleParams::paper_truck();
    pj0.j = 0.0;
    let roadways = [
        Roadway::default(),
        Roadway {
            stiffness_n_m: Some(6e6),
            damping_n_s_m: None,
            compliance: Compliance::Switched,
        },
        Roadway {
            stiffness_n_m: Some(6e6),
            damping_n_s_m: Some(5e4),
            compliance: Compliance::Switched,
        },
        Roadway {
            stiffness_n_m: Some(6e6),
            damping_n_s_m: Some(5e4),
            compliance: Compliance::Series,
        },
    ];
    let mut modal_used = 0;
    for kind in VehicleKind::ALL {
        for p in [VehicleParams::paper_truck(), pj0] {
            for roadway in roadways {
                for (profile, dir) in [
                    (Profile::step(0.02, 0.003), Direction::Down),
                    (Profile::slab(0.005, 10.0, 0.0), Direction::Up),
                ] {
                    let model = Model::new(Multibody::preset(kind, &p), roadway, 1e-3).unwrap();
                    modal_used += (0..(1 << model.n_tires()))
                        .filter(|&m| model.config(m).modal.is_some())
                        .count();
                    let drive = common::drive(
                        &profile,
                        dir,
                        25.0,
                        1.3,
                        Some(3.0),
                        bridgebump::solver::TireContact::Linear,
                    );
                    let mut a = Outs {
                        dense: true,
                        v: Vec::new(),
                    };
                    let mut b = Outs {
                        dense: false,
                        v: Vec::new(),
                    };
                    simulate(&model, &drive, &mut a).unwrap();
                    simulate(&model, &drive, &mut b).unwrap();
                    assert_eq!(a.v.len(), b.v.len());
                    let scale = a.v.iter().map(|x| x.abs()).fold(0.0, f64::max);
                    let d =
                        a.v.iter()
                            .zip(&b.v)
                            .map(|(x, y)| (x - y).abs())
                            .fold(0.0, f64::max);
                    assert!(
                        d <= 1e-9 * scale,
                        "{kind:?} J={} {roadway:?}: {d:e} of {scale:e}",
                        p.j
                    );
                }
            }
        }
    }
    assert!(modal_used > 0, "the modal path was never taken");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]

    /// For any speed, step and vehicle on a rigid road, the dynamic response
    /// is linear in the step height (superposition).
    #[test]
    fn response_is_linear_in_the_step(speed in 5.0f64..40.0, u in 0.001f64..0.05, kind in 0usize..4, lead in 0.0f64..3.0) {
        let kind = VehicleKind::ALL[kind];
        let p = VehicleParams::paper_truck();
        let model = Model::new(Multibody::preset(kind, &p), Roadway::default(), 1e-3).unwrap();
        let drive = |step: f64| common::drive(&Profile::step(step, 0.0), Direction::Down, speed, lead, Some(2.0), bridgebump::solver::TireContact::Linear);
        let a = forced_response(&model, &drive(u)).unwrap();
        let b = forced_response(&model, &drive(2.5 * u)).unwrap();
        let (ra, rb) = (a.get("rider_acc_m_s2").unwrap(), b.get("rider_acc_m_s2").unwrap());
        let peak = rb.iter().map(|v| v.abs()).fold(0.0, f64::max);
        for (x, y) in ra.iter().zip(rb) {
            proptest::prop_assert!((2.5 * x - y).abs() <= 1e-9 * peak.max(1e-12));
        }
    }
}

/// A quarter car leaving a rigid deck for a compliant pavement down a step,
/// integrated by RK4 from its equations written out by hand, with the jump
/// conditions derived from impulse balance: the tire/roadway dampers carry
/// the impulse of the drop Δ = −(u + P/k) while the springs do not.
/// `c_road = None`: the series tire k' = n/(n+1)·k_t, c' = n/(n+1)·c_t;
/// `Some(c)`: a massless node between tire and roadway.
fn quarter_car_compliant_rk4(
    u: f64,
    k: f64,
    c_road: Option<f64>,
    dt: f64,
    n: usize,
) -> (Vec<f64>, Vec<f64>) {
    let p = VehicleParams::paper_truck();
    let m4 = p.m * p.b / (p.b + p.d);
    let (m2, k2, c2, kt, ct) = (p.m2, p.k2, p.c2, p.k3, p.c3);
    let p_static = (m4 + p.m2) * 9.81;
    let xi = -p_static / k; // the pavement under its static load
    let delta = xi - u;
    // state: y4, v4, y2, v2, w (node; unused for the series tire)
    let mut s = [u, 0.0, u, 0.0, u];
    match c_road {
        None => {
            let nn = k / kt;
            let cs = nn / (nn + 1.0) * ct;
            s[3] += cs * delta / m2;
        }
        Some(c) => {
            s[4] = u + c * delta / (c + ct);
            s[3] += ct * c * delta / (c + ct) / m2;
        }
    }
    let tire = |s: &[f64; 5]| -> (f64, f64) {
        // (dynamic tire force on the axle, node velocity)
        match c_road {
            None => {
                let nn = k / kt;
                let (ks, cs) = (nn / (nn + 1.0) * kt, nn / (nn + 1.0) * ct);
                (ks * (xi - s[2]) + cs * (0.0 - s[3]), 0.0)
            }
            Some(c) => {
                let wd = (k * (xi - s[4]) - kt * (s[4] - s[2]) + ct * s[3]) / (c + ct);
                (kt * (s[4] - s[2]) + ct * (wd - s[3]), wd)
            }
        }
    };
    let f = |s: &[f64; 5]| -> [f64; 5] {
        let (ft, wd) = tire(s);
        let fs = k2 * (s[0] - s[2]) + c2 * (s[1] - s[3]);
        [s[1], -fs / m4, s[3], (fs + ft) / m2, wd]
    };
    let (mut acc, mut force) = (Vec::new(), Vec::new());
    let record = |s: &[f64; 5], acc: &mut Vec<f64>, force: &mut Vec<f64>| {
        acc.push(f(s)[1]);
        force.push(p_static + tire(s).0);
    };
    record(&s, &mut acc, &mut force);
    let sub = 50;
    let h = dt / sub as f64;
    for _ in 1..n {
        for _ in 0..sub {
            let add = |a: &[f64; 5], b: &[f64; 5], x: f64| {
                std::array::from_fn::<f64, 5, _>(|i| a[i] + x * b[i])
            };
            let k1 = f(&s);
            let k2_ = f(&add(&s, &k1, h / 2.0));
            let k3_ = f(&add(&s, &k2_, h / 2.0));
            let k4_ = f(&add(&s, &k3_, h));
            for i in 0..5 {
                s[i] += h / 6.0 * (k1[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
            }
        }
        record(&s, &mut acc, &mut force);
    }
    (acc, force)
}

#[test]
fn compliant_pavement_matches_an_independent_integration() {
    let p = VehicleParams::paper_truck();
    let (u, k, v, dt) = (0.01, 6e6, 20.0, 1e-3);
    for c_road in [None, Some(5e4), Some(500.0)] {
        let model = Model::new(
            Multibody::preset(VehicleKind::QuarterCar, &p),
            Roadway {
                stiffness_n_m: Some(k),
                damping_n_s_m: c_road,
                compliance: Compliance::Switched,
            },
            dt,
        )
        .unwrap();
        let drive = common::drive(
            &Profile::step(u, 0.0),
            Direction::Down,
            v,
            0.0,
            Some(2.0),
            bridgebump::solver::TireContact::Linear,
        );
        let r = forced_response(&model, &drive).unwrap();
        let n = r.time_s.len();
        let (acc, force) = quarter_car_compliant_rk4(u, k, c_road, dt, n);
        let load = p.static_loads_n(VehicleKind::QuarterCar)[0];
        let da = max_rel_diff(&acc, r.get("rider_acc_m_s2").unwrap());
        let df = max_rel_diff(
            &dynamic(&force, load),
            &dynamic(r.get("tire_force_front_n").unwrap(), load),
        );
        assert!(
            da < 1e-6 && df < 1e-6,
            "c = {c_road:?}: rider {da:e}, tire {df:e}"
        );
    }
}

#[test]
fn skipping_the_structural_zeros_changes_no_bit() {
    // Every vehicle with Wk, and with Wf too: the rider and tire rows
    // end registers early (five-dof: 3 of 5), and `run` skipping the
    // rest gives the same bits as `run` multiplying the zeros, on
    // arbitrary states and inputs.
    common::for_each_modal_basis(|vehicle, msdv, md| {
        let (g, gs, full) = md.out_z.row_groups();
        assert!(
            gs < g && full != 0,
            "{vehicle} {msdv}: {:?}",
            md.out_z.row_groups()
        );
        if vehicle == "five-dof" && !msdv {
            assert_eq!(md.out_z.row_groups(), (5, 3, 0b1000));
        }
        let general = md.out_z.without_skips();
        let runs: Vec<_> = [&md.out_z, &general]
            .into_iter()
            .map(|outs| common::modal_run_of(md, outs, 301, bridgebump::lti::modal_run::run))
            .collect();
        assert!(runs[0][0].iter().any(|v| *v != 0.0));
        assert_eq!(runs[0], runs[1], "{vehicle} {msdv}");
    });
}

/// The MTVV's station (`mtvv_station_m`) comes from where the front wheel
/// is on the drive's time base: at the instant the solver reports the front
/// wheel's breakpoint event at a step (x = 0 at the joint), the station is
/// the joint's, driving down and up, with a lead-in of 3 m.
#[test]
fn the_front_wheel_is_at_the_joint_when_it_crosses_the_step() {
    use bridgebump::scenario::Scenario;
    use bridgebump::solver::{Observer, Sample, simulate};
    struct FirstEvent(Option<f64>);
    impl Observer for FirstEvent {
        fn sample(&mut self, _: &Sample<'_>) {}
        fn event(&mut self, t_s: f64, _: &[f64]) {
            self.0.get_or_insert(t_s);
        }
    }
    for dir in ["down", "up"] {
        let case = Scenario {
            direction: Some(dir.into()),
            lead_in_m: Some(3.0),
            speed_m_s: Some(20.0),
            ..Scenario::default()
        }
        .resolve()
        .unwrap();
        let drive = case.drive();
        let mut first = FirstEvent(None);
        simulate(&case.model().unwrap(), &drive, &mut first).unwrap();
        let t = first.0.expect("the front wheel meets the step");
        assert!((t - 3.0 / 20.0).abs() < 1e-12, "{dir}: {t}");
        let x = case.front_station_m(&drive, t);
        assert!(x.abs() < 1e-12, "{dir}: {x}");
        // A second later it is 20 m on, past the joint either way.
        let on = case.front_station_m(&drive, t + 1.0);
        let want = if dir == "down" { 20.0 } else { -20.0 };
        assert!((on - want).abs() < 1e-9, "{dir}: {on}");
    }
}

/// Every kernel of `modal_run::run` the processor has against the portable loop,
/// on every vehicle's modal basis with Wk (and Wf), arbitrary states
/// and inputs, step counts odd and even (the AVX-512 kernel takes two
/// steps a pass): the outputs and the final state agree to 1e-12 of
/// their size. The AVX2 kernel must be there on x86-64 (the test
/// fails otherwise); the AVX-512 one is checked where the processor
/// has it (`cpu_has_avx512`).
#[cfg(target_arch = "x86_64")]
#[test]
fn each_kernel_is_the_portable_recurrence() {
    use bridgebump::lti::modal_run::{ModalKernel, run_with};
    use bridgebump::lti::simd;
    assert!(
        simd::cpu_has_avx2_fma(),
        "this x86-64 processor lacks AVX2/FMA"
    );
    let mut kernels = vec![ModalKernel::Avx2];
    if simd::cpu_has_avx512() {
        kernels.push(ModalKernel::Avx512);
    }
    common::for_each_modal_basis(|vehicle, msdv, md| {
        let n_out = md.out_z.n_outputs();
        for steps in [1, 2, 3, 8, 33, 255, 301, 1024] {
            let one = |k: ModalKernel| {
                let mut r = common::modal_run_of(md, &md.out_z, steps, |r| {
                    assert!(run_with(k, r), "{k:?} did not run");
                });
                r[0].truncate(steps * n_out);
                r
            };
            let want = one(ModalKernel::Portable);
            for &k in &kernels {
                let got = one(k);
                for (g, w) in got.iter().zip(&want) {
                    let size = w.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
                    for (i, (p, q)) in g.iter().zip(w).enumerate() {
                        assert!(
                            (p - q).abs() <= 1e-12 * size,
                            "{vehicle} {msdv} {k:?} {steps} steps, [{i}]: {p} vs {q}"
                        );
                    }
                }
            }
        }
    });
}
