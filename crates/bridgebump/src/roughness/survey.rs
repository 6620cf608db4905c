//! A roughness survey of a measured profile — what `iri` and the Python
//! `bb.iri` compute: IRI, MRI and HRI overall and in segments, the
//! continuous index and areas of localized roughness, a rolling
//! straightedge and the TxDOT-style moving-average check (docs/model.md §7),
//! with its JSON document. Settings carry the command's flag names
//! (`segment`, `continuous`, `alr`, …); numbers are SI, text may carry units.

use super::indices::{Defect, Indices, Stretch, indices, moving_average_defects, straightedge};
use crate::error::Result;
use crate::measured::{MeasuredProfile, Provenance, ReadOptions};
use crate::units;
use serde::Deserialize;
use serde_json::{Value, json};
use std::path::Path;

/// 25 ft, m: the default base of the moving-average check.
pub const TXDOT_BASE_M: f64 = 25.0 * 0.3048;
/// 150 mils, m: the default deviation limit of the moving-average check
/// (TxDOT Tex-1001-S).
pub const TXDOT_LIMIT_M: f64 = 150.0 * 0.0254e-3;

/// The settings of a survey, each optional.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IriSettings {
    /// Fixed-segment length, m.
    #[serde(default, deserialize_with = "units::de::length")]
    pub segment: Option<f64>,
    /// Base length of the continuous IRI, m.
    #[serde(default, deserialize_with = "units::de::length")]
    pub continuous: Option<f64>,
    /// Threshold of areas of localized roughness, m/km (needs `continuous`).
    #[serde(default, deserialize_with = "units::de::roughness")]
    pub alr: Option<f64>,
    /// Rolling straightedge length, m.
    #[serde(default, deserialize_with = "units::de::length")]
    pub straightedge: Option<f64>,
    /// Run the moving-average check.
    #[serde(default)]
    pub txdot: bool,
    /// Its moving-average base, m (default 25 ft).
    #[serde(default, deserialize_with = "units::de::length")]
    pub txdot_base: Option<f64>,
    /// Its deviation limit, m (default 150 mils).
    #[serde(default, deserialize_with = "units::de::length")]
    pub txdot_limit: Option<f64>,
    /// The track that is the left wheel path.
    pub left: Option<String>,
    /// The track that is the right wheel path.
    pub right: Option<String>,
    /// Resampling interval, m.
    #[serde(default, deserialize_with = "units::de::length")]
    pub resample: Option<f64>,
    /// Columns of a header-less file, `station_m,left_mm`.
    pub columns: Option<String>,
}

/// The moving-average check's answer.
#[derive(Debug, Clone)]
pub struct MovingAverage {
    /// Base length, m.
    pub base_length_m: f64,
    /// Deviation limit, m.
    pub limit_m: f64,
    /// The stretches above the limit.
    pub defects: Vec<Defect>,
    /// The largest deviation, m, and its station, m.
    pub worst_m: f64,
    /// Station of the largest deviation, m.
    pub at_m: f64,
}

/// Per track: the largest straightedge deviation, m, and its station, m.
pub type Deviations = Vec<(String, f64, f64)>;

/// A survey's answers.
#[derive(Debug, Clone)]
pub struct Survey {
    /// The profile as read (wheel paths named).
    pub profile: MeasuredProfile,
    /// What reading it did.
    pub provenance: Provenance,
    /// IRI, MRI, HRI, continuous and localized.
    pub indices: Indices,
    /// The straightedge's length, m, and per track the largest deviation, m,
    /// and its station, m.
    pub straightedge: Option<(f64, Deviations)>,
    /// The moving-average check.
    pub moving_average: Option<MovingAverage>,
    /// Warnings (a sample interval above what IRI wants).
    pub warnings: Vec<String>,
    /// Whether a localized-roughness threshold was given.
    pub alr_given: bool,
}

impl IriSettings {
    /// How the profile file is read.
    pub fn read_options(&self) -> ReadOptions {
        ReadOptions {
            resample_m: self.resample,
            columns: self.columns.as_deref().map(crate::measured::split_columns),
        }
    }

    /// Reads `path` and computes everything asked for.
    pub fn survey(&self, path: &Path) -> Result<Survey> {
        let (mut p, provenance) = MeasuredProfile::read_with(path, &self.read_options())?;
        p.name_wheel_paths(self.left.as_deref(), self.right.as_deref())?;
        let ix = indices(&p, self.segment, self.continuous, self.alr)?;
        let warnings = super::iri::spacing_warning(p.dx_m)
            .into_iter()
            .chain(super::iri::feet_warning("continuous", self.continuous))
            .chain(super::iri::feet_warning("straightedge", self.straightedge))
            .chain(super::iri::feet_warning("txdot_base", self.txdot_base))
            .collect();
        let straightedge = match self.straightedge {
            Some(l) => Some((l, straightedge(&p, l)?)),
            None => None,
        };
        let moving_average = if self.txdot {
            let base = self.txdot_base.unwrap_or(TXDOT_BASE_M);
            let limit = self.txdot_limit.unwrap_or(TXDOT_LIMIT_M);
            let (defects, worst_m, at_m) = moving_average_defects(&p, base, limit)?;
            Some(MovingAverage {
                base_length_m: base,
                limit_m: limit,
                defects,
                worst_m,
                at_m,
            })
        } else {
            None
        };
        Ok(Survey {
            profile: p,
            provenance,
            indices: ix,
            straightedge,
            moving_average,
            warnings,
            alr_given: self.alr.is_some(),
        })
    }
}

/// One stretch's indices as JSON (segments add their ends and `partial`).
fn stretch_json(s: &Stretch, segment: bool) -> Value {
    let mut v = json!({ "iri_m_km": s.iri_m_km });
    let o = v.as_object_mut().expect("an object");
    if let Some(m) = s.mri_m_km {
        o.insert("mri_m_km".into(), m.into());
    }
    if let Some(h) = s.hri_m_km {
        o.insert("hri_m_km".into(), h.into());
    }
    if segment {
        o.insert("start_m".into(), s.start_m.into());
        o.insert("end_m".into(), s.end_m.into());
        o.insert("partial".into(), s.partial.into());
    }
    if s.gap {
        o.insert("gap".into(), true.into());
    }
    v
}

impl Survey {
    /// `iri --json` (SI): `input` names the file as the caller gave it.
    pub fn to_json(&self, input: &str) -> Value {
        let (p, ix) = (&self.profile, &self.indices);
        let mut v = json!({
            "input": input,
            "tracks": ix.tracks,
            "sample_interval_m": p.dx_m,
            "start_m": p.start_m,
            "length_m": p.length_m(),
            "overall": stretch_json(&ix.overall, false),
            "segments": ix.segments.iter().map(|s| stretch_json(s, true)).collect::<Vec<_>>(),
            "gaps": p.gaps().into_iter().map(|(t, n)| json!({"track": t, "missing_samples": n})).collect::<Vec<_>>(),
            "inputs": self.provenance.to_json(),
            "warnings": self.warnings,
        });
        let o = v.as_object_mut().expect("an object");
        if let Some(cont) = &ix.continuous {
            o.insert("continuous".into(), json!(cont));
        }
        if self.alr_given {
            o.insert("localized_roughness".into(), json!(ix.localized));
        }
        if let Some((l, se)) = &self.straightedge {
            let max: serde_json::Map<String, Value> = se
                .iter()
                .map(|(t, d, _)| (t.clone(), (*d).into()))
                .collect();
            let at: serde_json::Map<String, Value> = se
                .iter()
                .map(|(t, _, x)| (t.clone(), (*x).into()))
                .collect();
            o.insert(
                "straightedge".into(),
                json!({ "length_m": l, "max_deviation_m": max, "at_m": at }),
            );
        }
        if let Some(m) = &self.moving_average {
            o.insert(
                "txdot".into(),
                json!({
                    "base_length_m": m.base_length_m,
                    "limit_m": m.limit_m,
                    "max_deviation_m": m.worst_m,
                    "at_m": m.at_m,
                    "defects": m.defects,
                }),
            );
        }
        v
    }
}
