//! `cargo xtask bench --mpi`: the bonded lattices on 1 and 2 MPI ranks of `grainbond-mpi`
//! beside 2 threads of one process and LAMMPS on 2 ranks, in paired rounds; the distributed
//! run's break log against `grainbond run`'s on 1 to 8 ranks (oversubscribed); and a model of
//! strong and weak scaling to 1,000 ranks from what was measured. Writes
//! `target/bench/mpi/report.md` and `results.json`.

mod model;

use crate::Result;
use crate::bench::{BenchArgs, case_command, lammps_script, last_json_line, lattice_counts};
use crate::case::{Case, CaseResult, scene_text};
use crate::lammps;
use crate::machine::{Layout, Machine, cargo};
use crate::paired::median;
use model::{Model, ModelInputs};
use serde::{Deserialize, Serialize};
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The lattice sizes of the rounds, and the one `--full` adds.
const SIZES: [u32; 1] = [100_000];
const FULL_SIZE: u32 = 1_000_000;
/// The rank counts of the correctness sweep (above the cores: oversubscribed).
const SWEEP_RANKS: std::ops::RangeInclusive<usize> = 1..=8;

/// What `grainbond-mpi bench` prints.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MpiCase {
    ranks: usize,
    threads_per_rank: usize,
    particles: usize,
    steps: u64,
    wall_s: f64,
    particle_steps_per_s: f64,
    ghosts: u64,
    cuts: u64,
    exchange_s: Vec<f64>,
    ghost_cost: f64,
}

/// One paired round on one lattice: each figure the geometric mean of its two runs (forward,
/// then backward order), particle-steps per second.
#[derive(Clone, Debug, Serialize)]
struct Round {
    one_rank: f64,
    two_ranks: f64,
    two_threads: f64,
    lammps_two_ranks: Option<f64>,
    /// The 2-rank runs' ghosts (both ranks) and exchange time per step of the slower rank (s).
    ghosts: u64,
    exchange_per_step_s: f64,
    /// The compute a ghost adds, as a fraction of an owned particle's: modelled, from the
    /// work of the 2-rank pieces (`grainbond-mpi bench`).
    ghost_cost: f64,
}

/// The rounds on one lattice.
#[derive(Clone, Debug, Serialize)]
struct Lattice {
    counts: [u32; 3],
    particles: usize,
    rounds: Vec<Round>,
    /// Medians over the rounds of the ratios taken within each.
    two_ranks_over_one: Option<f64>,
    two_ranks_over_two_threads: Option<f64>,
    two_ranks_over_lammps: Option<f64>,
}

/// One rank count of the correctness sweep.
#[derive(Clone, Debug, Serialize)]
struct Sweep {
    ranks: usize,
    same_series: bool,
    same_break_log: bool,
    same_kinetic_energy: bool,
    same_steps_and_bonds: bool,
    cuts: u64,
}

/// What `bench --mpi` writes to results.json.
#[derive(Clone, Debug, Serialize)]
struct Results {
    machine: Machine,
    seconds: f64,
    lattices: Vec<Lattice>,
    lammps_note: Option<String>,
    sweep: Vec<Sweep>,
    model: Model,
}

/// Runs `bench --mpi`.
pub fn run(args: &BenchArgs, layout: &Layout, machine: Machine, exe: &Path) -> Result<()> {
    let binary = build(layout)?;
    let dir = layout.target.join("bench").join("mpi");
    std::fs::create_dir_all(&dir)?;
    let script = lammps_script(args, &layout.workspace);
    let lammps_note = script.as_ref().err().cloned();
    let mut sizes = SIZES.to_vec();
    if args.full {
        sizes.push(FULL_SIZE);
    }
    let mut lattices = Vec::new();
    for n in sizes {
        let counts = lattice_counts(n);
        let [nx, ny, nz] = counts;
        let scene = dir.join(format!("bonded_{nx}x{ny}x{nz}.ron"));
        std::fs::write(&scene, scene_text(Case::Bonded, (nx, ny, nz)))?;
        lattices.push(rounds(args, &binary, exe, &scene, counts, script.as_deref().ok())?);
    }
    let sweep = sweep(&binary, &layout.workspace, &dir)?;
    let first = lattices.first().ok_or("no lattice was measured")?;
    let inputs = ModelInputs::measured(first.rounds.iter().map(|r| r.one_rank));
    let results = Results { machine, seconds: args.seconds, lattices, lammps_note, sweep, model: Model::of(inputs) };
    grainbond_io::write_json(&dir.join("results.json"), &results)?;
    let path = dir.join("report.md");
    std::fs::write(&path, markdown(&results)).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// Builds `grainbond-mpi` in release into the workspace's target directory.
fn build(layout: &Layout) -> Result<PathBuf> {
    eprintln!("building grainbond-mpi --release (needs OpenMPI: README, \"Distributed runs\")");
    let manifest = layout.workspace.join("crates/grainbond-mpi/Cargo.toml");
    let status = Command::new(cargo())
        .args(["build", "--release", "--manifest-path"])
        .arg(&manifest)
        .env("CARGO_TARGET_DIR", &layout.target)
        .status()?;
    if !status.success() {
        return Err(format!("cargo build --release --manifest-path {} failed ({status})", manifest.display()).into());
    }
    Ok(layout.target.join("release").join("grainbond-mpi"))
}

/// `mpirun` on `ranks` ranks of one thread each, bound to cores where there are enough.
fn mpirun(ranks: usize) -> Command {
    let mut command = Command::new("mpirun");
    command.args(["-n", &ranks.to_string()]);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match ranks <= cores {
        true => command.args(["--bind-to", "core"]),
        false => command.args(["--oversubscribe", "--bind-to", "none"]),
    };
    command.env("RAYON_NUM_THREADS", "1").env("OMPI_ALLOW_RUN_AS_ROOT", "1").env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1");
    command
}

/// `grainbond-mpi bench` of `scene` on `ranks` ranks.
fn mpi_case(binary: &Path, scene: &Path, ranks: usize, args: &BenchArgs) -> Result<MpiCase> {
    let mut command = mpirun(ranks);
    command.arg(binary).arg("bench").arg(scene);
    command.args(["--warmup", &args.warmup.to_string(), "--seconds", &args.seconds.to_string()]);
    let result: MpiCase = last_json_line(command)?;
    eprintln!("  grainbond-mpi {ranks} rank(s): {:.3e} particle-steps/s", result.particle_steps_per_s);
    Ok(result)
}

/// The geometric mean of two runs.
fn mean(a: f64, b: f64) -> f64 {
    (a * b).sqrt()
}

/// `args.rounds` paired rounds on the lattice `counts`: 1 rank, 2 ranks, 2 threads, LAMMPS on
/// 2 ranks, then the same backwards.
fn rounds(
    args: &BenchArgs,
    binary: &Path,
    exe: &Path,
    scene: &Path,
    counts: [u32; 3],
    script: Option<&Path>,
) -> Result<Lattice> {
    let mut rounds = Vec::new();
    let mut particles = 0;
    let mut lammps_steps = None;
    for round in 0..args.rounds.max(1) {
        eprintln!("round {} of {} on {counts:?}", round + 1, args.rounds.max(1));
        let mut lammps_run = || -> Result<Option<f64>> {
            let Some(script) = script else { return Ok(None) };
            let result = lammps::measure(script, Case::Bonded, counts, args.seconds, lammps_steps, 2)?;
            lammps_steps = Some(result.steps);
            Ok(Some(result.particle_steps_per_s))
        };
        let threads = || -> Result<CaseResult> { last_json_line(case_command(exe, Case::Bonded, counts, 2, args)) };
        let (one_a, two_a, threads_a) =
            (mpi_case(binary, scene, 1, args)?, mpi_case(binary, scene, 2, args)?, threads()?);
        let lammps_a = lammps_run()?;
        let lammps_b = lammps_run()?;
        let (threads_b, two_b, one_b) =
            (threads()?, mpi_case(binary, scene, 2, args)?, mpi_case(binary, scene, 1, args)?);
        particles = one_a.particles;
        let one_rank = mean(one_a.particle_steps_per_s, one_b.particle_steps_per_s);
        let exchange_per_step = |c: &MpiCase| c.exchange_s.iter().copied().fold(0.0, f64::max) / c.steps as f64;
        rounds.push(Round {
            one_rank,
            two_ranks: mean(two_a.particle_steps_per_s, two_b.particle_steps_per_s),
            two_threads: mean(threads_a.particle_steps_per_s, threads_b.particle_steps_per_s),
            lammps_two_ranks: lammps_a.zip(lammps_b).map(|(a, b)| mean(a, b)),
            ghosts: two_a.ghosts,
            exchange_per_step_s: 0.5 * (exchange_per_step(&two_a) + exchange_per_step(&two_b)),
            ghost_cost: two_a.ghost_cost,
        });
    }
    let ratio = |f: &dyn Fn(&Round) -> Option<f64>| median(rounds.iter().filter_map(f));
    Ok(Lattice {
        counts,
        particles,
        two_ranks_over_one: ratio(&|r| Some(r.two_ranks / r.one_rank)),
        two_ranks_over_two_threads: ratio(&|r| Some(r.two_ranks / r.two_threads)),
        two_ranks_over_lammps: ratio(&|r| r.lammps_two_ranks.map(|l| r.two_ranks / l)),
        rounds,
    })
}

/// The pulled lattice of the MPI tests on 1 to 8 ranks against `grainbond run`.
fn sweep(binary: &Path, workspace: &Path, dir: &Path) -> Result<Vec<Sweep>> {
    let scene_file = workspace.join("crates/grainbond-mpi/tests/data/pulled_lattice.ron");
    let scene = grainbond_scene::Scene::from_file(&scene_file)?;
    let alone = dir.join("sweep_alone");
    grainbond::remove_run_outputs(&alone).ok();
    let outcome = grainbond::run_scene(&scene, Some(&alone))?;
    let log = std::fs::read(alone.join("broken_bonds.csv"))?;
    let series = std::fs::read(alone.join("series.csv"))?;
    let mut sweep = Vec::new();
    for ranks in SWEEP_RANKS {
        let out = dir.join(format!("sweep_{ranks}"));
        let mut command = mpirun(ranks);
        command.arg(binary).arg("run").arg(&scene_file).arg("--out").arg(&out).arg("--force");
        let output = command.output()?;
        if !output.status.success() {
            return Err(
                format!("grainbond-mpi run on {ranks} ranks: {}", String::from_utf8_lossy(&output.stderr)).into()
            );
        }
        let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json"))?)?;
        let energy = summary["final_kinetic_energy_j"].as_f64().unwrap_or(f64::NAN);
        let intact = outcome.summary.bonds.as_ref().map_or(0, |b| b.intact) as u64;
        let row = Sweep {
            ranks,
            same_series: std::fs::read(out.join("series.csv"))? == series,
            same_break_log: std::fs::read(out.join("broken_bonds.csv"))? == log,
            same_kinetic_energy: energy.to_bits() == outcome.summary.final_kinetic_energy_j.to_bits(),
            same_steps_and_bonds: summary["steps"].as_u64() == Some(outcome.summary.steps)
                && summary["bonds_intact"].as_u64() == Some(intact),
            cuts: summary["cuts"].as_u64().unwrap_or(0),
        };
        eprintln!(
            "  {ranks} rank(s): the same break log {}, kinetic energy {}",
            row.same_break_log, row.same_kinetic_energy
        );
        sweep.push(row);
    }
    Ok(sweep)
}

/// `x` as a ratio with two decimals, or a dash.
fn ratio(x: Option<f64>) -> String {
    x.map_or("-".into(), |x| format!("{x:.2}x"))
}

fn markdown(r: &Results) -> String {
    let mut s = String::new();
    let m = &r.machine;
    let _ = writeln!(s, "# grainbond-mpi: distributed steps\n");
    let _ = writeln!(
        s,
        "{} ({} CPUs), load {} at the start, {} UTC, commit {}. Each figure: `--seconds {}` of timed steps; \
         `cargo xtask bench --mpi` made this report.\n",
        m.cpu_model, m.nproc, m.load_average, m.date_utc, m.commit, r.seconds
    );
    let _ = writeln!(s, "## Bonded lattices: 1 and 2 ranks, 2 threads, LAMMPS on 2 ranks\n");
    let _ = writeln!(
        s,
        "Each round runs 1 rank, 2 ranks, 2 threads of `grainbond` (one process), LAMMPS on 2 ranks, then the \
         same backwards; each figure is the geometric mean of its two runs (million particle-steps per second) \
         and each ratio is taken within its round. Targets on the 1e5 lattice: 2 ranks at least 1.8x one rank \
         and 3x LAMMPS on 2 ranks.\n"
    );
    for lattice in &r.lattices {
        let [nx, ny, nz] = lattice.counts;
        let _ = writeln!(s, "### {nx} x {ny} x {nz} ({} beads)\n", lattice.particles);
        let _ = writeln!(
            s,
            "| round | 1 rank | 2 ranks | 2 threads | LAMMPS 2 ranks | 2 ranks / 1 | 2 ranks / LAMMPS | ghosts | exchange a step | ghost work (modelled) |"
        );
        let _ = writeln!(s, "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
        for (k, round) in lattice.rounds.iter().enumerate() {
            let lammps = round.lammps_two_ranks.map_or("-".into(), |l| format!("{:.2}", l / 1e6));
            let _ = writeln!(
                s,
                "| {} | {:.2} | {:.2} | {:.2} | {lammps} | {:.2}x | {} | {} | {:.0} us | {:.2} |",
                k + 1,
                round.one_rank / 1e6,
                round.two_ranks / 1e6,
                round.two_threads / 1e6,
                round.two_ranks / round.one_rank,
                ratio(round.lammps_two_ranks.map(|l| round.two_ranks / l)),
                round.ghosts,
                round.exchange_per_step_s * 1e6,
                round.ghost_cost
            );
        }
        let _ = writeln!(
            s,
            "\nMedians: 2 ranks / 1 rank {}, 2 ranks / 2 threads {}, 2 ranks / LAMMPS 2 ranks {}.\n",
            ratio(lattice.two_ranks_over_one),
            ratio(lattice.two_ranks_over_two_threads),
            ratio(lattice.two_ranks_over_lammps)
        );
    }
    if let Some(note) = &r.lammps_note {
        let _ = writeln!(s, "LAMMPS: {note}.\n");
    }
    let _ = writeln!(s, "## The same bits on 1 to 8 ranks\n");
    let _ = writeln!(
        s,
        "`crates/grainbond-mpi/tests/data/pulled_lattice.ron` (360 bonded beads pulled apart, the pieces cut \
         again every hundred-odd steps) by `grainbond-mpi run` against `grainbond run`; above 2 ranks the \
         ranks share the cores (oversubscribed: for correctness, not speed).\n"
    );
    let _ = writeln!(
        s,
        "| ranks | broken_bonds.csv byte for byte | final kinetic energy bit for bit | steps and intact bonds | cuts |"
    );
    let _ = writeln!(s, "| --- | --- | --- | --- | --- |");
    for row in &r.sweep {
        let yes = |b: bool| if b { "same" } else { "DIFFERENT" };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            row.ranks,
            yes(row.same_series),
            yes(row.same_break_log),
            yes(row.same_kinetic_energy),
            yes(row.same_steps_and_bonds),
            row.cuts
        );
    }
    s.push('\n');
    r.model.markdown(&mut s);
    s
}
