//! Run one job: prepare (or reuse) the bridge, build the train, integrate, reduce.
//! No I/O and no threads here.

use crate::error::Result;
use crate::scenario::{Scenario, VehicleModel};
use crate::solver::{MovingForceRun, Newmark, ObsHistory, ObsResult, PreparedBridge};
use crate::units::ms_to_kmh;
use crate::vehicle::hslm::hslm;
use serde::Serialize;

/// Everything a job reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JobOutcome {
    /// Train speed, km/h.
    pub speed_kmh: f64,
    /// First vertical bridge frequency, Hz.
    pub f_vertical_hz: f64,
    /// First lateral bridge frequency, Hz.
    pub f_lateral_hz: f64,
    /// S^B = v/(f L) for the first vertical mode (Eq. 21 in [seed]).
    pub s_b_vertical: f64,
    /// S^B = v/(f L) for the first lateral mode.
    pub s_b_lateral: f64,
    /// Number of bridge modes kept in the modal form (all DOFs in the FE form).
    pub bridge_modes_used: usize,
    /// Number of time steps.
    pub steps: usize,
    /// Largest peak vertical deck acceleration over the observation points, m/s².
    pub peak_deck_accel_m_s2: f64,
    /// EN 1990 deck-acceleration limit for the track type, m/s².
    pub deck_accel_limit_m_s2: f64,
    /// Whether the limit is exceeded.
    pub deck_accel_exceeded: bool,
    /// Results per observation point.
    pub points: Vec<ObsResult>,
}

/// Key identifying the shared bridge work of a scenario (bridge, observation points, modal
/// cut-off): jobs with equal keys share one [`PreparedBridge`].
pub fn bridge_key(sc: &Scenario) -> String {
    serde_json::json!({
        "bridge": sc.bridge,
        "observe": sc.observe,
        "cutoff": sc.solver.modal_cutoff_hz,
    })
    .to_string()
}

/// Prepare the bridge of a scenario.
pub fn prepare(sc: &Scenario) -> Result<PreparedBridge> {
    PreparedBridge::new(&sc.bridge, &sc.observe, sc.solver.modal_cutoff_hz)
}

/// Run one job on a prepared bridge (which must come from [`prepare`] on a scenario with the
/// same [`bridge_key`]).
pub fn simulate(
    sc: &Scenario,
    bridge: &PreparedBridge,
    history: Option<&mut ObsHistory>,
) -> Result<JobOutcome> {
    let newmark = Newmark::new(sc.solver.dt, sc.solver.gamma, sc.solver.beta)?;
    let train = &sc.train;
    let h = train.hslm.as_deref().and_then(hslm);
    let axles = train.axles(h);
    let points = match sc.vehicle {
        VehicleModel::MovingForce => {
            let run = MovingForceRun {
                bridge,
                axles: &axles,
                speed: train.speed,
                newmark,
                form: sc.solver.form,
                free_vibration: sc.solver.free_vibration,
                static_correction: sc.solver.static_correction,
            };
            run.run(history)?
        }
    };
    let steps = {
        let last = axles.last().map_or(0.0, |a| a.offset);
        let t_end = (sc.bridge.total_length() + last) / train.speed + sc.solver.free_vibration;
        (t_end / newmark.dt).ceil() as usize
    };
    let l = sc.bridge.span_length;
    let peak_acc = points
        .iter()
        .map(|p| p.peak_vertical_accel_m_s2)
        .fold(0.0, f64::max);
    let limit = sc.bridge.track.acceleration_limit();
    Ok(JobOutcome {
        speed_kmh: ms_to_kmh(train.speed),
        f_vertical_hz: bridge.f_vertical_hz,
        f_lateral_hz: bridge.f_lateral_hz,
        s_b_vertical: train.speed / (bridge.f_vertical_hz * l),
        s_b_lateral: train.speed / (bridge.f_lateral_hz * l),
        bridge_modes_used: match sc.solver.form {
            crate::solver::BridgeForm::Modal => bridge.modes.len(),
            crate::solver::BridgeForm::Fe => bridge.model.n_free,
        },
        steps,
        peak_deck_accel_m_s2: peak_acc,
        deck_accel_limit_m_s2: limit,
        deck_accel_exceeded: peak_acc > limit,
        points,
    })
}
