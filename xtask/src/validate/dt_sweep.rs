//! `dt-sweep`: velocity Verlet's energy error against the time step, from 0.02 to 1.5 times the
//! engine's exact critical step (docs/model.md section 5, `World::exact_stability`), for a
//! spinning bonded pair and a small bonded lattice; where the integration really becomes
//! unstable, against the exact limit and the Gershgorin bound, for those two and the bonded
//! hourglass packing; and the guard that refuses a step above the critical one.
//!
//! The error is judged against velocity Verlet's own analysis: for a linear system it is of
//! second order in dt, and it is bounded. Each normal mode of frequency omega keeps
//! `E' = E_kin + (1 - q) E_pot` exactly, with `q = (omega dt)^2/4`, so the energy of the whole
//! system stays within `q/(1 - q)` of its start for the fastest mode's `q` (below the stability
//! limit `omega dt < 2`). The pair's fastest frequency is known (`omega^2 = 7 k_s/m`); the
//! lattice's is the exact limit's `2/dt_crit`.

use super::Context;
use super::hourglass::{packing, pull_scene};
use super::math::{bead_mass, log_log_slope};
use super::result::{Findings, Table, Test, Verdict};
use crate::Result;
use grainbond::{RunError, World, run_scene};
use grainbond_bond::bond_energy;
use grainbond_geom::sphere_sphere;
use grainbond_io::{Chart, HLine, Series, SeriesStyle};
use grainbond_scene::{HourglassSpec, Scene, Stage};
use rand::{Rng, SeedableRng};
use serde_json::json;
use std::f64::consts::PI;
use std::time::Instant;

/// A relative energy error above this (or a non-finite state) counts as diverged.
const DIVERGED: f64 = 1e3;
const A: f64 = 2e-3;
/// Pair spring of two 4 mm beads under the scaled reading (N/m).
const K: f64 = 5.1e7 * 2.0 * A;

/// The largest time-step fraction of the fit of the error's order: well inside the asymptotic
/// range (omega dt below 0.4 for the pair).
const ASYMPTOTIC: f64 = 0.2;

/// A test system: its particles (RON entries).
struct System {
    name: &'static str,
    particles: String,
    /// Its fastest frequency in closed form (rad/s); `None`: the exact limit's.
    omega_max: Option<f64>,
}

/// Velocity Verlet's bound on the relative energy error of a linear system whose fastest mode
/// has `omega dt` (module docs); `None` at or beyond the stability limit.
fn verlet_bound(omega_dt: f64) -> Option<f64> {
    let q = 0.25 * omega_dt * omega_dt;
    (q < 1.0).then(|| q / (1.0 - q))
}

fn bead(x: [f64; 3], v: [f64; 3], w: [f64; 3]) -> String {
    format!(
        "(position: ({:e}, {:e}, {:e}), radius: {A}, material: \"glass\", velocity: ({:e}, {:e}, {:e}), spin: ({:e}, {:e}, {:e})),",
        x[0], x[1], x[2], v[0], v[1], v[2], w[0], w[1], w[2]
    )
}

fn systems() -> Vec<System> {
    // One bead spinning at 5 rad/s about an axis across the bond excites the fastest mode of the
    // pair, shear coupled with rotation (omega^2 = 7 k_s/m), as in tests/stability.rs.
    let pair = bead([0.0; 3], [0.0; 3], [0.0, 5.0, 0.0]) + &bead([0.0, 0.0, 2.0 * A], [0.0; 3], [0.0; 3]);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
    let mut lattice = String::new();
    for k in 0..27 {
        let x = [(k % 3) as f64, ((k / 3) % 3) as f64, (k / 9) as f64].map(|c| 2.0 * A * c);
        let mut random = |scale: f64| [0; 3].map(|_| scale * (2.0 * rng.random::<f64>() - 1.0));
        let (v, w) = (random(1e-3), random(0.5));
        lattice += &bead(x, v, w);
    }
    let omega = (7.0 * K / bead_mass(A)).sqrt();
    vec![
        System { name: "spinning bonded pair", particles: pair, omega_max: Some(omega) },
        System { name: "bonded 3x3x3 lattice, random velocities and spins", particles: lattice, omega_max: None },
    ]
}

/// The system's scene: Table 1's glass and bond, no gravity, no damping, bonded at once.
fn scene(system: &System, dt: f64, allow: bool, duration: f64) -> Result<Scene> {
    let text = format!(
        r#"Scene(
    name: "dt sweep: {}",
    materials: {{ "glass": (density: 2600.0, bond: Some(())) }},
    particles: [Explicit([{}])],
    gravity: (0.0, 0.0, 0.0),
    time_step: Fixed({dt:e}),
    allow_unstable_dt: {allow},
    record: (interval: 1.0, probes: [KineticEnergy]),
    stages: [Bond((material: "glass", tolerance: 1e-9)), Run((duration: {duration:e}))],
    output: (final_checkpoint: false, plot: false),
)"#,
        system.name, system.particles
    );
    Ok(Scene::from_ron(&text, "validate dt sweep")?)
}

/// The world of a scene that starts with a Bond stage, bonded as that stage would.
pub fn bonded_world(scene: &Scene) -> Result<World> {
    let mut world = World::build(scene)?;
    let Some(Stage::Bond(stage)) = scene.stages.first() else { return Err("the scene has no Bond stage".into()) };
    let material = &scene.materials[&stage.material];
    let bond = material.bond.as_ref().ok_or("no bond material")?;
    world.activate_bonds(bond, material.contact.stiffness, stage.tolerance)?;
    Ok(world)
}

/// Kinetic energy plus the elastic energy of the four springs of every intact bond (J). No
/// unbonded contact forms while the systems stay stable (`energy_error` checks it), and
/// `World::elastic_energy` is not used: it counts every overlapping pair, bonded ones included.
fn energy(world: &World) -> Result<f64> {
    let p = &world.particles;
    let mut e = world.kinetic_energy();
    if let Some(b) = &world.bonds {
        for k in (0..b.store.len()).filter(|&k| !b.store.is_broken(k)) {
            let (i, j) = b.store.pair(k);
            let (i, j) = (i as usize, j as usize);
            let g = sphere_sphere(p.position[i], p.radius[i], p.position[j], p.radius[j]).ok_or("coincident beads")?;
            let params = b.material.pair_parameters(b.reading, p.radius[i], p.radius[j]);
            e += bond_energy(&g, &params, &b.store.state(k));
        }
    }
    Ok(e)
}

/// Steps the bonded system at `fraction` of `critical` for `duration`: the largest relative
/// energy error, or `None` if it diverged (non-finite state, an energy error above
/// `DIVERGED`, or a broken bond: the loads start over two hundred times below the thresholds, so
/// only a runaway breaks one).
fn energy_error(system: &System, fraction: f64, critical: f64, duration: f64) -> Result<Option<f64>> {
    let mut world = bonded_world(&scene(system, fraction * critical, true, duration)?)?;
    let e0 = energy(&world)?;
    let mut worst: f64 = 0.0;
    while world.time < duration {
        world.step();
        let broken = world.bonds.as_ref().is_some_and(|b| !b.broken.is_empty());
        let error = (energy(&world)? / e0 - 1.0).abs();
        if broken || !error.is_finite() || !world.state_is_finite() || error > DIVERGED {
            return Ok(None);
        }
        if world.contact_count() > 0 {
            return Err(format!("{}: an unbonded contact formed at dt = {fraction} dt_crit", system.name).into());
        }
        worst = worst.max(error);
    }
    Ok(Some(worst))
}

/// The smallest unstable fraction between a stable `lo` and an unstable `hi`, by bisection.
fn onset(system: &System, (mut lo, mut hi): (f64, f64), critical: f64, duration: f64, steps: usize) -> Result<f64> {
    for _ in 0..steps {
        let mid = 0.5 * (lo + hi);
        if energy_error(system, mid, critical, duration)?.is_some() { lo = mid } else { hi = mid }
    }
    Ok(0.5 * (lo + hi))
}

/// Steps of each run of the bonded hourglass: over 600 periods of its fastest mode, in which an
/// unstable mode even 1e-4 above the limit grows by e^50 from round-off.
const HOURGLASS_STEPS: usize = 2000;

/// The built-in hourglass sample (`HourglassSpec::default()`), bonded on the settled packing
/// the hourglass checks share (`hourglass::packing`): its scene from the Bond stage on, and the
/// bonded world.
fn bonded_hourglass(ctx: &Context) -> Result<(Scene, World)> {
    let spec = HourglassSpec::default();
    let scene = pull_scene(&spec, &*packing(ctx, &spec)?)?;
    let world = bonded_world(&scene)?;
    Ok((scene, world))
}

/// Whether the bonded hourglass stays stable for [`HOURGLASS_STEPS`] at `dt`: no bond breaks
/// (the sample rests on its walls, far below any threshold), the state stays finite and the
/// kinetic energy below the sample's weight times a diameter (its beads would be flying).
fn hourglass_stable(bonded: &World, dt: f64) -> bool {
    let mut world = bonded.clone();
    world.dt = dt;
    let p = &world.particles;
    let scale = p.mass.iter().sum::<f64>() * world.gravity.norm() * 2.0 * p.largest_radius();
    for _ in 0..HOURGLASS_STEPS {
        world.step();
        let broken = world.bonds.as_ref().is_some_and(|b| !b.broken.is_empty());
        if broken || !world.state_is_finite() || world.kinetic_energy() > scale {
            return false;
        }
    }
    true
}

/// The bonded hourglass packing: the exact limit and its cost, the onset of instability
/// bisected between a stable and an unstable fraction of it, the Gershgorin bound, and the
/// guard at safety 1 on Table 1's step and on either side of the exact limit.
fn hourglass(ctx: &Context, bisections: usize, tests: &mut Vec<Test>) -> Result<serde_json::Value> {
    let (mut scene, bonded) = bonded_hourglass(ctx)?;
    let started = Instant::now();
    let exact = bonded.exact_stability().ok_or("the eigensolver did not converge on the hourglass")?;
    let cost = started.elapsed().as_secs_f64();
    let (critical, gershgorin) = (exact.critical, bonded.stability().critical);
    ctx.progress(format!(
        "bonded hourglass: dt_crit = {critical:.4e} s ({} degrees of freedom, {cost:.2} s; Gershgorin {gershgorin:.4e} s)",
        exact.dof
    ));
    let scan = [0.9, 0.95, 0.99, 1.01, 1.05, 1.2, 1.5, 2.0];
    let mut bracket = None;
    let mut lo = None;
    for &f in &scan {
        if hourglass_stable(&bonded, f * critical) {
            lo = Some(f);
        } else {
            bracket = lo.map(|lo| (lo, f));
            break;
        }
    }
    let onset = match bracket {
        Some((mut lo, mut hi)) => {
            for _ in 0..bisections {
                let mid = 0.5 * (lo + hi);
                if hourglass_stable(&bonded, mid * critical) { lo = mid } else { hi = mid }
            }
            0.5 * (lo + hi)
        }
        None => f64::NAN,
    };
    ctx.progress(format!("bonded hourglass: unstable from {onset:.4} dt_crit"));
    tests.push(Test::relative(
        "bonded hourglass packing: onset of instability against the exact limit",
        "docs/model.md 5: dt_crit = 2/omega_max of the bonds, contacts and wall contacts",
        1.0,
        onset,
        "dt_crit",
        0.01,
    ));
    tests.push(Test::info(
        "bonded hourglass packing: the exact limit and its cost",
        format!(
            "largest eigenvalue of {} degrees of freedom ({})",
            exact.dof,
            if exact.dense { "dense" } else { "Krylov" }
        ),
        "",
        format!("{critical:.4e} s in {cost:.2} s of wall time"),
    ));
    tests.push(Test::info(
        "bonded hourglass packing: the Gershgorin bound",
        "docs/model.md 5: block Gershgorin discs of the same springs, conservative",
        "< 1 dt_crit",
        format!("{:.3} dt_crit ({gershgorin:.4e} s)", gershgorin / critical),
    ));
    scene.dt_safety = 1.0;
    let table1 = HourglassSpec::default().time_step;
    for (what, dt) in [("Table 1's step", table1), ("1.01 dt_crit", 1.01 * critical), ("0.99 dt_crit", 0.99 * critical)]
    {
        let mut world = bonded.clone();
        world.dt = dt;
        let accepted = world.check_time_step(&scene).is_ok();
        let expected = dt <= critical;
        let verdict = |yes: bool| if yes { "accepted" } else { "refused" };
        tests.push(Test::holds(
            format!("bonded hourglass packing: the guard at dt_safety 1 on {what} ({dt:.4e} s)"),
            "docs/model.md 5: accepted if and only if dt <= the exact limit",
            verdict(expected),
            verdict(accepted),
            accepted == expected,
        ));
    }
    Ok(json!({"system": "bonded hourglass packing", "critical_s": critical, "gershgorin_s": gershgorin,
        "dof": exact.dof, "eigen_wall_s": cost, "onset_fraction": onset, "table1_dt_s": table1}))
}

pub fn run(ctx: &Context) -> Result<Findings> {
    let grid: Vec<f64> = if ctx.full {
        (1..=75).map(|k| 0.02 * k as f64).collect()
    } else {
        vec![0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.3, 1.4, 1.5]
    };
    let (periods, bisections) = if ctx.full { (1000.0, 20) } else { (200.0, 12) };
    let m = bead_mass(A);
    let omega = (7.0 * K / m).sqrt();
    let duration = periods * 2.0 * PI / omega;
    let mut tests = Vec::new();
    let mut table = Table::new(
        format!(
            "Largest relative energy error over {periods} periods of the pair's fastest mode ({duration:.2e} s), \
             and the watchdog's verdict on the same run (`run_scene`, allow_unstable_dt)"
        ),
        &["system", "dt / dt_crit", "dt (s)", "energy error", "watchdog"],
    );
    let mut chart = Chart::new(
        "Velocity Verlet: energy error against the time step",
        "dt / dt_crit (exact limit)",
        "largest relative energy error",
    );
    chart.y_log = true;
    chart.hlines.push(HLine::new(format!("diverged (drawn at {DIVERGED:e})"), DIVERGED));
    let mut data = Vec::new();
    let mut data_rows = Vec::new();
    let mut orders = Vec::new();
    for system in systems() {
        let bonded = bonded_world(&scene(&system, 1e-9, false, duration)?)?;
        let critical = bonded.exact_stability().ok_or("the eigensolver did not converge")?.critical;
        let gershgorin = bonded.stability().critical;
        ctx.progress(format!("{}: dt_crit = {critical:.4e} s (Gershgorin bound {gershgorin:.4e} s)", system.name));
        let omega_max = system.omega_max.unwrap_or(2.0 / critical);
        let (mut stable, mut diverged) = (Vec::new(), Vec::new());
        let mut all_below_critical_stable = true;
        let (mut missed, mut false_alarms) = (0, 0);
        let mut rows = Vec::new();
        for &f in &grid {
            let error = energy_error(&system, f, critical, duration)?;
            let watchdog = match run_scene(&scene(&system, f * critical, true, duration)?, None) {
                Ok(_) => false,
                Err(RunError::Diverged { .. }) => true,
                Err(e) => return Err(e.into()),
            };
            match error {
                Some(e) => {
                    stable.push((f, e.max(1e-16)));
                    false_alarms += usize::from(watchdog);
                }
                None => {
                    diverged.push((f, DIVERGED));
                    all_below_critical_stable &= f >= 1.0;
                    missed += usize::from(!watchdog);
                }
            }
            table.row(vec![
                system.name.into(),
                format!("{f:.2}"),
                format!("{:.3e}", f * critical),
                error.map_or("diverged".into(), |e| format!("{e:.3e}")),
                if watchdog { "stopped (Diverged)".into() } else { "ran to the end".into() },
            ]);
            rows.push(json!({"fraction": f, "energy_error": error, "watchdog_stopped": watchdog}));
        }
        // Where it really becomes unstable: bisect between the last stable and the first diverged
        // fraction, doubling past the grid if nothing diverged on it.
        let mut hi = diverged.first().map_or(2.0 * grid[grid.len() - 1], |d| d.0);
        while energy_error(&system, hi, critical, duration)?.is_some() && hi < 16.0 {
            hi *= 2.0;
        }
        let lo = stable.iter().map(|s| s.0).filter(|&f| f < hi).fold(0.0, f64::max);
        let onset = onset(&system, (lo, hi), critical, duration, bisections)?;
        ctx.progress(format!("{}: unstable from {onset:.4} dt_crit", system.name));
        tests.push(Test::holds(
            format!("{}: stable at every dt < dt_crit", system.name),
            "docs/model.md 5: the exact limit must not lie above the stability limit",
            "no divergence for dt/dt_crit < 1",
            if all_below_critical_stable { "none diverged".to_string() } else { "diverged below dt_crit".into() },
            all_below_critical_stable,
        ));
        tests.push(Test::holds(
            format!("{}: the watchdog stops every diverging run", system.name),
            "docs/model.md 5: stop with a clear error on runaway energy",
            "0 missed",
            format!("{missed} missed of {} diverging", diverged.len()),
            missed == 0,
        ));
        tests.push(Test::holds(
            format!("{}: watchdog stops of runs that stayed bounded", system.name),
            "a stable run receives no energy: the watchdog (kinetic energy above 10 x the energy received) stays quiet",
            "0",
            format!("{false_alarms}"),
            false_alarms == 0,
        ));
        let asymptotic: Vec<(f64, f64)> = stable.iter().copied().filter(|&(f, _)| f <= ASYMPTOTIC).collect();
        let order = log_log_slope(&asymptotic).ok_or("fewer than two stable steps in the asymptotic range")?;
        tests.push(Test::relative(
            format!("{}: order of the energy error in dt", system.name),
            format!(
                "velocity Verlet is of second order: slope of ln(error) against ln(dt) over dt <= {ASYMPTOTIC} dt_crit"
            ),
            2.0,
            order,
            "",
            0.1,
        ));
        let bound_source = if system.omega_max.is_some() {
            "q/(1-q), q = (omega dt)^2/4, omega^2 = 7 k_s/m"
        } else {
            "q/(1-q), q = (omega dt)^2/4, omega = 2/dt_crit (the exact limit's fastest mode)"
        };
        let (mut worst_ratio, mut judged) = (0.0_f64, 0);
        for &(f, e) in &stable {
            if let Some(bound) = verlet_bound(omega_max * f * critical) {
                worst_ratio = worst_ratio.max(e / bound);
                judged += 1;
            }
        }
        tests.push(Test::holds(
            format!("{}: energy error within Verlet's bound at every stable dt below the limit", system.name),
            bound_source,
            "error / bound <= 1",
            format!("largest error / bound {worst_ratio:.3} over {judged} steps"),
            judged > 0 && worst_ratio <= 1.0,
        ));
        let builtin = HourglassSpec::default().time_step;
        let fraction = builtin / critical;
        let error = energy_error(&system, fraction, critical, duration)?;
        let bound = verlet_bound(omega_max * builtin);
        tests.push(Test::holds(
            format!("{}: energy error at the built-in scene's dt = {builtin:e} s ({fraction:.3} dt_crit)", system.name),
            bound_source,
            bound.map_or("stable".into(), |b| format!("stable, error <= {b:.3e}")),
            error.map_or("diverged".into(), |e| format!("{e:.3e}")),
            matches!((error, bound), (Some(e), Some(b)) if e <= b) || (error.is_some() && bound.is_none()),
        ));
        orders.push(format!("{order:.3}"));
        data_rows.push(json!({"system": system.name, "order": order, "worst_error_over_bound": worst_ratio,
            "builtin_dt_s": builtin, "builtin_fraction": fraction, "builtin_error": error, "builtin_bound": bound}));
        if system.name.starts_with("spinning") {
            tests.push(Test::relative(
                "spinning bonded pair: exact limit against the closed form",
                "omega dt = 2 for omega^2 = 7 k_s/m (shear coupled with rotation)",
                2.0 / omega,
                critical,
                "s",
                1e-9,
            ));
        }
        tests.push(Test::relative(
            format!("{}: onset of instability against the exact limit", system.name),
            "docs/model.md 5: dt_crit = 2/omega_max, omega_max^2 the largest eigenvalue of M^-1/2 K M^-1/2",
            1.0,
            onset,
            "dt_crit",
            0.01,
        ));
        tests.push(Test::info(
            format!("{}: the Gershgorin bound", system.name),
            "docs/model.md 5: block Gershgorin discs of the same springs, conservative",
            "< 1 dt_crit",
            format!("{:.3} dt_crit ({gershgorin:.4e} s)", gershgorin / critical),
        ));
        for (fraction, allowed) in [(1.01, false), (0.99, true)] {
            let outcome = run_scene(&scene(&system, fraction * critical, false, duration)?, None);
            let (ok, what) = match (&outcome, allowed) {
                (Err(RunError::UnstableTimeStep { .. }), false) => (true, "refused".to_string()),
                (Ok(_), true) => (true, "ran".into()),
                (Err(e), _) => (false, format!("error: {e}")),
                (Ok(_), false) => (false, "ran".into()),
            };
            tests.push(Test::holds(
                format!("{}: dt = {fraction} dt_crit without allow_unstable_dt", system.name),
                "docs/model.md 5: refuse dt > safety x dt_crit, the exact limit where the bound refuses (safety 1)",
                if allowed { "runs" } else { "refused" },
                what,
                ok,
            ));
        }
        chart.series.push(Series::new(format!("{}: stable", system.name), stable, SeriesStyle::LineAndPoints));
        if !diverged.is_empty() {
            chart.series.push(Series::new(format!("{}: diverged", system.name), diverged, SeriesStyle::Points));
        }
        data.push(json!({"system": system.name, "critical_s": critical, "gershgorin_s": gershgorin,
            "onset_fraction": onset, "runs": rows}));
    }
    data.push(hourglass(ctx, bisections, &mut tests)?);
    let figure = ctx.figure(
        &chart,
        "dt_sweep_energy",
        "Largest relative energy error against dt / dt_crit; diverged runs drawn on the top line",
    )?;
    let passed = tests.iter().filter(|t| t.verdict == Verdict::Pass).count();
    let judged = tests.iter().filter(|t| matches!(t.verdict, Verdict::Pass | Verdict::Fail)).count();
    Ok(Findings {
        title: "Time step: energy error, stability limit and the step guard".into(),
        summary: format!(
            "{passed} of {judged} time-step tests hold; energy error of order {} in dt (pair, lattice)",
            orders.join(", ")
        ),
        method: format!(
            "Two undamped bonded systems of 4 mm glass beads (Table 1's bond, scaled stiffness, no gravity): a \
             pair with one bead spinning at 5 rad/s across the bond, which excites the fastest mode (shear \
             coupled with rotation, omega^2 = 7 k_s/m), and a 3x3x3 lattice with random velocities (up to 1 mm/s) \
             and spins (up to 0.5 rad/s). Each is stepped with `World::step` at dt from 0.02 to 1.5 times the \
             engine's exact critical step after bonding (`World::exact_stability`, against which the Gershgorin \
             bound `World::stability` is reported) with allow_unstable_dt, for {periods} \
             periods of the pair mode; the energy is kinetic (translation and rotation) plus the elastic energy \
             of the four springs of every bond. A broken bond, a relative error above {DIVERGED:e} or a non-finite \
             state counts as diverged; the onset is then bisected to {bisections} halvings. The same runs through `run_scene` \
             show whether the watchdog stops them, and dt = 1.01 and 0.99 dt_crit without allow_unstable_dt \
             whether the guard refuses and accepts. The error is judged against Verlet's analysis (module docs): \
             its order from the slope over dt <= {ASYMPTOTIC} dt_crit (2 within 10 %), its size against \
             q/(1-q) at every stable step below the limit and at the built-in scene's step. The built-in \
             hourglass sample, its settled packing (the one the hourglass checks share) bonded on its walls \
             (`HourglassSpec::default()`, gravity on), is stepped {HOURGLASS_STEPS} steps at fractions of its exact limit: stable while no \
             bond breaks, the state stays finite and the kinetic energy below its weight times a diameter; the \
             onset is bisected to {bisections} halvings between the last stable and the first unstable of 0.9, \
             0.95, 0.99, 1.01, 1.05, 1.2, 1.5 and 2 dt_crit, and the guard (dt_safety 1) is asked about Table 1's \
             step and 1.01 and 0.99 dt_crit."
        ),
        tests,
        tables: vec![table],
        figures: vec![figure],
        notes: Vec::new(),
        data: json!({"systems": data, "judged": data_rows}),
    })
}
