//! Benchmark functions: the paper's eqs. (23)–(26) exactly as printed, the
//! standard Griewank under its own name, and a few common others (standard
//! n-D Rosenbrock, Ackley, Schwefel 2.26). All are minimised.
//!
//! | name | formula | default dim | box |
//! |---|---|---|---|
//! | `rosenbrock-paper` | eq. (23): `100 (x0^2 - x1)^2 + (1 - x0)^2` | 2 (fixed) | [-2.048, 2.048] |
//! | `sphere` | eq. (24): `sum x_i^2` | 3 | [-100, 100] |
//! | `griewank-paper` | eq. (25): `sum x_i^2 / 400 - prod cos(x_i / sqrt(i+1)) + 1` | 10 | [-400, 400] |
//! | `rastrigin` | eq. (26): `sum (x_i^2 - 10 cos(2 pi x_i) + 10)` | 10 | [-5.12, 5.12] |
//! | `griewank` | standard, `/ 4000` | 10 | [-600, 600] |
//! | `griewank-4000-paper-box` | standard `/ 4000` on the paper's box | 10 | [-400, 400] |
//! | `rosenbrock` | `sum 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2` | 10 | [-2.048, 2.048] |
//! | `ackley` | `-20 exp(-0.2 sqrt(mean x^2)) - exp(mean cos 2 pi x) + 20 + e` | 10 | [-32.768, 32.768] |
//! | `schwefel` | `418.9829 n - sum x_i sin(sqrt |x_i|)` | 10 | [-500, 500] |

use crate::optim::{Bounds, Direction, Evaluation, Problem};
use std::f64::consts::{E, PI};

/// Why a function could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FunctionError {
    /// No function has this name.
    #[error("unknown test function `{name}`; allowed: {allowed}")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The names that exist.
        allowed: String,
    },
    /// The function does not exist in this dimension.
    #[error("test function `{name}` needs {allowed}, got dimension {dim}")]
    Dimension {
        /// The function.
        name: String,
        /// The dimension asked for.
        dim: usize,
        /// What is allowed.
        allowed: String,
    },
}

/// Which formula.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Eq. (23), 2-D only.
    RosenbrockPaper,
    /// Eq. (24).
    Sphere,
    /// Eq. (25) with 1/400.
    GriewankPaper,
    /// Eq. (26).
    Rastrigin,
    /// Griewank with 1/4000 on [-600, 600].
    Griewank,
    /// Griewank with 1/4000 on the paper's [-400, 400].
    Griewank4000PaperBox,
    /// Standard n-D Rosenbrock.
    Rosenbrock,
    /// Ackley.
    Ackley,
    /// Schwefel 2.26.
    Schwefel,
}

/// Every function: (name, kind, default dim, half-width or box, fixed dim).
const TABLE: &[(&str, Kind, usize, f64, f64, bool)] = &[
    (
        "rosenbrock-paper",
        Kind::RosenbrockPaper,
        2,
        -2.048,
        2.048,
        true,
    ),
    ("sphere", Kind::Sphere, 3, -100.0, 100.0, false),
    (
        "griewank-paper",
        Kind::GriewankPaper,
        10,
        -400.0,
        400.0,
        false,
    ),
    ("rastrigin", Kind::Rastrigin, 10, -5.12, 5.12, false),
    ("griewank", Kind::Griewank, 10, -600.0, 600.0, false),
    (
        "griewank-4000-paper-box",
        Kind::Griewank4000PaperBox,
        10,
        -400.0,
        400.0,
        false,
    ),
    ("rosenbrock", Kind::Rosenbrock, 10, -2.048, 2.048, false),
    ("ackley", Kind::Ackley, 10, -32.768, 32.768, false),
    ("schwefel", Kind::Schwefel, 10, -500.0, 500.0, false),
];

/// The names `by_name` accepts.
pub fn names() -> Vec<&'static str> {
    TABLE.iter().map(|t| t.0).collect()
}

/// The default (paper's) dimension of a function.
pub fn default_dim(name: &str) -> Result<usize, FunctionError> {
    TABLE
        .iter()
        .find(|t| t.0 == name)
        .map(|t| t.2)
        .ok_or_else(|| unknown(name))
}

fn unknown(name: &str) -> FunctionError {
    FunctionError::Unknown {
        name: name.to_string(),
        allowed: names().join(", "),
    }
}

/// A test function in its box.
#[derive(Debug, Clone)]
pub struct TestFunction {
    name: &'static str,
    kind: Kind,
    bounds: Bounds,
}

impl TestFunction {
    /// The function's name.
    pub fn name(&self) -> &'static str {
        self.name
    }
    /// The formula.
    pub fn kind(&self) -> Kind {
        self.kind
    }
    /// Build one by name and dimension.
    pub fn new(name: &str, dim: usize) -> Result<Self, FunctionError> {
        let &(n, kind, def, lo, hi, fixed) = TABLE
            .iter()
            .find(|t| t.0 == name)
            .ok_or_else(|| unknown(name))?;
        let min_dim = if kind == Kind::Rosenbrock { 2 } else { 1 };
        if (fixed && dim != def) || dim < min_dim {
            return Err(FunctionError::Dimension {
                name: name.to_string(),
                dim,
                allowed: if fixed {
                    format!("exactly dimension {def}")
                } else {
                    format!("dimension >= {min_dim}")
                },
            });
        }
        Ok(TestFunction {
            name: n,
            kind,
            bounds: Bounds::uniform(dim, lo, hi).expect("table boxes are valid"),
        })
    }

    /// The value at `x` (any length the formula accepts).
    pub fn value(&self, x: &[f64]) -> f64 {
        match self.kind {
            Kind::RosenbrockPaper => {
                let a = x[0] * x[0] - x[1];
                let b = 1.0 - x[0];
                100.0 * a * a + b * b
            }
            Kind::Sphere => x.iter().map(|v| v * v).sum(),
            Kind::GriewankPaper => griewank(x, 400.0),
            Kind::Griewank | Kind::Griewank4000PaperBox => griewank(x, 4000.0),
            Kind::Rastrigin => x
                .iter()
                .map(|v| v * v - 10.0 * (2.0 * PI * v).cos() + 10.0)
                .sum(),
            Kind::Rosenbrock => x
                .windows(2)
                .map(|w| {
                    let a = w[1] - w[0] * w[0];
                    let b = 1.0 - w[0];
                    100.0 * a * a + b * b
                })
                .sum(),
            Kind::Ackley => {
                let n = x.len() as f64;
                let s2 = x.iter().map(|v| v * v).sum::<f64>() / n;
                let sc = x.iter().map(|v| (2.0 * PI * v).cos()).sum::<f64>() / n;
                -20.0 * (-0.2 * s2.sqrt()).exp() - sc.exp() + 20.0 + E
            }
            Kind::Schwefel => {
                418.982_887_272_433_8 * x.len() as f64
                    - x.iter().map(|v| v * v.abs().sqrt().sin()).sum::<f64>()
            }
        }
    }
}

/// Griewank with divisor `div` (400 in eq. (25), 4000 standard); `i` counts
/// from 0 so the cosine argument is `x_i / sqrt(i + 1)`, as printed.
fn griewank(x: &[f64], div: f64) -> f64 {
    let mut s = 0.0;
    let mut p = 1.0;
    for (i, v) in x.iter().enumerate() {
        s += v * v;
        p *= (v / ((i + 1) as f64).sqrt()).cos();
    }
    s / div - p + 1.0
}

impl Problem for TestFunction {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    fn direction(&self) -> Direction {
        Direction::Minimize
    }
    fn cost(&self, x: &[f64]) -> f64 {
        self.value(x)
    }
    fn evaluate_rows(&self, xs: &[f64], out: &mut Vec<Evaluation>) {
        out.clear();
        out.extend(
            xs.chunks_exact(self.bounds.dim())
                .map(|x| Evaluation::new(self.value(x))),
        );
    }
}

/// A test function by its scenario name, in `dim` dimensions.
pub fn by_name(name: &str, dim: usize) -> Result<Box<dyn Problem + Send>, FunctionError> {
    Ok(Box::new(TestFunction::new(name, dim)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_resolve_with_default_dims() {
        for n in names() {
            let d = default_dim(n).unwrap();
            let f = by_name(n, d).unwrap();
            assert_eq!(f.bounds().dim(), d);
        }
        assert!(matches!(
            by_name("rosenbrock-paper", 3),
            Err(FunctionError::Dimension { .. })
        ));
        assert!(matches!(
            by_name("nope", 3),
            Err(FunctionError::Unknown { .. })
        ));
        assert!(by_name("sphere", 0).is_err());
        assert!(by_name("rosenbrock", 1).is_err());
    }
}
