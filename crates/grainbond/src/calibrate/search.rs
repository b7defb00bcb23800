//! The root of a monotone function by secants and regula falsi, and the root of one seed's
//! response from the search's evaluations.

use std::fmt;

/// Why [`solve`] found no root.
#[derive(Debug)]
pub enum SearchError<E> {
    /// An evaluation failed.
    Evaluation(E),
    /// The next secant step (the first guess included) leads to no positive, finite `x`: the
    /// function is flat there (equal values) or leads away from the target.
    Flat {
        /// Where the secant leads.
        step: f64,
        /// Every evaluation `(x, f(x))`, in order.
        evaluations: Vec<(f64, f64)>,
    },
    /// The evaluations allowed did not bracket the target.
    NoBracket {
        /// Every evaluation `(x, f(x))`, in order.
        evaluations: Vec<(f64, f64)>,
    },
    /// The target was bracketed, but no evaluation allowed came within the tolerance.
    NotWithinTolerance {
        /// Every evaluation `(x, f(x))`, in order.
        evaluations: Vec<(f64, f64)>,
    },
}

/// The evaluations as `x -> f(x)`, comma separated.
pub fn list(evaluations: &[(f64, f64)]) -> String {
    evaluations.iter().map(|(x, y)| format!("{x:.6} -> {y:.6}")).collect::<Vec<_>>().join(", ")
}

impl<E: fmt::Display> fmt::Display for SearchError<E> {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            SearchError::Evaluation(e) => e.fmt(f),
            SearchError::Flat { step, evaluations } => write!(
                f,
                "the function does not respond: the next secant step leads to {step}, not a positive number ({})",
                list(evaluations)
            ),
            SearchError::NoBracket { evaluations } => {
                write!(f, "no bracket of the target after {} evaluations ({})", evaluations.len(), list(evaluations))
            }
            SearchError::NotWithinTolerance { evaluations } => write!(
                f,
                "not within the tolerance of the target after {} evaluations ({})",
                evaluations.len(),
                list(evaluations)
            ),
        }
    }
}

/// Solves `f(x) = target` for an increasing or decreasing `f` of a positive `x`, starting from
/// `x0` with `f(x0) = f0` and a first guess `x1`: steps outward by secants until the target is
/// bracketed, then narrows the bracket by regula falsi (Illinois: the end that stays twice has
/// its offset halved), until `|f(x)/target - 1| <= tolerance`. Every evaluation `(x, f(x))` is
/// returned in order, `(x0, f0)` first; the last one is the answer. At most `max` evaluations,
/// `(x0, f0)` counted.
pub fn solve<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    (x0, f0): (f64, f64),
    x1: f64,
    target: f64,
    tolerance: f64,
    max: usize,
) -> Result<Vec<(f64, f64)>, SearchError<E>> {
    let done = |y: f64| (y / target - 1.0).abs() <= tolerance;
    let mut evaluations = vec![(x0, f0)];
    if done(f0) {
        return Ok(evaluations);
    }
    let mut evaluate = |x: f64, evaluations: &mut Vec<(f64, f64)>| {
        if !(x.is_finite() && x > 0.0) {
            return Err(SearchError::Flat { step: x, evaluations: evaluations.clone() });
        }
        let point = (x, f(x).map_err(SearchError::Evaluation)?);
        evaluations.push(point);
        Ok(point)
    };
    let mut a = (x0, f0);
    let mut b = evaluate(x1, &mut evaluations)?;
    // Outward secant steps until a and b bracket the target.
    while !done(b.1) && (a.1 - target) * (b.1 - target) > 0.0 {
        if evaluations.len() >= max {
            return Err(SearchError::NoBracket { evaluations });
        }
        let x = b.0 + (target - b.1) * (b.0 - a.0) / (b.1 - a.1);
        (a, b) = (b, evaluate(x, &mut evaluations)?);
    }
    let mut kept = 0;
    while !done(b.1) {
        if evaluations.len() >= max {
            return Err(SearchError::NotWithinTolerance { evaluations });
        }
        let (fa, fb) = (a.1 - target, b.1 - target);
        let c = evaluate(b.0 - fb * (b.0 - a.0) / (fb - fa), &mut evaluations)?;
        if (c.1 - target) * fb < 0.0 {
            a = b;
            kept = 0;
        } else {
            kept += 1;
            if kept > 1 {
                // Illinois: the end that stayed twice has its offset halved.
                a.1 = target + 0.5 * (a.1 - target);
            }
        }
        b = c;
    }
    Ok(evaluations)
}

/// Where the secant through two of `points` (`(x, y)`, one seed's response) meets `target`:
/// the two nearest `answer` whose values bracket the target, or, where no two do, the two
/// nearest (nearest: the farther of the two as near as can be, then the other). `None` for
/// fewer than two distinct `x`, or a secant that is flat or leads to no positive `x`.
pub fn secant_root(points: &[(f64, f64)], answer: f64, target: f64) -> Option<f64> {
    let mut pairs = Vec::new();
    for (k, &p) in points.iter().enumerate() {
        for &q in points[k + 1..].iter().filter(|q| q.0 != p.0) {
            let brackets = (p.1 - target) * (q.1 - target) <= 0.0;
            let (near, far) = ((p.0 - answer).abs(), (q.0 - answer).abs());
            pairs.push((!brackets, near.max(far), near.min(far), p, q));
        }
    }
    let (.., p, q) =
        pairs.into_iter().min_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.total_cmp(&b.2)))?;
    let x = p.0 + (target - p.1) * (q.0 - p.0) / (q.1 - p.1);
    (x.is_finite() && x > 0.0).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    type Search = Result<Vec<(f64, f64)>, SearchError<String>>;

    fn search(f: impl Fn(f64) -> f64, x0: f64, x1: f64, target: f64, tolerance: f64, max: usize) -> Search {
        solve(|x| Ok::<f64, String>(f(x)), (x0, f(x0)), x1, target, tolerance, max)
    }

    #[test]
    fn a_line_is_solved_by_its_first_secant() {
        // sigma = 14 C + 0.1: the secant from (0.42, 5.98) and the proportional guess is exact.
        let evaluations = search(|c| 14.0 * c + 0.1, 0.42, 0.42 * 30.0 / 5.98, 30.0, 1e-9, 10).unwrap();
        let (c, s) = *evaluations.last().unwrap();
        assert!((c - 29.9 / 14.0).abs() < 1e-9 && (s - 30.0).abs() < 1e-8, "{evaluations:?}");
        assert_eq!(evaluations.len(), 3, "{evaluations:?}");
    }

    #[test]
    fn a_curved_function_is_bracketed_then_narrowed() {
        // A saturating response, first guess far short of the root: outward secants, then
        // regula falsi, to the analytic root of 40 (1 - exp(-x)) = 30, x = ln 4.
        let evaluations = search(|x| 40.0 * (1.0 - (-x).exp()), 0.1, 0.2, 30.0, 1e-6, 40).unwrap();
        let (x, y) = *evaluations.last().unwrap();
        assert!((y / 30.0 - 1.0).abs() <= 1e-6, "{evaluations:?}");
        assert!((x - 4f64.ln()).abs() < 1e-5, "{evaluations:?}");
        assert!(evaluations.len() > 3, "the secant alone is not exact here: {evaluations:?}");
    }

    #[test]
    fn a_decreasing_function_is_solved() {
        // 60 / x = 30 at x = 2, the first guess on the wrong side of the start.
        let evaluations = search(|x| 60.0 / x, 1.0, 0.5, 30.0, 1e-8, 20).unwrap();
        let (x, _) = *evaluations.last().unwrap();
        assert!((x - 2.0).abs() < 1e-7, "{evaluations:?}");
    }

    #[test]
    fn the_start_within_the_tolerance_is_the_answer() {
        let evaluations = search(|x| 10.0 * x, 3.001, 1.0, 30.0, 1e-3, 10).unwrap();
        assert_eq!(evaluations, [(3.001, 10.0 * 3.001)]);
    }

    #[test]
    fn a_flat_function_and_too_few_evaluations_are_errors() {
        let flat = search(|_| 5.0, 1.0, 2.0, 30.0, 0.01, 10).unwrap_err();
        assert!(
            matches!(&flat, SearchError::Flat { step, evaluations } if step.is_infinite() && evaluations.len() == 2)
        );
        assert!(flat.to_string().contains("does not respond"), "{flat}");
        // A secant that leads below zero: a function that rises away from a target below it.
        let away = search(|x| 10.0 + x, 1.0, 2.0, 5.0, 0.01, 10).unwrap_err();
        assert!(matches!(away, SearchError::Flat { step, .. } if step < 0.0));
        let slow = search(|x| 40.0 * (1.0 - (-x).exp()), 0.1, 0.2, 30.0, 1e-9, 3).unwrap_err();
        assert!(matches!(&slow, SearchError::NoBracket { evaluations } if evaluations.len() == 3), "{slow}");
        let narrow = search(|x| 40.0 * (1.0 - (-x).exp()), 0.1, 3.0, 30.0, 1e-9, 4).unwrap_err();
        assert!(matches!(&narrow, SearchError::NotWithinTolerance { evaluations } if evaluations.len() == 4));
        let failed = solve(|_| Err("no run".to_string()), (1.0, 1.0), 2.0, 30.0, 0.01, 10).unwrap_err();
        assert_eq!(failed.to_string(), "no run");
    }

    #[test]
    fn each_seeds_root_is_read_off_its_own_secant() {
        // Three seeds each proportional to x: their own roots 30 / slope, exactly, from the
        // bracketing pair nearest the answer.
        let xs = [0.42, 2.3, 2.5, 2.4];
        for slope in [12.0, 13.0, 12.5] {
            let points: Vec<(f64, f64)> = xs.iter().map(|&x| (x, slope * x)).collect();
            let root = secant_root(&points, 2.4, 30.0).unwrap();
            assert!((root - 30.0 / slope).abs() < 1e-12, "{root} for slope {slope}");
        }
        // A rough response: the bracketing pair nearest the answer is taken, not the nearest.
        let points = [(1.0, 10.0), (2.0, 31.0), (2.1, 33.0), (2.2, 29.0)];
        let root = secant_root(&points, 2.1, 30.0).unwrap();
        assert!((root - (2.1 + 3.0 * 0.1 / 4.0)).abs() < 1e-12, "{root}");
        // No bracket: the two nearest, extrapolated.
        let root = secant_root(&[(1.0, 10.0), (2.0, 20.0), (4.0, 28.0)], 4.0, 30.0).unwrap();
        assert!((root - 4.5).abs() < 1e-12, "{root}");
        assert_eq!(secant_root(&[(1.0, 10.0)], 1.0, 30.0), None);
        assert_eq!(secant_root(&[(1.0, 10.0), (2.0, 10.0)], 2.0, 30.0), None);
    }
}
