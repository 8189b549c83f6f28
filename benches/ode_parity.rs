//! Rust wrapper vs ODE's C API on the same scenes, interleaved in one
//! process: alternating batches (the order flips every repetition), median
//! time per step of each, and the ratio Rust/C (target <= 1.02): the
//! "Rust/C" column is the median of the paired per-repetition ratios (the
//! headline), "min/min" the ratio of the fastest batches. Also the
//! crash sandbox's overhead per call.
//!
//! Scene timings are this thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`),
//! so that other processes on a shared machine disturb them less; the
//! sandbox timings are wall time (they include a child process).
//!
//! Run: `cargo bench --bench ode_parity` (set `ODE_BENCH_REPS` for more
//! repetitions).

#[path = "../tests/support/scenes.rs"]
mod scenes;
use scenes::{box_on_plane, hinge_chain, legs11, Stepper, CHAIN_LINKS, LEGS11_BODIES};
use std::hint::black_box;
use std::time::Instant;

#[path = "support/cpu.rs"]
mod cpu;

use nepso_csrc::{nepso_ref_box_on_plane, nepso_ref_hinge_chain, nepso_ref_legs11};

#[derive(Clone, Copy)]
enum Scene {
    Box,
    Chain,
    Legs11,
}

fn run_rust(scene: Scene, stepper: Stepper, steps: usize) -> f64 {
    let r = match scene {
        Scene::Box => box_on_plane(stepper, steps),
        Scene::Chain => hinge_chain(stepper, steps),
        Scene::Legs11 => legs11(stepper, steps),
    }
    .expect("scene runs");
    r.states[0][2]
}

fn run_c(scene: Scene, stepper: Stepper, steps: usize) -> f64 {
    let mut out = vec![0.0f64; (15 * CHAIN_LINKS).max(13 * LEGS11_BODIES)];
    // SAFETY: `out` is large enough for any program's output; ODE is
    // initialised by nepso::ode::init() in main.
    unsafe {
        match scene {
            Scene::Box => nepso_ref_box_on_plane(stepper.c_code(), steps as i32, out.as_mut_ptr()),
            Scene::Chain => nepso_ref_hinge_chain(stepper.c_code(), steps as i32, out.as_mut_ptr()),
            Scene::Legs11 => nepso_ref_legs11(stepper.c_code(), steps as i32, out.as_mut_ptr()),
        }
    };
    out[2]
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn time_us_per_step(f: impl FnOnce() -> f64, steps: usize) -> f64 {
    let t = cpu::thread_cpu_seconds();
    black_box(f());
    (cpu::thread_cpu_seconds() - t) * 1e6 / steps as f64
}

fn main() {
    nepso::ode::init();
    let reps: usize = std::env::var("ODE_BENCH_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(41);
    let steps = 1000;
    let cases = [
        ("box_on_plane  dWorldStep       ", Scene::Box, Stepper::Step),
        (
            "box_on_plane  QuickStep(8)     ",
            Scene::Box,
            Stepper::Quick(8),
        ),
        (
            "hinge_chain   dWorldStep       ",
            Scene::Chain,
            Stepper::Step,
        ),
        (
            "hinge_chain   QuickStep(8)     ",
            Scene::Chain,
            Stepper::Quick(8),
        ),
        (
            "hinge_chain   QuickStep(20)    ",
            Scene::Chain,
            Stepper::Quick(20),
        ),
        (
            "legs11        dWorldStep       ",
            Scene::Legs11,
            Stepper::Step,
        ),
        (
            "legs11        QuickStep(8)     ",
            Scene::Legs11,
            Stepper::Quick(8),
        ),
        (
            "legs11        QuickStep(20)    ",
            Scene::Legs11,
            Stepper::Quick(20),
        ),
    ];
    println!(
        "ode_parity: {reps} interleaved repetitions of {steps} steps (dt = 1 ms) per case, \
         thread CPU time"
    );
    println!(
        "{:<32} {:>12} {:>12} {:>10} {:>10}",
        "scene / stepper", "Rust us/step", "C us/step", "Rust/C", "min/min"
    );
    let mut worst: f64 = 0.0;
    for (name, scene, stepper) in cases {
        // Warm-up, and a check that both sides agree bit for bit.
        nepso::ode::set_rand_seed(1);
        let a = run_rust(scene, stepper, steps);
        nepso::ode::set_rand_seed(1);
        let b = run_c(scene, stepper, steps);
        assert_eq!(a.to_bits(), b.to_bits(), "{name}: Rust and C disagree");
        let (mut rs, mut cs, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
        for rep in 0..reps {
            let (r, c) = if rep % 2 == 0 {
                let r = time_us_per_step(|| run_rust(scene, stepper, steps), steps);
                let c = time_us_per_step(|| run_c(scene, stepper, steps), steps);
                (r, c)
            } else {
                let c = time_us_per_step(|| run_c(scene, stepper, steps), steps);
                let r = time_us_per_step(|| run_rust(scene, stepper, steps), steps);
                (r, c)
            };
            rs.push(r);
            cs.push(c);
            ratios.push(r / c);
        }
        let rmin = rs.iter().cloned().fold(f64::INFINITY, f64::min);
        let cmin = cs.iter().cloned().fold(f64::INFINITY, f64::min);
        let (r, c, ratio) = (median(&mut rs), median(&mut cs), median(&mut ratios));
        worst = worst.max(ratio);
        println!(
            "{name:<32} {r:>12.3} {c:>12.3} {ratio:>10.4} {:>10.4}",
            rmin / cmin
        );
    }
    println!("worst median ratio Rust/C: {worst:.4} (target <= 1.02)");

    build_and_teardown();
    sandbox_overhead();
}

/// Building and tearing down each scene (0 steps), included above once per
/// batch.
fn build_and_teardown() {
    for (name, scene) in [
        ("box_on_plane", Scene::Box),
        ("hinge_chain", Scene::Chain),
        ("legs11", Scene::Legs11),
    ] {
        let (mut rs, mut cs) = (Vec::new(), Vec::new());
        for _ in 0..201 {
            rs.push(time_us_per_step(|| run_rust(scene, Stepper::Step, 0), 1));
            cs.push(time_us_per_step(|| run_c(scene, Stepper::Step, 0), 1));
        }
        println!(
            "build + teardown {name:<13} Rust {:8.2} us, C {:8.2} us",
            median(&mut rs),
            median(&mut cs)
        );
    }
}

/// Sandbox overhead: a trivial closure through fork vs in the process, and
/// on episode-sized jobs.
fn sandbox_overhead() {
    let calls = 200;
    let mut forked = Vec::new();
    for _ in 0..calls {
        let t = Instant::now();
        black_box(nepso::sandbox::isolated(|| black_box(42u64)).expect("child ok"));
        forked.push(t.elapsed().as_secs_f64() * 1e6);
    }
    let mut inproc = Vec::new();
    for _ in 0..calls {
        let t = Instant::now();
        black_box(nepso::sandbox::run_in_process(|| black_box(42u64)).expect("ok"));
        inproc.push(t.elapsed().as_secs_f64() * 1e6);
    }
    println!(
        "sandbox::isolated overhead per call (trivial closure, median of {calls}): \
         fork {:.1} us, in-process {:.3} us",
        median(&mut forked),
        median(&mut inproc)
    );
    // And on episode-sized jobs: legs11 for 250 and 2000 steps.
    for ep_steps in [250, 2000] {
        let episode = move || legs11(Stepper::Step, ep_steps).expect("runs").states[0][2];
        let (mut f_ep, mut i_ep) = (Vec::new(), Vec::new());
        for rep in 0..21 {
            let mut fork_once = || {
                let t = Instant::now();
                black_box(nepso::sandbox::isolated(episode).expect("child ok"));
                f_ep.push(t.elapsed().as_secs_f64() * 1e3);
            };
            let mut here_once = || {
                let t = Instant::now();
                black_box(nepso::sandbox::run_in_process(episode).expect("ok"));
                i_ep.push(t.elapsed().as_secs_f64() * 1e3);
            };
            if rep % 2 == 0 {
                fork_once();
                here_once();
            } else {
                here_once();
                fork_once();
            }
        }
        let (f, i) = (median(&mut f_ep), median(&mut i_ep));
        println!(
            "legs11 episode of {ep_steps} steps: isolated {f:.3} ms, in-process {i:.3} ms, \
             overhead {:.3} ms",
            f - i
        );
    }
}
