//! One self-contained HTML page per scenario: inputs, the
//! road each wheel sees, the metrics with the comfort band, the modal table,
//! the time-history figures as inline SVG, and the allowable value when
//! criteria are given. No scripts, no external resources.

use super::figures::{
    RunRecord, acceleration_chart, road_chart, road_profile_chart, tire_force_chart,
};
use super::plot::svg_string;
use crate::design::allowable::{Allowable, Criteria, dynamic_load_factor};
use crate::error::Result;
use crate::modes::Mode;
use crate::units::{Quantity, System};

/// Escapes text for HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

pub(crate) fn table(rows: &[(String, String)]) -> String {
    let mut s = String::from("<table>\n");
    for (k, v) in rows {
        s += &format!("<tr><th>{}</th><td>{}</td></tr>\n", escape(k), escape(v));
    }
    s + "</table>\n"
}

/// What heads a report page: title, project, author and date.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReportMeta {
    /// Page title.
    pub title: String,
    /// Project (e.g. the bridge), if any.
    pub project: Option<String>,
    /// Author, if any.
    pub author: Option<String>,
    /// Date as YYYY-MM-DD.
    pub date: String,
    /// The units of the page's text, tables and charts (`--units`).
    pub units: crate::units::System,
    /// The scenario's key values left to their defaults
    /// ([`crate::scenario::Scenario::defaulted`]), named in the verdict box.
    pub defaults: Vec<String>,
}

/// Today's date (UTC) as YYYY-MM-DD, or the date of `SOURCE_DATE_EPOCH`
/// when it is set (reproducible pages).
pub fn today() -> String {
    let secs = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|v| v.trim().parse::<i64>().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs() as i64)
        });
    civil_date(secs.div_euclid(86_400))
}

/// The proleptic Gregorian date of `days` since 1970-01-01 (H. Hinnant's
/// civil-from-days algorithm).
fn civil_date(days: i64) -> String {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

/// A number in engineering notation with 3 significant digits where it is
/// large or small (`1.90e6`, `37.4e3`, `5.00e-3`), plainly otherwise.
pub fn eng(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (0.01..10_000.0).contains(&a) {
        let s = format!("{v:.4}");
        return s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    let e3 = (a.log10() / 3.0).floor() as i32 * 3;
    let mant = v / 10f64.powi(e3);
    let digits = 2 - (mant.abs().log10().floor() as i32).clamp(0, 2);
    format!("{mant:.*}e{e3}", digits as usize)
}

/// What each DOF name means, for the modes table.
fn coordinate(dof: &str) -> &'static str {
    match dof {
        "y1" => "rider (on the seat) bounce",
        "y2" => "front axle bounce",
        "y3" => "rear axle bounce",
        "y" => "sprung mass bounce",
        "phi" => "sprung mass pitch",
        "y4" => "sprung mass (the quarter truck's) bounce",
        _ => "roadway node under a tire",
    }
}

/// Human labels for the resolved inputs (`Case::inputs_json` keys).
fn input_rows(v: &serde_json::Value, us: System) -> Vec<(String, String)> {
    let (fz, zu) = us.scale(Quantity::Small);
    let (fx, xu) = us.scale(Quantity::Station);
    let num = |k: &str| v.get(k).and_then(|x| x.as_f64());
    let text = |k: &str| v.get(k).and_then(|x| x.as_str()).unwrap_or("").to_string();
    let mut rows = vec![("vehicle model".to_string(), text("vehicle"))];
    let approach = match text("approach").as_str() {
        "step" => "step at the joint (Case I)".to_string(),
        "slab" => "approach slab (Case II)".to_string(),
        _ => format!("surveyed profile {}", text("profile")),
    };
    rows.push(("approach".into(), approach));
    if let Some(u) = num("step_m") {
        rows.push((format!("step at the joint u ({zu})"), eng(u * fz)));
    }
    if let Some(t) = num("slab_slope") {
        rows.push((
            "approach slab slope θ".into(),
            format!("{} (1/{:.0})", eng(t), 1.0 / t),
        ));
    }
    if let Some(l) = num("slab_length_m") {
        rows.push((format!("approach slab length L′ ({xu})"), eng(l * fx)));
    }
    if let Some(dh) = num("settlement_m") {
        rows.push((
            format!("differential settlement Δh = θ·L′ ({zu})"),
            eng(dh * fz),
        ));
    }
    rows.push((
        "bridge deck slope θ1".into(),
        eng(num("deck_slope").unwrap_or(0.0)),
    ));
    rows.push((
        "approach roadway stiffness k (N/m)".into(),
        num("roadway_stiffness_n_m").map_or("rigid".into(), eng),
    ));
    let damping = match (num("roadway_damping_n_s_m"), num("roadway_stiffness_n_m")) {
        (Some(c), _) => eng(c),
        (None, Some(_)) => "c/c_t = k/k_t (the paper's hypothesis)".into(),
        (None, None) => "rigid".into(),
    };
    rows.push(("approach roadway damping c (N·s/m)".into(), damping));
    rows.push(("compliance model".into(), text("compliance")));
    rows.push((
        "tire damper impulse at a road jump".into(),
        text("step_impulse"),
    ));
    if let Some(v) = num("speed_m_s") {
        rows.push((
            "speed".into(),
            format!("{v:.2} m/s = {:.1} km/h = {:.1} mph", v * 3.6, v / 0.44704),
        ));
    }
    let direction = match text("direction").as_str() {
        "down" => "down (leaving the bridge)".to_string(),
        other => format!("{other} (onto the bridge)"),
    };
    rows.push(("direction".into(), direction));
    rows.push((
        format!("lead-in of the front wheel ({xu})"),
        eng(num("lead_in_m").unwrap_or(0.0) * fx),
    ));
    rows.push((
        "sampling interval dt (s)".into(),
        eng(num("dt_s").unwrap_or(f64::NAN)),
    ));
    rows.push((
        "frequency weighting".into(),
        format!(
            "{} ({} running RMS, τ = {} s)",
            text("weighting"),
            text("averaging"),
            eng(num("tau_s").unwrap_or(1.0))
        ),
    ));
    if let Some(p) = v.get("params").and_then(|p| p.as_object()) {
        for (name, x) in p {
            if let Some(x) = x.as_f64() {
                let unit = crate::vehicle::Vehicle::unit_of(name);
                rows.push((format!("vehicle parameter {name} ({unit})"), eng(x)));
            }
        }
    }
    rows
}

/// The governing criterion in words.
fn governing_label(g: crate::design::allowable::Governing) -> &'static str {
    use crate::design::allowable::Governing;
    match g {
        Governing::Mtvv => "MTVV limit",
        Governing::MaxTireForce => "tire-force limit",
        Governing::DynamicLoadFactor => "dynamic-load-factor limit",
        Governing::LiftOff => "no-lift-off criterion",
    }
}

/// The verdict box: the answer, the scenario's use of each criterion, and
/// what the model's validity rests on.
/// What of the scenario was left to defaults, as a sentence after the
/// scenario's (empty when everything named was given).
fn defaults_words(defaults: &[String]) -> String {
    match defaults {
        [] => " Every value named was given.".into(),
        [one] => format!(" The {one} is bridgebump's default; the rest was given."),
        many => format!(
            " Defaults (not given): {}; the rest was given.",
            many.join(", ")
        ),
    }
}

fn verdict(
    r: &RunRecord,
    allowable: Option<(&Criteria, &Allowable)>,
    us: System,
    defaults: &[String],
) -> String {
    let m = &r.metrics;
    let mut s = String::from("<section id=\"verdict\" class=\"verdict\">\n<h2>Verdict</h2>\n");
    // The scenario the numbers below are of: vehicle, speed, direction, approach.
    s += &format!(
        "<p>The scenario: {}.{}</p>\n",
        escape(&r.case.crossing_words(us)),
        escape(&defaults_words(defaults))
    );
    match allowable {
        Some((cr, a)) => {
            let answer = match (a.allowable_step_m, a.allowable_slope) {
                (Some(u), _) => {
                    format!("Allowable step at the joint: <b>{}</b>", us.small_length(u))
                }
                (None, Some(t)) => format!(
                    "Allowable approach-slab slope: <b>{t:.4} (1/{:.0})</b>, a differential settlement of <b>{}</b>",
                    1.0 / t,
                    us.small_length(a.allowable_settlement_m.unwrap_or(f64::NAN))
                ),
                _ => "No allowable value".into(),
            };
            let gov = format!("the {}", governing_label(a.governing));
            s += &format!(
                "<p class=\"answer\">{answer} — {gov} governs ({}).</p>\n",
                escape(&criteria_summary(cr))
            );
            let limit = cr.mtvv.at(m.frequency_hz);
            let mut rows = vec![(
                "MTVV of this scenario".to_string(),
                format!(
                    "{:.3} m/s² against {limit:.3} m/s² at {:.2} Hz: {:.0} % of the limit",
                    m.mtvv_m_s2,
                    m.frequency_hz,
                    100.0 * m.mtvv_m_s2 / limit
                ),
            )];
            if let Some(f) = cr.max_tire_force_n {
                rows.push((
                    "F_max of this scenario".into(),
                    format!(
                        "{} against {}: {:.0} %",
                        us.force(m.max_tire_force_n),
                        us.force(f),
                        100.0 * m.max_tire_force_n / f
                    ),
                ));
            }
            if let Some(x) = cr.max_dynamic_load_factor {
                let d = dynamic_load_factor(m);
                rows.push((
                    "dynamic load factor of this scenario".into(),
                    format!("{d:.3} against {x}: {:.0} %", 100.0 * d / x),
                ));
            }
            rows.push((
                "tire contact at the allowable value".into(),
                a.metrics.contact_sentence(),
            ));
            s += &table(&rows);
        }
        None => {
            s += &format!(
                "<p class=\"answer\">MTVV <b>{:.3} m/s²</b> ({}) at {:.2} Hz; F_max <b>{}</b>. \
                 No criteria were given, so no allowable value was solved for.</p>\n",
                m.mtvv_m_s2,
                escape(&m.comfort),
                m.frequency_hz,
                us.force(m.max_tire_force_n)
            );
        }
    }
    let dlf = dynamic_load_factor(m);
    let contact_model = if m.tire_contact == crate::solver::TireContact::Unilateral {
        "unilateral: the tire pushes and never pulls; a wheel leaves the road and lands again"
    } else {
        "linear (the paper's): the tire may pull on the road; a negative force means the wheel would leave it"
    };
    let envelope = r.case.tire_envelope.describe(|l| us.length(l, 3));
    let mut validity = vec![
        ("tire contact model".to_string(), contact_model.to_string()),
        ("tire envelope".to_string(), envelope),
        ("tire contact in this scenario".into(), m.contact_sentence()),
        (
            "dynamic load factor F_max/P_static".into(),
            format!(
                "{dlf:.3}, an increment of {:.0} % (for reference: AASHTO LRFD's dynamic load allowance IM is 33 %, 75 % at deck joints)",
                100.0 * (dlf - 1.0)
            ),
        ),
    ];
    for w in r.case.warnings() {
        validity.push(("plausibility warning".into(), w.message));
    }
    s += "<h3>Validity</h3>\n";
    s += &table(&validity);
    s + "</section>\n"
}

/// One figure of a report: a file name (without extension), the chart and
/// its caption.
pub struct Figure {
    /// File name stem, e.g. `tire_forces`.
    pub name: &'static str,
    /// The chart.
    pub chart: super::plot::Chart,
    /// The caption.
    pub caption: &'static str,
}

/// The figures of a report of `r` (titles end with `at`): the approach
/// against station, the road under each wheel, the rider acceleration, the
/// tire forces and — when a wheel left the road — its hop.
pub fn report_figures(r: &RunRecord, at: &str, u: System) -> Vec<Figure> {
    let mut v = vec![
        Figure {
            name: "station",
            chart: road_profile_chart(&r.case, &format!("The approach against station{at}"), u),
            caption: "The road surface against station, the bridge joint marked.",
        },
        Figure {
            name: "road",
            chart: road_chart(r, &format!("Road height under each wheel{at}"), u),
            caption: "The road under each wheel as the vehicle crosses the approach.",
        },
        Figure {
            name: "rider_acceleration",
            chart: acceleration_chart(r, &format!("Rider acceleration{at}")),
            caption: "Rider acceleration: unweighted, weighted, running RMS; the MTVV marked.",
        },
        Figure {
            name: "tire_forces",
            chart: tire_force_chart(r, &format!("Tire forces{at}"), u),
            caption: "Tire forces (compression positive, static loads marked).",
        },
    ];
    if let Some((h, f)) = super::figures::wheel_hop_charts(r, &format!("Wheel hop{at}"), u) {
        v.push(Figure {
            name: "wheel_hop_heights",
            chart: h,
            caption: "The wheel hop: the axle, the bottom of its tire (the axle less the static \
                      deflection) and the road; the wheel is off the road where the tire's bottom is above the road.",
        });
        v.push(Figure {
            name: "wheel_hop_force",
            chart: f,
            caption: "The tire force through the hop: zero in the air, the landing impact after.",
        });
    }
    v
}

/// The modes table of a report.
fn modes_table(modes: &[Mode]) -> String {
    let mut modal = String::from(
        "<table>\n<tr><th>damped frequency (Hz)</th><th>undamped frequency (Hz)</th><th>damping ratio</th><th>dominant coordinate</th><th>note</th></tr>\n",
    );
    for md in modes {
        let (z, note) = match (md.damping_ratio, md.time_constant_s) {
            (Some(z), _) => (format!("{z:.4}"), String::new()),
            (None, Some(tc)) => ("—".into(), format!("overdamped, time constant {tc:.5} s")),
            _ => ("—".into(), String::new()),
        };
        let damped = if md.overdamped {
            "overdamped".to_string()
        } else {
            format!("{:.4}", md.damped_frequency_hz)
        };
        modal += &format!(
            "<tr><td>{damped}</td><td>{:.4}</td><td>{}</td><td>{} ({})</td><td>{}</td></tr>\n",
            md.undamped_frequency_hz,
            z,
            escape(&md.dominant_dof),
            coordinate(&md.dominant_dof),
            escape(&note)
        );
    }
    modal += "</table>\n";
    modal
}

/// The allowable section of a report (empty without criteria), forces in
/// `us`'s units.
fn allowable_section(allowable: Option<(&Criteria, &Allowable)>, us: System) -> String {
    let (ff, fu) = us.scale(Quantity::Force);
    match allowable {
        None => String::new(),
        Some((cr, a)) => {
            let mut rows = vec![("criteria".to_string(), criteria_summary(cr))];
            let (fz, zu) = us.scale(Quantity::Small);
            if let Some(u) = a.allowable_step_m {
                rows.push((format!("allowable step u ({zu})"), format!("{:.2}", u * fz)));
            }
            if let Some(t) = a.allowable_slope {
                rows.push((
                    "allowable slab slope θ".into(),
                    format!("{t:.5} (1/{:.0})", 1.0 / t),
                ));
            }
            if let Some(dh) = a.allowable_settlement_m {
                rows.push((
                    format!("allowable settlement Δh = θ·L' ({zu})"),
                    format!("{:.2}", dh * fz),
                ));
            }
            rows.push((
                "governing criterion".into(),
                governing_label(a.governing).into(),
            ));
            rows.push((
                "MTVV at the allowable value (m/s²)".into(),
                format!(
                    "{:.4} at {:.3} Hz",
                    a.metrics.mtvv_m_s2, a.metrics.frequency_hz
                ),
            ));
            rows.push((
                format!("F_max at the allowable value ({fu})"),
                format!("{:.3}", a.metrics.max_tire_force_n * ff),
            ));
            rows.push((
                "tire contact at the allowable value".into(),
                a.metrics.contact_sentence(),
            ));
            rows.push((
                "simulations".into(),
                format!(
                    "{} ({})",
                    a.simulations,
                    if a.method == crate::design::allowable::Method::Superposition {
                        "superposition: the response is affine in the settlement"
                    } else {
                        "root finder on full simulations"
                    }
                ),
            ));
            format!(
                "<h2>Allowable differential settlement</h2>\n{}",
                table(&rows)
            )
        }
    }
}

/// Renders the report page of `r` (the figures are of `figures`, the
/// allowable case when one was solved), with its `modes` and, if given, the
/// allowable answer under `criteria`, and `extra` (HTML sections, e.g. a
/// fleet's: `report::fleet::section`) after the metrics.
pub fn render(
    r: &RunRecord,
    figures: &RunRecord,
    modes: &[Mode],
    allowable: Option<(&Criteria, &Allowable)>,
    extra: &str,
    meta: &ReportMeta,
) -> Result<String> {
    let m = &r.metrics;
    let us = meta.units;
    let (ff, fu) = us.scale(Quantity::Force);
    let inputs = input_rows(&r.case.inputs_json(), us);
    let mut metrics = vec![
        (
            "MTVV (m/s²)".to_string(),
            format!("{:.4} at t = {:.3} s", m.mtvv_m_s2, m.mtvv_time_s),
        ),
        ("comfort (ISO 2631-1 Annex C)".into(), m.comfort.clone()),
        (
            "weighting".into(),
            format!(
                "{} (τ = {} s, {} averaging)",
                m.weighting,
                r.case.comfort.tau_s,
                r.case.comfort.averaging.name()
            ),
        ),
        (
            "vibration frequency (Hz)".into(),
            format!("{:.3}", m.frequency_hz),
        ),
        (
            "peak rider acceleration, unweighted (m/s²)".into(),
            format!("{:.4}", m.peak_rider_acceleration_m_s2),
        ),
        ("weighted RMS (m/s²)".into(), format!("{:.4}", m.rms_m_s2)),
        ("VDV (m/s^1.75)".into(), format!("{:.4}", m.vdv_m_s1_75)),
        ("crest factor".into(), format!("{:.2}", m.crest_factor)),
        (
            format!("max tire force F_max ({fu})"),
            format!("{:.3}", m.max_tire_force_n * ff),
        ),
        (
            "dynamic load factor F_max/P_static".into(),
            format!("{:.4}", dynamic_load_factor(m)),
        ),
        ("tire contact".into(), m.contact_sentence()),
        (
            "record".into(),
            format!("{:.3} s at dt = {} s", m.duration_s, m.dt_s),
        ),
    ];
    if let Some(msdv) = m.msdv_m_s1_5 {
        metrics.insert(8, ("MSDV, Wf (m/s^1.5)".into(), format!("{msdv:.5}")));
    }
    for (i, name) in r
        .case
        .tire_names()
        .iter()
        .enumerate()
        .take(m.tire_static_force_n.len())
    {
        metrics.push((
            format!("{name} tire: static / min / max ({fu}) / dynamic load factor"),
            format!(
                "{:.3} / {:.3} / {:.3} / {:.4}",
                m.tire_static_force_n[i] * ff,
                m.tire_min_force_n[i] * ff,
                m.tire_max_force_n[i] * ff,
                m.tire_max_force_n[i] / m.tire_static_force_n[i]
            ),
        ));
        if m.take_offs[i] > 0 {
            metrics.push((
                format!("{name} wheel: airborne (ms) / take-offs / first take-off, last landing (s) / landing peak ({fu})"),
                format!(
                    "{:.2} / {} / {:.4}, {} / {}",
                    m.airborne_time_s[i] * 1e3,
                    m.take_offs[i],
                    m.first_take_off_s[i].unwrap_or(f64::NAN),
                    m.last_landing_s[i].map_or("—".into(), |t| format!("{t:.4}")),
                    m.max_landing_force_n[i].map_or("—".into(), |f| format!("{:.3}", f * ff)),
                ),
            ));
        }
    }
    let modal = modes_table(modes);
    let allow = allowable_section(allowable, us);
    let size = (860, 440);
    let at = if std::ptr::eq(r, figures) {
        String::new()
    } else {
        " — at the allowable value".to_string()
    };
    let mut figs = String::new();
    for f in report_figures(figures, &at, us) {
        figs += &format!(
            "<figure>{}<figcaption>{}</figcaption></figure>\n",
            svg_string(&f.chart, size)?,
            escape(f.caption)
        );
    }
    Ok(format!(
        r#"{head}{verdict}
<h2>Figures</h2>
{figs}<section id="inputs">
<h2>Inputs</h2>
{inputs}
</section>
<h2>Ride metrics of the scenario</h2>
{metrics}
{allow}
{extra}<h2>Vibration modes (rigid road)</h2>
{modal}
<p>A vehicle model over a bridge approach, solved exactly; the rider's acceleration weighted per ISO 2631-1. Definitions of every number: docs/model.md in the bridgebump repository.</p>
</body>
</html>
"#,
        head = page_start(meta, false),
        verdict = verdict(r, allowable, us, &meta.defaults),
        inputs = table(&inputs),
        metrics = table(&metrics),
    ))
}

/// The page's head, one stylesheet (screen and print) for every page, and
/// its header: title, then project, date, author and version. `wide`: the
/// paper's page, whose long table may break between rows.
pub(crate) fn page_start(meta: &ReportMeta, wide: bool) -> String {
    let mut byline = vec![format!("<span>{}</span>", escape(&meta.date))];
    if let Some(p) = &meta.project {
        byline.insert(0, format!("<span>project: {}</span>", escape(p)));
    }
    if let Some(a) = &meta.author {
        byline.push(format!("<span>by {}</span>", escape(a)));
    }
    byline.push(format!(
        "<span>bridgebump {}</span>",
        env!("CARGO_PKG_VERSION")
    ));
    let width = if wide { 1100 } else { 920 };
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8"/>
<title>{title}</title>
<style>
body {{ font-family: "DejaVu Sans", Arial, sans-serif; max-width: {width}px; margin: 2em auto; color: #222; line-height: 1.35; }}
header {{ border-bottom: 2px solid #0072b2; margin-bottom: 1em; }}
header h1 {{ margin: 0 0 0.2em; font-size: 1.6em; }}
header .byline span {{ margin-right: 1.5em; color: #555; }}
table {{ border-collapse: collapse; margin: 0.5em 0 1.5em; }}
table.numbers {{ font-size: 0.9em; }}
th, td {{ border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }}
th {{ background: #f2f2f2; font-weight: normal; }}
.verdict {{ border: 2px solid #0072b2; background: #f3f8fc; padding: 0.4em 1em 0.2em; margin: 1em 0 1.5em; }}
.verdict .answer {{ font-size: 1.15em; }}
figure {{ margin: 1em 0; }}
figure svg {{ max-width: 100%; height: auto; }}
@page {{ size: auto; margin: 16mm 14mm 18mm; @bottom-center {{ content: "page " counter(page) " of " counter(pages); font-size: 9pt; color: #555; }} }}
@media print {{
  body {{ max-width: none; margin: 0; font-size: 10pt; }}
  table:not(.numbers), table.numbers tr, figure, .verdict {{ break-inside: avoid; page-break-inside: avoid; }}
  h2, h3 {{ break-after: avoid; page-break-after: avoid; }}
  thead {{ display: table-header-group; }}
  .no-print {{ display: none; }}
}}
</style>
</head>
<body>
<header>
<h1>{title}</h1>
<p class="byline">{byline}</p>
</header>
"#,
        title = escape(&meta.title),
        byline = byline.join(""),
    )
}

/// A one-line summary of the criteria.
pub fn criteria_summary(cr: &Criteria) -> String {
    let mut parts = vec![cr.mtvv.describe()];
    if let Some(f) = cr.max_tire_force_n {
        parts.push(format!("F_max ≤ {:.1} kN", f / 1e3));
    }
    if let Some(x) = cr.max_dynamic_load_factor {
        parts.push(format!("F_max/P_static ≤ {x}"));
    }
    if cr.no_lift_off {
        parts.push("no wheel lift-off".into());
    }
    parts.join(", ")
}

/// The `paper` command's page: the findings, every number the paper prints
/// beside ours and the alternatives, and the paper's Figs. 4–7 for both
/// models (`figures`: caption and SVG), with a link to the worked example's
/// scenario report (`case_page`, relative).
pub fn paper_report(
    rows: &[crate::paper::PaperRow],
    discussion: &str,
    figures: &[(String, String)],
    case_page: &str,
    meta: &ReportMeta,
) -> String {
    let alt = |r: &crate::paper::PaperRow, k: &str| {
        r.alternatives
            .get(k)
            .map_or("—".to_string(), |v| format!("{v:.4}"))
    };
    let mut t = String::from(
        "<table class=\"numbers\">\n<tr><th>table</th><th>case</th><th>quantity</th><th>paper</th><th>ours (Wk)</th><th>difference</th><th>unilateral tires</th><th>Wd</th><th>unweighted</th><th>paper's step assumption</th><th>series tires</th></tr>\n",
    );
    for r in rows {
        t += &format!(
            "<tr><td>{}</td><td>{}</td><td>{} ({})</td><td>{:.4}</td><td>{:.4}</td><td>{:+.1} %</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&r.table),
            escape(&r.case),
            escape(&r.quantity),
            escape(&r.unit),
            r.paper,
            r.ours,
            100.0 * r.relative_difference,
            alt(r, "unilateral"),
            alt(r, "Wd"),
            alt(r, "unweighted"),
            alt(r, "neglect_impulse"),
            alt(r, "series"),
        );
    }
    t += "</table>\n";
    let figs: String = figures
        .iter()
        .map(|(cap, svg)| {
            format!(
                "<figure>{svg}<figcaption>{}</figcaption></figure>\n",
                escape(cap)
            )
        })
        .collect();
    // Paragraphs, and lines starting with "- " as a list.
    let mut paras = String::new();
    let mut in_list = false;
    for line in discussion.lines().map(str::trim).filter(|l| !l.is_empty()) {
        match (line.strip_prefix("- "), in_list) {
            (Some(item), false) => {
                paras += &format!("<ul>\n<li>{}</li>\n", escape(item));
                in_list = true;
            }
            (Some(item), true) => paras += &format!("<li>{}</li>\n", escape(item)),
            (None, true) => {
                paras += &format!("</ul>\n<p>{}</p>\n", escape(line));
                in_list = false;
            }
            (None, false) => paras += &format!("<p>{}</p>\n", escape(line)),
        }
    }
    if in_list {
        paras += "</ul>\n";
    }
    format!(
        r#"{head}<section id="verdict" class="verdict">
<h2>Findings</h2>
{paras}
<p>The worked example as a scenario report, with its allowable step: <a href="{case_page}">{case_page}</a>.</p>
</section>
<h2>Every number the paper prints, beside ours</h2>
<p>Ours: the definitions of docs/model.md (Wk weighting, linear running RMS with τ = 1 s, the tire damper's impulse at a step, switched compliance). Alternatives: the Wd weighting, no weighting, the paper's assumption that a step changes no velocity, and its "new tires" throughout. Nothing is tuned to a printed value.</p>
{t}
<h2>The paper's Figs. 4–7, recomputed for both models</h2>
{figs}
</body>
</html>
"#,
        head = page_start(meta, true),
        case_page = escape(case_page),
    )
}
