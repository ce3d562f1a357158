//! Sweeps: a scenario plus axes, expanded into independent jobs, run on a rayon pool, reduced
//! into Parquet tables.
//!
//! * [`spec`]: the `[sweep]` table and `--axis` options: ranges, lists, zipped axes, S^B speeds.
//! * [`plan`]: deterministic expansion, stable job ids, grouping by distinct bridge.
//! * [`runner`]: the rayon runner with chunked atomic part files, resume and shards.
//! * [`tables`]: the rows of the jobs, bridge, vehicles, timings and history tables.
//! * [`folder`]: the output folder's names, ownership marks, checksums and lock.
//! * [`resume`]: what a run finds in its folder: complete chunks, damaged parts, leftovers.
//! * [`merge`]: shards into the tables of an unsharded run.
//! * [`refine`]: adaptive axes: refinement rounds around the peaks of the spectra.

pub mod cost;
pub mod en_speeds;
mod estimate;
pub mod folder;
pub mod merge;
pub mod peaks;
pub mod plan;
pub mod refine;
mod resume;
pub mod runner;
pub mod spec;
pub mod stats;
pub mod tables;

pub use estimate::TimeEstimate;
pub use merge::merge;
pub use plan::{Job, Plan};
pub use runner::{clear_sweep_outputs, holds_other_sweep, run, Progress, RunOptions, RunSummary};
pub use spec::{Axis, SweepSpec};
