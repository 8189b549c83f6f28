//! The biped built and driven through the safe wrapper and through ODE's C
//! API (csrc/biped_ref.c, same calls in the same order) gives bit-identical
//! trajectories for the same torque sequence: the walking gait's own.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)
use nepso::biped::episode::{run_episode_logged, world_settings};
use nepso::biped::model::Robot;
use nepso::biped::{BipedConfig, Stepper, Trajectory};
use nepso::cpg::ParamSpace;
use nepso::experiment::param_file::{read_params, to_vector};
use std::path::Path;

use nepso_csrc::nepso_ref_biped;

fn walker(t_pre: f64, stepper: Stepper) -> (BipedConfig, Vec<f64>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/gaits/walker-es-seed3.toml");
    let file = read_params(&path).unwrap();
    let named = file.named;
    let mut cfg = file.config.unwrap();
    cfg.sim.t_pre = t_pre;
    cfg.sim.stepper = stepper;
    let x = to_vector(&ParamSpace::new(cfg.tau1_range), &named).unwrap();
    (cfg, x)
}

fn check(stepper: Stepper, t_pre: f64) {
    let (cfg, x) = walker(t_pre, stepper);
    let p = ParamSpace::new(cfg.tau1_range).decode(&x);
    let mut traj = Trajectory::default();
    let mut log = Vec::new();
    run_episode_logged(&cfg, &p, Some(&mut traj), Some(&mut log)).unwrap();
    let steps = log.len();
    assert!(steps > 1000);
    let quick = if stepper == Stepper::Quick {
        cfg.sim.quick_iterations
    } else {
        0
    };

    // Rust replay of the logged torques.
    let spec = cfg.model.spec();
    let ws = world_settings(&cfg);
    let mut r = Robot::build(&spec, &ws).unwrap();
    let nb = spec.bodies.len();
    let mut rust = Vec::with_capacity(steps * nb * 13);
    for t in &log {
        r.apply_joint_torques(t).unwrap();
        match stepper {
            Stepper::World => r.world.step(cfg.sim.dt).unwrap(),
            Stepper::Quick => r.world.quick_step(cfg.sim.dt, quick).unwrap(),
        }
        for b in &r.bodies {
            rust.extend(r.world.body_state(*b));
        }
    }
    // The replay is the episode itself (row k + 1 is after step k).
    for (k, row) in traj.rows.iter().skip(1).enumerate() {
        let torso = &rust[k * nb * 13..k * nb * 13 + 3];
        for (a, b) in torso.iter().zip(&row.torso) {
            assert_eq!(a.to_bits(), b.to_bits(), "step {k}");
        }
    }

    // C replay.
    let flat = spec.to_flat(&ws);
    let torques: Vec<f64> = log
        .iter()
        .flat_map(|t| t.iter().flatten().copied())
        .collect();
    let mut c = vec![0.0f64; steps * nb * 13];
    // SAFETY: `flat` and `torques` are valid for their lengths (6 joints x
    // 2 doubles per step); `c` holds steps * bodies * 13 doubles.
    let contacts = unsafe {
        nepso_ref_biped(
            flat.as_ptr(),
            flat.len() as i64,
            torques.as_ptr(),
            steps as i32,
            quick as i32,
            cfg.sim.dt,
            c.as_mut_ptr(),
        )
    };
    assert!(
        contacts > 0,
        "C reference failed or saw no contact: {contacts}"
    );
    for (i, (a, b)) in rust.iter().zip(&c).enumerate() {
        assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "step {}, body {}, component {}: Rust {a} vs C {b}",
            i / (nb * 13),
            (i / 13) % nb,
            i % 13
        );
    }
}

#[test]
fn walking_gait_bit_identical_world_step() {
    check(Stepper::World, 3.0);
}

#[test]
fn walking_gait_bit_identical_quick_step() {
    check(Stepper::Quick, 2.0);
}
