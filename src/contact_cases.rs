//! The analytic contact cases (docs/model.md section 3, Luding 2008) shared by the workspace tests
//! (`tests/collision.rs`, `tests/friction.rs`) and `cargo xtask validate contact`: each sets
//! up a scene, runs it through the engine's public API and returns what it measured.

use grainbond::World;
use grainbond_contact::damping_for_restitution;
use grainbond_scene::Scene;
use std::f64::consts::PI;

/// Errors of the cases, as text.
pub type Result<T> = std::result::Result<T, Box<dyn std::error::Error + Send + Sync>>;

/// Mass of a glass bead (2600 kg/m^3) of radius `a` (m).
pub fn bead_mass(a: f64) -> f64 {
    2600.0 * 4.0 / 3.0 * PI * a.powi(3)
}

/// Least-squares slope of `y` against `x`.
pub fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// Bead radius of every case (m): 4 mm glass beads.
pub const A: f64 = 2e-3;
/// Pair stiffness of two 4 mm beads, `4 k_n a a/(2 a)` with `k_n = 5.1e7 N/m^2` (scaled).
pub const K_PAIR: f64 = 5.1e7 * 2.0 * A;
/// Gravitational acceleration (m/s^2).
pub const G: f64 = 9.81;

/// The world of a RON scene.
pub fn world(text: &str) -> Result<World> {
    let scene = Scene::from_ron(text, "validate contact scene")?;
    Ok(World::from_scene(&scene)?)
}

/// Damping rate `eta`, undamped and damped angular frequencies of a bead pair with restitution `e`.
pub fn oscillator(e: f64) -> (f64, f64, f64) {
    let m = 0.5 * bead_mass(A);
    let gamma = damping_for_restitution(e, K_PAIR, m);
    let eta = gamma / (2.0 * m);
    let omega0 = (K_PAIR / m).sqrt();
    (eta, omega0, (omega0 * omega0 - eta * eta).sqrt())
}

/// The restitution of the repulsive-only law: the pair leaves when `k delta + gamma delta' = 0`,
/// at `tan(omega t*) = -2 eta omega / (omega0^2 - 2 eta^2)`, with the speed `delta'(t*)`.
pub fn repulsive_only_restitution(e: f64) -> f64 {
    let (eta, omega0, omega) = oscillator(e);
    let phase = PI - (2.0 * eta * omega).atan2(omega0 * omega0 - 2.0 * eta * eta);
    let t_star = phase / omega;
    -(-eta * t_star).exp() * ((omega * t_star).cos() - eta / omega * (omega * t_star).sin())
}

/// Two beads meeting head-on at relative speed `2 v`: (restitution, contact duration).
pub fn head_on(e: f64, law: &str, dt: f64) -> Result<(f64, f64)> {
    let v = 0.05;
    let mut w = world(&format!(
        r#"Scene(
        name: "head-on",
        materials: {{ "glass": (density: 2600.0, contact: (normal_damping: Restitution({e}), normal_law: {law}, mu_s: 0.0, mu_d: 0.0)) }},
        particles: [Explicit([
            (position: (0.0, 0.0, 0.0), radius: {A}, material: "glass", velocity: (0.0, 0.0, {v})),
            (position: (0.0, 0.0, 0.00401), radius: {A}, material: "glass", velocity: (0.0, 0.0, -{v})),
        ])],
        gravity: (0.0, 0.0, 0.0),
        time_step: Fixed({dt:e}),
        stages: [Run((duration: 1.0))],
    )"#
    ))?;
    let overlap = |w: &World| 2.0 * A - (w.particles.position[1] - w.particles.position[0]).norm();
    let (mut start, mut end) = (None, None);
    let mut previous = overlap(&w);
    while end.is_none() {
        w.step();
        let now = overlap(&w);
        // Crossing times by linear interpolation between steps.
        let crossing = w.time - w.dt * now / (now - previous);
        if previous <= 0.0 && now > 0.0 {
            start = Some(crossing);
        } else if previous > 0.0 && now <= 0.0 {
            end = Some(crossing);
        }
        previous = now;
        if w.time > 0.1 {
            return Err(format!("head-on e = {e} ({law}): the beads never separated").into());
        }
    }
    let relative = w.particles.velocity[1].z - w.particles.velocity[0].z;
    let (start, end) = (start.ok_or("the beads never touched")?, end.ok_or("no separation")?);
    Ok((relative / (2.0 * v), end - start))
}

/// A bead resting on a floor (at its static overlap) with the given initial motion.
pub fn bead_on_floor(contact: &str, velocity: [f64; 3], spin: [f64; 3], fraction: f64) -> Result<World> {
    let z = A - bead_mass(A) * G / (5.1e7 * 4.0 * A);
    let v = |x: [f64; 3]| format!("({:e}, {:e}, {:e})", x[0], x[1], x[2]);
    world(&format!(
        r#"Scene(
        name: "bead on floor",
        materials: {{ "glass": (density: 2600.0, contact: ({contact})) }},
        particles: [Explicit([(position: (0.0, 0.0, {z:e}), radius: {A}, material: "glass",
            velocity: {}, spin: {})])],
        walls: {{ "floor": (shape: Plane((point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))), material: "glass") }},
        time_step: Auto({fraction}),
        stages: [Run((duration: 1.0))],
    )"#,
        v(velocity),
        v(spin)
    ))
}

/// Thrown sliding without spin: (time it starts rolling, its speed then).
pub fn sliding_to_rolling(v0: f64, mu: f64, fraction: f64) -> Result<(f64, f64)> {
    let contact = format!("normal_damping: Restitution(0.3), mu_s: {mu}, mu_d: {mu}");
    let mut w = bead_on_floor(&contact, [v0, 0.0, 0.0], [0.0; 3], fraction)?;
    // Sliding ends when the contact point's velocity v - a w_y vanishes.
    let slip = |w: &World| w.particles.velocity[0].x - A * w.particles.spin[0].y;
    let mut previous = slip(&w);
    while slip(&w) > 0.0 {
        previous = slip(&w);
        w.step();
        if w.time > 0.1 {
            return Err("the thrown bead never started rolling".into());
        }
    }
    let now = slip(&w);
    Ok((w.time - w.dt * now / (now - previous), w.particles.velocity[0].x))
}

/// Rolling at `v0` with rolling friction `mu_r`: the fitted deceleration.
pub fn rolling_deceleration(v0: f64, mu_r: f64, fraction: f64) -> Result<f64> {
    let contact = format!("normal_damping: Restitution(0.3), mu_s: 0.5, mu_d: 0.5, mu_r: {mu_r}");
    let mut w = bead_on_floor(&contact, [v0, 0.0, 0.0], [0.0, v0 / A, 0.0], fraction)?;
    let (mut t, mut v) = (Vec::new(), Vec::new());
    while w.time < 0.1 {
        w.step();
        // Skip the first millisecond, while the rolling spring loads up.
        if w.time > 1e-3 && w.step.is_multiple_of(10) {
            t.push(w.time);
            v.push(w.particles.velocity[0].x);
        }
    }
    Ok(-slope(&t, &v))
}

/// Spinning about the normal at `w0` with torsion friction `mu_o`: the fitted spin decay rate.
pub fn torsion_decay(w0: f64, mu_o: f64, fraction: f64) -> Result<f64> {
    let contact = format!("normal_damping: Restitution(0.3), mu_s: 0.5, mu_d: 0.5, mu_o: {mu_o}");
    let mut w = bead_on_floor(&contact, [0.0; 3], [0.0, 0.0, w0], fraction)?;
    let (mut t, mut spin) = (Vec::new(), Vec::new());
    while w.particles.spin[0].z > 0.2 * w0 {
        w.step();
        if w.time > 1e-3 && w.step.is_multiple_of(10) {
            t.push(w.time);
            spin.push(w.particles.spin[0].z);
        }
        if w.time > 1.0 {
            return Err("the spin did not decay within 1 s".into());
        }
    }
    Ok(-slope(&t, &spin))
}
