//! Vehicle models (docs/model.md §1): the paper's parameters, a generic description of
//! a linear multibody vehicle (rigid bodies with bounce and optional pitch,
//! spring–damper links between points at lever arms, tires), and its assembly
//! into mass, damping and stiffness matrices with road-input matrices.
//!
//! A model is data: [`Multibody`] lists bodies, links and tires; the four
//! presets of [`VehicleKind`] are built from [`VehicleParams`].

mod choice;
pub mod description;

pub use choice::Vehicle;

use crate::error::{Error, Result, nearest};
use nalgebra::{DMatrix, DVector};

/// Gravitational acceleration, m/s² (docs/model.md §1).
pub const G_M_S2: f64 = 9.81;

/// The vehicle models of docs/model.md §1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VehicleKind {
    /// Rider, front axle, rear axle, sprung mass bounce and pitch (paper Fig. 3, eqs. 1–5).
    FiveDof,
    /// `five-dof` without seat and rider.
    HalfCar,
    /// Rider, sprung portion `m4 = m·b/L`, front axle (paper Fig. 8).
    ThreeDof,
    /// `three-dof` without seat and rider.
    QuarterCar,
}

impl VehicleKind {
    /// All kinds, in the order the CLI lists them.
    pub const ALL: [VehicleKind; 4] = [
        VehicleKind::FiveDof,
        VehicleKind::HalfCar,
        VehicleKind::ThreeDof,
        VehicleKind::QuarterCar,
    ];

    /// The name users type (`five-dof`, …).
    pub fn name(self) -> &'static str {
        match self {
            VehicleKind::FiveDof => "five-dof",
            VehicleKind::HalfCar => "half-car",
            VehicleKind::ThreeDof => "three-dof",
            VehicleKind::QuarterCar => "quarter-car",
        }
    }

    /// Parses a name; `what` is the setting's key reported on error.
    pub fn parse(what: &str, s: &str) -> Result<Self> {
        let names: Vec<&str> = Self::ALL.iter().map(|k| k.name()).collect();
        Self::ALL
            .iter()
            .copied()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                let hint = nearest(s, &names)
                    .map(|n| format!(" (did you mean {n}?)"))
                    .unwrap_or_default();
                Error::invalid(
                    what,
                    format!(
                        "unknown vehicle '{s}'{hint}; expected one of {}",
                        names.join(", ")
                    ),
                )
            })
    }

    /// Whether the model carries a seat and rider (DOF `y1`).
    pub fn has_rider(self) -> bool {
        matches!(self, VehicleKind::FiveDof | VehicleKind::ThreeDof)
    }
}

/// The paper's vehicle parameters (docs/model.md §1), SI units, by the paper's symbols.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleParams {
    /// Rider mass m1, kg.
    pub m1: f64,
    /// Front unsprung mass m2, kg.
    pub m2: f64,
    /// Rear unsprung mass m3, kg.
    pub m3: f64,
    /// Sprung mass m, kg.
    pub m: f64,
    /// Pitch moment of inertia J of the sprung mass, kg·m² (0 allowed: massless pitch).
    pub j: f64,
    /// Seat stiffness k1, N/m.
    pub k1: f64,
    /// Front suspension stiffness k2, N/m.
    pub k2: f64,
    /// Front tire stiffness k3, N/m.
    pub k3: f64,
    /// Rear suspension stiffness k4, N/m.
    pub k4: f64,
    /// Rear tire stiffness k5, N/m.
    pub k5: f64,
    /// Seat damping c1, N·s/m.
    pub c1: f64,
    /// Front suspension damping c2, N·s/m.
    pub c2: f64,
    /// Front tire damping c3, N·s/m.
    pub c3: f64,
    /// Rear suspension damping c4, N·s/m.
    pub c4: f64,
    /// Rear tire damping c5, N·s/m.
    pub c5: f64,
    /// Seat lever arm a (forward of the centre of mass), m.
    pub a: f64,
    /// Rear axle lever arm b (behind the centre of mass), m.
    pub b: f64,
    /// Front axle lever arm d (forward of the centre of mass), m.
    pub d: f64,
}

/// The largest magnitude a stiffness or damping may be given (far beyond
/// any road vehicle — a 1e10 N/m tire on a 500 kg axle is a 700 Hz mode —
/// and well inside what the solver resolves: at 1e30 N/m its modes lose
/// every digit, at 1e100 the search for them does not end): 1e10 N/m,
/// 1e9 N·s/m. Masses, inertia and lengths overflow detectably instead.
pub fn param_max(unit: &str) -> Option<f64> {
    match unit {
        "N/m" => Some(1e10),
        "N·s/m" => Some(1e9),
        _ => None,
    }
}

/// Parameter names as users type them, with their units, in paper order.
pub const PARAM_NAMES: [(&str, &str); 18] = [
    ("m1", "kg"),
    ("m2", "kg"),
    ("m3", "kg"),
    ("m", "kg"),
    ("J", "kg·m²"),
    ("k1", "N/m"),
    ("k2", "N/m"),
    ("k3", "N/m"),
    ("k4", "N/m"),
    ("k5", "N/m"),
    ("c1", "N·s/m"),
    ("c2", "N·s/m"),
    ("c3", "N·s/m"),
    ("c4", "N·s/m"),
    ("c5", "N·s/m"),
    ("a", "m"),
    ("b", "m"),
    ("d", "m"),
];

impl Default for VehicleParams {
    fn default() -> Self {
        Self::paper_truck()
    }
}

impl VehicleParams {
    /// The `paper-truck` preset: the paper's "Calculation Results" parameters
    /// (J = 37432 kg·m² as in its parameter list; docs/model.md §6).
    pub fn paper_truck() -> Self {
        VehicleParams {
            m1: 46.0,
            m2: 480.0,
            m3: 945.0,
            m: 7885.0,
            j: 37432.0,
            k1: 2100.0,
            k2: 95e4,
            k3: 48e4,
            k4: 17e4,
            k5: 190e4,
            c1: 1.8e3,
            c2: 7e3,
            c3: 2e3,
            c4: 14e3,
            c5: 3e3,
            a: 0.5,
            b: 1.5,
            d: 2.0,
        }
    }

    fn slot(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "m1" => &mut self.m1,
            "m2" => &mut self.m2,
            "m3" => &mut self.m3,
            "m" => &mut self.m,
            "J" => &mut self.j,
            "k1" => &mut self.k1,
            "k2" => &mut self.k2,
            "k3" => &mut self.k3,
            "k4" => &mut self.k4,
            "k5" => &mut self.k5,
            "c1" => &mut self.c1,
            "c2" => &mut self.c2,
            "c3" => &mut self.c3,
            "c4" => &mut self.c4,
            "c5" => &mut self.c5,
            "a" => &mut self.a,
            "b" => &mut self.b,
            "d" => &mut self.d,
            _ => return None,
        })
    }

    /// The value of a parameter by its paper symbol.
    pub fn get(&self, name: &str) -> Option<f64> {
        let mut copy = *self;
        copy.slot(name).map(|v| *v)
    }

    /// Sets a parameter by its paper symbol (`J`, `k3`, …); `what` names the
    /// setting's key for errors. Unknown names get a suggestion.
    pub fn set(&mut self, what: &str, name: &str, value: f64) -> Result<()> {
        let names: Vec<&str> = PARAM_NAMES.iter().map(|(n, _)| *n).collect();
        let Some(slot) = self.slot(name) else {
            let hint = if name == "m4" {
                " (m4 is derived as m·b/L; set m, b or d)".to_string()
            } else {
                nearest(name, &names)
                    .map(|n| format!(" (did you mean {n}?)"))
                    .unwrap_or_default()
            };
            return Err(Error::invalid(
                what,
                format!(
                    "unknown parameter '{name}'{hint}; parameters are {}",
                    names.join(", ")
                ),
            ));
        };
        if !value.is_finite() {
            return Err(Error::invalid(
                what,
                format!("{name} must be finite, got {value}"),
            ));
        }
        let unit = PARAM_NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map_or("", |(_, u)| *u);
        if let Some(max) = param_max(unit)
            && value.abs() > max
        {
            return Err(Error::invalid(
                what,
                format!(
                    "{name} = {value:e} {unit} is beyond any road vehicle (at most {max:e} {unit}; \
                     beyond it the modes are not finite or not resolved)"
                ),
            ));
        }
        *slot = value;
        Ok(())
    }

    /// Checks physical validity for `kind`: masses and stiffnesses > 0
    /// (J ≥ 0), damping ≥ 0, lever arms ≥ 0 with a wheelbase b + d > 0. An
    /// error names the parameter by its setting's key (`set.k3`).
    pub fn validate(&self, kind: VehicleKind) -> Result<()> {
        let chk = |name: &str, v: f64, allow_zero: bool| -> Result<()> {
            let key = format!("set.{name}");
            if !v.is_finite() {
                return Err(Error::invalid(key, format!("must be finite, got {v}")));
            }
            if v < 0.0 || (!allow_zero && v == 0.0) {
                let rel = if allow_zero { ">= 0" } else { "> 0" };
                return Err(Error::invalid(key, format!("must be {rel}, got {v}")));
            }
            Ok(())
        };
        let rider = kind.has_rider();
        let half = matches!(kind, VehicleKind::FiveDof | VehicleKind::HalfCar);
        chk("m", self.m, false)?;
        chk("m2", self.m2, false)?;
        chk("k2", self.k2, false)?;
        chk("k3", self.k3, false)?;
        chk("c2", self.c2, true)?;
        chk("c3", self.c3, true)?;
        chk("b", self.b, true)?;
        chk("d", self.d, true)?;
        if self.b + self.d <= 0.0 {
            return Err(Error::invalid(
                "set.b",
                "the wheelbase L = b + d must be > 0",
            ));
        }
        if rider {
            chk("m1", self.m1, false)?;
            chk("k1", self.k1, false)?;
            chk("c1", self.c1, true)?;
            chk("a", self.a, true)?;
        }
        if half {
            chk("m3", self.m3, false)?;
            chk("J", self.j, true)?;
            chk("k4", self.k4, false)?;
            chk("k5", self.k5, false)?;
            chk("c4", self.c4, true)?;
            chk("c5", self.c5, true)?;
        }
        Ok(())
    }

    /// Wheelbase L = b + d, m.
    pub fn wheelbase_m(&self) -> f64 {
        self.b + self.d
    }

    /// Static wheel loads, N, front to rear (docs/model.md §1: eqs. 6–7 without the
    /// dynamic part; `(m1 + m4 + m2)·g` for the three-dof model).
    pub fn static_loads_n(&self, kind: VehicleKind) -> Vec<f64> {
        let l = self.wheelbase_m();
        let m1 = if kind.has_rider() { self.m1 } else { 0.0 };
        match kind {
            VehicleKind::FiveDof | VehicleKind::HalfCar => vec![
                G_M_S2 / l * (self.b * (m1 + self.m) + self.a * m1) + self.m2 * G_M_S2,
                G_M_S2 / l * (self.d * (m1 + self.m) - self.a * m1) + self.m3 * G_M_S2,
            ],
            VehicleKind::ThreeDof | VehicleKind::QuarterCar => {
                vec![(m1 + self.m * self.b / l + self.m2) * G_M_S2]
            }
        }
    }
}

/// A rigid body: a bounce DOF and, with `inertia_kg_m2`, a pitch DOF about its
/// centre of mass.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name of the bounce DOF (the paper's symbol: `y1`, `y`, …).
    pub bounce: String,
    /// Mass, kg (> 0, or 0 for a massless node).
    pub mass_kg: f64,
    /// Name and moment of inertia (kg·m², ≥ 0) of the pitch DOF, if any.
    pub pitch: Option<(String, f64)>,
}

/// A point on a body: its vertical displacement is `y − lever_m·φ` (docs/model.md §1:
/// seat at `y − a·φ`, front at `y − d·φ`, rear at `y + b·φ`; the lever is
/// positive forward).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Index into [`Multibody::bodies`].
    pub body: usize,
    /// Lever arm forward of the body's centre of mass, m.
    pub lever_m: f64,
}

/// A spring and damper in parallel between two points.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Upper end (e.g. the sprung body).
    pub upper: Point,
    /// Lower end (e.g. the axle).
    pub lower: Point,
    /// Stiffness, N/m.
    pub k_n_m: f64,
    /// Damping, N·s/m.
    pub c_n_s_m: f64,
}

/// A tire: a spring and damper from a point (the axle) to the road.
#[derive(Debug, Clone, PartialEq)]
pub struct Tire {
    /// Name (`front`, `rear`).
    pub name: String,
    /// The axle point it hangs from.
    pub axle: Point,
    /// Tire stiffness, N/m.
    pub k_n_m: f64,
    /// Tire damping, N·s/m.
    pub c_n_s_m: f64,
    /// Distance behind the front tire, m (front 0, rear L).
    pub behind_front_m: f64,
    /// Static wheel load, N (docs/model.md §1).
    pub static_load_n: f64,
    /// Wheel radius, m, for the rolling-circle envelope (docs/model.md §2.4).
    pub radius_m: f64,
    /// Contact (footprint) length, m, for the footprint envelope.
    pub footprint_length_m: f64,
}

/// Radius of the paper truck's tires, m: an 11R22.5 / 295/75R22.5 truck
/// tire is 1.05 m in diameter (its static loaded radius is about 0.49 m).
pub const TRUCK_TIRE_RADIUS_M: f64 = 0.5;
/// Contact length of the paper truck's tires, m: the chord `2√(2Rδ)` of a
/// 0.5 m wheel at a typical heavy-truck tire deflection δ ≈ 22 mm.
pub const TRUCK_FOOTPRINT_LENGTH_M: f64 = 0.3;

/// A linear multibody vehicle: the data from which M, C, K and the road-input
/// matrices are assembled.
#[derive(Debug, Clone, PartialEq)]
pub struct Multibody {
    /// Bodies; their DOFs are numbered in this order (bounce, then pitch).
    pub bodies: Vec<Body>,
    /// Suspension and seat links.
    pub links: Vec<Link>,
    /// Tires, front to rear.
    pub tires: Vec<Tire>,
    /// The point whose vertical acceleration is the rider's (the rider's body,
    /// or the seat point `y − a·φ` for models without a rider).
    pub rider: Point,
}

/// How a tire meets the road in one configuration (docs/model.md §2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Contact {
    /// Tire straight on a rigid surface: `k_t`, `c_t`.
    Rigid,
    /// Tire in series with a compliant roadway with the same time constant
    /// (`c/c_t = k/k_t`, or no roadway damping given):
    /// `k_t' = n/(n+1)·k_t`, `c_t' = n/(n+1)·c_t`, n = k/k_t (paper eqs. 31–32).
    Series {
        /// Roadway stiffness k, N/m.
        k_n_m: f64,
    },
    /// Tire and roadway as two spring–damper elements in series with a
    /// massless node between them (one first-order state).
    Node {
        /// Roadway stiffness k, N/m.
        k_n_m: f64,
        /// Roadway damping c, N·s/m.
        c_n_s_m: f64,
    },
    /// The wheel has left the road (unilateral contact, docs/model.md §2.3):
    /// the tire's spring and damper are out of the system and its road
    /// input channel carries the constant unit `γ = 1` through which the
    /// axle feels `−P_i` (in the equilibrium coordinates the tire's force
    /// deviation is −P_i). `k_n_m` and `c_n_s_m` are the element the
    /// wheel lands on (the tire, or tire and roadway in series), used only
    /// to watch for the landing.
    Airborne {
        /// Stiffness of the element the wheel lands on, N/m.
        k_n_m: f64,
        /// Damping of the element the wheel lands on, N·s/m.
        c_n_s_m: f64,
    },
}

/// One spring–damper element of the assembled model, kept so that forces can
/// be read out: it acts between two DOF combinations (`upper`, `lower`) or a
/// DOF combination and the road under tire `road`.
#[derive(Debug, Clone)]
pub(crate) struct Element {
    pub upper: DVector<f64>,
    pub lower: Option<DVector<f64>>,
    pub road: Option<usize>,
    pub k: f64,
    pub c: f64,
    /// For an airborne tire: its static load P_i, N (the constant force
    /// `−P_i·γ` on the axle); 0 in contact.
    pub gravity_n: f64,
}

/// The assembled second-order model `M q̈ + C q̇ + K q = Bk ξ + Bc ξ̇`, with q
/// the DOFs (vehicle DOFs first, then any massless roadway nodes) and ξ the
/// road heights under the tires.
#[derive(Debug, Clone)]
pub struct SecondOrder {
    /// DOF names (paper symbols; `w_front` etc. for roadway nodes).
    pub dof_names: Vec<String>,
    /// Diagonal of the mass matrix (kg or kg·m²); zeros mark massless DOFs.
    pub mass: DVector<f64>,
    /// Damping matrix, N·s/m.
    pub c: DMatrix<f64>,
    /// Stiffness matrix, N/m.
    pub k: DMatrix<f64>,
    /// Road displacement input matrix (n × tires).
    pub bk: DMatrix<f64>,
    /// Road velocity input matrix (n × tires).
    pub bc: DMatrix<f64>,
    /// For each tire: the displacement row of its axle and of its contact
    /// point (a node DOF, or None when the contact is the road itself), and
    /// the tire's effective k and c between them.
    pub(crate) tire_elements: Vec<Element>,
    /// The rider point's displacement row.
    pub rider_row: DVector<f64>,
    /// Number of vehicle DOFs (without roadway nodes).
    pub n_vehicle_dofs: usize,
}

impl Multibody {
    /// Builds a preset from the paper's parameters (docs/model.md §1).
    pub fn preset(kind: VehicleKind, p: &VehicleParams) -> Multibody {
        let loads = p.static_loads_n(kind);
        let body = |name: &str, mass: f64| Body {
            bounce: name.into(),
            mass_kg: mass,
            pitch: None,
        };
        let at = |body: usize, lever_m: f64| Point { body, lever_m };
        let link = |upper, lower, k, c| Link {
            upper,
            lower,
            k_n_m: k,
            c_n_s_m: c,
        };
        match kind {
            VehicleKind::FiveDof | VehicleKind::HalfCar => {
                let rider = kind == VehicleKind::FiveDof;
                let mut bodies = Vec::new();
                if rider {
                    bodies.push(body("y1", p.m1));
                }
                let off = usize::from(rider);
                bodies.push(body("y2", p.m2));
                bodies.push(body("y3", p.m3));
                bodies.push(Body {
                    bounce: "y".into(),
                    mass_kg: p.m,
                    pitch: Some(("phi".into(), p.j)),
                });
                let (front, rear, sprung) = (off, off + 1, off + 2);
                let mut links = Vec::new();
                if rider {
                    links.push(link(at(sprung, p.a), at(0, 0.0), p.k1, p.c1));
                }
                links.push(link(at(sprung, p.d), at(front, 0.0), p.k2, p.c2));
                links.push(link(at(sprung, -p.b), at(rear, 0.0), p.k4, p.c4));
                Multibody {
                    bodies,
                    links,
                    tires: vec![
                        Tire {
                            name: "front".into(),
                            axle: at(front, 0.0),
                            k_n_m: p.k3,
                            c_n_s_m: p.c3,
                            behind_front_m: 0.0,
                            static_load_n: loads[0],
                            radius_m: TRUCK_TIRE_RADIUS_M,
                            footprint_length_m: TRUCK_FOOTPRINT_LENGTH_M,
                        },
                        Tire {
                            name: "rear".into(),
                            axle: at(rear, 0.0),
                            k_n_m: p.k5,
                            c_n_s_m: p.c5,
                            behind_front_m: p.wheelbase_m(),
                            static_load_n: loads[1],
                            radius_m: TRUCK_TIRE_RADIUS_M,
                            footprint_length_m: TRUCK_FOOTPRINT_LENGTH_M,
                        },
                    ],
                    rider: if rider { at(0, 0.0) } else { at(sprung, p.a) },
                }
            }
            VehicleKind::ThreeDof | VehicleKind::QuarterCar => {
                let rider = kind == VehicleKind::ThreeDof;
                let m4 = p.m * p.b / p.wheelbase_m();
                let mut bodies = Vec::new();
                if rider {
                    bodies.push(body("y1", p.m1));
                }
                let off = usize::from(rider);
                bodies.push(body("y2", p.m2));
                bodies.push(body("y4", m4));
                let (front, sprung) = (off, off + 1);
                let mut links = Vec::new();
                if rider {
                    links.push(link(at(sprung, 0.0), at(0, 0.0), p.k1, p.c1));
                }
                links.push(link(at(sprung, 0.0), at(front, 0.0), p.k2, p.c2));
                Multibody {
                    bodies,
                    links,
                    tires: vec![Tire {
                        name: "front".into(),
                        axle: at(front, 0.0),
                        k_n_m: p.k3,
                        c_n_s_m: p.c3,
                        behind_front_m: 0.0,
                        static_load_n: loads[0],
                        radius_m: TRUCK_TIRE_RADIUS_M,
                        footprint_length_m: TRUCK_FOOTPRINT_LENGTH_M,
                    }],
                    rider: if rider { at(0, 0.0) } else { at(sprung, 0.0) },
                }
            }
        }
    }

    /// DOF names in assembly order.
    pub fn dof_names(&self) -> Vec<String> {
        self.dofs().into_iter().map(|(n, _)| n).collect()
    }

    /// DOFs in assembly order: each name, and whether it is a pitch
    /// (a rotation, rad) rather than a bounce (m).
    pub fn dofs(&self) -> Vec<(String, bool)> {
        let mut out = Vec::new();
        for b in &self.bodies {
            out.push((b.bounce.clone(), false));
            if let Some((p, _)) = &b.pitch {
                out.push((p.clone(), true));
            }
        }
        out
    }

    fn dof_index(&self) -> Vec<(usize, Option<usize>)> {
        let mut idx = Vec::new();
        let mut n = 0;
        for b in &self.bodies {
            let pitch = b.pitch.as_ref().map(|_| n + 1);
            idx.push((n, pitch));
            n += 1 + usize::from(pitch.is_some());
        }
        idx
    }

    /// The displacement row of a point over `n` DOFs: `y − lever·φ`.
    fn row(&self, p: Point, n: usize) -> DVector<f64> {
        let idx = self.dof_index();
        let mut r = DVector::zeros(n);
        let (yb, ph) = idx[p.body];
        r[yb] = 1.0;
        // A body without pitch moves as a whole: the lever does not matter.
        if let Some(ph) = ph {
            r[ph] = -p.lever_m;
        }
        r
    }

    /// Assembles M, C, K, Bk, Bc for one contact configuration (one
    /// [`Contact`] per tire). Roadway nodes become extra massless DOFs.
    pub fn assemble(&self, contacts: &[Contact]) -> SecondOrder {
        assert_eq!(contacts.len(), self.tires.len());
        let nv = self.dof_names().len();
        let n_nodes = contacts
            .iter()
            .filter(|c| matches!(c, Contact::Node { .. }))
            .count();
        let n = nv + n_nodes;
        let nt = self.tires.len();
        let mut mass = DVector::zeros(n);
        let mut names = self.dof_names();
        for (b, (yb, ph)) in self.bodies.iter().zip(self.dof_index()) {
            mass[yb] = b.mass_kg;
            if let (Some(ph), Some((_, j))) = (ph, &b.pitch) {
                mass[ph] = *j;
            }
        }
        let mut k = DMatrix::zeros(n, n);
        let mut c = DMatrix::zeros(n, n);
        let mut bk = DMatrix::zeros(n, nt);
        let mut bc = DMatrix::zeros(n, nt);
        let mut add = |upper: &DVector<f64>, lower: Option<&DVector<f64>>, kk: f64, cc: f64| {
            let d = match lower {
                Some(l) => upper - l,
                None => upper.clone(),
            };
            k += &d * d.transpose() * kk;
            c += &d * d.transpose() * cc;
        };
        for l in &self.links {
            let u = self.row(l.upper, n);
            let lo = self.row(l.lower, n);
            add(&u, Some(&lo), l.k_n_m, l.c_n_s_m);
        }
        let mut tire_elements = Vec::new();
        let mut node = nv;
        for (i, (t, contact)) in self.tires.iter().zip(contacts).enumerate() {
            let axle = self.row(t.axle, n);
            let (kt, ct) = (t.k_n_m, t.c_n_s_m);
            match *contact {
                Contact::Rigid | Contact::Series { .. } => {
                    let f = match *contact {
                        Contact::Series { k_n_m } => {
                            let nn = k_n_m / kt;
                            nn / (nn + 1.0)
                        }
                        _ => 1.0,
                    };
                    add(&axle, None, kt * f, ct * f);
                    for r in 0..n {
                        bk[(r, i)] += kt * f * axle[r];
                        bc[(r, i)] += ct * f * axle[r];
                    }
                    tire_elements.push(Element {
                        upper: axle,
                        lower: None,
                        road: Some(i),
                        k: kt * f,
                        c: ct * f,
                        gravity_n: 0.0,
                    });
                }
                Contact::Node { k_n_m, c_n_s_m } => {
                    let mut w = DVector::zeros(n);
                    w[node] = 1.0;
                    names.push(format!("w_{}", t.name));
                    add(&axle, Some(&w), kt, ct);
                    add(&w, None, k_n_m, c_n_s_m);
                    bk[(node, i)] += k_n_m;
                    bc[(node, i)] += c_n_s_m;
                    tire_elements.push(Element {
                        upper: axle,
                        lower: Some(w),
                        road: None,
                        k: kt,
                        c: ct,
                        gravity_n: 0.0,
                    });
                    node += 1;
                }
                Contact::Airborne { k_n_m, c_n_s_m } => {
                    // No element: the axle feels −P_i through the unit input γ.
                    for r in 0..n {
                        bk[(r, i)] -= t.static_load_n * axle[r];
                    }
                    tire_elements.push(Element {
                        upper: axle,
                        lower: None,
                        road: None,
                        k: k_n_m,
                        c: c_n_s_m,
                        gravity_n: t.static_load_n,
                    });
                }
            }
        }
        let rider_row = self.row(self.rider, n);
        SecondOrder {
            dof_names: names,
            mass,
            c,
            k,
            bk,
            bc,
            tire_elements,
            rider_row,
            n_vehicle_dofs: nv,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Static loads from the generic assembly (solve K q = −g·M·1 on a rigid
    /// road, tire force = −k_t·q_axle) equal the closed forms of docs/model.md §1.
    #[test]
    fn static_loads_match_closed_form() {
        let p = VehicleParams::paper_truck();
        for kind in VehicleKind::ALL {
            let mb = Multibody::preset(kind, &p);
            let so = mb.assemble(&vec![Contact::Rigid; mb.tires.len()]);
            let n = so.mass.len();
            let mut f = DVector::zeros(n);
            for (b, name) in mb.bodies.iter().zip(0..) {
                let _ = name;
                let idx = mb.dof_names().iter().position(|d| *d == b.bounce).unwrap();
                f[idx] = -b.mass_kg * G_M_S2;
            }
            let q = so.k.clone().lu().solve(&f).unwrap();
            for (i, t) in mb.tires.iter().enumerate() {
                let force = -t.k_n_m * so.tire_elements[i].upper.dot(&q);
                approx::assert_relative_eq!(force, t.static_load_n, max_relative = 1e-10);
            }
        }
        // paper-truck front load by hand: 9.81/3.5·(1.5·7931 + 0.5·46) + 480·9.81
        let front = 9.81 / 3.5 * (1.5 * 7931.0 + 23.0) + 480.0 * 9.81;
        approx::assert_relative_eq!(
            p.static_loads_n(VehicleKind::FiveDof)[0],
            front,
            max_relative = 1e-12
        );
    }

    #[test]
    fn set_and_validate() {
        let mut p = VehicleParams::paper_truck();
        p.set("set", "J", 1000.0).unwrap();
        assert_eq!(p.j, 1000.0);
        let e = p.set("set", "k9", 1.0).unwrap_err().to_string();
        assert!(e.contains("k9") && e.contains("did you mean"), "{e}");
        let e = p.set("set", "m4", 1.0).unwrap_err().to_string();
        assert!(e.contains("derived"), "{e}");
        p.m2 = -1.0;
        assert!(p.validate(VehicleKind::FiveDof).is_err());
        let mut p = VehicleParams::paper_truck();
        p.j = 0.0;
        assert!(p.validate(VehicleKind::FiveDof).is_ok());
        p.c3 = -5.0;
        assert!(
            p.validate(VehicleKind::FiveDof)
                .unwrap_err()
                .to_string()
                .contains("c3")
        );
    }
}
