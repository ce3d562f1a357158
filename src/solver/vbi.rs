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

use super::newmark::Newmark;
use super::prepared::PreparedBridge;
use super::BridgeForm;
use crate::error::{Error, Result};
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
    c_ff: M,
    c_fc: M,
    c_cf: M,
    k_cf: M,
    m_cc: M,
    c_cc: M,
    k_cc: M,
    f0_f: V,
    f0_c: V,
    a_inv: M,
    e_ainv: M,
    h0: M,
    h1: M,
    s0: M,
    s1: M,
    s2: M,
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
        Ok(Self {
            nf: free.len(),
            nc: cons.len(),
            m_ff,
            c_ff,
            c_fc,
            c_cf,
            k_cf,
            m_cc,
            c_cc,
            k_cc,
            f0_f,
            f0_c,
            a_inv,
            e_ainv,
            h0,
            h1,
            s0,
            s1,
            s2,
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
    /// Largest derailment coefficient Q/P (Q = |λ_T|/2 on the less loaded wheel).
    pub max_derailment: f64,
    /// Static wheel load P₀ (mean over the wheels), N.
    pub static_wheel_load: f64,
    /// Car-body vertical acceleration history (one value per step), m/s².
    pub accel_vertical: Vec<f64>,
    /// Car-body lateral acceleration history, m/s².
    pub accel_lateral: Vec<f64>,
    /// Vertical displacement history of the first free DOF listed as car-body z, m.
    pub disp_vertical: Vec<f64>,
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
    /// Largest difference, m, between the wheelset vertical displacement q_c = B z and the same
    /// DOF integrated independently from q̈_c = B z̈ + 2v B′ ż + v² B″ z: a check of the
    /// moving-contact terms of Eq. (13), O(Δt²). (The position-level constraint itself holds
    /// exactly by elimination. The vertical row is C¹ along the deck for e = 0; with a track
    /// eccentricity the twist term adds slope jumps at the nodes and the check reads them too.)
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
    tcol: V,
    bc: [V; 3],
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
    qc_int: Vec<[f64; 3]>,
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
    pub fn run_probed(
        &self,
        mut probe: Option<&mut dyn FnMut(&StepProbe<'_>)>,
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
                tcol: V::zeros(nc),
                bc: [V::zeros(nc), V::zeros(nc), V::zeros(nc)],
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
                qc_int: vec![[0.0; 3]; nc],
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
            for (c, wk) in work.iter_mut().enumerate() {
                wk.ua.copy_from(&wk.uf);
                wk.ua *= nm.a0;
                wk.ua.axpy(nm.a2, &wk.ufd, 1.0);
                wk.ua.axpy(nm.a3, &wk.ufdd, 1.0);
                wk.uv.copy_from(&wk.uf);
                wk.uv *= nm.a1;
                wk.uv.axpy(nm.a4, &wk.ufd, 1.0);
                wk.uv.axpy(nm.a5, &wk.ufdd, 1.0);
                wk.on = false;
                for bm in wk.b.iter_mut() {
                    bm.iter_mut().for_each(|x| *x = 0.0);
                }
                wk.active.clear();
                units_on.iter_mut().for_each(|x| *x = false);
                for w in 0..nw {
                    let s = v * t - self.car_offsets[c] + car.wheel_x[w] - front;
                    wk.wheel_on[w] = false;
                    let Some(p) = model.locate(s) else { continue };
                    wk.wheel_on[w] = true;
                    wk.on = true;
                    let rows = model.contact_rows_at(p, car.r0);
                    let e = p.element;
                    let el = &model.elements[e];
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
                    for (order, bm) in wk.b.iter_mut().enumerate() {
                        for k in 0..3 {
                            let row = &rows[order][k];
                            let dst = &mut bm[(3 * w + k) * n..(3 * w + k + 1) * n];
                            if modal {
                                for (mode, d) in dst.iter_mut().enumerate() {
                                    *d = row.dot(&b.elem_modes[e * n_modes + mode]);
                                }
                            } else {
                                for (slot, i) in el.dofs.iter().enumerate() {
                                    if let Some(i) = i {
                                        dst[*i] += row[slot];
                                    }
                                }
                            }
                        }
                    }
                    for o in 0..n_obs {
                        let mut dots = [[0.0; 3]; 2];
                        for (qq, dq) in dots.iter_mut().enumerate() {
                            let x = &b.elem_infl[(e * n_obs + o) * 2 + qq];
                            for k in 0..3 {
                                dq[k] = rows[0][k].dot(x);
                            }
                        }
                        infl_v[(c * nw + w) * n_obs + o] = dots;
                    }
                }
                wk.rhs_v.fill(0.0);
                wk.rhs_a.fill(0.0);
                if wk.on {
                    for r in 0..nc {
                        let r0 = &wk.b[0][r * n..(r + 1) * n];
                        let r1 = &wk.b[1][r * n..(r + 1) * n];
                        let (mut sv, mut sa) = (0.0, 0.0);
                        for i in 0..n {
                            sv += r0[i] * zv[i];
                            sa += r0[i] * za[i] + 2.0 * v * r1[i] * zv[i];
                        }
                        wk.rhs_v[r] = sv;
                        wk.rhs_a[r] = sa;
                    }
                }
                // g_f = F_f + M_ff û_a + C_ff û_v + C_fc (B ẑ_v)
                wk.g.copy_from(&car.f0_f);
                wk.g.gemv(1.0, &car.m_ff, &wk.ua, 1.0);
                wk.g.gemv(1.0, &car.c_ff, &wk.uv, 1.0);
                wk.g.gemv(1.0, &car.c_fc, &wk.rhs_v, 1.0);
                if !wk.on {
                    continue;
                }
                // h_c = M_cc rhs_a + C_cc rhs_v + C_cf û_v + F_c ; y_c = E A⁻¹ g − h_c
                wk.hc.copy_from(&car.f0_c);
                wk.hc.gemv(1.0, &car.m_cc, &wk.rhs_a, 1.0);
                wk.hc.gemv(1.0, &car.c_cc, &wk.rhs_v, 1.0);
                wk.hc.gemv(1.0, &car.c_cf, &wk.uv, 1.0);
                wk.yc.gemv(1.0, &car.e_ainv, &wk.g, 0.0);
                wk.yc -= &wk.hc;
                // A += Bᵀ (S₀B + S₁B′ + S₂B″), rhs −= Bᵀ y_c
                for &col in &wk.active {
                    for (o, bc) in wk.bc.iter_mut().enumerate() {
                        for r in 0..nc {
                            bc[r] = wk.b[o][r * n + col];
                        }
                    }
                    wk.tcol.gemv(1.0, &car.s0, &wk.bc[0], 0.0);
                    wk.tcol.gemv(1.0, &car.s1, &wk.bc[1], 1.0);
                    wk.tcol.gemv(1.0, &car.s2, &wk.bc[2], 1.0);
                    for &i in &wk.active {
                        let mut acc = 0.0;
                        for r in 0..nc {
                            acc += wk.b[0][r * n + i] * wk.tcol[r];
                        }
                        amat[i * n + col] += acc;
                    }
                }
                for &i in &wk.active {
                    let mut acc = 0.0;
                    for r in 0..nc {
                        acc += wk.b[0][r * n + i] * wk.yc[r];
                    }
                    rhs[i] -= acc;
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
            for (c, wk) in work.iter_mut().enumerate() {
                wk.qc.fill(0.0);
                wk.qcd.fill(0.0);
                wk.qcdd.fill(0.0);
                wk.bq1.fill(0.0);
                if wk.on {
                    for r in 0..nc {
                        let r0 = &wk.b[0][r * n..(r + 1) * n];
                        let r1 = &wk.b[1][r * n..(r + 1) * n];
                        let r2 = &wk.b[2][r * n..(r + 1) * n];
                        let (mut x0, mut x1, mut xd, mut xdd) = (0.0, 0.0, 0.0, 0.0);
                        for i in 0..n {
                            x0 += r0[i] * q[i];
                            x1 += r1[i] * q[i];
                            xd += r0[i] * qd[i] + v * r1[i] * q[i];
                            xdd += r0[i] * qdd[i] + 2.0 * v * r1[i] * qd[i] + v * v * r2[i] * q[i];
                        }
                        wk.qc[r] = x0;
                        wk.bq1[r] = x1;
                        wk.qcd[r] = xd;
                        wk.qcdd[r] = xdd;
                    }
                }
                // Constraint check: integrate q_c independently from q̈_c.
                for w in 0..nw {
                    for k in 0..3 {
                        let r = 3 * w + k;
                        let st = &mut wk.qc_int[r];
                        if wk.wheel_on[w] && !wk.was_on[w] {
                            *st = [wk.qc[r], wk.qcd[r], wk.qcdd[r]];
                        } else if wk.wheel_on[w] {
                            let [u0, v0, a0] = *st;
                            let a1 = wk.qcdd[r];
                            let u1 = u0
                                + nm.dt * v0
                                + nm.dt * nm.dt * ((0.5 - nm.beta) * a0 + nm.beta * a1);
                            let v1 = v0 + nm.dt * ((1.0 - nm.gamma) * a0 + nm.gamma * a1);
                            *st = [u1, v1, a1];
                            // Vertical row only: with linear torsion interpolation the twist
                            // and the lateral row (v − (h_r + r₀) θ_x) have slope jumps at the
                            // nodes, i.e. velocity jumps that no acceleration integrates.
                            if k == 1 {
                                max_resid = max_resid.max((u1 - wk.qc[r]).abs());
                            }
                        } else {
                            *st = [0.0; 3];
                        }
                    }
                    wk.was_on[w] = wk.wheel_on[w];
                }
                // u_f = A⁻¹ (g − H₀ q_c − H₁ B′z)
                wk.tmp_f.copy_from(&wk.g);
                wk.tmp_f.gemv(-1.0, &car.h0, &wk.qc, 1.0);
                wk.tmp_f.gemv(-1.0, &car.h1, &wk.bq1, 1.0);
                wk.ua.gemv(1.0, &car.a_inv, &wk.tmp_f, 0.0); // ua reused as the new u_f
                for i in 0..nf {
                    let u1 = wk.ua[i];
                    let a1 = nm.a0 * (u1 - wk.uf[i]) - nm.a2 * wk.ufd[i] - nm.a3 * wk.ufdd[i];
                    wk.ufd[i] += nm.dt * ((1.0 - nm.gamma) * wk.ufdd[i] + nm.gamma * a1);
                    wk.ufdd[i] = a1;
                    wk.uf[i] = u1;
                }
                // W_c λ = M_cc q̈_c + C_cc q̇_c + C_cf u̇_f + K_cf u_f + K_cc q_c − F_c
                wk.rc.copy_from(&car.f0_c);
                wk.rc.gemv(1.0, &car.m_cc, &wk.qcdd, -1.0);
                wk.rc.gemv(1.0, &car.c_cc, &wk.qcd, 1.0);
                wk.rc.gemv(1.0, &car.c_cf, &wk.ufd, 1.0);
                wk.rc.gemv(1.0, &car.k_cf, &wk.uf, 1.0);
                wk.rc.gemv(1.0, &car.k_cc, &wk.qc, 1.0);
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
                for w in 0..nw {
                    let r3 = [wk.rc[3 * w], wk.rc[3 * w + 1], wk.rc[3 * w + 2]];
                    let [pl, pr, qt] = wheel_forces(r3, car.b, car.r0);
                    rec.max_wheel_load = rec.max_wheel_load.max(pl.max(pr));
                    rec.min_wheel_load = rec.min_wheel_load.min(pl.min(pr));
                    rec.max_lateral_force = rec.max_lateral_force.max(qt.abs());
                    let pmin = pl.min(pr);
                    if pmin > 0.0 {
                        rec.max_derailment = rec.max_derailment.max(0.5 * qt.abs() / pmin);
                    }
                    if !wk.wheel_on[w] {
                        continue;
                    }
                    for k in 0..3 {
                        let row = &wk.b[0][(3 * w + k) * n..(3 * w + k + 1) * n];
                        for i in 0..n {
                            fmodal[i] -= row[i] * r3[k];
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
