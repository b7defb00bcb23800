//! Pins force balance in a settled packing (issue: engine core, test 6): 500 polydisperse
//! beads poured into a box come to rest, and the forces the walls receive add up to the total
//! weight within 0.1 % (Newton's third law across every contact, gravity in the integrator).

mod common;

use common::world;

#[test]
fn settled_packing_rests_its_weight_on_the_walls() {
    let side = 0.03;
    let plane = |point: (f64, f64, f64), normal: (f64, f64, f64)| {
        format!("(shape: Plane((point: {point:?}, normal: {normal:?})), material: \"glass\")")
    };
    let mut w = world(&format!(
        r#"Scene(
        name: "box packing",
        materials: {{ "glass": (density: 2600.0, contact: (k_n: 5.1e6, k_t: 5.1e6,
            normal_damping: Restitution(0.1), gamma_t: 0.05, gamma_r: 0.1, mu_s: 0.3, mu_d: 0.3, mu_r: 0.05, k_r: 5.1e5, mu_o: 0.05, k_o: 5.1e5, gamma_o: 0.1)) }},
        particles: [RandomBox((min: (0.0, 0.0, 0.0), max: ({side}, {side}, 0.09), count: 500,
            diameters: Uniform(0.0032, 0.0048), material: "glass", seed: 7))],
        walls: {{
            "floor": {floor}, "x0": {x0}, "x1": {x1}, "y0": {y0}, "y1": {y1},
        }},
        time_step: Auto(0.2),
        stages: [Run((duration: 1.0))],
    )"#,
        floor = plane((0.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
        x0 = plane((0.0, 0.0, 0.0), (1.0, 0.0, 0.0)),
        x1 = plane((side, 0.0, 0.0), (-1.0, 0.0, 0.0)),
        y0 = plane((0.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
        y1 = plane((0.0, side, 0.0), (0.0, -1.0, 0.0)),
    ));
    let weight: f64 = w.particles.mass.iter().sum::<f64>() * 9.81;
    assert_eq!(w.particles.len(), 500);
    // Settle until the kinetic energy is a tiny fraction of the weight times a diameter
    // (torsion resistance stops beads spinning in place about a contact normal).
    while w.kinetic_energy() > 1e-7 * weight * 0.004 || w.time < 0.1 {
        w.step();
        assert!(w.time < 1.0, "did not settle: kinetic energy {}", w.kinetic_energy());
    }
    // Average over 10 ms, so that residual vibrations cancel.
    let (mut total, mut lateral, mut samples) = (0.0, 0.0, 0.0);
    let end = w.time + 0.01;
    while w.time < end {
        w.step();
        // The walls receive the weight: a downward force.
        total -= w.walls.iter().map(|wall| wall.force.z).sum::<f64>();
        lateral += w.walls.iter().map(|wall| wall.force.x + wall.force.y).sum::<f64>();
        samples += 1.0;
    }
    let (total, lateral) = (total / samples, lateral / samples);
    assert!((total / weight - 1.0).abs() < 1e-3, "walls carry {total} N of the {weight} N weight");
    assert!(lateral.abs() < 1e-3 * weight, "lateral wall forces do not cancel: {lateral} N");
}
