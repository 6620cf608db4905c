//! One self-contained HTML page per scenario: inputs, the
//! road each wheel sees, the metrics with the comfort band, the modal table,
//! the time-history figures as inline SVG, and the allowable value when
//! criteria are given. No scripts, no external resources.

use super::figures::{RunRecord, acceleration_chart, road_chart, tire_force_chart};
use super::plot::svg_string;
use crate::design::allowable::{Allowable, Criteria, dynamic_load_factor};
use crate::error::Result;
use crate::modes::Mode;

/// Escapes text for HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn flatten(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, String)>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, x, out);
            }
        }
        serde_json::Value::Null => out.push((prefix.to_string(), "—".into())),
        serde_json::Value::String(s) => out.push((prefix.to_string(), s.clone())),
        other => out.push((prefix.to_string(), other.to_string())),
    }
}

fn table(rows: &[(String, String)]) -> String {
    let mut s = String::from("<table>\n");
    for (k, v) in rows {
        s += &format!("<tr><th>{}</th><td>{}</td></tr>\n", escape(k), escape(v));
    }
    s + "</table>\n"
}

/// Renders the report page of `r`, with its `modes` and, if given, the
/// allowable answer under `criteria`.
pub fn render(
    r: &RunRecord,
    modes: &[Mode],
    allowable: Option<(&Criteria, &Allowable)>,
    title: &str,
) -> Result<String> {
    let m = &r.metrics;
    let mut inputs = Vec::new();
    flatten("", &r.case.inputs_json(), &mut inputs);
    // Vehicle parameters by the paper's symbol, with units, in the paper's order.
    let (mut params, mut other): (Vec<_>, Vec<_>) = inputs
        .into_iter()
        .partition(|(k, _)| k.starts_with("params."));
    params.sort_by_key(|(k, _)| {
        crate::vehicle::PARAM_NAMES
            .iter()
            .position(|(n, _)| Some(*n) == k.strip_prefix("params."))
            .unwrap_or(usize::MAX)
    });
    for (k, _) in params.iter_mut() {
        let name = k.trim_start_matches("params.").to_string();
        let unit = crate::vehicle::PARAM_NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map_or("", |(_, u)| *u);
        *k = format!("vehicle parameter {name} ({unit})");
    }
    other.extend(params);
    let inputs = other;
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
            "max tire force F_max (kN)".into(),
            format!("{:.3}", m.max_tire_force_n / 1e3),
        ),
        (
            "dynamic load factor F_max/P_static".into(),
            format!("{:.4}", dynamic_load_factor(m)),
        ),
        (
            "wheel lift-off".into(),
            if m.lift_off {
                "yes — the linear model no longer holds".into()
            } else {
                "no".into()
            },
        ),
        (
            "record".into(),
            format!("{:.3} s at dt = {} s", m.duration_s, m.dt_s),
        ),
    ];
    if let Some(msdv) = m.msdv_m_s1_5 {
        metrics.insert(8, ("MSDV, Wf (m/s^1.5)".into(), format!("{msdv:.5}")));
    }
    for (i, name) in ["front", "rear"]
        .iter()
        .enumerate()
        .take(m.tire_static_force_n.len())
    {
        metrics.push((
            format!("{name} tire: static / min / max (kN)"),
            format!(
                "{:.3} / {:.3} / {:.3}",
                m.tire_static_force_n[i] / 1e3,
                m.tire_min_force_n[i] / 1e3,
                m.tire_max_force_n[i] / 1e3
            ),
        ));
    }
    let mut modal = String::from(
        "<table>\n<tr><th>damped f (Hz)</th><th>undamped f (Hz)</th><th>damping ratio</th><th>dominant DOF</th><th>note</th></tr>\n",
    );
    for md in modes {
        let (z, note) = match (md.damping_ratio, md.time_constant_s) {
            (Some(z), _) => (format!("{z:.4}"), String::new()),
            (None, Some(tc)) => ("—".into(), format!("overdamped, time constant {tc:.5} s")),
            _ => ("—".into(), String::new()),
        };
        modal += &format!(
            "<tr><td>{:.4}</td><td>{:.4}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            md.damped_frequency_hz,
            md.undamped_frequency_hz,
            z,
            escape(&md.dominant_dof),
            escape(&note)
        );
    }
    modal += "</table>\n";
    let allow = match allowable {
        None => String::new(),
        Some((cr, a)) => {
            let mut rows = vec![("criteria".to_string(), criteria_summary(cr))];
            if let Some(u) = a.allowable_step_m {
                rows.push(("allowable step u (mm)".into(), format!("{:.2}", u * 1e3)));
            }
            if let Some(t) = a.allowable_slope {
                rows.push((
                    "allowable slab slope θ".into(),
                    format!("{t:.5} (1/{:.0})", 1.0 / t),
                ));
            }
            if let Some(dh) = a.allowable_settlement_m {
                rows.push((
                    "allowable settlement Δh = θ·L' (mm)".into(),
                    format!("{:.2}", dh * 1e3),
                ));
            }
            rows.push(("governing criterion".into(), a.governing.name().into()));
            rows.push((
                "MTVV at the allowable value (m/s²)".into(),
                format!(
                    "{:.4} at {:.3} Hz",
                    a.metrics.mtvv_m_s2, a.metrics.frequency_hz
                ),
            ));
            rows.push((
                "F_max at the allowable value (kN)".into(),
                format!("{:.3}", a.metrics.max_tire_force_n / 1e3),
            ));
            rows.push(("simulations".into(), a.simulations.to_string()));
            format!(
                "<h2>Allowable differential settlement</h2>\n{}",
                table(&rows)
            )
        }
    };
    let size = (860, 440);
    let road = svg_string(&road_chart(r, "Road height under each wheel"), size)?;
    let acc = svg_string(&acceleration_chart(r, "Rider acceleration"), size)?;
    let force = svg_string(&tire_force_chart(r, "Tire forces"), size)?;
    Ok(format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
body {{ font-family: sans-serif; max-width: 920px; margin: 2em auto; color: #222; }}
table {{ border-collapse: collapse; margin: 0.5em 0 1.5em; }}
th, td {{ border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; }}
th {{ background: #f2f2f2; font-weight: normal; }}
figure {{ margin: 1em 0; }}
</style>
</head>
<body>
<h1>{title}</h1>
<p>bridgebump {version}: a vehicle model over a bridge approach, solved exactly; the rider's acceleration weighted per ISO 2631-1. Definitions of every number: docs/model.md in the bridgebump repository.</p>
<h2>Inputs</h2>
{inputs}
<h2>Ride metrics</h2>
{metrics}
{allow}
<h2>Vibration modes (rigid road)</h2>
{modal}
<h2>Figures</h2>
<figure>{road}<figcaption>The road under each wheel as the vehicle crosses the approach.</figcaption></figure>
<figure>{acc}<figcaption>Rider acceleration: unweighted, weighted, running RMS; the MTVV marked.</figcaption></figure>
<figure>{force}<figcaption>Tire forces (compression positive, static loads marked).</figcaption></figure>
</body>
</html>
"#,
        title = escape(title),
        version = env!("CARGO_PKG_VERSION"),
        inputs = table(&inputs),
        metrics = table(&metrics),
    ))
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
