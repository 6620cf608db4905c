//! A vehicle described in TOML (docs/model.md §1.2): rigid bodies with a
//! bounce and, with an inertia, a pitch DOF; spring–damper links between
//! points of two bodies; tires from an axle point to the road; and the
//! rider's point. Positions are along the vehicle, rearward from the front
//! tire (`x_m`), so that lever arms and axle spacings cannot disagree.
//!
//! ```toml
//! [vehicle]
//! name = "golden-car"
//! rider = "sprung"               # a body, or { body = "cab", x_m = 1.2 }
//! [[vehicle.bodies]]
//! name = "sprung"
//! mass_kg = 250
//! [[vehicle.bodies]]
//! name = "axle"
//! mass_kg = 37.5
//! [[vehicle.links]]
//! name = "suspension"
//! upper = "sprung"
//! lower = "axle"
//! k_n_m = 15825
//! c_n_s_m = 1500
//! [[vehicle.tires]]
//! name = "front"
//! axle = "axle"
//! k_n_m = 163250
//! ```
//!
//! Static wheel loads are not given: they follow from equilibrium on a
//! rigid road (`K q = −g·M·1`, each tire's load its compression times its
//! stiffness), which holds for statically indeterminate vehicles (tandem
//! axles) too.

use super::{Body, G_M_S2, Link, Multibody, Point, Tire, param_max};
use crate::error::{Error, Result, nearest};
use crate::toml_table::{check_keys, quantity, table, text};
use crate::units::Kind;
use nalgebra::DVector;

/// A body of a described vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct BodySpec {
    /// Name: the bounce DOF's name (the pitch DOF is `NAME_pitch`).
    pub name: String,
    /// Mass, kg (> 0).
    pub mass_kg: f64,
    /// Pitch moment of inertia about the centre of mass, kg·m² (≥ 0); `None`:
    /// the body only bounces (an axle, a rider).
    pub inertia_kg_m2: Option<f64>,
    /// Centre of mass, m rearward of the front tire.
    pub x_m: f64,
}

/// A point on a body of a described vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct PointSpec {
    /// The body's name.
    pub body: String,
    /// Position, m rearward of the front tire (`None`: the body's centre of mass).
    pub x_m: Option<f64>,
}

/// A spring and damper in parallel between two points.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSpec {
    /// Name (its parameters are `NAME.k_n_m`, `NAME.c_n_s_m`).
    pub name: String,
    /// Upper end (e.g. on the sprung body).
    pub upper: PointSpec,
    /// Lower end (e.g. the axle).
    pub lower: PointSpec,
    /// Stiffness, N/m.
    pub k_n_m: f64,
    /// Damping, N·s/m.
    pub c_n_s_m: f64,
}

/// A tire: a spring and damper from an axle point to the road.
#[derive(Debug, Clone, PartialEq)]
pub struct TireSpec {
    /// Name (`front`, `drive1`, …).
    pub name: String,
    /// The point it hangs from; its position is the tire's.
    pub axle: PointSpec,
    /// Tire stiffness, N/m.
    pub k_n_m: f64,
    /// Tire damping, N·s/m.
    pub c_n_s_m: f64,
    /// Wheel radius for the rolling-circle envelope, m.
    pub radius_m: f64,
    /// Contact length for the footprint envelope, m.
    pub footprint_length_m: f64,
}

/// Where a parameter symbol's value lives: a body's mass or inertia, a
/// link's or a tire's stiffness (`false`) or damping (`true`).
#[derive(Debug, Clone, Copy)]
enum Place {
    Mass(usize),
    Inertia(usize),
    Link(usize, bool),
    Tire(usize, bool),
}

/// A vehicle described in TOML (see the module).
#[derive(Debug, Clone, PartialEq)]
pub struct Description {
    /// The name reports use.
    pub name: String,
    /// Where its values come from (title, year, table), if given.
    pub source: Option<String>,
    /// Bodies, in DOF order.
    pub bodies: Vec<BodySpec>,
    /// Suspension and seat links.
    pub links: Vec<LinkSpec>,
    /// Tires (any order; the front one is at the smallest `x_m`).
    pub tires: Vec<TireSpec>,
    /// The rider's point (its vertical acceleration is the comfort input).
    pub rider: PointSpec,
}

/// The vehicles shipped as descriptions (docs/model.md §1.3), by name.
pub const BUILTIN: [(&str, &str); 1] = [("golden-car", include_str!("presets/golden-car.toml"))];

/// A shipped description by its preset name.
pub fn builtin(name: &str) -> Option<Description> {
    BUILTIN
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, t)| Description::from_toml_str(t, n).expect("shipped descriptions are tested"))
}

/// Wheel radius when a tire gives none, m (the paper truck's, docs/model.md §2.4).
const DEFAULT_RADIUS_M: f64 = super::TRUCK_TIRE_RADIUS_M;
/// Contact length when a tire gives none, m.
const DEFAULT_FOOTPRINT_M: f64 = super::TRUCK_FOOTPRINT_LENGTH_M;

impl Description {
    /// Reads a description from TOML text: a `[vehicle]` table, or its keys
    /// at the top level. `at` prefixes keys in errors (a file name, `vehicles[2].vehicle`).
    pub fn from_toml_str(text_: &str, at: &str) -> Result<Description> {
        let t: toml::Table = text_
            .parse()
            .map_err(|e: toml::de::Error| Error::invalid(at, e.message().trim().to_string()))?;
        match t.get("vehicle") {
            Some(v) if t.len() == 1 => Description::from_table(table("vehicle", v)?, "vehicle."),
            _ => Description::from_table(&t, ""),
        }
    }

    /// Reads a description file.
    pub fn from_file(path: &std::path::Path) -> Result<Description> {
        let text_ = std::fs::read_to_string(path).map_err(|e| Error::file(path, e))?;
        Description::from_toml_str(&text_, "toml").map_err(|e| e.in_file(path))
    }

    /// Reads the keys of a `[vehicle]` table; `at` prefixes keys in errors.
    pub fn from_table(t: &toml::Table, at: &str) -> Result<Description> {
        check_keys(
            t,
            at,
            &["name", "source", "rider", "bodies", "links", "tires"],
        )?;
        let name = match t.get("name") {
            Some(v) => text(&format!("{at}name"), v)?.to_string(),
            None => "described".to_string(),
        };
        let source = t
            .get("source")
            .map(|v| text(&format!("{at}source"), v).map(str::to_string))
            .transpose()?;
        let list = |key: &str| -> Result<Vec<&toml::Table>> {
            match t.get(key) {
                None => Ok(Vec::new()),
                Some(toml::Value::Array(a)) => a
                    .iter()
                    .enumerate()
                    .map(|(i, v)| table(&format!("{at}{key}[{}]", i + 1), v))
                    .collect(),
                Some(v) => Err(Error::invalid(
                    format!("{at}{key}"),
                    format!(
                        "expected a list of tables ([[{key}]]), got {}",
                        v.type_str()
                    ),
                )),
            }
        };
        let mut bodies = Vec::new();
        for (i, b) in list("bodies")?.into_iter().enumerate() {
            bodies.push(body(b, &format!("{at}bodies[{}].", i + 1))?);
        }
        let mut links = Vec::new();
        for (i, l) in list("links")?.into_iter().enumerate() {
            links.push(link(l, &format!("{at}links[{}].", i + 1))?);
        }
        let mut tires = Vec::new();
        for (i, l) in list("tires")?.into_iter().enumerate() {
            tires.push(tire(l, &format!("{at}tires[{}].", i + 1))?);
        }
        let rider = match t.get("rider") {
            Some(v) => point(&format!("{at}rider"), v)?,
            None => {
                return Err(Error::invalid(
                    format!("{at}rider"),
                    "give the rider's point: a body (rider = \"seat\") or { body = \"cab\", x_m = 1.2 }",
                ));
            }
        };
        let d = Description {
            name,
            source,
            bodies,
            links,
            tires,
            rider,
        };
        d.validate(at)?;
        Ok(d)
    }

    /// Checks names, references and values; `at` prefixes keys in errors.
    pub fn validate(&self, at: &str) -> Result<()> {
        if self.bodies.is_empty() {
            return Err(Error::invalid(
                format!("{at}bodies"),
                "give at least one [[bodies]]",
            ));
        }
        if self.tires.is_empty() {
            return Err(Error::invalid(
                format!("{at}tires"),
                "give at least one [[tires]]",
            ));
        }
        let mut seen: Vec<&str> = Vec::new();
        let names = self
            .bodies
            .iter()
            .map(|b| &b.name)
            .chain(self.links.iter().map(|l| &l.name))
            .chain(self.tires.iter().map(|t| &t.name));
        for n in names {
            if n.is_empty() || n.contains(['.', '=', ',']) || n.contains(char::is_whitespace) {
                return Err(Error::invalid(
                    format!("{at}name"),
                    format!("'{n}' cannot name a part: use letters, digits, '-' or '_'"),
                ));
            }
            if n.ends_with("_pitch") {
                return Err(Error::invalid(
                    format!("{at}name"),
                    format!(
                        "'{n}' could clash with a pitch DOF's name (a body's pitch is NAME_pitch); choose another name"
                    ),
                ));
            }
            if seen.contains(&n.as_str()) {
                return Err(Error::invalid(
                    format!("{at}name"),
                    format!("'{n}' names two parts; bodies, links and tires need distinct names"),
                ));
            }
            seen.push(n);
        }
        for s in self.symbols() {
            let v = self.get(&s.0).unwrap_or(f64::NAN);
            check_value(&format!("{at}{}", s.0), s.1, v)?;
        }
        for b in &self.bodies {
            crate::error::finite(&format!("{at}{}.x_m", b.name), b.x_m)?;
        }
        let points = self
            .links
            .iter()
            .flat_map(|l| {
                [
                    (&l.upper, format!("{}.upper", l.name)),
                    (&l.lower, format!("{}.lower", l.name)),
                ]
            })
            .chain(
                self.tires
                    .iter()
                    .map(|t| (&t.axle, format!("{}.axle", t.name))),
            )
            .chain([(&self.rider, "rider".to_string())]);
        for (p, key) in points {
            self.body_index(&p.body, &format!("{at}{key}"))?;
            if let Some(x) = p.x_m {
                crate::error::finite(&format!("{at}{key}.x_m"), x)?;
            }
        }
        for l in &self.links {
            if l.upper.body == l.lower.body {
                return Err(Error::invalid(
                    format!("{at}{}", l.name),
                    format!(
                        "links two points of body '{}': a link joins two bodies",
                        l.upper.body
                    ),
                ));
            }
        }
        for t in &self.tires {
            crate::error::positive(&format!("{at}{}.radius_m", t.name), t.radius_m)?;
            crate::error::positive(
                &format!("{at}{}.footprint_length_m", t.name),
                t.footprint_length_m,
            )?;
        }
        // Held and carried: a body no link or tire holds has no equilibrium,
        // and a tire that pulls the road down is not a vehicle.
        let loads = self.static_loads_n().map_err(|_| {
            Error::invalid(
                format!("{at}links"),
                "some body is held by no link or tire (no static equilibrium): link every body to the road through tires",
            )
        })?;
        for (t, p) in self.tires.iter().zip(&loads) {
            if p.is_nan() || *p <= 0.0 {
                return Err(Error::invalid(
                    format!("{at}{}", t.name),
                    format!(
                        "carries {p:.1} N at rest: a tire must press on the road; check the bodies' x_m"
                    ),
                ));
            }
        }
        Ok(())
    }

    fn body_index(&self, name: &str, key: &str) -> Result<usize> {
        self.bodies
            .iter()
            .position(|b| b.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self.bodies.iter().map(|b| b.name.as_str()).collect();
                let hint = nearest(name, &names)
                    .map(|n| format!(" (did you mean '{n}'?)"))
                    .unwrap_or_default();
                Error::invalid(
                    key,
                    format!("no body '{name}'{hint}; bodies are {}", names.join(", ")),
                )
            })
    }

    /// The parameters `--set` and a fleet's `vary` reach, with their units:
    /// `BODY.mass_kg`, `BODY.inertia_kg_m2`, `LINK.k_n_m`, `LINK.c_n_s_m`,
    /// `TIRE.k_n_m`, `TIRE.c_n_s_m`.
    pub fn symbols(&self) -> Vec<(String, &'static str)> {
        let mut out = Vec::new();
        for b in &self.bodies {
            out.push((format!("{}.mass_kg", b.name), "kg"));
            if b.inertia_kg_m2.is_some() {
                out.push((format!("{}.inertia_kg_m2", b.name), "kg·m²"));
            }
        }
        for (n, _) in self.elements() {
            out.push((format!("{n}.k_n_m"), "N/m"));
            out.push((format!("{n}.c_n_s_m"), "N·s/m"));
        }
        out
    }

    fn elements(&self) -> Vec<(&str, (f64, f64))> {
        self.links
            .iter()
            .map(|l| (l.name.as_str(), (l.k_n_m, l.c_n_s_m)))
            .chain(
                self.tires
                    .iter()
                    .map(|t| (t.name.as_str(), (t.k_n_m, t.c_n_s_m))),
            )
            .collect()
    }

    /// Where a symbol's value lives (`None`: not a parameter).
    fn place(&self, symbol: &str) -> Option<Place> {
        let (part, field) = symbol.rsplit_once('.')?;
        let kc = |field: &str| match field {
            "k_n_m" => Some(false),
            "c_n_s_m" => Some(true),
            _ => None,
        };
        if let Some(i) = self.bodies.iter().position(|b| b.name == part) {
            return match field {
                "mass_kg" => Some(Place::Mass(i)),
                "inertia_kg_m2" if self.bodies[i].inertia_kg_m2.is_some() => {
                    Some(Place::Inertia(i))
                }
                _ => None,
            };
        }
        if let Some(i) = self.links.iter().position(|l| l.name == part) {
            return kc(field).map(|c| Place::Link(i, c));
        }
        let i = self.tires.iter().position(|t| t.name == part)?;
        kc(field).map(|c| Place::Tire(i, c))
    }

    fn slot(&mut self, at: Place) -> &mut f64 {
        match at {
            Place::Mass(i) => &mut self.bodies[i].mass_kg,
            Place::Inertia(i) => self.bodies[i]
                .inertia_kg_m2
                .as_mut()
                .expect("a pitching body"),
            Place::Link(i, false) => &mut self.links[i].k_n_m,
            Place::Link(i, true) => &mut self.links[i].c_n_s_m,
            Place::Tire(i, false) => &mut self.tires[i].k_n_m,
            Place::Tire(i, true) => &mut self.tires[i].c_n_s_m,
        }
    }

    /// A parameter's value by its symbol (see [`Description::symbols`]).
    pub fn get(&self, symbol: &str) -> Option<f64> {
        Some(match self.place(symbol)? {
            Place::Mass(i) => self.bodies[i].mass_kg,
            Place::Inertia(i) => self.bodies[i].inertia_kg_m2?,
            Place::Link(i, false) => self.links[i].k_n_m,
            Place::Link(i, true) => self.links[i].c_n_s_m,
            Place::Tire(i, false) => self.tires[i].k_n_m,
            Place::Tire(i, true) => self.tires[i].c_n_s_m,
        })
    }

    /// Sets a parameter known to be one, its value already checked (a
    /// fleet's sampled value within its checked range); the vehicle is not
    /// checked again — [`Description::validate`] does that once for all.
    /// Whether `symbol` is a parameter.
    pub fn assign(&mut self, symbol: &str, value: f64) -> bool {
        match self.place(symbol) {
            Some(at) => {
                *self.slot(at) = value;
                true
            }
            None => false,
        }
    }

    /// Sets a parameter by its symbol; `what` is the setting's key.
    /// The vehicle is checked again (a tire must still press on the road).
    pub fn set(&mut self, what: &str, symbol: &str, value: f64) -> Result<()> {
        let symbols = self.symbols();
        let Some(&(_, unit)) = symbols.iter().find(|(s, _)| s == symbol) else {
            let names: Vec<&str> = symbols.iter().map(|(s, _)| s.as_str()).collect();
            let hint = nearest(symbol, &names)
                .map(|n| format!(" (did you mean {n}?)"))
                .unwrap_or_default();
            return Err(Error::invalid(
                what,
                format!(
                    "'{symbol}' is not a parameter of {}{hint}; parameters are {}",
                    self.name,
                    names.join(", ")
                ),
            ));
        };
        check_value(what, unit, value)?;
        self.assign(symbol, value);
        self.validate("")
            .map_err(|e| Error::invalid(what, e.to_string()))
    }

    /// Static tire loads, N, in the order of [`Description::tires`]:
    /// equilibrium on a rigid road.
    pub fn static_loads_n(&self) -> Result<Vec<f64>> {
        let mb = self.assembled_with(&vec![0.0; self.tires.len()]);
        let so = mb.assemble(&vec![super::Contact::Rigid; mb.tires.len()]);
        let n = so.mass.len();
        let mut f = DVector::zeros(n);
        let names = mb.dof_names();
        for b in &mb.bodies {
            let i = names.iter().position(|d| *d == b.bounce).expect("own DOF");
            f[i] = -b.mass_kg * G_M_S2;
        }
        let lu = so.k.clone().lu();
        let q = lu.solve(&f).filter(|q| q.iter().all(|v| v.is_finite()));
        let q = q.ok_or_else(|| Error::invalid("vehicle", "no static equilibrium"))?;
        // A nearly singular K solves to huge displacements: no equilibrium either.
        let scale = self.bodies.iter().map(|b| b.mass_kg).sum::<f64>() * G_M_S2;
        let residual = (&so.k * &q - &f).norm();
        if residual > 1e-6 * scale {
            return Err(Error::invalid("vehicle", "no static equilibrium"));
        }
        Ok(mb
            .tires
            .iter()
            .zip(&so.tire_elements)
            .map(|(t, e)| -t.k_n_m * e.upper.dot(&q))
            .collect())
    }

    /// The multibody model the solver assembles (docs/model.md §1).
    pub fn multibody(&self) -> Multibody {
        let loads = self
            .static_loads_n()
            .unwrap_or_else(|_| vec![f64::NAN; self.tires.len()]);
        self.assembled_with(&loads)
    }

    fn assembled_with(&self, loads: &[f64]) -> Multibody {
        let front = self
            .tires
            .iter()
            .map(|t| self.x_of(&t.axle))
            .fold(f64::INFINITY, f64::min);
        let point = |p: &PointSpec| {
            let i = self.body_index(&p.body, "").expect("validated");
            Point {
                body: i,
                lever_m: self.bodies[i].x_m - self.x_of(p),
            }
        };
        let mut tires: Vec<Tire> = self
            .tires
            .iter()
            .zip(loads)
            .map(|(t, &load)| Tire {
                name: t.name.clone(),
                axle: point(&t.axle),
                k_n_m: t.k_n_m,
                c_n_s_m: t.c_n_s_m,
                behind_front_m: self.x_of(&t.axle) - front,
                static_load_n: load,
                radius_m: t.radius_m,
                footprint_length_m: t.footprint_length_m,
            })
            .collect();
        tires.sort_by(|a, b| a.behind_front_m.total_cmp(&b.behind_front_m));
        Multibody {
            bodies: self
                .bodies
                .iter()
                .map(|b| Body {
                    bounce: b.name.clone(),
                    mass_kg: b.mass_kg,
                    pitch: b.inertia_kg_m2.map(|j| (format!("{}_pitch", b.name), j)),
                })
                .collect(),
            links: self
                .links
                .iter()
                .map(|l| Link {
                    upper: point(&l.upper),
                    lower: point(&l.lower),
                    k_n_m: l.k_n_m,
                    c_n_s_m: l.c_n_s_m,
                })
                .collect(),
            tires,
            rider: point(&self.rider),
        }
    }

    fn x_of(&self, p: &PointSpec) -> f64 {
        p.x_m.unwrap_or_else(|| {
            self.bodies
                .iter()
                .find(|b| b.name == p.body)
                .map_or(0.0, |b| b.x_m)
        })
    }

    /// Wheelbase: the distance from the front tire to the rearmost, m.
    pub fn wheelbase_m(&self) -> f64 {
        let xs: Vec<f64> = self.tires.iter().map(|t| self.x_of(&t.axle)).collect();
        xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - xs.iter().cloned().fold(f64::INFINITY, f64::min)
    }
}

/// A mass's or an element's value within what the solver resolves.
fn check_value(key: &str, unit: &str, v: f64) -> Result<()> {
    if !v.is_finite() {
        return Err(Error::invalid(key, format!("must be finite, got {v}")));
    }
    let strict = matches!(unit, "kg" | "N/m");
    if v < 0.0 || (strict && v == 0.0) {
        let rel = if strict { "> 0" } else { ">= 0" };
        return Err(Error::invalid(
            key,
            format!("must be {rel} {unit}, got {v}"),
        ));
    }
    if let Some(max) = param_max(unit)
        && v > max
    {
        return Err(Error::invalid(
            key,
            format!("{v:e} {unit} is beyond any road vehicle (at most {max:e} {unit})"),
        ));
    }
    Ok(())
}

fn number(t: &toml::Table, at: &str, key: &str, kind: Kind) -> Result<Option<f64>> {
    t.get(key)
        .map(|v| quantity(&format!("{at}{key}"), v, kind))
        .transpose()
}

fn required(t: &toml::Table, at: &str, key: &str, kind: Kind) -> Result<f64> {
    number(t, at, key, kind)?.ok_or_else(|| Error::invalid(format!("{at}{key}"), "is required"))
}

fn name_of(t: &toml::Table, at: &str) -> Result<String> {
    match t.get("name") {
        Some(v) => Ok(text(&format!("{at}name"), v)?.to_string()),
        None => Err(Error::invalid(format!("{at}name"), "is required")),
    }
}

fn body(t: &toml::Table, at: &str) -> Result<BodySpec> {
    check_keys(t, at, &["name", "mass_kg", "inertia_kg_m2", "x_m"])?;
    Ok(BodySpec {
        name: name_of(t, at)?,
        mass_kg: required(t, at, "mass_kg", Kind::Mass)?,
        inertia_kg_m2: number(t, at, "inertia_kg_m2", Kind::Inertia)?,
        x_m: number(t, at, "x_m", Kind::Length)?.unwrap_or(0.0),
    })
}

fn link(t: &toml::Table, at: &str) -> Result<LinkSpec> {
    check_keys(t, at, &["name", "upper", "lower", "k_n_m", "c_n_s_m"])?;
    let end = |key: &str| match t.get(key) {
        Some(v) => point(&format!("{at}{key}"), v),
        None => Err(Error::invalid(format!("{at}{key}"), "is required")),
    };
    Ok(LinkSpec {
        name: name_of(t, at)?,
        upper: end("upper")?,
        lower: end("lower")?,
        k_n_m: required(t, at, "k_n_m", Kind::Stiffness)?,
        c_n_s_m: number(t, at, "c_n_s_m", Kind::Damping)?.unwrap_or(0.0),
    })
}

fn tire(t: &toml::Table, at: &str) -> Result<TireSpec> {
    check_keys(
        t,
        at,
        &[
            "name",
            "axle",
            "k_n_m",
            "c_n_s_m",
            "radius_m",
            "footprint_length_m",
        ],
    )?;
    Ok(TireSpec {
        name: name_of(t, at)?,
        axle: match t.get("axle") {
            Some(v) => point(&format!("{at}axle"), v)?,
            None => return Err(Error::invalid(format!("{at}axle"), "is required")),
        },
        k_n_m: required(t, at, "k_n_m", Kind::Stiffness)?,
        c_n_s_m: number(t, at, "c_n_s_m", Kind::Damping)?.unwrap_or(0.0),
        radius_m: number(t, at, "radius_m", Kind::Length)?.unwrap_or(DEFAULT_RADIUS_M),
        footprint_length_m: number(t, at, "footprint_length_m", Kind::Length)?
            .unwrap_or(DEFAULT_FOOTPRINT_M),
    })
}

/// A point: a body's name (its centre of mass) or `{ body, x_m }`.
fn point(key: &str, v: &toml::Value) -> Result<PointSpec> {
    match v {
        toml::Value::String(s) => Ok(PointSpec {
            body: s.clone(),
            x_m: None,
        }),
        toml::Value::Table(t) => {
            check_keys(t, &format!("{key}."), &["body", "x_m"])?;
            Ok(PointSpec {
                body: match t.get("body") {
                    Some(b) => text(&format!("{key}.body"), b)?.to_string(),
                    None => return Err(Error::invalid(format!("{key}.body"), "is required")),
                },
                x_m: number(t, &format!("{key}."), "x_m", Kind::Length)?,
            })
        }
        other => Err(Error::invalid(
            key,
            format!(
                "expected a body's name or {{ body = \"…\", x_m = … }}, got {}",
                other.type_str()
            ),
        )),
    }
}
