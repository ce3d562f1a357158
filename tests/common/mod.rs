//! What several test binaries share: the relative error, the fixtures, the binary launcher,
//! the sprung-mass car, the assertion on input errors and a silent sweep progress. Each binary uses part of it, so the
//! items that one binary leaves unused are not warnings.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::{DMatrix, DVector};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use vbisweep::output::{ColumnData, Table};
use vbisweep::solver::vbi::{identical_cars, CarModel, ContactLayout, VbiRun, VehicleEquations};
use vbisweep::solver::{BridgeForm, Newmark, PreparedBridge};
use vbisweep::sweep::Progress;
use vbisweep::units::G;
use vbisweep::Error;

/// The base scenario of the sweep and error tests (the Sec. 4.1 span, moving forces).
pub const SEC41_BASE: &str = include_str!("../fixtures/sec41_base.toml");

/// Assert that two results are bit for bit the same, NaN fields included (which `==` would call
/// different): `{:?}` prints every float exactly.
pub fn assert_same_bits<T: std::fmt::Debug>(a: &T, b: &T) {
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
}

/// |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Scenario `text` without its tables named in `tables` (e.g. `["train"]`), then `tail`
/// (which writes them anew).
pub fn replace_tables(text: &str, tables: &[&str], tail: &str) -> String {
    let mut out = String::new();
    let mut skip = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skip = tables.iter().any(|t| line == format!("[{t}]"));
        }
        if !skip {
            out.push_str(line);
            out.push('\n');
        }
    }
    format!("{out}\n{tail}")
}

/// A file of tests/fixtures.
pub fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

/// The binary with every inherited `SLURM_*` variable removed: inside a Slurm allocation the
/// array variables would select a shard, and the others would change nothing the tests expect.
pub fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_vbisweep"));
    for (k, _) in std::env::vars_os() {
        if k.to_string_lossy().starts_with("SLURM_") {
            c.env_remove(&k);
        }
    }
    c
}

/// The binary on `args`; its output.
pub fn run_bin(args: &[&dyn AsRef<OsStr>]) -> Output {
    let mut c = bin();
    for a in args {
        c.arg(a);
    }
    c.output().unwrap()
}

/// Bytes of a child's output as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).to_string()
}

/// An input error with exactly this file, key and value, whose expectation mentions every
/// phrase in `expected`; the message is one line, `FILE: key `KEY` = VALUE: expected …`.
pub fn assert_input(e: &Error, file: &str, key: &str, value: &str, expected: &[&str]) {
    let msg = e.to_string();
    let Error::Input {
        file: f,
        key: k,
        value: v,
        expected: x,
    } = e
    else {
        panic!("not an input error: {msg}");
    };
    assert_eq!(
        (f.as_str(), k.as_str(), v.as_str()),
        (file, key, value),
        "{msg}"
    );
    for want in expected {
        assert!(x.contains(want), "{msg:?} lacks {want:?}");
    }
    assert!(!msg.contains('\n'), "one line: {msg:?}");
    assert!(
        msg.starts_with(&format!("{file}: key `{key}` = {value}: expected ")),
        "{msg}"
    );
}

/// A sprung mass on one massless wheel tied to the rail: the vehicle of the closed forms and of
/// the coupled benchmark (docs/theory.md §14.4, §14.5).
pub struct SprungMass {
    /// m_V, kg.
    pub mass_kg: f64,
    /// k_V, N/m.
    pub stiffness_n_m: f64,
    /// c_V, N s/m.
    pub damping_n_s_m: f64,
}

impl SprungMass {
    /// The engine's car model: DOFs [z_v, y_w, z_w, φ_w], z_v free, the wheel's three
    /// constrained; gravity on the body.
    pub fn car(&self, speed_m_s: f64, nm: &Newmark) -> CarModel {
        let mut m = DMatrix::zeros(4, 4);
        m[(0, 0)] = self.mass_kg;
        let mut k = DMatrix::zeros(4, 4);
        let mut c = DMatrix::zeros(4, 4);
        for (a, b, s) in [(0, 0, 1.0), (0, 2, -1.0), (2, 0, -1.0), (2, 2, 1.0)] {
            k[(a, b)] = s * self.stiffness_n_m;
            c[(a, b)] = s * self.damping_n_s_m;
        }
        let mut f0 = DVector::zeros(4);
        f0[0] = -self.mass_kg * G;
        CarModel::new(
            VehicleEquations {
                m: &m,
                c: &c,
                k: &k,
                f0: &f0,
            },
            ContactLayout {
                free: &[0],
                constrained: &[1, 2, 3],
                wheel_x: vec![0.0],
                half_gauge: 0.75,
                wheel_radius: 0.0,
                body_dofs: [None, Some(0), None, None, None],
                cant: vbisweep::track::cant::Cant::LEVEL,
            },
            speed_m_s,
            nm,
        )
        .unwrap()
    }
}

/// The coupled run of `car` alone at `v` on the modal bridge: smooth track, no free vibration
/// after the exit, no histories (change a field with `VbiRun { field: …, ..coupled(…) }`).
pub fn coupled<'a>(pb: &'a PreparedBridge, car: &'a CarModel, v: f64, nm: Newmark) -> VbiRun<'a> {
    VbiRun {
        bridge: pb,
        static_correction: true,
        form: BridgeForm::Modal,
        cars: identical_cars(car, [0.0]),
        speed: v,
        newmark: nm,
        free_vibration: 0.0,
        track: None,
        keep_histories: false,
    }
}

/// A float column by name (panics naming it if absent or of another type).
pub fn f64s(t: &Table, name: &str) -> Vec<f64> {
    match t.column(name) {
        Some(ColumnData::F64(v)) => v.clone(),
        other => panic!("column {name}: expected f64, got {other:?}"),
    }
}

/// A text column by name.
pub fn strs(t: &Table, name: &str) -> Vec<String> {
    match t.column(name) {
        Some(ColumnData::Str(v)) => v.clone(),
        other => panic!("column {name}: expected str, got {other:?}"),
    }
}

/// An unsigned column by name.
pub fn u64s(t: &Table, name: &str) -> Vec<u64> {
    match t.column(name) {
        Some(ColumnData::U64(v)) => v.clone(),
        other => panic!("column {name}: expected u64, got {other:?}"),
    }
}

/// An integer column by name.
pub fn i64s(t: &Table, name: &str) -> Vec<i64> {
    match t.column(name) {
        Some(ColumnData::I64(v)) => v.clone(),
        other => panic!("column {name}: expected i64, got {other:?}"),
    }
}

/// A sweep progress that shows nothing.
pub struct Quiet;

impl Progress for Quiet {
    fn start(&self, _total: u64, _done: u64) {}
    fn inc(&self, _n: u64) {}
    fn finish(&self) {}
}
