//! Scenario files (TOML): reading, `--set` overrides, validation with clear errors.
//!
//! A scenario has the tables `[bridge]`, `[train]`, `[vehicle]`, `[solver]` and `[output]`
//! (and, in a sweep file, `[sweep]`). Every key, its unit and its default are documented in
//! `sweeps/README.md`. Every error names the file (or `--set`), the dotted key, the value
//! and what was expected.

mod reader;

pub use reader::{Doc, SectionReader};

use crate::bridge::{BridgeSpec, Layout, Supports};
use crate::error::{Error, Result};

/// Top-level tables a scenario may contain.
pub const TABLES: [&str; 6] = ["bridge", "train", "vehicle", "solver", "output", "sweep"];

/// Read the `[bridge]` table.
pub fn bridge_spec(doc: &Doc) -> Result<BridgeSpec> {
    let r = doc.section("bridge")?;
    let layout_name = r.string_or("layout", "simple")?;
    let layout = Layout::from_name(&layout_name).ok_or_else(|| {
        r.err(
            "layout",
            &layout_name,
            "one of simple, continuous, multi-unit",
        )
    })?;
    let spans = match layout {
        Layout::Simple => r.usize_or("spans", 1)?,
        _ => r.usize_req("spans")?,
    };
    if spans == 0 {
        return Err(r.err("spans", spans, "a whole number of spans >= 1"));
    }
    if layout == Layout::Simple && spans != 1 {
        return Err(r.err(
            "spans",
            spans,
            "1 for layout = \"simple\" (use layout = \"multi-unit\" or \"continuous\" for more spans)",
        ));
    }
    let span_length = r.positive("span_length_m")?;
    let radius = match r.raw("radius_m") {
        None => return Err(r.missing("radius_m", "a radius in m, or \"straight\"")),
        Some(toml::Value::String(s)) if s == "straight" => None,
        Some(v) => {
            let x = r.positive("radius_m").map_err(|_| {
                r.err(
                    "radius_m",
                    v,
                    "a positive finite radius in m, or \"straight\"",
                )
            })?;
            Some(x)
        }
    };
    let e = r.positive("youngs_modulus_pa")?;
    let g = match (r.raw("shear_modulus_pa"), r.raw("poisson_ratio")) {
        (Some(_), Some(_)) => {
            return Err(r.err(
                "shear_modulus_pa",
                "(given together with poisson_ratio)",
                "either shear_modulus_pa or poisson_ratio, not both",
            ))
        }
        (Some(_), None) => r.positive("shear_modulus_pa")?,
        (None, _) => {
            let nu = r.f64_or("poisson_ratio", 0.2)?;
            if !(nu > -1.0 && nu < 0.5) {
                return Err(r.err("poisson_ratio", nu, "a Poisson ratio in (-1, 0.5)"));
            }
            e / (2.0 * (1.0 + nu))
        }
    };
    let m = r.positive("mass_per_length_kg_m")?;
    let area = match r.raw("area_m2") {
        Some(_) => r.positive("area_m2")?,
        None => m / 2500.0,
    };
    let i_vertical = r.positive("i_vertical_m4")?;
    let i_lateral = r.positive("i_lateral_m4")?;
    let torsion_constant = r.positive("torsion_constant_m4")?;
    let torsional_mass = match r.raw("torsional_mass_kg_m") {
        Some(_) => r.positive("torsional_mass_kg_m")?,
        None => m * (i_vertical + i_lateral) / area,
    };
    let damping_ratio = r.f64_or("damping_ratio", 0.02)?;
    if !(0.0..1.0).contains(&damping_ratio) {
        return Err(r.err("damping_ratio", damping_ratio, "a ratio in [0, 1)"));
    }
    let supports_name = r.string_or("supports", "hinged")?;
    let supports = Supports::from_name(&supports_name)
        .ok_or_else(|| r.err("supports", &supports_name, "one of hinged, free-mid"))?;
    if supports == Supports::FreeMid && layout != Layout::Continuous {
        return Err(r.err(
            "supports",
            &supports_name,
            "\"hinged\" unless layout = \"continuous\" (free-mid frees the radial DOF at the \
             intermediate supports of a continuous girder)",
        ));
    }
    let default_elements = ((span_length / 2.0).ceil() as usize).max(4);
    let elements_per_span = r.usize_or("elements_per_span", default_elements)?;
    if elements_per_span == 0 {
        return Err(r.err("elements_per_span", 0, "at least 1 element per span"));
    }
    if elements_per_span > 10_000 {
        return Err(r.err(
            "elements_per_span",
            elements_per_span,
            "at most 10000 elements per span",
        ));
    }
    let track_eccentricity = r.f64_or("track_eccentricity_m", 0.0)?;
    let rail_height = r.f64_or("rail_height_m", 1.64)?;
    r.finish()?;
    Ok(BridgeSpec {
        layout,
        spans,
        span_length,
        radius,
        youngs_modulus: e,
        shear_modulus: g,
        mass_per_length: m,
        area,
        torsional_mass,
        i_vertical,
        i_lateral,
        torsion_constant,
        damping_ratio,
        supports,
        elements_per_span,
        track_eccentricity,
        rail_height,
    })
}

/// Check that the document has no unknown top-level tables.
pub fn check_tables(doc: &Doc) -> Result<()> {
    for (k, v) in doc.table() {
        if !TABLES.contains(&k.as_str()) {
            return Err(Error::input(
                doc.source_of(k),
                k,
                v,
                format!("one of the tables [{}]", TABLES.join("], [")),
            ));
        }
        if !v.is_table() {
            return Err(Error::input(doc.source_of(k), k, v, "a table"));
        }
    }
    Ok(())
}
