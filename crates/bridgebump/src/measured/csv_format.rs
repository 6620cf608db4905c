//! Measured profiles as CSV or text: a distance column and one column per
//! track (docs/profiles.md "CSV and text files"). The header names each
//! column with its unit — `station_ft,left_in,right_in`, `Distance (m)`,
//! `Elevation [mm]` — or, for a file without a header, `--columns
//! station_m,left_mm` does. Separators: comma, semicolon (with decimal
//! commas, as European exports write), tab or spaces; a UTF-8 byte-order
//! mark and `#` comment lines accepted; an empty or `NaN` cell is a gap.
//! Stations printed rounded are accepted (see [`super::spacing`]).

use super::spacing::{MAX_SAMPLES, Stations, even_grid, last_digit_exponent};
use super::{MeasuredProfile, Provenance, ReadOptions, Track, length_unit};
use crate::error::{Error, Result};
use std::path::Path;

/// A column: its name, its unit as written, the unit's size in metres.
type Column = (String, String, f64);

/// The forms a column name takes, for messages.
const FORMS: &str = "NAME_UNIT (left_in), NAME (UNIT) or NAME [UNIT]";

/// How the cells of a line are separated.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Sep {
    Comma,
    /// `;`, numbers with a decimal comma accepted.
    Semicolon,
    Tab,
    /// Runs of spaces (and tabs).
    Space,
}

impl Sep {
    fn of(line: &str) -> Sep {
        if line.contains('\t') {
            Sep::Tab
        } else if line.contains(';') {
            Sep::Semicolon
        } else if line.contains(',') {
            Sep::Comma
        } else {
            Sep::Space
        }
    }

    fn split<'a>(self, line: &'a str, out: &mut Vec<&'a str>) {
        out.clear();
        match self {
            Sep::Comma => out.extend(line.split(',').map(str::trim)),
            Sep::Semicolon => out.extend(line.split(';').map(str::trim)),
            Sep::Tab => out.extend(line.split('\t').map(str::trim)),
            Sep::Space => out.extend(line.split_whitespace()),
        }
    }
}

/// A column's name, its unit as written and the unit's size, m.
fn column(header: &str) -> std::result::Result<Column, String> {
    let h = header.trim();
    // `Name (unit)` or `Name [unit]`.
    for (open, close) in [('(', ')'), ('[', ']')] {
        if let Some(body) = h.strip_suffix(close)
            && let Some(i) = body.rfind(open)
        {
            let (stem, unit) = (body[..i].trim(), body[i + 1..].trim());
            return with_unit(h, stem, unit);
        }
    }
    let (stem, unit) = h
        .rsplit_once('_')
        .ok_or_else(|| format!("column '{h}' has no unit; write it as {FORMS}"))?;
    with_unit(h, stem, unit)
}

/// The column `h` of name `stem` in `unit`, or what is wrong with the unit.
fn with_unit(h: &str, stem: &str, unit: &str) -> std::result::Result<Column, String> {
    let f = length_unit(unit).ok_or_else(|| {
        format!("column '{h}': unknown unit '{unit}' (m, mm, cm, km, ft, in, mils, mi)")
    })?;
    Ok((stem.to_string(), unit.to_string(), f))
}

/// Merges `(unit)` and `[unit]` cells into the name before them (a
/// space-separated header `Distance (m) Elevation (mm)`).
fn merge_units(cells: &[&str]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for c in cells {
        let unit_only =
            (c.starts_with('(') && c.ends_with(')')) || (c.starts_with('[') && c.ends_with(']'));
        match out.last_mut() {
            Some(last) if unit_only => {
                last.push(' ');
                last.push_str(c);
            }
            _ => out.push((*c).to_string()),
        }
    }
    out
}

/// Parses a number as the file writes it (a decimal comma where the
/// separator is not a comma).
fn number(cell: &str, sep: Sep) -> Option<f64> {
    match cell.parse::<f64>() {
        Ok(v) => Some(v),
        Err(_) if sep != Sep::Comma && cell.contains(',') => {
            cell.replacen(',', ".", 1).parse::<f64>().ok()
        }
        Err(_) => None,
    }
}

/// Reads a profile CSV or text file.
pub fn read(path: &Path) -> Result<MeasuredProfile> {
    Ok(read_with(path, &ReadOptions::default())?.0)
}

/// Reads a profile CSV or text file with [`ReadOptions`], and what reading
/// did to its samples.
pub fn read_with(path: &Path, opts: &ReadOptions) -> Result<(MeasuredProfile, Provenance)> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::file(path, e))?;
    parse_with(&text, path, opts)
}

/// Parses the text of a profile CSV; `path` names it in messages.
pub fn parse(text: &str, path: &Path) -> Result<MeasuredProfile> {
    Ok(parse_with(text, path, &ReadOptions::default())?.0)
}

/// The columns: from `--columns`, or from the header line `t` (line `ln`).
fn header_columns(
    path: &Path,
    t: &str,
    ln: usize,
    sep: Sep,
    opts: &ReadOptions,
) -> Result<(Vec<Column>, bool)> {
    let mut cells = Vec::new();
    sep.split(t, &mut cells);
    let numeric = cells.iter().all(|c| number(c, sep).is_some());
    let (names, is_header): (Vec<String>, bool) = match &opts.columns {
        Some(cols) => (cols.clone(), !numeric),
        None if numeric => {
            return Err(Error::file(
                path,
                format!(
                    "line {ln}: no header (the line holds numbers); name the columns with \
                     `columns` station_m,left_mm[,right_mm…] or add a header line such as \
                     station_m,left_mm"
                ),
            ));
        }
        None if sep == Sep::Space => (merge_units(&cells), true),
        None => (cells.iter().map(|c| c.to_string()).collect(), true),
    };
    let what = if opts.columns.is_some() {
        "`columns`".to_string()
    } else {
        format!("line {ln}")
    };
    let cols = names
        .iter()
        .map(|c| column(c).map_err(|m| Error::file(path, format!("{what}: {m}"))))
        .collect::<Result<Vec<_>>>()?;
    if cols.len() < 2 {
        return Err(Error::file(
            path,
            format!(
                "{what}: needs a distance column and at least one track (e.g. station_m,left_mm)"
            ),
        ));
    }
    Ok((cols, is_header))
}

/// Parses the text of a profile file with [`ReadOptions`].
pub fn parse_with(
    text: &str,
    path: &Path,
    opts: &ReadOptions,
) -> Result<(MeasuredProfile, Provenance)> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut metadata = Vec::new();
    let mut header: Option<(Vec<Column>, Sep)> = None;
    let mut st = Stations {
        values: Vec::new(),
        last_digit: Vec::new(),
        lines: Vec::new(),
        unit: String::new(),
        unit_m: 1.0,
    };
    let mut cols: Vec<Vec<f64>> = Vec::new();
    let mut cells: Vec<&str> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let ln = i + 1;
        let t = line.trim();
        if t.is_empty() {
            continue;
        }
        if let Some(c) = t.strip_prefix('#') {
            metadata.push(("comment".to_string(), c.trim().to_string()));
            continue;
        }
        if header.is_none() {
            let sep = Sep::of(t);
            let (h, is_header) = header_columns(path, t, ln, sep, opts)?;
            cols = vec![Vec::new(); h.len() - 1];
            st.unit = h[0].1.clone();
            st.unit_m = h[0].2;
            header = Some((h, sep));
            if is_header {
                continue;
            }
        }
        let (h, sep) = header.as_ref().expect("set above");
        let sep = *sep;
        sep.split(t, &mut cells);
        if cells.len() != h.len() {
            let names = h
                .iter()
                .map(|c| c.0.as_str())
                .collect::<Vec<_>>()
                .join(", ");
            return Err(Error::file(
                path,
                if opts.columns.is_some() {
                    format!(
                        "line {ln}: {} cells, but `columns` names {} ({names})",
                        cells.len(),
                        h.len()
                    )
                } else {
                    format!(
                        "line {ln}: {} cells, the header has {} ({names}); check the separator",
                        cells.len(),
                        h.len()
                    )
                },
            ));
        }
        if st.values.len() >= MAX_SAMPLES {
            return Err(Error::file(
                path,
                format!("line {ln}: more than {MAX_SAMPLES} samples; split the file"),
            ));
        }
        let x = number(cells[0], sep).ok_or_else(|| {
            Error::file(
                path,
                format!("line {ln}: {} '{}' is not a number", h[0].0, cells[0]),
            )
        })?;
        if !(x * h[0].2).is_finite() {
            return Err(Error::file(
                path,
                format!("line {ln}: {} '{}' is not finite", h[0].0, cells[0]),
            ));
        }
        st.values.push(x);
        st.last_digit.push(last_digit_exponent(cells[0]));
        st.lines.push(ln as u32);
        for (j, cell) in cells[1..].iter().enumerate() {
            let v = if cell.is_empty() || cell.eq_ignore_ascii_case("nan") {
                f64::NAN
            } else {
                number(cell, sep).ok_or_else(|| {
                    Error::file(
                        path,
                        format!("line {ln}: {} '{cell}' is not a number", h[j + 1].0),
                    )
                })? * h[j + 1].2
            };
            if v.is_infinite() {
                return Err(Error::file(
                    path,
                    format!(
                        "line {ln}: {} '{cell}' is not finite (or overflows in metres)",
                        h[j + 1].0
                    ),
                ));
            }
            cols[j].push(v);
        }
    }
    let (h, _) = header.ok_or_else(|| {
        Error::file(
            path,
            "is empty: expected a header (station_m,left_mm) and data rows",
        )
    })?;
    let tracks: Vec<Track> = h[1..]
        .iter()
        .zip(cols)
        .map(|((name, _, _), z_m)| Track {
            name: name.clone(),
            z_m,
        })
        .collect();
    let (start_m, dx_m, tracks, provenance) = even_grid(path, &st, tracks, opts.resample_m)?;
    Ok((
        MeasuredProfile {
            start_m,
            dx_m,
            tracks,
            title: String::new(),
            metadata,
        },
        provenance,
    ))
}

/// Writes a profile CSV in metres (`station_m,NAME_m,…`), atomically.
pub fn write(p: &MeasuredProfile, path: &Path) -> Result<()> {
    p.validate("profile")?;
    crate::io::write_atomic(path, |w| {
        for (k, v) in &p.metadata {
            if k == "comment" {
                writeln!(w, "# {v}")?;
            }
        }
        let mut head = vec!["station_m".to_string()];
        head.extend(p.tracks.iter().map(|t| format!("{}_m", t.name)));
        writeln!(w, "{}", head.join(","))?;
        for i in 0..p.len() {
            let mut row = vec![format!("{}", p.start_m + i as f64 * p.dx_m)];
            for t in &p.tracks {
                let v = t.z_m[i];
                row.push(if v.is_nan() {
                    String::new()
                } else {
                    format!("{v}")
                });
            }
            writeln!(w, "{}", row.join(","))?;
        }
        Ok(())
    })
}
