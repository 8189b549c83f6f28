//! This process's children as the kernel lists them, for the tests and
//! commands that disturb or weigh the sandbox's workers from outside
//! (`tests/sandbox_faults.rs`, `examples/soak.rs`). Included with
//! `#[path] mod procs;`.
//!
//! The kernel here has no `/proc/<pid>/task/<tid>/children`, so children
//! are found by the parent pid in every `/proc/<pid>/stat`. A persistent
//! worker (`nepso::sandbox::Workers`) is told from a one-off child of
//! `isolated` (the one that re-runs the vector a worker died on) by its
//! command socket: a worker holds a Unix socket, a one-off child only
//! pipes (each child closes the other calls' descriptors right after the
//! fork).
#![allow(dead_code)]

use std::collections::BTreeSet;
use std::fs;

/// This process's id.
pub fn self_pid() -> i32 {
    std::process::id() as i32
}

/// (parent pid, state letter) of `pid`, from `/proc/<pid>/stat`.
fn stat(pid: i32) -> Option<(i32, char)> {
    let s = fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name is in parentheses and may hold spaces: the fields
    // after the last ')' are "state ppid ...".
    let rest = &s[s.rfind(')')? + 1..];
    let mut f = rest.split_whitespace();
    let state = f.next()?.chars().next()?;
    let ppid = f.next()?.parse().ok()?;
    Some((ppid, state))
}

/// The live (not zombie) children of this process, of every thread.
pub fn children() -> BTreeSet<i32> {
    let me = self_pid();
    let Ok(dir) = fs::read_dir("/proc") else {
        return BTreeSet::new();
    };
    dir.filter_map(|e| e.ok()?.file_name().to_str()?.parse::<i32>().ok())
        .filter(|&pid| matches!(stat(pid), Some((ppid, s)) if ppid == me && s != 'Z'))
        .collect()
}

/// Whether `pid` holds a socket (a persistent worker's command socket).
pub fn holds_socket(pid: i32) -> bool {
    let Ok(dir) = fs::read_dir(format!("/proc/{pid}/fd")) else {
        return false;
    };
    dir.filter_map(|e| e.ok())
        .filter_map(|e| fs::read_link(e.path()).ok())
        .any(|l| l.to_string_lossy().starts_with("socket:"))
}

/// The persistent workers among this process's children.
pub fn workers() -> BTreeSet<i32> {
    children()
        .into_iter()
        .filter(|&p| holds_socket(p))
        .collect()
}

/// Whether `pid` is still a live child of this process.
pub fn is_live_child(pid: i32) -> bool {
    matches!(stat(pid), Some((ppid, s)) if ppid == self_pid() && s != 'Z')
}

/// The state letter of `pid` (`R`, `S`, `T` for stopped, ...), if it exists.
pub fn state(pid: i32) -> Option<char> {
    stat(pid).map(|(_, s)| s)
}

/// Resident set size of `pid` in bytes (`VmRSS` of `/proc/<pid>/status`);
/// 0 when it is gone.
pub fn rss_bytes(pid: i32) -> u64 {
    let Ok(s) = fs::read_to_string(format!("/proc/{pid}/status")) else {
        return 0;
    };
    s.lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.split_whitespace().next()?.parse::<u64>().ok())
        .map_or(0, |kb| kb * 1024)
}

/// Send `sig` to `pid` only while it is still one of this process's live
/// workers; false when it has gone. A worker can exit (the call ends, or
/// the sandbox retires and reaps it) between being seen and being
/// signalled, and its pid can then be reused. A pidfd pins the process, so
/// the check made after opening it is about the process the signal
/// reaches (plain `kill(pid)` after a check cannot promise that).
pub fn signal_worker(pid: i32, sig: i32) -> bool {
    // SAFETY: pidfd_open takes a pid and flags and returns a new descriptor
    // or -1; no memory is passed.
    let fd = unsafe { libc::syscall(libc::SYS_pidfd_open, pid, 0) };
    if fd < 0 {
        return false;
    }
    let fd = fd as i32;
    let sent = is_live_child(pid)
        && holds_socket(pid)
        // SAFETY: `fd` is the pidfd opened above; a null siginfo asks for
        // the same as kill(2).
        && unsafe {
            libc::syscall(
                libc::SYS_pidfd_send_signal,
                fd,
                sig,
                std::ptr::null::<libc::siginfo_t>(),
                0,
            )
        } == 0;
    // SAFETY: `fd` is ours and closed once.
    unsafe { libc::close(fd) };
    sent
}
