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

/// A forked child and the parent's ends of its two pipes.
struct Spawned {
    pid: libc::pid_t,
    /// The child's results.
    result: c_int,
    /// ODE's fatal text, written by the child just before ODE aborts.
    text: c_int,
}

/// Fork a sandbox child that runs `body` with the write end of its result
/// pipe and then leaves with `_exit(0)`.
fn spawn<B: FnOnce(c_int)>(body: B) -> Result<Spawned, SandboxError> {
    spawn_with_commands(false, |result, _| body(result)).map(|(s, _)| s)
}

/// The command channel of a persistent worker: a Unix socket pair (the
/// child reads commands from `read`, the parent writes to `write`).
fn command_socket() -> Result<Pipe, SandboxError> {
    let mut fds = [0 as c_int; 2];
    // SAFETY: `fds` has room for the two descriptors socketpair writes.
    let r = unsafe {
        libc::socketpair(
            libc::AF_UNIX,
            libc::SOCK_STREAM | libc::SOCK_CLOEXEC,
            0,
            fds.as_mut_ptr(),
        )
    };
    if r != 0 {
        let e = std::io::Error::last_os_error();
        return Err(SandboxError::Spawn(format!("socketpair: {e}")));
    }
    Ok(Pipe {
        read: fds[1],
        write: fds[0],
    })
}

/// [`spawn`], with a command channel when `commands` is set: a Unix
/// socket pair whose child end `body` gets as its second argument (-1
/// without one) and whose parent end is returned. A socket rather than a
/// pipe so that the parent can write with `MSG_NOSIGNAL`: a dead worker
/// must be an error to handle, not a SIGPIPE that ends the process.
fn spawn_with_commands<B: FnOnce(c_int, c_int)>(
    commands: bool,
    body: B,
) -> Result<(Spawned, c_int), SandboxError> {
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
    let cmd = if commands {
        match command_socket() {
            Ok(c) => Some(c),
            Err(e) => {
                for fd in [result.read, result.write, text.read, text.write] {
                    close(fd);
                }
                return Err(e);
            }
        }
    } else {
        None
    };
    let others: Vec<c_int> = open.clone();
    open.extend([result.read, result.write, text.read, text.write]);
    if let Some(c) = &cmd {
        open.extend([c.read, c.write]);
    }
    let all_fds = |open: &mut Vec<c_int>| {
        let mut v = vec![result.read, result.write, text.read, text.write];
        if let Some(c) = &cmd {
            v.extend([c.read, c.write]);
        }
        open.retain(|fd| !v.contains(fd));
        v
    };
    // SAFETY: getpid has no preconditions.
    let parent = unsafe { libc::getpid() };
    // SAFETY: fork is called with OPEN_FDS held by this thread, so no other
    // thread holds it at the fork; the child below touches only its own
    // allocations, ODE and raw syscalls, and leaves with _exit.
    let pid = unsafe { libc::fork() };
    if pid < 0 {
        let err = std::io::Error::last_os_error();
        for fd in all_fds(&mut open) {
            close(fd);
        }
        drop(open);
        return Err(SandboxError::Spawn(format!("fork: {err}")));
    }
    if pid == 0 {
        // Child. The guard's mutex copy is locked by "us"; never touch it.
        std::mem::forget(open);
        child_setup(parent, &others, &result, &text);
        let cmd_fd = match &cmd {
            Some(c) => {
                close(c.write);
                c.read
            }
            None => -1,
        };
        body(result.write, cmd_fd);
        // SAFETY: _exit ends the child without running the parent's
        // destructors or atexit handlers (which belong to the parent).
        unsafe { libc::_exit(0) }
    }
    // Parent: keep only the read ends (closed and unregistered under the
    // lock, so no concurrent fork sees a stale number).
    open.retain(|fd| *fd != result.write && *fd != text.write);
    close(result.write);
    close(text.write);
    let cmd_fd = match &cmd {
        Some(c) => {
            open.retain(|fd| *fd != c.read);
            close(c.read);
            c.write
        }
        None => -1,
    };
    drop(open);
    Ok((
        Spawned {
            pid,
            result: result.read,
            text: text.read,
        },
        cmd_fd,
    ))
}

/// The start of every child's life: die with the parent thread, close the
/// pipes of other calls and the read ends of its own, make the wrapper's
/// state usable after the fork, and route ODE's fatal text to the parent.
fn child_setup(parent: libc::pid_t, others: &[c_int], result: &Pipe, text: &Pipe) {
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
}

pub(super) fn run_forked<T, F>(f: F) -> Result<T, SandboxError>
where
    T: Serialize + DeserializeOwned,
    F: FnOnce() -> T,
{
    let child = spawn(|fd| {
        let (tag, payload) = run_one(f);
        let mut out = vec![tag];
        out.extend_from_slice(&payload);
        write_all(fd, &out);
    })?;
    let bytes = read_until_eof_or_deadline(child.result, child.pid);
    let status = wait(child.pid);
    let fatal = read_to_end(child.text);
    unregister_and_close(&[child.result, child.text]);
    let status = status?;
    let bytes = match bytes {
        Ok(b) => b,
        Err(ReadError::TimedOut(ms)) => return Err(timed_out(ms)),
        Err(ReadError::Io(e)) => return Err(io_err(e)),
    };
    decode(&bytes, status, &fatal.unwrap_or_default())
}

fn timed_out(ms: u64) -> SandboxError {
    SandboxError::Crashed(format!("timed out after {ms} ms and was killed"))
}

fn io_err(e: std::io::Error) -> SandboxError {
    SandboxError::Protocol(format!("reading the child's result: {e}"))
}

/// Run `f` in the child: the result's tag and bytes (the JSON value, or the
/// panic message with its location).
fn run_one<T, F>(f: F) -> (u8, Vec<u8>)
where
    T: Serialize,
    F: FnOnce() -> T,
{
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(v) => {
            let mut buf = Vec::new();
            match serde_json::to_writer(&mut buf, &v) {
                Ok(()) => (TAG_VALUE, buf),
                Err(e) => (
                    TAG_PANIC,
                    format!("serialising the result failed: {e}").into_bytes(),
                ),
            }
        }
        Err(p) => {
            let text = CHILD_PANIC
                .try_with(|c| c.borrow_mut().take())
                .ok()
                .flatten()
                .unwrap_or_else(|| panic_text(p.as_ref()));
            (TAG_PANIC, text.into_bytes())
        }
    }
}

/// [`super::isolated_batch`] in fork mode: one child evaluates the items in
/// order and sends one framed result per item (tag, length as `u32` LE,
/// bytes), so the parent knows which items finished when the child dies.
/// The item the child died on is run again alone by [`run_forked`] (its
/// result is then exactly that of [`super::isolated`]), and a new child
/// continues with the items after it. A child that sends no frame within
/// the time limit is killed and its item reported as timed out, as
/// [`run_forked`] does. After a panic the child stops and a new one takes
/// the rest, so no item runs after an unwind in the same process.
pub(super) fn run_forked_batch<I, T, F>(items: &[I], f: &F) -> Vec<Result<T, SandboxError>>
where
    T: Serialize + DeserializeOwned,
    F: Fn(&I) -> T,
{
    let mut out: Vec<Result<T, SandboxError>> = Vec::with_capacity(items.len());
    while out.len() < items.len() {
        let start = out.len();
        let rest = &items[start..];
        if rest.len() == 1 {
            out.push(run_forked(|| f(&rest[0])));
            continue;
        }
        let child = match spawn(|fd| batch_child(rest, f, fd)) {
            Ok(c) => c,
            Err(_) => {
                // As one call per item would: try this item alone (it gets
                // the same Spawn error if forking still fails).
                out.push(run_forked(|| f(&rest[0])));
                continue;
            }
        };
        let mut frames = FrameReader::new(child.result);
        let mut stopped_after_panic = false;
        let ending = loop {
            match frames.next() {
                Ok(Some((tag, payload))) => {
                    out.push(decode_frame(tag, &payload));
                    if tag != TAG_VALUE {
                        stopped_after_panic = true;
                        break Ok(());
                    }
                    if out.len() == items.len() {
                        break Ok(());
                    }
                }
                Ok(None) => break Ok(()),
                Err(e) => break Err(e),
            }
        };
        if ending.is_err() {
            // SAFETY: `pid` is our child, not yet reaped (so the pid cannot
            // have been reused); killing an already dead child is harmless.
            unsafe { libc::kill(child.pid, libc::SIGKILL) };
        }
        // The exit status does not matter here: a child that did not finish
        // its items is replaced whatever the reason.
        let _ = wait(child.pid);
        let _ = read_to_end(child.text);
        unregister_and_close(&[child.result, child.text]);
        match ending {
            Err(ReadError::TimedOut(ms)) => out.push(Err(timed_out(ms))),
            // Anything else that stopped this child before the end of the
            // batch (a crash, an exit, a read error): the next item again,
            // alone in a fresh child.
            _ if out.len() == items.len() || stopped_after_panic => {}
            _ => {
                let k = out.len();
                out.push(run_forked(|| f(&items[k])));
            }
        }
    }
    out
}

/// The batch child's loop: every item in a state equal to the one the
/// child had at the fork as far as the wrapper can restore it (see
/// `crate::ode::EvaluationState`); stops after the first panic.
fn batch_child<I, T, F>(items: &[I], f: &F, fd: c_int)
where
    T: Serialize,
    F: Fn(&I) -> T,
{
    let at_fork = crate::ode::EvaluationState::save();
    for (k, item) in items.iter().enumerate() {
        if k > 0 {
            at_fork.restore();
        }
        let (tag, payload) = run_one(|| f(item));
        let mut frame = Vec::with_capacity(payload.len() + 5);
        frame.push(tag);
        frame.extend_from_slice(&(payload.len() as u32).to_le_bytes());
        frame.extend_from_slice(&payload);
        write_all(fd, &frame);
        if tag != TAG_VALUE {
            return;
        }
    }
}

/// A persistent worker: a child that evaluates the candidates it is sent,
/// one frame back per candidate.
struct Worker {
    child: Spawned,
    /// The parent's end of the command socket.
    cmd: c_int,
    frames: FrameReader,
}

impl Worker {
    /// Kill (if still alive) and reap the worker, and close its descriptors.
    fn retire(self) {
        // SAFETY: `pid` is our child, not yet reaped (so the pid cannot have
        // been reused); killing an already dead child is harmless.
        unsafe { libc::kill(self.child.pid, libc::SIGKILL) };
        let _ = wait(self.child.pid);
        unregister_and_close(&[self.child.result, self.child.text, self.cmd]);
    }

    /// Send one candidate: its length and its components' bits.
    fn send(&self, x: &[f64]) -> bool {
        let mut msg = Vec::with_capacity(4 + 8 * x.len());
        msg.extend_from_slice(&(x.len() as u32).to_le_bytes());
        for v in x {
            msg.extend_from_slice(&v.to_bits().to_le_bytes());
        }
        let mut bytes = &msg[..];
        while !bytes.is_empty() {
            // SAFETY: `bytes` is a valid buffer of the given length; the
            // socket is ours. MSG_NOSIGNAL: a dead worker gives EPIPE.
            let n = unsafe {
                libc::send(
                    self.cmd,
                    bytes.as_ptr().cast(),
                    bytes.len(),
                    libc::MSG_NOSIGNAL,
                )
            };
            if n > 0 {
                bytes = &bytes[n as usize..];
            } else if n < 0 && std::io::Error::last_os_error().raw_os_error() == Some(libc::EINTR) {
                continue;
            } else {
                return false;
            }
        }
        true
    }
}

/// The most bytes of parameter vectors in flight to one worker (beyond a
/// first vector, which is always sent): far below a Unix socket's send
/// buffer (about 200 kB), so sends do not block.
const IN_FLIGHT_BYTES: usize = 32 * 1024;

/// The idle workers of a [`super::Workers`].
#[derive(Default)]
pub(super) struct Pool {
    idle: Mutex<Vec<Worker>>,
}

impl Pool {
    /// [`super::Workers::run`] in fork mode.
    pub(super) fn run<T, F>(&self, items: &[Vec<f64>], f: &F) -> Vec<Result<T, SandboxError>>
    where
        T: Serialize + DeserializeOwned,
        F: Fn(&[f64]) -> T,
    {
        let mut out = Vec::with_capacity(items.len());
        let mut worker: Option<Worker> = None;
        // Items sent to the current worker: out.len()..sent. Several are in
        // flight at once, so that the worker goes from one to the next
        // without waiting for the parent (on a loaded machine each wait is
        // a scheduling delay); their bytes stay far below the socket's
        // buffer, so a send never blocks while the worker is blocked
        // writing a result the parent has not read yet.
        let mut sent = 0;
        let mut sending = true;
        while out.len() < items.len() {
            let k = out.len();
            if worker.is_none() {
                worker = self.take().or_else(|| spawn_worker(f).ok());
                sent = k;
                sending = true;
            }
            let Some(w) = worker.as_mut() else {
                // No worker could be started: as one call would.
                out.push(run_forked(|| f(&items[k])));
                continue;
            };
            let bytes = |x: &Vec<f64>| 4 + 8 * x.len();
            let mut in_flight: usize = items[k..sent].iter().map(bytes).sum();
            while sending
                && sent < items.len()
                && (sent == k || in_flight + bytes(&items[sent]) <= IN_FLIGHT_BYTES)
            {
                if !w.send(&items[sent]) {
                    // Dead (or unusable): make sure it is gone; its frames
                    // already written are still read below, then EOF.
                    // SAFETY: our child, not yet reaped.
                    unsafe { libc::kill(w.child.pid, libc::SIGKILL) };
                    sending = false;
                    break;
                }
                in_flight += bytes(&items[sent]);
                sent += 1;
            }
            match w.frames.next() {
                Ok(Some((tag, payload))) => {
                    out.push(decode_frame(tag, &payload));
                    if tag != TAG_VALUE {
                        // The worker stops after a panic.
                        if let Some(w) = worker.take() {
                            w.retire();
                        }
                    }
                }
                Err(ReadError::TimedOut(ms)) => {
                    if let Some(w) = worker.take() {
                        w.retire();
                    }
                    out.push(Err(timed_out(ms)));
                }
                // The worker died on item k (or before it: e.g. killed with
                // the thread that forked it): item k again, alone in a
                // fresh child, for exactly its error; a new worker then
                // gets the rest.
                Ok(None) | Err(ReadError::Io(_)) => {
                    if let Some(w) = worker.take() {
                        w.retire();
                    }
                    out.push(run_forked(|| f(&items[k])));
                }
            }
        }
        if let Some(w) = worker {
            self.idle.lock().unwrap_or_else(|e| e.into_inner()).push(w);
        }
        out
    }

    /// An idle worker that is still alive.
    fn take(&self) -> Option<Worker> {
        let mut idle = self.idle.lock().unwrap_or_else(|e| e.into_inner());
        while let Some(w) = idle.pop() {
            let mut status: c_int = 0;
            // SAFETY: `pid` is our child; WNOHANG does not block.
            if unsafe { libc::waitpid(w.child.pid, &mut status, libc::WNOHANG) } == 0 {
                return Some(w);
            }
            // It has ended (and is now reaped): close its descriptors.
            unregister_and_close(&[w.child.result, w.child.text, w.cmd]);
        }
        None
    }
}

impl Drop for Pool {
    fn drop(&mut self) {
        let idle = std::mem::take(self.idle.get_mut().unwrap_or_else(|e| e.into_inner()));
        for w in idle {
            w.retire();
        }
    }
}

fn spawn_worker<T, F>(f: &F) -> Result<Worker, SandboxError>
where
    T: Serialize,
    F: Fn(&[f64]) -> T,
{
    let (child, cmd) = spawn_with_commands(true, |result, cmd| worker_child(f, cmd, result))?;
    Ok(Worker {
        frames: FrameReader::new(child.result),
        child,
        cmd,
    })
}

/// The worker's loop: read a candidate, evaluate it in the state of the
/// fork (see `crate::ode::EvaluationState`), send the frame; end at the
/// end of the command stream or after a panic.
fn worker_child<T, F>(f: &F, cmd: c_int, result: c_int)
where
    T: Serialize,
    F: Fn(&[f64]) -> T,
{
    let at_fork = crate::ode::EvaluationState::save();
    let mut first = true;
    loop {
        let mut len = [0u8; 4];
        if !read_exact(cmd, &mut len) {
            return;
        }
        let mut raw = vec![0u8; 8 * u32::from_le_bytes(len) as usize];
        if !read_exact(cmd, &mut raw) {
            return;
        }
        let x: Vec<f64> = raw
            .chunks_exact(8)
            .map(|b| f64::from_bits(u64::from_le_bytes(b.try_into().expect("8 bytes"))))
            .collect();
        if !first {
            at_fork.restore();
        }
        first = false;
        let (tag, payload) = run_one(|| f(&x));
        let mut frame = Vec::with_capacity(payload.len() + 5);
        frame.push(tag);
        frame.extend_from_slice(&(payload.len() as u32).to_le_bytes());
        frame.extend_from_slice(&payload);
        write_all(result, &frame);
        if tag != TAG_VALUE {
            return;
        }
    }
}

/// Fill `buf` from `fd`; `false` at end-of-file or on an error.
fn read_exact(fd: c_int, buf: &mut [u8]) -> bool {
    let mut got = 0;
    while got < buf.len() {
        // SAFETY: the rest of `buf` is writable for its length.
        let n = unsafe { libc::read(fd, buf[got..].as_mut_ptr().cast(), buf.len() - got) };
        if n > 0 {
            got += n as usize;
        } else if n < 0 && std::io::Error::last_os_error().raw_os_error() == Some(libc::EINTR) {
            continue;
        } else {
            return false;
        }
    }
    true
}

fn decode_frame<T: DeserializeOwned>(tag: u8, payload: &[u8]) -> Result<T, SandboxError> {
    let mut bytes = vec![tag];
    bytes.extend_from_slice(payload);
    decode(&bytes, Exit::Code(0), &[])
}

/// Reads length-prefixed frames from a batch child, with the time limit
/// counted from the previous frame (a limit per evaluation, as for
/// [`run_forked`]).
struct FrameReader {
    fd: c_int,
    buf: Vec<u8>,
}

impl FrameReader {
    fn new(fd: c_int) -> Self {
        FrameReader {
            fd,
            buf: Vec::new(),
        }
    }

    /// The next complete frame, or `None` at end-of-file (a partial frame
    /// left at EOF is dropped: its item did not finish).
    fn next(&mut self) -> Result<Option<(u8, Vec<u8>)>, ReadError> {
        let limit = TIMEOUT_MS.load(Ordering::SeqCst);
        let start = Instant::now();
        let mut chunk = [0u8; 8192];
        loop {
            if self.buf.len() >= 5 {
                let len = u32::from_le_bytes([self.buf[1], self.buf[2], self.buf[3], self.buf[4]])
                    as usize;
                if self.buf.len() >= 5 + len {
                    let tag = self.buf[0];
                    let payload = self.buf[5..5 + len].to_vec();
                    self.buf.drain(..5 + len);
                    return Ok(Some((tag, payload)));
                }
            }
            if limit > 0 {
                let left = limit.saturating_sub(start.elapsed().as_millis() as u64);
                if left == 0 {
                    return Err(ReadError::TimedOut(limit));
                }
                if !poll_readable(self.fd, left)? {
                    continue;
                }
            }
            // SAFETY: `chunk` is writable for its length.
            let n = unsafe { libc::read(self.fd, chunk.as_mut_ptr().cast(), chunk.len()) };
            if n > 0 {
                self.buf.extend_from_slice(&chunk[..n as usize]);
            } else if n == 0 {
                return Ok(None);
            } else {
                let e = std::io::Error::last_os_error();
                if e.raw_os_error() != Some(libc::EINTR) {
                    return Err(ReadError::Io(e));
                }
            }
        }
    }
}

/// Wait up to `ms` for `fd` to become readable (or reach EOF); `false` when
/// the wait ended without it (a timeout or a signal).
fn poll_readable(fd: c_int, ms: u64) -> Result<bool, ReadError> {
    let mut pfd = libc::pollfd {
        fd,
        events: libc::POLLIN,
        revents: 0,
    };
    // SAFETY: one valid pollfd.
    let r = unsafe { libc::poll(&mut pfd, 1, ms.min(i32::MAX as u64) as c_int) };
    if r < 0 {
        let e = std::io::Error::last_os_error();
        if e.raw_os_error() == Some(libc::EINTR) {
            return Ok(false);
        }
        return Err(ReadError::Io(e));
    }
    Ok(r > 0)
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
        // A timeout or a signal: look at the clock again.
        if !poll_readable(fd, left)? {
            continue;
        }
        if read_some(fd, &mut buf, &mut out).map_err(ReadError::Io)? {
            return Ok(out);
        }
    }
}

fn read_to_end(fd: c_int) -> std::io::Result<Vec<u8>> {
    let mut out = Vec::new();
    let mut buf = [0u8; 8192];
    while !read_some(fd, &mut buf, &mut out)? {}
    Ok(out)
}

/// One `read(2)` of `fd` through `buf`, appended to `out`: `Ok(true)` at
/// the end of the file. A read that a signal interrupted (EINTR) read
/// nothing and is no error: the caller reads again.
fn read_some(fd: c_int, buf: &mut [u8], out: &mut Vec<u8>) -> std::io::Result<bool> {
    // SAFETY: `buf` is writable for its length.
    let n = unsafe { libc::read(fd, buf.as_mut_ptr().cast(), buf.len()) };
    if n > 0 {
        out.extend_from_slice(&buf[..n as usize]);
        return Ok(false);
    }
    if n == 0 {
        return Ok(true);
    }
    let e = std::io::Error::last_os_error();
    match e.raw_os_error() {
        Some(libc::EINTR) => Ok(false),
        _ => Err(e),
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
