//! Writing a file so that a failure leaves nothing under its final name:
//! the bytes go to `<file>.tmp`, which is fsynced and renamed over the file
//! (atomic on POSIX); a write that fails (no space, an I/O error) removes
//! the temp file and returns a [`WriteError`] that names the file, says what
//! went wrong in words and what to do. `store::write_atomic` is this
//! module's [`atomic`]; [`figure`] does the same for a figure's `.svg` and
//! `.png`, which plotters writes itself.
//!
//! Under the feature `test-hooks`, the environment variable
//! `NEPSO_TEST_FAIL_WRITE=N` makes the N-th atomic write of the process and
//! every later one fail with ENOSPC, after half the bytes reached the temp
//! file (a disk that fills up): the test of `tests/experiment_write_faults.rs`.

use std::borrow::Cow;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// What to do after the cure, when the writer does not say otherwise.
const AGAIN: &str = "run the same command again";

/// A file that could not be written; nothing under its name changed.
#[derive(Debug, Clone)]
pub struct WriteError {
    path: PathBuf,
    errno: Option<i32>,
    what: String,
    advice: Cow<'static, str>,
}

impl WriteError {
    fn new(path: &Path, e: &io::Error) -> Self {
        let errno = e.raw_os_error();
        let what = match errno {
            Some(libc::ENOSPC) => "no space left on the device (os error 28)".to_string(),
            Some(libc::EDQUOT) => format!("the disk quota is exceeded (os error {})", libc::EDQUOT),
            Some(libc::EROFS) => "the file system is read-only (os error 30)".to_string(),
            Some(libc::EIO) => "an input/output error on the device (os error 5)".to_string(),
            _ => e.to_string(),
        };
        WriteError {
            path: path.to_path_buf(),
            errno,
            what,
            advice: Cow::Borrowed(AGAIN),
        }
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The OS error number, where there is one.
    pub fn os_error(&self) -> Option<i32> {
        self.errno
    }

    /// Whether the device is full (or the quota used up).
    pub fn out_of_space(&self) -> bool {
        matches!(self.errno, Some(libc::ENOSPC | libc::EDQUOT))
    }

    fn cure(&self) -> &'static str {
        match self.errno {
            Some(libc::ENOSPC) => "free space on that device",
            Some(libc::EDQUOT) => "free space, or have the quota raised",
            Some(libc::EROFS) => "make it writable, or write to another folder",
            Some(libc::EIO) => "check the device (`dmesg` says more)",
            Some(libc::EACCES | libc::EPERM) => "check the folder's permissions",
            _ => "remove the cause",
        }
    }
}

impl std::fmt::Display for WriteError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "cannot write {}: {}; {}, then {}",
            self.path.display(),
            self.what,
            self.cure(),
            self.advice
        )
    }
}

impl std::error::Error for WriteError {}

/// `e` with its [`WriteError`] (if one is in its chain) telling the user to
/// `advice` after the cure, instead of to run the same command again; the
/// contexts above the write error are dropped (it names the file).
pub(crate) fn advise(e: anyhow::Error, advice: &'static str) -> anyhow::Error {
    let found = e
        .chain()
        .find_map(|c| c.downcast_ref::<WriteError>())
        .cloned();
    match found {
        Some(mut w) => {
            w.advice = Cow::Borrowed(advice);
            w.into()
        }
        None => e,
    }
}

/// `<path>.tmp`, beside `path`.
fn temp_path(path: &Path) -> PathBuf {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    PathBuf::from(tmp)
}

/// Write `bytes` to `path` atomically: `path.tmp`, fsync, rename; on a
/// failure the temp file is removed and `path` is as it was.
pub(crate) fn atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let tmp = temp_path(path);
    let written = (|| -> io::Result<()> {
        let mut f = fs::File::create(&tmp)?;
        #[cfg(feature = "test-hooks")]
        if hooks::fail_now() {
            f.write_all(&bytes[..bytes.len() / 2])?;
            return Err(io::Error::from_raw_os_error(libc::ENOSPC));
        }
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        fs::rename(&tmp, path)
    })();
    written.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        WriteError::new(path, &e)
    })
}

/// Draw a figure (`<stem>.svg` and `<stem>.png`) atomically: `draw` writes
/// them at a temporary stem, and both are fsynced and renamed into place;
/// on a failure the temporary files are removed.
pub(crate) fn figure(
    stem: &Path,
    draw: impl FnOnce(&Path) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let tmp_stem = temp_path(stem);
    let (tmp_svg, tmp_png) = crate::plot::figure_files(&tmp_stem);
    let (svg, png) = crate::plot::figure_files(stem);
    let clean = || {
        let _ = fs::remove_file(&tmp_svg);
        let _ = fs::remove_file(&tmp_png);
    };
    if let Err(e) = draw(&tmp_stem) {
        // plotters keeps only the text of an I/O error: its "(os error N)".
        // The PNG is drawn after the SVG: a PNG begun is the one that failed.
        let text = format!("{e:#}");
        let failed = if tmp_png.exists() || text.contains(&*tmp_png.to_string_lossy()) {
            &png
        } else {
            &svg
        };
        clean();
        return Err(match os_error_in(&text) {
            Some(n) => WriteError::new(failed, &io::Error::from_raw_os_error(n)).into(),
            None => e,
        });
    }
    #[cfg(feature = "test-hooks")]
    if hooks::fail_now() {
        clean();
        return Err(WriteError::new(&svg, &io::Error::from_raw_os_error(libc::ENOSPC)).into());
    }
    for (tmp, dst) in [(&tmp_svg, &svg), (&tmp_png, &png)] {
        let moved = fs::File::open(tmp)
            .and_then(|f| f.sync_all())
            .and_then(|()| fs::rename(tmp, dst));
        if let Err(e) = moved {
            clean();
            return Err(WriteError::new(dst, &e).into());
        }
    }
    Ok(())
}

/// The `N` of the last "(os error N)" in `text`.
fn os_error_in(text: &str) -> Option<i32> {
    let at = text.rfind("(os error ")?;
    let rest = &text[at + "(os error ".len()..];
    rest[..rest.find(')')?].parse().ok()
}

#[cfg(feature = "test-hooks")]
mod hooks {
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// Atomic writes of this process so far.
    static WRITES: AtomicUsize = AtomicUsize::new(0);

    /// Whether this write is the N-th or later of `NEPSO_TEST_FAIL_WRITE=N`.
    pub(super) fn fail_now() -> bool {
        let Some(n) = std::env::var("NEPSO_TEST_FAIL_WRITE")
            .ok()
            .and_then(|v| v.parse::<usize>().ok())
        else {
            return false;
        };
        WRITES.fetch_add(1, Ordering::SeqCst) + 1 >= n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_words_name_the_file_and_the_cure() {
        let e = WriteError::new(
            Path::new("out/runs/m00-r0000.cbor"),
            &io::Error::from_raw_os_error(libc::ENOSPC),
        );
        assert!(e.out_of_space());
        assert_eq!(
            e.to_string(),
            "cannot write out/runs/m00-r0000.cbor: no space left on the device (os error 28); \
             free space on that device, then run the same command again"
        );
        let a = advise(
            anyhow::Error::new(e).context("reading `x`"),
            "do something else",
        );
        assert!(a.to_string().ends_with("then do something else"), "{a}");
        assert_eq!(
            os_error_in("x.png: No space left on device (os error 28)"),
            Some(28)
        );
        assert_eq!(os_error_in("drawing: FontUnavailable"), None);
    }

    #[test]
    fn a_figure_that_fails_names_the_file_and_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("convergence");
        let full = |n: usize| {
            move |base: &Path| -> anyhow::Result<()> {
                let (svg, png) = crate::plot::figure_files(base);
                fs::write(&svg, "<svg/>")?;
                if n == 0 {
                    anyhow::bail!("{}: No space left on device (os error 28)", svg.display());
                }
                fs::write(&png, "half a png")?;
                anyhow::bail!("drawing: No space left on device (os error 28)")
            }
        };
        for (n, ext) in [(0, "svg"), (1, "png")] {
            let e = figure(&stem, full(n)).unwrap_err();
            let w = e.downcast_ref::<WriteError>().expect("a WriteError");
            assert_eq!(
                w.path(),
                dir.path().join(format!("convergence.{ext}")),
                "{e}"
            );
            assert!(w.out_of_space());
            assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0, "nothing left");
        }
        figure(&stem, |base| {
            let (svg, png) = crate::plot::figure_files(base);
            fs::write(svg, "s")?;
            Ok(fs::write(png, "p")?)
        })
        .unwrap();
        assert_eq!(fs::read(stem.with_extension("png")).unwrap(), b"p");
        assert_eq!(
            fs::read_dir(dir.path()).unwrap().count(),
            2,
            "the two, no temp file"
        );
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f.csv");
        atomic(&p, b"old").unwrap();
        // A folder where the temp file should go makes the write fail.
        fs::create_dir(dir.path().join("f.csv.tmp")).unwrap();
        assert!(atomic(&p, b"new").is_err());
        assert_eq!(fs::read(&p).unwrap(), b"old");
        fs::remove_dir(dir.path().join("f.csv.tmp")).unwrap();
        // A missing folder: an error that names the file, nothing left.
        let q = dir.path().join("none/f.csv");
        let e = atomic(&q, b"x").unwrap_err();
        assert!(
            e.to_string()
                .starts_with(&format!("cannot write {}", q.display())),
            "{e}"
        );
        let left: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1, "only f.csv");
    }
}
