//! `bridgebump profile`: measured profiles converted (ERD ⇄ CSV), random
//! profiles of an ISO 8608 class synthesised, and spectra with their class.

use anyhow::{Result, bail};
use bridgebump::measured::{MeasuredProfile, Track};
use bridgebump::roughness::spectrum::{self, BAND_CYCLES_M};
use bridgebump::roughness::synth::{Roughness, synthesize};
use bridgebump::units::{self, Kind};
use clap::{Args, Subcommand};
use std::path::PathBuf;

#[derive(Args)]
pub(crate) struct ProfileCmd {
    #[command(subcommand)]
    pub(crate) action: ProfileAction,
}

#[derive(Subcommand)]
pub(crate) enum ProfileAction {
    /// Converts a profile between ERD and CSV (format from each extension).
    #[command(
        after_help = "Examples:\n  bridgebump profile convert --input run1.erd --output run1.csv\n  \
                            bridgebump profile convert --input road.csv --output road.erd --binary"
    )]
    Convert(ConvertArgs),
    /// Synthesises a random profile of an ISO 8608 class (or a given Gd(n0)).
    #[command(
        after_help = "Examples:\n  bridgebump profile synth --class C --length 1000m --dx 0.05m --seed 1 --output c.csv\n  \
                            bridgebump profile synth --gd 5e-6 --waviness 2.5 --length 0.5mi --dx 1in --tracks 2 --output r.erd\n  \
                            bridgebump profile synth --class A --length 200m --dx 0.025m --tracks 2 --joint 100 --step 15mm --slab-settlement 40mm --slab-length 8m --output bridge_end.erd"
    )]
    Synth(SynthArgs),
    /// The displacement PSD of a profile (Welch), its ISO 8608 fit and class.
    #[command(after_help = "Examples:\n  bridgebump profile psd --input c.csv\n  \
                            bridgebump profile psd --input run1.erd --track left --json --output psd.csv")]
    Psd(PsdArgs),
}

#[derive(Args)]
pub(crate) struct ConvertArgs {
    /// Profile to read: .erd (text or binary) or .csv
    #[arg(long, value_name = "FILE")]
    input: PathBuf,
    /// Profile to write: .erd or .csv (SI columns)
    #[arg(long, value_name = "FILE")]
    output: PathBuf,
    /// Write a binary ERD (the data in NAME.bin beside NAME.erd)
    #[arg(long)]
    binary: bool,
    #[command(flatten)]
    read: super::args::ReadArgs,
}

#[derive(Args)]
pub(crate) struct SynthArgs {
    /// ISO 8608 class A–H (its centre Gd(n0), w = 2)
    #[arg(long, value_name = "CLASS")]
    class: Option<String>,
    /// Gd(n0) at n0 = 0.1 cycles/m, m³ (instead of --class)
    #[arg(long, value_name = "M3", value_parser = units::clap_parser(Kind::Number), allow_hyphen_values = true)]
    gd: Option<f64>,
    /// Waviness w of Gd(n) = Gd(n0)·(n/n0)^−w, 0 to 10 [default: 2]
    #[arg(long, value_name = "W", value_parser = units::clap_parser(Kind::Number), allow_hyphen_values = true)]
    waviness: Option<f64>,
    /// Profile length (e.g. 1000m, 0.5mi)
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    length: f64,
    /// Sample interval (e.g. 0.05m, 1in) [default: 0.05 m]
    #[arg(long, value_name = "DX", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    dx: Option<f64>,
    /// Seed of the random phases: the same seed gives the same profile on every machine [default: 1]
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    seed: Option<u64>,
    /// 1 track (`z`) or 2 (`left`, `right`, independent phases) [default: 1]
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    tracks: Option<usize>,
    /// Output: .csv or .erd
    #[arg(long, value_name = "FILE")]
    output: PathBuf,
    /// Write a binary ERD
    #[arg(long)]
    binary: bool,
    /// Station of a bridge joint: add the idealised bridge end (--step, --slab-settlement over --slab-length) there
    #[arg(long, value_name = "STATION", value_parser = units::station_parser, allow_hyphen_values = true)]
    joint: Option<f64>,
    /// Side of the deck at --joint, in station order: before or after [default: before]
    #[arg(long, value_name = "SIDE")]
    bridge: Option<String>,
    /// Step at --joint, the approach lower (e.g. 15mm) [default: 0]
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    step: Option<f64>,
    /// Settlement of the approach slab's far end below the joint (e.g. 40mm) [default: 0]
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    slab_settlement: Option<f64>,
    /// Approach slab length [default: 10 m]
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    slab_length: Option<f64>,
}

#[derive(Args)]
pub(crate) struct PsdArgs {
    /// Profile: .erd or .csv
    #[arg(long, value_name = "FILE")]
    input: PathBuf,
    /// Track [default: the first]
    #[arg(long, value_name = "NAME")]
    track: Option<String>,
    /// Fitting band LOW:HIGH, cycles/m [default: 0.011:2.83]
    #[arg(long, value_name = "LOW:HIGH", allow_hyphen_values = true)]
    band: Option<String>,
    /// Welch segment length [default: the largest power of two of samples up to half the record]
    #[arg(long, value_name = "LENGTH", value_parser = units::clap_parser(Kind::Length), allow_hyphen_values = true)]
    segment: Option<f64>,
    /// Print one JSON object
    #[arg(long)]
    json: bool,
    /// Write the spectrum as CSV (n_cycles_m, gd_m3)
    #[arg(long, value_name = "FILE.csv")]
    output: Option<PathBuf>,
    /// Chart (.svg or .png, log–log): the spectrum, both fits and the class's bounds
    #[arg(long, value_name = "FILE.svg|png")]
    plot: Option<PathBuf>,
    #[command(flatten)]
    read: super::args::ReadArgs,
}

pub(crate) fn cmd_profile(c: ProfileCmd) -> Result<()> {
    match c.action {
        ProfileAction::Convert(a) => cmd_convert(a),
        ProfileAction::Synth(a) => cmd_synth(a),
        ProfileAction::Psd(a) => cmd_psd(a),
    }
}

/// `profile convert`: a profile rewritten in the format of `--output`.
fn cmd_convert(a: ConvertArgs) -> Result<()> {
    bridgebump::io::check_output_path("output", &a.output)?;
    check_binary(a.binary, &a.output)?;
    let (p, provenance) = MeasuredProfile::read_with(&a.input, &a.read.options())?;
    p.write(&a.output, a.binary)?;
    outln!(
        "{} track(s), {} samples every {} m written to {}",
        p.tracks.len(),
        p.len(),
        p.dx_m,
        a.output.display()
    );
    if let Some(s) = provenance.sentence() {
        outln!("  {s}");
    }
    Ok(())
}

/// `profile synth`: a random ISO 8608 profile written to `--output`.
fn cmd_synth(a: SynthArgs) -> Result<()> {
    bridgebump::io::check_output_path("output", &a.output)?;
    let mut r = match (&a.class, a.gd) {
        (Some(_), Some(_)) => bail!("--gd: give either --class or --gd, not both"),
        (Some(cl), None) => Roughness::class("class", cl)?,
        (None, Some(g)) => Roughness {
            gd_n0_m3: bridgebump::error::positive("gd", g)?,
            waviness: 2.0,
            band_cycles_m: BAND_CYCLES_M,
        },
        (None, None) => bail!("--class: give an ISO 8608 class (A–H) or --gd"),
    };
    if let Some(w) = a.waviness {
        r.waviness = bridgebump::error::finite("waviness", w)?;
    }
    check_binary(a.binary, &a.output)?;
    r.validate("gd")?;
    let dx = bridgebump::error::positive("dx", a.dx.unwrap_or(0.05))?;
    let length = bridgebump::error::positive("length", a.length)?;
    if dx > length {
        bail!(
            "--dx: {dx} m is longer than --length {length} m; a profile needs at least two samples"
        );
    }
    if dx < bridgebump::measured::spacing::MIN_DX_M {
        bail!("--dx: {dx} m is below 1 µm");
    }
    let count = (length / dx).round() + 1.0;
    if count > bridgebump::roughness::synth::MAX_SAMPLES as f64 {
        bail!(
            "--length: {length} m at {dx} m is {count:.2e} samples, over the limit of 1e8; lengthen --dx or shorten --length"
        );
    }
    let n = count as usize;
    if let Some(j) = a.joint
        && !(0.0..=length).contains(&j)
    {
        bail!("--joint: station {j} m is outside the profile (0 m to {length} m)");
    }
    let seed = a.seed.unwrap_or(1);
    let names: &[&str] = match a.tracks.unwrap_or(1) {
        1 => &["z"],
        2 => &["left", "right"],
        k => bail!("--tracks: 1 or 2, got {k}"),
    };
    // The idealised bridge end, added to every track.
    let mut history = String::new();
    let shape: Vec<f64> = match a.joint {
        None => {
            if a.step.is_some() || a.slab_settlement.is_some() || a.bridge.is_some() {
                bail!("--joint: --step, --slab-settlement and --bridge need the joint's station");
            }
            vec![0.0; n]
        }
        Some(j) => {
            let side = match &a.bridge {
                Some(b) => bridgebump::assess::Side::parse("bridge", b)?,
                None => bridgebump::assess::Side::Before,
            };
            let l = bridgebump::error::positive("slab_length", a.slab_length.unwrap_or(10.0))?;
            let step = bridgebump::error::finite("step", a.step.unwrap_or(0.0))?;
            let settle =
                bridgebump::error::finite("slab_settlement", a.slab_settlement.unwrap_or(0.0))?;
            let f = bridgebump::assess::ShapeFit {
                a_m: 0.0,
                grade: 0.0,
                step_m: step,
                slab_slope: settle / l,
                slab_length_m: l,
                residual_rms_m: 0.0,
            };
            history = format!(
                "; bridge end at {j} m (deck {}): step {step} m, slab settlement {settle} m over {l} m",
                side.name()
            );
            (0..n)
                .map(|k| {
                    let st = k as f64 * dx;
                    f.height_m(match side {
                        bridgebump::assess::Side::Before => st - j,
                        bridgebump::assess::Side::After => j - st,
                    })
                })
                .collect()
        }
    };
    let mut tracks = Vec::new();
    for (i, name) in names.iter().enumerate() {
        // Independent phases for each track, reproducibly from the seed
        // (the first track is the seed's own, the others hashed from it).
        let s = if i == 0 {
            seed
        } else {
            bridgebump::roughness::synth::SplitMix64::new(seed ^ (i as u64)).next_u64()
        };
        let z = synthesize(&r, n, dx, s)?;
        tracks.push(Track {
            name: name.to_string(),
            z_m: z.iter().zip(&shape).map(|(a, b)| a + b).collect(),
        });
    }
    let what = match &a.class {
        Some(cl) => format!("ISO 8608 class {}", cl.to_ascii_uppercase()),
        None => format!("Gd(n0) = {:e} m³", r.gd_n0_m3),
    };
    let p = MeasuredProfile {
        start_m: 0.0,
        dx_m: dx,
        tracks,
        title: format!(
            "bridgebump synthetic profile, {what}, w = {}, seed {seed}",
            r.waviness
        ),
        metadata: vec![(
            "HISTORY".into(),
            format!(
                "bridgebump profile synth: Gd(n0) {:e} m3, w {}, band {}-{} cycles/m, seed {seed}{history}",
                r.gd_n0_m3, r.waviness, r.band_cycles_m.0, r.band_cycles_m.1
            ),
        )],
    };
    p.write(&a.output, a.binary)?;
    outln!(
        "{what} (w = {}), {} m at {} m, seed {seed}: written to {}",
        r.waviness,
        length,
        dx,
        a.output.display()
    );
    Ok(())
}

/// `profile psd`: the spectrum of a profile, its ISO 8608 class and fits.
fn cmd_psd(a: PsdArgs) -> Result<()> {
    if let Some(o) = &a.output {
        bridgebump::io::check_output_kind("output", o, &["csv", "txt"])?;
    }
    if let Some(o) = &a.plot {
        bridgebump::report::plot::check_chart_path("plot", o)?;
    }
    let (p, _) = MeasuredProfile::read_with(&a.input, &a.read.options())?;
    p.validate("input")?;
    let t = match &a.track {
        Some(n) => p.track(n)?,
        None => &p.tracks[0],
    };
    let band = match &a.band {
        None => BAND_CYCLES_M,
        Some(b) => {
            let parse = |s: &str| -> Result<f64> {
                s.trim()
                    .parse::<f64>()
                    .map_err(|_| anyhow::anyhow!("--band: '{s}' is not a number (cycles/m)"))
            };
            let (lo, hi) = match b.split_once(':') {
                Some((lo, hi)) => (parse(lo)?, parse(hi)?),
                None => bail!("--band: expected LOW:HIGH in cycles/m, got '{b}'"),
            };
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
                bail!(
                    "--band: {lo}:{hi} cycles/m: give 0 < LOW < HIGH, e.g. 0.011:2.83 (ISO 8608)"
                );
            }
            (lo, hi)
        }
    };
    let seg = match a.segment {
        Some(l) => {
            let k = (bridgebump::error::positive("segment", l)? / p.dx_m).round();
            if !(16.0..=p.len() as f64).contains(&k) {
                bail!(
                    "--segment: {l} m is {k} samples; give between 16 samples ({} m) and the profile's length ({} m)",
                    16.0 * p.dx_m,
                    p.length_m()
                );
            }
            k as usize
        }
        None => spectrum::default_segment_samples(p.len()),
    };
    let s = spectrum::welch(&t.z_m, p.dx_m, seg)?;
    let f2 = spectrum::fit(&s, band, Some(2.0))?;
    let ff = spectrum::fit(&s, band, None)?;
    let class = spectrum::class_of(f2.gd_n0_m3);
    if let Some(o) = &a.output {
        bridgebump::io::write_atomic(o, |w| {
            writeln!(w, "n_cycles_m,gd_m3")?;
            for (n, g) in s.n_cycles_m.iter().zip(&s.gd_m3) {
                writeln!(w, "{n},{g}")?;
            }
            Ok(())
        })?;
    }
    if let Some(o) = &a.plot {
        use bridgebump::report::plot::{Chart, Series, write_chart_log};
        let n0 = spectrum::N0_CYCLES_M;
        let (lo, hi) = f2.band_cycles_m;
        let line = |label: String, g0: f64, w: f64| Series {
            label,
            points: (0..=40)
                .map(|k| {
                    let n = lo * (hi / lo).powf(k as f64 / 40.0);
                    (n, g0 * (n / n0).powf(-w))
                })
                .collect(),
            markers: false,
            dashed: false,
        };
        let centre = spectrum::class_centre_m3("plot", class)?;
        let chart = Chart {
            title: format!(
                "Displacement PSD of {} ({}): ISO 8608 class {class}",
                a.input.display(),
                t.name
            ),
            x_label: "spatial frequency n (cycles/m)".into(),
            y_label: "Gd(n) (m³)".into(),
            series: vec![
                Series {
                    label: format!(
                        "Welch, {} × {} m (to {hi:.2} cycles/m)",
                        s.segments, s.segment_m
                    ),
                    // Within the fitted band, and three decades below the class's
                    // lower bound at the band's top and no further: above the band a
                    // profiler's anti-alias filter (or the Nyquist bin) plunges.
                    points: s
                        .n_cycles_m
                        .iter()
                        .copied()
                        .zip(s.gd_m3.iter().copied())
                        .filter(|&(n, g)| {
                            n <= hi * (1.0 + 1e-9) && g >= 1e-3 * centre / 2.0 * (hi / n0).powi(-2)
                        })
                        .collect(),
                    markers: false,
                    dashed: false,
                },
                line(
                    format!("w = 2: Gd(n0) {:.2e} m³", f2.gd_n0_m3),
                    f2.gd_n0_m3,
                    2.0,
                ),
                line(
                    format!("w = {:.2}: Gd(n0) {:.2e} m³", ff.waviness, ff.gd_n0_m3),
                    ff.gd_n0_m3,
                    ff.waviness,
                ),
                line(format!("class {class}, lower bound"), centre / 2.0, 2.0),
                line(format!("class {class}, upper bound"), centre * 2.0, 2.0),
            ],
            h_lines: Vec::new(),
            v_lines: vec![("n0 = 0.1 cycles/m".into(), n0)],
        };
        write_chart_log(o, &chart)?;
    }
    if a.json {
        let v = serde_json::json!({
            "input": a.input.display().to_string(),
            "track": t.name,
            "class": class,
            "gd_n0_m3": f2.gd_n0_m3,
            "gd_n0_fitted_m3": ff.gd_n0_m3,
            "waviness": ff.waviness,
            "band_cycles_m": [f2.band_cycles_m.0, f2.band_cycles_m.1],
            "n0_cycles_m": spectrum::N0_CYCLES_M,
            "method": format!(
                "Welch: {} segments of {} m (resolution {:.5} cycles/m), 50 % overlap, linear trend removed, Hann window; fit in log-log over one-third-octave band means",
                s.segments, s.segment_m, 1.0 / s.segment_m
            ),
        });
        outln!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        outln!(
            "{} ({}): ISO 8608 class {class} — Gd(n0) = {:.3e} m³ with w = 2; free fit Gd(n0) = {:.3e} m³, w = {:.2} (band {:.3}–{:.3} cycles/m, Welch {} × {} m)",
            a.input.display(),
            t.name,
            f2.gd_n0_m3,
            ff.gd_n0_m3,
            ff.waviness,
            f2.band_cycles_m.0,
            f2.band_cycles_m.1,
            s.segments,
            s.segment_m
        );
    }
    Ok(())
}

/// `--binary` needs an ERD `--output` (its data go in NAME.bin beside it).
fn check_binary(binary: bool, output: &std::path::Path) -> Result<()> {
    if binary && bridgebump::io::extension(output) != "erd" {
        bail!("--binary: a binary profile is an ERD file; give an --output ending in .erd");
    }
    Ok(())
}
