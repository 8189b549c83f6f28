//! Probe (not a benchmark of record): time of the eq. (22) kernel alone.
use nepso::optim::nepso::{exp_nonpositive, Repository};
use nepso::optim::options::Bandwidth;
use rand::{Rng, SeedableRng};
#[path = "../benches/support/cpu.rs"]
mod cpu;
fn main() {
    let mut rng = nepso::seed::SearchRng::seed_from_u64(1);
    let dim: usize = std::env::var("PD")
        .map(|s| s.parse().unwrap())
        .unwrap_or(10);
    let mut repo = Repository::new(dim, 300);
    for _ in 0..300 {
        let x: Vec<f64> = (0..dim).map(|_| rng.random()).collect();
        repo.push(&x, rng.random::<f64>() * 100.0);
    }
    let mut q = Vec::new();
    repo.kernel_coefficients(Bandwidth::Fixed, 0.1, &mut q);
    let mut base = Vec::new();
    repo.prepare(&q, &mut base);
    let samples: Vec<f64> = (0..10 * dim).map(|_| rng.random()).collect();
    let mut scratch = Vec::new();
    let mut out = vec![0.0; 10];
    let reps = 20000;
    let t = cpu::thread_cpu_seconds();
    let mut sink = 0.0;
    for _ in 0..reps {
        repo.estimate_many(&samples, &q, &base, &mut scratch, &mut out);
        sink += out[0];
    }
    let dt = (cpu::thread_cpu_seconds() - t) / reps as f64;
    println!(
        "estimate_many K=10, M=300, d=10: {:.2} us ({sink})",
        dt * 1e6
    );
    let xs: Vec<f64> = (0..3000).map(|i| -(i as f64) * 0.1).collect();
    let mut ys = vec![0.0; 3000];
    let t = cpu::thread_cpu_seconds();
    for _ in 0..reps {
        for (y, &x) in ys.iter_mut().zip(&xs) {
            *y = exp_nonpositive(x);
        }
        sink += ys[7];
    }
    println!(
        "3000 exp_nonpositive: {:.2} us",
        (cpu::thread_cpu_seconds() - t) / reps as f64 * 1e6
    );
    let t = cpu::thread_cpu_seconds();
    for _ in 0..reps {
        for (y, &x) in ys.iter_mut().zip(&xs) {
            *y = x.exp();
        }
        sink += ys[7];
    }
    println!(
        "3000 f64::exp: {:.2} us {sink}",
        (cpu::thread_cpu_seconds() - t) / reps as f64 * 1e6
    );
}
