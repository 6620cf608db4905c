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
