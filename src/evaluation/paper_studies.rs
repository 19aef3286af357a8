//! [`PaperStudies`]: the paper's four simulated studies (its Evaluation section and Fig.
//! "adaptive-pushing-compare", Fig. "res_recall") read from the output directories of their
//! sweeps, for one figure that draws our curves beside the paper's numbers
//! (`tightpack eval paper`).
//!
//! The paper gives numbers for two of the studies and a finding for the other two; what is
//! drawn for each:
//!
//! - **ε**: run success at "0 to 1.25 times the noise level": 7.2 %, 42.2 %, 99.4 %, 100 %. The
//!   text does not say at which multiples the four rates were measured; they are drawn at 0,
//!   0.5, 1 and 1.25 × (its first and last are the text's, the two between an assumption,
//!   stated in the figure).
//! - **h**: "the performance drops rapidly after the height of the pre-push pose increases
//!   over 1/4 of the object height": a mark at h = 0.25.
//! - **Constant offset against adaptive push**: "the baseline beats adaptive push only beyond
//!   5 cm push distance": a mark at 5 cm.
//! - **Fine correction**: 1.03 ± 0.80 corrective actions per placement with ε = 1.25 × noise
//!   (a band), and V1's recall staying high where V2's falls.

use std::path::{Path, PathBuf};

use super::{EvalError, Summary, merge_shards};

/// The paper's run success over ε (multiple of the noise level's largest translation, success
/// fraction): the text's four rates, at the multiples this module's docs explain.
pub const PAPER_EPSILON_SUCCESS: [(f64, f64); 4] =
    [(0.0, 0.072), (0.5, 0.422), (1.0, 0.994), (1.25, 1.0)];

/// The pre-push height (fraction of the object's height) above which the paper's performance
/// drops.
pub const PAPER_BEST_HEIGHT: f64 = 0.25;

/// The push distance (metres) beyond which the paper's constant offset beats adaptive push.
pub const PAPER_CROSSOVER_OFFSET: f64 = 0.05;

/// The paper's corrective actions per placement (V1, ε = 1.25 × noise): mean and sd.
pub const PAPER_CORRECTIONS_PER_PLACEMENT: (f64, f64) = (1.03, 0.80);

/// One study's sweep: its directory's name (the series' label) and its summary.
#[derive(Debug, Clone)]
pub struct StudySweep {
    /// The output directory's file name (`placement_epsilon`, `placement_epsilon_loose`).
    pub label: String,
    /// Its rows, recomputed from its `episodes.jsonl`.
    pub summary: Summary,
}

impl StudySweep {
    /// Reads the sweep in `dir` (`sweep.json` and `episodes.jsonl`) and summarises it.
    pub fn read(dir: &Path) -> Result<StudySweep, EvalError> {
        let (sweep, records) = merge_shards(&[dir.to_path_buf()])?;
        let records: Vec<_> = records.into_iter().map(|(r, _)| r).collect();
        let label = dir
            .file_name()
            .map_or_else(|| dir.display().to_string(), |n| n.to_string_lossy().into());
        Ok(StudySweep {
            label,
            summary: Summary::of(&sweep, &records),
        })
    }
}

/// The sweeps of the four studies; each may hold several (a touching grid and one with gaps).
#[derive(Debug, Clone, Default)]
pub struct PaperStudies {
    /// `--ablation epsilon` sweeps.
    pub epsilon: Vec<StudySweep>,
    /// `--ablation height` sweeps.
    pub height: Vec<StudySweep>,
    /// `--ablation push-baseline` sweeps.
    pub push_baseline: Vec<StudySweep>,
    /// `--ablation correction` sweeps.
    pub correction: Vec<StudySweep>,
}

impl PaperStudies {
    /// Reads every directory of each study.
    pub fn read(
        epsilon: &[PathBuf],
        height: &[PathBuf],
        push_baseline: &[PathBuf],
        correction: &[PathBuf],
    ) -> Result<PaperStudies, EvalError> {
        let read_all = |dirs: &[PathBuf]| -> Result<Vec<StudySweep>, EvalError> {
            dirs.iter().map(|d| StudySweep::read(d)).collect()
        };
        Ok(PaperStudies {
            epsilon: read_all(epsilon)?,
            height: read_all(height)?,
            push_baseline: read_all(push_baseline)?,
            correction: read_all(correction)?,
        })
    }

    /// The studies beside the paper's numbers as a Markdown table: one row per study, the
    /// paper's figure and ours from each sweep.
    pub fn table_markdown(&self) -> String {
        let mut out = String::from(
            "| study | the paper | ours |\n|---|---|---|\n",
        );
        let per_sweep = |sweeps: &[StudySweep], cell: &dyn Fn(&Summary) -> String| {
            sweeps
                .iter()
                .map(|s| format!("{}: {}", s.label, cell(&s.summary)))
                .collect::<Vec<_>>()
                .join("<br>")
        };
        let epsilon = per_sweep(&self.epsilon, &|s| {
            s.rows
                .iter()
                .filter_map(|r| {
                    let x = r.parameter?;
                    Some(format!(
                        "{x:.2}×: {} run success, {} collision-free",
                        percent(r.success),
                        r.collision_free_pushes.map_or("-".into(), percent)
                    ))
                })
                .collect::<Vec<_>>()
                .join("; ")
        });
        out.push_str(&format!(
            "| ε (× noise) | run success {} at 0 … 1.25× | {epsilon} |\n",
            PAPER_EPSILON_SUCCESS
                .iter()
                .map(|(_, s)| percent(*s))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        let height = per_sweep(&self.height, &|s| {
            parameter_series(s, |r| Some(r.placed_fraction))
                .iter()
                .map(|(x, y)| format!("h {x:.3}: {} placed", percent(*y)))
                .collect::<Vec<_>>()
                .join("; ")
        });
        out.push_str(&format!(
            "| h (× object height) | best at {PAPER_BEST_HEIGHT}, worse above | {height} |\n"
        ));
        let push = per_sweep(&self.push_baseline, &|s| {
            let adaptive = s
                .rows
                .iter()
                .find(|r| r.parameter.is_none())
                .map_or("-".to_string(), |r| percent(r.placed_fraction));
            let constant = parameter_series(s, |r| Some(r.placed_fraction))
                .iter()
                .map(|(x, y)| format!("{:.0} mm {}", x * 1000.0, percent(*y)))
                .collect::<Vec<_>>()
                .join(", ");
            format!("placed: adaptive {adaptive}; constant {constant}")
        });
        out.push_str(&format!(
            "| constant offset vs adaptive push | constant better only beyond {:.0} cm | {push} |\n",
            PAPER_CROSSOVER_OFFSET * 100.0
        ));
        let correction = per_sweep(&self.correction, &|s| {
            s.rows
                .iter()
                .map(|r| {
                    format!(
                        "{} {}: R@10mm {}, {} corrections per transfer",
                        r.variant,
                        r.noise,
                        r.recall_at(0.01).map_or("-".into(), percent),
                        r.corrections_per_transfer
                            .map_or("-".into(), |c| format!("{c:.2}"))
                    )
                })
                .collect::<Vec<_>>()
                .join("; ")
        });
        let (mean, sd) = PAPER_CORRECTIONS_PER_PLACEMENT;
        out.push_str(&format!(
            "| fine correction, V1 vs V2 | {mean:.2} ± {sd:.2} corrections per placement; V1's recall stays high, V2's falls | {correction} |\n"
        ));
        out
    }
}

/// `(parameter, value)` of the rows that have both, in row order.
pub(crate) fn parameter_series(
    summary: &Summary,
    value: impl Fn(&super::SummaryRow) -> Option<f64>,
) -> Vec<(f64, f64)> {
    summary
        .rows
        .iter()
        .filter_map(|r| Some((r.parameter?, value(r)?)))
        .filter(|(_, y)| y.is_finite())
        .collect()
}

fn percent(f: f64) -> String {
    format!("{:.1} %", f * 100.0)
}
