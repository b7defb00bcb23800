//! The paper's hourglass traction test (MODEL.md section 6): one settled packing per pour seed,
//! reused for every pull, and `hourglass-rate`, sigma_M against the pull rate.
//!
//! The pour (the `Settle` stage of `HourglassSpec::scene()`) is run once per seed; its settled
//! positions, velocities and spins become an `Explicit` particle list, and each pull runs the
//! scene's remaining stages (bond, grips, remove the walls, relax, pull) from it, the walls
//! still in the scene for the grips. Bonding at zero tolerance turns every touching pair into a
//! stress-free bond, so the contact histories the list does not carry play no part: the check
//! runs the built-in scene once in full and requires the same result.

use super::Context;
use super::cache;
use super::result::{Findings, Table, Test};
use crate::Result;
use grainbond::{Checkpoint, RunOutcome, TractionResult, resume, run_scene};
use grainbond_bond::BrokenCounts;
use grainbond_io::{Chart, HLine, Series, SeriesStyle};
use grainbond_scene::{
    HourglassSpec, LoadEnd, LoadStage, MotionSpec, OutputSettings, ParticleSource, ParticleSpec, Probe, Record, Scene,
    Stage,
};
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

/// Simulated time between checkpoints of a pull (s): about ten seconds of wall time.
const CHECKPOINT_INTERVAL: f64 = 0.02;
/// Travel of the force-displacement curve kept for the figures (m).
const CURVE_KEEP: f64 = 5e-5;
/// Pulls slower than this (m/s) end at `SLOW_END`'s 0.1 mm of travel instead of 1 mm: the peak
/// comes within a few microns, slow pulls do not confirm the failure before the travel limit,
/// and 1 mm at 1e-5 m/s would take over four hours a seed.
const SLOW: f64 = 1e-3;
const SLOW_END: LoadEnd = LoadEnd::Failure { drop_fraction: 0.1, confirm_displacement: 2e-5, max_displacement: 1e-4 };
/// The experiment's expected sample strength and the paper's largest simulated one (kPa).
const EXPERIMENT_KPA: f64 = 30.0;
const PAPER_MAX_KPA: f64 = 35.0;

/// A settled packing: the particles after the pour, and how the pour went.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Packing {
    /// The settled particles.
    pub particles: Vec<ParticleSpec>,
    /// The settle stage's report.
    pub note: String,
}

/// Settled packings by a hash of their pour scene, shared by the checks of one invocation.
pub type Packings = RefCell<BTreeMap<u64, Rc<Packing>>>;

/// Version of the stored `Pull` record: raise it when what `pull_from` derives changes, so that
/// older records are not reused.
const PULL_RECORD: u32 = 2;

/// What one pull gave.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Pull {
    /// The load stage's result.
    pub traction: TractionResult,
    /// Bonds created.
    pub bonds_created: usize,
    /// Bonds broken by mode.
    pub broken: BrokenCounts,
    /// Bonds broken before the load stage began (relaxation after the walls went).
    pub broken_before_load: usize,
    /// Steps of the run.
    pub steps: u64,
    /// Time step after bonding (s).
    pub time_step_s: f64,
    /// Wall time of the stepping (s), of the last part only for a resumed run.
    pub wall_s: f64,
    /// The force-displacement curve over the first `CURVE_KEEP` of travel (m, N).
    pub curve: Vec<(f64, f64)>,
    /// The load stage ended at its travel limit (within the curve's 10 nm resolution) with the
    /// force above the drop fraction of its peak inside the confirmation window: not on a
    /// confirmed failure.
    pub at_travel_limit: bool,
    /// Taken from an earlier invocation.
    #[serde(skip)]
    pub reused: bool,
}

/// The settled packing of `spec`'s pour, poured once per invocation and kept on disk (by pour
/// seed) for the same engine state and pour scene.
pub fn packing(ctx: &Context, spec: &HourglassSpec) -> Result<Rc<Packing>> {
    let mut pour = spec.scene();
    if !matches!(pour.stages.first(), Some(Stage::Settle(_))) {
        return Err("HourglassSpec::scene() no longer starts with its Settle stage".into());
    }
    pour.stages.truncate(1);
    pour.record = Record { interval: 1e-2, probes: vec![Probe::KineticEnergy] };
    pour.output =
        OutputSettings { vtk_interval: None, checkpoint_interval: None, final_checkpoint: false, plot: false };
    let id = cache::fnv1a(&serde_json::to_vec(&pour)?);
    if let Some(p) = ctx.packings.borrow().get(&id) {
        return Ok(p.clone());
    }
    let dir = ctx.out.join("runs").join("packings").join(format!("seed{}", spec.seed));
    let key = ctx.engine_key.as_deref().map(|k| cache::run_key(k, &pour)).transpose()?;
    let file = dir.join("packing.ron");
    let stored = match &key {
        Some(key) if !ctx.fresh && cache::matches(&dir, key) => {
            std::fs::read_to_string(&file).ok().and_then(|text| ron::from_str::<Packing>(&text).ok())
        }
        _ => None,
    };
    let packing = match stored {
        Some(p) => {
            ctx.progress(format!("pour seed {}: reusing the settled packing of {}", spec.seed, dir.display()));
            p
        }
        None => {
            ctx.progress(format!(
                "pour seed {}: {} beads into the hourglass (about half a minute)",
                spec.seed,
                spec.bead_count()
            ));
            cache::claim(&dir, key.as_deref())?;
            let outcome = run_scene(&pour, Some(&dir))?;
            let w = &outcome.world;
            let p = &w.particles;
            let material = pour.material_names().first().map(|s| s.to_string()).ok_or("no material")?;
            let particles = (0..p.len())
                .map(|i| ParticleSpec {
                    position: p.position[i],
                    radius: p.radius[i],
                    material: material.clone(),
                    velocity: p.velocity[i],
                    spin: p.spin[i],
                    motion: MotionSpec::Free,
                })
                .collect();
            let note = outcome.summary.stages.first().map(|s| s.note.clone()).unwrap_or_default();
            ctx.progress(format!("pour seed {}: {note} ({:.0} s)", spec.seed, outcome.summary.wall_time_s));
            let packing = Packing { particles, note };
            std::fs::write(&file, ron::to_string(&packing)?)?;
            packing
        }
    };
    let packing = Rc::new(packing);
    ctx.packings.borrow_mut().insert(id, packing.clone());
    Ok(packing)
}

/// `spec`'s scene without its pour, starting from `packing`, checkpointed.
pub fn pull_scene(spec: &HourglassSpec, packing: &Packing) -> Result<Scene> {
    let mut scene = spec.scene();
    if !matches!(scene.stages.first(), Some(Stage::Settle(_))) {
        return Err("HourglassSpec::scene() no longer starts with its Settle stage".into());
    }
    scene.stages.remove(0);
    scene.particles = vec![ParticleSource::Explicit(packing.particles.clone())];
    scene.output = quiet_output();
    scene.validate("validate hourglass pull")?;
    Ok(scene)
}

/// `scene` with every load stage ending on `until`.
pub fn with_load_end(mut scene: Scene, until: LoadEnd) -> Scene {
    for stage in &mut scene.stages {
        if let Stage::Load(load) = stage {
            load.until = until.clone();
        }
    }
    scene
}

/// Checkpoints for resuming, no plots or snapshots.
pub fn quiet_output() -> OutputSettings {
    OutputSettings {
        vtk_interval: None,
        checkpoint_interval: Some(CHECKPOINT_INTERVAL),
        final_checkpoint: false,
        plot: false,
    }
}

fn pull_from(outcome: &RunOutcome, scene: &Scene) -> Result<Pull> {
    let traction = outcome.summary.traction.first().ok_or("the pull has no load stage result")?.clone();
    let end = scene.stages.iter().find_map(|s| match s {
        Stage::Load(LoadStage {
            until: LoadEnd::Failure { drop_fraction, confirm_displacement, max_displacement },
            ..
        }) => Some((*drop_fraction, *confirm_displacement, *max_displacement)),
        _ => None,
    });
    let bonds = outcome.summary.bonds.as_ref().ok_or("the pull created no bonds")?;
    let curve = outcome.curves.first().ok_or("no load curve")?;
    // Stopped at the travel limit: there, and the force was still above the drop fraction of the
    // peak within the confirmation window.
    let at_travel_limit = end.is_some_and(|(drop, confirm, max)| {
        let travel = traction.displacement_m;
        let last_above = curve
            .displacement
            .iter()
            .zip(&curve.force)
            .rev()
            .find(|(_, f)| **f >= drop * traction.peak_force_n)
            .map_or(0.0, |(d, _)| *d);
        travel >= max - 2e-8 && travel - last_above < confirm
    });
    // The load stage starts where the stage before it ended.
    let stages = &outcome.summary.stages;
    let load = stages.iter().position(|r| r.stage.ends_with("(Load)")).ok_or("no load stage report")?;
    let load_start = if load == 0 { 0.0 } else { stages[load - 1].end_time_s };
    let broken_before_load =
        outcome.world.bonds.as_ref().map_or(0, |b| b.broken.iter().filter(|x| x.time <= load_start).count());
    Ok(Pull {
        bonds_created: bonds.created,
        broken: bonds.broken,
        broken_before_load,
        steps: outcome.summary.steps,
        time_step_s: outcome.summary.time_step_s,
        wall_s: outcome.summary.wall_time_s,
        curve: curve
            .displacement
            .iter()
            .zip(&curve.force)
            .take_while(|(d, _)| **d <= CURVE_KEEP)
            .map(|(d, f)| (*d, *f))
            .collect(),
        at_travel_limit,
        traction,
        reused: false,
    })
}

/// The engine's `TractionResult::failed` is `travel < max_displacement` with the travel of the
/// last stored curve point, which can lie up to 10 nm short of the limit; a stage stopped at its
/// limit then reads as failed, and its residual is taken after the last force above the drop
/// fraction (an empty tail reads 0 N) instead of over the last tenth of the travel. A failing
/// test lists the pulls where that happened; `None` when none did.
pub fn bookkeeping_test(pulls: &[(String, Pull)]) -> Option<Test> {
    let wrong: Vec<&str> =
        pulls.iter().filter(|(_, p)| p.at_travel_limit && p.traction.failed).map(|(l, _)| l.as_str()).collect();
    (!wrong.is_empty()).then(|| {
        Test::holds(
            "load stages stopped at their travel limit are not reported as failed",
            "`LoadEnd::Failure`: failure confirmed only when the force stayed low (crates/grainbond/src/traction.rs)",
            "0 pulls",
            format!(
                "{} of {}: {} (failed = travel < max_displacement on the last stored curve point, up to 10 nm \
                 short of the limit; the residual is then taken after the last force above the drop fraction, \
                 0 N for an empty tail, instead of over the last tenth of the travel)",
                wrong.len(),
                pulls.len(),
                wrong.join(", ")
            ),
            false,
        )
    })
}

/// Runs `scene` in `runs/<check>/<label>`, or takes its finished result from there, or resumes
/// it from its checkpoint, whichever the folder holds for this engine state and scene.
pub fn pull(ctx: &Context, label: &str, scene: &Scene) -> Result<Pull> {
    let dir = ctx.out.join("runs").join(ctx.check_name()).join(label);
    let key = ctx.engine_key.as_deref().map(|k| cache::run_key(k, &(PULL_RECORD, scene))).transpose()?;
    let record = dir.join("pull.json");
    let checkpoint = dir.join("checkpoint.ron");
    let valid = key.as_deref().is_some_and(|k| !ctx.fresh && cache::matches(&dir, k));
    if valid
        && let Some(mut p) = std::fs::read_to_string(&record).ok().and_then(|t| serde_json::from_str::<Pull>(&t).ok())
    {
        ctx.progress(format!("{label}: reusing the finished run in {}", dir.display()));
        p.reused = true;
        return Ok(p);
    }
    let outcome = if valid && checkpoint.is_file() {
        let c = Checkpoint::read(&checkpoint)?;
        ctx.progress(format!("{label}: resuming from its checkpoint at t = {:.4} s", c.world.time));
        resume(c, Some(&dir))?
    } else {
        ctx.progress(format!("{label}: running"));
        cache::claim(&dir, key.as_deref())?;
        run_scene(scene, Some(&dir))?
    };
    let p = pull_from(&outcome, scene)?;
    grainbond_io::write_json(&record, &p)?;
    if checkpoint.is_file() {
        std::fs::remove_file(&checkpoint)?;
    }
    let t = &p.traction;
    ctx.progress(format!(
        "{label}: peak {:.3} N, residual {:.3} N, sigma_M {} ({} steps, {:.0} s)",
        t.peak_force_n,
        t.residual_force_n,
        t.sigma_m_kpa.map_or("-".into(), |s| format!("{s:.2} kPa")),
        p.steps,
        p.wall_s
    ));
    Ok(p)
}

/// `sigma_M` of a pull (kPa).
pub fn sigma(p: &Pull) -> Result<f64> {
    Ok(p.traction.sigma_m_kpa.ok_or("the load stage has no section diameter")?)
}

/// A label for a rate in file names, e.g. `v1e-2`.
pub fn rate_label(v: f64) -> String {
    format!("v{v:e}")
}

/// Broken bonds by mode, as `tension/shear/bending/torsion`.
pub fn modes(b: &BrokenCounts) -> String {
    format!("{}/{}/{}/{}", b.tension, b.shear, b.bending, b.torsion)
}

/// A row of the pull tables.
pub fn pull_row(label: String, p: &Pull) -> Result<Vec<String>> {
    let t = &p.traction;
    Ok(vec![
        label,
        format!("{:.3}", t.peak_force_n),
        format!("{:.3}", t.residual_force_n),
        format!("{:.3}", t.strength_force_n),
        format!("{:.2}", sigma(p)?),
        super::result::quantity(t.displacement_at_peak_m * 1e6, ""),
        format!("{} of {}", p.broken.total(), p.bonds_created),
        format!("{}", p.broken_before_load),
        modes(&p.broken),
        format!("{:.3}", t.displacement_m * 1e3),
        if t.failed { "yes".into() } else { "no (travel limit)".into() },
        format!("{}", p.steps),
        if p.reused { "reused".into() } else { format!("{:.0}", p.wall_s) },
    ])
}

/// Headers of [`pull_row`].
pub const PULL_HEADER: [&str; 13] = [
    "run",
    "peak (N)",
    "residual (N)",
    "F_M (N)",
    "sigma_M (kPa)",
    "travel at peak (um)",
    "bonds broken",
    "of these before the pull",
    "t/s/b/o",
    "travel (mm)",
    "failure confirmed",
    "steps",
    "wall (s)",
];

/// The method paragraph shared by the hourglass checks.
pub fn describe(spec: &HourglassSpec) -> String {
    format!(
        "`HourglassSpec::default()` (MODEL.md 6, Table 1, scaled stiffness): {} beads of 3.2-4.8 mm poured into \
         the two cones (neck D = {} mm, ends {} mm, each cone {} mm) until settled, bonded (C = 0.42 N), beads \
         within {} mm of the lower cone held, of the upper one driven, walls removed, 10 ms of relaxation, then the \
         pull until the force stays below 10 % of its peak over 20 um of travel or 1 mm is reached; sigma_M = \
         (peak - residual)/(pi/4 D^2), dt = {:e} s. One pour per seed is reused for every pull (module \
         documentation of `xtask/src/validate/hourglass.rs`).",
        spec.bead_count(),
        spec.neck_diameter * 1e3,
        spec.base_diameter * 1e3,
        spec.cone_height * 1e3,
        spec.grip_tolerance * 1e3,
        spec.time_step
    )
}

pub fn run(ctx: &Context) -> Result<Findings> {
    let (seeds, rates): (Vec<u64>, Vec<f64>) = if ctx.full {
        (vec![1, 2, 3], vec![1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5])
    } else {
        (vec![1], vec![1e-1, 3e-2, 1e-2, 3e-3, 1e-3])
    };
    let base = HourglassSpec::default();
    let k_bond = 5.1e7 * 2.0 * 0.5 * base.diameters.mean();
    let bond_stretch = 0.42 / k_bond;
    let bead_mass = super::math::bead_mass(0.5 * base.diameters.mean());
    let mut tests = Vec::new();
    let mut runs = Table::new("Every pull", &PULL_HEADER);
    let mut by_rate: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
    let mut curves = Vec::new();
    let mut data = Vec::new();
    let mut seed_points: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut all = Vec::new();
    for &seed in &seeds {
        let spec = HourglassSpec { seed, ..base.clone() };
        let packing = packing(ctx, &spec)?;
        let mut points = Vec::new();
        for &v in &rates {
            let spec = HourglassSpec { pull_velocity: v, ..spec.clone() };
            let label = format!("seed{seed}-{}", rate_label(v));
            let mut scene = pull_scene(&spec, &packing)?;
            if v < SLOW {
                scene = with_load_end(scene, SLOW_END);
            }
            let p = pull(ctx, &label, &scene)?;
            all.push((label, p.clone()));
            let s = sigma(&p)?;
            runs.row(pull_row(format!("seed {seed}, v = {v:e} m/s"), &p)?);
            by_rate.entry(v.to_bits()).or_default().push(s);
            points.push((v, s));
            if seed == seeds[0] && [1e-1, 1e-2, 1e-3].contains(&v) {
                curves.push((v, p.curve.clone()));
            }
            data.push(json!({"seed": seed, "v_m_s": v, "sigma_m_kpa": s, "traction": p.traction,
                "bonds_created": p.bonds_created, "broken": p.broken, "steps": p.steps}));
            if seed == 1 && v == 1e-2 {
                // The reuse of the packing against the built-in scene run whole.
                let mut whole = spec.scene();
                whole.output = quiet_output();
                let reference = pull(ctx, "builtin-seed1-v1e-2", &whole)?;
                all.push(("builtin-seed1-v1e-2".into(), reference.clone()));
                tests.push(Test::relative(
                    "peak force of the pull from the settled packing",
                    "HourglassSpec::default().scene() run whole (pour included), v = 1e-2 m/s",
                    reference.traction.peak_force_n,
                    p.traction.peak_force_n,
                    "N",
                    1e-9,
                ));
                tests.push(Test::relative(
                    "sigma_M of the pull from the settled packing",
                    "the same whole run",
                    sigma(&reference)?,
                    s,
                    "kPa",
                    1e-9,
                ));
            }
        }
        seed_points.push(points);
    }
    tests.extend(bookkeeping_test(&all));
    let mut summary = Table::new(
        "sigma_M against pull rate (mean over seeds; the grip moves v dt per step, one bond breaks after C/k^b = \
         2.06 um)",
        &[
            "v (m/s)",
            "seeds",
            "sigma_M mean (kPa)",
            "sd (kPa)",
            "/ 30 kPa (experiment)",
            "grip step v dt / (C/k^b)",
            "v sqrt(k^b m)/C",
        ],
    );
    let mut means = Vec::new();
    for &v in &rates {
        let values = &by_rate[&v.to_bits()];
        let (m, sd) = super::math::mean_sd(values);
        means.push((v, m));
        summary.row(vec![
            format!("{v:e}"),
            format!("{}", values.len()),
            format!("{m:.2}"),
            if values.len() > 1 { format!("{sd:.2}") } else { "-".into() },
            format!("{:.2}", m / EXPERIMENT_KPA),
            format!("{:.2e}", v * base.time_step / bond_stretch),
            format!("{:.3}", v * (k_bond * bead_mass).sqrt() / 0.42),
        ]);
    }
    // Slowest first.
    means.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (slowest, next) = (means[0], means[1]);
    let change = slowest.1 / next.1 - 1.0;
    let plateau = change.abs() < 0.1;
    tests.push(Test::info(
        "quasi-static plateau",
        "sigma_M changing by less than 10 % between the two slowest rates",
        "< 10 %",
        format!(
            "{:+.1} % from {:e} to {:e} m/s: {}",
            100.0 * change,
            next.0,
            slowest.0,
            if plateau { "plateau reached" } else { "no plateau yet" }
        ),
    ));
    tests.push(Test::compare(
        format!("sigma_M at the slowest rate, {:e} m/s", slowest.0),
        "experiment, small device, d = 4 mm, 1 % paraffin: about 30 kPa (MODEL.md 7)",
        EXPERIMENT_KPA,
        slowest.1,
        "kPa",
    ));
    let fastest = means.iter().cloned().fold((0.0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
    tests.push(Test::compare(
        format!("largest sigma_M (at {:e} m/s)", fastest.0),
        "the paper's simulations: up to 35 kPa",
        PAPER_MAX_KPA,
        fastest.1,
        "kPa",
    ));

    let mut chart =
        Chart::new("Hourglass traction test: sample strength against pull rate", "pull rate v (m/s)", "sigma_M (kPa)");
    chart.x_log = true;
    if seeds.len() > 1 {
        for (seed, points) in seeds.iter().zip(seed_points) {
            chart.series.push(Series::new(format!("pour seed {seed}"), points, SeriesStyle::Points));
        }
    }
    chart.series.push(Series::new(
        if seeds.len() > 1 { "mean over seeds" } else { "pour seed 1" },
        means.clone(),
        SeriesStyle::LineAndPoints,
    ));
    chart.hlines.push(HLine::new("experiment, about 30 kPa", EXPERIMENT_KPA));
    chart.hlines.push(HLine::new("paper's largest, 35 kPa", PAPER_MAX_KPA));
    let rate_figure = ctx.figure(
        &chart,
        "hourglass_sigma_vs_rate",
        "sigma_M against pull rate, with the experiment's 30 kPa and the paper's largest 35 kPa",
    )?;
    let mut chart = Chart::new(
        "Hourglass traction test: pulling force against grip travel (cf. the paper's Fig. 5)",
        "upper grip travel (um)",
        "pulling force F_z (N)",
    );
    for (v, curve) in &curves {
        chart.series.push(Series::new(
            format!("v = {v:e} m/s"),
            curve.iter().map(|(d, f)| (d * 1e6, *f)).collect(),
            SeriesStyle::Line,
        ));
    }
    let curve_figure = ctx.figure(
        &chart,
        "hourglass_force_curves",
        "Pulling force against grip travel over the first 50 um at three pull rates (pour seed 1)",
    )?;

    let slow_note = if ctx.full {
        " Pulls slower than 1e-3 m/s end at 0.1 mm of travel (100 times the travel at the peak) instead of 1 mm, \
         which would take over four hours a seed at 1e-5 m/s."
    } else {
        " `--full` adds 3e-4 to 1e-5 m/s (ending at 0.1 mm of travel) and pour seeds 2 and 3: about an hour a \
         seed, checkpointed and resumable."
    };
    Ok(Findings {
        title: "Hourglass traction test against pull rate".into(),
        summary: format!(
            "sigma_M {:.1} kPa at {:e} m/s to {:.1} kPa at {:e} m/s; {:.2} of the experiment's 30 kPa at the slowest rate",
            fastest.1,
            fastest.0,
            slowest.1,
            slowest.0,
            slowest.1 / EXPERIMENT_KPA
        ),
        method: format!(
            "{} Rates {:?} m/s, pour seeds {seeds:?}.{slow_note} No tolerance against the experiment: the paper \
             reports the rate dependence without a converged value; the report says how far each rate is from 30 kPa.",
            describe(&base),
            rates
        ),
        tests,
        tables: vec![summary, runs],
        figures: vec![rate_figure, curve_figure],
        notes: vec![
            format!(
                "At 0.1 m/s the grip moves {:.2} of a bond's break stretch per step at Table 1's step: the fastest \
                 rate is resolved only coarsely (see single-bond).",
                0.1 * base.time_step / bond_stretch
            ),
            "A grip that starts at v loads the bond to a free bead by up to v sqrt(k^b m) at once (m a 4 mm bead): \
             that alone reaches C at 0.1 m/s, one reason the strength rises so steeply at the fastest rates."
                .into(),
        ],
        data: json!({"runs": data, "means": means.iter().map(|(v, s)| json!({"v_m_s": v, "sigma_m_kpa": s})).collect::<Vec<_>>()}),
    })
}
