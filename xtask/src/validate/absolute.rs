//! `absolute-reading`: the literal reading of Table 1's stiffness, k = 5.1e7 N/m for every pair
//! (docs/model.md section 4, "Stiffness"): its critical step against Table 1's dt, the engine's
//! refusal of that dt, and the hourglass pulled at a stable step beside the scaled reading.

use super::Context;
use super::hourglass::{
    self, PULL_HEADER, bookkeeping_test, describe, pull, pull_row, pull_scene, sigma, with_load_end,
};
use super::math::bead_mass;
use super::result::{Findings, Table, Test, quantity};
use crate::Result;
use grainbond::{RunError, World, run_scene};
use grainbond_contact::{ContactMaterial, StiffnessReading, pair_stiffness};
use grainbond_geom::math::Vector;
use grainbond_scene::{HourglassSpec, Scene, Stage, TimeStep, failure_end};
use serde_json::json;

/// The pull rate of the comparison (m/s).
const RATE: f64 = 1e-3;
/// Largest travel of the compared pulls in the quick profile (m): the absolute reading's step
/// is 40 times shorter than Table 1's; `--full` keeps the other checks' limit.
const QUICK_TRAVEL: f64 = 3e-5;

pub fn run(ctx: &Context) -> Result<Findings> {
    let scaled = HourglassSpec::default();
    let absolute = HourglassSpec {
        contact: ContactMaterial { stiffness: StiffnessReading::Absolute, ..scaled.contact.clone() },
        ..scaled.clone()
    };
    let packing = hourglass::packing(ctx, &scaled)?;
    let mut tests = Vec::new();
    let mut steps = Table::new(
        "Critical time steps of the settled hourglass packing (pour seed 1) under each reading",
        &[
            "reading",
            "k_n of a 4 mm pair (N/m)",
            "docs/model.md 5: 2/sqrt(2k/m), 4 mm pair",
            "engine bound, unbonded",
            "engine bound, bonded",
            "Table 1's dt / bonded bound",
        ],
    );
    let m = bead_mass(2e-3);
    let k_scaled = pair_stiffness(5.1e7, StiffnessReading::Scaled, 2e-3, Some(2e-3));
    let mut critical = Vec::new();
    for (name, spec) in [("scaled", &scaled), ("absolute", &absolute)] {
        let scene = pull_scene(spec, &packing)?;
        let mut world = World::build(&scene)?;
        let unbonded = world.stability().critical;
        world.activate_bonds(&spec.bond, spec.contact.stiffness, 0.0)?;
        let bonded = world.stability().critical;
        let k = pair_stiffness(spec.contact.k_n, spec.contact.stiffness, 2e-3, Some(2e-3));
        let formula = 2.0 / (2.0 * k / m).sqrt();
        steps.row(vec![
            name.into(),
            quantity(k, ""),
            quantity(formula, "s"),
            quantity(unbonded, "s"),
            quantity(bonded, "s"),
            format!("{:.2}", spec.time_step / bonded),
        ]);
        critical.push((name, unbonded, bonded, formula));
    }
    let (_, _, scaled_bonded, _) = critical[0];
    let (_, _, absolute_bonded, formula_critical) = critical[1];
    tests.push(Test::info(
        "Table 1's dt under the scaled reading against the engine's bonded bound",
        "the engine's bound is a Gershgorin bound, below the true limit; whether the step is stable is judged \
         by the relaxation run below",
        "-",
        format!("dt = {:.2} dt_crit", scaled.time_step / scaled_bonded),
    ));
    // The model's own estimate (docs/model.md 5) for the stiffest pair, two 4 mm beads, in the engine's
    // absence (the table's formula column): under the absolute reading Table 1's dt must lie above it.
    tests.push(Test::holds(
        "Table 1's dt under the absolute reading",
        "docs/model.md 5: dt_crit = 2/sqrt(2k/m) for two 4 mm beads, k = 5.1e7 N/m",
        format!("dt > {}", quantity(formula_critical, "s")),
        format!(
            "dt = {:.2} x the formula's step ({:.1} x the engine's bonded bound)",
            absolute.time_step / formula_critical,
            absolute.time_step / absolute_bonded
        ),
        absolute.time_step > formula_critical,
    ));
    ctx.progress("the absolute reading at Table 1's dt (must be refused)");
    let refusal = run_scene(&pull_scene(&absolute, &packing)?, None);
    let (refused, message) = match &refusal {
        Err(e @ RunError::UnstableTimeStep { .. }) => (true, e.to_string()),
        Err(e) => (false, format!("another error: {e}")),
        Ok(_) => (false, "it ran".into()),
    };
    tests.push(Test::holds(
        "the engine refuses Table 1's dt under the absolute reading",
        "docs/model.md 5: refuse dt above dt_safety x dt_crit unless allow_unstable_dt",
        "RunError::UnstableTimeStep",
        if refused { "refused".to_string() } else { message.clone() },
        refused,
    ));

    // The absolute scene at a stable step: Auto(0.5) of the bound after bonding.
    let stable = |mut scene: Scene| {
        scene.time_step = TimeStep::Auto(0.5);
        scene.dt_safety = 1.0;
        scene
    };
    // The packing as the scene bonds it, with the pour's residual velocities and spins: bonds,
    // grips, walls removed and the 10 ms of relaxation, no pull.
    let mut relaxation = Table::new(
        "The settled packing bonded as the scene bonds it (with the pour's residual velocities and spins), \
         through the 10 ms of relaxation after the walls are removed, without the pull",
        &["reading", "dt (s)", "bonds", "broken in the relaxation", "steps", "wall (s)"],
    );
    let mut relaxed = Vec::new();
    for (name, spec) in [("scaled", &scaled), ("absolute", &absolute)] {
        let mut scene = pull_scene(spec, &packing)?;
        let relax = scene.stages.iter().position(|s| matches!(s, Stage::Run(_))).ok_or("no relaxation stage")?;
        scene.stages.truncate(relax + 1);
        if name == "absolute" {
            scene = stable(scene);
        }
        ctx.progress(format!("{name} reading: bonding the packing as settled, 10 ms of relaxation"));
        let outcome = run_scene(&scene, None);
        if name == "scaled" {
            tests.push(Test::holds(
                "Table 1's dt under the scaled reading keeps the bonded packing stable",
                "energy balance: the watchdog stops a run whose kinetic energy exceeds 10 x the energy it received",
                "10 ms of relaxation without divergence",
                match &outcome {
                    Ok(o) => format!("ran {} steps", o.summary.steps),
                    Err(e) => format!("{e}"),
                },
                outcome.is_ok(),
            ));
        }
        let outcome = outcome?;
        let bonds = outcome.summary.bonds.as_ref().ok_or("no bonds")?;
        relaxation.row(vec![
            name.into(),
            quantity(outcome.summary.time_step_s, ""),
            format!("{}", bonds.created),
            format!("{}", bonds.broken.total()),
            format!("{}", outcome.summary.steps),
            format!("{:.0}", outcome.summary.wall_time_s),
        ]);
        relaxed.push(json!({"reading": name, "created": bonds.created, "broken": bonds.broken}));
    }
    // Both readings pulled from the same positions at rest. A grip that starts at v loads the
    // bond to a free bead by up to v sqrt(k m) at once: with the absolute stiffness that reaches
    // C from 6 mm/s, so the comparison is made at 1e-3 m/s.
    let travel = if ctx.full { hourglass::max_travel(RATE) } else { QUICK_TRAVEL };
    let until = failure_end(travel, None);
    let mut pulls = Table::new(
        format!(
            "Pulls at {RATE:e} m/s from the packing at rest, load stage ended at {} um of travel at most; v \
             sqrt(k m)/C is the force a grip starting at v puts at once on the bond to a free 4 mm bead, relative \
             to C",
            travel * 1e6
        ),
        &[&["reading"][..], &PULL_HEADER[..], &["dt (s)", "grip step v dt / (C/k)", "v sqrt(k m)/C"]].concat(),
    );
    let mut at_rest = (*packing).clone();
    for p in &mut at_rest.particles {
        p.velocity = Vector::zeros();
        p.spin = Vector::zeros();
    }
    let mut compared = Vec::new();
    let mut all = Vec::new();
    let mut sigmas = Vec::new();
    for (name, spec, k) in [("scaled", &scaled, k_scaled), ("absolute", &absolute, 5.1e7)] {
        let spec = HourglassSpec { pull_velocity: RATE, ..spec.clone() };
        let mut scene = with_load_end(pull_scene(&spec, &at_rest)?, until.clone());
        if name == "absolute" {
            scene = stable(scene);
            ctx.progress("absolute reading at half its critical step (a few minutes)");
        }
        let label = format!("{name}-at-rest-v{RATE:e}");
        let p = pull(ctx, &label, &scene)?;
        let mut row = vec![if name == "scaled" { "scaled, Table 1's dt".into() } else { "absolute, Auto(0.5)".into() }];
        row.extend(pull_row(label.clone(), &p)?);
        row.push(quantity(p.time_step_s, ""));
        row.push(format!("{:.3}", RATE * p.time_step_s / (0.42 / k)));
        row.push(format!("{:.2}", RATE * (k * m).sqrt() / 0.42));
        pulls.row(row);
        sigmas.push(sigma(&p)?);
        compared.push(json!({"reading": name, "v_m_s": RATE, "time_step_s": p.time_step_s,
            "traction": p.traction, "broken": p.broken}));
        all.push((label, p));
    }
    tests.push(Test::compare(
        "sigma_M, absolute reading at dt = Auto(0.5)",
        format!("the scaled reading, same positions at rest, rate ({RATE:e} m/s) and load end"),
        sigmas[0],
        sigmas[1],
        "kPa",
    ));
    let (s_scaled, s_absolute) = (tests[tests.len() - 1].expected.clone(), tests[tests.len() - 1].measured.clone());
    tests.extend(bookkeeping_test(&all));
    let summary = format!(
        "Table 1's dt is {:.1} x the absolute reading's critical step ({}); at {RATE:e} m/s from the packing at \
         rest sigma_M {s_absolute} (absolute, Auto(0.5)) against {s_scaled} (scaled)",
        absolute.time_step / absolute_bonded,
        if refused { "refused" } else { "NOT refused" },
    );
    Ok(Findings {
        title: "The absolute stiffness reading".into(),
        summary,
        method: format!(
            "{} The absolute reading takes k_n = k_s = 5.1e7 N/m and k_r = k_o = 5.1e6 N/m for every pair and bond. \
             Both readings start from the same settled packing (the scaled pour; the pour is frictional and only \
             fixes the positions, and every bond is stress-free at creation). The critical steps are the engine's \
             bound (`World::stability`) before and after bonding; the refused run is the absolute scene at Table \
             1's dt. The packing as settled (with the pour's residual velocities and spins, as the scene bonds \
             it) is run through the relaxation under both readings; the compared pulls start from the same \
             positions at rest and run at {RATE:e} m/s.",
            describe(&scaled),
        ),
        tests,
        tables: vec![steps, relaxation, pulls],
        figures: Vec::new(),
        notes: vec![
            format!("The refusal: {message}"),
            format!(
                "Under the absolute reading a bond breaks after C/k = {:.1} nm of stretch, and a grip starting at \
                 v loads a bond to a free bead by v sqrt(k m) at once, C already at {:.1} mm/s (scaled: {:.0} mm/s). \
                 The same holds for the relative motion the pour leaves: bonded as settled, most bonds of the \
                 absolute reading break in the relaxation, before any pull.",
                0.42 / 5.1e7 * 1e9,
                0.42 / (5.1e7 * m).sqrt() * 1e3,
                0.42 / (k_scaled * m).sqrt() * 1e3
            ),
            "Multiplying every stiffness by lambda at equal masses leaves the forces unchanged when \
             displacements shrink by lambda and times by sqrt(lambda). The absolute reading is the scaled one \
             with lambda = 1/(4 a_ij) per pair (250 for two 4 mm beads, 210 to 310 over the polydisperse \
             pairs), so pulled at v it behaves roughly like the scaled reading at sqrt(lambda) v, about 16 v, \
             and its travel counts about 250 times: at 1e-3 m/s compare hourglass-rate between 1e-2 and 3e-2 \
             m/s, and read the bonds it breaks in the pull as those of a scaled pull about 250 times longer."
                .into(),
        ],
        data: json!({
            "critical_steps_s": critical.iter().map(|(n, u, b, _)| json!({"reading": n, "unbonded": u, "bonded": b})).collect::<Vec<_>>(),
            "refused": refused,
            "relaxation": relaxed,
            "pulls": compared,
        }),
    })
}
