//! The fork/pipe/waitpid machinery behind [`super::isolated`].

use super::{panic_text, SandboxError};
use serde::{de::DeserializeOwned, Serialize};
use std::os::raw::c_int;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, Once};
use std::time::{Duration, Instant};

/// Pipe ends currently open in this process for sandbox calls. A child
/// closes the ones that belong to other calls (forked concurrently from
/// other threads), so that each parent sees end-of-file as soon as its own
/// child is gone.
static OPEN_FDS: Mutex<Vec<c_int>> = Mutex::new(Vec::new());

thread_local! {
    /// Set in a sandbox child (on its only thread).
    static IN_CHILD: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    /// The child's last panic message (set by the panic hook).
    static CHILD_PANIC: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
}

static HOOK: Once = Once::new();

/// Install (once, in the parent, before the first fork) a panic hook that
/// in a sandbox child records the message with its location instead of
/// printing it, and defers to the previous hook everywhere else. Printing
/// in the child would take stderr's lock, which a parent thread may have
/// held at the fork; and calling `set_hook` in the child itself could
/// deadlock on the hook lock for the same reason.
fn install_panic_hook() {
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if IN_CHILD.try_with(|c| c.get()).unwrap_or(false) {
                let _ = CHILD_PANIC.try_with(|p| *p.borrow_mut() = Some(info.to_string()));
            } else {
                previous(info);
            }
        }));
    });
}

/// Largest time a child may run before it is killed, in ms (0: no limit).
static TIMEOUT_MS: AtomicU64 = AtomicU64::new(DEFAULT_TIMEOUT_MS);

/// The default child time limit: 10 minutes, far beyond any episode, to
/// turn a hung child (e.g. a lock held by a parent thread at the fork)
/// into an error instead of a hung search.
pub const DEFAULT_TIMEOUT_MS: u64 = 600_000;

/// Set the time limit of each isolated call (`None`: no limit).
pub fn set_timeout(limit: Option<Duration>) {
    let ms = limit.map_or(0, |d| d.as_millis().clamp(1, u64::MAX as u128) as u64);
    TIMEOUT_MS.store(ms, Ordering::SeqCst);
}

/// Tags of the result stream.
const TAG_VALUE: u8 = b'V';
const TAG_PANIC: u8 = b'P';

struct Pipe {
    read: c_int,
    write: c_int,
}

fn pipe() -> Result<Pipe, SandboxError> {
    let mut fds = [0 as c_int; 2];
    // SAFETY: `fds` has room for the two descriptors pipe2 writes.
    if unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) } != 0 {
        return Err(SandboxError::Spawn(format!(
            "pipe: {}",
            std::io::Error::last_os_error()
        )));
    }
    Ok(Pipe {
        read: fds[0],
        write: fds[1],
    })
}

fn close(fd: c_int) {
    // SAFETY: closing a descriptor this module opened and still owns.
    unsafe { libc::close(fd) };
}

fn unregister_and_close(fds: &[c_int]) {
    let mut open = OPEN_FDS.lock().unwrap_or_else(|e| e.into_inner());
    open.retain(|fd| !fds.contains(fd));
    for &fd in fds {
        close(fd);
    }
}

pub(super) fn run_forked<T, F>(f: F) -> Result<T, SandboxError>
where
    T: Serialize + DeserializeOwned,
    F: FnOnce() -> T,
{
    // Make sure ODE is initialised in the parent, so children do not each
    // redo it (and the handlers are in place before any fork).
    crate::ode::init();
    install_panic_hook();
    let mut open = OPEN_FDS.lock().unwrap_or_else(|e| e.into_inner());
    let result = pipe()?;
    let text = match pipe() {
        Ok(p) => p,
        Err(e) => {
            close(result.read);
            close(result.write);
            return Err(e);
        }
    };
    let others: Vec<c_int> = open.clone();
    open.extend([result.read, result.write, text.read, text.write]);
    // SAFETY: getpid has no preconditions.
    let parent = unsafe { libc::getpid() };
    // SAFETY: fork is called with OPEN_FDS held by this thread, so no other
    // thread holds it at the fork; the child below touches only its own
    // allocations, ODE and raw syscalls, and leaves with _exit.
    let pid = unsafe { libc::fork() };
    if pid < 0 {
        let err = std::io::Error::last_os_error();
        drop(open);
        unregister_and_close(&[result.read, result.write, text.read, text.write]);
        return Err(SandboxError::Spawn(format!("fork: {err}")));
    }
    if pid == 0 {
        // Child. The guard's mutex copy is locked by "us"; never touch it.
        std::mem::forget(open);
        child_main(f, parent, &others, &result, &text);
    }
    // Parent: keep only the read ends (closed and unregistered under the
    // lock, so no concurrent fork sees a stale number).
    open.retain(|fd| *fd != result.write && *fd != text.write);
    close(result.write);
    close(text.write);
    drop(open);
    let bytes = read_until_eof_or_deadline(result.read, pid);
    let status = wait(pid);
    let fatal = read_to_end(text.read);
    unregister_and_close(&[result.read, text.read]);
    let status = status?;
    let bytes = match bytes {
        Ok(b) => b,
        Err(ReadError::TimedOut(ms)) => {
            return Err(SandboxError::Crashed(format!(
                "timed out after {ms} ms and was killed"
            )))
        }
        Err(ReadError::Io(e)) => return Err(io_err(e)),
    };
    decode(&bytes, status, &fatal.unwrap_or_default())
}

fn io_err(e: std::io::Error) -> SandboxError {
    SandboxError::Protocol(format!("reading the child's result: {e}"))
}

/// The child's whole life: never returns.
fn child_main<T, F>(f: F, parent: libc::pid_t, others: &[c_int], result: &Pipe, text: &Pipe) -> !
where
    T: Serialize,
    F: FnOnce() -> T,
{
    // SAFETY: plain syscalls on descriptors inherited from the parent.
    unsafe {
        libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL as libc::c_ulong);
        if libc::getppid() != parent {
            // The parent died between fork and prctl.
            libc::_exit(111);
        }
        for &fd in others {
            libc::close(fd);
        }
        libc::close(result.read);
        libc::close(text.read);
    }
    crate::ode::after_fork_in_child();
    crate::ode::set_fatal_text_fd(text.write);
    IN_CHILD.with(|c| c.set(true));
    let out = match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(v) => {
            let mut buf = vec![TAG_VALUE];
            match serde_json::to_writer(&mut buf, &v) {
                Ok(()) => buf,
                Err(e) => {
                    let mut b = vec![TAG_PANIC];
                    b.extend_from_slice(format!("serialising the result failed: {e}").as_bytes());
                    b
                }
            }
        }
        Err(p) => {
            let text = CHILD_PANIC
                .try_with(|c| c.borrow_mut().take())
                .ok()
                .flatten()
                .unwrap_or_else(|| panic_text(p.as_ref()));
            let mut b = vec![TAG_PANIC];
            b.extend_from_slice(text.as_bytes());
            b
        }
    };
    write_all(result.write, &out);
    // SAFETY: _exit ends the child without running the parent's
    // destructors or atexit handlers (which belong to the parent).
    unsafe { libc::_exit(0) }
}

fn write_all(fd: c_int, mut bytes: &[u8]) {
    while !bytes.is_empty() {
        // SAFETY: `bytes` is a valid buffer of the given length.
        let n = unsafe { libc::write(fd, bytes.as_ptr().cast(), bytes.len()) };
        if n > 0 {
            bytes = &bytes[n as usize..];
        } else if n < 0 && std::io::Error::last_os_error().raw_os_error() == Some(libc::EINTR) {
            continue;
        } else {
            return;
        }
    }
}

enum ReadError {
    TimedOut(u64),
    Io(std::io::Error),
}

/// Read the child's result to EOF; past the time limit, kill the child.
fn read_until_eof_or_deadline(fd: c_int, pid: libc::pid_t) -> Result<Vec<u8>, ReadError> {
    let limit = TIMEOUT_MS.load(Ordering::SeqCst);
    if limit == 0 {
        return read_to_end(fd).map_err(ReadError::Io);
    }
    let start = Instant::now();
    let mut out = Vec::new();
    let mut buf = [0u8; 8192];
    loop {
        let left = limit.saturating_sub(start.elapsed().as_millis() as u64);
        if left == 0 {
            // SAFETY: `pid` is our child, not yet reaped (so the pid cannot
            // have been reused).
            unsafe { libc::kill(pid, libc::SIGKILL) };
            return Err(ReadError::TimedOut(limit));
        }
        let mut pfd = libc::pollfd {
            fd,
            events: libc::POLLIN,
            revents: 0,
        };
        // SAFETY: one valid pollfd.
        let r = unsafe { libc::poll(&mut pfd, 1, left.min(i32::MAX as u64) as c_int) };
        if r < 0 {
            let e = std::io::Error::last_os_error();
            if e.raw_os_error() == Some(libc::EINTR) {
                continue;
            }
            return Err(ReadError::Io(e));
        }
        if r == 0 {
            continue;
        }
        // SAFETY: `buf` is writable for its length.
        let n = unsafe { libc::read(fd, buf.as_mut_ptr().cast(), buf.len()) };
        if n > 0 {
            out.extend_from_slice(&buf[..n as usize]);
        } else if n == 0 {
            return Ok(out);
        } else {
            let e = std::io::Error::last_os_error();
            if e.raw_os_error() != Some(libc::EINTR) {
                return Err(ReadError::Io(e));
            }
        }
    }
}

fn read_to_end(fd: c_int) -> std::io::Result<Vec<u8>> {
    let mut out = Vec::new();
    let mut buf = [0u8; 8192];
    loop {
        // SAFETY: `buf` is writable for its length.
        let n = unsafe { libc::read(fd, buf.as_mut_ptr().cast(), buf.len()) };
        if n > 0 {
            out.extend_from_slice(&buf[..n as usize]);
        } else if n == 0 {
            return Ok(out);
        } else {
            let e = std::io::Error::last_os_error();
            if e.raw_os_error() != Some(libc::EINTR) {
                return Err(e);
            }
        }
    }
}

/// How the child ended.
#[derive(Debug, Clone, Copy)]
enum Exit {
    Code(c_int),
    Signal(c_int),
}

fn wait(pid: libc::pid_t) -> Result<Exit, SandboxError> {
    let mut status: c_int = 0;
    loop {
        // SAFETY: `pid` is our child; `status` is writable.
        let r = unsafe { libc::waitpid(pid, &mut status, 0) };
        if r == pid {
            break;
        }
        let e = std::io::Error::last_os_error();
        if e.raw_os_error() != Some(libc::EINTR) {
            return Err(SandboxError::Protocol(format!("waitpid: {e}")));
        }
    }
    if libc::WIFSIGNALED(status) {
        Ok(Exit::Signal(libc::WTERMSIG(status)))
    } else {
        Ok(Exit::Code(libc::WEXITSTATUS(status)))
    }
}

fn signal_name(sig: c_int) -> &'static str {
    match sig {
        libc::SIGABRT => "SIGABRT",
        libc::SIGSEGV => "SIGSEGV",
        libc::SIGFPE => "SIGFPE",
        libc::SIGBUS => "SIGBUS",
        libc::SIGILL => "SIGILL",
        libc::SIGKILL => "SIGKILL",
        libc::SIGTERM => "SIGTERM",
        libc::SIGINT => "SIGINT",
        libc::SIGPIPE => "SIGPIPE",
        _ => "signal",
    }
}

fn decode<T: DeserializeOwned>(bytes: &[u8], exit: Exit, fatal: &[u8]) -> Result<T, SandboxError> {
    let fatal = String::from_utf8_lossy(fatal).trim().to_string();
    let with_text = |s: String| {
        if fatal.is_empty() {
            s
        } else {
            format!("{s}; ODE said: {fatal}")
        }
    };
    match exit {
        Exit::Signal(sig) => Err(SandboxError::Crashed(with_text(format!(
            "killed by {} ({sig})",
            signal_name(sig)
        )))),
        Exit::Code(c) if c != 0 => Err(SandboxError::Crashed(with_text(format!(
            "exited with status {c}"
        )))),
        Exit::Code(_) => match bytes.split_first() {
            Some((&TAG_VALUE, json)) => serde_json::from_slice(json).map_err(|e| {
                SandboxError::Protocol(format!(
                    "decoding the result failed ({e}); note that JSON cannot carry NaN or \
                     infinite floats"
                ))
            }),
            Some((&TAG_PANIC, msg)) => Err(SandboxError::Panicked(
                String::from_utf8_lossy(msg).into_owned(),
            )),
            _ => Err(SandboxError::Crashed(with_text(
                "exited without sending a result".to_string(),
            ))),
        },
    }
}
