//! Fleets (docs/model.md §9) against independent computations: the
//! deterministic allowable for a degenerate fleet, the deterministic
//! allowable integrated against the same distribution on a fine grid, and
//! the coverage of the distribution-free confidence interval over seeds.

use bridgebump::design::{Criteria, SearchOptions, allowable};
use bridgebump::fleet::Fleet;
use bridgebump::fleet::distribution::normal_cdf;
use bridgebump::fleet::run::fleet_allowable;
use bridgebump::scenario::{Case, CriteriaSettings, Scenario};
use bridgebump::vehicle::VehicleParams;

fn slab() -> Case {
    Scenario {
        approach: Some("slab".into()),
        slab_length_m: Some(10.0),
        ..Default::default()
    }
    .resolve()
    .unwrap()
}

fn criteria() -> Criteria {
    Criteria::from_settings(&CriteriaSettings::default()).unwrap()
}

/// The deterministic allowable settlement of `case` at `speed_m_s` with
/// the mass `m` (kg) of the body.
fn deterministic(case: &Case, speed_m_s: f64, m: Option<f64>) -> f64 {
    let mut c = Case {
        speed_m_s,
        ..case.clone()
    };
    if let Some(m) = m {
        c.vehicle.set("m", "m", m).unwrap();
    }
    let mut ev = c.evaluator(true).unwrap();
    allowable(&c, &criteria(), &mut ev, SearchOptions::default())
        .unwrap()
        .allowable_settlement_m
        .unwrap()
}

fn fleet(text: &str) -> Fleet {
    Fleet::from_toml_str(text, &VehicleParams::paper_truck()).unwrap()
}

#[test]
fn a_degenerate_fleet_is_the_deterministic_answer() {
    let case = slab();
    let f = fleet(
        "samples = 16\nseed = 5\n[speed]\ndistribution = \"fixed\"\nvalue = \"100km/h\"\n[[vehicles]]\npreset = \"five-dof\"\n",
    );
    let a = fleet_allowable(&f, &case, &criteria(), 95.0, None).unwrap();
    let d = deterministic(&case, 100.0 / 3.6, None);
    assert!((a.answer_m - d).abs() <= 1e-9 * d, "{} vs {d}", a.answer_m);
    for c in &a.crossings {
        assert!((c.allowable_m - d).abs() <= 1e-9 * d);
    }
    assert_eq!(a.probability_of_exceedance, 0.0);
}

/// The settlement tolerated by `share` of the crossings when the allowable
/// is `values[i]` with probability `weights[i]` (a fine grid of the
/// distribution): the largest s with Σ w·[a ≥ s] ≥ share.
fn integrated(values: &[f64], weights: &[f64], share: f64) -> f64 {
    let total: f64 = weights.iter().sum();
    let mut pairs: Vec<(f64, f64)> = values
        .iter()
        .copied()
        .zip(weights.iter().map(|w| w / total))
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Tolerated share at s = pairs[k].0 is the weight from k on.
    let mut above = 1.0;
    let mut answer = pairs[0].0;
    for (v, w) in pairs {
        if above >= share {
            answer = v;
        }
        above -= w;
    }
    answer
}

/// A fine grid of a normal(mean, sd) truncated to [lo, hi]: midpoints and
/// their probabilities.
fn normal_grid(mean: f64, sd: f64, lo: f64, hi: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let h = (hi - lo) / n as f64;
    (0..n)
        .map(|i| {
            let (a, b) = (lo + i as f64 * h, lo + (i + 1) as f64 * h);
            (
                (a + b) / 2.0,
                normal_cdf((b - mean) / sd) - normal_cdf((a - mean) / sd),
            )
        })
        .unzip()
}

const SPEED_FLEET: &str = "samples = 4000\nseed = 3\n[speed]\ndistribution = \"normal\"\nmean = \"90km/h\"\nsd = \"12km/h\"\nmin = \"50km/h\"\nmax = \"130km/h\"\n[[vehicles]]\npreset = \"five-dof\"\n";

#[test]
fn speed_only_percentile_matches_the_integrated_allowable() {
    let case = slab();
    let (v, w) = normal_grid(25.0, 12.0 / 3.6, 50.0 / 3.6, 130.0 / 3.6, 240);
    let a: Vec<f64> = v.iter().map(|&s| deterministic(&case, s, None)).collect();
    let want = integrated(&a, &w, 0.95);
    let got = fleet_allowable(&fleet(SPEED_FLEET), &case, &criteria(), 95.0, None).unwrap();
    let rel = (got.answer_m - want).abs() / want;
    eprintln!(
        "speed only: fleet {} m, integrated {want} m, {rel:.2e} relative",
        got.answer_m
    );
    assert!(
        rel < 0.02,
        "fleet {} vs integrated {want} ({rel:.4})",
        got.answer_m
    );
    // The interval holds the integrated value.
    let (lo, hi) = got.confidence_m;
    assert!(
        lo.unwrap() <= want * 1.005 && hi.unwrap() >= want * 0.995,
        "{lo:?} {hi:?} {want}"
    );
}

#[test]
fn one_parameter_percentile_matches_the_integrated_allowable() {
    let case = slab();
    let m0 = VehicleParams::paper_truck().get("m").unwrap();
    let (m, w) = normal_grid(m0, 0.1 * m0, 0.5 * m0, 1.5 * m0, 160);
    let speed = 100.0 / 3.6;
    let a: Vec<f64> = m
        .iter()
        .map(|&x| deterministic(&case, speed, Some(x)))
        .collect();
    let want = integrated(&a, &w, 0.90);
    let f = fleet(&format!(
        "samples = 2000\nseed = 9\n[speed]\ndistribution = \"fixed\"\nvalue = \"100km/h\"\n[[vehicles]]\npreset = \"five-dof\"\n[vehicles.vary]\nm = {{ distribution = \"normal\", cov = 0.1, min = {}, max = {} }}\n",
        0.5 * m0,
        1.5 * m0
    ));
    let got = fleet_allowable(&f, &case, &criteria(), 90.0, None).unwrap();
    let rel = (got.answer_m - want).abs() / want;
    eprintln!(
        "mass only: fleet {} m, integrated {want} m, {rel:.2e} relative",
        got.answer_m
    );
    assert!(
        rel < 0.02,
        "fleet {} vs integrated {want} ({rel:.4})",
        got.answer_m
    );
}

#[test]
fn the_confidence_interval_covers_the_integrated_value() {
    let case = slab();
    let (v, w) = normal_grid(25.0, 12.0 / 3.6, 50.0 / 3.6, 130.0 / 3.6, 240);
    let a: Vec<f64> = v.iter().map(|&s| deterministic(&case, s, None)).collect();
    let want = integrated(&a, &w, 0.90);
    let mut covered = 0;
    for seed in 0..50 {
        let text = SPEED_FLEET
            .replace("samples = 4000", "samples = 200")
            .replace("seed = 3", &format!("seed = {seed}"));
        let got = fleet_allowable(&fleet(&text), &case, &criteria(), 90.0, None).unwrap();
        let (lo, hi) = got.confidence_m;
        if lo.is_some_and(|l| l <= want) && hi.is_some_and(|h| h >= want) {
            covered += 1;
        }
    }
    eprintln!("the interval holds the integrated value in {covered} of 50 seeds");
    assert!(covered >= 45, "covered in {covered} of 50 seeds");
}

#[test]
fn bad_fleet_files_name_their_key() {
    let base = VehicleParams::paper_truck();
    let good = "[speed]\ndistribution = \"normal\"\nmean = 25\nsd = 3\n[[vehicles]]\npreset = \"five-dof\"\n";
    assert!(Fleet::from_toml_str(good, &base).is_ok());
    for (text, needle) in [
        (good.replace("normal", "gaussian"), "speed.distribution"),
        (good.replace("sd = 3", "sd = -3"), "speed.sd"),
        (
            good.replace("sd = 3", "sd = 3\nmin = 70\nmax = 80"),
            "speed.min",
        ),
        (
            good.replace("sd = 3", "sd = 3\nmin = 30\nmax = 20"),
            "speed.min",
        ),
        (good.replace("sd = 3", "sd = 3\nspread = 2"), "speed.spread"),
        (format!("{good}share = 0\n"), "vehicles.share"),
        (
            format!("{good}[vehicles.vary]\nm = {{ distribution = \"normal\", cov = -0.1 }}\n"),
            "vehicles[0].vary.m.cov",
        ),
        (
            format!("{good}[vehicles.vary]\nzz = {{ distribution = \"normal\", cov = 0.1 }}\n"),
            "vehicles[0].vary.zz",
        ),
        (good.replace("five-dof", "tank"), "vehicles[0].preset"),
        (format!("samples = 0\n{good}"), "samples"),
        (format!("samples = 70000\n{good}"), "samples"),
        (format!("sed = 1\n{good}"), "did you mean 'seed'"),
        (
            good.replace("[[vehicles]]\npreset = \"five-dof\"\n", ""),
            "vehicles",
        ),
    ] {
        let e = Fleet::from_toml_str(&text, &base).unwrap_err().to_string();
        assert!(e.contains(needle), "{needle}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
}
