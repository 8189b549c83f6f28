//! The joint-error guard `sim.joint_separation_limit`: a coarse step that
//! lets the links come apart is a failure under the guard, not a gait.
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)
use nepso::biped::{BipedConfig, BipedProblem, Outcome};

/// Canonical PSO's best vector of the screen reading `sim.dt=0.01@paper-fit`
/// (results/cpg-study/full-screen/readings/sim.dt=0.01@paper-fit/best-params.csv,
/// run 0). At dt = 10 ms it scores 170.8 in eq. 28 because its knees and
/// ankles come apart by metres (docs/study-cpg.md); at dt = 1 ms it falls
/// within 0.03 s.
const EXPLODING: [(&str, f64); 26] = [
    ("center_tau1", 0.12939320025802373),
    ("center_c", 4.398969518754233),
    ("center_u01", 0.2755778213988668),
    ("hip_c", 0.5285961920274665),
    ("hip_left", 0.4075565688207986),
    ("hip_right", -0.24018043934989075),
    ("hip2_c", 4.53187701221409),
    ("hip2_left", -0.23099269477242818),
    ("hip2_right", -0.06803610519824),
    ("hip2_offset", 0.028888042500522904),
    ("knee_c", 0.5994759492462086),
    ("knee_left", -0.06445193521819981),
    ("knee_right", -0.7059938284797486),
    ("knee_offset", -1.125451046773899),
    ("ankle1_c", 0.09721611087232374),
    ("ankle1_left", -0.8753616673829656),
    ("ankle1_right", -0.3994538401816423),
    ("ankle2_c", 1.6512825087531238),
    ("ankle2_left", 0.6215447239702536),
    ("ankle2_right", -0.9606382622301815),
    ("ankle2_offset", 0.24389356910397408),
    ("gamma_hip", 0.8373852328895348),
    ("gamma_hip2", 0.4898141438034468),
    ("gamma_knee", 0.2815108366899202),
    ("gamma_ankle1", 0.8256358987921392),
    ("gamma_ankle2", 0.47010457083003143),
];

fn outcome(dt: f64, t_pre: f64, limit: f64) -> Outcome {
    let mut c = BipedConfig {
        isolate: false,
        ..Default::default()
    };
    c.sim.dt = dt;
    c.sim.t_pre = t_pre;
    c.sim.joint_separation_limit = limit;
    let p = BipedProblem::new(c).unwrap();
    let s = p.space();
    let mut x = vec![0.0; s.specs().len()];
    for (name, v) in EXPLODING {
        x[s.index(name).unwrap()] = v;
    }
    p.outcome_in_process(&x, None)
}

#[test]
fn a_coarse_step_that_comes_apart_fails_under_the_guard() {
    // Without the guard (the default) the exploded episode is scored as
    // before; the links are metres apart by t = 0.5 s.
    let free = outcome(0.01, 1.0, 0.0);
    assert!(!free.tag.starts_with("failed"), "{free:?}");
    let guarded = outcome(0.01, 1.0, 0.01);
    assert_eq!(guarded.tag, "failed:separated", "{guarded:?}");
    assert!(guarded.measurements.is_none());
    let msg = guarded.error.unwrap();
    assert!(msg.contains("joints came apart"), "{msg}");
}

#[test]
fn at_one_millisecond_the_guard_changes_nothing() {
    // The same vector at dt = 1 ms falls within 0.03 s with its joints
    // intact: the guard must not fire, and the outcome is bit-identical.
    let free = outcome(0.001, 1.0, 0.0);
    let guarded = outcome(0.001, 1.0, 0.01);
    assert_eq!(free.tag, guarded.tag);
    assert_eq!(free.value.to_bits(), guarded.value.to_bits());
}

#[test]
fn a_negative_limit_is_refused_with_its_field() {
    let mut c = BipedConfig::default();
    c.sim.joint_separation_limit = -1.0;
    let (field, _) = c.validate().unwrap_err();
    assert_eq!(field, "sim.joint_separation_limit");
}

#[test]
fn the_default_guard_is_not_written_so_hashes_stay() {
    let text = toml::to_string(&BipedConfig::default()).unwrap();
    assert!(!text.contains("joint_separation_limit"), "{text}");
}
