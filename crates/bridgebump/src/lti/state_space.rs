//! First-order state space of an assembled vehicle, with the road entering
//! as displacement only.
//!
//! For `M q̈ + C q̇ + K q = Bk ξ + Bc ξ̇`, split q into massive DOFs `q_m`
//! (mass > 0) and massless DOFs `q_s` (J = 0 pitch, roadway nodes). The
//! states are
//!
//! - `q_m`,
//! - `v̂ = q̇_m + M⁻¹(C_ms q_s − Bc_m ξ)` (an integrated force over mass: the
//!   momentum-like state, so that ξ̇ is never needed),
//! - `ŝ = q_s + C_ss⁻¹(C_sm q_m − Bc_s ξ)` (the integrated massless equation),
//!
//! and `ż = A z + B ξ` holds exactly. A massless DOF needs damping
//! (`C_ss` invertible): with J = 0 the pitch equation becomes first order.
//! Every physical output (positions, velocities, accelerations of all DOFs,
//! tire forces) is a row acting on `w = [z; ξ; ξ̇]`.

use crate::error::{Error, Result};
use crate::vehicle::SecondOrder;
use nalgebra::{DMatrix, DVector, RowDVector};

/// A linear state space `ż = A z + B ξ` with output rows on `w = [z; ξ; ξ̇]`.
#[derive(Debug, Clone)]
pub struct StateSpace {
    /// State matrix (nz × nz), 1/s.
    pub a: DMatrix<f64>,
    /// Road input matrix (nz × nu).
    pub b: DMatrix<f64>,
    /// Displacement of every DOF (n × nw), m or rad.
    pub pos: DMatrix<f64>,
    /// Velocity of every DOF (n × nw), m/s or rad/s.
    pub vel: DMatrix<f64>,
    /// Acceleration of every DOF (n × nw), m/s² or rad/s².
    pub acc: DMatrix<f64>,
    /// Dynamic tire force of each tire (nu × nw), N, compression positive
    /// (`−P_i` for an airborne tire: its total force is zero).
    pub tire_force: DMatrix<f64>,
    /// `F_lin,i − P_i` of each tire (nu × nw), N: the tire force in contact;
    /// for an airborne tire the part `−k·y_i − c·ẏ_i` of the force the
    /// element would carry, to which the solver adds `P_i + k·ξ + c·ξ̇` of
    /// the road it would land on (docs/model.md §2.3).
    pub landing_force: DMatrix<f64>,
    /// Displacement of each tire's axle point (nu × nw), m.
    pub axle_pos: DMatrix<f64>,
    /// Rider (or seat point) vertical acceleration (nw), m/s².
    pub rider_acc: DVector<f64>,
    /// Indices of massive DOFs.
    pub massive: Vec<usize>,
    /// Indices of massless DOFs.
    pub massless: Vec<usize>,
    /// Encoding of physical values into states: z = Eq·q + Ev·q̇_m + Eu·ξ.
    enc_q: DMatrix<f64>,
    enc_v: DMatrix<f64>,
    enc_u: DMatrix<f64>,
    /// DOF names.
    pub dof_names: Vec<String>,
    /// Number of frequency-weighting filter states appended after the
    /// vehicle's (see [`StateSpace::with_rider_filter`]).
    pub n_filter: usize,
    /// `F` of the filter states `x̂f = xf − F·ξ` (n_filter × nu): the part
    /// of the filter state that jumps with the road (`F = Bf·E`).
    pub filter_enc_u: DMatrix<f64>,
    /// The filtered rider accelerations, one row per appended filter, on w, m/s².
    pub filter_out: DMatrix<f64>,
}

/// Inserts `n` zero columns before column `at`.
fn insert_zero_columns(m: &DMatrix<f64>, at: usize, n: usize) -> DMatrix<f64> {
    m.clone().insert_columns(at, n, 0.0)
}

fn select(m: &DMatrix<f64>, rows: &[usize], cols: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])])
}

impl StateSpace {
    /// Builds the state space of an assembled model.
    pub fn new(so: &SecondOrder) -> Result<StateSpace> {
        let n = so.mass.len();
        let nu = so.bk.ncols();
        let massive: Vec<usize> = (0..n).filter(|&i| so.mass[i] > 0.0).collect();
        let massless: Vec<usize> = (0..n).filter(|&i| so.mass[i] <= 0.0).collect();
        let (nm, ns) = (massive.len(), massless.len());
        let nz = 2 * nm + ns;
        let nw = nz + 2 * nu;
        let all_u: Vec<usize> = (0..nu).collect();
        let minv = DMatrix::from_diagonal(&DVector::from_iterator(
            nm,
            massive.iter().map(|&i| 1.0 / so.mass[i]),
        ));
        let c_ss = select(&so.c, &massless, &massless);
        let c_ss_inv = if ns > 0 {
            let names: Vec<&str> = massless.iter().map(|&i| so.dof_names[i].as_str()).collect();
            let inv = c_ss.clone().try_inverse().ok_or_else(|| {
                Error::Model(format!(
                    "the massless DOF(s) {} have no damping, so their equation is algebraic; \
                     give them inertia (e.g. J > 0) or damping",
                    names.join(", ")
                ))
            })?;
            if !inv.iter().all(|v| v.is_finite()) {
                return Err(Error::Model(format!(
                    "the damping on massless DOF(s) {} is singular",
                    names.join(", ")
                )));
            }
            inv
        } else {
            DMatrix::zeros(0, 0)
        };
        let blk = |m: &DMatrix<f64>, r: &[usize], c: &[usize]| select(m, r, c);
        let (c_ms, c_sm, c_mm) = (
            blk(&so.c, &massive, &massless),
            blk(&so.c, &massless, &massive),
            blk(&so.c, &massive, &massive),
        );
        let (k_mm, k_ms, k_sm, k_ss) = (
            blk(&so.k, &massive, &massive),
            blk(&so.k, &massive, &massless),
            blk(&so.k, &massless, &massive),
            blk(&so.k, &massless, &massless),
        );
        let (bk_m, bk_s) = (
            select(&so.bk, &massive, &all_u),
            select(&so.bk, &massless, &all_u),
        );
        let (bc_m, bc_s) = (
            select(&so.bc, &massive, &all_u),
            select(&so.bc, &massless, &all_u),
        );

        // Selector rows on w = [q_m, v̂, ŝ, ξ, ξ̇].
        let sel = |start: usize, len: usize| {
            let mut m = DMatrix::zeros(len, nw);
            for i in 0..len {
                m[(i, start + i)] = 1.0;
            }
            m
        };
        let qm = sel(0, nm);
        let vh = sel(nm, nm);
        let sh = sel(2 * nm, ns);
        let u = sel(nz, nu);
        let ud = sel(nz + nu, nu);
        let qs = &sh - &c_ss_inv * &c_sm * &qm + &c_ss_inv * &bc_s * &u;
        let vm = &vh - &minv * &c_ms * &qs + &minv * &bc_m * &u;
        let vh_dot = &minv * (-(&c_mm * &vm) - &k_mm * &qm - &k_ms * &qs + &bk_m * &u);
        let sh_dot = &c_ss_inv * (-(&k_sm * &qm) - &k_ss * &qs + &bk_s * &u);
        let mut zdot = DMatrix::zeros(nz, nw);
        zdot.rows_mut(0, nm).copy_from(&vm);
        zdot.rows_mut(nm, nm).copy_from(&vh_dot);
        zdot.rows_mut(2 * nm, ns).copy_from(&sh_dot);
        debug_assert!(zdot.columns(nz + nu, nu).iter().all(|v| *v == 0.0));
        let a = zdot.columns(0, nz).into_owned();
        let b = zdot.columns(nz, nu).into_owned();
        if !a.iter().chain(b.iter()).all(|v| v.is_finite()) {
            return Err(Error::Model(
                "the equations of motion overflow (a mass, stiffness, damping or lever arm is far \
                 out of range); check the `set` values"
                    .into(),
            ));
        }

        // d/dt of a row r on w: r_z·ż + r_ξ·ξ̇ (ξ̈ = 0 between breakpoints).
        let deriv = |r: &DMatrix<f64>| -> DMatrix<f64> {
            let mut d = r.columns(0, nz) * &zdot;
            let shifted = r.columns(nz, nu).into_owned();
            let mut cols = d.columns_mut(nz + nu, nu);
            cols += shifted;
            d
        };
        let mut pos = DMatrix::zeros(n, nw);
        for (k, &i) in massive.iter().enumerate() {
            pos.row_mut(i).copy_from(&qm.row(k));
        }
        for (k, &i) in massless.iter().enumerate() {
            pos.row_mut(i).copy_from(&qs.row(k));
        }
        let vel = deriv(&pos);
        let acc = deriv(&vel);

        let mut tire_force = DMatrix::zeros(nu, nw);
        let mut landing_force = DMatrix::zeros(nu, nw);
        let mut axle_pos = DMatrix::zeros(nu, nw);
        for (i, el) in so.tire_elements.iter().enumerate() {
            let axle_p: RowDVector<f64> = el.upper.transpose() * &pos;
            axle_pos.row_mut(i).copy_from(&axle_p);
            let axle_v: RowDVector<f64> = el.upper.transpose() * &vel;
            let (cp, cv): (RowDVector<f64>, RowDVector<f64>) = match (&el.lower, el.road) {
                (None, Some(r)) => (u.row(r).into_owned(), ud.row(r).into_owned()),
                (Some(w), _) => (w.transpose() * &pos, w.transpose() * &vel),
                (None, None) => {
                    // Airborne: zero total force, and the element it would land on.
                    let mut g = RowDVector::zeros(nw);
                    g[nz + i] = -el.gravity_n;
                    tire_force.row_mut(i).copy_from(&g);
                    let f = -(axle_p * el.k + axle_v * el.c);
                    landing_force.row_mut(i).copy_from(&f);
                    continue;
                }
            };
            let f = (cp - axle_p) * el.k + (cv - axle_v) * el.c;
            tire_force.row_mut(i).copy_from(&f);
            landing_force.row_mut(i).copy_from(&f);
        }
        let rider_acc = (so.rider_row.transpose() * &acc).transpose();

        // Encoding z from (q, q̇_m, ξ).
        let mut enc_q = DMatrix::zeros(nz, n);
        let mut enc_v = DMatrix::zeros(nz, nm);
        let mut enc_u = DMatrix::zeros(nz, nu);
        for (k, &i) in massive.iter().enumerate() {
            enc_q[(k, i)] = 1.0;
            enc_v[(nm + k, k)] = 1.0;
        }
        let mc = &minv * &c_ms;
        for (k, &i) in massless.iter().enumerate() {
            for r in 0..nm {
                enc_q[(nm + r, i)] += mc[(r, k)];
            }
            enc_q[(2 * nm + k, i)] = 1.0;
        }
        let cc = &c_ss_inv * &c_sm;
        for r in 0..ns {
            for (k, &i) in massive.iter().enumerate() {
                enc_q[(2 * nm + r, i)] += cc[(r, k)];
            }
        }
        enc_u.rows_mut(nm, nm).copy_from(&(-(&minv * &bc_m)));
        enc_u
            .rows_mut(2 * nm, ns)
            .copy_from(&(-(&c_ss_inv * &bc_s)));

        Ok(StateSpace {
            a,
            b,
            pos,
            vel,
            acc,
            tire_force,
            landing_force,
            axle_pos,
            rider_acc,
            massive,
            massless,
            enc_q,
            enc_v,
            enc_u,
            dof_names: so.dof_names.clone(),
            n_filter: 0,
            filter_enc_u: DMatrix::zeros(0, nu),
            filter_out: DMatrix::zeros(0, nw),
        })
    }

    /// Appends a linear filter `ẋf = Af·xf + Bf·a`, `y = Cf·xf + Df·a`
    /// driven by the rider acceleration `a = Cz·z + D·ξ + E·ξ̇` (docs/model.md,
    /// "Exact frequency weighting"): the filter's output is then the exact
    /// response of the analog filter to the model's continuous acceleration.
    ///
    /// The road derivative is kept out of the state equation by the state
    /// `x̂f = xf − Bf·E·ξ`: `dx̂f/dt = Af·x̂f + Bf·Cz·z + (Bf·D + Af·Bf·E)·ξ`,
    /// and `y = Cf·x̂f + Df·Cz·z + (Cf·Bf·E + Df·D)·ξ + Df·E·ξ̇`. At a road jump Δ
    /// `x̂f` is continuous, so `xf` jumps by `Bf·E·Δ` — the filter's response to
    /// the Dirac `E·Δ·δ(t)` in the acceleration. `bf` is nf × 1, `cf` 1 × nf.
    pub fn with_rider_filter(
        &self,
        af: &DMatrix<f64>,
        bf: &DMatrix<f64>,
        cf: &DMatrix<f64>,
        df: f64,
    ) -> StateSpace {
        let (nz, nu, nf) = (self.nz(), self.nu(), af.nrows());
        let r = &self.rider_acc;
        let cz = r.rows(0, nz).transpose();
        let d = r.rows(nz, nu).transpose();
        let e = r.rows(nz + nu, nu).transpose();
        let bfe = bf * &e;
        let mut a = DMatrix::zeros(nz + nf, nz + nf);
        a.view_mut((0, 0), (nz, nz)).copy_from(&self.a);
        a.view_mut((nz, 0), (nf, nz)).copy_from(&(bf * &cz));
        a.view_mut((nz, nz), (nf, nf)).copy_from(af);
        let mut b = DMatrix::zeros(nz + nf, nu);
        b.view_mut((0, 0), (nz, nu)).copy_from(&self.b);
        b.view_mut((nz, 0), (nf, nu))
            .copy_from(&(bf * &d + af * &bfe));
        let widen = |m: &DMatrix<f64>| insert_zero_columns(m, nz, nf);
        let mut y = DMatrix::zeros(1, nz + nf + 2 * nu);
        y.view_mut((0, 0), (1, nz)).copy_from(&(&cz * df));
        y.view_mut((0, nz), (1, nf)).copy_from(cf);
        y.view_mut((0, nz + nf), (1, nu))
            .copy_from(&(cf * &bfe + &d * df));
        y.view_mut((0, nz + nf + nu), (1, nu)).copy_from(&(&e * df));
        let filter_out = widen(&self.filter_out).insert_rows(self.filter_out.nrows(), 1, 0.0);
        let mut filter_out = filter_out;
        filter_out
            .row_mut(self.filter_out.nrows())
            .copy_from(&y.row(0));
        let mut filter_enc_u = self
            .filter_enc_u
            .clone()
            .insert_rows(self.n_filter, nf, 0.0);
        filter_enc_u
            .view_mut((self.n_filter, 0), (nf, nu))
            .copy_from(&bfe);
        StateSpace {
            a,
            b,
            pos: widen(&self.pos),
            vel: widen(&self.vel),
            acc: widen(&self.acc),
            tire_force: widen(&self.tire_force),
            landing_force: widen(&self.landing_force),
            axle_pos: widen(&self.axle_pos),
            rider_acc: self.rider_acc.clone().insert_rows(nz, nf, 0.0),
            massive: self.massive.clone(),
            massless: self.massless.clone(),
            enc_q: self.enc_q.clone().insert_rows(nz, nf, 0.0),
            enc_v: self.enc_v.clone().insert_rows(nz, nf, 0.0),
            enc_u: self.enc_u.clone().insert_rows(nz, nf, 0.0),
            dof_names: self.dof_names.clone(),
            n_filter: self.n_filter + nf,
            filter_enc_u,
            filter_out,
        }
    }

    /// The filter part of a state `z` re-expressed for the road `xi_to` in
    /// `to` (the true filter state `xf = x̂f + F·ξ` is what carries over).
    pub fn filter_transfer(
        &self,
        to: &StateSpace,
        z: &[f64],
        xi_from: &[f64],
        xi_to: &[f64],
        out: &mut [f64],
    ) {
        let nf = self.n_filter;
        let z0 = self.nz() - nf;
        for i in 0..nf {
            let mut v = z[z0 + i];
            for j in 0..self.nu() {
                v += self.filter_enc_u[(i, j)] * xi_from[j] - to.filter_enc_u[(i, j)] * xi_to[j];
            }
            out[i] = v;
        }
    }

    /// Number of states.
    pub fn nz(&self) -> usize {
        self.a.nrows()
    }

    /// Number of road inputs (tires).
    pub fn nu(&self) -> usize {
        self.b.ncols()
    }

    /// Encodes displacements `q` (all DOFs), massive-DOF velocities and road
    /// heights `xi` into the state vector.
    pub fn encode(
        &self,
        q: &DVector<f64>,
        qdot_m: &DVector<f64>,
        xi: &DVector<f64>,
    ) -> DVector<f64> {
        &self.enc_q * q + &self.enc_v * qdot_m + &self.enc_u * xi
    }

    /// Decodes displacements of all DOFs and velocities of the massive DOFs
    /// from a state and the road heights.
    pub fn decode(&self, z: &DVector<f64>, xi: &DVector<f64>) -> (DVector<f64>, DVector<f64>) {
        let w = self.extend(z, xi, &DVector::zeros(self.nu()));
        let q = &self.pos * &w;
        let v = &self.vel * &w;
        let vm = DVector::from_iterator(self.massive.len(), self.massive.iter().map(|&i| v[i]));
        (q, vm)
    }

    /// `w = [z; ξ; ξ̇]`.
    pub fn extend(
        &self,
        z: &DVector<f64>,
        xi: &DVector<f64>,
        xi_rate: &DVector<f64>,
    ) -> DVector<f64> {
        let (nz, nu) = (self.nz(), self.nu());
        let mut w = DVector::zeros(nz + 2 * nu);
        w.rows_mut(0, nz).copy_from(z);
        w.rows_mut(nz, nu).copy_from(xi);
        w.rows_mut(nz + nu, nu).copy_from(xi_rate);
        w
    }

    /// The steady state on a straight road `ξ(t) = xi0 + xi_rate·t` at t = 0
    /// (a vehicle at rest, or moving steadily along a grade).
    pub fn steady_state(&self, xi0: &DVector<f64>, xi_rate: &DVector<f64>) -> Result<DVector<f64>> {
        let lu = self.a.clone().lu();
        let z1 = -lu.solve(&(&self.b * xi_rate)).ok_or_else(|| {
            Error::Model("the state matrix is singular (no static equilibrium)".into())
        })?;
        let z0 = lu.solve(&(&z1 - &self.b * xi0)).ok_or_else(|| {
            Error::Model("the state matrix is singular (no static equilibrium)".into())
        })?;
        Ok(z0)
    }

    /// The transfer function from road input `j` to DOF displacement `i` at
    /// complex frequency `s`, from the state space: `Pos·[(sI−A)⁻¹B; I; sI]`.
    pub fn transfer(&self, s: nalgebra::Complex<f64>) -> DMatrix<nalgebra::Complex<f64>> {
        use nalgebra::Complex;
        let (nz, nu) = (self.nz(), self.nu());
        let a_c: DMatrix<Complex<f64>> = self.a.map(|v| Complex::new(v, 0.0));
        let si = DMatrix::<Complex<f64>>::identity(nz, nz) * s - a_c;
        let b_c = self.b.map(|v| Complex::new(v, 0.0));
        let x = si.lu().solve(&b_c).expect("sI − A singular at the given s");
        let mut w = DMatrix::zeros(nz + 2 * nu, nu);
        w.rows_mut(0, nz).copy_from(&x);
        for j in 0..nu {
            w[(nz + j, j)] = Complex::new(1.0, 0.0);
            w[(nz + nu + j, j)] = s;
        }
        self.pos.map(|v| Complex::new(v, 0.0)) * w
    }
}
