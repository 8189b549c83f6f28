//! Figures of quantiles over seeds: per series, the median line with its
//! interquartile band, optionally the best single run dashed and a marked
//! reference value (the paper's). One or several panels on one picture.
//! Fig. 17 as the paper draws it, and better ([`crate::experiment::outputs`]),
//! and the NEPSO diagnosis of `nepso run --trace`.

use super::color;
use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One series of a panel.
#[derive(Debug, Clone, Default)]
pub struct BandSeries {
    /// Its label (the legend).
    pub label: String,
    /// Its colour index (the same method keeps its colour across panels).
    pub color: usize,
    /// `(x, first quartile, median, third quartile)` per x.
    pub quantiles: Vec<(f64, f64, f64, f64)>,
    /// The best single run, drawn dashed.
    pub best: Vec<(f64, f64)>,
    /// A reference value drawn as a marker at this x (the paper's final
    /// value at its last generation).
    pub mark: Option<(f64, f64)>,
}

/// One panel: a title, a y label, series.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// The panel's title.
    pub title: String,
    /// Its y axis label.
    pub y_label: String,
    /// Its x axis label; empty: "generation".
    pub x_label: String,
    /// Its series.
    pub series: Vec<BandSeries>,
}

/// The quantiles of `values` as `(q1, median, q3)`, linear interpolation
/// between order statistics; `None` when nothing is finite.
pub fn quartiles(values: &[f64]) -> Option<(f64, f64, f64)> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let q = |p: f64| {
        let h = p * (v.len() - 1) as f64;
        let (i, f) = (h.floor() as usize, h - h.floor());
        if i + 1 < v.len() {
            v[i] + f * (v[i + 1] - v[i])
        } else {
            v[i]
        }
    };
    Some((q(0.25), q(0.5), q(0.75)))
}

/// Write `<stem>.svg` and `<stem>.png`: `panels` in a grid of `columns`.
pub fn bands(stem: &Path, title: &str, panels: &[Panel], columns: usize) -> Result<()> {
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    // One panel gets the size of the other convergence figures.
    let size = if panels.len() == 1 {
        (900, 580)
    } else {
        (560 * columns as u32, 40 + 400 * rows as u32)
    };
    let (svg, png) = super::figure_files(stem);
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        draw(&root, title, panels, (rows, columns))?;
        root.present()
            .map_err(|e| anyhow!("{}: {e}", svg.display()))?;
    }
    {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        draw(&root, title, panels, (rows, columns))?;
        root.present()
            .map_err(|e| anyhow!("{}: {e}", png.display()))?;
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[Panel],
    grid: (usize, usize),
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing: {e:?}");
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
    for (area, panel) in root.split_evenly(grid).iter().zip(panels) {
        draw_panel(area, panel)?;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing: {e:?}");
    let (mut x1, mut lo, mut hi) = (1.0f64, f64::INFINITY, f64::NEG_INFINITY);
    let mut see = |x: f64, y: f64| {
        if x.is_finite() && y.is_finite() {
            x1 = x1.max(x);
            lo = lo.min(y);
            hi = hi.max(y);
        }
    };
    for s in &panel.series {
        for &(x, a, m, b) in &s.quantiles {
            see(x, a);
            see(x, m);
            see(x, b);
        }
        for &(x, y) in &s.best {
            see(x, y);
        }
        if let Some((x, y)) = s.mark {
            see(x, y);
        }
    }
    if !lo.is_finite() {
        (lo, hi) = (0.0, 1.0);
    }
    // A flat series (a fraction that stays 0) still gets a readable axis.
    let pad = ((hi - lo) * 0.06).max(0.05 * hi.abs().max(lo.abs()).max(1.0));
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..x1 * 1.02, (lo - pad)..(hi + pad))
        .map_err(err)?;
    chart
        .configure_mesh()
        .light_line_style(WHITE.mix(0.0))
        .x_desc(if panel.x_label.is_empty() {
            "generation"
        } else {
            panel.x_label.as_str()
        })
        .y_desc(panel.y_label.as_str())
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| super::tick_label(*y))
        .draw()
        .map_err(err)?;
    for s in &panel.series {
        let c = color(s.color);
        let finite = |p: &&(f64, f64, f64, f64)| p.1.is_finite() && p.3.is_finite();
        let mut poly: Vec<(f64, f64)> = s
            .quantiles
            .iter()
            .filter(finite)
            .map(|p| (p.0, p.3))
            .collect();
        poly.extend(s.quantiles.iter().rev().filter(finite).map(|p| (p.0, p.1)));
        if poly.len() >= 3 {
            chart
                .draw_series(std::iter::once(Polygon::new(poly, c.mix(0.18).filled())))
                .map_err(err)?;
        }
    }
    for s in &panel.series {
        let c = color(s.color);
        let median: Vec<(f64, f64)> = s
            .quantiles
            .iter()
            .filter(|p| p.2.is_finite())
            .map(|p| (p.0, p.2))
            .collect();
        chart
            .draw_series(LineSeries::new(median, c.stroke_width(2)))
            .map_err(err)?
            .label(s.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        let best: Vec<(f64, f64)> = s.best.iter().copied().filter(|p| p.1.is_finite()).collect();
        if best.len() >= 2 {
            chart
                .draw_series(DashedLineSeries::new(best, 6, 4, c.stroke_width(1)))
                .map_err(err)?;
        }
        if let Some((x, y)) = s.mark {
            chart
                .draw_series(std::iter::once(TriangleMarker::new((x, y), 7, c.filled())))
                .map_err(err)?;
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quartiles_interpolate_between_order_statistics() {
        assert_eq!(quartiles(&[]), None);
        assert_eq!(quartiles(&[f64::NAN]), None);
        assert_eq!(quartiles(&[2.0]), Some((2.0, 2.0, 2.0)));
        // 1 2 3 4: h = 0.75, 1.5, 2.25.
        assert_eq!(quartiles(&[4.0, 1.0, 3.0, 2.0]), Some((1.75, 2.5, 3.25)));
    }
}
