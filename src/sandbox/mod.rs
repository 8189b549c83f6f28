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
//! * **Cheap enough** for one evaluation: the fork of a small process plus
//!   a pipe round trip costs tens to a few hundred microseconds (the
//!   `ode_parity` benchmark prints the measured overhead per call). Next to
//!   short episodes it is not: a robot that falls within 0.1–0.5 s takes
//!   1.5–7.5 ms, and a search under such a reading spent more than half its
//!   time on forks (the `search` benchmark prints the share). Hence
//!   [`isolated_batch`] and [`Workers`].
//!
//! # One child, many evaluations
//! [`Workers`] (what the biped's searches use) keeps its children: each is
//! forked once, receives parameter vectors (their bits) over a socket and
//! sends a result per vector. [`isolated_batch`] forks one child for a
//! slice of items. Either way the child evaluates its items in order and
//! sends each result as a length-prefixed frame as soon as it has it, so
//! when the child dies the parent knows which items finished. The item it
//! died on is run again alone by [`isolated`] (so its error is exactly the
//! one a child of its own gives, ODE's text included), and a fresh child
//! takes the items after it. After a panic the child stops too; a timeout
//! (counted per item) kills it. Each item's result is therefore that of its
//! own [`isolated`] call, provided an item cannot see what the items before
//! it did in the same process. For the biped (and any closure that keeps
//! no state of its own between calls) that holds:
//!
//! * **ODE's process-global state.** The writable globals of this ODE
//!   build, from the symbol table of Debian's `libode.a` 0.16.2 (`.data`
//!   and `.bss`; the library has no thread-local storage), are: handler and
//!   allocator pointers, init counters and the collider table (set once by
//!   `dInitODE2`); the default threading implementation (used only by
//!   worlds without their own; every `World` has its own); the trimesh,
//!   OPCODE, user-geom-class and timer state (never used by the wrapper;
//!   the step timers are compiled out); a world-check tag (only
//!   `dWorldCheck`, never called); a one-entry cache of a freed geom
//!   position record (`s_cachedPosR`), which ODE overwrites (zero position,
//!   identity rotation) or marks for recomputation before any read; and
//!   the random seed of `dRandInt`, drawn only by QuickStep with more than
//!   8 iterations, which the biped refuses. The child saves that seed,
//!   together with the wrapper's own process state (this thread's kept ODE
//!   messages, the next world id), right after the fork and restores all
//!   three before each item after the first
//!   (`crate::ode::EvaluationState`), so even QuickStep with more
//!   iterations starts every item from the seed of the fork (for a
//!   [`Workers`] child, the fork of that worker: a parent that changes the
//!   seed later is not seen).
//! * **Per-evaluation ODE objects.** Every evaluation builds its own
//!   `World` (bodies, space, contact group, stepping arena, threading
//!   implementation) and frees it before the next one starts.
//! * **The heap.** Allocations recycle memory freed by earlier items. A
//!   child of its own already starts from a heap shaped by everything the
//!   parent did before (other threads, earlier generations), and results
//!   have been bit-identical across thread counts and runs, which they
//!   would hardly be if anything read memory it had not written; and
//!   `valgrind --tool=memcheck` over a search of in-process episodes
//!   reported no use of uninitialised values (`docs/interpretations/ode.md`).
//!
//! The tests compare batches with one call per item: every kind of ending,
//! the restored state, and biped outcomes (`tests/ode_sandbox_batch.rs`,
//! `tests/ode_sandbox_batch_timeout.rs`, `tests/biped_batch.rs`).
//!
//! The alternative considered first was a pool of re-`exec`'d worker
//! processes fed candidates over pipes: no fork caveats and no page-table
//! copy per call, but it needs a serialisable description of the whole
//! evaluation (not just its result), a worker entry point in the binary,
//! and restart logic after a crash. A forked worker inherits the problem
//! with the fork, so it keeps the closure interface.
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
//! the call (any caller does, since the call blocks). A [`Workers`] child
//! dies with the thread that forked it (e.g. the end of a rayon pool); the
//! next call notices (`waitpid`, or a send to it that fails with `EPIPE`
//! instead of a `SIGPIPE`) and the vector it was given runs alone, so the
//! result is the same, only slower.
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

/// Persistent sandbox workers for one function of a parameter vector: the
/// cheapest isolation for a search, which evaluates the same function on
/// every generation.
///
/// [`Workers::run`] gives every vector the result of its own [`isolated`]
/// call, as [`isolated_batch`] does, but the worker processes outlive the
/// call: each is forked once, receives vectors (their bits) over a socket
/// and sends one result back per vector. A worker that dies, panics or
/// times out is replaced as in [`isolated_batch`] (the vector it died on
/// runs again alone). Dropping `Workers` ends its workers.
///
/// **Every call on one `Workers` must pass the same function** (a worker
/// keeps the function, and everything it refers to, as they were when it
/// was forked): keep one `Workers` per immutable problem.
#[derive(Default)]
pub struct Workers {
    pool: child::Pool,
}

impl Workers {
    /// No workers yet; they are forked on first use.
    pub fn new() -> Self {
        Self::default()
    }

    /// `f` of every vector, in order, each as if by its own [`isolated`]
    /// call. Calls from several threads at once use separate workers.
    ///
    /// ```
    /// let w = nepso::sandbox::Workers::new();
    /// let f = |x: &[f64]| x.iter().sum::<f64>();
    /// let r = w.run(&[vec![0.1, 0.2], vec![1.0]], f);
    /// assert_eq!(r, vec![Ok(0.1 + 0.2), Ok(1.0)]);
    /// ```
    pub fn run<T, F>(&self, xs: &[Vec<f64>], f: F) -> Vec<Result<T, SandboxError>>
    where
        T: Serialize + DeserializeOwned,
        F: Fn(&[f64]) -> T,
    {
        match mode() {
            Mode::Fork => self.pool.run(xs, &f),
            Mode::InProcess => xs.iter().map(|x| run_in_process(|| f(x))).collect(),
        }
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
