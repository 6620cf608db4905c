//! The roughness indices near a joint (docs/model.md §8, §7.1).

use super::*;
use crate::error::Result;
use crate::measured::{MeasuredProfile, Track};

/// The driven track of `m` over the stretch `s` alone.
pub(crate) fn driven_profile(m: &MeasuredProfile, s: &Stretch) -> MeasuredProfile {
    let (a, b) = s.samples;
    MeasuredProfile {
        start_m: m.start_m + a as f64 * m.dx_m,
        dx_m: m.dx_m,
        tracks: vec![Track {
            name: s.track.clone(),
            z_m: s.track_z_m[a..=b].to_vec(),
        }],
        title: String::new(),
        metadata: Vec::new(),
    }
}

/// `m`'s stations and the tracks `tracks` over the whole profile.
fn whole(m: &MeasuredProfile, tracks: Vec<Track>) -> MeasuredProfile {
    MeasuredProfile {
        start_m: m.start_m,
        dx_m: m.dx_m,
        tracks,
        title: String::new(),
        metadata: Vec::new(),
    }
}

/// The largest value of the series `(c, v)` (window centres, values) at a
/// centre inside the stretch: (station, value).
fn peak_in(s: &Stretch, c: &[f64], v: &[f64]) -> Option<(f64, f64)> {
    let (lo, hi) = s.stations_m;
    c.iter()
        .zip(v)
        .filter(|(x, y)| **x >= lo - 1e-9 && **x <= hi + 1e-9 && y.is_finite())
        .fold(None, |acc: Option<(f64, f64)>, (&x, &y)| match acc {
            Some((_, best)) if best >= y => acc,
            _ => Some((x, y)),
        })
}

/// The continuous MRI over `base_m` (the mean of the left and right wheel
/// paths' continuous IRI, taken over the whole profile) at its largest
/// inside the stretch: (station, m/km); `None` without both wheel paths.
pub(crate) fn peak_mri(
    m: &MeasuredProfile,
    s: &Stretch,
    base_m: f64,
) -> Result<Option<(f64, f64)>> {
    Ok(continuous_both(m, base_m)?.and_then(|(c, left, right, _)| mri_peak(s, &c, &left, &right)))
}

/// The largest MRI (the mean of the `left` and `right` continuous IRI at
/// centres `c`) inside the stretch: (station, m/km).
fn mri_peak(s: &Stretch, c: &[f64], left: &[f64], right: &[f64]) -> Option<(f64, f64)> {
    let v: Vec<f64> = left.iter().zip(right).map(|(p, q)| 0.5 * (p + q)).collect();
    peak_in(s, c, &v)
}

/// The continuous IRI over `base_m` of the driven track (taken over the
/// whole profile) at its largest inside the stretch: (station, m/km).
pub(crate) fn peak_iri(
    m: &MeasuredProfile,
    s: &Stretch,
    base_m: f64,
) -> Result<Option<(f64, f64)>> {
    let track = Track {
        name: s.track.clone(),
        z_m: s.track_z_m.to_vec(),
    };
    let ix = crate::roughness::indices::indices(&whole(m, vec![track]), None, Some(base_m), None)?;
    Ok(ix
        .continuous_series
        .as_ref()
        .and_then(|series| series.first())
        .and_then(|(_, c, v)| peak_in(s, c, v)))
}

/// The continuous IRI over `base_m` of the left and right wheel paths and
/// of their mean profile: (centres, left, right, mean), or `None` without
/// both wheel paths.
#[allow(clippy::type_complexity)]
fn continuous_both(
    m: &MeasuredProfile,
    base_m: f64,
) -> Result<Option<(Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>)>> {
    use crate::roughness::indices;
    let (Ok(l), Ok(r)) = (m.track("left"), m.track("right")) else {
        return Ok(None);
    };
    let mean: Vec<f64> = l
        .z_m
        .iter()
        .zip(&r.z_m)
        .map(|(p, q)| 0.5 * (p + q))
        .collect();
    let track = |name: &str, z_m: Vec<f64>| Track {
        name: name.into(),
        z_m,
    };
    let lr = whole(
        m,
        vec![
            track("left", l.z_m.clone()),
            track("right", r.z_m.clone()),
            track("mean", mean),
        ],
    );
    let ix = indices::indices(&lr, None, Some(base_m), None)?;
    let Some(series) = ix.continuous_series else {
        return Ok(None);
    };
    let get = |n: &str| series.iter().find(|t| t.0 == n).cloned();
    Ok(match (get("left"), get("right"), get("mean")) {
        (Some(sl), Some(sr), Some(sm)) => Some((sl.1, sl.2, sr.2, sm.2)),
        _ => None,
    })
}

/// The indices of the stretch's samples of `m`.
pub fn joint_indices(m: &MeasuredProfile, s: &Stretch, o: &Options) -> Result<JointIndices> {
    use crate::roughness::indices;
    let (lo, hi) = s.stations_m;
    let driven = driven_profile(m, s);
    // The continuous indices of the whole profile (the IRI's 11 m start-up
    // and every base length then see the road before the window), then
    // their largest values at window centres inside the stretch.
    let ix = indices::indices(
        &whole(
            m,
            vec![Track {
                name: s.track.clone(),
                z_m: s.track_z_m.to_vec(),
            }],
        ),
        None,
        Some(o.base_length_m),
        o.alr_threshold_m_km,
    )
    .map_err(|e| rename(e, "continuous", "base_length"))?;
    let base = ix
        .continuous
        .as_ref()
        .map_or(o.base_length_m, |c| c.base_length_m);
    let series = ix.continuous_series.clone().unwrap_or_default();
    let (peak_at, peak) = series
        .first()
        .and_then(|(_, c, v)| peak_in(s, c, v))
        .map_or((None, None), |(x, y)| (Some(x), Some(y)));
    let localized: Vec<indices::RoughArea> = ix
        .localized
        .into_iter()
        .filter(|r| r.end_m >= lo && r.start_m <= hi)
        .collect();
    // MRI and HRI when the profile has both wheel paths.
    let (mri, hri) = match continuous_both(m, o.base_length_m)? {
        Some((c, left, right, mean)) => (
            mri_peak(s, &c, &left, &right),
            peak_in(s, &c, &mean).map(|p| p.1),
        ),
        None => (None, None),
    };
    let se = indices::straightedge(&driven, o.straightedge_m)?;
    let (_, se_max, se_at) = se[0].clone();
    let (_, ma_max, ma_at) =
        indices::moving_average_defects(&driven, o.moving_average_m, o.moving_average_limit_m)
            .map_err(|e| rename(e, "txdot_base", "moving_average"))?;
    Ok(JointIndices {
        track: s.track.clone(),
        window_m: s.stations_m,
        base_length_m: base,
        requested_base_length_m: o.base_length_m,
        base_samples: (base / m.dx_m).round() as usize,
        peak_continuous_iri_m_km: peak,
        peak_at_m: peak_at,
        peak_continuous_mri_m_km: mri.map(|p| p.1),
        peak_mri_at_m: mri.map(|p| p.0),
        peak_continuous_hri_m_km: hri,
        alr_threshold_m_km: o.alr_threshold_m_km,
        localized_roughness: localized,
        straightedge_m: o.straightedge_m,
        straightedge_max_m: se_max,
        straightedge_at_m: se_at,
        straightedge_limit_m: o.straightedge_limit_m,
        moving_average_m: o.moving_average_m,
        moving_average_deviation_max_m: ma_max,
        moving_average_at_m: ma_at,
        moving_average_limit_m: o.moving_average_limit_m,
        summary: String::new(),
    }
    .with_summary())
}

impl JointIndices {
    fn with_summary(mut self) -> JointIndices {
        self.summary = roughness_sentence(&self, crate::units::System::Si);
        self
    }
}
