//! Each test function at its known optimum and at a known non-optimal
//! point; the expected values are computed by hand in the comments.

use nepso::functions::{by_name, default_dim, names, TestFunction};
use nepso::optim::Problem;
use std::f64::consts::PI;

fn f(name: &str, x: &[f64]) -> f64 {
    by_name(name, x.len()).unwrap().cost(x)
}

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} vs {b}");
}

#[test]
fn rosenbrock_paper_eq23() {
    assert_eq!(f("rosenbrock-paper", &[1.0, 1.0]), 0.0);
    // 100 (0 - 0)^2 + (1 - 0)^2 = 1
    assert_eq!(f("rosenbrock-paper", &[0.0, 0.0]), 1.0);
    // 100 (1 - 0)^2 + (1 - 1)^2 = 100
    assert_eq!(f("rosenbrock-paper", &[1.0, 0.0]), 100.0);
    // 100 ((-1)^2 - 2)^2 + (1 - (-1))^2 = 100 + 4 = 104
    assert_eq!(f("rosenbrock-paper", &[-1.0, 2.0]), 104.0);
    let p = TestFunction::new("rosenbrock-paper", 2).unwrap();
    assert_eq!(p.bounds().lower(), &[-2.048, -2.048]);
    assert_eq!(p.bounds().upper(), &[2.048, 2.048]);
    assert!(TestFunction::new("rosenbrock-paper", 10).is_err());
}

#[test]
fn sphere_eq24() {
    assert_eq!(f("sphere", &[0.0; 3]), 0.0);
    // 1 + 4 + 9 = 14
    assert_eq!(f("sphere", &[1.0, 2.0, 3.0]), 14.0);
    assert_eq!(default_dim("sphere").unwrap(), 3);
    let p = TestFunction::new("sphere", 3).unwrap();
    assert_eq!(p.bounds().upper(), &[100.0; 3]);
}

#[test]
fn griewank_paper_eq25_and_standard() {
    let mut x = [0.0; 10];
    close(f("griewank-paper", &x), 0.0, 1e-15);
    close(f("griewank", &x), 0.0, 1e-15);
    // x0 = pi: pi^2 / 400 - cos(pi / sqrt 1) + 1 = pi^2/400 + 2 = 2.024674011002723
    x[0] = PI;
    close(f("griewank-paper", &x), 2.024_674_011_002_723, 1e-14);
    // 1/4000: pi^2/4000 + 2 = 2.0024674011002723
    close(f("griewank", &x), 2.002_467_401_100_272_3, 1e-14);
    close(
        f("griewank-4000-paper-box", &x),
        2.002_467_401_100_272_3,
        1e-14,
    );
    // x1 = pi sqrt 2 (index 1 divides by sqrt 2): 2 pi^2 / 400 + 2 = 2.049348022005446
    let mut y = [0.0; 10];
    y[1] = PI * 2f64.sqrt();
    close(f("griewank-paper", &y), 2.049_348_022_005_446, 1e-14);
    let p = TestFunction::new("griewank-paper", 10).unwrap();
    assert_eq!(p.bounds().lower(), &[-400.0; 10]);
    let s = TestFunction::new("griewank", 10).unwrap();
    assert_eq!(s.bounds().lower(), &[-600.0; 10]);
}

#[test]
fn rastrigin_eq26() {
    let mut x = [0.0; 10];
    assert_eq!(f("rastrigin", &x), 0.0);
    // 1 - 10 cos(2 pi) + 10 = 1
    x[0] = 1.0;
    close(f("rastrigin", &x), 1.0, 1e-12);
    // 0.25 - 10 cos(pi) + 10 = 20.25
    x[0] = 0.5;
    close(f("rastrigin", &x), 20.25, 1e-12);
    let p = TestFunction::new("rastrigin", 10).unwrap();
    assert_eq!(p.bounds().upper(), &[5.12; 10]);
}

#[test]
fn others() {
    // Standard Rosenbrock n-D: zeros in 3-D give two terms (1 - 0)^2 = 2.
    assert_eq!(f("rosenbrock", &[1.0; 5]), 0.0);
    assert_eq!(f("rosenbrock", &[0.0; 3]), 2.0);
    // Ackley: 0 at the origin; at all-ones, mean x^2 = 1 and cos(2 pi) = 1:
    // -20 e^-0.2 - e + 20 + e = 20 (1 - e^-0.2) = 3.625384938440364
    close(f("ackley", &[0.0; 10]), 0.0, 1e-14);
    close(f("ackley", &[1.0; 10]), 3.625_384_938_440_364, 1e-12);
    // Schwefel 2.26: near 0 at x_i = 420.968746; at 0 it is 418.9828872724338 n.
    close(f("schwefel", &[420.968_746; 10]), 0.0, 1e-3);
    close(f("schwefel", &[0.0; 2]), 2.0 * 418.982_887_272_433_8, 1e-9);
}

#[test]
fn every_name_builds_in_its_default_dimension_and_is_minimised() {
    for n in names() {
        let d = default_dim(n).unwrap();
        let p = by_name(n, d).unwrap();
        assert_eq!(p.direction(), nepso::optim::Direction::Minimize);
        let mid: Vec<f64> = p
            .bounds()
            .lower()
            .iter()
            .zip(p.bounds().upper())
            .map(|(l, u)| 0.5 * (l + u))
            .collect();
        assert!(p.cost(&mid).is_finite(), "{n}");
    }
    let e = by_name("griewank400", 10).err().unwrap().to_string();
    assert!(e.contains("griewank-paper"), "{e}");
}
