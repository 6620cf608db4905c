//! Vehicle descriptions (docs/model.md §1.2) against independent
//! references: the paper's truck written out in examples/vehicle.toml
//! against the built-in five-dof preset (itself tested against the paper's
//! appendix matrices in engine.rs); the golden-car preset against the IRI
//! module's ASTM E1926 constants and the roots of its characteristic
//! polynomial written out by hand; static loads of a three-axle vehicle
//! against statics by hand; a degenerate fleet of a described vehicle
//! against the deterministic answer.

use bridgebump::design::{Criteria, SearchOptions, allowable};
use bridgebump::fleet::Fleet;
use bridgebump::fleet::run::fleet_allowable;
use bridgebump::modes::of_multibody;
use bridgebump::scenario::{CriteriaSettings, Scenario};
use bridgebump::vehicle::description::{Description, builtin};
use bridgebump::vehicle::{Contact, G_M_S2, Multibody, VehicleKind, VehicleParams};
use nalgebra::Complex;

fn example() -> Description {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/vehicle.toml");
    Description::from_file(std::path::Path::new(path)).unwrap()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

#[test]
fn the_described_paper_truck_is_the_five_dof_preset() {
    let d = example().multibody();
    let p = Multibody::preset(VehicleKind::FiveDof, &VehicleParams::paper_truck());
    let contacts = [
        vec![Contact::Rigid, Contact::Rigid],
        vec![
            Contact::Series { k_n_m: 2e6 },
            Contact::Series { k_n_m: 2e6 },
        ],
        vec![
            Contact::Node {
                k_n_m: 3e6,
                c_n_s_m: 1e4,
            },
            Contact::Rigid,
        ],
        vec![
            Contact::Airborne {
                k_n_m: 48e4,
                c_n_s_m: 2e3,
            },
            Contact::Rigid,
        ],
    ];
    for c in &contacts {
        let (a, b) = (d.assemble(c), p.assemble(c));
        for (x, y) in [(&a.k, &b.k), (&a.c, &b.c), (&a.bk, &b.bk), (&a.bc, &b.bc)] {
            assert!((x - y).amax() <= 1e-9 * y.amax(), "{x} vs {y}");
        }
        assert!((&a.mass - &b.mass).amax() == 0.0);
        assert!((&a.rider_row - &b.rider_row).amax() <= 1e-12);
    }
    for (t, u) in d.tires.iter().zip(&p.tires) {
        assert!(
            close(t.static_load_n, u.static_load_n, 1e-10),
            "{t:?} {u:?}"
        );
        assert_eq!(t.behind_front_m, u.behind_front_m);
    }
}

#[test]
fn a_run_of_the_described_truck_equals_the_preset_run() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/vehicle.toml");
    let base = Scenario {
        step_m: Some(0.04),
        speed_kmh: Some(72.0),
        ..Default::default()
    };
    let described = Scenario {
        vehicle_file: Some(path.into()),
        ..base.clone()
    }
    .resolve()
    .unwrap();
    let preset = base.resolve().unwrap();
    let crit = Criteria::from_settings(&CriteriaSettings::default()).unwrap();
    let a = |c: &bridgebump::scenario::Case| {
        let mut ev = c.evaluator(true).unwrap();
        allowable(c, &crit, &mut ev, SearchOptions::default()).unwrap()
    };
    let (x, y) = (a(&described), a(&preset));
    let (sx, sy) = (x.allowable_step_m.unwrap(), y.allowable_step_m.unwrap());
    assert!(close(sx, sy, 1e-9), "{sx} vs {sy}");
    assert_eq!(described.vehicle_name(), "five-dof (described)");
}

#[test]
fn golden_car_is_the_astm_e1926_quarter_car() {
    use bridgebump::roughness::iri;
    let d = builtin("golden-car").unwrap();
    let g = |s: &str| d.get(s).unwrap();
    let ms = g("sprung.mass_kg");
    assert!(close(g("front.k_n_m") / ms, iri::K1, 1e-12));
    assert!(close(g("suspension.k_n_m") / ms, iri::K2, 1e-12));
    assert!(close(g("suspension.c_n_s_m") / ms, iri::C, 1e-12));
    assert!(close(g("axle.mass_kg") / ms, iri::MU, 1e-12));
    assert_eq!(g("front.c_n_s_m"), 0.0);
    assert!(close(
        d.multibody().tires[0].footprint_length_m,
        iri::MOVING_AVERAGE_M,
        1e-12
    ));
    // Static load by hand: the whole car rests on its one tire.
    let load = d.static_loads_n().unwrap()[0];
    assert!(close(load, (ms + g("axle.mass_kg")) * G_M_S2, 1e-12));
    // Every mode's eigenvalue is a root of the characteristic polynomial
    // det(M s² + C s + K) of the two-mass quarter car, written out:
    // (ms s² + c s + ks)(mu s² + c s + ks + kt) − (c s + ks)².
    let (mu, ks, c, kt) = (
        g("axle.mass_kg"),
        g("suspension.k_n_m"),
        g("suspension.c_n_s_m"),
        g("front.k_n_m"),
    );
    let poly = |s: Complex<f64>| {
        (s * s * ms + s * c + ks) * (s * s * mu + s * c + ks + kt) - (s * c + ks) * (s * c + ks)
    };
    let modes = of_multibody(&d.multibody()).unwrap();
    assert_eq!(modes.len(), 2);
    for m in &modes {
        let s = Complex::new(
            m.real_part_1_s,
            2.0 * std::f64::consts::PI * m.damped_frequency_hz,
        );
        let scale = ms * mu * s.norm().powi(4);
        assert!(poly(s).norm() <= 1e-9 * scale, "{m:?}: {}", poly(s));
    }
    // Their places by hand: the undamped frequencies of the two masses on
    // their own, √(k_s·k_t/(k_s+k_t)/m_s)/2π ≈ 1.2 Hz and √((k_s+k_t)/m_u)/2π ≈ 11 Hz.
    assert!(modes[0].undamped_frequency_hz > 1.0 && modes[0].undamped_frequency_hz < 1.5);
    assert!(modes[1].undamped_frequency_hz > 9.0 && modes[1].undamped_frequency_hz < 12.0);
}

/// A three-axle vehicle, symmetric about its centre of mass: a rigid body
/// on three equal suspensions, axles and tires carries its weight in equal
/// thirds (the two equations of statics and the symmetry), each axle adding
/// its own. (With unequal axle masses the axles sink unequally and the
/// shares move: a statically indeterminate vehicle's loads depend on its
/// stiffnesses, which equilibrium on the assembled K accounts for.)
#[test]
fn static_loads_of_a_statically_indeterminate_vehicle() {
    let text = r#"
        name = "three-axle"
        rider = { body = "body", x_m = 1.0 }
        bodies = [
            { name = "body", mass_kg = 12000, inertia_kg_m2 = 40000, x_m = 2.5 },
            { name = "a1", mass_kg = 600, x_m = 0.0 },
            { name = "a2", mass_kg = 600, x_m = 2.5 },
            { name = "a3", mass_kg = 600, x_m = 5.0 },
        ]
        links = [
            { name = "s1", upper = { body = "body", x_m = 0.0 }, lower = "a1", k_n_m = 5e5, c_n_s_m = 1e4 },
            { name = "s2", upper = { body = "body", x_m = 2.5 }, lower = "a2", k_n_m = 5e5, c_n_s_m = 1e4 },
            { name = "s3", upper = { body = "body", x_m = 5.0 }, lower = "a3", k_n_m = 5e5, c_n_s_m = 1e4 },
        ]
        tires = [
            { name = "t1", axle = "a1", k_n_m = 2e6 },
            { name = "t2", axle = "a2", k_n_m = 2e6 },
            { name = "t3", axle = "a3", k_n_m = 2e6 },
        ]
    "#;
    let d = Description::from_toml_str(text, "three-axle").unwrap();
    let loads = d.static_loads_n().unwrap();
    let third = 12000.0 * G_M_S2 / 3.0;
    for (l, axle) in loads.iter().zip([600.0; 3]) {
        assert!(close(*l, third + axle * G_M_S2, 1e-10), "{loads:?}");
    }
    let mb = d.multibody();
    let behind: Vec<f64> = mb.tires.iter().map(|t| t.behind_front_m).collect();
    assert_eq!(behind, vec![0.0, 2.5, 5.0]);
    // Moving the centre of mass 0.5 m forward shifts load by statics:
    // ΣF: F1+F2+F3 = W; ΣM about the body: with equal springs the body
    // stays straight only if loads are linear in x, F_i = W/3 + W·e·(x_c − x_i)/Σ(x_i − x_c)².
    let shifted = Description::from_toml_str(
        &text.replace(
            "x_m = 2.5 },\n            { name = \"a1\"",
            "x_m = 2.0 },\n            { name = \"a1\"",
        ),
        "s",
    )
    .unwrap();
    let l2 = shifted.static_loads_n().unwrap();
    let w = 12000.0 * G_M_S2;
    let xs = [0.0, 2.5, 5.0];
    let xm = 2.5;
    let sxx: f64 = xs.iter().map(|x| (x - xm) * (x - xm)).sum();
    for (i, (l, axle)) in l2.iter().zip([600.0; 3]).enumerate() {
        // Equal stiffness: the body takes a straight line; force and moment balance.
        let f = w / 3.0 + w * (2.0 - xm) * (xs[i] - xm) / sxx;
        assert!(
            close(*l, f + axle * G_M_S2, 1e-10),
            "{i}: {l} vs {}",
            f + axle * G_M_S2
        );
    }
}

fn refused(text: &str) -> String {
    Description::from_toml_str(text, "v")
        .unwrap_err()
        .to_string()
}

const QUARTER: &str = r#"
name = "q"
rider = "s"
bodies = [{ name = "s", mass_kg = 250 }, { name = "u", mass_kg = 40 }]
links = [{ name = "susp", upper = "s", lower = "u", k_n_m = 2e4, c_n_s_m = 1500 }]
tires = [{ name = "front", axle = "u", k_n_m = 2e5 }]
"#;

#[test]
fn bad_descriptions_are_refused_naming_the_key() {
    assert!(Description::from_toml_str(QUARTER, "q").is_ok());
    let cases = [
        (QUARTER.replace("rider = \"s\"\n", ""), "rider"),
        (
            QUARTER.replace("lower = \"u\"", "lower = \"uu\""),
            "susp.lower",
        ),
        (
            QUARTER.replace("mass_kg = 40", "mass_kg = -40"),
            "u.mass_kg",
        ),
        (QUARTER.replace("k_n_m = 2e4", "k_n_m = 0"), "susp.k_n_m"),
        (
            QUARTER.replace("c_n_s_m = 1500", "c_n_s_m = -1"),
            "susp.c_n_s_m",
        ),
        (
            QUARTER.replace("k_n_m = 2e5", "k_n_m = 1e30"),
            "front.k_n_m",
        ),
        (QUARTER.replace("name = \"susp\"", "name = \"s\""), "name"),
        (
            QUARTER.replace("mass_kg = 250 }", "mas_kg = 250 }"),
            "mas_kg",
        ),
        (QUARTER.replace("lower = \"u\"", "lower = \"s\""), "susp"),
        (
            QUARTER.replace(
                "tires = [{ name = \"front\", axle = \"u\", k_n_m = 2e5 }]",
                "",
            ),
            "tires",
        ),
        (
            QUARTER.replace("k_n_m = 2e5", "k_n_m = \"2e5 kg\""),
            "tires[1].k_n_m",
        ),
    ];
    for (text, key) in cases {
        let e = refused(&text);
        assert!(e.contains(key), "{key}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
    // A body no link holds has no equilibrium.
    let loose = QUARTER.replace(
        "bodies = [",
        "bodies = [{ name = \"loose\", mass_kg = 10 }, ",
    );
    assert!(refused(&loose).contains("equilibrium"));
    // A centre of mass behind the only axle tips the vehicle: a two-axle
    // body whose centre of mass lies behind its rear axle lifts the front tire.
    let tipping = r#"
        rider = "b"
        bodies = [{ name = "b", mass_kg = 1000, inertia_kg_m2 = 1000, x_m = 4.0 },
                  { name = "f", mass_kg = 40, x_m = 0 }, { name = "r", mass_kg = 40, x_m = 3 }]
        links = [{ name = "sf", upper = { body = "b", x_m = 0 }, lower = "f", k_n_m = 2e4 },
                 { name = "sr", upper = { body = "b", x_m = 3 }, lower = "r", k_n_m = 2e4 }]
        tires = [{ name = "tf", axle = "f", k_n_m = 2e5 }, { name = "tr", axle = "r", k_n_m = 2e5 }]
    "#;
    let e = refused(tipping);
    assert!(e.contains("tf") && e.contains("press"), "{e}");
    // The suggestion for a misspelt body.
    assert!(refused(&QUARTER.replace("axle = \"u\"", "axle = \"v\"")).contains("no body 'v'"));
}

#[test]
fn set_reaches_a_description_by_symbol() {
    let mut d = Description::from_toml_str(QUARTER, "q").unwrap();
    d.set("--set s.mass_kg", "s.mass_kg", 500.0).unwrap();
    assert!(close(d.static_loads_n().unwrap()[0], 540.0 * G_M_S2, 1e-12));
    let e = d
        .set("--set s.mass", "s.mass", 1.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("--set s.mass") && e.contains("s.mass_kg"), "{e}");
    let e = d
        .set("--set front.k_n_m", "front.k_n_m", -1.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("front.k_n_m"), "{e}");
    // Through a scenario: the [set] table reaches the shipped golden car.
    let c = Scenario {
        vehicle: Some("golden-car".into()),
        set: [("sprung.mass_kg".to_string(), 300.0)].into(),
        ..Default::default()
    }
    .resolve()
    .unwrap();
    assert_eq!(c.vehicle_name(), "golden-car");
    assert!(
        c.vehicle_params()
            .iter()
            .any(|(s, v, u)| s == "sprung.mass_kg" && *v == 300.0 && *u == "kg")
    );
    let e = Scenario {
        vehicle: Some("golden-car".into()),
        set: [("m".to_string(), 300.0)].into(),
        ..Default::default()
    }
    .resolve()
    .unwrap_err()
    .to_string();
    assert!(e.contains("`set.m`") && e.contains("sprung.mass_kg"), "{e}");
}

#[test]
fn a_degenerate_fleet_of_a_described_vehicle_is_its_deterministic_answer() {
    let case = Scenario {
        approach: Some("slab".into()),
        slab_length_m: Some(10.0),
        ..Default::default()
    }
    .resolve()
    .unwrap();
    let inline = QUARTER
        .lines()
        .filter(|l| !l.trim().is_empty())
        .collect::<Vec<_>>()
        .join("\n");
    let text = format!(
        "samples = 8\nseed = 2\n[speed]\ndistribution = \"fixed\"\nvalue = \"90km/h\"\n[[vehicles]]\nvehicle = {{ {} }}\n",
        inline
            .lines()
            .map(|l| l.trim())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let fleet = Fleet::from_toml_str(&text, &VehicleParams::paper_truck()).unwrap();
    let crit = Criteria::from_settings(&CriteriaSettings::default()).unwrap();
    let a = fleet_allowable(&fleet, &case, &crit, 95.0, None).unwrap();
    let d = Description::from_toml_str(QUARTER, "q").unwrap();
    let c = bridgebump::scenario::Case {
        speed_m_s: 25.0,
        vehicle: bridgebump::vehicle::Vehicle::Described(std::sync::Arc::new(d)),
        ..case.clone()
    };
    let mut ev = c.evaluator(true).unwrap();
    let det = allowable(&c, &crit, &mut ev, SearchOptions::default())
        .unwrap()
        .allowable_settlement_m
        .unwrap();
    assert!(close(a.answer_m, det, 1e-9), "{} vs {det}", a.answer_m);
}
