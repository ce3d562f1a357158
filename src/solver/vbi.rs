//! Vehicle-bridge interaction with rigid wheel-rail contact, by elimination (physics.md §3.6,
//! §3.7; Eqs. 8-16 in [seed]).
//!
//! | symbol | Rust name | meaning | unit |
//! |---|---|---|---|
//! | z | `q` | bridge coordinates (modal amplitudes) | √kg m |
//! | u_f | `uf` | free vehicle DOFs of a car (car body 5, bogies 10, wheelset yaws 4) | m, rad |
//! | q_c | `qc` | constrained wheelset DOFs (y, z, φ of each wheelset: 12 per car) | m, rad |
//! | B, B′, B″ | `b0`, `b1`, `b2` | q_c = B z and its derivatives along the deck | – |
//! | W_c λ | `rc` | generalized contact forces on the wheelset rows (λ_NL, λ_NR, λ_T) | N, N m |
//! | S₀, S₁, S₂ | `s0`, `s1`, `s2` | condensed vehicle effective matrices acting on B, B′, B″ | N/m ... |
//!
//! Per step (Newmark, unknowns at t + Δt): the wheelset constraint q_c = B(s(t)) z, with
//! q̇_c = B ż + v B′ z and q̈_c = B z̈ + 2v B′ ż + v² B″ z (Eq. 13), is substituted into the
//! vehicle equations; the free vehicle DOFs of every car are condensed (their effective matrix
//! does not change with time), and the bridge equation with the added, non-symmetric,
//! low-rank terms Bᵀ(S₀B + S₁B′ + S₂B″) of every car is solved densely in modal coordinates.
//! The constraint then holds exactly, and the contact forces follow from the wheelset rows:
//! W_c λ = M_cc q̈_c + C_cc q̇_c + C_cf u̇_f + K_cf u_f + K_cc q_c − F_c.

#![allow(non_snake_case)]
// `y = a * x + y` keeps the operand order of the nalgebra kernels these loops replace.
#![allow(clippy::assign_op_pattern)]

use super::newmark::Newmark;
use super::prepared::PreparedBridge;
use super::BridgeForm;
use crate::bridge::assembly::eval_row_poly;
use crate::error::{Error, Result};
use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef, Par};
use nalgebra::{DMatrix, DVector};

type M = DMatrix<f64>;
type V = DVector<f64>;

/// The linear vehicle model of one car (a 31-DOF multibody vehicle, or a sprung mass),
/// partitioned into free DOFs and the constrained contact DOFs (y, z, φ of each wheelset), with
/// the quantities of the condensation precomputed for one speed and time step.
#[derive(Debug, Clone)]
pub struct CarModel {
    nf: usize,
    nc: usize,
    m_ff: M,
    m_cc: M,
    f0_f: V,
    f0_c: V,
    a_inv: M,
    e_ainv: M,
    s0: M,
    s1: M,
    s2: M,
    /// Diagonals of M_ff and M_cc when those blocks are diagonal (the multibody and sprung-mass
    /// cars), used to skip the off-diagonal zeros in the step.
    m_ff_diag: Option<Vec<f64>>,
    m_cc_diag: Option<Vec<f64>>,
    s2_diag: Option<Vec<f64>>,
    /// The sparse constant blocks by columns (nonzeros only) for the step.
    sp: CarSparse,
    /// S₀ and S₁ by columns as fixed-size arrays, for twelve constrained DOFs.
    s01_12: Option<Box<[[[f64; 12]; 12]; 2]>>,
    /// Static equilibrium of the free DOFs on rigid ground.
    pub uf0: V,
    /// Static generalized contact forces on rigid ground (W_c λ₀), wheelset by wheelset (y, z, φ).
    pub rc0: V,
    /// Wheelset positions along the car, m ahead of the car's reference (centre), front first.
    pub wheel_x: Vec<f64>,
    /// Contact half distance b, m.
    pub b: f64,
    /// Wheel radius r₀, m (height of the wheelset centre above the rail head).
    pub r0: f64,
    /// Free-DOF indices of the car-body (y, z, ψ, φ, θ) accelerations to record (any may be
    /// `None` for simpler models).
    pub body_dofs: [Option<usize>; 5],
}

impl CarModel {
    /// Build from the full matrices of one vehicle. `c` must include the gyroscopic terms, `k`
    /// the curved-path stiffness terms, `f0` gravity, centrifugal and offset forces. `free` lists
    /// the free DOF indices; `cons` the constrained ones, wheelset by wheelset (y, z, φ), so
    /// `cons.len() == 3 * wheel_x.len()`. `body` gives the positions in `free` of the car-body
    /// DOFs (y, z, ψ, φ, θ).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        m: &M,
        c: &M,
        k: &M,
        f0: &V,
        free: &[usize],
        cons: &[usize],
        wheel_x: Vec<f64>,
        b: f64,
        r0: f64,
        body_dofs: [Option<usize>; 5],
        speed: f64,
        nm: &Newmark,
    ) -> Result<Self> {
        if cons.len() != 3 * wheel_x.len() {
            return Err(Error::numerical(
                "vehicle model",
                "three constrained DOFs (y, z, φ) are needed per wheelset",
            ));
        }
        let pick = |a: &M, r: &[usize], cix: &[usize]| {
            M::from_fn(r.len(), cix.len(), |i, j| a[(r[i], cix[j])])
        };
        let m_ff = pick(m, free, free);
        let c_ff = pick(c, free, free);
        let k_ff = pick(k, free, free);
        let m_fc = pick(m, free, cons);
        let c_fc = pick(c, free, cons);
        let k_fc = pick(k, free, cons);
        let c_cf = pick(c, cons, free);
        let k_cf = pick(k, cons, free);
        let m_cc = pick(m, cons, cons);
        let c_cc = pick(c, cons, cons);
        let k_cc = pick(k, cons, cons);
        if m_fc.iter().any(|x| *x != 0.0) {
            return Err(Error::numerical(
                "vehicle model",
                "the mass matrix couples free and constrained DOFs; a diagonal M is expected",
            ));
        }
        let f0_f = V::from_iterator(free.len(), free.iter().map(|&i| f0[i]));
        let f0_c = V::from_iterator(cons.len(), cons.iter().map(|&i| f0[i]));
        let a = &m_ff * nm.a0 + &c_ff * nm.a1 + &k_ff;
        let a_inv = a.try_inverse().ok_or_else(|| {
            Error::numerical(
                "vehicle model",
                "singular effective matrix of the free DOFs",
            )
        })?;
        let e = &c_cf * nm.a1 + &k_cf;
        let e_ainv = &e * &a_inv;
        let h0 = &c_fc * nm.a1 + &k_fc;
        let h1 = &c_fc * speed;
        let s0 = &m_cc * nm.a0 + &c_cc * nm.a1 + &k_cc - &e_ainv * &h0;
        let s1 = &m_cc * (2.0 * speed * nm.a1) + &c_cc * speed - &e_ainv * &h1;
        let s2 = &m_cc * (speed * speed);
        // Static equilibrium on rigid ground (q_c = 0): K_ff u_f = F_f.
        let uf0 = k_ff.clone().lu().solve(&f0_f).ok_or_else(|| {
            Error::numerical(
                "vehicle static equilibrium",
                "singular stiffness of the free DOFs",
            )
        })?;
        let rc0 = &k_cf * &uf0 - &f0_c;
        let diag = |a: &M| {
            let off = (0..a.nrows()).any(|i| (0..a.ncols()).any(|j| i != j && a[(i, j)] != 0.0));
            (!off).then(|| (0..a.nrows()).map(|i| a[(i, i)]).collect::<Vec<f64>>())
        };
        let (m_ff_diag, m_cc_diag, s2_diag) = (diag(&m_ff), diag(&m_cc), diag(&s2));
        let sp = CarSparse {
            c_ff: Csc::new(&c_ff),
            c_fc: Csc::new(&c_fc),
            c_cf: Csc::new(&c_cf),
            k_cf: Csc::new(&k_cf),
            c_cc: Csc::new(&c_cc),
            k_cc: Csc::new(&k_cc),
            h0: Csc::new(&h0),
            h1: Csc::new(&h1),
        };
        let s01_12 = (cons.len() == 12).then(|| {
            Box::new(
                [&s0, &s1].map(|sm| std::array::from_fn(|j| std::array::from_fn(|r| sm[(r, j)]))),
            )
        });
        Ok(Self {
            nf: free.len(),
            nc: cons.len(),
            m_ff,
            m_cc,
            f0_f,
            f0_c,
            a_inv,
            e_ainv,
            s0,
            s1,
            s2,
            m_ff_diag,
            m_cc_diag,
            s2_diag,
            sp,
            s01_12,
            uf0,
            rc0,
            wheel_x,
            b,
            r0,
            body_dofs,
        })
    }

    /// Number of wheelsets (contact points).
    pub fn wheelsets(&self) -> usize {
        self.wheel_x.len()
    }
}

/// Contact forces of one wheelset from its generalized contact forces (y, z, φ rows):
/// returns (λ_NL, λ_NR, λ_T) — left and right wheel loads and the lateral resultant, N.
/// The lateral force acts at the contact points, `r0` below the wheelset centre, so the roll
/// row carries b(λ_NL − λ_NR) + r₀ λ_T (the lateral constraint of physics.md §3.6 taken at the
/// rail head rather than at the axle).
pub fn wheel_forces(rc: [f64; 3], b: f64, r0: f64) -> [f64; 3] {
    let [ry, rz, rphi] = rc;
    let diff = (rphi - r0 * ry) / b;
    [0.5 * (rz + diff), 0.5 * (rz - diff), ry]
}

/// Per-car peaks and histories collected during a coupled run.
#[derive(Debug, Clone, Default)]
pub struct CarRecord {
    /// Peak |car-body acceleration| in (y, z, ψ, φ, θ): m/s², m/s², rad/s², rad/s², rad/s².
    pub peak_car_accel: [f64; 5],
    /// Largest wheel load, N.
    pub max_wheel_load: f64,
    /// Smallest wheel load, N.
    pub min_wheel_load: f64,
    /// Largest |lateral wheelset force| λ_T, N.
    pub max_lateral_force: f64,
    /// Largest derailment coefficient Q/P (Q = |λ_T|/2 on the less loaded wheel), over the
    /// steps where both wheel loads are positive.
    pub max_derailment: f64,
    /// Whether a wheel load reached zero or below (lift-off): rigid contact then holds the
    /// wheel on the rail, which the model cannot represent, and Q/P is unbounded.
    pub wheel_lift_off: bool,
    /// Static wheel load P₀ (mean over the wheels), N.
    pub static_wheel_load: f64,
    /// Car-body vertical acceleration history (one value per step), m/s².
    pub accel_vertical: Vec<f64>,
    /// Car-body lateral acceleration history, m/s².
    pub accel_lateral: Vec<f64>,
    /// Vertical displacement history of the first free DOF listed as car-body z, m.
    pub disp_vertical: Vec<f64>,
}

// Small dense kernels of the step. Each performs exactly the floating-point operations of the
// nalgebra call it replaces, in the same order (nalgebra's `gemv` runs over the columns,
// y_i ← (α A_ij) x_j + β y_i, the first column with the caller's β and the others with β = 1;
// its `dot` uses eight partial sums), so the results are bit-identical; they only avoid the
// generic-code overhead and let the compiler vectorize over rows. Terms known to be exact zeros
// (off-diagonal entries of a diagonal block, rows of wheelsets off the deck, modes of other
// units) are skipped: adding ±0 to a running sum that did not start at −0 changes no bit, and
// otherwise at most the sign of an exact zero.

/// A constant matrix by columns, nonzeros only (rows ascending within each column).
#[derive(Debug, Clone)]
struct Csc {
    colptr: Vec<usize>,
    rows: Vec<usize>,
    vals: Vec<f64>,
}

impl Csc {
    fn new(a: &M) -> Self {
        let mut colptr = vec![0];
        let (mut rows, mut vals) = (Vec::new(), Vec::new());
        for j in 0..a.ncols() {
            for i in 0..a.nrows() {
                if a[(i, j)] != 0.0 {
                    rows.push(i);
                    vals.push(a[(i, j)]);
                }
            }
            colptr.push(rows.len());
        }
        Self { colptr, rows, vals }
    }

    /// y ← A x + y in `gemv(1.0, a, x, 1.0)` order, without the zero entries.
    #[inline]
    fn add(&self, y: &mut [f64], x: &[f64]) {
        for (j, &xj) in x.iter().enumerate() {
            for p in self.colptr[j]..self.colptr[j + 1] {
                let i = self.rows[p];
                y[i] = self.vals[p] * xj + y[i];
            }
        }
    }

    /// y ← −A x + y in `gemv(-1.0, a, x, 1.0)` order, without the zero entries.
    #[inline]
    fn sub(&self, y: &mut [f64], x: &[f64]) {
        for (j, &xj) in x.iter().enumerate() {
            for p in self.colptr[j]..self.colptr[j + 1] {
                let i = self.rows[p];
                y[i] = (-self.vals[p]) * xj + y[i];
            }
        }
    }
}

/// The sparse blocks of a car model used in the step.
#[derive(Debug, Clone)]
struct CarSparse {
    c_ff: Csc,
    c_fc: Csc,
    c_cf: Csc,
    k_cf: Csc,
    c_cc: Csc,
    k_cc: Csc,
    h0: Csc,
    h1: Csc,
}

/// Column `a` of T = S₀B₀ + S₁B₁ + S₂B₂ for twelve constrained rows and a diagonal S₂, each
/// entry summed in the order of the three `gemv` calls it replaces (S₀ terms, S₁, S₂) over the
/// rows on the deck (the others have B = 0). `s01[o][j]` is column j of S_o; `b[o]` is B_o on
/// the active coordinates, 12 × `na`.
#[inline]
fn t_column12(
    s01: &[[[f64; 12]; 12]; 2],
    s2: &[f64],
    rows_on: &[usize],
    b: &[Vec<f64>; 3],
    na: usize,
    a: usize,
) -> [f64; 12] {
    let mut t = [0.0; 12];
    for (sm, bo) in s01.iter().zip(b) {
        for &j in rows_on {
            let bj = bo[j * na + a];
            let col = &sm[j];
            for r in 0..12 {
                t[r] = col[r] * bj + t[r];
            }
        }
    }
    for &r in rows_on {
        t[r] = s2[r] * b[2][r * na + a] + t[r];
    }
    t
}

/// y ← A x + y (`gemv(1.0, a, x, 1.0)`), A column-major with `y.len()` rows.
#[inline]
fn gemv_add(y: &mut [f64], a: &[f64], x: &[f64]) {
    let m = y.len();
    for (col, &xj) in a.chunks_exact(m).zip(x) {
        for (yi, &aij) in y.iter_mut().zip(col) {
            *yi = aij * xj + *yi;
        }
    }
}

/// y ← A x (`gemv(1.0, a, x, 0.0)`).
#[inline]
fn gemv_set(y: &mut [f64], a: &[f64], x: &[f64]) {
    let m = y.len();
    let mut cols = a.chunks_exact(m).zip(x);
    if let Some((col, &x0)) = cols.next() {
        for (yi, &ai0) in y.iter_mut().zip(col) {
            *yi = ai0 * x0;
        }
    }
    for (col, &xj) in cols {
        for (yi, &aij) in y.iter_mut().zip(col) {
            *yi = aij * xj + *yi;
        }
    }
}

/// y ← D x + y for a diagonal D (`gemv(1.0, D, x, 1.0)` without the off-diagonal zeros).
#[inline]
fn diag_add(y: &mut [f64], d: &[f64], x: &[f64]) {
    for ((yi, &di), &xi) in y.iter_mut().zip(d).zip(x) {
        *yi = di * xi + *yi;
    }
}

/// Dense LU with partial pivoting, in place (row-major `n x n`), solving `A x = b` in place.
fn lu_solve_in_place(n: usize, a: &mut [f64], b: &mut [f64]) -> bool {
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best > 0.0) || !best.is_finite() {
            return false;
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            b.swap(k, p);
        }
        let d = a[k * n + k];
        for i in k + 1..n {
            let f = a[i * n + k] / d;
            if f != 0.0 {
                for j in k + 1..n {
                    a[i * n + j] -= f * a[k * n + j];
                }
                b[i] -= f * b[k];
            }
        }
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for j in i + 1..n {
            s -= a[i * n + j] * b[j];
        }
        b[i] = s / a[i * n + i];
    }
    true
}

/// A coupled run of identical cars over the bridge, in modal or direct FE form.
#[derive(Debug)]
pub struct VbiRun<'a> {
    /// Prepared bridge.
    pub bridge: &'a PreparedBridge,
    /// Bridge form: modal coordinates (with static correction of the outputs) or all FE DOFs.
    pub form: BridgeForm,
    /// The car model (all cars identical).
    pub car: &'a CarModel,
    /// Position of each car's reference (centre) behind that of the first car, m.
    pub car_offsets: Vec<f64>,
    /// Speed, m/s.
    pub speed: f64,
    /// Time integration.
    pub newmark: Newmark,
    /// Free vibration after the last wheelset leaves the deck, s.
    pub free_vibration: f64,
    /// Keep car-body histories (ride indices, tests).
    pub keep_histories: bool,
}

/// Result of a coupled run.
#[derive(Debug, Clone)]
pub struct VbiOutcome {
    /// Bridge results per observation point.
    pub points: Vec<super::ObsResult>,
    /// Records per car.
    pub cars: Vec<CarRecord>,
    /// Largest difference, m, between the wheelset DOFs q_c = B z and the same DOFs integrated
    /// independently from q̈_c = B z̈ + 2v B′ ż + v² B″ z, over the lateral and vertical rows and
    /// the roll row as b φ: a check of the moving-contact terms of Eq. (13), O(Δt²). (The
    /// position-level constraint itself holds exactly by elimination.) The velocity jumps where
    /// a wheelset crosses a node (the twist is linear by element) are added at their crossing
    /// times; the integration restarts
    /// at each joint of a multi-unit deck, where the units rotate independently.
    pub constraint_drift: f64,
    /// Number of steps.
    pub steps: usize,
    /// Time step, s.
    pub dt: f64,
}

/// The state of one car, and of the bridge, at the end of a step of [`VbiRun::run_probed`]
/// (all at t = `t`, after the bridge and this car have been updated).
#[derive(Debug)]
pub struct StepProbe<'s> {
    /// Step number (1-based).
    pub step: usize,
    /// Time, s.
    pub t: f64,
    /// Car index (0-based, from the front).
    pub car: usize,
    /// Bridge coordinates z (modal amplitudes, or the free FE DOFs in the FE form).
    pub z: &'s [f64],
    /// ż.
    pub zd: &'s [f64],
    /// z̈.
    pub zdd: &'s [f64],
    /// Free vehicle DOFs u_f, in the order of `free` given to [`CarModel::new`].
    pub uf: &'s [f64],
    /// u̇_f.
    pub ufd: &'s [f64],
    /// ü_f.
    pub ufdd: &'s [f64],
    /// Constrained DOFs q_c = B z (wheelset by wheelset y, z, φ; zero on rigid ground).
    pub qc: &'s [f64],
    /// q̇_c = B ż + v B′ z.
    pub qcd: &'s [f64],
    /// q̈_c = B z̈ + 2v B′ ż + v² B″ z.
    pub qcdd: &'s [f64],
    /// Recovered generalized contact forces W_c λ on the constrained DOFs, N, N m.
    pub rc: &'s [f64],
    /// Whether each wheelset is on the deck.
    pub wheel_on: &'s [bool],
}

struct CarWork {
    uf: V,
    ufd: V,
    ufdd: V,
    ua: V,
    uv: V,
    g: V,
    rhs_v: V,
    rhs_a: V,
    hc: V,
    yc: V,
    qc: V,
    qcd: V,
    qcdd: V,
    bq1: V,
    tmp_f: V,
    rc: V,
    b: [Vec<f64>; 3],
    /// Bridge coordinates touched by this car's rows this step (all of them in modal form).
    active: Vec<usize>,
    on: bool,
    wheel_on: Vec<bool>,
    was_on: Vec<bool>,
    /// Structural unit under each wheelset this step and the step before.
    wheel_unit: Vec<usize>,
    was_unit: Vec<usize>,
    /// Element under each wheelset this step and the step before, and the wheelset's arc
    /// position, m.
    wheel_elem: Vec<usize>,
    was_elem: Vec<usize>,
    wheel_s: Vec<f64>,
    qc_int: Vec<[f64; 3]>,
    /// Constrained rows (3 per wheelset) on the deck this step.
    rows_on: Vec<usize>,
    /// Whether the car has been on the deck at any step so far.
    ever_on: bool,
    /// Never on the deck yet: at rest on the rigid approach, in the same state as every other
    /// such car.
    waiting: bool,
    /// B₀, B₁, B₂ on the active coordinates (12 × n_active, row-major) and T = S₀B₀ + S₁B₁ +
    /// S₂B₂.
    bact: [Vec<f64>; 3],
    tact: Vec<f64>,
    tcol: Vec<f64>,
    acc: Vec<f64>,
}

impl VbiRun<'_> {
    /// Time at which the last wheelset leaves the deck (the first enters at t = 0), s.
    pub fn exit_time(&self) -> f64 {
        let car = self.car;
        let front = car.wheel_x.first().copied().unwrap_or(0.0);
        let rear = car.wheel_x.last().copied().unwrap_or(0.0);
        let last = self
            .car_offsets
            .iter()
            .fold(0.0_f64, |m, &o| m.max(o + front - rear));
        (self.bridge.model.spec.total_length() + last) / self.speed
    }

    /// Run.
    pub fn run(&self) -> Result<VbiOutcome> {
        self.run_probed(None)
    }

    /// Run, handing the state of every car (and of the bridge) after every step to `probe`
    /// (tests and diagnostics; [`VbiRun::run`] passes `None`, and a probe does not change the
    /// results).
    pub fn run_probed(&self, probe: Option<&mut dyn FnMut(&StepProbe<'_>)>) -> Result<VbiOutcome> {
        self.run_impl(probe, None, None)
    }

    /// Run, recording the time histories of the observation points and/or of the cars
    /// (car-body accelerations and contact forces). Recording does not change the results.
    pub fn run_recorded(
        &self,
        obs: Option<&mut super::ObsHistory>,
        vehicles: Option<&mut super::VehicleHistory>,
    ) -> Result<VbiOutcome> {
        self.run_impl(None, obs, vehicles)
    }

    fn run_impl(
        &self,
        mut probe: Option<&mut dyn FnMut(&StepProbe<'_>)>,
        mut obs_hist: Option<&mut super::ObsHistory>,
        mut veh_hist: Option<&mut super::VehicleHistory>,
    ) -> Result<VbiOutcome> {
        let b = self.bridge;
        let model = &b.model;
        let nm = &self.newmark;
        let v = self.speed;
        let modal = self.form == BridgeForm::Modal;
        let n = if modal { b.modes.len() } else { model.n_free };
        let n_obs = b.obs.len();
        let car = self.car;
        // FE form: dense effective stiffness K + a0 M + a1 C (the coupled system is solved
        // densely; meant as the reference form for moderate meshes).
        let khat_dense = if modal {
            Vec::new()
        } else {
            let khat = model
                .K
                .combine(1.0, &model.M, nm.a0)?
                .combine(1.0, &b.C, nm.a1)?;
            khat.to_dense()
        };
        let mut fe_r1 = vec![0.0; if modal { 0 } else { n }];
        let mut fe_r2 = vec![0.0; if modal { 0 } else { n }];
        let (nf, nc) = (car.nf, car.nc);
        let nw = car.wheelsets();
        let front = car.wheel_x.first().copied().unwrap_or(0.0);
        let t_exit = self.exit_time();
        let steps = ((t_exit + self.free_vibration) / nm.dt).ceil() as usize;
        if let Some(h) = veh_hist.as_deref_mut() {
            h.reserve(steps, self.car_offsets.len(), nw);
        }
        let omega2: Vec<f64> = b.modes.iter().map(|m| m.omega * m.omega).collect();
        let cmod: Vec<f64> = b
            .modes
            .iter()
            .map(|m| b.rayleigh.alpha + b.rayleigh.beta * m.omega * m.omega)
            .collect();
        let n_modes = b.modes.len();
        // Structural unit of each mode (a multi-unit deck's modes live on one span each): a car
        // couples only to the modes of the units under its wheels, and the others stay
        // uncoupled (diagonal) in the step.
        let mode_unit: Vec<usize> = b
            .modes
            .iter()
            .map(|m| {
                let (imax, _) = m
                    .shape
                    .iter()
                    .enumerate()
                    .fold((0, 0.0_f64), |acc, (i, x)| {
                        if x.abs() > acc.1 {
                            (i, x.abs())
                        } else {
                            acc
                        }
                    });
                model.nodes[model.free_dof_owner[imax].0].unit
            })
            .collect();
        let n_units = model.units.len();
        let mut unit_modes: Vec<Vec<usize>> = vec![Vec::new(); n_units];
        for (i, &u) in mode_unit.iter().enumerate() {
            unit_modes[u].push(i);
        }
        // Per element, the contact rows (y, z, φ) as cubics in ξ (nodal-frame element DOFs), the
        // observation influences of the rows as cubics too, and in modal form the modes that do
        // not vanish on the element with the rows' cubic coefficients in those modes,
        // `[row][power][mode]` (the other modes' entries stay zero).
        let n_el = model.elements.len();
        let row_poly: Vec<[[crate::bridge::frame_element::Vec12; 4]; 3]> = (0..n_el)
            .map(|e| model.contact_row_poly(e, car.r0))
            .collect();
        let infl_poly: Vec<[[f64; 4]; 3]> = (0..n_el * n_obs * 2)
            .map(|i| {
                let e = i / (2 * n_obs);
                let x = &b.elem_infl[i];
                std::array::from_fn(|k| std::array::from_fn(|p| row_poly[e][k][p].dot(x)))
            })
            .collect();
        let (elem_nz, elem_poly): (Vec<Vec<usize>>, Vec<Vec<f64>>) = if modal {
            (0..n_el)
                .map(|e| {
                    let g = &b.elem_modes[e * n_modes..(e + 1) * n_modes];
                    let list: Vec<usize> = (0..n_modes)
                        .filter(|&m| g[m].iter().any(|x| *x != 0.0))
                        .collect();
                    let len = list.len();
                    let mut table = vec![0.0; 12 * len];
                    for k in 0..3 {
                        for p in 0..4 {
                            for (j, &m) in list.iter().enumerate() {
                                table[(k * 4 + p) * len + j] = row_poly[e][k][p].dot(&g[m]);
                            }
                        }
                    }
                    (list, table)
                })
                .unzip()
        } else {
            (Vec::new(), Vec::new())
        };
        let mut rows_buf = vec![[0.0; 3]; n_modes];
        let mut active_all: Vec<usize> = Vec::with_capacity(n);
        let mut is_active = vec![false; n];
        let mut ared = vec![0.0; n * n];
        let mut rred = vec![0.0; n];
        let mut units_on = vec![false; n_units];
        let mut q = vec![0.0; n];
        let mut qd = vec![0.0; n];
        let mut qdd = vec![0.0; n];
        let mut za = vec![0.0; n];
        let mut zv = vec![0.0; n];
        let mut amat = vec![0.0; n * n];
        let mut rhs = vec![0.0; n];
        let mut fmodal = vec![0.0; n];
        let mut infl_v: Vec<[[f64; 3]; 2]> =
            vec![[[0.0; 3]; 2]; self.car_offsets.len() * nw * n_obs];
        let mut st_dyn = vec![[0.0_f64; 2]; n_obs];
        let mut st_ref = vec![[0.0_f64; 2]; n_obs];
        let mut work: Vec<CarWork> = self
            .car_offsets
            .iter()
            .map(|_| CarWork {
                uf: car.uf0.clone(),
                ufd: V::zeros(nf),
                ufdd: V::zeros(nf),
                ua: V::zeros(nf),
                uv: V::zeros(nf),
                g: V::zeros(nf),
                rhs_v: V::zeros(nc),
                rhs_a: V::zeros(nc),
                hc: V::zeros(nc),
                yc: V::zeros(nc),
                qc: V::zeros(nc),
                qcd: V::zeros(nc),
                qcdd: V::zeros(nc),
                bq1: V::zeros(nc),
                tmp_f: V::zeros(nf),
                rc: V::zeros(nc),
                b: [vec![0.0; nc * n], vec![0.0; nc * n], vec![0.0; nc * n]],
                active: Vec::with_capacity(if modal { n } else { 12 * nw }),
                on: false,
                wheel_on: vec![false; nw],
                was_on: vec![false; nw],
                wheel_unit: vec![0; nw],
                was_unit: vec![0; nw],
                wheel_elem: vec![0; nw],
                was_elem: vec![0; nw],
                wheel_s: vec![0.0; nw],
                qc_int: vec![[0.0; 3]; nc],
                rows_on: Vec::with_capacity(nc),
                ever_on: false,
                waiting: false,
                bact: [vec![0.0; nc * n], vec![0.0; nc * n], vec![0.0; nc * n]],
                tact: vec![0.0; nc * n],
                tcol: vec![0.0; nc],
                acc: vec![0.0; n],
            })
            .collect();
        let p0 = if nw > 0 {
            (0..nw).map(|w| car.rc0[3 * w + 1]).sum::<f64>() / (2.0 * nw as f64)
        } else {
            0.0
        };
        let mut records: Vec<CarRecord> = self
            .car_offsets
            .iter()
            .map(|_| {
                let cap = if self.keep_histories { steps + 1 } else { 0 };
                CarRecord {
                    min_wheel_load: f64::INFINITY,
                    static_wheel_load: p0,
                    accel_vertical: Vec::with_capacity(cap),
                    accel_lateral: Vec::with_capacity(cap),
                    disp_vertical: Vec::with_capacity(cap),
                    ..Default::default()
                }
            })
            .collect();
        let mut peaks = vec![([0.0_f64; 2], [0.0_f64; 2], 0.0_f64, [0.0_f64; 2]); n_obs];
        let mut max_resid: f64 = 0.0;

        for step in 1..=steps {
            let t = step as f64 * nm.dt;
            for i in 0..n {
                za[i] = nm.a0 * q[i] + nm.a2 * qd[i] + nm.a3 * qdd[i];
                zv[i] = nm.a1 * q[i] + nm.a4 * qd[i] + nm.a5 * qdd[i];
            }
            if modal {
                amat.iter_mut().for_each(|x| *x = 0.0);
                for i in 0..n {
                    amat[i * n + i] = omega2[i] + nm.a0 + nm.a1 * cmod[i];
                    rhs[i] = za[i] + cmod[i] * zv[i];
                }
            } else {
                amat.copy_from_slice(&khat_dense);
                model.M.mul_vec(&za, &mut fe_r1);
                b.C.mul_vec(&zv, &mut fe_r2);
                for i in 0..n {
                    rhs[i] = fe_r1[i] + fe_r2[i];
                }
            }
            let mut leader_found = false;
            for (c, wk) in work.iter_mut().enumerate() {
                wk.on = false;
                wk.active.clear();
                wk.rows_on.clear();
                units_on.iter_mut().for_each(|x| *x = false);
                for w in 0..nw {
                    let s = v * t - self.car_offsets[c] + car.wheel_x[w] - front;
                    wk.wheel_on[w] = false;
                    // Rows of a wheelset that was on the deck are cleared when it leaves, and
                    // before they are refilled unless every entry is overwritten.
                    let clear = |b: &mut [Vec<f64>; 3]| {
                        for bm in b.iter_mut() {
                            bm[3 * w * n..(3 * w + 3) * n]
                                .iter_mut()
                                .for_each(|x| *x = 0.0);
                        }
                    };
                    let Some(p) = model.locate(s) else {
                        if wk.was_on[w] {
                            clear(&mut wk.b);
                        }
                        continue;
                    };
                    wk.wheel_on[w] = true;
                    wk.on = true;
                    wk.rows_on.extend(3 * w..3 * w + 3);
                    let e = p.element;
                    let el = &model.elements[e];
                    let (xi, l) = (p.xi, el.length);
                    wk.wheel_unit[w] = model.nodes[el.nodes[0]].unit;
                    wk.wheel_elem[w] = e;
                    wk.wheel_s[w] = s;
                    if wk.was_on[w] && !(modal && elem_nz[e].len() == n) {
                        clear(&mut wk.b);
                    }
                    if modal {
                        let u = model.nodes[el.nodes[0]].unit;
                        if !units_on[u] {
                            units_on[u] = true;
                            wk.active.extend_from_slice(&unit_modes[u]);
                        }
                    } else {
                        for i in el.dofs.iter().flatten() {
                            if !wk.active.contains(i) {
                                wk.active.push(*i);
                            }
                        }
                    }
                    let [bm0, bm1, bm2] = &mut wk.b;
                    for k in 0..3 {
                        let at = (3 * w + k) * n..(3 * w + k + 1) * n;
                        let (d0, d1, d2) =
                            (&mut bm0[at.clone()], &mut bm1[at.clone()], &mut bm2[at]);
                        if modal {
                            // B, B′, B″ of the row in the modes that do not vanish on the element.
                            let (list, poly) = (&elem_nz[e], &elem_poly[e]);
                            let len = list.len();
                            let c = |p: usize| &poly[(k * 4 + p) * len..(k * 4 + p + 1) * len];
                            let (c0, c1, c2, c3) = (c(0), c(1), c(2), c(3));
                            let out = &mut rows_buf[..len];
                            for j in 0..len {
                                out[j] = eval_row_poly([c0[j], c1[j], c2[j], c3[j]], xi, l);
                            }
                            if len == n {
                                for (j, r) in out.iter().enumerate() {
                                    (d0[j], d1[j], d2[j]) = (r[0], r[1], r[2]);
                                }
                            } else {
                                for (&mode, r) in list.iter().zip(out.iter()) {
                                    (d0[mode], d1[mode], d2[mode]) = (r[0], r[1], r[2]);
                                }
                            }
                        } else {
                            let pk = &row_poly[e][k];
                            for (slot, i) in el.dofs.iter().enumerate() {
                                if let Some(i) = i {
                                    let r =
                                        eval_row_poly(std::array::from_fn(|p| pk[p][slot]), xi, l);
                                    d0[*i] += r[0];
                                    d1[*i] += r[1];
                                    d2[*i] += r[2];
                                }
                            }
                        }
                    }
                    for o in 0..n_obs {
                        let mut dots = [[0.0; 3]; 2];
                        for (qq, dq) in dots.iter_mut().enumerate() {
                            let cf = &infl_poly[(e * n_obs + o) * 2 + qq];
                            for k in 0..3 {
                                dq[k] = eval_row_poly(cf[k], xi, l)[0];
                            }
                        }
                        infl_v[(c * nw + w) * n_obs + o] = dots;
                    }
                }
                // Ascending, so that sums over the active coordinates run in index order.
                wk.active.sort_unstable();
                // A car that has never reached the deck is at rest on the rigid approach in the
                // same state as every other such car (they all start in the same state and
                // see no input): the first one is integrated, the others copy its state.
                wk.waiting = !wk.on && !wk.ever_on;
                wk.ever_on |= wk.on;
                if wk.waiting {
                    if leader_found {
                        continue;
                    }
                    leader_found = true;
                }
                wk.ua.copy_from(&wk.uf);
                wk.ua *= nm.a0;
                wk.ua.axpy(nm.a2, &wk.ufd, 1.0);
                wk.ua.axpy(nm.a3, &wk.ufdd, 1.0);
                wk.uv.copy_from(&wk.uf);
                wk.uv *= nm.a1;
                wk.uv.axpy(nm.a4, &wk.ufd, 1.0);
                wk.uv.axpy(nm.a5, &wk.ufdd, 1.0);
                wk.rhs_v.fill(0.0);
                wk.rhs_a.fill(0.0);
                if wk.on {
                    let full = wk.active.len() == n;
                    for &r in &wk.rows_on {
                        let r0 = &wk.b[0][r * n..(r + 1) * n];
                        let r1 = &wk.b[1][r * n..(r + 1) * n];
                        let (mut sv, mut sa) = (0.0, 0.0);
                        if full {
                            for (((&b0, &b1), &a), &vv) in r0.iter().zip(r1).zip(&za).zip(&zv) {
                                sv += b0 * vv;
                                sa += b0 * a + 2.0 * v * b1 * vv;
                            }
                        } else {
                            for &i in &wk.active {
                                sv += r0[i] * zv[i];
                                sa += r0[i] * za[i] + 2.0 * v * r1[i] * zv[i];
                            }
                        }
                        wk.rhs_v[r] = sv;
                        wk.rhs_a[r] = sa;
                    }
                }
                // g_f = F_f + M_ff û_a + C_ff û_v + C_fc (B ẑ_v)
                wk.g.copy_from(&car.f0_f);
                match &car.m_ff_diag {
                    Some(d) => diag_add(wk.g.as_mut_slice(), d, wk.ua.as_slice()),
                    None => gemv_add(wk.g.as_mut_slice(), car.m_ff.as_slice(), wk.ua.as_slice()),
                }
                car.sp.c_ff.add(wk.g.as_mut_slice(), wk.uv.as_slice());
                if !wk.on {
                    continue;
                }
                car.sp.c_fc.add(wk.g.as_mut_slice(), wk.rhs_v.as_slice());
                // h_c = M_cc rhs_a + C_cc rhs_v + C_cf û_v + F_c ; y_c = E A⁻¹ g − h_c
                wk.hc.copy_from(&car.f0_c);
                match &car.m_cc_diag {
                    Some(d) => diag_add(wk.hc.as_mut_slice(), d, wk.rhs_a.as_slice()),
                    None => gemv_add(
                        wk.hc.as_mut_slice(),
                        car.m_cc.as_slice(),
                        wk.rhs_a.as_slice(),
                    ),
                }
                car.sp.c_cc.add(wk.hc.as_mut_slice(), wk.rhs_v.as_slice());
                car.sp.c_cf.add(wk.hc.as_mut_slice(), wk.uv.as_slice());
                gemv_set(wk.yc.as_mut_slice(), car.e_ainv.as_slice(), wk.g.as_slice());
                wk.yc -= &wk.hc;
                // A += Bᵀ (S₀B + S₁B′ + S₂B″), rhs −= Bᵀ y_c, on the active coordinates: T =
                // S₀B₀ + S₁B₁ + S₂B₂ (12 × n_a, each entry summed in gemv order), then the
                // rank-12 update row by row.
                let na = wk.active.len();
                // B on the active coordinates: B itself when they are all of them.
                if na != n {
                    for (o, ba) in wk.bact.iter_mut().enumerate() {
                        for r in 0..nc {
                            let src = &wk.b[o][r * n..(r + 1) * n];
                            let dst = &mut ba[r * na..(r + 1) * na];
                            for (d, &col) in dst.iter_mut().zip(&wk.active) {
                                *d = src[col];
                            }
                        }
                    }
                }
                let bsrc = if na == n { &wk.b } else { &wk.bact };
                // T column by column (each entry summed in gemv order: S₀ terms, S₁, S₂).
                let tact = &mut wk.tact[..nc * na];
                let tcol = &mut wk.tcol[..nc];
                match (&car.s2_diag, &car.s01_12) {
                    // All coordinates active (modal form): T = S₀B₀ + S₁B₁ as two products
                    // (B rows off the deck are zero), then the diagonal S₂B₂.
                    (Some(d), _) if na == n && modal => {
                        let mut tm = MatMut::from_row_major_slice_mut(&mut tact[..], nc, n);
                        for (o, (sm, beta)) in [(&car.s0, Accum::Replace), (&car.s1, Accum::Add)]
                            .into_iter()
                            .enumerate()
                        {
                            let sf = MatRef::from_column_major_slice(sm.as_slice(), nc, nc);
                            let bo = MatRef::from_row_major_slice(&bsrc[o][..nc * n], nc, n);
                            matmul(tm.as_mut(), beta, sf, bo, 1.0, Par::Seq);
                        }
                        for &r in &wk.rows_on {
                            let b2 = &bsrc[2][r * n..(r + 1) * n];
                            for (tv, &bv) in tact[r * n..(r + 1) * n].iter_mut().zip(b2) {
                                *tv += d[r] * bv;
                            }
                        }
                    }
                    // The multibody car: four wheelsets, fixed-size columns.
                    (Some(d), Some(s01)) => {
                        for a in 0..na {
                            let t = t_column12(s01, d, &wk.rows_on, bsrc, na, a);
                            for (r, &tv) in t.iter().enumerate() {
                                tact[r * na + a] = tv;
                            }
                        }
                    }
                    _ => {
                        for a in 0..na {
                            tcol.iter_mut().for_each(|x| *x = 0.0);
                            for (o, sm) in [&car.s0, &car.s1, &car.s2].into_iter().enumerate() {
                                let sm = sm.as_slice();
                                for &j in &wk.rows_on {
                                    let bj = bsrc[o][j * na + a];
                                    let sc = &sm[j * nc..(j + 1) * nc];
                                    for (tv, &sv) in tcol.iter_mut().zip(sc) {
                                        *tv = sv * bj + *tv;
                                    }
                                }
                            }
                            for (r, &tv) in tcol.iter().enumerate() {
                                tact[r * na + a] = tv;
                            }
                        }
                    }
                }
                let acc = &mut wk.acc[..na];
                if na == n && modal {
                    // A += B₀ᵀ T over all coordinates (B₀ rows off the deck are zero), and
                    // rhs −= B₀ᵀ y_c.
                    let b0 = MatRef::from_row_major_slice(&bsrc[0][..nc * n], nc, n);
                    let tm = MatRef::from_row_major_slice(&*tact, nc, n);
                    let am = MatMut::from_row_major_slice_mut(&mut amat[..], n, n);
                    matmul(am, Accum::Add, b0.transpose(), tm, 1.0, Par::Seq);
                    for (i, rh) in rhs.iter_mut().enumerate() {
                        let mut acc_r = 0.0;
                        for &r in &wk.rows_on {
                            acc_r += bsrc[0][r * n + i] * wk.yc[r];
                        }
                        *rh -= acc_r;
                    }
                    continue;
                }
                for (ia, &i) in wk.active.iter().enumerate() {
                    acc.iter_mut().for_each(|x| *x = 0.0);
                    for &r in &wk.rows_on {
                        let bri = bsrc[0][r * na + ia];
                        for (av, &tv) in acc.iter_mut().zip(&tact[r * na..(r + 1) * na]) {
                            *av += bri * tv;
                        }
                    }
                    let arow = &mut amat[i * n..(i + 1) * n];
                    if na == n {
                        for (x, &av) in arow.iter_mut().zip(acc.iter()) {
                            *x += av;
                        }
                    } else {
                        for (&col, &av) in wk.active.iter().zip(acc.iter()) {
                            arow[col] += av;
                        }
                    }
                    let mut acc_r = 0.0;
                    for &r in &wk.rows_on {
                        acc_r += bsrc[0][r * na + ia] * wk.yc[r];
                    }
                    rhs[i] -= acc_r;
                }
            }
            let solved = if modal {
                // Coupled block on the active modes, diagonal elsewhere.
                active_all.clear();
                is_active.iter_mut().for_each(|x| *x = false);
                for wk in &work {
                    if wk.on {
                        for &i in &wk.active {
                            if !is_active[i] {
                                is_active[i] = true;
                                active_all.push(i);
                            }
                        }
                    }
                }
                active_all.sort_unstable();
                let na = active_all.len();
                for i in 0..n {
                    if !is_active[i] {
                        rhs[i] /= amat[i * n + i];
                    }
                }
                for (a, &i) in active_all.iter().enumerate() {
                    rred[a] = rhs[i];
                    for (c, &j) in active_all.iter().enumerate() {
                        ared[a * na + c] = amat[i * n + j];
                    }
                }
                let ok = lu_solve_in_place(na, &mut ared[..na * na], &mut rred[..na]);
                for (a, &i) in active_all.iter().enumerate() {
                    rhs[i] = rred[a];
                }
                ok
            } else {
                lu_solve_in_place(n, &mut amat, &mut rhs)
            };
            if !solved {
                return Err(Error::numerical(
                    format!("coupled step {step} at t = {t:.4} s"),
                    "singular coupled system",
                ));
            }
            for i in 0..n {
                let a1 = nm.a0 * (rhs[i] - q[i]) - nm.a2 * qd[i] - nm.a3 * qdd[i];
                qd[i] += nm.dt * ((1.0 - nm.gamma) * qdd[i] + nm.gamma * a1);
                qdd[i] = a1;
                q[i] = rhs[i];
            }
            fmodal.iter_mut().for_each(|x| *x = 0.0);
            st_dyn.iter_mut().for_each(|x| *x = [0.0; 2]);
            st_ref.iter_mut().for_each(|x| *x = [0.0; 2]);
            let mut rest_state: Option<(V, V, V, V)> = None;
            for (c, wk) in work.iter_mut().enumerate() {
                wk.qc.fill(0.0);
                wk.qcd.fill(0.0);
                wk.qcdd.fill(0.0);
                wk.bq1.fill(0.0);
                if wk.on {
                    for &r in &wk.rows_on {
                        let r0 = &wk.b[0][r * n..(r + 1) * n];
                        let r1 = &wk.b[1][r * n..(r + 1) * n];
                        let r2 = &wk.b[2][r * n..(r + 1) * n];
                        let (mut x0, mut x1, mut xd, mut xdd) = (0.0, 0.0, 0.0, 0.0);
                        if wk.active.len() == n {
                            for i in 0..n {
                                let (b0, b1, b2) = (r0[i], r1[i], r2[i]);
                                x0 += b0 * q[i];
                                x1 += b1 * q[i];
                                xd += b0 * qd[i] + v * b1 * q[i];
                                xdd += b0 * qdd[i] + 2.0 * v * b1 * qd[i] + v * v * b2 * q[i];
                            }
                        } else {
                            for &i in &wk.active {
                                x0 += r0[i] * q[i];
                                x1 += r1[i] * q[i];
                                xd += r0[i] * qd[i] + v * r1[i] * q[i];
                                xdd +=
                                    r0[i] * qdd[i] + 2.0 * v * r1[i] * qd[i] + v * v * r2[i] * q[i];
                            }
                        }
                        wk.qc[r] = x0;
                        wk.bq1[r] = x1;
                        wk.qcd[r] = xd;
                        wk.qcdd[r] = xdd;
                    }
                }
                // Constraint check: integrate q_c independently from q̈_c.
                for w in 0..nw {
                    // Restart on entering the deck and at each joint of a multi-unit deck,
                    // where the units rotate independently at their supports.
                    // (Also where a wheelset crossed more than one node in a step, which the
                    // jump correction below does not cover: elements shorter than v Δt.)
                    let restart = wk.wheel_on[w]
                        && (!wk.was_on[w]
                            || wk.wheel_unit[w] != wk.was_unit[w]
                            || wk.wheel_elem[w].abs_diff(wk.was_elem[w]) > 1);
                    // Crossing a node inside a unit: the rails are continuous and w, v are C¹,
                    // but the twist is linear by element, so the rows with a twist term (the
                    // lateral row's (h_r + r₀) θ_x, the vertical row's e θ_x, the roll row)
                    // change slope at the node, and q̇_c = B ż + v B′ z jumps there, at a time t*
                    // known from the wheelset's arc position. No acceleration integrates a
                    // velocity jump: it is taken from the two sides (Δv = q̇_c − the integrated
                    // velocity) and its displacement Δv (t − t*) added.
                    let crossed = wk.wheel_on[w] && !restart && wk.wheel_elem[w] != wk.was_elem[w];
                    let tau = if crossed {
                        let e = wk.wheel_elem[w].max(wk.was_elem[w]);
                        let s_node = e as f64 * model.element_arc;
                        ((wk.wheel_s[w] - s_node) / v).clamp(0.0, nm.dt)
                    } else {
                        0.0
                    };
                    for k in 0..3 {
                        let r = 3 * w + k;
                        let st = &mut wk.qc_int[r];
                        if restart {
                            *st = [wk.qc[r], wk.qcd[r], wk.qcdd[r]];
                        } else if wk.wheel_on[w] {
                            let [u0, v0, a0] = *st;
                            let a1 = wk.qcdd[r];
                            let mut u1 = u0
                                + nm.dt * v0
                                + nm.dt * nm.dt * ((0.5 - nm.beta) * a0 + nm.beta * a1);
                            let mut v1 = v0 + nm.dt * ((1.0 - nm.gamma) * a0 + nm.gamma * a1);
                            if crossed {
                                let jump = wk.qcd[r] - v1;
                                u1 += jump * tau;
                                v1 = wk.qcd[r];
                            }
                            *st = [u1, v1, a1];
                            // Lateral and vertical rows in m, the roll row as the rail-level
                            // displacement b φ.
                            let scale = if k == 2 { car.b } else { 1.0 };
                            max_resid = max_resid.max(scale * (u1 - wk.qc[r]).abs());
                        } else {
                            *st = [0.0; 3];
                        }
                    }
                    wk.was_on[w] = wk.wheel_on[w];
                    wk.was_unit[w] = wk.wheel_unit[w];
                    wk.was_elem[w] = wk.wheel_elem[w];
                }
                match (&rest_state, wk.waiting) {
                    (Some((uf, ufd, ufdd, rc)), true) => {
                        // At rest on the approach like the first such car: same state.
                        wk.uf.copy_from(uf);
                        wk.ufd.copy_from(ufd);
                        wk.ufdd.copy_from(ufdd);
                        wk.rc.copy_from(rc);
                    }
                    _ => {
                        // u_f = A⁻¹ (g − H₀ q_c − H₁ B′z)
                        wk.tmp_f.copy_from(&wk.g);
                        if wk.on {
                            car.sp.h0.sub(wk.tmp_f.as_mut_slice(), wk.qc.as_slice());
                            car.sp.h1.sub(wk.tmp_f.as_mut_slice(), wk.bq1.as_slice());
                        }
                        // ua reused as the new u_f
                        gemv_set(
                            wk.ua.as_mut_slice(),
                            car.a_inv.as_slice(),
                            wk.tmp_f.as_slice(),
                        );
                        for i in 0..nf {
                            let u1 = wk.ua[i];
                            let a1 =
                                nm.a0 * (u1 - wk.uf[i]) - nm.a2 * wk.ufd[i] - nm.a3 * wk.ufdd[i];
                            wk.ufd[i] += nm.dt * ((1.0 - nm.gamma) * wk.ufdd[i] + nm.gamma * a1);
                            wk.ufdd[i] = a1;
                            wk.uf[i] = u1;
                        }
                        // W_c λ = M_cc q̈_c + C_cc q̇_c + C_cf u̇_f + K_cf u_f + K_cc q_c − F_c
                        wk.rc.copy_from(&car.f0_c);
                        match &car.m_cc_diag {
                            Some(d) => {
                                for ((y, &di), &x) in
                                    wk.rc.iter_mut().zip(d.iter()).zip(wk.qcdd.iter())
                                {
                                    *y = di * x + (-1.0 * *y);
                                }
                            }
                            None => wk.rc.gemv(1.0, &car.m_cc, &wk.qcdd, -1.0),
                        }
                        if wk.on {
                            car.sp.c_cc.add(wk.rc.as_mut_slice(), wk.qcd.as_slice());
                        }
                        car.sp.c_cf.add(wk.rc.as_mut_slice(), wk.ufd.as_slice());
                        car.sp.k_cf.add(wk.rc.as_mut_slice(), wk.uf.as_slice());
                        if wk.on {
                            car.sp.k_cc.add(wk.rc.as_mut_slice(), wk.qc.as_slice());
                        }
                        if wk.waiting {
                            rest_state = Some((
                                wk.uf.clone(),
                                wk.ufd.clone(),
                                wk.ufdd.clone(),
                                wk.rc.clone(),
                            ));
                        }
                    }
                }
                if let Some(p) = probe.as_mut() {
                    p(&StepProbe {
                        step,
                        t,
                        car: c,
                        z: &q,
                        zd: &qd,
                        zdd: &qdd,
                        uf: wk.uf.as_slice(),
                        ufd: wk.ufd.as_slice(),
                        ufdd: wk.ufdd.as_slice(),
                        qc: wk.qc.as_slice(),
                        qcd: wk.qcd.as_slice(),
                        qcdd: wk.qcdd.as_slice(),
                        rc: wk.rc.as_slice(),
                        wheel_on: &wk.wheel_on,
                    });
                }
                let rec = &mut records[c];
                for (d, slot) in car.body_dofs.iter().enumerate() {
                    if let Some(i) = slot {
                        rec.peak_car_accel[d] = rec.peak_car_accel[d].max(wk.ufdd[*i].abs());
                    }
                }
                if self.keep_histories {
                    rec.accel_lateral
                        .push(car.body_dofs[0].map_or(0.0, |i| wk.ufdd[i]));
                    rec.accel_vertical
                        .push(car.body_dofs[1].map_or(0.0, |i| wk.ufdd[i]));
                    rec.disp_vertical
                        .push(car.body_dofs[1].map_or(0.0, |i| wk.uf[i]));
                }
                if let Some(h) = veh_hist.as_deref_mut() {
                    h.t.push(t);
                    h.car.push(c + 1);
                    for (d, slot) in car.body_dofs.iter().enumerate() {
                        h.car_accel[d].push(slot.map_or(0.0, |i| wk.ufdd[i]));
                    }
                }
                for w in 0..nw {
                    let r3 = [wk.rc[3 * w], wk.rc[3 * w + 1], wk.rc[3 * w + 2]];
                    let [pl, pr, qt] = wheel_forces(r3, car.b, car.r0);
                    if let Some(h) = veh_hist.as_deref_mut() {
                        h.contact_t.push(t);
                        h.contact_car.push(c + 1);
                        h.wheelset.push(w + 1);
                        h.left_wheel_load.push(pl);
                        h.right_wheel_load.push(pr);
                        h.lateral_force.push(qt);
                    }
                    rec.max_wheel_load = rec.max_wheel_load.max(pl.max(pr));
                    rec.min_wheel_load = rec.min_wheel_load.min(pl.min(pr));
                    rec.max_lateral_force = rec.max_lateral_force.max(qt.abs());
                    let pmin = pl.min(pr);
                    if pmin > 0.0 {
                        rec.max_derailment = rec.max_derailment.max(0.5 * qt.abs() / pmin);
                    } else {
                        rec.wheel_lift_off = true;
                    }
                    if !wk.wheel_on[w] {
                        continue;
                    }
                    for k in 0..3 {
                        let row = &wk.b[0][(3 * w + k) * n..(3 * w + k + 1) * n];
                        if wk.active.len() == n {
                            for (f, &x) in fmodal.iter_mut().zip(row) {
                                *f -= x * r3[k];
                            }
                        } else {
                            for &i in &wk.active {
                                fmodal[i] -= row[i] * r3[k];
                            }
                        }
                    }
                    for o in 0..n_obs {
                        let d = infl_v[(c * nw + w) * n_obs + o];
                        for qq in 0..2 {
                            st_dyn[o][qq] -= d[qq][0] * r3[0] + d[qq][1] * r3[1] + d[qq][2] * r3[2];
                        }
                        st_ref[o][0] -= d[0][1] * car.rc0[3 * w + 1];
                        st_ref[o][1] -= d[1][0] * car.rc0[3 * w];
                    }
                }
            }
            let after = t > t_exit;
            for o in 0..n_obs {
                let mut disp = [0.0; 2];
                let mut acc = 0.0;
                if modal {
                    for (qq, dq) in disp.iter_mut().enumerate() {
                        let phi = &b.phi_obs[o][qq];
                        let mut d = st_dyn[o][qq];
                        for i in 0..n {
                            d += phi[i] * (q[i] - fmodal[i] / omega2[i]);
                        }
                        *dq = d;
                    }
                    for i in 0..n {
                        acc += b.phi_obs[o][0][i] * qdd[i];
                    }
                } else {
                    let ob = &b.obs[o];
                    let el = &model.elements[ob.point.element];
                    let de = el.gather(&q);
                    disp = [ob.rows[0].dot(&de), ob.rows[1].dot(&de)];
                    acc = ob.rows[0].dot(&el.gather(&qdd));
                }
                if !(disp[0].is_finite() && disp[1].is_finite() && acc.is_finite()) {
                    return Err(Error::numerical(
                        format!("coupled step {step} at t = {t:.4} s"),
                        "non-finite response",
                    ));
                }
                if let Some(h) = obs_hist.as_deref_mut() {
                    h.push(t, o, disp, acc, st_ref[o]);
                }
                let pk = &mut peaks[o];
                pk.0[0] = pk.0[0].max(disp[0].abs());
                pk.0[1] = pk.0[1].max(disp[1].abs());
                pk.1[0] = pk.1[0].max(st_ref[o][0].abs());
                pk.1[1] = pk.1[1].max(st_ref[o][1].abs());
                pk.2 = pk.2.max(acc.abs());
                if after {
                    pk.3[0] = pk.3[0].max(disp[0].abs());
                    pk.3[1] = pk.3[1].max(disp[1].abs());
                }
            }
        }
        let points = b
            .obs
            .iter()
            .zip(&peaks)
            .map(|(ob, pk)| {
                let impact = |d: f64, s: f64| if s > 0.0 { (d - s) / s } else { f64::NAN };
                super::ObsResult {
                    span: ob.span + 1,
                    s_m: ob.s,
                    peak_vertical_disp_m: pk.0[0],
                    peak_radial_disp_m: pk.0[1],
                    static_vertical_disp_m: pk.1[0],
                    pseudo_static_radial_disp_m: pk.1[1],
                    impact_factor_vertical: impact(pk.0[0], pk.1[0]),
                    impact_factor_radial: impact(pk.0[1], pk.1[1]),
                    peak_vertical_accel_m_s2: pk.2,
                    residual_vertical_amplitude_m: pk.3[0],
                    residual_radial_amplitude_m: pk.3[1],
                }
            })
            .collect();
        Ok(VbiOutcome {
            points,
            cars: records,
            constraint_drift: max_resid,
            steps,
            dt: nm.dt,
        })
    }
}
