//! Many bridge ends at once (docs/model.md §8.5): a manifest CSV with one
//! row a bridge end — `file,joint_m` and optional `track`, `bridge` and
//! criteria columns — assessed in parallel, results delivered in manifest
//! order, a bad row reported with its line while the others run.

use super::{JointAssessment, JointSpec, Options, Side};
use crate::design::Criteria;
use crate::error::{Error, Result};
use crate::scenario::{Case, CriteriaSettings};
use std::path::{Path, PathBuf};

/// The criteria columns a manifest row may carry (each overrides the
/// command's value for that row).
pub const CRITERIA_COLUMNS: [&str; 5] = [
    "mtvv_limit_m_s2",
    "mtvv_limit_curve",
    "max_tire_force_n",
    "max_dynamic_load_factor",
    "no_lift_off",
];

/// The result columns of a joint and direction that a manifest's results
/// add after its own columns (SI, names with units), before `error`; a
/// manifest may not have them itself.
pub const RESULT_COLUMNS: [&str; 27] = [
    "station_m",
    "deck_side",
    "direction",
    "track_driven",
    "step_m",
    "slab_settlement_m",
    "slab_length_m",
    "residual_class",
    "peak_continuous_iri_m_km",
    "peak_at_m",
    "localized_roughness_areas",
    "straightedge_max_m",
    "moving_average_deviation_max_m",
    "max_mtvv_m_s2",
    "peak_tire_force_n",
    "lift_off",
    "remaining_allowable_settlement_m",
    "already_fails",
    "method",
    "governing_criterion",
    "governing_speed_m_s",
    "governing_vehicle",
    "years_to_limit",
    "ride_meets_criteria",
    "rules_pass",
    "rules_failed",
    "verdict",
];

/// The columns of a row that set its settings, besides [`CRITERIA_COLUMNS`].
const SETTING_COLUMNS: [&str; 7] = [
    "file",
    "joint_m",
    "track",
    "bridge",
    "deck_side",
    "rules",
    "rule_limit",
];

/// A row's error in the manifest's words: a key that one of the row's
/// columns (of `header`) sets, with or without its unit (`joint` and
/// `joint_m`, `mtvv_limit` and `mtvv_limit_m_s2`), named as that column
/// (`column joint_m`); every other key is left for the front end to name
/// (`bridgebump::error::in_words`).
pub fn in_column_words(message: &str, header: &[String]) -> String {
    use crate::error::without_unit;
    crate::error::in_words(message, |key| {
        SETTING_COLUMNS
            .iter()
            .chain(&CRITERIA_COLUMNS)
            .find(|c| without_unit(c) == without_unit(key) && header.iter().any(|h| h == *c))
            .map_or(format!("`{key}`"), |c| format!("column {c}"))
    })
}

/// One row of a manifest, as read.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Line in the manifest file (1-based; the header is line 1).
    pub line: u64,
    /// Every cell, in the header's order.
    pub cells: Vec<String>,
}

/// A manifest: its header, rows and folder (relative files are relative to it).
#[derive(Debug, Clone, PartialEq)]
pub struct Manifest {
    /// Column names.
    pub header: Vec<String>,
    /// The rows.
    pub rows: Vec<Row>,
    /// The manifest's folder.
    pub folder: PathBuf,
}

impl Manifest {
    /// Reads a manifest; it needs the columns `file` and `joint_m`. Rows are
    /// only split into cells here (a bad value fails its row, not the read).
    pub fn read(path: &Path) -> Result<Manifest> {
        let mut rd = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .flexible(true)
            .comment(Some(b'#'))
            .from_path(path)
            .map_err(|e| Error::file(path, e))?;
        let header: Vec<String> = rd
            .headers()
            .map_err(|e| Error::file(path, e))?
            .iter()
            .map(|h| h.trim_start_matches('\u{feff}').to_string())
            .collect();
        let mut rows = Vec::new();
        for rec in rd.records() {
            let rec = rec.map_err(|e| Error::file(path, e))?;
            let line = rec.position().map_or(0, |p| p.line());
            rows.push(Row {
                line,
                cells: rec.iter().map(str::to_string).collect(),
            });
        }
        let folder = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        Manifest::from_rows(header, rows, folder).map_err(|e| match e {
            Error::Invalid { message, .. } => Error::file(path, message),
            other => other,
        })
    }

    /// A manifest from its header and rows already split into cells (the
    /// Python package's DataFrames and partitions); relative files are
    /// relative to `folder`. Checks the header as [`Manifest::read`] does.
    pub fn from_rows(header: Vec<String>, rows: Vec<Row>, folder: &Path) -> Result<Manifest> {
        for (i, h) in header.iter().enumerate() {
            if header[..i].contains(h) {
                return Err(Error::invalid(
                    "manifest",
                    format!("line 1: column '{h}' appears twice; give each column once"),
                ));
            }
            // `deck_side` is also an input (the side of the deck, as
            // `bridge`): the results write the resolved side into it.
            if (RESULT_COLUMNS.contains(&h.as_str()) && h != "deck_side") || h == "error" {
                return Err(Error::invalid(
                    "manifest",
                    format!(
                        "line 1: column '{h}' is one that the results add; rename it (e.g. {h}_input)"
                    ),
                ));
            }
        }
        if header.iter().any(|h| h == "bridge") && header.iter().any(|h| h == "deck_side") {
            return Err(Error::invalid(
                "manifest",
                "line 1: columns 'bridge' and 'deck_side' both give the side of the deck; keep one",
            ));
        }
        for need in ["file", "joint_m"] {
            if !header.iter().any(|h| h == need) {
                return Err(Error::invalid(
                    "manifest",
                    format!(
                        "line 1: no '{need}' column (the header needs file,joint_m; it has {})",
                        header.join(",")
                    ),
                ));
            }
        }
        Ok(Manifest {
            header,
            rows,
            folder: folder.to_path_buf(),
        })
    }

    /// The manifest's own `deck_side` column, when it has one: the results
    /// write the resolved side there instead of adding the column again.
    pub fn deck_side_column(&self) -> Option<usize> {
        self.header.iter().position(|h| h == "deck_side")
    }

    /// The result columns this manifest's results add: [`RESULT_COLUMNS`],
    /// but `deck_side` when the manifest has it ([`Manifest::deck_side_column`]).
    pub fn result_columns(&self) -> Vec<&'static str> {
        let merged = self.deck_side_column().is_some();
        RESULT_COLUMNS
            .iter()
            .copied()
            .filter(|c| !(merged && *c == "deck_side"))
            .collect()
    }

    /// The header of the results: the manifest's columns, then
    /// [`Manifest::result_columns`], then `error`.
    pub fn results_header(&self) -> Vec<String> {
        let mut header = self.header.clone();
        header.extend(self.result_columns().iter().map(|s| s.to_string()));
        header.push("error".into());
        header
    }

    /// The result rows of one manifest row: a row a joint and direction
    /// (its cells, [`result_cells`], an empty error) or, for an error,
    /// `directions` rows with empty results and the message.
    pub fn result_rows(
        &self,
        row: &Row,
        outcome: &std::result::Result<Vec<JointAssessment>, String>,
        directions: usize,
    ) -> Vec<Vec<String>> {
        let mut cells = row.cells.clone();
        cells.resize(self.header.len(), String::new());
        let side = self.deck_side_column();
        let at_side = RESULT_COLUMNS.iter().position(|c| *c == "deck_side");
        match outcome {
            Ok(results) => results
                .iter()
                .map(|a| {
                    let mut r = cells.clone();
                    let mut res = result_cells(a);
                    if let (Some(i), Some(k)) = (side, at_side) {
                        r[i] = res.remove(k);
                    }
                    r.extend(res);
                    r.push(String::new());
                    r
                })
                .collect(),
            Err(e) => (0..directions)
                .map(|_| {
                    let mut r = cells.clone();
                    r.extend(std::iter::repeat_n(
                        String::new(),
                        self.result_columns().len(),
                    ));
                    r.push(e.clone());
                    r
                })
                .collect(),
        }
    }

    /// The cell of `row` in column `name`, if present and not empty.
    pub fn cell<'a>(&self, row: &'a Row, name: &str) -> Option<&'a str> {
        let i = self.header.iter().position(|h| h == name)?;
        row.cells
            .get(i)
            .map(String::as_str)
            .filter(|s| !s.is_empty())
    }
}

/// A row's bridge end, resolved: its profile's path, joint, track and criteria.
#[derive(Debug, Clone, PartialEq)]
pub struct End {
    /// The profile file.
    pub file: PathBuf,
    /// The joint.
    pub joint: JointSpec,
    /// The track (`None`: the default).
    pub track: Option<String>,
    /// The row's criteria over the command's.
    pub criteria: Criteria,
    /// The row's agency rules (`rules` and `rule_limit` columns; `None`:
    /// the command's).
    pub rules: Option<Vec<(super::rules::Rule, f64)>>,
}

/// Resolves `row` of `m`: `criteria` are the command's settings, `side` the
/// default side of the deck. Errors say which column is wrong.
pub fn resolve(m: &Manifest, row: &Row, criteria: &CriteriaSettings, side: Side) -> Result<End> {
    if row.cells.len() != m.header.len() {
        return Err(Error::invalid(
            "manifest",
            format!(
                "{} cells, the header has {}",
                row.cells.len(),
                m.header.len()
            ),
        ));
    }
    let file = m
        .cell(row, "file")
        .ok_or_else(|| Error::invalid("file", "is empty"))?;
    let joint = m
        .cell(row, "joint_m")
        .ok_or_else(|| Error::invalid("joint_m", "is empty"))?;
    let station_m = crate::units::parse_station("joint_m", joint)?;
    // `deck_side` is the results' name for it; `bridge` is kept.
    let bridge = match (m.cell(row, "bridge"), m.cell(row, "deck_side")) {
        (Some(s), _) => Side::parse("bridge", s)?,
        (None, Some(s)) => Side::parse("deck_side", s)?,
        (None, None) => side,
    };
    let num = |name: &str| -> Result<Option<f64>> {
        m.cell(row, name)
            .map(|s| {
                s.parse::<f64>()
                    .map_err(|_| Error::invalid(name, format!("'{s}' is not a number")))
            })
            .transpose()
    };
    let flag = |name: &str| -> Result<Option<bool>> {
        m.cell(row, name)
            .map(|s| match s.to_ascii_lowercase().as_str() {
                "true" | "yes" | "1" => Ok(true),
                "false" | "no" | "0" => Ok(false),
                _ => Err(Error::invalid(name, format!("'{s}': write true or false"))),
            })
            .transpose()
    };
    let over = CriteriaSettings {
        mtvv_limit_m_s2: num("mtvv_limit_m_s2")?,
        mtvv_limit_curve: m.cell(row, "mtvv_limit_curve").map(str::to_string),
        max_tire_force_n: num("max_tire_force_n")?,
        max_dynamic_load_factor: num("max_dynamic_load_factor")?,
        no_lift_off: flag("no_lift_off")?,
    };
    let mut base = criteria.clone();
    // A row's MTVV limit of either kind replaces the command's.
    if over.mtvv_limit_m_s2.is_some() || over.mtvv_limit_curve.is_some() {
        base.mtvv_limit_m_s2 = None;
        base.mtvv_limit_curve = None;
    }
    let criteria = Criteria::from_settings(&base.merged(&over))?;
    let rules = match (m.cell(row, "rules"), m.cell(row, "rule_limit")) {
        (None, None) => None,
        (r, l) => {
            let mut rules = super::rules::parse_rules("rules", r.unwrap_or("all"))?;
            if let Some(l) = l {
                super::rules::apply_limits("rule_limit", l, &mut rules)?;
            }
            Some(rules)
        }
    };
    let p = Path::new(file);
    Ok(End {
        file: if p.is_absolute() {
            p.to_path_buf()
        } else {
            m.folder.join(p)
        },
        joint: JointSpec { station_m, bridge },
        track: m.cell(row, "track").map(str::to_string),
        criteria,
        rules,
    })
}

/// Assesses one resolved bridge end (its profile read here, so memory
/// holds only the rows in progress).
pub fn assess_end(
    end: &End,
    wheel_paths: (Option<&str>, Option<&str>),
    case: &Case,
    o: &Options,
) -> Result<Vec<JointAssessment>> {
    let (mut m, _) = crate::measured::MeasuredProfile::read_with(&end.file, &o.read)?;
    m.name_wheel_paths(wheel_paths.0, wheel_paths.1)?;
    let o = Options {
        track: end.track.clone().or_else(|| o.track.clone()),
        rules: end.rules.clone().unwrap_or_else(|| o.rules.clone()),
        ..o.clone()
    };
    super::assess(&m, &[end.joint], case, &end.criteria, &o)
}

/// Runs every row of `m` on `threads` workers (blocks of rows in parallel,
/// delivered in manifest order to `deliver` with the row's outcome; an
/// error is the row's, the others go on). `done` is called with the count
/// of rows finished.
#[allow(clippy::too_many_arguments)]
pub fn run(
    m: &Manifest,
    criteria: &CriteriaSettings,
    side: Side,
    wheel_paths: (Option<&str>, Option<&str>),
    case: &Case,
    o: &Options,
    threads: usize,
    mut deliver: impl FnMut(&Row, std::result::Result<Vec<JointAssessment>, String>) -> Result<()>,
    mut done: impl FnMut(usize),
) -> Result<()> {
    use rayon::prelude::*;
    let pool = crate::parallel::pool(Some(threads))?;
    let block = 16 * threads.max(1);
    let mut finished = 0;
    for rows in m.rows.chunks(block) {
        let outcomes: Vec<std::result::Result<Vec<JointAssessment>, String>> = pool.install(|| {
            rows.par_iter()
                .map(|row| {
                    resolve(m, row, criteria, side)
                        .and_then(|end| assess_end(&end, wheel_paths, case, o))
                        .map_err(|e| in_column_words(&e.to_string(), &m.header))
                })
                .collect()
        });
        for (row, out) in rows.iter().zip(outcomes) {
            deliver(row, out)?;
        }
        finished += rows.len();
        done(finished);
    }
    Ok(())
}

/// The cells of [`RESULT_COLUMNS`] for one joint and direction (numbers
/// in their shortest exact form, SI).
pub fn result_cells(a: &JointAssessment) -> Vec<String> {
    let o = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x}"));
    let e = &a.equivalent;
    let ix = &a.indices;
    let max = |f: &dyn Fn(&super::Response) -> f64| {
        a.response.iter().map(f).fold(f64::NEG_INFINITY, f64::max)
    };
    vec![
        format!("{}", a.station_m),
        a.bridge.name().into(),
        a.direction.to_string(),
        ix.track.clone(),
        format!("{}", e.step_m),
        format!("{}", e.slab_settlement_m),
        format!("{}", e.slab_length_m),
        e.residual_class.clone(),
        o(ix.peak_continuous_iri_m_km),
        o(ix.peak_at_m),
        if ix.alr_threshold_m_km.is_some() {
            ix.localized_roughness.len().to_string()
        } else {
            String::new()
        },
        format!("{}", ix.straightedge_max_m),
        format!("{}", ix.moving_average_deviation_max_m),
        format!("{}", max(&|r| r.mtvv_m_s2)),
        format!("{}", max(&|r| r.max_tire_force_n)),
        a.response.iter().any(|r| r.lift_off).to_string(),
        o(a.remaining_allowable_settlement_m),
        a.already_fails.to_string(),
        a.method.to_string(),
        a.governing_criterion
            .map_or(String::new(), |g| g.name().to_string()),
        o(a.governing_speed_m_s),
        a.governing_vehicle.clone().unwrap_or_default(),
        o(a.years_to_limit),
        a.ride_meets_criteria.to_string(),
        a.rules_pass.to_string(),
        a.rules_failed(),
        a.verdict.clone(),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rows_keys_are_named_as_its_columns() {
        let header: Vec<String> = ["file", "joint_m", "mtvv_limit_m_s2"]
            .map(String::from)
            .to_vec();
        let words = |m: &str| in_column_words(m, &header);
        assert_eq!(words("`file`: is empty"), "column file: is empty");
        // With or without the unit: the assess key and the scenario key.
        assert_eq!(words("`joint`: bad"), "column joint_m: bad");
        assert_eq!(words("`mtvv_limit`: bad"), "column mtvv_limit_m_s2: bad");
        // A setting no column of this manifest sets is left to the front end.
        assert_eq!(words("`track`: no track 'x'"), "`track`: no track 'x'");
        assert_eq!(words("narrow `window`"), "narrow `window`");
    }
}
