//! Convergence figures (Figs. 11–14 and 17): the mean best fitness per
//! generation, one line per method, as SVG and PNG; and the Table 11
//! figures of eq. 28 and walk rates per reading ([`eq28_rates`],
//! [`rate_bars`]).

pub mod animate;
mod bands;
pub mod gait;
mod rates;

pub use bands::{bands, quartiles, BandSeries, Panel};
pub use rates::{eq28_rates, rate_bars, RateGroup};

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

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

/// `<stem>.svg` and `<stem>.png`: the suffixes appended to the whole file
/// name, never replacing a part of it after a dot (`Path::with_extension`
/// turned the figures of readings `...-fixed0.1-...` and `...-fixed0.2-...`
/// into one `...-fixed0.png`).
pub fn figure_files(stem: &Path) -> (PathBuf, PathBuf) {
    (with_suffix(stem, "svg"), with_suffix(stem, "png"))
}

/// `<stem>.<ext>`, the suffix appended to the whole file name.
pub fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut s = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// Write `<stem>.svg` and `<stem>.png`. The legend goes where it covers the
/// fewest points of the curves ([`legend_position`]); `rising`
/// (maximisation) prefers the lower right on a tie, else the upper right.
pub fn convergence(
    stem: &Path,
    title: &str,
    y_label: &str,
    series: &[Series],
    rising: bool,
) -> Result<()> {
    let (svg, png) = figure_files(stem);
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

pub(crate) fn color(i: usize) -> RGBColor {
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
    let (x1, lo, hi, min_pos) = extent(series);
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
            // The curves in pixels of the plotting area, for the legend.
            let base = chart.plotting_area().get_base_pixel();
            let curves: Vec<Vec<(i32, i32)>> = series
                .iter()
                .map(|(_, pts)| {
                    pts.iter()
                        .filter(|(_, y)| y.is_finite())
                        .map(|&(x, y)| {
                            let (px, py) = chart.backend_coord(&(x, $map(y)));
                            (px - base.0, py - base.1)
                        })
                        .collect()
                })
                .collect();
            let area = chart.plotting_area().dim_in_pixel();
            let position = legend_position(&curves, area, legend_size(series)?, rising);
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(position)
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

/// The curves' extent: the last x (at least 1), the lowest and highest
/// finite y (0 and 1 without any), and the smallest positive y.
fn extent(series: &[Series]) -> (f64, f64, f64, f64) {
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
    (x1, lo, hi, min_pos)
}

/// The size in pixels of the legend box plotters draws for `series` (its
/// default font, a 30 px marker column and 10 px margins).
fn legend_size(series: &[Series]) -> Result<(i32, i32)> {
    let font: TextStyle = ("sans-serif", 12).into_font().into();
    let mut text = MultiLineText::<_, &str>::new((0, 0), &font);
    for (name, _) in series {
        text.push_line(name.as_str());
    }
    let (w, h) = text
        .estimate_dimension()
        .map_err(|e| anyhow!("measuring the legend: {e:?}"))?;
    Ok((w + 30 + 20, h + 20))
}

/// Where the legend goes: of the eight places along the border of the
/// plotting area (`area`, pixels), the one whose box (`legend`, pixels, laid
/// out as plotters does, 5 px from the border) covers the fewest points of
/// the curves, sampled every few pixels along each segment. Ties go to the
/// upper right (the lower right when `rising`), then the other corners.
pub fn legend_position(
    curves: &[Vec<(i32, i32)>],
    area: (u32, u32),
    legend: (i32, i32),
    rising: bool,
) -> SeriesLabelPosition {
    use SeriesLabelPosition::*;
    let order = || {
        [
            if rising { LowerRight } else { UpperRight },
            if rising { UpperRight } else { LowerRight },
            UpperLeft,
            LowerLeft,
            UpperMiddle,
            LowerMiddle,
            MiddleRight,
            MiddleLeft,
        ]
    };
    let (aw, ah) = (area.0 as i32, area.1 as i32);
    let (w, h) = legend;
    let place = |p: &SeriesLabelPosition| -> (i32, i32) {
        let x = match p {
            UpperLeft | MiddleLeft | LowerLeft => 5,
            UpperMiddle | MiddleMiddle | LowerMiddle => (aw - w) / 2,
            _ => aw - w - 5,
        };
        let y = match p {
            UpperLeft | UpperMiddle | UpperRight => 5,
            MiddleLeft | MiddleMiddle | MiddleRight => (ah - h) / 2,
            _ => ah - h - 5,
        };
        (x, y)
    };
    // Points every ~2 px along every segment.
    let mut samples = Vec::new();
    for c in curves {
        for pair in c.windows(2) {
            let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
            let n = ((x1 - x0).abs().max((y1 - y0).abs()) / 2).clamp(1, 4000);
            for k in 0..=n {
                let t = f64::from(k) / f64::from(n);
                samples.push((
                    f64::from(x0) + t * f64::from(x1 - x0),
                    f64::from(y0) + t * f64::from(y1 - y0),
                ));
            }
        }
        if let [only] = c[..] {
            samples.push((f64::from(only.0), f64::from(only.1)));
        }
    }
    // A line is drawn 2 px wide: a point this close to the box touches it.
    let pad = 3.0;
    let covered = |p: &SeriesLabelPosition| {
        let (x, y) = place(p);
        let (x0, y0) = (f64::from(x) - pad, f64::from(y) - pad);
        let (x1, y1) = (f64::from(x + w) + pad, f64::from(y + h) + pad);
        samples
            .iter()
            .filter(|(sx, sy)| (x0..=x1).contains(sx) && (y0..=y1).contains(sy))
            .count()
    };
    let mut best = (usize::MAX, 0);
    for (i, p) in order().iter().enumerate() {
        let n = covered(p);
        if n < best.0 {
            best = (n, i);
        }
    }
    order().into_iter().nth(best.1).unwrap_or(UpperRight)
}

/// A short tick label: at most 4 significant digits, trailing zeros dropped,
/// scientific notation outside [1e-3, 1e4). Log axes put ticks at values such
/// as 9.999999999999e-5, which `{}` would print in full.
pub(crate) fn tick_label(y: f64) -> String {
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
    fn figure_files_keep_every_dot_of_the_stem() {
        let (svg, png) = figure_files(Path::new("out/around_entries-fixed0.1-per_swarm"));
        assert_eq!(svg, Path::new("out/around_entries-fixed0.1-per_swarm.svg"));
        assert_eq!(png, Path::new("out/around_entries-fixed0.1-per_swarm.png"));
        assert_eq!(
            figure_files(Path::new("convergence")).0,
            Path::new("convergence.svg")
        );
    }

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
    fn the_legend_goes_where_no_curve_is() {
        let area = (800, 400);
        let legend = (200, 120);
        let name = |p: SeriesLabelPosition| format!("{p:?}");
        // A curve along the top edge, falling at the right (as Rosenbrock's
        // and Sphere's slow methods do): the upper corners are taken.
        let top: Vec<(i32, i32)> = (0..=40).map(|i| (i * 20, 10 + i)).collect();
        let fall: Vec<(i32, i32)> = (0..=40).map(|i| (i * 20, 10 + i * i / 5)).collect();
        let p = legend_position(&[top.clone(), fall], area, legend, false);
        assert_eq!(name(p), "LowerLeft");
        // Nothing in the way: the preferred corner.
        let p = legend_position(&[vec![(400, 200)]], area, legend, false);
        assert_eq!(name(p), "UpperRight");
        let p = legend_position(&[vec![(400, 200)]], area, legend, true);
        assert_eq!(name(p), "LowerRight");
        // A rising curve in the lower right pushes a maximisation legend up.
        let rise: Vec<(i32, i32)> = (0..=40).map(|i| (i * 20, 390 - i * 9)).collect();
        let p = legend_position(&[rise], area, legend, true);
        assert_eq!(name(p), "LowerRight");
        let low: Vec<(i32, i32)> = (0..=40).map(|i| (i * 20, 380)).collect();
        let p = legend_position(&[low, top], area, legend, true);
        let p = name(p);
        assert!(p.starts_with("Middle"), "{p}");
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
