//! The paper's hourglass traction test (docs/model.md section 6): one settled packing per pour seed,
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
use grainbond::{Checkpoint, ProgressMode, RunControl, RunOutcome, TractionResult, resume_with, run_scene_with};
use grainbond_bond::BrokenCounts;
use grainbond_io::{Chart, HLine, PvdCollection, Series, SeriesStyle};
use grainbond_scene::{
    HOURGLASS_PARTING, HourglassSpec, LoadEnd, LoadMethod, MotionSpec, OutputSettings, ParticleSource, ParticleSpec,
    Probe, Record, Scene, Stage, failure_end,
};
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::Path;
use std::rc::Rc;

/// Simulated time between checkpoints of a pull (s): about ten seconds of wall time.
const CHECKPOINT_INTERVAL: f64 = 0.02;
/// Travel of the force-displacement curve kept for the figures (m).
const CURVE_KEEP: f64 = 1e-4;
/// The pull rate the checks take as quasi-static (m/s): hourglass-rate finds sigma_M (mean over
/// the pour seeds) within 5 % of it at 3e-3 m/s and at every slower rate.
pub const QUASI_STATIC: f64 = 1e-3;
/// The pour seeds of every hourglass check: the checks compare and share the same packings.
pub const POUR_SEEDS: [u64; 3] = [1, 2, 3];
/// The experiment's expected sample strength and the paper's largest simulated one (kPa).
pub const EXPERIMENT_KPA: f64 = 30.0;
pub const PAPER_MAX_KPA: f64 = 35.0;
/// The experiments' range (kPa): about 30 kPa with a large spread; read as 30 kPa within the
/// paper's largest simulated value, 35 kPa, on either side: 25 to 35 kPa.
pub const EXPERIMENT_RANGE_KPA: (f64, f64) = (2.0 * EXPERIMENT_KPA - PAPER_MAX_KPA, PAPER_MAX_KPA);
/// How far sigma_M at the quasi-static rate may lie from the slowest rate's.
pub const QUASI_STATIC_TOLERANCE: f64 = 0.05;
/// Simulated time between the ParaView snapshots of the Figure 6 pull (s): a micron of travel
/// at the quasi-static rate.
const FIGURE6_INTERVAL: f64 = 1e-3;

/// How the validation's pulls at `v` (m/s) end: on the scene's failure (`failure_end`), the
/// travel to it limited to [`max_travel`], then parted as the built-in scene parts.
pub fn load_end(v: f64) -> LoadEnd {
    failure_end(max_travel(v), Some(HOURGLASS_PARTING))
}

/// [`load_end`] without the parting, for a code that cannot part the sample (LAMMPS): the
/// residual is the mean force after the failure.
pub fn unparted_end(v: f64) -> LoadEnd {
    failure_end(max_travel(v), None)
}

/// The travel limit of a pull at `v` (m): the scene's 1 mm where 0.1 s of pulling reaches it,
/// else the travel of 0.1 s, but never less than 150 um. The peak comes within 7 um at every
/// rate; the quick profile at commit 3ebbec9 confirmed every failure after 19 to 330 um (the
/// fast pulls ring for the 3 ms of the confirmation, 330 um at 0.1 m/s). 1 mm at 1e-5 m/s would
/// take 18 million steps a seed (docs/decisions.md).
pub fn max_travel(v: f64) -> f64 {
    (v * 0.1).clamp(1.5e-4, 1e-3)
}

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
const PULL_RECORD: u32 = 4;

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
    /// Beads in the run.
    pub particles: usize,
    /// Simulated time at which the load stage began (s).
    pub load_start_s: f64,
    /// Heights (m) of the contact points of the bonds that broke in the load stage.
    pub broken_z: Vec<f64>,
    /// Of those, the bonds that joined a held bead to a driven one.
    pub broken_between_grips: usize,
    /// Taken from an earlier invocation.
    #[serde(skip)]
    pub reused: bool,
}

/// The settled packing of `spec`'s pour, poured once per invocation and kept on disk (by pour
/// seed) for the same engine state and pour scene.
pub fn packing(ctx: &Context, spec: &HourglassSpec) -> Result<Rc<Packing>> {
    spec.validate()?;
    // What only acts after the pour (the bonds, the grips, the pull) is left at its default, so
    // that every pull of one pour seed shares one packing.
    let defaults = HourglassSpec::default();
    let pour_spec = HourglassSpec {
        bond: defaults.bond,
        pull_velocity: defaults.pull_velocity,
        grip_tolerance: defaults.grip_tolerance,
        grip_clearance: defaults.grip_clearance,
        ..spec.clone()
    };
    let mut pour = pour_spec.scene();
    if !matches!(pour.stages.first(), Some(Stage::Settle(_))) {
        return Err("HourglassSpec::scene() no longer starts with its Settle stage".into());
    }
    pour.stages.truncate(1);
    pour.record = Record { interval: 1e-2, probes: vec![Probe::KineticEnergy] };
    pour.output = OutputSettings {
        vtk_interval: None,
        checkpoint_interval: None,
        final_checkpoint: false,
        plot: false,
        ..Default::default()
    };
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
            let outcome = run_scene_with(&pour, Some(&dir), &shown())?;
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

/// `spec`'s scene without its pour, starting from `packing`, checkpointed, its load stage
/// ending on [`load_end`] of its rate.
pub fn pull_scene(spec: &HourglassSpec, packing: &Packing) -> Result<Scene> {
    spec.validate()?;
    let mut scene = with_load_end(spec.scene(), load_end(spec.pull_velocity));
    if !matches!(scene.stages.first(), Some(Stage::Settle(_))) {
        return Err("HourglassSpec::scene() no longer starts with its Settle stage".into());
    }
    scene.stages.remove(0);
    scene.particles = vec![ParticleSource::Explicit(packing.particles.clone())];
    scene.output = quiet_output();
    scene.set_source("validate hourglass pull");
    scene.validate()?;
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

/// The long runs of the validation show their progress (on a terminal, or every 5 s in a log).
fn shown() -> RunControl {
    RunControl { progress: ProgressMode::Shown, ..RunControl::default() }
}

/// Checkpoints for resuming, no plots or snapshots.
pub fn quiet_output() -> OutputSettings {
    OutputSettings {
        vtk_interval: None,
        checkpoint_interval: Some(CHECKPOINT_INTERVAL),
        final_checkpoint: false,
        plot: false,
        ..Default::default()
    }
}

fn pull_from(outcome: &RunOutcome, scene: &Scene) -> Result<Pull> {
    let traction = outcome.summary.traction.first().ok_or("the pull has no load stage result")?.clone();
    let (k, pulled) = scene
        .stages
        .iter()
        .enumerate()
        .find_map(|(k, s)| match s {
            Stage::Load(load) => Some((k, load)),
            _ => None,
        })
        .ok_or("the pull has no load stage")?;
    let end = match pulled.until {
        LoadEnd::Failure { drop_fraction, confirm_displacement, confirm_time, max_displacement, .. } => {
            Some((drop_fraction, confirm_displacement, confirm_time, max_displacement))
        }
        _ => None,
    };
    let bonds = outcome.summary.bonds.as_ref().ok_or("the pull created no bonds")?;
    let curve = outcome.curves.first().ok_or("no load curve")?;
    // The load stage starts where the stage before it ended.
    let stages = &outcome.summary.stages;
    let load = stages.iter().position(|r| r.stage.ends_with("(Load)")).ok_or("no load stage report")?;
    let load_start = if load == 0 { 0.0 } else { stages[load - 1].end_time_s };
    let speed = scene.driven_speed(k, &pulled.group).ok_or("the load stage's group is not driven")?;
    // Stopped at the travel limit: within a step's travel of it (a parted sample travels on
    // past it), and the force's rise above its value at the first step was still above the drop
    // fraction of the peak's rise within the confirmation window (its travel, or the travel of
    // its time at the pull's speed, whichever is longer).
    let baseline = curve.force.first().copied().unwrap_or(0.0);
    let dt = match pulled.method {
        LoadMethod::MassScaled(m) => m.time_step,
        _ => outcome.summary.time_step_s,
    };
    let step_travel = speed * dt;
    let at_travel_limit = end.is_some_and(|(drop, confirm, confirm_time, max)| {
        let travel = traction.displacement_m;
        if travel > max + step_travel + 2e-8 {
            return false;
        }
        let last_above = curve
            .displacement
            .iter()
            .zip(&curve.force)
            .rev()
            .find(|(_, f)| **f - baseline >= drop * (traction.peak_force_n - baseline))
            .map_or(0.0, |(d, _)| *d);
        travel >= max - 2e-8 && travel - last_above < confirm.max(confirm_time * speed)
    });
    let world = &outcome.world;
    let broken = world.bonds.as_ref().map_or(&[][..], |b| &b.broken[..]);
    let broken_before_load = broken.iter().filter(|x| x.time <= load_start).count();
    let in_load: Vec<_> = broken.iter().filter(|x| x.time > load_start).collect();
    let mut grip = vec![0u8; world.particles.len()];
    for (name, mark) in [("lower", 1), ("upper", 2)] {
        for &id in world.group(name).map_or(&[][..], |g| &g.members[..]) {
            grip[id.index()] = mark;
        }
    }
    Ok(Pull {
        particles: world.particles.len(),
        load_start_s: load_start,
        broken_z: in_load.iter().map(|b| b.position[2]).collect(),
        broken_between_grips: in_load.iter().filter(|b| grip[b.i.index()] * grip[b.j.index()] == 2).count(),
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
    pull_in(ctx, &ctx.out.join("runs").join(ctx.check_name()).join(label), label, scene)
}

/// Like [`pull`], in `runs/shared/<hash of the scene>`: checks that pull the same scene (the
/// quasi-static pull of a packing) run it once; `label` names it in the progress lines.
pub fn shared_pull(ctx: &Context, label: &str, scene: &Scene) -> Result<Pull> {
    let name = format!("{:016x}", cache::fnv1a(&serde_json::to_vec(scene)?));
    pull_in(ctx, &ctx.out.join("runs").join("shared").join(&name), label, scene)
}

/// Runs `scene` in `dir` or takes its result from there (see [`pull`]); with `--fresh`, only a
/// result made in this invocation is taken.
fn pull_in(ctx: &Context, dir: &Path, label: &str, scene: &Scene) -> Result<Pull> {
    let key = ctx.engine_key.as_deref().map(|k| cache::run_key(k, &(PULL_RECORD, scene))).transpose()?;
    let record = dir.join("pull.json");
    let checkpoint = dir.join("checkpoint.ron");
    let fresh_enough = !ctx.fresh || ctx.ran.borrow().contains(dir);
    let valid = key.as_deref().is_some_and(|k| fresh_enough && cache::matches(dir, k));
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
        resume_with(c, Some(dir), &shown())?
    } else {
        ctx.progress(format!("{label}: running"));
        cache::claim(dir, key.as_deref())?;
        run_scene_with(scene, Some(dir), &shown())?
    };
    let p = pull_from(&outcome, scene)?;
    grainbond_io::write_json(&record, &p)?;
    ctx.ran.borrow_mut().insert(dir.to_path_buf());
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
        "`HourglassSpec::default()` (docs/model.md 6, Table 1, scaled stiffness): {} beads of 3.2-4.8 mm poured into \
         the two cones (neck D = {} mm, ends {} mm, each cone {} mm) until settled, bonded (C = 0.42 N), beads \
         within {} mm of the lower cone held, of the upper one driven, walls removed, 10 ms of relaxation, then the \
         pull until the force's rise above its value at rest stays below 25 % of the peak's over 10 um of travel and 3 ms, \
         or at most the travel of 0.1 s of pulling, between 150 um and the scene's 1 mm (1 mm would take hours \
         at the slow rates; see `max_travel` in xtask/src/validate/hourglass.rs), then on at up to 0.1 m/s (one g) \
         until no bond joins the grips, within 5 mm; sigma_M = (peak - residual)/(pi/4 D^2), the residual the \
         weight the bonds then hang on the upper grip, dt = {:e} s. One pour per \
         seed is reused for every pull (module documentation of `xtask/src/validate/hourglass.rs`).",
        spec.bead_count(),
        spec.neck_diameter * 1e3,
        spec.base_diameter * 1e3,
        spec.cone_height * 1e3,
        spec.grip_tolerance * 1e3,
        spec.time_step
    )
}

/// The frames of a ParaView collection file (`.pvd`): `(time, file)` in order.
fn pvd_frames(path: &Path) -> Result<Vec<(f64, String)>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let attribute = |line: &str, name: &str| -> Option<String> {
        let start = line.find(&format!("{name}=\""))? + name.len() + 2;
        Some(line[start..].split('"').next()?.to_string())
    };
    text.lines()
        .filter(|l| l.contains("<DataSet"))
        .map(|l| {
            let time = attribute(l, "timestep").and_then(|t| t.parse().ok());
            match (time, attribute(l, "file")) {
                (Some(t), Some(f)) => Ok((t, f)),
                _ => Err(format!("{}: unreadable DataSet entry `{}`", path.display(), l.trim()).into()),
            }
        })
        .collect()
}

/// The `NumberOfCells` of a VTU file: the bonds of a bond snapshot.
fn vtu_cells(path: &Path) -> Result<usize> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let start = text.find("NumberOfCells=\"").ok_or_else(|| format!("{}: no NumberOfCells", path.display()))? + 15;
    Ok(text[start..].split('"').next().and_then(|n| n.parse().ok()).ok_or("unreadable NumberOfCells")?)
}

/// The paper's Figure 6 for ParaView: from the snapshots of a pull in `run_dir/vtk`, the bond
/// and particle frames just before the peak force and at the end of the pull (after the
/// failure), copied to `out/figure6` with a collection `figure6.pvd` of the two. Returns the
/// times and the intact bonds of both frames.
fn export_figure6(out: &Path, run_dir: &Path, peak_time: f64) -> Result<[(f64, usize); 2]> {
    let vtk = run_dir.join("vtk");
    let frames = pvd_frames(&vtk.join("bonds.pvd"))?;
    let before = frames.iter().rev().find(|(t, _)| *t <= peak_time).ok_or("no snapshot before the peak")?;
    let after = frames.last().ok_or("no snapshot")?;
    let dir = out.join("figure6");
    if dir.exists() {
        std::fs::remove_dir_all(&dir)?;
    }
    std::fs::create_dir_all(&dir)?;
    let mut bonds = PvdCollection::create(dir.join("figure6_bonds.pvd"))?;
    let mut particles = PvdCollection::create(dir.join("figure6_particles.pvd"))?;
    let mut counts = [(0.0, 0); 2];
    for (k, ((time, file), name)) in [before, after].into_iter().zip(["before_failure", "after_failure"]).enumerate() {
        let bond_file = dir.join(format!("bonds_{name}.vtu"));
        std::fs::copy(vtk.join(file), &bond_file)?;
        let particle_file = dir.join(format!("particles_{name}.vtu"));
        std::fs::copy(vtk.join(file.replacen("bonds_", "particles_", 1)), &particle_file)?;
        bonds.add(*time, &bond_file)?;
        particles.add(*time, &particle_file)?;
        counts[k] = (*time, vtu_cells(&bond_file)?);
    }
    Ok(counts)
}

/// The pull rates of `hourglass-rate` (m/s): seven over three decades quick, nine over four with
/// `--full`.
fn rates(full: bool) -> Vec<f64> {
    if full {
        vec![1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5]
    } else {
        vec![1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4]
    }
}

/// Reads the quasi-static limit from sigma_M against rate (slowest first): the slowest rate's
/// value, and whether the two slowest differ by less than `tolerance` (relative).
pub fn plateau(means: &[(f64, f64)], tolerance: f64) -> Option<(f64, f64, bool)> {
    let mut sorted = means.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (slowest, next) = (sorted.first()?, sorted.get(1)?);
    let change = slowest.1 / next.1 - 1.0;
    Some((slowest.1, change, change.abs() < tolerance))
}

pub fn run(ctx: &Context) -> Result<Findings> {
    let seeds = POUR_SEEDS;
    let rates = rates(ctx.full);
    let base = HourglassSpec::default();
    let k_bond = 5.1e7 * 2.0 * 0.5 * base.diameters.mean();
    let bond_stretch = 0.42 / k_bond;
    let bead_mass = super::math::bead_mass(0.5 * base.diameters.mean());
    let mut tests = Vec::new();
    let mut runs = Table::new("Every pull", &PULL_HEADER);
    let mut by_rate: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
    let curve_rates = [rates[0], QUASI_STATIC, rates[rates.len() - 1]];
    let mut curves = Vec::new();
    let mut data = Vec::new();
    let mut seed_points: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut all = Vec::new();
    let mut figure6 = None;
    for &seed in &seeds {
        let spec = HourglassSpec { seed, ..base.clone() };
        let packing = packing(ctx, &spec)?;
        let mut points = Vec::new();
        for &v in &rates {
            let spec = HourglassSpec { pull_velocity: v, ..spec.clone() };
            let label = format!("seed{seed}-{}", rate_label(v));
            let mut scene = pull_scene(&spec, &packing)?;
            let snapshots = seed == seeds[0] && v == QUASI_STATIC;
            if snapshots {
                // The paper's Figure 6: bond forces before and after the failure, for ParaView.
                scene.output.vtk_interval = Some(FIGURE6_INTERVAL);
            }
            let p = if snapshots { pull(ctx, &label, &scene)? } else { shared_pull(ctx, &label, &scene)? };
            if snapshots {
                let load_start = p.load_start_s;
                let peak_time = load_start + p.traction.displacement_at_peak_m / v;
                let dir = ctx.out.join("runs").join(ctx.check_name()).join(&label);
                figure6 = Some((export_figure6(&ctx.out, &dir, peak_time)?, peak_time, p.bonds_created));
            }
            all.push((label, p.clone()));
            let s = sigma(&p)?;
            runs.row(pull_row(format!("seed {seed}, v = {v:e} m/s"), &p)?);
            by_rate.entry(v.to_bits()).or_default().push(s);
            points.push((v, s));
            if seed == seeds[0] && curve_rates.contains(&v) {
                curves.push((v, p.curve.clone()));
            }
            data.push(json!({"seed": seed, "v_m_s": v, "sigma_m_kpa": s, "traction": p.traction,
                "bonds_created": p.bonds_created, "broken": p.broken, "steps": p.steps}));
            if seed == 1 && v == 1e-2 {
                // The reuse of the packing against the built-in scene run whole.
                let mut whole = with_load_end(spec.scene(), load_end(v));
                whole.output = quiet_output();
                let reference = pull(ctx, "builtin-seed1-v1e-2", &whole)?;
                all.push(("builtin-seed1-v1e-2".into(), reference.clone()));
                tests.push(
                    Test::relative(
                        "peak force of the pull from the settled packing",
                        "HourglassSpec::default().scene() run whole (pour included), v = 1e-2 m/s",
                        reference.traction.peak_force_n,
                        p.traction.peak_force_n,
                        "N",
                        1e-9,
                    )
                    .against_engine(),
                );
                tests.push(
                    Test::relative(
                        "sigma_M of the pull from the settled packing",
                        "the same whole run",
                        sigma(&reference)?,
                        s,
                        "kPa",
                        1e-9,
                    )
                    .against_engine(),
                );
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
            "sigma_M by seed (kPa)",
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
            values.iter().map(|s| format!("{s:.2}")).collect::<Vec<_>>().join(", "),
            format!("{m:.2}"),
            if values.len() > 1 { format!("{sd:.2}") } else { "-".into() },
            format!("{:.2}", m / EXPERIMENT_KPA),
            format!("{:.2e}", v * base.time_step / bond_stretch),
            format!("{:.3}", v * (k_bond * bead_mass).sqrt() / 0.42),
        ]);
    }
    let slowest_rate = rates.iter().cloned().fold(f64::INFINITY, f64::min);
    let (slowest, change, reached) = plateau(&means, 0.1).ok_or("fewer than two rates")?;
    tests.push(Test::info(
        "quasi-static plateau",
        "sigma_M changing by less than 10 % between the two slowest rates",
        "< 10 %",
        format!(
            "{:+.1} % to {slowest_rate:e} m/s: {}; quasi-static sigma_M {slowest:.2} kPa",
            100.0 * change,
            if reached { "plateau reached" } else { "no plateau yet" }
        ),
    ));
    let quasi = means.iter().find(|(v, _)| *v == QUASI_STATIC).map(|m| m.1).ok_or("no quasi-static rate")?;
    tests.push(
        Test::relative(
            format!("sigma_M at the rate the other checks take as quasi-static, {QUASI_STATIC:e} m/s"),
            format!("sigma_M at the slowest rate, {slowest_rate:e} m/s (mean over the pour seeds)"),
            slowest,
            quasi,
            "kPa",
            QUASI_STATIC_TOLERANCE,
        )
        .against_engine(),
    );
    let (low, high) = EXPERIMENT_RANGE_KPA;
    tests.push(
        Test::holds(
            format!("sigma_M of the Table 1 model at the slowest rate, {slowest_rate:e} m/s"),
            "experiment, small device, d = 4 mm, 1 % paraffin: about 30 kPa with a large spread (docs/model.md 7), \
             read as 25 to 35 kPa",
            format!("{low} to {high} kPa"),
            format!("{slowest:.2} kPa, {:.2} of 30 kPa", slowest / EXPERIMENT_KPA),
            (low..=high).contains(&slowest),
        )
        .against_experiment(),
    );
    let fastest = means.iter().cloned().fold((0.0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
    tests.push(Test::compare(
        format!("largest sigma_M (at {:e} m/s)", fastest.0),
        "the paper's simulations: up to 35 kPa",
        PAPER_MAX_KPA,
        fastest.1,
        "kPa",
    ));
    let ((t_before, n_before), (t_after, n_after), peak_time, created) = match figure6 {
        Some(([before, after], peak, created)) => (before, after, peak, created),
        None => return Err("no Figure 6 pull".into()),
    };
    let figure6_dir = ctx.out.join("figure6");
    let files = ["figure6_bonds.pvd", "bonds_before_failure.vtu", "bonds_after_failure.vtu"];
    let missing: Vec<&str> = files.iter().filter(|f| !figure6_dir.join(f).is_file()).copied().collect();
    tests.push(Test::holds(
        "Figure 6 for ParaView: bond normal forces before and after the failure",
        format!(
            "snapshots of the pull of seed {} at {QUASI_STATIC:e} m/s, the last before the peak (t = {peak_time:.4} s) \
             and the last of the pull",
            seeds[0]
        ),
        "both frames written, fewer intact bonds after",
        format!(
            "{}: {n_before} of {created} bonds intact at t = {t_before:.4} s, {n_after} at t = {t_after:.4} s{}",
            figure6_dir.display(),
            if missing.is_empty() { String::new() } else { format!("; missing {}", missing.join(", ")) }
        ),
        missing.is_empty() && n_after < n_before,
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
        format!(
            "Pulling force against grip travel at three pull rates, pour seed {} (cf. the paper's Figure 5)",
            seeds[0]
        ),
    )?;

    let profile_note = if ctx.full {
        String::new()
    } else {
        " `--full` adds 3e-5 and 1e-5 m/s: about 5 minutes more on 2 cores (0.34 to 0.53 million steps, 75 to \
         115 s, a seed at 1e-5 m/s at commit 3ebbec9), checkpointed and resumable."
            .to_string()
    };
    Ok(Findings {
        title: "Hourglass traction test against pull rate".into(),
        summary: format!(
            "sigma_M {:.1} kPa at {:e} m/s to {slowest:.1} kPa at {slowest_rate:e} m/s ({}); {:.2} of the \
             experiment's 30 kPa at the slowest rate",
            fastest.1,
            fastest.0,
            if reached { "plateau" } else { "no plateau" },
            slowest / EXPERIMENT_KPA
        ),
        method: format!(
            "{} Rates {rates:?} m/s, pour seeds {seeds:?}.{profile_note} The slowest rate's sigma_M is the model's \
             quasi-static strength and is judged against the experiments' 25 to 35 kPa; the rate the other \
             checks pull at, {QUASI_STATIC:e} m/s, must give sigma_M within {} % of it. Figure 6 (bond normal forces, positive in tension, before and after the failure) is \
             written for ParaView as {}/figure6_bonds.pvd (bonds_before_failure.vtu, bonds_after_failure.vtu; \
             the particles beside them), from snapshots every {FIGURE6_INTERVAL} s of the pull of seed {} at \
             {QUASI_STATIC:e} m/s.",
            describe(&base),
            100.0 * QUASI_STATIC_TOLERANCE,
            figure6_dir.display(),
            seeds[0]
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
        data: json!({
            "runs": data,
            "means": means.iter().map(|(v, s)| json!({"v_m_s": v, "sigma_m_kpa": s})).collect::<Vec<_>>(),
            "quasi_static_kpa": slowest,
            "plateau": reached,
            "figure6": {"dir": figure6_dir, "before": {"time_s": t_before, "bonds": n_before},
                        "after": {"time_s": t_after, "bonds": n_after}},
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbond_io::{DataValues, VtuFile};

    #[test]
    fn the_plateau_is_read_from_the_two_slowest_rates() {
        let means = [(1e-1, 70.0), (1e-4, 6.1), (1e-3, 6.0), (1e-2, 11.0)];
        let (slowest, change, reached) = plateau(&means, 0.1).unwrap();
        assert_eq!(slowest, 6.1);
        assert!((change - (6.1 / 6.0 - 1.0)).abs() < 1e-15 && reached);
        assert!(!plateau(&[(1e-3, 6.0), (1e-2, 11.0)], 0.1).unwrap().2);
        assert!(plateau(&[(1e-3, 6.0)], 0.1).is_none());
    }

    #[test]
    fn the_travel_limit_is_a_tenth_of_a_second_of_pulling_within_bounds() {
        assert_eq!(max_travel(1e-1), 1e-3);
        assert!((max_travel(3e-3) - 3e-4).abs() < 1e-18);
        assert_eq!(max_travel(1e-3), 1.5e-4);
        assert_eq!(max_travel(1e-5), 1.5e-4);
    }

    /// The quasi-static pull of the checks is the built-in scene from its settled packing: the
    /// same stages, the parting included, but for the pour and the travel limit to the failure,
    /// which no pull reaches; so `grainbond calibrate` of the built-in scene finds the
    /// `calibration` check's C.
    #[test]
    fn the_quasi_static_pull_is_the_built_in_scene_after_its_pour() {
        let spec = HourglassSpec { pull_velocity: QUASI_STATIC, ..HourglassSpec::default() };
        assert_eq!(spec, HourglassSpec::default());
        let bead = ParticleSpec {
            position: grainbond_geom::math::Vector::new(0.0, 0.0, 0.04),
            radius: 2e-3,
            material: "glass".into(),
            velocity: grainbond_geom::math::Vector::zeros(),
            spin: grainbond_geom::math::Vector::zeros(),
            motion: MotionSpec::Free,
        };
        let packing = Packing { particles: vec![bead], note: String::new() };
        let mut pulled = pull_scene(&spec, &packing).unwrap();
        let mut builtin = spec.scene();
        assert!(matches!(builtin.stages.remove(0), Stage::Settle(_)));
        let with_limit = |until: &LoadEnd, max_displacement: f64| match until.clone() {
            LoadEnd::Failure { drop_fraction, confirm_displacement, confirm_time, parting, .. } => {
                LoadEnd::Failure { drop_fraction, confirm_displacement, confirm_time, max_displacement, parting }
            }
            other => panic!("not a Failure end: {other:?}"),
        };
        for stage in &mut pulled.stages {
            if let Stage::Load(load) = stage {
                assert_eq!(load.until, with_limit(&load.until, max_travel(QUASI_STATIC)));
                assert!(matches!(load.until, LoadEnd::Failure { parting: Some(HOURGLASS_PARTING), .. }));
                load.until = with_limit(&load.until, 1e-3);
            }
        }
        (pulled.particles, pulled.output) = (builtin.particles.clone(), builtin.output.clone());
        pulled.set_source(builtin.source());
        assert_eq!(pulled, builtin);
    }

    #[test]
    fn figure6_takes_the_frame_before_the_peak_and_the_last() {
        let run = std::env::temp_dir().join(format!("grainbond-figure6-{}", std::process::id()));
        let vtk = run.join("vtk");
        std::fs::create_dir_all(&vtk).unwrap();
        let points = [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 2.0]];
        let mut bonds = PvdCollection::create(vtk.join("bonds.pvd")).unwrap();
        for (k, lines) in [&[[0u32, 1], [1, 2]][..], &[[0, 1], [1, 2]], &[[1, 2]]].iter().enumerate() {
            let forces: Vec<f64> = lines.iter().map(|_| 0.1).collect();
            for name in ["bonds", "particles"] {
                let file = vtk.join(format!("{name}_{k:05}.vtu"));
                VtuFile::new(&points)
                    .lines(lines)
                    .cell_data("normal_force_n", DataValues::F64(&forces))
                    .write(&file)
                    .unwrap();
                if name == "bonds" {
                    bonds.add(k as f64 * 1e-3, &file).unwrap();
                }
            }
        }
        let out = run.join("out");
        let [(t_before, n_before), (t_after, n_after)] = export_figure6(&out, &run, 1.5e-3).unwrap();
        assert_eq!((t_before, n_before, t_after, n_after), (1e-3, 2, 2e-3, 1));
        let frames = pvd_frames(&out.join("figure6").join("figure6_bonds.pvd")).unwrap();
        assert_eq!(frames, vec![(1e-3, "bonds_before_failure.vtu".into()), (2e-3, "bonds_after_failure.vtu".into())]);
        assert!(out.join("figure6").join("particles_after_failure.vtu").is_file());
        // No frame before the peak: an error, not a panic.
        assert!(export_figure6(&out, &run, -1.0).is_err());
        std::fs::remove_dir_all(&run).unwrap();
    }
}
