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

/// `f(vehicle, msdv, basis)` for every preset's modal basis of Case II
/// with Wk, and with Wf too (`msdv`): the bases the modal kernels run.
pub fn for_each_modal_basis(mut f: impl FnMut(&str, bool, &bridgebump::solver::ModalData)) {
    for vehicle in ["five-dof", "half-car", "three-dof", "quarter-car"] {
        for msdv in [false, true] {
            let sc = bridgebump::scenario::Scenario {
                vehicle: Some(vehicle.into()),
                ..bridgebump::paper::case_two_slab()
            };
            let ev = sc.resolve().unwrap().evaluator(msdv).unwrap();
            let md = ev.model.config(0).modal.as_ref().expect("a modal basis");
            f(vehicle, msdv, md);
        }
    }
}

/// `steps` steps of `md`'s modal recurrence through `outs` by `run`, from
/// arbitrary states and inputs (sines of the state's index) and affine
/// outputs `a + j·d` from j = 5: `[y, ζ, s]` after it (y with 8 doubles of
/// the kernels' slack past the last step).
pub fn modal_run_of(
    md: &bridgebump::solver::ModalData,
    outs: &bridgebump::lti::modal::ModalOutputs,
    steps: usize,
    run: impl FnOnce(bridgebump::lti::modal_run::ModalRun<'_>),
) -> [Vec<f64>; 3] {
    let (np, n_out) = (md.basis.np, outs.n_outputs());
    let wave =
        |k: usize, f: f64| -> Vec<f64> { (0..np).map(|i| ((i + k) as f64 * f).sin()).collect() };
    let a: Vec<f64> = (0..n_out).map(|r| 0.3 - r as f64).collect();
    let d: Vec<f64> = (0..n_out).map(|r| 1e-3 * (r as f64 - 1.5)).collect();
    let (mut zeta, mut s, ds) = (wave(1, 0.7), wave(2, 1.3), wave(3, 0.1));
    let mut y = vec![0.0; steps * n_out + 8];
    let octets = outs.octets(&md.step);
    run(bridgebump::lti::modal_run::ModalRun {
        st: &md.step,
        outs,
        zeta: &mut zeta,
        s: &mut s,
        ds: &ds,
        affine: bridgebump::lti::modal::AffineOutputs {
            a: &a,
            d: &d,
            j0: 5.0,
        },
        octets: octets.as_ref(),
        n_out,
        n_steps: steps,
        y: &mut y,
    });
    [y, zeta, s]
}
