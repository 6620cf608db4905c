//! Helpers shared by the library's integration tests (like diffsol's
//! `test_models/`): how a test drives a vehicle over a road.
#![allow(dead_code)]

use bridgebump::profile::{Direction, Profile};
use bridgebump::solver::{Drive, StepImpulse, TireContact};

/// A drive over `profile` in `dir` at `speed_m_s`, the front wheel
/// `lead_in_m` before its first breakpoint at t = 0, for `duration_s` (or
/// the solver's default record), with the tire damper's impulse at a road
/// jump included (the exact model) and the tire contact `contact`.
pub fn drive(
    profile: &Profile,
    dir: Direction,
    speed_m_s: f64,
    lead_in_m: f64,
    duration_s: Option<f64>,
    contact: TireContact,
) -> Drive {
    Drive {
        travel: profile.travel(dir),
        speed_m_s,
        lead_in_m,
        duration_s,
        step_impulse: StepImpulse::Include,
        tire_contact: contact,
    }
}
