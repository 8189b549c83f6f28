//! One run of one method as a single object: the solver, its state and its
//! random stream, driven by `ask`/`tell` with every misuse reported as an
//! error instead of a panic, and saved to / restored from bytes.
//!
//! This is what a caller outside the experiment runner needs (the Python
//! bindings in `python/`, or a Rust program with its own evaluation loop).
//! It adds no algorithm: [`Session::ask`] and [`Session::tell`] are the
//! [`Solver`]'s, so a session seeded like the runner seeds run `r` of a
//! method (`SearchRng::seed_from_u64(nepso::seed::run_seed(seed, name, r))`)
//! visits the same positions and reaches the same best values.
//!
//! ```
//! use nepso::optim::session::Session;
//! use nepso::optim::{Algorithm, Bounds, Direction, MethodConfig, SwarmOptions};
//! use nepso::seed::run_rng;
//!
//! let method = MethodConfig::table5(Algorithm::Nepso);
//! let bounds = Bounds::uniform(3, -5.0, 5.0).unwrap();
//! let rng = run_rng(1, &method.name, 0);
//! let mut s = Session::new(method, SwarmOptions::default(), bounds, Direction::Minimize, rng)
//!     .unwrap();
//! while !s.is_done() {
//!     let xs = s.ask().unwrap();
//!     let values: Vec<f64> = xs.iter().map(|x| x.iter().map(|v| v * v).sum()).collect();
//!     s.tell(&values).unwrap();
//! }
//! let bytes = s.to_bytes();
//! let again = Session::from_bytes(&bytes).unwrap();
//! assert_eq!(again.best_value(), s.best_value());
//! ```
//!
//! [`Session::with_defaults`] is the short way: Table 5's parameters and the
//! paper-fit profile ([`Profile::default`]), as the Python package does.
//!
//! ```
//! use nepso::optim::session::Session;
//! use nepso::optim::{Algorithm, Bounds, Direction, Profile};
//! use nepso::seed::SearchRng;
//! use rand::SeedableRng;
//!
//! let bounds = Bounds::uniform(10, -600.0, 600.0).unwrap();
//! let rng = SearchRng::seed_from_u64(1);
//! let s = Session::with_defaults(Algorithm::Nepso, bounds, Direction::Minimize, rng).unwrap();
//! assert_eq!((s.method().swarm, s.method().k, s.method().m), (30, Some(10), Some(300)));
//! assert_eq!(Profile::identify(s.options()), Some(Profile::PaperFit));
//! ```

use super::build::{build_solver, err, ConfigError};
use super::config::{Algorithm, MethodConfig};
use super::limits;
use super::options::SwarmOptions;
use super::problem::{Bounds, Direction, Evaluation};
use super::profile::Profile;
use super::solver::{Solver, SolverState};
use crate::seed::SearchRng;
use serde::{Deserialize, Serialize};

/// Why a session call was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SessionError {
    /// The method or interpretation is invalid (the scenario's message).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// `ask` was called while the positions of the previous `ask` have not
    /// been told yet.
    #[error("ask called twice: tell the {pending} values of the previous ask first")]
    AskPending {
        /// Rows of the pending ask.
        pending: usize,
    },
    /// `tell` without a pending `ask`.
    #[error("tell called without a pending ask")]
    TellWithoutAsk,
    /// `tell` got a different number of values than `ask` returned rows.
    #[error("tell expects {expected} values (one per row of the last ask), got {got}")]
    WrongCount {
        /// Rows of the pending ask.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// `ask` after the budget is used up.
    #[error("the generation budget is used up (the run is done)")]
    Done,
    /// Bytes that are not a saved session of this version.
    #[error("not a saved nepso session: {0}")]
    Decode(String),
}

/// What [`Session::to_bytes`] writes (CBOR, as the runner's checkpoints,
/// so every `f64` and the random stream's position survive exactly).
#[derive(Serialize, Deserialize)]
struct Saved {
    format: u32,
    method: MethodConfig,
    options: SwarmOptions,
    bounds: Bounds,
    direction: Direction,
    state: SolverState,
    rng: SearchRng,
    pending: Option<usize>,
}

const FORMAT: u32 = 1;

/// One run: solver, state, random stream, and the pending ask.
pub struct Session {
    method: MethodConfig,
    options: SwarmOptions,
    bounds: Bounds,
    direction: Direction,
    solver: Box<dyn Solver>,
    state: SolverState,
    rng: SearchRng,
    pending: Option<usize>,
    /// The rows of the last ask, flat (reused: no allocation per ask).
    asked: Vec<f64>,
    /// The evaluations of a tell (reused).
    told: Vec<Evaluation>,
}

impl Session {
    /// Build the solver and its initial state; `rng` is used for `init` and
    /// then for every `ask` and `tell`, as in the experiment runner
    /// (independent seeding).
    ///
    /// The sizes are checked against the library's maxima and the machine's
    /// memory first ([`super::limits`]), so a bad size is an error that
    /// names the field, never a failed allocation.
    pub fn new(
        method: MethodConfig,
        options: SwarmOptions,
        bounds: Bounds,
        direction: Direction,
        rng: SearchRng,
    ) -> Result<Self, SessionError> {
        Self::start(method, options, bounds, direction, None, rng)
    }

    /// [`Session::new`] with the initial swarm drawn from `init` instead of
    /// `rng`: a scenario's paired seeding (`experiment.seeding =
    /// "paired"`), where `init` is
    /// `SearchRng::seed_from_u64(nepso::seed::init_seed(seed, run, swarm, lower, upper))`
    /// and `rng` the method's run stream.
    pub fn with_initial_stream(
        method: MethodConfig,
        options: SwarmOptions,
        bounds: Bounds,
        direction: Direction,
        init: SearchRng,
        rng: SearchRng,
    ) -> Result<Self, SessionError> {
        Self::start(method, options, bounds, direction, Some(init), rng)
    }

    /// `algorithm` as the paper sets it up: Table 5's parameters
    /// ([`MethodConfig::paper`]) under the default profile, paper-fit,
    /// labelled as in the scenario files ("NEPSO", ...).
    pub fn with_defaults(
        algorithm: Algorithm,
        bounds: Bounds,
        direction: Direction,
        rng: SearchRng,
    ) -> Result<Self, SessionError> {
        let profile = Profile::default();
        let method = MethodConfig::paper(algorithm, profile);
        Self::new(method, profile.options(), bounds, direction, rng)
    }

    fn start(
        method: MethodConfig,
        options: SwarmOptions,
        bounds: Bounds,
        direction: Direction,
        init: Option<SearchRng>,
        mut rng: SearchRng,
    ) -> Result<Self, SessionError> {
        // build_solver checks the method's own maxima; the box's dimension
        // and the memory are only known here.
        let solver = build_solver(&method, &options)?;
        check_size(&method, &options, bounds.dim())?;
        let state = match init {
            Some(mut init) => solver.init(&bounds, direction, &mut init),
            None => solver.init(&bounds, direction, &mut rng),
        };
        Ok(Session {
            method,
            options,
            bounds,
            direction,
            solver,
            state,
            rng,
            pending: None,
            asked: Vec::new(),
            told: Vec::new(),
        })
    }

    /// The positions to evaluate next (as many rows as the solver asks for).
    pub fn ask(&mut self) -> Result<Vec<Vec<f64>>, SessionError> {
        let dim = self.bounds.dim();
        Ok(self
            .ask_flat()?
            .chunks_exact(dim)
            .map(<[f64]>::to_vec)
            .collect())
    }

    /// [`Session::ask`] as one flat slice, row after row (`bounds().dim()`
    /// values each), in a buffer the session reuses: no allocation per ask.
    pub fn ask_flat(&mut self) -> Result<&[f64], SessionError> {
        if let Some(pending) = self.pending {
            return Err(SessionError::AskPending { pending });
        }
        if self.is_done() {
            return Err(SessionError::Done);
        }
        let rows = self
            .solver
            .ask_into(&mut self.state, &mut self.rng, &mut self.asked);
        self.pending = Some(rows);
        Ok(&self.asked)
    }

    /// The values of the rows of the last `ask`, in order.
    pub fn tell(&mut self, values: &[f64]) -> Result<(), SessionError> {
        let mut told = std::mem::take(&mut self.told);
        told.clear();
        told.extend(values.iter().map(|v| Evaluation::new(*v)));
        let result = self.tell_evaluations(&told);
        self.told = told;
        result
    }

    /// [`Session::tell`] with tagged evaluations.
    pub fn tell_evaluations(&mut self, evaluations: &[Evaluation]) -> Result<(), SessionError> {
        let expected = self.pending.ok_or(SessionError::TellWithoutAsk)?;
        if evaluations.len() != expected {
            return Err(SessionError::WrongCount {
                expected,
                got: evaluations.len(),
            });
        }
        self.solver
            .tell(&mut self.state, evaluations, &mut self.rng);
        self.pending = None;
        Ok(())
    }

    /// Whether the budget is used up.
    pub fn is_done(&self) -> bool {
        self.solver.is_done(&self.state)
    }

    /// Rows of the pending ask, if any.
    pub fn pending(&self) -> Option<usize> {
        self.pending
    }

    /// The solver state (counters, best so far, algorithm state).
    pub fn state(&self) -> &SolverState {
        &self.state
    }

    /// The method.
    pub fn method(&self) -> &MethodConfig {
        &self.method
    }

    /// The interpretation options.
    pub fn options(&self) -> &SwarmOptions {
        &self.options
    }

    /// The search box.
    pub fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    /// Minimise or maximise.
    pub fn direction(&self) -> Direction {
        self.direction
    }

    /// Generations completed.
    pub fn generation(&self) -> usize {
        self.state.progress.generation
    }

    /// Evaluations told so far.
    pub fn evaluations(&self) -> usize {
        self.state.progress.evaluations
    }

    /// The best value so far (`None` before the first tell).
    pub fn best_value(&self) -> Option<f64> {
        self.state
            .progress
            .best
            .as_ref()
            .map(|b| b.evaluation.value)
    }

    /// The best position so far (`None` before the first tell).
    pub fn best_position(&self) -> Option<&[f64]> {
        self.state
            .progress
            .best
            .as_ref()
            .map(|b| b.position.as_slice())
    }

    /// Everything needed to continue the run exactly, as bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let saved = Saved {
            format: FORMAT,
            method: self.method.clone(),
            options: self.options.clone(),
            bounds: self.bounds.clone(),
            direction: self.direction,
            state: self.state.clone(),
            rng: self.rng.clone(),
            pending: self.pending,
        };
        let mut out = Vec::new();
        ciborium::into_writer(&saved, &mut out).expect("writing CBOR to memory cannot fail");
        out
    }

    /// A session saved by [`Session::to_bytes`]; continuing it gives the
    /// same numbers as continuing the original.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, SessionError> {
        let saved: Saved =
            ciborium::from_reader(bytes).map_err(|e| SessionError::Decode(e.to_string()))?;
        if saved.format != FORMAT {
            return Err(SessionError::Decode(format!(
                "format {} (this version reads {FORMAT})",
                saved.format
            )));
        }
        let solver = build_solver(&saved.method, &saved.options)?;
        check_size(&saved.method, &saved.options, saved.bounds.dim())?;
        // The state must be the kind this solver drives, or ask/tell would
        // panic on a foreign state.
        let expected = solver.init(
            &saved.bounds,
            saved.direction,
            &mut saved.rng.clone(), // a throw-away copy: only the kind is compared
        );
        if std::mem::discriminant(&expected.inner) != std::mem::discriminant(&saved.state.inner) {
            return Err(SessionError::Decode(
                "the solver state does not belong to the saved method".into(),
            ));
        }
        Ok(Session {
            method: saved.method,
            options: saved.options,
            bounds: saved.bounds,
            direction: saved.direction,
            solver,
            state: saved.state,
            rng: saved.rng,
            pending: saved.pending,
            asked: Vec::new(),
            told: Vec::new(),
        })
    }
}

/// The dimension's maximum and the memory of one run, against the
/// machine's (the scenario check adds the jobs that run at once).
fn check_size(
    method: &MethodConfig,
    options: &SwarmOptions,
    dim: usize,
) -> Result<(), ConfigError> {
    limits::check_dimension(dim).map_err(|msg| err(method, "dimension", msg))?;
    let asks = options.total_asks(method.generations);
    if let Some((field, msg)) = limits::memory_over(method, dim, asks) {
        return Err(err(method, field, msg));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::functions::by_name;
    use crate::optim::{run_to_end, Algorithm};
    use crate::seed::run_rng;

    fn session(alg: Algorithm) -> Session {
        let mut m = MethodConfig::table5(alg);
        m.generations = 12;
        let b = Bounds::uniform(4, -400.0, 400.0).unwrap();
        Session::new(
            m.clone(),
            SwarmOptions::default(),
            b,
            Direction::Minimize,
            run_rng(3, &m.name, 1),
        )
        .unwrap()
    }

    #[test]
    fn same_numbers_as_run_to_end_and_after_a_round_trip() {
        let f = by_name("griewank-paper", 4).unwrap();
        for alg in Algorithm::ALL {
            let mut s = session(alg);
            let solver = build_solver(s.method(), &SwarmOptions::default()).unwrap();
            let mut rng = run_rng(3, &s.method().name, 1);
            let reference = run_to_end(solver.as_ref(), f.as_ref(), &mut rng, |_| {});
            let mut half = 0;
            while !s.is_done() {
                let xs = s.ask().unwrap();
                if half == 5 {
                    // Save between ask and tell: the pending ask survives.
                    s = Session::from_bytes(&s.to_bytes()).unwrap();
                }
                let v: Vec<f64> = xs.iter().map(|x| f.cost(x)).collect();
                s.tell(&v).unwrap();
                half += 1;
                if half == 7 {
                    s = Session::from_bytes(&s.to_bytes()).unwrap();
                }
            }
            assert_eq!(s.state(), &reference, "{alg:?}");
        }
    }

    #[test]
    fn misuse_is_an_error_not_a_panic() {
        let mut s = session(Algorithm::Canonical);
        assert_eq!(s.tell(&[1.0]), Err(SessionError::TellWithoutAsk));
        let xs = s.ask().unwrap();
        assert!(matches!(s.ask(), Err(SessionError::AskPending { .. })));
        assert_eq!(
            s.tell(&[1.0]),
            Err(SessionError::WrongCount {
                expected: xs.len(),
                got: 1
            })
        );
        s.tell(&vec![f64::NAN; xs.len()]).unwrap();
        while !s.is_done() {
            let n = s.ask().unwrap().len();
            s.tell(&vec![0.5; n]).unwrap();
        }
        assert_eq!(s.ask().err(), Some(SessionError::Done));
        assert!(matches!(
            Session::from_bytes(b"junk"),
            Err(SessionError::Decode(_))
        ));
        let mut m = MethodConfig::table5(Algorithm::Nepso);
        m.k = None;
        let e = Session::new(
            m,
            SwarmOptions::default(),
            Bounds::uniform(2, 0.0, 1.0).unwrap(),
            Direction::Minimize,
            run_rng(1, "x", 0),
        )
        .err()
        .unwrap();
        assert!(e.to_string().contains("field `k`"), "{e}");
    }

    fn start(m: MethodConfig, dim: usize) -> Result<Session, SessionError> {
        Session::new(
            m,
            SwarmOptions::default(),
            Bounds::uniform(dim, -1.0, 1.0).unwrap(),
            Direction::Minimize,
            run_rng(1, "x", 0),
        )
    }

    #[test]
    fn sizes_above_the_limits_are_errors_naming_the_field() {
        let field = |r: Result<Session, SessionError>| match r {
            Err(SessionError::Config(e)) => (e.field, e.message),
            Err(e) => panic!("not a configuration error: {e}"),
            Ok(_) => panic!("accepted"),
        };
        let mut m = MethodConfig::table5(Algorithm::Canonical);
        m.swarm = 1_000_000_000_000;
        let (f, msg) = field(start(m, 3));
        assert_eq!(f, "swarm");
        assert!(msg.contains("above the maximum 1000000"), "{msg}");
        let mut m = MethodConfig::table5(Algorithm::Canonical);
        m.generations = 1_000_000_000_000_000;
        assert_eq!(field(start(m, 3)).0, "generations");
        let m = MethodConfig::table5(Algorithm::Variant3);
        assert_eq!(field(start(m, limits::MAX_DIMENSION + 1)).0, "dimension");
        if limits::machine_memory().is_some_and(|b| b < 4e12) {
            let mut m = MethodConfig::table5(Algorithm::Canonical);
            m.swarm = limits::MAX_SWARM;
            let (f, msg) = field(start(m, limits::MAX_DIMENSION));
            assert_eq!(f, "swarm");
            assert!(msg.contains("of memory"), "{msg}");
        }
    }

    #[test]
    fn with_defaults_is_table5_under_paper_fit_and_the_initial_stream_is_paired_seeding() {
        use crate::optim::start::{start_job, Seeding};
        use rand::SeedableRng;
        let f = by_name("griewank", 5).unwrap();
        let s = Session::with_defaults(
            Algorithm::Nepso,
            f.bounds().clone(),
            Direction::Minimize,
            SearchRng::seed_from_u64(1),
        )
        .unwrap();
        assert_eq!(
            s.method(),
            &MethodConfig::paper(Algorithm::Nepso, Profile::PaperFit)
        );
        assert_eq!(s.options(), &Profile::PaperFit.options());
        // A paired run: the initial swarm from init_seed, the rest from the
        // run stream, exactly as the runner starts job (seed 9, run 2).
        let method = MethodConfig::paper(Algorithm::Nepso, Profile::PaperFit);
        let options = Profile::PaperFit.options();
        let b = f.bounds().clone();
        let solver = build_solver(&method, &options).unwrap();
        let (mut state, mut rng) =
            start_job(solver.as_ref(), f.as_ref(), &method, Seeding::Paired, 9, 2);
        let init = crate::seed::init_rng(9, 2, method.swarm, b.lower(), b.upper());
        let rng_s = run_rng(9, &method.name, 2);
        let mut s =
            Session::with_initial_stream(method, options, b, Direction::Minimize, init, rng_s)
                .unwrap();
        assert_eq!(s.state(), &state);
        while !s.is_done() {
            let xs = s.ask().unwrap();
            let v: Vec<f64> = xs.iter().map(|x| f.cost(x)).collect();
            s.tell(&v).unwrap();
            let ys = solver.ask(&mut state, &mut rng);
            assert_eq!(xs, ys);
            let e: Vec<Evaluation> = ys.iter().map(|y| Evaluation::new(f.cost(y))).collect();
            solver.tell(&mut state, &e, &mut rng);
        }
        assert_eq!(s.state(), &state);
    }
}
