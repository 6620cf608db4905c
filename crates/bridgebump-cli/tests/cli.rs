//! End-to-end tests of the `bridgebump` binary: outputs and bad input.

mod common;

use common::{bin, tmpdir};

fn run_ok(args: &[&str]) -> String {
    let out = bin().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Runs and expects a one-line error naming `needle`, non-zero exit, no panic.
fn run_err(args: &[&str], needle: &str) {
    let out = bin().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: '{err}' should name {needle}"
    );
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&run_ok(args)).unwrap()
}

#[test]
fn run_json_has_the_documented_fields() {
    let v = json(&["run", "--json"]);
    for key in [
        "max_tire_force_n",
        "tire_max_force_n",
        "tire_min_force_n",
        "tire_static_force_n",
        "peak_rider_acceleration_m_s2",
        "lift_off",
        "duration_s",
        "dt_s",
        "mtvv_m_s2",
        "frequency_hz",
        "rms_m_s2",
        "vdv_m_s1_75",
        "crest_factor",
        "comfort",
        "weighting",
        "inputs",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    // Static loads are docs/model.md §1's closed forms.
    let front = 9.81 / 3.5 * (1.5 * (46.0 + 7885.0) + 0.5 * 46.0) + 480.0 * 9.81;
    let got = v["tire_static_force_n"][0].as_f64().unwrap();
    assert!((got - front).abs() < 1e-6 * front);
    // Default duration: rear axle (3.5 m behind) 5 s past the joint at 33.33 m/s.
    let d = v["duration_s"].as_f64().unwrap();
    assert!((d - (3.5 / 33.33 + 5.0)).abs() < 1e-3, "{d}");
    assert_eq!(v["lift_off"], false);
}

#[test]
fn speed_kmh_and_scenario_file() {
    let a = json(&["run", "--json", "--speed-kmh", "72"]);
    assert!((a["inputs"]["speed_m_s"].as_f64().unwrap() - 20.0).abs() < 1e-12);
    let dir = tmpdir("scen");
    let f = dir.join("s.toml");
    std::fs::write(&f, "speed_m_s = 20.0\n[set]\nJ = 1000\n").unwrap();
    let b = json(&[
        "run",
        "--json",
        "--scenario",
        f.to_str().unwrap(),
        "--set",
        "m=7000",
    ]);
    assert_eq!(b["inputs"]["params"]["J"], 1000.0);
    assert_eq!(b["inputs"]["params"]["m"], 7000.0);
    std::fs::write(&f, "speed_ms = 20.0\n").unwrap();
    run_err(&["run", "--scenario", f.to_str().unwrap()], "speed_m_s");
}

#[test]
fn csv_history_has_units_and_matches_json() {
    let dir = tmpdir("csv");
    let f = dir.join("h.csv");
    let v = json(&[
        "run",
        "--json",
        "--csv",
        f.to_str().unwrap(),
        "--duration",
        "2",
    ]);
    let text = std::fs::read_to_string(&f).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for col in [
        "time_s",
        "y1_acc_m_s2",
        "phi_rad",
        "tire_force_front_n",
        "road_rear_m",
        "rider_acc_weighted_m_s2",
        "running_rms_m_s2",
    ] {
        assert!(header.contains(&col), "missing column {col}");
    }
    assert_eq!(text.lines().count(), 2001 + 1);
    // The largest running RMS in the file is the JSON MTVV.
    let idx = header
        .iter()
        .position(|h| *h == "running_rms_m_s2")
        .unwrap();
    let max = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(idx).unwrap().parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert!((max - v["mtvv_m_s2"].as_f64().unwrap()).abs() < 1e-12);
}

#[test]
fn modes_json() {
    let v = json(&["modes", "--json", "--vehicle", "half-car"]);
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 4);
    for m in modes {
        assert!(m["undamped_frequency_hz"].as_f64().unwrap() > 0.0);
        assert!(m.get("damped_frequency_hz").is_some() && m.get("dominant_dof").is_some());
    }
}

#[test]
fn weighting_table() {
    let v = json(&[
        "weighting",
        "--name",
        "Wk",
        "--frequencies",
        "1,4,8,16",
        "--json",
    ]);
    let f: Vec<f64> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["factor"].as_f64().unwrap())
        .collect();
    // ISO 2631-1 Table 3: 0.482, 0.967, 1.036, 0.768 (at the exact centres).
    for (got, want) in f.iter().zip([0.482, 0.967, 1.036, 0.768]) {
        assert!((got - want).abs() < 0.006 * want, "{got} vs {want}");
    }
    run_err(&["weighting", "--name", "Wq"], "--name");
    run_err(&["weighting", "--frequencies", "1,x"], "--frequencies");
}

#[test]
fn comfort_of_a_measured_sine() {
    // 20 s of a 4 Hz sine of amplitude 1 m/s²: Wk MTVV = |Wk(4)|/√2.
    let dir = tmpdir("comfort");
    let f = dir.join("seat.csv");
    let mut s = String::from("time_s,az_m_s2\n");
    for k in 0..20_000 {
        let t = k as f64 * 1e-3;
        s += &format!("{t},{}\n", (2.0 * std::f64::consts::PI * 4.0 * t).sin());
    }
    std::fs::write(&f, s).unwrap();
    let v = json(&["comfort", "--input", f.to_str().unwrap(), "--json"]);
    let want = bridgebump::comfort::Weighting::Wk.factor(4.0) / 2f64.sqrt();
    let got = v["mtvv_m_s2"].as_f64().unwrap();
    assert!((got - want).abs() < 0.01 * want, "{got} vs {want}");
    assert!((v["frequency_hz"].as_f64().unwrap() - 4.0).abs() < 0.01);
    // Bad records.
    std::fs::write(&f, "time_s,az\n0,1\n0.001,2\n0.003,1\n").unwrap();
    run_err(&["comfort", "--input", f.to_str().unwrap()], "line 4");
    std::fs::write(&f, "time_s,az\n0,1\n0.001,x\n").unwrap();
    run_err(&["comfort", "--input", f.to_str().unwrap()], "line 3");
    std::fs::write(&f, "").unwrap();
    run_err(&["comfort", "--input", f.to_str().unwrap()], "empty");
    std::fs::write(&f, "time_s,az\n0,1\n0,2\n").unwrap();
    run_err(
        &["comfort", "--input", f.to_str().unwrap()],
        "does not increase",
    );
}

#[test]
fn bad_input_is_refused_clearly() {
    run_err(&["run", "--set", "k9=1"], "k9");
    run_err(&["run", "--set", "m2=-5"], "m2");
    run_err(&["run", "--set", "k3=0"], "k3");
    run_err(&["run", "--set", "c2=-1"], "c2");
    run_err(&["run", "--set", "J=nan"], "J");
    run_err(&["run", "--speed", "0"], "--speed");
    run_err(&["run", "--speed", "1e-9"], "--duration");
    run_err(&["sweep", "--speeds", "1e-9"], "--duration");
    run_err(&["run", "--dt", "-0.001"], "--dt");
    run_err(&["run", "--duration", "0"], "--duration");
    run_err(&["run", "--step", "inf"], "--step");
    run_err(&["run", "--vehicle", "five-dfo"], "five-dof");
    run_err(&["run", "--approach", "ramp"], "--approach");
    run_err(&["run", "--roadway-stiffness", "-1"], "--roadway-stiffness");
    let dir = tmpdir("bad");
    let p = dir.join("p.csv");
    std::fs::write(&p, "x_m,z_m\n0,0\n5,0.01\n3,0\n").unwrap();
    run_err(&["run", "--profile", p.to_str().unwrap()], "line 4");
    std::fs::write(&p, "x_m,z_m\n0,0\n5,abc\n").unwrap();
    run_err(&["run", "--profile", p.to_str().unwrap()], "line 3");
    // A failed run leaves no output file behind.
    let out = dir.join("never.csv");
    run_err(
        &["run", "--speed", "-3", "--csv", out.to_str().unwrap()],
        "--speed",
    );
    assert!(!out.exists());
    run_err(
        &["run", "--csv", "/nonexistent-dir/x.csv"],
        "does not exist",
    );
}

#[test]
fn surveyed_profile_matches_built_in_step() {
    // A CSV with the same step as --step 0.01 gives the same forces.
    let dir = tmpdir("prof");
    let p = dir.join("p.csv");
    // The profile is held level before its first point, as the built-in deck.
    std::fs::write(&p, "x_m,z_m\n0,0.01\n0,0\n20,0\n").unwrap();
    let a = json(&["run", "--json", "--duration", "3"]);
    let b = json(&[
        "run",
        "--json",
        "--duration",
        "3",
        "--profile",
        p.to_str().unwrap(),
    ]);
    for key in ["max_tire_force_n", "peak_rider_acceleration_m_s2"] {
        let (x, y) = (a[key].as_f64().unwrap(), b[key].as_f64().unwrap());
        assert!((x - y).abs() < 1e-9 * x.abs(), "{key}: {x} vs {y}");
    }
}

#[test]
fn allowable_json_and_sentence() {
    let v = json(&["allowable", "--json"]);
    assert!(v["allowable_step_m"].as_f64().unwrap() > 0.0);
    assert_eq!(v["governing"], "mtvv");
    assert!(v["simulations"].as_u64().unwrap() >= 3);
    let v = json(&[
        "allowable",
        "--json",
        "--approach",
        "slab",
        "--slab-length",
        "8",
    ]);
    let (t, dh) = (
        v["allowable_slope"].as_f64().unwrap(),
        v["allowable_settlement_m"].as_f64().unwrap(),
    );
    assert!((dh - 8.0 * t).abs() < 1e-12);
    let s = run_ok(&["allowable"]);
    assert!(s.contains("allowable step") && s.contains("mm"), "{s}");
    run_err(&["allowable", "--mtvv-limit", "0"], "--mtvv-limit");
    run_err(
        &["allowable", "--mtvv-limit-curve", "1:2,0.5:1"],
        "--mtvv-limit-curve",
    );
}

#[test]
fn sweep_csv_and_charts() {
    let dir = tmpdir("sweep");
    let csv = dir.join("s.csv");
    let svg = dir.join("s.svg");
    let png = dir.join("s.png");
    run_ok(&[
        "sweep",
        "--speeds-kmh",
        "40:120:3",
        "--steps",
        "0.01,0.02",
        "--output",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 6);
    assert!(
        text.lines()
            .next()
            .unwrap()
            .starts_with("vehicle,speed_m_s,speed_kmh,step_m")
    );
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(s.starts_with("<svg") && s.contains("speed (km/h)") && s.contains("MTVV"));
    run_ok(&[
        "sweep",
        "--allowable",
        "--approach",
        "slab",
        "--slab-lengths",
        "5,10",
        "--speeds",
        "15,25",
        "--plot",
        png.to_str().unwrap(),
        "--output",
        csv.to_str().unwrap(),
    ]);
    let img = image::open(&png).unwrap();
    // The PNG is the 900 × 560 SVG rasterised at twice its size.
    assert_eq!((img.width(), img.height()), (1800, 1120));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.lines().nth(1).unwrap().contains("mtvv"));
    // Bad grids.
    run_err(&["sweep", "--speeds", "10:30:0"], "--speeds");
    run_err(&["sweep", "--speeds", "30:10:3"], "--speeds");
    run_err(&["sweep", "--speeds", "nan,3"], "--speeds");
    run_err(
        &["sweep", "--steps", "0.01", "--approach", "slab"],
        "--steps",
    );
    run_err(&["sweep", "--allowable", "--steps", "0.01"], "--allowable");
    run_err(&["sweep", "--vehicles", "five-dof,bus"], "--vehicles");
    run_err(
        &["sweep", "--plot", dir.join("x.jpg").to_str().unwrap()],
        ".svg or .png",
    );
}

#[test]
fn closed_stdout_ends_quietly() {
    use std::process::Stdio;
    let mut child = bin()
        .args(["sweep", "--speeds", "5:35:400", "--steps", "0.01,0.02"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.status.success(), "{err}");
}

/// The contact contract: flags, TOML keys, the JSON of `run` and
/// `allowable`, the sweep CSV columns, and bad values named.
#[test]
fn tire_contact_contract() {
    let v = json(&["run", "--step", "50mm", "--json"]);
    assert_eq!(v["lift_off"], true);
    assert_eq!(v["tire_contact"], "unilateral");
    for key in [
        "airborne_time_s",
        "take_offs",
        "first_take_off_s",
        "last_landing_s",
        "max_landing_force_n",
    ] {
        assert_eq!(v[key].as_array().map(|a| a.len()), Some(2), "{key}: {v}");
    }
    // The front wheel stays down (nulls), the rear one hops once.
    assert!(v["first_take_off_s"][0].is_null() && v["last_landing_s"][0].is_null());
    assert_eq!(v["take_offs"][1], 1);
    let (t_off, t_land) = (
        v["first_take_off_s"][1].as_f64().unwrap(),
        v["last_landing_s"][1].as_f64().unwrap(),
    );
    // The rear wheel reaches the joint at (lead-in 0 + L = 3.5 m)/33.33 m/s.
    assert!((t_off - 3.5 / 33.33).abs() < 1e-9, "{t_off}");
    let air = v["airborne_time_s"][1].as_f64().unwrap();
    assert!((air - (t_land - t_off)).abs() < 1e-12);
    // The landing impact is above the static load, and at most F_max.
    let landing = v["max_landing_force_n"][1].as_f64().unwrap();
    let fmax = v["tire_max_force_n"][1].as_f64().unwrap();
    let st = v["tire_static_force_n"][1].as_f64().unwrap();
    assert!(
        landing > st && landing <= fmax * (1.0 + 1e-9),
        "{landing} {fmax}"
    );
    assert!(v["contact_margin"].as_f64().unwrap() < 0.0);
    let inputs = &v["inputs"];
    assert_eq!(inputs["tire_contact"], "unilateral");
    assert_eq!(inputs["tire_envelope"], "point");
    assert_eq!(inputs["footprint_length_m"], 0.3);
    assert_eq!(inputs["tire_radius_m"], 0.5);
    // The linear tire: negative force, no take-off counted.
    let lin = json(&[
        "run",
        "--step",
        "50mm",
        "--tire-contact",
        "linear",
        "--json",
    ]);
    assert_eq!(lin["lift_off"], true);
    assert_eq!(lin["take_offs"][1], 0);
    assert!(lin["tire_min_force_n"][1].as_f64().unwrap() < -30e3);
    // TOML keys with units, as the flags.
    let dir = tmpdir("contact");
    let toml = dir.join("s.toml");
    std::fs::write(
        &toml,
        "step_m = \"50mm\"\ntire_contact = \"unilateral\"\ntire_envelope = \"footprint\"\nfootprint_length_m = \"250mm\"\n",
    )
    .unwrap();
    let f = json(&["run", "--scenario", toml.to_str().unwrap(), "--json"]);
    assert_eq!(f["inputs"]["tire_envelope"], "footprint");
    assert!((f["inputs"]["footprint_length_m"].as_f64().unwrap() - 0.25).abs() < 1e-15);
    // Allowable: validity in the JSON; the sweep CSV columns.
    let a = json(&["allowable", "--json"]);
    assert_eq!(a["metrics"]["lift_off"], true);
    assert!(
        a["validity"]
            .as_str()
            .unwrap()
            .contains("rear wheel leaves the road")
    );
    let csv = run_ok(&["sweep", "--allowable", "--speeds", "33.33"]);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let col = |n: &str| row[header.iter().position(|h| *h == n).unwrap()];
    assert_eq!(col("lift_off"), "true");
    assert!(col("airborne_time_s").parse::<f64>().unwrap() > 0.02);
    assert_eq!(col("tire_contact"), "unilateral");
    // Bad values name their flag or key.
    run_err(&["run", "--tire-contact", "sticky"], "--tire-contact");
    run_err(&["run", "--tire-envelope", "square"], "--tire-envelope");
    run_err(
        &[
            "run",
            "--tire-envelope",
            "footprint",
            "--footprint-length",
            "0",
        ],
        "--footprint-length",
    );
    run_err(&["run", "--tire-radius", "-1"], "--tire-radius");
    std::fs::write(&toml, "tire_contact = 3\n").unwrap();
    run_err(
        &["run", "--scenario", toml.to_str().unwrap()],
        "tire_contact",
    );
}

/// `profile synth | psd | convert` and driving a measured profile: the
/// contract's JSON keys, the joint in station notation, the footprint
/// default on measured profiles, background roughness, bad values named.
#[test]
fn profile_commands_and_measured_runs() {
    let dir = tmpdir("profile");
    let erd = dir.join("road.erd");
    let csv = dir.join("road.csv");
    run_ok(&[
        "profile",
        "synth",
        "--class",
        "C",
        "--length",
        "400m",
        "--dx",
        "0.1m",
        "--seed",
        "3",
        "--tracks",
        "2",
        "--output",
        erd.to_str().unwrap(),
    ]);
    let v = json(&[
        "profile",
        "psd",
        "--input",
        erd.to_str().unwrap(),
        "--track",
        "right",
        "--json",
    ]);
    assert_eq!(v["class"], "C");
    for k in ["gd_n0_m3", "gd_n0_fitted_m3", "waviness"] {
        assert!(v[k].as_f64().unwrap() > 0.0, "{k}: {v}");
    }
    assert_eq!(v["band_cycles_m"].as_array().unwrap().len(), 2);
    run_ok(&[
        "profile",
        "convert",
        "--input",
        erd.to_str().unwrap(),
        "--output",
        csv.to_str().unwrap(),
    ]);
    // The same IRI from both files.
    let a = json(&["iri", "--input", erd.to_str().unwrap(), "--json"]);
    let b = json(&["iri", "--input", csv.to_str().unwrap(), "--json"]);
    let ia = a["overall"]["iri_m_km"]["left"].as_f64().unwrap();
    let ib = b["overall"]["iri_m_km"]["left"].as_f64().unwrap();
    assert!((ia / ib - 1.0).abs() < 1e-9, "{ia} vs {ib}");
    // Driving it: the joint at 6+56.17 ft = 200.0 m; the footprint by default.
    let r = json(&[
        "run",
        "--profile",
        erd.to_str().unwrap(),
        "--track",
        "left",
        "--joint",
        "6+56.17",
        "--speed-kmh",
        "100",
        "--json",
    ]);
    assert_eq!(r["inputs"]["tire_envelope"], "footprint");
    assert_eq!(r["inputs"]["track"], "left");
    assert!((r["inputs"]["joint_m"].as_f64().unwrap() - 656.17 * 0.3048).abs() < 1e-9);
    assert!(r["mtvv_m_s2"].as_f64().unwrap() > 0.0);
    let mean = json(&[
        "run",
        "--profile",
        erd.to_str().unwrap(),
        "--joint",
        "200",
        "--json",
    ]);
    assert_eq!(mean["inputs"]["track"], "mean of left and right");
    // Background roughness on the step: reproducible by seed, rougher than none.
    let smooth = json(&["run", "--json"])["mtvv_m_s2"].as_f64().unwrap();
    let r1 = json(&["run", "--roughness", "C", "--seed", "5", "--json"]);
    let r2 = json(&["run", "--roughness", "C", "--seed", "5", "--json"]);
    assert_eq!(r1["mtvv_m_s2"], r2["mtvv_m_s2"]);
    assert!(r1["mtvv_m_s2"].as_f64().unwrap() > smooth);
    assert_eq!(r1["inputs"]["roughness_class"], "C");
    run_err(&["run", "--roughness", "Z"], "--roughness");
    run_err(&["run", "--seed", "3"], "--seed");
    run_err(
        &["run", "--roughness", "C", "--roughness-gd", "1e-4"],
        "--roughness-gd",
    );
    run_err(
        &[
            "run",
            "--profile",
            erd.to_str().unwrap(),
            "--joint",
            "12+345",
        ],
        "--joint",
    );
    run_err(
        &[
            "run",
            "--profile",
            erd.to_str().unwrap(),
            "--track",
            "middle",
        ],
        "--track",
    );
    run_err(
        &[
            "run",
            "--profile",
            erd.to_str().unwrap(),
            "--from",
            "300",
            "--to",
            "100",
        ],
        "--to",
    );
    run_err(
        &[
            "profile",
            "synth",
            "--class",
            "Q",
            "--length",
            "10m",
            "--output",
            csv.to_str().unwrap(),
        ],
        "--class",
    );
}

/// A sweep over a measured profile varies speeds (and vehicles) only.
#[test]
fn sweep_over_a_measured_profile() {
    let p = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/sample_profile.erd"
    );
    let csv = run_ok(&[
        "sweep",
        "--profile",
        p,
        "--joint",
        "150",
        "--speeds-kmh",
        "60,100",
    ]);
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 3, "{csv}");
    let one = json(&[
        "run",
        "--profile",
        p,
        "--joint",
        "150",
        "--speed-kmh",
        "100",
        "--json",
    ]);
    let header: Vec<&str> = rows[0].split(',').collect();
    let col = header.iter().position(|h| *h == "mtvv_m_s2").unwrap();
    let mtvv: f64 = rows[2].split(',').nth(col).unwrap().parse().unwrap();
    assert!((mtvv / one["mtvv_m_s2"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    run_err(&["sweep", "--profile", p, "--steps", "0.01"], "--steps");
    run_err(&["sweep", "--profile", p, "--allowable"], "--allowable");
}

/// A synthetic bridge end: 200 m of class A at 25 mm, the joint at 100 m.
fn bridge_end(dir: &std::path::Path, name: &str, step: &str, seed: &str) -> String {
    let p = dir.join(name);
    let ps = p.to_str().unwrap();
    run_ok(&[
        "profile",
        "synth",
        "--class",
        "A",
        "--length",
        "200m",
        "--dx",
        "0.025m",
        "--tracks",
        "2",
        "--seed",
        seed,
        "--joint",
        "100",
        "--step",
        step,
        "--slab-settlement",
        "30mm",
        "--slab-length",
        "8m",
        "--output",
        ps,
    ]);
    ps.to_string()
}

#[test]
fn assess_contract() {
    let dir = tmpdir("assess");
    let be = bridge_end(&dir, "be.erd", "10mm", "3");
    let v = json(&[
        "assess",
        "--input",
        &be,
        "--joint",
        "100",
        "--speeds-kmh",
        "60,100",
        "--settlement-rate",
        "5mm/yr",
        "--json",
    ]);
    let joints = v["joints"].as_array().unwrap();
    // One object per joint and direction (both by default), down first.
    assert_eq!(joints.len(), 2);
    assert_eq!(joints[0]["direction"], "down");
    assert_eq!(joints[1]["direction"], "up");
    for j in joints {
        assert_eq!(j["station_m"], 100.0);
        for k in [
            "step_m",
            "slab_settlement_m",
            "slab_length_m",
            "residual_class",
        ] {
            assert!(!j["equivalent"][k].is_null(), "equivalent.{k}");
        }
        for k in [
            "track",
            "window_m",
            "base_length_m",
            "peak_continuous_iri_m_km",
            "peak_at_m",
            "localized_roughness",
            "straightedge_max_m",
            "straightedge_at_m",
            "moving_average_deviation_max_m",
        ] {
            assert!(!j["indices"][k].is_null(), "indices.{k}");
        }
        let resp = j["response"].as_array().unwrap();
        assert_eq!(resp.len(), 2);
        for r in resp {
            for k in [
                "speed_m_s",
                "vehicle",
                "mtvv_m_s2",
                "frequency_hz",
                "max_tire_force_n",
                "dynamic_load_factor",
                "lift_off",
                "airborne_time_s",
            ] {
                assert!(!r[k].is_null(), "response.{k}");
            }
        }
        // The fit sees the 10 mm step and 30 mm slab within the roughness'
        // few millimetres (see tests/assess.rs for the bound).
        let e = &j["equivalent"];
        assert!((e["step_m"].as_f64().unwrap() - 0.010).abs() < 0.008, "{e}");
        assert!(
            (e["slab_settlement_m"].as_f64().unwrap() - 0.030).abs() < 0.012,
            "{e}"
        );
        let rem = j["remaining_allowable_settlement_m"].as_f64().unwrap();
        assert_eq!(j["already_fails"], false);
        assert!(rem > 0.0);
        assert!(["superposition", "search"].contains(&j["method"].as_str().unwrap()));
        assert_eq!(j["governing_criterion"], "mtvv");
        assert!(!j["governing_speed_m_s"].is_null() && j["governing_vehicle"] == "five-dof");
        // 5 mm/year: years = remaining / 0.005 m.
        let years = j["years_to_limit"].as_f64().unwrap();
        assert!((years - rem / 0.005).abs() < 1e-9 * years);
    }
    // Text: the verdict first; a failing end says what must be removed.
    let bad = bridge_end(&dir, "bad.erd", "80mm", "4");
    let t = run_ok(&[
        "assess",
        "--input",
        &bad,
        "--joint",
        "100",
        "--direction",
        "down",
        "--shape",
        "step",
    ]);
    assert!(
        t.starts_with("Joint at 100.000 m, leaving the bridge"),
        "{t}"
    );
    assert!(
        t.contains("FAILS the criteria;") && t.contains("must be removed"),
        "{t}"
    );
    // US units: the verdict and the roughness sentence in inches, feet, mph.
    let t = run_ok(&[
        "assess",
        "--input",
        &be,
        "--joint",
        "328.084ft",
        "--direction",
        "down",
        "--speeds-kmh",
        "100",
        "--settlement-rate",
        "0.2in/yr",
        "--units",
        "us",
    ]);
    let first: Vec<&str> = t.lines().take(2).collect();
    // 100 km/h = 62.137 mph, rounded once: the same in the verdict and the table.
    assert!(
        first[0].starts_with("Joint at 328.084 ft,") && first[0].contains("at 62.1 mph"),
        "{t}"
    );
    assert!(
        t.lines()
            .any(|l| l.trim_start().starts_with("62.1 mph (27.78 m/s)")),
        "{t}"
    );
    assert!(
        first[0].contains(" in more slab settlement") && first[0].contains("in/year"),
        "{t}"
    );
    assert!(
        first[1].contains("in/mi") && first[1].contains("10 ft rolling straightedge"),
        "{t}"
    );
    // The deck on the other side of the same joint: seen from there the
    // road rises at the joint (a negative step).
    let v2 = json(&[
        "assess",
        "--input",
        &be,
        "--joint",
        "100:after",
        "--speeds-kmh",
        "100",
        "--direction",
        "down",
        "--json",
    ]);
    assert!(
        v2["joints"][0]["equivalent"]["step_m"].as_f64().unwrap() < -0.005,
        "{v2}"
    );
    // Bad input: one line naming the flag.
    run_err(
        &["assess", "--input", &be, "--joint", "100:left"],
        "--joint",
    );
    run_err(&["assess", "--input", &be, "--joint", "500"], "--joint");
    run_err(
        &["assess", "--input", &be, "--joint", "2"],
        "bridge side of the joint",
    );
    run_err(&["assess", "--input", &be], "--joint");
    // Bad values of a flag at a valid joint: the flag is named.
    for (flag, value) in [
        ("--settlement-rate", "fast"),
        ("--output", "x.txt"),
        ("--tire-envelope", "rolling-circle"),
    ] {
        run_err(
            &["assess", "--input", &be, "--joint", "100", flag, value],
            flag,
        );
    }
}

#[test]
fn assess_manifest_runs_every_row_and_reports_the_bad_ones() {
    let dir = tmpdir("manifest");
    bridge_end(&dir, "a.erd", "10mm", "5");
    bridge_end(&dir, "b.erd", "20mm", "6");
    let man = dir.join("bridges.csv");
    std::fs::write(
        &man,
        "name,file,joint_m,bridge,mtvv_limit_m_s2\n\
         A,a.erd,100,,\n\
         missing,nope.erd,100,,\n\
         B,b.erd,100,before,0.8\n\
         badjoint,a.erd,abc,,\n",
    )
    .unwrap();
    // The manifest at 100 km/h going down, written to `out` (CSV or DIR/).
    let run = |out: &std::path::Path, extra: &[&str]| {
        bin()
            .args([
                "assess",
                "--manifest",
                man.to_str().unwrap(),
                "--speeds-kmh",
                "100",
                "--direction",
                "down",
                "--output",
                out.to_str().unwrap(),
            ])
            .args(extra)
            .output()
            .unwrap()
    };
    let out = dir.join("results.csv");
    let o = run(&out, &["--threads", "2"]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("line 3:") && err.contains("line 5:"), "{err}");
    assert!(err.contains("failed rows: line 3, 5"), "{err}");
    let mut rd = csv::Reader::from_path(&out).unwrap();
    let h: Vec<String> = rd.headers().unwrap().iter().map(str::to_string).collect();
    assert_eq!(
        &h[..5],
        ["name", "file", "joint_m", "bridge", "mtvv_limit_m_s2"]
    );
    assert_eq!(h.last().unwrap(), "error");
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    // In manifest order, one row per bridge end and direction.
    let names: Vec<&str> = rows.iter().map(|r| &r[0]).collect();
    assert_eq!(names, ["A", "missing", "B", "badjoint"]);
    assert!(rows[0][col("error")].is_empty() && rows[2][col("error")].is_empty());
    assert!(rows[1][col("error")].contains("nope.erd"));
    assert!(rows[3][col("error")].contains("joint_m"));
    // The per-row MTVV limit (0.8 on B) and a bigger step: less remains.
    let rem = |r: &csv::StringRecord| {
        r[col("remaining_allowable_settlement_m")]
            .parse::<f64>()
            .unwrap()
    };
    assert!(rem(&rows[2]) < rem(&rows[0]));
    // The same through the library for row A with the command's defaults.
    let single = json(&[
        "assess",
        "--input",
        dir.join("a.erd").to_str().unwrap(),
        "--joint",
        "100",
        "--speeds-kmh",
        "100",
        "--direction",
        "down",
        "--json",
    ]);
    let want = single["joints"][0]["remaining_allowable_settlement_m"]
        .as_f64()
        .unwrap();
    assert_eq!(rem(&rows[0]), want);
    // Pages: one per bridge end and an index, sorted worst first.
    let pages = dir.join("pages/");
    let o = run(&pages, &[]);
    assert_eq!(o.status.code(), Some(1));
    let index = std::fs::read_to_string(pages.join("index.html")).unwrap();
    let (b_at, a_at) = (index.find(">B</a>").unwrap(), index.find(">A</a>").unwrap());
    assert!(b_at < a_at, "sorted by remaining allowable settlement");
    // The rows that failed are listed last, with why; the CSV is beside.
    let missing = index.find("not assessed: line 3").unwrap();
    assert!(missing > a_at, "{index}");
    assert!(pages.join("results.csv").is_file());
    let page = std::fs::read_to_string(pages.join("00002_a.html")).unwrap();
    assert!(page.contains("<svg") && page.contains("meets the criteria"));
    let v = page.find("class=\"verdict\"").unwrap();
    assert!(v < page.find("<svg").unwrap(), "verdict first");
}

/// A manifest's criteria column `max_tire_force_n` is read (it was refused
/// while a result column had the same name; that one is `peak_tire_force_n`):
/// a limit below the row's peak tire force makes the tire force govern.
#[test]
fn a_manifest_row_sets_its_tire_force_limit() {
    let dir = tmpdir("manifest-force");
    bridge_end(&dir, "a.erd", "10mm", "5");
    let man = dir.join("m.csv");
    std::fs::write(
        &man,
        "file,joint_m,max_tire_force_n\na.erd,100,\na.erd,100,1000\n",
    )
    .unwrap();
    let out = dir.join("out.csv");
    let o = bin()
        .args(["assess", "--manifest", man.to_str().unwrap()])
        .args(["--speeds-kmh", "80", "--direction", "down"])
        .args(["--output", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut rd = csv::Reader::from_path(&out).unwrap();
    let h: Vec<String> = rd.headers().unwrap().iter().map(str::to_string).collect();
    let col = |n: &str| {
        h.iter()
            .position(|x| x == n)
            .unwrap_or_else(|| panic!("{n} in {h:?}"))
    };
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 2);
    let peak: f64 = rows[0][col("peak_tire_force_n")].parse().unwrap();
    assert!(peak > 1000.0, "{peak}");
    // 1 kN is below any static wheel load: the row fails today.
    assert_eq!(&rows[1][col("already_fails")], "true");
    assert_ne!(&rows[0][col("already_fails")], "true");
}

/// `--max-tire-force` is `--max-tire-force-n` (the units already in the value).
#[test]
fn max_tire_force_is_accepted_beside_max_tire_force_n() {
    let a = json(&["allowable", "--max-tire-force", "60kN", "--json"]);
    let b = json(&["allowable", "--max-tire-force-n", "60000", "--json"]);
    assert_eq!(a["allowable_step_m"], b["allowable_step_m"]);
    assert_eq!(a["governing"], b["governing"]);
}

/// Grid axes take units (1 mph = 0.44704 m/s, 1 ft = 0.3048 m, 1 in =
/// 25.4 mm, exact by definition); a plain number keeps the axis's unit.
#[test]
fn grid_axes_take_units() {
    let column = |args: &[&str], name: &str| -> Vec<f64> {
        let text = common::stdout_of(bin().args(args));
        let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let i = head.iter().position(|h| *h == name).unwrap();
        text.lines()
            .skip(1)
            .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
            .collect()
    };
    let close = |a: &[f64], b: &[f64]| {
        assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= 1e-12 * y.abs(), "{a:?} vs {b:?}");
        }
    };
    let mph: Vec<f64> = (0..8).map(|i| (40.0 + 5.0 * i as f64) * 0.44704).collect();
    close(
        &column(&["sweep", "--speeds", "40mph:75mph:8"], "speed_m_s"),
        &mph,
    );
    close(
        &column(&["sweep", "--speeds-kmh", "60,50mph"], "speed_m_s"),
        &[60.0 / 3.6, 50.0 * 0.44704],
    );
    close(
        &column(
            &["sweep", "--approach", "slab", "--slab-lengths", "10ft,20ft"],
            "slab_length_m",
        ),
        &[3.048, 6.096],
    );
    close(
        &column(&["sweep", "--steps", "10mm,0.5in"], "step_m"),
        &[0.01, 0.0127],
    );
}

/// A manifest may give the deck's side as `deck_side` (the results' name
/// for it) as well as `bridge`: the results then write the resolved side
/// into that column instead of adding it again (one `deck_side` in the
/// header), and every other cell is the same as with `bridge`; both
/// columns at once are refused.
#[test]
fn a_manifest_takes_deck_side_beside_bridge() {
    let dir = tmpdir("deck-side");
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/bridge_end.erd"),
        dir.join("end.erd"),
    )
    .unwrap();
    let run = |header: &str| -> Vec<Vec<String>> {
        let man = dir.join(format!("{header}.csv"));
        std::fs::write(
            &man,
            format!("file,joint_m,{header}\nend.erd,100,after\nend.erd,100,\n"),
        )
        .unwrap();
        let text = common::stdout_of(bin().args(["assess", "--manifest"]).arg(&man).args([
            "--speeds-kmh",
            "80",
            "--direction",
            "down",
        ]));
        text.lines()
            .filter(|l| !l.starts_with('#'))
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect()
    };
    let (with_bridge, with_deck) = (run("bridge"), run("deck_side"));
    let head = &with_deck[0];
    assert_eq!(
        head.iter().filter(|h| *h == "deck_side").count(),
        1,
        "{head:?}"
    );
    let side = head.iter().position(|h| h == "deck_side").unwrap();
    assert_eq!(with_deck[1][side], "after");
    assert_eq!(with_deck[2][side], "before", "the default side, resolved");
    // The same rows as with `bridge`, whose own deck_side result column
    // sits after the copied columns.
    let bh = &with_bridge[0];
    let bside = bh.iter().position(|h| h == "deck_side").unwrap();
    for (b, d) in with_bridge[1..].iter().zip(&with_deck[1..]) {
        let mut b = b.clone();
        let resolved = b.remove(bside);
        b[2] = resolved;
        assert_eq!(&b, d);
    }
    let man = dir.join("both.csv");
    std::fs::write(
        &man,
        "file,joint_m,bridge,deck_side\nend.erd,100,after,after\n",
    )
    .unwrap();
    let out = bin()
        .args(["assess", "--manifest"])
        .arg(&man)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("deck_side"), "{err}");
}

/// A base length of 10 or 25 without a unit reads as metres, and warns
/// that the usual base is in feet (as `--speed 120` warns of km/h); with
/// the unit there is no warning.
#[test]
fn a_base_of_25_without_a_unit_warns_of_feet() {
    let profile = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/bridge_end.erd");
    let stderr = |args: &[&str]| {
        let out = bin().args(args).output().unwrap();
        assert!(out.status.success(), "{args:?}");
        String::from_utf8(out.stderr).unwrap()
    };
    let warned = stderr(&["iri", "--input", profile, "--continuous", "25"]);
    assert!(
        warned.contains("--continuous 25 reads as 25 m") && warned.contains("25ft"),
        "{warned}"
    );
    assert!(!stderr(&["iri", "--input", profile, "--continuous", "25ft"]).contains("warning"));
    let warned = stderr(&[
        "assess",
        "--input",
        profile,
        "--joint",
        "100",
        "--speeds-kmh",
        "80",
        "--straightedge",
        "10",
    ]);
    assert!(
        warned.contains("--straightedge 10 reads as 10 m"),
        "{warned}"
    );
}

/// A manifest row's error names the row's own column (`column file`,
/// `column deck_side`), and a setting the command gave by its flag
/// (`--track` when the manifest has no track column).
#[test]
fn manifest_row_errors_name_their_columns() {
    let dir = tmpdir("row-words");
    let erd = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/bridge_end.erd");
    let man = dir.join("m.csv");
    let rows = [
        "file,joint_m,deck_side,rules",
        ",100,after,all",
        &format!("{erd},100,sideways,all"),
        &format!("{erd},100,after,nope"),
    ];
    let out = dir.join("r.csv");
    // The manifest `text` assessed with the command's `--track nope`.
    let assess = |text: &str| {
        std::fs::write(&man, text).unwrap();
        let o = bin()
            .args(["assess", "--manifest", man.to_str().unwrap()])
            .args(["--track", "nope", "--output", out.to_str().unwrap()])
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).to_string(),
        )
    };
    let (code, err) = assess(&(rows.join("\n") + "\n"));
    assert_eq!(code, Some(1), "{err}");
    for want in [
        "line 2: column file: is empty",
        "line 3: column deck_side: expected 'before' or 'after'",
        "line 4: column rules: unknown rule 'nope'",
    ] {
        assert!(err.contains(want), "{want}: {err}");
    }
    assert_eq!(common::unsaid_key(&err), None, "{err}");
    // The same manifest with every row good but the command's track.
    let (_, err) = assess(&format!("file,joint_m\n{erd},100\n"));
    assert!(err.contains("line 2: --track: no track 'nope'"), "{err}");
}
