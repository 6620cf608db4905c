//! Ride indices of measured longitudinal profiles (a room beside
//! [`crate::profile`]): the International Roughness Index per ASTM E1926 /
//! Sayers (World Bank Technical Paper 46), the quarter-car "Golden Car"
//! simulated at 80 km/h over the profile's slope.

pub mod indices;
pub mod iri;
