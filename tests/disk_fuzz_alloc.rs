//! The allocation bound of the readers of what disks feed back: the
//! inputs and targets of `tests/disk_fuzz.rs` (`tests/support/disk.rs`),
//! each call measured by a counting global allocator. That allocator is
//! why this is a test binary of its own (`[[test]] disk_fuzz_alloc` in
//! Cargo.toml): in `tests/all.rs` it would count, and slow, every other
//! test.
//!
//! The promise, for an input of `n` bytes: the heap in use during a
//! target's call never exceeds what it was before the call by more than
//! [`bound`]`(n)` = 16·n + 16 MiB. A crafted length (2^64 items, a
//! string of 2^62 bytes) allocates nothing for what is not there: serde
//! reserves at most 1 MiB for a sequence before its items are read,
//! ciborium reads strings in pieces, the CSV readers grow with the lines
//! that are there.
//!
//! How it is counted: `LIVE` is the bytes allocated and not yet freed,
//! `PEAK` its high-water mark since the call began; a `realloc` counts
//! the old and the new block as both live (as a copy would have them).
//! The counters are process-wide, so the tests here take one lock and run
//! one at a time; threads a target starts are counted too. Forked
//! children (the biped's sandbox) are processes of their own, not counted.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

#[path = "support/disk.rs"]
mod disk;

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::SeqCst};
use std::sync::Mutex;

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(by: usize, also_live: usize) {
    let now = LIVE.fetch_add(by, SeqCst) + by;
    PEAK.fetch_max(now + also_live, SeqCst);
}

// SAFETY: every call is System's, with the caller's arguments; the
// counters only watch.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grew(layout.size(), 0);
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            grew(layout.size(), 0);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), SeqCst);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            let old = layout.size();
            if new_size >= old {
                grew(new_size - old, old);
            } else {
                LIVE.fetch_sub(old - new_size, SeqCst);
            }
        }
        p
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// One measurement at a time: the counters are process-wide.
static ONE: Mutex<()> = Mutex::new(());

/// The bound on the heap a reader may add for an input of `n` bytes.
fn bound(n: usize) -> usize {
    16 * n + (16 << 20)
}

/// The most the heap in use grew above its level before `f`, during `f`.
fn peak_of(f: impl FnOnce()) -> usize {
    let base = LIVE.load(SeqCst);
    PEAK.store(base, SeqCst);
    f();
    PEAK.load(SeqCst).saturating_sub(base)
}

/// Run `target` on `cases` inputs of `inputs`, each within [`bound`];
/// print the largest peak and the largest peak per input byte.
fn within_bound<T: std::fmt::Debug>(
    name: &str,
    default_cases: u32,
    inputs: impl Strategy<Value = T>,
    size: impl Fn(&T) -> usize,
    target: impl Fn(&T),
) {
    let _one = ONE.lock().unwrap_or_else(|p| p.into_inner());
    let worst = AtomicUsize::new(0);
    let worst_ratio = AtomicUsize::new(0);
    let mut runner = TestRunner::new(Config {
        cases: disk::cases(default_cases),
        failure_persistence: None,
        ..Config::default()
    });
    let result = runner.run(&inputs, |input| {
        let n = size(&input);
        let peak = peak_of(|| target(&input));
        worst.fetch_max(peak, SeqCst);
        worst_ratio.fetch_max(peak / n.max(1), SeqCst);
        prop_assert!(
            peak <= bound(n),
            "{name}: {peak} bytes for an input of {n} (bound {})",
            bound(n)
        );
        Ok(())
    });
    println!(
        "{name}: peak {} bytes at most, at most {} bytes per input byte",
        worst.load(SeqCst),
        worst_ratio.load(SeqCst)
    );
    if let Err(e) = result {
        panic!("{e}");
    }
}

fn cbor(target: &str) -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        1 => disk::generated_cbor(),
        3 => disk::mutated(disk::corpus(target)),
    ]
}

/// Words enough for generated CSV to pass a header now and then.
const WORDS: &[&str] = &[
    "method", "run", "fitness", "branch", "reading", "time", "torso_x", "eq28",
];

fn csv(target: &str) -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        1 => disk::generated_csv(WORDS),
        3 => disk::mutated(disk::corpus(target)),
    ]
}

#[test]
fn record_decoding_allocates_within_the_bound() {
    within_bound("record", 400, cbor("record"), Vec::len, |b| {
        disk::scratch(|d| disk::record(b, d))
    });
}

#[test]
fn checkpoint_decoding_allocates_within_the_bound() {
    within_bound("checkpoint", 400, cbor("checkpoint"), Vec::len, |b| {
        disk::scratch(|d| disk::checkpoint(b, d))
    });
}

/// A length of 2^64 − 1 items, and a byte string of 2^62, at the top and
/// inside a real record: refused within the bound (the constant part).
#[test]
fn crafted_lengths_allocate_nothing_for_what_is_not_there() {
    let _one = ONE.lock().unwrap_or_else(|p| p.into_inner());
    let real = &disk::corpus("checkpoint")[0].1;
    let mut inputs: Vec<Vec<u8>> = Vec::new();
    for head in [0x9bu8, 0xbb, 0x5b, 0x7b] {
        let mut top = vec![head];
        top.extend(u64::MAX.to_be_bytes());
        top.extend(&real[1..]);
        inputs.push(top);
        for at in (1..real.len()).step_by(7) {
            let mut inner = real[..at].to_vec();
            inner.push(head);
            inner.extend((1u64 << 62).to_be_bytes());
            inner.extend(&real[at..]);
            inputs.push(inner);
        }
    }
    let mut worst = 0;
    for b in &inputs {
        let p = peak_of(|| disk::scratch(|d| disk::checkpoint(b, d)));
        assert!(p <= bound(b.len()), "{p} bytes for {} input bytes", b.len());
        worst = worst.max(p);
    }
    println!(
        "crafted lengths: {} inputs, peak {worst} bytes at most",
        inputs.len()
    );
}

#[test]
fn trajectory_reading_allocates_within_the_bound() {
    within_bound("trajectory", 300, csv("trajectory"), Vec::len, |b| {
        disk::trajectory(b)
    });
}

#[test]
fn best_params_parsing_allocates_within_the_bound() {
    within_bound("best-params", 300, csv("best-params"), Vec::len, |b| {
        disk::best_params(b)
    });
}

#[test]
fn readings_allocate_within_the_bound() {
    within_bound("readings", 300, csv("readings"), Vec::len, |b| {
        disk::scratch(|d| disk::readings(b, d))
    });
}

#[test]
fn results_folders_allocate_within_the_bound() {
    let inputs =
        (prop::sample::select(&["biped", "function"][..]), 0usize..4).prop_flat_map(|(kind, i)| {
            let files = disk::corpus(&format!("results-folder/{kind}"));
            let i = i % files.len();
            let name = files[i].0.clone();
            (
                Just(kind),
                Just(name),
                disk::mutated(vec![files[i].clone()]),
            )
        });
    within_bound(
        "results-folder",
        60,
        inputs,
        |(_, _, b)| b.len(),
        |(kind, which, b)| disk::scratch(|d| disk::results_folder(kind, which, b, d)),
    );
}

#[test]
fn merge_inputs_allocate_within_the_bound() {
    let files = disk::merge_files();
    let n = files.len();
    let all = files.clone();
    let inputs = (0..n).prop_flat_map(move |i| {
        let one = vec![(files[i].1.clone(), files[i].2.clone())];
        (Just(i), disk::mutated(one))
    });
    within_bound(
        "merge",
        60,
        inputs,
        |(_, b)| b.len(),
        |(i, b)| disk::scratch(|d| disk::merge(&all, *i, b, d)),
    );
}
