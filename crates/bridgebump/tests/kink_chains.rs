//! The kink chains of measured roads (docs/model.md §3.3) against the
//! per-interval path they replace: 50 random measured roads — ISO 8608
//! classes A to E, spacings from 10 mm to 250 mm, with and without a bump at
//! a joint, three vehicles, unilateral and linear contact, 30 to 130 km/h —
//! give the same answers to 1e-6 relative (MTVV, F_max, each tire's least
//! force, airborne time, the contact margin, the peak rider acceleration,
//! MSDV, the vibration frequency). The rough ones leave the road, so the
//! chains' hand-back to the per-interval path around each take-off and
//! landing is exercised too.

use bridgebump::measured::{MeasuredProfile, Track};
use bridgebump::ride::RunMetrics;
use bridgebump::roughness::synth::{Roughness, synthesize};
use bridgebump::scenario::Scenario;

/// A small deterministic generator (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[(self.next() % xs.len() as u64) as usize]
    }
}

/// Relative difference, with `floor` as the scale of quantities near zero.
fn rel(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(floor)
}

/// The largest relative difference of the two runs' answers (asserted ≤ 1e-6).
fn compare(case: usize, what: &str, a: &RunMetrics, b: &RunMetrics) -> f64 {
    let mut worst: Vec<(&str, f64)> = vec![
        ("mtvv", rel(a.mtvv_m_s2, b.mtvv_m_s2, 1e-9)),
        ("F_max", rel(a.max_tire_force_n, b.max_tire_force_n, 1.0)),
        (
            "contact margin",
            rel(a.contact_margin, b.contact_margin, 1e-3),
        ),
        (
            "peak rider acceleration",
            rel(
                a.peak_rider_acceleration_m_s2,
                b.peak_rider_acceleration_m_s2,
                1e-9,
            ),
        ),
        ("frequency", rel(a.frequency_hz, b.frequency_hz, 1e-9)),
    ];
    if let (Some(x), Some(y)) = (a.msdv_m_s1_5, b.msdv_m_s1_5) {
        worst.push(("msdv", rel(x, y, 1e-9)));
    }
    for i in 0..a.tire_min_force_n.len() {
        let scale = a.tire_static_force_n[i];
        worst.push((
            "tire min force",
            rel(a.tire_min_force_n[i], b.tire_min_force_n[i], scale),
        ));
        worst.push((
            "airborne time",
            rel(a.airborne_time_s[i], b.airborne_time_s[i], 1e-3),
        ));
    }
    assert_eq!(a.take_offs, b.take_offs, "case {case} ({what}): take-offs");
    let mut largest = 0.0f64;
    for (name, r) in worst {
        assert!(r <= 1e-6, "case {case} ({what}): {name} differs by {r:e}");
        largest = largest.max(r);
    }
    largest
}

#[test]
fn chains_equal_the_per_interval_path_on_50_random_measured_roads() {
    let mut rng = Rng(20261218);
    let dir = tempfile::tempdir().unwrap();
    let (mut lifted, mut largest) = (0, 0.0f64);
    for case in 0..50 {
        let class = *rng.pick(&["A", "B", "C", "D", "E"]);
        let dx = *rng.pick(&[0.01, 0.025, 0.05, 0.1, 0.25]);
        let length_m = 120.0;
        let n = (length_m / dx) as usize + 1;
        let r = Roughness::class("--class", class).unwrap();
        let bump_m = if rng.next().is_multiple_of(2) {
            rng.uniform(0.0, 0.04)
        } else {
            0.0
        };
        let tracks = (0..2)
            .map(|t| {
                let mut z = synthesize(&r, n, dx, rng.next() % 1000 + t).unwrap();
                for (k, zk) in z.iter_mut().enumerate() {
                    if k as f64 * dx >= 60.0 {
                        *zk -= bump_m;
                    }
                }
                Track {
                    name: ["left", "right"][t as usize].into(),
                    z_m: z,
                }
            })
            .collect();
        let p = MeasuredProfile {
            start_m: 0.0,
            dx_m: dx,
            tracks,
            title: format!("class {class}"),
            metadata: Vec::new(),
        };
        let path = dir.path().join(format!("road{case}.erd"));
        p.write(&path, true).unwrap();
        let vehicle = *rng.pick(&["five-dof", "half-car", "quarter-car"]);
        let contact = *rng.pick(&["unilateral", "unilateral", "linear"]);
        let speed = rng.uniform(30.0, 130.0);
        let sc = Scenario {
            profile: Some(path),
            track: Some(rng.pick(&["left", "right"]).to_string()),
            vehicle: Some(vehicle.into()),
            tire_contact: Some(contact.into()),
            speed_kmh: Some(speed),
            joint_m: Some(60.0),
            ..Default::default()
        };
        let what = format!(
            "class {class}, dx {dx} m, bump {bump_m:.3} m, {vehicle}, {contact}, {speed:.0} km/h"
        );
        let case_ = sc.resolve().unwrap();
        let drive = case_.drive();
        let mut ev = case_.evaluator(true).unwrap();
        let chained = ev.evaluate(&drive).unwrap();
        ev.model.kink_chains = false;
        let per_interval = ev.evaluate(&drive).unwrap();
        largest = largest.max(compare(case, &what, &per_interval, &chained));
        if chained.lift_off {
            lifted += 1;
        }
    }
    eprintln!("50 roads, {lifted} leaving the road: largest relative difference {largest:.1e}");
    // The set holds crossings where a wheel leaves the road.
    assert!(lifted >= 3, "only {lifted} of 50 cases leave the road");
}
