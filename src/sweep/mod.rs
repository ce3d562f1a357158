//! Sweeps: a scenario plus axes, expanded into independent jobs, run on a rayon pool, reduced
//! into Parquet tables.
//!
//! * [`spec`]: the `[sweep]` table and `--axis` options: ranges, lists, zipped axes, S^B speeds.
//! * [`plan`]: deterministic expansion, stable job ids, grouping by distinct bridge.
//! * [`runner`]: the rayon runner with chunked atomic part files, resume, shards and merge.

pub mod plan;
pub mod runner;
pub mod spec;

pub use plan::{Job, Plan};
pub use runner::{
    clear_sweep_outputs, holds_other_sweep, merge, run, Progress, RunOptions, RunSummary,
};
pub use spec::{Axis, SweepSpec};
