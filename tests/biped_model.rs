//! The robot model: Table 1 masses, standing geometry, joint sign
//! conventions, and that a robot with zero CPG amplitude stands.
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)
use nepso::biped::episode::{pd_torque, world_settings};
use nepso::biped::model::{body, GeomSpec, JointSpec, Robot};
use nepso::biped::{BipedConfig, BipedProblem};
use nepso::cpg::JOINTS;

#[test]
fn total_mass_is_table_1() {
    let cfg = BipedConfig::default();
    let spec = cfg.model.spec();
    let m: f64 = spec.bodies.iter().map(|b| b.mass).sum();
    // 2 (m1 + m2 + m3) + m4 = 2 (0.13 + 0.42 + 0.75) + 1.36
    assert!((m - 3.96).abs() < 1e-12, "{m}");
    assert!((cfg.model.total_mass() - 3.96).abs() < 1e-12);
    let r = Robot::build(&spec, &world_settings(&cfg)).unwrap();
    let built: f64 = r.bodies.iter().map(|b| r.world.mass(*b).total()).sum();
    assert!((built - 3.96).abs() < 1e-12, "{built}");
}

#[test]
fn standing_pose_matches_link_lengths() {
    let cfg = BipedConfig::default();
    let m = &cfg.model;
    let spec = m.spec();
    let r = Robot::build(&spec, &world_settings(&cfg)).unwrap();
    let eps = 1e-12;
    for leg in 0..2 {
        let (hip, knee, ankle) = (
            r.anchor(3 * leg),
            r.anchor(3 * leg + 1),
            r.anchor(3 * leg + 2),
        );
        assert!((hip[1] - (m.l1 + m.l2 + m.l3)).abs() < eps);
        assert!((knee[1] - (m.l1 + m.l2)).abs() < eps);
        assert!((ankle[1] - m.l1).abs() < eps);
        let s = if leg == 0 { -1.0 } else { 1.0 };
        assert!(
            (hip[2] - s * m.l4).abs() < eps,
            "l4 is half the hip spacing"
        );
    }
    let torso = r.world.position(r.bodies[body::WAIST]);
    assert!((torso[1] - (m.l1 + m.l2 + m.l3 + m.torso_above_hip)).abs() < eps);
    assert!(torso[1] > cfg.sim.y_stable, "standing torso above y_stable");
    // Soles: bottom on the ground, 93.26 mm long, 92.8 mm wide, not overlapping.
    for g in &spec.geoms {
        if let GeomSpec::Box { body, lengths } = g {
            let p = spec.bodies[*body].pos;
            assert!((p[1] - lengths[1] / 2.0).abs() < eps);
            assert!((lengths[0] - 0.09326).abs() < 1e-12);
            assert!((lengths[2] - 0.0928).abs() < 1e-12);
            assert!(p[2].abs() - lengths[2] / 2.0 > 0.0, "soles overlap");
        }
    }
    assert_eq!(spec.joints.len(), 6);
    assert!(matches!(spec.joints[1], JointSpec::Hinge { .. }));
}

/// In zero gravity, drive one DOF to +0.2 rad and check the child turned
/// the documented way relative to its parent.
#[test]
fn positive_angles_follow_the_documented_convention() {
    let mut cfg = BipedConfig::default();
    cfg.sim.gravity = 1e-9;
    let spec = cfg.model.spec();
    for dof in 0..10 {
        let mut r = Robot::build(&spec, &world_settings(&cfg)).unwrap();
        // Lift the robot off the ground so no contact interferes.
        for b in &r.bodies {
            let p = r.world.position(*b);
            r.world.set_position(*b, [p[0], p[1] + 1.0, p[2]]).unwrap();
        }
        // Target: knee flexion is negative, all other DOFs +0.2.
        let target = if JOINTS[dof].ends_with("knee") {
            -0.2
        } else {
            0.2
        };
        for _ in 0..300 {
            let (a, rt) = r.dof_state();
            let mut tq = [0.0; 10];
            for i in 0..10 {
                let t = if i == dof { target } else { 0.0 };
                tq[i] = pd_torque(20.0, 0.1, 3.0, t, a[i], rt[i]);
            }
            r.apply_torques(&tq).unwrap();
            r.world.step(0.001).unwrap();
        }
        let (a, _) = r.dof_state();
        assert!(
            (a[dof] - target).abs() < 0.05,
            "{}: {}",
            JOINTS[dof],
            a[dof]
        );
        // Which body is the child, and which world axis should it turn about
        // relative to the parent?
        let leg = dof / 5;
        let s = if leg == 0 { -1.0 } else { 1.0 };
        let (child, parent, axis) = match dof % 5 {
            0 => (1 + 3 * leg, body::WAIST, [-s, 0.0, 0.0]),
            1 => (1 + 3 * leg, body::WAIST, [0.0, 0.0, 1.0]),
            2 => (2 + 3 * leg, 1 + 3 * leg, [0.0, 0.0, 1.0]),
            3 => (3 + 3 * leg, 2 + 3 * leg, [-s, 0.0, 0.0]),
            _ => (3 + 3 * leg, 2 + 3 * leg, [0.0, 0.0, 1.0]),
        };
        let rc = r.world.rotation(r.bodies[child]);
        let rp = r.world.rotation(r.bodies[parent]);
        // Relative rotation Rp^T Rc; its rotation vector ~ angle * axis.
        let mut rel = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                rel[i][j] = (0..3).map(|k| rp[k][i] * rc[k][j]).sum();
            }
        }
        let w = [
            rel[2][1] - rel[1][2],
            rel[0][2] - rel[2][0],
            rel[1][0] - rel[0][1],
        ];
        let along: f64 = (0..3).map(|i| w[i] * axis[i]).sum::<f64>() / 2.0;
        assert!(
            (along - target.sin()).abs() < 0.06,
            "{}: rotation about the documented axis {along}, expected {}",
            JOINTS[dof],
            target.sin()
        );
    }
}

#[test]
fn zero_amplitude_stands() {
    let cfg = BipedConfig {
        isolate: false,
        ..Default::default()
    };
    let p = BipedProblem::new(cfg).unwrap();
    let x: Vec<f64> = p
        .space()
        .specs()
        .iter()
        .map(|s| {
            if s.lower <= 0.0 && s.upper >= 0.0 {
                0.0
            } else {
                s.lower
            }
        })
        .collect();
    let o = p.outcome_in_process(&x, None);
    assert_eq!(o.tag, "eq28", "{o:?}");
    let m = o.measurements.unwrap();
    assert!(m.stayed_up && (m.t_f - 10.0).abs() < 1e-9);
    assert!(m.torso_x.abs() < 1e-3 && m.torso_z.abs() < 1e-3, "{m:?}");
    assert!((o.value - 20.0).abs() < 0.05, "about C_add: {}", o.value);
}
