//! One writer per output folder: an advisory lock (`flock(2)`) on the file
//! `.lock` in the folder, held for as long as a command writes there.
//!
//! [`FolderLock::acquire`] is taken by [`run`](super::run) (so `nepso run`,
//! with or without `--resume`, the folder sweeps' readings and `nepso
//! reproduce`), by [`merge`](super::merge) on its target, by
//! `study::robust_columns`, `gaits::rebuild` and the sweeps on their own
//! folders. A second writer stops at once with a [`FolderBusy`] error that
//! names the folder, the holder's pid and its start time, and what to do.
//!
//! * **The lock file** holds the holder's pid, the time it took the lock and
//!   its command line, for that message and for a human; it is removed when
//!   the lock is released. A file that names a pid while its lock is free
//!   was left by a holder that died (a `flock` lock dies with its process):
//!   the lock is taken over, with a note on stderr that says so.
//! * **In one process** the lock is taken once per folder: a second
//!   [`FolderLock::acquire`] of a folder the same thread holds nests (a sweep
//!   holds its folder while its score step writes beside it); from another
//!   thread it is refused, as from another process. (`flock` belongs to an
//!   open file description: opening the lock file twice in one process
//!   would make the process conflict with itself, so a process-wide table
//!   keeps the one open file per folder.) The sweep's worker threads each
//!   hold a different reading's folder.
//! * **Slurm** array tasks with distinct `--out` folders hold distinct locks.
//!   On a file system without `flock` (some network mounts) the lock is
//!   skipped with a warning, and the folder is unguarded as before.

use anyhow::{Context, Result};
use std::collections::BTreeMap;
use std::fs::{self, File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::os::fd::AsRawFd;
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::thread::ThreadId;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

/// The lock file's name in a folder.
pub const LOCK_FILE: &str = ".lock";

/// Who holds (or held) a folder's lock, as its lock file says.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Holder {
    /// Its process id.
    pub pid: u32,
    /// When it took the lock (seconds since 1970, UTC).
    pub started: u64,
}

impl Holder {
    fn me() -> Holder {
        let started = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        Holder {
            pid: std::process::id(),
            started,
        }
    }

    /// The lock file's text: `pid N`, `started S (date)`, `command ...`.
    fn to_text(&self) -> String {
        let command: Vec<String> = std::env::args().collect();
        format!(
            "pid {}\nstarted {} ({})\ncommand {}\n",
            self.pid,
            self.started,
            utc(self.started),
            command.join(" ")
        )
    }

    /// Read a lock file's text back; `None` when it names no pid.
    fn parse(text: &str) -> Option<Holder> {
        let field = |key: &str| {
            text.lines()
                .find_map(|l| l.strip_prefix(key))
                .and_then(|rest| rest.split_whitespace().next())
        };
        Some(Holder {
            pid: field("pid ")?.parse().ok()?,
            started: field("started ").and_then(|s| s.parse().ok()).unwrap_or(0),
        })
    }

    /// When it took the lock, as `YYYY-MM-DD HH:MM:SS UTC`.
    pub fn started_at(&self) -> String {
        utc(self.started)
    }
}

/// A second writer on a folder: who holds it, and what to do.
#[derive(Debug, Clone)]
pub struct FolderBusy {
    /// The folder, as the caller named it.
    pub folder: PathBuf,
    /// The holder its lock file names (`None`: it names none yet).
    pub holder: Option<Holder>,
    /// The holder is another thread of this process.
    pub same_process: bool,
}

impl std::fmt::Display for FolderBusy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let folder = self.folder.display();
        if self.same_process {
            let since = self.holder.as_ref().map(Holder::started_at);
            return write!(
                f,
                "this process (pid {}) is already writing {folder} from another thread (since {}); \
                 one writer per folder: give this call another folder, or wait for the other to end",
                std::process::id(),
                since.as_deref().unwrap_or("now")
            );
        }
        match &self.holder {
            Some(h) => write!(
                f,
                "another nepso (pid {}, started at {}) is writing {folder}; ",
                h.pid,
                h.started_at()
            )?,
            None => write!(
                f,
                "another nepso is writing {folder} (its {LOCK_FILE} names no holder yet); "
            )?,
        }
        write!(
            f,
            "wait for it, or stop it, then run the same command again \
             (under Slurm, give each array task its own --out)"
        )
    }
}

impl std::error::Error for FolderBusy {}

/// A folder's lock, held until it is dropped.
#[derive(Debug)]
#[must_use = "the folder is unlocked when this is dropped"]
pub struct FolderLock {
    /// The folder's canonical path (the table's key); `None` when the file
    /// system has no `flock` and nothing is held.
    key: Option<PathBuf>,
}

/// A folder this process holds: its open lock file, the holding thread and
/// how many [`FolderLock`]s of that thread are alive.
struct Held {
    file: File,
    path: PathBuf,
    thread: ThreadId,
    holder: Holder,
    count: usize,
}

static HELD: Mutex<BTreeMap<PathBuf, Held>> = Mutex::new(BTreeMap::new());

fn held() -> std::sync::MutexGuard<'static, BTreeMap<PathBuf, Held>> {
    HELD.lock().unwrap_or_else(|p| p.into_inner())
}

impl FolderLock {
    /// Lock `dir` (created if missing) for writing; refused with a
    /// [`FolderBusy`] error when another process, or another thread of this
    /// one, holds it. Nests within one thread.
    pub fn acquire(dir: &Path) -> Result<FolderLock> {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let key = dir
            .canonicalize()
            .with_context(|| format!("resolving {}", dir.display()))?;
        let mut table = held();
        if let Some(h) = table.get_mut(&key) {
            if h.thread == std::thread::current().id() {
                h.count += 1;
                return Ok(FolderLock { key: Some(key) });
            }
            return Err(FolderBusy {
                folder: dir.to_path_buf(),
                holder: Some(h.holder.clone()),
                same_process: true,
            }
            .into());
        }
        let path = key.join(LOCK_FILE);
        let Some((mut file, before)) = take(&path, dir)? else {
            return Ok(FolderLock { key: None });
        };
        if let Some(old) = before.filter(|h| h.pid != std::process::id()) {
            eprintln!(
                "note: took over the lock of pid {}, which is no longer running \
                 (it started writing {} at {} and left {} behind)",
                old.pid,
                dir.display(),
                old.started_at(),
                LOCK_FILE
            );
        }
        let holder = Holder::me();
        // What the lock file says is for the message of a second writer; a
        // full disk must not stop a run here (its first real write says so).
        let _ = file
            .set_len(0)
            .and_then(|()| file.seek(SeekFrom::Start(0)))
            .and_then(|_| file.write_all(holder.to_text().as_bytes()));
        table.insert(
            key.clone(),
            Held {
                file,
                path,
                thread: std::thread::current().id(),
                holder,
                count: 1,
            },
        );
        Ok(FolderLock { key: Some(key) })
    }
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        let Some(key) = &self.key else { return };
        let mut table = held();
        let Some(h) = table.get_mut(key) else { return };
        h.count -= 1;
        if h.count > 0 {
            return;
        }
        let h = table.remove(key).expect("the entry was just found");
        // Remove the file while still holding the lock, and only if it is
        // still ours: a writer that opened it meanwhile finds it unlinked
        // after its flock and opens the path anew (see `take`).
        if same_file(&h.file, &h.path) {
            let _ = fs::remove_file(&h.path);
        }
        drop(h.file); // closing it releases the lock
    }
}

/// Whether `path` names the open `file` (same device and inode).
fn same_file(file: &File, path: &Path) -> bool {
    match (file.metadata(), fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

/// Open and `flock` the lock file at `path`: the open file and the holder
/// its earlier text names (a holder that died without releasing it), or
/// `None` on a file system without `flock`.
fn take(path: &Path, dir: &Path) -> Result<Option<(File, Option<Holder>)>> {
    loop {
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .with_context(|| format!("opening the lock file {}", path.display()))?;
        // SAFETY: `file` owns an open descriptor for the whole call; flock
        // reads no memory of ours.
        let rc = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
        if rc != 0 {
            let e = std::io::Error::last_os_error();
            match e.raw_os_error() {
                Some(libc::EWOULDBLOCK) => return Err(busy(&mut file, dir).into()),
                Some(libc::EINTR) => continue,
                Some(libc::ENOLCK | libc::EOPNOTSUPP | libc::ENOSYS) => {
                    eprintln!(
                        "warning: cannot lock {} ({e}); going on without the one-writer check",
                        path.display()
                    );
                    return Ok(None);
                }
                _ => {
                    return Err(e).with_context(|| format!("locking {}", path.display()));
                }
            }
        }
        // A holder that released it meanwhile removed the file we opened:
        // lock the path's current file instead.
        if !same_file(&file, path) {
            continue;
        }
        let mut text = String::new();
        let _ = file.read_to_string(&mut text);
        return Ok(Some((file, Holder::parse(&text))));
    }
}

/// The error for a lock another process holds, with the holder its file
/// names (read again for a moment if the holder has not written it yet).
fn busy(file: &mut File, dir: &Path) -> FolderBusy {
    let mut holder = None;
    for _ in 0..20 {
        let mut text = String::new();
        if file.seek(SeekFrom::Start(0)).is_ok() && file.read_to_string(&mut text).is_ok() {
            holder = Holder::parse(&text);
        }
        if holder.is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    FolderBusy {
        folder: dir.to_path_buf(),
        holder,
        same_process: false,
    }
}

/// Seconds since 1970 as `YYYY-MM-DD HH:MM:SS UTC` (the proleptic
/// Gregorian calendar, days to dates by Hinnant's `civil_from_days`).
fn utc(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let s = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02} UTC",
        s / 3600,
        s / 60 % 60,
        s % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_are_utc() {
        assert_eq!(utc(0), "1970-01-01 00:00:00 UTC");
        assert_eq!(utc(951_782_400), "2000-02-29 00:00:00 UTC");
        assert_eq!(utc(1_700_000_000), "2023-11-14 22:13:20 UTC");
    }

    #[test]
    fn a_lock_file_reads_back() {
        let h = Holder {
            pid: 42,
            started: 1_700_000_000,
        };
        assert_eq!(Holder::parse(&h.to_text()), Some(h));
        assert_eq!(Holder::parse(""), None);
        assert_eq!(Holder::parse("garbage\n"), None);
    }

    #[test]
    fn one_thread_nests_another_is_refused_and_release_removes_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let a = FolderLock::acquire(&out).unwrap();
        let text = fs::read_to_string(out.join(LOCK_FILE)).unwrap();
        assert!(
            text.starts_with(&format!("pid {}\n", std::process::id())),
            "{text}"
        );
        let nested = FolderLock::acquire(&out.join(".")).unwrap();
        let e = std::thread::scope(|s| {
            s.spawn(|| FolderLock::acquire(&out).unwrap_err())
                .join()
                .unwrap()
        });
        let busy = e.downcast_ref::<FolderBusy>().expect("a FolderBusy error");
        assert!(busy.same_process);
        assert!(e.to_string().contains("another thread"), "{e}");
        drop(nested);
        assert!(out.join(LOCK_FILE).exists(), "the outer lock still holds");
        drop(a);
        assert!(!out.join(LOCK_FILE).exists(), "released: the file is gone");
        std::thread::scope(|s| {
            s.spawn(|| drop(FolderLock::acquire(&out).unwrap()));
        });
    }

    #[test]
    fn a_dead_holders_lock_is_taken_over() {
        let dir = tempfile::tempdir().unwrap();
        fs::write(
            dir.path().join(LOCK_FILE),
            "pid 4194999\nstarted 1700000000 (2023-11-14 22:13:20 UTC)\n",
        )
        .unwrap();
        let l = FolderLock::acquire(dir.path()).unwrap();
        let text = fs::read_to_string(dir.path().join(LOCK_FILE)).unwrap();
        assert!(text.starts_with(&format!("pid {}\n", std::process::id())));
        drop(l);
    }
}
