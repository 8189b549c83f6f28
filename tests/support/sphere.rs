//! The sum of squares on any box: the test problem of the runner and
//! solver tests that need a box of their own (the library's `sphere` has
//! the paper's [-100, 100]). Included with `#[path] mod sphere;`.

use nepso::optim::{Bounds, Direction, Problem};

/// Sphere on the box it holds.
pub struct Sphere(pub Bounds);

impl Problem for Sphere {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn direction(&self) -> Direction {
        Direction::Minimize
    }
    fn cost(&self, x: &[f64]) -> f64 {
        x.iter().map(|v| v * v).sum()
    }
}
