//! The axes of a sweep as given — `START:STOP:COUNT`, `a,b,c` or a list —
//! by the command line's flags or the Python package's keywords (the same
//! names: `speeds`, `speeds_kmh`, `steps`, `slab_slopes`, `slab_lengths`,
//! `vehicles`), resolved into a [`Grid`] (docs/model.md §5).

use super::sweep::{Grid, parse_axis_with_units};
use crate::error::{Error, Result};
use crate::units;
use crate::units::Kind;
use crate::vehicle::VehicleKind;
use serde::Deserialize;

/// The axes of a sweep, each optional (unset: the scenario's one value).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSettings {
    /// Speeds, m/s.
    #[serde(default, deserialize_with = "units::de::axis")]
    pub speeds: Option<String>,
    /// Speeds, km/h.
    #[serde(default, deserialize_with = "units::de::axis")]
    pub speeds_kmh: Option<String>,
    /// Step heights, m (Case I).
    #[serde(default, deserialize_with = "units::de::axis")]
    pub steps: Option<String>,
    /// Slab slopes (Case II).
    #[serde(default, deserialize_with = "units::de::axis")]
    pub slab_slopes: Option<String>,
    /// Slab lengths, m (Case II).
    #[serde(default, deserialize_with = "units::de::axis")]
    pub slab_lengths: Option<String>,
    /// Vehicles, comma-separated.
    #[serde(default, deserialize_with = "units::de::axis")]
    pub vehicles: Option<String>,
}

impl GridSettings {
    /// The grid; `allowable` (solving each point for its allowable value)
    /// refuses step and slope axes, which are what it solves for.
    pub fn grid(&self, allowable: bool) -> Result<Grid> {
        // Values may carry units (`40mph:75mph:8`, `10ft,20ft`); a plain
        // number is in the axis's unit.
        let axis = |key: &str, v: &Option<String>, kind: Kind, plain: f64| -> Result<Vec<f64>> {
            Ok(match v {
                Some(s) => parse_axis_with_units(key, s, kind, plain)?,
                None => Vec::new(),
            })
        };
        let mut speeds = axis("speeds", &self.speeds, Kind::Speed, 1.0)?;
        if self.speeds_kmh.is_some() {
            if !speeds.is_empty() {
                return Err(Error::invalid(
                    "speeds_kmh",
                    "give either `speeds` or `speeds_kmh`, not both",
                ));
            }
            speeds = axis("speeds_kmh", &self.speeds_kmh, Kind::Speed, 1.0 / 3.6)?;
        }
        let vehicles = match &self.vehicles {
            Some(s) => s
                .split(',')
                .map(|v| VehicleKind::parse("vehicles", v.trim()))
                .collect::<Result<Vec<_>>>()?,
            None => Vec::new(),
        };
        let grid = Grid {
            vehicles,
            slab_lengths_m: axis("slab_lengths", &self.slab_lengths, Kind::Length, 1.0)?,
            steps_m: axis("steps", &self.steps, Kind::Length, 1.0)?,
            slab_slopes: axis("slab_slopes", &self.slab_slopes, Kind::Slope, 1.0)?,
            speeds_m_s: speeds,
        };
        if allowable && (!grid.steps_m.is_empty() || !grid.slab_slopes.is_empty()) {
            return Err(Error::invalid(
                "allowable",
                "the step or slab slope is what `allowable` solves for; drop `steps`/`slab_slopes`",
            ));
        }
        Ok(grid)
    }
}
