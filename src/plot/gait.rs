//! A picture of a gait: a side view (x–y) with stick figures at regular
//! times and the torso path, and a top view (x–z) with the foot prints
//! (sole outlines whenever a foot rests low on the ground) and the torso
//! path. Written as SVG and PNG with plotters.

use crate::biped::model::ModelConfig;
use crate::biped::trajectory::{Trajectory, TrajectoryRow};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Draw `traj` into `<base>.svg` and `<base>.png`.
pub fn render_gait(
    traj: &Trajectory,
    model: &ModelConfig,
    base: &Path,
    title: &str,
) -> anyhow::Result<()> {
    anyhow::ensure!(!traj.rows.is_empty(), "the trajectory is empty");
    let (svg, png) = super::figure_files(base);
    {
        let root = SVGBackend::new(&svg, (1400, 900)).into_drawing_area();
        draw(&root, traj, model, title)?;
        root.present()?;
    }
    {
        let root = BitMapBackend::new(&png, (1400, 900)).into_drawing_area();
        draw(&root, traj, model, title)?;
        root.present()?;
    }
    Ok(())
}

fn stick(r: &TrajectoryRow, leg: usize) -> Vec<[f64; 3]> {
    let a = &r.anchors;
    let foot = if leg == 0 { r.left_foot } else { r.right_foot };
    vec![r.torso, a[3 * leg], a[3 * leg + 1], a[3 * leg + 2], foot]
}

/// The range of the picture: x over every point, the top view's z span.
struct Extent {
    xmin: f64,
    xmax: f64,
    zmax: f64,
}

impl Extent {
    fn of(rows: &[TrajectoryRow]) -> Self {
        let xs = rows.iter().flat_map(|r| {
            [r.torso[0], r.left_foot[0], r.right_foot[0]]
                .into_iter()
                .chain(r.anchors.iter().map(|a| a[0]))
        });
        let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
        for x in xs {
            xmin = xmin.min(x);
            xmax = xmax.max(x);
        }
        let pad = 0.08;
        // The top view spans at least +-0.25 m and grows with the lateral
        // drift, so a gait that veers off is drawn, not clipped at the frame.
        let zmax = rows
            .iter()
            .flat_map(|r| [r.torso[2], r.left_foot[2], r.right_foot[2]])
            .filter(|z| z.is_finite())
            .fold(0.25f64, |m, z| m.max(z.abs() + pad));
        Extent {
            xmin: xmin - pad,
            xmax: xmax + pad,
            zmax,
        }
    }
}

const LEFT: RGBColor = RGBColor(200, 30, 30);
const RIGHT: RGBColor = RGBColor(30, 60, 200);

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    traj: &Trajectory,
    model: &ModelConfig,
    title: &str,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let root = root
        .titled(title, ("sans-serif", 26))
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let (side, top) = root.split_vertically(480);
    let e = Extent::of(&traj.rows);
    side_view(&side, &traj.rows, &e)?;
    top_view(&top, &traj.rows, &e, model)
}

/// The side view (x forward, y up): stick figures every 0.5 s, torso path.
fn side_view<DB: DrawingBackend>(
    side: &DrawingArea<DB, Shift>,
    rows: &[TrajectoryRow],
    e: &Extent,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let (xmin, xmax) = (e.xmin, e.xmax);
    let t_end = rows.last().map(|r| r.time).unwrap_or(0.0);
    let mut ch = ChartBuilder::on(side)
        .caption(
            "side view (x forward, y up): stick figures every 0.5 s, torso path",
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(50)
        .build_cartesian_2d(xmin..xmax, -0.02..0.35)
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    ch.configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .draw()
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    ch.draw_series(LineSeries::new(
        [(xmin, 0.0), (xmax, 0.0)],
        BLACK.stroke_width(1),
    ))
    .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    ch.draw_series(LineSeries::new(
        rows.iter().map(|r| (r.torso[0], r.torso[1])),
        RGBColor(0, 140, 0).stroke_width(1),
    ))
    .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let mut next = 0.0;
    for r in rows {
        if r.time + 1e-9 < next && r.time < t_end {
            continue;
        }
        next = r.time + 0.5;
        for (leg, col) in [(0usize, LEFT), (1, RIGHT)] {
            let pts: Vec<(f64, f64)> = stick(r, leg).iter().map(|p| (p[0], p[1])).collect();
            ch.draw_series(LineSeries::new(pts, col.stroke_width(2)))
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        }
    }
    Ok(())
}

/// The top view (x forward, z lateral): foot prints, torso path.
fn top_view<DB: DrawingBackend>(
    top: &DrawingArea<DB, Shift>,
    rows: &[TrajectoryRow],
    e: &Extent,
    model: &ModelConfig,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let mut ch = ChartBuilder::on(top)
        .caption(
            "top view (x forward, z lateral): foot prints (red left, blue right), torso path",
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(50)
        .build_cartesian_2d(e.xmin..e.xmax, -e.zmax..e.zmax)
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    ch.configure_mesh()
        .x_desc("x (m)")
        .y_desc("z (m)")
        .draw()
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let half_len = (model.foot_front + model.foot_back) / 2.0;
    let half_w = (model.sole_inner + model.sole_outer) / 2.0;
    let on_ground = model.sole_thickness / 2.0 + 0.003;
    // A print when a foot is low and has been almost still (sampled every
    // 0.1 s so the picture stays light).
    let mut last = [f64::NEG_INFINITY; 2];
    for r in rows {
        for (leg, col) in [(0usize, LEFT), (1, RIGHT)] {
            let f = if leg == 0 { r.left_foot } else { r.right_foot };
            if f[1] <= on_ground && r.time - last[leg] >= 0.1 {
                last[leg] = r.time;
                ch.draw_series(std::iter::once(Rectangle::new(
                    [
                        (f[0] - half_len, f[2] - half_w),
                        (f[0] + half_len, f[2] + half_w),
                    ],
                    col.mix(0.35).stroke_width(1),
                )))
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
            }
        }
    }
    ch.draw_series(LineSeries::new(
        rows.iter().map(|r| (r.torso[0], r.torso[2])),
        RGBColor(0, 140, 0).stroke_width(2),
    ))
    .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    Ok(())
}
