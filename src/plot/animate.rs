//! An animated gait: a GIF of a recorded [`Trajectory`], played in real time.
//!
//! Every frame has two panels. The side view (x–y) shows the stick figure,
//! the soles, the ground and the torso path so far; the top view (x–z) shows
//! the foot prints so far, the feet and the torso path. A header line gives
//! the clock, the branch of the two-stage fitness (eq. 28 while the torso has
//! stayed above `y_stable`, eq. 27 from the step it fell) and the running
//! torso_x (displacement from the first row).
//!
//! plotters draws each frame into an RGB buffer; the `gif` crate encodes it.
//! Colours are mapped to a fixed 6×6×6 colour cube, and every frame after the
//! first stores only the rectangle that changed, with unchanged pixels
//! transparent, so a 10 s gait of 201 frames stays well under a megabyte.

use crate::biped::config::BipedConfig;
use crate::biped::trajectory::{Trajectory, TrajectoryRow};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Frames per simulated second.
pub const FPS: u32 = 20;
/// The delay of every frame in hundredths of a second (real time at [`FPS`]).
pub const DELAY_CS: u16 = (100 / FPS) as u16;
/// Width and height of a frame in pixels.
pub const SIZE: (u32, u32) = (800, 560);
/// The palette index of a transparent (unchanged) pixel.
const TRANSPARENT: u8 = 216;

/// What [`animate_gait`] wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AnimationInfo {
    /// Number of frames.
    pub frames: usize,
    /// Delay of each frame (1/100 s).
    pub delay_cs: u16,
    /// Size of the file in bytes.
    pub bytes: u64,
}

/// The simulated times of the frames of an episode that ends at `t_end`:
/// `0, 1/FPS, 2/FPS, ...` up to `t_end`, plus `t_end` itself when it is not
/// on that grid (a fall), so the last frame shows the episode's end.
pub fn frame_times(t_end: f64) -> Vec<f64> {
    let fps = f64::from(FPS);
    let t_end = if t_end.is_finite() {
        t_end.max(0.0)
    } else {
        0.0
    };
    let n = (t_end * fps + 1e-6).floor() as usize;
    let mut v: Vec<f64> = (0..=n).map(|k| k as f64 / fps).collect();
    if t_end - v[n] > 1e-6 {
        v.push(t_end);
    }
    v
}

/// Write `traj` as an animated GIF to `path`. `cfg` gives the sole size
/// (`model`) and the fall height (`sim.y_stable`).
pub fn animate_gait(
    traj: &Trajectory,
    cfg: &BipedConfig,
    path: &Path,
    title: &str,
) -> anyhow::Result<AnimationInfo> {
    let rows = &traj.rows;
    anyhow::ensure!(!rows.is_empty(), "the trajectory is empty");
    anyhow::ensure!(
        rows.iter().all(|r| r.time.is_finite()),
        "the trajectory has a non-finite time"
    );
    let scene = Scene::new(traj, cfg);
    let times = frame_times(rows[rows.len() - 1].time);
    let (w, h) = SIZE;
    let file = std::fs::File::create(path)
        .map_err(|e| anyhow::anyhow!("creating {}: {e}", path.display()))?;
    let mut enc = gif::Encoder::new(
        std::io::BufWriter::new(file),
        w as u16,
        h as u16,
        &palette(),
    )?;
    enc.set_repeat(gif::Repeat::Infinite)?;
    let mut rgb = vec![255u8; (w * h * 3) as usize];
    // The last frame's pixels and palette indices.
    let mut last_rgb = Vec::new();
    let mut prev: Option<Vec<u8>> = None;
    let mut upto = 0usize;
    for &t in &times {
        while upto + 1 < rows.len() && rows[upto + 1].time <= t + 1e-9 {
            upto += 1;
        }
        {
            let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
            scene.draw(&root, upto, t, title)?;
            root.present().map_err(|e| anyhow::anyhow!("{e:?}"))?;
        }
        let mut idx = vec![0u8; (w * h) as usize];
        let last = prev.as_deref().map(|p| (&last_rgb[..], p));
        quantise_rows(&rgb, last, w as usize, &mut idx);
        let frame = match &prev {
            None => full_frame(&idx, w, h),
            Some(p) => diff_frame(p, &idx, w, h),
        };
        enc.write_frame(&frame)?;
        last_rgb.clone_from(&rgb);
        prev = Some(idx);
    }
    drop(enc);
    let bytes = std::fs::metadata(path)?.len();
    Ok(AnimationInfo {
        frames: times.len(),
        delay_cs: DELAY_CS,
        bytes,
    })
}

/// The 6×6×6 colour cube (216 colours), then the transparent entry and
/// padding to 256.
fn palette() -> Vec<u8> {
    let mut p = Vec::with_capacity(256 * 3);
    for r in 0..6u8 {
        for g in 0..6u8 {
            for b in 0..6u8 {
                p.extend([r * 51, g * 51, b * 51]);
            }
        }
    }
    p.resize(256 * 3, 255);
    p
}

/// A channel's level in the cube: the nearest of 0, 51, ..., 255.
const LEVEL: [u8; 256] = levels();

const fn levels() -> [u8; 256] {
    let mut t = [0u8; 256];
    let mut c = 0;
    while c < 256 {
        t[c] = ((c as u16 * 5 + 127) / 255) as u8;
        c += 1;
    }
    t
}

fn quantise(px: &[u8]) -> u8 {
    LEVEL[usize::from(px[0])] * 36 + LEVEL[usize::from(px[1])] * 6 + LEVEL[usize::from(px[2])]
}

/// The palette index of every pixel of `rgb` (rows of `w` pixels) into
/// `idx`. A row equal to the last frame's (`last`: its pixels and indices)
/// takes the last frame's indices, since the gait moves in a small part of
/// the picture: the same indices as quantising it again, at a fraction of
/// the cost (which the unoptimised test build notices).
fn quantise_rows(rgb: &[u8], last: Option<(&[u8], &[u8])>, w: usize, idx: &mut [u8]) {
    for (y, out) in idx.chunks_exact_mut(w).enumerate() {
        let row = &rgb[y * w * 3..(y + 1) * w * 3];
        if let Some((last_rgb, last_idx)) = last {
            if row == &last_rgb[y * w * 3..(y + 1) * w * 3] {
                out.copy_from_slice(&last_idx[y * w..(y + 1) * w]);
                continue;
            }
        }
        for (x, o) in out.iter_mut().enumerate() {
            *o = quantise(&row[3 * x..3 * x + 3]);
        }
    }
}

fn full_frame(idx: &[u8], w: u32, h: u32) -> gif::Frame<'static> {
    gif::Frame {
        width: w as u16,
        height: h as u16,
        buffer: idx.to_vec().into(),
        delay: DELAY_CS,
        dispose: gif::DisposalMethod::Keep,
        transparent: Some(TRANSPARENT),
        ..gif::Frame::default()
    }
}

/// The smallest rectangle holding every pixel that changed since `prev`;
/// unchanged pixels inside it are transparent. A frame without change is one
/// transparent pixel (it still holds the delay).
fn diff_frame(prev: &[u8], idx: &[u8], w: u32, h: u32) -> gif::Frame<'static> {
    let (w, h) = (w as usize, h as usize);
    let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0usize, 0usize);
    for y in 0..h {
        let row = y * w..(y + 1) * w;
        let (a, b) = (&prev[row.clone()], &idx[row]);
        if a == b {
            continue;
        }
        let first = a.iter().zip(b).position(|(p, q)| p != q).unwrap_or(0);
        let last = w
            - 1
            - a.iter()
                .rev()
                .zip(b.iter().rev())
                .position(|(p, q)| p != q)
                .unwrap_or(0);
        x0 = x0.min(first);
        x1 = x1.max(last);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 || y0 > y1 {
        return gif::Frame {
            width: 1,
            height: 1,
            buffer: vec![TRANSPARENT].into(),
            delay: DELAY_CS,
            dispose: gif::DisposalMethod::Keep,
            transparent: Some(TRANSPARENT),
            ..gif::Frame::default()
        };
    }
    let mut buf = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
    for y in y0..=y1 {
        for x in x0..=x1 {
            let i = y * w + x;
            buf.push(if prev[i] == idx[i] {
                TRANSPARENT
            } else {
                idx[i]
            });
        }
    }
    gif::Frame {
        left: x0 as u16,
        top: y0 as u16,
        width: (x1 - x0 + 1) as u16,
        height: (y1 - y0 + 1) as u16,
        buffer: buf.into(),
        delay: DELAY_CS,
        dispose: gif::DisposalMethod::Keep,
        transparent: Some(TRANSPARENT),
        ..gif::Frame::default()
    }
}

/// What every frame shares: the axes' ranges, the sole size, the fall
/// height, the foot prints of the whole episode.
struct Scene<'a> {
    rows: &'a [TrajectoryRow],
    x: (f64, f64),
    zmax: f64,
    half_len: f64,
    half_w: f64,
    sole: f64,
    y_stable: f64,
    /// The first row whose torso is below `y_stable`, if any.
    fall: Option<usize>,
    /// Foot prints: (row index, leg, x, z).
    prints: Vec<(usize, usize, f64, f64)>,
}

const LEFT: RGBColor = RGBColor(204, 51, 51);
const RIGHT: RGBColor = RGBColor(51, 51, 204);
const PATH: RGBColor = RGBColor(0, 153, 0);
const GREY: RGBColor = RGBColor(153, 153, 153);

fn foot(r: &TrajectoryRow, leg: usize) -> [f64; 3] {
    if leg == 0 {
        r.left_foot
    } else {
        r.right_foot
    }
}

impl<'a> Scene<'a> {
    fn new(traj: &'a Trajectory, cfg: &BipedConfig) -> Self {
        let rows = &traj.rows[..];
        let model = &cfg.model;
        let pad = 0.08;
        let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
        for r in rows {
            for x in [r.torso[0], r.left_foot[0], r.right_foot[0]]
                .into_iter()
                .chain(r.anchors.iter().map(|a| a[0]))
                .filter(|x| x.is_finite())
            {
                xmin = xmin.min(x);
                xmax = xmax.max(x);
            }
        }
        if !(xmin.is_finite() && xmax.is_finite()) {
            (xmin, xmax) = (0.0, 0.0);
        }
        let zmax = rows
            .iter()
            .flat_map(|r| [r.torso[2], r.left_foot[2], r.right_foot[2]])
            .filter(|z| z.is_finite())
            .fold(0.25f64, |m, z| m.max(z.abs() + pad));
        let on_ground = model.sole_thickness / 2.0 + 0.003;
        let mut last = [f64::NEG_INFINITY; 2];
        let mut prints = Vec::new();
        for (i, r) in rows.iter().enumerate() {
            for (leg, l) in last.iter_mut().enumerate() {
                let f = foot(r, leg);
                if f[1] <= on_ground && r.time - *l >= 0.1 {
                    *l = r.time;
                    prints.push((i, leg, f[0], f[2]));
                }
            }
        }
        Scene {
            rows,
            x: (xmin - pad, xmax + pad),
            zmax,
            half_len: (model.foot_front + model.foot_back) / 2.0,
            half_w: (model.sole_inner + model.sole_outer) / 2.0,
            sole: model.sole_thickness,
            y_stable: cfg.sim.y_stable,
            fall: rows.iter().position(|r| r.torso[1] < cfg.sim.y_stable),
            prints,
        }
    }

    /// The header's second line at row `upto`, time `t`.
    fn status(&self, upto: usize, t: f64) -> String {
        let r = &self.rows[upto];
        let torso_x = r.torso[0] - self.rows[0].torso[0];
        let branch = match self.fall {
            Some(f) if f <= upto => format!(
                "eq. 27 (torso below y_stable = {} m at {:.2} s)",
                self.y_stable, self.rows[f].time
            ),
            _ if upto + 1 == self.rows.len() => {
                format!("eq. 28 (torso stayed above y_stable = {} m)", self.y_stable)
            }
            _ => format!("eq. 28 (torso above y_stable = {} m so far)", self.y_stable),
        };
        format!("t = {t:5.2} s    branch {branch}    torso_x = {torso_x:+.3} m")
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        upto: usize,
        t: f64,
        title: &str,
    ) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("drawing: {e:?}");
        root.fill(&WHITE).map_err(e)?;
        let (head, body) = root.split_vertically(56);
        head.draw(&Text::new(title.to_string(), (10, 6), ("sans-serif", 20)))
            .map_err(e)?;
        head.draw(&Text::new(
            self.status(upto, t),
            (10, 32),
            ("sans-serif", 16),
        ))
        .map_err(e)?;
        let (side, top) = body.split_vertically(270);
        self.side_view(&side, upto)?;
        self.top_view(&top, upto)?;
        Ok(())
    }

    /// The side view of frame `upto`: legs, soles, the torso path so far,
    /// the ground and y_stable.
    fn side_view<DB: DrawingBackend>(
        &self,
        side: &DrawingArea<DB, Shift>,
        upto: usize,
    ) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("drawing: {e:?}");
        let rows = &self.rows[..=upto];
        let now = &self.rows[upto];
        let (xmin, xmax) = self.x;
        let mut ch = ChartBuilder::on(side)
            .caption(
                "side view (x forward, y up): legs red left, blue right; soles; torso path; y_stable grey",
                ("sans-serif", 15),
            )
            .margin(6)
            .x_label_area_size(30)
            .y_label_area_size(46)
            .build_cartesian_2d(xmin..xmax, -0.02..0.35)
            .map_err(e)?;
        ch.configure_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .draw()
            .map_err(e)?;
        ch.draw_series(LineSeries::new(
            [(xmin, 0.0), (xmax, 0.0)],
            BLACK.stroke_width(2),
        ))
        .map_err(e)?;
        ch.draw_series(LineSeries::new(
            [(xmin, self.y_stable), (xmax, self.y_stable)],
            GREY.stroke_width(1),
        ))
        .map_err(e)?;
        ch.draw_series(LineSeries::new(
            rows.iter().map(|r| (r.torso[0], r.torso[1])),
            PATH.stroke_width(1),
        ))
        .map_err(e)?;
        for (leg, col) in [(0usize, LEFT), (1, RIGHT)] {
            let a = &now.anchors;
            let f = foot(now, leg);
            let pts = [now.torso, a[3 * leg], a[3 * leg + 1], a[3 * leg + 2], f];
            ch.draw_series(LineSeries::new(
                pts.iter().map(|p| (p[0], p[1])),
                col.stroke_width(3),
            ))
            .map_err(e)?;
            ch.draw_series(std::iter::once(Rectangle::new(
                [
                    (f[0] - self.half_len, f[1] - self.sole / 2.0),
                    (f[0] + self.half_len, f[1] + self.sole / 2.0),
                ],
                col.filled(),
            )))
            .map_err(e)?;
        }
        ch.draw_series(std::iter::once(Circle::new(
            (now.torso[0], now.torso[1]),
            5,
            BLACK.filled(),
        )))
        .map_err(e)?;
        Ok(())
    }

    /// The top view of frame `upto`: the foot prints so far, the feet, the
    /// torso path.
    fn top_view<DB: DrawingBackend>(
        &self,
        top: &DrawingArea<DB, Shift>,
        upto: usize,
    ) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("drawing: {e:?}");
        let rows = &self.rows[..=upto];
        let now = &self.rows[upto];
        let (xmin, xmax) = self.x;
        let z = self.zmax;
        let mut ch = ChartBuilder::on(top)
            .caption(
                "top view (x forward, z lateral): foot prints so far, feet, torso path",
                ("sans-serif", 15),
            )
            .margin(6)
            .x_label_area_size(30)
            .y_label_area_size(46)
            .build_cartesian_2d(xmin..xmax, -z..z)
            .map_err(e)?;
        ch.configure_mesh()
            .x_desc("x (m)")
            .y_desc("z (m)")
            .draw()
            .map_err(e)?;
        let rect = |x: f64, z: f64| {
            [
                (x - self.half_len, z - self.half_w),
                (x + self.half_len, z + self.half_w),
            ]
        };
        for &(_, leg, x, zp) in self.prints.iter().take_while(|p| p.0 <= upto) {
            let col = if leg == 0 { LEFT } else { RIGHT };
            ch.draw_series(std::iter::once(Rectangle::new(
                rect(x, zp),
                col.mix(0.4).stroke_width(1),
            )))
            .map_err(e)?;
        }
        ch.draw_series(LineSeries::new(
            rows.iter().map(|r| (r.torso[0], r.torso[2])),
            PATH.stroke_width(2),
        ))
        .map_err(e)?;
        for (leg, col) in [(0usize, LEFT), (1, RIGHT)] {
            let f = foot(now, leg);
            ch.draw_series(std::iter::once(Rectangle::new(
                rect(f[0], f[2]),
                col.stroke_width(2),
            )))
            .map_err(e)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_every_twentieth_second_and_the_end() {
        assert_eq!(frame_times(10.0).len(), 201);
        assert_eq!(frame_times(0.0), vec![0.0]);
        let t = frame_times(2.345);
        assert_eq!(t.len(), 48);
        assert_eq!(t[46], 2.3);
        assert_eq!(t[47], 2.345);
        // 3.0 is on the grid, up to rounding of the recorded time.
        assert_eq!(frame_times(3.0 - 1e-12).len(), 61);
    }

    #[test]
    fn the_cube_maps_pure_colours_exactly() {
        let p = palette();
        for px in [[255u8, 255, 255], [0, 0, 0], [204, 51, 51], [0, 153, 0]] {
            let i = quantise(&px) as usize;
            assert_eq!(&p[3 * i..3 * i + 3], &px[..]);
        }
        assert!(quantise(&[255, 255, 255]) < TRANSPARENT);
    }

    #[test]
    fn the_level_table_is_the_rounding_it_replaces() {
        for c in 0..=255u8 {
            assert_eq!(
                u16::from(LEVEL[usize::from(c)]),
                (u16::from(c) * 5 + 127) / 255
            );
        }
    }

    #[test]
    fn rows_taken_from_the_last_frame_are_those_quantising_gives() {
        let (w, h) = (5usize, 4usize);
        let fresh = |rgb: &[u8]| {
            let mut idx = vec![0u8; w * h];
            quantise_rows(rgb, None, w, &mut idx);
            idx
        };
        let a: Vec<u8> = (0..w * h * 3).map(|i| (i * 37 % 256) as u8).collect();
        let mut b = a.clone();
        b[3 * w + 4] ^= 0x80; // one channel of row 1 changes
        let (ia, ib) = (fresh(&a), fresh(&b));
        assert_ne!(ia, ib, "the change must reach an index for this test");
        let mut reused = vec![0u8; w * h];
        quantise_rows(&b, Some((&a, &ia)), w, &mut reused);
        assert_eq!(reused, ib);
    }

    #[test]
    fn a_diff_frame_holds_only_the_change() {
        let (w, h) = (4u32, 3u32);
        let a = vec![0u8; 12];
        let mut b = a.clone();
        b[5] = 7; // (1, 1)
        b[6] = 7; // (2, 1)
        let f = diff_frame(&a, &b, w, h);
        assert_eq!((f.left, f.top, f.width, f.height), (1, 1, 2, 1));
        assert_eq!(&f.buffer[..], &[7, 7]);
        let f = diff_frame(&a, &a, w, h);
        assert_eq!((f.width, f.height), (1, 1));
        assert_eq!(&f.buffer[..], &[TRANSPARENT]);
    }
}
