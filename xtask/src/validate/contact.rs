//! `contact`: the frictional contact laws against rigid-body and oscillator solutions
//! (docs/model.md section 3, Luding 2008), run by the cases of
//! `grainbond_suite::contact_cases`, which `tests/collision.rs` and `tests/friction.rs` run too.

use super::Context;
use super::result::{Findings, Table, Test, quantity};
use crate::Result;
use grainbond_io::{Chart, Series, SeriesStyle};
use grainbond_suite::contact_cases::{
    A, G, head_on, oscillator, repulsive_only_restitution, rolling_deceleration, sliding_to_rolling, torsion_decay,
};
use serde_json::json;
use std::f64::consts::PI;

const TOLERANCE: f64 = 0.01;
const RESTITUTIONS: [f64; 5] = [0.1, 0.3, 0.5, 0.7, 0.9];

pub fn run(ctx: &Context) -> Result<Findings> {
    let (linear_steps, cut_steps, fraction) = if ctx.full { (200.0, 1600.0, 0.02) } else { (50.0, 400.0, 0.05) };
    let mut tests = Vec::new();
    let mut collisions = Table::new(
        "Head-on collisions of two 4 mm glass beads at 0.1 m/s (k = 2.04e5 N/m, m_ij = m/2)",
        &["law", "requested e", "dt", "measured e", "analytic e", "error", "duration (s)", "pi/omega (s)", "error"],
    );
    let mut points = Vec::new();
    let (mut linear, mut cut) = (Vec::new(), Vec::new());
    for e in RESTITUTIONS {
        let (_, _, omega) = oscillator(e);
        let t_c = PI / omega;
        ctx.progress(format!("head-on collisions, e = {e}"));
        let (measured, duration) = head_on(e, "Linear", t_c / linear_steps)?;
        tests.push(Test::relative(
            format!("linear law: restitution, e = {e}"),
            "requested e (docs/model.md 3, exact for the linear law)",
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
        points.push(json!({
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
             spring-dashpot law (dt = t_c/{linear_steps}) and with the repulsive-only law of docs/model.md (dt = \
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
