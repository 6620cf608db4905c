//! A fleet's answer in words, charts and an HTML section (docs/model.md
//! §9): the sentence `allowable --fleet` prints, the exceedance curve, the
//! histogram of the crossings' allowable values, and the report's section.

use crate::design::Criteria;
use crate::error::Result;
use crate::fleet::Fleet;
use crate::fleet::distribution::{Distribution, Law};
use crate::fleet::run::FleetAllowable;
use crate::report::html::{criteria_summary, escape, table};
use crate::report::plot::{Chart, Series, svg_string};
use crate::units::System;

/// A distribution in words (`normal 90 ± 12 km/h, 50–130 km/h`).
pub fn law_words(d: &Distribution, fmt: &dyn Fn(f64) -> String) -> String {
    let cut = match (d.lo > 0.0, d.hi.is_finite()) {
        (true, true) => format!(", {}–{}", fmt(d.lo), fmt(d.hi)),
        (true, false) => format!(", ≥ {}", fmt(d.lo)),
        (false, true) => format!(", ≤ {}", fmt(d.hi)),
        _ => String::new(),
    };
    match d.law {
        Law::Fixed(v) => fmt(v),
        Law::Normal { mean, sd } => format!("normal {} ± {}{cut}", fmt(mean), fmt(sd)),
        Law::Lognormal { .. } => format!("lognormal, mean {}{cut}", fmt(d.nominal())),
        Law::Uniform { min, max } => format!("uniform {}–{}", fmt(min), fmt(max)),
    }
}

/// The answer in one sentence (what `allowable --fleet` prints).
pub fn sentence(f: &Fleet, a: &FleetAllowable, cr: &Criteria, u: System) -> String {
    let small = |v: Option<f64>| match v {
        Some(x) if x.is_finite() => u.small_length(x),
        Some(_) => "no limit within the searched range".into(),
        None => "—".into(),
    };
    let classes: Vec<String> = f
        .vehicles
        .iter()
        .map(|c| format!("{:.0} % {}", c.share * 100.0, c.name))
        .collect();
    let speed = law_words(&f.speed, &|v| u.speed(v));
    let over = match a.slab_length_m {
        Some(l) => format!(" over the {} slab", u.length(l, 1)),
        None => " at the joint".into(),
    };
    let lift = a.crossings.iter().filter(|c| c.lift_off).count();
    format!(
        "For the fleet ({} crossings, seed {}: {}; speeds {speed}), {:.0} % of the crossings tolerate a {} of {}{over} ({}); 95 % confidence interval {} to {}; at it {:.1} % of the crossings exceed the criteria; {lift} crossing(s) lift a wheel at their own allowable value.",
        f.samples,
        f.seed,
        classes.join(", "),
        a.share * 100.0,
        a.what(),
        small(Some(a.answer_m)),
        criteria_summary(cr),
        small(a.confidence_m.0),
        small(a.confidence_m.1),
        a.probability_of_exceedance * 100.0
    )
}

/// The exceedance curve P(criteria exceeded | settlement) with the answer.
pub fn exceedance_chart(a: &FleetAllowable, u: System) -> Chart {
    let (f, unit) = small_unit(u);
    let mut v: Vec<f64> = a
        .crossings
        .iter()
        .map(|c| c.allowable_m)
        .filter(|x| x.is_finite())
        .collect();
    v.sort_by(f64::total_cmp);
    let n = a.crossings.len() as f64;
    let mut points = vec![(0.0, 0.0)];
    for (i, x) in v.iter().enumerate() {
        points.push((x * f, i as f64 / n * 100.0));
        points.push((x * f, (i + 1) as f64 / n * 100.0));
    }
    Chart {
        title: format!(
            "P(criteria exceeded | {}) over {} crossings of the fleet",
            a.what(),
            a.crossings.len()
        ),
        x_label: format!("{} ({unit})", a.what()),
        y_label: "crossings exceeding the criteria (%)".into(),
        series: vec![Series {
            label: "crossings exceeding".into(),
            points,
            markers: false,
            dashed: false,
        }],
        h_lines: vec![(
            format!("{:.0} % exceed", 100.0 - a.share * 100.0),
            100.0 - a.share * 100.0,
        )],
        v_lines: vec![(
            format!(
                "{:.0} % tolerate {}",
                a.share * 100.0,
                u.small_length(a.answer_m)
            ),
            a.answer_m * f,
        )],
    }
}

/// The factor from m to the small-length unit of `u`, and its name.
fn small_unit(u: System) -> (f64, &'static str) {
    match u {
        System::Us => (1.0 / 0.0254, "in"),
        System::Si => (1e3, "mm"),
    }
}

/// The histogram of the crossings' allowable values (finite ones), as a
/// step line: crossings per bin against the value.
pub fn histogram_chart(a: &FleetAllowable, u: System) -> Chart {
    let (f, unit) = small_unit(u);
    let v: Vec<f64> = a
        .crossings
        .iter()
        .map(|c| c.allowable_m * f)
        .filter(|x| x.is_finite())
        .collect();
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    let bins = 40usize;
    let w = if hi > lo {
        (hi - lo) / bins as f64
    } else {
        1.0
    };
    let mut counts = vec![0usize; bins];
    for x in &v {
        counts[(((x - lo) / w) as usize).min(bins - 1)] += 1;
    }
    let mut points = Vec::with_capacity(2 * bins + 2);
    for (i, n) in counts.iter().enumerate() {
        let (x0, x1) = (lo + i as f64 * w, lo + (i + 1) as f64 * w);
        points.push((x0, *n as f64));
        points.push((x1, *n as f64));
    }
    Chart {
        title: format!(
            "Each crossing's allowable {} ({} crossings)",
            a.what(),
            v.len()
        ),
        x_label: format!("allowable {} ({unit})", a.what()),
        y_label: "crossings per bin".into(),
        series: vec![Series {
            label: format!("{bins} bins of {w:.2} {unit}"),
            points,
            markers: false,
            dashed: false,
        }],
        h_lines: Vec::new(),
        v_lines: vec![(
            format!(
                "{:.0} % tolerate {}",
                a.share * 100.0,
                u.small_length(a.answer_m)
            ),
            a.answer_m * f,
        )],
    }
}

/// The report's fleet section: the answer in words, the fleet's inputs,
/// the histogram and the exceedance curve.
pub fn section(
    f: &Fleet,
    a: &FleetAllowable,
    cr: &Criteria,
    u: System,
    file: &str,
) -> Result<String> {
    let small = |v: Option<f64>| v.map_or("—".into(), |x| u.small_length(x));
    let mut rows = vec![
        ("fleet file".to_string(), escape(file)),
        (
            "crossings, seed".into(),
            format!("{}, {}", f.samples, f.seed),
        ),
        (
            "speeds".into(),
            escape(&law_words(&f.speed, &|v| u.speed(v))),
        ),
    ];
    for c in &f.vehicles {
        let vary: Vec<String> = c
            .vary
            .iter()
            .map(|(k, d)| {
                let unit = crate::vehicle::Vehicle::unit_of(k);
                let num = |v: f64| {
                    if v.abs() >= 100.0 {
                        format!("{v:.0} {unit}")
                    } else {
                        format!("{v:.3} {unit}")
                    }
                };
                format!("{k}: {}", law_words(d, &num))
            })
            .collect();
        rows.push((
            format!("class {}", escape(&c.name)),
            format!(
                "{:.1} % of crossings, preset {}{}",
                c.share * 100.0,
                c.vehicle.name(),
                if vary.is_empty() {
                    String::new()
                } else {
                    format!("; varied: {}", escape(&vary.join("; ")))
                }
            ),
        ));
    }
    rows.push((
        format!("{} tolerated by {:.0} %", a.what(), a.share * 100.0),
        format!(
            "{} (95 % interval {} to {})",
            small(Some(a.answer_m).filter(|x| x.is_finite())),
            small(a.confidence_m.0),
            small(a.confidence_m.1)
        ),
    ));
    rows.push((
        "crossings exceeding the criteria at it".into(),
        format!("{:.1} %", a.probability_of_exceedance * 100.0),
    ));
    let size = (860, 440);
    Ok(format!(
        "<section id=\"fleet\">\n<h2>Fleet</h2>\n<p>{}</p>\n{}\n<figure>{}<figcaption>Each crossing's allowable value.</figcaption></figure>\n<figure>{}<figcaption>P(criteria exceeded | {}): the share of crossings whose allowable value is below it.</figcaption></figure>\n</section>\n",
        escape(&sentence(f, a, cr, u)),
        table(&rows),
        svg_string(&histogram_chart(a, u), size)?,
        svg_string(&exceedance_chart(a, u), size)?,
        a.what()
    ))
}
