//! The evaluation behind `tightpack eval`: sweeps of trees × noise levels × seeds in the
//! simulated workcell, the paper's ablations, and the tables, reports and plots of its figures.
//!
//! - [`Sweep`]: what a sweep runs ([`SweepVariant`]s, noise levels, seeds) and its fixed
//!   ordering of [`SweepEpisode`]s, which `--shard K/N` splits.
//! - [`Ablation`]: the paper's simulated studies as sweeps with a root-entry override.
//! - [`EpisodeRecord`]: one line of `episodes.jsonl` (the episode's result JSON plus its place
//!   in the sweep), read back by `tightpack eval merge`.
//! - [`PlacementObserver`]: the ADI after every placement and correction of an episode.
//! - [`Setup`]: bin-picking episodes, or the paper's simulator's placement runs.
//! - [`Summary`]: per variant × noise statistics, written as `summary.csv`.
//! - [`write_report`] and [`write_plots`]: `report.md` and the figures in PNG and SVG.
//! - [`write_outputs`] and [`merge_shards`]: the output directory, and `tightpack eval merge`.
//! - [`check_resumable`] and [`read_resumable`]: `tightpack eval --resume` of a killed sweep.
//! - [`PaperStudies`] and [`write_paper_figure`]: the four simulated studies beside the
//!   paper's numbers (`tightpack eval paper`).

mod ablation;
mod episode_record;
mod eval_error;
mod paper_studies;
mod placement_observer;
mod placement_setup;
mod plots;
mod report;
mod resume;
mod summary;
mod sweep;
mod sweep_outputs;

pub use ablation::{
    Ablation, CONSTANT_PUSH_DISTANCES, EPSILON_FACTORS, HEIGHT_FRACTIONS, UnknownAblation,
};
pub use episode_record::{EpisodeRecord, FaultRecord, read_records};
pub use eval_error::EvalError;
pub use paper_studies::{
    PAPER_BEST_HEIGHT, PAPER_CORRECTIONS_PER_PLACEMENT, PAPER_CROSSOVER_OFFSET,
    PAPER_EPSILON_SUCCESS, PaperStudies, StudyRow, StudySweep,
};
pub use placement_observer::{PlacementObserver, PlacementStep};
pub use placement_setup::{
    Setup, UnknownSetup, open_placement_backend, placement_tree, placement_variants,
};
pub use plots::{PLOT_NAMES, write_paper_figure, write_plots};
pub use report::{report_markdown, write_report};
pub use resume::{ResumedRecords, check_resumable, read_resumable, sweep_difference};
pub use summary::{PerceivedSummary, SUMMARY_HEADER, Summary, SummaryRow};
pub use sweep::{Shard, Sweep, SweepEpisode, SweepVariant, variant_label};
pub use sweep_outputs::{
    EPISODES_FILE, SWEEP_FILE, merge_shards, read_sweep, write_outputs, write_sweep,
};
