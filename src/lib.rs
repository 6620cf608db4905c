//! bridgebump — allowable differential settlement at bridge approaches.
//!
//! A vehicle model ([`vehicle`]) drives over an approach profile
//! ([`profile`]); the motion is solved exactly ([`solver`]); the rider's
//! acceleration is weighted per ISO 2631-1 ([`comfort`]). Definitions of every
//! quantity: `SPEC.md` (shared design notes), summarised in the README.

pub mod comfort;
pub mod design;
pub mod error;
pub mod io;
pub mod modes;
pub mod paper;
pub mod profile;
pub mod report;
pub mod ride;
pub mod scenario;
pub mod solver;
pub mod vehicle;

pub use error::{Error, Result};
