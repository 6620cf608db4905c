//! The metrics of one run (docs/model.md §4) and their sentences.

/// The metrics of one run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunMetrics {
    /// Largest tire force over tires and time (static load included), N.
    pub max_tire_force_n: f64,
    /// Largest force of each tire, front to rear, N.
    pub tire_max_force_n: Vec<f64>,
    /// Smallest force of each tire, N (negative: lift-off).
    pub tire_min_force_n: Vec<f64>,
    /// Static load of each tire, N.
    pub tire_static_force_n: Vec<f64>,
    /// Largest |unweighted rider acceleration|, m/s².
    pub peak_rider_acceleration_m_s2: f64,
    /// Whether a wheel left the road (unilateral contact) or — with the
    /// linear tire — a tire force went negative (the model no longer holds).
    pub lift_off: bool,
    /// The tire contact model: `unilateral` or `linear` (docs/model.md §2.3).
    pub tire_contact: crate::solver::TireContact,
    /// Time each wheel spent off the road, front to rear, s (0 with the linear tire).
    pub airborne_time_s: Vec<f64>,
    /// Number of take-offs of each wheel.
    pub take_offs: Vec<usize>,
    /// When each wheel first left the road, s (`None`: never).
    pub first_take_off_s: Vec<Option<f64>>,
    /// When each wheel last landed, s (`None`: never).
    pub last_landing_s: Vec<Option<f64>>,
    /// The largest impact of each wheel: the first peak of its force after
    /// a landing, N, largest over its landings (`None`: never landed).
    pub max_landing_force_n: Vec<Option<f64>>,
    /// The smallest `F_lin,i / P_i` over tires and the crossing, with
    /// `F_lin` the force the tire would carry if it could pull (docs/model.md
    /// §2.3): negative once a wheel leaves the road. The no-lift-off
    /// criterion's margin; it varies continuously with the settlement.
    pub contact_margin: f64,
    /// MTVV of the weighted rider acceleration, m/s².
    pub mtvv_m_s2: f64,
    /// When the MTVV occurs, s.
    pub mtvv_time_s: f64,
    /// Vibration frequency (peak of the unweighted amplitude spectrum), Hz.
    pub frequency_hz: f64,
    /// Overall RMS of the weighted acceleration, m/s².
    pub rms_m_s2: f64,
    /// Vibration dose value, m/s^1.75.
    pub vdv_m_s1_75: f64,
    /// Peak |weighted acceleration| / RMS.
    pub crest_factor: f64,
    /// Motion sickness dose value (Wf), m/s^1.5, when computed.
    pub msdv_m_s1_5: Option<f64>,
    /// ISO 2631-1 comfort reaction of the MTVV.
    pub comfort: String,
    /// The weighting used (`Wk`, …, or `none`).
    pub weighting: String,
    /// Record length, s.
    pub duration_s: f64,
    /// Sampling interval, s.
    pub dt_s: f64,
}

impl RunMetrics {
    /// Whether a wheel leaves the road under unilateral contact (the
    /// response is then not affine in the road): a take-off in a
    /// simulation, or a linear tire force below zero in a superposed run
    /// ([`Evaluator::combine`]), which records no contact events.
    pub fn lift_off_unilateral(&self) -> bool {
        self.tire_contact == crate::solver::TireContact::Unilateral && self.lift_off
    }

    /// One sentence on the run's validity as to tire contact: which model,
    /// and whether (and how long) a wheel left the road — or, with the linear
    /// tire, pulled on it (docs/model.md §2.3).
    pub fn contact_sentence(&self) -> String {
        let names = ["front", "rear"];
        let name = |i: usize| names.get(i).copied().unwrap_or("a");
        if self.tire_contact == crate::solver::TireContact::Unilateral {
            let hops: Vec<String> = (0..self.take_offs.len())
                .filter(|&i| self.take_offs[i] > 0)
                .map(|i| {
                    format!(
                        "the {} wheel leaves the road for {:.1} ms",
                        name(i),
                        self.airborne_time_s[i] * 1e3
                    )
                })
                .collect();
            if hops.is_empty() {
                "Every wheel stays on the road (unilateral tire contact).".into()
            } else {
                format!(
                    "Here {} (unilateral tire contact: the result includes the wheel hop).",
                    hops.join(" and ")
                )
            }
        } else if self.lift_off {
            let (i, f) = self
                .tire_min_force_n
                .iter()
                .copied()
                .enumerate()
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap_or((0, f64::NAN));
            format!(
                "Warning: with the linear tire the {} tire force goes to {:.1} kN — the road pulls the wheel down, \
                 which no tire does; the result is outside the model (use unilateral tire contact, or the no-lift-off criterion).",
                name(i),
                f / 1e3
            )
        } else {
            "Every tire force stays positive (linear tire).".into()
        }
    }
}
