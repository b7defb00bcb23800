//! Anderson acceleration of a fixed-point iteration `x <- x + g(x)` (the modified Newton
//! iteration of a quasi-static solve, `g = K^-1 R`): each step combines the last few steps so as
//! to cancel, in the least-squares sense, the part of `g` they have seen, which turns the slow
//! linear convergence of a mode the tangent gets wrong into a few steps.
//!
//! With `dx_k`, `dg_k` the differences of the last `depth` iterates and steps, the next iterate is
//! `x + g - (dX + dG) c` for the `c` that minimises `|g - dG c|` (solved by the normal equations,
//! regularised by `1e-12` of their trace).

use grainbond_geom::math::Real;
use std::collections::VecDeque;

/// The history of an accelerated iteration.
///
/// ```
/// use grainbond_integrate::Anderson;
///
/// // x = A x + b with A = diag(0.99, 0.5): plain iteration needs ~1,400 steps for 1e-6.
/// let b = [1.0, 2.0];
/// let solution = [100.0, 4.0];
/// let mut x = vec![0.0, 0.0];
/// let mut anderson = Anderson::new(5);
/// for _ in 0..6 {
///     let g: Vec<f64> = vec![0.99 * x[0] + b[0] - x[0], 0.5 * x[1] + b[1] - x[1]];
///     x = anderson.next(&x, &g);
/// }
/// assert!((x[0] - solution[0]).abs() < 1e-6 && (x[1] - solution[1]).abs() < 1e-6);
/// ```
#[derive(Clone, Debug)]
pub struct Anderson {
    depth: usize,
    last: Option<(Vec<Real>, Vec<Real>)>,
    dx: VecDeque<Vec<Real>>,
    dg: VecDeque<Vec<Real>>,
}

impl Anderson {
    /// An empty history that combines up to `depth` past steps.
    pub fn new(depth: usize) -> Self {
        Self { depth, last: None, dx: VecDeque::new(), dg: VecDeque::new() }
    }

    /// Forgets the history (the map `g` has changed).
    pub fn reset(&mut self) {
        self.last = None;
        self.dx.clear();
        self.dg.clear();
    }

    /// The next iterate from the iterate `x` and its step `g`.
    pub fn next(&mut self, x: &[Real], g: &[Real]) -> Vec<Real> {
        if let Some((last_x, last_g)) = self.last.take() {
            self.dx.push_back(x.iter().zip(&last_x).map(|(a, b)| a - b).collect());
            self.dg.push_back(g.iter().zip(&last_g).map(|(a, b)| a - b).collect());
            if self.dx.len() > self.depth {
                self.dx.pop_front();
                self.dg.pop_front();
            }
        }
        self.last = Some((x.to_vec(), g.to_vec()));
        let mut next: Vec<Real> = x.iter().zip(g).map(|(x, g)| x + g).collect();
        let m = self.dg.len();
        if m == 0 {
            return next;
        }
        let dot = |a: &[Real], b: &[Real]| a.iter().zip(b).map(|(a, b)| a * b).sum::<Real>();
        let mut normal: Vec<Vec<Real>> =
            (0..m).map(|i| (0..m).map(|j| dot(&self.dg[i], &self.dg[j])).collect()).collect();
        let mut rhs: Vec<Real> = (0..m).map(|i| dot(&self.dg[i], g)).collect();
        let trace: Real = (0..m).map(|i| normal[i][i]).sum();
        (0..m).for_each(|i| normal[i][i] += 1e-12 * trace);
        let Some(c) = solve_symmetric(&mut normal, &mut rhs) else { return next };
        for (k, c) in c.iter().enumerate() {
            for (i, n) in next.iter_mut().enumerate() {
                *n -= c * (self.dx[k][i] + self.dg[k][i]);
            }
        }
        next
    }
}

/// Solves the small symmetric positive definite system `a c = b` by Gaussian elimination;
/// `None` where a pivot is not positive or the answer not finite.
fn solve_symmetric(a: &mut [Vec<Real>], b: &mut [Real]) -> Option<Vec<Real>> {
    let m = b.len();
    for k in 0..m {
        let pivot = a[k][k];
        if pivot.is_nan() || pivot <= 0.0 {
            return None;
        }
        let (upper, lower) = a.split_at_mut(k + 1);
        let row_k = &upper[k];
        for (offset, row) in lower.iter_mut().enumerate() {
            let f = row[k] / pivot;
            row[k..].iter_mut().zip(&row_k[k..]).for_each(|(x, y)| *x -= f * y);
            b[k + 1 + offset] -= f * b[k];
        }
    }
    let mut c = vec![0.0; m];
    for k in (0..m).rev() {
        let s: Real = (k + 1..m).map(|j| a[k][j] * c[j]).sum();
        c[k] = (b[k] - s) / a[k][k];
    }
    c.iter().all(|v| v.is_finite()).then_some(c)
}
