//! The Matsuoka oscillator and the CPG network against derived values.
#![cfg(feature = "biped")] // the robot floor (ARCHITECTURE.md)
use nepso::cpg::oscillator::{measure_free, rk4_step};
use nepso::cpg::{
    CpgConfig, CpgNetwork, CpgParams, MatsuokaConstants, OscState, OutputMapping, ParamSpace,
    Tau1Range,
};

/// Matsuoka (2011, "Analysis of a neural oscillator", Biol. Cybern. 104)
/// approximates the free oscillator's angular frequency by
/// w_n = (1/tau2) sqrt((tau1 + tau2) beta / (tau1 omega) - 1).
fn matsuoka_period(k: &MatsuokaConstants, tau1: f64) -> f64 {
    let tau2 = k.tau2_ratio * tau1;
    let wn = ((tau1 + tau2) * k.beta / (tau1 * k.omega) - 1.0).sqrt() / tau2;
    2.0 * std::f64::consts::PI / wn
}

#[test]
fn period_matches_matsuoka_and_scales_with_tau1() {
    let k = MatsuokaConstants::default();
    assert!(k.oscillates());
    let (lo, hi) = Tau1Range::Paper.interval();
    let mut ratio: Option<f64> = None;
    for tau1 in [lo, 0.04, 0.1, 0.2, hi] {
        let (t, _) = measure_free(&k, tau1, 1.0, 0.001, 60.0 * tau1).expect("oscillates");
        let expect = matsuoka_period(&k, tau1);
        assert!(
            (t / expect - 1.0).abs() < 0.03,
            "tau1 {tau1}: period {t} vs {expect}"
        );
        // The equations are invariant under t -> t / tau1 at a fixed
        // tau2/tau1: the period is proportional to tau1.
        let r = t / tau1;
        if let Some(r0) = ratio {
            assert!((r / r0 - 1.0f64).abs() < 0.01, "T/tau1 {r} vs {r0}");
        }
        ratio = Some(r);
    }
}

#[test]
fn amplitude_is_proportional_to_c() {
    // [u]+ is positively homogeneous: scaling c and the initial state by s
    // scales every state by s, so the amplitude is linear in c.
    let k = MatsuokaConstants::default();
    let (_, a1) = measure_free(&k, 0.05, 1.0, 0.001, 3.0).unwrap();
    for c in [0.01, 0.3, 1.5 * std::f64::consts::PI] {
        let (_, a) = measure_free(&k, 0.05, c, 0.001, 3.0).unwrap();
        assert!(
            (a / (a1 * c) - 1.0).abs() < 1e-9,
            "c {c}: {a} vs {}",
            a1 * c
        );
    }
    // And nonzero: about c (peak-to-peak of [x1]+ - [x2]+).
    assert!(a1 > 0.5 && a1 < 1.5, "{a1}");
}

#[test]
fn no_oscillation_outside_matsuokas_region() {
    // omega < 1 + tau1/tau2: a stable equilibrium.
    let weak = MatsuokaConstants {
        omega: 1.2,
        ..Default::default()
    };
    assert!(!weak.oscillates());
    assert!(measure_free(&weak, 0.05, 1.0, 0.001, 5.0).is_none());
    // omega > 1 + beta: one neuron wins for good.
    let strong = MatsuokaConstants {
        omega: 4.0,
        ..Default::default()
    };
    assert!(!strong.oscillates());
    assert!(measure_free(&strong, 0.05, 1.0, 0.001, 5.0).is_none());
    // c = 0: silent.
    assert!(measure_free(&MatsuokaConstants::default(), 0.05, 0.0, 0.001, 5.0).is_none());
}

fn sample_params(space: &ParamSpace) -> Vec<f64> {
    space
        .specs()
        .iter()
        .enumerate()
        .map(|(i, s)| s.lower + (s.upper - s.lower) * (0.2 + 0.6 * ((i * 7 % 11) as f64 / 10.0)))
        .collect()
}

/// The network's step written out in full: all eleven oscillators
/// integrated one by one, the right leg's with gamma -> 1 - gamma done by
/// exchanging the centre's neurons (what `CpgNetwork::step` did before it
/// took the right leg from the left one).
fn full_step(
    cfg: &CpgConfig,
    p: &CpgParams,
    center: &mut OscState,
    joints: &mut [OscState; 10],
    h: f64,
) {
    let k = &cfg.constants;
    let hc = cfg.h_c_scale * p.center_u01;
    let (a, b) = (center.p1(), center.p2());
    *center = rk4_step(center, k, p.tau1, p.center_c, 0.0, 0.0, h);
    for (i, s) in joints.iter_mut().enumerate() {
        let jp = &p.joints[i % 5];
        let g = jp.gamma;
        let (a, b) = if i < 5 { (a, b) } else { (b, a) };
        let g1 = hc * g * a + hc * (1.0 - g) * b;
        let g2 = hc * g * b + hc * (1.0 - g) * a;
        *s = rk4_step(s, k, p.tau1, jp.c, g1, g2, h);
    }
}

fn bits(s: &OscState) -> [u64; 4] {
    [s.x1, s.x2, s.v1, s.v2].map(f64::to_bits)
}

#[test]
fn right_leg_mirrors_left_leg_exactly() {
    let space = ParamSpace::new(Tau1Range::Narrow);
    let mid = sample_params(&space);
    // The sample point, and the box's corners in a pattern (extreme tonic
    // inputs and couplings, where the states grow large).
    let lower: Vec<f64> = space.specs().iter().map(|s| s.lower).collect();
    let upper: Vec<f64> = space.specs().iter().map(|s| s.upper).collect();
    let zigzag: Vec<f64> = (0..mid.len())
        .map(|i| if i % 2 == 0 { lower[i] } else { upper[i] })
        .collect();
    let outputs = [
        OutputMapping::NeuronWeights,
        OutputMapping::SideGainsDifference,
        OutputMapping::SideGainsSum,
    ];
    for (x, output) in [&mid, &upper, &zigzag].into_iter().zip(outputs) {
        let p = space.decode(x);
        let cfg = CpgConfig {
            output,
            ..CpgConfig::default()
        };
        let mut net = CpgNetwork::new(cfg, p);
        let mut center = *net.center();
        let mut joints: [OscState; 10] = std::array::from_fn(|i| *net.joint(i));
        for step in 0..3000 {
            net.step(0.001);
            full_step(&cfg, &p, &mut center, &mut joints, 0.001);
            assert_eq!(bits(net.center()), bits(&center), "centre, step {step}");
            for (j, s) in joints.iter().enumerate() {
                assert_eq!(bits(net.joint(j)), bits(s), "joint {j}, step {step}");
            }
            for j in 0..5 {
                let (l, r) = (net.joint(j), net.joint(j + 5));
                assert_eq!(l.x1.to_bits(), r.x2.to_bits());
                assert_eq!(l.v1.to_bits(), r.v2.to_bits());
            }
        }
        assert!(net.targets().iter().all(|v| v.is_finite()));
    }
}

#[test]
fn coupled_joint_locks_to_centre_frequency() {
    // A joint oscillator with a strong coupling runs at the centre's period.
    let space = ParamSpace::new(Tau1Range::Narrow);
    let mut x = sample_params(&space);
    x[space.index("center_u01").unwrap()] = 1.0;
    x[space.index("center_c").unwrap()] = 2.0;
    x[space.index("hip2_c").unwrap()] = 1.0;
    x[space.index("gamma_hip2").unwrap()] = 0.9;
    let p = space.decode(&x);
    let mut net = CpgNetwork::new(CpgConfig::default(), p);
    let h = 0.001;
    let mut prev_c = 0.0;
    let mut prev_j = 0.0;
    let (mut cc, mut cj) = (Vec::new(), Vec::new());
    for i in 0..20000 {
        net.step(h);
        let yc = net.center().p1() - net.center().p2();
        let yj = net.joint(1).p1() - net.joint(1).p2();
        if i > 10000 {
            if prev_c <= 0.0 && yc > 0.0 {
                cc.push(i);
            }
            if prev_j <= 0.0 && yj > 0.0 {
                cj.push(i);
            }
        }
        prev_c = yc;
        prev_j = yj;
    }
    assert!(cc.len() >= 3 && cj.len() >= 3, "{} {}", cc.len(), cj.len());
    let per = |v: &Vec<usize>| (v[v.len() - 1] - v[0]) as f64 / (v.len() - 1) as f64;
    assert!(
        (per(&cc) / per(&cj) - 1.0).abs() < 0.02,
        "{} vs {}",
        per(&cc),
        per(&cj)
    );
}

#[test]
fn parameter_space_names_ranges_roundtrip() {
    let space = ParamSpace::new(Tau1Range::Paper);
    let names = space.names();
    assert_eq!(names.len(), 26);
    assert_eq!(&names[..3], ["center_tau1", "center_c", "center_u01"]);
    assert_eq!(names[20], "ankle2_offset");
    assert_eq!(names[25], "gamma_ankle2");
    let mut uniq = names.clone();
    uniq.sort();
    uniq.dedup();
    assert_eq!(uniq.len(), 26);
    let pi = std::f64::consts::PI;
    let r = |n: &str| {
        let s = &space.specs()[space.index(n).unwrap()];
        (s.lower, s.upper)
    };
    assert_eq!(r("center_tau1"), (0.02, 0.8));
    assert_eq!(r("center_c"), (0.0, 1.5 * pi));
    assert_eq!(r("hip_c"), (0.0, 0.3 * pi));
    assert_eq!(r("knee_c"), (0.0, 0.5 * pi));
    assert_eq!(r("knee_offset"), (-0.5 * pi, 0.0));
    assert_eq!(r("hip2_offset"), (-0.5 * pi, 0.5 * pi));
    assert_eq!(r("ankle1_right"), (-1.0, 1.0));
    assert_eq!(r("gamma_knee"), (0.0, 1.0));
    assert_eq!(ParamSpace::new(Tau1Range::Narrow).lower()[0], 0.04);
    assert_eq!(ParamSpace::new(Tau1Range::Narrow).upper()[0], 0.2);
    let x = sample_params(&space);
    assert!(space.check(&x).is_ok());
    assert_eq!(space.encode(&space.decode(&x)), x);
    let mut bad = x.clone();
    bad[13] = 0.146; // Table 12's knee offset, outside -pi/2..0
    assert!(space.check(&bad).unwrap_err().contains("knee_offset"));
}
