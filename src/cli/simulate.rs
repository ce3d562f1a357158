//! `vbisweep simulate`: one job, its reduced results and design checks, as text or JSON, and
//! its time histories on request.

use super::{count, ScenarioArgs};
use crate::error::Result;
use crate::named::Named;
use crate::scenario;
use crate::simulation;
use crate::solver::{ObsHistory, VehicleHistory};

pub(super) fn cmd_simulate(
    sa: &ScenarioArgs,
    json: bool,
    history: Option<&std::path::Path>,
) -> Result<i32> {
    if let Some(path) = history {
        check_history_path(path)?;
    }
    let doc = sa.load()?;
    let sc = scenario::resolve(&doc)?;
    let in_file = |e: crate::Error| e.in_source(doc.file());
    let prepared = simulation::prepare(&sc).map_err(in_file)?;
    let mut hist = history.map(|_| (ObsHistory::default(), VehicleHistory::default()));
    let out = match hist.as_mut() {
        Some((h, vh)) => simulation::simulate_recorded(&sc, &prepared, Some(h), Some(vh)),
        None => simulation::simulate(&sc, &prepared, None),
    }
    .map_err(in_file)?;
    if let (Some(path), Some((h, vh))) = (history, hist) {
        let spec = serde_json::to_string(&sc).unwrap_or_default();
        let stem = path.with_extension("");
        for p in crate::sweep::tables::write_histories(
            &stem,
            &h,
            &vh,
            &prepared,
            &[("vbisweep.scenario".to_string(), spec)],
        )? {
            eprintln!("wrote {}", p.display());
        }
    }
    if json {
        let v = serde_json::json!({ "file": doc.file(), "scenario": sc, "result": out });
        outln!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        outln!(
            "{}: {:.1} km/h, S^B vertical {:.4} (f = {:.4} Hz), lateral {:.4} (f = {:.4} Hz), {} steps",
            doc.file(),
            out.speed_kmh,
            out.s_b_vertical,
            out.f_vertical_hz,
            out.s_b_lateral,
            out.f_lateral_hz,
            out.steps
        );
        outln!("{}", model_line(&sc, &out));
        outln!(
            "{:>4} {:>8} {:>12} {:>12} {:>8} {:>12} {:>12} {:>8} {:>10} {:>12} {:>12}",
            "span",
            "s (m)",
            "w_dyn (m)",
            "w_st (m)",
            "I_vert",
            "v_dyn (m)",
            "v_pst (m)",
            "I_rad",
            "a (m/s2)",
            "w_res (m)",
            "v_res (m)"
        );
        for p in &out.points {
            outln!(
                "{:>4} {:>8.2} {:>12.4e} {:>12.4e} {:>8.4} {:>12.4e} {:>12.4e} {:>8.4} {:>10.4} {:>12.4e} {:>12.4e}",
                p.span,
                p.s_m,
                p.peak_vertical_disp_m,
                p.static_vertical_disp_m,
                p.impact_factor_vertical,
                p.peak_radial_disp_m,
                p.pseudo_static_radial_disp_m,
                p.impact_factor_radial,
                p.peak_vertical_accel_m_s2,
                p.residual_vertical_amplitude_m,
                p.residual_radial_amplitude_m
            );
        }
        if !out.cars.is_empty() {
            outln!(
                "{:>4} {:>10} {:>10} {:>10} {:>10} {:>10} {:>8} {:>8} {:>8} {:>7} {:>7}",
                "car",
                "a_y m/s2",
                "a_z m/s2",
                "roll r/s2",
                "yaw r/s2",
                "pitch r/s2",
                "P_max kN",
                "P_min kN",
                "Q/P",
                "W_z",
                "W_y"
            );
            for c in &out.cars {
                outln!(
                    "{:>4} {:>10.4} {:>10.4} {:>10.5} {:>10.5} {:>10.5} {:>8.1} {:>8.1} {:>8.4} {:>7.3} {:>7.3}",
                    c.car,
                    c.peak_car_accel_lateral_m_s2,
                    c.peak_car_accel_vertical_m_s2,
                    c.peak_car_accel_roll_rad_s2,
                    c.peak_car_accel_yaw_rad_s2,
                    c.peak_car_accel_pitch_rad_s2,
                    c.max_wheel_load_n / 1e3,
                    c.min_wheel_load_n / 1e3,
                    c.derailment_coefficient,
                    c.sperling_vertical,
                    c.sperling_lateral
                );
            }
        }
        outln!(
            "peak deck acceleration {:.3} m/s2 against the EN 1990 limit {} m/s2: {}",
            out.peak_deck_accel_m_s2,
            out.deck_accel_limit_m_s2,
            if out.deck_accel_exceeded {
                "EXCEEDED"
            } else {
                "ok"
            }
        );
        print_job_checks(&out.checks);
    }
    Ok(0)
}

/// The other design checks of one job, for `vbisweep simulate`.
fn print_job_checks(c: &crate::design::JobChecks) {
    let verdict = |p: Option<bool>| match p {
        Some(true) => "ok",
        Some(false) => "FAILS",
        None => "does not apply",
    };
    outln!(
        "design checks at V = {} km/h (docs/design-checks.md): deflection L/{:.0} (limit L/600): {}; \
         transverse radius {:.0} m (at least {} m): {}",
        c.line_speed_kmh,
        1.0 / c.deflection_over_span,
        verdict(Some(c.deflection_pass)),
        c.transverse_radius_m,
        c.transverse_radius_limit_m,
        verdict(c.transverse_radius_pass),
    );
    if c.comfort_pass.is_some() {
        outln!(
            "  car-body acceleration {:.3} m/s2, comfort {} (asked: at most {} m/s2): {}; Q/P {:.3} \
             (at most {}): {}; wheel unloading {:.3} (at most {}): {}",
            c.peak_car_body_accel_m_s2,
            c.comfort_level.unwrap_or("-"),
            c.car_body_accel_limit_m_s2,
            verdict(c.comfort_pass),
            c.max_derailment_coefficient,
            c.derailment_coefficient_limit,
            verdict(c.derailment_pass),
            c.max_wheel_unloading_rate,
            c.wheel_unloading_limit,
            verdict(c.wheel_unloading_pass),
        );
    }
}

/// What `simulate` used: the bridge form and its size, and the vehicle model and cars.
fn model_line(sc: &scenario::Scenario, out: &simulation::JobOutcome) -> String {
    let bridge = match sc.solver.form {
        crate::solver::BridgeForm::Modal => format!(
            "modal form with {} up to {}{}",
            count(out.bridge_modes_used, "mode", "modes"),
            if sc.solver.modal_cutoff_auto {
                format!(
                    "max({} Hz, 1.5 n0, n3) (auto, EN 1990 A2.4.4.2.1)",
                    sc.solver.modal_cutoff_hz
                )
            } else {
                format!("{} Hz", sc.solver.modal_cutoff_hz)
            },
            if sc.solver.static_correction {
                " and static correction"
            } else {
                ""
            }
        ),
        crate::solver::BridgeForm::Fe => format!(
            "direct FE form with {}",
            count(out.bridge_modes_used, "DOF", "DOFs")
        ),
    };
    format!(
        "bridge: {bridge}; vehicle: {}, {}",
        sc.vehicle.model.name(),
        count(sc.train.cars, "car", "cars")
    )
}

/// `simulate --history PATH`: a `.parquet` path in an existing directory (the car and contact
/// histories go beside it), checked before the job runs.
fn check_history_path(path: &std::path::Path) -> Result<()> {
    let bad = |expected: &str| {
        crate::Error::input("--history", "history", path.display(), expected.to_string())
    };
    if path.extension().is_none_or(|e| e != "parquet") {
        return Err(bad("a file name ending in .parquet"));
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => std::path::Path::new("."),
    };
    if !dir.is_dir() {
        return Err(bad("a file in an existing directory"));
    }
    Ok(())
}
