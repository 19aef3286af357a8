//! `tightpack eval`: sweeps of trees × noise levels × seeds in the simulated workcell, the
//! paper's ablations, and `tightpack eval merge` of a cluster's shards.
//!
//! ```text
//! tightpack eval [--trees T…] [--noise none,low,high] [--seeds N | --seed-range A..B]
//!                [--perception sensed|oracle] [--camera-noise ideal|sr300]
//!                [--jobs N] [--shard K/N] [--out DIR]
//!                [--scene S] [--ablation push-baseline|epsilon|height|correction]
//!                [--setup bin-picking|placement] [--max-ticks T] [--resume]
//! tightpack eval merge DIR… --out DIR
//! tightpack eval paper --epsilon DIR… --height DIR… --push-baseline DIR… --correction DIR… --out DIR
//! ```
//!
//! The output directory's files are listed in [`tightpack::evaluation`]; `docs/EVALUATION.md`
//! has the commands behind the project's figures.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use tightpack::episode::{Perception, WorkcellConfig};
use tightpack::evaluation::{
    Ablation, PaperStudies, Setup, Shard, Sweep, SweepVariant, merge_shards, placement_variants,
    write_outputs, write_paper_figure,
};
use tightpack::faults::FaultSpec;
use tightpack_sim::render::CameraNoise;
use tightpack_workcell::PerceptionNoise;

use super::{EXIT_LOAD_ERROR, EXIT_USAGE, Execute};

mod sweep_runner;

/// The paper's variants, the default `--trees`.
const DEFAULT_TREES: [&str; 5] = [
    "trees/v1_full.yaml",
    "trees/v2_no_correction.yaml",
    "trees/v3_no_push.yaml",
    "trees/v4_no_topple.yaml",
    "trees/v5_baseline.yaml",
];

/// Arguments of `tightpack eval`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct EvalArgs {
    #[command(subcommand)]
    command: Option<EvalCommand>,

    #[command(flatten)]
    sweep: SweepArgs,
}

/// `tightpack eval merge`.
#[derive(clap::Subcommand, Debug)]
enum EvalCommand {
    /// Merge the output directories of a sweep's shards (--shard K/N) into one
    Merge(MergeArgs),
    /// Draw the paper's four simulated studies from their sweeps' directories beside the
    /// paper's numbers: paper_studies.svg, .png and .md in --out
    Paper(PaperArgs),
}

/// Arguments of `tightpack eval paper`: each study's sweep directories (`--ablation epsilon`
/// and so on; several: a touching grid, then one with gaps, drawn dashed).
#[derive(clap::Args, Debug)]
struct PaperArgs {
    /// `--ablation epsilon` sweep directories
    #[arg(long, num_args = 1.., required = true)]
    epsilon: Vec<PathBuf>,
    /// `--ablation height` sweep directories
    #[arg(long, num_args = 1.., required = true)]
    height: Vec<PathBuf>,
    /// `--ablation push-baseline` sweep directories
    #[arg(long = "push-baseline", num_args = 1.., required = true)]
    push_baseline: Vec<PathBuf>,
    /// `--ablation correction` sweep directories
    #[arg(long, num_args = 1.., required = true)]
    correction: Vec<PathBuf>,
    /// Where to write paper_studies.svg, paper_studies.png and paper_studies.md
    #[arg(long)]
    out: PathBuf,
}

/// Arguments of `tightpack eval merge`.
#[derive(clap::Args, Debug)]
struct MergeArgs {
    /// The shards' output directories
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Where to write the merged results
    #[arg(long)]
    out: PathBuf,
}

/// The sweep's flags.
#[derive(clap::Args, Debug)]
struct SweepArgs {
    /// Tree files, one variant each [default: trees/v1_full.yaml … trees/v5_baseline.yaml]
    #[arg(long, num_args = 1.., value_delimiter = ',')]
    trees: Vec<PathBuf>,

    /// Noise levels, comma-separated [default: none,low,high; an ablation's own]
    #[arg(long, value_delimiter = ',')]
    noise: Vec<String>,

    /// Seeds 0..N [default: 10]
    #[arg(long, conflicts_with = "seed_range")]
    seeds: Option<u64>,

    /// Seeds A..B (end excluded)
    #[arg(long)]
    seed_range: Option<String>,

    /// `oracle`: the simulator's poses perturbed by the noise level (the paper's simulated
    /// studies); `sensed`: the sensing plugin on rendered frames (the noise levels then do
    /// nothing) [default: oracle]
    #[arg(long)]
    perception: Option<Perception>,

    /// The simulated cameras' depth errors: `ideal` (the camera file's noise model) or `sr300`
    /// (plus projector-shadow holes, flying pixels, range bias; docs/SR300_MODEL.md)
    /// [default: sr300 with --perception sensed, ideal with oracle]
    #[arg(long)]
    camera_noise: Option<CameraNoise>,

    /// Episodes run at once, one thread each (results do not depend on it)
    #[arg(long, default_value_t = 1)]
    jobs: usize,

    /// Run only shard K of N (K from 0 to N-1): every N-th episode of the sweep's order
    #[arg(long)]
    shard: Option<String>,

    /// Output directory
    #[arg(long, default_value = "eval")]
    out: PathBuf,

    /// Scene file [default: the embedded assets/scenes/default.yaml]
    #[arg(long)]
    scene: Option<PathBuf>,

    /// Run one of the paper's simulated studies instead of --trees: push-baseline (constant
    /// pre-push offsets vs adaptive push), epsilon (ε = 0…1.25 × noise), height (h = 0…1 of the
    /// object height), correction (V1 vs V2 across noise levels)
    #[arg(long)]
    ablation: Option<String>,

    /// Directory of the tree files the ablations use
    #[arg(long, default_value = "trees")]
    trees_dir: PathBuf,

    /// The experiment: bin-picking (whole episodes from a random pile) or placement (the
    /// paper's simulator: the target sequence's objects handed one by one to each variant's
    /// placement with the noise level's error in their reported poses; success: every object
    /// placed) [default: bin-picking]
    #[arg(long)]
    setup: Option<String>,

    /// Inject hardware faults into every episode: NAME=PROBABILITY,… (as `tightpack run
    /// --faults`); each episode's line lists them and summary.csv counts their outcomes
    #[arg(long, value_parser = super::run::parse_faults)]
    faults: Option<FaultSpec>,

    /// Stop an episode (as a failure) after this many ticks (100 Hz of world time)
    #[arg(long, default_value_t = 360_000)]
    max_ticks: u64,

    /// Continue the killed or interrupted sweep in --out: keep the episodes its
    /// episodes.jsonl holds and run only the missing ones (the flags must ask the sweep its
    /// sweep.json records)
    #[arg(long)]
    resume: bool,
}

impl SweepArgs {
    /// The sweep these flags describe.
    fn sweep(&self) -> anyhow::Result<Sweep> {
        let ablation = self
            .ablation
            .as_deref()
            .map(str::parse::<Ablation>)
            .transpose()?;
        let noises = if !self.noise.is_empty() {
            self.noise.iter().map(|n| n.trim().to_string()).collect()
        } else if let Some(a) = ablation {
            a.default_noises()
        } else {
            vec!["none".into(), "low".into(), "high".into()]
        };
        for n in &noises {
            n.parse::<PerceptionNoise>()?;
        }
        let seeds = match (&self.seed_range, self.seeds) {
            (Some(range), _) => Sweep::parse_seed_range(range)?,
            (None, n) => (0..n.unwrap_or(10)).collect(),
        };
        if seeds.is_empty() {
            anyhow::bail!("--seeds 0: no episode to run");
        }
        let setup = self
            .setup
            .as_deref()
            .map(str::parse::<Setup>)
            .transpose()?
            .unwrap_or_default();
        let variants = match ablation {
            Some(a) => {
                if !self.trees.is_empty() {
                    anyhow::bail!("--ablation chooses its own trees; drop --trees");
                }
                if a == Ablation::Epsilon && noises.len() != 1 {
                    anyhow::bail!(
                        "--ablation epsilon scales ε with one noise level; give one --noise"
                    );
                }
                let noise: PerceptionNoise = noises[0].parse()?;
                if a == Ablation::Epsilon && noise.is_none() {
                    anyhow::bail!(
                        "--ablation epsilon needs --noise low or high (ε is a multiple of it)"
                    );
                }
                a.variants(&self.trees_dir, noise)
            }
            // The placement runs of V1 and V2 (V3-V5 place with V2's push or none).
            None if self.trees.is_empty() && setup == Setup::Placement => DEFAULT_TREES[..2]
                .iter()
                .map(|t| SweepVariant::of_tree(self.trees_dir.join(t.trim_start_matches("trees/"))))
                .collect(),
            None if self.trees.is_empty() => {
                DEFAULT_TREES.iter().map(SweepVariant::of_tree).collect()
            }
            None => self.trees.iter().map(SweepVariant::of_tree).collect(),
        };
        let variants = match setup {
            Setup::BinPicking => variants,
            Setup::Placement => placement_variants(&self.trees_dir, variants),
        };
        let mut labels: Vec<&str> = variants.iter().map(|v| v.label.as_str()).collect();
        labels.sort_unstable();
        if labels.windows(2).any(|w| w[0] == w[1]) {
            anyhow::bail!(
                "two trees have the same variant label ({}): rename one",
                labels.join(", ")
            );
        }
        let perception = self.perception.unwrap_or(Perception::Oracle);
        let camera_noise = WorkcellConfig {
            perception,
            camera_noise: self.camera_noise,
            ..WorkcellConfig::default()
        }
        .camera_noise();
        Ok(Sweep {
            ablation: ablation.map(|a| a.name().to_string()),
            variants,
            noises,
            seeds,
            perception: perception.name().to_string(),
            scene: self.scene.clone(),
            setup: (setup == Setup::Placement).then(|| setup.name().to_string()),
            camera_noise: Some(camera_noise.name().to_string()),
            max_ticks: Some(self.max_ticks),
            faults: self.faults.filter(|f| !f.is_none()).map(|f| f.to_string()),
        })
    }
}

/// The command line as typed, for the report.
fn command_line() -> String {
    let args: Vec<String> = std::env::args().skip(1).collect();
    format!("tightpack {}", args.join(" "))
}

impl Execute for EvalArgs {
    fn execute(self) -> ExitCode {
        match self.command {
            Some(EvalCommand::Merge(merge)) => match run_merge(&merge) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => super::fail(EXIT_LOAD_ERROR, &e),
            },
            Some(EvalCommand::Paper(paper)) => match run_paper(&paper) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => super::fail(EXIT_LOAD_ERROR, &e),
            },
            None => {
                let sweep = match self.sweep.sweep() {
                    Ok(s) => s,
                    Err(e) => return super::fail(EXIT_USAGE, &e),
                };
                let shard = match self.sweep.shard.as_deref().map(str::parse::<Shard>) {
                    None => Shard::ALL,
                    Some(Ok(s)) => s,
                    Some(Err(e)) => return super::fail(EXIT_USAGE, &e.into()),
                };
                match sweep_runner::run(&sweep, &self.sweep, shard) {
                    Ok(()) => ExitCode::SUCCESS,
                    Err(e) => super::fail(EXIT_LOAD_ERROR, &e),
                }
            }
        }
    }
}

fn run_paper(args: &PaperArgs) -> anyhow::Result<()> {
    let studies = PaperStudies::read(
        &args.epsilon,
        &args.height,
        &args.push_baseline,
        &args.correction,
    )?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    write_paper_figure(&args.out, &studies)?;
    let table = args.out.join("paper_studies.md");
    std::fs::write(&table, studies.table_markdown())
        .with_context(|| format!("writing {}", table.display()))?;
    eprintln!(
        "the four studies beside the paper's numbers: {} (.png, .md)",
        args.out.join("paper_studies.svg").display()
    );
    Ok(())
}

fn run_merge(args: &MergeArgs) -> anyhow::Result<()> {
    let (sweep, records) = merge_shards(&args.dirs)?;
    let missing = sweep.len().saturating_sub(records.len());
    let summary = write_outputs(&args.out, &sweep, &records, &command_line())
        .with_context(|| format!("writing {}", args.out.display()))?;
    eprintln!(
        "merged {} episode(s) of {} from {} shard(s) into {} ({} row(s) in summary.csv){}",
        records.len(),
        sweep.len(),
        args.dirs.len(),
        args.out.display(),
        summary.rows.len(),
        if missing > 0 {
            format!("; {missing} episode(s) missing")
        } else {
            String::new()
        }
    );
    Ok(())
}
