//! Sweep throughput: plan and run 64 Sec. 4.1 moving-force jobs (10 cars, 200-452 km/h) through
//! the runner into Parquet tables, on one thread and on all threads. Whole-sweep figures (10,000
//! jobs, speed-up, memory of 100,000 jobs) come from `benches/sweep_wall.sh`.

#![allow(clippy::expect_used)]

use criterion::{criterion_group, criterion_main, Criterion};
use vbisweep::scenario::Doc;
use vbisweep::sweep::{run, Plan, Progress, RunOptions, SweepSpec};

struct Quiet;

impl Progress for Quiet {
    fn start(&self, _: u64, _: u64) {}
    fn inc(&self, _: u64) {}
    fn finish(&self) {}
}

fn sweep_bench(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/sweeps/paper/sec41_simple.toml"
    );
    let doc = Doc::load(std::path::Path::new(path)).expect("scenario");
    let axes = vec!["train.speed_kmh=200:452:4".to_string()];
    let mut group = c.benchmark_group("sweep_64_jobs");
    group.sample_size(10);
    for threads in [1usize, 2] {
        group.bench_function(format!("{threads}_thread"), |b| {
            b.iter(|| {
                let spec = SweepSpec::from_doc(&doc, &axes).expect("spec");
                let plan = Plan::build(spec, false).expect("plan");
                let dir = tempfile::tempdir().expect("tempdir");
                let opts = RunOptions {
                    out: dir.path().join("out"),
                    threads,
                    resume: false,
                    shard: None,
                    chunk: 256,
                };
                run(&plan, &opts, &Quiet).expect("run")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, sweep_bench);
criterion_main!(benches);
