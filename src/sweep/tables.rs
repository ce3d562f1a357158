//! The tables of a run: one row per job (jobs, timings), per job and observation point
//! (bridge), per job and car (vehicles), and the time histories of a job.

use super::plan::{Job, Plan, ValueKind};
use super::runner::JobResult;
use crate::design::JobChecks;
use crate::error::Result;
use crate::output::layout::HistoryKind;
use crate::output::{write_table, ColumnData, Table};
use crate::simulation::{CarOutcome, JobOutcome};
use crate::solver::{ObsHistory, ObsResult, PreparedBridge, VehicleHistory};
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
    let with = |kind: HistoryKind| {
        let mut name = stem.file_name().unwrap_or_default().to_os_string();
        name.push(kind.suffix());
        name.push(".parquet");
        stem.with_file_name(name)
    };
    let mut written = Vec::new();
    for kind in HistoryKind::ALL {
        let table = match kind {
            HistoryKind::Points => history_table(obs, pb),
            _ if vehicles.t.is_empty() => continue,
            HistoryKind::Cars => car_history_table(vehicles),
            HistoryKind::Contact => contact_history_table(vehicles),
        };
        let p = with(kind);
        write_table(&p, &table, metadata)?;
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

/// Column of axis key `k`, of the type of its values.
pub(super) fn axis_column(plan: &Plan, k: usize, jobs: &[Job]) -> ColumnData {
    let kind = plan.kinds.get(k).copied().unwrap_or(ValueKind::Text);
    fn val(j: &Job, k: usize) -> &toml::Value {
        &j.values[k]
    }
    let get = |j| val(j, k);
    match kind {
        ValueKind::Integer => ColumnData::I64(
            jobs.iter()
                .map(|j| get(j).as_integer().unwrap_or(0))
                .collect(),
        ),
        ValueKind::Float => ColumnData::F64(
            jobs.iter()
                .map(|j| {
                    let v = get(j);
                    v.as_float()
                        .or_else(|| v.as_integer().map(|i| i as f64))
                        .unwrap_or(f64::NAN)
                })
                .collect(),
        ),
        ValueKind::Bool => ColumnData::Bool(
            jobs.iter()
                .map(|j| get(j).as_bool().unwrap_or(false))
                .collect(),
        ),
        ValueKind::Text => ColumnData::Str(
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
    [
        jobs_table(plan, jobs, results),
        bridge_table(jobs, results),
        vehicles_table(jobs, results),
        timings_table(jobs, results),
    ]
}

/// The columns every table starts with: the job's number and id, one row per entry of `rows`.
fn job_columns<'a>(rows: impl Iterator<Item = &'a Job> + Clone) -> Table {
    let mut t = Table::new();
    t.push(
        "job_index",
        ColumnData::U64(rows.clone().map(|j| j.index as u64).collect()),
    );
    t.push(
        "job_id",
        ColumnData::Str(rows.map(|j| j.id.clone()).collect()),
    );
    t
}

/// One row per job: status, the sweep's axis values and the job's results.
fn jobs_table(plan: &Plan, jobs: &[Job], results: &[JobResult]) -> Table {
    let mut jt = job_columns(jobs.iter());
    let status = |r: &JobResult| if r.outcome.is_ok() { "ok" } else { "failed" };
    jt.push(
        "status",
        ColumnData::Str(results.iter().map(|r| status(r).to_string()).collect()),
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
    if let Some(round) = plan.refinement_round {
        jt.push(
            "refinement_round",
            ColumnData::I64(vec![i64::from(round); jobs.len()]),
        );
    }
    let outcomes: Vec<Option<&JobOutcome>> =
        results.iter().map(|r| r.outcome.as_ref().ok()).collect();
    jt.push_optional_records(&JobOutcome::COLUMNS, &outcomes);
    let checks: Vec<Option<&JobChecks>> = outcomes.iter().map(|o| o.map(|o| &o.checks)).collect();
    jt.push_optional_records(&JobChecks::COLUMNS, &checks);
    jt
}

/// The jobs that ran, each with its outcome.
fn ran<'a>(
    jobs: &'a [Job],
    results: &'a [JobResult],
) -> impl Iterator<Item = (&'a Job, &'a JobOutcome)> + Clone {
    jobs.iter()
        .zip(results)
        .filter_map(|(j, r)| r.outcome.as_ref().ok().map(|o| (j, o)))
}

/// One row per job that ran and observation point.
fn bridge_table(jobs: &[Job], results: &[JobResult]) -> Table {
    let rows = ran(jobs, results).flat_map(|(j, o)| o.points.iter().map(move |p| (j, p)));
    let mut bt = job_columns(rows.clone().map(|(j, _)| j));
    let point = ran(jobs, results).flat_map(|(_, o)| 0..o.points.len() as i64);
    bt.push("point", ColumnData::I64(point.collect()));
    let points: Vec<&ObsResult> = rows.map(|(_, p)| p).collect();
    bt.push_records(&ObsResult::COLUMNS, &points);
    bt
}

/// One row per job that ran and car (sprung-mass and multibody vehicles).
fn vehicles_table(jobs: &[Job], results: &[JobResult]) -> Table {
    let rows = ran(jobs, results).flat_map(|(j, o)| o.cars.iter().map(move |c| (j, c)));
    let mut vt = job_columns(rows.clone().map(|(j, _)| j));
    let cars: Vec<&CarOutcome> = rows.map(|(_, c)| c).collect();
    vt.push_records(&CarOutcome::COLUMNS, &cars);
    let params = cars.iter().map(|c| c.params.clone()).collect();
    vt.push("vehicle_params", ColumnData::Str(params));
    vt
}

/// One row per job: its wall time.
fn timings_table(jobs: &[Job], results: &[JobResult]) -> Table {
    let mut tt = job_columns(jobs.iter());
    tt.push(
        "wall_time_s",
        ColumnData::F64(results.iter().map(|r| r.wall_s).collect()),
    );
    tt
}
