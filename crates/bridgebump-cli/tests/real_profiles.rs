//! Real profiler exports (docs/profiles.md): stations printed rounded,
//! unevenly spaced files resampled, header-less and whitespace files,
//! European separators, track names kept distinct, coarse spacing, and a
//! large file driven only where the vehicle goes.

mod common;

use bridgebump::measured::{MeasuredProfile, ReadOptions, Track};
use common::{bin, json, tmpdir};
use std::path::Path;

/// A smooth road height at station x (m), m.
fn road(x: f64) -> f64 {
    0.004 * (0.7 * x).sin() + 0.0015 * (2.3 * x + 1.0).cos()
}

fn read(path: &Path, opts: &ReadOptions) -> Result<MeasuredProfile, String> {
    MeasuredProfile::read_with(path, opts)
        .map(|(m, _)| m)
        .map_err(|e| e.to_string())
}

#[test]
fn stations_printed_rounded_are_accepted_and_said() {
    let dir = tmpdir("rounded");
    // 0.25 m = 0.820 21 ft printed to 2 decimals; 25 mm printed to 3
    // decimals in ft (0.082 ft); 0.1 m printed to 1 decimal in m.
    for (name, dx_m, unit, factor, decimals) in [
        ("ft2.csv", 0.25, "ft", 0.3048, 2),
        ("ft3.csv", 0.025, "ft", 0.3048, 3),
        ("m1.csv", 0.1, "m", 1.0, 1),
    ] {
        let n = 4001;
        let mut s = format!("station_{unit},left_mm\n");
        for k in 0..n {
            let x = k as f64 * dx_m;
            s += &format!("{:.*},{:.3}\n", decimals, x / factor, road(x) * 1e3);
        }
        let path = dir.join(name);
        std::fs::write(&path, &s).unwrap();
        let (m, read) = MeasuredProfile::read_with(&path, &ReadOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        // dx = span/(n − 1) of the printed stations.
        let last: f64 = s
            .lines()
            .last()
            .unwrap()
            .split(',')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        let want = last * factor / (n - 1) as f64;
        assert!(
            (m.dx_m - want).abs() < 1e-12 * want,
            "{name}: {} vs {want}",
            m.dx_m
        );
        assert!((m.dx_m / dx_m - 1.0).abs() < 1e-3, "{name}");
        let exact = name == "m1.csv";
        assert_eq!(read.stations_rounded_max_m.is_some(), !exact, "{name}");
        // `inputs` says so.
        let v = json(&[
            "run",
            "--profile",
            path.to_str().unwrap(),
            "--duration",
            "2",
            "--json",
        ]);
        assert_eq!(v["inputs"]["stations_rounded"], !exact, "{name}");
    }
}

#[test]
fn irregular_stations_are_refused_with_line_station_and_remedy() {
    let dir = tmpdir("irregular");
    let mut s = String::from("station_ft,left_in\n");
    for k in 0..200 {
        // One station 0.2 ft off in a 0.82 ft grid printed to 2 decimals.
        let x = k as f64 * 0.82 + if k == 57 { 0.2 } else { 0.0 };
        s += &format!("{x:.2},0.01\n");
    }
    let path = dir.join("p.csv");
    std::fs::write(&path, s).unwrap();
    let e = read(&path, &ReadOptions::default()).unwrap_err();
    assert!(e.contains("line 59") && e.contains("46.94 ft"), "{e}");
    assert!(e.contains("`resample_m`"), "{e}");
    // Within half the last digit (0.005 ft) but beyond 1 % of the spacing
    // (0.0082 ft) is the larger bound: 0.008 ft off is accepted.
    let mut s = String::from("station_ft,left_in\n");
    for k in 0..200 {
        let x = k as f64 * 0.82 + if k == 57 { 0.008 } else { 0.0 };
        s += &format!("{x:.3},0.01\n");
    }
    std::fs::write(&path, s).unwrap();
    assert!(read(&path, &ReadOptions::default()).is_ok());
}

#[test]
fn uneven_files_are_resampled_linearly() {
    let dir = tmpdir("uneven");
    // Stations 0.025–0.49 m apart, heights linear between them: the
    // resampled heights are the straight lines between the file's points.
    let mut x = 0.0;
    let mut pts = Vec::new();
    let mut seed = 7u64;
    while x < 300.0 {
        pts.push((x, road(x)));
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        x += 0.025 + 0.465 * ((seed >> 11) as f64 / (1u64 << 53) as f64);
    }
    let mut s = String::from("station_m,z_m\n");
    for (x, z) in &pts {
        s += &format!("{x},{z}\n");
    }
    let path = dir.join("u.csv");
    std::fs::write(&path, &s).unwrap();
    let e = read(&path, &ReadOptions::default()).unwrap_err();
    assert!(e.contains("`resample_m`"), "{e}");
    let opts = ReadOptions {
        resample_m: Some(0.05),
        ..Default::default()
    };
    let (m, how) = MeasuredProfile::read_with(&path, &opts).unwrap();
    assert_eq!(m.dx_m, 0.05);
    let r = how.resampled.unwrap();
    assert_eq!(r.from_samples, pts.len());
    assert!(r.min_spacing_m >= 0.025 && r.max_spacing_m <= 0.49);
    for (k, z) in m.tracks[0].z_m.iter().enumerate() {
        let xs = k as f64 * 0.05;
        let j = pts.partition_point(|p| p.0 <= xs).clamp(1, pts.len() - 1);
        let (a, b) = (pts[j - 1], pts[j]);
        let want = a.1 + (xs - a.0) / (b.0 - a.0) * (b.1 - a.1);
        assert!((z - want).abs() < 1e-15, "station {xs}: {z} vs {want}");
    }
    // The commands: a flag, a TOML key, and `inputs` records it.
    let v = json(&[
        "iri",
        "--input",
        path.to_str().unwrap(),
        "--resample",
        "50mm",
        "--json",
    ]);
    assert_eq!(v["inputs"]["resampled"]["dx_m"], 0.05);
    std::fs::write(
        dir.join("s.toml"),
        format!(
            "profile = {:?}\nresample_m = \"5cm\"\nduration_s = 2\n",
            path.display().to_string()
        ),
    )
    .unwrap();
    let v = json(&[
        "run",
        "--scenario",
        dir.join("s.toml").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["inputs"]["resampled"]["from_samples"], pts.len());
}

#[test]
fn header_less_whitespace_and_european_files_are_read() {
    let dir = tmpdir("formats");
    let n = 500;
    let rows = |sep: &str, decimal: char| -> String {
        (0..n)
            .map(|k| {
                let x = k as f64 * 0.05;
                let cell = |v: f64| format!("{v:.6}").replace('.', &decimal.to_string());
                format!(
                    "{}{sep}{}{sep}{}\n",
                    cell(x),
                    cell(road(x) * 1e3),
                    cell(-road(x) * 1e3)
                )
            })
            .collect()
    };
    let cols = ReadOptions {
        columns: Some(vec![
            "station_m".into(),
            "left_mm".into(),
            "right_mm".into(),
        ]),
        ..Default::default()
    };
    let files = [
        ("tab.txt", rows("\t", '.'), cols.clone()),
        ("space.dat", rows("   ", '.'), cols.clone()),
        ("comma.csv", rows(",", '.'), cols.clone()),
        ("semi.csv", rows(";", ','), cols.clone()),
        (
            "paren.csv",
            format!("Distance (m),Left [mm],Right [mm]\n{}", rows(",", '.')),
            ReadOptions::default(),
        ),
        (
            "paren_space.txt",
            format!("Distance (m)  Left (mm)  Right (mm)\n{}", rows("  ", '.')),
            ReadOptions::default(),
        ),
        (
            "euro.csv",
            format!("Distance (m);Left [mm];Right [mm]\n{}", rows(";", ',')),
            ReadOptions::default(),
        ),
    ];
    for (name, text, opts) in files {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let m = read(&path, &opts).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(m.len(), n, "{name}");
        assert!((m.dx_m - 0.05).abs() < 1e-12, "{name}");
        for k in [0, 17, 499] {
            let want = road(k as f64 * 0.05);
            assert!((m.tracks[0].z_m[k] - want).abs() < 1e-9, "{name} {k}");
            assert!((m.tracks[1].z_m[k] + want).abs() < 1e-9, "{name} {k}");
        }
    }
    // Without --columns a header-less file says what is expected.
    let e = read(&dir.join("tab.txt"), &ReadOptions::default()).unwrap_err();
    assert!(e.contains("`columns` station_m,left_mm"), "{e}");
}

#[test]
fn long_track_names_survive_an_erd_round_trip() {
    let dir = tmpdir("names");
    let names = ["left wheel path", "left wheel path 2", "right", "Left whe"];
    let m = MeasuredProfile {
        start_m: 0.0,
        dx_m: 0.1,
        tracks: names
            .iter()
            .enumerate()
            .map(|(i, n)| Track {
                name: n.to_string(),
                z_m: (0..100).map(|k| road(k as f64 * 0.1) * i as f64).collect(),
            })
            .collect(),
        title: "names".into(),
        metadata: Vec::new(),
    };
    for (file, binary) in [("n.erd", false), ("b.erd", true)] {
        let p = dir.join(file);
        m.write(&p, binary).unwrap();
        let back = MeasuredProfile::read(&p).unwrap();
        let got: Vec<&str> = back.tracks.iter().map(|t| t.name.as_str()).collect();
        assert_eq!(got, names, "{file}");
        // The SHORTNAM line alone is distinct too (what other programs read).
        let text = std::fs::read_to_string(&p).unwrap();
        let short = text.lines().find(|l| l.starts_with("SHORTNAM")).unwrap();
        let cols: Vec<String> = short[8..]
            .chars()
            .collect::<Vec<_>>()
            .chunks(8)
            .map(|c| c.iter().collect::<String>().trim().to_ascii_lowercase())
            .collect();
        for (i, a) in cols.iter().enumerate() {
            assert!(!cols[..i].contains(a), "{short}");
        }
    }
}

#[test]
fn coarse_spacing_is_warned_then_refused_for_the_iri() {
    let dir = tmpdir("coarse");
    for (dx, ok, warned) in [(0.25, true, false), (0.5, true, true), (1.5, false, false)] {
        let mut s = String::from("station_m,left_mm\n");
        for k in 0..(400.0 / dx) as usize {
            s += &format!("{},{}\n", k as f64 * dx, road(k as f64 * dx) * 1e3);
        }
        let p = dir.join("c.csv");
        std::fs::write(&p, s).unwrap();
        let o = bin()
            .args(["iri", "--input", p.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.success(), ok, "{dx}: {err}");
        assert_eq!(
            err.contains("warning:") && err.contains("0.3 m"),
            warned,
            "{dx}: {err}"
        );
        if !ok {
            assert!(
                err.contains("too coarse") && err.lines().count() == 1,
                "{err}"
            );
        }
        // assess computes the same indices near the joint.
        let o = bin()
            .args(["assess", "--input", p.to_str().unwrap(), "--joint", "200"])
            .args(["--speeds-kmh", "80", "--direction", "down"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.success(), ok, "assess {dx}: {err}");
        assert_eq!(
            err.contains("warning:") && err.contains("0.3 m"),
            warned,
            "assess {dx}: {err}"
        );
    }
}

#[test]
fn a_long_profile_driven_briefly_is_cut_to_the_driven_stretch() {
    // 20 km at 5 mm: a 3 s crossing reaches ~120 m of it. The answers equal
    // those on the file cut to 400 m by hand (the road is simplified to
    // 10 µm: the two simplifications differ by less, and so do the
    // answers).
    let dir = tmpdir("long");
    let n = 400_001;
    let dx = 0.05;
    let mut s = String::from("station_m,z_mm\n");
    for k in 0..n {
        let x = k as f64 * dx;
        s += &format!("{x},{:.4}\n", road(x) * 1e3 + 2.0 * (0.05 * x).sin());
    }
    std::fs::write(dir.join("long.csv"), &s).unwrap();
    let head: String = s.lines().take(8002).map(|l| format!("{l}\n")).collect();
    std::fs::write(dir.join("short.csv"), head).unwrap();
    let metrics = |file: &str, dir_: &str| {
        json(&[
            "run",
            "--profile",
            dir.join(file).to_str().unwrap(),
            "--duration",
            "3",
            "--speed-kmh",
            "100",
            "--json",
            "--direction",
            dir_,
        ])
    };
    let (a, b) = (metrics("long.csv", "down"), metrics("short.csv", "down"));
    for k in ["mtvv_m_s2", "max_tire_force_n"] {
        let (x, y) = (a[k].as_f64().unwrap(), b[k].as_f64().unwrap());
        assert!((x - y).abs() <= 1e-3 * y.abs(), "{k}: {x} vs {y}");
    }
}
