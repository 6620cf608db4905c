//! `bridgebump paper`: the paper's numbers, figures and report.

use anyhow::{Context, Result};
use bridgebump::design::{Criteria, SearchOptions};
use bridgebump::scenario::Scenario;
use clap::Args;
use std::path::PathBuf;

#[derive(Args)]
pub(crate) struct PaperCmd {
    /// Output folder (created if missing)
    #[arg(
        long = "output",
        alias = "out",
        value_name = "DIR",
        default_value = "paper-output"
    )]
    pub(crate) out: PathBuf,
}

pub(crate) fn cmd_paper(c: PaperCmd) -> Result<()> {
    use bridgebump::paper;
    use bridgebump::report::figures::{acceleration_chart, record_run, tire_force_chart};
    use bridgebump::report::plot::write_chart;
    std::fs::create_dir_all(&c.out)
        .with_context(|| format!("--output: cannot create {}", c.out.display()))?;
    let rows = paper::reproduce()?;
    let discussion = paper::discussion(&rows);
    outln!(
        "{:<8} {:<34} {:<22} {:>9} {:>10} {:>8}  {:>10} {:>9} {:>10} {:>9} {:>9}",
        "table",
        "case",
        "quantity",
        "paper",
        "ours",
        "diff",
        "unilateral",
        "Wd",
        "unweighted",
        "neglect",
        "series"
    );
    for r in &rows {
        let alt = |n: &str| {
            r.alternatives
                .get(n)
                .map_or("—".to_string(), |v| format!("{v:.4}"))
        };
        outln!(
            "{:<8} {:<34} {:<22} {:>9.4} {:>10.4} {:>7.1}%  {:>10} {:>9} {:>10} {:>9} {:>9}",
            r.table,
            r.case,
            format!("{} ({})", r.quantity, r.unit),
            r.paper,
            r.ours,
            100.0 * r.relative_difference,
            alt("unilateral"),
            alt("Wd"),
            alt("unweighted"),
            alt("neglect_impulse"),
            alt("series")
        );
    }
    outln!("\n{discussion}");
    let json = serde_json::json!({
        "definitions": "ours: the definitions of docs/model.md (Wk weighting, linear running RMS with tau = 1 s, step impulse included, switched compliance, the paper's linear tire); alternatives: unilateral tire contact (wheels that leave the road), Wd, unweighted, the paper's step assumption (neglect_impulse), the paper's new tires throughout (series)",
        "rows": rows,
        "discussion": discussion,
    });
    let json_path = c.out.join("paper.json");
    bridgebump::io::write_atomic(&json_path, |w| {
        w.write_all(serde_json::to_string_pretty(&json)?.as_bytes())
    })?;
    let mut written = vec![json_path.display().to_string()];
    let mut page_figures: Vec<(String, String)> = Vec::new();
    // Figures like the paper's Figs. 4–7, for the five-dof and three-dof models.
    for (vehicle, tag) in [("five-dof", "five_dof"), ("three-dof", "three_dof")] {
        for (sc, slope, figs) in [
            (
                paper::case_one_step(),
                "without relative slope",
                ("fig4", "fig5"),
            ),
            (
                paper::case_two_slab(),
                "with relative slope",
                ("fig6", "fig7"),
            ),
        ] {
            let case = Scenario {
                vehicle: Some(vehicle.into()),
                ..sc
            }
            .resolve()?;
            let rec = record_run(&case)?;
            for (name, chart) in [
                (
                    figs.0,
                    acceleration_chart(&rec, &format!("Rider acceleration {slope} ({vehicle})")),
                ),
                (
                    figs.1,
                    tire_force_chart(
                        &rec,
                        &format!("Tire forces {slope} ({vehicle})"),
                        bridgebump::units::System::Si,
                    ),
                ),
            ] {
                for ext in ["svg", "png"] {
                    let p = c.out.join(format!("{name}_{tag}.{ext}"));
                    write_chart(&p, &chart)?;
                    written.push(p.display().to_string());
                }
                page_figures.push((
                    format!("{} ({name} of the paper)", chart.title),
                    bridgebump::report::plot::svg_string(&chart, (900, 560))?,
                ));
            }
        }
    }
    // The report of the worked example (Case I), with its allowable step.
    let case = paper::case_one_step().resolve()?;
    let rec = record_run(&case)?;
    let cr = Criteria::default();
    let mut ev = case.evaluator(true)?;
    let a = bridgebump::design::allowable(&case, &cr, &mut ev, SearchOptions::default())?;
    let at_allowable = match bridgebump::design::allowable::allowable_case(&case, &a) {
        Some(ca) => Some(record_run(&ca)?),
        None => None,
    };
    let meta = bridgebump::report::html::ReportMeta {
        title: "The paper's worked example, Case I (10 mm step, k = 6e6 N/m)".into(),
        project: Some("reproduction of the reference paper".into()),
        author: None,
        date: bridgebump::report::html::today(),
        units: Default::default(),
        defaults: Vec::new(),
    };
    let html = bridgebump::report::html::render(
        &rec,
        at_allowable.as_ref().unwrap_or(&rec),
        &bridgebump::modes::of_multibody(&case.multibody())?,
        Some((&cr, &a)),
        "",
        &meta,
    )?;
    let case_page = c.out.join("case_one.html");
    bridgebump::io::write_atomic(&case_page, |w| w.write_all(html.as_bytes()))?;
    written.push(case_page.display().to_string());
    // The paper's page: findings, every printed number, Figs. 4–7.
    let page = bridgebump::report::html::paper_report(
        &rows,
        &discussion,
        &page_figures,
        "case_one.html",
        &bridgebump::report::html::ReportMeta {
            title: "The reference paper, recomputed".into(),
            project: None,
            author: None,
            date: bridgebump::report::html::today(),
            units: Default::default(),
            defaults: Vec::new(),
        },
    );
    let report = c.out.join("report.html");
    bridgebump::io::write_atomic(&report, |w| w.write_all(page.as_bytes()))?;
    written.push(report.display().to_string());
    outln!("written to {}: {} files", c.out.display(), written.len());
    Ok(())
}
