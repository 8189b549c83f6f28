//! One-time initialisation of ODE and the routing of ODE's text into Rust.
//!
//! ODE reports through three handlers: *messages* (ODE continues, e.g.
//! `LCP internal error, s <= 0`), *debug* (a failed internal assertion; ODE
//! calls `abort()` right after the handler returns) and *error* (`dError`;
//! ODE calls `exit(1)` after). The `ode-sys` shim formats the `va_list` in C
//! and calls [`sink`] with the finished text. Nothing is printed: messages are
//! kept per thread (the thread whose ODE call produced them) and can be read
//! with [`take_messages`]. Fatal text is additionally written to a file
//! descriptor chosen by the crash sandbox, so the parent process learns why
//! its child died.

use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::collections::VecDeque;
use std::ffi::CStr;
use std::os::raw::{c_char, c_int};
use std::sync::atomic::{AtomicBool, AtomicI32, AtomicU32, Ordering};
use std::sync::Once;

static INIT: Once = Once::new();

/// How many messages each thread keeps (oldest dropped first).
pub const MESSAGES_KEPT: usize = 64;

/// File descriptor that receives fatal ODE text (debug/error), or -1.
static FATAL_FD: AtomicI32 = AtomicI32::new(-1);

/// The id of the next world (every world's handles carry it, so a handle
/// of another world is refused). Process-global state of the binding, as
/// the ODE globals below are: a sandbox child saves and restores it between
/// evaluations ([`EvaluationState`]).
static NEXT_WORLD_ID: AtomicU32 = AtomicU32::new(1);

/// A fresh world id.
pub(crate) fn take_world_id() -> u32 {
    NEXT_WORLD_ID.fetch_add(1, Ordering::Relaxed)
}

/// Serialises every use of ODE's one process-global random number generator
/// (`dRandSetSeed`, `dRandGetSeed` and `dWorldQuickStep` with more than 8
/// iterations, which draws from it).
///
/// A spin lock rather than a `Mutex` so that a forked sandbox child can
/// reset it: if another thread of the parent held it at the fork, that
/// thread does not exist in the child and the lock would never be released.
pub(crate) static RNG_LOCK: RngLock = RngLock(AtomicBool::new(false));

/// See [`RNG_LOCK`].
pub(crate) struct RngLock(AtomicBool);

/// Holds [`RNG_LOCK`] until dropped.
pub(crate) struct RngGuard;

impl RngLock {
    /// Acquire the lock (spinning, then yielding: it is held for one
    /// QuickStep at most).
    #[inline]
    pub(crate) fn lock(&'static self) -> RngGuard {
        let mut spins = 0u32;
        while self
            .0
            .compare_exchange_weak(false, true, Ordering::Acquire, Ordering::Relaxed)
            .is_err()
        {
            spins += 1;
            if spins < 64 {
                std::hint::spin_loop();
            } else {
                std::thread::yield_now();
            }
        }
        RngGuard
    }

    /// Release the lock unconditionally: only for a freshly forked child,
    /// which runs a single thread.
    pub(crate) fn reset_after_fork(&self) {
        self.0.store(false, Ordering::Release);
    }
}

impl Drop for RngGuard {
    #[inline]
    fn drop(&mut self) {
        RNG_LOCK.0.store(false, Ordering::Release);
    }
}

thread_local! {
    static MESSAGES: RefCell<VecDeque<OdeMessage>> = const { RefCell::new(VecDeque::new()) };
}

/// The kind of text ODE reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum MessageKind {
    /// `dMessage`: informational, ODE continues.
    Message,
    /// `dDebug`: a failed internal assertion; ODE aborts after reporting.
    Debug,
    /// `dError`: a fatal error; ODE exits after reporting.
    Error,
}

/// One piece of text reported by ODE.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct OdeMessage {
    /// Which handler ODE called.
    pub kind: MessageKind,
    /// ODE's error number.
    pub code: i32,
    /// The formatted text.
    pub text: String,
}

/// Initialise ODE once for the process (`dInitODE2(0)`) and install the
/// handlers that route ODE's text into Rust.
///
/// Every constructor in [`crate::ode`] calls this; call it yourself only if
/// you use ODE through other means (the C reference programs in the tests).
/// ODE is never closed (`dCloseODE` uses plain static counters and would
/// race with worlds alive on other threads); the OS reclaims it at exit.
pub fn init() {
    INIT.call_once(|| {
        // SAFETY: `Once` guarantees this runs exactly once, before any other
        // wrapper function can reach ODE; `sink` is an `extern "C"` function
        // with the signature the shim expects and never unwinds.
        unsafe {
            ode_sys::dInitODE2(0);
            ode_sys::nepso_ode_install_handlers(Some(sink));
        }
    });
}

/// Remove and return the messages ODE reported on this thread so far
/// (at most [`MESSAGES_KEPT`], oldest first).
pub fn take_messages() -> Vec<OdeMessage> {
    MESSAGES.with(|m| m.borrow_mut().drain(..).collect())
}

/// Send future fatal ODE text (debug/error) to `fd` as well (`-1`: stop).
/// Used by the crash sandbox in its child process.
pub(crate) fn set_fatal_text_fd(fd: i32) {
    FATAL_FD.store(fd, Ordering::SeqCst);
}

/// Make the wrapper's process-wide state usable in a freshly forked child
/// (single-threaded): release locks that a vanished parent thread may hold.
pub(crate) fn after_fork_in_child() {
    RNG_LOCK.reset_after_fork();
}

/// The process-wide state that one evaluation can change and a later one in
/// the same process could observe: ODE's random seed (drawn by QuickStep with
/// more than 8 iterations), this thread's kept ODE messages, and the next
/// world id. A sandbox child that evaluates several candidates saves it at
/// the fork and restores it before each candidate after the first, so each
/// starts as a child forked for it alone would.
///
/// Everything else ODE keeps process-wide is set once at initialisation or
/// not touched by the wrapper (the list, from the symbol table of
/// `libode.a`, is in `docs/interpretations/ode.md`).
pub(crate) struct EvaluationState {
    seed: std::os::raw::c_ulong,
    messages: VecDeque<OdeMessage>,
    next_world_id: u32,
}

impl EvaluationState {
    /// Read the state (in a freshly forked, single-threaded child).
    pub(crate) fn save() -> Self {
        init();
        let _g = RNG_LOCK.lock();
        EvaluationState {
            // SAFETY: reads a plain global; serialised by RNG_LOCK.
            seed: unsafe { ode_sys::dRandGetSeed() },
            messages: MESSAGES.with(|m| m.borrow().clone()),
            next_world_id: NEXT_WORLD_ID.load(Ordering::Relaxed),
        }
    }

    /// Put the saved state back.
    pub(crate) fn restore(&self) {
        let _g = RNG_LOCK.lock();
        // SAFETY: writes a plain global; serialised by RNG_LOCK.
        unsafe { ode_sys::dRandSetSeed(self.seed) };
        MESSAGES.with(|m| m.borrow_mut().clone_from(&self.messages));
        NEXT_WORLD_ID.store(self.next_world_id, Ordering::Relaxed);
    }
}

/// Called by the C shim with ODE's formatted text.
extern "C" fn sink(kind: c_int, errnum: c_int, text: *const c_char) {
    // Never unwind into C: whatever happens here stays here.
    let _ = std::panic::catch_unwind(|| {
        if text.is_null() {
            return;
        }
        // SAFETY: the shim passes a NUL-terminated buffer that lives for the
        // duration of this call.
        let bytes = unsafe { CStr::from_ptr(text) }.to_bytes();
        let kind = match kind {
            0 => MessageKind::Message,
            1 => MessageKind::Debug,
            _ => MessageKind::Error,
        };
        if kind != MessageKind::Message {
            let fd = FATAL_FD.load(Ordering::SeqCst);
            if fd >= 0 {
                // Written before anything that allocates: ODE aborts next.
                let line = format!("ODE {kind:?} {errnum}: ");
                write_all(fd, line.as_bytes());
                write_all(fd, bytes);
                write_all(fd, b"\n");
            }
        }
        let msg = OdeMessage {
            kind,
            code: errnum,
            text: String::from_utf8_lossy(bytes).into_owned(),
        };
        let _ = MESSAGES.try_with(|m| {
            if let Ok(mut m) = m.try_borrow_mut() {
                if m.len() == MESSAGES_KEPT {
                    m.pop_front();
                }
                m.push_back(msg);
            }
        });
    });
}

fn write_all(fd: i32, mut bytes: &[u8]) {
    while !bytes.is_empty() {
        // SAFETY: `bytes` is a valid readable buffer of the given length;
        // write(2) does not retain it.
        let n = unsafe { libc::write(fd, bytes.as_ptr().cast(), bytes.len()) };
        if n > 0 {
            bytes = &bytes[n as usize..];
        } else if n < 0 && std::io::Error::last_os_error().kind() == std::io::ErrorKind::Interrupted
        {
            continue;
        } else {
            return;
        }
    }
}

/// ODE's process-global random seed (`dRandGetSeed`), used by
/// `dWorldQuickStep` with more than 8 iterations.
pub fn rand_seed() -> u64 {
    init();
    let _g = RNG_LOCK.lock();
    // SAFETY: reads a plain global; serialised by RNG_LOCK.
    unsafe { ode_sys::dRandGetSeed() as u64 }
}

/// Set ODE's process-global random seed (`dRandSetSeed`). Only
/// `dWorldQuickStep` with more than 8 iterations draws from it; see the
/// module docs on determinism.
pub fn set_rand_seed(seed: u64) {
    init();
    let _g = RNG_LOCK.lock();
    // SAFETY: writes a plain global; serialised by RNG_LOCK.
    unsafe { ode_sys::dRandSetSeed(seed as std::os::raw::c_ulong) }
}

/// Send a message through ODE's own `dMessage` path (for tests of the
/// routing: the text must come back from [`take_messages`], not stderr).
/// A test hook (feature `test-hooks`).
#[cfg(any(test, feature = "test-hooks"))]
pub fn emit_test_message(code: i32, text: &str) {
    init();
    let c = std::ffi::CString::new(text.replace('\0', " ")).expect("NULs replaced");
    // SAFETY: "%s" with one NUL-terminated string argument matches dMessage's
    // printf-style contract.
    unsafe { ode_sys::dMessage(code, c"%s".as_ptr(), c.as_ptr()) }
}
