//! Cases on which the modal stepping declines its basis (nearly or exactly
//! repeated eigenvalues, very stiff pitch), each against an independent
//! reference: the J = 0 limit (a different formulation: a first-order
//! pitch equation), and the decoupling of a symmetric half-car into two
//! quarter cars.

mod common;

use bridgebump::comfort::{Analyser, ComfortOptions};
use bridgebump::profile::{Direction, Profile};
use bridgebump::ride::Evaluator;
use bridgebump::solver::{Drive, Model, Observer, Roadway, Sample, forced_response};
use bridgebump::vehicle::{Multibody, VehicleKind, VehicleParams};

fn drive(profile: &Profile, speed: f64, lead: f64, duration: f64) -> Drive {
    common::drive(
        profile,
        Direction::Down,
        speed,
        lead,
        Some(duration),
        bridgebump::solver::TireContact::Linear,
    )
}

fn evaluate(kind: VehicleKind, p: &VehicleParams, d: &Drive) -> bridgebump::ride::RunMetrics {
    let model = Model::new(Multibody::preset(kind, p), Roadway::default(), 1e-3).unwrap();
    let mut ev = Evaluator::new(model, ComfortOptions::default()).unwrap();
    ev.evaluate(d).unwrap()
}

/// Counts the samples an observer receives.
struct Count(usize, usize);
impl Observer for Count {
    fn start(&mut self, n: usize, _dt: f64) {
        self.1 = n;
    }
    fn sample(&mut self, _s: &Sample<'_>) {
        self.0 += 1;
    }
}

#[test]
fn small_pitch_inertia_converges_to_the_massless_pitch() {
    // Step 10 mm at 25 m/s, lead-in 1 m, rigid: the J → 0 limit is the
    // J = 0 model. The pitch mode's time scale ~ J/(c·lever²) is far below
    // dt for J ≤ 1e-2, so the answers must agree to the J-order term.
    let profile = Profile::step(0.01, 0.0);
    let d = drive(&profile, 25.0, 1.0, 4.0);
    let mut p = VehicleParams::paper_truck();
    p.j = 0.0;
    let r0 = evaluate(VehicleKind::FiveDof, &p, &d);
    assert!(r0.mtvv_m_s2 > 0.3, "J = 0 MTVV {}", r0.mtvv_m_s2);
    for j in [1e-2, 5e-3, 1e-3, 5e-4, 1e-4, 1e-5] {
        p.j = j;
        let model = Model::new(
            Multibody::preset(VehicleKind::FiveDof, &p),
            Roadway::default(),
            1e-3,
        )
        .unwrap();
        let mut c = Count(0, 0);
        let n = bridgebump::solver::simulate(&model, &d, &mut c).unwrap();
        assert_eq!(c.0, n, "J = {j}: samples delivered");
        assert_eq!(c.1, n, "J = {j}: samples announced");
        let r = evaluate(VehicleKind::FiveDof, &p, &d);
        let rel = (r.mtvv_m_s2 / r0.mtvv_m_s2 - 1.0).abs();
        assert!(
            rel < 2e-3,
            "J = {j}: MTVV {} vs {} ({rel:e})",
            r.mtvv_m_s2,
            r0.mtvv_m_s2
        );
        let rf = (r.frequency_hz / r0.frequency_hz - 1.0).abs();
        assert!(
            rf < 1e-2,
            "J = {j}: frequency {} vs {}",
            r.frequency_hz,
            r0.frequency_hz
        );
        let rt = (r.max_tire_force_n / r0.max_tire_force_n - 1.0).abs();
        assert!(
            rt < 2e-3,
            "J = {j}: F_max {} vs {}",
            r.max_tire_force_n,
            r0.max_tire_force_n
        );
    }
}

#[test]
fn slab_with_tiny_pitch_inertia_matches_the_massless_pitch() {
    let profile = Profile::slab(0.005, 10.0, 0.0);
    let d = drive(&profile, 25.0, 1.0, 4.0);
    let mut p = VehicleParams::paper_truck();
    p.j = 0.0;
    let r0 = evaluate(VehicleKind::FiveDof, &p, &d);
    p.j = 1e-4;
    let r = evaluate(VehicleKind::FiveDof, &p, &d);
    assert!(
        (r.mtvv_m_s2 / r0.mtvv_m_s2 - 1.0).abs() < 2e-3,
        "{} vs {}",
        r.mtvv_m_s2,
        r0.mtvv_m_s2
    );
    assert!(
        (r.frequency_hz / r0.frequency_hz - 1.0).abs() < 1e-2,
        "{} vs {}",
        r.frequency_hz,
        r0.frequency_hz
    );
}

#[test]
fn symmetric_half_car_is_two_quarter_cars() {
    // b = d, equal axles and J = m·b·d: the body is two point masses m/2
    // over the axles, so each axle is a quarter car with sprung mass m/2
    // (exactly repeated eigenvalues). The seat point at lever a is the
    // linear interpolation of the two, the rear one delayed by L/v.
    let mut p = VehicleParams::paper_truck();
    p.b = 1.75;
    p.d = 1.75;
    p.m3 = p.m2;
    p.k4 = p.k2;
    p.c4 = p.c2;
    p.k5 = p.k3;
    p.c5 = p.c3;
    p.j = p.m * p.b * p.d;
    let l = p.b + p.d;
    let v = 25.0; // L/v = 0.14 s = 140 samples
    let profile = Profile::step(0.01, 0.0);
    let d = drive(&profile, v, 0.0, 4.0);
    let half = evaluate(VehicleKind::HalfCar, &p, &d);

    let q_model = Model::new(
        Multibody::preset(VehicleKind::QuarterCar, &p),
        Roadway::default(),
        1e-3,
    )
    .unwrap();
    let q = forced_response(&q_model, &d).unwrap();
    let aq = q.get("rider_acc_m_s2").unwrap();
    let delay = (l / v / 1e-3).round() as usize;
    let (wf, wr) = ((p.a + p.b) / l, (p.d - p.a) / l);
    let seat: Vec<f64> = (0..aq.len())
        .map(|k| wf * aq[k] + if k >= delay { wr * aq[k - delay] } else { 0.0 })
        .collect();
    let mut an = Analyser::new(ComfortOptions::default(), 1e-3).unwrap();
    let reference = an.analyse(&seat);
    let rel = (half.mtvv_m_s2 / reference.weighted.mtvv_m_s2 - 1.0).abs();
    assert!(half.mtvv_m_s2 > 0.1, "MTVV {}", half.mtvv_m_s2);
    assert!(
        rel < 5e-3,
        "MTVV {} vs two quarter cars {}",
        half.mtvv_m_s2,
        reference.weighted.mtvv_m_s2
    );
    let peak = seat.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!((half.peak_rider_acceleration_m_s2 / peak - 1.0).abs() < 1e-6);
}

fn recorded_rider(
    kind: VehicleKind,
    p: &VehicleParams,
    roadway: Roadway,
    d: &Drive,
    dt: f64,
) -> Vec<f64> {
    let model = Model::new(Multibody::preset(kind, p), roadway, dt).unwrap();
    forced_response(&model, d)
        .unwrap()
        .get("rider_acc_m_s2")
        .unwrap()
        .to_vec()
}

#[test]
fn exact_weighting_does_not_alias_a_stiff_seat_point() {
    // A half-car seat point with J = 0.5 kg·m² has acceleration spikes ~10 µs
    // wide that a 1 ms record aliases. The exact weighting at 1 ms must agree
    // with a second method: the sampled ISO filter on a 20 µs record.
    let mut p = VehicleParams::paper_truck();
    p.j = 0.5;
    let roadway = Roadway {
        stiffness_n_m: Some(3.005e7),
        ..Roadway::default()
    };
    let profile = Profile::slab(0.00191, 11.504, 0.0);
    let d = common::drive(
        &profile,
        Direction::Up,
        10.239,
        0.0,
        Some(6.0),
        bridgebump::solver::TireContact::Linear,
    );
    let model = Model::new(Multibody::preset(VehicleKind::HalfCar, &p), roadway, 1e-3).unwrap();
    let mut ev = Evaluator::new(model, ComfortOptions::default()).unwrap();
    let exact = ev.evaluate(&d).unwrap();
    let fine_dt = 2e-5;
    let fine = recorded_rider(VehicleKind::HalfCar, &p, roadway, &d, fine_dt);
    let mut an = Analyser::new(ComfortOptions::default(), fine_dt).unwrap();
    let reference = an.analyse(&fine).weighted.mtvv_m_s2;
    let rel = (exact.mtvv_m_s2 / reference - 1.0).abs();
    assert!(
        rel < 5e-3,
        "MTVV at 1 ms {} vs sampled filter at 20 µs {reference}",
        exact.mtvv_m_s2
    );
    // The sampled filter at 1 ms (what the weighting did before) is far off here.
    let coarse = recorded_rider(VehicleKind::HalfCar, &p, roadway, &d, 1e-3);
    let mut an = Analyser::new(ComfortOptions::default(), 1e-3).unwrap();
    let aliased = an.analyse(&coarse).weighted.mtvv_m_s2;
    assert!(
        (aliased / reference - 1.0).abs() > 0.05,
        "aliased {aliased} vs {reference}"
    );
}

#[test]
fn weighting_through_a_feedthrough_jump_matches_the_small_inertia_limit() {
    // With J = 0 the half-car's seat acceleration has a direct term in the
    // road's rate (a = C z + D ξ + E ξ̇): at the step it carries a Dirac E·Δ
    // whose weighted response is the filter state's jump Bf·E·Δ. With a
    // small J > 0 there is no feedthrough: the spike is resolved by the
    // continuous dynamics. The two must agree to the order of J.
    let profile = Profile::step(0.01, 0.0);
    let d = drive(&profile, 20.0, 0.5, 4.0);
    let mut p = VehicleParams::paper_truck();
    p.j = 0.0;
    let r0 = evaluate(VehicleKind::HalfCar, &p, &d);
    p.j = 1e-3;
    let rj = evaluate(VehicleKind::HalfCar, &p, &d);
    let rel = (r0.mtvv_m_s2 / rj.mtvv_m_s2 - 1.0).abs();
    assert!(r0.mtvv_m_s2 > 0.05, "MTVV {}", r0.mtvv_m_s2);
    assert!(
        rel < 2e-3,
        "J = 0: {} vs J = 1e-3: {}",
        r0.mtvv_m_s2,
        rj.mtvv_m_s2
    );
    let rel = (r0.vdv_m_s1_75 / rj.vdv_m_s1_75 - 1.0).abs();
    assert!(
        rel < 2e-3,
        "VDV J = 0: {} vs J = 1e-3: {}",
        r0.vdv_m_s1_75,
        rj.vdv_m_s1_75
    );
}

#[test]
fn largest_tire_force_after_a_jump_does_not_depend_on_the_lead_in() {
    // Driving up a 20 mm step the rear tire force peaks at the jump instant
    // (a one-sided limit), which falls between samples for most lead-ins.
    // Reference: the largest force of a 10 µs record.
    let p = VehicleParams::paper_truck();
    let profile = Profile::step(0.02, 0.0);
    let up = |lead: f64| {
        common::drive(
            &profile,
            Direction::Up,
            25.0,
            lead,
            Some(3.0),
            bridgebump::solver::TireContact::Linear,
        )
    };
    let fine = {
        let model = Model::new(
            Multibody::preset(VehicleKind::FiveDof, &p),
            Roadway::default(),
            1e-5,
        )
        .unwrap();
        let r = forced_response(&model, &up(0.0)).unwrap();
        let f = |n: &str| {
            r.get(n)
                .unwrap()
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
        };
        f("tire_force_front_n").max(f("tire_force_rear_n"))
    };
    for lead in [0.0, 0.0137, 0.3, 1.2345, 2.0] {
        let m = evaluate(VehicleKind::FiveDof, &p, &up(lead));
        let rel = (m.max_tire_force_n / fine - 1.0).abs();
        assert!(
            rel < 2e-4,
            "lead-in {lead}: F_max {} vs {fine} ({rel:e})",
            m.max_tire_force_n
        );
    }
}

/// Collects every output of every sample; `dense` forces the dense path.
struct Outs {
    dense: bool,
    v: Vec<f64>,
}

impl Observer for Outs {
    fn wants_state(&self) -> bool {
        self.dense
    }
    fn sample(&mut self, s: &Sample<'_>) {
        self.v.extend_from_slice(s.out);
    }
}

fn log_uniform(lo: f64, hi: f64) -> impl proptest::strategy::Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

fn damping() -> impl proptest::strategy::Strategy<Value = f64> {
    proptest::prop_oneof![proptest::strategy::Just(0.0), log_uniform(1.0, 1e6)]
}

use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("BRIDGEBUMP_VEHICLE_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64)
    ))]

    /// Random vehicles over the documented ranges (masses 1e-2…1e5 kg, J
    /// 1e-4…1e6 kg·m², stiffnesses 1e2…1e8 N/m, dampings 0 or 1…1e6 N·s/m,
    /// lever arms 0.1…10 m; a third of them exactly symmetric): the solver's
    /// modal path (or its dense fallback) with the Wk filter appended equals
    /// the dense exact step at dt/10 on every sample, to 1e-3 of the largest
    /// output (5 times tighter than the 0.5 % a force must meet). Both are
    /// exact up to the rounding of their matrix exponentials and eigenvectors,
    /// which grows with the stiffness: with balancing (docs/model.md §3) 3000
    /// cases pass; the worst seen, 1.9e-4, has a pitch eigenvalue near
    /// −8.6e10 1/s (J = 2.6e-4 kg·m² on a 9.6e5 N·s/m damper 4.8 m out).
    /// Without balancing a 0.02 kg body on a 1.3e5 N·s/m damper was 5.5e-3 off.
    #[test]
    fn random_vehicles_match_the_dense_reference(
        m in proptest::collection::vec(log_uniform(1e-2, 1e5), 4),
        j in log_uniform(1e-4, 1e6),
        k in proptest::collection::vec(log_uniform(1e2, 1e8), 5),
        c in proptest::collection::vec(damping(), 5),
        lever in proptest::collection::vec(log_uniform(0.1, 10.0), 3),
        symmetric in 0usize..3,
        kind in 0usize..4,
        slab in proptest::bool::ANY,
    ) {
        let mut p = VehicleParams {
            m1: m[0], m2: m[1], m3: m[2], m: m[3], j,
            k1: k[0], k2: k[1], k3: k[2], k4: k[3], k5: k[4],
            c1: c[0], c2: c[1], c3: c[2], c4: c[3], c5: c[4],
            a: lever[0], b: lever[1], d: lever[2],
        };
        if symmetric == 0 {
            p.d = p.b;
            p.m3 = p.m2; p.k4 = p.k2; p.c4 = p.c2; p.k5 = p.k3; p.c5 = p.c3;
            p.j = p.m * p.b * p.d;
        }
        let kind = VehicleKind::ALL[kind];
        let profile = if slab { Profile::slab(0.004, 8.0, 0.0) } else { Profile::step(0.01, 0.0) };
        let filters = vec![bridgebump::comfort::Weighting::Wk.rider_filter()];
        let build = |dt: f64| Model::with_rider_filters(Multibody::preset(kind, &p), Roadway::default(), dt, filters.clone());
        let (Ok(model), Ok(fine)) = (build(1e-3), build(1e-4)) else {
            return Ok(()); // refused with an error (e.g. an undamped massless DOF): not silently wrong
        };
        let d = drive(&profile, 20.0, 0.7, 2.0);
        // Reference: the dense exact step at a tenth of dt, every tenth sample.
        let mut a = Outs { dense: true, v: Vec::new() };
        let mut b = Outs { dense: false, v: Vec::new() };
        let ra = bridgebump::solver::simulate(&fine, &d, &mut a);
        let rb = bridgebump::solver::simulate(&model, &d, &mut b);
        prop_assert_eq!(ra.is_ok(), rb.is_ok());
        let n_out = fine.config(0).out_matrix.nrows();
        let reference: Vec<f64> = a.v.chunks_exact(n_out).step_by(10).flatten().copied().collect();
        prop_assert_eq!(reference.len(), b.v.len());
        let a = Outs { dense: true, v: reference };
        let scale = a.v.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        prop_assume!(scale.is_finite());
        let diff = a.v.iter().zip(&b.v).fold(0.0f64, |s, (x, y)| s.max((x - y).abs()));
        prop_assert!(diff <= 1e-3 * scale, "{:?} {:?}: {:e} of {:e}", kind, p, diff, scale);
    }
}

#[test]
fn largest_tire_force_between_samples_is_refined() {
    // A light, undamped axle (20 kg, 42 Hz) on a light body, up a short
    // steep slab: the kink at its foot starts a 42 Hz force oscillation
    // that peaks between samples. Reference: the largest force of a 10 µs
    // record. The sampled maximum at 1 ms is off by ~(ω·dt)²/8 of the
    // oscillation; the parabola through the extreme sample and its
    // neighbours by O((ω·dt)⁴).
    let mut p = VehicleParams::paper_truck();
    p.m2 = 20.0;
    p.m = 400.0;
    p.c2 = 0.0;
    p.c3 = 0.0;
    let profile = Profile::slab(0.04, 2.0, 0.0);
    let d = common::drive(
        &profile,
        Direction::Up,
        30.0,
        0.3,
        Some(0.5),
        bridgebump::solver::TireContact::Linear,
    );
    let record_max = |dt: f64| {
        let model = Model::new(
            Multibody::preset(VehicleKind::QuarterCar, &p),
            Roadway::default(),
            dt,
        )
        .unwrap();
        let r = forced_response(&model, &d).unwrap();
        r.get("tire_force_front_n")
            .unwrap()
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let fine = record_max(1e-5);
    let sampled = record_max(1e-3);
    let m = evaluate(VehicleKind::QuarterCar, &p, &d);
    let static_n = m.tire_static_force_n[0];
    let (dyn_fine, dyn_sampled, dyn_refined) = (
        fine - static_n,
        sampled - static_n,
        m.max_tire_force_n - static_n,
    );
    let err_sampled = (dyn_sampled / dyn_fine - 1.0).abs();
    let err_refined = (dyn_refined / dyn_fine - 1.0).abs();
    // Here the sampled peak is 1.0e-4 low, the refined one 3.6e-6.
    assert!(
        err_refined < 2e-5,
        "refined dynamic peak {dyn_refined} vs {dyn_fine} ({err_refined:e}); sampled {err_sampled:e}"
    );
    assert!(
        err_sampled > 5.0 * err_refined,
        "refined {err_refined:e} not clearly better than sampled {err_sampled:e}"
    );
}
