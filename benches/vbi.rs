//! Coupled jobs with the 31-DOF multibody vehicle (`vehicle.model = multibody-3d`, ICE trailer,
//! rigid contact by elimination, modal bridge with the default 30 Hz cut-off, Δt = 1 ms,
//! 1 s of free vibration). The bridge is prepared outside the timing loop; `simulate` is timed
//! (condensation of the car model, integration, recovery of the contact forces, ride indices):
//!
//! * Sec. 4.1 (`sweeps/paper/sec41_simple.toml`): ten cars over the 32 m simple span at 314 km/h
//!   (8 modes, 4 175 steps). Target ≤ 50 ms on one core.
//! * Sec. 4.3 (`sweeps/paper/sec43_continuous.toml`): fifteen cars over the 3 × 56 m continuous
//!   deck at 255 km/h (20 modes, 8 594 steps). Target ≤ 250 ms on one core.
//!
//! Run with `cargo bench --bench vbi`.

#![allow(clippy::expect_used)]

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use vbisweep::scenario::{resolve, Doc};
use vbisweep::simulation::{prepare, simulate};

const SEC41: &str = include_str!("../sweeps/paper/sec41_simple.toml");
const SEC43: &str = include_str!("../sweeps/paper/sec43_continuous.toml");

fn multibody_jobs(c: &mut Criterion) {
    let mut group = c.benchmark_group("vbi");
    group.sample_size(20);
    for (name, file, text, sets) in [
        (
            "sec41_10_multibody_cars_314kmh",
            "sec41_simple.toml",
            SEC41,
            ["train.speed_kmh=314", "train.cars=10"],
        ),
        (
            "sec43_15_multibody_cars_255kmh",
            "sec43_continuous.toml",
            SEC43,
            ["train.speed_kmh=255", "train.cars=15"],
        ),
    ] {
        let mut doc = Doc::parse(file, text).expect("scenario parses");
        for set in sets.iter().chain(&[
            "vehicle.model=multibody-3d",
            "vehicle.params=ice-trailer",
            "solver.bridge_form=\"modal\"",
            "solver.dt_s=0.001",
            "solver.free_vibration_s=1.0",
        ]) {
            doc.apply_set(set).expect("override applies");
        }
        let sc = resolve(&doc).expect("scenario resolves");
        let pb = prepare(&sc).expect("bridge prepares");
        group.bench_function(name, |b| {
            b.iter(|| simulate(black_box(&sc), black_box(&pb), None).expect("job runs"))
        });
    }
    group.finish();
}

criterion_group!(benches, multibody_jobs);
criterion_main!(benches);
