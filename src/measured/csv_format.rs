//! Measured profiles as CSV: a header, a distance column and one column per
//! track, the unit in each header after the last `_` (`station_ft,left_in,
//! right_in`, `x_m,z_m`); `,` or `;` separators, a UTF-8 byte-order mark and
//! `#` comment lines accepted; an empty or `NaN` cell is a gap.

use super::{MeasuredProfile, Track, length_unit};
use crate::error::{Error, Result};
use std::path::Path;

/// Splits `name_unit` into the name and the unit's size in metres.
fn column(path: &Path, header: &str) -> Result<(String, f64)> {
    let h = header.trim();
    let (stem, unit) = h.rsplit_once('_').ok_or_else(|| {
        Error::file(
            path,
            format!("line 1: column '{h}' has no unit (write it as NAME_UNIT, e.g. left_in)"),
        )
    })?;
    let f = length_unit(unit).ok_or_else(|| {
        Error::file(
            path,
            format!("line 1: column '{h}': unknown unit '{unit}' (m, mm, ft, in, mils, mi, km)"),
        )
    })?;
    Ok((stem.to_string(), f))
}

/// Reads a profile CSV (stations evenly spaced within 1e-6 of the interval).
pub fn read(path: &Path) -> Result<MeasuredProfile> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::file(path, e))?;
    parse(&text, path)
}

/// Parses the text of a profile CSV; `path` names it in messages.
pub fn parse(text: &str, path: &Path) -> Result<MeasuredProfile> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut metadata = Vec::new();
    let mut header: Option<(Vec<(String, f64)>, char)> = None;
    let mut stations: Vec<f64> = Vec::new();
    let mut cols: Vec<Vec<f64>> = Vec::new();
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
        let sep = if header
            .as_ref()
            .map_or(t.contains(';') && !t.contains(','), |h| h.1 == ';')
        {
            ';'
        } else {
            ','
        };
        let cells: Vec<&str> = t.split(sep).map(str::trim).collect();
        match &header {
            None => {
                let h = cells
                    .iter()
                    .map(|c| column(path, c))
                    .collect::<Result<Vec<_>>>()?;
                if h.len() < 2 {
                    return Err(Error::file(
                        path,
                        "line 1: needs a distance column and at least one track",
                    ));
                }
                cols = vec![Vec::new(); h.len() - 1];
                header = Some((h, sep));
            }
            Some((h, _)) => {
                if cells.len() != h.len() {
                    return Err(Error::file(
                        path,
                        format!(
                            "line {ln}: {} cells, the header has {}",
                            cells.len(),
                            h.len()
                        ),
                    ));
                }
                let x: f64 = cells[0].parse().map_err(|_| {
                    Error::file(
                        path,
                        format!("line {ln}: {} '{}' is not a number", h[0].0, cells[0]),
                    )
                })?;
                if !x.is_finite() {
                    return Err(Error::file(
                        path,
                        format!("line {ln}: {} is not finite", h[0].0),
                    ));
                }
                stations.push(x * h[0].1);
                for (j, cell) in cells[1..].iter().enumerate() {
                    let v = if cell.is_empty() || cell.eq_ignore_ascii_case("nan") {
                        f64::NAN
                    } else {
                        cell.parse::<f64>().map_err(|_| {
                            Error::file(
                                path,
                                format!("line {ln}: {} '{cell}' is not a number", h[j + 1].0),
                            )
                        })?
                    };
                    if v.is_infinite() {
                        return Err(Error::file(
                            path,
                            format!("line {ln}: {} is not finite", h[j + 1].0),
                        ));
                    }
                    cols[j].push(v * h[j + 1].1);
                }
            }
        }
    }
    let (h, _) = header.ok_or_else(|| Error::file(path, "is empty: expected a header and data"))?;
    if stations.len() < 2 {
        return Err(Error::file(path, "needs at least two data rows"));
    }
    let dx = stations[1] - stations[0];
    if dx.is_nan() || dx <= 0.0 {
        return Err(Error::file(path, "stations must increase"));
    }
    // Data lines, for messages: the k-th station's line.
    let data_lines: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .skip(1)
        .map(|(i, _)| i + 1)
        .collect();
    for k in 1..stations.len() {
        let d = stations[k] - stations[k - 1];
        if (d - dx).abs() > 1e-6 * dx + 1e-9 {
            return Err(Error::file(
                path,
                format!(
                    "line {}: station {} m breaks the even spacing of {dx} m (step {d} m); \
                     a measured profile needs evenly spaced samples",
                    data_lines.get(k).copied().unwrap_or(0),
                    stations[k]
                ),
            ));
        }
    }
    let start_m = stations[0];
    let span = stations[stations.len() - 1] - start_m;
    let dx_m = span / (stations.len() - 1) as f64;
    Ok(MeasuredProfile {
        start_m,
        dx_m,
        tracks: h[1..]
            .iter()
            .zip(cols)
            .map(|((name, _), z_m)| Track {
                name: name.clone(),
                z_m,
            })
            .collect(),
        title: String::new(),
        metadata,
    })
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
