//! Cases on which the modal stepping declines its basis (nearly or exactly
//! repeated eigenvalues, very stiff pitch), each against an independent
//! reference: the J = 0 limit (a different formulation: a first-order
//! pitch equation), and the decoupling of a symmetric half-car into two
//! quarter cars.

use bridgebump::comfort::{Analyser, ComfortOptions};
use bridgebump::profile::{Direction, Profile};
use bridgebump::ride::Evaluator;
use bridgebump::solver::{Drive, Model, Observer, Roadway, Sample, StepImpulse, forced_response};
use bridgebump::vehicle::{Multibody, VehicleKind, VehicleParams};

fn drive(profile: &Profile, speed: f64, lead: f64, duration: f64) -> Drive {
    Drive {
        travel: profile.travel(Direction::Down),
        speed_m_s: speed,
        lead_in_m: lead,
        duration_s: Some(duration),
        step_impulse: StepImpulse::Include,
    }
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
    let d = Drive {
        travel: profile.travel(Direction::Up),
        speed_m_s: 10.239,
        lead_in_m: 0.0,
        duration_s: Some(6.0),
        step_impulse: StepImpulse::Include,
    };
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
    let up = |lead: f64| Drive {
        travel: profile.travel(Direction::Up),
        speed_m_s: 25.0,
        lead_in_m: lead,
        duration_s: Some(3.0),
        step_impulse: StepImpulse::Include,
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
