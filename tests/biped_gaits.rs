//! The committed gait files do what the interpretations document says:
//! both walkers reach eq. 28 and walk forward for 10 s; Table 12 stands.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)
use nepso::biped::BipedProblem;
use nepso::experiment::param_file::{read_params, to_vector};
use std::path::Path;

fn run(name: &str) -> nepso::biped::Outcome {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios/gaits")
        .join(name);
    let f = read_params(&path).unwrap();
    let p = BipedProblem::new(f.config.unwrap_or_default()).unwrap();
    let x = to_vector(p.space(), &f.named).unwrap();
    p.outcome_in_process(&x, None)
}

#[test]
fn world_step_walker_walks() {
    let o = run("walker-es-seed3.toml");
    assert_eq!(o.tag, "eq28");
    let m = o.measurements.unwrap();
    assert!(m.stayed_up && m.torso_x > 1.2, "{m:?}");
    assert!(m.left_foot_x > 1.2 && m.right_foot_x > 1.2, "{m:?}");
    assert!((o.value - 46.451912211860936).abs() < 1e-9, "{}", o.value);
}

#[test]
fn quick_step_walker_walks() {
    let o = run("walker-quick-es-seed4.toml");
    assert_eq!(o.tag, "eq28");
    let m = o.measurements.unwrap();
    assert!(m.stayed_up && m.torso_x > 1.0, "{m:?}");
}

#[test]
fn table_12_stands_still() {
    let o = run("table12.toml");
    assert_eq!(o.tag, "eq28");
    let m = o.measurements.unwrap();
    assert!(m.torso_x.abs() < 0.01, "{m:?}");
}

#[test]
fn table_12_stands_still_on_the_paper_fit_robot() {
    // The paper-fit robot (model.inertia_radius = 0.005) does not make
    // Table 12 walk either (results/paper-fit/table12-replay/).
    let o = run("table12-paper-fit-robot.toml");
    assert_eq!(o.tag, "eq28");
    let m = o.measurements.unwrap();
    assert!(m.stayed_up && m.torso_x.abs() < 0.01, "{m:?}");
}
