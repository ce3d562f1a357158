//! One moving-force job on the Sec. 4.1 bridge (10 cars, 314 km/h, dt = 1 ms, 1 s free
//! vibration), prepared bridge outside the timing: modal and direct FE forms.

#![allow(clippy::expect_used)]

use criterion::{criterion_group, criterion_main, Criterion};
use vbisweep::scenario::{resolve, Doc};
use vbisweep::simulation::{prepare, simulate};

fn job(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/sweeps/paper/sec41_simple.toml"
    );
    for form in ["modal", "fe"] {
        let mut doc = Doc::load(std::path::Path::new(path)).expect("scenario");
        doc.apply_set("train.speed_kmh=314").expect("set");
        doc.apply_set(&format!("solver.bridge_form={form}"))
            .expect("set");
        let sc = resolve(&doc).expect("resolve");
        let pb = prepare(&sc).expect("prepare");
        c.bench_function(&format!("sec41_10_cars_314kmh_{form}"), |b| {
            b.iter(|| simulate(&sc, &pb, None).expect("simulate"))
        });
    }
}

criterion_group!(benches, job);
criterion_main!(benches);
