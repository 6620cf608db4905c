//! Benchmarks of measured profiles: the ride indices of a 500 m two-track
//! profile at 25 mm, the five-dof truck driving 1 km of one at 100 km/h,
//! and the assessment of one bridge end.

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

/// The drive and the evaluator of `run --profile FILE.erd --track left` over
/// 1 km at 100 km/h, dt 1 ms (36 s, 36 001 samples): the footprint
/// envelope's road, Wk, MTVV, MSDV, frequency.
fn km_run() -> (bridgebump::solver::Drive, bridgebump::ride::Evaluator) {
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
    (case.drive(), case.evaluator(true).unwrap())
}

/// The crossing of [`km_run`] (the kink chains on, the default).
#[divan::bench]
fn run_measured_1km(bencher: divan::Bencher) {
    let (drive, mut ev) = km_run();
    bencher.bench_local(|| divan::black_box(ev.evaluate(&drive).unwrap().mtvv_m_s2));
}

/// `run_measured_1km` stepped interval by interval (the kink chains off):
/// the path the chains replace, for the ratio in docs/benchmarks.md.
#[divan::bench]
fn run_measured_1km_per_interval(bencher: divan::Bencher) {
    let (drive, mut ev) = km_run();
    ev.model.kink_chains = false;
    bencher.bench_local(|| divan::black_box(ev.evaluate(&drive).unwrap().mtvv_m_s2));
}

/// What `run --profile km.csv --speed-kmh 100` does after starting: read a
/// 1 km class-B CSV at 25 mm (40 001 rows, one track), envelope (footprint)
/// and simplify the road, build the model and drive it (five-dof,
/// unilateral, the default record of 41 s: Wk, MTVV, MSDV, frequency). The
/// issue's target for the whole command is 50 ms.
#[divan::bench]
fn run_command_1km_csv(bencher: divan::Bencher) {
    use std::io::Write;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("km.csv");
    {
        let p = road(1000.0);
        let mut w = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
        writeln!(w, "station_m,z_m").unwrap();
        for (k, z) in p.tracks[0].z_m.iter().enumerate() {
            writeln!(w, "{},{z}", k as f64 * p.dx_m).unwrap();
        }
    }
    let sc = bridgebump::scenario::Scenario {
        profile: Some(path),
        speed_kmh: Some(100.0),
        ..Default::default()
    };
    bencher.bench_local(|| {
        let case = sc.resolve().unwrap();
        let mut ev = case.evaluator(true).unwrap();
        divan::black_box(ev.evaluate(&case.drive()).unwrap().mtvv_m_s2)
    });
}

/// `assess` of one bridge end: 200 m of class B at 25 mm with a 15 mm step
/// and 40 mm of slab settlement over 8 m at station 100 m; the fit, the
/// indices, and the remaining allowable settlement at the default 5 speeds
/// in both directions (five-dof, unilateral, footprint).
#[divan::bench]
fn assess_bridge_end(bencher: divan::Bencher) {
    use bridgebump::assess::{JointSpec, Options, ShapeFit, Side};
    let mut p = road(200.0);
    let f = ShapeFit {
        a_m: 0.0,
        grade: 0.0,
        step_m: 0.015,
        slab_slope: 0.005,
        slab_length_m: 8.0,
        residual_rms_m: 0.0,
    };
    for t in &mut p.tracks {
        for (k, z) in t.z_m.iter_mut().enumerate() {
            *z += f.height_m(k as f64 * p.dx_m - 100.0);
        }
    }
    let case = bridgebump::scenario::Scenario {
        tire_envelope: Some("footprint".into()),
        ..Default::default()
    }
    .resolve()
    .unwrap();
    let j = [JointSpec {
        station_m: 100.0,
        bridge: Side::Before,
    }];
    let cr = bridgebump::design::Criteria::default();
    let o = Options::default();
    bencher.bench_local(|| {
        let a = bridgebump::assess::assess(&p, &j, &case, &cr, &o).unwrap();
        divan::black_box(a[0].remaining_allowable_settlement_m)
    });
}

/// `run --profile` of a 10 M-sample CSV (10 km at 1 mm, two tracks) driven
/// for 3 s at 120 km/h: reading the whole file, then enveloping and
/// simplifying only the driven stretch (target ≤ 5 s, ≤ 1.2 GB; the issue
/// "Real profiles in" measured 108 s and 2 GB before the stretch was cut).
#[divan::bench(sample_count = 3, sample_size = 1)]
fn run_10m_sample_csv_for_3s(bencher: divan::Bencher) {
    use std::io::Write;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.csv");
    {
        let mut w = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
        writeln!(w, "station_m,left_mm,right_mm").unwrap();
        let r = Roughness::class("--class", "B").unwrap();
        let z = synthesize(&r, 1 << 20, 0.001, 3).unwrap();
        for k in 0..10_000_001usize {
            let h = z[k % z.len()] * 1e3;
            writeln!(w, "{:.3},{h:.4},{:.4}", k as f64 * 0.001, -h).unwrap();
        }
    }
    let sc = bridgebump::scenario::Scenario {
        profile: Some(path),
        joint_m: Some(5000.0),
        duration_s: Some(3.0),
        ..Default::default()
    };
    bencher.bench_local(|| {
        let case = sc.resolve().unwrap();
        let mut ev = case.evaluator(true).unwrap();
        divan::black_box(ev.evaluate(&case.drive()).unwrap().mtvv_m_s2)
    });
}
