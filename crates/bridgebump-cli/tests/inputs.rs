//! Quantities with units, plausibility warnings, and bad input: each gives
//! one line, a non-zero exit, no panic, no hang and nothing left on disk.

mod common;

use common::{bin, json};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Runs `args` expecting failure within 5 s with one line on stderr naming `needle`.
fn one_line_error(args: &[&str], needle: &str) {
    let t = Instant::now();
    let out = bin().args(args).stdin(Stdio::null()).output().unwrap();
    assert!(
        t.elapsed() < Duration::from_secs(5),
        "{args:?} took {:?}",
        t.elapsed()
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.starts_with("warning:")).collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {err}");
    assert_eq!(common::unsaid_key(&err), None, "{args:?}: {err}");
    assert!(
        lines[0].contains(needle),
        "{args:?}: '{}' should name {needle}",
        lines[0]
    );
}

#[test]
fn unit_suffixes_equal_their_si_values() {
    let mtvv = |args: &[&str]| {
        let mut a = vec!["run", "--json", "--duration", "3"];
        a.extend_from_slice(args);
        json(&a)["mtvv_m_s2"].as_f64().unwrap()
    };
    let pairs: &[(&[&str], &[&str])] = &[
        (&["--step", "10mm"], &["--step", "0.01"]),
        (&["--step", "0.4in"], &["--step", "0.01016"]),
        (&["--speed", "120km/h"], &["--speed-kmh", "120"]),
        (&["--speed", "75mph"], &["--speed", "33.528"]),
        (&["--lead-in", "25ft"], &["--lead-in", "7.62"]),
        (
            &["--roadway-stiffness", "6MN/m"],
            &["--roadway-stiffness", "6e6"],
        ),
        (
            &[
                "--roadway-stiffness",
                "6e6N/m",
                "--roadway-damping",
                "50kN·s/m",
            ],
            &["--roadway-stiffness", "6e6", "--roadway-damping", "5e4"],
        ),
        (
            &["--approach", "slab", "--slab-slope", "1/200"],
            &["--approach", "slab", "--slab-slope", "0.005"],
        ),
        (
            &["--approach", "slab", "--slab-slope", "0.5%"],
            &["--approach", "slab", "--slab-slope", "0.005"],
        ),
        (&["--dt", "1ms"], &["--dt", "0.001"]),
        (&["--set", "m=7.885t"], &["--set", "m=7885"]),
    ];
    for (a, b) in pairs {
        let (x, y) = (mtvv(a), mtvv(b));
        assert!((x / y - 1.0).abs() < 1e-12, "{a:?} {x} vs {b:?} {y}");
    }
}

#[test]
fn implausible_values_warn_on_stderr_and_in_json() {
    let cases: &[(&[&str], &str)] = &[
        (&["--speed", "120"], "speed_high"),
        (&["--step", "0.5"], "step_high"),
        (&["--approach", "slab", "--slab-slope", "0.2"], "slope_high"),
        (&["--dt", "0.005"], "dt_coarse_weighting"),
        (&["--dt", "0.02", "--weighting", "none"], "dt_coarse_mode"),
    ];
    for (args, code) in cases {
        let mut a = vec!["run", "--json", "--duration", "3"];
        a.extend_from_slice(args);
        let out = bin().args(&a).output().unwrap();
        assert!(out.status.success(), "{a:?} must run");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.lines().any(|l| l.starts_with("warning: ")),
            "{a:?}: {err}"
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let codes: Vec<&str> = v["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w["code"].as_str().unwrap())
            .collect();
        assert!(codes.contains(code), "{a:?}: {codes:?}");
    }
    let v = json(&["run", "--json", "--duration", "3"]);
    assert!(
        v["warnings"].as_array().unwrap().is_empty(),
        "defaults warn: {}",
        v["warnings"]
    );
}

#[test]
fn bad_inputs_give_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("big.csv");
    std::fs::write(
        dir.path().join("c.csv"),
        "time_s,az_m_s2\n0,1e308\n0.001,-1e308\n0.002,1e308\n",
    )
    .unwrap();
    let c = dir.path().join("c.csv");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["run", "--step", "10parsecs"], "--step"),
        (vec!["run", "--step", "1e308"], "caused by --step"),
        (vec!["run", "--set", "m=1e308"], "caused by --set m="),
        (vec!["run", "--set", "k1=1e308"], "not finite"),
        (vec!["run", "--set", "a=1e200"], "overflow"),
        (vec!["run", "--set", "d=1e200"], "overflow"),
        // A check across parameters names the parameter by its flag.
        (
            vec!["run", "--set", "b=0", "--set", "d=0"],
            "--set b: the wheelbase",
        ),
        (
            vec!["sweep", "--vehicles", "five-dof,three-dof", "--set", "J=-1"],
            "--set J",
        ),
        (vec!["run", "--tau", "1e308"], "--tau"),
        (vec!["run", "--tau", "1e6"], "--tau"),
        (vec!["run", "--dt", "5", "--duration", "3"], "--dt"),
        (vec!["comfort", "--input", c.to_str().unwrap()], "overflow"),
        (vec!["weighting", "--frequencies", "-1"], "--frequencies"),
        (vec!["sweep", "--speeds", "1:2:1000000000000"], "--speeds"),
        (
            vec![
                "sweep",
                "--steps",
                "0.01",
                "--output",
                csv.to_str().unwrap(),
                "--plot",
                "/nonexistent-folder/x.svg",
            ],
            "--plot",
        ),
        (vec!["allowable", "--step", "0.05"], "--step"),
        (vec!["sweep", "--speed-kmh", "40:120:9"], "--speeds-kmh"),
        (vec!["run", "--sped", "3"], "--speed"),
        (
            vec!["comfort", "--input", "/nonexistent.csv"],
            "nonexistent",
        ),
    ];
    for (args, needle) in &cases {
        one_line_error(args, needle);
    }
    assert!(
        !csv.exists(),
        "the sweep wrote its CSV before failing on --plot"
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "files left behind"
    );
}

#[test]
fn negative_numbers_are_values() {
    let out = bin()
        .args([
            "sweep",
            "--steps",
            "-0.01,0.01",
            "--speeds",
            "20",
            "--duration",
            "3",
            "--tire-contact",
            "linear",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A step down and the same step up give the same |response| on a rigid
    // road with the linear tire (a unilateral tire takes no pull at the drop).
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 2);
    let mtvv = |r: &str| r.split(',').nth(7).unwrap().parse::<f64>().unwrap();
    assert!((mtvv(rows[0]) / mtvv(rows[1]) - 1.0).abs() < 1e-9);
}

#[test]
fn a_full_stdout_is_an_error() {
    for args in [
        vec!["run"],
        vec!["modes"],
        vec!["weighting"],
        vec!["allowable"],
    ] {
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = bin().args(&args).stdout(f).output().unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("standard output"));
    }
}

#[test]
fn comfort_reads_a_run_history_by_default() {
    // The contract: comfort on `run --output` reports the run's MTVV within
    // 0.5 % (the run weights its continuous acceleration exactly, comfort the
    // samples) without naming a column.
    let dir = tempfile::tempdir().unwrap();
    let h = dir.path().join("h.csv");
    for extra in [
        &[][..],
        &["--approach", "slab", "--slab-length", "10"][..],
        &["--vehicle", "three-dof", "--speed-kmh", "80"][..],
    ] {
        let mut a = vec!["run", "--json", "--output", h.to_str().unwrap()];
        a.extend_from_slice(extra);
        let run = json(&a)["mtvv_m_s2"].as_f64().unwrap();
        let c = json(&["comfort", "--input", h.to_str().unwrap(), "--json"]);
        assert_eq!(c["column"], "rider_acc_m_s2");
        let m = c["mtvv_m_s2"].as_f64().unwrap();
        assert!(
            (m / run - 1.0).abs() < 5e-3,
            "{extra:?}: comfort {m} vs run {run}"
        );
    }
    one_line_error(
        &[
            "comfort",
            "--input",
            h.to_str().unwrap(),
            "--column",
            "y1_m",
        ],
        "not an acceleration",
    );
}

#[test]
fn interrupted_sweep_leaves_no_temporary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.csv");
    let mut child = bin()
        .args([
            "sweep",
            "--speeds",
            "5:35:200000",
            "--output",
            out.to_str().unwrap(),
            "--threads",
            "1",
        ])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until the temporary exists, then send SIGTERM.
    let t = Instant::now();
    while std::fs::read_dir(dir.path()).unwrap().count() == 0
        && t.elapsed() < Duration::from_secs(20)
    {
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status();
    let status = child.wait().unwrap();
    assert!(!status.success());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "a temporary was left"
    );
}

#[test]
fn criteria_in_a_scenario_file_equal_the_flags() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("c.toml");
    std::fs::write(
        &f,
        "[criteria]\nmtvv_limit_m_s2 = \"0.5m/s2\"\nmax_tire_force_n = \"60kN\"\n",
    )
    .unwrap();
    let file = json(&["allowable", "--json", "--scenario", f.to_str().unwrap()]);
    let flags = json(&[
        "allowable",
        "--json",
        "--mtvv-limit",
        "0.5",
        "--max-tire-force-n",
        "60000",
    ]);
    assert_eq!(file["allowable_step_m"], flags["allowable_step_m"]);
    assert_eq!(file["governing"], flags["governing"]);
    // A flag overrides the file.
    let over = json(&[
        "allowable",
        "--json",
        "--scenario",
        f.to_str().unwrap(),
        "--max-tire-force-n",
        "1e9",
    ]);
    let only_mtvv = json(&["allowable", "--json", "--mtvv-limit", "0.5"]);
    assert_eq!(over["allowable_step_m"], only_mtvv["allowable_step_m"]);
    std::fs::write(&f, "[criteria]\nmtvv_limt_m_s2 = 1\n").unwrap();
    one_line_error(
        &["allowable", "--scenario", f.to_str().unwrap()],
        "mtvv_limt_m_s2",
    );
}

#[test]
fn us_units_in_text_and_csv() {
    let dir = tempfile::tempdir().unwrap();
    let (si, us) = (dir.path().join("si.csv"), dir.path().join("us.csv"));
    for (p, u) in [(&si, "si"), (&us, "us")] {
        let out = bin()
            .args([
                "run",
                "--duration",
                "2",
                "--units",
                u,
                "--output",
                p.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(out.status.success());
    }
    let read = |p: &std::path::Path| {
        let text = std::fs::read_to_string(p).unwrap();
        let mut lines = text.lines();
        let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
            .collect();
        (head, rows)
    };
    let ((hs, rs), (hu, ru)) = (read(&si), read(&us));
    let col = |h: &[String], n: &str| h.iter().position(|x| x == n).unwrap();
    // 1 in = 0.0254 m; 1 lbf = 4.4482216152605 N; accelerations stay m/s².
    for (a, b, f) in [
        ("y2_m", "y2_in", 1.0 / 0.0254),
        (
            "tire_force_rear_n",
            "tire_force_rear_lbf",
            1.0 / 4.448_221_615_260_5,
        ),
        ("rider_acc_m_s2", "rider_acc_m_s2", 1.0),
    ] {
        let (i, j) = (col(&hs, a), col(&hu, b));
        for (x, y) in rs.iter().zip(&ru) {
            assert!(
                (x[i] * f - y[j]).abs() <= 1e-9 * y[j].abs().max(1e-12),
                "{a} -> {b}"
            );
        }
    }
    let text = String::from_utf8(
        bin()
            .args(["allowable", "--units", "us"])
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    let si_json = json(&["allowable", "--json"]);
    let inches = si_json["allowable_step_m"].as_f64().unwrap() / 0.0254;
    assert!(text.contains(&format!("{inches:.2} in")), "{text}");
    assert!(text.contains("mph"), "{text}");
    one_line_error(&["run", "--units", "metric"], "--units");
}

#[test]
fn scenario_values_take_units_too() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("s.toml");
    std::fs::write(
        &f,
        "step_m = \"20mm\"\nspeed_m_s = \"100km/h\"\n[set]\nm = \"7.885t\"\nk3 = \"480kN/m\"\n",
    )
    .unwrap();
    let a = json(&[
        "run",
        "--json",
        "--duration",
        "3",
        "--scenario",
        f.to_str().unwrap(),
    ]);
    let b = json(&[
        "run",
        "--json",
        "--duration",
        "3",
        "--step",
        "0.02",
        "--speed-kmh",
        "100",
        "--set",
        "m=7885",
        "--set",
        "k3=480000",
    ]);
    assert_eq!(a["mtvv_m_s2"], b["mtvv_m_s2"]);
    assert_eq!(a["max_tire_force_n"], b["max_tire_force_n"]);
    std::fs::write(&f, "[set]\nm = \"7.885 parsecs\"\n").unwrap();
    one_line_error(&["run", "--scenario", f.to_str().unwrap()], "[set] m");
}
