//! `bridgebump iri`: IRI, MRI, HRI of a measured profile in segments, the
//! continuous index and areas of localized roughness.

use anyhow::Result;
use bridgebump::measured::MeasuredProfile;
use bridgebump::roughness::indices::Stretch;
use bridgebump::roughness::survey::IriSettings;
use bridgebump::units::{self, Kind};
use clap::Args;
use std::path::PathBuf;

use super::args::*;

#[derive(Args)]
pub(crate) struct IriCmd {
    /// Profile: .erd (text or binary) or .csv (station and one column per track, units in the headers)
    #[arg(long, value_name = "FILE")]
    pub(crate) input: PathBuf,
    /// Fixed-segment length (e.g. 20m, 0.1mi, 528ft); the last, shorter segment is marked partial
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) segment: Option<f64>,
    /// Continuous IRI over this base length (e.g. 25ft = 7.62 m)
    #[arg(long, value_name = "BASE", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) continuous: Option<f64>,
    /// Areas of localized roughness above this continuous index (e.g. 125in/mi, 2m/km); needs --continuous
    #[arg(long, value_name = "THRESHOLD", value_parser = units::clap_parser(Kind::Roughness), allow_hyphen_values = true)]
    pub(crate) alr: Option<f64>,
    /// Rolling straightedge length (e.g. 10ft): the largest midpoint deviation from the chord
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) straightedge: Option<f64>,
    #[command(flatten)]
    pub(crate) wheel_paths: WheelPathArgs,
    #[command(flatten)]
    pub(crate) read: ReadArgs,
    /// TxDOT-style check: the mean of the wheel paths minus its moving average over --txdot-base, defects above --txdot-limit
    #[arg(long)]
    pub(crate) txdot: bool,
    /// Moving-average base of --txdot [default: 25ft]
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) txdot_base: Option<f64>,
    /// Deviation limit of --txdot (e.g. 150mils = 3.81 mm) [default: 150 mils]
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    pub(crate) txdot_limit: Option<f64>,
    /// Chart (.svg or .png) of the continuous index against station with the --alr threshold; the profile goes to NAME_profile.svg|png beside it
    #[arg(long, value_name = "FILE.svg|png")]
    pub(crate) plot: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) units: UnitsArg,
    /// Print one JSON object (always SI)
    #[arg(long)]
    pub(crate) json: bool,
    /// Write the segment table as CSV
    #[arg(long, value_name = "FILE.csv")]
    pub(crate) output: Option<PathBuf>,
}

/// The continuous index (with the threshold) and the profile against station.
fn plot(
    p: &MeasuredProfile,
    ix: &bridgebump::roughness::indices::Indices,
    alr: Option<f64>,
    u: units::System,
    path: &std::path::Path,
) -> Result<()> {
    use bridgebump::report::plot::{Chart, Series, write_chart};
    let ext = bridgebump::io::extension(path);
    let us = u == units::System::Us;
    let (lf, lu) = if us { (1.0 / 0.3048, "ft") } else { (1.0, "m") };
    let (zf, zu) = if us {
        (1.0 / 0.0254, "in")
    } else {
        (1e3, "mm")
    };
    let (rf, ru) = if us { (63.36, "in/mi") } else { (1.0, "m/km") };
    let stem = path.with_extension("");
    let profile_path = std::path::PathBuf::from(format!("{}_profile.{ext}", stem.display()));
    let stations: Vec<f64> = (0..p.len())
        .map(|k| (p.start_m + k as f64 * p.dx_m) * lf)
        .collect();
    let series: Vec<Series> = p
        .tracks
        .iter()
        .map(|t| Series {
            label: t.name.clone(),
            points: bridgebump::report::figures::decimate(
                &stations,
                &t.z_m.iter().map(|z| z * zf).collect::<Vec<_>>(),
                3000,
            ),
            markers: false,
            dashed: false,
        })
        .collect();
    write_chart(
        &profile_path,
        &Chart {
            title: "Profile".into(),
            x_label: format!("station ({lu})"),
            y_label: format!("elevation ({zu})"),
            series,
            h_lines: Vec::new(),
            v_lines: Vec::new(),
        },
    )?;
    let Some(cont) = &ix.continuous_series else {
        anyhow::bail!("--plot: needs --continuous BASE (the chart shows the continuous index)");
    };
    let series = cont
        .iter()
        .map(|(name, xs, ys)| Series {
            label: format!(
                "{name}, base {}",
                u.length(ix.continuous.as_ref().map_or(0.0, |c| c.base_length_m), 2)
            ),
            points: bridgebump::report::figures::decimate(
                &xs.iter().map(|x| x * lf).collect::<Vec<_>>(),
                &ys.iter().map(|y| y * rf).collect::<Vec<_>>(),
                3000,
            ),
            markers: false,
            dashed: false,
        })
        .collect();
    write_chart(
        path,
        &Chart {
            title: "Continuous IRI".into(),
            x_label: format!("station of the window centre ({lu})"),
            y_label: format!("continuous IRI ({ru})"),
            series,
            h_lines: alr
                .map(|a| vec![(format!("threshold {:.0} {ru}", a * rf), a * rf)])
                .unwrap_or_default(),
            v_lines: Vec::new(),
        },
    )?;
    Ok(())
}

pub(crate) fn cmd_iri(c: IriCmd) -> Result<()> {
    if let Some(p) = &c.output {
        bridgebump::io::check_output_kind("output", p, &["csv", "txt"])?;
    }
    if let Some(p) = &c.plot {
        bridgebump::report::plot::check_chart_path("plot", p)?;
    }
    let u = c.units.system()?;
    let settings = IriSettings {
        segment: c.segment,
        continuous: c.continuous,
        alr: c.alr,
        straightedge: c.straightedge,
        txdot: c.txdot,
        txdot_base: c.txdot_base,
        txdot_limit: c.txdot_limit,
        left: c.wheel_paths.left.clone(),
        right: c.wheel_paths.right.clone(),
        resample: c.read.resample,
        columns: c.read.columns.clone(),
    };
    let mut survey = settings.survey(&c.input)?;
    super::flags::all_in_flags(&mut survey.warnings);
    for w in &survey.warnings {
        eprintln!("warning: {w}");
    }
    let (p, ix, provenance) = (&survey.profile, &survey.indices, &survey.provenance);
    if let Some(path) = &c.plot {
        plot(p, ix, c.alr, u, path)?;
    }
    if let Some(path) = &c.output {
        let (len_name, lf) = u.column("station_m");
        let us = u == units::System::Us;
        let (idx_unit, f) = if us { ("in_mi", 63.36) } else { ("m_km", 1.0) };
        bridgebump::io::write_atomic(path, |w| {
            let mut head = vec![
                format!("start_{len_name}").replace("station_", ""),
                format!("end_{len_name}").replace("station_", ""),
            ];
            for t in &ix.tracks {
                head.push(format!("iri_{t}_{idx_unit}"));
            }
            head.extend([
                format!("mri_{idx_unit}"),
                format!("hri_{idx_unit}"),
                "partial".into(),
                "gap".into(),
            ]);
            writeln!(w, "{}", head.join(","))?;
            let cell = |v: Option<f64>| v.map_or(String::new(), |x| format!("{}", x * f));
            for s in &ix.segments {
                let mut row = vec![format!("{}", s.start_m * lf), format!("{}", s.end_m * lf)];
                for t in &ix.tracks {
                    row.push(cell(s.iri_m_km[t]));
                }
                row.extend([
                    cell(s.mri_m_km),
                    cell(s.hri_m_km),
                    s.partial.to_string(),
                    s.gap.to_string(),
                ]);
                writeln!(w, "{}", row.join(","))?;
            }
            Ok(())
        })?;
    }
    if c.json {
        let v = survey.to_json(&c.input.display().to_string());
        outln!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    let us = u == units::System::Us;
    let idx = |v: Option<f64>| match v {
        None => "—".to_string(),
        Some(x) if us => format!("{:.1} in/mi", x * 63.36),
        Some(x) => format!("{x:.2} m/km"),
    };
    outln!(
        "{}: {} track(s) ({}), {} samples every {}, from station {} ({} long)",
        c.input.display(),
        ix.tracks.len(),
        ix.tracks.join(", "),
        p.len(),
        u.length(p.dx_m, 4),
        u.length(p.start_m, 2),
        u.length(p.length_m(), 1)
    );
    if let Some(s) = provenance.sentence() {
        outln!("  {s}");
    }
    let line = |label: &str, s: &Stretch| {
        let mut parts: Vec<String> = ix
            .tracks
            .iter()
            .map(|t| format!("{t} {}", idx(s.iri_m_km[t])))
            .collect();
        if s.mri_m_km.is_some() {
            parts.push(format!("MRI {}", idx(s.mri_m_km)));
            parts.push(format!("HRI {}", idx(s.hri_m_km)));
        }
        format!(
            "  {label}: IRI {}{}",
            parts.join(", "),
            if s.partial { " (partial)" } else { "" }
        )
    };
    outln!("{}", line("overall", &ix.overall));
    for s in &ix.segments {
        outln!(
            "{}",
            line(
                &format!("{} – {}", u.length(s.start_m, 1), u.length(s.end_m, 1)),
                s
            )
        );
    }
    if let Some(cont) = &ix.continuous {
        for t in &ix.tracks {
            if let (Some(pk), Some(at)) = (cont.peak_m_km.get(t), cont.peak_at_m.get(t)) {
                outln!(
                    "  continuous IRI over {} ({t}): peak {} at station {}",
                    u.length(cont.base_length_m, 2),
                    idx(Some(*pk)),
                    u.length(*at, 1)
                );
            }
        }
    }
    if let Some((l, se)) = &survey.straightedge {
        for (t, d, at) in se {
            outln!(
                "  straightedge {} ({t}): largest deviation {} at station {}",
                u.length(*l, 2),
                u.small_length(*d),
                u.length(*at, 1)
            );
        }
    }
    if let Some(ma) = &survey.moving_average {
        let (defects, worst, at) = (&ma.defects, &ma.worst_m, &ma.at_m);
        let (tx_base, tx_limit) = (ma.base_length_m, ma.limit_m);
        outln!(
            "  moving-average check ({} base, limit {}): largest deviation {} at station {}; {} defect(s)",
            u.length(tx_base, 2),
            u.small_length(tx_limit),
            u.small_length(*worst),
            u.length(*at, 1),
            defects.len()
        );
        for d in defects {
            outln!(
                "    {} – {}: {} at {}",
                u.length(d.start_m, 1),
                u.length(d.end_m, 1),
                u.small_length(d.deviation_m),
                u.length(d.at_m, 1)
            );
        }
    }
    if c.alr.is_some() {
        outln!("  areas of localized roughness: {}", ix.localized.len());
        for a in &ix.localized {
            outln!(
                "    {}: {} – {} ({}), peak {}",
                a.track,
                u.length(a.start_m, 1),
                u.length(a.end_m, 1),
                u.length(a.length_m, 1),
                idx(Some(a.peak_m_km))
            );
        }
    }
    Ok(())
}
