//! The Table 11 figure: per reading, each method's fraction of runs whose
//! final best is in eq. 28, with its 95 % Wilson interval, so the claim
//! "only NEPSO stood" can be seen at a glance against the paper's row.

use super::color;
use crate::stats::wilson_interval;
use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// One group of bars: a reading (or the paper's row) and, per method,
/// `(label, successes, runs)`.
#[derive(Debug, Clone, PartialEq)]
pub struct RateGroup {
    /// The reading's name, drawn at the left.
    pub label: String,
    /// Per method: its label, the runs in eq. 28 and the runs.
    pub bars: Vec<(String, u64, u64)>,
}

const BAR_H: u32 = 9;
/// The x axis runs past 1 so that the legend sits right of every bar.
const X_MAX: f64 = 1.3;
/// The width of the bars' area and the axes; the group labels' area is
/// added to it ([`label_area`]).
const PLOT_W: u32 = 650;
/// Width of one character of the 13-point group labels, generous for
/// sans-serif, so a long reading name is not cut at the left edge.
const LABEL_CHAR_W: u32 = 7;
/// The label area's least width: what every figure had before it grew
/// with the labels, so short names draw as they always did.
const MIN_LABEL_AREA: u32 = 330;

/// Write `<stem>.svg` and `<stem>.png`: one band per group, top to bottom,
/// one horizontal bar per method (the colours follow the method's order,
/// as in the convergence figures), whiskers for the Wilson interval.
pub fn eq28_rates(stem: &Path, title: &str, groups: &[RateGroup]) -> Result<()> {
    rate_bars(
        stem,
        title,
        "fraction of runs whose final best is in eq. 28 (95 % Wilson interval)",
        groups,
    )
}

/// [`eq28_rates`] for any count of runs: `x_desc` says what the bars
/// count (the groups' `bars` hold those counts instead of eq. 28's).
pub fn rate_bars(stem: &Path, title: &str, x_desc: &str, groups: &[RateGroup]) -> Result<()> {
    let (svg, png) = super::figure_files(stem);
    let size = figure_size(groups);
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        draw(&root, title, x_desc, groups)?;
        root.present()
            .map_err(|e| anyhow!("{}: {e}", svg.display()))?;
    }
    {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        draw(&root, title, x_desc, groups)?;
        root.present()
            .map_err(|e| anyhow!("{}: {e}", png.display()))?;
    }
    Ok(())
}

fn methods(groups: &[RateGroup]) -> usize {
    groups.iter().map(|g| g.bars.len()).max().unwrap_or(0)
}

/// The width left of the axis for the group labels: the longest label's,
/// at least [`MIN_LABEL_AREA`].
fn label_area(groups: &[RateGroup]) -> u32 {
    let longest = groups
        .iter()
        .map(|g| g.label.chars().count())
        .max()
        .unwrap_or(0) as u32;
    (longest * LABEL_CHAR_W + 30).max(MIN_LABEL_AREA)
}

fn figure_size(groups: &[RateGroup]) -> (u32, u32) {
    let band = (methods(groups) as u32 + 1) * BAR_H;
    (
        PLOT_W + label_area(groups),
        150 + band * groups.len().max(1) as u32,
    )
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    x_desc: &str,
    groups: &[RateGroup],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing: {e:?}");
    root.fill(&WHITE).map_err(err)?;
    let per = methods(groups) + 1;
    let rows = (groups.len() * per).max(1) as f64;
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 20))
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(label_area(groups))
        .build_cartesian_2d(0.0..X_MAX, rows..0.0f64)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .x_labels(14)
        .x_label_formatter(&|x| {
            if *x <= 1.0 + 1e-9 {
                format!("{x:.1}")
            } else {
                String::new()
            }
        })
        .light_line_style(WHITE)
        .y_labels(0)
        .disable_y_mesh()
        .draw()
        .map_err(err)?;
    // The group labels, right-aligned left of the axis at the middle of
    // their band (plotters' tick labels fall on "nice" values instead).
    let style = TextStyle::from(("sans-serif", 13).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Right, VPos::Center));
    for (gi, g) in groups.iter().enumerate() {
        let (x, y) = chart.backend_coord(&(0.0, (gi * per) as f64 + per as f64 / 2.0));
        root.draw_text(&g.label, &style, (x - 8, y)).map_err(err)?;
    }
    let mut legend_done = vec![false; per];
    for (gi, g) in groups.iter().enumerate() {
        for (mi, (name, k, n)) in g.bars.iter().enumerate() {
            let c = color(mi);
            let y0 = (gi * per + mi) as f64 + 0.5;
            let rate = if *n == 0 { 0.0 } else { *k as f64 / *n as f64 };
            let bar = chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(0.0, y0), (rate, y0 + 0.8)],
                    c.filled(),
                )))
                .map_err(err)?;
            if !legend_done[mi] {
                legend_done[mi] = true;
                bar.label(name.as_str()).legend(move |(x, y)| {
                    Rectangle::new([(x, y - 4), (x + 14, y + 4)], c.filled())
                });
            }
            if *n > 1 {
                let (lo, hi) = wilson_interval(*k, *n, 1.96);
                let ym = y0 + 0.4;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(lo, ym), (hi, ym)],
                        BLACK.stroke_width(1),
                    )))
                    .map_err(err)?;
            }
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{k}/{n}"),
                    (rate.min(0.93) + 0.01, y0 - 0.1),
                    ("sans-serif", 10),
                )))
                .map_err(err)?;
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_both_files_with_every_label() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("rates");
        let groups = vec![
            RateGroup {
                label: "paper (Table 11)".into(),
                bars: vec![("PSO".into(), 0, 1), ("NEPSO".into(), 1, 1)],
            },
            RateGroup {
                label: "base".into(),
                bars: vec![("PSO".into(), 14, 20), ("NEPSO".into(), 19, 20)],
            },
        ];
        eq28_rates(&stem, "eq. 28 rates", &groups).unwrap();
        let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
        for text in ["paper (Table 11)", "base", "14/20", "19/20", "NEPSO"] {
            assert!(svg.contains(text), "{text} missing");
        }
        assert!(std::fs::metadata(stem.with_extension("png")).unwrap().len() > 1000);
    }

    #[test]
    fn a_long_reading_name_widens_the_label_area() {
        let group = |label: &str| RateGroup {
            label: label.into(),
            bars: vec![("NEPSO".into(), 2, 20)],
        };
        let short = [group("base")];
        // A confirmation's reading name as the walk figure shows it.
        let long = [group(
            "bounding_box-fixed0.05-per_particle-switch_eq17-k30 (20 seeds)",
        )];
        assert_eq!(label_area(&short), MIN_LABEL_AREA);
        assert!(label_area(&long) >= 62 * LABEL_CHAR_W);
        assert_eq!(
            figure_size(&long).0 - figure_size(&short).0,
            label_area(&long) - MIN_LABEL_AREA
        );
    }
}
