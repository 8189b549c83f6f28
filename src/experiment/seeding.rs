//! What a job's numbers depend on, as a key: sweeps run each key once.
//! The seeds themselves are derived in [`crate::optim::start`].

use super::scenario::Scenario;
use crate::optim::config::effective_options;

pub use crate::optim::start::start_job;

/// Everything the runs of method `method` of `s` depend on, as one string:
/// the problem (and the robot), the seed block, the run count, the seeding,
/// the method, and the interpretation options its algorithm reads
/// ([`effective_options`]). Two cells with the same key give the same
/// numbers run for run (every run is a pure function of its key and run
/// index), so sweeps run each key once: an axis only NEPSO reads leaves the
/// PSOs' key unchanged.
pub fn job_key(s: &Scenario, method: usize) -> serde_json::Result<String> {
    let e = &s.experiment;
    let m = &s.methods[method];
    serde_json::to_string(&(
        &s.problem,
        &s.biped,
        e.seed,
        e.runs,
        e.seeding,
        m,
        effective_options(m.algorithm, &s.interpretation),
    ))
}
