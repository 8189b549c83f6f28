//! Animated gaits: `nepso render --animate` on a committed 10 s gait
//! (rebuilt by `nepso gaits` from results/fig17-cpg-search) and
//! `nepso evaluate --picture --animate` on a parameter file write GIFs that
//! decode, with one frame per 1/20 s of the episode (201 for 10 s), a delay
//! of 5/100 s each (real time), under 3 MB, whose first and last frames
//! differ.
//!
//! `NEPSO_GIF_FRAMES=DIR cargo test --test all biped_animate` also writes the
//! first, middle and last frame of each GIF as PNG into DIR, to look at.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use crate::support::bin::ok;
use nepso::plot::animate::{frame_times, DELAY_CS};
use std::path::{Path, PathBuf};

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// Decode a GIF into its composed RGB frames and their delays.
fn decode(path: &Path) -> (Vec<Vec<u8>>, Vec<u16>, (usize, usize)) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::Indexed);
    let mut d = opts
        .read_info(std::fs::File::open(path).unwrap())
        .expect("a GIF header");
    let (w, h) = (d.width() as usize, d.height() as usize);
    let global = d.global_palette().expect("a global palette").to_vec();
    let mut canvas = vec![255u8; w * h * 3];
    let (mut frames, mut delays) = (Vec::new(), Vec::new());
    while let Some(f) = d.read_next_frame().expect("a frame decodes") {
        let pal = f.palette.as_ref().unwrap_or(&global);
        for y in 0..f.height as usize {
            for x in 0..f.width as usize {
                let i = f.buffer[y * f.width as usize + x];
                if Some(i) == f.transparent {
                    continue;
                }
                let (cx, cy) = (f.left as usize + x, f.top as usize + y);
                assert!(cx < w && cy < h, "frame outside the canvas");
                let c = 3 * (cy * w + cx);
                canvas[c..c + 3].copy_from_slice(&pal[3 * i as usize..3 * i as usize + 3]);
            }
        }
        frames.push(canvas.clone());
        delays.push(f.delay);
    }
    (frames, delays, (w, h))
}

fn dump(name: &str, frames: &[Vec<u8>], (w, h): (usize, usize)) {
    let Some(dir) = std::env::var_os("NEPSO_GIF_FRAMES") else {
        return;
    };
    let dir = PathBuf::from(dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (tag, k) in [
        ("first", 0),
        ("middle", frames.len() / 2),
        ("last", frames.len() - 1),
    ] {
        let f = std::fs::File::create(dir.join(format!("{name}-{tag}.png"))).unwrap();
        let mut e = png::Encoder::new(f, w as u32, h as u32);
        e.set_color(png::ColorType::Rgb);
        e.write_header()
            .unwrap()
            .write_image_data(&frames[k])
            .unwrap();
    }
}

fn check(gif: &Path, t_end: f64, name: &str) {
    let bytes = std::fs::metadata(gif).unwrap().len();
    assert!(bytes < 3_000_000, "{} is {bytes} bytes", gif.display());
    let (frames, delays, size) = decode(gif);
    assert_eq!(frames.len(), frame_times(t_end).len(), "{}", gif.display());
    assert!(delays.iter().all(|&d| d == DELAY_CS), "delays {delays:?}");
    assert_eq!(DELAY_CS, 5, "20 frames per second, real time");
    assert_ne!(frames[0], frames[frames.len() - 1], "first and last frame");
    // The robot moves: most consecutive frames differ.
    let moving = frames.windows(2).filter(|p| p[0] != p[1]).count();
    assert!(
        moving * 10 >= frames.len() * 9,
        "{moving} of {} frames changed",
        frames.len()
    );
    dump(name, &frames, size);
}

#[test]
fn render_animates_a_committed_ten_second_gait() {
    // The trajectory is not committed: `nepso gaits` writes it from the
    // committed best vectors, into a copy of the folder.
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    std::fs::create_dir(&run).unwrap();
    for f in ["scenario.toml", "best-params.csv"] {
        std::fs::copy(repo("results/fig17-cpg-search").join(f), run.join(f)).unwrap();
    }
    ok(&["gaits", run.to_str().unwrap()]);
    let csv = tmp.path().join("nepso-trajectory.csv");
    std::fs::copy(run.join("gaits/nepso-trajectory.csv"), &csv).unwrap();
    let out = ok(&["render", csv.to_str().unwrap(), "--animate"]);
    assert!(out.contains("201 frames"), "{out}");
    // Beside the stills, with the same base name.
    for ext in ["svg", "png", "gif"] {
        assert!(
            tmp.path().join(format!("nepso-gait.{ext}")).is_file(),
            "{ext}"
        );
    }
    check(&tmp.path().join("nepso-gait.gif"), 10.0, "render");
}

#[test]
fn evaluate_animates_beside_its_picture_and_render_takes_folders() {
    let tmp = tempfile::tempdir().unwrap();
    let pic = tmp.path().join("walker");
    let traj = tmp.path().join("sub/walker-trajectory.csv");
    std::fs::create_dir_all(traj.parent().unwrap()).unwrap();
    let out = ok(&[
        "evaluate",
        repo("scenarios/gaits/walker-quick-es-seed4.toml")
            .to_str()
            .unwrap(),
        "--trajectory",
        traj.to_str().unwrap(),
        "--picture",
        pic.to_str().unwrap(),
        "--animate",
    ]);
    assert!(out.contains("animation"), "{out}");
    check(&tmp.path().join("walker.gif"), 10.0, "evaluate");
    // A folder: every *-trajectory.csv below it, GIF only.
    let out = ok(&[
        "render",
        tmp.path().to_str().unwrap(),
        "--animate",
        "--no-still",
    ]);
    assert!(out.contains("walker-gait.gif"), "{out}");
    assert!(tmp.path().join("sub/walker-gait.gif").is_file());
    assert!(!tmp.path().join("sub/walker-gait.png").exists());
}
