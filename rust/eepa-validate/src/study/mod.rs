//! `eepa-validate study`: speed against error. The consolidation test (one shared fill, then
//! consolidation and the four unconfined compressions) is run per engine over a sweep of time
//! steps and over the settings that trade accuracy for speed (neighbour skin, particle-wall
//! stiffness, rolling-friction model); each run's cost is set against the error of sigma_c,
//! bulk density and the stress-strain curves relative to the finest step of the paper's set-up
//! in the same engine.
//!
//! Layout of the output folder OUT:
//!   OUT/runs/fill/                                  the shared packing (in.fill at the defaults)
//!   OUT/runs/<engine>/<variant>/dt_<D>us/           consolidate/, unconfined_L/, stages.csv
//!                                                   (or skipped.txt)
//!   OUT/study.csv, OUT/study.md, OUT/plots/*.png    the report
//!
//! Definitions:
//! - the *reference* of an engine is its `paper` variant (the decks' defaults) at the smallest
//!   stable step of the sweep; every error is relative to it, with compare.rs' definitions
//!   (scalars (x - x_ref)/x_ref, curves RMS difference / max of the reference curve);
//! - a run is *unstable* when a stage exits non-zero (eepa-dem stops on the first non-finite
//!   force; LIGGGHTS on its own errors), loses spheres (the decks say `thermo_modify lost
//!   ignore`, so a blown-up packing shows as spheres leaving the box: any in consolidation,
//!   more than a tenth in an unconfined compression, where a failing sample may shed a few; the
//!   study stops such a run as soon as its log shows it), or runs past its time limit;
//! - larger steps of a (engine, variant) sweep than its first unstable one are skipped;
//! - the cost of a run is the CPU time of its consolidation and unconfined stages (the fill is
//!   shared), measured per child process by the harness's runner (`runner::run_engine`), so
//!   other load on the machine does not enter; wall times are recorded beside it;
//! - the steps and chunks of the decks are kept constant in *time*: `chunk` and `recevery`
//!   (steps between checks and between recorded points) scale with 1/dt, `chunk` rounded to a
//!   multiple of 10 (in.unconfined averages over chunk/10 samples).
//!
//! The files follow the data flow: `variants` (what is swept), `sweep` and `run` (running it,
//! through `runner`), `stages` (each point's stages.csv), `assess` (stable or not, from the
//! logs), `errors` and `points` (reading the points back against their reference),
//! `conclusions` (limits, recommendation, noise floor, estimates), `markdown`, `plots` and
//! `report` (the report files).

pub mod assess;
pub mod conclusions;
pub mod errors;
pub mod markdown;
pub mod plots;
pub mod points;
pub mod report;
pub mod run;
pub mod stages;
pub mod sweep;
pub mod variants;

pub use assess::{assess, assess_fill, fill_loss, first_error_line, first_loss, timestep_warning, unconfined_loss_allowed, Status};
pub use conclusions::{estimates, noise_floor, recommend, stability_limits, Recommendation, StabilityLimit, PAPER_DT_S};
pub use errors::Errors;
pub use markdown::{limiting_contact, markdown};
pub use points::{attach_errors, collect, collect_fills, fill_point_dir, point_dir, recorded_dts, reference_index, FillPoint, PointResult, FILL_ONLY};
pub use report::{rows, write_report, StudyRow};
pub use run::{execute, StudyOutcome};
pub use stages::StageRecord;
pub use variants::{dt_us, parse_dts_us, time_vars, Knob, StudyConfig, Variant, PAPER, TWIN, TWIN_SEED};
