//! Adaptive axes: a numeric range axis with a `refine` table (or `--refine`) runs its grid,
//! then adds jobs around the peaks of the named outputs' spectra — one spectrum per
//! combination of the other axes, per output and per observation point — round by round,
//! until each peak's location and value are known to the stated tolerances or `max_rounds`
//! is reached (the run then warns).
//!
//! * [`settings`]: the `refine` table and `--refine`.
//! * [`decide`]: where one spectrum needs new jobs (bisection beside each prominent peak).
//! * [`rounds`]: the spectra computed so far and the plan of the next round.
//! * [`driver`]: the rounds as ordinary runs, resumed after a kill, and the final tables.
//!
//! Refined jobs are ordinary rows with a `refinement_round` column (0 for the grid); their
//! job ids are those a grid job at the same values would have. The decisions read only the
//! computed results, so a refined sweep is bit-identical for any thread count.

pub mod decide;
pub mod driver;
pub mod rounds;
pub mod settings;

pub use driver::run_refined;
pub use settings::Refinement;
