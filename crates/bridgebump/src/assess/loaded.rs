//! One profile file read for `assess` (the command and `bb.assess`): its
//! joints parsed, its wheel paths named, then assessed — alone or under a
//! fleet — and written as the `assess --json` document.

use super::fleet::{JointFleet, assess_fleet};
use super::{AssessPlan, JointAssessment, JointSpec, parse_joint};
use crate::error::{Error, Result};
use crate::measured::{MeasuredProfile, Provenance};
use std::path::Path;

/// A profile read for an assessment, with its joints.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The profile, wheel paths named.
    pub profile: MeasuredProfile,
    /// What reading it did.
    pub provenance: Provenance,
    /// The joints, their sides resolved.
    pub joints: Vec<JointSpec>,
    /// Warnings of the reading (a sample interval above what IRI wants).
    pub warnings: Vec<String>,
}

impl AssessPlan {
    /// Reads `path` and parses `joints` (`STATION[:before|after]`, at least one).
    pub fn load(&self, path: &Path, joints: &[String]) -> Result<Loaded> {
        if joints.is_empty() {
            return Err(Error::invalid(
                "joint",
                "give the station of at least one joint (e.g. `joint` 100 or `joint` 3+28.08:after)",
            ));
        }
        let joints = joints
            .iter()
            .map(|s| parse_joint("joint", s, self.default_side))
            .collect::<Result<Vec<_>>>()?;
        let (mut profile, provenance) = MeasuredProfile::read_with(path, &self.options.read)?;
        profile.name_wheel_paths(self.left.as_deref(), self.right.as_deref())?;
        let o = &self.options;
        let given = |v: f64, default: f64| (v != default).then_some(v);
        let d = super::Options::default();
        let feet = crate::roughness::iri::feet_warning;
        let warnings = crate::roughness::iri::spacing_warning(profile.dx_m)
            .into_iter()
            .chain(feet("base_length", given(o.base_length_m, d.base_length_m)))
            .chain(feet(
                "straightedge",
                given(o.straightedge_m, d.straightedge_m),
            ))
            .chain(feet(
                "moving_average",
                given(o.moving_average_m, d.moving_average_m),
            ))
            .collect();
        Ok(Loaded {
            profile,
            provenance,
            joints,
            warnings,
        })
    }
}

impl Loaded {
    /// Every joint in every direction of the plan (docs/model.md §8).
    pub fn assess(&self, plan: &AssessPlan) -> Result<Vec<JointAssessment>> {
        super::assess(
            &self.profile,
            &self.joints,
            &plan.template,
            &plan.criteria()?,
            &plan.options,
        )
    }

    /// Every joint and direction under the fleet of `fleet_file`
    /// (docs/model.md §9.4), on `threads` workers (all cores without).
    pub fn assess_fleet(
        &self,
        plan: &AssessPlan,
        fleet_file: &Path,
        percentile: f64,
        threads: Option<usize>,
    ) -> Result<Vec<JointFleet>> {
        let fleet =
            crate::fleet::Fleet::from_toml_file(fleet_file, &plan.template.preset_params())?;
        let pool = crate::parallel::pool(threads)?;
        assess_fleet(
            &self.profile,
            &self.joints,
            &plan.template,
            &plan.criteria()?,
            &plan.options,
            &fleet,
            percentile,
            Some(&pool),
        )
    }
}
