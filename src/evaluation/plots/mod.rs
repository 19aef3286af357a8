//! [`write_plots`]: the paper's figures of a sweep, each as PNG and SVG (plotters).
//!
//! - `success_volumetric`: success fraction (Eq. 1), transferred fraction (the paper's "fraction
//!   of successful object transfers") and volumetric error (mean ± sd) per variant and noise
//!   level (the paper's bar chart of its variants).
//! - `actions`: corrections and topples per experiment (mean ± sd).
//! - `pose_recall`: pooled pose recall over the ADI threshold, a panel per noise level, a
//!   curve per variant.
//! - `adi`: ADI per episode (mean over its transferred objects) per variant, with the pooled
//!   mean per placed object.
//! - `adi_per_placement`: mean ADI of the placed objects against their number, right after
//!   each placement (dashed) and after its fine corrections (solid), a panel per noise level
//!   (the paper's Fig. "res_recall", right).
//! - `ablation` (ablations only): success and recall at 1 cm over the ablation's parameter.
//! - `paper_studies` (`tightpack eval paper`, from the four studies' sweeps): ε, h, constant
//!   offset against adaptive push and fine correction, our curves beside the paper's numbers.
//!
//! Text is drawn with DejaVu Sans shipped in `assets/fonts/` (ab_glyph), so the bitmap
//! backend needs no system font library.
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{EpisodeRecord, EvalError, PaperStudies, Summary, SummaryRow, Sweep};

mod bar_charts;
mod curves;
mod paper_figure;

use bar_charts::{actions, adi, success_volumetric};
use curves::{ablation, adi_per_placement, pose_recall};
/// The figures every sweep writes (file stems; `.png` and `.svg` each).
pub const PLOT_NAMES: [&str; 5] = [
    "success_volumetric",
    "actions",
    "pose_recall",
    "adi",
    "adi_per_placement",
];

static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
const SIZE: (u32, u32) = (1200, 520);

fn register_font() -> Result<(), String> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok()
    });
    ok.then_some(())
        .ok_or_else(|| "the shipped DejaVu Sans font did not load".to_string())
}

/// Colours of the noise levels (none, low, high, other).
fn noise_colour(noise: &str) -> RGBColor {
    match noise {
        "none" => RGBColor(31, 119, 180),
        "low" => RGBColor(255, 127, 14),
        "high" => RGBColor(214, 39, 40),
        _ => RGBColor(100, 100, 100),
    }
}

/// A categorical palette for curves.
fn series_colour(i: usize) -> RGBColor {
    const P: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(23, 190, 207),
    ];
    P[i % P.len()]
}

/// A figure and what it draws from.
enum Figure<'a> {
    SuccessVolumetric(&'a Summary),
    Actions(&'a Summary),
    PoseRecall(&'a Summary),
    Adi(&'a Summary, &'a [EpisodeRecord]),
    AdiPerPlacement(&'a Summary, &'a [EpisodeRecord]),
    Ablation(&'a Summary, &'a str),
    PaperStudies(&'a PaperStudies),
}

impl Figure<'_> {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        match *self {
            Figure::SuccessVolumetric(s) => success_volumetric(area, s),
            Figure::Actions(s) => actions(area, s),
            Figure::PoseRecall(s) => pose_recall(area, s),
            Figure::Adi(s, records) => adi(area, s, records),
            Figure::AdiPerPlacement(s, records) => adi_per_placement(area, s, records),
            Figure::Ablation(s, x_name) => ablation(area, s, x_name),
            Figure::PaperStudies(studies) => paper_figure::paper_figure(area, studies),
        }
    }
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Draws `figure` into `dir/name.svg` and `dir/name.png`.
fn write_both(dir: &Path, name: &str, figure: &Figure<'_>) -> Result<(), EvalError> {
    // The three-panel bar chart gets more width.
    let size = match figure {
        Figure::SuccessVolumetric(_) => (1800, SIZE.1),
        Figure::PaperStudies(_) => paper_figure::PAPER_FIGURE_SIZE,
        _ => SIZE,
    };
    let plot_err = |message: String| EvalError::Plot {
        name: name.to_string(),
        message,
    };
    register_font().map_err(plot_err)?;
    let svg_path = dir.join(format!("{name}.svg"));
    {
        let root = SVGBackend::new(&svg_path, size).into_drawing_area();
        root.fill(&WHITE).map_err(err).map_err(plot_err)?;
        figure.draw(&root).map_err(plot_err)?;
        root.present().map_err(err).map_err(plot_err)?;
    }
    let png_path = dir.join(format!("{name}.png"));
    {
        let root = BitMapBackend::new(&png_path, size).into_drawing_area();
        root.fill(&WHITE).map_err(err).map_err(plot_err)?;
        figure.draw(&root).map_err(plot_err)?;
        root.present().map_err(err).map_err(plot_err)?;
    }
    Ok(())
}
fn single_noise(summary: &Summary) -> bool {
    summary
        .rows
        .iter()
        .all(|r| summary.rows.first().is_some_and(|f| f.noise == r.noise))
}
/// The distinct values of `key` over the rows, in row order.
fn distinct<'a>(summary: &'a Summary, key: impl Fn(&'a SummaryRow) -> &'a str) -> Vec<&'a str> {
    let mut out: Vec<&str> = Vec::new();
    for r in &summary.rows {
        let k = key(r);
        if !out.contains(&k) {
            out.push(k);
        }
    }
    out
}
/// Writes every figure of `summary` (and `records`, for the per-episode ADI) into `dir`:
/// [`PLOT_NAMES`], plus `ablation` when the sweep is one.
pub fn write_plots(
    dir: &Path,
    sweep: &Sweep,
    summary: &Summary,
    records: &[EpisodeRecord],
) -> Result<(), EvalError> {
    write_both(
        dir,
        "success_volumetric",
        &Figure::SuccessVolumetric(summary),
    )?;
    write_both(dir, "actions", &Figure::Actions(summary))?;
    write_both(dir, "pose_recall", &Figure::PoseRecall(summary))?;
    write_both(dir, "adi", &Figure::Adi(summary, records))?;
    write_both(
        dir,
        "adi_per_placement",
        &Figure::AdiPerPlacement(summary, records),
    )?;
    if let Some(name) = &sweep.ablation {
        let x_name = name
            .parse::<super::Ablation>()
            .map_or("parameter", |a| a.parameter_name());
        write_both(dir, "ablation", &Figure::Ablation(summary, x_name))?;
    }
    Ok(())
}

/// Writes `paper_studies.svg` and `paper_studies.png` into `dir`: the four studies beside the
/// paper's numbers ([`PaperStudies`]).
pub fn write_paper_figure(dir: &Path, studies: &PaperStudies) -> Result<(), EvalError> {
    write_both(dir, "paper_studies", &Figure::PaperStudies(studies))
}
