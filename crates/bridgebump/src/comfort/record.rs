//! Reading a measured acceleration record (CSV) for `bridgebump comfort`.

use crate::error::{Error, Result};
use std::path::Path;

/// A uniformly sampled acceleration record.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Sampling interval, s.
    pub dt_s: f64,
    /// The chosen column's samples, m/s².
    pub samples: Vec<f64>,
    /// The chosen column's name.
    pub column: String,
}

/// Reads `path`: a header row, then numbers. Time comes from a `time_s`
/// column (uniform within 1e-6 relative, increasing) or from `fs_hz`;
/// `column` picks the acceleration (default: the first non-time column).
/// Errors name the line.
/// The factor to m/s² of a column by its unit suffix: `_m_s2` 1, `_g`
/// standard gravity; `Err` with the unit for a column that is not an
/// acceleration (`_m`, `_m_s`, `_n`, `_rad`, …); 1 for a name without a unit.
fn acceleration_factor(name: &str) -> std::result::Result<f64, &'static str> {
    let n = name.to_ascii_lowercase();
    if n.ends_with("_m_s2") || n.ends_with("_rad_s2") {
        return if n.ends_with("_rad_s2") {
            Err("rad/s²")
        } else {
            Ok(1.0)
        };
    }
    if n.ends_with("_g") {
        return Ok(crate::units::STANDARD_GRAVITY_M_S2);
    }
    for (suffix, unit) in [
        ("_m_s", "m/s"),
        ("_rad_s", "rad/s"),
        ("_m", "m"),
        ("_rad", "rad"),
        ("_n", "N"),
        ("_s", "s"),
        ("_m_s1_75", "m/s^1.75"),
    ] {
        if n.ends_with(suffix) {
            return Err(unit);
        }
    }
    Ok(1.0)
}

/// Reads an acceleration record CSV: a header, an optional `time_s` column,
/// one column per signal. Without `column` the rider acceleration of a
/// `bridgebump run --output` file (`rider_acc_m_s2`) is taken, else the
/// first acceleration column. Units by suffix: `_m_s2`, or `_g` (×9.80665).
pub fn read_record(path: &Path, column: Option<&str>, fs_hz: Option<f64>) -> Result<Record> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::file(path, e))?;
    parse_record(&text, path, column, fs_hz)
}

/// Parses the text of an acceleration record CSV (see [`read_record`]);
/// `path` names the file in messages.
pub fn parse_record(
    text: &str,
    path: &Path,
    column: Option<&str>,
    fs_hz: Option<f64>,
) -> Result<Record> {
    // Spreadsheets often save UTF-8 with a byte-order mark.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines
        .next()
        .ok_or_else(|| Error::file(path, "is empty: expected a header row and data"))?;
    let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
    let time_col = names.iter().position(|n| n == "time_s");
    let col = match column {
        Some(c) => names.iter().position(|n| n == c).ok_or_else(|| {
            Error::invalid(
                "column",
                format!(
                    "no column '{c}' in {}; columns: {}",
                    path.display(),
                    names.join(", ")
                ),
            )
        })?,
        None => names
            .iter()
            .position(|n| n == "rider_acc_m_s2")
            .or_else(|| {
                (0..names.len())
                    .find(|&i| Some(i) != time_col && acceleration_factor(&names[i]).is_ok())
            })
            .ok_or_else(|| Error::file(path, "line 1: no acceleration column besides time_s"))?,
    };
    let factor = acceleration_factor(&names[col]).map_err(|unit| {
        Error::invalid(
            "column",
            format!(
                "'{}' is in {unit}, not an acceleration; give a column in m/s² (`_m_s2`) or g (`_g`)",
                names[col]
            ),
        )
    })?;
    if time_col.is_none() && fs_hz.is_none() {
        return Err(Error::invalid(
            "fs",
            format!("{} has no time_s column: give `fs` HZ", path.display()),
        ));
    }
    let mut times = Vec::new();
    let mut samples = Vec::new();
    for (i, line) in lines {
        let ln = i + 1;
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            return Err(Error::file(
                path,
                format!(
                    "line {ln}: {} cells, the header has {}",
                    cells.len(),
                    names.len()
                ),
            ));
        }
        let num = |j: usize| -> Result<f64> {
            let v: f64 = cells[j].parse().map_err(|_| {
                Error::file(
                    path,
                    format!("line {ln}: {} '{}' is not a number", names[j], cells[j]),
                )
            })?;
            if !v.is_finite() {
                return Err(Error::file(
                    path,
                    format!("line {ln}: {} is not finite", names[j]),
                ));
            }
            Ok(v)
        };
        samples.push(num(col)? * factor);
        if let Some(tc) = time_col {
            let t = num(tc)?;
            if let Some(&prev) = times.last()
                && t <= prev
            {
                return Err(Error::file(
                    path,
                    format!("line {ln}: time_s {t} does not increase (previous {prev})"),
                ));
            }
            if times.len() >= 2 {
                let dt0 = times[1] - times[0];
                let dt = t - times[times.len() - 1];
                if (dt - dt0).abs() > 1e-6 * dt0.max(1e-12) + 1e-9 {
                    return Err(Error::file(
                        path,
                        format!(
                            "line {ln}: irregular time step {dt} s (the record starts with {dt0} s); resample to a uniform rate"
                        ),
                    ));
                }
            }
            times.push(t);
        }
    }
    if samples.len() < 2 {
        return Err(Error::file(path, "needs at least two data rows"));
    }
    let dt_s = match (time_col, fs_hz) {
        (Some(_), _) => (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64,
        (None, Some(fs)) => 1.0 / crate::error::positive("fs", fs)?,
        (None, None) => unreachable!(),
    };
    Ok(Record {
        dt_s,
        samples,
        column: names[col].clone(),
    })
}
