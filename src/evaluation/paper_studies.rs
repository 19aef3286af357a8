//! [`PaperStudies`]: the paper's four simulated studies (its Evaluation section and Fig.
//! "adaptive-pushing-compare", Fig. "res_recall") read from the output directories of their
//! sweeps, for one figure that draws our curves beside the paper's numbers
//! (`tightpack eval paper`).
//!
//! Each study is read from its sweep's `summary.csv`. The paper gives numbers for two of the studies and a finding for the other two; what is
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

use super::EvalError;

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

/// The columns of one `summary.csv` row that the studies' figure draws.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyRow {
    /// `variant`.
    pub variant: String,
    /// `noise`.
    pub noise: String,
    /// `parameter` (none for a variant without one: the adaptive push of the push baseline).
    pub parameter: Option<f64>,
    /// `success`: the run success (every object placed).
    pub success: f64,
    /// `collision_free_pushes`, over executed pushes.
    pub collision_free_pushes: Option<f64>,
    /// `placed_fraction`: targets within ε over target poses.
    pub placed_fraction: f64,
    /// `recall_10mm`: pose recall at 10 mm (true poses).
    pub recall_10mm: Option<f64>,
    /// `corrections_per_transfer`.
    pub corrections_per_transfer: Option<f64>,
}

/// One study's sweep: its directory's name (the series' label) and its `summary.csv` rows.
#[derive(Debug, Clone)]
pub struct StudySweep {
    /// The output directory's file name (`placement_epsilon`, `placement_epsilon_loose`).
    pub label: String,
    /// Its rows, in the file's order.
    pub rows: Vec<StudyRow>,
}

impl StudySweep {
    /// Reads `summary.csv` of the sweep in `dir` (the file every sweep writes and the
    /// repository keeps; `episodes.jsonl` is not kept).
    pub fn read(dir: &Path) -> Result<StudySweep, EvalError> {
        let path = dir.join("summary.csv");
        let text = std::fs::read_to_string(&path).map_err(|e| EvalError::io(&path, e))?;
        let label = dir
            .file_name()
            .map_or_else(|| dir.display().to_string(), |n| n.to_string_lossy().into());
        Ok(StudySweep {
            label,
            rows: parse_summary(&text).map_err(|message| EvalError::io(&path, message))?,
        })
    }
}

/// The rows of a `summary.csv`, read by the header's names (an older sweep's file, written
/// before later columns were added, reads the same).
fn parse_summary(text: &str) -> Result<Vec<StudyRow>, String> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let column = |name: &str| -> Result<usize, String> {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("not a tightpack eval summary.csv: no column `{name}`"))
    };
    let [
        variant,
        noise,
        parameter,
        success,
        free,
        placed,
        recall,
        corrections,
    ] = [
        "variant",
        "noise",
        "parameter",
        "success",
        "collision_free_pushes",
        "placed_fraction",
        "recall_10mm",
        "corrections_per_transfer",
    ]
    .map(column);
    let (variant, noise, parameter, success) = (variant?, noise?, parameter?, success?);
    let (free, placed, recall, corrections) = (free?, placed?, recall?, corrections?);
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split(',').collect();
        let line_no = i + 2;
        let cell = |k: usize| -> Result<&str, String> {
            cells.get(k).copied().ok_or_else(|| {
                format!(
                    "line {line_no}: {} cells, fewer than the header's",
                    cells.len()
                )
            })
        };
        let optional = |k: usize| -> Result<Option<f64>, String> {
            let c = cell(k)?;
            if c.is_empty() {
                return Ok(None);
            }
            c.parse::<f64>().map(Some).map_err(|_| {
                format!(
                    "line {line_no}: `{c}` in column `{}` is not a number",
                    header[k]
                )
            })
        };
        let number = |k: usize| -> Result<f64, String> {
            optional(k)?.ok_or_else(|| format!("line {line_no}: column `{}` is empty", header[k]))
        };
        rows.push(StudyRow {
            variant: cell(variant)?.to_string(),
            noise: cell(noise)?.to_string(),
            parameter: optional(parameter)?,
            success: number(success)?,
            collision_free_pushes: optional(free)?,
            placed_fraction: number(placed)?,
            recall_10mm: optional(recall)?,
            corrections_per_transfer: optional(corrections)?,
        });
    }
    Ok(rows)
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
        let mut out = String::from("| study | the paper | ours |\n|---|---|---|\n");
        let per_sweep = |sweeps: &[StudySweep], cell: &dyn Fn(&[StudyRow]) -> String| {
            sweeps
                .iter()
                .map(|s| format!("{}: {}", s.label, cell(&s.rows)))
                .collect::<Vec<_>>()
                .join("<br>")
        };
        let epsilon = per_sweep(&self.epsilon, &|s| {
            s.iter()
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
            s.iter()
                .map(|r| {
                    format!(
                        "{} {}: R@10mm {}, {} corrections per transfer",
                        r.variant,
                        r.noise,
                        r.recall_10mm.map_or("-".into(), percent),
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
    rows: &[StudyRow],
    value: impl Fn(&StudyRow) -> Option<f64>,
) -> Vec<(f64, f64)> {
    rows.iter()
        .filter_map(|r| Some((r.parameter?, value(r)?)))
        .filter(|(_, y)| y.is_finite())
        .collect()
}

fn percent(f: f64) -> String {
    format!("{:.1} %", f * 100.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const CSV: &str = "variant,noise,parameter,n,success,collision_free_pushes,placed_fraction,recall_10mm,corrections_per_transfer\n\
        V2 adaptive,high,,100,0.0000,0.8690,0.2267,0.61,0.0000\n\
        V2 const 10mm,high,0.01,100,0.0500,,0.0711,,\n";

    #[test]
    fn a_summary_is_read_by_its_column_names_with_empty_cells_as_none() {
        let rows = parse_summary(CSV).expect("a summary");
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].variant, "V2 adaptive");
        assert_eq!(rows[0].parameter, None);
        assert_eq!(rows[0].collision_free_pushes, Some(0.869));
        assert_eq!(rows[1].parameter, Some(0.01));
        assert_eq!(rows[1].success, 0.05);
        assert_eq!(
            (rows[1].recall_10mm, rows[1].collision_free_pushes),
            (None, None)
        );
        assert_eq!(
            parameter_series(&rows, |r| Some(r.placed_fraction)),
            vec![(0.01, 0.0711)]
        );
    }

    #[test]
    fn a_file_that_is_no_summary_says_which_column_is_missing() {
        assert_eq!(
            parse_summary("seed,status\n1,ok\n"),
            Err("not a tightpack eval summary.csv: no column `variant`".to_string())
        );
        assert_eq!(
            parse_summary(&CSV.replace("0.0500", "many")),
            Err("line 3: `many` in column `success` is not a number".to_string())
        );
    }

    #[test]
    fn the_table_sets_each_study_beside_the_papers_figure() {
        let rows = parse_summary(CSV).expect("a summary");
        let sweep = StudySweep {
            label: "push".into(),
            rows,
        };
        let studies = PaperStudies {
            push_baseline: vec![sweep],
            ..PaperStudies::default()
        };
        let table = studies.table_markdown();
        assert!(
            table.contains(
                "| constant offset vs adaptive push | constant better only beyond 5 cm | push: placed: adaptive 22.7 %; constant 10 mm 7.1 % |"
            ),
            "{table}"
        );
    }
}
