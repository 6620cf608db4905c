//! `bridgebump assess` output: the CSV columns of a joint and direction,
//! the report pages, and `--manifest` (many bridge ends, in parallel).

use anyhow::{Context, Result};
use bridgebump::assess::JointAssessment;
use bridgebump::assess::manifest::{self, Manifest};
use bridgebump::design::Criteria;
use bridgebump::measured::MeasuredProfile;
use bridgebump::report::assessment::{SummaryEntry, SummaryLine};
use bridgebump::report::html::ReportMeta;
use bridgebump::units::System;
use std::io::Write;
use std::path::Path;

use super::assess_output::Output;
use super::manifest_results::{Results, Resumed, partial_path};
use bridgebump::assess::AssessPlan;

fn meta(title: String, units: System) -> ReportMeta {
    ReportMeta {
        title,
        project: None,
        author: None,
        date: bridgebump::report::html::today(),
        units,
        defaults: Vec::new(),
    }
}

/// The assessment page of the joints of one profile.
pub(crate) fn page(
    m: &MeasuredProfile,
    input: &Path,
    joints: &[bridgebump::assess::JointSpec],
    p: &AssessPlan,
    cr: &Criteria,
    results: &[JointAssessment],
    u: System,
) -> Result<String> {
    Ok(bridgebump::report::assessment::page(
        m,
        joints,
        &p.template,
        cr,
        &p.options,
        results,
        &meta(format!("Bridge-end assessment: {}", input.display()), u),
    )?)
}

/// The page's file name for the profile of manifest line `line`.
pub(crate) fn page_name(input: &Path, line: u64) -> String {
    let stem = input
        .file_stem()
        .map_or("profile".into(), |s| s.to_string_lossy().to_string());
    let safe: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("{line:05}_{safe}.html")
}

/// What names a manifest row in the summary: its `name` column, else its file.
fn label(man: &Manifest, row: &manifest::Row) -> String {
    man.cell(row, "name")
        .or_else(|| man.cell(row, "file"))
        .unwrap_or("?")
        .to_string()
}

/// The summary page.
pub(crate) fn index(entries: &[SummaryEntry], u: System) -> Result<String> {
    Ok(bridgebump::report::assessment::index(
        entries,
        &meta("Bridge-end assessments".into(), u),
    )?)
}

/// `assess --manifest`: every row, in parallel, results in manifest order.
pub(crate) fn run(
    p: &AssessPlan,
    path: &Path,
    out: Output,
    resume: bool,
    threads: Option<usize>,
    u: System,
) -> Result<()> {
    use std::io::IsTerminal;
    let man = Manifest::read(path)?;
    let file_criteria = p.criteria_file.clone().merged(&p.criteria_given);
    let threads = threads.unwrap_or_else(rayon::current_num_threads).max(1);
    // The CSV: the manifest's columns, the results, the error.
    let header = man.results_header();
    // With a folder the CSV goes beside the pages.
    let csv_path = match &out {
        Output::Csv(f) => Some(f.clone()),
        Output::Dir(d) => Some(d.join("results.csv")),
        _ => None,
    };
    let dir = match &out {
        Output::Dir(d) => {
            std::fs::create_dir_all(d)
                .with_context(|| format!("--output: cannot create {}", d.display()))?;
            Some(d.clone())
        }
        _ => None,
    };
    let html = match &out {
        Output::Html(f) => Some(f.clone()),
        _ => None,
    };
    let ndir = p.options.directions.len();
    let (results, resumed) = Results::open(csv_path.as_deref(), &header, resume, ndir)?;
    if let Some(f) = &csv_path {
        bridgebump::io::set_interrupt_note(format!(
            "the finished rows are in {}; run the same command with --resume to go on",
            partial_path(f).display()
        ));
    }
    let mut failed: Vec<(u64, String)> = Vec::new();
    let mut summary: Vec<SummaryEntry> = Vec::new();
    resumed_rows(
        &man,
        &resumed,
        ndir,
        dir.as_deref(),
        &mut failed,
        &mut summary,
    );
    let todo = Manifest {
        rows: man.rows[resumed.rows_done..].to_vec(),
        ..man.clone()
    };
    let bar = if std::io::stderr().is_terminal() && !todo.rows.is_empty() {
        let b = indicatif::ProgressBar::new(todo.rows.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} bridge ends, {elapsed} elapsed, ETA {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    if let Some(mut results) = results {
        let out_err = |e: anyhow::Error| bridgebump::Error::invalid("output", e.to_string());
        let sink = std::cell::RefCell::new(&mut results);
        manifest::run(
            &todo,
            &file_criteria,
            p.default_side,
            (p.left.as_deref(), p.right.as_deref()),
            &p.template,
            &p.options,
            threads,
            |row, outcome| {
                let outcome = outcome.map_err(|e| super::flags::in_flags(&e));
                for r in man.result_rows(row, &outcome, ndir) {
                    sink.borrow_mut().write(&r).map_err(out_err)?;
                }
                match outcome {
                    Ok(results) => {
                        if dir.is_some() || html.is_some() {
                            let file = man.cell(row, "file").unwrap_or("").to_string();
                            let name = page_name(Path::new(&file), row.line);
                            let mut page = None;
                            if let Some(d) = &dir {
                                match write_page(
                                    &man,
                                    row,
                                    p,
                                    &file_criteria,
                                    &results,
                                    &d.join(&name),
                                    u,
                                ) {
                                    Ok(()) => page = Some(name),
                                    Err(e) => eprintln!(
                                        "line {}: the page was not written: {e:#}",
                                        row.line
                                    ),
                                }
                            }
                            summary.push(SummaryEntry {
                                page,
                                label: label(&man, row),
                                results: results
                                    .iter()
                                    .map(|a| SummaryLine::of(a, p.options.settlement_rate_m_yr, u))
                                    .collect(),
                                error: None,
                            });
                        }
                    }
                    Err(e) => {
                        eprintln!("line {}: {e}", row.line);
                        if dir.is_some() || html.is_some() {
                            summary.push(failed_entry(&man, row, &e));
                        }
                        failed.push((row.line, e.clone()));
                    }
                }
                Ok(())
            },
            |done| {
                // A block is done: its rows reach the file.
                let _ = sink.borrow_mut().flush();
                if let Some(b) = &bar {
                    b.set_position(done as u64);
                }
            },
        )?;
        results.finish(man.rows.len())?;
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if let Some(d) = &dir {
        let page = index(&summary, u)?;
        bridgebump::io::write_atomic(&d.join("index.html"), |w| w.write_all(page.as_bytes()))?;
    }
    if let Some(f) = &html {
        let page = index(&summary, u)?;
        bridgebump::io::write_atomic(f, |w| w.write_all(page.as_bytes()))?;
    }
    eprintln!(
        "{} bridge end(s) assessed, {} failed",
        man.rows.len() - failed.len(),
        failed.len()
    );
    if !failed.is_empty() {
        let lines: Vec<String> = failed.iter().map(|(l, _)| l.to_string()).collect();
        eprintln!("failed rows: line {}", lines.join(", "));
        let _ = std::io::stdout().flush();
        std::process::exit(1);
    }
    Ok(())
}

/// The summary entry of a row that could not be assessed.
fn failed_entry(man: &Manifest, row: &manifest::Row, e: &str) -> SummaryEntry {
    SummaryEntry {
        page: None,
        label: label(man, row),
        results: Vec::new(),
        error: Some(format!("line {}: {e}", row.line)),
    }
}

/// The failures and summary entries of the rows an earlier run finished
/// (`--resume`), read back from their CSV records (numbers are written in
/// their shortest exact form, so they read back to the same values).
fn resumed_rows(
    man: &Manifest,
    resumed: &Resumed,
    per_row: usize,
    dir: Option<&Path>,
    failed: &mut Vec<(u64, String)>,
    summary: &mut Vec<SummaryEntry>,
) {
    let base = man.header.len();
    let columns = man.result_columns();
    let col = |name: &str| match (name, man.deck_side_column()) {
        ("deck_side", Some(i)) => i,
        _ => base + columns.iter().position(|c| *c == name).unwrap_or(0),
    };
    let num =
        |r: &csv::StringRecord, name: &str| r.get(col(name)).and_then(|v| v.parse::<f64>().ok());
    for (row, recs) in man
        .rows
        .iter()
        .zip(resumed.records.chunks(per_row.max(1)))
        .take(resumed.rows_done)
    {
        let error = recs[0].get(base + columns.len()).unwrap_or("");
        if !error.is_empty() {
            failed.push((row.line, error.to_string()));
            summary.push(failed_entry(man, row, error));
            continue;
        }
        let file = man.cell(row, "file").unwrap_or("");
        let name = page_name(Path::new(file), row.line);
        let page = dir.filter(|d| d.join(&name).is_file()).map(|_| name);
        let results = recs
            .iter()
            .map(|r| SummaryLine {
                station_m: num(r, "station_m").unwrap_or(f64::NAN),
                direction: r.get(col("direction")).unwrap_or("").to_string(),
                remaining_allowable_settlement_m: num(r, "remaining_allowable_settlement_m"),
                already_fails: r.get(col("already_fails")) == Some("true"),
                governing_criterion: r
                    .get(col("governing_criterion"))
                    .and_then(bridgebump::design::Governing::from_name),
                governing_speed_m_s: num(r, "governing_speed_m_s"),
                rules_pass: r.get(col("rules_pass")) != Some("false"),
                rules_failed: r.get(col("rules_failed")).unwrap_or("").to_string(),
                verdict: r.get(col("verdict")).unwrap_or("").to_string(),
            })
            .collect();
        summary.push(SummaryEntry {
            page,
            label: label(man, row),
            results,
            error: None,
        });
    }
}

/// One bridge end's page (its profile read again: pages are written as
/// rows finish, so memory holds no profile beyond its row).
fn write_page(
    man: &Manifest,
    row: &manifest::Row,
    p: &AssessPlan,
    criteria: &bridgebump::scenario::CriteriaSettings,
    results: &[JointAssessment],
    path: &Path,
    u: System,
) -> Result<()> {
    let end = manifest::resolve(man, row, criteria, p.default_side)?;
    let (mut m, _) = MeasuredProfile::read_with(&end.file, &p.options.read)?;
    m.name_wheel_paths(p.left.as_deref(), p.right.as_deref())?;
    let o = bridgebump::assess::Options {
        track: end.track.clone().or_else(|| p.options.track.clone()),
        ..p.options.clone()
    };
    let page = bridgebump::report::assessment::page(
        &m,
        &[end.joint],
        &p.template,
        &end.criteria,
        &o,
        results,
        &meta(
            format!(
                "Bridge-end assessment: {} at {}",
                end.file.display(),
                u.station(end.joint.station_m)
            ),
            u,
        ),
    )?;
    bridgebump::io::write_atomic(path, |w| w.write_all(page.as_bytes()))?;
    Ok(())
}
