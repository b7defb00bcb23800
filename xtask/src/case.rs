//! One benchmark case, run in its own process (`xtask bench-case`): build the lattice scene,
//! apply its setup stages, warm up, time steps, and print the result as one JSON line.

use crate::Result;
use clap::{Args, ValueEnum};
use grainbond::run_scene;
use grainbond_bond::{Creep, CreepRate, Damage, FractureEnergy, Softening, SofteningBranch};
use grainbond_scene::{MotionSpec, ParticleSource, ParticleSpec, Scene};
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

/// Bead radius (m): 4 mm beads in contact on a simple-cubic lattice.
pub const RADIUS: f64 = 0.002;
/// Time step (s), as in the LAMMPS input `lattice.in`.
pub const DT: f64 = 1e-7;
/// The fewest timed steps: a million-particle step takes a fifth of a second, and a dozen of
/// them gave a 2-thread ratio of 1.68x where three runs of 30-60 steps gave 2.08x on average
/// (same binary, shared machine).
pub const MIN_TIMED_STEPS: u64 = 30;

/// Which interactions the lattice has.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Case {
    /// Every nearest-neighbour pair bonded (3 bonds a particle).
    Bonded,
    /// Frictional contacts only.
    Unbonded,
}

impl Case {
    /// Name in tables and legends.
    pub fn name(self) -> &'static str {
        match self {
            Case::Bonded => "bonded",
            Case::Unbonded => "unbonded",
        }
    }
}

/// What one case runs.
#[derive(Args, Clone, Debug)]
pub struct CaseArgs {
    /// Bonded or unbonded lattice.
    #[arg(long, value_enum)]
    pub case: Case,
    /// Lattice spheres along x, y and z.
    #[arg(long, num_args = 3, value_names = ["NX", "NY", "NZ"])]
    pub counts: Vec<u32>,
    /// Size of the rayon pool the case runs in.
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub threads: usize,
    /// Untimed steps before the measurement.
    #[arg(long)]
    pub warmup: u64,
    /// Timed steps continue until at least this wall time (s).
    #[arg(long)]
    pub seconds: f64,
    /// List the lattice's beads in a random order (sorted by a hash of their index), as a
    /// packing generated or mixed at random would be.
    #[arg(long)]
    pub scrambled: bool,
    /// Keep the beads in the listed order (the scene's `neighbor.reorder: false`).
    #[arg(long)]
    pub no_reorder: bool,
    /// Cut the lattice along z into one part a thread (layers shared out as evenly as they
    /// go), each a world of its own stepped on a 1-thread pool of its own, all at once, with
    /// nothing shared: what the CPUs give the case with no work shared between threads, the
    /// bound a domain decomposition could reach. Each part fixes its own bottom layer and
    /// lacks the interactions across its cuts (1-2 % of the work on 2 threads at 1e5).
    #[arg(long)]
    pub split: bool,
    /// The bonds' damage law (the bonded case): brittle (the default), softening (linear,
    /// G_f = 5 E_0 of a bond at its tensile strength) or creep (power law, m = 3, threshold
    /// 0.5, t_r = 1 s). The lattice's bonds carry only its weight, far inside the yield
    /// surface: what it measures is the law's cost on a bond that holds.
    #[arg(long, value_enum, default_value_t = DamageCase::Brittle)]
    pub damage: DamageCase,
}

/// The damage law of a bench case's bonds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum DamageCase {
    /// Elastic-brittle.
    Brittle,
    /// Linear softening.
    Softening,
    /// Power-law creep.
    Creep,
}

impl DamageCase {
    /// The law, for 4 mm Table 1 bonds.
    fn law(self) -> Damage {
        // The elastic energy of a bond at C_n = 0.42 N: C_n^2 / (2 k_n^b), k_n^b = 2.04e5 N/m.
        let e_0 = 0.42 * 0.42 / (2.0 * 5.1e7 * 2.0 * RADIUS);
        match self {
            Self::Brittle => Damage::Brittle,
            Self::Softening => Damage::Softening(Softening {
                fracture_energy: FractureEnergy::PerBond(5.0 * e_0),
                branch: SofteningBranch::Linear,
            }),
            Self::Creep => Damage::Creep(Creep { threshold: 0.5, time: 1.0, rate: CreepRate::Power { exponent: 3.0 } }),
        }
    }
}

/// What one case measured.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseResult {
    /// Bonded or unbonded.
    pub case: Case,
    /// Size of the rayon pool.
    pub threads: usize,
    /// Lattice spheres along x, y and z.
    pub counts: [u32; 3],
    /// Particles.
    pub particles: usize,
    /// Bonds created by the Bond stage.
    pub bonds: usize,
    /// Intact bonds at the end of the timed steps.
    pub bonds_intact: usize,
    /// Touching unbonded pairs at the end.
    pub contacts: usize,
    /// Time step (s).
    pub dt_s: f64,
    /// Scene parsing, world building and setup stages (s).
    pub setup_s: f64,
    /// Untimed warm-up steps.
    pub warmup_steps: u64,
    /// Timed steps.
    pub steps: u64,
    /// Wall time of the timed steps (s).
    pub wall_s: f64,
    /// `particles * steps / wall_s`; for a split run ([`CaseArgs::split`]), the sum of its
    /// parts' figures (its `steps` the fewest a part ran, `wall_s` the longest a part took).
    pub particle_steps_per_s: f64,
    /// Resident memory of the process before the case started (bytes).
    pub start_rss_bytes: u64,
    /// Peak resident memory of the process, `VmHWM` (bytes).
    pub peak_rss_bytes: u64,
}

/// The lattice scene of a case: touching 4 mm glass beads, the seed's Table 1 material
/// (scaled stiffness, mu = 0.3), gravity on, the bottom layer fixed.
pub fn scene(case: Case, counts: (u32, u32, u32)) -> Result<Scene> {
    Ok(Scene::from_ron(&scene_text(case, counts), "xtask bench lattice")?)
}

/// The RON text of [`scene`].
pub fn scene_text(case: Case, (nx, ny, nz): (u32, u32, u32)) -> String {
    let diameter = 2.0 * RADIUS;
    let bond_stage = match case {
        Case::Bonded => "Bond((material: \"glass\", tolerance: 1e-9)),",
        Case::Unbonded => "",
    };
    format!(
        r#"Scene(
    name: "{case} lattice {nx}x{ny}x{nz}",
    materials: {{ {glass} }},
    particles: [Lattice((origin: (0.0, 0.0, 0.0), spacing: {diameter}, counts: ({nx}, {ny}, {nz}), radius: {RADIUS}, material: "glass"))],
    gravity: (0.0, 0.0, -9.81),
    time_step: Fixed({DT:e}),
    stages: [
        {bond_stage}
        Assign((group: "bottom", select: Region(Box(min: (-1.0, -1.0, -1.0), max: (1e9, 1e9, {RADIUS}))), motion: Some(Fixed))),
    ],
    output: (final_checkpoint: false, plot: false),
)"#,
        case = case.name(),
        glass = table1_glass(0.42, diameter),
    )
}

/// The material entry `"glass": (...)` of the seed's Table 1 (scaled stiffness, mu = 0.3, the
/// paraboloid bond with thresholds from `strength` C and `d_mean`), for scene texts.
pub fn table1_glass(strength: f64, d_mean: f64) -> String {
    format!(
        r#""glass": (
            density: 2600.0,
            contact: (stiffness: Scaled, k_n: 5.1e7, k_t: 5.1e7, k_r: 5.1e6, k_o: 5.1e6, mu_s: 0.3, mu_d: 0.3),
            bond: Some((
                k_n: 5.1e7, k_s: 5.1e7, k_r: 5.1e6, k_o: 5.1e6,
                criterion: Paraboloid,
                thresholds: FromStrength(strength: {strength}, d_mean: {d_mean}),
            )),
        )"#
    )
}

/// Runs the case in a rayon pool of the requested size and prints its [`CaseResult`].
pub fn run(args: &CaseArgs) -> Result<()> {
    let &[nx, ny, nz] = args.counts.as_slice() else {
        return Err("--counts takes three numbers".into());
    };
    let start_rss_bytes = status_bytes("VmRSS")?;
    let mut result = match args.split {
        false => {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(args.threads).build()?;
            grainbond::AwakeWorkers::install(&pool, || measure(args, (nx, ny, nz), None))?
        }
        true => measure_split(args, (nx, ny, nz))?,
    };
    result.start_rss_bytes = start_rss_bytes;
    result.peak_rss_bytes = status_bytes("VmHWM")?;
    println!("{}", serde_json::to_string(&result)?);
    Ok(())
}

/// The SplitMix64 finaliser: a well-mixed 64-bit hash of `k`.
fn mix(k: u64) -> u64 {
    let mut z = k.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// `scene` with its beads listed one by one in the scrambled order of [`CaseArgs::scrambled`].
fn scrambled(scene: &Scene) -> Result<Scene> {
    let beads = scene.build_particles()?;
    let material = scene.materials.keys().next().ok_or("the lattice scene has no material")?.clone();
    let mut order: Vec<usize> = (0..beads.len()).collect();
    order.sort_by_key(|&k| mix(k as u64));
    let specs = order
        .iter()
        .map(|&k| &beads[k])
        .map(|b| ParticleSpec {
            position: b.position,
            radius: b.radius,
            material: material.clone(),
            velocity: b.velocity,
            spin: b.spin,
            motion: MotionSpec::Free,
        })
        .collect();
    let mut scrambled = scene.clone();
    scrambled.particles = vec![ParticleSource::Explicit(specs)];
    Ok(scrambled)
}

/// The parts of a split run ([`CaseArgs::split`]), each measured on a thread and a 1-thread
/// pool of its own, their timed steps begun together; their figures summed.
fn measure_split(args: &CaseArgs, (nx, ny, nz): (u32, u32, u32)) -> Result<CaseResult> {
    let part_count = args.threads as u32;
    if nz < part_count {
        return Err(format!("--split: {nz} layers cannot be cut into {part_count} parts").into());
    }
    let layers = |part: u32| nz / part_count + u32::from(part < nz % part_count);
    let start = std::sync::Barrier::new(args.threads);
    let results: Vec<Result<CaseResult>> = std::thread::scope(|scope| {
        let start = &start;
        let runs: Vec<_> = (0..part_count)
            .map(|part| {
                scope.spawn(move || -> Result<CaseResult> {
                    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
                    pool.install(|| measure(args, (nx, ny, layers(part)), Some(start)))
                })
            })
            .collect();
        runs.into_iter()
            .map(|run| run.join().unwrap_or_else(|_| Err("a part of the split run panicked".into())))
            .collect()
    });
    let parts = results.into_iter().collect::<Result<Vec<_>>>()?;
    let sum = |field: fn(&CaseResult) -> usize| parts.iter().map(field).sum();
    let first = &parts[0];
    Ok(CaseResult {
        threads: args.threads,
        counts: [nx, ny, nz],
        particles: sum(|p| p.particles),
        bonds: sum(|p| p.bonds),
        bonds_intact: sum(|p| p.bonds_intact),
        contacts: sum(|p| p.contacts),
        setup_s: parts.iter().map(|p| p.setup_s).fold(0.0, f64::max),
        steps: parts.iter().map(|p| p.steps).min().unwrap_or(0),
        wall_s: parts.iter().map(|p| p.wall_s).fold(0.0, f64::max),
        particle_steps_per_s: parts.iter().map(|p| p.particle_steps_per_s).sum(),
        ..first.clone()
    })
}

/// The barrier at which the parts of a split run begin their timed steps together; a part that
/// fails before it still passes it (on drop), so that the others do not wait for it forever.
struct StartTogether<'b>(Option<&'b std::sync::Barrier>);

impl StartTogether<'_> {
    fn begin(&mut self) {
        if let Some(barrier) = self.0.take() {
            barrier.wait();
        }
    }
}

impl Drop for StartTogether<'_> {
    fn drop(&mut self) {
        self.begin();
    }
}

/// Builds and measures the case on the current pool; where `start` is given, every run
/// sharing it begins its timed steps at once.
fn measure(args: &CaseArgs, counts: (u32, u32, u32), start: Option<&std::sync::Barrier>) -> Result<CaseResult> {
    let mut start = StartTogether(start);
    let setup = Instant::now();
    let mut scene = scene(args.case, counts)?;
    for material in scene.materials.values_mut() {
        if let Some(bond) = material.bond.as_mut() {
            bond.damage = args.damage.law();
        }
    }
    if args.scrambled {
        scene = scrambled(&scene)?;
    }
    scene.neighbor.reorder = !args.no_reorder;
    // The Bond and Assign stages are instantaneous: run_scene applies them and steps nothing.
    let mut world = run_scene(&scene, None)?.world;
    let setup_s = setup.elapsed().as_secs_f64();
    let bonds = world.bonds.as_ref().map_or(0, |b| b.store.len());
    for _ in 0..args.warmup {
        world.step();
    }
    start.begin();
    let target = Duration::from_secs_f64(args.seconds);
    let started = Instant::now();
    let mut steps = 0;
    while steps < MIN_TIMED_STEPS || started.elapsed() < target {
        world.step_deferring_kick();
        steps += 1;
    }
    world.finish_kick();
    let wall_s = started.elapsed().as_secs_f64();
    if !world.state_is_finite() {
        return Err(format!("the {} lattice blew up: non-finite state after {steps} steps", args.case.name()).into());
    }
    let particles = world.particles.len();
    Ok(CaseResult {
        case: args.case,
        threads: args.threads,
        counts: [counts.0, counts.1, counts.2],
        particles,
        bonds,
        bonds_intact: world.bonds.as_ref().map_or(0, |b| b.store.intact()),
        contacts: world.contact_count(),
        dt_s: world.dt,
        setup_s,
        warmup_steps: args.warmup,
        steps,
        wall_s,
        particle_steps_per_s: particles as f64 * steps as f64 / wall_s,
        start_rss_bytes: 0,
        peak_rss_bytes: 0,
    })
}

/// A `kB` field of `/proc/self/status` (`VmRSS`, `VmHWM`), in bytes.
fn status_bytes(field: &str) -> Result<u64> {
    let status = std::fs::read_to_string("/proc/self/status")?;
    let line = status
        .lines()
        .find_map(|line| line.strip_prefix(field)?.strip_prefix(':'))
        .ok_or_else(|| format!("no {field} in /proc/self/status"))?;
    let kib: u64 = line.trim().trim_end_matches("kB").trim().parse()?;
    Ok(kib * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_split_run_steps_every_particle_and_the_bonds_of_its_parts() {
        let args = CaseArgs {
            case: Case::Bonded,
            counts: vec![4, 4, 5],
            threads: 2,
            warmup: 1,
            seconds: 0.0,
            scrambled: false,
            no_reorder: false,
            split: true,
            damage: DamageCase::Brittle,
        };
        let result = measure_split(&args, (4, 4, 5)).unwrap();
        assert_eq!(result.particles, 80, "4 x 4 x 3 and 4 x 4 x 2");
        // Nearest neighbours of an a x b x c lattice: (a-1)bc + a(b-1)c + ab(c-1); the 16
        // bonds across the cut are gone from the 4 x 4 x 5 lattice's 184.
        assert_eq!(result.bonds, 104 + 64);
        assert_eq!(result.steps, MIN_TIMED_STEPS);
        assert!(result.particle_steps_per_s > 0.0 && result.particle_steps_per_s.is_finite());
        let too_thin = CaseArgs { counts: vec![4, 4, 1], ..args };
        assert!(measure_split(&too_thin, (4, 4, 1)).is_err(), "one layer cannot be cut in two");
    }
}
