//! `vbisweep modes`: the bridge and vehicle modes, the critical speeds, the curve's balance
//! speed and the dynamic-analysis pre-check, as text or JSON.

use super::ScenarioArgs;
use crate::bridge::modal::ModeSelection;
use crate::error::Result;
use crate::modes::ModesSummary;
use crate::scenario::{self, limits};

/// The `modes` selection: `--count N` or `--cutoff-hz F`, each within its limit.
fn mode_selection(count: usize, cutoff_hz: Option<f64>) -> Result<ModeSelection> {
    if let Some(c) = cutoff_hz {
        let range = scenario::ranges::range_of("solver.modal_cutoff_hz")
            .ok_or_else(|| crate::Error::Invalid("no range for the cut-off".into()))?;
        if !range.contains(c) {
            return Err(crate::Error::input(
                "--cutoff-hz",
                "cutoff_hz",
                c,
                range.expected(),
            ));
        }
        return Ok(ModeSelection::UpTo {
            cutoff_hz: c,
            min: 1,
        });
    }
    if !(1..=limits::MAX_MODE_COUNT).contains(&count) {
        return Err(crate::Error::input(
            "--count",
            "count",
            count,
            format!("a number of modes from 1 to {}", limits::MAX_MODE_COUNT),
        ));
    }
    Ok(ModeSelection::Count(count))
}

pub(super) fn cmd_modes(
    sa: &ScenarioArgs,
    count: usize,
    cutoff_hz: Option<f64>,
    json: bool,
) -> Result<i32> {
    let selection = mode_selection(count, cutoff_hz)?;
    let doc = sa.load()?;
    let summary = ModesSummary::of(&doc, selection)?;
    if json {
        let out = modes_json(doc.file(), &summary);
        outln!("{}", serde_json::to_string_pretty(&out).unwrap_or_default());
    } else {
        print_bridge_modes(doc.file(), &summary);
        print_curving(&summary);
        print_dynamic_analysis(&summary);
        print_vehicle_modes(&summary);
    }
    Ok(0)
}

/// `vbisweep modes --json`.
fn modes_json(file: &str, summary: &ModesSummary) -> serde_json::Value {
    let bridge_rows: Vec<serde_json::Value> = summary
        .bridge_modes
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let m = &row.mode;
            let mut o = serde_json::json!({
                "index": i + 1,
                "frequency_hz": m.frequency_hz,
                "kind": m.kind.name(),
                "energy_shares": {
                    "vertical": m.shares[0], "lateral": m.shares[1],
                    "torsional": m.shares[2], "longitudinal": m.shares[3],
                },
            });
            if let Some(s) = &row.speeds {
                o["resonance_speeds_kmh"] = s.resonance_kmh.clone().into();
                o["cancellation_speeds_kmh"] = s.cancellation_kmh.clone().into();
            }
            o
        })
        .collect();
    let vehicle_rows: Vec<serde_json::Value> = summary
        .vehicle_modes
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let m = &row.mode;
            serde_json::json!({
                "index": i + 1,
                "frequency_hz": m.frequency_hz,
                "kind": m.kind.as_str(),
                "dominant_dof": m.dominant_dof,
                "damping_ratio": m.damping_ratio,
                "resonance_speeds_kmh": row.resonance_kmh,
            })
        })
        .collect();
    serde_json::json!({
        "file": file,
        "bridge": scenario::keys::bridge_keys(&summary.bridge),
        "dofs": summary.dofs,
        "bridge_modes": bridge_rows,
        "vehicle_modes": vehicle_rows,
        "precheck": precheck_json(&summary.dynamic_analysis),
        "curve": summary.curving.as_ref().map(|c| serde_json::json!({
            "radius_m": c.radius_m,
            "cant_m": c.cant_m,
            "balance_speed_kmh": c.balance_speed_kmh,
            "train_speed_kmh": c.at_train_speed.map(|x| x.0),
            "cant_deficiency_m": c.at_train_speed.map(|x| x.1),
        })),
    })
}

/// The pre-check of `vbisweep modes --json`.
fn precheck_json(d: &crate::modes::DynamicAnalysisCheck) -> serde_json::Value {
    let (x, v) = (&d.input, &d.verdict);
    let num = |f: f64| {
        if f.is_nan() {
            serde_json::Value::Null
        } else {
            f.into()
        }
    };
    serde_json::json!({
        "clause": "EN 1991-2 6.4.4, Fig. 6.9, Fig. 6.10",
        "span_m": x.span_m,
        "n0_hz": num(x.n0_hz),
        "nt_hz": num(x.nt_hz),
        "line_speed_kmh": x.line_speed_kmh,
        "band_lower_hz": v.band_hz.map(|b| b.0),
        "band_upper_hz": v.band_hz.map(|b| b.1),
        "n0_in_band": v.n0_in_band,
        "nt_above_1_2_n0": v.torsion_clear,
        "required": v.required,
        "reason": v.reason,
    })
}

/// Whether EN 1991-2 asks for a dynamic analysis, for `vbisweep modes`.
fn print_dynamic_analysis(summary: &ModesSummary) {
    let (x, v) = (
        &summary.dynamic_analysis.input,
        &summary.dynamic_analysis.verdict,
    );
    let band = v
        .band_hz
        .map_or("outside the figure's 4 to 100 m".to_string(), |(lo, up)| {
            format!("{lo:.2} to {up:.2} Hz")
        });
    let speed = x
        .line_speed_kmh
        .map_or("no line speed".to_string(), |s| format!("V = {s} km/h"));
    outln!(
        "dynamic analysis (EN 1991-2 6.4.4, Fig. 6.9): {}: {}",
        if v.required {
            "required"
        } else {
            "not required by the frequency limits"
        },
        v.reason
    );
    outln!(
        "  L = {} m, n0 = {:.3} Hz in Fig. 6.10's band {band}: {}; n_T = {:.3} Hz (1.2 n0 = {:.3} Hz); {speed}",
        x.span_m,
        x.n0_hz,
        if v.n0_in_band { "inside" } else { "outside" },
        x.nt_hz,
        1.2 * x.n0_hz,
    );
}

/// The curve's balance speed and the train's cant deficiency, for `vbisweep modes`.
fn print_curving(summary: &ModesSummary) {
    let Some(c) = &summary.curving else {
        return;
    };
    out!(
        "curve R = {} m, cant {:.0} mm: balance speed {:.1} km/h",
        c.radius_m,
        1000.0 * c.cant_m,
        c.balance_speed_kmh
    );
    if let Some((v, ud)) = c.at_train_speed {
        out!(
            "; at {v:.1} km/h the cant deficiency is {:.0} mm",
            1000.0 * ud
        );
    }
    outln!();
}

/// Speeds with one decimal, separated by spaces.
fn speeds_text(speeds: &[f64]) -> String {
    let texts: Vec<String> = speeds.iter().map(|v| format!("{v:.1}")).collect();
    texts.join(" ")
}

/// The bridge-mode table of `vbisweep modes`.
fn print_bridge_modes(file: &str, summary: &ModesSummary) {
    let spec = &summary.bridge;
    outln!(
        "{}: {:?} bridge, {} span(s) of {} m, {} DOFs",
        file,
        spec.layout,
        spec.spans,
        spec.span_length,
        summary.dofs
    );
    let with_train = summary.bridge_modes.iter().any(|r| r.speeds.is_some());
    out!("{:>4} {:>10}  {:<12}", "mode", "f (Hz)", "kind");
    if with_train {
        out!(
            "  {:>24}  {:>24}",
            "v_res i=1,2,3 (km/h)",
            "v_can i=2,3,4 (km/h)"
        );
    }
    outln!();
    for (i, row) in summary.bridge_modes.iter().enumerate() {
        let m = &row.mode;
        out!(
            "{:>4} {:>10.4}  {:<12}",
            i + 1,
            m.frequency_hz,
            m.kind.name()
        );
        if let Some(s) = &row.speeds {
            out!(
                "  {:>24}  {:>24}",
                speeds_text(&s.resonance_kmh),
                speeds_text(&s.cancellation_kmh)
            );
        }
        outln!();
    }
}

/// The vehicle-mode table of `vbisweep modes` (multibody vehicles).
fn print_vehicle_modes(summary: &ModesSummary) {
    if summary.vehicle_modes.is_empty() {
        return;
    }
    outln!(
        "vehicle modes on rigid track ({}), Eq. (19) speeds for L = {} m:",
        summary.vehicle.as_deref().unwrap_or(""),
        summary.bridge.span_length
    );
    outln!(
        "{:>4} {:>10}  {:<16} {:<14} {:>6}  {:>24}",
        "mode",
        "f (Hz)",
        "kind",
        "dominant DOF",
        "zeta",
        "v_res i=1,2,3 (km/h)"
    );
    for (i, row) in summary.vehicle_modes.iter().enumerate() {
        let m = &row.mode;
        outln!(
            "{:>4} {:>10.4}  {:<16} {:<14} {:>6.3}  {:>24}",
            i + 1,
            m.frequency_hz,
            m.kind.as_str(),
            m.dominant_dof,
            m.damping_ratio,
            speeds_text(&row.resonance_kmh)
        );
    }
}
