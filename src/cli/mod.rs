//! The `vbisweep` command line: thin wrappers over the library. Printing and progress bars
//! live here only.

use crate::bridge::modal::{modes, ModeSelection};
use crate::bridge::BridgeModel;
use crate::error::Result;
use crate::scenario::{self, Doc};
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
