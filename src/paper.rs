//! The reference paper's cases, defined once and reused by tests, benches,
//! examples and commands ("Calculation Results": the paper-truck at
//! 33.33 m/s driving down; SPEC §1, §2).

use crate::scenario::Scenario;

/// Case I of the worked example: a 10 mm step, level deck, on the paper's
/// compliant approach roadway k = 6e6 N/m.
pub fn case_one_step() -> Scenario {
    Scenario {
        approach: Some("step".into()),
        step_m: Some(0.01),
        deck_slope: Some(0.0),
        roadway_stiffness_n_m: Some(6e6),
        speed_m_s: Some(33.33),
        ..Default::default()
    }
}

/// Case I on a rigid roadway (Table 2's "infinite" roadway).
pub fn case_one_step_rigid() -> Scenario {
    Scenario {
        roadway_stiffness_n_m: None,
        ..case_one_step()
    }
}

/// Case II of the worked example: a 10 m approach slab at Δi = 0.5 %.
pub fn case_two_slab() -> Scenario {
    Scenario {
        approach: Some("slab".into()),
        slab_slope: Some(0.005),
        slab_length_m: Some(10.0),
        deck_slope: Some(0.0),
        speed_m_s: Some(33.33),
        duration_s: Some(8.0),
        ..Default::default()
    }
}
