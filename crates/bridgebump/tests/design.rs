//! Allowable-settlement search and sweeps.

mod common;

use bridgebump::design::allowable::dynamic_load_factor;
use bridgebump::design::{
    Criteria, Governing, Grid, LimitCurve, MtvvLimit, Outcome, SearchOptions, Task, allowable,
    run_sweep,
};
use bridgebump::paper;
use bridgebump::ride::Evaluator;
use bridgebump::scenario::{Approach, Case, Scenario};

fn evaluator(case: &Case) -> Evaluator {
    case.evaluator(false).unwrap()
}

/// The allowable search with the default options.
fn solve(
    case: &Case,
    cr: &Criteria,
    ev: &mut Evaluator,
) -> bridgebump::Result<bridgebump::design::Allowable> {
    allowable(case, cr, ev, SearchOptions::default())
}

fn with_step(case: &Case, u: f64) -> Case {
    let mut c = case.clone();
    c.approach = Approach::Step { step_m: u };
    c
}

/// Independent bisection on MTVV(u) − limit, to 1e-7 relative.
fn bisect_step(case: &Case, limit: f64, mut lo: f64, mut hi: f64) -> f64 {
    let mut ev = evaluator(case);
    while hi - lo > 1e-7 * hi {
        let mid = 0.5 * (lo + hi);
        let m = ev.evaluate(&with_step(case, mid).drive()).unwrap();
        if m.mtvv_m_s2 > limit {
            hi = mid
        } else {
            lo = mid
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn rigid_level_allowable_is_the_linear_prediction() {
    // On a rigid road and a level deck MTVV ∝ u, so u* = u0·limit/MTVV(u0).
    let case = paper::case_one_step_rigid().resolve().unwrap();
    let mut ev = evaluator(&case);
    let m0 = ev.evaluate(&case.drive()).unwrap();
    let predicted = 0.01 * 1.0 / m0.mtvv_m_s2;
    let a = solve(&case, &Criteria::default(), &mut ev).unwrap();
    let got = a.allowable_step_m.unwrap();
    assert!((got / predicted - 1.0).abs() < 2e-4, "{got} vs {predicted}");
    assert_eq!(a.governing, Governing::Mtvv);
}

#[test]
fn compliant_roadway_meets_the_tolerance() {
    // With k = 6e6 N/m the drop is u + P/k: MTVV is affine, not proportional, in u.
    let case = paper::case_one_step().resolve().unwrap();
    let mut ev = evaluator(&case);
    let m1 = ev
        .evaluate(&with_step(&case, 0.01).drive())
        .unwrap()
        .mtvv_m_s2;
    let m2 = ev
        .evaluate(&with_step(&case, 0.02).drive())
        .unwrap()
        .mtvv_m_s2;
    assert!(
        (m2 / m1 - 2.0).abs() > 0.01,
        "MTVV should not be proportional: {m1} {m2}"
    );
    let a = solve(&case, &Criteria::default(), &mut ev).unwrap();
    let got = a.allowable_step_m.unwrap();
    let exact = bisect_step(&case, 1.0, 0.0, 0.5);
    assert!(
        (got / exact - 1.0).abs() < 1e-4,
        "{got} vs bisection {exact}"
    );
}

#[test]
fn frequency_dependent_limit() {
    let mut case = paper::case_one_step_rigid().resolve().unwrap();
    case.speed_m_s = 20.0;
    let curve = LimitCurve::parse("--mtvv-limit-curve", "0.5:0.6,2:1.2,8:2").unwrap();
    let cr = Criteria {
        mtvv: MtvvLimit::Curve(curve.clone()),
        ..Default::default()
    };
    let mut ev = evaluator(&case);
    let a = solve(&case, &cr, &mut ev).unwrap();
    let m = &a.metrics;
    let limit = curve.limit_at(m.frequency_hz);
    assert!(
        (m.mtvv_m_s2 / limit - 1.0).abs() < 2e-4,
        "{} vs {limit}",
        m.mtvv_m_s2
    );
    // The limit used is not the 1.0 default: the curve moved the answer.
    let plain = solve(&case, &Criteria::default(), &mut ev).unwrap();
    assert!((a.allowable_step_m.unwrap() / plain.allowable_step_m.unwrap() - limit).abs() < 1e-3);
}

#[test]
fn force_criteria_and_lift_off_govern_when_built_to() {
    let case = paper::case_one_step_rigid().resolve().unwrap();
    let mut ev = evaluator(&case);
    let statics = ev.model.static_loads_n();
    let rear = statics[1];
    // A tire-force limit 5 % over the rear static load binds long before MTVV 1.0.
    let cr = Criteria {
        max_tire_force_n: Some(1.05 * rear),
        ..Default::default()
    };
    let a = solve(&case, &cr, &mut ev).unwrap();
    assert_eq!(a.governing, Governing::MaxTireForce);
    assert!((a.metrics.max_tire_force_n / (1.05 * rear) - 1.0).abs() < 2e-4);
    // Dynamic load factor 1.05.
    let cr = Criteria {
        max_dynamic_load_factor: Some(1.05),
        ..Default::default()
    };
    let a = solve(&case, &cr, &mut ev).unwrap();
    assert_eq!(a.governing, Governing::DynamicLoadFactor);
    assert!((dynamic_load_factor(&a.metrics) / 1.05 - 1.0).abs() < 2e-4);
    // Lift-off with a very loose MTVV limit.
    let cr = Criteria {
        mtvv: MtvvLimit::Constant(50.0),
        no_lift_off: true,
        ..Default::default()
    };
    let a = solve(&case, &cr, &mut ev).unwrap();
    assert_eq!(a.governing, Governing::LiftOff);
    let min = a
        .metrics
        .tire_min_force_n
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    assert!(
        min >= 0.0 && min < 1e-3 * rear,
        "min tire force at the allowable step: {min}"
    );
}

#[test]
fn no_bracket_is_said_clearly() {
    let case = paper::case_one_step_rigid().resolve().unwrap();
    let mut ev = evaluator(&case);
    // A limit no step up to 1 m reaches.
    let cr = Criteria {
        mtvv: MtvvLimit::Constant(1e6),
        ..Default::default()
    };
    let e = solve(&case, &cr, &mut ev).unwrap_err().to_string();
    assert!(e.contains("never bind"), "{e}");
    // A deck slope that alone violates a tiny limit.
    let mut sloped = Scenario {
        deck_slope: Some(0.05),
        ..paper::case_one_step_rigid()
    }
    .resolve()
    .unwrap();
    sloped.duration_s = Some(3.0);
    let mut ev = evaluator(&sloped);
    let cr = Criteria {
        max_tire_force_n: Some(1.0),
        ..Default::default()
    };
    let e = solve(&sloped, &cr, &mut ev).unwrap_err().to_string();
    assert!(e.contains("even with no step"), "{e}");
}

#[test]
fn allowable_slab_reports_settlement() {
    let case = paper::case_two_slab().resolve().unwrap();
    let mut ev = evaluator(&case);
    let a = solve(&case, &Criteria::default(), &mut ev).unwrap();
    let t = a.allowable_slope.unwrap();
    assert!((a.allowable_settlement_m.unwrap() - 10.0 * t).abs() < 1e-15);
    assert!((a.metrics.mtvv_m_s2 - 1.0).abs() < 2e-4);
}

fn sweep_rows(threads: usize, task: &Task) -> Vec<String> {
    let base = paper::case_two_slab().resolve().unwrap();
    let grid = Grid {
        slab_lengths_m: vec![6.0, 12.0],
        speeds_m_s: vec![12.0, 20.0, 28.0],
        ..Default::default()
    };
    let plan = grid.plan(&base).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut out = Vec::new();
    run_sweep(
        &plan,
        task,
        Some(&pool),
        4,
        |p, o| {
            out.push(bridgebump::design::sweep::row(p, o).join(","));
            if let Outcome::NoSolution(m) = o {
                panic!("{m}");
            }
            Ok(())
        },
        |_| {},
    )
    .unwrap();
    out
}

#[test]
fn sweep_rows_identical_with_one_and_two_threads() {
    for task in [
        Task::Simulate,
        Task::Allowable(Criteria::default(), SearchOptions::default()),
    ] {
        let a = sweep_rows(1, &task);
        let b = sweep_rows(2, &task);
        assert_eq!(a.len(), 6);
        assert_eq!(a, b);
        // Grid order: slab length outer, speed inner.
        assert!(a[0].contains(",12,") && a[1].contains(",20,"), "{a:?}");
    }
}

/// The rows and the simulation count of a sweep.
fn rows_of(base: &Case, grid: &Grid, threads: usize, task: &Task) -> (Vec<Vec<String>>, usize) {
    let plan = grid.plan(base).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut out = Vec::new();
    let sims = run_sweep(
        &plan,
        task,
        Some(&pool),
        7,
        |p, o| {
            out.push(bridgebump::design::sweep::row(p, o));
            Ok(())
        },
        |_| {},
    )
    .unwrap();
    (out, sims)
}

/// Rows superposed from two runs a speed equal the rows of a simulation
/// each (to 1e-10 of each number, seen ≤ 1e-12: they differ by rounding only): a rigid
/// slab, a compliant step (linear tire), a slab on a sloping deck (a
/// non-zero response at slope 0) with unilateral contact, and unilateral
/// steps up to ones that make the rear wheel hop (those rows simulated);
/// the rows are the same to the bit with one and two threads.
#[test]
fn superposed_sweep_rows_equal_simulated_ones() {
    let unilateral_step = Scenario::default().resolve().unwrap();
    let deck = Scenario {
        deck_slope: Some(0.01),
        tire_contact: Some("unilateral".into()),
        ..paper::case_two_slab()
    }
    .resolve()
    .unwrap();
    // Roads not affine in the amount (a footprint's tabulated parabolas at
    // a slab's kinks, a rolling wheel's path): a simulation each.
    let enveloped = |envelope: &str, base: Scenario| {
        Scenario {
            tire_envelope: Some(envelope.into()),
            ..base
        }
        .resolve()
        .unwrap()
    };
    let footprint_slab = enveloped("footprint", paper::case_two_slab());
    let rolling_step = enveloped("rolling-circle", paper::case_one_step());
    let footprint_step = enveloped("footprint", paper::case_one_step());
    let slopes = vec![-0.012, 0.0, 0.004, 0.01, 0.03];
    let steps = vec![0.0, 0.01, 0.03, 0.05, 0.08];
    let speeds = vec![12.0, 25.0, 33.33];
    let cases: Vec<(&str, Case, Grid, bool)> = vec![
        (
            "rigid slab",
            paper::case_two_slab().resolve().unwrap(),
            Grid {
                slab_slopes: slopes.clone(),
                speeds_m_s: speeds.clone(),
                ..Default::default()
            },
            false,
        ),
        (
            "compliant step",
            paper::case_one_step().resolve().unwrap(),
            Grid {
                steps_m: steps.clone(),
                speeds_m_s: speeds.clone(),
                ..Default::default()
            },
            false,
        ),
        (
            "deck slope, unilateral",
            deck,
            Grid {
                slab_slopes: slopes.clone(),
                slab_lengths_m: vec![6.0, 12.0],
                speeds_m_s: speeds.clone(),
                ..Default::default()
            },
            true,
        ),
        (
            "footprint step",
            footprint_step,
            Grid {
                steps_m: steps.clone(),
                speeds_m_s: speeds.clone(),
                ..Default::default()
            },
            false,
        ),
        (
            "unilateral steps",
            unilateral_step,
            Grid {
                steps_m: steps.clone(),
                speeds_m_s: speeds.clone(),
                ..Default::default()
            },
            true,
        ),
    ];
    for (name, base, slab) in [
        ("footprint slab", footprint_slab, true),
        ("rolling-circle step", rolling_step, false),
    ] {
        let grid = Grid {
            slab_slopes: if slab { slopes.clone() } else { Vec::new() },
            steps_m: if slab { Vec::new() } else { steps.clone() },
            speeds_m_s: speeds.clone(),
            ..Default::default()
        };
        let (_, sims) = rows_of(&base, &grid, 2, &Task::Simulate);
        assert_eq!(sims, grid.speeds_m_s.len() * 5, "{name}");
    }
    for (name, base, grid, unilateral) in cases {
        let (fast, sims) = rows_of(&base, &grid, 2, &Task::Simulate);
        let (each, sims_each) = rows_of(&base, &grid, 2, &Task::SimulateEach);
        assert_eq!(sims_each, each.len(), "{name}");
        // Two runs a (length, speed) — one on a level, rigid road — and one
        // a row whose wheel leaves the road under unilateral contact.
        let runs = if bridgebump::design::allowable::level_and_rigid(&base) {
            1
        } else {
            2
        };
        let pairs = runs * grid.speeds_m_s.len() * grid.slab_lengths_m.len().max(1);
        let lift = bridgebump::design::sweep::header(false)
            .iter()
            .position(|h| *h == "lift_off")
            .unwrap();
        let hopping = each.iter().filter(|r| r[lift] == "true").count();
        assert_eq!(sims, pairs + if unilateral { hopping } else { 0 }, "{name}");
        assert_eq!(fast.len(), each.len());
        for (a, b) in fast.iter().zip(&each) {
            for (x, y) in a.iter().zip(b) {
                match (x.parse::<f64>(), y.parse::<f64>()) {
                    (Ok(p), Ok(q)) => assert!(
                        (p - q).abs() <= 1e-10 * p.abs().max(q.abs()) + 1e-13,
                        "{name}: {x} vs {y} in {a:?} / {b:?}"
                    ),
                    _ => assert_eq!(x, y, "{name}: {a:?} / {b:?}"),
                }
            }
        }
        assert_eq!(rows_of(&base, &grid, 1, &Task::Simulate).0, fast, "{name}");
    }
}

/// Superposition answers as the full search does (to its tolerance, 1e-4),
/// with one or two simulations; a wheel hop falls back to the root finder.
#[test]
fn superposition_equals_the_full_search() {
    use bridgebump::scenario::Scenario;
    let full = SearchOptions {
        superposition: false,
        ..SearchOptions::default()
    };
    let cases: Vec<(&str, Scenario)> = vec![
        (
            "slab, unilateral",
            Scenario {
                tire_contact: Some("unilateral".into()),
                ..paper::case_two_slab()
            },
        ),
        ("step, compliant, linear tire", paper::case_one_step()),
        (
            "slab, deck slope, linear tire",
            Scenario {
                deck_slope: Some(0.01),
                ..paper::case_two_slab()
            },
        ),
    ];
    for (name, sc) in cases {
        let case = sc.resolve().unwrap();
        let mut ev = evaluator(&case);
        let fast = solve(&case, &Criteria::default(), &mut ev).unwrap();
        let slow = allowable(&case, &Criteria::default(), &mut ev, full).unwrap();
        assert_eq!(fast.method.name(), "superposition", "{name}");
        assert_eq!(slow.method.name(), "search", "{name}");
        // One run on a level, rigid road (its x = 0 response is zero), else two.
        let runs = if bridgebump::design::allowable::level_and_rigid(&case) {
            1
        } else {
            2
        };
        assert_eq!(fast.simulations, runs, "{name}");
        let (a, b) = (
            fast.allowable_step_m.or(fast.allowable_slope).unwrap(),
            slow.allowable_step_m.or(slow.allowable_slope).unwrap(),
        );
        assert!((a / b - 1.0).abs() < 2e-4, "{name}: {a} vs {b}");
        assert!(fast.simulations < slow.simulations, "{name}");
        // The superposed root is located to 1e-9: the full search run that
        // tightly lands on it (each within 1e-9, hence 3e-9 apart).
        let tight = allowable(
            &case,
            &Criteria::default(),
            &mut ev,
            SearchOptions {
                rel_tol: 1e-9,
                ..full
            },
        )
        .unwrap();
        let c = tight.allowable_step_m.or(tight.allowable_slope).unwrap();
        assert!((a / c - 1.0).abs() < 3e-9, "{name}: {a} vs {c}");
    }
    // A footprint over a slab, a rolling wheel: not affine — the search.
    for sc in [
        Scenario {
            tire_envelope: Some("footprint".into()),
            ..paper::case_two_slab()
        },
        Scenario {
            tire_envelope: Some("rolling-circle".into()),
            ..paper::case_one_step()
        },
    ] {
        let case = sc.resolve().unwrap();
        let mut ev = evaluator(&case);
        let a = solve(&case, &Criteria::default(), &mut ev).unwrap();
        assert_eq!(a.method.name(), "search", "{sc:?}");
    }
    // The default step: the rear wheel hops at the answer — the full search.
    let case = Scenario::default().resolve().unwrap();
    let mut ev = evaluator(&case);
    let a = solve(&case, &Criteria::default(), &mut ev).unwrap();
    assert_eq!(a.method.name(), "search");
    assert!(a.metrics.lift_off);
    // A frequency-dependent limit re-evaluates the combined response's frequency.
    let cr = Criteria {
        mtvv: MtvvLimit::Curve(LimitCurve::parse("x", "1:0.8,4:1.6").unwrap()),
        ..Criteria::default()
    };
    let case = paper::case_two_slab().resolve().unwrap();
    let mut ev = evaluator(&case);
    let fast = solve(&case, &cr, &mut ev).unwrap();
    let slow = allowable(&case, &cr, &mut ev, full).unwrap();
    assert_eq!(fast.method.name(), "superposition");
    let (a, b) = (fast.allowable_slope.unwrap(), slow.allowable_slope.unwrap());
    assert!((a / b - 1.0).abs() < 2e-4, "{a} vs {b}");
}

/// Where a wheel already leaves the road at x = 0 the response is not
/// affine in x and the root finder runs on simulations; it starts from the
/// root the two runs' superposition predicts instead of doubling from the
/// first trial. Over a 32 mm drop with a slab settling behind it (the
/// unknown), both searches land on the same root (each within its
/// tolerance, 1e-4) and the seeded one takes fewer simulations.
#[test]
fn a_search_seeded_by_superposition_finds_the_same_root() {
    use bridgebump::design::allowable::{Family, solve as solve_family};
    use bridgebump::profile::{Direction, Profile};

    let case = Scenario::default().resolve().unwrap();
    let drive_at = |x: f64| {
        let pts = [
            (-60.0, 0.032),
            (0.0, 0.032),
            (0.0, 0.0),
            (8.0, -x),
            (150.0, -x),
        ];
        let profile = Profile::from_points(&pts, "test").unwrap();
        common::drive(
            &profile,
            Direction::Down,
            27.78,
            10.0,
            None,
            bridgebump::solver::TireContact::Unilateral,
        )
    };
    let family = Family {
        drive_at: &drive_at,
        first: 0.01,
        bound: 1.0,
        lower: 0.0,
        what: "settlement",
        verify: true,
        zero_at_zero: false,
    };
    let mut ev = evaluator(&case);
    let cr = Criteria::default();
    let seeded = solve_family(&family, &cr, &mut ev, SearchOptions::default()).unwrap();
    assert!(seeded.at_zero.lift_off, "a wheel leaves the road at x = 0");
    let doubling = SearchOptions {
        superposition: false,
        ..SearchOptions::default()
    };
    let plain = solve_family(&family, &cr, &mut ev, doubling).unwrap();
    let tight = SearchOptions {
        rel_tol: 1e-10,
        ..doubling
    };
    let root = solve_family(&family, &cr, &mut ev, tight).unwrap().x;
    eprintln!(
        "seeded {} in {} simulations, doubling {} in {}, root {root}",
        seeded.x, seeded.simulations, plain.x, plain.simulations
    );
    for s in [&seeded, &plain] {
        assert_eq!(s.method.name(), "search");
        assert!((s.x / root - 1.0).abs() <= 1e-4, "{} vs {root}", s.x);
    }
    assert!(seeded.simulations < plain.simulations);
}
