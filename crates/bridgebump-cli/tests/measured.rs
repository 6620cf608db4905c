//! Measured profiles: CSV and ERD (text and binary) read, written and read
//! back; bad files refused with the file and the line or field; the IRI the
//! same from every format.

use bridgebump::measured::{MeasuredProfile, Track};
use bridgebump::roughness::iri::iri_m_km;

fn sample(n: usize, dx: f64) -> MeasuredProfile {
    // Two tracks of a reproducible rough road: a sum of sines, mm-scale.
    let z = |i: usize, ph: f64| {
        let x = i as f64 * dx;
        0.003 * (x * 0.9 + ph).sin()
            + 0.001 * (x * 4.1 + 2.0 * ph).sin()
            + 0.0004 * (x * 17.0).cos()
    };
    MeasuredProfile {
        start_m: 12.5,
        dx_m: dx,
        tracks: vec![
            Track {
                name: "left".into(),
                z_m: (0..n).map(|i| z(i, 0.0)).collect(),
            },
            Track {
                name: "right".into(),
                z_m: (0..n).map(|i| z(i, 1.0)).collect(),
            },
        ],
        title: "synthetic test road".into(),
        metadata: Vec::new(),
    }
}

#[test]
fn csv_and_erd_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let p = sample(2000, 0.25);
    // CSV: shortest round-trip formatting, so values come back exactly.
    let csv = dir.path().join("p.csv");
    p.write(&csv, false).unwrap();
    let c = MeasuredProfile::read(&csv).unwrap();
    assert_eq!(c.tracks, p.tracks);
    assert!((c.dx_m - p.dx_m).abs() < 1e-12 && (c.start_m - p.start_m).abs() < 1e-9);
    // Text ERD: 10 significant digits.
    let erd = dir.path().join("t.erd");
    p.write(&erd, false).unwrap();
    let e = MeasuredProfile::read(&erd).unwrap();
    assert_eq!(e.title, p.title);
    for (a, b) in e.tracks.iter().zip(&p.tracks) {
        assert_eq!(a.name, b.name);
        for (x, y) in a.z_m.iter().zip(&b.z_m) {
            assert!((x - y).abs() <= 5e-10 * y.abs().max(1e-12), "{x} vs {y}");
        }
    }
    // Binary ERD: 4-byte floats; written again and read back, identical to the bit.
    let bin = dir.path().join("b.erd");
    p.write(&bin, true).unwrap();
    assert!(dir.path().join("b.bin").is_file());
    let b1 = MeasuredProfile::read(&bin).unwrap();
    let bin2 = dir.path().join("b2.erd");
    b1.write(&bin2, true).unwrap();
    let b2 = MeasuredProfile::read(&bin2).unwrap();
    for (t1, t2) in b1.tracks.iter().zip(&b2.tracks) {
        assert!(
            t1.z_m
                .iter()
                .zip(&t2.z_m)
                .all(|(x, y)| x.to_bits() == y.to_bits())
        );
    }
    // The IRI the same from every format (binary: f32 heights, 6e-8 relative).
    for t in ["left", "right"] {
        let reference = iri_m_km(&p.track(t).unwrap().z_m, p.dx_m).unwrap();
        for q in [&c, &e, &b1] {
            let v = iri_m_km(&q.track(t).unwrap().z_m, q.dx_m).unwrap();
            assert!(
                (v / reference - 1.0).abs() < 1e-5,
                "{t}: {v} vs {reference}"
            );
        }
    }
}

#[test]
fn erd_headers_as_profilers_write_them() {
    let dir = tempfile::tempdir().unwrap();
    // A text file like a profiler's: 3 channels, inches, feet, LTPP-style names.
    let mut s = String::from(
        "ERDFILEV2.00\n      3,      4,     -1,      1,      5,       0.0820,     -1,\n",
    );
    s += "TITLE   LTPP section 123\n";
    s += "UNITSNAM in      in      in      \n";
    s += "SHORTNAM LEFT    RIGHT   CENTER  \n";
    s += "XUNITS  ft\nXSTART  100.0\nDATE    2024-05-01\nHISTORY made by a test\nHISTORY twice\nEND\n";
    s += "0.1 0.2 0.3\n0.1 0.2 0.3\n0.2 0.1 0.0\n0.0 0.0 0.0\n";
    let f = dir.path().join("run1.erd");
    std::fs::write(&f, &s).unwrap();
    let p = MeasuredProfile::read(&f).unwrap();
    assert_eq!(p.tracks.len(), 3);
    assert_eq!(p.track("left").unwrap().name, "LEFT");
    assert_eq!(p.track("rwp").unwrap().name, "RIGHT");
    assert!((p.dx_m - 0.082 * 0.3048).abs() < 1e-12);
    assert!((p.start_m - 30.48).abs() < 1e-12);
    assert!((p.tracks[0].z_m[2] - 0.2 * 0.0254).abs() < 1e-15);
    assert_eq!(
        p.metadata.iter().filter(|(k, _)| k == "HISTORY").count(),
        2,
        "unknown keywords kept"
    );
    // A count that disagrees, an unknown unit, a .bin of the wrong size.
    std::fs::write(&f, s.replace("      4,", "      5,")).unwrap();
    let e = MeasuredProfile::read(&f).unwrap_err().to_string();
    assert!(e.contains("run1.erd") && e.contains("records"), "{e}");
    std::fs::write(&f, s.replace("UNITSNAM in ", "UNITSNAM furlong")).unwrap();
    assert!(
        MeasuredProfile::read(&f)
            .unwrap_err()
            .to_string()
            .contains("unknown unit")
    );
    let hb = dir.path().join("run2.erd");
    std::fs::write(
        &hb,
        "ERDFILEV2.00\n2, -1, -1, 8, 1, 0.025000\nSHORTNAM L       R       \nEND\n",
    )
    .unwrap();
    std::fs::write(dir.path().join("run2.bin"), [0u8; 12]).unwrap();
    let e = MeasuredProfile::read(&hb).unwrap_err().to_string();
    assert!(
        e.contains("run2.bin") && e.contains("8-byte records"),
        "{e}"
    );
    // NREC = -1: read to the end; the data also found as NAME.erd.bin.
    std::fs::remove_file(dir.path().join("run2.bin")).unwrap();
    let data: Vec<u8> = [0.001f32, 0.002, 0.003, 0.004]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    std::fs::write(dir.path().join("run2.erd.bin"), data).unwrap();
    let p = MeasuredProfile::read(&hb).unwrap();
    assert_eq!(p.len(), 2);
    assert_eq!(p.tracks[1].z_m[1], 0.004f32 as f64);
}

#[test]
fn csv_profiles_in_feet_and_inches_and_bad_ones() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("p.csv");
    std::fs::write(
        &f,
        "\u{feff}# surveyed 2024\nstation_ft;left_in;right_in\n0;0.1;0.2\n0.5;;0.3\n1.0;0.2;NaN\n",
    )
    .unwrap();
    let p = MeasuredProfile::read(&f).unwrap();
    assert!((p.dx_m - 0.1524).abs() < 1e-12);
    assert!((p.tracks[0].z_m[0] - 0.00254).abs() < 1e-15);
    assert_eq!(
        p.gaps(),
        vec![("left".to_string(), 1), ("right".to_string(), 1)]
    );
    std::fs::write(&f, "x_m,z_m\n0,0\n1,0\n2.5,0\n3.5,0\n").unwrap();
    let e = MeasuredProfile::read(&f).unwrap_err().to_string();
    assert!(e.contains("line 4") && e.contains("even spacing"), "{e}");
    std::fs::write(&f, "x_m,z_furlong\n0,0\n1,0\n").unwrap();
    assert!(
        MeasuredProfile::read(&f)
            .unwrap_err()
            .to_string()
            .contains("unknown unit")
    );
    std::fs::write(&f, "x_m,z_m\n0,0\n1,abc\n").unwrap();
    let e = MeasuredProfile::read(&f).unwrap_err().to_string();
    assert!(e.contains("line 3") && e.contains("abc"), "{e}");
}

#[test]
fn a_single_step_accumulates_3_44_times_its_height() {
    // ASTM E1926 / Sayers: over a long flat profile a step of height h
    // accumulates a rectified slope ∫RS dx ≈ 3.44·h with the 250 mm moving
    // average (3.46·h without it, at 0.25 m samples).
    use bridgebump::roughness::iri::rectified_slope;
    let h = 0.01;
    for (dx, factor) in [(0.025, 3.44), (0.25, 3.46)] {
        let n = (300.0 / dx) as usize;
        let z: Vec<f64> = (0..n)
            .map(|i| if i as f64 * dx >= 100.0 { h } else { 0.0 })
            .collect();
        let rs = rectified_slope(&z, dx).unwrap();
        let acc = rs.iter().sum::<f64>() * dx;
        assert!(
            (acc / (factor * h) - 1.0).abs() < 5e-3,
            "dx {dx}: {acc} vs {factor}·h"
        );
    }
}

#[test]
fn iri_command_json_follows_the_contract() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("p.csv");
    let p = sample(4001, 0.05); // 200 m
    p.write(&f, false).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_bridgebump"))
        .args([
            "iri",
            "--input",
            f.to_str().unwrap(),
            "--segment",
            "30m",
            "--continuous",
            "25ft",
            "--alr",
            "1m/km",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["tracks"], serde_json::json!(["left", "right"]));
    assert_eq!(v["sample_interval_m"], 0.05);
    let segs = v["segments"].as_array().unwrap();
    assert_eq!(segs.len(), 7, "6 of 30 m and a partial one of 20 m");
    assert_eq!(segs[0]["start_m"], 12.5);
    assert!(segs[6]["partial"].as_bool().unwrap() && !segs[0]["partial"].as_bool().unwrap());
    // The overall IRI is the library's; MRI is the mean of left and right.
    let left = iri_m_km(&p.track("left").unwrap().z_m, 0.05).unwrap();
    let right = iri_m_km(&p.track("right").unwrap().z_m, 0.05).unwrap();
    assert!((v["overall"]["iri_m_km"]["left"].as_f64().unwrap() / left - 1.0).abs() < 1e-12);
    assert!((v["overall"]["mri_m_km"].as_f64().unwrap() - 0.5 * (left + right)).abs() < 1e-12);
    assert!(v["overall"]["hri_m_km"].as_f64().is_some());
    assert!((v["continuous"]["base_length_m"].as_f64().unwrap() - 7.6).abs() < 0.05);
    assert!(v["continuous"]["peak_m_km"]["left"].as_f64().unwrap() >= left * 0.99);
    assert!(v["localized_roughness"].as_array().is_some());
}

/// ISO 8608 synthesis and classification come back: over 20 seeds, a
/// class-C profile (1 km at 0.05 m) is classified C, its w = 2 fit is within
/// 25 % of the class centre (the class spans a factor 4) and 10 % on the
/// mean, and the free fit's waviness within 0.15 of 2.
#[test]
fn synthesised_class_comes_back() {
    use bridgebump::roughness::spectrum::{
        BAND_CYCLES_M, class_of, default_segment_samples, fit, welch,
    };
    use bridgebump::roughness::synth::{Roughness, synthesize};
    let r = Roughness::class("--class", "C").unwrap();
    let (n, dx) = (20_001, 0.05);
    let mut ratios = Vec::new();
    for seed in 0..20u64 {
        let z = synthesize(&r, n, dx, seed).unwrap();
        let s = welch(&z, dx, default_segment_samples(n)).unwrap();
        let f2 = fit(&s, BAND_CYCLES_M, Some(2.0)).unwrap();
        let ff = fit(&s, BAND_CYCLES_M, None).unwrap();
        assert_eq!(class_of(f2.gd_n0_m3), "C", "seed {seed}: {f2:?}");
        let ratio = f2.gd_n0_m3 / r.gd_n0_m3;
        assert!((ratio - 1.0).abs() < 0.25, "seed {seed}: {ratio}");
        assert!((ff.waviness - 2.0).abs() < 0.15, "seed {seed}: {ff:?}");
        ratios.push(ratio);
    }
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    assert!((mean - 1.0).abs() < 0.10, "{mean}");
}

/// An independent IRI: the Golden Car's equations in displacements
/// (k1 = 653, k2 = 63.3, c = 6, µ = 0.15 per unit sprung mass), integrated
/// with classical RK4 in 40 substeps a sample over the linearly interpolated
/// profile at 80 km/h, started moving steadily along the slope of the first
/// 11 m; the rectified slope |ż_s − ż_u|/v at every sample, averaged per
/// segment. Against `iri` on a 0.25 m profile (no moving average at 0.25 m):
/// 20 m and 100 m segments, from CSV, text ERD and binary ERD, within 0.5 %.
#[test]
fn iri_matches_an_independent_integration() {
    use bridgebump::roughness::synth::{Roughness, synthesize};
    let dx = 0.25;
    let n = 2001; // 500 m
    let r = Roughness::class("--class", "C").unwrap();
    let z = synthesize(&r, n, dx, 11).unwrap();
    let v = 80.0 / 3.6;
    let (k1, k2, c, mu) = (653.0, 63.3, 6.0, 0.15);
    let road = |x: f64| {
        let u = (x / dx).clamp(0.0, (n - 1) as f64);
        let k = (u.floor() as usize).min(n - 2);
        z[k] + (u - k as f64) * (z[k + 1] - z[k])
    };
    // y = [zs, vs, zu, vu]; the road y(x) with x = v·t.
    let f = |x: f64, y: [f64; 4]| -> [f64; 4] {
        let susp = k2 * (y[2] - y[0]) + c * (y[3] - y[1]);
        let tire = k1 * (road(x) - y[2]);
        [y[1], susp, y[3], (tire - susp) / mu]
    };
    let k11 = (11.0 / dx).round() as usize;
    let slope0 = (z[k11] - z[0]) / (k11 as f64 * dx);
    let mut y = [z[0], v * slope0, z[0], v * slope0];
    let mut rs = vec![0.0; n];
    let sub = 40;
    let h = dx / v / sub as f64;
    for (k, r) in rs.iter_mut().enumerate().skip(1) {
        for j in 0..sub {
            let x = ((k - 1) as f64 + j as f64 / sub as f64) * dx;
            let a = f(x, y);
            let add = |y: [f64; 4], d: [f64; 4], s: f64| {
                [
                    y[0] + s * d[0],
                    y[1] + s * d[1],
                    y[2] + s * d[2],
                    y[3] + s * d[3],
                ]
            };
            let b = f(x + 0.5 * h * v, add(y, a, 0.5 * h));
            let cc = f(x + 0.5 * h * v, add(y, b, 0.5 * h));
            let d = f(x + h * v, add(y, cc, h));
            for q in 0..4 {
                y[q] += h / 6.0 * (a[q] + 2.0 * b[q] + 2.0 * cc[q] + d[q]);
            }
        }
        *r = (y[1] - y[3]).abs() / v;
    }
    let dir = tempfile::tempdir().unwrap();
    let p = MeasuredProfile {
        start_m: 0.0,
        dx_m: dx,
        tracks: vec![Track {
            name: "left".into(),
            z_m: z.clone(),
        }],
        title: "class C, seed 11".into(),
        metadata: Vec::new(),
    };
    let files = [
        (dir.path().join("p.csv"), false),
        (dir.path().join("p.erd"), false),
        (dir.path().join("q.erd"), true),
    ];
    let mut worst: f64 = 0.0;
    for (path, binary) in &files {
        p.write(path, *binary).unwrap();
        let read = MeasuredProfile::read(path).unwrap();
        for seg in [20.0, 100.0] {
            let ix = bridgebump::roughness::indices::indices(&read, Some(seg), None, None).unwrap();
            let per = (seg / dx).round() as usize;
            for (j, s) in ix.segments.iter().enumerate() {
                // Sample k's value is that of the step from k to k + 1 (the
                // E1926 sum runs over the n − 1 steps): steps a..b of the segment.
                let (a, b) = (j * per, ((j + 1) * per).min(n - 1));
                let want = 1e3 * rs[a + 1..=b].iter().sum::<f64>() / (b - a) as f64;
                let got = s.iri_m_km["left"].unwrap();
                worst = worst.max((got / want - 1.0).abs());
                assert!(
                    (got / want - 1.0).abs() < 5e-3,
                    "{}: segment {j} of {seg} m: {got} vs {want}",
                    path.display()
                );
            }
        }
    }
    eprintln!("IRI against the RK4 integration: worst {worst:.2e}");
}

/// `--left NAME --right NAME`: tracks named otherwise become the wheel
/// paths, so MRI and HRI appear (and a wrong name is refused by its flag).
#[test]
fn wheel_paths_named_on_the_command_line() {
    let mut p = sample(800, 0.25);
    p.tracks[0].name = "lwheel".into();
    p.tracks[1].name = "rwheel".into();
    let ix = bridgebump::roughness::indices::indices(&p, None, None, None).unwrap();
    assert!(ix.overall.mri_m_km.is_none());
    p.name_wheel_paths(Some("LWHEEL"), Some("rwheel")).unwrap();
    let ix = bridgebump::roughness::indices::indices(&p, None, None, None).unwrap();
    let (l, r) = (
        ix.overall.iri_m_km["left"].unwrap(),
        ix.overall.iri_m_km["right"].unwrap(),
    );
    assert!((ix.overall.mri_m_km.unwrap() - 0.5 * (l + r)).abs() < 1e-12);
    let e = p
        .name_wheel_paths(Some("nope"), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`left_track`") && e.contains("nope"), "{e}");
}
