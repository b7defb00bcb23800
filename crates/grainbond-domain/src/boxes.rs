//! The boxes around the centres each rank owns, and whether a point lies within reach of one.

use crate::transport::Transport;
use grainbond_geom::math::{Real, Vector};

/// Each rank's bounding box of the particle centres it owns, as the largest coordinate and
/// the largest negated coordinate along each axis (so that boxes of parts combine by `max`).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Boxes {
    extremes: Vec<Real>,
}

impl Boxes {
    /// The boxes of `size` ranks around `positions`, each owned by `owner`.
    pub fn of(size: usize, positions: &[Vector], owner: &[usize]) -> Boxes {
        let mut extremes = vec![Real::NEG_INFINITY; 6 * size];
        for (x, &r) in positions.iter().zip(owner) {
            for axis in 0..3 {
                extremes[6 * r + axis] = extremes[6 * r + axis].max(x[axis]);
                extremes[6 * r + 3 + axis] = extremes[6 * r + 3 + axis].max(-x[axis]);
            }
        }
        Boxes { extremes }
    }

    /// The boxes of every rank's parts combined.
    pub fn reduced(mut self, transport: &impl Transport) -> Boxes {
        transport.max(&mut self.extremes);
        self
    }

    /// Whether `x` lies nearer than `width` to rank `r`'s box (never, where it owns nothing).
    pub fn near(&self, r: usize, x: &Vector, width: Real) -> bool {
        let e = &self.extremes[6 * r..6 * r + 6];
        if e[0] < -e[3] {
            return false;
        }
        let gap = |axis: usize| (-e[3 + axis] - x[axis]).max(x[axis] - e[axis]).max(0.0);
        let squared: Real = (0..3).map(|a| gap(a) * gap(a)).sum();
        squared < width * width
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_is_near_a_box_within_the_width_of_its_faces_and_corners() {
        let positions = [Vector::new(0.0, 0.0, 0.0), Vector::new(1.0, 1.0, 1.0)];
        let boxes = Boxes::of(2, &positions, &[0, 0]);
        assert!(boxes.near(0, &Vector::new(0.5, 0.5, 0.5), 1e-9));
        assert!(boxes.near(0, &Vector::new(1.4, 0.5, 0.5), 0.5));
        assert!(!boxes.near(0, &Vector::new(1.6, 0.5, 0.5), 0.5));
        // A corner: 0.4 beyond on two axes is 0.566 away.
        assert!(!boxes.near(0, &Vector::new(1.4, 1.4, 0.5), 0.5));
        assert!(!boxes.near(1, &Vector::new(0.5, 0.5, 0.5), 10.0), "rank 1 owns nothing");
    }
}
