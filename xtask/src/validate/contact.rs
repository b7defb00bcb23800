//! `contact`: the frictional contact laws against rigid-body and oscillator solutions
//! (MODEL.md section 3, Luding 2008), set up as in `tests/collision.rs` and `tests/friction.rs`.

use super::Context;
use super::math::{bead_mass, slope};
use super::result::{Findings, Table, Test, quantity};
use crate::Result;
use grainbond::World;
use grainbond_contact::damping_for_restitution;
use grainbond_io::{Chart, Series, SeriesStyle};
use grainbond_scene::Scene;
use serde_json::json;
use std::f64::consts::PI;

const A: f64 = 2e-3;
/// Pair stiffness of two 4 mm beads, `4 k_n a a/(2 a)` with `k_n = 5.1e7 N/m^2` (scaled).
const K_PAIR: f64 = 5.1e7 * 2.0 * A;
const G: f64 = 9.81;
const TOLERANCE: f64 = 0.01;
const RESTITUTIONS: [f64; 5] = [0.1, 0.3, 0.5, 0.7, 0.9];

fn world(text: &str) -> Result<World> {
    let scene = Scene::from_ron(text, "validate contact scene")?;
    Ok(World::from_scene(&scene)?)
}

/// Damping rate `eta`, undamped and damped angular frequencies of a bead pair with restitution `e`.
fn oscillator(e: f64) -> (f64, f64, f64) {
    let m = 0.5 * bead_mass(A);
    let gamma = damping_for_restitution(e, K_PAIR, m);
    let eta = gamma / (2.0 * m);
    let omega0 = (K_PAIR / m).sqrt();
    (eta, omega0, (omega0 * omega0 - eta * eta).sqrt())
}

/// The restitution of the repulsive-only law: the pair leaves when `k delta + gamma delta' = 0`,
/// at `tan(omega t*) = -2 eta omega / (omega0^2 - 2 eta^2)`, with the speed `delta'(t*)`.
fn repulsive_only_restitution(e: f64) -> f64 {
    let (eta, omega0, omega) = oscillator(e);
    let phase = PI - (2.0 * eta * omega).atan2(omega0 * omega0 - 2.0 * eta * eta);
    let t_star = phase / omega;
    -(-eta * t_star).exp() * ((omega * t_star).cos() - eta / omega * (omega * t_star).sin())
}

/// Two beads meeting head-on at relative speed `2 v`: (restitution, contact duration).
fn head_on(e: f64, law: &str, dt: f64) -> Result<(f64, f64)> {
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
fn bead_on_floor(contact: &str, velocity: [f64; 3], spin: [f64; 3], fraction: f64) -> Result<World> {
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
fn sliding_to_rolling(v0: f64, mu: f64, fraction: f64) -> Result<(f64, f64)> {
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
fn rolling_deceleration(v0: f64, mu_r: f64, fraction: f64) -> Result<f64> {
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
fn torsion_decay(w0: f64, mu_o: f64, fraction: f64) -> Result<f64> {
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

pub fn run(ctx: &Context) -> Result<Findings> {
    let (linear_steps, cut_steps, fraction) = if ctx.full { (200.0, 1600.0, 0.02) } else { (50.0, 400.0, 0.05) };
    let mut tests = Vec::new();
    let mut collisions = Table::new(
        "Head-on collisions of two 4 mm glass beads at 0.1 m/s (k = 2.04e5 N/m, m_ij = m/2)",
        &["law", "requested e", "dt", "measured e", "analytic e", "error", "duration (s)", "pi/omega (s)", "error"],
    );
    let mut points = json!([]);
    let (mut linear, mut cut) = (Vec::new(), Vec::new());
    for e in RESTITUTIONS {
        let (_, _, omega) = oscillator(e);
        let t_c = PI / omega;
        ctx.progress(format!("head-on collisions, e = {e}"));
        let (measured, duration) = head_on(e, "Linear", t_c / linear_steps)?;
        tests.push(Test::relative(
            format!("linear law: restitution, e = {e}"),
            "requested e (MODEL.md 3, exact for the linear law)",
            e,
            measured,
            "",
            TOLERANCE,
        ));
        tests.push(Test::relative(
            format!("linear law: contact duration, e = {e}"),
            "pi / sqrt(k/m_ij - eta^2), eta = gamma_n/(2 m_ij)",
            t_c,
            duration,
            "s",
            TOLERANCE,
        ));
        collisions.row(vec![
            "Linear".into(),
            format!("{e}"),
            format!("t_c/{linear_steps}"),
            format!("{measured:.5}"),
            format!("{e:.5}"),
            format!("{:+.3} %", 100.0 * (measured / e - 1.0)),
            quantity(duration, ""),
            quantity(t_c, ""),
            format!("{:+.3} %", 100.0 * (duration / t_c - 1.0)),
        ]);
        let expected_cut = repulsive_only_restitution(e);
        let (measured_cut, _) = head_on(e, "RepulsiveOnly", t_c / cut_steps)?;
        tests.push(Test::relative(
            format!("repulsive-only law: restitution, e = {e}"),
            "release speed delta'(t*) at k delta + gamma delta' = 0 (docs/decisions.md)",
            expected_cut,
            measured_cut,
            "",
            TOLERANCE,
        ));
        collisions.row(vec![
            "RepulsiveOnly".into(),
            format!("{e}"),
            format!("t_c/{cut_steps}"),
            format!("{measured_cut:.5}"),
            format!("{expected_cut:.5}"),
            format!("{:+.3} %", 100.0 * (measured_cut / expected_cut - 1.0)),
            String::new(),
            String::new(),
            String::new(),
        ]);
        linear.push((e, measured));
        cut.push((e, measured_cut));
        points.as_array_mut().expect("an array").push(json!({
            "e": e, "linear_e": measured, "linear_duration_s": duration, "contact_time_s": t_c,
            "repulsive_only_e": measured_cut, "repulsive_only_analytic_e": expected_cut,
        }));
    }

    ctx.progress("sliding, rolling and spinning bead on a floor");
    let (v0, mu) = (0.1, 0.3);
    let (t_roll, v_roll) = sliding_to_rolling(v0, mu, fraction)?;
    tests.push(Test::relative(
        "thrown bead: time to rolling",
        "2 v0/(7 mu g), v0 = 0.1 m/s, mu = 0.3",
        2.0 * v0 / (7.0 * mu * G),
        t_roll,
        "s",
        TOLERANCE,
    ));
    tests.push(Test::relative("thrown bead: speed when rolling", "5/7 v0", 5.0 / 7.0 * v0, v_roll, "m/s", TOLERANCE));
    let mu_r = 0.05;
    let deceleration = rolling_deceleration(v0, mu_r, fraction)?;
    tests.push(Test::relative(
        "rolling bead: deceleration",
        "5/7 mu_r g, mu_r = 0.05",
        5.0 / 7.0 * mu_r * G,
        deceleration,
        "m/s^2",
        TOLERANCE,
    ));
    let (w0, mu_o) = (50.0, 0.05);
    let decay = torsion_decay(w0, mu_o, fraction)?;
    tests.push(Test::relative(
        "spinning bead: spin decay rate",
        "5 mu_o g/(2 a), mu_o = 0.05, a = 2 mm",
        5.0 * mu_o * G / (2.0 * A),
        decay,
        "rad/s^2",
        TOLERANCE,
    ));

    let mut chart = Chart::new("Restitution of head-on collisions", "requested restitution e", "measured restitution");
    let grid: Vec<f64> = (1..=95).map(|k| k as f64 / 100.0).collect();
    chart.series.push(Series::new("linear law: e", grid.iter().map(|&e| (e, e)).collect(), SeriesStyle::Line));
    chart.series.push(Series::new(
        "repulsive-only law: analytic release",
        grid.iter().map(|&e| (e, repulsive_only_restitution(e))).collect(),
        SeriesStyle::Line,
    ));
    chart.series.push(Series::new("linear law, measured", linear, SeriesStyle::Points));
    chart.series.push(Series::new("repulsive-only law, measured", cut, SeriesStyle::Points));
    let figure = ctx.figure(
        &chart,
        "contact_restitution",
        "Measured restitution of head-on collisions against the requested e, with the linear law's exact e and \
         the repulsive-only law's analytic release",
    )?;
    let failed = tests.iter().filter(|t| t.verdict == super::result::Verdict::Fail).count();
    Ok(Findings {
        title: "Frictional contact laws".into(),
        summary: format!("{} of {} contact quantities within 1 % of their formulas", tests.len() - failed, tests.len()),
        method: format!(
            "Two 4 mm glass beads (scaled stiffness, k = 2.04e5 N/m) collide head-on at 0.1 m/s with the linear \
             spring-dashpot law (dt = t_c/{linear_steps}) and with MODEL.md's repulsive-only law (dt = \
             t_c/{cut_steps}: its kink at release makes the error first order in dt). Restitution and duration \
             are compared with the damped linear oscillator; the repulsive-only law with its own analytic release \
             speed. A bead on a floor (dt = {fraction} of the critical step), thrown without spin, must start \
             rolling at t = 2 v0/(7 mu g) with v = 5/7 v0; rolling with rolling friction mu_r it decelerates at \
             5/7 mu_r g; spinning about the normal with torsion friction mu_o its spin decays at 5 mu_o g/(2a). \
             Tolerance 1 % on every quantity."
        ),
        tests,
        tables: vec![collisions],
        figures: vec![figure],
        notes: Vec::new(),
        data: json!({
            "collisions": points,
            "sliding": {"t_roll_s": t_roll, "v_roll_m_s": v_roll},
            "rolling_deceleration_m_s2": deceleration,
            "torsion_decay_rad_s2": decay,
        }),
    })
}
