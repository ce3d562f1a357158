//! Units policy: SI `f64` everywhere inside the engine. The only conversions live here.

/// Standard gravity, m/s^2.
pub const G: f64 = 9.81;

/// km/h to m/s.
pub fn kmh_to_ms(v_kmh: f64) -> f64 {
    v_kmh / 3.6
}

/// m/s to km/h.
pub fn ms_to_kmh(v_ms: f64) -> f64 {
    v_ms * 3.6
}

/// Hz to rad/s.
pub fn hz_to_rad(f_hz: f64) -> f64 {
    2.0 * std::f64::consts::PI * f_hz
}

/// rad/s to Hz.
pub fn rad_to_hz(omega: f64) -> f64 {
    omega / (2.0 * std::f64::consts::PI)
}
