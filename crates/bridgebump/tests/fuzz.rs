//! Fuzzing of the three text readers (the TOML scenario, the profile CSV, the
//! comfort record CSV) with proptest on arbitrary bytes and on CSV/TOML-like
//! text (the stable toolchain has no `cargo fuzz`): none may panic, and what
//! they accept must run. `cargo test --release` runs a few hundred inputs per
//! target; a long run sets a time budget per target:
//!
//! `BRIDGEBUMP_FUZZ_SECONDS=600 cargo test --release --test fuzz -- --nocapture`

mod common;

use bridgebump::comfort::{Analyser, ComfortOptions, record::parse_record};
use bridgebump::profile::{Direction, Profile};
use bridgebump::scenario::Scenario;
use bridgebump::solver::{Model, Roadway, simulate};
use bridgebump::vehicle::{Multibody, VehicleKind, VehicleParams};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::path::Path;
use std::time::{Duration, Instant};

/// Runs `check` on inputs from `strategy` until the time budget (or, without
/// one, 300 cases) is spent; a panic fails the test with the input.
fn fuzz<S: Strategy>(name: &str, strategy: S, check: impl Fn(S::Value) + Copy)
where
    S::Value: std::fmt::Debug,
{
    let budget = std::env::var("BRIDGEBUMP_FUZZ_SECONDS")
        .ok()
        .and_then(|v| v.parse::<u64>().ok());
    let start = Instant::now();
    let mut total = 0u64;
    loop {
        let cases = if budget.is_some() { 2000 } else { 300 };
        let mut runner = TestRunner::new(Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        });
        runner
            .run(&strategy, |v| {
                check(v);
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        total += u64::from(cases);
        match budget {
            Some(b) if start.elapsed() < Duration::from_secs(b) => {}
            _ => break,
        }
    }
    eprintln!(
        "{name}: {total} inputs in {:.1} s, no panic",
        start.elapsed().as_secs_f64()
    );
}

fn text_or_bytes(alphabet: &'static str) -> impl Strategy<Value = String> {
    prop_oneof![
        proptest::collection::vec(any::<u8>(), 0..600)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
        proptest::string::string_regex(alphabet).unwrap(),
    ]
}

/// A short crossing of the paper's quarter car over `profile` (bounded work).
fn drive_over(profile: &Profile) {
    if profile.breaks.len() > 64 {
        return;
    }
    let model = Model::new(
        Multibody::preset(VehicleKind::QuarterCar, &VehicleParams::paper_truck()),
        Roadway::default(),
        1e-3,
    )
    .unwrap();
    for dir in [Direction::Down, Direction::Up] {
        let d = common::drive(
            profile,
            dir,
            20.0,
            0.5,
            Some(0.5),
            bridgebump::solver::TireContact::Linear,
        );
        let mut rec = Vec::new();
        let _ = simulate(&model, &d, &mut Rec(&mut rec));
    }
}

struct Rec<'a>(&'a mut Vec<f64>);
impl bridgebump::solver::Observer for Rec<'_> {
    fn sample(&mut self, s: &bridgebump::solver::Sample<'_>) {
        self.0.push(s.out[0]);
    }
}

#[test]
fn toml_scenarios_never_panic() {
    fuzz(
        "toml",
        text_or_bytes(
            r#"((vehicle|step_m|slab_slope|speed_m_s|speed_kmh|dt_s|tau_s|approach|direction|weighting|duration_s|lead_in_m|\[set\]|J|m1|k3|a|b|d|roadway_stiffness_n_m) ?= ?("[-0-9a-zA-Z./%]{0,8}"|[-+0-9.e]{1,10}|true|\[\])?\n){0,8}"#,
        ),
        |s| {
            if let Ok(sc) = Scenario::from_toml_str(&s)
                && let Ok(case) = sc.resolve()
            {
                let _ = case.warnings();
            }
        },
    );
}

#[test]
fn profile_csvs_never_panic() {
    fuzz(
        "profile",
        text_or_bytes(
            r"(x_m,z_m\n)?(#[a-z ]{0,5}\n)?([-+0-9.eEinfa]{1,8},[-+0-9.eEinfa]{1,8}(,[0-9]{0,2})?\n){0,12}",
        ),
        |s| {
            if let Ok(p) = Profile::parse_csv(&s, Path::new("fuzz.csv")) {
                drive_over(&p);
            }
        },
    );
}

#[test]
fn comfort_records_never_panic() {
    fuzz(
        "comfort",
        (
            text_or_bytes(
                r"((time_s|az_m_s2|az_g|y1_m|a),){0,3}(time_s|az_m_s2|az_g)\n([-+0-9.eE]{1,8}(,[-+0-9.eE]{1,8}){0,3}\n){0,40}",
            ),
            proptest::option::of(prop_oneof![
                Just(-1.0),
                1e-3..1e4f64,
                Just(f64::NAN),
                Just(1e308)
            ]),
        ),
        |(s, fs)| {
            if let Ok(r) = parse_record(&s, Path::new("fuzz.csv"), None, fs)
                && r.samples.len() < 100_000
                && let Ok(mut a) = Analyser::new(ComfortOptions::default(), r.dt_s)
            {
                let _ = a.analyse(&r.samples);
            }
        },
    );
}

/// What a measured profile that was read must allow: its indices and a
/// short drive, within bounded work.
fn use_measured(m: &bridgebump::measured::MeasuredProfile) {
    assert!(m.validate("fuzz").is_ok(), "a profile read must be valid");
    assert!(m.dx_m >= bridgebump::measured::spacing::MIN_DX_M);
    if m.len() > 20_000 {
        return;
    }
    let _ = bridgebump::roughness::indices::indices(m, Some(10.0), Some(7.62), Some(2.0));
    if let Ok((_, p)) = bridgebump::measured::drive_profile(m, None, m.start_m, None, None) {
        drive_over(&p);
    }
}

#[test]
fn measured_profile_csvs_never_panic() {
    use bridgebump::measured::{ReadOptions, csv_format::parse_with};
    fuzz(
        "measured-csv",
        (
            text_or_bytes(
                r"((station_m|station_ft|Distance \(m\)|x_mm),(left_mm|right_in|z \[mm\]|left_mm)(,right_mm)?\n)?(#[a-z ]{0,5}\n)?([-+0-9.,;eEinfa\t ]{1,10}[,;\t ][-+0-9.eEinfa]{0,8}([,;\t ][0-9.]{0,3})?\n){0,16}",
            ),
            proptest::option::of(prop_oneof![Just(-1.0), 1e-7..2.0f64, Just(f64::NAN)]),
            any::<bool>(),
        ),
        |(s, resample_m, columns)| {
            let opts = ReadOptions {
                resample_m,
                columns: columns.then(|| vec!["station_m".into(), "left_mm".into()]),
            };
            if let Ok((m, _)) = parse_with(&s, Path::new("fuzz.csv"), &opts) {
                use_measured(&m);
            }
        },
    );
}

#[test]
fn erd_files_never_panic() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fuzz.erd");
    fuzz(
        "erd",
        text_or_bytes(
            r"ERDFILEV2\.00\n[-0-9.e]{1,4}, ?[-0-9.e]{1,5}, ?-1, ?1, ?5, ?[-0-9.e]{1,6}(, ?-1,)?\n((TITLE   |UNITSNAM|SHORTNAM|XUNITS  |XSTART  |LONGNAME)[a-z0-9. \t]{0,20}\n){0,5}(END\n)?([-+0-9.eEinfa]{1,6}( [-+0-9.eEinfa]{1,6})?\n){0,12}",
        ),
        |s| {
            std::fs::write(&path, s.as_bytes()).unwrap();
            if let Ok(m) = bridgebump::measured::MeasuredProfile::read(&path) {
                use_measured(&m);
            }
        },
    );
}

#[test]
fn manifests_never_panic() {
    use bridgebump::assess::Side;
    use bridgebump::assess::manifest::{Manifest, resolve};
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.csv");
    fuzz(
        "manifest",
        text_or_bytes(
            r"((file|joint_m|track|bridge|mtvv_limit_m_s2|no_lift_off|name|verdict),){0,4}(file|joint_m)\n(([a-z.]{0,6}|[-+0-9.e:]{1,8}|true|before),{0,4}[-+0-9.e]{0,6}\n){0,8}",
        ),
        |s| {
            std::fs::write(&path, s.as_bytes()).unwrap();
            if let Ok(m) = Manifest::read(&path) {
                for row in &m.rows {
                    let _ = resolve(&m, row, &Default::default(), Side::Before);
                }
            }
        },
    );
}
