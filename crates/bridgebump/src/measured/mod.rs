//! Measured longitudinal profiles (a room beside [`crate::profile`]):
//! evenly spaced samples of one or more tracks (wheel paths), read from and
//! written to CSV and ERD files (UMTRI's Engineering Research Division
//! format that inertial profilers and ProVAL exchange). Distances and
//! heights are metres inside the library whatever the file's units.

pub mod csv_format;
pub mod erd;
pub mod spacing;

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
    m.validate("profile")?;
    let (name, z) = track_heights(m, track)?;
    let last = m.start_m + m.length_m();
    let from = from_m.unwrap_or(m.start_m);
    let to = to_m.unwrap_or(last);
    if from < m.start_m - 1e-9 || to > last + 1e-9 || to <= from {
        return Err(Error::invalid(
            if to <= from { "to_m" } else { "from_m" },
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
                "profile",
                format!(
                    "track {name} has a missing sample at station {station} m; drive a stretch without gaps (`from_m`, `to_m`)"
                ),
            ));
        }
        pts.push((station - joint_m, zk));
    }
    let p = crate::profile::Profile::from_points(&pts, "profile")?;
    Ok((name, p))
}

/// The stretch `(from, to)` (stations, m; `None`: the profile's end) cut
/// to the part a vehicle can reach in its record: `reach_m` from the end
/// it starts at (the first station driving down, the last driving up). A
/// 10 km profile driven for 3 s is then read whole but enveloped and
/// simplified only over ~120 m; the road within reach is the same to the
/// simplification's tolerance (docs/profiles.md "Huge files").
pub fn driven_stretch(
    m: &MeasuredProfile,
    (from, to): (Option<f64>, Option<f64>),
    reach_m: Option<f64>,
    up: bool,
) -> (Option<f64>, Option<f64>) {
    let Some(reach) = reach_m else {
        return (from, to);
    };
    let first = from.unwrap_or(m.start_m);
    let last = to.unwrap_or(m.start_m + m.length_m());
    if last - first <= reach {
        return (from, to);
    }
    if up {
        (Some(last - reach), to)
    } else {
        (from, Some(first + reach))
    }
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
                "track",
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

/// How a profile file is read: the options of every command that reads
/// one (`--resample`, `--columns`; TOML `resample_m`, `columns`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadOptions {
    /// Resample linearly to this interval, m, before anything else (for an
    /// unevenly spaced file; docs/profiles.md "Resampling").
    pub resample_m: Option<f64>,
    /// The columns of a CSV or text file without a header, as a header
    /// would name them (`station_m`, `left_mm`, `right_mm`).
    pub columns: Option<Vec<String>>,
}

/// The names of `--columns` (`station_m,left_mm`; commas, semicolons or
/// spaces between them).
pub fn split_columns(list: &str) -> Vec<String> {
    list.split([',', ';', ' ', '\t'])
        .map(str::trim)
        .filter(|c| !c.is_empty())
        .map(String::from)
        .collect()
}

/// What reading did to the file's samples (listed in `inputs`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Provenance {
    /// The stations were printed rounded: the largest distance of a printed
    /// station from start + k·dx, m (`None`: exact to floating point).
    pub stations_rounded_max_m: Option<f64>,
    /// The file was resampled (`--resample`).
    pub resampled: Option<Resampled>,
}

/// A linear resampling of an unevenly spaced file.
#[derive(Debug, Clone, PartialEq)]
pub struct Resampled {
    /// The new interval, m.
    pub dx_m: f64,
    /// Samples in the file.
    pub from_samples: usize,
    /// The file's smallest station step, m.
    pub min_spacing_m: f64,
    /// The file's largest station step, m.
    pub max_spacing_m: f64,
}

impl Provenance {
    /// As JSON for `inputs` (`stations_rounded`, `stations_rounded_max_m`,
    /// `resampled`).
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "stations_rounded": self.stations_rounded_max_m.is_some(),
            "stations_rounded_max_m": self.stations_rounded_max_m,
            "resampled": self.resampled.as_ref().map(|r| serde_json::json!({
                "dx_m": r.dx_m,
                "from_samples": r.from_samples,
                "min_spacing_m": r.min_spacing_m,
                "max_spacing_m": r.max_spacing_m,
            })),
        })
    }

    /// One sentence for text outputs, or `None` when nothing was done.
    pub fn sentence(&self) -> Option<String> {
        match (&self.resampled, self.stations_rounded_max_m) {
            (Some(r), _) => Some(format!(
                "resampled linearly to {} m from {} samples {}–{} m apart",
                r.dx_m,
                r.from_samples,
                trimmed(r.min_spacing_m, 4),
                trimmed(r.max_spacing_m, 4)
            )),
            (None, Some(d)) => Some(format!(
                "stations were printed rounded (up to {} mm off the even grid)",
                trimmed(d * 1e3, 4)
            )),
            (None, None) => None,
        }
    }
}

/// `v` with `decimals` decimals and no trailing zeros (`0.25`, `46.74`).
fn trimmed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" || s == "-0" {
        "0".into()
    } else {
        s.into()
    }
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
                    "track",
                    format!("no track '{name}'; the profile has {}", names.join(", ")),
                )
            })
    }

    /// Names the wheel paths when the file does not (`--left NAME --right
    /// NAME`): those tracks are renamed `left` and `right` (so MRI, HRI and
    /// the mean track use them).
    pub fn name_wheel_paths(&mut self, left: Option<&str>, right: Option<&str>) -> Result<()> {
        for (key, want, name) in [
            ("left_track", left, "left"),
            ("right_track", right, "right"),
        ] {
            let Some(want) = want else { continue };
            let i = self
                .tracks
                .iter()
                .position(|t| t.name.eq_ignore_ascii_case(want))
                .ok_or_else(|| {
                    let names: Vec<&str> = self.tracks.iter().map(|t| t.name.as_str()).collect();
                    Error::invalid(
                        key,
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
        if self.dx_m < spacing::MIN_DX_M {
            return Err(Error::invalid(
                what,
                format!(
                    "sample interval {} m is below 1 µm; check the distance unit",
                    self.dx_m
                ),
            ));
        }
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

    /// Reads a profile, by extension: `.erd` (text or binary ERD) or `.csv`
    /// (`.txt`, `.dat`: the same reader, any separator).
    pub fn read(path: &std::path::Path) -> Result<MeasuredProfile> {
        Ok(MeasuredProfile::read_with(path, &ReadOptions::default())?.0)
    }

    /// Reads a profile with [`ReadOptions`] (resampling, header-less
    /// columns), and what reading did to its samples.
    pub fn read_with(
        path: &std::path::Path,
        opts: &ReadOptions,
    ) -> Result<(MeasuredProfile, Provenance)> {
        if let Some(dx) = opts.resample_m
            && !(dx.is_finite() && dx >= spacing::MIN_DX_M)
        {
            return Err(Error::invalid(
                "resample_m",
                format!("{dx} m: give a positive interval of at least 1 µm, e.g. 25mm"),
            ));
        }
        let p = match crate::io::extension(path).as_str() {
            "erd" => {
                if opts.columns.is_some() {
                    return Err(Error::invalid(
                        "columns",
                        "is for CSV and text files without a header; an ERD file names its channels",
                    ));
                }
                let p = erd::read(path)?;
                match opts.resample_m {
                    Some(dx) => p.resampled(dx)?,
                    None => (p, Provenance::default()),
                }
            }
            "csv" | "txt" | "dat" | "tsv" => csv_format::read_with(path, opts)?,
            _ => {
                return Err(Error::file(
                    path,
                    "a profile is read from .erd, .csv, .txt, .dat or .tsv",
                ));
            }
        };
        p.0.check_names(path)?;
        Ok(p)
    }

    /// Refuses two tracks of the same name (case-insensitive): one would
    /// hide the other.
    fn check_names(&self, path: &std::path::Path) -> Result<()> {
        for (i, a) in self.tracks.iter().enumerate() {
            if let Some(j) = self.tracks[..i]
                .iter()
                .position(|b| b.name.eq_ignore_ascii_case(&a.name))
            {
                return Err(Error::file(
                    path,
                    format!(
                        "tracks {} and {} are both named '{}'; give each track its own name",
                        j + 1,
                        i + 1,
                        a.name
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The profile resampled linearly at `dx_m` (an even file read with
    /// `--resample`).
    pub fn resampled(self, dx_m: f64) -> Result<(MeasuredProfile, Provenance)> {
        let x: Vec<f64> = (0..self.len())
            .map(|k| self.start_m + k as f64 * self.dx_m)
            .collect();
        let MeasuredProfile {
            tracks,
            title,
            metadata,
            ..
        } = self;
        let (start_m, dx_m, tracks, provenance) = spacing::resample(&x, tracks, dx_m)?;
        Ok((
            MeasuredProfile {
                start_m,
                dx_m,
                tracks,
                title,
                metadata,
            },
            provenance,
        ))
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
