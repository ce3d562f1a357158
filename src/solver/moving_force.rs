//! A train of moving forces on the prepared bridge, integrated in time by Newmark on either the
//! modal (superposition with static correction) or the direct FE form (physics.md §3.6, §5.1).
//!
//! | symbol | Rust name | meaning | unit |
//! |---|---|---|---|
//! | P_a | `axle.load` | vertical force of axle a | N |
//! | F_a | `f_lat` | radial force on the deck from axle a, −m_a v²/R (outward) | N |
//! | q_n | `q[n]` | modal coordinate [displacement, velocity, acceleration] | √kg m |
//! | f_n | `fm[n]` | modal force φ_nᵀ f | √kg m/s² ... N/√kg |
//! | u_st | `st_w`, `st_c` | static response under the weights / the centrifugal forces | m |
//!
//! Loads: every axle on the deck applies −P_a at the track centre (offset e) and F_a at the rail
//! head (height h_r above the axis), through the element shape functions, so the rail offsets
//! twist the deck. Modal form: u = Σ φ_n q_n + (u_st − Σ φ_n f_n/ω_n²) (mode-acceleration
//! static correction, exact static limit for any number of modes); accelerations Σ φ_n q̈_n over
//! the kept modes. Direct FE form: full M, C, K with the effective stiffness factored once per
//! bridge and time step; the two products M(…) and C(…) of the right-hand side are formed in one
//! pass over both bands.

#![allow(non_snake_case)]

use super::newmark::Newmark;
use super::prepared::PreparedBridge;
use super::{BridgeForm, ObsHistory, ObsResult};
use crate::bridge::frame_element::Vec12;
use crate::error::{Error, Result};
use crate::math::SymBanded;
use crate::vehicle::Axle;

/// One moving-force run.
#[derive(Debug, Clone, Copy)]
pub struct MovingForceRun<'a> {
    /// Prepared bridge.
    pub bridge: &'a PreparedBridge,
    /// Axles (offsets behind the first axle).
    pub axles: &'a [Axle],
    /// Speed, m/s.
    pub speed: f64,
    /// Time integration.
    pub newmark: Newmark,
    /// Bridge form.
    pub form: BridgeForm,
    /// Free-vibration time after the last axle leaves the deck, s.
    pub free_vibration: f64,
    /// Apply the static correction in the modal form.
    pub static_correction: bool,
}

struct Peaks {
    disp: [f64; 2],
    stat: [f64; 2],
    accel: f64,
    resid: [f64; 2],
}

impl MovingForceRun<'_> {
    /// Time at which the last axle leaves the deck, s.
    pub fn exit_time(&self) -> f64 {
        let last = self.axles.last().map_or(0.0, |a| a.offset);
        (self.bridge.model.spec.total_length() + last) / self.speed
    }

    /// Run; optionally record time histories of the observation points.
    pub fn run(&self, mut history: Option<&mut ObsHistory>) -> Result<Vec<ObsResult>> {
        let b = self.bridge;
        let model = &b.model;
        let nm = &self.newmark;
        let n_obs = b.obs.len();
        let n_modes = b.modes.len();
        let t_exit = self.exit_time();
        let t_end = t_exit + self.free_vibration;
        let steps = (t_end / nm.dt).ceil() as usize;
        if steps > 50_000_000 {
            return Err(Error::Invalid(format!(
                "{steps} time steps (t_end = {t_end:.1} s, dt = {} s): too many",
                nm.dt
            )));
        }
        let kappa = model.spec.alignment().curvature();
        let v = self.speed;

        // Workspaces (allocated once per job).
        let mut fm = vec![0.0; n_modes];
        let mut q = vec![[0.0_f64; 3]; n_modes];
        let mut st_w = vec![[0.0_f64; 2]; n_obs];
        let mut st_c = vec![[0.0_f64; 2]; n_obs];
        let mut peaks: Vec<Peaks> = (0..n_obs)
            .map(|_| Peaks {
                disp: [0.0; 2],
                stat: [0.0; 2],
                accel: 0.0,
                resid: [0.0; 2],
            })
            .collect();
        let modal = self.form == BridgeForm::Modal;
        let (c_modal, khat_inv): (Vec<f64>, Vec<f64>) = b
            .modes
            .iter()
            .map(|m| {
                let c = b.rayleigh.alpha + b.rayleigh.beta * m.omega * m.omega;
                (c, 1.0 / (m.omega * m.omega + nm.a0 + nm.a1 * c))
            })
            .unzip();
        let nf = model.n_free;
        let fe_factor = if modal {
            None
        } else {
            Some(b.effective_stiffness(nm)?)
        };
        let bw = model.M.bandwidth();
        let mc_band = if modal {
            Vec::new()
        } else {
            interleaved_bands(&model.M, &b.C)?
        };
        let (mut u, mut ud, mut udd, mut f, mut w1, mut w2, mut r1, mut r2) = if modal {
            Default::default()
        } else {
            (
                vec![0.0; nf],
                vec![0.0; nf],
                vec![0.0; nf],
                vec![0.0; nf],
                vec![0.0; nf],
                vec![0.0; nf],
                vec![0.0; nf],
                vec![0.0; nf],
            )
        };

        for step in 0..=steps {
            let t = step as f64 * nm.dt;
            // Loads at time t.
            fm.iter_mut().for_each(|x| *x = 0.0);
            st_w.iter_mut().for_each(|x| *x = [0.0; 2]);
            st_c.iter_mut().for_each(|x| *x = [0.0; 2]);
            if !modal {
                f.iter_mut().for_each(|x| *x = 0.0);
            }
            for axle in self.axles {
                let s = v * t - axle.offset;
                let Some(p) = model.locate(s) else { continue };
                let rows = model.rows_at(p);
                let f_lat = -axle.mass * v * v * kappa;
                let fw: Vec12 = rows[0] * (-axle.load);
                let fc: Vec12 = rows[1] * f_lat;
                let e = p.element;
                if modal {
                    let fe = fw + fc;
                    for (n, fmn) in fm.iter_mut().enumerate() {
                        *fmn += fe.dot(&b.elem_modes[e * n_modes + n]);
                    }
                } else {
                    model.elements[e].scatter_add(&(fw + fc), &mut f);
                }
                for o in 0..n_obs {
                    for qq in 0..2 {
                        let x = &b.elem_infl[(e * n_obs + o) * 2 + qq];
                        st_w[o][qq] += fw.dot(x);
                        st_c[o][qq] += fc.dot(x);
                    }
                }
            }
            // Advance the state to time t (step 0: initial state at rest).
            if step == 0 {
                if modal {
                    for n in 0..n_modes {
                        q[n] = [0.0, 0.0, fm[n]];
                    }
                } else {
                    udd.copy_from_slice(&f);
                    b.M_chol.solve_in_place(&mut udd);
                }
            } else if modal {
                for n in 0..n_modes {
                    nm.sdof_step(c_modal[n], khat_inv[n], fm[n], &mut q[n]);
                }
            } else if let Some(fac) = &fe_factor {
                for i in 0..nf {
                    w1[i] = nm.a0 * u[i] + nm.a2 * ud[i] + nm.a3 * udd[i];
                    w2[i] = nm.a1 * u[i] + nm.a4 * ud[i] + nm.a5 * udd[i];
                }
                mul_vec_pair(&mc_band, bw, [&w1, &w2], [&mut r1, &mut r2]);
                for i in 0..nf {
                    r1[i] += r2[i] + f[i];
                }
                fac.solve_in_place(&mut r1);
                for i in 0..nf {
                    let a1 = nm.a0 * (r1[i] - u[i]) - nm.a2 * ud[i] - nm.a3 * udd[i];
                    ud[i] += nm.dt * ((1.0 - nm.gamma) * udd[i] + nm.gamma * a1);
                    udd[i] = a1;
                    u[i] = r1[i];
                }
            }
            // Observe.
            let after = t > t_exit;
            for o in 0..n_obs {
                let ob = &b.obs[o];
                let mut disp = [0.0; 2];
                let mut acc = 0.0;
                if modal {
                    for qq in 0..2 {
                        let phi = &b.phi_obs[o][qq];
                        let mut d = 0.0;
                        let mut corr = 0.0;
                        for n in 0..n_modes {
                            d += phi[n] * q[n][0];
                            corr += phi[n] * fm[n] / (b.modes[n].omega * b.modes[n].omega);
                        }
                        if self.static_correction {
                            d += st_w[o][qq] + st_c[o][qq] - corr;
                        }
                        disp[qq] = d;
                    }
                    let phi = &b.phi_obs[o][0];
                    for n in 0..n_modes {
                        acc += phi[n] * q[n][2];
                    }
                } else {
                    let el = &model.elements[ob.point.element];
                    let de = el.gather(&u);
                    let ae = el.gather(&udd);
                    disp = [ob.rows[0].dot(&de), ob.rows[1].dot(&de)];
                    acc = ob.rows[0].dot(&ae);
                }
                if !(disp[0].is_finite() && disp[1].is_finite() && acc.is_finite()) {
                    return Err(Error::numerical(
                        format!("time step {step} at t = {t:.4} s"),
                        "non-finite bridge response",
                    ));
                }
                let pk = &mut peaks[o];
                pk.disp[0] = pk.disp[0].max(disp[0].abs());
                pk.disp[1] = pk.disp[1].max(disp[1].abs());
                pk.stat[0] = pk.stat[0].max(st_w[o][0].abs());
                pk.stat[1] = pk.stat[1].max(st_c[o][1].abs());
                pk.accel = pk.accel.max(acc.abs());
                if after {
                    pk.resid[0] = pk.resid[0].max(disp[0].abs());
                    pk.resid[1] = pk.resid[1].max(disp[1].abs());
                }
                if let Some(h) = history.as_deref_mut() {
                    h.push(t, o, disp, acc, [st_w[o][0], st_c[o][1]]);
                }
            }
        }

        Ok(b.obs
            .iter()
            .zip(&peaks)
            .map(|(ob, pk)| {
                let impact = |d: f64, s: f64| if s > 0.0 { (d - s) / s } else { f64::NAN };
                ObsResult {
                    span: ob.span + 1,
                    s_m: ob.s,
                    peak_vertical_disp_m: pk.disp[0],
                    peak_radial_disp_m: pk.disp[1],
                    static_vertical_disp_m: pk.stat[0],
                    pseudo_static_radial_disp_m: pk.stat[1],
                    impact_factor_vertical: impact(pk.disp[0], pk.stat[0]),
                    impact_factor_radial: impact(pk.disp[1], pk.stat[1]),
                    peak_vertical_accel_m_s2: pk.accel,
                    residual_vertical_amplitude_m: pk.resid[0],
                    residual_radial_amplitude_m: pk.resid[1],
                }
            })
            .collect())
    }
}

/// The bands of M and C side by side: row i holds (M[i][i − k], C[i][i − k]) for k = 0..=bw,
/// so that one pass over memory serves both products of the Newmark right-hand side.
fn interleaved_bands(m: &SymBanded, c: &SymBanded) -> Result<Vec<[f64; 2]>> {
    let (n, bw) = (m.n(), m.bandwidth());
    if c.n() != n || c.bandwidth() != bw {
        return Err(Error::numerical(
            "moving-force FE form",
            "mass and damping matrices differ in size or bandwidth",
        ));
    }
    let mut out = vec![[0.0; 2]; n * (bw + 1)];
    for i in 0..n {
        for k in 0..=bw.min(i) {
            out[i * (bw + 1) + k] = [m.get(i, i - k), c.get(i, i - k)];
        }
    }
    Ok(out)
}

/// y₀ = M x₀ and y₁ = C x₁ for the bands of [`interleaved_bands`], in one pass. Each product
/// performs exactly the operations of `SymBanded::mul_vec` in the same order (so the results
/// are bit-identical to two `mul_vec` calls), without bounds checks in the inner loop.
fn mul_vec_pair(band: &[[f64; 2]], bw: usize, x: [&[f64]; 2], y: [&mut [f64]; 2]) {
    let [x0, x1] = x;
    let [y0, y1] = y;
    y0.fill(0.0);
    y1.fill(0.0);
    for (i, row) in band.chunks_exact(bw + 1).enumerate() {
        let (xi0, xi1) = (x0[i], x1[i]);
        let mut acc0 = row[0][0] * xi0;
        let mut acc1 = row[0][1] * xi1;
        let lo = i - bw.min(i);
        // k = 1, 2, … pairs with j = i − k: the slices below, read backwards.
        let lower = row[1..=(i - lo)]
            .iter()
            .zip(x0[lo..i].iter().rev().zip(y0[lo..i].iter_mut().rev()))
            .zip(x1[lo..i].iter().rev().zip(y1[lo..i].iter_mut().rev()));
        for ((a, (xj0, yj0)), (xj1, yj1)) in lower {
            acc0 += a[0] * xj0;
            *yj0 += a[0] * xi0;
            acc1 += a[1] * xj1;
            *yj1 += a[1] * xi1;
        }
        y0[i] += acc0;
        y1[i] += acc1;
    }
}
