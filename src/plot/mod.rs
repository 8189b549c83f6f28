//! Convergence figures (Figs. 11–14 and 17): the mean best fitness per
//! generation, one line per method, as SVG and PNG.

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One method's line: its label and `(generation, mean best)` points.
pub type Series = (String, Vec<(f64, f64)>);

const SIZE: (u32, u32) = (900, 560);

/// Whether a logarithmic y axis helps: every value positive (zeros are drawn
/// at the smallest positive value) and a spread of more than two decades.
pub fn wants_log(series: &[Series]) -> bool {
    let vals = series.iter().flat_map(|(_, p)| p.iter().map(|(_, y)| *y));
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for y in vals {
        if !y.is_finite() || y < 0.0 {
            return false;
        }
        if y > 0.0 {
            lo = lo.min(y);
        }
        hi = hi.max(y);
    }
    lo.is_finite() && hi / lo > 100.0
}

/// Write `<stem>.svg` and `<stem>.png`. `rising` (maximisation) puts the
/// legend at the bottom right, away from the curves.
pub fn convergence(
    stem: &Path,
    title: &str,
    y_label: &str,
    series: &[Series],
    rising: bool,
) -> Result<()> {
    let svg = stem.with_extension("svg");
    let png = stem.with_extension("png");
    {
        let root = SVGBackend::new(&svg, SIZE).into_drawing_area();
        draw(&root, title, y_label, series, rising)?;
        root.present()
            .map_err(|e| anyhow!("{}: {e}", svg.display()))?;
    }
    {
        let root = BitMapBackend::new(&png, SIZE).into_drawing_area();
        draw(&root, title, y_label, series, rising)?;
        root.present()
            .map_err(|e| anyhow!("{}: {e}", png.display()))?;
    }
    Ok(())
}

fn color(i: usize) -> RGBColor {
    // Colour-blind-safe (Okabe–Ito) first, then the plotters palette.
    const OI: [RGBColor; 7] = [
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
        RGBColor(0, 0, 0),
    ];
    OI.get(i).copied().unwrap_or_else(|| {
        let c = Palette99::pick(i).to_rgba();
        RGBColor(c.0, c.1, c.2)
    })
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    y_label: &str,
    series: &[Series],
    rising: bool,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing: {e:?}");
    root.fill(&WHITE).map_err(err)?;
    let finite = series
        .iter()
        .flat_map(|(_, p)| p.iter().copied())
        .filter(|(_, y)| y.is_finite());
    let (mut x1, mut lo, mut hi) = (1.0f64, f64::INFINITY, f64::NEG_INFINITY);
    let mut min_pos = f64::INFINITY;
    for (x, y) in finite {
        x1 = x1.max(x);
        lo = lo.min(y);
        hi = hi.max(y);
        if y > 0.0 {
            min_pos = min_pos.min(y);
        }
    }
    if !lo.is_finite() {
        (lo, hi) = (0.0, 1.0);
    }
    let log = wants_log(series);
    let x_range = 0.0..x1;
    macro_rules! body {
        ($chart:expr, $map:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc("generation")
                .x_label_formatter(&|x| format!("{x:.0}"))
                .y_label_formatter(&|y| tick_label(*y))
                .y_desc(y_label)
                .draw()
                .map_err(err)?;
            for (i, (name, pts)) in series.iter().enumerate() {
                let c = color(i);
                let data: Vec<(f64, f64)> = pts
                    .iter()
                    .filter(|(_, y)| y.is_finite())
                    .map(|&(x, y)| (x, $map(y)))
                    .collect();
                chart
                    .draw_series(LineSeries::new(data, c.stroke_width(2)))
                    .map_err(err)?
                    .label(name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(if rising {
                    SeriesLabelPosition::LowerRight
                } else {
                    SeriesLabelPosition::UpperRight
                })
                .draw()
                .map_err(err)?;
        }};
    }
    let mut builder = ChartBuilder::on(root);
    builder
        .caption(title, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(84);
    if log {
        let floor = min_pos;
        let chart = builder
            .build_cartesian_2d(x_range, (floor / 1.5..hi * 1.5).log_scale())
            .map_err(err)?;
        body!(chart, |y: f64| y.max(floor));
    } else {
        let pad = ((hi - lo) * 0.05).max(1e-12);
        let chart = builder
            .build_cartesian_2d(x_range, (lo - pad)..(hi + pad))
            .map_err(err)?;
        body!(chart, |y: f64| y);
    }
    Ok(())
}

/// A short tick label: at most 4 significant digits, trailing zeros dropped,
/// scientific notation outside [1e-3, 1e4). Log axes put ticks at values such
/// as 9.999999999999e-5, which `{}` would print in full.
fn tick_label(y: f64) -> String {
    fn trim(s: &str) -> &str {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.')
        } else {
            s
        }
    }
    if y == 0.0 || !y.is_finite() {
        return format!("{y}");
    }
    let a = y.abs();
    if (1e-3..1e4).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        trim(&format!("{y:.decimals$}")).to_string()
    } else {
        let s = format!("{y:.3e}");
        let (mantissa, exponent) = s.split_once('e').expect("{:e} has an exponent");
        format!("{}e{exponent}", trim(mantissa))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(9.999999999999e-5), "1e-4");
        assert_eq!(tick_label(1e-12), "1e-12");
        assert_eq!(tick_label(0.25), "0.25");
        assert_eq!(tick_label(12.0), "12");
        assert_eq!(tick_label(1234.5678), "1235");
        assert_eq!(tick_label(-2.5), "-2.5");
        assert_eq!(tick_label(150000.0), "1.5e5");
        assert_eq!(tick_label(0.0), "0");
    }

    #[test]
    fn log_only_for_positive_wide_ranges() {
        let s = |v: Vec<f64>| {
            vec![(
                "a".to_string(),
                v.into_iter()
                    .enumerate()
                    .map(|(i, y)| (i as f64, y))
                    .collect(),
            )]
        };
        assert!(wants_log(&s(vec![100.0, 1.0, 0.01])));
        assert!(wants_log(&s(vec![100.0, 0.0, 0.5])));
        assert!(!wants_log(&s(vec![3.0, 4.0, 5.0])));
        assert!(!wants_log(&s(vec![100.0, -1.0, 0.01])));
    }

    #[test]
    fn writes_svg_and_png() {
        let dir = tempfile::tempdir().unwrap();
        let series = vec![
            ("A".to_string(), vec![(1.0, 10.0), (2.0, 1.0), (3.0, 0.001)]),
            ("B".to_string(), vec![(1.0, 5.0), (2.0, 4.0), (3.0, 3.0)]),
        ];
        convergence(&dir.path().join("c"), "t", "y", &series, false).unwrap();
        let svg = std::fs::read_to_string(dir.path().join("c.svg")).unwrap();
        assert!(
            svg.contains("<svg") && svg.contains("\nA\n</text>"),
            "{svg}"
        );
        assert!(std::fs::metadata(dir.path().join("c.png")).unwrap().len() > 1000);
    }
}
