//! The `bridgebump` command line: one module per command, the shared
//! argument groups in [`args`]; `main` parses (clap, then the scenario
//! layer), dispatches and prints errors as one line.

/// `println!` that ends the program quietly when stdout is closed
/// (`bridgebump sweep | head`) instead of panicking.
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout(), $($t)*) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
            eprintln!("error: cannot write to standard output: {e}");
            std::process::exit(1);
        }
    }};
}

mod allowable;
mod args;
mod assess;
mod assess_manifest;
mod assess_output;
mod comfort;
mod flags;
mod fleet;
mod iri;
mod manifest_results;
mod modes;
mod paper;
mod profile;
mod report;
mod run;
mod sweep;
mod weighting;

use allowable::*;
use anyhow::Context;
use assess::*;
use bridgebump::scenario::Case;
use clap::{Parser, Subcommand};
use comfort::*;
use iri::*;
use modes::*;
use paper::*;
use profile::*;
use report::*;
use run::*;
use std::io::Write;
use sweep::*;
use weighting::*;

#[derive(Parser)]
#[command(
    name = "bridgebump",
    version,
    about = "Allowable differential settlement at bridge approaches: a vehicle model over \
             the bump at the end of the bridge, ride comfort per ISO 2631-1.",
    after_help = "Examples:\n  bridgebump run                         # the paper's truck over a 10 mm step at 33.33 m/s\n  \
                  bridgebump run --approach slab --slab-slope 0.005 --slab-length 10 --json\n  \
                  bridgebump run --speed 80km/h --set J=1000 --output history.csv\n  \
                  bridgebump modes --vehicle three-dof\n  \
                  bridgebump weighting --name Wk --frequencies 1,4,8,16\n  \
                  bridgebump comfort --input seat.csv --column az_m_s2"
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// Simulate one crossing and report tire forces and ride comfort.
    #[command(
        after_help = "Examples:\n  bridgebump run\n  bridgebump run --step 20mm --speed 100km/h --json\n  \
                            bridgebump run --approach slab --slab-slope 1/250 --slab-length 25ft --output out.csv --units us\n  \
                            bridgebump run --roadway-stiffness 6MN/m --roadway-damping 50kN·s/m\n  \
                            bridgebump run --scenario examples/scenario.toml --set J=0",
        allow_negative_numbers = true
    )]
    Run(Box<RunCmd>),
    /// The largest step (Case I) or slab slope (Case II) that meets the ride criteria.
    #[command(
        after_help = "Examples:\n  bridgebump allowable                                  # allowable step at MTVV 1.0 m/s²\n  \
                            bridgebump allowable --approach slab --slab-length 10 --json\n  \
                            bridgebump allowable --mtvv-limit-curve 1:0.8,4:1.2,8:1.5 --speed-kmh 80\n  \
                            bridgebump allowable --max-dynamic-load-factor 1.3 --no-lift-off",
        allow_negative_numbers = true
    )]
    Allowable(Box<AllowableCmd>),
    /// Assess an existing bridge end from a measured profile: indices near the joint, vehicle response, equivalent step and slab, remaining allowable settlement.
    #[command(
        after_help = "Examples:\n  bridgebump assess --input examples/bridge_end.erd --joint 100\n  \
                            bridgebump assess --input examples/bridge_end.erd --joint 100:before --speeds-kmh 60,100 --settlement-rate 5mm/yr --json\n  \
                            bridgebump assess --input examples/bridge_end.erd --joint 328.08ft --shape step --alr 2.5m/km --output assessment.html\n  \
                            bridgebump assess --manifest examples/bridges.csv --direction down --output results.csv"
    )]
    Assess(Box<AssessCmd>),
    /// A grid of cases (speeds, steps or slopes, slab lengths, vehicles) to CSV, optionally solved and charted.
    #[command(
        after_help = "Examples:\n  bridgebump sweep --speeds-kmh 40:120:9 --steps 0.01,0.02,0.03 --output runs.csv\n  \
                            bridgebump sweep --allowable --approach slab --slab-lengths 5,10,15 --speeds-kmh 40:120:9 --plot chart.svg\n  \
                            bridgebump sweep --allowable --vehicles five-dof,three-dof --speeds 10:35:6 --output a.csv --plot a.png",
        allow_negative_numbers = true
    )]
    Sweep(Box<SweepCmd>),
    /// Recompute every number the reference paper prints, with figures and a report.
    #[command(
        after_help = "Examples:\n  bridgebump paper                 # writes paper-output/ (paper.json, figures, report.html)\n  \
                            bridgebump paper --output results/paper"
    )]
    Paper(PaperCmd),
    /// One self-contained HTML report of a scenario (inputs, road, metrics, modes, figures, allowable).
    #[command(
        after_help = "Examples:\n  bridgebump report --output report.html\n  \
                            bridgebump report --approach slab --slab-slope 0.004 --mtvv-limit 0.8 --output slab.html",
        allow_negative_numbers = true
    )]
    Report(Box<ReportCmd>),
    /// Natural frequencies, damping ratios and mode shapes of a vehicle.
    #[command(
        after_help = "Examples:\n  bridgebump modes\n  bridgebump modes --vehicle quarter-car --json"
    )]
    Modes(ModesCmd),
    /// Ride-comfort metrics of a measured acceleration record (CSV).
    #[command(after_help = "Examples:\n  bridgebump comfort --input seat.csv\n  \
                            bridgebump comfort --input seat.csv --column az_m_s2 --weighting Wb --json\n  \
                            bridgebump comfort --input raw.csv --fs 1000")]
    Comfort(ComfortCmd),
    /// IRI, MRI and HRI of a measured profile (ERD or CSV): segments, continuous index, localized roughness.
    #[command(
        after_help = "Examples:\n  bridgebump iri --input road.csv --segment 20m --json\n  \
                            bridgebump iri --input road.csv --segment 0.1mi --continuous 25ft --alr 125in/mi --units us"
    )]
    Iri(IriCmd),
    /// Measured profiles: convert ERD ⇄ CSV, synthesise an ISO 8608 class, spectrum and class.
    #[command(
        after_help = "Examples:\n  bridgebump profile synth --class C --length 1000m --dx 0.05m --seed 1 --output c.csv\n  \
                            bridgebump profile psd --input c.csv --json\n  \
                            bridgebump profile convert --input run1.erd --output run1.csv"
    )]
    Profile(ProfileCmd),
    /// Weighting factors |W(f)| of an ISO 2631-1 / BS 6841 weighting.
    #[command(
        after_help = "Examples:\n  bridgebump weighting --name Wk --frequencies 1,4,8,16\n  \
                            bridgebump weighting --name Wd --json"
    )]
    Weighting(WeightingCmd),
}

/// Prints the plausibility warnings of `case`, one line each, on stderr,
/// and returns them in the command line's words (their settings named by
/// flags, as the JSON documents carry them).
pub(crate) fn print_warnings(case: &Case) -> Vec<bridgebump::scenario::Warning> {
    let mut ws = case.warnings();
    for w in &mut ws {
        w.message = flags::in_flags(&w.message);
        eprintln!("warning: {}", w.message);
    }
    ws
}

/// Ctrl-C, SIGTERM or SIGHUP: remove the temporary files of unfinished
/// outputs, say what was kept, and exit with 128 + the signal's number
/// (130 for Ctrl-C, 143 for SIGTERM), as a shell expects.
fn interrupted(signal: i32) -> ! {
    bridgebump::io::remove_temporaries();
    match bridgebump::io::interrupt_note() {
        Some(note) => eprintln!("interrupted; no output file was left half-written; {note}"),
        None => eprintln!("interrupted; no output file was left half-written"),
    }
    std::process::exit(128 + signal);
}

#[cfg(unix)]
fn on_signals() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    if let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) {
        std::thread::spawn(move || {
            if let Some(s) = signals.forever().next() {
                interrupted(s);
            }
        });
    }
}

#[cfg(not(unix))]
fn on_signals() {
    let _ = ctrlc::set_handler(|| interrupted(2));
}

/// Parses the arguments, runs the command, prints errors as one line.
pub fn main() {
    on_signals();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind as K;
            if matches!(
                e.kind(),
                K::DisplayHelp | K::DisplayVersion | K::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                e.exit();
            }
            // One line: clap's first line, its suggestion if any, a pointer to --help.
            let text = e.render().to_string();
            let first = text.lines().next().unwrap_or("error: invalid arguments");
            // Missing arguments are listed on the lines after the first.
            let missing: Vec<&str> = if e.kind() == K::MissingRequiredArgument {
                text.lines()
                    .skip(1)
                    .map(str::trim)
                    .take_while(|l| !l.is_empty())
                    .collect()
            } else {
                Vec::new()
            };
            let first = if missing.is_empty() {
                first.to_string()
            } else {
                format!("{}: {}", first.trim_end_matches(':'), missing.join(", "))
            };
            let first = first.as_str();
            let tip = text
                .lines()
                .find_map(|l| l.trim().strip_prefix("tip: "))
                .map(|t| format!("; {t}"))
                .unwrap_or_default();
            // A grid given to a single-value flag: name the grid flag.
            let grid_hint = [
                ("'--speed-kmh ", "--speeds-kmh"),
                ("'--speed ", "--speeds"),
                ("'--step ", "--steps"),
                ("'--slab-slope ", "--slab-slopes"),
                ("'--slab-length ", "--slab-lengths"),
            ]
            .iter()
            .find(|(flag, _)| {
                // clap's "invalid value 'V' for '--flag <UNIT>'": the hint only
                // when V itself is a grid (a:b:n or a,b), never because the
                // message's list of units has commas.
                let value = first
                    .split_once("invalid value '")
                    .and_then(|(_, rest)| rest.split_once("' for '"))
                    .filter(|(_, rest)| rest.starts_with(&flag[1..]))
                    .map(|(v, _)| v);
                value.is_some_and(|v| v.contains(':') || v.contains(','))
            })
            .map(|(_, grid)| format!("; for a grid of values use {grid} (sweep)"))
            .unwrap_or_default();
            eprintln!("{first}{tip}{grid_hint} (see --help)");
            std::process::exit(2);
        }
    };
    let result = match cli.command {
        Command::Run(c) => cmd_run(*c),
        Command::Allowable(c) => cmd_allowable(*c),
        Command::Assess(c) => cmd_assess(*c),
        Command::Sweep(c) => cmd_sweep(*c),
        Command::Paper(c) => cmd_paper(c),
        Command::Report(c) => cmd_report(*c),
        Command::Modes(c) => cmd_modes(c),
        Command::Comfort(c) => cmd_comfort(c),
        Command::Weighting(c) => cmd_weighting(c),
        Command::Iri(c) => cmd_iri(c),
        Command::Profile(c) => cmd_profile(c),
    };
    let result = result.and_then(|()| {
        std::io::stdout()
            .flush()
            .context("cannot write to standard output")
    });
    if let Err(e) = result {
        let broken_pipe = e.chain().any(|c| {
            c.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
                || c.to_string().contains("Broken pipe")
        });
        if broken_pipe {
            std::process::exit(0);
        }
        let _ = std::io::stdout().flush();
        eprintln!("error: {}", flags::in_flags(&format!("{e:#}")));
        std::process::exit(2);
    }
}
