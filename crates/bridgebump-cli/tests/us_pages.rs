//! `--units us` on the pages an engineer prints (issue: US units
//! everywhere): the assess page and index, and the scenario report, in
//! feet, inches, mph, kip and in/mi, each value rounded once; the SI pages
//! unchanged. JSON stays SI, and the US numbers are checked against it
//! with the exact factors (1 in = 25.4 mm, 1 mph = 0.44704 m/s).

mod common;
use common::*;

fn example(name: &str) -> String {
    format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The assess page and index of `examples/bridge_end.erd` at 100 km/h,
/// leaving the bridge, in `units`.
fn assess_pages(units: &str) -> (String, String) {
    let dir = tmpdir("us-pages");
    let out = format!("{}/", dir.display());
    stdout_of(bin().args([
        "assess",
        "--input",
        &example("bridge_end.erd"),
        "--joint",
        "100",
        "--direction",
        "down",
        "--speeds-kmh",
        "100",
        "--units",
        units,
        "--output",
        &out,
    ]));
    let page = std::fs::read_to_string(dir.join("00001_bridge_end.html")).unwrap();
    let index = std::fs::read_to_string(dir.join("index.html")).unwrap();
    (page, index)
}

/// The same assessment as JSON (SI).
fn assess_json() -> serde_json::Value {
    json(&[
        "assess",
        "--input",
        &example("bridge_end.erd"),
        "--joint",
        "100",
        "--direction",
        "down",
        "--speeds-kmh",
        "100",
        "--json",
    ])
}

#[test]
fn the_assess_page_and_index_follow_units() {
    let v = assess_json();
    let remaining_m = v["joints"][0]["remaining_allowable_settlement_m"]
        .as_f64()
        .unwrap();
    let (page, index) = assess_pages("us");
    for heading in [
        "Joint at station 328.084 ft",
        "<th>speed (mph)</th>",
        "<th>allowable additional (in)</th>",
        "<th>F_max (kip), tire</th>",
        "at station (ft)",
        "station (ft)",
        "height above grade (in)",
        "tire force (kip)",
        "IRI (in/mi)",
    ] {
        assert!(page.contains(heading), "the US page lacks {heading:?}");
    }
    for si in ["(mm)", "(km/h)", "(kN)", "(m/km)", "station (m)"] {
        assert!(!page.contains(si), "the US page still has {si:?}");
    }
    // 100 km/h = 62.137 mph, rounded once: the verdict, the chart titles and
    // the table's cell agree.
    assert!(page.contains("governs at 62.1 mph"), "verdict");
    assert!(page.contains("down at 62.1 mph (five-dof)"), "chart title");
    assert!(page.contains("<tr><td>62.1</td>"), "table");
    // The index: the remaining allowable settlement from JSON's metres.
    let inches = format!("<td>{:.2}</td>", remaining_m / 0.0254);
    assert!(index.contains(&inches), "index lacks {inches}");
    for heading in [
        "<th>joint (ft)</th>",
        "<th>remaining allowable settlement (in)</th>",
        "<th>at (mph)</th>",
    ] {
        assert!(index.contains(heading), "the US index lacks {heading:?}");
    }
    // SI, the default: the same page in mm, km/h and kN.
    let (page, index) = assess_pages("si");
    for heading in [
        "Joint at station 100.000 m",
        "<th>speed (km/h)</th>",
        "<th>allowable additional (mm)</th>",
        "<th>F_max (kN), tire</th>",
        "height above grade (mm)",
        "IRI (m/km)",
        "governs at 100.0 km/h",
        "<tr><td>100.0</td>",
    ] {
        assert!(page.contains(heading), "the SI page lacks {heading:?}");
    }
    let mm = format!("<td>{:.1}</td>", remaining_m * 1e3);
    assert!(index.contains(&mm), "index lacks {mm}");
}

/// The response table names the tire of F_max and the tire of the largest
/// dynamic load factor: on this end at 100 km/h the rear tire carries the
/// largest force while the lighter front tire is loaded more in proportion.
#[test]
fn f_max_and_the_dynamic_load_factor_name_their_tires() {
    let v = assess_json();
    let r = &v["joints"][0]["response"][0];
    assert_eq!(r["max_tire_force_tire"], "rear", "{r}");
    assert_eq!(r["dynamic_load_factor_tire"], "front", "{r}");
    // With the truck's static loads (run's tire_static_force_n, front then
    // rear): the rear's ratio F_max/P_rear is below the DLF, and the front's
    // F_max,front/P_front (at most F_max/P_front) is the DLF.
    let statics = json(&["run", "--json"])["tire_static_force_n"].clone();
    let (p_front, p_rear) = (statics[0].as_f64().unwrap(), statics[1].as_f64().unwrap());
    let f_max = r["max_tire_force_n"].as_f64().unwrap();
    let dlf = r["dynamic_load_factor"].as_f64().unwrap();
    assert!(
        f_max / p_rear < dlf && dlf <= f_max / p_front,
        "{f_max} N, {dlf}"
    );
}

#[test]
fn the_scenario_report_follows_units_and_names_its_defaults() {
    let dir = tmpdir("us-report");
    let page = dir.join("r.html");
    stdout_of(bin().args([
        "report",
        "--step",
        "0.5in",
        "--units",
        "us",
        "--output",
        page.to_str().unwrap(),
    ]));
    let html = std::fs::read_to_string(&page).unwrap();
    // 33.33 m/s (the default speed) = 74.56 mph.
    for text in [
        "Ride over a 0.50 in step: five-dof at 74.6 mph",
        "step at the joint u (in)</th><td>0.5</td>",
        "tire force (kip)",
        "road height (in)",
        "max tire force F_max (kip)",
        "Defaults (not given): vehicle, speed, direction, approach; the rest was given.",
    ] {
        assert!(html.contains(text), "the US report lacks {text:?}");
    }
    for si in ["(mm)", "(kN)", "station from the joint (m;"] {
        assert!(!html.contains(si), "the US report still has {si:?}");
    }
    // Everything named given: the box says so.
    stdout_of(bin().args([
        "report",
        "--vehicle",
        "five-dof",
        "--speed",
        "100km/h",
        "--direction",
        "down",
        "--approach",
        "step",
        "--step",
        "10mm",
        "--output",
        page.to_str().unwrap(),
    ]));
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("Every value named was given."), "given");
    assert!(
        html.contains("step at the joint u (mm)</th><td>10</td>"),
        "SI"
    );
}
