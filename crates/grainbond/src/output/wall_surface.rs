//! Walls as ParaView surfaces: each wall shape at its current position as triangles, a plane
//! as a square over the particles, a cylinder or a cone as facets over its extent.

use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{Cone, Cylinder, Plane, Wall};
use std::f64::consts::TAU;

/// Facets around a cylinder or a cone: the chord of 64 facets lies within 0.12 % of the radius
/// (`1 - cos(pi / 64)`).
pub(crate) const FACETS: usize = 64;

/// A triangulated surface: its vertices and triangles (indices into them).
#[derive(Debug, Default, PartialEq)]
pub(crate) struct Surface {
    /// Vertices (m).
    pub(crate) points: Vec<[Real; 3]>,
    /// Triangles, counter-clockwise about the normal pointing away from a curved wall's axis
    /// or along a plane's normal.
    pub(crate) triangles: Vec<[u32; 3]>,
}

/// The surface of `wall` where it lies now, sized by the box `bounds` (its lower and upper
/// corners, m) around the particles: a plane as the square centred on the box's centre
/// projected onto it, of half-side the box's half-diagonal (so it covers the box's shadow on
/// the plane); a cylinder or cone over its axial extent, an infinite cylinder over the box's
/// extent along its axis.
pub(crate) fn wall_surface(wall: &Wall, bounds: (Vector, Vector)) -> Surface {
    let (lo, hi) = bounds;
    match wall {
        Wall::Plane(Plane { point, normal }) => {
            let (u, v) = perpendiculars(normal);
            let centre = 0.5 * (lo + hi);
            let centre = centre - (centre - point).dot(normal) * normal;
            let half = 0.5 * (hi - lo).norm();
            let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
            Surface {
                points: corners.iter().map(|&(a, b)| array(centre + half * (a * u + b * v))).collect(),
                triangles: vec![[0, 1, 2], [0, 2, 3]],
            }
        }
        Wall::Cylinder(Cylinder { origin, axis, radius, extent, .. }) => {
            let (s0, s1) = extent.unwrap_or_else(|| {
                let along = |c: usize| {
                    let corner = Vector::new(
                        if c & 1 == 0 { lo.x } else { hi.x },
                        if c & 2 == 0 { lo.y } else { hi.y },
                        if c & 4 == 0 { lo.z } else { hi.z },
                    );
                    (corner - origin).dot(axis)
                };
                (0..8).map(along).fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), s| (a.min(s), b.max(s)))
            });
            band(origin, axis, (s0, *radius), (s1, *radius))
        }
        Wall::Cone(Cone { origin, axis, s0, r0, s1, r1, .. }) => band(origin, axis, (*s0, *r0), (*s1, *r1)),
    }
}

/// The band of facets between the circles `(s, r)` (axial coordinate, radius) of the axis
/// through `origin` along `axis`: [`FACETS`] vertices on each circle, two triangles a facet.
fn band(origin: &Vector, axis: &Vector, (s0, r0): (Real, Real), (s1, r1): (Real, Real)) -> Surface {
    let (u, v) = perpendiculars(axis);
    let mut points = Vec::with_capacity(2 * FACETS);
    for (s, r) in [(s0, r0), (s1, r1)] {
        for k in 0..FACETS {
            let phi = TAU * k as Real / FACETS as Real;
            points.push(array(origin + s * axis + r * (phi.cos() * u + phi.sin() * v)));
        }
    }
    let n = FACETS as u32;
    let triangles = (0..n).flat_map(|k| {
        let next = (k + 1) % n;
        [[k, next, n + next], [k, n + next, n + k]]
    });
    Surface { points, triangles: triangles.collect() }
}

/// Two unit vectors perpendicular to the unit `n` and to each other, `u x v = n`.
fn perpendiculars(n: &Vector) -> (Vector, Vector) {
    let seed = if n.x.abs() < 0.9 { Vector::x() } else { Vector::y() };
    let u = seed.cross(n).normalize();
    (u, n.cross(&u))
}

fn array(x: Vector) -> [Real; 3] {
    [x.x, x.y, x.z]
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbond_geom::Side;

    fn vector(p: &[Real; 3]) -> Vector {
        Vector::new(p[0], p[1], p[2])
    }

    /// Every vertex lies on the wall: the wall's own contact geometry finds a sphere of no
    /// radius there touching it, at no overlap or gap.
    fn on_the_wall(wall: &Wall, surface: &Surface) {
        for p in &surface.points {
            let contact = wall.sphere_contact(vector(p), 0.0).unwrap();
            assert!(contact.overlap.abs() < 1e-15, "{p:?}: overlap {}", contact.overlap);
        }
        let n = surface.points.len() as u32;
        assert!(surface.triangles.iter().flatten().all(|&k| k < n));
    }

    #[test]
    fn a_plane_is_a_square_over_the_particles() {
        let normal = Vector::new(1.0, 2.0, 2.0) / 3.0;
        let wall = Wall::Plane(Plane { point: Vector::new(0.1, 0.0, -0.2), normal });
        let bounds = (Vector::new(-0.02, 0.0, 0.01), Vector::new(0.03, 0.04, 0.05));
        let surface = wall_surface(&wall, bounds);
        on_the_wall(&wall, &surface);
        assert_eq!(surface.triangles.len(), 2);
        // The square holds the shadow of every corner of the box on the plane.
        let p: Vec<Vector> = surface.points.iter().map(vector).collect();
        let (u, v) = ((p[1] - p[0]).normalize(), (p[3] - p[0]).normalize());
        let side = (p[1] - p[0]).norm();
        assert!(((p[3] - p[0]).norm() - side).abs() < 1e-15 && u.dot(&v).abs() < 1e-15);
        assert!((u.cross(&v) - normal).norm() < 1e-15, "the triangles face along the normal");
        for c in 0..8 {
            let corner = Vector::new(
                if c & 1 == 0 { bounds.0.x } else { bounds.1.x },
                if c & 2 == 0 { bounds.0.y } else { bounds.1.y },
                if c & 4 == 0 { bounds.0.z } else { bounds.1.z },
            );
            let (a, b) = ((corner - p[0]).dot(&u), (corner - p[0]).dot(&v));
            assert!((0.0..=side).contains(&a) && (0.0..=side).contains(&b), "corner {c}: {a}, {b}");
        }
    }

    #[test]
    fn cylinders_and_cones_are_faceted_over_their_extent() {
        let axis = Vector::new(0.0, 0.6, 0.8);
        let origin = Vector::new(0.01, -0.02, 0.0);
        let cone = Wall::Cone(Cone { origin, axis, s0: 0.01, r0: 0.02, s1: 0.05, r1: 0.015, side: Side::Inside });
        let cylinder = |extent| Wall::Cylinder(Cylinder { origin, axis, radius: 0.02, extent, side: Side::Outside });
        let bounds = (Vector::new(-0.1, -0.1, -0.1), Vector::new(0.1, 0.1, 0.3));
        for (wall, (s0, s1)) in [
            (cone, (0.01, 0.05)),
            (cylinder(Some((-0.01, 0.02))), (-0.01, 0.02)),
            // Unbounded: over the box's extent along the axis, its corners' projections.
            (cylinder(None), (-0.1 * 0.6 - 0.1 * 0.8 + 0.02 * 0.6, 0.1 * 0.6 + 0.3 * 0.8 + 0.02 * 0.6)),
        ] {
            let surface = wall_surface(&wall, bounds);
            on_the_wall(&wall, &surface);
            assert_eq!((surface.points.len(), surface.triangles.len()), (2 * FACETS, 2 * FACETS));
            let along: Vec<Real> = surface.points.iter().map(|p| (vector(p) - origin).dot(&axis)).collect();
            assert!(along[..FACETS].iter().all(|s| (s - s0).abs() < 1e-15), "{wall:?}");
            assert!(along[FACETS..].iter().all(|s| (s - s1).abs() < 1e-15), "{wall:?}");
        }
    }

    #[test]
    fn a_wall_that_moved_is_drawn_where_it_is() {
        let bounds = (Vector::zeros(), Vector::repeat(0.1));
        let mut wall = Wall::Cone(Cone {
            origin: Vector::zeros(),
            axis: Vector::z(),
            s0: 0.0,
            r0: 0.02,
            s1: 0.04,
            r1: 0.015,
            side: Side::Inside,
        });
        let before = wall_surface(&wall, bounds);
        let dx = Vector::new(0.0, 0.0, 3e-3);
        wall.translate(dx);
        let after = wall_surface(&wall, bounds);
        on_the_wall(&wall, &after);
        for (a, b) in before.points.iter().zip(&after.points) {
            assert!((vector(b) - vector(a) - dx).norm() < 1e-15);
        }
    }
}
