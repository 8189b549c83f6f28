//! Time per run of each method on Griewank-10D (eq. 25, the paper's Table 8
//! problem), 30 particles x 50 generations, measured side by side in one
//! process: the methods are interleaved, each round times a batch of runs
//! per method, and the medians over rounds are printed with the NEPSO /
//! canonical PSO ratio (the paper's is 19864.479 / 5599.437 = 3.55).
//!
//! `cargo bench --bench optimisers [-- rounds batch]`

use nepso::functions::by_name;
use nepso::optim::config::{Algorithm, EBest};
use nepso::optim::{build_solver, run_to_end, MethodConfig, Solver, SwarmOptions};
use nepso::seed::run_rng;
use std::hint::black_box;

/// CPU time of this thread in seconds. On a shared, loaded machine this is
/// far steadier than wall time (time spent waiting for a core is excluded).
fn thread_cpu_seconds() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; the clock id is a constant
    // that Linux supports.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    let mut args = std::env::args().skip(1).filter(|a| !a.starts_with('-'));
    let rounds: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(15);
    let batch: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(20);
    let problem = by_name("griewank-paper", 10).expect("griewank-paper exists");

    let default = SwarmOptions::default();
    let per_particle = SwarmOptions {
        e_best: EBest::PerParticle,
        ..SwarmOptions::default()
    };
    let mut methods: Vec<(String, Box<dyn Solver>)> = Vec::new();
    for alg in [
        Algorithm::Canonical,
        Algorithm::Variant1,
        Algorithm::Variant2,
        Algorithm::Variant3,
        Algorithm::Nepso,
        Algorithm::Cmaes,
        Algorithm::Random,
    ] {
        let m = MethodConfig::table5(alg);
        methods.push((
            m.name.clone(),
            build_solver(&m, &default).expect("table 5 is valid"),
        ));
    }
    let nepso = MethodConfig::table5(Algorithm::Nepso);
    methods.push((
        "NEPSO (e_best per particle)".into(),
        build_solver(&nepso, &per_particle).expect("valid"),
    ));

    let mut times: Vec<Vec<f64>> = vec![Vec::new(); methods.len()];
    let mut sink = 0.0;
    for round in 0..=rounds {
        for (j, (_, solver)) in methods.iter().enumerate() {
            let t = thread_cpu_seconds();
            for r in 0..batch {
                let mut rng = run_rng(7, "bench", r);
                let s = run_to_end(solver.as_ref(), problem.as_ref(), &mut rng, |_| {});
                sink += s.progress.best.map_or(0.0, |b| b.evaluation.value);
            }
            // Round 0 warms caches and the allocator; it is not recorded.
            if round > 0 {
                times[j].push((thread_cpu_seconds() - t) * 1e6 / batch as f64);
            }
        }
    }
    black_box(sink);

    println!(
        "Griewank-10D (eq. 25), 30 particles x 50 generations; thread CPU time, median of {rounds} rounds x {batch} runs"
    );
    let mut med = Vec::new();
    for (j, (name, _)) in methods.iter().enumerate() {
        let m = median(&mut times[j]);
        med.push(m);
        println!("  {name:<32} {m:>10.1} us/run");
    }
    let canonical = med[0];
    println!(
        "  ratio NEPSO / canonical PSO (default, e_best per swarm): {:.2}  (target <= 1.5; paper 3.55)",
        med[4] / canonical
    );
    println!(
        "  ratio NEPSO / canonical PSO (e_best per particle):       {:.2}",
        med[7] / canonical
    );
}
