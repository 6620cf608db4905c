//! Benchmarks of measured profiles: the ride indices of a 500 m two-track
//! profile at 25 mm, and the five-dof truck driving 1 km of one at 100 km/h.

use bridgebump::measured::{MeasuredProfile, Track};
use bridgebump::roughness::synth::{Roughness, synthesize};

fn main() {
    divan::main();
}

/// A two-track ISO 8608 class B profile of `length_m` at 25 mm.
fn road(length_m: f64) -> MeasuredProfile {
    let r = Roughness::class("--class", "B").unwrap();
    let dx = 0.025;
    let n = (length_m / dx).round() as usize + 1;
    MeasuredProfile {
        start_m: 0.0,
        dx_m: dx,
        tracks: vec![
            Track {
                name: "left".into(),
                z_m: synthesize(&r, n, dx, 1).unwrap(),
            },
            Track {
                name: "right".into(),
                z_m: synthesize(&r, n, dx, 2).unwrap(),
            },
        ],
        title: "class B".into(),
        metadata: Vec::new(),
    }
}

/// `iri` of 500 m, two tracks at 25 mm (20 001 samples each): IRI, MRI,
/// HRI in 0.1 mi segments and the continuous index over 25 ft.
#[divan::bench]
fn iri_500m_two_tracks(bencher: divan::Bencher) {
    let p = road(500.0);
    bencher.bench_local(|| {
        let ix =
            bridgebump::roughness::indices::indices(&p, Some(160.9344), Some(7.62), None).unwrap();
        divan::black_box(ix.overall.mri_m_km)
    });
}

/// `run --profile FILE.erd --track left` over 1 km at 100 km/h, dt 1 ms (36 s,
/// 36 001 samples): the footprint envelope's road, Wk, MTVV, MSDV, frequency.
#[divan::bench]
fn run_measured_1km(bencher: divan::Bencher) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("km.erd");
    road(1000.0).write(&path, true).unwrap();
    let sc = bridgebump::scenario::Scenario {
        profile: Some(path),
        track: Some("left".into()),
        speed_kmh: Some(100.0),
        duration_s: Some(36.0),
        ..Default::default()
    };
    let case = sc.resolve().unwrap();
    let drive = case.drive();
    let mut ev = case.evaluator(true).unwrap();
    bencher.bench_local(|| divan::black_box(ev.evaluate(&drive).unwrap().mtvv_m_s2));
}
