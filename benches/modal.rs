//! Modal analysis of the Sec. 4.3 7-span continuous deck (56 m spans, 28 elements per span,
//! 1 150 free DOFs, R = 5000 m, hinged): the first 30 modes. Assembly, the eigen-solution and
//! both together are measured separately. Target: assembly + modes <= 0.2 s.
//!
//! `cargo bench --bench modal` (add `-- --quick` for a short run).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;
use vbisweep::bridge::modal::{modes, ModeSelection};
use vbisweep::bridge::{BridgeModel, BridgeSpec, Supports};

fn modal_7_span(c: &mut Criterion) {
    let spec = BridgeSpec::paper_sec43(7, Supports::Hinged);
    let model = match BridgeModel::build(&spec) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("bench setup failed: {e}");
            return;
        }
    };
    let mut group = c.benchmark_group("modal_7span_28el");
    group.sample_size(20);
    group.measurement_time(Duration::from_secs(5));
    group.bench_function("assembly", |b| {
        b.iter(|| BridgeModel::build(black_box(&spec)).map(|m| m.n_free))
    });
    group.bench_function("modes_30", |b| {
        b.iter(|| modes(black_box(&model), ModeSelection::Count(30)).map(|m| m.len()))
    });
    group.bench_function("assembly_and_modes_30", |b| {
        b.iter(|| {
            BridgeModel::build(black_box(&spec))
                .and_then(|m| modes(&m, ModeSelection::Count(30)))
                .map(|m| m.len())
        })
    });
    group.finish();
}

criterion_group!(benches, modal_7_span);
criterion_main!(benches);
