//! Pins the scene's domain (`Scene::domain`): a free bead that falls out of it is held where
//! it left, at most half a skin beyond the boundary (it is checked at neighbour-list
//! rebuilds) and is listed as lost; a bead inside falls on freely.

mod common;

use common::world;
use grainbond_integrate::Motion;

#[test]
fn a_bead_that_falls_out_of_the_domain_is_held_where_it_left() {
    // Two 4 mm beads dropped from rest, one 10 mm above the domain's floor at z = 0, the
    // other 1 m above it; a skin of 0.4 mm.
    let mut w = world(
        r#"Scene(
        name: "domain",
        materials: { "glass": (density: 2600.0, contact: (k_n: 5.1e6, k_t: 5.1e6,
            normal_damping: Restitution(0.5), gamma_t: 0.0, gamma_r: 0.0, mu_s: 0.3, mu_d: 0.3)) },
        particles: [Explicit([
            (position: (0.0, 0.0, 0.01), radius: 0.002, material: "glass"),
            (position: (0.1, 0.0, 1.0), radius: 0.002, material: "glass"),
        ])],
        neighbor: (skin: Some(4e-4)),
        domain: Some(Box(min: (-1.0, -1.0, 0.0), max: (1.0, 1.0, 2.0))),
        time_step: Fixed(1e-5),
        stages: [Run((duration: 0.1))],
    )"#,
    );
    let skin = 4e-4;
    let g: f64 = 9.81;
    // Free fall reaches z = 0 after sqrt(2 h / g) = 45.2 ms.
    let mut left_at = None;
    while w.time < 0.1 {
        w.step();
        if left_at.is_none() && !w.lost.is_empty() {
            left_at = Some(w.time);
        }
    }
    assert_eq!(w.lost, vec![grainbond_geom::ParticleId(0)], "the low bead, and only it, is lost");
    assert_eq!(w.particles.motion[0], Motion::Fixed);
    let z = w.particles.position[0].z;
    assert!(z < 0.0 && z > -0.5 * skin - 1e-9, "held {z} m from the boundary, beyond half a skin");
    assert_eq!(w.particles.velocity[0].norm(), 0.0);
    let fall = (2.0 * 0.01 / g).sqrt();
    let t = left_at.expect("the low bead left");
    assert!(t > fall && t < fall + 2e-3, "left at {t} s, free fall crosses z = 0 at {fall} s");
    // The high bead fell freely: z = 1 - g t^2 / 2 to the integrator's accuracy.
    let expected = 1.0 - 0.5 * g * w.time * w.time;
    assert!((w.particles.position[1].z - expected).abs() < 1e-6, "{} vs {expected}", w.particles.position[1].z);
    assert_eq!(w.particles.motion[1], Motion::Free);
}
