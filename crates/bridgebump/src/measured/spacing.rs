//! Stations of a profile file made into an even grid (docs/profiles.md
//! "Stations"): exports print stations rounded (0.25 m = 0.82 ft printed
//! 0.82, 1.64, 2.46 …), which is accepted within half of the last printed
//! digit or 1 % of the spacing, whichever is larger; an unevenly spaced file
//! (survey data, older profilers) is resampled linearly when asked.

use super::{Provenance, Resampled, Track, trimmed};
use crate::error::{Error, Result};
use std::path::Path;

/// The smallest sample interval a profile may have, m (1 µm: below it a
/// file's stations are noise, and a 1 km profile would be 1e9 samples).
pub const MIN_DX_M: f64 = 1e-6;

/// The most samples a profile may have per track (100 M: 800 MB a track in
/// memory); larger inputs are refused before anything is allocated.
pub const MAX_SAMPLES: usize = 100_000_000;

/// The power of ten of the last printed digit of a number as written
/// (`0.82` → −2, `12` → 0, `1.5e-3` → −4).
pub fn last_digit_exponent(text: &str) -> i16 {
    let t = text.as_bytes();
    let (mantissa, exp) = match t.iter().position(|&b| b == b'e' || b == b'E') {
        Some(i) => (
            &t[..i],
            std::str::from_utf8(&t[i + 1..])
                .ok()
                .and_then(|e| e.trim().parse::<i16>().ok())
                .unwrap_or(0),
        ),
        None => (t, 0),
    };
    let decimals = mantissa
        .iter()
        .position(|&b| b == b'.' || b == b',')
        .map_or(0, |i| mantissa.len() - i - 1);
    exp.saturating_sub(decimals.min(400) as i16)
}

/// Half of the last printed digit of a number as written (`0.82` → 0.005,
/// `12` → 0.5, `1.5e-3` → 0.00005), in the number's own unit.
pub fn half_last_digit(text: &str) -> f64 {
    half_digit_of(last_digit_exponent(text))
}

/// 0.5·10^e.
fn half_digit_of(e: i16) -> f64 {
    0.5 * 10f64.powi(i32::from(e))
}

/// A file's stations with the text each was printed as (for its rounding),
/// in the file's unit, and the line each came from.
pub struct Stations {
    /// Stations in the file's unit.
    pub values: Vec<f64>,
    /// The power of ten of each station's last printed digit (half of that
    /// digit is the rounding accepted), in the file's unit.
    pub last_digit: Vec<i16>,
    /// The file's line of each station (1-based).
    pub lines: Vec<u32>,
    /// The unit's name as the file writes it (`ft`, `m`).
    pub unit: String,
    /// The unit's size, m.
    pub unit_m: f64,
}

/// The even grid of `st` (start, interval in m) with what was rounded, or
/// the resampled tracks when `resample_m` is given. `tracks` are in metres.
pub fn even_grid(
    path: &Path,
    st: &Stations,
    tracks: Vec<Track>,
    resample_m: Option<f64>,
) -> Result<(f64, f64, Vec<Track>, Provenance)> {
    let n = st.values.len();
    if n < 2 {
        return Err(Error::file(path, "needs at least two data rows"));
    }
    let u = &st.unit;
    for k in 1..n {
        if st.values[k].partial_cmp(&st.values[k - 1]) != Some(std::cmp::Ordering::Greater) {
            return Err(Error::file(
                path,
                format!(
                    "line {}: station {} {u} does not increase (the line before has {} {u}); sort the rows by station",
                    st.lines[k],
                    st.values[k],
                    st.values[k - 1]
                ),
            ));
        }
    }
    let start = st.values[0];
    let span = st.values[n - 1] - start;
    if let Some(dx_m) = resample_m {
        let x: Vec<f64> = st.values.iter().map(|v| v * st.unit_m).collect();
        return resample(&x, tracks, dx_m);
    }
    let dx = span / (n - 1) as f64;
    let mut worst = 0.0f64;
    // Rows share their number of decimals: 0.5·10^e once per change.
    let mut half = (i16::MIN, 0.0);
    for k in 0..n {
        if st.last_digit[k] != half.0 {
            half = (st.last_digit[k], half_digit_of(st.last_digit[k]));
        }
        let expected = start + k as f64 * dx;
        let off = (st.values[k] - expected).abs();
        let tol = half.1.max(0.01 * dx) + 1e-12 * expected.abs().max(dx);
        if off > tol {
            return Err(Error::file(
                path,
                format!(
                    "line {}: station {} {u} breaks the even spacing (expected {} {u} ± {} {u} for an interval of {} {u}); \
                     resample an unevenly spaced profile with `resample_m` DX (e.g. `resample_m` 25mm)",
                    st.lines[k],
                    st.values[k],
                    trimmed(expected, 6),
                    trimmed(tol, 6),
                    trimmed(dx, 6)
                ),
            ));
        }
        worst = worst.max(off);
    }
    let dx_m = dx * st.unit_m;
    check_dx(path, dx_m)?;
    let provenance = Provenance {
        // Only deviations above floating-point noise count as rounding.
        stations_rounded_max_m: (worst > 1e-9 * span.abs().max(dx)).then_some(worst * st.unit_m),
        resampled: None,
    };
    Ok((start * st.unit_m, dx_m, tracks, provenance))
}

/// Refuses an interval below [`MIN_DX_M`] or not finite.
pub fn check_dx(path: &Path, dx_m: f64) -> Result<()> {
    if !dx_m.is_finite() || dx_m < MIN_DX_M {
        return Err(Error::file(
            path,
            format!(
                "sample interval {dx_m} m is below {MIN_DX_M} m (1 µm); check the stations' unit"
            ),
        ));
    }
    Ok(())
}

/// Linear resampling of `tracks` (in m, at increasing stations `x`, m) at
/// `dx_m` from the first station to the last (docs/profiles.md
/// "Resampling"); a gap (NaN) next to a new sample makes it a gap. Returns
/// the start, the interval, the tracks and the record of it.
pub fn resample(
    x: &[f64],
    tracks: Vec<Track>,
    dx_m: f64,
) -> Result<(f64, f64, Vec<Track>, Provenance)> {
    let (first, last) = (x[0], x[x.len() - 1]);
    let count = ((last - first) / dx_m * (1.0 + 1e-12)).floor();
    if count.is_nan() || count < 1.0 {
        return Err(Error::invalid(
            "resample_m",
            format!(
                "{dx_m} m is longer than the profile ({} m); give a shorter interval",
                last - first
            ),
        ));
    }
    if count >= MAX_SAMPLES as f64 {
        return Err(Error::invalid(
            "resample_m",
            format!(
                "{dx_m} m over {} m makes more than {MAX_SAMPLES} samples; give a longer interval",
                last - first
            ),
        ));
    }
    let n = count as usize + 1;
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for w in x.windows(2) {
        lo = lo.min(w[1] - w[0]);
        hi = hi.max(w[1] - w[0]);
    }
    let mut out: Vec<Track> = tracks
        .iter()
        .map(|t| Track {
            name: t.name.clone(),
            z_m: Vec::with_capacity(n),
        })
        .collect();
    let mut j = 0;
    for k in 0..n {
        let xs = first + k as f64 * dx_m;
        while j + 2 < x.len() && x[j + 1] <= xs {
            j += 1;
        }
        let w = ((xs - x[j]) / (x[j + 1] - x[j])).clamp(0.0, 1.0);
        for (o, t) in out.iter_mut().zip(&tracks) {
            let (a, b) = (t.z_m[j], t.z_m[j + 1]);
            o.z_m.push(if w == 0.0 {
                a
            } else if w == 1.0 {
                b
            } else {
                a + w * (b - a)
            });
        }
    }
    let provenance = Provenance {
        stations_rounded_max_m: None,
        resampled: Some(Resampled {
            dx_m,
            from_samples: x.len(),
            min_spacing_m: lo,
            max_spacing_m: hi,
        }),
    };
    Ok((first, dx_m, out, provenance))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn last_digit() {
        assert_eq!(half_last_digit("0.82"), 0.005);
        assert_eq!(half_last_digit("12"), 0.5);
        assert!((half_last_digit("1.5e-3") - 0.00005).abs() < 1e-18);
        assert!((half_last_digit("0,025") - 0.0005).abs() < 1e-18);
    }
}
