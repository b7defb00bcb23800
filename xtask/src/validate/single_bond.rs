//! `single-bond`: the solid bond of docs/model.md section 4 between two 4 mm glass beads in the
//! World: the break load of each pure mode against its threshold, the tension break force
//! against pull rate, a three-bead chain against its analytic oscillator, and the bond
//! strength scatter against the measured 421 +- 225 mN.

use super::Context;
use super::math::{bead_mass, log_space, mean_sd, normal_cdf, normal_pdf, truncated_normal_moments};
use super::result::{Findings, Table, Test, Verdict, quantity};
use crate::Result;
use grainbond::{World, run_scene};
use grainbond_bond::{BrokenBond, Criterion, FailureMode, StrengthDistribution};
use grainbond_geom::ParticleId;
use grainbond_geom::math::Vector;
use grainbond_io::{Chart, Marker, Series, SeriesStyle};
use grainbond_scene::Scene;
use serde_json::json;

const A: f64 = 2e-3;
/// The bond strength of the single-bond tests (N).
pub const C: f64 = 0.42;
const D_MEAN: f64 = 4e-3;
/// Scaled pair stiffness of two 4 mm beads, `4 k a a/(2a)`, for `k_n = k_s = 5.1e7 N/m^2`.
const K_BOND: f64 = 5.1e7 * 2.0 * A;
/// The same for `k_r = k_o = 5.1e6 N/m^2`.
const K_MOMENT: f64 = 5.1e6 * 2.0 * A;
/// Reduced radius `a_ij` of two equal beads.
const A_IJ: f64 = 0.5 * A;
const TOLERANCE: f64 = 5e-3;
/// Table 1's time step (s).
const PAPER_DT: f64 = 5.6e-6;

/// A scene of beads (RON particle entries) of the paper's glass with a Table 1 bond.
fn scene(name: &str, particles: &str, gravity: bool, dt: f64, stages: &str) -> Result<Scene> {
    scene_with(name, particles, (gravity, Criterion::Paraboloid), dt, stages)
}

/// [`scene`] with the bond's failure `criterion`.
fn scene_with(
    name: &str,
    particles: &str,
    (gravity, criterion): (bool, Criterion),
    dt: f64,
    stages: &str,
) -> Result<Scene> {
    let g = if gravity { -9.81 } else { 0.0 };
    let glass =
        crate::case::table1_glass(C, D_MEAN).replace("criterion: Paraboloid", &format!("criterion: {criterion:?}"));
    let text = format!(
        r#"Scene(
    name: "{name}",
    materials: {{ {glass} }},
    particles: [Explicit([{particles}])],
    gravity: (0.0, 0.0, {g}),
    time_step: Fixed({dt:e}),
    record: (interval: 1.0, probes: []),
    stages: [{stages}],
    output: (final_checkpoint: false, plot: false),
)"#
    );
    Ok(Scene::from_ron(&text, name)?)
}

fn bead(z: f64, spin: Vector) -> String {
    format!(
        "(position: (0.0, 0.0, {z:e}), radius: {A}, material: \"glass\", spin: ({:e}, {:e}, {:e})),",
        spin.x, spin.y, spin.z
    )
}

/// Lower bead held, upper bead driven at `velocity`, until the bond has failed: (F_M, travel at
/// the peak, the failure mode).
fn driven_pair(velocity: Vector, dt: f64) -> Result<(f64, f64, Option<FailureMode>)> {
    let (force, travel, broken) = driven_pair_with(velocity, dt, Criterion::Paraboloid)?;
    Ok((force, travel, broken.map(|b| b.mode)))
}

/// [`driven_pair`] under `criterion`, with the record of the broken bond.
pub fn driven_pair_with(velocity: Vector, dt: f64, criterion: Criterion) -> Result<(f64, f64, Option<BrokenBond>)> {
    let particles = bead(0.0, Vector::zeros()) + &bead(2.0 * A, Vector::zeros());
    let stages = format!(
        "Bond((material: \"glass\", tolerance: 1e-9)),
         Assign((group: \"lower\", select: Ids([0]), motion: Some(Fixed))),
         Assign((group: \"upper\", select: Ids([1]), motion: Some(Driven(({:e}, {:e}, {:e}))))),
         Load((group: \"upper\", until: Failure(drop_fraction: 0.1, confirm_displacement: 2e-6, max_displacement: 2e-5)))",
        velocity.x, velocity.y, velocity.z
    );
    let outcome = run_scene(&scene_with("driven pair", &particles, (true, criterion), dt, &stages)?, None)?;
    let traction = outcome.summary.traction.first().ok_or("no load stage result")?;
    let broken = outcome.world.bonds.as_ref().and_then(|b| b.broken.first()).copied();
    Ok((traction.strength_force_n, traction.displacement_at_peak_m, broken))
}

/// Two free beads counter-rotating about `axis` (bending about x, torsion about z = n) until the
/// bond breaks: (largest torque on a bead while intact, relative rotation then, failure mode).
fn counter_rotating_pair(axis: Vector, relative_spin: f64, dt: f64) -> Result<(f64, f64, Option<FailureMode>)> {
    let half = 0.5 * relative_spin * axis;
    let particles = bead(0.0, half) + &bead(2.0 * A, -half);
    let scene = scene("counter-rotating pair", &particles, false, dt, "Bond((material: \"glass\", tolerance: 1e-9))")?;
    let mut world = run_scene(&scene, None)?.world;
    let relative = |w: &World| (w.particles.spin[0] - w.particles.spin[1]).dot(&axis);
    let (mut peak, mut angle, mut angle_at_peak) = (0.0f64, 0.0, 0.0);
    loop {
        let before = relative(&world);
        world.step();
        angle += 0.5 * (before + relative(&world)) * world.dt;
        let bonds = world.bonds.as_ref().ok_or("no bonds")?;
        if let Some(broken) = bonds.broken.first() {
            return Ok((peak, angle_at_peak, Some(broken.mode)));
        }
        let torque = world.particles.torque[0].norm();
        if torque > peak {
            (peak, angle_at_peak) = (torque, angle);
        }
        if world.time > 0.01 {
            return Err("the counter-rotating pair never broke its bond".into());
        }
    }
}

/// The kinematic two-bead tension test at Table 1's step: the bond breaks at the first step
/// whose stretch `n v dt` gives `k n v dt >= C`, so the last intact force is `k v dt n*`.
fn discrete_peak(v: f64, dt: f64) -> f64 {
    let increment = K_BOND * v * dt;
    increment * ((C / increment).ceil() - 1.0)
}

/// Held – free – driven chain without gravity: the middle bead obeys `m x'' = k (v t - x) - k x`,
/// so the upper bond carries `k v t/2 + k v/(2 omega) sin(omega t)` and the lower one
/// `k v t/2 - k v/(2 omega) sin(omega t)`, `omega = sqrt(2 k/m)`, until one reaches C.
/// Returns (upper breaks first, the other bond's tension then).
fn chain_analytic(v: f64) -> (bool, f64) {
    let omega = (2.0 * K_BOND / bead_mass(A)).sqrt();
    let amplitude = K_BOND * v / (2.0 * omega);
    let upper = |t: f64| 0.5 * K_BOND * v * t + amplitude * (omega * t).sin();
    let lower = |t: f64| 0.5 * K_BOND * v * t - amplitude * (omega * t).sin();
    let excess = |t: f64| upper(t).max(lower(t)) - C;
    let step = (C / (K_BOND * v)).min(1.0 / omega) * 1e-3;
    let mut t = 0.0;
    while excess(t + step) < 0.0 {
        t += step;
    }
    let (mut lo, mut hi) = (t, t + step);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if excess(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    let upper_first = upper(hi) >= lower(hi);
    (upper_first, if upper_first { lower(hi) } else { upper(hi) })
}

/// The chain in the World, stepped until the first bond breaks: (upper broke first, tension of
/// the upper and of the lower bond at the last intact step, the step).
fn chain(v: f64) -> Result<(bool, f64, f64, f64)> {
    let dt = PAPER_DT.min(1e-3 * C / (K_BOND * v));
    let particles = bead(0.0, Vector::zeros()) + &bead(2.0 * A, Vector::zeros()) + &bead(4.0 * A, Vector::zeros());
    let stages = format!(
        "Bond((material: \"glass\", tolerance: 1e-9)),
         Assign((group: \"lower\", select: Ids([0]), motion: Some(Fixed))),
         Assign((group: \"upper\", select: Ids([2]), motion: Some(Driven((0.0, 0.0, {v:e})))))"
    );
    let mut world = run_scene(&scene("three-bead chain", &particles, false, dt, &stages)?, None)?.world;
    // Bond (1, 2) pulls bead 2 down with its tension; bond (0, 1) pulls bead 0 up.
    let (mut upper, mut lower) = (0.0, 0.0);
    loop {
        world.step();
        let bonds = world.bonds.as_ref().ok_or("no bonds")?;
        if let Some(first) = bonds.broken.first() {
            return Ok(((first.i.0, first.j.0) == (1, 2), upper, lower, dt));
        }
        (upper, lower) = (-world.particles.force[2].z, world.particles.force[0].z);
        if world.time > 1.0 {
            return Err("the chain never broke".into());
        }
    }
}

/// The test that bond `name` broke in `mode`, by the broken-bond log.
fn mode_test(name: &str, mode: FailureMode, logged: Option<FailureMode>) -> Test {
    Test::holds(
        format!("{name}: failure mode"),
        "broken-bond log",
        format!("{mode:?}").to_lowercase(),
        mode_name(logged),
        logged == Some(mode),
    )
}

fn mode_name(mode: Option<FailureMode>) -> String {
    mode.map_or("none".into(), |m| format!("{m:?}").to_lowercase())
}

pub fn run(ctx: &Context) -> Result<Findings> {
    let (dt_pull, dt_spin) = if ctx.full { (2.5e-8, 5e-9) } else { (1e-7, 2e-8) };
    let mut tests = Vec::new();
    let mut modes = Table::new(
        "Pure modes (two 4 mm beads, Table 1 bond, C = 0.42 N, d_mean = 4 mm): measured break load and the \
         displacement or rotation at the peak",
        &["mode", "drive", "dt (s)", "threshold", "measured", "at displacement", "expected C/k", "mode logged"],
    );
    // Tension and shear: lower bead held, upper driven at 1 mm/s.
    let v = 1e-3;
    for (name, velocity, threshold, mode) in [
        ("tension", Vector::new(0.0, 0.0, v), C, FailureMode::Tension),
        ("shear", Vector::new(v, 0.0, 0.0), 0.5 * C, FailureMode::Shear),
    ] {
        ctx.progress(format!("pure {name}"));
        let (force, travel, logged) = driven_pair(velocity, dt_pull)?;
        let symbol = if name == "tension" { "C_n = C" } else { "C_s = C/2" };
        tests.push(Test::relative(
            format!("{name}: F_M (peak - residual) of the driven bead"),
            format!("{symbol} (docs/model.md 4)"),
            threshold,
            force,
            "N",
            TOLERANCE,
        ));
        tests.push(Test::relative(
            format!("{name}: travel at the peak"),
            format!("{symbol}/k^b, k^b = 4 k a a/(2a) = 2.04e5 N/m"),
            threshold / K_BOND,
            travel,
            "m",
            TOLERANCE,
        ));
        tests.push(mode_test(name, mode, logged));
        modes.row(vec![
            name.into(),
            format!(
                "upper bead driven {} at 1 mm/s, lower held",
                if name == "tension" { "along n" } else { "across n" }
            ),
            format!("{dt_pull:e}"),
            quantity(threshold, "N"),
            quantity(force, "N"),
            quantity(travel, "m"),
            quantity(threshold / K_BOND, "m"),
            mode_name(logged),
        ]);
    }
    // Bending and torsion: a driven particle cannot spin (Motion::Driven holds the spin at zero),
    // so both beads are free and counter-rotate: the relative rotation loads a pure moment.
    let inertia = 0.4 * bead_mass(A) * A * A;
    let c_moment = 2.0 * D_MEAN * C;
    for (name, axis, mode) in
        [("bending", Vector::x(), FailureMode::Bending), ("torsion", Vector::z(), FailureMode::Torsion)]
    {
        ctx.progress(format!("pure {name}"));
        // |M| = a_ij k^b a'_ij theta (bending) or a_ij k^b a_ij theta (torsion); a'_ij = a_ij at zero overlap.
        let stiffness = A_IJ * A_IJ * K_MOMENT;
        let angle = c_moment / stiffness;
        // A quarter more spin than the moment's energy needs, for the relative inertia I/2.
        let spin = 1.25 * angle * (stiffness / (0.5 * inertia)).sqrt();
        let (moment, at, logged) = counter_rotating_pair(axis, spin, dt_spin)?;
        let symbol = if name == "bending" { "C_r" } else { "C_o" };
        tests.push(Test::relative(
            format!("{name}: largest torque on a bead while intact"),
            format!("{symbol} = 2 d_mean C (docs/model.md 4)"),
            c_moment,
            moment,
            "N m",
            TOLERANCE,
        ));
        tests.push(Test::relative(
            format!("{name}: relative rotation at the peak"),
            format!("{symbol}/(a_ij^2 k^b), k^b = 2.04e4 N/m"),
            angle,
            at,
            "rad",
            TOLERANCE,
        ));
        tests.push(mode_test(name, mode, logged));
        modes.row(vec![
            name.into(),
            format!(
                "both beads free, counter-rotating about {}, relative spin {spin:.0} rad/s",
                if name == "bending" { "x (across n)" } else { "z (along n)" }
            ),
            format!("{dt_spin:e}"),
            quantity(c_moment, "N m"),
            quantity(moment, "N m"),
            quantity(at, "rad"),
            quantity(angle, "rad"),
            mode_name(logged),
        ]);
    }

    // Tension against pull rate at Table 1's step.
    let rates: Vec<f64> =
        if ctx.full { vec![1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1] } else { vec![1e-4, 1e-3, 1e-2, 1e-1] };
    let mut rate_table = Table::new(
        "Tension break force against pull rate, lower bead held, upper driven (kinematic), Table 1's dt = 5.6e-6 s",
        &["v (m/s)", "force step k v dt / C", "F_M (N)", "F_M / C", "discrete prediction (N)", "error"],
    );
    let mut rate_data = Vec::new();
    for &v in &rates {
        ctx.progress(format!("tension at {v:e} m/s, dt = 5.6e-6 s"));
        let (force, _, _) = driven_pair(Vector::new(0.0, 0.0, v), PAPER_DT)?;
        let predicted = discrete_peak(v, PAPER_DT);
        tests.push(Test::relative(
            format!("tension at {v:e} m/s and dt = 5.6e-6 s: F_M"),
            "k v dt (ceil(C/(k v dt)) - 1): the last intact step of a kinematic pull",
            predicted,
            force,
            "N",
            TOLERANCE,
        ));
        rate_table.row(vec![
            format!("{v:e}"),
            format!("{:.2e}", K_BOND * v * PAPER_DT / C),
            format!("{force:.4}"),
            format!("{:.4}", force / C),
            format!("{predicted:.4}"),
            format!("{:+.3} %", 100.0 * (force / predicted - 1.0)),
        ]);
        rate_data.push(json!({"v_m_s": v, "f_m_n": force, "discrete_prediction_n": predicted}));
    }

    // The three-bead chain.
    let chain_rates = if ctx.full { log_space(1e-4, 1e-1, 13) } else { log_space(1e-4, 1e-1, 7) };
    let mut chain_table = Table::new(
        "Held – free – driven chain of three beads, no gravity, dt = min(5.6e-6 s, 1e-3 C/(k v)): tensions at the \
         last step before the first bond broke",
        &[
            "v (m/s)",
            "dt (s)",
            "first to break",
            "upper bond (N)",
            "lower bond (N)",
            "analytic: first",
            "analytic: other bond (N)",
            "k v/(omega C)",
        ],
    );
    let omega = (2.0 * K_BOND / bead_mass(A)).sqrt();
    let (mut driven_points, mut held_points, mut analytic_points) = (Vec::new(), Vec::new(), Vec::new());
    let mut chain_data = Vec::new();
    for &v in &chain_rates {
        ctx.progress(format!("three-bead chain at {v:.2e} m/s"));
        let (upper_first, upper, lower, dt) = chain(v)?;
        let (analytic_upper_first, other) = chain_analytic(v);
        let measured_other = if upper_first { lower } else { upper };
        let first = |u: bool| if u { "upper" } else { "lower" };
        // Which bond goes first is decided only if the other one is further from C than ten
        // force steps of one time step.
        if C - other > 10.0 * K_BOND * v * dt {
            tests.push(Test::holds(
                format!("chain at {v:.2e} m/s: bond that breaks first"),
                "two-spring oscillator",
                first(analytic_upper_first),
                first(upper_first),
                upper_first == analytic_upper_first,
            ));
        } else {
            tests.push(Test::info(
                format!("chain at {v:.2e} m/s: bond that breaks first"),
                "two-spring oscillator; both bonds within ten force steps k v dt of C: a tie",
                first(analytic_upper_first),
                first(upper_first),
            ));
        }
        tests.push(Test::within(
            format!("chain at {v:.2e} m/s: tension of the other bond then"),
            "k v t/2 -+ k v/(2 omega) sin(omega t), omega = sqrt(2k/m) (error in % of C)",
            (other, measured_other),
            "N",
            C,
            0.01,
        ));
        chain_table.row(vec![
            format!("{v:.2e}"),
            format!("{dt:.2e}"),
            first(upper_first).into(),
            format!("{upper:.4}"),
            format!("{lower:.4}"),
            first(analytic_upper_first).into(),
            format!("{other:.4}"),
            format!("{:.3}", K_BOND * v / (omega * C)),
        ]);
        driven_points.push((v, upper / C));
        held_points.push((v, lower / C));
        analytic_points.push((v, other / C));
        chain_data.push(json!({"v_m_s": v, "dt_s": dt, "upper_first": upper_first, "upper_n": upper, "lower_n": lower,
            "analytic_upper_first": analytic_upper_first, "analytic_other_n": other}));
    }
    let mut chart = Chart::new(
        "Held - free - driven bead chain: bond tensions when the first bond breaks",
        "pull rate v (m/s)",
        "tension / C",
    );
    chart.x_log = true;
    chart.series.push(Series::new("upper bond (force on the driven bead)", driven_points, SeriesStyle::LineAndPoints));
    chart.series.push(Series::new("lower bond (force on the held bead)", held_points, SeriesStyle::LineAndPoints));
    chart.series.push(Series::new("analytic: the bond that did not break", analytic_points, SeriesStyle::Line));
    let chain_figure = ctx.figure(
        &chart,
        "single_bond_chain",
        "Three-bead chain: tensions of the two bonds at the first break against pull rate, with the analytic \
         oscillator",
    )?;

    // Strength scatter.
    let (mean, sd, floor) = (0.421, 0.225, 0.01);
    let count = if ctx.full { 100_000 } else { 10_000 };
    ctx.progress(format!("{count} bond strengths from Normal({mean}, {sd}) truncated at {floor} N"));
    let distribution = StrengthDistribution::Normal { mean, std_dev: sd, floor };
    let chain = distribution.draws(1)?;
    let draws: Vec<f64> = (0..count as u32).filter_map(|k| chain.strength(ParticleId(k), ParticleId(k + 1))).collect();
    if draws.len() != count {
        return Err("the normal law drew no strength".into());
    }
    let (sample_mean, sample_sd) = mean_sd(&draws);
    let (t_mean, t_sd) = truncated_normal_moments(mean, sd, floor);
    let n = count as f64;
    let (tol_mean, tol_sd) = (4.0 * t_sd / (n.sqrt() * t_mean), 4.0 / (2.0 * n).sqrt());
    tests.push(Test::relative(
        "sampled strengths: mean",
        format!("mean of N(0.421, 0.225) truncated at {floor} N; tolerance 4 standard errors"),
        t_mean,
        sample_mean,
        "N",
        tol_mean,
    ));
    tests.push(Test::relative(
        "sampled strengths: standard deviation",
        "sd of the truncated law; tolerance 4 standard errors",
        t_sd,
        sample_sd,
        "N",
        tol_sd,
    ));
    let lowest = draws.iter().cloned().fold(f64::INFINITY, f64::min);
    tests.push(Test::holds(
        "sampled strengths: none below the floor",
        "the truncation",
        format!(">= {floor} N"),
        quantity(lowest, "N"),
        lowest >= floor,
    ));
    tests.push(Test::compare(
        "sampled strengths: mean against the experiment",
        "single paraffin bonds, 4 mm beads, 1 % paraffin (docs/model.md 7)",
        0.421,
        sample_mean,
        "N",
    ));
    tests.push(Test::compare(
        "sampled strengths: sd against the experiment",
        "docs/model.md 7: 225 mN",
        0.225,
        sample_sd,
        "N",
    ));
    let bins = 48;
    let width = 1.2 / bins as f64;
    let mut histogram = vec![0usize; bins];
    for &d in &draws {
        if let Some(slot) = histogram.get_mut((d / width) as usize) {
            *slot += 1;
        }
    }
    let mut steps = Vec::new();
    for (k, &h) in histogram.iter().enumerate() {
        let density = h as f64 / (n * width);
        steps.push((k as f64 * width, density));
        steps.push(((k + 1) as f64 * width, density));
    }
    let alpha = (floor - mean) / sd;
    let pdf = |x: f64| if x < floor { 0.0 } else { normal_pdf((x - mean) / sd) / (sd * (1.0 - normal_cdf(alpha))) };
    let curve: Vec<(f64, f64)> = (0..=240).map(|k| k as f64 * 0.005).map(|x| (x, pdf(x))).collect();
    let mut chart = Chart::new(
        format!("Bond strengths: {count} draws of Normal(0.421, 0.225) N from {floor} N"),
        "bond strength C_b (N)",
        "probability density (1/N)",
    );
    chart.series.push(Series::new("drawn (histogram)", steps, SeriesStyle::Line));
    chart.series.push(Series::new("truncated normal density", curve, SeriesStyle::Line));
    chart.markers.push(Marker::new("measured mean 421 mN", 0.421, pdf(0.421)));
    let histogram_figure = ctx.figure(
        &chart,
        "single_bond_strengths",
        "Histogram of the drawn bond strengths against the truncated normal density and the measured 421 ± 225 mN",
    )?;
    let mut strength_table = Table::new(
        "Bond strength scatter: drawn against the law and the single-bond experiment",
        &["", "mean (mN)", "sd (mN)"],
    );
    strength_table.row(vec!["experiment (seed paper, Fig. 2)".into(), "421".into(), "225".into()]);
    strength_table.row(vec![
        format!("Normal(421, 225) truncated at {} mN, analytic", floor * 1e3),
        format!("{:.1}", t_mean * 1e3),
        format!("{:.1}", t_sd * 1e3),
    ]);
    strength_table.row(vec![
        format!("{count} draws (seed 1, the bonds of a chain)"),
        format!("{:.1}", sample_mean * 1e3),
        format!("{:.1}", sample_sd * 1e3),
    ]);

    let failed = tests.iter().filter(|t| t.verdict == Verdict::Fail).count();
    Ok(Findings {
        title: "One solid bond".into(),
        summary: format!("{} of {} bond quantities within tolerance", tests.len() - failed, tests.len()),
        method: "Two 4 mm glass beads touching, bonded with Table 1's bond (scaled stiffness: k_n^b = k_s^b = \
                 2.04e5 N/m, k_r^b = k_o^b = 2.04e4 N/m; paraboloid criterion; C = 0.42 N, so C_n = 0.42 N, C_s \
                 = 0.21 N, C_r = C_o = 3.36e-3 N m). Tension and shear: the lower bead is held and the upper one \
                 driven at 1 mm/s along or across the bond axis; the load stage's F_M (peak minus residual of the \
                 driven bead's pulling force) must equal the threshold within 0.5 %, at the travel threshold/k^b. \
                 Bending and torsion: the engine's driven motion holds the spin at zero, so both beads are free and \
                 counter-rotate about an axis across or along the bond with a quarter more spin than the moment's \
                 energy needs; the largest torque on a bead before the break must equal C_r or C_o within 0.5 %, at \
                 the relative rotation threshold/(a_ij^2 k^b). At Table 1's step the kinematic tension test breaks \
                 at the last step whose force k n v dt stays below C, which at fast pulls lies well below C: that \
                 discrete value is the reference (0.5 %). The chain of three beads (held, free, driven, no \
                 gravity) is compared with the analytic oscillator of the middle bead (1 % of C). Finally 10,000 \
                 strengths (100,000 with --full) are drawn from the normal law fitted to the experiment."
            .into(),
        tests,
        tables: vec![modes, rate_table, chain_table, strength_table],
        figures: vec![chain_figure, histogram_figure],
        notes: vec![
            "A driven particle cannot be given a spin (`MotionSpec::Driven` prescribes a velocity and holds the \
             spin at zero), so bending and torsion are loaded by free counter-rotating beads, not by prescribed \
             rotation."
                .into(),
            format!(
                "At Table 1's step a pull of 0.1 m/s moves the grip {:.2} um per step while one bond breaks after \
                 {:.2} um: the force rises by {:.0} % of C per step, so the break force is resolved only to that.",
                0.1 * PAPER_DT * 1e6,
                C / K_BOND * 1e6,
                100.0 * K_BOND * 0.1 * PAPER_DT / C
            ),
            "In the chain the driven bead's force can never exceed C (one bond carries it); the pull rate shows in \
             the other bond, which at 0.1 m/s carries only part of C when the first one breaks (k v/omega is the \
             amplitude of the middle bead's oscillation in force)."
                .into(),
        ],
        data: json!({"rates": rate_data, "chain": chain_data, "strengths": {"count": count, "mean_n": sample_mean,
            "sd_n": sample_sd, "truncated_mean_n": t_mean, "truncated_sd_n": t_sd}}),
    })
}
