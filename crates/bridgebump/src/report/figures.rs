//! Time-history figures of one run, like the paper's Figs. 4–7: the rider's
//! acceleration (with the weighted acceleration, the running RMS and the MTVV
//! marked), the tire forces (static loads marked), and the road under each
//! wheel.

use super::plot::{Chart, Series};
use crate::error::Result;
use crate::ride::{Evaluator, RunMetrics};
use crate::scenario::Case;
use crate::solver::{TimeResponse, forced_response};
use crate::units::{Quantity, System};

/// Everything recorded of one run: inputs, metrics, the whole time history.
#[derive(Debug, Clone)]
pub struct RunRecord {
    /// The resolved case.
    pub case: Case,
    /// Its metrics.
    pub metrics: RunMetrics,
    /// Every signal of the solver.
    pub response: TimeResponse,
    /// Weighted rider acceleration, m/s².
    pub weighted_m_s2: Vec<f64>,
    /// Running RMS of the weighted acceleration, m/s².
    pub running_rms_m_s2: Vec<f64>,
}

/// Runs `case` and records it.
pub fn record_run(case: &Case) -> Result<RunRecord> {
    record_drive(case, &case.drive())
}

/// Runs `drive` with `case`'s vehicle, roadway, `dt` and comfort settings
/// and records it (for roads a case does not describe: `assess`).
pub fn record_drive(case: &Case, drive: &crate::solver::Drive) -> Result<RunRecord> {
    let drive = drive.clone();
    let mut ev = Evaluator::build(case.multibody(), case.roadway, case.dt_s, case.comfort)?;
    let metrics = ev.evaluate(&drive)?;
    let response = forced_response(&ev.model, &drive)?;
    Ok(RunRecord {
        case: case.clone(),
        metrics,
        response,
        weighted_m_s2: ev.weighted_acceleration().to_vec(),
        running_rms_m_s2: ev.running_rms(),
    })
}

/// Keeps at most about `max_points` points of (t, y), preserving each
/// bucket's minimum and maximum so that peaks survive.
pub fn decimate(t: &[f64], y: &[f64], max_points: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    let buckets = (max_points / 2).max(1);
    if n <= max_points {
        return t.iter().copied().zip(y.iter().copied()).take(n).collect();
    }
    let per = n.div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets);
    for start in (0..n).step_by(per) {
        let end = (start + per).min(n);
        let (mut imin, mut imax) = (start, start);
        for i in start..end {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        let (a, b) = if imin <= imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push((t[a], y[a]));
        if b != a {
            out.push((t[b], y[b]));
        }
    }
    out
}

fn line(label: &str, t: &[f64], y: &[f64]) -> Series {
    Series {
        label: label.to_string(),
        points: decimate(t, y, 3000),
        markers: false,
        dashed: false,
    }
}

/// The rider's acceleration: unweighted, weighted, running RMS; the MTVV marked.
pub fn acceleration_chart(r: &RunRecord, title: &str) -> Chart {
    let t = &r.response.time_s;
    let m = &r.metrics;
    let raw = r.response.get("rider_acc_m_s2").unwrap_or(&[]);
    Chart {
        title: title.to_string(),
        x_label: "time (s)".into(),
        y_label: "rider acceleration (m/s²)".into(),
        series: vec![
            line("unweighted", t, raw),
            line(&format!("weighted ({})", m.weighting), t, &r.weighted_m_s2),
            line(
                &format!("running RMS (τ = {} s)", r.case.comfort.tau_s),
                t,
                &r.running_rms_m_s2,
            ),
        ],
        h_lines: vec![(format!("MTVV = {:.3} m/s²", m.mtvv_m_s2), m.mtvv_m_s2)],
        v_lines: vec![(format!("MTVV at t = {:.3} s", m.mtvv_time_s), m.mtvv_time_s)],
    }
}

/// Tire forces with the static loads marked, kN.
pub fn tire_force_chart(r: &RunRecord, title: &str, u: System) -> Chart {
    let (ff, unit) = u.scale(Quantity::Force);
    let t = &r.response.time_s;
    let mut series = Vec::new();
    let mut h_lines = Vec::new();
    for (i, name) in r
        .case
        .tire_names()
        .iter()
        .enumerate()
        .take(r.metrics.tire_static_force_n.len())
    {
        if let Some(f) = r.response.get(&format!("tire_force_{name}_n")) {
            let shown: Vec<f64> = f.iter().map(|v| v * ff).collect();
            series.push(line(&format!("{name} tire"), t, &shown));
            let st = r.metrics.tire_static_force_n[i];
            h_lines.push((format!("{name} static {}", u.force(st)), st * ff));
        }
    }
    Chart {
        title: title.to_string(),
        x_label: "time (s)".into(),
        y_label: format!("tire force ({unit})"),
        series,
        h_lines,
        v_lines: Vec::new(),
    }
}

/// The road height under each wheel, mm or in.
pub fn road_chart(r: &RunRecord, title: &str, u: System) -> Chart {
    let (fz, unit) = u.scale(Quantity::Small);
    let t = &r.response.time_s;
    let mut series = Vec::new();
    for name in r.case.tire_names() {
        if let Some(z) = r.response.get(&format!("road_{name}_m")) {
            let mm: Vec<f64> = z.iter().map(|v| v * fz).collect();
            // The wheels meet the same road one after the other: every trace
            // after the first is dashed so that the one under it shows.
            let dashed = !series.is_empty();
            series.push(Series {
                dashed,
                ..line(&format!("under the {name} wheel"), t, &mm)
            });
        }
    }
    Chart {
        title: title.to_string(),
        x_label: "time (s)".into(),
        y_label: format!("road height ({unit})"),
        series,
        h_lines: Vec::new(),
        v_lines: Vec::new(),
    }
}

/// The wheel that was airborne longest, and the time window around its
/// hops (from 50 ms before the first take-off to 150 ms after the last
/// landing), or `None` when every wheel stayed on the road.
fn hop_window(r: &RunRecord) -> Option<(usize, f64, f64)> {
    let m = &r.metrics;
    let (i, _) = m
        .airborne_time_s
        .iter()
        .enumerate()
        .filter(|(i, _)| m.take_offs[*i] > 0)
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    let t0 = m.first_take_off_s[i]?;
    let t1 = m.last_landing_s[i].unwrap_or(m.duration_s);
    Some((i, (t0 - 0.05).max(0.0), (t1 + 0.15).min(m.duration_s)))
}

/// A wheel hop, like a bouncing ball: the axle height and the road under
/// the wheel (mm), and the tire force (kN), around the hop of the wheel
/// that was airborne longest, take-off and landing marked. `None` when
/// every wheel stayed on the road.
pub fn wheel_hop_charts(r: &RunRecord, title: &str, u: System) -> Option<(Chart, Chart)> {
    let (fz, zu) = u.scale(Quantity::Small);
    let (ff, fu) = u.scale(Quantity::Force);
    let (i, ta, tb) = hop_window(r)?;
    let m = &r.metrics;
    let mb = r.case.multibody();
    let tire = &mb.tires[i];
    let axle = &mb.bodies[tire.axle.body].bounce;
    let name = tire.name.clone();
    let t = &r.response.time_s;
    let (ka, kb) = (
        t.partition_point(|&x| x < ta),
        t.partition_point(|&x| x <= tb),
    );
    let tt = &t[ka..kb];
    let mm = |s: &[f64]| -> Vec<f64> { s[ka..kb].iter().map(|v| v * fz).collect() };
    let y = r.response.get(&format!("{axle}_m"))?;
    let road = r.response.get(&format!("road_{name}_m"))?;
    let f = r.response.get(&format!("tire_force_{name}_n"))?;
    // The tire's bottom (axle less its static deflection) against the road:
    // it is off the road where it lies above it.
    let defl = tire.static_load_n / tire.k_n_m;
    let bottom: Vec<f64> = y[ka..kb].iter().map(|v| (v - defl) * fz).collect();
    let kn: Vec<f64> = f[ka..kb].iter().map(|v| v * ff).collect();
    let mut v_lines = vec![(
        format!("take-off {:.4} s", m.first_take_off_s[i].unwrap_or(ta)),
        m.first_take_off_s[i].unwrap_or(ta),
    )];
    if let Some(tl) = m.last_landing_s[i] {
        v_lines.push((format!("landing {tl:.4} s"), tl));
    }
    let heights = Chart {
        title: format!("{title}: {name} axle and road"),
        x_label: "time (s)".into(),
        y_label: format!("height ({zu})"),
        series: vec![
            line(&format!("road under the {name} wheel"), tt, &mm(road)),
            line(
                &format!("tire bottom (axle − {})", u.small_length(defl)),
                tt,
                &bottom,
            ),
            line(&format!("{name} axle ({axle})"), tt, &mm(y)),
        ],
        h_lines: Vec::new(),
        v_lines: v_lines.clone(),
    };
    let force = Chart {
        title: format!("{title}: {name} tire force"),
        x_label: "time (s)".into(),
        y_label: format!("tire force ({fu})"),
        series: vec![line(&format!("{name} tire"), tt, &kn)],
        h_lines: vec![(
            format!("static {}", u.force(tire.static_load_n)),
            tire.static_load_n * ff,
        )],
        v_lines,
    };
    Some((heights, force))
}

/// The road height against station (distance from the joint, m or ft), the
/// joint marked: what the engineer surveys, independent of speed.
pub fn road_profile_chart(case: &Case, title: &str, u: System) -> Chart {
    let (fx, xu) = u.scale(Quantity::Station);
    let (fz, unit) = u.scale(Quantity::Small);
    let p = case.profile();
    let xs: Vec<f64> = p.breaks.iter().map(|b| b.x_m).collect();
    let (lo, hi) = (
        xs.first().copied().unwrap_or(0.0).min(0.0),
        xs.last().copied().unwrap_or(0.0).max(0.0),
    );
    let pad = ((hi - lo) * 0.25).max(5.0);
    let mut pts = vec![((lo - pad) * fx, p.height_m(lo - pad) * fz)];
    for b in &p.breaks {
        pts.push((b.x_m * fx, b.z_before_m * fz));
        if b.z_after_m != b.z_before_m {
            pts.push((b.x_m * fx, b.z_after_m * fz));
        }
    }
    pts.push(((hi + pad) * fx, p.height_m(hi + pad) * fz));
    Chart {
        title: title.to_string(),
        x_label: format!("station from the joint ({xu}; the bridge at negative stations)"),
        y_label: format!("road height ({unit})"),
        series: vec![Series {
            label: "road surface".into(),
            points: pts,
            markers: false,
            dashed: false,
        }],
        h_lines: Vec::new(),
        v_lines: vec![("bridge joint (x = 0)".into(), 0.0)],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_extremes() {
        let t: Vec<f64> = (0..10_000).map(|i| i as f64).collect();
        let mut y = vec![0.0; 10_000];
        y[4321] = 5.0;
        y[777] = -3.0;
        let d = decimate(&t, &y, 200);
        assert!(d.len() <= 200);
        assert!(d.contains(&(4321.0, 5.0)) && d.contains(&(777.0, -3.0)));
    }
}
