//! Assessing a bridge end: the equivalent fit recovers a known shape under
//! known roughness, the remaining allowable settlement agrees with
//! `allowable` on a smooth synthetic approach, and adding it brings the
//! governing criterion to its limit.

use bridgebump::assess::{self, JointSpec, Options, Shape, ShapeFit, Side};
use bridgebump::design::{Criteria, SearchOptions, allowable};
use bridgebump::measured::{MeasuredProfile, Track};
use bridgebump::profile::Direction;
use bridgebump::roughness::synth::{Roughness, synthesize};
use bridgebump::scenario::{Approach, Case, Scenario};

/// A 200 m profile at `dx` with the joint at 100 m (deck before it): the
/// idealised shape `shape` plus ISO 8608 roughness of `gd` (none when 0).
fn bridge_end(shape: &ShapeFit, dx: f64, gd: f64, seed: u64, side: Side) -> MeasuredProfile {
    let n = (200.0 / dx).round() as usize + 1;
    let r = if gd > 0.0 {
        synthesize(
            &Roughness {
                gd_n0_m3: gd,
                waviness: 2.0,
                band_cycles_m: bridgebump::roughness::spectrum::BAND_CYCLES_M,
            },
            n,
            dx,
            seed,
        )
        .unwrap()
    } else {
        vec![0.0; n]
    };
    let z = (0..n)
        .map(|k| {
            let s = k as f64 * dx;
            let x = match side {
                Side::Before => s - 100.0,
                Side::After => 100.0 - s,
            };
            shape.height_m(x) + r[k]
        })
        .collect();
    MeasuredProfile {
        start_m: 0.0,
        dx_m: dx,
        tracks: vec![Track {
            name: "z".into(),
            z_m: z,
        }],
        title: String::new(),
        metadata: Vec::new(),
    }
}

fn shape(step_m: f64, settlement_m: f64, length_m: f64) -> ShapeFit {
    ShapeFit {
        a_m: 0.0,
        grade: 0.0,
        step_m,
        slab_slope: settlement_m / length_m,
        slab_length_m: length_m,
        residual_rms_m: 0.0,
    }
}

fn template() -> Case {
    // The footprint envelope (assess's default on measured profiles) for
    // the idealised cases too, so both see the same tire road.
    Scenario {
        tire_envelope: Some("footprint".into()),
        ..Scenario::default()
    }
    .resolve()
    .unwrap()
}

fn one_speed(kmh: f64, dir: Direction) -> Options {
    Options {
        speeds_m_s: vec![kmh / 3.6],
        directions: vec![dir],
        ..Options::default()
    }
}

/// The standard deviations of the step and the settlement that the linear
/// least-squares estimator (L′ known) gives on roughness of `gd` (w = 2):
/// each estimate is Σ wᵢ·r(xᵢ) for the estimator's row w, so its variance
/// is ∫ Gd(n)·|Σ wᵢ·e^{2πi·n·xᵢ}|² dn over the synthesis band (the random
/// phases make the cosines uncorrelated).
fn predicted_sigma(x: &[f64], l: f64, gd: f64) -> (f64, f64) {
    use nalgebra::{DMatrix, Matrix4};
    let f = DMatrix::from_fn(x.len(), 4, |i, j| {
        let h = if x[i] >= 0.0 { 1.0 } else { 0.0 };
        [1.0, x[i], -h, -x[i].clamp(0.0, l)][j]
    });
    let ftf: Matrix4<f64> = (f.transpose() * &f).fixed_view::<4, 4>(0, 0).into();
    let est =
        DMatrix::from_iterator(4, 4, ftf.try_inverse().unwrap().iter().copied()) * f.transpose();
    let (lo, hi) = bridgebump::roughness::spectrum::BAND_CYCLES_M;
    let k = 3000;
    let (mut vu, mut vs) = (0.0, 0.0);
    for q in 0..k {
        // Log-spaced midpoints.
        let n0 = lo * (hi / lo).powf(q as f64 / k as f64);
        let n1 = lo * (hi / lo).powf((q + 1) as f64 / k as f64);
        let n = (n0 * n1).sqrt();
        let g = gd * (n / 0.1).powi(-2) * (n1 - n0);
        let w = |row: usize, scale: f64| {
            let (mut c, mut s) = (0.0, 0.0);
            for (i, &xi) in x.iter().enumerate() {
                let ph = 2.0 * std::f64::consts::PI * n * xi;
                c += est[(row, i)] * ph.cos();
                s += est[(row, i)] * ph.sin();
            }
            scale * scale * (c * c + s * s)
        };
        vu += g * w(2, 1.0);
        vs += g * w(3, l);
    }
    (vu.sqrt(), vs.sqrt())
}

#[test]
fn fit_recovers_the_shape_under_known_roughness() {
    // Roughness of Gd(n0) = 4e-6 m³ (class A's lower half): every seed's
    // step and settlement within 3σ of the truth and the mean of 20 seeds
    // within 3σ/√20, σ the linear estimator's standard deviation predicted
    // from the roughness spectrum (3.0 mm and 4.1 mm here).
    let truth = shape(0.015, 0.040, 8.0);
    let gd = 4e-6;
    let j = JointSpec {
        station_m: 100.0,
        bridge: Side::Before,
    };
    let x: Vec<f64> = (0..=3200).map(|k| -40.0 + k as f64 * 0.025).collect();
    let (su, ss) = predicted_sigma(&x, 8.0, gd);
    assert!(
        su > 1e-3 && su < 5e-3 && ss > 1e-3 && ss < 8e-3,
        "{su} {ss}"
    );
    let (mut sum_u, mut sum_s) = (0.0, 0.0);
    let seeds = 20;
    for seed in 1..=seeds {
        let m = bridge_end(&truth, 0.025, gd, seed, Side::Before);
        let s = assess::stretch(&m, None, j, &[], 40.0).unwrap();
        let (f, eq) = assess::equivalent(&s, (2.0, 30.0)).unwrap();
        let (eu, es) = (f.step_m - 0.015, f.slab_settlement_m() - 0.040);
        assert!(
            eu.abs() < 3.0 * su && es.abs() < 3.0 * ss,
            "seed {seed}: step {:.2} mm, settlement {:.2} mm, L' {:.2} m (σ {:.2}, {:.2} mm)",
            f.step_m * 1e3,
            f.slab_settlement_m() * 1e3,
            f.slab_length_m,
            su * 1e3,
            ss * 1e3
        );
        // The residual is the roughness: class A (its Gd within 2× of 4e-6).
        assert_eq!(eq.residual_class, "A", "seed {seed}");
        sum_u += eu;
        sum_s += es;
    }
    let n = seeds as f64;
    assert!((sum_u / n).abs() < 3.0 * su / n.sqrt() && (sum_s / n).abs() < 3.0 * ss / n.sqrt());
}

#[test]
fn fit_recovers_a_smooth_shape_exactly_on_either_side() {
    // Zero roughness, breakpoints on samples: the joint's sample belongs to
    // the approach (H(0) = 1), so the step is the one-sample ramp from the
    // last deck sample — exact, as is everything else, to rounding.
    for side in [Side::Before, Side::After] {
        let m = bridge_end(&shape(0.012, 0.030, 10.0), 0.025, 0.0, 1, side);
        let j = JointSpec {
            station_m: 100.0,
            bridge: side,
        };
        let s = assess::stretch(&m, None, j, &[], 40.0).unwrap();
        let (f, _) = assess::equivalent(&s, (2.0, 30.0)).unwrap();
        assert!((f.step_m - 0.012).abs() < 1e-6, "{side:?} {f:?}");
        assert!(
            (f.slab_settlement_m() - 0.030).abs() < 1e-6,
            "{side:?} {f:?}"
        );
        assert!((f.slab_length_m - 10.0).abs() < 1e-6, "{side:?} {f:?}");
    }
}

#[test]
fn remaining_equals_allowable_minus_present_on_a_smooth_slab() {
    // A slab 10 m long settled 30 mm, no step, no roughness: the remaining
    // allowable settlement is the idealised Case II allowable settlement
    // less the 30 mm present (same criteria, speed, direction, envelope).
    let template = template();
    let criteria = Criteria::default();
    let m = bridge_end(&shape(0.0, 0.030, 10.0), 0.025, 0.0, 1, Side::Before);
    let j = [JointSpec {
        station_m: 100.0,
        bridge: Side::Before,
    }];
    for (kmh, dir) in [(100.0, Direction::Down), (60.0, Direction::Up)] {
        let o = one_speed(kmh, dir);
        let a = assess::assess(&m, &j, &template, &criteria, &o).unwrap();
        let got = a[0].remaining_allowable_settlement_m.unwrap();
        let case = Case {
            approach: Approach::Slab {
                slope: 0.003,
                length_m: 10.0,
            },
            speed_m_s: kmh / 3.6,
            direction: dir,
            ..template.clone()
        };
        let mut ev = case.evaluator(false).unwrap();
        let want = allowable(&case, &criteria, &mut ev, SearchOptions::default())
            .unwrap()
            .allowable_settlement_m
            .unwrap()
            - 0.030;
        assert!(
            (got - want).abs() < 0.01 * want.abs(),
            "{kmh} km/h {dir:?}: remaining {got} vs allowable − present {want}"
        );
        assert_eq!(a[0].method.name(), "superposition");
        assert!(!a[0].already_fails);
    }
}

#[test]
fn adding_the_remaining_settlement_brings_the_criterion_to_its_limit() {
    // Rough (class A) approach with a step and a settled slab; then the
    // same with a 70 mm step, which fails: the (negative) remaining value
    // is how much of the step must be removed (grinding the joint). Either way the governing speed's MTVV with
    // the remaining settlement added equals the limit (the root finder's
    // 1e-4 relative tolerance on Δ moves the MTVV by less than 1e-3).
    let template = template();
    let criteria = Criteria::default();
    for (step, fails, sh) in [(0.010, false, Shape::Slab), (0.070, true, Shape::Step)] {
        let m = bridge_end(&shape(step, 0.025, 8.0), 0.025, 8e-6, 5, Side::Before);
        let j = JointSpec {
            station_m: 100.0,
            bridge: Side::Before,
        };
        let o = Options {
            speeds_m_s: vec![60.0 / 3.6, 100.0 / 3.6],
            directions: vec![Direction::Down],
            shape: sh,
            ..Options::default()
        };
        let a = &assess::assess(&m, &[j], &template, &criteria, &o).unwrap()[0];
        assert_eq!(a.already_fails, fails, "{}", a.verdict);
        let x = a
            .remaining_allowable_settlement_m
            .unwrap_or_else(|| panic!("{}\n{:#?}", a.verdict, a.response));
        assert_eq!(x < 0.0, fails);
        let s = assess::stretch(&m, None, j, &[], o.window_m).unwrap();
        let (f, _) = assess::equivalent(&s, o.slab_length_range_m).unwrap();
        let roads = assess::Roads::new(&s, &f, sh, &template).unwrap();
        let speed = a.governing_speed_m_s.unwrap();
        let mut ev = template.evaluator(false).unwrap();
        let mtvv = ev
            .evaluate(&roads.drive(&template, speed, Direction::Down, x))
            .unwrap()
            .mtvv_m_s2;
        assert!(
            (mtvv - 1.0).abs() < 1e-3,
            "step {step}: MTVV {mtvv} at the limit"
        );
    }
}

#[test]
fn windows_stop_at_the_other_joint_and_gaps_are_named() {
    // A bridge from 70 m to 100 m: the window of the joint at 100 m (deck
    // before it) stops at the other joint on the deck side.
    let mut m = bridge_end(&shape(0.0, 0.0, 10.0), 0.05, 0.0, 1, Side::Before);
    let j = JointSpec {
        station_m: 100.0,
        bridge: Side::Before,
    };
    let s = assess::stretch(&m, None, j, &[70.0], 40.0).unwrap();
    assert_eq!(s.stations_m, (70.0, 140.0));
    assert!((s.x_m[0] + 30.0).abs() < 1e-9 && (s.x_m[s.x_m.len() - 1] - 40.0).abs() < 1e-9);
    // With the deck after the joint, x runs the other way.
    let j2 = JointSpec {
        station_m: 100.0,
        bridge: Side::After,
    };
    let s2 = assess::stretch(&m, None, j2, &[], 40.0).unwrap();
    assert!(s2.x_m.windows(2).all(|w| w[1] > w[0]));
    assert!(
        (s2.z_m[0] - m.tracks[0].z_m[2800]).abs() < 1e-15,
        "x = −40 m is station 140 m"
    );
    m.tracks[0].z_m[2100] = f64::NAN;
    let e = assess::stretch(&m, None, j, &[], 40.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("105 m") && e.contains("`window`"), "{e}");
}

#[test]
fn both_superpositions_give_the_same_answer() {
    // A tire-force limit that cannot bind sends the solve through the two
    // full runs on the union breakpoints; the MTVV-only path superposes the
    // unit shape driven alone. Same road, same answer to the root finder's
    // tolerance (1e-4 relative on Δ).
    let template = template();
    let m = bridge_end(&shape(0.012, 0.03, 8.0), 0.025, 8e-6, 9, Side::Before);
    let j = [JointSpec {
        station_m: 100.0,
        bridge: Side::Before,
    }];
    let o = Options {
        speeds_m_s: vec![80.0 / 3.6, 120.0 / 3.6],
        ..Options::default()
    };
    let fast = assess::assess(&m, &j, &template, &Criteria::default(), &o).unwrap();
    let general = Criteria {
        max_tire_force_n: Some(1e9),
        ..Criteria::default()
    };
    let slow = assess::assess(&m, &j, &template, &general, &o).unwrap();
    for (a, b) in fast.iter().zip(&slow) {
        let (x, y) = (
            a.remaining_allowable_settlement_m.unwrap(),
            b.remaining_allowable_settlement_m.unwrap(),
        );
        assert!(
            (x - y).abs() <= 2e-4 * x.abs(),
            "{}: {x} vs {y}",
            a.direction
        );
        // At Δ = 0 the two roads are the same (the union adds breakpoints
        // without a kink): the same response to rounding.
        for (r, s) in a.response.iter().zip(&b.response) {
            assert!((r.mtvv_m_s2 - s.mtvv_m_s2).abs() <= 1e-9 * r.mtvv_m_s2);
        }
    }
}

/// `assess --fleet` of a degenerate fleet (the five-dof truck at one fixed
/// speed) is `assess`'s remaining allowable settlement at that speed; with
/// the speed spread, the fleet's answer at P lies between the
/// deterministic answers at the speeds that bracket that share.
#[test]
fn a_fleet_on_a_measured_end_agrees_with_assess() {
    use bridgebump::assess::fleet::assess_fleet;
    use bridgebump::fleet::Fleet;
    let m = bridge_end(&shape(0.01, 0.03, 8.0), 0.025, 4e-6, 11, Side::Before);
    let joints = [JointSpec {
        station_m: 100.0,
        bridge: Side::Before,
    }];
    let case = template();
    let cr = Criteria::default();
    let fixed = Fleet::from_toml_str(
        "samples = 8\n[speed]\nvalue = \"100km/h\"\n[[vehicles]]\npreset = \"five-dof\"\n",
        &case.preset_params(),
    )
    .unwrap();
    let o = one_speed(100.0, Direction::Down);
    let det = assess::assess(&m, &joints, &case, &cr, &o).unwrap()[0]
        .remaining_allowable_settlement_m
        .unwrap();
    let f = assess_fleet(&m, &joints, &case, &cr, &o, &fixed, 95.0, None).unwrap();
    let got = f[0].remaining_allowable_settlement_m.unwrap();
    assert!(
        (got - det).abs() <= 1e-9 * det.abs().max(1e-3),
        "{got} vs {det}"
    );
    assert_eq!(f[0].probability_exceeded_today, 0.0);
    // Speeds uniform on 80–120 km/h: 95 % of crossings go at most 118 km/h.
    let spread = Fleet::from_toml_str(
        "samples = 400\n[speed]\ndistribution = \"uniform\"\nmin = \"80km/h\"\nmax = \"120km/h\"\n[[vehicles]]\npreset = \"five-dof\"\n",
        &case.preset_params(),
    )
    .unwrap();
    let at = |kmh: f64| {
        assess::assess(&m, &joints, &case, &cr, &one_speed(kmh, Direction::Down)).unwrap()[0]
            .remaining_allowable_settlement_m
            .unwrap()
    };
    let f = assess_fleet(&m, &joints, &case, &cr, &o, &spread, 95.0, None).unwrap();
    let got = f[0].remaining_allowable_settlement_m.unwrap();
    let (lo, hi) = (at(119.0).min(at(117.0)), at(119.0).max(at(117.0)));
    eprintln!("fleet {got} m between {lo} and {hi} m");
    assert!(
        got >= lo - 1e-6 && got <= hi + 1e-6,
        "{got} not in [{lo}, {hi}]"
    );
}

/// The fit says what the reader should know: a rise is heave (never
/// "−30 mm of settlement"), a slab longer than the searched range pins the
/// fit at its end, a grade break or vertical curve in the window is named,
/// and a smooth, well-fitted end has nothing to note.
#[test]
fn fit_warnings_name_heave_range_ends_grade_breaks_and_nothing_else() {
    let case = template();
    let cr = Criteria::default();
    let joints = [JointSpec {
        station_m: 100.0,
        bridge: Side::Before,
    }];
    let o = one_speed(80.0, Direction::Down);
    let run = |m: &MeasuredProfile, o: &Options| assess::assess(m, &joints, &case, &cr, o).unwrap();
    // Heave: the slab's far end 30 mm above the joint.
    let a = &run(
        &bridge_end(&shape(0.0, -0.03, 8.0), 0.025, 0.0, 1, Side::Before),
        &o,
    )[0];
    let w = a.equivalent.warnings.join(" | ");
    assert!(w.contains("rises by 30.0 mm") && w.contains("heave"), "{w}");
    assert!(a.verdict.contains("30.0 mm of heave"), "{}", a.verdict);
    assert!(!a.verdict.contains("-30"), "{}", a.verdict);
    // A 20 m slab searched within 2–12 m: the fit stops at 12 m.
    let narrow = Options {
        slab_length_range_m: (2.0, 12.0),
        ..o.clone()
    };
    let a = &run(
        &bridge_end(&shape(0.01, 0.04, 20.0), 0.025, 0.0, 1, Side::Before),
        &narrow,
    )[0];
    let w = a.equivalent.warnings.join(" | ");
    assert!(
        w.contains("an end of the searched range 2.00–12.00 m"),
        "{w}"
    );
    // The same in US units, on the page and in text.
    let w = assess::fit_warnings(&a.equivalent, bridgebump::units::System::Us).join(" | ");
    assert!(
        w.contains("an end of the searched range 6.56–39.37 ft"),
        "{w}"
    );
    // A clean slab well inside the range: nothing.
    let clean = bridge_end(&shape(0.01, 0.04, 8.0), 0.025, 0.0, 1, Side::Before);
    let a = &run(&clean, &o)[0];
    assert!(
        a.equivalent.warnings.is_empty(),
        "{:?}",
        a.equivalent.warnings
    );
    // A grade break at the joint: the deck level, the approach rising at
    // 0.4 % away from the bridge. Each side's own grade is fitted exactly.
    let bend = |g: &dyn Fn(f64) -> f64| {
        let mut m = clean.clone();
        for (k, z) in m.tracks[0].z_m.iter_mut().enumerate() {
            *z += g(k as f64 * 0.025 - 100.0);
        }
        m
    };
    let a = &run(&bend(&|x: f64| 0.004 * x.max(0.0)), &o)[0];
    let e = &a.equivalent;
    assert!((e.deck_side_grade.unwrap()).abs() < 1e-12, "{e:?}");
    assert!((e.far_side_grade.unwrap() - 0.004).abs() < 1e-12, "{e:?}");
    let w = e.warnings.join(" | ");
    assert!(
        w.contains("a grade break or vertical curve in the window: the deck side's grade is 0.00 %, the road's beyond the slab 0.40 %"),
        "{w}"
    );
    // A sag curve of radius 10 km (z = x²/2R): the least-squares grade of
    // x²/2R over evenly spaced points is x̄/R, x̄ the side's mean station
    // (deck side: the window's start to the last sample before the joint;
    // the far side: the first sample past the slab to the window's end);
    // they differ by well over 0.1 %.
    let a = &run(&bend(&|x: f64| x * x / 2e4), &o)[0];
    let e = &a.equivalent;
    let (lo, hi) = e.window_m;
    let deck_mid = (lo - 100.0 - 0.025) / 2.0;
    assert!(
        (e.deck_side_grade.unwrap() - deck_mid / 1e4).abs() < 1e-9,
        "{e:?}"
    );
    let far_mid = (e.slab_length_m + 0.025 + hi - 100.0) / 2.0;
    assert!(
        (e.far_side_grade.unwrap() - far_mid / 1e4).abs() < 1e-9,
        "{e:?}"
    );
    assert!(
        e.warnings
            .iter()
            .any(|w| w.contains("grade break or vertical curve"))
    );
    // Half the threshold (a 0.05 % break): not warned.
    let a = &run(&bend(&|x: f64| 0.0005 * x.max(0.0)), &o)[0];
    assert!(
        !a.equivalent
            .warnings
            .iter()
            .any(|w| w.contains("grade break")),
        "{:?}",
        a.equivalent.warnings
    );
}
