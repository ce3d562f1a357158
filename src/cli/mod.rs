//! The `vbisweep` command line: thin wrappers over the library. Printing and progress bars
//! live here only.

use crate::bridge::modal::{modes, ModeSelection};
use crate::bridge::BridgeModel;
use crate::error::Result;
use crate::output::{write_table, ColumnData, Table};
use crate::scenario::{self, Doc};
use crate::simulation;
use crate::solver::ObsHistory;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// vbisweep: vehicle-bridge interaction sweeps for high-speed trains on curved bridges.
#[derive(Debug, Parser)]
#[command(name = "vbisweep", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Options shared by every subcommand that reads a scenario.
#[derive(Debug, Args, Clone)]
pub struct ScenarioArgs {
    /// Scenario or sweep file (TOML).
    pub file: PathBuf,
    /// Override a key: `--set table.key=value` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl ScenarioArgs {
    /// Load the file and apply the overrides.
    pub fn load(&self) -> Result<Doc> {
        let mut doc = Doc::load(&self.file)?;
        for s in &self.set {
            doc.apply_set(s)?;
        }
        scenario::check_tables(&doc)?;
        Ok(doc)
    }
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the bridge modes (and the critical speeds when the scenario has a car length).
    Modes {
        /// Scenario.
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Number of bridge modes.
        #[arg(long, default_value_t = 10)]
        count: usize,
        /// All modes up to this frequency (Hz) instead of a count.
        #[arg(long)]
        cutoff_hz: Option<f64>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Run one job and print the reduced results.
    Simulate {
        /// Scenario.
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Write the time histories of the observation points to this Parquet file.
        #[arg(long, value_name = "PATH.parquet")]
        history: Option<PathBuf>,
    },
}

/// Run the command line; returns the process exit code.
pub fn run(cli: Cli) -> Result<i32> {
    match cli.command {
        Command::Modes {
            scenario,
            count,
            cutoff_hz,
            json,
        } => cmd_modes(&scenario, count, cutoff_hz, json),
        Command::Simulate {
            scenario,
            json,
            history,
        } => cmd_simulate(&scenario, json, history.as_deref()),
    }
}

fn cmd_modes(sa: &ScenarioArgs, count: usize, cutoff_hz: Option<f64>, json: bool) -> Result<i32> {
    let doc = sa.load()?;
    let spec = scenario::bridge_spec(&doc)?;
    let model = BridgeModel::build(&spec)?;
    let sel = match cutoff_hz {
        Some(c) => ModeSelection::UpTo {
            cutoff_hz: c,
            min: 1,
        },
        None => ModeSelection::Count(count),
    };
    let ms = modes(&model, sel)?;
    let car_length = doc
        .get("train.car_length_m")
        .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)));
    let span = spec.span_length;
    if json {
        let rows: Vec<serde_json::Value> = ms
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let mut o = serde_json::json!({
                    "index": i + 1,
                    "frequency_hz": m.frequency_hz,
                    "kind": m.kind.name(),
                    "energy_shares": {
                        "vertical": m.shares[0], "lateral": m.shares[1],
                        "torsional": m.shares[2], "longitudinal": m.shares[3],
                    },
                });
                if let Some(d) = car_length {
                    o["resonance_speeds_kmh"] = (1..=3)
                        .map(|k| 3.6 * m.frequency_hz * d / k as f64)
                        .collect::<Vec<_>>()
                        .into();
                    o["cancellation_speeds_kmh"] = (2..=4)
                        .map(|k| 3.6 * 2.0 * m.frequency_hz * span / (2 * k - 1) as f64)
                        .collect::<Vec<_>>()
                        .into();
                }
                o
            })
            .collect();
        let out = serde_json::json!({
            "file": doc.file(),
            "bridge": spec,
            "dofs": model.n_free,
            "bridge_modes": rows,
        });
        println!("{}", serde_json::to_string_pretty(&out).unwrap_or_default());
    } else {
        println!(
            "{}: {:?} bridge, {} span(s) of {} m, {} DOFs",
            doc.file(),
            spec.layout,
            spec.spans,
            spec.span_length,
            model.n_free
        );
        print!("{:>4} {:>10}  {:<12}", "mode", "f (Hz)", "kind");
        if car_length.is_some() {
            print!(
                "  {:>24}  {:>24}",
                "v_res i=1,2,3 (km/h)", "v_can i=2,3,4 (km/h)"
            );
        }
        println!();
        for (i, m) in ms.iter().enumerate() {
            print!(
                "{:>4} {:>10.4}  {:<12}",
                i + 1,
                m.frequency_hz,
                m.kind.name()
            );
            if let Some(d) = car_length {
                let res: Vec<String> = (1..=3)
                    .map(|k| format!("{:.1}", 3.6 * m.frequency_hz * d / k as f64))
                    .collect();
                let can: Vec<String> = (2..=4)
                    .map(|k| {
                        format!(
                            "{:.1}",
                            3.6 * 2.0 * m.frequency_hz * span / (2 * k - 1) as f64
                        )
                    })
                    .collect();
                print!("  {:>24}  {:>24}", res.join(" "), can.join(" "));
            }
            println!();
        }
    }
    Ok(0)
}

fn cmd_simulate(sa: &ScenarioArgs, json: bool, history: Option<&std::path::Path>) -> Result<i32> {
    let doc = sa.load()?;
    let sc = scenario::resolve(&doc)?;
    let prepared = simulation::prepare(&sc)?;
    let mut hist = history.map(|_| ObsHistory::default());
    let out = simulation::simulate(&sc, &prepared, hist.as_mut())?;
    if let (Some(path), Some(h)) = (history, hist) {
        let span: Vec<i64> = h
            .point
            .iter()
            .map(|&o| {
                sc.observe
                    .get(o)
                    .map_or(0, |_| prepared.obs[o].span as i64 + 1)
            })
            .collect();
        let mut t = Table::new();
        t.push("t_s", ColumnData::F64(h.t));
        t.push(
            "point",
            ColumnData::I64(h.point.iter().map(|&p| p as i64).collect()),
        );
        t.push("span", ColumnData::I64(span));
        t.push("vertical_disp_m", ColumnData::F64(h.vertical_disp));
        t.push("radial_disp_m", ColumnData::F64(h.radial_disp));
        t.push("vertical_accel_m_s2", ColumnData::F64(h.vertical_accel));
        t.push("static_vertical_disp_m", ColumnData::F64(h.static_vertical));
        t.push(
            "pseudo_static_radial_disp_m",
            ColumnData::F64(h.pseudo_static_radial),
        );
        let spec = serde_json::to_string(&sc).unwrap_or_default();
        write_table(path, &t, &[("vbisweep.scenario".to_string(), spec)])?;
    }
    if json {
        let v = serde_json::json!({ "file": doc.file(), "scenario": sc, "result": out });
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        println!(
            "{}: {:.1} km/h, S^B vertical {:.4} (f = {:.4} Hz), lateral {:.4} (f = {:.4} Hz), {} steps",
            doc.file(),
            out.speed_kmh,
            out.s_b_vertical,
            out.f_vertical_hz,
            out.s_b_lateral,
            out.f_lateral_hz,
            out.steps
        );
        println!(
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
            println!(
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
        println!(
            "peak deck acceleration {:.3} m/s2 against the EN 1990 limit {} m/s2: {}",
            out.peak_deck_accel_m_s2,
            out.deck_accel_limit_m_s2,
            if out.deck_accel_exceeded {
                "EXCEEDED"
            } else {
                "ok"
            }
        );
    }
    Ok(0)
}
