//! The walking gait (scenarios/gaits/walker-es-seed3.toml), one 10 s
//! episode at dt = 1 ms: wall time of the full evaluation (CPG + PD + ODE),
//! simulated seconds per wall second (target >= 100), and Rust/C for the
//! same episode (target <= 1.03): the episode's torque sequence replayed
//! through the safe wrapper and through ODE's C API (csrc/biped_ref.c),
//! both recording every body's state after every step. Runs alternate
//! (order flipped every repetition); medians are printed.
//!
//! Run: `cargo bench --bench biped` (`BIPED_BENCH_REPS`, default 7). The
//! replays are `#[inline(never)]` so that `valgrind --tool=callgrind` can
//! count their instructions separately (load-independent Rust/C).

use nepso::biped::episode::{run_episode, run_episode_logged, world_settings};
use nepso::biped::model::Robot;
use nepso::biped::{BipedConfig, Stepper};
use nepso::cpg::{CpgParams, ParamSpace};
use nepso::experiment::param_file::{read_params, to_vector};
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

#[path = "support/cpu.rs"]
mod cpu;

use nepso_csrc::nepso_ref_biped;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

#[inline(never)]
fn rust_replay(cfg: &BipedConfig, log: &[[[f64; 2]; 6]], out: &mut Vec<f64>) -> f64 {
    let spec = cfg.model.spec();
    let mut r = Robot::build(&spec, &world_settings(cfg)).expect("builds");
    out.clear();
    for t in log {
        r.apply_joint_torques(t).expect("finite");
        match cfg.sim.stepper {
            Stepper::World => r.world.step(cfg.sim.dt),
            Stepper::Quick => r.world.quick_step(cfg.sim.dt, cfg.sim.quick_iterations),
        }
        .expect("steps");
        for b in &r.bodies {
            out.extend(r.world.body_state(*b));
        }
    }
    out[1]
}

#[inline(never)]
fn c_replay(
    cfg: &BipedConfig,
    flat: &[f64],
    torques: &[f64],
    steps: usize,
    out: &mut [f64],
) -> f64 {
    let quick = if cfg.sim.stepper == Stepper::Quick {
        cfg.sim.quick_iterations as i32
    } else {
        0
    };
    // SAFETY: inputs valid for their lengths; `out` holds steps * 7 * 13.
    let n = unsafe {
        nepso_ref_biped(
            flat.as_ptr(),
            flat.len() as i64,
            torques.as_ptr(),
            steps as i32,
            quick,
            cfg.sim.dt,
            out.as_mut_ptr(),
        )
    };
    assert!(n >= 0);
    out[1]
}

fn bench(label: &str, cfg: &BipedConfig, p: &CpgParams, reps: usize) {
    let mut log = Vec::new();
    let m = run_episode_logged(cfg, p, None, Some(&mut log)).expect("episode");
    let steps = log.len();
    let sim = steps as f64 * cfg.sim.dt;
    let spec = cfg.model.spec();
    let flat = spec.to_flat(&world_settings(cfg));
    let torques: Vec<f64> = log
        .iter()
        .flat_map(|t| t.iter().flatten().copied())
        .collect();
    let mut rbuf = Vec::with_capacity(steps * 7 * 13);
    let mut cbuf = vec![0.0; steps * 7 * 13];
    let (mut full, mut rr, mut cc) = (Vec::new(), Vec::new(), Vec::new());
    let (mut full_cpu, mut rr_cpu, mut cc_cpu) = (Vec::new(), Vec::new(), Vec::new());
    for rep in 0..reps {
        let mut time_full = || {
            let (t, u) = (Instant::now(), cpu::thread_cpu_seconds());
            black_box(run_episode(cfg, p, None).expect("episode"));
            full.push(t.elapsed().as_secs_f64());
            full_cpu.push(cpu::thread_cpu_seconds() - u);
        };
        time_full();
        let mut r = || {
            let (t, u) = (Instant::now(), cpu::thread_cpu_seconds());
            black_box(rust_replay(cfg, &log, &mut rbuf));
            rr.push(t.elapsed().as_secs_f64());
            rr_cpu.push(cpu::thread_cpu_seconds() - u);
        };
        let mut c = || {
            let (t, u) = (Instant::now(), cpu::thread_cpu_seconds());
            black_box(c_replay(cfg, &flat, &torques, steps, &mut cbuf));
            cc.push(t.elapsed().as_secs_f64());
            cc_cpu.push(cpu::thread_cpu_seconds() - u);
        };
        if rep % 2 == 0 {
            r();
            c();
        } else {
            c();
            r();
        }
    }
    assert!(
        rbuf.iter()
            .zip(&cbuf)
            .all(|(a, b)| a.to_bits() == b.to_bits()),
        "Rust and C differ"
    );
    let (f, r, c) = (median(&mut full), median(&mut rr), median(&mut cc));
    let (fu, ru, cu) = (
        median(&mut full_cpu),
        median(&mut rr_cpu),
        median(&mut cc_cpu),
    );
    println!(
        "{label}: episode {sim:.1} s simulated (stayed up: {}, torso_x {:.3} m), {reps} reps",
        m.stayed_up, m.torso_x
    );
    println!(
        "  full evaluation (CPG + PD + ODE): {:.1} ms wall, {:.1} simulated s per wall s, {:.2} us/step",
        f * 1e3,
        sim / f,
        f / steps as f64 * 1e6
    );
    println!(
        "  full evaluation, thread CPU time: {:.1} ms, {:.1} simulated s per CPU s",
        fu * 1e3,
        sim / fu
    );
    println!(
        "  torque replay (wall): Rust {:.1} ms, C {:.1} ms, Rust/C = {:.4}",
        r * 1e3,
        c * 1e3,
        r / c
    );
    println!(
        "  torque replay (thread CPU): Rust {:.1} ms, C {:.1} ms, Rust/C = {:.4}",
        ru * 1e3,
        cu * 1e3,
        ru / cu
    );
}

fn main() {
    nepso::ode::init();
    let reps: usize = std::env::var("BIPED_BENCH_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/gaits/walker-es-seed3.toml");
    let file = read_params(&path).expect("gait file");
    let cfg = file.config.expect("gait file has [biped]");
    let x = to_vector(&ParamSpace::new(cfg.tau1_range), &file.named).expect("complete");
    let p = ParamSpace::new(cfg.tau1_range).decode(&x);
    bench("walker, dWorldStep (default)", &cfg, &p, reps);
    let mut q = cfg.clone();
    q.sim.stepper = Stepper::Quick;
    bench("walker params, dWorldQuickStep 8 iterations", &q, &p, reps);
}
