//! The tables of a run: one row per job (jobs, timings), per job and observation point
//! (bridge), per job and car (vehicles), and the time histories of a job.

use super::plan::{Job, Plan};
use super::runner::JobResult;
use crate::error::Result;
use crate::output::{write_table, ColumnData, Table};
use crate::simulation::JobOutcome;
use crate::solver::{ObsHistory, PreparedBridge, VehicleHistory};
use std::path::{Path, PathBuf};

/// The time histories of a job's observation points as a table (one row per step and point).
pub fn history_table(h: &ObsHistory, pb: &PreparedBridge) -> Table {
    let span: Vec<i64> = h
        .point
        .iter()
        .map(|&o| pb.obs.get(o).map_or(0, |p| p.span as i64 + 1))
        .collect();
    let mut t = Table::new();
    t.push("t_s", ColumnData::F64(h.t.clone()));
    t.push(
        "point",
        ColumnData::I64(h.point.iter().map(|&p| p as i64).collect()),
    );
    t.push("span", ColumnData::I64(span));
    t.push("vertical_disp_m", ColumnData::F64(h.vertical_disp.clone()));
    t.push("radial_disp_m", ColumnData::F64(h.radial_disp.clone()));
    t.push(
        "vertical_accel_m_s2",
        ColumnData::F64(h.vertical_accel.clone()),
    );
    t.push(
        "static_vertical_disp_m",
        ColumnData::F64(h.static_vertical.clone()),
    );
    t.push(
        "pseudo_static_radial_disp_m",
        ColumnData::F64(h.pseudo_static_radial.clone()),
    );
    t
}

/// The car-body acceleration histories of a job's cars as a table (one row per step and car).
pub fn car_history_table(h: &VehicleHistory) -> Table {
    let mut t = Table::new();
    t.push("t_s", ColumnData::F64(h.t.clone()));
    t.push(
        "car",
        ColumnData::I64(h.car.iter().map(|&c| c as i64).collect()),
    );
    let names = [
        "car_accel_lateral_m_s2",
        "car_accel_vertical_m_s2",
        "car_accel_yaw_rad_s2",
        "car_accel_roll_rad_s2",
        "car_accel_pitch_rad_s2",
    ];
    for (name, a) in names.iter().zip(&h.car_accel) {
        t.push(*name, ColumnData::F64(a.clone()));
    }
    t
}

/// The contact-force histories of a job's cars (one row per step, car and wheelset).
pub fn contact_history_table(h: &VehicleHistory) -> Table {
    let mut t = Table::new();
    t.push("t_s", ColumnData::F64(h.contact_t.clone()));
    let ints = |v: &[usize]| ColumnData::I64(v.iter().map(|&c| c as i64).collect());
    t.push("car", ints(&h.contact_car));
    t.push("wheelset", ints(&h.wheelset));
    t.push(
        "left_wheel_load_n",
        ColumnData::F64(h.left_wheel_load.clone()),
    );
    t.push(
        "right_wheel_load_n",
        ColumnData::F64(h.right_wheel_load.clone()),
    );
    t.push("lateral_force_n", ColumnData::F64(h.lateral_force.clone()));
    t
}

/// Write a job's histories: `STEM.parquet` (observation points) and, for jobs with cars,
/// `STEM-cars.parquet` and `STEM-contact.parquet`, each atomically; returns the paths.
pub fn write_histories(
    stem: &Path,
    obs: &ObsHistory,
    vehicles: &VehicleHistory,
    pb: &PreparedBridge,
    metadata: &[(String, String)],
) -> Result<Vec<PathBuf>> {
    let with = |suffix: &str| {
        let mut name = stem.file_name().unwrap_or_default().to_os_string();
        name.push(suffix);
        stem.with_file_name(name)
    };
    let mut written = Vec::new();
    let p = with(".parquet");
    write_table(&p, &history_table(obs, pb), metadata)?;
    written.push(p);
    if !vehicles.t.is_empty() {
        let p = with("-cars.parquet");
        write_table(&p, &car_history_table(vehicles), metadata)?;
        written.push(p);
        let p = with("-contact.parquet");
        write_table(&p, &contact_history_table(vehicles), metadata)?;
        written.push(p);
    }
    Ok(written)
}

/// The four tables of a run with no rows (the schema of an empty shard).
pub(super) fn empty_table(plan: &Plan, name: &str) -> Table {
    let [j, b, v, t] = chunk_tables(plan, &[], &[]);
    match name {
        "jobs" => j,
        "bridge" => b,
        "vehicles" => v,
        _ => t,
    }
}

/// Column type of an axis key from its values.
pub(super) fn axis_column(plan: &Plan, k: usize, jobs: &[Job]) -> ColumnData {
    let all = plan.spec.axes.iter().flat_map(|a| a.values.iter()).nth(k);
    let kind = all.map_or(0, |vals| {
        if vals.iter().all(|v| v.is_integer()) {
            0
        } else if vals.iter().all(|v| v.is_integer() || v.is_float()) {
            1
        } else if vals.iter().all(|v| v.is_bool()) {
            2
        } else {
            3
        }
    });
    fn val(j: &Job, k: usize) -> &toml::Value {
        &j.values[k]
    }
    let get = |j| val(j, k);
    match kind {
        0 => ColumnData::I64(
            jobs.iter()
                .map(|j| get(j).as_integer().unwrap_or(0))
                .collect(),
        ),
        1 => ColumnData::F64(
            jobs.iter()
                .map(|j| {
                    let v = get(j);
                    v.as_float()
                        .or_else(|| v.as_integer().map(|i| i as f64))
                        .unwrap_or(f64::NAN)
                })
                .collect(),
        ),
        2 => ColumnData::Bool(
            jobs.iter()
                .map(|j| get(j).as_bool().unwrap_or(false))
                .collect(),
        ),
        _ => ColumnData::Str(
            jobs.iter()
                .map(|j| match get(j) {
                    toml::Value::String(s) => s.clone(),
                    v => v.to_string(),
                })
                .collect(),
        ),
    }
}

/// The jobs, bridge, vehicles and timings tables of one chunk. Results that do not apply
/// (any result of a failed job, a vehicle frequency of a moving-force job, a Sperling index of
/// a record shorter than 2 s) are nulls.
pub(super) fn chunk_tables(plan: &Plan, jobs: &[Job], results: &[JobResult]) -> [Table; 4] {
    let mut jt = Table::new();
    jt.push(
        "job_index",
        ColumnData::U64(jobs.iter().map(|j| j.index as u64).collect()),
    );
    jt.push(
        "job_id",
        ColumnData::Str(jobs.iter().map(|j| j.id.clone()).collect()),
    );
    jt.push(
        "status",
        ColumnData::Str(
            results
                .iter()
                .map(|r| if r.outcome.is_ok() { "ok" } else { "failed" }.to_string())
                .collect(),
        ),
    );
    jt.push(
        "message",
        ColumnData::Str(
            results
                .iter()
                .map(|r| r.outcome.as_ref().err().cloned().unwrap_or_default())
                .collect(),
        ),
    );
    for (k, key) in plan.keys.iter().enumerate() {
        jt.push(key.clone(), axis_column(plan, k, jobs));
    }
    let f = |g: &dyn Fn(&JobOutcome) -> f64| -> Vec<f64> {
        results
            .iter()
            .map(|r| r.outcome.as_ref().map_or(f64::NAN, g))
            .collect()
    };
    let ok: Vec<bool> = results.iter().map(|r| r.outcome.is_ok()).collect();
    jt.push_f64_or_null("speed_kmh", f(&|o| o.speed_kmh));
    jt.push_f64_or_null("f_vertical_hz", f(&|o| o.f_vertical_hz));
    jt.push_f64_or_null("f_lateral_hz", f(&|o| o.f_lateral_hz));
    jt.push_f64_or_null("s_b_vertical", f(&|o| o.s_b_vertical));
    jt.push_f64_or_null("s_b_lateral", f(&|o| o.s_b_lateral));
    jt.push_f64_or_null("peak_deck_accel_m_s2", f(&|o| o.peak_deck_accel_m_s2));
    jt.push_f64_or_null("deck_accel_limit_m_s2", f(&|o| o.deck_accel_limit_m_s2));
    jt.push_nullable(
        "deck_accel_exceeded",
        ColumnData::Bool(
            results
                .iter()
                .map(|r| r.outcome.as_ref().is_ok_and(|o| o.deck_accel_exceeded))
                .collect(),
        ),
        ok.clone(),
    );
    jt.push_nullable(
        "bridge_modes_used",
        ColumnData::I64(
            results
                .iter()
                .map(|r| r.outcome.as_ref().map_or(0, |o| o.bridge_modes_used as i64))
                .collect(),
        ),
        ok.clone(),
    );
    jt.push_nullable(
        "steps",
        ColumnData::I64(
            results
                .iter()
                .map(|r| r.outcome.as_ref().map_or(0, |o| o.steps as i64))
                .collect(),
        ),
        ok,
    );
    for k in 0..5 {
        jt.push_f64_or_null(
            format!("f_vehicle_{}_hz", k + 1),
            f(&|o| o.vehicle_frequencies_hz.get(k).copied().unwrap_or(f64::NAN)),
        );
    }
    for k in 0..5 {
        jt.push_f64_or_null(
            format!("s_v_{}", k + 1),
            f(&|o| o.s_v.get(k).copied().unwrap_or(f64::NAN)),
        );
    }
    jt.push_f64_or_null("constraint_drift_m", f(&|o| o.constraint_drift_m));

    // Bridge rows: one per job and observation point.
    let mut ix = Vec::new();
    let mut ids = Vec::new();
    let mut point = Vec::new();
    let mut span = Vec::new();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); 10];
    for (j, r) in jobs.iter().zip(results) {
        if let Ok(o) = &r.outcome {
            for (p, x) in o.points.iter().enumerate() {
                ix.push(j.index as u64);
                ids.push(j.id.clone());
                point.push(p as i64);
                span.push(x.span as i64);
                let vals = [
                    x.s_m,
                    x.peak_vertical_disp_m,
                    x.peak_radial_disp_m,
                    x.static_vertical_disp_m,
                    x.pseudo_static_radial_disp_m,
                    x.impact_factor_vertical,
                    x.impact_factor_radial,
                    x.peak_vertical_accel_m_s2,
                    x.residual_vertical_amplitude_m,
                    x.residual_radial_amplitude_m,
                ];
                for (c, v) in cols.iter_mut().zip(vals) {
                    c.push(v);
                }
            }
        }
    }
    let mut bt = Table::new();
    bt.push("job_index", ColumnData::U64(ix));
    bt.push("job_id", ColumnData::Str(ids));
    bt.push("point", ColumnData::I64(point));
    bt.push("span", ColumnData::I64(span));
    let names = [
        "s_m",
        "peak_vertical_disp_m",
        "peak_radial_disp_m",
        "static_vertical_disp_m",
        "pseudo_static_radial_disp_m",
        "impact_factor_vertical",
        "impact_factor_radial",
        "peak_vertical_accel_m_s2",
        "residual_vertical_amplitude_m",
        "residual_radial_amplitude_m",
    ];
    for (n, c) in names.iter().zip(cols) {
        bt.push_f64_or_null(*n, c);
    }

    // Vehicle rows: one per job and car (sprung-mass and multibody vehicles).
    let mut vix = Vec::new();
    let mut vids = Vec::new();
    let mut vcar = Vec::new();
    let mut vlift = Vec::new();
    let vnames = [
        "peak_car_accel_lateral_m_s2",
        "peak_car_accel_vertical_m_s2",
        "peak_car_accel_roll_rad_s2",
        "peak_car_accel_yaw_rad_s2",
        "peak_car_accel_pitch_rad_s2",
        "max_wheel_load_n",
        "min_wheel_load_n",
        "static_wheel_load_n",
        "derailment_coefficient",
        "wheel_unloading_rate",
        "peak_lateral_wheelset_force_n",
        "sperling_vertical",
        "sperling_lateral",
    ];
    let mut vcols: Vec<Vec<f64>> = vec![Vec::new(); vnames.len()];
    for (j, r) in jobs.iter().zip(results) {
        if let Ok(o) = &r.outcome {
            for c in &o.cars {
                vix.push(j.index as u64);
                vids.push(j.id.clone());
                vcar.push(c.car as i64);
                vlift.push(c.wheel_lift_off);
                let vals = [
                    c.peak_car_accel_lateral_m_s2,
                    c.peak_car_accel_vertical_m_s2,
                    c.peak_car_accel_roll_rad_s2,
                    c.peak_car_accel_yaw_rad_s2,
                    c.peak_car_accel_pitch_rad_s2,
                    c.max_wheel_load_n,
                    c.min_wheel_load_n,
                    c.static_wheel_load_n,
                    c.derailment_coefficient,
                    c.wheel_unloading_rate,
                    c.peak_lateral_wheelset_force_n,
                    c.sperling_vertical,
                    c.sperling_lateral,
                ];
                for (col, v) in vcols.iter_mut().zip(vals) {
                    col.push(v);
                }
            }
        }
    }
    let mut vt = Table::new();
    vt.push("job_index", ColumnData::U64(vix));
    vt.push("job_id", ColumnData::Str(vids));
    vt.push("car", ColumnData::I64(vcar));
    for (n, c) in vnames.iter().zip(vcols) {
        vt.push_f64_or_null(*n, c);
    }
    vt.push("wheel_lift_off", ColumnData::Bool(vlift));

    let mut tt = Table::new();
    tt.push(
        "job_index",
        ColumnData::U64(jobs.iter().map(|j| j.index as u64).collect()),
    );
    tt.push(
        "job_id",
        ColumnData::Str(jobs.iter().map(|j| j.id.clone()).collect()),
    );
    tt.push(
        "wall_time_s",
        ColumnData::F64(results.iter().map(|r| r.wall_s).collect()),
    );
    [jt, bt, vt, tt]
}
