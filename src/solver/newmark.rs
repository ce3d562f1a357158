//! Newmark-β time integration constants (average acceleration by default).
//!
//! | symbol | Rust name | meaning | unit |
//! |---|---|---|---|
//! | Δt | `dt` | time step | s |
//! | γ, β | `gamma`, `beta` | Newmark parameters | – |
//! | a₀…a₅ | `a0`…`a5` | effective-stiffness and right-hand-side constants | various |
//!
//! For M ü + C u̇ + K u = f the step solves (K + a₀M + a₁C) u₁ = f₁ + M(a₀u + a₂u̇ + a₃ü) +
//! C(a₁u + a₄u̇ + a₅ü), then ü₁ = a₀(u₁ − u) − a₂u̇ − a₃ü and u̇₁ = u̇ + Δt((1 − γ)ü + γü₁).

use crate::error::{Error, Result};

/// Newmark parameters and derived constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Newmark {
    /// Time step, s.
    pub dt: f64,
    /// γ.
    pub gamma: f64,
    /// β.
    pub beta: f64,
    /// 1/(βΔt²).
    pub a0: f64,
    /// γ/(βΔt).
    pub a1: f64,
    /// 1/(βΔt).
    pub a2: f64,
    /// 1/(2β) − 1.
    pub a3: f64,
    /// γ/β − 1.
    pub a4: f64,
    /// Δt(γ/(2β) − 1).
    pub a5: f64,
}

impl Newmark {
    /// Validate and build. Only unconditionally stable members are accepted
    /// (γ ≥ 1/2 and β ≥ γ/2), so no time-step limit applies.
    pub fn new(dt: f64, gamma: f64, beta: f64) -> Result<Self> {
        if !(dt > 0.0) || !dt.is_finite() {
            return Err(Error::Invalid(format!(
                "time step dt = {dt} s: expected a positive finite step"
            )));
        }
        if !(gamma >= 0.5) || !(beta >= 0.5 * gamma) || !gamma.is_finite() || !beta.is_finite() {
            return Err(Error::Invalid(format!(
                "Newmark gamma = {gamma}, beta = {beta}: expected an unconditionally stable pair, \
                 gamma >= 0.5 and beta >= gamma/2 (average acceleration: 0.5, 0.25)"
            )));
        }
        Ok(Self {
            dt,
            gamma,
            beta,
            a0: 1.0 / (beta * dt * dt),
            a1: gamma / (beta * dt),
            a2: 1.0 / (beta * dt),
            a3: 1.0 / (2.0 * beta) - 1.0,
            a4: gamma / beta - 1.0,
            a5: dt * (gamma / (2.0 * beta) - 1.0),
        })
    }

    /// Average acceleration (γ = 1/2, β = 1/4).
    pub fn average_acceleration(dt: f64) -> Result<Self> {
        Self::new(dt, 0.5, 0.25)
    }

    /// One step of a single-DOF oscillator q̈ + c q̇ + k q = f (unit mass), in place.
    /// `khat_inv` = 1/(k + a₀ + a₁c).
    #[inline]
    pub fn sdof_step(&self, c: f64, khat_inv: f64, f1: f64, q: &mut [f64; 3]) {
        let [u, v, a] = *q;
        let rhs = f1
            + (self.a0 * u + self.a2 * v + self.a3 * a)
            + c * (self.a1 * u + self.a4 * v + self.a5 * a);
        let u1 = rhs * khat_inv;
        let a1 = self.a0 * (u1 - u) - self.a2 * v - self.a3 * a;
        let v1 = v + self.dt * ((1.0 - self.gamma) * a + self.gamma * a1);
        *q = [u1, v1, a1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Free vibration of a unit oscillator: average acceleration conserves energy and has the
    /// period elongation (ωΔt)²/12 to leading order.
    #[test]
    fn sdof_free_vibration_period_error() {
        let w: f64 = 2.0 * std::f64::consts::PI;
        let dt = 0.01;
        let nm = Newmark::average_acceleration(dt).unwrap();
        let khat_inv = 1.0 / (w * w + nm.a0);
        let mut q = [1.0, 0.0, -w * w];
        let mut t = 0.0;
        let mut prev = q[0];
        let mut crossing = None;
        for _ in 0..200 {
            nm.sdof_step(0.0, khat_inv, 0.0, &mut q);
            t += dt;
            // energy conservation
            let e = 0.5 * q[1] * q[1] + 0.5 * w * w * q[0] * q[0];
            assert!((e - 0.5 * w * w).abs() < 1e-10 * w * w);
            if prev > 0.0 && q[0] <= 0.0 && crossing.is_none() {
                crossing = Some(t - dt * q[0] / (q[0] - prev));
            }
            prev = q[0];
        }
        // first zero crossing at a quarter of the numerical period
        let tq = crossing.unwrap();
        let expected = 0.25 * (1.0 + (w * dt).powi(2) / 12.0);
        assert!((tq - expected).abs() < 2e-5, "{tq} vs {expected}");
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(Newmark::new(0.0, 0.5, 0.25).is_err());
        assert!(Newmark::new(-1e-3, 0.5, 0.25).is_err());
        assert!(Newmark::new(f64::NAN, 0.5, 0.25).is_err());
        assert!(Newmark::new(1e-3, 0.4, 0.25).is_err());
        assert!(Newmark::new(1e-3, 0.5, 0.1).is_err());
        assert!(Newmark::new(1e-3, 0.6, 0.3025).is_ok());
    }
}
