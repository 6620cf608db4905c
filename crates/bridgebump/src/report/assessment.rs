//! The assessment report (docs/model.md §8.6): one page per bridge end —
//! the verdict first, the profile around the joint with the fitted
//! idealised shape, the continuous IRI with its threshold, the rider
//! acceleration and tire forces at the governing speed, the tables — and a
//! summary page of many bridge ends sorted by remaining allowable settlement.

use super::figures::{acceleration_chart, record_drive, tire_force_chart};
use super::html::{ReportMeta, escape, page_start, table};
use super::plot::{Chart, Series, svg_string};
use crate::assess::{self, JointAssessment, JointSpec, Options};
use crate::design::Criteria;
use crate::error::Result;
use crate::measured::MeasuredProfile;
use crate::scenario::Case;
use crate::units::{Quantity, System};

const SIZE: (u32, u32) = (860, 420);

fn figure(c: &Chart, caption: &str) -> Result<String> {
    Ok(format!(
        "<figure>{}<figcaption>{}</figcaption></figure>\n",
        svg_string(c, SIZE)?,
        escape(caption)
    ))
}

fn opt(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map_or("—".into(), f)
}

/// A station (or length along the road) as a bare number, 2 decimals, in `u`.
fn station(u: System, m: f64) -> String {
    format!("{:.2}", m * u.scale(Quantity::Station).0)
}

/// The profile around the joint against station, heights above the fitted
/// grade line (the grade removed, as the vehicle is driven), the fitted
/// shape over it; in `u`'s units.
fn profile_chart(s: &assess::Stretch, f: &assess::ShapeFit, joint: JointSpec, u: System) -> Chart {
    let (fx, lx) = u.scale(Quantity::Station);
    let (fz, lz) = u.scale(Quantity::Small);
    let station = |x: f64| {
        fx * match joint.bridge {
            assess::Side::Before => joint.station_m + x,
            assess::Side::After => joint.station_m - x,
        }
    };
    let grade = |x: f64| f.a_m + f.grade * x;
    let measured: Vec<(f64, f64)> = s
        .x_m
        .iter()
        .zip(&s.z_m)
        .map(|(&x, &z)| (station(x), (z - grade(x)) * fz))
        .collect();
    // The fitted shape at its corners (the step as a vertical line).
    let (x0, x1) = (s.x_m[0], s.x_m[s.x_m.len() - 1]);
    let mut xs = vec![x0, 0.0, 0.0, f.slab_length_m, x1];
    xs.retain(|x| *x >= x0 && *x <= x1);
    let mut fitted: Vec<(f64, f64)> = xs
        .iter()
        .enumerate()
        .map(|(k, &x)| {
            // The first 0 is the deck side of the step.
            let z = if k == 1 && x == 0.0 {
                f.a_m
            } else {
                f.height_m(x)
            };
            (station(x), (z - grade(x)) * fz)
        })
        .collect();
    if joint.bridge == assess::Side::After {
        fitted.reverse();
    }
    let mut measured = measured;
    measured.sort_by(|a, b| a.0.total_cmp(&b.0));
    Chart {
        title: format!(
            "Profile around the joint at {} ({})",
            u.station(joint.station_m),
            s.track
        ),
        x_label: format!("station ({lx})"),
        y_label: format!("height above grade ({lz})"),
        series: vec![
            Series {
                label: "measured".into(),
                points: super::figures::decimate(
                    &measured.iter().map(|p| p.0).collect::<Vec<_>>(),
                    &measured.iter().map(|p| p.1).collect::<Vec<_>>(),
                    3000,
                ),
                markers: false,
                dashed: false,
            },
            Series {
                label: format!(
                    "fitted ({} + {} {lz})",
                    u.small_number(f.step_m),
                    u.small_number(f.slab_settlement_m())
                ),
                points: fitted,
                markers: false,
                dashed: false,
            },
        ],
        h_lines: Vec::new(),
        v_lines: vec![("joint".into(), fx * joint.station_m)],
    }
}

/// The continuous IRI of the driven track in the window, with the
/// threshold; in `u`'s units.
fn iri_chart(
    m: &MeasuredProfile,
    s: &assess::Stretch,
    o: &Options,
    joint: f64,
    u: System,
) -> Result<Chart> {
    // The whole track's continuous index (as the assessment takes it), shown
    // over the stretch.
    let whole = MeasuredProfile {
        start_m: m.start_m,
        dx_m: m.dx_m,
        tracks: vec![crate::measured::Track {
            name: s.track.clone(),
            z_m: s.track_z_m.clone(),
        }],
        title: String::new(),
        metadata: Vec::new(),
    };
    let ix = crate::roughness::indices::indices(&whole, None, Some(o.base_length_m), None)?;
    let base = ix
        .continuous
        .as_ref()
        .map_or(o.base_length_m, |c| c.base_length_m);
    let (fx, lx) = u.scale(Quantity::Station);
    let (fr, lr) = u.scale(Quantity::Roughness);
    let (lo, hi) = s.stations_m;
    let mut series = Vec::new();
    for (name, c, v) in ix.continuous_series.unwrap_or_default() {
        series.push(Series {
            label: format!("continuous IRI, {name}"),
            points: c
                .iter()
                .copied()
                .zip(v.iter().copied())
                .filter(|(x, _)| *x >= lo && *x <= hi)
                .map(|(x, v)| (x * fx, v * fr))
                .collect(),
            markers: false,
            dashed: false,
        });
    }
    Ok(Chart {
        title: format!("Continuous IRI over {}", u.base_length(base)),
        x_label: format!("station ({lx})"),
        y_label: format!("IRI ({lr})"),
        series,
        h_lines: o
            .alr_threshold_m_km
            .map(|t| vec![(format!("threshold {}", u.roughness(t)), t * fr)])
            .unwrap_or_default(),
        v_lines: vec![("joint".into(), joint * fx)],
    })
}

/// The verdict box of a bridge end's directions, in `u`'s units
/// (`settlement_rate_m_yr` as given, for the years).
fn verdicts(results: &[&JointAssessment], settlement_rate_m_yr: Option<f64>, u: System) -> String {
    let mut s = String::from("<div class=\"verdict\">\n");
    for a in results {
        s += &format!(
            "<p class=\"answer\">{}</p>\n",
            escape(&assess::verdict_in(a, settlement_rate_m_yr, u))
        );
    }
    if let Some(a) = results.first() {
        s += &format!(
            "<p>{}</p>\n",
            escape(&assess::roughness_sentence(&a.indices, u))
        );
    }
    s + "</div>\n"
}

/// The agency rules of a joint (docs/model.md §8.7): value, limit, where,
/// and the source of each, in `u`'s units; none when no rule is checked.
fn rules_table(rules: &[crate::assess::rules::RuleResult], u: System) -> String {
    if rules.is_empty() {
        return String::new();
    }
    let mut s = format!(
        "<h3>Agency rules (apart from the ride)</h3>\n<table class=\"numbers\"><thead><tr><th>rule</th><th>value</th><th>limit</th><th>result</th><th>at station ({})</th><th>source</th></tr></thead>\n",
        u.scale(Quantity::Station).1
    );
    for r in rules {
        s += &format!(
            "<tr><td>{}</td><td style=\"white-space: nowrap\">{}</td><td style=\"white-space: nowrap\">{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&r.rule),
            r.shown(u, r.value),
            r.shown(u, r.limit),
            if r.pass {
                "passes"
            } else {
                "<strong>fails</strong>"
            },
            opt(r.at_m, |x| station(u, x)),
            escape(&r.source)
        );
    }
    s + "</table>\n"
}

/// The response table of one direction, in `u`'s units.
fn response_table(a: &JointAssessment, u: System) -> String {
    let small = u.scale(Quantity::Small).1;
    let mut s = format!(
        "<table class=\"numbers\"><thead><tr><th>speed ({})</th><th>vehicle</th><th>MTVV (m/s²)</th><th>frequency (Hz)</th><th>F_max ({}), tire</th><th>DLF, tire</th><th>lift-off</th><th>airborne (ms)</th><th>allowable additional ({small})</th><th>governs</th><th>method</th></tr></thead>\n",
        u.scale(Quantity::Speed).1,
        u.scale(Quantity::Force).1,
    );
    let (ff, _) = u.scale(Quantity::Force);
    let (fv, _) = u.scale(Quantity::Speed);
    for r in &a.response {
        s += &format!(
            "<tr><td>{:.1}</td><td>{}</td><td>{:.3}</td><td>{:.2}</td><td>{:.2} {}</td><td>{:.3} {}</td><td>{}</td><td>{:.1}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            r.speed_m_s * fv,
            escape(&r.vehicle),
            r.mtvv_m_s2,
            r.frequency_hz,
            r.max_tire_force_n * ff,
            escape(&r.max_tire_force_tire),
            r.dynamic_load_factor,
            escape(&r.dynamic_load_factor_tire),
            if r.lift_off { "yes" } else { "no" },
            r.airborne_time_s * 1e3,
            match (r.allowable_additional_m, r.fails_today) {
                (Some(x), _) => u.small_number(x),
                // What no answer means: already failing with nothing to
                // remove, or no limit reached within the searched 1 m.
                (None, true) => "none: fails today".to_string(),
                (None, false) => format!("none: no limit ≤ {}", u.small_length(1.0)),
            },
            r.governing.map_or("—", |g| g.name()),
            r.method
        );
    }
    s + "</table>\n"
}

/// The fitted approach and the indices of a joint, in `u`'s units.
fn fit_table(a: &JointAssessment, u: System) -> String {
    let e = &a.equivalent;
    let ix = &a.indices;
    let (sm, st, ro) = (
        u.scale(Quantity::Small).1,
        u.scale(Quantity::Station).1,
        u.scale(Quantity::Roughness).1,
    );
    let rough = |v: f64| u.roughness_number(v);
    let (base, note) = assess::base_words(ix, u);
    table(&[
        (
            format!("step at the joint ({sm})"),
            u.small_number(e.step_m),
        ),
        (
            format!("slab settlement θ·L′ ({sm}) over L′ ({st})"),
            format!(
                "{} over {}",
                u.small_number(e.slab_settlement_m),
                station(u, e.slab_length_m)
            ),
        ),
        ("grade".into(), format!("{:.3} %", e.grade * 100.0)),
        (
            "residual (measured − fitted)".into(),
            format!(
                "{} RMS, ISO 8608 class {} (Gd(n0) {:.2e} m³)",
                u.small_length(e.residual_rms_m),
                e.residual_class,
                e.residual_gd_n0_m3
            ),
        ),
        (
            format!("fitted stations ({st}); slab lengths searched ({st})"),
            format!(
                "{} to {}; {} to {}",
                station(u, e.window_m.0),
                station(u, e.window_m.1),
                station(u, e.slab_length_range_m.0),
                station(u, e.slab_length_range_m.1)
            ),
        ),
        ("about the fit".into(), {
            let w = assess::fit_warnings(e, u);
            if w.is_empty() {
                "nothing to note".into()
            } else {
                escape(&w.join("; "))
            }
        }),
        (
            format!("peak continuous IRI over {base} ({ro})"),
            format!(
                "{} at {} {st}{}",
                opt(ix.peak_continuous_iri_m_km, rough),
                opt(ix.peak_at_m, |v| station(u, v)),
                note.map_or(String::new(), |n| format!(" ({n})"))
            ),
        ),
        (
            format!("peak continuous MRI / HRI ({ro})"),
            format!(
                "{} / {}",
                opt(ix.peak_continuous_mri_m_km, rough),
                opt(ix.peak_continuous_hri_m_km, rough)
            ),
        ),
        (
            "areas of localized roughness".into(),
            match ix.alr_threshold_m_km {
                None => "no threshold given".into(),
                Some(t) => format!(
                    "{} above {}{}",
                    ix.localized_roughness.len(),
                    u.roughness(t),
                    ix.localized_roughness
                        .iter()
                        .map(|r| format!(
                            "; {}–{} {st} (peak {})",
                            station(u, r.start_m),
                            station(u, r.end_m),
                            u.roughness(r.peak_m_km)
                        ))
                        .collect::<String>()
                ),
            },
        ),
        deviation_row(
            u,
            "rolling straightedge",
            (ix.straightedge_m, ix.straightedge_limit_m),
            (ix.straightedge_max_m, ix.straightedge_at_m),
        ),
        deviation_row(
            u,
            "moving average",
            (ix.moving_average_m, ix.moving_average_limit_m),
            (ix.moving_average_deviation_max_m, ix.moving_average_at_m),
        ),
    ])
}

/// A deviation check's row of the fit table: `what` over its base with its
/// limit (`(base_m, limit_m)`), the largest deviation and its station
/// (`(max_m, at_m)`), in `u`'s units.
fn deviation_row(
    u: System,
    what: &str,
    (base_m, limit_m): (f64, f64),
    (max_m, at_m): (f64, f64),
) -> (String, String) {
    (
        format!(
            "{what} {}: largest deviation ({}), limit {}",
            u.base_length(base_m),
            u.scale(Quantity::Small).1,
            u.small_length(limit_m)
        ),
        format!(
            "{} at {} {}",
            u.small_number(max_m),
            station(u, at_m),
            u.scale(Quantity::Station).1
        ),
    )
}

/// The tables of one direction, in `u`'s units (the fit and indices once,
/// under the first direction).
fn tables(a: &JointAssessment, u: System) -> String {
    let mut s = format!(
        "<h3>{} — {}</h3>\n",
        a.direction,
        if a.direction == crate::profile::Direction::Down {
            "leaving the bridge"
        } else {
            "onto the bridge"
        }
    );
    s += &response_table(a, u);
    if a.direction == crate::profile::Direction::Down || a.response.is_empty() {
        s += &fit_table(a, u);
    }
    s
}

/// The page of the bridge ends `joints` of `m` (with their `results`, as
/// [`assess::assess`] returned them).
#[allow(clippy::too_many_arguments)]
pub fn page(
    m: &MeasuredProfile,
    joints: &[JointSpec],
    case: &Case,
    criteria: &Criteria,
    o: &Options,
    results: &[JointAssessment],
    meta: &ReportMeta,
) -> Result<String> {
    let u = meta.units;
    let mut body = String::new();
    for (i, &joint) in joints.iter().enumerate() {
        let mine: Vec<&JointAssessment> = results
            .iter()
            .filter(|a| a.station_m == joint.station_m)
            .collect();
        body += &format!(
            "<h2>Joint at station {} (deck {} it)</h2>\n",
            u.station(joint.station_m),
            joint.bridge.name()
        );
        body += &verdicts(&mine, o.settlement_rate_m_yr, u);
        if let Some(a) = mine.first() {
            body += &rules_table(&a.rules, u);
        }
        let assess::Prepared {
            stretch: s,
            fit: f,
            roads,
            ..
        } = assess::prepare(m, joints, i, case, o)?;
        body += &figure(
            &profile_chart(&s, &f, joint, u),
            "The measured profile around the joint (the track driven) above the fitted grade line, and the fitted idealised approach: the step at the joint and the approach slab.",
        )?;
        body += &figure(
            &iri_chart(m, &s, o, joint.station_m, u)?,
            "The continuous IRI against station (window centres), the localized-roughness threshold when one is given.",
        )?;
        for a in &mine {
            // The governing speed, else the speed of the largest MTVV.
            let speed = a.governing_speed_m_s.unwrap_or_else(|| {
                a.response
                    .iter()
                    .max_by(|p, q| p.mtvv_m_s2.total_cmp(&q.mtvv_m_s2))
                    .map_or(case.speed_m_s, |r| r.speed_m_s)
            });
            let vehicle = a
                .response
                .iter()
                .find(|r| Some(&r.vehicle) == a.governing_vehicle.as_ref())
                .or(a.response.first())
                .map(|r| r.vehicle.clone())
                .unwrap_or_default();
            // The preset of that name (assess drives presets only).
            let driven = match crate::vehicle::VehicleKind::parse("vehicle", &vehicle) {
                Ok(kind) => case.with_preset(kind),
                Err(_) => case.clone(),
            };
            let dir = a.direction;
            let c = Case {
                speed_m_s: speed,
                direction: dir,
                ..driven
            };
            let rec = record_drive(&c, &roads.drive(&c, speed, dir, 0.0))?;
            let at = format!(
                " — {} at {} ({vehicle}), as measured",
                a.direction,
                u.speed_short(speed)
            );
            body += &figure(
                &acceleration_chart(&rec, &format!("Rider acceleration{at}")),
                "Rider acceleration on the measured profile: unweighted, weighted, running RMS; the MTVV marked.",
            )?;
            body += &figure(
                &tire_force_chart(&rec, &format!("Tire forces{at}"), u),
                "Tire forces on the measured profile (compression positive, static loads marked).",
            )?;
        }
        body += "<h2>Tables</h2>\n";
        for a in &mine {
            body += &tables(a, u);
        }
    }
    Ok(format!(
        "{head}{body}<h2>Method</h2>\n<p>Criteria: {crit}. Vehicle response with {contact} tire contact and the {env}; the grade fitted over the window is removed before driving (a constant grade does not excite the vehicle). The remaining allowable settlement adds settlement of the chosen shape ({shape}) to the measured road until a criterion binds at some speed, found by the allowable solver (superposition where the response is affine in it). Definitions: docs/model.md §8 in the bridgebump repository.</p>\n</body>\n</html>\n",
        head = page_start(meta, false),
        crit = escape(&super::html::criteria_summary(criteria)),
        contact = case.tire_contact.name(),
        env = escape(&case.tire_envelope.describe(|v| u.length(v, 3))),
        shape = o.shape.name(),
    ))
}

/// What the summary keeps of one joint and direction (a few numbers and
/// the verdict, so that a manifest's summary stays small).
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryLine {
    /// Station of the joint, m.
    pub station_m: f64,
    /// `down` or `up`.
    pub direction: String,
    /// The remaining allowable settlement, m.
    pub remaining_allowable_settlement_m: Option<f64>,
    /// Whether the criteria fail as measured.
    pub already_fails: bool,
    /// The binding criterion.
    pub governing_criterion: Option<crate::design::Governing>,
    /// The governing speed, m/s.
    pub governing_speed_m_s: Option<f64>,
    /// Every agency rule checked passes.
    pub rules_pass: bool,
    /// The rules that fail, `;`-separated.
    pub rules_failed: String,
    /// The verdict.
    pub verdict: String,
}

impl SummaryLine {
    /// The summary of `a`, its verdict in `u`'s units
    /// (`settlement_rate_m_yr` as given, for the years).
    pub fn of(a: &JointAssessment, settlement_rate_m_yr: Option<f64>, u: System) -> SummaryLine {
        SummaryLine {
            station_m: a.station_m,
            direction: a.direction.to_string(),
            remaining_allowable_settlement_m: a.remaining_allowable_settlement_m,
            already_fails: a.already_fails,
            governing_criterion: a.governing_criterion,
            governing_speed_m_s: a.governing_speed_m_s,
            rules_pass: a.rules_pass,
            rules_failed: a.rules_failed(),
            verdict: assess::verdict_in(a, settlement_rate_m_yr, u),
        }
    }
}

/// One bridge end of the summary page.
#[derive(Debug, Clone)]
pub struct SummaryEntry {
    /// Its page's file name (none when it failed).
    pub page: Option<String>,
    /// What names it (the manifest's `name` column, else the profile).
    pub label: String,
    /// Its results, one a direction.
    pub results: Vec<SummaryLine>,
    /// Why it failed.
    pub error: Option<String>,
}

/// The summary page of many bridge ends, sorted by remaining allowable
/// settlement (the worst first: failing ends, then the smallest margin;
/// ends that could not be assessed last, with the reason); two buttons
/// re-sort it by the ride or by the agency rules (failing ends first).
pub fn index(entries: &[SummaryEntry], meta: &ReportMeta) -> Result<String> {
    let u = meta.units;
    let mut rows: Vec<(f64, String)> = Vec::new();
    for e in entries {
        let name = match &e.page {
            Some(p) => format!("<a href=\"{}\">{}</a>", escape(p), escape(&e.label)),
            None => escape(&e.label),
        };
        if let Some(err) = &e.error {
            rows.push((
                f64::NAN,
                format!(
                    "<tr data-ride=\"NaN\" data-rules=\"2\"><td>{name}</td><td colspan=\"8\">not assessed: {}</td></tr>\n",
                    escape(err)
                ),
            ));
        }
        for a in &e.results {
            let key = match a.remaining_allowable_settlement_m {
                None if a.already_fails => f64::NEG_INFINITY,
                None => f64::INFINITY,
                Some(x) => x,
            };
            let rules = if a.rules_pass {
                "pass".to_string()
            } else {
                format!("fails {}", a.rules_failed.replace(';', ", "))
            };
            rows.push((
                key,
                format!(
                    "<tr data-ride=\"{key}\" data-rules=\"{}\"><td>{name}</td><td>{:.3}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                    u8::from(a.rules_pass),
                    a.station_m * u.scale(Quantity::Station).0,
                    escape(&a.direction),
                    opt(a.remaining_allowable_settlement_m, |x| u.small_number(x)),
                    if a.already_fails { "yes" } else { "no" },
                    a.governing_criterion.map_or("—", |g| g.name()),
                    opt(a.governing_speed_m_s, |v| format!(
                        "{:.1}",
                        v * u.scale(Quantity::Speed).0
                    )),
                    escape(&rules),
                    escape(&a.verdict)
                ),
            ));
        }
    }
    // NaN (not assessed) sorts last.
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut t = format!(
        "<table class=\"numbers\" id=\"ends\"><thead><tr><th>bridge end</th><th>joint ({})</th><th>direction</th><th>remaining allowable settlement ({})</th><th>ride already fails</th><th>governs</th><th>at ({})</th><th>agency rules</th><th>verdict</th></tr></thead><tbody>\n",
        u.scale(Quantity::Station).1,
        u.scale(Quantity::Small).1,
        u.scale(Quantity::Speed).1,
    );
    for (_, r) in rows {
        t += &r;
    }
    t += "</tbody></table>\n";
    Ok(format!(
        "{head}<p>{n} bridge end(s), sorted by remaining allowable settlement (failing ends first). Negative values: settlement to remove. <span class=\"no-print\">Sort by <button type=\"button\" onclick=\"sortEnds('ride')\">ride</button> <button type=\"button\" onclick=\"sortEnds('rules')\">agency rules</button></span></p>\n{t}{SORT_SCRIPT}</body>\n</html>\n",
        head = page_start(meta, true),
        n = entries.len(),
    ))
}

/// Re-sorts the index's rows by the ride (remaining allowable settlement,
/// the smallest first) or by the rules (failing first, then the ride).
const SORT_SCRIPT: &str = "<script>
function sortEnds(by) {
  const body = document.querySelector('#ends tbody');
  const rows = Array.from(body.rows);
  const ride = r => { const v = parseFloat(r.dataset.ride); return isNaN(v) ? Infinity : v; };
  const rules = r => parseInt(r.dataset.rules, 10);
  rows.sort((a, b) => by === 'rules' ? (rules(a) - rules(b)) || (ride(a) - ride(b)) : ride(a) - ride(b));
  rows.forEach(r => body.appendChild(r));
}
</script>
";

#[cfg(test)]
mod tests {
    use super::*;

    /// The profile chart shows heights above the fitted grade line: on a
    /// road of exactly the fitted shape on a 2 % grade, the deck side lies
    /// on 0 and the approach beyond the slab on −(step + settlement), in mm
    /// or in, whatever the grade.
    #[test]
    fn the_profile_chart_removes_the_fitted_grade() {
        let f = assess::ShapeFit {
            a_m: 3.0,
            grade: 0.02,
            step_m: 0.01,
            slab_slope: 0.004,
            slab_length_m: 10.0,
            residual_rms_m: 0.0,
        };
        let x_m: Vec<f64> = (0..=800).map(|k| -40.0 + 0.1 * k as f64).collect();
        let z_m: Vec<f64> = x_m.iter().map(|&x| f.height_m(x)).collect();
        let s = assess::Stretch {
            track: "left".into(),
            stations_m: (60.0, 140.0),
            samples: (0, 800),
            track_z_m: z_m.clone(),
            x_m,
            z_m,
        };
        let joint = JointSpec {
            station_m: 100.0,
            bridge: assess::Side::Before,
        };
        for (u, per_m) in [(System::Si, 1e3), (System::Us, 1.0 / 0.0254)] {
            let c = profile_chart(&s, &f, joint, u);
            let far = -(0.01 + 0.04) * per_m;
            for &(st, h) in &c.series[0].points {
                let st_m = st / u.scale(Quantity::Station).0;
                if st_m < 99.95 {
                    assert!(h.abs() < 1e-9, "deck side at {st_m} m: {h}");
                } else if st_m > 110.05 {
                    assert!((h - far).abs() < 1e-9, "beyond the slab at {st_m} m: {h}");
                }
            }
        }
    }
}
