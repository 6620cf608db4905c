//! Measured longitudinal profiles (a room beside [`crate::profile`]):
//! evenly spaced samples of one or more tracks (wheel paths), read from and
//! written to CSV and ERD files (UMTRI's Engineering Research Division
//! format that inertial profilers and ProVAL exchange). Distances and
//! heights are metres inside the library whatever the file's units.

pub mod csv_format;
pub mod erd;

use crate::error::{Error, Result};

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
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match ext.as_str() {
            "erd" => erd::read(path),
            "csv" | "txt" => csv_format::read(path),
            _ => Err(Error::file(path, "a profile is read from .erd or .csv")),
        }
    }

    /// Writes a profile, by extension: `.erd` (text ERD, with `.bin` for
    /// binary: `NAME.erd` + `NAME.bin` when `binary`) or `.csv`.
    pub fn write(&self, path: &std::path::Path, binary: bool) -> Result<()> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match ext.as_str() {
            "erd" => erd::write(self, path, binary),
            "csv" => csv_format::write(self, path),
            _ => Err(Error::file(path, "a profile is written as .erd or .csv")),
        }
    }
}
