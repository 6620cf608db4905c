//! One vehicle, preset or described (docs/model.md §1): what a fleet class
//! or a crossing carries, read and changed by parameter symbol alike.

use super::description::{self, Description};
use super::{Multibody, VehicleKind, VehicleParams};
use crate::error::Result;
use std::sync::Arc;

/// A vehicle: one of the paper truck's models with its parameters, or a
/// description (shipped, like `golden-car`, or a user's file).
#[derive(Debug, Clone, PartialEq)]
pub enum Vehicle {
    /// A model of [`VehicleKind`] built from the paper's parameters.
    Preset {
        /// The model.
        kind: VehicleKind,
        /// Its parameters.
        params: VehicleParams,
    },
    /// A described vehicle (docs/model.md §1.2).
    Described(Arc<Description>),
}

impl Vehicle {
    /// The preset or shipped description called `name`, the paper models
    /// with `base` as their parameters; `what` names the key on error.
    pub fn named(what: &str, name: &str, base: &VehicleParams) -> Result<Vehicle> {
        if let Some(d) = description::builtin(name) {
            return Ok(Vehicle::Described(Arc::new(d)));
        }
        Vehicle::preset(VehicleKind::parse(what, name)?, base)
    }

    /// The paper model `kind` with the parameters `params`, checked for it.
    pub fn preset(kind: VehicleKind, params: &VehicleParams) -> Result<Vehicle> {
        params.validate(kind)?;
        Ok(Vehicle::Preset {
            kind,
            params: *params,
        })
    }

    /// The name reports print (`five-dof`, `golden-car`, a description's).
    pub fn name(&self) -> &str {
        match self {
            Vehicle::Preset { kind, .. } => kind.name(),
            Vehicle::Described(d) => &d.name,
        }
    }

    /// A parameter by symbol (`m`, `k3`; `sprung.mass_kg` for a description).
    pub fn get(&self, symbol: &str) -> Option<f64> {
        match self {
            Vehicle::Preset { params, .. } => params.get(symbol),
            Vehicle::Described(d) => d.get(symbol),
        }
    }

    /// Sets a parameter by symbol and checks the vehicle; `what` names the key.
    pub fn set(&mut self, what: &str, symbol: &str, value: f64) -> Result<()> {
        match self {
            Vehicle::Preset { kind, params } => {
                params.set(what, symbol, value)?;
                params.validate(*kind).map_err(|e| under(what, e))
            }
            Vehicle::Described(d) => Arc::make_mut(d).set(what, symbol, value),
        }
    }

    /// Sets a parameter whose value was checked already (a fleet's sampled
    /// value inside its checked range), without checking the vehicle;
    /// whether `symbol` is one of its parameters. [`Vehicle::check`] then
    /// checks the vehicle once.
    pub fn assign(&mut self, symbol: &str, value: f64) -> bool {
        match self {
            Vehicle::Preset { params, .. } => params.set("", symbol, value).is_ok(),
            Vehicle::Described(d) => Arc::make_mut(d).assign(symbol, value),
        }
    }

    /// Checks the vehicle (for a description: every tire still presses on
    /// the road); `what` names it on error.
    pub fn check(&self, what: &str) -> Result<()> {
        match self {
            Vehicle::Preset { kind, params } => params.validate(*kind),
            Vehicle::Described(d) => d.validate(""),
        }
        .map_err(|e| under(what, e))
    }

    /// The multibody model.
    pub fn multibody(&self) -> Multibody {
        match self {
            Vehicle::Preset { kind, params } => Multibody::preset(*kind, params),
            Vehicle::Described(d) => d.multibody(),
        }
    }

    /// The unit of a parameter symbol: the paper's table, or a description
    /// symbol's suffix (`_kg`, `_kg_m2`, `_n_m`, `_n_s_m`).
    pub fn unit_of(symbol: &str) -> &'static str {
        if let Some((_, u)) = super::PARAM_NAMES.iter().find(|(n, _)| *n == symbol) {
            return u;
        }
        match symbol.rsplit_once('.').map(|(_, f)| f) {
            Some("mass_kg") => "kg",
            Some("inertia_kg_m2") => "kg·m²",
            Some("k_n_m") => "N/m",
            Some("c_n_s_m") => "N·s/m",
            _ => "",
        }
    }
}

/// A parameter's error `e` under the key `what` (a fleet class's
/// `vehicles[2].set.k3`), the parameter named by its symbol inside:
/// `what: k3: must be > 0`.
fn under(what: &str, e: crate::error::Error) -> crate::error::Error {
    use crate::error::Error;
    match e {
        Error::Invalid { name, message } => {
            let symbol = name.strip_prefix("set.").unwrap_or(&name);
            Error::invalid(what, format!("{symbol}: {message}"))
        }
        other => Error::invalid(what, other.to_string()),
    }
}
