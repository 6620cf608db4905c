//! Linear time-invariant systems (docs/model.md §3): the state-space form
//! of a second-order model, its exact discretisation for a piecewise-linear
//! input (`discrete`), its real modal form and the blocked modal recurrences
//! (`modal`, run over many steps in `modal_run`), and exact modal steps of any length without transcendental
//! calls (`partial`). Nothing here knows about roads or contact: the vehicle solver
//! (`solver`) and the ISO 2631 weighting filters (`comfort`) both build on it.

pub mod balance;
pub mod discrete;
pub mod modal;
pub mod modal_run;
pub mod octets;
pub mod partial;
pub mod simd;
pub mod state_space;

pub use discrete::Step;
pub use state_space::StateSpace;

/// The most samples one simulation records (50 million: 14 h at 1 ms).
pub const MAX_SAMPLES: usize = 50_000_000;

/// A continuous linear filter of the rider acceleration, appended to the
/// vehicle's state space so that its output is exact (docs/model.md, "Exact
/// frequency weighting"): `ẋf = af·xf + bf·a`, `y = cf·xf + df·a`.
#[derive(Debug, Clone, PartialEq)]
pub struct RiderFilter {
    /// A name for the output (e.g. the weighting's, `Wk`).
    pub name: String,
    /// State matrix (nf × nf), 1/s.
    pub af: nalgebra::DMatrix<f64>,
    /// Input column (nf × 1).
    pub bf: nalgebra::DMatrix<f64>,
    /// Output row (1 × nf).
    pub cf: nalgebra::DMatrix<f64>,
    /// Feedthrough.
    pub df: f64,
}
