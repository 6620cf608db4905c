//! Measured longitudinal profiles (a room beside [`crate::profile`]):
//! evenly spaced samples of one or more tracks (wheel paths), read from and
//! written to CSV and ERD files (UMTRI's Engineering Research Division
//! format that inertial profilers and ProVAL exchange). Distances and
//! heights are metres inside the library whatever the file's units.

pub mod csv_format;
pub mod erd;

use crate::error::{Error, Result};

/// The road a vehicle drives on a measured profile: `track` (a name,
/// `left`, `right` or `mean` of the two; default the mean of left and
/// right when both exist, else the first track) between stations `from_m`
/// and `to_m`, with x = station − `joint_m`; the pavement (a compliant
/// roadway) at x ≥ 0. Returns the track's name and the profile. Missing
/// samples in the stretch are refused with their station.
pub fn drive_profile(
    m: &MeasuredProfile,
    track: Option<&str>,
    joint_m: f64,
    from_m: Option<f64>,
    to_m: Option<f64>,
) -> Result<(String, crate::profile::Profile)> {
    m.validate("--profile")?;
    let (name, z) = track_heights(m, track)?;
    let last = m.start_m + m.length_m();
    let from = from_m.unwrap_or(m.start_m);
    let to = to_m.unwrap_or(last);
    if from < m.start_m - 1e-9 || to > last + 1e-9 || to <= from {
        return Err(Error::invalid(
            if to <= from { "--to" } else { "--from" },
            format!(
                "the stretch {from} m to {to} m is not inside the profile's {} m to {last} m",
                m.start_m
            ),
        ));
    }
    let a = ((from - m.start_m) / m.dx_m - 1e-9).ceil().max(0.0) as usize;
    let b = (((to - m.start_m) / m.dx_m + 1e-9).floor() as usize).min(m.len() - 1);
    let mut pts = Vec::with_capacity(b + 1 - a);
    for (k, &zk) in z.iter().enumerate().take(b + 1).skip(a) {
        let station = m.start_m + k as f64 * m.dx_m;
        if !zk.is_finite() {
            return Err(Error::invalid(
                "--profile",
                format!(
                    "track {name} has a missing sample at station {station} m; drive a stretch without gaps (--from, --to)"
                ),
            ));
        }
        pts.push((station - joint_m, zk));
    }
    let p = crate::profile::Profile::from_points(&pts, "--profile")?;
    Ok((name, p))
}

/// The heights of the track a vehicle drives: `track` (a name, `left`,
/// `right` or `mean` of the two; default the mean of left and right when
/// both exist, else the first track). Returns its name and heights, m.
pub fn track_heights(m: &MeasuredProfile, track: Option<&str>) -> Result<(String, Vec<f64>)> {
    let lr = m.track("left").ok().zip(m.track("right").ok());
    let want = track.map(str::to_ascii_lowercase);
    Ok(match (want.as_deref(), lr) {
        (Some("mean"), Some((l, r))) | (None, Some((l, r))) => (
            format!("mean of {} and {}", l.name, r.name),
            l.z_m
                .iter()
                .zip(&r.z_m)
                .map(|(a, b)| 0.5 * (a + b))
                .collect(),
        ),
        (Some("mean"), None) => {
            return Err(Error::invalid(
                "--track",
                "'mean' needs a left and a right track; name one of the tracks",
            ));
        }
        (Some(n), _) => {
            let t = m.track(n)?;
            (t.name.clone(), t.z_m.clone())
        }
        (None, None) => (m.tracks[0].name.clone(), m.tracks[0].z_m.clone()),
    })
}

/// A length unit as profile files name it, with its size in metres.
pub fn length_unit(name: &str) -> Option<f64> {
    match name.trim().to_ascii_lowercase().as_str() {
        "m" | "meter" | "meters" | "metre" | "metres" => Some(1.0),
        "mm" | "millimeter" | "millimeters" => Some(1e-3),
        "cm" => Some(1e-2),
        "km" => Some(1e3),
        "ft" | "feet" | "foot" => Some(0.3048),
        "in" | "inch" | "inches" => Some(0.0254),
        "mils" | "mil" => Some(0.0254e-3),
        "mi" | "mile" | "miles" => Some(1609.344),
        _ => None,
    }
}

/// One track (wheel path) of a measured profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Its name (`left`, `right`, an ERD SHORTNAM, a CSV column stem).
    pub name: String,
    /// Heights, m; NaN marks a missing sample (a gap).
    pub z_m: Vec<f64>,
}

/// Evenly spaced samples of one or more tracks.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredProfile {
    /// Station of the first sample, m.
    pub start_m: f64,
    /// Sample interval, m.
    pub dx_m: f64,
    /// The tracks, all of the same length.
    pub tracks: Vec<Track>,
    /// A title (ERD `TITLE`), possibly empty.
    pub title: String,
    /// Other metadata, in file order (ERD keywords, CSV comments).
    pub metadata: Vec<(String, String)>,
}

impl MeasuredProfile {
    /// Samples per track.
    pub fn len(&self) -> usize {
        self.tracks.first().map_or(0, |t| t.z_m.len())
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The profile's length, m (first to last sample).
    pub fn length_m(&self) -> f64 {
        self.len().saturating_sub(1) as f64 * self.dx_m
    }

    /// The number of missing (NaN) samples of each track.
    pub fn gaps(&self) -> Vec<(String, usize)> {
        self.tracks
            .iter()
            .map(|t| (t.name.clone(), t.z_m.iter().filter(|v| v.is_nan()).count()))
            .collect()
    }

    /// The track called `name` (case-insensitive), or the left/right wheel
    /// path by its usual names (`left`/`l`/`lwp`, `right`/`r`/`rwp`).
    pub fn track(&self, name: &str) -> Result<&Track> {
        let want = name.to_ascii_lowercase();
        let aliases: &[&str] = match want.as_str() {
            "left" | "l" | "lwp" => &["left", "l", "lwp"],
            "right" | "r" | "rwp" => &["right", "r", "rwp"],
            _ => &[],
        };
        self.tracks
            .iter()
            .find(|t| {
                let n = t.name.to_ascii_lowercase();
                n == want || aliases.contains(&n.as_str())
            })
            .ok_or_else(|| {
                let names: Vec<&str> = self.tracks.iter().map(|t| t.name.as_str()).collect();
                Error::invalid(
                    "--track",
                    format!("no track '{name}'; the profile has {}", names.join(", ")),
                )
            })
    }

    /// Names the wheel paths when the file does not (`--left NAME --right
    /// NAME`): those tracks are renamed `left` and `right` (so MRI, HRI and
    /// the mean track use them).
    pub fn name_wheel_paths(&mut self, left: Option<&str>, right: Option<&str>) -> Result<()> {
        for (flag, want, name) in [("--left", left, "left"), ("--right", right, "right")] {
            let Some(want) = want else { continue };
            let i = self
                .tracks
                .iter()
                .position(|t| t.name.eq_ignore_ascii_case(want))
                .ok_or_else(|| {
                    let names: Vec<&str> = self.tracks.iter().map(|t| t.name.as_str()).collect();
                    Error::invalid(
                        flag,
                        format!("no track '{want}'; the profile has {}", names.join(", ")),
                    )
                })?;
            self.tracks[i].name = name.into();
        }
        Ok(())
    }

    /// Checks the invariants: a positive interval, equal track lengths, at
    /// least two samples.
    pub fn validate(&self, what: &str) -> Result<()> {
        crate::error::positive(what, self.dx_m)?;
        crate::error::finite(what, self.start_m)?;
        if self.tracks.is_empty() || self.len() < 2 {
            return Err(Error::invalid(
                what,
                "needs at least one track of two samples",
            ));
        }
        if let Some(t) = self.tracks.iter().find(|t| t.z_m.len() != self.len()) {
            return Err(Error::invalid(
                what,
                format!(
                    "track '{}' has {} samples, the first {}",
                    t.name,
                    t.z_m.len(),
                    self.len()
                ),
            ));
        }
        Ok(())
    }

    /// Reads a profile, by extension: `.erd` (text or binary ERD) or `.csv`.
    pub fn read(path: &std::path::Path) -> Result<MeasuredProfile> {
        match crate::io::extension(path).as_str() {
            "erd" => erd::read(path),
            "csv" | "txt" => csv_format::read(path),
            _ => Err(Error::file(path, "a profile is read from .erd or .csv")),
        }
    }

    /// Writes a profile, by extension: `.erd` (text ERD, with `.bin` for
    /// binary: `NAME.erd` + `NAME.bin` when `binary`) or `.csv`.
    pub fn write(&self, path: &std::path::Path, binary: bool) -> Result<()> {
        match crate::io::extension(path).as_str() {
            "erd" => erd::write(self, path, binary),
            "csv" => csv_format::write(self, path),
            _ => Err(Error::file(path, "a profile is written as .erd or .csv")),
        }
    }
}
