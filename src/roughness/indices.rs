//! IRI, MRI and HRI of a measured profile in fixed segments and as a
//! continuous index over a base length, and the areas of localized
//! roughness where the continuous index exceeds a threshold.

use super::iri::rectified_slope;
use crate::error::{Error, Result};
use crate::measured::MeasuredProfile;

/// Marks the last samples of a run, which have no rectified slope of their
/// own (the slope input reaches a moving-average base ahead): not a gap.
const NO_VALUE: f64 = -1.0;

/// The rectified slope of a track with gaps: one simulation per run of
/// finite samples at least 11 m long (each initialised from its first
/// 11 m); NaN where a sample is missing or a run is too short, and
/// [`NO_VALUE`] (negative) for a run's last base of samples, m/m.
pub fn rectified_slope_with_gaps(z_m: &[f64], dx_m: f64) -> Result<Vec<f64>> {
    let mut rs = vec![f64::NAN; z_m.len()];
    let mut i = 0;
    while i < z_m.len() {
        if z_m[i].is_nan() {
            i += 1;
            continue;
        }
        let j = z_m[i..]
            .iter()
            .position(|v| v.is_nan())
            .map_or(z_m.len(), |p| i + p);
        if let Ok(r) = rectified_slope(&z_m[i..j], dx_m) {
            rs[i..i + r.len()].copy_from_slice(&r);
            rs[i + r.len()..j].fill(NO_VALUE);
        }
        i = j;
    }
    Ok(rs)
}

/// The mean of `rs[a..b]` ×1000 (m/km), the run-end samples without a
/// value left out; `None` when a sample is missing.
fn mean_m_km(rs: &[f64], a: usize, b: usize) -> Option<f64> {
    let s = &rs[a.min(rs.len())..b.min(rs.len())];
    if s.iter().any(|v| v.is_nan()) {
        return None;
    }
    let (sum, n) = s
        .iter()
        .filter(|v| **v >= 0.0)
        .fold((0.0, 0usize), |(t, n), v| (t + v, n + 1));
    (n > 0).then(|| 1e3 * sum / n as f64)
}

/// One stretch's indices: IRI per track, and MRI/HRI with a left and a right.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Stretch {
    /// First station, m.
    pub start_m: f64,
    /// Last station, m.
    pub end_m: f64,
    /// Shorter than the segment length (the last one).
    pub partial: bool,
    /// A sample is missing: the indices are null.
    pub gap: bool,
    /// IRI of each track, m/km (`null` over a gap).
    pub iri_m_km: std::collections::BTreeMap<String, Option<f64>>,
    /// Mean of the left and right IRI, m/km.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mri_m_km: Option<f64>,
    /// IRI of the point-by-point mean of the left and right tracks, m/km.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hri_m_km: Option<f64>,
}

/// An area of localized roughness: window centres where the continuous
/// index exceeds the threshold.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RoughArea {
    /// The track.
    pub track: String,
    /// First window centre above the threshold, m.
    pub start_m: f64,
    /// Last window centre above the threshold, m.
    pub end_m: f64,
    /// `end_m − start_m`, m.
    pub length_m: f64,
    /// The largest continuous index in the area, m/km.
    pub peak_m_km: f64,
}

/// The continuous index of each track and its peak.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Continuous {
    /// Base length, m.
    pub base_length_m: f64,
    /// Peak continuous IRI of each track, m/km.
    pub peak_m_km: std::collections::BTreeMap<String, f64>,
    /// Station of the peak (window centre), m.
    pub peak_at_m: std::collections::BTreeMap<String, f64>,
}

/// The indices of a profile (see the `iri` command).
#[derive(Debug, Clone, PartialEq)]
pub struct Indices {
    /// Track names.
    pub tracks: Vec<String>,
    /// The whole profile.
    pub overall: Stretch,
    /// Fixed segments from the first station.
    pub segments: Vec<Stretch>,
    /// The continuous index, when a base length is given.
    pub continuous: Option<Continuous>,
    /// Areas of localized roughness, when a threshold is given.
    pub localized: Vec<RoughArea>,
}

/// Computes the indices of `p`: segments of `segment_m` (none if `None`),
/// a continuous index over `base_m`, areas above `threshold_m_km`.
pub fn indices(
    p: &MeasuredProfile,
    segment_m: Option<f64>,
    base_m: Option<f64>,
    threshold_m_km: Option<f64>,
) -> Result<Indices> {
    p.validate("--input")?;
    let dx = p.dx_m;
    let mut series: Vec<(String, Vec<f64>)> = Vec::new();
    for t in &p.tracks {
        series.push((t.name.clone(), rectified_slope_with_gaps(&t.z_m, dx)?));
    }
    let lr = p.track("left").ok().zip(p.track("right").ok());
    let hri_rs = match lr {
        Some((l, r)) => {
            let mean: Vec<f64> = l
                .z_m
                .iter()
                .zip(&r.z_m)
                .map(|(a, b)| 0.5 * (a + b))
                .collect();
            Some(rectified_slope_with_gaps(&mean, dx)?)
        }
        None => None,
    };
    let stretch = |a: usize, b: usize, partial: bool| {
        let mut iri = std::collections::BTreeMap::new();
        for (name, rs) in &series {
            iri.insert(name.clone(), mean_m_km(rs, a, b));
        }
        let gap = iri.values().any(|v| v.is_none());
        let (mri, hri) = match (lr, &hri_rs) {
            (Some((l, r)), Some(h)) => (
                iri[&l.name].zip(iri[&r.name]).map(|(x, y)| 0.5 * (x + y)),
                mean_m_km(h, a, b),
            ),
            _ => (None, None),
        };
        Stretch {
            start_m: p.start_m + a as f64 * dx,
            end_m: p.start_m + (b.min(p.len()) - 1) as f64 * dx,
            partial,
            gap,
            iri_m_km: iri,
            mri_m_km: mri,
            hri_m_km: hri,
        }
    };
    let n = p.len();
    let overall = stretch(0, n, false);
    let mut segments = Vec::new();
    if let Some(l) = segment_m {
        crate::error::positive("--segment", l)?;
        let per = ((l / dx).round() as usize).max(1);
        let mut a = 0;
        while a < n.saturating_sub(1) {
            let b = (a + per).min(n);
            segments.push(stretch(a, b, b - a < per));
            a = b;
        }
    }
    let mut continuous = None;
    let mut localized = Vec::new();
    if let Some(base) = base_m {
        crate::error::positive("--continuous", base)?;
        let w = ((base / dx).round() as usize).max(1);
        if w >= n {
            return Err(Error::invalid(
                "--continuous",
                format!("a base length of {base} m is longer than the profile"),
            ));
        }
        let centres: Vec<f64> = (0..n - w)
            .map(|a| p.start_m + (a as f64 + 0.5 * w as f64) * dx)
            .collect();
        let mut peak = std::collections::BTreeMap::new();
        let mut peak_at = std::collections::BTreeMap::new();
        for (name, rs) in &series {
            // Running mean over w samples (a prefix sum; NaN propagates as a gap).
            let mut c = Vec::with_capacity(n - w);
            for a in 0..n - w {
                c.push(mean_m_km(rs, a, a + w).unwrap_or(f64::NAN));
            }
            let (k, v) = c.iter().enumerate().filter(|(_, v)| v.is_finite()).fold(
                (0, f64::NEG_INFINITY),
                |b, (k, &v)| if v > b.1 { (k, v) } else { b },
            );
            if v.is_finite() {
                peak.insert(name.clone(), v);
                peak_at.insert(name.clone(), centres[k]);
            }
            if let Some(th) = threshold_m_km {
                let mut k = 0;
                while k < c.len() {
                    if c[k] > th {
                        let j = c[k..]
                            .iter()
                            .position(|v| v.is_nan() || *v <= th)
                            .map_or(c.len(), |q| k + q);
                        let pk = c[k..j].iter().copied().fold(f64::NEG_INFINITY, f64::max);
                        localized.push(RoughArea {
                            track: name.clone(),
                            start_m: centres[k],
                            end_m: centres[j - 1],
                            length_m: centres[j - 1] - centres[k],
                            peak_m_km: pk,
                        });
                        k = j;
                    } else {
                        k += 1;
                    }
                }
            }
        }
        continuous = Some(Continuous {
            base_length_m: w as f64 * dx,
            peak_m_km: peak,
            peak_at_m: peak_at,
        });
    } else if threshold_m_km.is_some() {
        return Err(Error::invalid(
            "--alr",
            "needs --continuous BASE (e.g. 25ft)",
        ));
    }
    Ok(Indices {
        tracks: p.tracks.iter().map(|t| t.name.clone()).collect(),
        overall,
        segments,
        continuous,
        localized,
    })
}

/// A rolling straightedge of `length_m` on two wheels: at each position the
/// deviation of the profile at the midpoint from the chord joining its two
/// ends (positive: the profile above the chord). Returns the largest
/// |deviation| (m) and the midpoint station (m) for each track; gaps skip
/// the positions they touch.
pub fn straightedge(p: &MeasuredProfile, length_m: f64) -> Result<Vec<(String, f64, f64)>> {
    crate::error::positive("--straightedge", length_m)?;
    let w = ((length_m / p.dx_m / 2.0).round() as usize).max(1) * 2;
    if w >= p.len() {
        return Err(Error::invalid(
            "--straightedge",
            format!("{length_m} m is longer than the profile"),
        ));
    }
    Ok(p.tracks
        .iter()
        .map(|t| {
            let z = &t.z_m;
            let (mut best, mut at) = (0.0f64, f64::NAN);
            for i in 0..z.len() - w {
                let d = z[i + w / 2] - 0.5 * (z[i] + z[i + w]);
                if d.abs() > best {
                    best = d.abs();
                    at = p.start_m + (i + w / 2) as f64 * p.dx_m;
                }
            }
            (t.name.clone(), best, at)
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measured::Track;

    fn profile(z: Vec<f64>, dx: f64) -> MeasuredProfile {
        MeasuredProfile {
            start_m: 0.0,
            dx_m: dx,
            tracks: vec![Track {
                name: "left".into(),
                z_m: z,
            }],
            title: String::new(),
            metadata: Vec::new(),
        }
    }

    #[test]
    fn straightedge_of_a_bump_and_a_step() {
        let dx = 0.01;
        // A triangular bump 5 mm high and 0.6 m long at 20 m: a 3.048 m (10 ft)
        // straightedge centred on it rests on flat road at both ends, so the
        // deviation at the midpoint is the bump's height, at 20 m.
        let z: Vec<f64> = (0..4000)
            .map(|i| {
                let x = i as f64 * dx;
                (0.005 * (1.0 - (x - 20.0).abs() / 0.3)).max(0.0)
            })
            .collect();
        let r = straightedge(&profile(z, dx), 3.048).unwrap();
        assert!((r[0].1 - 0.005).abs() < 1e-12, "{}", r[0].1);
        assert!((r[0].2 - 20.0).abs() < 1e-9);
        // A step of h: with the step between the ends, the midpoint is h/2
        // from the chord.
        let h = 0.008;
        let z: Vec<f64> = (0..4000).map(|i| if i >= 2000 { h } else { 0.0 }).collect();
        let r = straightedge(&profile(z, dx), 3.048).unwrap();
        assert!((r[0].1 - h / 2.0).abs() < 1e-12, "{}", r[0].1);
    }

    #[test]
    fn continuous_index_of_a_step_and_localized_roughness() {
        // A step of h on a flat road accumulates ∫RS dx ≈ 3.44·h in all (the
        // IRI tests), spread over the Golden Car's decay (≈ 1/(ζ·ω) = 0.33 s,
        // 7 m at 80 km/h): a 7.62 m window can hold at most all of it,
        // 3.44·h/7.62 m, and holds most of it. The peak must equal the
        // largest centred window mean of the rectified slope computed
        // directly, and the step is the only area above half the peak.
        let dx = 0.025;
        let h = 0.01;
        let n = (200.0 / dx) as usize;
        let z: Vec<f64> = (0..n)
            .map(|i| if i as f64 * dx >= 100.0 { h } else { 0.0 })
            .collect();
        let p = profile(z.clone(), dx);
        let bound = 3.44 * h / 7.625 * 1e3;
        let rs = super::super::iri::rectified_slope(&z, dx).unwrap();
        let w = (7.62 / dx).round() as usize;
        let direct = (0..rs.len() - w)
            .map(|a| 1e3 * rs[a..a + w].iter().sum::<f64>() / w as f64)
            .fold(0.0, f64::max);
        let ix = indices(&p, None, Some(7.62), Some(0.5 * direct)).unwrap();
        let c = ix.continuous.unwrap();
        let peak = c.peak_m_km["left"];
        assert!(
            (peak / direct - 1.0).abs() < 1e-9,
            "peak {peak} vs direct {direct}"
        );
        assert!(
            peak <= bound * 1.005 && peak > 0.6 * bound,
            "peak {peak}, bound {bound}"
        );
        assert!((c.peak_at_m["left"] - 100.0).abs() < 7.62);
        assert_eq!(ix.localized.len(), 1);
        let a = &ix.localized[0];
        assert!(a.start_m < 100.0 && a.end_m > 100.0, "{a:?}");
    }
}
