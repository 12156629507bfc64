//! qsls: a quadrotor with a cable-slung load under UDE-based robust control (the paper
//! *"UDE-based Robust Control of a Quadrotor-Slung-Load System"*; the law as implemented is
//! derived in `docs/control-law.md`), simulated.
//!
//! - [`plant`]: the plants behind one [`plant::Plant`] interface.
//! - [`disturbance`]: the Brownian disturbances of Sec. VI, constant forces, impulses.
//! - [`runner`]: the closed loop and its metrics.
//! - [`scenario`]: scenarios as data, `--set` overrides.
//! - [`output`]: CSV and JSON files of a run.
//! - [`sensing`]: what the controller sees: the true state or the motion-capture loop.
//! - [`plot`]: PNG plots of a run; [`validate`]: the paper's scenarios, checked, with a report.
//! - [`stability`]: the sampled closed loop linearised about a hover (`qsls stability`).
//! - [`sweep`]: many runs of one scenario with random seeds and parameters.
//! - [`batch`]: the parallel runner under sweeps and validation, whose journal an interrupt does
//!   not erase.
//!
//! The control law itself lives in the `controller` crate. Cargo features: `output`, `plot` and
//! `validate` come with `app` (the command line), `sweep` with `sweep`; the rest is the
//! simulation, which embedders take with `default-features = false`.

#[cfg(feature = "app")]
pub mod animate;
#[cfg(feature = "sweep")]
pub mod batch;
pub mod columns;
pub mod disturbance;
#[cfg(feature = "app")]
pub mod output;
pub mod plant;
#[cfg(feature = "app")]
pub mod plot;
pub mod realism;
#[cfg(feature = "app")]
pub mod realism_study;
#[cfg(feature = "app")]
pub mod report;
pub mod runner;
pub mod scenario;
pub mod sensing;
pub mod stability;
#[cfg(feature = "sweep")]
pub mod sweep;
#[cfg(feature = "app")]
pub mod validate;
