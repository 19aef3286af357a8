//! The paper's four simulated studies in one figure, our curves beside its numbers
//! ([`crate::evaluation::PaperStudies`]): ε, h, constant offset against adaptive push, and
//! fine correction (V1 against V2), a panel each. The paper's values are black.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{err, series_colour};
use crate::evaluation::paper_studies::{
    PAPER_BEST_HEIGHT, PAPER_CORRECTIONS_PER_PLACEMENT, PAPER_CROSSOVER_OFFSET,
    PAPER_EPSILON_SUCCESS, StudySweep, parameter_series,
};
use crate::evaluation::{PaperStudies, StudyRow};

/// The size of the whole figure, pixels.
pub(super) const PAPER_FIGURE_SIZE: (u32, u32) = (1600, 1100);

/// A quantity drawn over a study's parameter: its name and how a row gives it.
type Quantity<'a> = (&'a str, &'a dyn Fn(&StudyRow) -> Option<f64>);

/// The chart a panel draws on: both axes continuous.
type PanelChart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A curve of one sweep: its legend, colour, dashed or not, and its points.
struct Curve {
    label: String,
    colour: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

/// Draws the four panels into `area`.
pub(super) fn paper_figure<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    studies: &PaperStudies,
) -> Result<(), String> {
    let panels = area.split_evenly((2, 2));
    epsilon_panel(&panels[0], &studies.epsilon)?;
    height_panel(&panels[1], &studies.height)?;
    push_baseline_panel(&panels[2], &studies.push_baseline)?;
    correction_panel(&panels[3], &studies.correction)
}

/// The curves of `value` over the parameter, one per sweep, solid for the first quantity's
/// sweeps and dashed for later sweeps (a touching grid, then one with gaps).
fn sweep_curves(sweeps: &[StudySweep], quantities: &[Quantity<'_>]) -> Vec<Curve> {
    let mut curves = Vec::new();
    for (k, sweep) in sweeps.iter().enumerate() {
        for (q, (name, value)) in quantities.iter().enumerate() {
            curves.push(Curve {
                label: format!("{}: {name}", sweep.label),
                colour: series_colour(q),
                dashed: k > 0,
                points: parameter_series(&sweep.rows, value),
            });
        }
    }
    curves
}

/// A panel: axes, our curves, and what `paper` draws of the paper's over them.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    (x_name, x_range): (&str, Range<f64>),
    (y_name, y_range): (&str, Range<f64>),
    curves: &[Curve],
    paper: impl FnOnce(&mut PanelChart<'_, DB>) -> Result<(), String>,
) -> Result<(), String> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(x_range, y_range)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_name)
        .y_desc(y_name)
        .draw()
        .map_err(err)?;
    for curve in curves.iter().filter(|c| !c.points.is_empty()) {
        let colour = curve.colour;
        let style = colour.stroke_width(2);
        if curve.dashed {
            chart
                .draw_series(DashedLineSeries::new(curve.points.clone(), 8, 5, style))
                .map_err(err)?
                .label(curve.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        } else {
            chart
                .draw_series(LineSeries::new(curve.points.clone(), style))
                .map_err(err)?
                .label(curve.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        chart
            .draw_series(
                curve
                    .points
                    .iter()
                    .map(|&p| Circle::new(p, 4, colour.filled())),
            )
            .map_err(err)?;
    }
    paper(&mut chart)?;
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .label_font(("sans-serif", 13))
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(err)
}

/// A vertical black dashed line at `x` over `y_range`, labelled in the legend.
fn paper_mark<DB: DrawingBackend>(
    chart: &mut PanelChart<'_, DB>,
    x: f64,
    y_range: Range<f64>,
    label: &str,
) -> Result<(), String> {
    chart
        .draw_series(DashedLineSeries::new(
            vec![(x, y_range.start), (x, y_range.end)],
            6,
            4,
            BLACK.stroke_width(2),
        ))
        .map_err(err)?
        .label(label.to_string())
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    Ok(())
}

fn epsilon_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    sweeps: &[StudySweep],
) -> Result<(), String> {
    let curves = sweep_curves(
        sweeps,
        &[
            ("run success", &|r| Some(r.success)),
            ("collision-free pushes", &|r| r.collision_free_pushes),
            ("targets placed", &|r| Some(r.placed_fraction)),
        ],
    );
    panel(
        area,
        "ε: run success over the expansion (paper: black squares)",
        ("ε (× the noise level's largest translation)", -0.05..1.3),
        ("fraction", 0.0..1.02),
        &curves,
        |chart| {
            chart
                .draw_series(PAPER_EPSILON_SUCCESS.iter().map(|&p| {
                    Rectangle::new(
                        [(p.0 - 0.015, p.1 - 0.015), (p.0 + 0.015, p.1 + 0.015)],
                        BLACK.filled(),
                    )
                }))
                .map_err(err)?
                .label("paper: run success (0.5×, 1× assumed)")
                .legend(|(x, y)| Rectangle::new([(x, y - 4), (x + 8, y + 4)], BLACK.filled()));
            Ok(())
        },
    )
}

fn height_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    sweeps: &[StudySweep],
) -> Result<(), String> {
    let curves = sweep_curves(
        sweeps,
        &[
            ("targets placed", &|r| Some(r.placed_fraction)),
            ("collision-free pushes", &|r| r.collision_free_pushes),
        ],
    );
    panel(
        area,
        "h: the pre-push height",
        ("h (× the object's height)", -0.03..1.05),
        ("fraction", 0.0..1.02),
        &curves,
        |chart| {
            paper_mark(
                chart,
                PAPER_BEST_HEIGHT,
                0.0..1.02,
                "paper: best at ¼, worse above",
            )
        },
    )
}

fn push_baseline_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    sweeps: &[StudySweep],
) -> Result<(), String> {
    let mut curves = sweep_curves(
        sweeps,
        &[("constant offset: targets placed", &|r| {
            Some(r.placed_fraction)
        })],
    );
    let x_max = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.0))
        .fold(0.1_f64, f64::max);
    // Adaptive push has no offset: a level across the panel in the sweep's style.
    for (k, sweep) in sweeps.iter().enumerate() {
        if let Some(adaptive) = sweep.rows.iter().find(|r| r.parameter.is_none()) {
            curves.push(Curve {
                label: format!("{}: adaptive push: targets placed", sweep.label),
                colour: series_colour(2),
                dashed: k > 0,
                points: vec![
                    (0.0, adaptive.placed_fraction),
                    (x_max, adaptive.placed_fraction),
                ],
            });
        }
    }
    panel(
        area,
        "Constant pre-push offset against adaptive push",
        ("constant offset (m)", 0.0..x_max * 1.05),
        ("fraction", 0.0..1.02),
        &curves,
        |chart| {
            paper_mark(
                chart,
                PAPER_CROSSOVER_OFFSET,
                0.0..1.02,
                "paper: constant better only beyond 5 cm",
            )
        },
    )
}

fn correction_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    sweeps: &[StudySweep],
) -> Result<(), String> {
    // Noise levels along x: none 0, low 1, high 2.
    let level = |noise: &str| match noise {
        "none" => Some(0.0),
        "low" => Some(1.0),
        "high" => Some(2.0),
        _ => None,
    };
    let mut curves = Vec::new();
    for (k, sweep) in sweeps.iter().enumerate() {
        let by_variant = |variant: &str, value: &dyn Fn(&StudyRow) -> Option<f64>| {
            sweep
                .rows
                .iter()
                .filter(|r| r.variant == variant)
                .filter_map(|r| Some((level(&r.noise)?, value(r)?)))
                .collect::<Vec<_>>()
        };
        for (q, (label, variant, value)) in [
            (
                "V1 recall at 10 mm",
                "V1",
                &(|r: &StudyRow| r.recall_10mm) as &dyn Fn(&StudyRow) -> Option<f64>,
            ),
            ("V2 recall at 10 mm", "V2", &|r: &StudyRow| r.recall_10mm),
            (
                "V1 corrections per transferred object",
                "V1",
                &|r: &StudyRow| r.corrections_per_transfer,
            ),
        ]
        .into_iter()
        .enumerate()
        {
            curves.push(Curve {
                label: format!("{}: {label}", sweep.label),
                colour: series_colour(q),
                dashed: k > 0,
                points: by_variant(variant, value),
            });
        }
    }
    let (mean, sd) = PAPER_CORRECTIONS_PER_PLACEMENT;
    panel(
        area,
        "Fine correction: V1 against V2 over the noise (none 0, low 1, high 2)",
        ("noise level", -0.1..2.1),
        ("fraction / corrections", 0.0..2.0),
        &curves,
        |chart| {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(-0.1, mean - sd), (2.1, mean + sd)],
                    BLACK.mix(0.08).filled(),
                )))
                .map_err(err)?;
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(-0.1, mean), (2.1, mean)],
                    6,
                    4,
                    BLACK.stroke_width(2),
                ))
                .map_err(err)?
                .label("paper: 1.03 ± 0.80 corrections per placement")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2))
                });
            Ok(())
        },
    )
}
