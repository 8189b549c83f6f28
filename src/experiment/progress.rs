//! The terminal progress line of a run: method, run, generation, evaluations
//! per second, best so far, time left. Hidden when stderr is not a terminal
//! or with `--quiet`.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// A shared progress display over all jobs of a run (one bar, counted in
/// generations; the message shows the job that reported last).
pub(crate) struct Progress {
    bar: ProgressBar,
    start: Instant,
    evaluations: AtomicU64,
}

impl Progress {
    /// A display for `total` generations of which `done` are already finished
    /// (resumed jobs); hidden unless `enabled` and stderr is a terminal.
    pub(crate) fn new(total: u64, done: u64, enabled: bool) -> Self {
        let bar = if enabled && std::io::stderr().is_terminal() {
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            bar.set_style(
                ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:28.cyan/blue}] {pos}/{len} generations, {eta} left | {msg}",
                )
                .expect("a valid template")
                .progress_chars("=> "),
            );
            bar
        } else {
            ProgressBar::hidden()
        };
        bar.set_position(done);
        // Measure the rate from now on, not from the resumed generations.
        bar.reset_eta();
        Progress {
            bar,
            start: Instant::now(),
            evaluations: AtomicU64::new(0),
        }
    }

    /// A generation of a job finished.
    pub(crate) fn generation(
        &self,
        method: &str,
        run: usize,
        generation: usize,
        of: usize,
        new_evaluations: usize,
        best: f64,
    ) {
        let evals = self
            .evaluations
            .fetch_add(new_evaluations as u64, Ordering::Relaxed)
            + new_evaluations as u64;
        if self.bar.is_hidden() {
            return;
        }
        let secs = self.start.elapsed().as_secs_f64().max(1e-9);
        self.bar.inc(1);
        self.bar.set_message(format!(
            "{method} run {run} gen {generation}/{of} | {:.0} evals/s | best {best:.6e}",
            evals as f64 / secs
        ));
    }

    /// Remove the bar.
    pub(crate) fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
