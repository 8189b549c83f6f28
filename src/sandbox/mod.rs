//! Run one evaluation in a child process so that an ODE abort costs that
//! evaluation only.
//!
//! # Why fork per evaluation
//! This ODE build has its internal assertions on: a failed `dIASSERT` calls
//! `abort()`, `dError` calls `exit(1)`, and no handler can make ODE
//! continue. The wrapper's validation and divergence check stop the cases we
//! know of, but a candidate from the optimiser can still find a new one.
//! [`isolated`] therefore `fork`s; the child runs the closure and sends the
//! result back through a pipe, so an abort kills only the child and becomes
//! [`SandboxError::Crashed`] for that one evaluation.
//!
//! * **Fresh ODE state per evaluation**: whatever the child does to ODE's
//!   globals (the QuickStep RNG, allocator caches) dies with it.
//! * **Deterministic**: every child starts from the parent's state at the
//!   call, so the same closure gives the same result whatever ran before in
//!   other children.
//! * **Cheap** next to an episode of 10–200 ms: the fork of a small process
//!   plus a pipe round trip costs tens to a few hundred microseconds (the
//!   `ode_parity` benchmark prints the measured overhead per call).
//!
//! The alternative considered was a pool of re-`exec`'d worker processes
//! fed candidates over pipes: no fork caveats and no page-table copy per
//! call, but it needs a serialisable description of the whole evaluation
//! (not just its result), a worker entry point in the binary, and restart
//! logic after a crash. Fork keeps the closure interface and is fast enough.
//!
//! # POSIX caveats
//! Only the forking thread exists in the child. Locks held by other threads
//! at the moment of the fork stay locked in the child forever, so the
//! closure must use only its own allocations and ODE (glibc's `malloc` is
//! fork-safe: it resets its locks in the child), and should not print or
//! take process-wide locks (stdout, a logger, a rayon pool). The child never
//! runs destructors or `atexit` handlers: it leaves with `_exit`.
//! Two consequences are handled here: a panic in the child is recorded by
//! a hook installed once in the parent (it defers to the previous hook
//! outside children) instead of being printed, and a child that does not
//! finish within [`set_timeout`]'s limit (default [`DEFAULT_TIMEOUT_MS`])
//! is killed and reported as [`SandboxError::Crashed`], so a deadlocked
//! child cannot hang the search. An application that replaces the panic
//! hook after the first call loses only the first of these.
//! The child asks for `SIGKILL` when its parent *thread* dies
//! (`PR_SET_PDEATHSIG`), so call [`isolated`] from a thread that outlives
//! the call (any caller does, since the call blocks).
//!
//! # Transport
//! The result is sent as JSON (`serde_json` with `float_roundtrip`, so
//! every finite `f64` comes back bit-exactly). JSON has no NaN or infinity:
//! a result containing a non-finite float fails to decode and is reported
//! as [`SandboxError::Protocol`]; map such values to a documented worst
//! fitness before returning them.
//!
//! # Modes
//! [`set_mode`] switches to [`Mode::InProcess`] (no fork; panics are still
//! caught) for debugging or for measuring the isolation overhead.

mod child;

pub use child::{set_timeout, DEFAULT_TIMEOUT_MS};

use serde::{de::DeserializeOwned, Serialize};
use std::sync::atomic::{AtomicU8, Ordering};

/// Why an isolated evaluation produced no value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SandboxError {
    /// The child died (e.g. ODE called abort() after a failed assertion, or
    /// exit(1) from dError); the text includes ODE's last fatal message when
    /// the child managed to send it.
    #[error("the evaluation process died: {0}")]
    Crashed(String),
    /// The closure panicked (in the child or, in-process mode, here).
    #[error("the evaluation panicked: {0}")]
    Panicked(String),
    /// The child's result could not be sent or decoded.
    #[error("the evaluation result could not be transported: {0}")]
    Protocol(String),
    /// The child process could not be started (fork or pipe failed).
    #[error("could not start the evaluation process: {0}")]
    Spawn(String),
}

/// Where [`isolated`] runs its closure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// In a forked child process (the default): crashes are contained.
    Fork,
    /// In the calling thread: no protection against aborts, only panics.
    InProcess,
}

static MODE: AtomicU8 = AtomicU8::new(0);

/// Choose the process-wide [`Mode`] of [`isolated`].
pub fn set_mode(mode: Mode) {
    MODE.store(
        match mode {
            Mode::Fork => 0,
            Mode::InProcess => 1,
        },
        Ordering::SeqCst,
    );
}

/// The [`Mode`] in force.
pub fn mode() -> Mode {
    match MODE.load(Ordering::SeqCst) {
        0 => Mode::Fork,
        _ => Mode::InProcess,
    }
}

/// Run `f` in a child process and return its result.
///
/// See the module docs for the design and its caveats.
///
/// ```
/// let x = nepso::sandbox::isolated(|| 0.1f64 + 0.2).unwrap();
/// assert_eq!(x.to_bits(), (0.1f64 + 0.2).to_bits());
/// ```
pub fn isolated<T, F>(f: F) -> Result<T, SandboxError>
where
    T: Serialize + DeserializeOwned,
    F: FnOnce() -> T,
{
    match mode() {
        Mode::Fork => child::run_forked(f),
        Mode::InProcess => run_in_process(f),
    }
}

/// Run `f` on each item, each as if by its own [`isolated`] call, but in
/// far fewer child processes: one child evaluates the items in order and
/// sends each result as soon as it has it.
///
/// The results are those of `items.iter().map(|i| isolated(|| f(i)))`:
/// * an item that does not end the child gets the value (or panic) `f`
///   gives it in that child, which starts every item from the state the
///   child had at the fork (see "One child, many evaluations" in the module
///   docs);
/// * the item a child dies on (an abort, an exit) is run again alone by
///   [`isolated`], so its error is exactly [`isolated`]'s, and a fresh
///   child takes the items after it; after a panic the child also stops and
///   a fresh one takes the rest;
/// * the time limit of [`set_timeout`] applies to each item: a child that
///   sends no result within it is killed, the item reported as timed out,
///   and a fresh child takes the rest.
///
/// ```
/// let r = nepso::sandbox::isolated_batch(&[1.0f64, 2.0, 3.0], |x| x * 0.1);
/// let r: Vec<f64> = r.into_iter().map(Result::unwrap).collect();
/// assert_eq!(r, vec![1.0 * 0.1, 2.0 * 0.1, 3.0 * 0.1]);
/// ```
pub fn isolated_batch<I, T, F>(items: &[I], f: F) -> Vec<Result<T, SandboxError>>
where
    T: Serialize + DeserializeOwned,
    F: Fn(&I) -> T,
{
    match mode() {
        Mode::Fork => child::run_forked_batch(items, &f),
        Mode::InProcess => items.iter().map(|i| run_in_process(|| f(i))).collect(),
    }
}

/// Run `f` here, catching a panic (the [`Mode::InProcess`] path).
pub fn run_in_process<T, F>(f: F) -> Result<T, SandboxError>
where
    F: FnOnce() -> T,
{
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
        .map_err(|p| SandboxError::Panicked(panic_text(p.as_ref())))
}

/// The message of a panic payload.
pub(crate) fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic with a non-string payload".to_string()
    }
}

/// Give SIGPIPE its default action (end the process quietly), as command-line
/// tools expect: Rust ignores SIGPIPE, so `nepso check ... | head` would
/// otherwise panic with "failed printing to stdout: Broken pipe". Call it
/// once at the start of `main`. The sandbox only reads from its pipes in the
/// parent, and a child that writes to a closed pipe is already an error
/// result, so this does not change how evaluations fail.
pub fn restore_default_sigpipe() {
    // SAFETY: `signal` with SIG_DFL installs no handler code; it only resets
    // the disposition of SIGPIPE for this process, before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
