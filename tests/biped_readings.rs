//! Each robot reading (docs/interpretations/biped.md) changes what it should (small, seeded,
//! in-process episodes of a few seconds).
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)
use nepso::biped::{BipedConfig, BipedProblem, FallCriterion, Outcome};
use nepso::cpg::table12::Table12Mapping;

/// A vector with every amplitude zero and the given sagittal offsets
/// (hip pitch, knee, ankle pitch, rad): a static posture.
fn posture(p: &BipedProblem, hip2: f64, knee: f64, ankle2: f64) -> Vec<f64> {
    let s = p.space();
    let mut x = vec![0.0; s.specs().len()];
    x[s.index("center_tau1").unwrap()] = 0.1;
    for g in [
        "gamma_hip",
        "gamma_hip2",
        "gamma_knee",
        "gamma_ankle1",
        "gamma_ankle2",
    ] {
        x[s.index(g).unwrap()] = 0.5;
    }
    x[s.index("hip2_offset").unwrap()] = hip2;
    x[s.index("knee_offset").unwrap()] = knee;
    x[s.index("ankle2_offset").unwrap()] = ankle2;
    x
}

fn base(t_pre: f64) -> BipedConfig {
    let mut c = BipedConfig {
        isolate: false,
        ..Default::default()
    };
    c.sim.t_pre = t_pre;
    c
}

fn run(cfg: BipedConfig, x: impl Fn(&BipedProblem) -> Vec<f64>) -> Outcome {
    let p = BipedProblem::new(cfg).unwrap();
    let v = x(&p);
    p.outcome_in_process(&v, None)
}

// Knee bent 0.8 rad with hip and ankle pitch 0.4: the hip drops about
// 17 mm, more than the default 11 mm standing margin, less than 41 mm.
fn crouch(p: &BipedProblem) -> Vec<f64> {
    posture(p, 0.4, -0.8, 0.4)
}

#[test]
fn a_larger_torso_margin_keeps_a_bent_knee_stance_up() {
    let low = run(base(2.0), crouch);
    assert_eq!(low.tag, "eq27", "{low:?}");
    let mut c = base(2.0);
    c.model.torso_above_hip = 0.05;
    let high = run(c, crouch);
    assert_eq!(high.tag, "eq28", "{high:?}");
    // Straight legs stand under both.
    assert_eq!(run(base(2.0), |p| posture(p, 0.0, 0.0, 0.0)).tag, "eq28");
}

#[test]
fn the_stay_up_and_move_reading_scores_standing_by_eq27() {
    let stand = |p: &BipedProblem| posture(p, 0.0, 0.0, 0.0);
    let nominal = run(base(2.0), stand);
    assert_eq!(nominal.tag, "eq28");
    let mut c = base(2.0);
    c.fitness.eq28_min_forward = Some(0.1);
    let moved = run(c, stand);
    assert_eq!(moved.tag, "eq27", "{moved:?}");
    // Eq. 27 with T_f = T_pre = 2 s and no forward motion: about 2.
    assert!((moved.value - 2.0).abs() < 0.2, "{moved:?}");
}

#[test]
fn any_link_falls_no_later_than_the_torso_and_hip_is_checked() {
    let mut c = base(2.0);
    let torso = run(c.clone(), crouch);
    c.sim.fall = FallCriterion::AnyLink;
    let any = run(c.clone(), crouch);
    let (tt, ta) = (
        torso.measurements.unwrap().t_f,
        any.measurements.unwrap().t_f,
    );
    assert!(ta <= tt, "any_link {ta} torso {tt}");
    c.sim.fall = FallCriterion::Hip;
    let hip = run(c, crouch);
    assert_eq!(hip.tag, "eq27", "{hip:?}");
    // A y_stable the hip cannot satisfy is a clear error naming the field.
    let mut bad = base(1.0);
    bad.sim.fall = FallCriterion::Hip;
    bad.model.torso_above_hip = 0.0;
    bad.sim.y_stable = 0.262;
    let e = BipedProblem::new(bad).err().expect("rejected").to_string();
    assert!(e.contains("sim.y_stable") || e.contains("sim.fall"), "{e}");
}

#[test]
fn a_start_up_ramp_delays_the_fall_of_a_deep_crouch() {
    let deep = |p: &BipedProblem| posture(p, 1.0, -2.0, 1.0);
    let now = run(base(2.0), deep);
    let mut c = base(2.0);
    c.control.ramp = 1.0;
    let ramped = run(c, deep);
    let (a, b) = (
        now.measurements.unwrap().t_f,
        ramped.measurements.unwrap().t_f,
    );
    assert_eq!(now.tag, "eq27");
    assert!(b > a, "ramped fall {b} s, unramped {a} s");
}

#[test]
fn warm_up_and_initial_state_change_an_oscillating_episode() {
    // Table 12 under c x pi: its joint oscillators oscillate.
    let x = |p: &BipedProblem| Table12Mapping::CTimesPi.vector(p.space());
    let a = run(base(1.0), x).measurements.unwrap();
    let mut c = base(1.0);
    c.cpg.warmup = 0.5;
    let b = run(c, x).measurements.unwrap();
    assert_ne!(a.torso_x.to_bits(), b.torso_x.to_bits());
    let mut c = base(1.0);
    c.cpg.initial_x = 1.0;
    let d = run(c, x).measurements.unwrap();
    assert_ne!(a.torso_x.to_bits(), d.torso_x.to_bits());
}

#[test]
fn out_of_range_readings_name_their_field() {
    type Edit = Box<dyn Fn(&mut BipedConfig)>;
    let cases: Vec<(&str, Edit)> = vec![
        ("control.ramp", Box::new(|c| c.control.ramp = -1.0)),
        ("cpg.warmup", Box::new(|c| c.cpg.warmup = f64::NAN)),
        ("robust.rel", Box::new(|c| c.robust.rel = 2.0)),
        (
            "robust.quantile",
            Box::new(|c| c.robust.quantile = f64::NAN),
        ),
        (
            "fitness.eq28_min_forward",
            Box::new(|c| c.fitness.eq28_min_forward = Some(f64::INFINITY)),
        ),
        ("sim.dt", Box::new(|c| c.sim.dt = 0.011)),
    ];
    for (field, f) in cases {
        let mut c = base(1.0);
        f(&mut c);
        let e = BipedProblem::new(c).err().expect(field).to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
    // dt = 10 ms, the coarsest allowed, is accepted.
    let mut c = base(1.0);
    c.sim.dt = 0.01;
    assert!(BipedProblem::new(c).is_ok());
}
