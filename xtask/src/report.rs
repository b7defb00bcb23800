//! The benchmark report: `report.md`, `results.json` and the throughput chart.

use crate::Result;
use crate::case::{Case, CaseResult, RADIUS};
use crate::hourglass_case::{HourglassResult, SLOW_PULL, SLOW_TRAVEL};
use crate::lammps::LammpsResult;
use crate::machine::Machine;
use crate::paired::{Paired, median};
use grainbond_io::{Chart, Series, SeriesStyle, write_json, write_svg_and_png};
use serde::Serialize;
use std::fmt::Write;
use std::path::Path;

/// Everything a benchmark run measured, as written to `results.json`.
#[derive(Clone, Debug, Serialize)]
pub struct Results {
    /// Where and when.
    pub machine: Machine,
    /// Time step of every case (s).
    pub dt_s: f64,
    /// Untimed steps before each measurement.
    pub warmup_steps: u64,
    /// Least timed wall time of each case (s).
    pub min_seconds: f64,
    /// The grainbond cases.
    pub cases: Vec<CaseResult>,
    /// The hourglass case, per thread count.
    pub hourglass: Vec<HourglassResult>,
    /// The LAMMPS runs.
    pub lammps: Vec<LammpsResult>,
    /// Why LAMMPS figures are missing, if some are.
    pub lammps_note: Option<String>,
    /// The paired rounds for the targets, if run.
    pub paired: Option<Paired>,
    /// Cases that failed, with their errors.
    pub failures: Vec<String>,
}

impl Results {
    fn lammps_for(&self, case: Case, counts: [u32; 3]) -> Option<&LammpsResult> {
        self.lammps.iter().find(|l| l.case == case && l.counts == counts)
    }

    fn single_thread(&self, r: &CaseResult) -> Option<&CaseResult> {
        self.cases.iter().find(|c| c.case == r.case && c.counts == r.counts && c.threads == 1)
    }
}

/// Writes `report.md`, `results.json`, `throughput.svg` and `throughput.png` into `out`.
pub fn write(results: &Results, out: &Path) -> Result<()> {
    write_json(&out.join("results.json"), results)?;
    if !results.cases.is_empty() {
        write_svg_and_png(&chart(results), &out.join("throughput"))?;
    }
    let path = out.join("report.md");
    std::fs::write(&path, markdown(results)).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(())
}

fn chart(results: &Results) -> Chart {
    let mut chart = Chart::new(
        "Throughput on a simple-cubic lattice of 4 mm beads",
        "particles N",
        "throughput (particle-steps/s)",
    );
    chart.x_log = true;
    let mut threads: Vec<usize> = results.cases.iter().map(|c| c.threads).collect();
    threads.sort_unstable();
    threads.dedup();
    for case in [Case::Bonded, Case::Unbonded] {
        for &t in &threads {
            let mut points: Vec<(f64, f64)> = results
                .cases
                .iter()
                .filter(|c| c.case == case && c.threads == t)
                .map(|c| (c.particles as f64, c.particle_steps_per_s))
                .collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            if !points.is_empty() {
                let name = format!("grainbond {}, {t} thread{}", case.name(), if t == 1 { "" } else { "s" });
                chart.series.push(Series::new(name, points, SeriesStyle::LineAndPoints));
            }
        }
        let mut points: Vec<(f64, f64)> = results
            .lammps
            .iter()
            .filter(|l| l.case == case)
            .map(|l| (l.particles as f64, l.particle_steps_per_s))
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        if !points.is_empty() {
            chart.series.push(Series::new(
                format!("LAMMPS {}, 1 rank", case.name()),
                points,
                SeriesStyle::LineAndPoints,
            ));
        }
    }
    chart
}

fn mib(bytes: u64) -> f64 {
    bytes as f64 / (1024.0 * 1024.0)
}

fn markdown(r: &Results) -> String {
    let m = &r.machine;
    let mut s = String::new();
    let _ = writeln!(s, "# grainbond throughput benchmark\n");
    let _ = writeln!(s, "- date: {} (UTC)", m.date_utc);
    let _ = writeln!(s, "- commit: `{}`", m.commit);
    let _ = writeln!(s, "- machine: {} CPU(s) (nproc), `{}`", m.nproc, m.cpu_model);
    let _ = writeln!(s, "- load average at start: {} (other work on the machine lowers every figure)", m.load_average);
    let _ = writeln!(
        s,
        "- scene: simple-cubic lattice of touching beads (diameter {} m, density 2600 kg/m^3), gravity on, bottom \
         layer fixed; `bonded`: every nearest-neighbour pair bonded (Bond stage, tolerance 1e-9 m); `unbonded`: \
         frictional contacts only",
        2.0 * RADIUS
    );
    let _ = writeln!(
        s,
        "- material: seed Table 1, `Scaled` stiffness (k_n = k_t = 5.1e7 N/m^2 -> 2.04e5 N/m a pair, k_r = k_o = 0.1 \
         k_n, mu = 0.3, C = 0.42 N); dt = {:e} s as in LAMMPS's lattice.in",
        r.dt_s
    );
    let _ = writeln!(
        s,
        "- method: release build, each case in its own process inside a rayon pool of the given size; {} untimed \
         warm-up steps, then steps until at least {} s of wall time and {} steps; throughput = N x steps / wall time",
        r.warmup_steps,
        r.min_seconds,
        crate::case::MIN_TIMED_STEPS
    );
    let _ = writeln!(s, "\n## Throughput\n");
    let _ = writeln!(
        s,
        "| case | threads | N | bonds | steps | wall (s) | particle-steps/s | vs 1 thread | LAMMPS (1 rank) | \
         grainbond / LAMMPS |"
    );
    let _ = writeln!(s, "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    for c in &r.cases {
        let speedup = r
            .single_thread(c)
            .map_or("".into(), |one| format!("{:.2}x", c.particle_steps_per_s / one.particle_steps_per_s));
        let (lammps, ratio) = r.lammps_for(c.case, c.counts).map_or(("".into(), "".into()), |l| {
            (
                format!("{:.3e}", l.particle_steps_per_s),
                format!("{:.2}", c.particle_steps_per_s / l.particle_steps_per_s),
            )
        });
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {:.2} | {:.3e} | {speedup} | {lammps} | {ratio} |",
            c.case.name(),
            c.threads,
            c.particles,
            c.bonds,
            c.steps,
            c.wall_s,
            c.particle_steps_per_s
        );
    }
    let broken: Vec<String> = r
        .cases
        .iter()
        .filter(|c| c.bonds_intact < c.bonds)
        .map(|c| format!("{} of {} bonds broke at N = {}", c.bonds - c.bonds_intact, c.bonds, c.particles))
        .collect();
    if !broken.is_empty() {
        let _ = writeln!(s, "\nBonds broke during the run: {}.", broken.join("; "));
    }
    let _ = writeln!(s, "\n![throughput](throughput.svg)\n");
    if let Some(paired) = &r.paired {
        paired_section(paired, &mut s);
    }
    hourglass_section(r, &mut s);
    memory_section(r, &mut s);
    lammps_section(r, &mut s);
    if !r.failures.is_empty() {
        let _ = writeln!(s, "\n## Failed cases\n");
        for f in &r.failures {
            let _ = writeln!(s, "- {f}");
        }
    }
    s
}

/// The targets of the performance issue at N = 1e5: grainbond on 1 thread over LAMMPS, bonded
/// and unbonded, and 2 threads over 1.
const TARGETS: [(Case, f64); 2] = [(Case::Bonded, 3.0), (Case::Unbonded, 1.5)];
const THREAD_TARGET: f64 = 1.8;

fn paired_section(p: &Paired, s: &mut String) {
    let n: u32 = p.counts.iter().product();
    let _ = writeln!(s, "## Targets at N = {n}, in paired rounds\n");
    let _ = writeln!(
        s,
        "Each round runs grainbond on 1 thread, on 2 threads and LAMMPS on one rank back to back, bonded then \
         unbonded, in a palindrome (1 thread, 2 threads, halves, LAMMPS, halves, 2 threads, 1 thread; a grainbond \
         figure is the geometric mean of its two runs, which puts it at LAMMPS's time); every ratio is taken \
         within its round, so a machine that speeds up or slows down between rounds, or steadily within one, moves the figures but much \
         less the ratios. The verdict is on the median ratio. Each round first times a dense loop on every CPU \
         alone: its 1-thread runs and LAMMPS's run on the fastest, its 2-thread runs on all; the next to last column is \
         the most 2 threads over 1 could be on those CPUs (their speeds' sum over the fastest's: 2 for equal CPUs), \
         the last the same with the loop run on every CPU at once (their speeds together over the fastest's \
         alone), which is lower where the host slows its CPUs while both work. The loop stays in registers; \
         the column before them runs the case itself, cut along z into two independent halves stepped at once \
         on 2 threads, one each, sharing nothing (`bench-case --split`, twice, about LAMMPS's run): their \
         throughput over 1 thread's is what the CPUs give this workload, with the caches and memory they share, \
         when no work is shared between threads at all (each half fixes its own bottom layer and lacks the \
         bonds and contacts across the cut, 1-2 % of the work).\n"
    );
    let _ = writeln!(
        s,
        "| case | round | 1 thread | 2 threads | LAMMPS | 1 thread / LAMMPS | 2 threads / 1 | halves / 1 | \
         CPUs allow 2 / 1 | together |"
    );
    let _ = writeln!(s, "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    let ratio = |x: Option<f64>| x.map_or("".into(), |x| format!("{x:.2}"));
    let rate = |x: Option<f64>| x.map_or("".into(), |x| format!("{x:.3e}"));
    // Three decimals, so that a median just short of its target does not print as the target.
    let verdict = |x: Option<f64>, target: f64| match x {
        Some(x) if x >= target => format!("{x:.3} (target {target}: met)"),
        Some(x) => format!("{x:.3} (target {target}: not met)"),
        None => "".into(),
    };
    for (case, target) in TARGETS {
        let rounds: Vec<_> = p.rounds.iter().filter(|r| r.case == case).collect();
        for (k, r) in rounds.iter().enumerate() {
            let _ = writeln!(
                s,
                "| {} | {} | {:.3e} | {:.3e} | {} | {} | {:.2} | {:.2} | {} | {} |",
                case.name(),
                k + 1,
                r.one_thread(),
                r.two_threads(),
                rate(r.lammps),
                ratio(r.over_lammps()),
                r.thread_speedup(),
                r.halves_bound(),
                ratio(r.thread_bound()),
                ratio(r.together_bound())
            );
        }
        let over_lammps = median(rounds.iter().filter_map(|r| r.over_lammps()));
        let speedup = median(rounds.iter().map(|r| r.thread_speedup()));
        let _ = writeln!(
            s,
            "| **{} median** | | {} | {} | {} | {} | {} | {} | {} | {} |",
            case.name(),
            rate(median(rounds.iter().map(|r| r.one_thread()))),
            rate(median(rounds.iter().map(|r| r.two_threads()))),
            rate(median(rounds.iter().filter_map(|r| r.lammps))),
            verdict(over_lammps, target),
            verdict(speedup, THREAD_TARGET),
            ratio(median(rounds.iter().map(|r| r.halves_bound()))),
            ratio(median(rounds.iter().filter_map(|r| r.thread_bound()))),
            ratio(median(rounds.iter().filter_map(|r| r.together_bound())))
        );
    }
    let _ = writeln!(s);
}

fn hourglass_section(r: &Results, s: &mut String) {
    if r.hourglass.is_empty() {
        return;
    }
    let _ = writeln!(s, "## Hourglass\n");
    let _ = writeln!(
        s,
        "The built-in sample (`HourglassSpec::default()`: poured, settled, bonded, grips assigned, walls removed, \
         10 ms hold; setup timed apart), then steps per second of the bonded packing held by both grips and of the \
         traction stage at the built-in pull rate. The last column estimates the traction stage at {:e} m/s over {} um \
         of travel from the measured rate (a step costs the same at any pull rate).\n",
        SLOW_PULL,
        SLOW_TRAVEL * 1e6
    );
    let _ = writeln!(
        s,
        "| threads | N | bonds | dt (s) | setup (s) | packing (steps/s) | traction (steps/s) | at {:e} m/s (s, estimate) |",
        SLOW_PULL
    );
    let _ = writeln!(s, "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    for h in &r.hourglass {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:e} | {:.1} | {:.0} | {:.0} | {:.0} |",
            h.threads,
            h.particles,
            h.bonds,
            h.dt_s,
            h.setup_s,
            h.packing_steps_per_s,
            h.traction_steps_per_s,
            h.slow_pull_estimate_s
        );
    }
    let _ = writeln!(s);
}

/// The memory target of the performance issue: bytes a particle and a bond at N = 1e6.
const MEMORY_TARGET: (f64, f64) = (500.0, 200.0);

fn memory_section(r: &Results, s: &mut String) {
    let _ = writeln!(s, "## Memory\n");
    let _ = writeln!(
        s,
        "Peak resident set (`VmHWM`) of each case's process, setup transients included, less the process's \
         resident set before the case started. Unbonded: over N, the bytes of a particle with its ~3 contacts. \
         Bonded: the bonded lattice holds no contact pairs (intact bonds are left out of the pair list), so its \
         bytes are those of a particle and its ~3 bonds; the last column compares them with the target of {} bytes \
         a particle plus {} a bond.\n",
        MEMORY_TARGET.0, MEMORY_TARGET.1
    );
    let _ = writeln!(
        s,
        "| N | threads | bonds | peak unbonded (MiB) | peak bonded (MiB) | unbonded bytes/particle | bonded bytes/particle \
         | bonded / target |"
    );
    let _ = writeln!(s, "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    let threads = r.cases.iter().map(|c| c.threads).min().unwrap_or(1);
    for u in r.cases.iter().filter(|c| c.case == Case::Unbonded && c.threads == threads) {
        let Some(b) = r.cases.iter().find(|c| c.case == Case::Bonded && c.threads == threads && c.counts == u.counts)
        else {
            continue;
        };
        let used = |c: &CaseResult| c.peak_rss_bytes as f64 - c.start_rss_bytes as f64;
        let target = MEMORY_TARGET.0 * b.particles as f64 + MEMORY_TARGET.1 * b.bonds as f64;
        let _ = writeln!(
            s,
            "| {} | {threads} | {} | {:.1} | {:.1} | {:.0} | {:.0} | {:.2} |",
            u.particles,
            b.bonds,
            mib(u.peak_rss_bytes),
            mib(b.peak_rss_bytes),
            used(u) / u.particles as f64,
            used(b) / b.particles as f64,
            used(b) / target
        );
    }
}

fn lammps_section(r: &Results, s: &mut String) {
    let _ = writeln!(s, "\n## LAMMPS\n");
    let _ = writeln!(
        s,
        "`benches/lammps/run.sh NX NY NZ BONDED STEPS` (LAMMPS 22Jul2025 from PyPI, one MPI rank, \
         gran/hooke/history with k_n = 5.1e7 N/m, bpm/rotational bonds, dt = 1e-7 s); throughput from its `Loop \
         time` (setup excluded), steps chosen for at least {} s of it.\n",
        r.min_seconds
    );
    if let Some(note) = &r.lammps_note {
        let _ = writeln!(s, "LAMMPS {note}.\n");
    }
    if r.lammps.is_empty() {
        return;
    }
    let _ = writeln!(s, "| case | N | steps | loop (s) | particle-steps/s |");
    let _ = writeln!(s, "| --- | ---: | ---: | ---: | ---: |");
    for l in &r.lammps {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.2} | {:.3e} |",
            l.case.name(),
            l.particles,
            l.steps,
            l.loop_s,
            l.particle_steps_per_s
        );
    }
}
